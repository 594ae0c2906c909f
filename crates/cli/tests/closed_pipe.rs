//! Regression: `prospect run --json | head -c 100` used to panic in
//! `println!` when `head` closed the pipe. It must stop quietly.

use std::io::Read;
use std::process::{Command, Stdio};

#[test]
fn a_closed_stdout_stops_the_command_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_prospect"))
        .args(["run", "--projection", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("prospect starts");
    let mut first = [0u8; 64];
    let mut stdout = child.stdout.take().expect("piped stdout");
    stdout.read_exact(&mut first).expect("some output");
    drop(stdout); // the reader goes away, as `head` does
    let out = child.wait_with_output().expect("prospect ends");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "stderr: {stderr}");
    assert_eq!(out.status.code(), Some(0), "stderr: {stderr}");
}
