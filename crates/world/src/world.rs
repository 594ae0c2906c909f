//! `World`: the [`StaticWorld`] (robot, environment, object models: all
//! geometry, built once, shared by `Arc`) plus a small [`WorldState`] that a
//! [`World::fork`] copies.

use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::Isometry3;

use crate::collision::{self, Body, CollisionQuery, CollisionScratch};
use crate::convert::iso_from_planar;
use crate::environment::Environment;
use crate::error::{WorldError, finite};
use crate::object::ObjectModel;
use crate::robot::Robot;
use crate::state::{Attachment, BasePose, ObjectState, WorldState};
use crate::surface::SupportSurface;

/// Everything that does not change during a projection.
#[derive(Debug)]
pub struct StaticWorld {
    robot: Robot,
    environment: Environment,
    objects: Vec<ObjectModel>,
    object_index: HashMap<String, usize>,
}

impl StaticWorld {
    /// A static world; object names must be unique.
    pub fn new(
        robot: Robot,
        environment: Environment,
        objects: Vec<ObjectModel>,
    ) -> Result<StaticWorld, WorldError> {
        let mut object_index = HashMap::new();
        for (i, o) in objects.iter().enumerate() {
            if object_index.insert(o.name.clone(), i).is_some() {
                return Err(WorldError::DuplicateObject {
                    object: o.name.clone(),
                });
            }
        }
        Ok(StaticWorld {
            robot,
            environment,
            objects,
            object_index,
        })
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The environment.
    pub fn environment(&self) -> &Environment {
        &self.environment
    }

    /// The object models.
    pub fn objects(&self) -> &[ObjectModel] {
        &self.objects
    }

    /// The index of object `name`.
    pub fn object_index(&self, name: &str) -> Result<usize, WorldError> {
        self.object_index
            .get(name)
            .copied()
            .ok_or_else(|| WorldError::UnknownObject {
                object: name.to_string(),
            })
    }

    /// The name of a body, for reports.
    pub fn body_name(&self, body: Body) -> &str {
        match body {
            Body::RobotLink(l) => self.robot.link_name(l),
            Body::Object(o) => self.objects.get(o).map_or("?", |o| o.name.as_str()),
            Body::Environment(l) => self.environment.link_name(l),
        }
    }

    /// A fresh collision scratch for this world.
    pub fn scratch(&self) -> CollisionScratch {
        CollisionScratch::new(&self.robot, self.objects.len())
    }
}

/// A named colliding pair: `(kind, name)` of each side, kind being `robot`,
/// `object` or `environment`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NamedPair {
    /// The first body: kind and name.
    pub a: (&'static str, String),
    /// The second body: kind and name.
    pub b: (&'static str, String),
}

fn kind(b: Body) -> &'static str {
    match b {
        Body::RobotLink(_) => "robot",
        Body::Object(_) => "object",
        Body::Environment(_) => "environment",
    }
}

/// A world: shared static geometry plus its own dynamic state.
///
/// ```no_run
/// use std::{path::Path, sync::Arc};
/// use prospect_world::{loader, CollisionQuery, Geometry, ObjectModel, StaticWorld, World};
/// # fn main() -> Result<(), prospect_world::WorldError> {
/// let robot = loader::load_robot(Path::new("assets/robots/pr2/pr2.toml"))?;
/// let kitchen = loader::load_environment(Path::new("assets/kitchen/kitchen.urdf"), &Default::default())?;
/// let milk = ObjectModel::new("milk-1", "milk", Geometry::Box { size: [0.06, 0.09, 0.2] })?;
/// let statics = Arc::new(StaticWorld::new(robot, kitchen, vec![milk])?);
/// let mut world = World::new(statics.clone());
/// world.set_base(1.0, 0.5, 0.0)?;
/// let mut fork = world.fork();              // sub-µs: only the state is copied
/// fork.set_joint("torso_lift_joint", 0.2)?;
/// let mut scratch = statics.scratch();
/// if fork.check(&mut scratch, &CollisionQuery::robot())? {
///     for pair in fork.named_pairs(&scratch) { println!("{pair:?}"); }
/// }
/// # Ok(()) }
/// ```
#[derive(Debug, Clone)]
pub struct World {
    statics: Arc<StaticWorld>,
    state: WorldState,
}

impl World {
    /// A world in the robot's default configuration at the origin, every
    /// object at the origin (place them with [`set_object_pose`](Self::set_object_pose)).
    pub fn new(statics: Arc<StaticWorld>) -> World {
        let state = WorldState {
            base: BasePose::default(),
            q: statics.robot.default_configuration().to_vec(),
            objects: vec![
                ObjectState {
                    pose: Isometry3::identity(),
                    attached: None,
                };
                statics.objects.len()
            ],
        };
        World { statics, state }
    }

    /// A copy that shares the static world and owns a copy of the state.
    #[inline]
    pub fn fork(&self) -> World {
        self.clone()
    }

    /// The static world.
    pub fn statics(&self) -> &Arc<StaticWorld> {
        &self.statics
    }

    /// The dynamic state.
    pub fn state(&self) -> &WorldState {
        &self.state
    }

    /// Replaces the dynamic state (e.g. to restore a saved one); it must fit
    /// the static world (one configuration entry per variable, one entry per
    /// object, finite numbers).
    pub fn set_state(&mut self, state: WorldState) -> Result<(), WorldError> {
        let robot = &self.statics.robot;
        if state.q.len() != robot.variable_count()
            || state.objects.len() != self.statics.objects.len()
        {
            return Err(WorldError::InvalidGeometry {
                what: "world state".into(),
                message: format!(
                    "has {} joint values and {} objects, the world {} and {}",
                    state.q.len(),
                    state.objects.len(),
                    robot.variable_count(),
                    self.statics.objects.len()
                ),
            });
        }
        for (i, v) in state.q.iter().enumerate() {
            finite(|| format!("world state: q[{i}]"), *v)?;
        }
        for v in [state.base.x, state.base.y, state.base.yaw] {
            finite(|| "world state: base pose".into(), v)?;
        }
        self.state = state;
        Ok(())
    }

    /// Places the robot's base at `(x, y, yaw)`.
    pub fn set_base(&mut self, x: f64, y: f64, yaw: f64) -> Result<(), WorldError> {
        self.state.base = BasePose {
            x: finite(|| "base pose x".into(), x)?,
            y: finite(|| "base pose y".into(), y)?,
            yaw: finite(|| "base pose yaw".into(), yaw)?,
        };
        Ok(())
    }

    /// Sets one joint.
    pub fn set_joint(&mut self, name: &str, value: f64) -> Result<(), WorldError> {
        self.statics.robot.set_joint(&mut self.state.q, name, value)
    }

    /// Sets several joints; nothing changes if one of them is unknown or
    /// not finite.
    pub fn set_joints(&mut self, joints: &[(&str, f64)]) -> Result<(), WorldError> {
        let mut q = self.state.q.clone();
        for (name, value) in joints {
            self.statics.robot.set_joint(&mut q, name, *value)?;
        }
        self.state.q = q;
        Ok(())
    }

    /// The value of joint `name`.
    pub fn joint(&self, name: &str) -> Result<f64, WorldError> {
        let i = self.statics.robot.variable(name)?;
        Ok(self.state.q[i])
    }

    /// Places object `name` at `pose` (detaching it if it was attached).
    pub fn set_object_pose(&mut self, name: &str, pose: Isometry3<f64>) -> Result<(), WorldError> {
        let i = self.statics.object_index(name)?;
        check_pose(|| format!("object \"{name}\" pose"), &pose)?;
        self.state.objects[i] = ObjectState {
            pose,
            attached: None,
        };
        Ok(())
    }

    /// The world pose of link `name` in the current state.
    pub fn link_pose(&self, name: &str) -> Result<Isometry3<f64>, WorldError> {
        self.link_pose_at(&self.state.q, name)
    }

    /// The world pose of robot link `name` if the robot's joints were at
    /// `q` (one value per variable) and its base where it is now: for
    /// trying a joint value without forking the world.
    pub fn link_pose_at(&self, q: &[f64], name: &str) -> Result<Isometry3<f64>, WorldError> {
        let robot = &self.statics.robot;
        let l = robot.model().require_link(name)?;
        let root = iso_from_planar(self.state.base.x, self.state.base.y, self.state.base.yaw);
        robot
            .model()
            .tree()
            .fk_link(q, &root, l)
            .map_err(|e| WorldError::Kinematics {
                file: robot.model().file().to_path_buf(),
                message: e.to_string(),
            })
    }

    /// The current world pose of object `name` (following its link if
    /// attached).
    pub fn object_pose(&self, name: &str) -> Result<Isometry3<f64>, WorldError> {
        let i = self.statics.object_index(name)?;
        let st = self.state.objects[i];
        match st.attached {
            None => Ok(st.pose),
            Some(a) => Ok(self.link_pose(self.statics.robot.link_name(a.link))? * a.relative),
        }
    }

    /// Attaches object `object` to robot link `link`, keeping its current
    /// world pose.
    pub fn attach(&mut self, object: &str, link: &str) -> Result<(), WorldError> {
        let i = self.statics.object_index(object)?;
        let l = self.statics.robot.model().require_link(link)?;
        let pose = self.object_pose(object)?;
        let relative = self.link_pose(link)?.inv_mul(&pose);
        self.state.objects[i] = ObjectState {
            pose,
            attached: Some(Attachment { link: l, relative }),
        };
        Ok(())
    }

    /// Detaches object `object`, leaving it where it is.
    pub fn detach(&mut self, object: &str) -> Result<(), WorldError> {
        let i = self.statics.object_index(object)?;
        let pose = self.object_pose(object)?;
        self.state.objects[i] = ObjectState {
            pose,
            attached: None,
        };
        Ok(())
    }

    /// Runs a collision query; the pairs are in `scratch.pairs()` (see
    /// [`named_pairs`](Self::named_pairs)).
    pub fn check(
        &self,
        scratch: &mut CollisionScratch,
        query: &CollisionQuery,
    ) -> Result<bool, WorldError> {
        let s = &*self.statics;
        scratch.update(&s.robot, &s.objects, &self.state)?;
        Ok(collision::check(
            &s.robot,
            &s.environment,
            &s.objects,
            &self.state,
            scratch,
            query,
        ))
    }

    /// The pairs of the last query on `scratch`, by name.
    pub fn named_pairs(&self, scratch: &CollisionScratch) -> Vec<NamedPair> {
        scratch
            .pairs()
            .iter()
            .map(|p| NamedPair {
                a: (kind(p.a), self.statics.body_name(p.a).to_string()),
                b: (kind(p.b), self.statics.body_name(p.b).to_string()),
            })
            .collect()
    }

    /// The support surface `name` of the environment.
    pub fn surface_region(&self, name: &str) -> Result<&SupportSurface, WorldError> {
        self.statics.environment.surface_region(name)
    }
}

/// Checks that a pose is finite.
pub(crate) fn check_pose(
    what: impl Fn() -> String,
    pose: &Isometry3<f64>,
) -> Result<(), WorldError> {
    for v in pose
        .translation
        .vector
        .iter()
        .chain(pose.rotation.coords.iter())
    {
        finite(&what, *v)?;
    }
    Ok(())
}
