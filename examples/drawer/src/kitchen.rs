//! The static part of the domain: the built-in kitchen with a drawer in its
//! sink cabinet, and the PR2, loaded once and shared by every run.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use prospect_world::loader::{LoadConfig, load_robot, read_urdf};
use prospect_world::{CollisionMode, Environment, JointKind, RobotModel, StaticWorld};

use crate::DrawerError;

/// The drawer's link (its front panel and box), in `assets/drawer.urdf`.
pub const DRAWER: &str = "sink_drawer";
/// The drawer's prismatic joint.
pub const DRAWER_JOINT: &str = "sink_drawer_joint";
/// The handle's link.
pub const HANDLE: &str = "sink_drawer_handle";
/// How far pulling opens the drawer at each of its key poses (metres).
pub const PULL: [f64; 3] = [0.1, 0.2, 0.3];
/// How far before the handle the gripper approaches from (metres).
pub const APPROACH: f64 = 0.1;

/// The kitchen with its drawer, and the robot, once per drawer opening:
/// stage 0 closed, stage `k` opened by `PULL[k - 1]`. The environment is
/// static geometry (one BVH each), so a drawer that moves is one static
/// world per key pose of the motion; every world has the same robot.
#[derive(Debug)]
pub struct Kitchen {
    worlds: Vec<Arc<StaticWorld>>,
    /// The handle's pose at each stage, from the URDF.
    handles: Vec<Isometry3<f64>>,
    /// Environment link indices of the drawer and its handle.
    drawer_links: Vec<usize>,
    /// The robot's arms, by name.
    arms: Vec<String>,
}

/// The files of the built-in domain: the PR2 and the kitchen from the
/// repository's `assets/`, the drawer from this example's.
pub fn builtin_files() -> (PathBuf, PathBuf, PathBuf) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    (
        root.join("../../assets/robots/pr2/pr2.toml"),
        root.join("../../assets/kitchen/kitchen.urdf"),
        root.join("assets/drawer.urdf"),
    )
}

impl Kitchen {
    /// The PR2 in the built-in kitchen with the example's drawer.
    pub fn builtin() -> Result<Arc<Kitchen>, DrawerError> {
        let (robot, kitchen, drawer) = builtin_files();
        Kitchen::load(&robot, &kitchen, &drawer)
    }

    /// The robot of description `robot` in the environment `kitchen` (a
    /// URDF) with the links and joints of `drawer` (a URDF whose joint
    /// hangs the drawer on a kitchen link) added.
    pub fn load(robot: &Path, kitchen: &Path, drawer: &Path) -> Result<Arc<Kitchen>, DrawerError> {
        let config = LoadConfig::default();
        let (mut urdf, _) = read_urdf(kitchen, &config)?;
        let (extra, _) = read_urdf(drawer, &config)?;
        let missing = |what, name: &str| DrawerError::Missing {
            file: drawer.to_path_buf(),
            what,
            name: name.to_owned(),
        };
        if !extra
            .joints
            .iter()
            .any(|j| j.name == DRAWER_JOINT && j.kind == JointKind::Prismatic)
        {
            return Err(missing("prismatic joint", DRAWER_JOINT));
        }
        for link in [DRAWER, HANDLE] {
            if !extra.links.iter().any(|l| l.name == link) {
                return Err(missing("link", link));
            }
        }
        urdf.links.extend(extra.links);
        urdf.joints.extend(extra.joints);
        let model = RobotModel::new(urdf, CollisionMode::Convex)?;
        let mut worlds = Vec::new();
        let mut handles = Vec::new();
        for opening in std::iter::once(0.0).chain(PULL) {
            let environment = Environment::new(&model, &[(DRAWER_JOINT, opening)])?;
            handles.push(*environment.link_pose(HANDLE)?);
            let robot = load_robot(robot)?;
            worlds.push(Arc::new(StaticWorld::new(robot, environment, Vec::new())?));
        }
        let first = &worlds[0];
        let names = first.environment().link_names();
        let drawer_links = names
            .iter()
            .enumerate()
            .filter(|(_, n)| *n == DRAWER || *n == HANDLE)
            .map(|(i, _)| i)
            .collect();
        let arms: Vec<String> = first
            .robot()
            .arms()
            .iter()
            .map(|a| a.description.name.clone())
            .collect();
        if arms.is_empty() {
            return Err(DrawerError::NoArm {
                file: robot.to_path_buf(),
            });
        }
        Ok(Arc::new(Kitchen {
            worlds,
            handles,
            drawer_links,
            arms,
        }))
    }

    /// The static world with the drawer at `stage` (0 closed, `k` opened
    /// by `PULL[k - 1]`; clamped to the last).
    pub fn world(&self, stage: usize) -> &Arc<StaticWorld> {
        &self.worlds[stage.min(self.worlds.len() - 1)]
    }

    /// The handle's world pose with the drawer at `stage`.
    pub fn handle(&self, stage: usize) -> Isometry3<f64> {
        self.handles[stage.min(self.handles.len() - 1)]
    }

    /// The direction the drawer opens in (horizontal, unit): from the
    /// closed handle to the opened one.
    pub fn pull_direction(&self) -> Vector3<f64> {
        let mut d = self.handle(PULL.len()).translation.vector - self.handle(0).translation.vector;
        d.z = 0.0;
        d.try_normalize(1e-9).unwrap_or_else(|| -Vector3::x())
    }

    /// The tool pose that grasps the handle at `stage`: the tool's x axis
    /// points into the drawer (against the pull), its fingers close
    /// vertically around the horizontal bar.
    pub fn grasp(&self, stage: usize) -> Isometry3<f64> {
        let handle = self.handle(stage);
        let into = -self.pull_direction();
        let yaw = into.y.atan2(into.x);
        let orientation = UnitQuaternion::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, yaw);
        Isometry3::from_parts(handle.translation, orientation)
    }

    /// The tool pose before grasping the handle at `stage`: [`APPROACH`]
    /// back along the pull.
    pub fn pre_grasp(&self, stage: usize) -> Isometry3<f64> {
        let mut pose = self.grasp(stage);
        pose.translation.vector += self.pull_direction() * APPROACH;
        pose
    }

    /// Whether environment link `link` is the drawer or its handle (what
    /// the gripper holding the handle may touch).
    pub fn is_drawer_link(&self, link: usize) -> bool {
        self.drawer_links.contains(&link)
    }

    /// The robot's arms, by name.
    pub fn arms(&self) -> &[String] {
        &self.arms
    }
}
