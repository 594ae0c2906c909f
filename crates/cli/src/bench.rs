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
//! - the projection of 4 rollouts called from the main thread (it and its
//!   helpers, one thread per core: see `rollout_workers`) and its parallel
//!   efficiency `T₁ / (p · Tₚ)`: the speed-up over the very same projection
//!   (same seeds, first choices and outcomes) with every rollout on the main
//!   thread (`threads: Some(1)`), divided by `cores_used`, each way timed
//!   right after `--warmups` untimed runs of it; `parallel_efficiency_cold_pool`
//!   is the first run on all cores after the helpers slept;
//! - what limits that efficiency: the share of it in the rollouts alone, the
//!   best any assignment of whole rollouts to the cores could do and what
//!   index order and the projection's own order (longest expected first)
//!   give, the efficiency with the rollouts' lengths known in hindsight
//!   (`parallel_efficiency_hindsight_order`), per object, what two threads
//!   running whole one-thread projections of their own get
//!   (`parallel_efficiency_independent_projections`: what the cores cost
//!   each other), how much longer rollouts take beside each other (on the
//!   calling thread and on a helper, the helper's first rollout of a
//!   projection apart), when the helper starts and what follows the last
//!   rollout;
//! - the same projection with fetch attempts computed ahead off
//!   (`parallel_efficiency_attempts_ahead_off`, see
//!   `fetch_deliver::attempts_ahead`), the two ways taking turns to go
//!   first, the mean projection wall time both ways, and the attempts
//!   grafted per projection;
//! - scenario runs without and with projection.
//!
//! The headline figures have goals (the table's `target` and `met` columns,
//! `--json`'s `targets`); a goal missed is reported, never an error
//! (docs/decisions/0004).

use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, Result};
use prospect_fetch_deliver::projected::{
    ProjectionRecord, first_batch_order, first_choice, first_choices, project,
};
use prospect_fetch_deliver::rollout_order::RolloutDurations;
use prospect_fetch_deliver::scenario::run_scenario;
use prospect_fetch_deliver::{Domain, ProjectionSettings, Scene};
use prospect_ik::IkConfig;
use prospect_world::{CollisionQuery, StaticWorld, World, bench as wb, loader};
use serde_json::{Value, json};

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

/// The shortest makespan of the jobs `times` on `cores` machines, whole
/// jobs only: every assignment is tried for up to 12 jobs, beyond that the
/// longest-first greedy one.
fn best_makespan(times: &[f64], cores: usize) -> f64 {
    let cores = cores.max(1);
    if times.len() > 12 {
        let mut sorted = times.to_vec();
        sorted.sort_by(|a, b| b.total_cmp(a));
        return greedy_makespan(&sorted, cores);
    }
    let mut best = f64::INFINITY;
    let mut load = vec![0.0; cores];
    fn assign(times: &[f64], load: &mut [f64], best: &mut f64) {
        let Some((&t, rest)) = times.split_first() else {
            *best = best.min(load.iter().copied().fold(0.0, f64::max));
            return;
        };
        for k in 0..load.len() {
            load[k] += t;
            if load[k] < *best {
                assign(rest, load, best);
            }
            load[k] -= t;
            if load[k] == 0.0 {
                break; // the other empty cores are the same
            }
        }
    }
    assign(times, &mut load, &mut best);
    best
}

/// The makespan of taking the jobs `times` in order, each by the core that
/// is free first.
fn greedy_makespan(times: &[f64], cores: usize) -> f64 {
    let mut free = vec![0.0f64; cores.max(1)];
    for &t in times {
        if let Some(k) = (0..free.len()).min_by(|&a, &b| free[a].total_cmp(&free[b])) {
            free[k] += t;
        }
    }
    free.iter().copied().fold(0.0, f64::max)
}

/// Records in `memory` the wall time of each rollout of `projection` (of
/// `object` with `seed`) under its first choice, as the projection itself
/// does. Into an empty memory, from the one-thread run: what a projection
/// that knew its rollouts' lengths in advance would start first (rollouts
/// that share a first choice, as the bowl's and the spoon's four share two,
/// count as the moving average of theirs).
fn remember(
    memory: &RolloutDurations,
    domain: &Domain,
    object: &prospect_designators::Designator,
    seed: u64,
    projection: &ProjectionRecord,
) {
    let combos = first_choices(domain, object, seed);
    let object_type = object.get_symbol("type").unwrap_or_default();
    for r in &projection.rollouts {
        memory.record(object_type, &first_choice(&combos, r.index), r.wall_ms);
    }
}

/// What this machine gives work of a projection's kind when nothing limits
/// it but the machine: the same one-thread projections (10 seeds per
/// breakfast object, every rollout on the thread that projects) run on one
/// thread, then split in two halves on two threads that share nothing they
/// write but the memory of rollout lengths (once a projection),
/// `T₁ / (2 · T₂)`; the median of `rounds` alternating rounds.
/// Whole projections balance to within one projection, and no rollout
/// waits for another: what is lost is what the two cores cost each other
/// on this machine at the time (on a shared virtual machine that changes
/// from second to second, so it bounds `parallel_efficiency` only when the
/// host is steady).
fn independent_efficiency(
    domain: &Arc<Domain>,
    belief: &World,
    transports: &[(String, Transport)],
    one_thread: &ProjectionSettings,
    seed: u64,
    rounds: usize,
) -> f64 {
    // Seeds of their own (not the projections of 4's), 10 per object.
    let jobs: Vec<(&Transport, u64)> = transports
        .iter()
        .flat_map(|(_, t)| (0..10).map(move |k| (t, seed.wrapping_mul(7_919).wrapping_add(k))))
        .collect();
    let run = |jobs: &[(&Transport, u64)]| {
        for (t, s) in jobs {
            project(domain, belief, &t.object, &t.target, one_thread, *s);
        }
    };
    // Interleaved, so that both halves hold every object.
    let (mine, theirs): (Vec<_>, Vec<_>) = jobs.iter().enumerate().partition(|(i, _)| i % 2 == 0);
    let mine: Vec<_> = mine.into_iter().map(|(_, j)| *j).collect();
    let theirs: Vec<_> = theirs.into_iter().map(|(_, j)| *j).collect();
    let history = domain.rollout_durations.snapshot();
    run(&jobs);
    let mut efficiency = Vec::new();
    for _ in 0..rounds {
        let start = Instant::now();
        run(&jobs);
        let one = start.elapsed().as_secs_f64();
        let start = Instant::now();
        std::thread::scope(|scope| {
            scope.spawn(|| run(&theirs));
            run(&mine);
        });
        let two = start.elapsed().as_secs_f64();
        efficiency.push(one / (2.0 * two));
    }
    domain.rollout_durations.restore(&history);
    median(efficiency)
}

fn settings(rollouts: usize) -> ProjectionSettings {
    ProjectionSettings {
        rollouts,
        max_rollouts: rollouts,
        ..ProjectionSettings::default()
    }
}

fn outcomes(r: &ProjectionRecord) -> Vec<(bool, Option<String>, usize)> {
    r.rollouts
        .iter()
        .map(|x| (x.success, x.outcome.clone(), x.failures))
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

/// Runs `prospect bench`.
pub(crate) fn bench(a: BenchArgs) -> Result<()> {
    let load_start = load_average();
    let started = Instant::now();
    // The assets embedded in the binary (the bench runs without a checkout).
    let assets = prospect_fetch_deliver::builtin::assets_dir()?;
    let robot_file = assets.join("robots/pr2/pr2.toml");

    // ---- IK, FK, Jacobian: the PR2's right arm ----
    let robot = loader::load_robot(&robot_file)?;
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

    // ---- Collision: robot vs the 12-box kitchen ----
    let env = loader::load_environment(&assets.join("kitchen/boxes12.urdf"), &Default::default())?;
    let boxes = World::new(Arc::new(StaticWorld::new(robot, env, vec![])?));
    let vary = arm_variables(boxes.statics().robot());
    let qs = wb::random_configurations(boxes.statics().robot(), 1000, a.seed, &vary);
    let (collision, collision_hits) =
        wb::time_collision(&boxes, &qs, &CollisionQuery::robot_environment(), 20)?;

    // ---- The breakfast scene: full check, fork ----
    let scene_file = assets.join("scenes/breakfast.toml");
    let domain = Domain::new(Scene::load(&scene_file)?)?;
    let breakfast = &domain.scene.initial;
    let vary = arm_variables(breakfast.statics().robot());
    let qs = wb::random_configurations(breakfast.statics().robot(), 1000, a.seed, &vary);
    let (scene_check, scene_hits) =
        wb::time_collision(breakfast, &qs, &CollisionQuery::robot(), 20)?;
    let fork = wb::time_fork(breakfast, 200, 1000);

    // ---- Rollouts and the projection of 4 ----
    let threads = prospect_fetch_deliver::rollout_workers::threads();
    let cores_used = threads.min(4);
    let transports = transports(&domain)?;
    let four = settings(4);
    // The one-thread figure: the same projection, every rollout on this
    // thread. (Not a one-thread pool: the records of rollouts run there are
    // freed here, and that alone made them about 20% slower under
    // mimalloc, which flattered the parallel efficiency.)
    let alone = ProjectionSettings {
        threads: Some(1),
        ..settings(4)
    };
    // Warm-up: one projection of each object both ways.
    for (_, t) in &transports {
        project(&domain, breakfast, &t.object, &t.target, &alone, 0);
        project(&domain, breakfast, &t.object, &t.target, &four, 0);
    }
    let seeds_per_object = u64::from(a.projections);
    let mut rollout_ms = Vec::new();
    let mut per_object: Vec<(String, Vec<f64>)> = Vec::new();
    let mut parallel_ms = Vec::new();
    let mut efficiency = Vec::new();
    let mut hindsight_efficiency = Vec::new();
    let mut efficiency_per_object: Vec<(String, f64)> = Vec::new();
    let mut rollout_efficiency = Vec::new();
    let mut efficiency_bound = Vec::new();
    let (mut schedule_bound, mut greedy_bound, mut slowdown) = (Vec::new(), Vec::new(), Vec::new());
    let mut order_bound = Vec::new();
    let (mut second_start, mut after_last) = (Vec::new(), Vec::new());
    let (mut caller_slowdown, mut worker_slowdown) = (Vec::new(), Vec::new());
    let (mut worker_first_slowdown, mut worker_later_slowdown) = (Vec::new(), Vec::new());
    let mut cold_efficiency = Vec::new();
    let mut efficiency_whole = Vec::new();
    // Per object, the wall times of the projections on all cores with
    // attempts computed ahead and with them off: their means (what long
    // projections weigh in) both ways.
    let mut ahead_per_object: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
    let whole = ProjectionSettings {
        attempts_ahead: prospect_fetch_deliver::attempts_ahead::AttemptsAhead::Off,
        ..settings(4)
    };
    // Fetch attempts computed ahead on an idle core and grafted, per timed
    // projection on all cores.
    let mut grafted: Vec<u64> = Vec::new();
    let mut deterministic = true;
    let mut successes = 0usize;
    let mut rollouts_run = 0usize;
    for (name, t) in &transports {
        let mut mine = Vec::new();
        let mut mine_efficiency = Vec::new();
        let (mut mine_parallel, mut mine_whole) = (Vec::new(), Vec::new());
        for k in 0..seeds_per_object {
            let seed = a.seed.wrapping_mul(1_000).wrapping_add(k);
            // The projection orders its rollouts by how long earlier ones
            // took: every run of this seed sees the same history, none of
            // them its own.
            let history = domain.rollout_durations.snapshot();
            let order = first_batch_order(&domain, &t.object, &four, seed);
            let run = |settings: &ProjectionSettings| {
                domain.rollout_durations.restore(&history);
                project(&domain, breakfast, &t.object, &t.target, settings, seed)
            };
            // Each way is timed warm, right after `warmups` untimed runs of
            // the same projection the same way, back to back, as benchmarks
            // do. (With one, the helper had slept through the one-thread
            // runs and was still colder than the calling thread: in 13
            // alternating pairs, three gave the higher efficiency in 12.)
            // The first run on
            // all cores comes after the one-thread runs, while the helper
            // slept: that is the cold figure.
            for _ in 0..a.warmups {
                run(&alone);
            }
            let single = run(&alone);
            let cold = run(&four);
            // The same on all cores with fetch attempts computed ahead off
            // (what computing them buys), timed the same way. Whichever of
            // the two is timed second runs on a warmer helper (up to 0.03
            // more efficiency here), so they take turns going first.
            let timed = |settings: &ProjectionSettings, skip_first_warmup: bool| {
                for _ in u32::from(skip_first_warmup)..a.warmups {
                    run(settings);
                }
                let before = prospect_fetch_deliver::attempts_ahead::attempts_grafted();
                let r = run(settings);
                let grafted_here =
                    prospect_fetch_deliver::attempts_ahead::attempts_grafted() - before;
                (r, grafted_here)
            };
            // The same on all cores with the order known in hindsight:
            // the projection's memory of rollout lengths holds this seed's
            // own one-thread times, so it starts the longest first. It
            // takes turns with the other two ways to go first.
            let hindsight = RolloutDurations::default();
            remember(&hindsight, &domain, &t.object, seed, &single);
            let run_in_hindsight = || {
                for _ in 0..a.warmups {
                    domain.rollout_durations.restore(&hindsight);
                    project(&domain, breakfast, &t.object, &t.target, &four, seed);
                }
                domain.rollout_durations.restore(&hindsight);
                project(&domain, breakfast, &t.object, &t.target, &four, seed)
            };
            let hindsight_first = (k % 2 == 1).then(run_in_hindsight);
            let ((parallel, grafted_here), (without_ahead, _)) = if k % 2 == 0 {
                let p = timed(&four, true);
                (p, timed(&whole, false))
            } else {
                let w = timed(&whole, false);
                (timed(&four, false), w)
            };
            grafted.push(grafted_here);
            efficiency_whole.push(single.wall_ms / (cores_used as f64 * without_ahead.wall_ms));
            deterministic &= outcomes(&single) == outcomes(&parallel);
            deterministic &= outcomes(&single) == outcomes(&cold);
            deterministic &= outcomes(&single) == outcomes(&without_ahead);
            cold_efficiency.push(single.wall_ms / (cores_used as f64 * cold.wall_ms));
            let times: Vec<f64> = single.rollouts.iter().map(|r| r.wall_ms).collect();
            let sum: f64 = times.iter().sum();
            successes += single.rollouts.iter().filter(|r| r.success).count();
            rollouts_run += times.len();
            mine.extend(&times);
            parallel_ms.push(parallel.wall_ms);
            mine_parallel.push(parallel.wall_ms);
            mine_whole.push(without_ahead.wall_ms);
            let e = single.wall_ms / (cores_used as f64 * parallel.wall_ms);
            efficiency.push(e);
            mine_efficiency.push(e);
            let in_hindsight = hindsight_first.unwrap_or_else(run_in_hindsight);
            // What the next seed's projections remember: what this one's
            // did, and the lengths of its rollouts on all cores.
            domain.rollout_durations.restore(&history);
            remember(
                &domain.rollout_durations,
                &domain,
                &t.object,
                seed,
                &parallel,
            );
            deterministic &= outcomes(&single) == outcomes(&in_hindsight);
            hindsight_efficiency.push(single.wall_ms / (cores_used as f64 * in_hindsight.wall_ms));
            rollout_efficiency.push(sum / (cores_used as f64 * parallel.wall_ms));
            // The best any schedule of these rollouts could do: the longest
            // one, or the work spread evenly, whichever is longer.
            let longest = times.iter().copied().fold(0.0, f64::max);
            let makespan = longest.max(sum / cores_used as f64);
            efficiency_bound.push(sum / (cores_used as f64 * makespan));
            // Whole rollouts cannot be split: the best any assignment of
            // them to the cores could do, and what taking them in index
            // order (as projection does) gives.
            let p = cores_used as f64;
            schedule_bound.push(sum / (p * best_makespan(&times, cores_used)));
            greedy_bound.push(sum / (p * greedy_makespan(&times, cores_used)));
            let ordered: Vec<f64> = order
                .iter()
                .filter_map(|&k| times.get(k).copied())
                .collect();
            order_bound.push(sum / (p * greedy_makespan(&ordered, cores_used)));
            // How much longer the same rollouts take when they share the
            // machine with each other.
            let together: f64 = parallel.rollouts.iter().map(|r| r.wall_ms).sum();
            // Where the rest of the parallel wall time goes: waiting for a
            // helper thread to wake up and take its first rollout, and what
            // follows the last rollout's end.
            if let Some(woke) = parallel
                .rollouts
                .iter()
                .filter(|r| r.wall_thread.is_some())
                .map(|r| r.wall_start_ms)
                .min_by(f64::total_cmp)
            {
                second_start.push(woke);
            }
            let last_end = parallel
                .rollouts
                .iter()
                .map(|r| r.wall_start_ms + r.wall_ms)
                .fold(0.0, f64::max);
            after_last.push(parallel.wall_ms - last_end);
            slowdown.push(together / sum.max(f64::MIN_POSITIVE));
            // The same, per rollout, split by the thread that ran it in
            // parallel: the calling thread or a helper thread; a helper's
            // also by whether it was the first it ran in this projection
            // (right after it woke) or a later one.
            let first_on = |thread: Option<usize>| {
                parallel
                    .rollouts
                    .iter()
                    .filter(|r| r.wall_thread == thread)
                    .min_by(|a, b| a.wall_start_ms.total_cmp(&b.wall_start_ms))
                    .map(|r| r.index)
            };
            for (r, &alone) in parallel.rollouts.iter().zip(&times) {
                if alone > 0.0 {
                    let ratio = r.wall_ms / alone;
                    match r.wall_thread {
                        None => caller_slowdown.push(ratio),
                        Some(_) => {
                            worker_slowdown.push(ratio);
                            if first_on(r.wall_thread) == Some(r.index) {
                                worker_first_slowdown.push(ratio);
                            } else {
                                worker_later_slowdown.push(ratio);
                            }
                        }
                    }
                }
            }
        }
        rollout_ms.extend(&mine);
        per_object.push((name.clone(), mine));
        efficiency_per_object.push((name.clone(), median(mine_efficiency)));
        ahead_per_object.push((name.clone(), mine_parallel, mine_whole));
    }

    // ---- Whole projections on each core, sharing nothing they write ----
    let independent = independent_efficiency(&domain, breakfast, &transports, &alone, a.seed, 5);

    // ---- Scenario runs ----
    let runs = 5u64;
    let scenario_ms = median(
        (0..runs)
            .map(|s| run_scenario(&domain, a.seed + s, None).map(|r| r.wall_ms))
            .collect::<Result<_, _>>()?,
    );
    let scenario_projection_ms = median(
        (0..runs)
            .map(|s| {
                run_scenario(&domain, a.seed + s, Some(ProjectionSettings::default()))
                    .map(|r| r.wall_ms)
            })
            .collect::<Result<_, _>>()?,
    );

    let rollout_median_ms = median(rollout_ms.clone());
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let parallel_mean_ms = mean(&parallel_ms);
    let whole_ms: Vec<f64> = ahead_per_object
        .iter()
        .flat_map(|(_, _, off)| off.iter().copied())
        .collect();
    let whole_mean_ms = mean(&whole_ms);
    let parallel_median_ms = median(parallel_ms);
    let parallel_efficiency = median(efficiency);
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
        "collision_us": collision.median_us,
        "collision_mean_us": collision.mean_us,
        "collision_p99_us": collision.p99_us,
        "collision_colliding_fraction": collision_hits,
        "collision_scene_us": scene_check.median_us,
        "collision_scene_mean_us": scene_check.mean_us,
        "collision_scene_colliding_fraction": scene_hits,
        "fork_us": fork.median_us,
        "rollout_median_ms": rollout_median_ms,
        "rollout_mean_ms": mean(&rollout_ms),
        "projected_task_tree_4_wall_ms_mean_per_object": ahead_per_object
            .iter()
            .map(|(n, on, off)| (n.clone(), json!({
                "attempts_ahead": mean(on),
                "attempts_ahead_off": mean(off),
            })))
            .collect::<serde_json::Map<String, Value>>(),
        "rollout_median_ms_per_object": per_object
            .iter()
            .map(|(n, v)| (n.clone(), json!(median(v.clone()))))
            .collect::<serde_json::Map<String, Value>>(),
        "rollout_success_rate": successes as f64 / rollouts_run.max(1) as f64,
        "rollouts_measured": rollouts_run,
        "projected_task_tree_4_wall_ms": parallel_median_ms,
        "parallel_efficiency": parallel_efficiency,
        "parallel_efficiency_hindsight_order": median(hindsight_efficiency),
        "parallel_efficiency_per_object": efficiency_per_object
            .iter()
            .map(|(n, e)| (n.clone(), json!(e)))
            .collect::<serde_json::Map<String, Value>>(),
        "parallel_efficiency_cold_pool": median(cold_efficiency),
        "parallel_efficiency_independent_projections": independent,
        "parallel_efficiency_attempts_ahead_off": median(efficiency_whole),
        "projected_task_tree_4_wall_ms_mean": parallel_mean_ms,
        "projected_task_tree_4_wall_ms_mean_attempts_ahead_off": whole_mean_ms,
        "parallel_attempts_grafted_mean": grafted.iter().sum::<u64>() as f64 / grafted.len().max(1) as f64,
        "parallel_efficiency_rollouts": median(rollout_efficiency),
        "parallel_efficiency_bound": median(efficiency_bound),
        "parallel_efficiency_schedule_bound": median(schedule_bound),
        "parallel_efficiency_in_order_bound": median(greedy_bound),
        "parallel_efficiency_order_bound": median(order_bound),
        "parallel_second_worker_start_ms": median(second_start),
        "parallel_after_last_rollout_ms": median(after_last),
        "parallel_rollout_slowdown": median(slowdown),
        "parallel_rollout_slowdown_calling_thread": median(caller_slowdown),
        "parallel_rollout_slowdown_pool_thread": median(worker_slowdown),
        "parallel_rollout_slowdown_pool_thread_first": median(worker_first_slowdown),
        "parallel_rollout_slowdown_pool_thread_later": median(worker_later_slowdown),
        "parallel_cores_used": cores_used,
        "parallel_same_outcomes": deterministic,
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
    let goals: [(&str, &str, f64, bool); 10] = [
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
            collision.median_us,
            collision.median_us <= 2.0,
        ),
        ("fork_us", "<= 0.2", fork.median_us, fork.median_us <= 0.2),
        (
            "rollout_median_ms",
            "<= 1",
            rollout_median_ms,
            rollout_median_ms <= 1.0,
        ),
        (
            "parallel_efficiency",
            ">= 0.85",
            parallel_efficiency,
            parallel_efficiency >= 0.85,
        ),
    ];
    if a.json {
        let mut v = figures;
        v["targets"] = goals
            .iter()
            .map(|(k, goal, _, met)| (k.to_string(), json!({ "goal": goal, "met": met })))
            .collect::<serde_json::Map<String, Value>>()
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
            f(collision.median_us, 3),
            100.0 * collision_hits
        ),
    );
    row(
        "collision_scene_us",
        format!(
            "{} ({:.0}% collide)",
            f(scene_check.median_us, 3),
            100.0 * scene_hits
        ),
    );
    row("fork_us", f(fork.median_us, 3));
    row(
        "rollout_median_ms",
        format!("{} (of {rollouts_run})", f(rollout_median_ms, 3)),
    );
    row("projected_task_tree_4_wall_ms", f(parallel_median_ms, 3));
    row(
        "parallel_efficiency",
        format!("{} on {cores_used} cores", f(parallel_efficiency, 2)),
    );
    // What limits the parallel efficiency (see the module docs).
    for (name, digits) in [
        ("parallel_efficiency_attempts_ahead_off", 2),
        ("projected_task_tree_4_wall_ms_mean", 3),
        ("projected_task_tree_4_wall_ms_mean_attempts_ahead_off", 3),
        ("parallel_attempts_grafted_mean", 1),
        ("parallel_efficiency_cold_pool", 2),
        ("parallel_efficiency_schedule_bound", 2),
        ("parallel_efficiency_in_order_bound", 2),
        ("parallel_efficiency_order_bound", 2),
        ("parallel_efficiency_hindsight_order", 2),
        ("parallel_efficiency_independent_projections", 2),
        ("parallel_rollout_slowdown_calling_thread", 2),
        ("parallel_rollout_slowdown_pool_thread", 2),
        ("parallel_rollout_slowdown_pool_thread_first", 2),
        ("parallel_rollout_slowdown_pool_thread_later", 2),
        ("parallel_second_worker_start_ms", 3),
        ("parallel_after_last_rollout_ms", 3),
    ] {
        let value = figures
            .get(name)
            .and_then(Value::as_f64)
            .unwrap_or(f64::NAN);
        row(&format!("  {name}"), f(value, digits));
    }
    for (name, e) in &efficiency_per_object {
        row(&format!("  parallel_efficiency, {name}"), f(*e, 2));
    }
    row("scenario_run_ms", f(scenario_ms, 2));
    row("scenario_run_projection_ms", f(scenario_projection_ms, 2));
    print!("{}", t.render());
    if !deterministic {
        println!("\nwarning: the rollouts had different outcomes on one thread and on the pool");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{best_makespan, greedy_makespan};

    #[test]
    fn makespans_of_whole_jobs() {
        // In order: [1, 1] then 1 and 3 -> 1+3 = 4; best: 3 | 1+1+1 = 3.
        let jobs = [1.0, 1.0, 1.0, 3.0];
        assert_eq!(greedy_makespan(&jobs, 2), 4.0);
        assert_eq!(best_makespan(&jobs, 2), 3.0);
        assert_eq!(best_makespan(&[1.5, 1.0, 1.0, 0.5], 2), 2.0);
        assert_eq!(best_makespan(&[2.0], 2), 2.0);
        assert_eq!(best_makespan(&[], 2), 0.0);
        assert_eq!(greedy_makespan(&jobs, 1), 6.0);
        let many: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(best_makespan(&many, 2), 105.0);
    }
}
