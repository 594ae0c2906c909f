//! Loading the small test robot: every mesh format, scale, COLLADA units and
//! up axis, mimic joints, the description.

use prospect_world::{LoadConfig, loader};

use crate::data;

#[test]
fn arm_loads_with_every_mesh_format() {
    let robot = loader::load_robot(&data("arm.toml")).unwrap();
    let m = robot.model();
    assert_eq!(m.links().len(), 8);
    // base, upper, stl, obj, dae, finger_a, finger_b have shapes; tool has none.
    assert_eq!(robot.bodies().len(), 7);
    let aabb_of = |name: &str| {
        let l = m.link_index(name).unwrap();
        robot.bodies()[robot.body_of_link(l).unwrap()].local_aabb
    };
    // STL scaled by 2: legs of 0.2 m.
    assert!((aabb_of("stl_link").maxs.x - 0.2).abs() < 1e-5);
    // OBJ as is (its missing .mtl is ignored).
    assert!((aabb_of("obj_link").maxs.z - 0.1).abs() < 1e-5);
    // DAE in centimetres with Y up: 10 cm legs; the file's +y leg is +z, its +z leg is -y.
    let dae = aabb_of("dae_link");
    assert!((dae.maxs.z - 0.1).abs() < 1e-5, "{dae:?}");
    assert!((dae.mins.y + 0.1).abs() < 1e-5, "{dae:?}");
    assert!((dae.maxs.x - 0.1).abs() < 1e-5, "{dae:?}");
    // The mimic finger is not a variable; the park pose is the default.
    assert!(robot.variable("finger_b_joint").is_err());
    let q = robot.default_configuration();
    assert_eq!(q.len(), 2);
    assert_eq!(q[robot.variable("shoulder").unwrap()], 0.3);
    assert_eq!(robot.arm("main").unwrap().chain.dof(), 1);
}

#[test]
fn robot_without_description_loads() {
    let config = LoadConfig {
        package_paths: vec![data("")],
        ..LoadConfig::default()
    };
    let robot = loader::load_robot_urdf(&data("arm.urdf"), &config).unwrap();
    assert!(robot.arms().is_empty());
    assert_eq!(robot.bodies().len(), 7);
}

#[test]
fn exact_meshes_on_request() {
    let config = LoadConfig {
        package_paths: vec![data("")],
        collision: prospect_world::CollisionMode::Mesh,
        ..LoadConfig::default()
    };
    let model = loader::load_robot_model(&data("arm.urdf"), &config).unwrap();
    let l = model.link_index("stl_link").unwrap();
    assert_eq!(
        model.links()[l].shapes[0].1.shape.shape_type(),
        parry3d::shape::ShapeType::TriMesh
    );
}

#[test]
fn room_surfaces() {
    let env = loader::load_environment(&data("room.urdf"), &LoadConfig::default()).unwrap();
    let table = env.surface_region("table").unwrap();
    assert!((table.z - 0.75).abs() < 1e-6);
    assert!((table.center[0] - 1.0).abs() < 1e-6 && table.center[1].abs() < 1e-6);
    assert!(table.contains(1.2, 0.4, 0.05));
    assert!(!table.contains(1.4, 0.0, 0.0));
    assert!(env.surface_region("nowhere").is_err());
}
