//! `prospect report --suite PATH...`: the suite's page, a row per scene and
//! the pooled row; bad input exits 2 with one `error:` line.

// Tests may unwrap (clippy.toml): a panic here is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::path::PathBuf;

use common::{one_error_line, prospect, repo, s};

fn temp(name: &str) -> PathBuf {
    let dir = common::temp("report-suite", name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_suite_page_has_every_scene_and_the_pooled_row() {
    let dir = temp("page");
    let out = dir.join("suite.html");
    let o = prospect(&[
        "report",
        "--suite",
        &repo("assets/scenes/breakfast.toml"),
        &repo("tests/scenes/undeliverable_first.toml"),
        "--runs",
        "2",
        "--rollouts",
        "2",
        "--output",
        s(&out),
    ]);
    assert!(o.status.success(), "{o:?}");
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("2 scenes"),
        "{o:?}"
    );
    let html = std::fs::read_to_string(&out).unwrap();
    for row in ["breakfast", "undeliverable-first", "pooled"] {
        assert!(html.contains(&format!("<tr><td>{row}</td>")), "{row}");
    }
    assert_eq!(html.matches("<rect class=bar").count(), 6);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_suite_without_scene_files_or_with_a_scene_is_bad_input() {
    let dir = temp("empty");
    std::fs::write(dir.join("robot.toml"), "name = \"not a scene\"\n").unwrap();
    let out = dir.join("suite.html");
    let o = prospect(&["report", "--suite", s(&dir), "--output", s(&out)]);
    one_error_line(&o, &[&format!("no scene files under {}", dir.display())]);
    assert!(!out.exists());

    // --suite and --scene are two different reports.
    let o = prospect(&[
        "report",
        "--suite",
        s(&dir),
        "--scene",
        &repo("assets/scenes/breakfast.toml"),
        "--output",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.starts_with("error: ") && err.contains("--scene"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
