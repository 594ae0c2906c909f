//! The bad-input corpus (`tests/bad-input/`, issue 7): every case runs the
//! `prospect` binary and must fail cleanly.
//!
//! A case is a folder with a `case.json`:
//!
//! ```json
//! { "doc": "what the case breaks",
//!   "args": ["project", "--scene", "scene.toml"],
//!   "exit": 2,
//!   "error": ["scene.toml", "line 8"],
//!   "usage_error": false }
//! ```
//!
//! The binary runs in the case's folder (so `scene.toml` is the case's own
//! file, and cases reach the good assets as `../../../assets/...`), with a
//! timeout of [`TIMEOUT`]: a case that runs longer is killed and fails as a
//! hang. A case with `"exit": 2` passes when
//!
//! - the exit code is exactly 2;
//! - stdout is empty (nothing that could be read as a result);
//! - stderr is exactly one line, starting with `error: ` and containing
//!   every string of `"error"` (the file and the problem);
//! - nothing mentions `panicked`.
//!
//! **Usage errors.** Errors that clap reports while parsing the command line
//! (an unknown flag, `--rollouts 0`, a value out of range, a malformed
//! number) are bad input too, but clap adds a usage hint on further lines.
//! Cases marked `"usage_error": true` are exempt from the one-line rule
//! only: they still must exit with 2 (never 0), print nothing on stdout,
//! and their *first* line must start with `error: ` and contain every
//! expected string.
//!
//! A case with `"exit": 0` is a good input (the same assets, unbroken): it
//! must succeed and print something, so the test cannot pass by everything
//! failing. [`SMOKE`] adds a few good command lines of the built-in scene.
//!
//! Every failing case is listed in the one failure message.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A case running longer than this is a hang.
const TIMEOUT: Duration = Duration::from_secs(60);

/// The corpus needs at least this many bad-input cases (issue 7).
const MIN_BAD_CASES: usize = 40;

/// Good command lines (run in the corpus folder): each must exit 0 and print
/// something; a `--json` one must print one JSON document.
const SMOKE: &[&[&str]] = &[
    &["project", "--rollouts", "2", "--max-rollouts", "2"],
    &[
        "project",
        "--scene",
        "../../assets/scenes/breakfast.toml",
        "--object",
        "bowl",
        "--rollouts",
        "2",
        "--max-rollouts",
        "2",
        "--json",
    ],
    &["run", "--no-tree", "--seed", "3"],
    &["--help"],
];

#[derive(Debug)]
struct Case {
    name: String,
    dir: PathBuf,
    args: Vec<String>,
    exit: i32,
    error: Vec<String>,
    usage_error: bool,
}

struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
    hang: bool,
}

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad-input")
}

fn load_case(dir: &Path) -> Result<Case, String> {
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let file = dir.join("case.json");
    let text = std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))?;
    let strings = |key: &str| -> Vec<String> {
        v[key]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|s| s.as_str().map(str::to_string))
                    .collect()
            })
            .unwrap_or_default()
    };
    let case = Case {
        name,
        dir: dir.to_path_buf(),
        args: strings("args"),
        exit: v["exit"].as_i64().unwrap_or(2) as i32,
        error: strings("error"),
        usage_error: v["usage_error"].as_bool().unwrap_or(false),
    };
    if case.args.is_empty() {
        return Err(format!("{}: no \"args\"", file.display()));
    }
    if case.exit != 0 && case.error.is_empty() {
        return Err(format!(
            "{}: a bad-input case needs \"error\" (what the message must name)",
            file.display()
        ));
    }
    Ok(case)
}

fn run(dir: &Path, args: &[String]) -> Outcome {
    let mut child = match Command::new(env!("CARGO_BIN_EXE_prospect"))
        .args(args)
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", "1")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
    {
        Ok(c) => c,
        Err(e) => {
            return Outcome {
                code: None,
                stdout: String::new(),
                stderr: format!("cannot start prospect: {e}"),
                hang: false,
            };
        }
    };
    // Read both pipes on their own threads so that a chatty child cannot
    // block on a full pipe while we wait for it.
    let reader = |pipe: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            if let Some(mut p) = pipe {
                let _ = p.read_to_end(&mut buf);
            }
            String::from_utf8_lossy(&buf).into_owned()
        })
    };
    let out = reader(
        child
            .stdout
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let err = reader(
        child
            .stderr
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let start = Instant::now();
    let mut hang = false;
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break Some(s),
            Ok(None) if start.elapsed() > TIMEOUT => {
                hang = true;
                let _ = child.kill();
                break child.wait().ok();
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(10)),
            Err(_) => break None,
        }
    };
    Outcome {
        code: status.and_then(|s| s.code()),
        stdout: out.join().unwrap_or_default(),
        stderr: err.join().unwrap_or_default(),
        hang,
    }
}

/// What is wrong with the outcome of a bad-input case (empty: nothing).
fn check_bad(case: &Case, o: &Outcome) -> Vec<String> {
    let mut problems = Vec::new();
    if o.code != Some(case.exit) {
        problems.push(format!("exit code {:?}, expected {}", o.code, case.exit));
    }
    if !o.stdout.is_empty() {
        problems.push(format!(
            "stdout is not empty: {:?}",
            o.stdout.chars().take(200).collect::<String>()
        ));
    }
    let lines: Vec<&str> = o.stderr.lines().collect();
    if !case.usage_error && lines.len() != 1 {
        problems.push(format!("stderr has {} lines, expected 1", lines.len()));
    }
    let first = lines.first().copied().unwrap_or("");
    if !first.starts_with("error: ") {
        problems.push("stderr does not start with \"error: \"".into());
    }
    for s in &case.error {
        if !first.contains(s.as_str()) {
            problems.push(format!("the error does not contain {s:?}"));
        }
    }
    problems
}

/// What is wrong with the outcome of a good input.
fn check_good(args: &[String], o: &Outcome) -> Vec<String> {
    let mut problems = Vec::new();
    if o.code != Some(0) {
        problems.push(format!("exit code {:?}, expected 0", o.code));
    }
    if o.stdout.trim().is_empty() {
        problems.push("stdout is empty".into());
    }
    if args.iter().any(|a| a == "--json")
        && serde_json::from_str::<serde_json::Value>(&o.stdout).is_err()
    {
        problems.push("--json output is not one JSON document".into());
    }
    problems
}

fn report(name: &str, args: &[String], o: &Outcome, problems: &[String]) -> String {
    format!(
        "  {name} (prospect {}):\n    {}\n    stderr: {:?}",
        args.join(" "),
        problems.join("\n    "),
        o.stderr.chars().take(400).collect::<String>()
    )
}

#[test]
fn bad_input_corpus() {
    let root = corpus();
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap_or_else(|e| panic!("{}: {e}", root.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    let mut failures = Vec::new();
    let (mut bad, mut good) = (0, 0);
    for dir in &dirs {
        let case = match load_case(dir) {
            Ok(c) => c,
            Err(e) => {
                failures.push(format!("  {e}"));
                continue;
            }
        };
        let o = run(&case.dir, &case.args);
        let mut problems = if case.exit == 0 {
            good += 1;
            check_good(&case.args, &o)
        } else {
            bad += 1;
            check_bad(&case, &o)
        };
        if o.hang {
            problems.insert(0, format!("hang: killed after {} s", TIMEOUT.as_secs()));
        }
        if o.stderr.contains("panicked") || o.stdout.contains("panicked") {
            problems.insert(0, "panicked".into());
        }
        if !problems.is_empty() {
            failures.push(report(&case.name, &case.args, &o, &problems));
        }
    }
    for args in SMOKE {
        let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        let o = run(&root, &args);
        let mut problems = check_good(&args, &o);
        if o.hang {
            problems.insert(0, "hang".into());
        }
        if o.stderr.contains("panicked") {
            problems.insert(0, "panicked".into());
        }
        if !problems.is_empty() {
            failures.push(report("smoke", &args, &o, &problems));
        }
    }
    assert!(
        bad >= MIN_BAD_CASES,
        "{} has {bad} bad-input cases, issue 7 wants at least {MIN_BAD_CASES}",
        root.display()
    );
    assert!(good >= 1, "{} has no good case", root.display());
    assert!(
        failures.is_empty(),
        "{} of {} cases failed ({bad} bad, {good} good, {} smoke):\n{}",
        failures.len(),
        dirs.len() + SMOKE.len(),
        SMOKE.len(),
        failures.join("\n")
    );
}
