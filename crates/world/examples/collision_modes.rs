//! Loads an environment URDF in each collision mode (convex hulls, convex
//! decompositions, exact triangle meshes), each twice with a fresh
//! decomposition cache (the first load computes, the second reads the
//! cache), and checks a robot against it in seeded configurations near its
//! support surfaces (the base 0.25 to 0.9 m outside an edge of a counter,
//! table or island top 0.3 to 1.0 m high, facing it, every joint uniform in
//! its limits; with `--parked`, the robot's default configuration and the
//! base 0.3 to 0.8 m outside the edge, where only its base and torso meet the
//! counters' overhangs and toe kicks).
//!
//! Prints the load times, the shapes and the check speed of each mode; with
//! `--json FILE` it also writes every configuration, each mode's verdict,
//! and the world poses of the robot's checked links and of the
//! environment's links, for an independent checker
//! (scripts/check-iai-kitchen-collision compares them with coal).
//!
//! ```text
//! cargo run --release -p prospect-world --example collision_modes -- \
//!     --environment ../shared/assets/iai_kitchen/kitchen.urdf --package-path ../shared/assets/iai_kitchen \
//!     [--robot assets/robots/pr2/pr2.toml] [--configs 1000] [--seed 1] [--parked] [--json FILE]
//! ```
//!
//! Exit code 0 on success, 2 for bad input.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use nalgebra::Isometry3;
use prospect_world::loader::{self, LoadStats};
use prospect_world::{
    CacheDir, CollisionMode, CollisionQuery, Environment, LoadConfig, RobotModel, StaticWorld,
    World,
};

const MODES: [CollisionMode; 3] = [
    CollisionMode::Convex,
    CollisionMode::Decomposition,
    CollisionMode::Mesh,
];

/// The smallest support surface (m²) near which configurations are drawn:
/// counter tops, tables, an island; not shelves of a few handles' size.
const MIN_SURFACE_AREA: f64 = 0.25;

/// The heights (metres) of the support surfaces near which configurations
/// are drawn: counters and tables, not the tops of fridges or cupboards.
const SURFACE_HEIGHTS: (f64, f64) = (0.3, 1.0);

/// The narrowest of those surfaces (metres, half width): not the top of a
/// low wall.
const MIN_HALF_WIDTH: f64 = 0.2;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// splitmix64: a small seeded generator (the example needs no dependency).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn matrix(p: &Isometry3<f64>) -> String {
    let m = p.to_homogeneous();
    let rows: Vec<String> = (0..4)
        .map(|r| {
            let row: Vec<String> = (0..4).map(|c| format!("{:.9}", m[(r, c)])).collect();
            format!("[{}]", row.join(","))
        })
        .collect();
    format!("[{}]", rows.join(","))
}

fn load(
    urdf: &std::path::Path,
    config: &LoadConfig,
) -> Result<(Environment, LoadStats, f64), Box<dyn std::error::Error>> {
    let t = Instant::now();
    let (model, stats) = loader::read_urdf(urdf, config)?;
    let model = RobotModel::new(model, config.collision_config())?;
    let env = Environment::new(&model, &[])?;
    Ok((env, stats, t.elapsed().as_secs_f64()))
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut environment = None;
    let mut package_paths = Vec::new();
    let mut robot = PathBuf::from("assets/robots/pr2/pr2.toml");
    let mut n = 1000usize;
    let mut seed = 1u64;
    let mut json = None;
    let mut parked = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--environment" => environment = Some(PathBuf::from(value()?)),
            "--package-path" => package_paths.push(PathBuf::from(value()?)),
            "--robot" => robot = value()?.into(),
            "--configs" => n = value()?.parse().map_err(|e| format!("--configs: {e}"))?,
            "--seed" => seed = value()?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--json" => json = Some(PathBuf::from(value()?)),
            "--parked" => parked = true,
            other => return Err(format!("unknown argument {other:?}").into()),
        }
    }
    let urdf = environment.ok_or("--environment URDF is required")?;
    if !urdf.is_file() {
        return Err(format!("{}: no such file", urdf.display()).into());
    }
    let cache =
        std::env::temp_dir().join(format!("prospect-collision-modes-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&cache);
    let mut envs = Vec::new();
    let mut out = String::from("{\"modes\":{");
    for (k, mode) in MODES.into_iter().enumerate() {
        let config = LoadConfig {
            package_paths: package_paths.clone(),
            collision: mode,
            cache: CacheDir::At(cache.clone()),
            ..LoadConfig::default()
        };
        let (_, first_stats, first) = load(&urdf, &config)?;
        let (env, stats, second) = load(&urdf, &config)?;
        let parts: usize = env
            .shapes()
            .iter()
            .map(|s| s.shape.as_compound().map_or(1, |c| c.shapes().len()))
            .sum();
        println!(
            "{:13}: first load {:6.2} s ({} decompositions computed), second {:6.2} s ({} read from the cache); {} shapes, {} convex parts or meshes, {} support surfaces{}",
            mode.name(),
            first,
            first_stats.decompositions_computed,
            second,
            stats.decompositions_cached,
            env.shapes().len(),
            parts,
            env.surfaces().len(),
            if stats.cache_problems.is_empty() {
                String::new()
            } else {
                format!("; cache problems: {:?}", stats.cache_problems)
            }
        );
        write!(
            out,
            "{}\"{}\":{{\"first_load_s\":{first:.4},\"second_load_s\":{second:.4},\"computed\":{},\"cached\":{},\"shapes\":{},\"parts\":{}}}",
            if k > 0 { "," } else { "" },
            mode.name(),
            first_stats.decompositions_computed,
            stats.decompositions_cached,
            env.shapes().len(),
            parts
        )?;
        envs.push(env);
    }
    let _ = std::fs::remove_dir_all(&cache);
    out.push_str("},\"environment_links\":{");
    let first_env = &envs[0];
    for (i, name) in first_env.link_names().iter().enumerate() {
        let pose = first_env.link_pose(name)?;
        write!(
            out,
            "{}\"{name}\":{}",
            if i > 0 { "," } else { "" },
            matrix(pose)
        )?;
    }
    out.push_str("},");
    let surfaces: Vec<_> = first_env
        .surfaces()
        .iter()
        .filter(|s| {
            s.area() >= MIN_SURFACE_AREA
                && s.half_extents[0].min(s.half_extents[1]) >= MIN_HALF_WIDTH
                && (SURFACE_HEIGHTS.0..=SURFACE_HEIGHTS.1).contains(&s.z)
        })
        .cloned()
        .collect();
    if surfaces.is_empty() {
        return Err("the environment has no support surface to sample near".into());
    }
    println!(
        "configurations near: {}",
        surfaces
            .iter()
            .map(|s| s.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );

    let mut worlds = Vec::new();
    for env in envs {
        let r = loader::load_robot(&robot)?;
        let statics = Arc::new(StaticWorld::new(r, env, vec![])?);
        let scratch = statics.scratch();
        worlds.push((World::new(statics), scratch));
    }
    let statics = worlds[0].0.statics().clone();
    let r = statics.robot();
    let links: Vec<String> = r
        .bodies()
        .iter()
        .filter(|b| !r.is_ignored(b.link))
        .map(|b| r.link_name(b.link).to_string())
        .collect();
    let variables = r.model().tree().variables().to_vec();
    let parked_q = r.default_configuration().to_vec();
    let query = CollisionQuery::robot_environment();
    let mut rng = Rng(seed);
    let mut hits = [0usize; 3];
    let mut drawn = Vec::with_capacity(n);
    out.push_str("\"configurations\":[");
    for c in 0..n {
        let s = &surfaces[(rng.next() % surfaces.len() as u64) as usize];
        // A point just outside one of the rectangle's four edges, facing it.
        let side = rng.next() % 4;
        let [hu, hv] = s.half_extents;
        let away = if parked {
            rng.uniform(0.3, 0.8)
        } else {
            rng.uniform(0.25, 0.9)
        };
        let (u, v, facing) = match side {
            0 => (hu + away, rng.uniform(-hv, hv), std::f64::consts::PI),
            1 => (-hu - away, rng.uniform(-hv, hv), 0.0),
            2 => (
                rng.uniform(-hu, hu),
                hv + away,
                -std::f64::consts::FRAC_PI_2,
            ),
            _ => (
                rng.uniform(-hu, hu),
                -hv - away,
                std::f64::consts::FRAC_PI_2,
            ),
        };
        let [x, y, _] = s.point(u, v);
        let yaw = s.yaw + facing + rng.uniform(-0.6, 0.6);
        let q: Vec<(&str, f64)> = variables
            .iter()
            .zip(&parked_q)
            .map(|(v, &park)| {
                if parked {
                    return (v.name.as_str(), park);
                }
                let (lo, hi) = v
                    .limits
                    .map_or((-std::f64::consts::PI, std::f64::consts::PI), |l| {
                        (l.lower, l.upper)
                    });
                (v.name.as_str(), rng.uniform(lo, hi))
            })
            .collect();
        let mut verdicts = [false; 3];
        for (k, (world, scratch)) in worlds.iter_mut().enumerate() {
            world.set_base(x, y, yaw)?;
            world.set_joints(&q)?;
            verdicts[k] = world.check(scratch, &query)?;
            hits[k] += usize::from(verdicts[k]);
        }
        let values: Vec<(String, f64)> = q.iter().map(|(j, v)| (j.to_string(), *v)).collect();
        drawn.push(([x, y, yaw], values));
        let world = &worlds[0].0;
        write!(
            out,
            "{}{{\"near\":\"{}\",\"base\":[{x:.9},{y:.9},{yaw:.9}],\"joints\":{{{}}},\"verdicts\":{{{}}},\"links\":{{",
            if c > 0 { "," } else { "" },
            s.name,
            q.iter()
                .map(|(name, v)| format!("\"{name}\":{v:.9}"))
                .collect::<Vec<_>>()
                .join(","),
            MODES
                .iter()
                .zip(verdicts)
                .map(|(m, v)| format!("\"{}\":{v}", m.name()))
                .collect::<Vec<_>>()
                .join(",")
        )?;
        for (i, l) in links.iter().enumerate() {
            write!(
                out,
                "{}\"{l}\":{}",
                if i > 0 { "," } else { "" },
                matrix(&world.link_pose(l)?)
            )?;
        }
        out.push_str("}}");
    }
    out.push_str("]}\n");
    // The check speed: every configuration again, three times, in each mode.
    const PASSES: usize = 3;
    for (k, mode) in MODES.into_iter().enumerate() {
        let (world, scratch) = &mut worlds[k];
        let t = Instant::now();
        for _ in 0..PASSES {
            for ([x, y, yaw], values) in &drawn {
                world.set_base(*x, *y, *yaw)?;
                let q: Vec<(&str, f64)> = values.iter().map(|(j, v)| (j.as_str(), *v)).collect();
                world.set_joints(&q)?;
                std::hint::black_box(world.check(scratch, &query)?);
            }
        }
        let us = t.elapsed().as_secs_f64() * 1e6 / (PASSES * n).max(1) as f64;
        println!(
            "{:13}: {} of {n} configurations collide; {us:.1} µs per configuration (set and check)",
            mode.name(),
            hits[k],
        );
    }
    if let Some(file) = json {
        std::fs::write(&file, out).map_err(|e| format!("{}: {e}", file.display()))?;
        println!("wrote {}", file.display());
    }
    Ok(())
}
