//! `prospect bench`: prospect's speed figures, measured in one run on its own
//! PR2 and breakfast scene, each a median of repeated measurements.
//!
//! - IK, FK and Jacobian of the PR2's right arm on seeded random reachable
//!   targets (the tool pose of a random configuration within the limits),
//!   each solve seeded with the arm's park pose;
//! - the collision check of the robot (FK of every link that has shapes
//!   included) against the 12-box kitchen, and against the whole breakfast
//!   scene (kitchen, five objects, itself);
//! - a fork of the breakfast world;
//! - transport rollouts (fetch and deliver of one object, with their
//!   retries) on one thread;
//! - the projection of 4 rollouts on one thread (`with_threads(1)`, median
//!   per object and overall) and on rayon's global pool, and the parallel
//!   efficiency `T₁ / (p · Tₚ)` of the very same projection (same seeds,
//!   same outcomes), `p` the cores used;
//! - scenario runs without and with projection.
//!
//! The throughput of whole experiments is the experiment command's: it runs
//! its runs in parallel on rayon, so `time RAYON_NUM_THREADS=1 prospect
//! experiment --runs 300 --json` against the same with 2 gives the runs per
//! second on one and on two cores.
//!
//! The headline figures have goals (the table's `target` and `met` columns,
//! `--json`'s `targets`); a goal missed is reported, never an error
//! (docs/decisions/0004).

use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, Result};
use prospect_fetch_deliver::projected::{ProjectRequest, ProjectionRecord, project};
use prospect_fetch_deliver::scenario::{RunOptions, run_scenario};
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};
use prospect_ik::IkConfig;
use prospect_world::{CollisionQuery, StaticWorld, World, bench as wb, loader};
use serde_json::{Map, Value, json};

use crate::args::BenchArgs;
use crate::output::{Table, f, print_json};

/// The median of `v` (0 when empty).
fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn load_average() -> Option<[f64; 3]> {
    let s = std::fs::read_to_string("/proc/loadavg").ok()?;
    let mut it = s.split_whitespace().map(str::parse::<f64>);
    Some([it.next()?.ok()?, it.next()?.ok()?, it.next()?.ok()?])
}

fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, m)| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string())
}

/// The variables of both arms and the torso: what the collision benches
/// vary (the rest keeps the robot's defaults).
fn arm_variables(robot: &prospect_world::Robot) -> Vec<usize> {
    let mut v: Vec<usize> = robot
        .arms()
        .iter()
        .flat_map(|a| a.chain.tree_variables().to_vec())
        .collect();
    if let Some(t) = &robot.description().torso {
        v.extend(robot.variable(&t.joint).ok());
    }
    v
}

/// The projection inputs of one transport of the scene, as `prospect
/// project` builds them: the belief is the scene's initial state, the
/// object where it is.
struct Transport {
    object: prospect_designators::Designator,
    target: prospect_designators::Designator,
}

fn transports(domain: &Domain) -> Result<Vec<(String, Transport)>> {
    let scene = &domain.scene;
    let mut out = Vec::new();
    for t in &scene.transports {
        let (object, target) = prospect_fetch_deliver::plans::projection_inputs(scene, &t.object)?;
        out.push((t.object.clone(), Transport { object, target }));
    }
    Ok(out)
}

/// The projection settings of the bench: one batch of `rollouts`.
fn settings(rollouts: usize) -> ProjectionSettings {
    ProjectionSettings {
        rollouts,
        max_rollouts: rollouts,
        ..ProjectionSettings::default()
    }
}

/// What a projection's rollouts did, without the times.
fn outcomes(r: &ProjectionRecord) -> Vec<(String, Option<f64>, usize)> {
    r.rollouts
        .iter()
        .map(|x| (x.outcome.to_string(), x.cost, x.failures.total))
        .collect()
}

/// The IK figures: per-target medians of three solves.
struct IkFigures {
    count: usize,
    success_rate: f64,
    median_us: f64,
    mean_us: f64,
    p99_us: f64,
    max_us: f64,
    mean_iterations: f64,
    mean_restarts: f64,
}

/// Kinematics: IK, FK and the Jacobian of the PR2's right arm.
fn kinematics_figures(
    a: &BenchArgs,
    robot: &prospect_world::Robot,
) -> Result<(IkFigures, f64, f64)> {
    // ---- IK, FK, Jacobian: the PR2's right arm ----
    let arm = robot
        .arm("right")
        .context("the PR2 description has no arm \"right\"")?;
    let chain = arm.chain.clone();
    let park = arm.description.park.clone();
    let targets = prospect_ik::bench::random_targets(&chain, a.targets as usize, a.seed);
    let config = IkConfig::default();
    // A warm-up pass, then each target solved three times: its time is the
    // median of the three (a preempted solve does not count), its success
    // that of the first.
    prospect_ik::bench::ik_suite(&chain, &targets[..targets.len().min(100)], &park, &config)?;
    let mut ik_times = Vec::with_capacity(targets.len());
    let (mut ik_ok, mut ik_iterations, mut ik_restarts) = (0usize, 0.0, 0.0);
    for t in targets.chunks(1) {
        let runs = (0..3)
            .map(|_| prospect_ik::bench::ik_suite(&chain, t, &park, &config))
            .collect::<Result<Vec<_>, _>>()?;
        ik_ok += runs.first().map_or(0, |r| r.successes);
        ik_iterations += runs.first().map_or(0.0, |r| r.mean_iterations);
        ik_restarts += runs.first().map_or(0.0, |r| r.mean_restarts);
        ik_times.push(median(runs.iter().map(|r| r.median_us).collect()));
    }
    ik_times.sort_by(f64::total_cmp);
    let n_ik = ik_times.len().max(1) as f64;
    let ik = IkFigures {
        count: ik_times.len(),
        success_rate: ik_ok as f64 / n_ik,
        median_us: median(ik_times.clone()),
        mean_us: ik_times.iter().sum::<f64>() / n_ik,
        p99_us: ik_times
            .get(((0.99 * n_ik).ceil() as usize).clamp(1, ik_times.len().max(1)) - 1)
            .copied()
            .unwrap_or(0.0),
        max_us: ik_times.last().copied().unwrap_or(0.0),
        mean_iterations: ik_iterations / n_ik,
        mean_restarts: ik_restarts / n_ik,
    };
    // Many short passes over the configurations; the median pass.
    let configs: Vec<Vec<f64>> = targets.iter().take(1000).map(|t| t.q.clone()).collect();
    let fk_tool_us = median(
        (0..101)
            .map(|_| prospect_ik::bench::fk_us(&chain, &configs, 1))
            .collect(),
    );
    let jacobian_us = median(
        (0..101)
            .map(|_| prospect_ik::bench::jacobian_us(&chain, &configs, 1))
            .collect::<Result<_, _>>()?,
    );

    Ok((ik, fk_tool_us, jacobian_us))
}

/// The collision figures and the fork.
struct CollisionFigures {
    kitchen: wb::Timing,
    kitchen_hits: f64,
    scene: wb::Timing,
    scene_hits: f64,
    fork: wb::Timing,
}

/// Collision checks against the 12-box kitchen and the breakfast scene, and
/// a fork of the breakfast world.
fn collision_figures(
    a: &BenchArgs,
    assets: &std::path::Path,
    robot: prospect_world::Robot,
    breakfast: &World,
) -> Result<CollisionFigures> {
    // ---- Collision: robot vs the 12-box kitchen ----
    let env = loader::load_environment(&assets.join("kitchen/boxes12.urdf"), &Default::default())?;
    let boxes = World::new(Arc::new(StaticWorld::new(robot, env, vec![])?));
    let vary = arm_variables(boxes.statics().robot());
    let qs = wb::random_configurations(boxes.statics().robot(), 1000, a.seed, &vary);
    let (collision, collision_hits) =
        wb::time_collision(&boxes, &qs, &CollisionQuery::robot_environment(), 20)?;

    // ---- The breakfast scene: full check, fork ----
    let vary = arm_variables(breakfast.statics().robot());
    let qs = wb::random_configurations(breakfast.statics().robot(), 1000, a.seed, &vary);
    let (scene_check, scene_hits) =
        wb::time_collision(breakfast, &qs, &CollisionQuery::robot(), 20)?;
    let fork = wb::time_fork(breakfast, 200, 1000);

    Ok(CollisionFigures {
        kitchen: collision,
        kitchen_hits: collision_hits,
        scene: scene_check,
        scene_hits,
        fork,
    })
}

/// The projection figures of every breakfast object.
struct ProjectionFigures {
    /// Every rollout's wall time on one thread.
    rollout_ms: Vec<f64>,
    /// Per object: its rollouts' wall times on one thread.
    rollout_ms_per_object: Vec<(String, Vec<f64>)>,
    /// Per object: the projections' wall times on one thread.
    single_ms_per_object: Vec<(String, Vec<f64>)>,
    /// Every projection's wall time on the pool.
    parallel_ms: Vec<f64>,
    /// Every projection's parallel efficiency.
    efficiency: Vec<f64>,
    successes: usize,
    cores_used: usize,
    same_outcomes: bool,
}

/// Projections of 4 rollouts of each breakfast object, `--projections`
/// seeds each, timed on one thread and on the pool after `--warmups`
/// untimed runs of each way.
fn projection_figures(a: &BenchArgs, domain: &Arc<Domain>) -> Result<ProjectionFigures> {
    let breakfast = &domain.scene.initial;
    let four = settings(4);
    let alone = settings(4).with_threads(1)?;
    let mut out = ProjectionFigures {
        rollout_ms: Vec::new(),
        rollout_ms_per_object: Vec::new(),
        single_ms_per_object: Vec::new(),
        parallel_ms: Vec::new(),
        efficiency: Vec::new(),
        successes: 0,
        cores_used: rayon::current_num_threads().clamp(1, 4),
        same_outcomes: true,
    };
    for (name, t) in transports(domain)? {
        let (mut rollouts, mut singles) = (Vec::new(), Vec::new());
        for k in 0..u64::from(a.projections) {
            let seed = a.seed.wrapping_mul(1_000).wrapping_add(k);
            let run = |s: &ProjectionSettings| {
                for _ in 0..a.warmups {
                    project(
                        domain,
                        breakfast,
                        &t.object,
                        &t.target,
                        ProjectRequest::new(s, seed),
                    );
                }
                project(
                    domain,
                    breakfast,
                    &t.object,
                    &t.target,
                    ProjectRequest::new(s, seed),
                )
            };
            let single = run(&alone);
            let parallel = run(&four);
            out.same_outcomes &= outcomes(&single) == outcomes(&parallel);
            out.successes += single.succeeded();
            rollouts.extend(single.rollouts.iter().map(|r| r.wall_ms));
            singles.push(single.wall_ms);
            out.parallel_ms.push(parallel.wall_ms);
            out.efficiency
                .push(single.wall_ms / (out.cores_used as f64 * parallel.wall_ms));
        }
        out.rollout_ms.extend(&rollouts);
        out.rollout_ms_per_object.push((name.clone(), rollouts));
        out.single_ms_per_object.push((name, singles));
    }
    Ok(out)
}

/// The medians of scenario runs without and with projection.
fn scenario_figures(a: &BenchArgs, domain: &Arc<Domain>) -> Result<(f64, f64)> {
    let runs = 5u64;
    let time = |settings: Option<ProjectionSettings>| -> Result<f64> {
        Ok(median(
            (0..runs)
                .map(|s| {
                    run_scenario(
                        domain,
                        RunOptions::new(a.seed + s).projecting(settings.clone()),
                    )
                    .map(|r| r.wall_ms)
                })
                .collect::<Result<_, _>>()?,
        ))
    };
    Ok((time(None)?, time(Some(ProjectionSettings::default()))?))
}

/// Per object, the median of each list.
fn medians(per_object: &[(String, Vec<f64>)]) -> Map<String, Value> {
    per_object
        .iter()
        .map(|(n, v)| (n.clone(), json!(median(v.clone()))))
        .collect()
}

/// Runs `prospect bench`.
pub(crate) fn bench(a: BenchArgs) -> Result<()> {
    let load_start = load_average();
    let started = Instant::now();
    // The assets embedded in the binary (the bench runs without a checkout).
    let assets = prospect_fetch_deliver::builtin::assets_dir()?;
    let robot = loader::load_robot(&assets.join("robots/pr2/pr2.toml"))?;
    let (ik, fk_tool_us, jacobian_us) = kinematics_figures(&a, &robot)?;
    let domain = Domain::new(Scene::load(&assets.join("scenes/breakfast.toml"))?)?;
    let c = collision_figures(&a, &assets, robot, &domain.scene.initial)?;
    let p = projection_figures(&a, &domain)?;
    let (scenario_ms, scenario_projection_ms) = scenario_figures(&a, &domain)?;

    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let rollout_median_ms = median(p.rollout_ms.clone());
    let single_ms: Vec<f64> = p
        .single_ms_per_object
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .collect();
    let single_median_ms = median(single_ms);
    let parallel_median_ms = median(p.parallel_ms.clone());
    let parallel_efficiency = median(p.efficiency.clone());
    let rollouts_run = p.rollout_ms.len();
    let threads = rayon::current_num_threads();
    let load_end = load_average();
    let figures = json!({
        "fk_tool_us": fk_tool_us,
        "jacobian_us": jacobian_us,
        "ik_success_rate": ik.success_rate,
        "ik_median_us": ik.median_us,
        "ik_mean_us": ik.mean_us,
        "ik_p99_us": ik.p99_us,
        "ik_max_us": ik.max_us,
        "ik_targets": ik.count,
        "ik_mean_iterations": ik.mean_iterations,
        "ik_mean_restarts": ik.mean_restarts,
        "collision_us": c.kitchen.median_us,
        "collision_mean_us": c.kitchen.mean_us,
        "collision_p99_us": c.kitchen.p99_us,
        "collision_colliding_fraction": c.kitchen_hits,
        "collision_scene_us": c.scene.median_us,
        "collision_scene_mean_us": c.scene.mean_us,
        "collision_scene_colliding_fraction": c.scene_hits,
        "fork_us": c.fork.median_us,
        "rollout_median_ms": rollout_median_ms,
        "rollout_mean_ms": mean(&p.rollout_ms),
        "rollout_median_ms_per_object": medians(&p.rollout_ms_per_object),
        "rollout_success_rate": p.successes as f64 / rollouts_run.max(1) as f64,
        "rollouts_measured": rollouts_run,
        "projected_task_tree_4_single_thread_ms": single_median_ms,
        "projected_task_tree_4_single_thread_ms_per_object": medians(&p.single_ms_per_object),
        "projected_task_tree_4_wall_ms": parallel_median_ms,
        "projected_task_tree_4_wall_ms_mean": mean(&p.parallel_ms),
        "parallel_efficiency": parallel_efficiency,
        "parallel_cores_used": p.cores_used,
        "parallel_same_outcomes": p.same_outcomes,
        "scenario_run_ms": scenario_ms,
        "scenario_run_projection_ms": scenario_projection_ms,
        "machine": {
            "cpu": cpu_model(),
            "logical_cores": std::thread::available_parallelism().map_or(0, usize::from),
            "rayon_threads": threads,
            "load_average_start": load_start,
            "load_average_end": load_end,
        },
        "seed": a.seed,
        "bench_wall_s": started.elapsed().as_secs_f64(),
    });
    let goals: [(&str, &str, f64, bool); 9] = [
        (
            "ik_success_rate",
            "= 1",
            ik.success_rate,
            ik.success_rate >= 1.0,
        ),
        ("ik_median_us", "<= 4", ik.median_us, ik.median_us <= 4.0),
        ("ik_mean_us", "<= 12", ik.mean_us, ik.mean_us <= 12.0),
        ("ik_p99_us", "<= 100", ik.p99_us, ik.p99_us <= 100.0),
        ("fk_tool_us", "<= 0.1", fk_tool_us, fk_tool_us <= 0.1),
        ("jacobian_us", "<= 0.15", jacobian_us, jacobian_us <= 0.15),
        (
            "collision_us",
            "<= 2",
            c.kitchen.median_us,
            c.kitchen.median_us <= 2.0,
        ),
        (
            "fork_us",
            "<= 0.2",
            c.fork.median_us,
            c.fork.median_us <= 0.2,
        ),
        (
            "rollout_median_ms",
            "<= 1",
            rollout_median_ms,
            rollout_median_ms <= 1.0,
        ),
    ];
    if a.json {
        let mut v = figures;
        v["targets"] = goals
            .iter()
            .map(|(k, goal, _, met)| (k.to_string(), json!({ "goal": goal, "met": met })))
            .collect::<Map<String, Value>>()
            .into();
        return print_json(&v);
    }
    let load = |l: Option<[f64; 3]>| {
        l.map_or("?".into(), |l| {
            format!("{:.2} {:.2} {:.2}", l[0], l[1], l[2])
        })
    };
    println!(
        "prospect bench: {} ({} logical cores, {} rayon threads), load average {} at start, {} at end\n",
        cpu_model(),
        std::thread::available_parallelism().map_or(0, usize::from),
        threads,
        load(load_start),
        load(load_end)
    );
    let mut t = Table::new(["figure", "value", "target", "met"]);
    let goal_of = |k: &str| goals.iter().find(|g| g.0 == k);
    let mut row = |name: &str, value: String| {
        let (goal, met) = goal_of(name).map_or((String::new(), String::new()), |g| {
            (
                g.1.to_string(),
                if g.3 { "yes".into() } else { "NO".into() },
            )
        });
        t.row([name.to_string(), value, goal, met]);
    };
    row("fk_tool_us", f(fk_tool_us, 3));
    row("jacobian_us", f(jacobian_us, 3));
    row(
        "ik_success_rate",
        format!("{:.1}% of {}", 100.0 * ik.success_rate, ik.count),
    );
    row("ik_median_us", f(ik.median_us, 2));
    row("ik_mean_us", f(ik.mean_us, 2));
    row("ik_p99_us", f(ik.p99_us, 1));
    row(
        "collision_us",
        format!(
            "{} ({:.0}% collide)",
            f(c.kitchen.median_us, 3),
            100.0 * c.kitchen_hits
        ),
    );
    row(
        "collision_scene_us",
        format!(
            "{} ({:.0}% collide)",
            f(c.scene.median_us, 3),
            100.0 * c.scene_hits
        ),
    );
    row("fork_us", f(c.fork.median_us, 3));
    row(
        "rollout_median_ms",
        format!("{} (of {rollouts_run})", f(rollout_median_ms, 3)),
    );
    row(
        "projected_task_tree_4_single_thread_ms",
        f(single_median_ms, 3),
    );
    for (name, v) in &p.single_ms_per_object {
        row(
            &format!("  projected_task_tree_4_single_thread_ms, {name}"),
            f(median(v.clone()), 3),
        );
    }
    row("projected_task_tree_4_wall_ms", f(parallel_median_ms, 3));
    row(
        "parallel_efficiency",
        format!("{} on {} cores", f(parallel_efficiency, 2), p.cores_used),
    );
    row("scenario_run_ms", f(scenario_ms, 2));
    row("scenario_run_projection_ms", f(scenario_projection_ms, 2));
    print!("{}", t.render());
    if !p.same_outcomes {
        println!("\nwarning: the rollouts had different outcomes on one thread and on the pool");
    }
    Ok(())
}
