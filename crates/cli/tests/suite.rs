//! `prospect suite PATH...`: a row per scene with the oracle's feasible
//! transports, pooled rows over every transport; bad input exits 2 with one
//! `error:` line.

// Tests may unwrap (clippy.toml): a panic here is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{one_error_line, prospect, repo, s};

#[test]
fn the_json_has_a_row_per_scene_and_pooled_rows_over_every_transport() {
    let o = prospect(&[
        "suite",
        &repo("assets/scenes/breakfast.toml"),
        &repo("tests/scenes/undeliverable_first.toml"),
        "--runs",
        "2",
        "--rollouts",
        "2",
        "--json",
    ]);
    assert!(o.status.success(), "{o:?}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let scenes = v["scenes"].as_array().unwrap();
    let names: Vec<&str> = scenes.iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["breakfast", "undeliverable-first"]);
    for row in scenes {
        for key in [
            "file",
            "without_projection",
            "with_projection",
            "feasible_transports",
            "projection_found_rate",
            "fidelity",
        ] {
            assert!(!row[key].is_null(), "{key} in {row}");
        }
    }
    // The oracle: the breakfast is feasible throughout; the milk's corner
    // target of the second scene is out of every reach.
    assert_eq!(scenes[0]["feasible_transports"], 5);
    assert_eq!(scenes[1]["feasible_transports"], 1);
    // Pooled over every transport: 2 runs each way of 5 + 2 transports.
    let pooled = &v["pooled"];
    assert_eq!(pooled["transports"], 7);
    assert_eq!(pooled["with_projection"]["success_rate"]["n"], 14);
    let delivered = |row: &serde_json::Value| {
        let r = &row["with_projection"]["success_rate"];
        r["value"].as_f64().unwrap() * r["n"].as_f64().unwrap()
    };
    let sum: f64 = scenes.iter().map(delivered).sum();
    assert!((delivered(pooled) - sum).abs() < 1e-9, "{sum} {pooled}");
    // A failed delivery freed the hand: no transport began holding another's object.
    assert_eq!(pooled["failed_while_holding"], 0);
}

#[test]
fn a_suite_without_scene_files_is_bad_input() {
    let dir = common::temp("suite", "empty");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("robot.toml"), "name = \"not a scene\"\n").unwrap();
    let o = prospect(&["suite", s(&dir)]);
    one_error_line(&o, &[&format!("no scene files under {}", dir.display())]);
    let missing = dir.join("nowhere");
    let o = prospect(&["suite", s(&missing)]);
    one_error_line(&o, &["nowhere", "no such file or directory"]);
    let _ = std::fs::remove_dir_all(&dir);
}
