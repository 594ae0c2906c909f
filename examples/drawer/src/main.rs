//! Opens the drawer of the built-in kitchen: projects, prints the rollouts
//! and the choice, then executes (`cargo run -p prospect-example-drawer`).

use std::process::ExitCode;

use prospect_designators::Designator;
use prospect_example_drawer::{DrawerRun, Kitchen, program};
use prospect_world::BasePose;

fn main() -> ExitCode {
    let seed = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let kitchen = match Kitchen::builtin() {
        Ok(k) => k,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let start = BasePose {
        x: -0.2,
        y: 0.3,
        yaw: 0.0,
    };
    let run = match DrawerRun::new(kitchen, start, seed) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let report = match program().perform(run, Designator::action("opening-projected")) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("authoring error: {e}");
            return ExitCode::FAILURE;
        }
    };
    for record in &report.state.projections {
        for r in &record.rollouts {
            let params = r
                .parameters
                .as_ref()
                .map(|p| {
                    let b = p.base_pose();
                    format!("base ({:.2}, {:.2}, {:.2}) arm {}", b.x, b.y, b.yaw, p.arm)
                })
                .unwrap_or_default();
            let cost = r.cost.map(|c| format!("cost {c:.2}")).unwrap_or_default();
            let failures: Vec<String> = r
                .failures
                .by_class
                .iter()
                .map(|(class, n)| format!("{n} {class}"))
                .collect();
            println!(
                "rollout {}: {:.1} s, {}: {params}  {cost}  [failures: {}]",
                r.index,
                r.sim_time.as_secs_f64(),
                r.outcome,
                failures.join(", "),
            );
        }
        println!("chosen: {:?} ({:.1} ms)", record.chosen, record.wall_ms);
    }
    match &report.outcome {
        Ok(_) => println!(
            "executed: the drawer is open ({:.1} s)",
            report.end.sim.as_secs_f64()
        ),
        Err(f) => println!("executed: failed: {f}"),
    }
    println!("{}", report.tree);
    if report.outcome.is_ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
