//! Concave environment meshes: a sink basin and a table (top and legs as
//! one mesh), made here, in each collision mode; the decomposition cache
//! (second load, unwritable folder, corrupt entry); per-link modes.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Isometry3;
use prospect_world::loader::{self, LoadStats};
use prospect_world::{
    CacheDir, CollisionMode, CollisionModel, CollisionQuery, Environment, Geometry, LinkModel,
    LoadConfig, Robot, RobotDescription, RobotModel, StaticWorld, UrdfModel, World, WorldError,
};

/// A fresh, empty folder for one test.
fn scratch_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prospect-concave-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The 12 triangles of the box from `lo` to `hi`, appended to an OBJ text.
fn obj_box(obj: &mut String, first_vertex: &mut usize, lo: [f64; 3], hi: [f64; 3]) {
    for k in 0..8 {
        let x = if k & 1 == 0 { lo[0] } else { hi[0] };
        let y = if k & 2 == 0 { lo[1] } else { hi[1] };
        let z = if k & 4 == 0 { lo[2] } else { hi[2] };
        obj.push_str(&format!("v {x} {y} {z}\n"));
    }
    // Outward-facing quads of the corners 0..8 (bit 0: x, bit 1: y, bit 2: z).
    const QUADS: [[usize; 4]; 6] = [
        [0, 2, 3, 1], // -z
        [4, 5, 7, 6], // +z
        [0, 1, 5, 4], // -y
        [2, 6, 7, 3], // +y
        [0, 4, 6, 2], // -x
        [1, 3, 7, 5], // +x
    ];
    let b = *first_vertex + 1; // OBJ indices start at 1
    for [a, c, d, e] in QUADS {
        obj.push_str(&format!("f {} {} {}\n", b + a, b + c, b + d));
        obj.push_str(&format!("f {} {} {}\n", b + a, b + d, b + e));
    }
    *first_vertex += 8;
}

/// An OBJ of the union of boxes `(lo, hi)`.
fn obj_of(boxes: &[([f64; 3], [f64; 3])]) -> String {
    let mut obj = String::new();
    let mut n = 0;
    for (lo, hi) in boxes {
        obj_box(&mut obj, &mut n, *lo, *hi);
    }
    obj
}

/// A sink basin 1 m × 1 m, 0.5 m high, centred on x = y = 0: a 10 cm bottom
/// and 10 cm walls around a basin 0.8 m × 0.8 m, 0.4 m deep.
fn basin() -> String {
    obj_of(&[
        ([-0.5, -0.5, 0.0], [0.5, 0.5, 0.1]),
        ([-0.5, -0.5, 0.1], [-0.4, 0.5, 0.5]),
        ([0.4, -0.5, 0.1], [0.5, 0.5, 0.5]),
        ([-0.4, -0.5, 0.1], [0.4, -0.4, 0.5]),
        ([-0.4, 0.4, 0.1], [0.4, 0.5, 0.5]),
    ])
}

/// A table 1.2 m × 0.8 m, 0.75 m high, centred on x = 3, y = 0: a 5 cm top
/// on four 6 cm legs.
fn table() -> String {
    let leg = |x: f64, y: f64| ([x - 0.03, y - 0.03, 0.0], [x + 0.03, y + 0.03, 0.7]);
    obj_of(&[
        ([2.4, -0.4, 0.7], [3.6, 0.4, 0.75]),
        leg(2.45, -0.35),
        leg(3.55, -0.35),
        leg(2.45, 0.35),
        leg(3.55, 0.35),
    ])
}

/// A kitchen URDF in `dir` with the links `sink` and `table`, their meshes
/// written beside it.
fn kitchen(dir: &Path) -> PathBuf {
    std::fs::write(dir.join("basin.obj"), basin()).unwrap();
    std::fs::write(dir.join("table.obj"), table()).unwrap();
    let link = |name: &str, mesh: &str| {
        format!(
            r#"<link name="{name}"><collision><geometry><mesh filename="{mesh}"/></geometry></collision></link>"#
        )
    };
    let urdf = format!(
        r#"<robot name="concave"><link name="world"/>{}{}
<joint name="sink_joint" type="fixed"><parent link="world"/><child link="sink"/></joint>
<joint name="table_joint" type="fixed"><parent link="world"/><child link="table"/></joint>
</robot>"#,
        link("sink", "basin.obj"),
        link("table", "table.obj"),
    );
    let file = dir.join("kitchen.urdf");
    std::fs::write(&file, urdf).unwrap();
    file
}

fn config(mode: CollisionMode, cache: &Path) -> LoadConfig {
    LoadConfig {
        collision: mode,
        cache: CacheDir::At(cache.to_path_buf()),
        ..LoadConfig::default()
    }
}

fn load(urdf: &Path, config: &LoadConfig) -> (Environment, LoadStats) {
    let (model, stats) = loader::read_urdf(urdf, config).unwrap();
    let model = RobotModel::new(model, config.collision_config()).unwrap();
    (Environment::new(&model, &[]).unwrap(), stats)
}

/// Whether a 6 cm cube centred at `(x, y, z)` collides with `env`.
fn cube_collides(env: Environment, [x, y, z]: [f64; 3]) -> bool {
    let cube = UrdfModel {
        name: "cube".into(),
        links: vec![LinkModel {
            name: "cube".into(),
            collisions: vec![CollisionModel {
                origin: Isometry3::translation(0.0, 0.0, z),
                geometry: Geometry::Box {
                    size: [0.06, 0.06, 0.06],
                },
            }],
        }],
        ..Default::default()
    };
    let robot = Robot::new(
        RobotModel::new(cube, CollisionMode::Convex).unwrap(),
        RobotDescription::default(),
        "cube.toml".as_ref(),
    )
    .unwrap();
    let statics = Arc::new(StaticWorld::new(robot, env, vec![]).unwrap());
    let mut world = World::new(statics.clone());
    let mut scratch = statics.scratch();
    world.set_base(x, y, 0.0).unwrap();
    world.check(&mut scratch, &CollisionQuery::robot()).unwrap()
}

/// In the basin, 10 cm above its bottom.
const IN_BASIN: [f64; 3] = [0.0, 0.0, 0.25];
/// Under the table top, between its legs.
const UNDER_TABLE: [f64; 3] = [3.0, 0.0, 0.3];
/// Inside the basin's wall, wholly (the wall is 10 cm thick).
const IN_WALL: [f64; 3] = [0.45, 0.0, 0.3];
/// Across the table top's edge.
const ACROSS_TABLE_EDGE: [f64; 3] = [3.6, 0.0, 0.72];

#[test]
fn concavities_are_solid_only_under_convex_hulls() {
    let dir = scratch_dir("modes");
    let urdf = kitchen(&dir);
    let cache = dir.join("cache");
    let at =
        |mode: CollisionMode, p: [f64; 3]| cube_collides(load(&urdf, &config(mode, &cache)).0, p);
    // The hulls fill the basin and the space under the table.
    assert!(at(CollisionMode::Convex, IN_BASIN));
    assert!(at(CollisionMode::Convex, UNDER_TABLE));
    for mode in [CollisionMode::Decomposition, CollisionMode::Mesh] {
        assert!(!at(mode, IN_BASIN), "{mode:?}");
        assert!(!at(mode, UNDER_TABLE), "{mode:?}");
        assert!(at(mode, ACROSS_TABLE_EDGE), "{mode:?}");
    }
    // A decomposition's parts are solid; a triangle mesh is only its surface.
    assert!(at(CollisionMode::Convex, IN_WALL));
    assert!(at(CollisionMode::Decomposition, IN_WALL));
    assert!(!at(CollisionMode::Mesh, IN_WALL));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn surfaces_are_the_same_in_every_mode() {
    let dir = scratch_dir("surfaces");
    let urdf = kitchen(&dir);
    let cache = dir.join("cache");
    let convex = load(&urdf, &config(CollisionMode::Convex, &cache)).0;
    let expected = convex.surface_region("table").unwrap().clone();
    assert!((expected.z - 0.75).abs() < 1e-6, "{expected:?}");
    for mode in [CollisionMode::Decomposition, CollisionMode::Mesh] {
        let env = load(&urdf, &config(mode, &cache)).0;
        let t = env.surface_region("table").unwrap();
        assert!((t.z - expected.z).abs() < 1e-5, "{mode:?}: {t:?}");
        for k in 0..2 {
            assert!(
                (t.center[k] - expected.center[k]).abs() < 1e-5,
                "{mode:?}: {t:?}"
            );
            assert!(
                (t.half_extents[k] - expected.half_extents[k]).abs() < 1e-5,
                "{mode:?}: {t:?}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every part's vertices of every shape of `env`, for comparing loads.
fn part_vertices(env: &Environment) -> Vec<Vec<[f32; 3]>> {
    let mut out = Vec::new();
    for s in env.shapes() {
        let c = s.shape.as_compound().unwrap(); // a decomposition
        for (_, part) in c.shapes() {
            let h = part.as_convex_polyhedron().unwrap();
            out.push(h.points().iter().map(|p| [p.x, p.y, p.z]).collect());
        }
    }
    out
}

#[test]
fn a_second_load_reads_the_decompositions_from_the_cache() {
    let dir = scratch_dir("cached");
    let urdf = kitchen(&dir);
    let cfg = config(CollisionMode::Decomposition, &dir.join("cache"));
    let (first, stats) = load(&urdf, &cfg);
    assert_eq!(
        (stats.decompositions_computed, stats.decompositions_cached),
        (2, 0)
    );
    assert!(
        stats.cache_problems.is_empty(),
        "{:?}",
        stats.cache_problems
    );
    let entries = std::fs::read_dir(dir.join("cache/decompositions"))
        .unwrap()
        .count();
    assert_eq!(entries, 2);
    let (second, stats) = load(&urdf, &cfg);
    assert_eq!(
        (stats.decompositions_computed, stats.decompositions_cached),
        (0, 2)
    );
    assert!(
        stats.cache_problems.is_empty(),
        "{:?}",
        stats.cache_problems
    );
    assert_eq!(part_vertices(&first), part_vertices(&second));
    // Another scale is another mesh: not the cached entry.
    let scaled = std::fs::read_to_string(&urdf).unwrap().replace(
        r#"filename="basin.obj""#,
        r#"filename="basin.obj" scale="2 2 2""#,
    );
    std::fs::write(&urdf, scaled).unwrap();
    let (_, stats) = load(&urdf, &cfg);
    assert_eq!(
        (stats.decompositions_computed, stats.decompositions_cached),
        (1, 1)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_cache_that_cannot_be_written_does_not_fail_the_load() {
    let dir = scratch_dir("unwritable");
    let urdf = kitchen(&dir);
    // A file where the cache folder should be: nothing can be created in it.
    let not_a_folder = dir.join("cache");
    std::fs::write(&not_a_folder, "a file").unwrap();
    let cfg = config(CollisionMode::Decomposition, &not_a_folder);
    let (env, stats) = load(&urdf, &cfg);
    assert_eq!(stats.decompositions_computed, 2);
    let unwritten = stats
        .cache_problems
        .iter()
        .filter(|p| p.contains("cannot write the cache entry"))
        .count();
    assert_eq!(unwritten, 2, "{:?}", stats.cache_problems);
    assert!(!cube_collides(env, IN_BASIN));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_corrupt_cache_entry_is_computed_again() {
    let dir = scratch_dir("corrupt");
    let urdf = kitchen(&dir);
    let cfg = config(CollisionMode::Decomposition, &dir.join("cache"));
    let (first, _) = load(&urdf, &cfg);
    let entries: Vec<PathBuf> = std::fs::read_dir(dir.join("cache/decompositions"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    // One entry with a flipped byte, the other cut short.
    let mut bytes = std::fs::read(&entries[0]).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 0x40;
    std::fs::write(&entries[0], &bytes).unwrap();
    let bytes = std::fs::read(&entries[1]).unwrap();
    std::fs::write(&entries[1], &bytes[..bytes.len() / 3]).unwrap();
    let (second, stats) = load(&urdf, &cfg);
    assert_eq!(
        (stats.decompositions_computed, stats.decompositions_cached),
        (2, 0)
    );
    assert_eq!(stats.cache_problems.len(), 2, "{:?}", stats.cache_problems);
    assert!(
        stats
            .cache_problems
            .iter()
            .all(|p| p.contains("corrupt cache entry")),
        "{:?}",
        stats.cache_problems
    );
    assert_eq!(part_vertices(&first), part_vertices(&second));
    // Repaired: the third load reads both.
    let (_, stats) = load(&urdf, &cfg);
    assert_eq!(stats.decompositions_cached, 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn links_choose_their_own_mode() {
    let dir = scratch_dir("per-link");
    let urdf = kitchen(&dir);
    let mut cfg = config(CollisionMode::Convex, &dir.join("cache"));
    cfg.link_collision
        .insert("sink".into(), CollisionMode::Decomposition);
    let (env, stats) = load(&urdf, &cfg);
    assert_eq!(stats.decompositions_computed, 1);
    let describe = |link: &str| {
        let i = env.link_names().iter().position(|l| l == link).unwrap() as u32;
        let s = env.shapes().iter().find(|s| s.link == i).unwrap();
        (
            s.shape.as_compound().is_some(),
            s.shape.as_convex_polyhedron().is_some(),
        )
    };
    assert_eq!(describe("sink"), (true, false));
    assert_eq!(describe("table"), (false, true));
    // The sink is open, the table's hull solid.
    assert!(!cube_collides(load(&urdf, &cfg).0, IN_BASIN));
    assert!(cube_collides(load(&urdf, &cfg).0, UNDER_TABLE));
    cfg.link_collision
        .insert("no_such_link".into(), CollisionMode::Mesh);
    let e = loader::read_urdf(&urdf, &cfg).unwrap_err();
    assert!(
        matches!(e, WorldError::UnknownCollisionLink { .. }),
        "{e:?}"
    );
    let message = e.to_string();
    assert!(
        message.contains("kitchen.urdf") && message.contains("\"no_such_link\""),
        "{message}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn decomposition_without_the_loader() {
    // A mesh given in code decomposes too (no cache: nothing is read or written).
    let dir = scratch_dir("in-code");
    std::fs::write(dir.join("basin.obj"), basin()).unwrap();
    let mesh = {
        let urdf = kitchen(&dir);
        let (model, _) = loader::read_urdf(&urdf, &config(CollisionMode::Convex, &dir)).unwrap();
        model.links[1].collisions[0].geometry.clone()
    };
    assert!(matches!(mesh, Geometry::Mesh(_)));
    let shape =
        prospect_world::shape::Shape::new(&mesh, CollisionMode::Decomposition, "basin").unwrap();
    assert!(
        shape.describe().ends_with("convex parts"),
        "{}",
        shape.describe()
    );
    let Geometry::Mesh(data) = &mesh else {
        unreachable!()
    };
    let parts = prospect_world::shape::convex_parts(data).unwrap();
    assert!(parts.len() >= 5, "{} parts", parts.len());
    std::fs::remove_dir_all(&dir).unwrap();
}
