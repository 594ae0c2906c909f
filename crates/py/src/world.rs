//! `prospect.World`: a robot in an environment, its state (base pose and
//! joints), collision queries naming the colliding pairs, and forks.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{AllowTypeChange, PyArray2, PyArrayLike2};
use prospect_world::{
    CollisionQuery, CollisionScratch, Environment, LoadConfig, StaticWorld, World, loader,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{pose_from_view, pose_to_array};
use crate::errors::Error;
use crate::kinematics::PyRobot;

/// One side of a colliding pair: `(kind, name)`, kind being `"robot"`,
/// `"object"` or `"environment"`.
type Side = (&'static str, String);

/// A robot standing in an environment (a fixed-base URDF such as a
/// kitchen): `World(robot, environment=None, package_dirs=[])`.
///
/// The static geometry is shared by every fork; a fork copies only the
/// state (base pose and joints).
#[pyclass(module = "prospect", name = "World")]
pub struct PyWorld {
    robot: Py<PyRobot>,
    world: World,
    scratch: CollisionScratch,
}

impl PyWorld {
    /// A Python world over `world`, whose robot is `robot`.
    pub fn from_world(robot: Py<PyRobot>, world: World) -> PyWorld {
        let scratch = world.statics().scratch();
        PyWorld {
            robot,
            world,
            scratch,
        }
    }

    fn query(
        environment: bool,
        objects: bool,
        self_collision: bool,
        margin: f32,
    ) -> Result<CollisionQuery, Error> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(Error::Value(format!(
                "margin must be finite and >= 0, got {margin}"
            )));
        }
        Ok(CollisionQuery {
            environment,
            objects,
            self_collision,
            objects_environment: false,
            margin,
            ..CollisionQuery::default()
        })
    }
}

#[pymethods]
impl PyWorld {
    /// A world of `robot` (its default configuration, base at the origin) in
    /// the environment URDF `environment` (`None`: empty space).
    #[new]
    #[pyo3(signature = (robot, environment=None, package_dirs=Vec::new()))]
    fn new(
        py: Python<'_>,
        robot: Bound<'_, PyRobot>,
        environment: Option<PathBuf>,
        package_dirs: Vec<PathBuf>,
    ) -> Result<PyWorld, Error> {
        let source = robot.get().source().clone();
        let statics = py.detach(move || -> Result<StaticWorld, Error> {
            // The world owns its robot: load a copy from the same source.
            let own = source.load()?;
            let env = match environment {
                Some(path) => loader::load_environment(
                    &path,
                    &LoadConfig {
                        package_paths: package_dirs,
                        ..LoadConfig::default()
                    },
                )?,
                None => Environment::empty(),
            };
            Ok(StaticWorld::new(own, env, Vec::new())?)
        })?;
        let statics = Arc::new(statics);
        let scratch = statics.scratch();
        Ok(PyWorld {
            robot: robot.unbind(),
            world: World::new(statics),
            scratch,
        })
    }

    /// The robot.
    #[getter]
    fn robot(&self, py: Python<'_>) -> Py<PyRobot> {
        self.robot.clone_ref(py)
    }

    /// The environment's link names.
    #[getter]
    fn environment_links(&self) -> Vec<String> {
        self.world.statics().environment().link_names().to_vec()
    }

    /// The base pose `(x, y, yaw)`.
    #[getter]
    fn base(&self) -> (f64, f64, f64) {
        let b = self.world.state().base;
        (b.x, b.y, b.yaw)
    }

    /// Places the robot's base (its root link) at `(x, y)` with heading `yaw`.
    #[pyo3(signature = (x, y, yaw=0.0))]
    fn set_base(&mut self, x: f64, y: f64, yaw: f64) -> Result<(), Error> {
        Ok(self.world.set_base(x, y, yaw)?)
    }

    /// `{variable: value}` of the robot's configuration.
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let tree = self.world.statics().robot().model().tree();
        for (v, q) in tree.variables().iter().zip(&self.world.state().q) {
            d.set_item(&v.name, *q)?;
        }
        Ok(d)
    }

    /// The value of joint `name`.
    fn joint(&self, name: &str) -> Result<f64, Error> {
        Ok(self.world.joint(name)?)
    }

    /// Sets the joints of the dict `q` (joint name → value); nothing
    /// changes if one of them is unknown or not finite.
    fn set_joints(&mut self, q: &Bound<'_, PyDict>) -> Result<(), Error> {
        let mut values: Vec<(String, f64)> = Vec::with_capacity(q.len());
        for (k, v) in q.iter() {
            values.push((k.extract()?, v.extract()?));
        }
        let refs: Vec<(&str, f64)> = values.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        Ok(self.world.set_joints(&refs)?)
    }

    /// The world pose (4, 4) of robot link `name`.
    fn link_pose<'py>(
        &self,
        py: Python<'py>,
        name: &str,
    ) -> Result<Bound<'py, PyArray2<f64>>, Error> {
        Ok(pose_to_array(py, &self.world.link_pose(name)?))
    }

    /// The names of the movable objects.
    #[getter]
    fn object_names(&self) -> Vec<String> {
        self.world
            .statics()
            .objects()
            .iter()
            .map(|o| o.name.clone())
            .collect()
    }

    /// The world pose (4, 4) of object `name`.
    fn object_pose<'py>(
        &self,
        py: Python<'py>,
        name: &str,
    ) -> Result<Bound<'py, PyArray2<f64>>, Error> {
        Ok(pose_to_array(py, &self.world.object_pose(name)?))
    }

    /// Puts object `name` at `pose` (4, 4).
    fn set_object_pose(
        &mut self,
        name: &str,
        pose: PyArrayLike2<'_, f64, AllowTypeChange>,
    ) -> Result<(), Error> {
        let pose = pose_from_view(pose.as_array(), &|| format!("the pose of {name}"))?;
        Ok(self.world.set_object_pose(name, pose)?)
    }

    /// The colliding pairs `((kind, name), (kind, name))` of the robot
    /// against the environment, the objects and itself (each check can be
    /// switched off). Touching counts; `margin` > 0 makes closer pairs count.
    #[pyo3(signature = (*, environment=true, objects=true, self_collision=true, margin=0.0))]
    fn collisions(
        &mut self,
        environment: bool,
        objects: bool,
        self_collision: bool,
        margin: f32,
    ) -> Result<Vec<(Side, Side)>, Error> {
        let q = PyWorld::query(environment, objects, self_collision, margin)?;
        self.world.check(&mut self.scratch, &q)?;
        Ok(self
            .world
            .named_pairs(&self.scratch)
            .into_iter()
            .map(|p| (p.a, p.b))
            .collect())
    }

    /// Whether the robot collides (same checks as `collisions`, stopping at
    /// the first pair).
    #[pyo3(signature = (*, environment=true, objects=true, self_collision=true, margin=0.0))]
    fn in_collision(
        &mut self,
        environment: bool,
        objects: bool,
        self_collision: bool,
        margin: f32,
    ) -> Result<bool, Error> {
        let q = PyWorld::query(environment, objects, self_collision, margin)?.first_only();
        Ok(self.world.check(&mut self.scratch, &q)?)
    }

    /// A copy that shares the static geometry and owns a copy of the state.
    fn fork(&self, py: Python<'_>) -> PyWorld {
        PyWorld {
            robot: self.robot.clone_ref(py),
            world: self.world.fork(),
            scratch: self.scratch.clone(),
        }
    }

    fn __repr__(&self) -> String {
        let b = self.world.state().base;
        format!(
            "World(robot={:?}, environment={:?}, base=({:.3}, {:.3}, {:.3}))",
            self.world.statics().robot().description().name,
            self.world.statics().environment().name(),
            b.x,
            b.y,
            b.yaw
        )
    }
}
