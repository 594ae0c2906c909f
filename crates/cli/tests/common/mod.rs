//! Helpers of the CLI's integration tests: running the binary, scratch
//! directories, and the one-line error of bad input.

// Each test binary uses some of them.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `prospect ARGS...`, run to the end.
pub fn prospect(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prospect"))
        .args(args)
        .output()
        .expect("run prospect")
}

/// A path in the temporary directory for test binary `test`'s `name`,
/// removed first if it is there (not created).
pub fn temp(test: &str, name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("prospect-cli-{test}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Bad input: exit 2, nothing on stdout, one `error: ` line on stderr
/// naming every one of `expected`, no panic.
pub fn one_error_line(out: &Output, expected: &[&str]) {
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(out.stdout.is_empty(), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    for e in expected {
        assert!(lines[0].contains(e), "{e:?} not in {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

/// `p` as a command-line argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The path of `path` (relative to the repository's root) as an argument.
pub fn repo(path: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
        .to_str()
        .unwrap()
        .to_owned()
}
