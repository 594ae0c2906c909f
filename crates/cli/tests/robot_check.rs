//! `prospect robot check FILE` (docs/adding-a-robot.md): the built-in PR2
//! passes, bad files exit 2 with one `error:` line, and the robots of the
//! installed example-robot-data (TIAGo, Panda) pass when
//! `PROSPECT_EXAMPLE_ROBOT_DATA` says where it is (a failure when
//! `PROSPECT_REQUIRE_REFERENCES=1` and it does not).

// Tests may unwrap (clippy.toml): a panic here is a failed test. The
// fixtures outside `#[test]` functions are test code too.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

fn prospect(args: &[&str], envs: &[(&str, Option<&str>)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_prospect"));
    c.args(args);
    for (k, v) in envs {
        match v {
            Some(v) => c.env(k, v),
            None => c.env_remove(k),
        };
    }
    c.output().expect("run prospect")
}

fn json_of(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "not JSON ({e}): {}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

fn one_error_line(out: &Output, expected: &[&str]) {
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    for e in expected {
        assert!(lines[0].contains(e), "{e:?} not in {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn the_pr2_description_checks_out() {
    let file = assets().join("robots/pr2/pr2.toml");
    let out = prospect(&["robot", "check", file.to_str().unwrap(), "--json"], &[]);
    assert!(out.status.success(), "{out:?}");
    let r = json_of(&out);
    assert_eq!(r["name"], "pr2");
    assert_eq!(r["arms"].as_array().unwrap().len(), 2);
    assert_eq!(r["arms"][0]["joints"].as_array().unwrap().len(), 7);
    assert_eq!(r["base"]["link"], "base_footprint");
    assert!(r["self_collision_pairs"].as_u64().unwrap() > 0);
    assert_eq!(r["park_collisions"].as_array().unwrap().len(), 0);
    assert!(r["shapes"].as_array().unwrap().len() > 10);
    // The hand derived grasps are for: the 9 cm gripper, its fingers and
    // palm a few centimetres below the tool frame.
    assert_eq!(r["hand"]["max_opening_m"], 0.09);
    let below = r["hand"]["reach_below_m"].as_f64().unwrap();
    assert!(below > 0.01 && below < 0.05, "{below}");
    // The table for people names the same things.
    let out = prospect(&["robot", "check", file.to_str().unwrap()], &[]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for s in [
        "torso_lift_link -> r_gripper_tool_frame",
        "r_elbow_flex_joint",
        "self-collision:",
    ] {
        assert!(text.contains(s), "{s:?} not in\n{text}");
    }
}

#[test]
fn bad_files_exit_2_with_one_line() {
    let dir = std::env::temp_dir().join(format!("prospect-robot-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("nothing.toml");
    let out = prospect(&["robot", "check", missing.to_str().unwrap()], &[]);
    one_error_line(&out, &["nothing.toml", "cannot read"]);
    let out = prospect(&["robot", "check", dir.to_str().unwrap()], &[]);
    one_error_line(&out, &["is a directory"]);
    // An unset variable in the URDF path names the variable.
    let file = dir.join("r.toml");
    std::fs::write(
        &file,
        "name = \"r\"\nurdf = \"${PROSPECT_TEST_UNSET_VARIABLE}/r.urdf\"\n",
    )
    .unwrap();
    let out = prospect(
        &["robot", "check", file.to_str().unwrap()],
        &[("PROSPECT_TEST_UNSET_VARIABLE", None)],
    );
    one_error_line(
        &out,
        &["r.toml", "urdf", "PROSPECT_TEST_UNSET_VARIABLE is not set"],
    );
    // A park value outside its joint's limits is a problem: reported, exit 2.
    let pr2 = std::fs::read_to_string(assets().join("robots/pr2/pr2.toml")).unwrap();
    let bad = pr2
        .replace(
            "urdf = \"pr2.urdf\"",
            &format!(
                "urdf = \"{}\"",
                assets().join("robots/pr2/pr2.urdf").display()
            ),
        )
        .replacen("park = [-1.712,", "park = [-9.0,", 1);
    let file = dir.join("pr2.toml");
    std::fs::write(&file, bad).unwrap();
    let out = prospect(&["robot", "check", file.to_str().unwrap()], &[]);
    one_error_line(&out, &["park value -9 of r_shoulder_pan_joint is outside"]);
    // So is a carry value outside its joint's limits.
    let carrying = std::fs::read_to_string(&file)
        .unwrap()
        .replacen("park = [-9.0,", "park = [-1.712,", 1)
        .replacen(
            "park = [-1.712,",
            "carry = [-9.0, -0.256, -1.463, -2.12, 1.766, -0.07, 0.0]\npark = [-1.712,",
            1,
        );
    std::fs::write(&file, carrying).unwrap();
    let out = prospect(&["robot", "check", file.to_str().unwrap()], &[]);
    std::fs::remove_dir_all(&dir).unwrap();
    one_error_line(&out, &["carry value -9 of r_shoulder_pan_joint is outside"]);
}

/// The installed example-robot-data, if known (see the module doc).
fn share() -> Option<String> {
    match std::env::var("PROSPECT_EXAMPLE_ROBOT_DATA") {
        Ok(s) if !s.is_empty() => Some(s),
        _ => {
            assert!(
                std::env::var("PROSPECT_REQUIRE_REFERENCES").as_deref() != Ok("1"),
                "PROSPECT_EXAMPLE_ROBOT_DATA is not set and PROSPECT_REQUIRE_REFERENCES=1"
            );
            eprintln!(
                "skipped: PROSPECT_EXAMPLE_ROBOT_DATA is not set (TIAGo and Panda need example-robot-data)"
            );
            None
        }
    }
}

#[test]
fn tiago_and_panda_check_out_from_the_installed_package() {
    if share().is_none() {
        return;
    }
    for (robot, arms, tool, mobile) in [
        ("tiago", 1, "hand_grasp_tool", true),
        ("panda", 1, "panda_grasp_tool", false),
    ] {
        let file = assets().join(format!("robots/{robot}/{robot}.toml"));
        let out = prospect(&["robot", "check", file.to_str().unwrap(), "--json"], &[]);
        assert!(out.status.success(), "{robot}: {out:?}");
        let r = json_of(&out);
        assert_eq!(r["arms"].as_array().unwrap().len(), arms, "{robot}");
        assert_eq!(r["arms"][0]["tool_frame"], tool, "{robot}");
        assert_eq!(
            r["arms"][0]["joints"].as_array().unwrap().len(),
            7,
            "{robot}"
        );
        assert_eq!(r["base"].is_null(), !mobile, "{robot}");
        assert!(r["camera"]["frame"].is_string(), "{robot}");
        assert_eq!(r["park_collisions"].as_array().unwrap().len(), 0, "{robot}");
        assert!(r["problems"].as_array().unwrap().is_empty(), "{robot}: {r}");
        assert!(
            r["urdf"].as_str().unwrap().contains("example-robot-data"),
            "{robot}"
        );
        eprintln!(
            "{robot}: {} links, {} with shapes, {} self-collision pairs checked",
            r["links"], r["links_with_shapes"], r["self_collision_pairs"]
        );
    }
    // Without the variable, the description says what is missing.
    let file = assets().join("robots/tiago/tiago.toml");
    let out = prospect(
        &["robot", "check", file.to_str().unwrap()],
        &[("PROSPECT_EXAMPLE_ROBOT_DATA", None)],
    );
    one_error_line(
        &out,
        &["tiago.toml", "PROSPECT_EXAMPLE_ROBOT_DATA is not set"],
    );
}
