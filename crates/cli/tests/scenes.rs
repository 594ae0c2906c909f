//! `prospect scenes generate`: writes loadable scenes, the same seed the
//! same bytes, and bad input exits 2 with one `error:` line.

// Tests may unwrap (clippy.toml): a panic here is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::path::PathBuf;
use std::process::Command;

use common::{one_error_line, prospect, s};

fn temp(name: &str) -> PathBuf {
    common::temp("scenes", name)
}

#[test]
fn generated_scenes_run_and_repeat_byte_for_byte() {
    let (a, b) = (temp("a"), temp("b"));
    let out = prospect(&[
        "scenes",
        "generate",
        "--count",
        "3",
        "--seed",
        "4",
        "--out",
        s(&a),
        "--json",
    ]);
    assert!(out.status.success(), "{out:?}");
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["scenes"].as_array().unwrap().len(), 3);
    for key in ["layout", "loader", "feasibility"] {
        assert!(report["rejected"][key].is_u64(), "{report}");
    }
    let out = prospect(&[
        "scenes",
        "generate",
        "--count",
        "3",
        "--seed",
        "4",
        "--out",
        s(&b),
    ]);
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("kitchen_002") && text.contains("rejected candidates"),
        "{text}"
    );
    for f in [
        "kitchen_000.toml",
        "kitchen_001.urdf",
        "kitchen_002.toml",
        "objects/plate.urdf",
    ] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
    // A generated scene is an ordinary scene file, from any working directory.
    let scene = a.join("kitchen_001.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_prospect"))
        .args(["run", "--scene", s(&scene), "--no-tree", "--json"])
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let run: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(!run["transports"].as_array().unwrap().is_empty(), "{run}");
    for d in [a, b] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let dir = temp("bad");
    one_error_line(
        &prospect(&["scenes", "generate", "--count", "0", "--out", s(&dir)]),
        &["--count 0"],
    );
    assert!(!dir.exists());
    let robot = dir.join("no-such-robot.toml");
    one_error_line(
        &prospect(&[
            "scenes",
            "generate",
            "--count",
            "2",
            "--out",
            s(&dir),
            "--robot",
            s(&robot),
        ]),
        &["no-such-robot.toml", "no such robot description file"],
    );
    let file = temp("file");
    std::fs::write(&file, "not a folder").unwrap();
    one_error_line(
        &prospect(&["scenes", "generate", "--count", "2", "--out", s(&file)]),
        &[s(&file), "not a folder"],
    );
    let below = file.join("sub");
    one_error_line(
        &prospect(&["scenes", "generate", "--count", "2", "--out", s(&below)]),
        &["sub", "cannot create the output folder"],
    );
    std::fs::remove_file(file).unwrap();
}
