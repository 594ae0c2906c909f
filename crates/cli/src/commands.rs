//! The subcommands.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result, bail};
use prospect_fetch_deliver::cost::CostFunction;
use prospect_fetch_deliver::scenario::{ScenarioRun, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};
use serde_json::json;

use crate::args::{Cli, Command, CostArg, ProjectArgs, RunArgs, SceneArgs};
use crate::output::{Table, f, print_json};

/// Runs the command of `cli`.
pub fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run(a) => run(a),
        Command::Project(a) => project(a),
        Command::Experiment(a) => crate::commands::experiment(a),
        Command::Bench(a) => crate::commands::bench(a),
        Command::Robot(c) => crate::commands::robot(c),
    }
}

fn builtin_scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/breakfast.toml")
}

pub(crate) fn load_domain(args: &SceneArgs) -> Result<Arc<Domain>> {
    let path = args.scene.clone().unwrap_or_else(builtin_scene);
    let scene = Scene::load(&path)?;
    Ok(Domain::new(scene)?)
}

pub(crate) fn cost_of(c: CostArg) -> CostFunction {
    match c {
        CostArg::Distance => CostFunction::Distance,
        CostArg::Failures => CostFunction::Failures,
    }
}

fn run(a: RunArgs) -> Result<()> {
    let domain = load_domain(&a.scene)?;
    let settings = a.projection.then(|| ProjectionSettings {
        rollouts: a.rollouts as usize,
        cost: cost_of(a.cost),
        reproject: None,
    });
    let r = run_scenario(&domain, a.scene.seed, settings)?;
    if a.scene.json {
        let mut v = serde_json::to_value(&r)?;
        if !a.no_tree {
            v["task_tree"] = serde_json::to_value(r.tree.nodes())?;
        }
        return print_json(&v);
    }
    print_run(&r);
    if !a.no_tree {
        println!("\n{}", r.tree.to_text());
    }
    Ok(())
}

fn print_run(r: &ScenarioRun) {
    let title = if r.projection {
        "with projection"
    } else {
        "without projection"
    };
    println!(
        "One scenario run {title} (seed {}): {:.1} s simulated, {:.1} ms wall\n",
        r.seed, r.sim_time_s, r.wall_ms
    );
    let mut header = vec!["object".to_string()];
    header.extend(r.transports.iter().map(|t| t.object.clone()));
    header.push("total".into());
    let mut t = Table::new(header);
    let total = |g: &dyn Fn(&prospect_fetch_deliver::scenario::TransportResult) -> f64| {
        r.transports.iter().map(g).sum::<f64>()
    };
    if r.projection {
        let mut row = vec!["proj. time [ms]".to_string()];
        row.extend(r.transports.iter().map(|x| {
            x.projection
                .as_ref()
                .map_or("-".into(), |p| f(p.wall_ms, 2))
        }));
        row.push(String::new());
        t.row(row);
        let mut row = vec!["proj. success".to_string()];
        row.extend(r.transports.iter().map(|x| {
            x.projection.as_ref().map_or("-".into(), |p| {
                format!("{} of {}", p.successful_rollouts, p.rollouts)
            })
        }));
        row.push(String::new());
        t.row(row);
    }
    let mut row = vec!["runtime [s]".to_string()];
    row.extend(r.transports.iter().map(|x| f(x.sim_time_s, 1)));
    row.push(f(total(&|x| x.sim_time_s), 1));
    t.row(row);
    let mut row = vec!["arm used".to_string()];
    row.extend(
        r.transports
            .iter()
            .map(|x| x.arm.clone().unwrap_or("-".into())),
    );
    row.push(String::new());
    t.row(row);
    let mut row = vec!["grasp used".to_string()];
    row.extend(
        r.transports
            .iter()
            .map(|x| x.grasp.clone().unwrap_or("-".into())),
    );
    row.push(String::new());
    t.row(row);
    let mut row = vec!["success".to_string()];
    row.extend(r.transports.iter().map(|x| {
        if x.success {
            "yes".to_string()
        } else {
            "no".to_string()
        }
    }));
    row.push(format!(
        "{} of {}",
        r.transports.iter().filter(|x| x.success).count(),
        r.transports.len()
    ));
    t.row(row);
    for (name, g) in [
        (
            "coll. fail.",
            &(|x: &prospect_fetch_deliver::scenario::TransportResult| x.collision_failures as f64)
                as &dyn Fn(&_) -> f64,
        ),
        (
            "reach. fail.",
            &|x: &prospect_fetch_deliver::scenario::TransportResult| x.reachability_failures as f64,
        ),
        (
            "sum failures",
            &|x: &prospect_fetch_deliver::scenario::TransportResult| {
                (x.collision_failures + x.reachability_failures) as f64
            },
        ),
    ] {
        let mut row = vec![name.to_string()];
        row.extend(r.transports.iter().map(|x| f(g(x), 0)));
        row.push(f(total(g), 0));
        t.row(row);
    }
    print!("{}", t.render());
    for x in r.transports.iter().filter(|x| !x.success) {
        println!(
            "{}: failed with {}",
            x.object,
            x.failure.as_deref().unwrap_or("?")
        );
    }
}

fn project(a: ProjectArgs) -> Result<()> {
    let domain = load_domain(&a.scene)?;
    let scene = &domain.scene;
    let transport = scene.transport(&a.object)?;
    let object = scene.object(&a.object)?;
    if a.rollouts == 0 {
        bail!("--rollouts must be at least 1");
    }
    // Projection from the belief a search would leave: the robot where the
    // scene puts it, the object where it truly is (projection-only runs have
    // no perception noise).
    let belief = scene.initial.fork();
    let d = prospect_fetch_deliver::plans::transport_designator(transport, &object.object_type);
    let obj = d
        .get_designator("object")
        .context("transport designator has no object")?;
    let pose = prospect_fetch_deliver::pose::to_desig(&scene.initial.object_pose(&a.object)?);
    let obj = obj.clone().with("pose", pose);
    let target = d
        .get_designator("target")
        .context("transport designator has no target")?;
    let settings = ProjectionSettings {
        rollouts: a.rollouts as usize,
        cost: cost_of(a.cost),
        reproject: None,
    };
    let record = prospect_fetch_deliver::projected::project(
        &domain,
        &belief,
        &obj,
        target,
        &settings,
        a.scene.seed,
    );
    if a.scene.json {
        return print_json(&serde_json::to_value(&record)?);
    }
    println!(
        "Projection of fetching and delivering {} ({} rollouts, cost {}): {:.2} ms wall\n",
        a.object,
        record.rollouts.len(),
        record.cost_function,
        record.wall_ms
    );
    let mut t = Table::new([
        "rollout",
        "outcome",
        "arm",
        "grasp",
        "pick base (x y yaw)",
        "place base (x y yaw)",
        "coll.",
        "reach.",
        "failures",
        "cost",
        "sim [s]",
        "wall [ms]",
    ]);
    for r in &record.rollouts {
        let p = r.parameters.as_ref();
        let base = |b: prospect_world::BasePose| format!("{:.2} {:.2} {:.2}", b.x, b.y, b.yaw);
        t.row([
            format!(
                "{}{}",
                r.index,
                if record.chosen == Some(r.index) {
                    " *"
                } else {
                    ""
                }
            ),
            if r.success {
                "succeeded".into()
            } else {
                r.outcome.clone().unwrap_or_default()
            },
            p.map_or("-".into(), |p| p.arm.clone()),
            p.map_or("-".into(), |p| p.grasp.clone()),
            p.map_or("-".into(), |p| base(p.pick_base_pose())),
            p.map_or("-".into(), |p| base(p.place_base_pose())),
            r.collision_failures.to_string(),
            r.reachability_failures.to_string(),
            r.failures.to_string(),
            r.cost.map_or("-".into(), |c| f(c, 2)),
            f(r.sim_time_s, 1),
            f(r.wall_ms, 3),
        ]);
    }
    print!("{}", t.render());
    match record.chosen_parameters() {
        Some(p) => println!(
            "\nchosen: rollout {} — {} arm, {} grasp",
            record.chosen.unwrap_or(0),
            p.arm,
            p.grasp
        ),
        None => println!(
            "\nno rollout succeeded: execution would fall back to the plan's own failure handling"
        ),
    }
    let _ = json!({});
    Ok(())
}

pub(crate) fn experiment(_a: crate::args::ExperimentArgs) -> Result<()> {
    bail!("experiment: not built yet")
}

pub(crate) fn bench(_a: crate::args::BenchArgs) -> Result<()> {
    bail!("bench: not built yet")
}

pub(crate) fn robot(_c: crate::args::RobotCommand) -> Result<()> {
    bail!("robot check: not built yet")
}
