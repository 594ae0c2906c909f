//! Loads the real IAI kitchen (every collision mesh, and every visual mesh to
//! check that it loads) with a PR2 standing in it, and reports load time,
//! check time and the collision answer for a few hand-picked base poses.
//!
//! ```text
//! cargo run --release -p prospect-world --example check_iai_kitchen -- \
//!     --kitchen ../shared/assets/iai_kitchen [--robot assets/robots/pr2/pr2.toml] [--list]
//! ```
//!
//! Exit code 0 when every hand-picked pose gives the expected answer, 1 when
//! one does not, 2 for bad input (a missing kitchen folder included).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use prospect_world::{CollisionQuery, LoadConfig, StaticWorld, World, loader};

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<bool, Box<dyn std::error::Error>> {
    let mut kitchen = PathBuf::from("../shared/assets/iai_kitchen");
    let mut robot = PathBuf::from("assets/robots/pr2/pr2.toml");
    let mut list = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--kitchen" => kitchen = args.next().ok_or("--kitchen needs a folder")?.into(),
            "--robot" => {
                robot = args
                    .next()
                    .ok_or("--robot needs a description file")?
                    .into()
            }
            "--list" => list = true,
            other => return Err(format!("unknown argument {other:?}").into()),
        }
    }
    if !kitchen.is_dir() {
        return Err(format!(
            "{}: no such folder (the IAI kitchen is not part of the repository)",
            kitchen.display()
        )
        .into());
    }
    let urdf = kitchen.join("kitchen.urdf");
    let config = LoadConfig {
        package_paths: vec![kitchen.clone()],
        check_visual_meshes: true,
        ..LoadConfig::default()
    };
    let t = Instant::now();
    let (model, stats) = loader::read_urdf(&urdf, &config)?;
    let model = prospect_world::RobotModel::new(model, config.collision)?;
    let env = prospect_world::Environment::new(&model, &[])?;
    let env_ms = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let robot = loader::load_robot(&robot)?;
    let robot_ms = t.elapsed().as_secs_f64() * 1e3;
    println!(
        "kitchen: {} links, {} collision shapes, {} support surfaces; loaded in {env_ms:.0} ms",
        env.link_names().len(),
        env.shapes().len(),
        env.surfaces().len()
    );
    println!(
        "  mesh files read (collision + visual): {}; {} collision elements, {} visual meshes checked",
        stats
            .meshes_by_format
            .iter()
            .map(|(f, n)| format!("{n} {f}"))
            .collect::<Vec<_>>()
            .join(", "),
        stats.collision_elements,
        stats.visual_meshes_checked
    );
    // The package's own expanded URDF uses the COLLADA meshes as well.
    let other = kitchen.join("urdf/IAI_kitchen.urdf");
    if other.is_file() {
        let t = Instant::now();
        let (m, st) = loader::read_urdf(&other, &config)?;
        let env2 = prospect_world::Environment::new(
            &prospect_world::RobotModel::new(m, config.collision)?,
            &[],
        )?;
        println!(
            "urdf/IAI_kitchen.urdf: {} collision shapes; mesh files read: {}; {} visual meshes checked; loaded in {:.0} ms",
            env2.shapes().len(),
            st.meshes_by_format
                .iter()
                .map(|(f, n)| format!("{n} {f}"))
                .collect::<Vec<_>>()
                .join(", "),
            st.visual_meshes_checked,
            t.elapsed().as_secs_f64() * 1e3
        );
    }
    println!(
        "robot: {} ({} links, {} with shapes); loaded in {robot_ms:.1} ms",
        robot.description().name,
        robot.model().links().len(),
        robot.bodies().len()
    );
    if list {
        for s in env.shapes() {
            let a = s.aabb;
            println!(
                "  {:40} x {:6.2}..{:6.2}  y {:6.2}..{:6.2}  z {:5.2}..{:5.2}",
                env.link_name(s.link as usize),
                a.mins.x,
                a.maxs.x,
                a.mins.y,
                a.maxs.y,
                a.mins.z,
                a.maxs.z
            );
        }
        for s in env.surfaces() {
            println!(
                "  surface {:32} z {:.3} centre ({:.2}, {:.2}) half ({:.2}, {:.2}) yaw {:.2}",
                s.name, s.z, s.center[0], s.center[1], s.half_extents[0], s.half_extents[1], s.yaw
            );
        }
    }
    let statics = Arc::new(StaticWorld::new(robot, env, vec![])?);
    let mut world = World::new(statics.clone());
    let mut scratch = statics.scratch();
    let query = CollisionQuery::robot_environment();
    // (name, x, y, yaw, expected collision)
    let poses: [(&str, f64, f64, f64, bool); 4] = [
        (
            "free space between counter and island",
            0.3,
            0.5,
            0.0,
            false,
        ),
        (
            "touching the sink counter (base 1 cm into its front)",
            0.92,
            0.5,
            0.0,
            true,
        ),
        ("5 cm short of the sink counter", 0.86, 0.5, 0.0, false),
        ("inside a wall", 0.3, 2.9, 0.0, true),
    ];
    let mut ok = true;
    for (name, x, y, yaw, expected) in poses {
        world.set_base(x, y, yaw)?;
        let hit = world.check(&mut scratch, &query)?;
        let n = 2000;
        let t = Instant::now();
        for _ in 0..n {
            std::hint::black_box(world.check(&mut scratch, &query)?);
        }
        let us = t.elapsed().as_secs_f64() * 1e6 / n as f64;
        world.check(&mut scratch, &query)?;
        let pairs: Vec<String> = world
            .named_pairs(&scratch)
            .iter()
            .take(4)
            .map(|p| format!("{}-{}", p.a.1, p.b.1))
            .collect();
        let verdict = if hit == expected { "ok" } else { "WRONG" };
        ok &= hit == expected;
        println!(
            "{verdict:5} base ({x:.2}, {y:.2}, {yaw:.2}) {name}: collision {hit} (expected {expected}), {us:.2} µs/check {}",
            if pairs.is_empty() {
                String::new()
            } else {
                format!("[{}]", pairs.join(", "))
            }
        );
    }
    Ok(ok)
}
