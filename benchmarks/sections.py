"""The generated sections of BENCHMARKS.md (standard library only).

BENCHMARKS.md is written by scripts, never by hand. It has one section per
script, each between an opening and a closing marker:

    <!-- headline: written by scripts/benchmarks -->
    ...
    <!-- /headline -->
    <!-- peers: written by scripts/bench-peers -->
    ...
    <!-- /peers -->

A script replaces its own section and leaves the others as they are:

    python3 benchmarks/sections.py BENCHMARKS.md peers FILE --demote

puts FILE (the peers' report, whose title is a level-1 heading) into the
peers section with every heading one level lower.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

SECTIONS = {
    "headline": "scripts/benchmarks",
    "peers": "scripts/bench-peers",
}

PREAMBLE = """# Benchmarks

Generated, do not edit by hand: `./scripts/benchmarks` writes prospect's own
figures (the first section, from the release CLI's `prospect bench --json`
and `prospect experiment --json`), `./scripts/bench-peers` writes prospect
beside Pinocchio, coal, python-fcl and pybullet (the second). Each section
names the machine, the date and the commit it was measured on; README.md's
figures point here. The decisions that figures settled, with the figures of
the time, are in docs/decisions/.
"""


def markers(name: str) -> tuple[str, str]:
    return f"<!-- {name}: written by {SECTIONS[name]} -->", f"<!-- /{name} -->"


def demote(text: str) -> str:
    """Every Markdown heading one level lower (outside fenced code)."""
    out, fenced = [], False
    for line in text.splitlines():
        if line.startswith("```"):
            fenced = not fenced
        if not fenced and re.match(r"#{1,5} ", line):
            line = "#" + line
        out.append(line)
    return "\n".join(out)


def skeleton() -> str:
    parts = [PREAMBLE]
    for name in SECTIONS:
        begin, end = markers(name)
        parts.append(f"{begin}\n_Not generated yet: run `./{SECTIONS[name]}`._\n{end}\n")
    return "\n".join(parts)


def replace_section(path: Path, name: str, body: str) -> None:
    """Writes `body` into section `name` of `path`, creating the file (or the
    section, at the end) when missing; the rest of the file is kept."""
    text = path.read_text() if path.is_file() else skeleton()
    begin, end = markers(name)
    if begin not in text or end not in text:
        if not any(markers(n)[0] in text for n in SECTIONS):
            # A file from before the sections: keep it as the peers section.
            old = text
            text = skeleton()
            if old.strip():
                text = _splice(text, *markers("peers"), demote(old.strip()))
        if begin not in text:
            text = text.rstrip("\n") + f"\n\n{begin}\n{end}\n"
    path.write_text(_splice(text, begin, end, body.strip()))


def _splice(text: str, begin: str, end: str, body: str) -> str:
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return f"{head}{begin}\n{body}\n{end}{tail}"


def main() -> int:
    ap = argparse.ArgumentParser(description="Replace one generated section of BENCHMARKS.md.")
    ap.add_argument("benchmarks", type=Path, help="BENCHMARKS.md")
    ap.add_argument("section", choices=sorted(SECTIONS))
    ap.add_argument("body", type=Path, help="the section's new Markdown")
    ap.add_argument("--demote", action="store_true", help="move every heading of the body one level down")
    a = ap.parse_args()
    body = a.body.read_text()
    if a.demote:
        body = demote(body)
    replace_section(a.benchmarks, a.section, body)
    print(f"wrote the {a.section} section of {a.benchmarks}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
