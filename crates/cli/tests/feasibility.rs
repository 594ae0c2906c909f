//! `prospect feasibility [--scene F] [--json]`: the JSON a script reads, the
//! table a person reads, and bad input (exit 2, one `error:` line).

// Tests may unwrap (clippy.toml): a panic here is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::path::{Path, PathBuf};

use common::{one_error_line, prospect};

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

#[test]
fn json_has_one_entry_per_transport() {
    let out = prospect(&["feasibility", "--json"]);
    assert!(out.status.success(), "{out:?}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["scene"], "breakfast");
    assert_eq!(v["grid_step_m"], 0.05);
    assert_eq!(v["pose_margin_m"], 0.0);
    assert!((v["yaw_step_deg"].as_f64().unwrap() - 15.0).abs() < 1e-9);
    assert!(v["wall_ms"].as_f64().unwrap() >= 0.0);
    let transports = v["transports"].as_array().unwrap();
    let objects: Vec<&str> = transports
        .iter()
        .map(|t| t["object"].as_str().unwrap())
        .collect();
    assert_eq!(
        objects,
        ["milk", "cup", "breakfast_cereal", "bowl", "spoon"]
    );
    assert_eq!(v["feasible"], 5);
    for t in transports {
        assert_eq!(t["feasible"], true, "{t}");
        assert!(t["why"].is_null());
        let p = &t["first"];
        assert!(
            ["left", "right"].contains(&p["arm"].as_str().unwrap()),
            "{p}"
        );
        assert!(p["grasp"].is_string());
        for base in ["pick_base", "place_base"] {
            for k in ["x", "y", "yaw"] {
                assert!(p[base][k].is_f64(), "{base}.{k} in {p}");
            }
        }
        assert!(p["pick_torso"].is_f64() && p["place_torso"].is_f64());
        for stage in ["pick", "place"] {
            let c = &t[stage];
            for k in [
                "radius_m",
                "base_poses",
                "on_floor",
                "configurations",
                "in_reach",
                "collision_free",
                "solved",
            ] {
                assert!(c[k].is_number(), "{stage}.{k} in {c}");
            }
            assert!(c["solved"].as_u64().unwrap() >= 1);
        }
        assert!(t["wall_ms"].is_number());
    }
}

#[test]
fn the_table_names_every_transport() {
    let out = prospect(&["feasibility"]);
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("5 of 5 feasible"), "{text}");
    for s in ["milk", "spoon", "pick base (x, y, yaw)", "place base"] {
        assert!(text.contains(s), "{s:?} not in\n{text}");
    }
}

#[test]
fn an_unknown_scene_file_exits_2_with_one_line() {
    let missing = std::env::temp_dir().join("prospect-no-such-scene.toml");
    let out = prospect(&["feasibility", "--scene", missing.to_str().unwrap()]);
    one_error_line(&out, &["prospect-no-such-scene.toml"]);
    let out = prospect(&[
        "feasibility",
        "--json",
        "--scene",
        missing.to_str().unwrap(),
    ]);
    one_error_line(&out, &["prospect-no-such-scene.toml"]);
}

#[test]
fn a_directory_or_a_robot_file_is_not_a_scene() {
    let dir = assets().join("scenes");
    let out = prospect(&["feasibility", "--scene", dir.to_str().unwrap()]);
    one_error_line(&out, &["scenes"]);
    let robot = assets().join("robots/pr2/pr2.toml");
    let out = prospect(&["feasibility", "--scene", robot.to_str().unwrap()]);
    one_error_line(&out, &["pr2.toml"]);
}

#[test]
fn options_out_of_range_exit_2_naming_them() {
    let out = prospect(&["feasibility", "--grid-step", "0"]);
    one_error_line(&out, &["grid step"]);
    let out = prospect(&["feasibility", "--torso-step", "0.001"]);
    one_error_line(&out, &["torso step"]);
    // clap refuses what is not a number, with its usage hint after the line.
    let out = prospect(&["feasibility", "--yaw-step-deg", "0.5"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with("error: ") && err.contains("--yaw-step-deg"),
        "{err}"
    );
}
