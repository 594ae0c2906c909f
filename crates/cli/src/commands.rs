//! The subcommands.

use std::path::Path;
use std::sync::Arc;

use anyhow::{Context, Result, bail};
use prospect_fetch_deliver::cost::CostFunction;
use prospect_fetch_deliver::projected::ProjectRequest;
use prospect_fetch_deliver::scenario::{RunOptions, ScenarioRun, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};

use crate::args::{Cli, Command, CostArg, ProjectArgs, ProjectionArgs, RunArgs, SceneArgs};
use crate::output::{Table, f, print_json, progress_bar};

/// Runs the command of `cli`.
pub fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run(a) => run(a),
        Command::Project(a) => project(a),
        Command::Experiment(a) => crate::commands::experiment(a),
        Command::Bench(a) => crate::commands::bench(a),
        Command::Feasibility(a) => crate::feasibility::feasibility(a),
        Command::Robot(crate::args::RobotCommand::Check(a)) => crate::robot_check::robot_check(a),
        Command::Scenes(crate::args::ScenesCommand::Generate(a)) => crate::scenes::generate(a),
        Command::Tree(a) => crate::record::tree(a),
        Command::Query(a) => crate::record::query(a),
        Command::Report(a) => crate::report::report(a),
        Command::Suite(a) => crate::suite::suite(a),
    }
}

pub(crate) fn load_domain(args: &SceneArgs) -> Result<Arc<Domain>> {
    let scene = match &args.scene {
        Some(path) => Scene::load(path)?,
        None => prospect_fetch_deliver::builtin::breakfast()?,
    };
    Ok(Domain::new(scene)?)
}

pub(crate) fn settings_of(p: &ProjectionArgs) -> Result<ProjectionSettings> {
    let settings = ProjectionSettings {
        rollouts: p.rollouts as usize,
        max_rollouts: p.max_rollouts.max(p.rollouts) as usize,
        cost: cost_of(p.cost),
        reproject: p.reproject.map(|m| (m, 0.5)),
        pose_margin_m: p.pose_margin,
        deadline: p
            .deadline_ms
            .map(|ms| std::time::Duration::from_secs_f64(ms / 1e3)),
        pool: None,
    };
    Ok(match p.threads {
        Some(t) => settings.with_threads(t as usize)?,
        None => settings,
    })
}

pub(crate) fn cost_of(c: CostArg) -> CostFunction {
    match c {
        CostArg::Distance => CostFunction::Distance,
        CostArg::Failures => CostFunction::Failures,
    }
}

fn run(a: RunArgs) -> Result<()> {
    let domain = load_domain(&a.scene)?;
    let settings = a.project.then(|| settings_of(&a.projection)).transpose()?;
    let r = match &a.record {
        None => run_scenario(&domain, RunOptions::new(a.scene.seed).projecting(settings))?,
        Some(path) => {
            let open = crate::record::Open::create(path)?;
            let recorders = open.recording().scenario(None, &domain.scene.initial)?;
            let options = RunOptions::new(a.scene.seed)
                .projecting(settings)
                .recorded(recorders);
            let r = run_scenario(&domain, options)?;
            open.close()?;
            r
        }
    };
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
    // Projection from the belief a search would leave: the robot where the
    // scene puts it, the object where it truly is (projection-only runs have
    // no perception noise).
    let belief = scene.initial.fork();
    let (obj, target) = prospect_fetch_deliver::plans::projection_inputs(scene, &a.object)?;
    let settings = settings_of(&a.projection)?;
    let open = a
        .record
        .as_deref()
        .map(crate::record::Open::create)
        .transpose()?;
    let factory = open.as_ref().map(|o| {
        o.recording().environment(&belief);
        o.recording().rollouts(None)
    });
    let context = prospect_fetch_deliver::recording::ProjectionContext {
        index: 0,
        object: a.object.clone(),
        sim_start_s: 0.0,
    };
    let request = ProjectRequest {
        recording: factory.as_deref().map(|f| (f, &context)),
        ..ProjectRequest::new(&settings, a.scene.seed)
    };
    let record =
        prospect_fetch_deliver::projected::project(&domain, &belief, &obj, &target, request);
    if let Some(o) = open {
        o.close()?;
    }
    // Before anything is printed: bad input leaves stdout empty.
    if let Some(i) = a.tree
        && i >= record.rollouts.len()
    {
        bail!(
            "--tree {i}: there are only {} rollouts (0 .. {})",
            record.rollouts.len(),
            record.rollouts.len().saturating_sub(1)
        );
    }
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
        let (collision, reach) = prospect_fetch_deliver::projected::paper_counts(&r.failures);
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
            match &r.outcome {
                prospect_projection::RolloutOutcome::Failed { failure } => {
                    failure.class.name().to_owned()
                }
                outcome => outcome.to_string(),
            },
            p.map_or("-".into(), |p| p.arm.clone()),
            p.map_or("-".into(), |p| p.grasp.clone()),
            p.map_or("-".into(), |p| base(p.pick_base_pose())),
            p.map_or("-".into(), |p| base(p.place_base_pose())),
            collision.to_string(),
            reach.to_string(),
            r.failures.total.to_string(),
            r.cost.map_or("-".into(), |c| f(c, 2)),
            f(r.sim_time.as_secs_f64(), 1),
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
    if let Some(i) = a.tree {
        let r = record
            .rollouts
            .get(i)
            .with_context(|| format!("--tree {i}: there are {} rollouts", record.rollouts.len()))?;
        match &r.tree {
            Some(t) => println!("\nTask tree of rollout {i}:\n{}", t.to_text()),
            None => println!("\nrollout {i} has no task tree ({})", r.outcome),
        }
    }
    Ok(())
}

pub(crate) fn experiment(a: crate::args::ExperimentArgs) -> Result<()> {
    use prospect_fetch_deliver::experiment::{ExperimentConfig, run_experiment};
    let domain = load_domain(&a.scene)?;
    let config = ExperimentConfig {
        runs: a.runs as usize,
        seed: a.scene.seed,
        projection: ProjectionSettings {
            // The column "with projection" is the paper's policy; re-projection is the third way.
            reproject: None,
            ..settings_of(&a.projection)?
        },
        reprojection: a
            .with_reprojection
            .then(|| (a.projection.reproject.unwrap_or(0.02), 0.5)),
    };
    let ways = if config.reprojection.is_some() { 3 } else { 2 };
    let bar = progress_bar(
        ways * config.runs as u64,
        "runs",
        "experiment",
        a.scene.json,
    );
    // The recorded runs first: an interrupted experiment leaves them.
    if let Some(path) = &a.record {
        record_runs(&domain, &config, a.record_runs as usize, path)?;
    }
    let report = run_experiment(&domain, &config, &|| bar.inc(1))?;
    bar.finish_and_clear();
    if a.scene.json {
        let mut v = serde_json::to_value(&report)?;
        if let Some(o) = v.as_object_mut() {
            o.remove("first_without");
            o.remove("first_with");
        }
        return print_json(&v);
    }
    println!(
        "The breakfast experiment: {} runs without projection and {} with ({} rollouts per batch, cost {}), seed {}, {:.1} s wall\n",
        report.runs, report.runs, report.rollouts, report.cost, report.seed, report.wall_s
    );
    println!("== One scenario run without projection ==");
    print_run(&report.first_without);
    println!(
        "\n== Averages over {} runs without projection ==",
        report.runs
    );
    print_averages(&report.without_projection, report.runs);
    println!("\n== One scenario run with projection ==");
    print_run(&report.first_with);
    println!("\n== Averages over {} runs with projection ==", report.runs);
    print_averages(&report.with_projection, report.runs);
    let (w, p) = (&report.without_projection, &report.with_projection);
    let ci = |e: &prospect_introspect::Estimate, scale: f64, d: usize| {
        format!(
            "{} [{}, {}]",
            f(e.value * scale, d),
            f(e.ci_low * scale, d),
            f(e.ci_high * scale, d)
        )
    };
    println!(
        "\n== Figure 7: without vs with projection (95% intervals: Wilson for rates, bootstrap for means) =="
    );
    let mut t = Table::new(["", "without projection", "with projection", "ratio"]);
    t.row([
        "success rate [%]".to_string(),
        ci(&w.success_rate, 100.0, 1),
        ci(&p.success_rate, 100.0, 1),
        String::new(),
    ]);
    let ratio = |a: f64, b: f64| {
        if b > 0.0 {
            format!("{:.1}x fewer", a / b)
        } else if a > 0.0 {
            "none with".to_string()
        } else {
            "-".to_string()
        }
    };
    t.row([
        "failures per run".to_string(),
        ci(&w.failures_per_run, 1.0, 2),
        ci(&p.failures_per_run, 1.0, 2),
        ratio(w.failures_per_run.value, p.failures_per_run.value),
    ]);
    t.row([
        "  collision".to_string(),
        ci(&w.collision_failures_per_run, 1.0, 2),
        ci(&p.collision_failures_per_run, 1.0, 2),
        ratio(
            w.collision_failures_per_run.value,
            p.collision_failures_per_run.value,
        ),
    ]);
    t.row([
        "  reachability".to_string(),
        ci(&w.reachability_failures_per_run, 1.0, 2),
        ci(&p.reachability_failures_per_run, 1.0, 2),
        ratio(
            w.reachability_failures_per_run.value,
            p.reachability_failures_per_run.value,
        ),
    ]);
    t.row([
        "runtime per run [s]".to_string(),
        ci(&w.sim_runtime_per_run_s, 1.0, 1),
        ci(&p.sim_runtime_per_run_s, 1.0, 1),
        String::new(),
    ]);
    print!("{}", t.render());
    println!("(the paper: 91% vs 96% success, 55.45 vs 9.82 failures per run)");
    if let (Some(r), Some((metres, _))) =
        (&report.with_reprojection, report.reprojection_thresholds)
    {
        println!(
            "\n== Re-projection policy: re-project when re-perception moved the object > {metres} m =="
        );
        let mut t = Table::new([
            "",
            "paper's policy",
            "with re-projection",
            "ratio to without",
        ]);
        t.row([
            "success rate [%]".to_string(),
            ci(&p.success_rate, 100.0, 1),
            ci(&r.success_rate, 100.0, 1),
            String::new(),
        ]);
        t.row([
            "failures per run".to_string(),
            ci(&p.failures_per_run, 1.0, 2),
            ci(&r.failures_per_run, 1.0, 2),
            ratio(w.failures_per_run.value, r.failures_per_run.value),
        ]);
        t.row([
            "runtime per run [s]".to_string(),
            ci(&p.sim_runtime_per_run_s, 1.0, 1),
            ci(&r.sim_runtime_per_run_s, 1.0, 1),
            String::new(),
        ]);
        if let (Some(a), Some(b)) = (
            &p.projection_wall_ms_per_object,
            &r.projection_wall_ms_per_object,
        ) {
            t.row([
                "projection per object [ms]".to_string(),
                ci(a, 1.0, 1),
                ci(b, 1.0, 1),
                String::new(),
            ]);
        }
        print!("{}", t.render());
    }
    Ok(())
}

/// Records the first `n` runs of the experiment each way. Runs are
/// deterministic in their seed, so these are the experiment's own runs.
fn record_runs(
    domain: &Arc<Domain>,
    config: &prospect_fetch_deliver::experiment::ExperimentConfig,
    n: usize,
    path: &Path,
) -> Result<()> {
    let open = crate::record::Open::create(path)?;
    for i in 0..n.min(config.runs) {
        let seed = prospect_plan_core::derive_seed(config.seed, i as u64);
        for projects in [false, true] {
            let label = format!(
                "run_{i}_{}",
                if projects {
                    "with_projection"
                } else {
                    "without_projection"
                }
            );
            let recorders = open
                .recording()
                .scenario(Some(&label), &domain.scene.initial)?;
            let options = RunOptions::new(seed)
                .projecting(projects.then(|| config.projection.clone()))
                .recorded(recorders);
            run_scenario(domain, options)?;
        }
    }
    open.close()
}

fn print_averages(s: &prospect_fetch_deliver::experiment::Summary, runs: usize) {
    let objects: Vec<&String> = s.per_object.keys().collect();
    let mut header = vec!["object".to_string()];
    header.extend(objects.iter().map(|o| o.to_string()));
    header.extend(["total".to_string(), "per obj.".to_string()]);
    let mut t = Table::new(header);
    let n = objects.len().max(1) as f64;
    type Get = fn(&prospect_fetch_deliver::experiment::Summary) -> f64;
    let rows: [(&str, Get); 3] = [
        ("coll. fail.", |x| x.collision_failures_per_run.value),
        ("reach. fail.", |x| x.reachability_failures_per_run.value),
        ("total fail.", |x| x.failures_per_run.value),
    ];
    for (name, g) in rows {
        let mut row = vec![name.to_string()];
        row.extend(objects.iter().map(|o| f(g(&s.per_object[*o]), 2)));
        row.push(f(g(s), 2));
        row.push(f(g(s) / n, 2));
        t.row(row);
    }
    let mut row = vec!["success rate".to_string()];
    row.extend(
        objects
            .iter()
            .map(|o| format!("{:.1}%", 100.0 * s.per_object[*o].success_rate.value)),
    );
    row.push(format!("{:.1}%", 100.0 * s.success_rate.value));
    row.push(format!("{:.1}%", 100.0 * s.success_rate.value));
    t.row(row);
    if let Some(pw) = &s.projection_wall_ms_per_object {
        let mut row = vec!["proj. time [ms]".to_string()];
        row.extend(objects.iter().map(|o| {
            s.per_object[*o]
                .projection_wall_ms_per_object
                .as_ref()
                .map_or("-".into(), |e| f(e.value, 2))
        }));
        row.push(String::new());
        row.push(f(pw.value, 2));
        t.row(row);
    }
    print!("{}", t.render());
    let _ = runs;
}

pub(crate) fn bench(a: crate::args::BenchArgs) -> Result<()> {
    crate::bench::bench(a)
}
