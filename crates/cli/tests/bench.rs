//! `prospect bench`: the JSON has every headline figure, each a finite
//! number in its range, and the same outcomes on one thread and on all
//! cores. Tiny
//! settings: this checks what the bench reports, not how fast anything is
//! (speed is for `cargo bench` and `prospect bench` themselves).

// Tests may unwrap (clippy.toml): a panic here is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

use serde_json::Value;

const TINY: [&str; 7] = [
    "--projections",
    "1",
    "--warmups",
    "1",
    "--targets",
    "10",
    "--json",
];

#[test]
fn bench_json_has_every_figure_in_range() {
    let out = Command::new(env!("CARGO_BIN_EXE_prospect"))
        .arg("bench")
        .args(TINY)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let number = |k: &str| {
        v.get(k)
            .and_then(Value::as_f64)
            .unwrap_or_else(|| panic!("{k} is missing or not a number"))
    };
    for k in [
        "rollout_median_ms",
        "projected_task_tree_4_single_thread_ms",
        "projected_task_tree_4_wall_ms",
        "fk_tool_us",
        "ik_median_us",
        "collision_us",
        "fork_us",
    ] {
        let x = number(k);
        assert!(x.is_finite() && x > 0.0, "{k} = {x}");
    }
    // The efficiency: a speed-up over the cores used, so above 0 and (bar
    // noise and warm caches) not far above 1; a figure, without a goal.
    let e = number("parallel_efficiency");
    assert!(
        e.is_finite() && e > 0.0 && e < 2.0,
        "parallel_efficiency = {e}"
    );
    assert!(v["targets"].get("parallel_efficiency").is_none());
    let per_object = v["projected_task_tree_4_single_thread_ms_per_object"]
        .as_object()
        .unwrap();
    let mut names: Vec<&str> = per_object.keys().map(String::as_str).collect();
    names.sort_unstable();
    assert_eq!(names, ["bowl", "breakfast_cereal", "cup", "milk", "spoon"]);
    for (name, ms) in per_object {
        let ms = ms.as_f64().unwrap();
        assert!(ms.is_finite() && ms > 0.0, "{name}: {ms}");
    }
    assert_eq!(v["parallel_same_outcomes"], Value::Bool(true));
    for removed in [
        "parallel_efficiency_attempts_ahead_off",
        "parallel_efficiency_hindsight_order",
        "parallel_efficiency_cold_pool",
    ] {
        assert!(v.get(removed).is_none(), "{removed} is still reported");
    }
}

#[test]
fn bench_table_names_the_new_figures() {
    let args: Vec<&str> = TINY.iter().copied().filter(|a| *a != "--json").collect();
    let out = Command::new(env!("CARGO_BIN_EXE_prospect"))
        .arg("bench")
        .args(args)
        .output()
        .unwrap();
    assert!(out.status.success());
    let table = String::from_utf8_lossy(&out.stdout);
    for row in [
        "parallel_efficiency",
        "projected_task_tree_4_single_thread_ms",
        "rollout_median_ms",
    ] {
        assert!(table.contains(row), "no {row} row in\n{table}");
    }
}
