//! The built-in kitchen with the example's drawer: the handle where the
//! URDF puts it, at each stage of the pull.

use prospect_example_drawer::{DrawerError, HANDLE, Kitchen, PULL, builtin_files};

#[test]
fn the_handle_moves_along_the_drawer_joint() {
    let kitchen = Kitchen::builtin().unwrap();
    let closed = kitchen.handle(0).translation.vector;
    // Joint origin (1.23, 0.50, 0.72), handle 4.5 cm in front of it.
    assert!((closed - nalgebra::Vector3::new(1.185, 0.5, 0.72)).norm() < 1e-9);
    assert!((kitchen.pull_direction() + nalgebra::Vector3::x()).norm() < 1e-9);
    for (k, opening) in PULL.iter().enumerate() {
        let moved = kitchen.handle(k + 1).translation.vector - closed;
        assert!(
            (moved + nalgebra::Vector3::x() * *opening).norm() < 1e-9,
            "stage {}",
            k + 1
        );
    }
    assert_eq!(kitchen.arms(), ["right", "left"]);
}

#[test]
fn a_drawer_file_without_the_handle_is_an_error_that_names_it() {
    let (robot, kitchen, _) = builtin_files();
    let dir = std::env::temp_dir().join(format!("prospect-drawer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("no_handle.urdf");
    std::fs::write(
        &file,
        r#"<robot name="d">
  <link name="sink_drawer"/>
  <joint name="sink_drawer_joint" type="prismatic">
    <parent link="sink_area"/><child link="sink_drawer"/>
    <axis xyz="-1 0 0"/><limit lower="0" upper="0.4" effort="1" velocity="1"/>
  </joint>
</robot>"#,
    )
    .unwrap();
    let err = Kitchen::load(&robot, &kitchen, &file).unwrap_err();
    assert!(
        matches!(&err, DrawerError::Missing { name, .. } if name == HANDLE),
        "{err}"
    );
    assert!(
        err.to_string().contains("no link \"sink_drawer_handle\""),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
