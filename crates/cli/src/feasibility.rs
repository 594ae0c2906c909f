//! `prospect feasibility [--scene F] [--json]`: the feasibility oracle of
//! `prospect_suite::feasibility` on every transport of a scene: a
//! table (or JSON) of which transports can be done at all, the first
//! feasible parameters, how much was checked and how long it took.

use anyhow::Result;
use prospect_suite::feasibility::{Base, FeasibilityOptions, FeasibilityReport, check_each};

use crate::args::FeasibilityArgs;
use crate::output::{Table, f, print_json, progress_bar};

/// Runs `prospect feasibility`.
pub fn feasibility(a: FeasibilityArgs) -> Result<()> {
    let domain = crate::commands::load_domain(&crate::args::SceneArgs {
        scene: a.scene.clone(),
        seed: 1,
        json: a.json,
    })?;
    let options = FeasibilityOptions {
        grid_step_m: a.grid_step,
        yaw_step_rad: a.yaw_step_deg.to_radians(),
        torso_step_m: a.torso_step,
        pose_margin_m: a.pose_margin,
    };
    options.validate()?;
    let transports = domain.scene.transports.len() as u64;
    let bar = progress_bar(transports, "transports", "feasibility", a.json);
    let report = check_each(&domain, &options, |_, t| {
        bar.set_message(t.object.clone());
        bar.inc(1);
    });
    bar.finish_and_clear();
    let report = report?;
    if a.json {
        return print_json(&serde_json::to_value(&report)?);
    }
    print_report(&report);
    Ok(())
}

fn base(b: &Base) -> String {
    format!(
        "({}, {}, {}°)",
        f(b.x, 2),
        f(b.y, 2),
        f(b.yaw.to_degrees(), 0)
    )
}

fn torso(t: Option<f64>) -> String {
    t.map_or("-".into(), |t| f(t, 3))
}

fn print_report(r: &FeasibilityReport) {
    println!(
        "Feasibility of the transports of \"{}\" ({}): {} of {} feasible, {} ms",
        r.scene,
        r.file,
        r.feasible,
        r.transports.len(),
        f(r.wall_ms, 0)
    );
    println!(
        "grid: {} m, {}° headings, torso step {}, pose margin {} m\n",
        r.grid_step_m,
        f(r.yaw_step_deg, 1),
        r.torso_step_m
            .map_or("- (no torso)".into(), |t| format!("{t} m")),
        r.pose_margin_m
    );
    let mut t = Table::new([
        "object",
        "feasible",
        "arm",
        "grasp",
        "pick base (x, y, yaw)",
        "torso",
        "place base (x, y, yaw)",
        "torso",
        "pick: bases / solved",
        "place: bases / solved",
        "ms",
    ]);
    for x in &r.transports {
        let counts = |c: &prospect_suite::feasibility::StageCounts| {
            format!("{} / {}", c.base_poses, c.solved)
        };
        let (arm, grasp, pb, pt, qb, qt) = match &x.first {
            Some(p) => (
                p.arm.clone(),
                p.grasp.to_string(),
                base(&p.pick_base),
                torso(p.pick_torso),
                base(&p.place_base),
                torso(p.place_torso),
            ),
            None => Default::default(),
        };
        t.row([
            x.object.clone(),
            if x.feasible { "yes" } else { "no" }.to_string(),
            arm,
            grasp,
            pb,
            pt,
            qb,
            qt,
            counts(&x.pick),
            counts(&x.place),
            f(x.wall_ms, 0),
        ]);
    }
    print!("{}", t.render());
    for x in r.transports.iter().filter(|x| !x.feasible) {
        println!(
            "\n{}: infeasible: {}",
            x.object,
            x.why.as_deref().unwrap_or("")
        );
    }
}
