//! The generated kitchens, checked from the files they are: the same seed
//! writes the same bytes, passages are wide enough, objects stand apart on
//! counters, the robot starts clear, every scene loads.

// Tests may unwrap (clippy.toml): a panic here is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use prospect_fetch_deliver::{Domain, Scene};
use prospect_kitchens::geometry::Rect;
use prospect_kitchens::{GenerateOptions, GenerateReport, KitchenError, generate};
use prospect_world::{CollisionQuery, Geometry};

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prospect-kitchens-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn run(options: &GenerateOptions) -> GenerateReport {
    generate(options, |_: &Path| Ok::<bool, std::io::Error>(true), |_| {}).unwrap()
}

/// Every file under `dir`, by relative path.
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.insert(
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    out
}

#[test]
fn the_same_seed_writes_the_same_bytes() {
    let (a, b, c) = (out_dir("same-a"), out_dir("same-b"), out_dir("same-c"));
    run(&GenerateOptions::new(6, 42, a.clone()));
    run(&GenerateOptions::new(6, 42, b.clone()));
    run(&GenerateOptions::new(6, 43, c.clone()));
    let (fa, fb, fc) = (files(&a), files(&b), files(&c));
    assert!(
        fa.keys().any(|k| k.ends_with("kitchen_005.toml")),
        "{:?}",
        fa.keys()
    );
    assert_eq!(fa.keys().collect::<Vec<_>>(), fb.keys().collect::<Vec<_>>());
    for (k, v) in &fa {
        assert!(
            v == &fb[k],
            "{} differs between two runs of seed 42",
            k.display()
        );
    }
    let toml = PathBuf::from("kitchen_000.toml");
    assert_ne!(
        fa[&toml], fc[&toml],
        "seeds 42 and 43 gave the same kitchen"
    );
    for d in [a, b, c] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

/// The floor footprints of the environment's shapes that are not under
/// another shape (a table's legs are under its top), walls included.
fn footprints(scene: &Scene) -> Vec<(String, Rect)> {
    let env = scene.statics.environment();
    let rects: Vec<(String, Rect)> = env
        .shapes()
        .iter()
        .map(|s| {
            let (lo, hi) = (s.aabb.mins, s.aabb.maxs);
            let name = env.link_names()[s.link as usize].clone();
            (
                name,
                Rect::new(
                    f64::from(lo.x),
                    f64::from(lo.y),
                    f64::from(hi.x),
                    f64::from(hi.y),
                ),
            )
        })
        .collect();
    rects
        .iter()
        .enumerate()
        .filter(|(i, (_, r))| {
            !rects.iter().enumerate().any(|(j, (_, o))| {
                j != *i && o.contains(r, 1e-4) && !(r.contains(o, 1e-4) && j > *i)
            })
        })
        .map(|(_, r)| r.clone())
        .collect()
}

/// Whether the floor between `a` and `b` is covered by other footprints.
fn gap_is_filled(a: &Rect, b: &Rect, rects: &[(String, Rect)]) -> bool {
    let range = |a0: f64, a1: f64, b0: f64, b1: f64| {
        let (lo, hi) = (a0.max(b0), a1.min(b1));
        if lo <= hi { (lo, hi) } else { (hi, lo) }
    };
    let (x0, x1) = range(a.x0, a.x1, b.x0, b.x1);
    let (y0, y1) = range(a.y0, a.y1, b.y0, b.y1);
    let steps = 20;
    (1..steps).all(|i| {
        (1..steps).all(|j| {
            let x = x0 + (x1 - x0) * i as f64 / steps as f64;
            let y = y0 + (y1 - y0) * j as f64 / steps as f64;
            rects
                .iter()
                .any(|(_, r)| r.distance_to(x, y) < 1e-6 && r != a && r != b)
        })
    })
}

fn suite(name: &str, count: usize, seed: u64) -> (PathBuf, GenerateReport, Vec<Scene>) {
    let dir = out_dir(name);
    let report = run(&GenerateOptions::new(count, seed, dir.clone()));
    let scenes = report
        .scenes
        .iter()
        .map(|s| Scene::load(&s.file).unwrap())
        .collect();
    (dir, report, scenes)
}

#[test]
fn passages_are_the_base_width_plus_10_cm() {
    let (dir, report, scenes) = suite("passages", 12, 5);
    // The PR2's footprint radius is 0.43 m.
    assert!((report.passage - 0.96).abs() < 1e-9, "{}", report.passage);
    for scene in &scenes {
        let rects = footprints(scene);
        let mut narrowest = f64::INFINITY;
        for (i, (a, ra)) in rects.iter().enumerate() {
            for (b, rb) in &rects[i + 1..] {
                let d = ra.distance(rb);
                if d > 1e-4 && d < report.passage && gap_is_filled(ra, rb, &rects) {
                    continue; // e.g. a sink between two counter tops
                }
                assert!(
                    d < 1e-4 || d >= report.passage - 1e-4,
                    "{}: {a} and {b} are {d:.3} m apart",
                    scene.name
                );
                if d > 1e-4 {
                    narrowest = narrowest.min(d);
                }
            }
        }
        assert!(narrowest.is_finite(), "{}: no passage at all", scene.name);
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// Points on the boundary of an object's footprint, and whether a point is
/// inside it.
/// Whether a floor point is inside a footprint.
type Inside = Box<dyn Fn([f64; 2]) -> bool>;

fn outline(scene: &Scene, name: &str) -> (Vec<[f64; 2]>, Inside) {
    let i = scene.statics.object_index(name).unwrap();
    let model = &scene.statics.objects()[i];
    let pose = scene.initial.object_pose(name).unwrap();
    let (c, yaw) = (
        [pose.translation.x, pose.translation.y],
        pose.rotation.euler_angles().2,
    );
    match model.geometry {
        Geometry::Box { size } => {
            let (s, co) = yaw.sin_cos();
            let to_world = move |u: f64, v: f64| [c[0] + co * u - s * v, c[1] + s * u + co * v];
            let (a, b) = (size[0] / 2.0, size[1] / 2.0);
            let mut pts = Vec::new();
            for k in 0..=400 {
                let t = -1.0 + 2.0 * k as f64 / 400.0;
                pts.extend([
                    to_world(a * t, -b),
                    to_world(a * t, b),
                    to_world(-a, b * t),
                    to_world(a, b * t),
                ]);
            }
            let inside = move |p: [f64; 2]| {
                let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
                (co * dx + s * dy).abs() < a && (-s * dx + co * dy).abs() < b
            };
            (pts, Box::new(inside))
        }
        Geometry::Cylinder { radius, .. } => {
            let pts = (0..1440)
                .map(|k| {
                    let t = k as f64 * std::f64::consts::TAU / 1440.0;
                    [c[0] + radius * t.cos(), c[1] + radius * t.sin()]
                })
                .collect();
            (
                pts,
                Box::new(move |p: [f64; 2]| (p[0] - c[0]).hypot(p[1] - c[1]) < radius),
            )
        }
        _ => panic!("{name}: not a box or a cylinder"),
    }
}

#[test]
fn objects_stand_apart_on_counters() {
    let (dir, _, scenes) = suite("objects", 12, 9);
    for scene in &scenes {
        assert!(
            (3..=6).contains(&scene.objects.len()),
            "{}: {}",
            scene.name,
            scene.objects.len()
        );
        let outlines: Vec<_> = scene
            .objects
            .iter()
            .map(|o| (o.name.clone(), outline(scene, &o.name)))
            .collect();
        for t in &scene.transports {
            let surface = scene.initial.surface_region(&t.search_surface).unwrap();
            assert!(
                t.search_surface.starts_with("counter_"),
                "{}: {} on {}",
                scene.name,
                t.object,
                t.search_surface
            );
            let (pts, _) = &outlines.iter().find(|(n, _)| *n == t.object).unwrap().1;
            assert!(
                pts.iter().all(|p| surface.contains(p[0], p[1], 0.0)),
                "{}: {} hangs over its counter's edge",
                scene.name,
                t.object
            );
            let pose = scene.initial.object_pose(&t.object).unwrap();
            let o = scene.object(&t.object).unwrap();
            let bottom = pose.translation.z - o.half_height;
            assert!(
                (bottom - surface.z).abs() < 1e-3,
                "{}: {} bottom at {bottom}, surface at {}",
                scene.name,
                t.object,
                surface.z
            );
        }
        for (i, (a, (pa, ina))) in outlines.iter().enumerate() {
            for (b, (pb, inb)) in &outlines[i + 1..] {
                assert!(
                    !pa.iter().any(|p| inb(*p)) && !pb.iter().any(|p| ina(*p)),
                    "{}: {a} and {b} overlap",
                    scene.name
                );
                let d = pa
                    .iter()
                    .flat_map(|p| pb.iter().map(move |q| (p[0] - q[0]).hypot(p[1] - q[1])))
                    .fold(f64::INFINITY, f64::min);
                // The outlines are sampled to well under a millimetre.
                assert!(
                    d >= 0.0195,
                    "{}: {a} and {b} are {d:.4} m apart",
                    scene.name
                );
            }
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_robot_starts_clear_and_every_scene_loads() {
    let (dir, report, scenes) = suite("start", 12, 11);
    assert_eq!(scenes.len(), 12);
    assert_eq!(report.rejected.accept, 0);
    for scene in scenes {
        let mut scratch = scene.statics.scratch();
        let query = CollisionQuery {
            environment: true,
            objects: true,
            self_collision: true,
            ..CollisionQuery::default()
        };
        assert!(
            !scene.initial.check(&mut scratch, &query).unwrap(),
            "{}: the robot's start collides: {:?}",
            scene.name,
            scene.initial.named_pairs(&scratch)
        );
        let b = scene.initial.state().base;
        for (name, r) in footprints(&scene) {
            assert!(
                r.distance_to(b.x, b.y) > 0.43,
                "{}: the start is {:.2} m from {name}",
                scene.name,
                r.distance_to(b.x, b.y)
            );
        }
        Domain::new(scene).unwrap();
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn rejections_by_the_acceptance_check_are_counted_and_drawn_again() {
    let dir = out_dir("accept");
    let mut seen = 0;
    // Reject every scene's first candidate that loads.
    let report = generate(
        &GenerateOptions::new(3, 2, dir.clone()),
        |_: &Path| {
            seen += 1;
            Ok::<bool, std::io::Error>(seen % 2 == 0)
        },
        |_| {},
    )
    .unwrap();
    assert_eq!(report.rejected.accept, 3);
    assert_eq!(report.scenes.len(), 3);
    let e = generate(
        &GenerateOptions::new(1, 2, dir.clone()),
        |_: &Path| Err(std::io::Error::other("oracle broke")),
        |_| {},
    )
    .unwrap_err();
    assert!(matches!(e, KitchenError::Accept { .. }), "{e}");
    assert!(e.to_string().contains("oracle broke"), "{e}");
    let e = generate(
        &GenerateOptions::new(1, 2, dir.clone()),
        |_: &Path| Ok::<bool, std::io::Error>(false),
        |_| {},
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("all 200 candidates were rejected"),
        "{e}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_options_are_errors() {
    let dir = out_dir("bad");
    let e = generate(
        &GenerateOptions::new(0, 1, dir.clone()),
        |_: &Path| Ok::<bool, std::io::Error>(true),
        |_| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("count 0"), "{e}");
    let mut o = GenerateOptions::new(1, 1, dir.clone());
    o.robot = Some(dir.join("no-robot.toml"));
    let e = generate(&o, |_: &Path| Ok::<bool, std::io::Error>(true), |_| {}).unwrap_err();
    assert!(
        e.to_string()
            .contains("no-robot.toml: no such robot description file"),
        "{e}"
    );
    assert!(!dir.exists(), "a bad robot wrote the output folder");
    std::fs::write(
        std::env::temp_dir().join(format!("prospect-kitchens-{}-file", std::process::id())),
        "x",
    )
    .unwrap();
    let file = std::env::temp_dir().join(format!("prospect-kitchens-{}-file", std::process::id()));
    let e = generate(
        &GenerateOptions::new(1, 1, file.join("sub")),
        |_: &Path| Ok::<bool, std::io::Error>(true),
        |_| {},
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("cannot create the output folder"),
        "{e}"
    );
    std::fs::remove_file(file).unwrap();
}

/// TIAGo (one arm, a round base) from the installed example-robot-data;
/// skipped when PROSPECT_EXAMPLE_ROBOT_DATA is not set, unless
/// PROSPECT_REQUIRE_REFERENCES=1.
#[test]
fn tiago_kitchens_load() {
    if std::env::var_os("PROSPECT_EXAMPLE_ROBOT_DATA").is_none() {
        assert_ne!(
            std::env::var("PROSPECT_REQUIRE_REFERENCES").as_deref(),
            Ok("1"),
            "PROSPECT_EXAMPLE_ROBOT_DATA is not set"
        );
        eprintln!("skipped: PROSPECT_EXAMPLE_ROBOT_DATA is not set");
        return;
    }
    let dir = out_dir("tiago");
    let mut o = GenerateOptions::new(5, 3, dir.clone());
    o.robot =
        Some(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/robots/tiago/tiago.toml"));
    let report = run(&o);
    // TIAGo's footprint radius is 0.275 m.
    assert!((report.passage - 0.65).abs() < 1e-9, "{}", report.passage);
    for s in &report.scenes {
        let text = std::fs::read_to_string(&s.file).unwrap();
        assert!(text.contains("description = \"../"), "{text}");
        Domain::new(Scene::load(&s.file).unwrap()).unwrap();
    }
    std::fs::remove_dir_all(dir).unwrap();
}
