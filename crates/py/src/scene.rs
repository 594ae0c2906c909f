//! `prospect.Scene`: a scene file (docs/scene.md) loaded with everything
//! it refers to, the domain built over it (plans, reasoning rules, floor
//! plan), and designator resolution with its reasoning rules.

use std::path::PathBuf;
use std::sync::Arc;

use prospect_designators::Resolver;
use prospect_fetch_deliver::projection::Projection;
use prospect_fetch_deliver::{Agent, Domain, Scene};
use prospect_plan_core::derive_seed;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::pose_to_array;
use crate::designator::PyDesignator;
use crate::errors::Error;
use crate::kinematics::{PyRobot, RobotSource};
use crate::world::PyWorld;

/// A scene: the environment, the robot, the objects and the transports,
/// with the domain (plans and reasoning rules) built over it.
///
/// `Scene.load(path)` reads a scene file; `Scene.breakfast()` is the
/// built-in breakfast scene of the paper.
#[pyclass(module = "prospect", name = "Scene", frozen)]
pub struct PyScene {
    /// The domain (it owns the scene).
    pub domain: Arc<Domain>,
    robot: Py<PyRobot>,
}

impl PyScene {
    fn open(py: Python<'_>, path: Option<PathBuf>) -> Result<PyScene, Error> {
        let domain = py.detach(move || -> Result<Arc<Domain>, Error> {
            let scene = match path {
                Some(p) => Scene::load(&p)?,
                None => prospect_fetch_deliver::builtin::breakfast()?,
            };
            Ok(Domain::new(scene)?)
        })?;
        let description = domain
            .scene
            .statics
            .robot()
            .description_file()
            .to_path_buf();
        let robot = PyRobot::new(RobotSource::Description(description), py)?;
        Ok(PyScene {
            domain,
            robot: Py::new(py, robot)?,
        })
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.domain.scene
    }
}

#[pymethods]
impl PyScene {
    /// Loads a scene file (TOML, docs/scene.md) and everything it refers to.
    /// Raises `LoadError` for a file that cannot be read, `SceneError` for
    /// one that does not fit (with the element and the problem), `UrdfError`
    /// or `DescriptionError` for the robot or environment it names.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> Result<PyScene, Error> {
        PyScene::open(py, Some(path))
    }

    /// The built-in breakfast scene: the PR2 in the kitchen, five objects
    /// to bring from the counter and the fridge to the table (embedded in
    /// the module: it needs no files of the repository).
    #[staticmethod]
    fn breakfast(py: Python<'_>) -> Result<PyScene, Error> {
        PyScene::open(py, None)
    }

    /// The scene's name.
    #[getter]
    fn name(&self) -> String {
        self.scene().name.clone()
    }

    /// The scene file.
    #[getter]
    fn file(&self) -> PathBuf {
        self.scene().file.clone()
    }

    /// The robot.
    #[getter]
    fn robot(&self, py: Python<'_>) -> Py<PyRobot> {
        self.robot.clone_ref(py)
    }

    /// The movable objects: `{"name", "type", "grasps", "size", "pose"}`
    /// each, the pose (4, 4) where the scene puts it.
    #[getter]
    fn objects<'py>(&self, py: Python<'py>) -> Result<Vec<Bound<'py, PyDict>>, Error> {
        let scene = self.scene();
        scene
            .objects
            .iter()
            .map(|o| {
                let d = PyDict::new(py);
                d.set_item("name", &o.name)?;
                d.set_item("type", &o.object_type)?;
                d.set_item(
                    "grasps",
                    o.grasps.iter().map(|g| g.as_str()).collect::<Vec<_>>(),
                )?;
                d.set_item("size", o.size.to_vec())?;
                d.set_item(
                    "pose",
                    pose_to_array(py, &scene.initial.object_pose(&o.name)?),
                )?;
                Ok(d)
            })
            .collect()
    }

    /// The transports, in order: `{"object", "search_surface",
    /// "target_surface", "target"}` each, the target a (4, 4) pose.
    #[getter]
    fn transports<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.scene()
            .transports
            .iter()
            .map(|t| {
                let d = PyDict::new(py);
                d.set_item("object", &t.object)?;
                d.set_item("search_surface", &t.search_surface)?;
                d.set_item("target_surface", &t.target_surface)?;
                d.set_item("target", pose_to_array(py, &t.target))?;
                Ok(d)
            })
            .collect()
    }

    /// The environment's support surfaces, by name.
    #[getter]
    fn surfaces(&self) -> Vec<String> {
        self.scene()
            .statics
            .environment()
            .surfaces()
            .iter()
            .map(|s| s.name.clone())
            .collect()
    }

    /// A world in the scene's initial state (robot at its start, objects
    /// where the scene puts them): a fork, changing it changes nothing here.
    fn world(&self, py: Python<'_>) -> PyWorld {
        PyWorld::from_world(self.robot.clone_ref(py), self.scene().initial.fork())
    }

    /// The groundings of `designator` by the domain's reasoning rules (base
    /// locations from costmaps, arms and grasps, key poses, ...), in the
    /// scene's initial belief: at most `n` of them, `[]` if the rules have
    /// none. Sampling rules draw from `seed`. Raises `PlanningError` if no
    /// rule applies to the designator at all.
    #[pyo3(signature = (designator, n=10, seed=0))]
    fn resolve(
        &self,
        py: Python<'_>,
        designator: &PyDesignator,
        n: usize,
        seed: u64,
    ) -> Result<Vec<PyDesignator>, Error> {
        let desig = designator.inner.clone();
        let domain = self.domain.clone();
        py.detach(move || -> Result<Vec<PyDesignator>, Error> {
            let pm = Projection::new(
                domain.scene.initial.fork(),
                domain.kinematics.clone(),
                domain.scene.timing.clone(),
            );
            let mut agent = Agent::new(Box::new(pm), domain.clone(), derive_seed(seed, 1));
            let mut resolver = Resolver::new(domain.program.rules().clone());
            let mut out = Vec::new();
            let mut current = match resolver.reference(&desig, &mut agent)? {
                Some(d) => d,
                None => return Ok(out),
            };
            while out.len() < n {
                out.push(current.clone().into());
                if out.len() == n {
                    break;
                }
                match resolver.next_solution(&current, &mut agent)? {
                    Some(d) => current = d,
                    None => break,
                }
            }
            Ok(out)
        })
    }

    fn __repr__(&self) -> String {
        let s = self.scene();
        format!(
            "Scene({:?}, {} objects, {} transports, file={:?})",
            s.name,
            s.objects.len(),
            s.transports.len(),
            s.file.display().to_string()
        )
    }
}
