//! Prints the collision and fork timings of the PR2 of assets/ in the
//! 12-box kitchen and the breakfast scene (the figures of `cargo bench`,
//! without divan): `cargo run --release -p prospect-world --example world_bench`.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use nalgebra::Isometry3;
use prospect_world::{CollisionQuery, StaticWorld, World, bench, loader};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let assets = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets");
    let robot = loader::load_robot(&assets.join("robots/pr2/pr2.toml"))?;
    let env = loader::load_environment(&assets.join("kitchen/boxes12.urdf"), &Default::default())?;
    let world = World::new(Arc::new(StaticWorld::new(robot, env, vec![])?));
    let r = world.statics().robot();
    let mut vary: Vec<usize> = r
        .arms()
        .iter()
        .flat_map(|a| a.chain.tree_variables().to_vec())
        .collect();
    if let Some(t) = &r.description().torso {
        vary.push(r.variable(&t.joint)?);
    }
    let configs = bench::random_configurations(r, 1000, 7, &vary);
    let tree = r.model().tree();
    let mut poses = vec![Isometry3::identity(); tree.link_count()];
    let t = Instant::now();
    for _ in 0..20 {
        for q in &configs {
            tree.fk_all(q, &Isometry3::identity(), &mut poses)?;
            std::hint::black_box(&poses);
        }
    }
    println!(
        "fk_all ({} links): {:.3} µs",
        tree.link_count(),
        t.elapsed().as_secs_f64() * 1e6 / 20000.0
    );
    let fk = r.query_fk();
    let t = Instant::now();
    for _ in 0..20 {
        for q in &configs {
            fk.fk(q, &Isometry3::identity(), &mut poses)?;
            std::hint::black_box(&poses);
        }
    }
    println!(
        "query_fk ({} poses: links with shapes, tool and camera frames, movable joints above them): {:.3} µs",
        fk.step_count(),
        t.elapsed().as_secs_f64() * 1e6 / 20000.0
    );
    for (name, q) in [
        ("robot vs environment", CollisionQuery::robot_environment()),
        ("robot vs env + self", CollisionQuery::robot()),
    ] {
        let (timing, hit) = bench::time_collision(&world, &configs, &q, 20)?;
        println!(
            "boxes12 {name}: median {:.3} µs, mean {:.3} µs, p99 {:.3} µs, {:.1}% collide",
            timing.median_us,
            timing.mean_us,
            timing.p99_us,
            hit * 100.0
        );
    }
    let f = bench::time_fork(&world, 200, 1000);
    println!("fork (no objects): median {:.3} µs", f.median_us);
    Ok(())
}
