//! `prospect.Robot` and `prospect.Chain`: loading robots, FK of every link,
//! Jacobians and IK (single and batched, on rayon, without the GIL).

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use nalgebra::Isometry3;
use numpy::{
    AllowTypeChange, PyArray1, PyArray2, PyArray3, PyArrayLike1, PyArrayLike2, PyArrayLike3,
    PyArrayMethods,
};
use prospect_ik::{Chain, IkConfig, IkError as RustIkError, IkWorkspace, solve_with};
use prospect_world::{CollisionMode, LoadConfig, Robot, loader};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;

use crate::arrays::{matrix_to_array, pose_from_view, pose_to_array};
use crate::errors::Error;

/// Where a robot came from, so that a world can load its own copy.
#[derive(Debug, Clone)]
pub enum RobotSource {
    /// `Robot.from_urdf`.
    Urdf {
        /// The URDF.
        urdf: PathBuf,
        /// The robot description file used with it, if any.
        description: Option<PathBuf>,
        /// Search path and collision mode.
        config: LoadConfig,
    },
    /// `Robot.load`.
    Description(PathBuf),
}

impl RobotSource {
    /// Loads the robot.
    pub fn load(&self) -> Result<Robot, Error> {
        Ok(match self {
            RobotSource::Urdf {
                urdf,
                description: None,
                config,
            } => loader::load_robot_urdf(urdf, config)?,
            RobotSource::Urdf {
                urdf,
                description: Some(d),
                config,
            } => {
                // The description's package paths (relative to it) extend
                // the given ones; the given collision mode wins.
                let desc = loader::read_description(d)?;
                let dir = d.parent().unwrap_or_else(|| std::path::Path::new("."));
                let mut config = config.clone();
                config
                    .package_paths
                    .extend(desc.package_paths.iter().map(|p| dir.join(p)));
                let model = loader::load_robot_model(urdf, &config)?;
                Robot::new(model, desc, d)?
            }
            RobotSource::Description(d) => loader::load_robot(d)?,
        })
    }
}

/// What `ik_batch` returns: `(q (N, dof), ok (N,))`.
type IkBatch<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>);

/// An arm of the description, resolved once.
struct ArmChain {
    name: String,
    chain: Arc<Chain>,
    park: Vec<f64>,
}

/// A robot: kinematics, collision shapes and (optionally) its description.
///
/// Build it with `Robot.from_urdf(path, description=None, package_dirs=[])`
/// or `Robot.load(description_toml)`.
#[pyclass(module = "prospect", name = "Robot", frozen)]
pub struct PyRobot {
    robot: Arc<Robot>,
    source: RobotSource,
    arms: Vec<ArmChain>,
}

impl PyRobot {
    /// Loads the robot of `source` (without the GIL).
    pub fn new(source: RobotSource, py: Python<'_>) -> Result<PyRobot, Error> {
        let src = source.clone();
        let robot = py.detach(move || src.load())?;
        let arms = robot
            .arms()
            .iter()
            .map(|a| ArmChain {
                name: a.description.name.clone(),
                chain: Arc::new(a.chain.clone()),
                park: a.description.park.clone(),
            })
            .collect();
        Ok(PyRobot {
            robot: Arc::new(robot),
            source,
            arms,
        })
    }

    /// Where the robot came from.
    pub fn source(&self) -> &RobotSource {
        &self.source
    }

    /// The loaded robot.
    pub fn robot(&self) -> &Arc<Robot> {
        &self.robot
    }

    /// A chain from a Python chain spec: an arm name, a `(root, tip)` pair
    /// or a `Chain`.
    fn resolve(&self, spec: &Bound<'_, PyAny>) -> Result<PyChain, Error> {
        if let Ok(c) = spec.cast::<PyChain>() {
            return Ok(c.get().clone());
        }
        if let Ok(name) = spec.extract::<String>() {
            let Some(arm) = self.arms.iter().find(|a| a.name == name) else {
                let names: Vec<&str> = self.arms.iter().map(|a| a.name.as_str()).collect();
                return Err(Error::Kinematics(format!(
                    "{}: no arm \"{name}\" (arms: {}); give a (root_link, tip_frame) pair instead",
                    self.robot.description_file().display(),
                    if names.is_empty() {
                        "none".to_string()
                    } else {
                        names.join(", ")
                    }
                )));
            };
            return Ok(PyChain {
                robot: self.robot.clone(),
                chain: arm.chain.clone(),
                name: Some(arm.name.clone()),
                park: (!arm.park.is_empty()).then(|| arm.park.clone()),
            });
        }
        if let Ok(t) = spec.cast::<PyTuple>()
            && t.len() == 2
        {
            let (root, tip): (String, String) = t.extract()?;
            let chain = self.robot.model().tree().chain(&root, &tip)?;
            return Ok(PyChain {
                robot: self.robot.clone(),
                chain: Arc::new(chain),
                name: None,
                park: None,
            });
        }
        Err(Error::Py(PyTypeError::new_err(
            "chain must be an arm name (str), a (root_link, tip_frame) tuple or a prospect.Chain",
        )))
    }
}

/// The tree configuration for `q`: a dict joint name → value (joints not
/// given are 0; mimic joints follow their master), or a sequence with one
/// value per variable; `None` is all zeros.
fn tree_q(robot: &Robot, q: Option<&Bound<'_, PyAny>>) -> Result<Vec<f64>, Error> {
    let n = robot.variable_count();
    let Some(q) = q else {
        return Ok(vec![0.0; n]);
    };
    if let Ok(d) = q.cast::<PyDict>() {
        let mut out = vec![0.0; n];
        for (k, v) in d.iter() {
            let name: String = k.extract()?;
            let value: f64 = v.extract()?;
            out[variable(robot, &name)?] = value;
        }
        return Ok(out);
    }
    let v = sequence(q)?;
    if v.len() != n {
        return Err(Error::Kinematics(format!(
            "q has {} values, the robot has {n} joint variables (see Robot.variable_names); or pass a dict",
            v.len()
        )));
    }
    Ok(v)
}

/// A 1-d float sequence (numpy array, list, tuple). float64 arrays are read
/// directly; anything else goes through `numpy.asarray` (about 1 µs more).
fn sequence(q: &Bound<'_, PyAny>) -> Result<Vec<f64>, Error> {
    if let Ok(a) = q.cast::<PyArray1<f64>>() {
        return Ok(a.try_readonly().map_err(borrow_error)?.as_array().to_vec());
    }
    if let Ok(a) = q.extract::<PyArrayLike1<'_, f64, AllowTypeChange>>() {
        return Ok(a.as_array().to_vec());
    }
    Err(Error::Py(PyTypeError::new_err(
        "expected a dict joint name -> value or a 1-d sequence of floats",
    )))
}

/// An array that is being written elsewhere.
fn borrow_error(e: numpy::BorrowError) -> Error {
    Error::Value(format!("cannot read the array: {e}"))
}

/// A target pose from a (4, 4) array-like (float64 arrays read directly).
fn pose_arg(target: &Bound<'_, PyAny>) -> Result<Isometry3<f64>, Error> {
    let what = || "target".to_string();
    if let Ok(a) = target.cast::<PyArray2<f64>>() {
        return pose_from_view(a.try_readonly().map_err(borrow_error)?.as_array(), &what);
    }
    let a: PyArrayLike2<'_, f64, AllowTypeChange> = target.extract()?;
    pose_from_view(a.as_array(), &what)
}

/// Target poses from an (N, 4, 4) array-like.
fn poses_arg(targets: &Bound<'_, PyAny>) -> Result<Vec<Isometry3<f64>>, Error> {
    let convert =
        |view: numpy::ndarray::ArrayView3<'_, f64>| -> Result<Vec<Isometry3<f64>>, Error> {
            let shape = view.shape();
            if shape[1] != 4 || shape[2] != 4 {
                return Err(Error::Kinematics(format!(
                    "targets have shape {shape:?}, expected (N, 4, 4)"
                )));
            }
            (0..shape[0])
                .map(|i| {
                    pose_from_view(view.index_axis(numpy::ndarray::Axis(0), i), &|| {
                        format!("targets[{i}]")
                    })
                })
                .collect()
        };
    if let Ok(a) = targets.cast::<PyArray3<f64>>() {
        return convert(a.try_readonly().map_err(borrow_error)?.as_array());
    }
    let a: PyArrayLike3<'_, f64, AllowTypeChange> = targets.extract()?;
    convert(a.as_array())
}

/// The variable index of joint `name`, with an error that says why a
/// joint name is not a variable.
fn variable(robot: &Robot, name: &str) -> Result<usize, Error> {
    if let Some(i) = robot.model().tree().variable_index(name) {
        return Ok(i);
    }
    let file = robot.model().file_name();
    Err(Error::Kinematics(match robot.model().joint(name) {
        Some(j) => match &j.mimic {
            Some((master, mult, off)) => format!(
                "{file}: joint \"{name}\" is a mimic joint (value = {mult} * \"{master}\" + {off}); set \"{master}\" instead"
            ),
            None => format!("{file}: joint \"{name}\" is fixed and has no value"),
        },
        None => format!("{file}: unknown joint \"{name}\""),
    }))
}

/// A chain configuration from a dict (robot joint names; others of the
/// robot are ignored, joints not given are 0) or a sequence of `dof` values.
fn chain_q(robot: &Robot, chain: &Chain, q: &Bound<'_, PyAny>) -> Result<Vec<f64>, Error> {
    if q.cast::<PyDict>().is_ok() {
        let full = tree_q(robot, Some(q))?;
        return Ok(chain
            .tree_variables()
            .iter()
            .map(|&i| full.get(i).copied().unwrap_or(0.0))
            .collect());
    }
    let v = sequence(q)?;
    if v.len() != chain.dof() {
        return Err(Error::Kinematics(format!(
            "q has {} values, the chain {} -> {} has {} joints",
            v.len(),
            chain.root_link(),
            chain.tip_link(),
            chain.dof()
        )));
    }
    Ok(v)
}

/// The IK options from keyword arguments.
fn ik_config(options: Option<&Bound<'_, PyDict>>) -> Result<IkConfig, Error> {
    let mut c = IkConfig::default();
    let Some(options) = options else {
        return Ok(c);
    };
    for (k, v) in options.iter() {
        let key: String = k.extract()?;
        match key.as_str() {
            "position_tolerance" => c.position_tolerance = v.extract()?,
            "orientation_tolerance" => c.orientation_tolerance = v.extract()?,
            "max_iterations" => c.max_iterations = v.extract()?,
            "max_restarts" => c.max_restarts = v.extract()?,
            "damping" => c.damping = v.extract()?,
            "stall_iterations" => c.stall_iterations = v.extract()?,
            "stall_factor" => c.stall_factor = v.extract()?,
            "seed" => c.seed = v.extract()?,
            "time_budget" => {
                c.time_budget = match v.extract::<Option<f64>>()? {
                    None => None,
                    Some(s) if s.is_finite() && s >= 0.0 => Some(Duration::from_secs_f64(s)),
                    Some(s) => {
                        return Err(Error::Value(format!(
                            "time_budget must be seconds >= 0 or None, got {s}"
                        )));
                    }
                }
            }
            other => {
                return Err(Error::Py(PyTypeError::new_err(format!(
                    "unknown IK option \"{other}\" (options: position_tolerance, orientation_tolerance, \
                     max_iterations, max_restarts, time_budget, damping, stall_iterations, stall_factor, seed)"
                ))));
            }
        }
    }
    Ok(c)
}

/// The default IK seed of a chain: its park pose if it has one, else the
/// middle of each joint's range (0 for unbounded joints).
fn default_seed(chain: &PyChain) -> Vec<f64> {
    if let Some(p) = &chain.park
        && p.len() == chain.chain.dof()
    {
        return p.clone();
    }
    chain
        .chain
        .limits()
        .iter()
        .map(|l| l.map_or(0.0, |l| l.mid()))
        .collect()
}

/// Refuses chains IK cannot work on.
fn check_ik_chain(chain: &Chain) -> Result<(), Error> {
    if chain.dof() == 0 {
        return Err(Error::Kinematics(format!(
            "the chain {} -> {} has no joints, IK has nothing to solve",
            chain.root_link(),
            chain.tip_link()
        )));
    }
    Ok(())
}

#[pymethods]
impl PyRobot {
    /// Loads a robot from a URDF and its meshes; `description` is an
    /// optional robot description TOML for it (without one the robot has its
    /// kinematics and collision shapes, a fixed base and no arms).
    #[staticmethod]
    #[pyo3(signature = (path, description=None, package_dirs=Vec::new(), collision="convex"))]
    fn from_urdf(
        py: Python<'_>,
        path: PathBuf,
        description: Option<PathBuf>,
        package_dirs: Vec<PathBuf>,
        collision: &str,
    ) -> Result<PyRobot, Error> {
        let collision = match collision {
            "convex" => CollisionMode::Convex,
            "decomposition" => CollisionMode::Decomposition,
            "mesh" => CollisionMode::Mesh,
            other => {
                return Err(Error::Value(format!(
                    "collision must be \"convex\", \"decomposition\" or \"mesh\", got \"{other}\""
                )));
            }
        };
        let config = LoadConfig {
            package_paths: package_dirs,
            collision,
            ..LoadConfig::default()
        };
        PyRobot::new(
            RobotSource::Urdf {
                urdf: path,
                description,
                config,
            },
            py,
        )
    }

    /// Loads a robot from its description TOML (which names its URDF).
    #[staticmethod]
    fn load(py: Python<'_>, description: PathBuf) -> Result<PyRobot, Error> {
        PyRobot::new(RobotSource::Description(description), py)
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> String {
        self.robot.description().name.clone()
    }

    /// The URDF file.
    #[getter]
    fn urdf(&self) -> PathBuf {
        self.robot.model().file().to_path_buf()
    }

    /// Every link, the root first, parents before children.
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.robot
            .model()
            .links()
            .iter()
            .map(|l| l.name.clone())
            .collect()
    }

    /// Every joint, in URDF order (fixed and mimic joints included).
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.robot
            .model()
            .joints()
            .iter()
            .map(|j| j.name.clone())
            .collect()
    }

    /// The independent joint variables (movable, non-mimic joints), in the
    /// order of array configurations.
    #[getter]
    fn variable_names(&self) -> Vec<String> {
        self.robot
            .model()
            .tree()
            .variables()
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// `{variable: (lower, upper)}`; continuous joints are `(-inf, inf)`.
    #[getter]
    fn variable_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for v in self.robot.model().tree().variables() {
            let (lo, hi) = v
                .limits
                .map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper));
            d.set_item(&v.name, (lo, hi))?;
        }
        Ok(d)
    }

    /// The links that have collision shapes (the ones collision checks use).
    #[getter]
    fn collision_links(&self) -> Vec<String> {
        self.robot
            .bodies()
            .iter()
            .map(|b| self.robot.link_name(b.link).to_string())
            .collect()
    }

    /// `{variable: value}` of the default configuration (zero clamped into
    /// the limits, the description's joint defaults, the arms' park poses).
    #[getter]
    fn default_configuration<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (v, q) in self
            .robot
            .model()
            .tree()
            .variables()
            .iter()
            .zip(self.robot.default_configuration())
        {
            d.set_item(&v.name, *q)?;
        }
        Ok(d)
    }

    /// The arms of the description, by name.
    #[getter]
    fn arms<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for a in &self.arms {
            let c = PyChain {
                robot: self.robot.clone(),
                chain: a.chain.clone(),
                name: Some(a.name.clone()),
                park: (!a.park.is_empty()).then(|| a.park.clone()),
            };
            d.set_item(&a.name, Bound::new(py, c)?)?;
        }
        Ok(d)
    }

    /// The chain for an arm name, a `(root_link, tip_frame)` pair or a Chain.
    fn chain(&self, chain: &Bound<'_, PyAny>) -> Result<PyChain, Error> {
        self.resolve(chain)
    }

    /// World pose (4, 4) of every link for `q` (dict joint name → value,
    /// joints not given at 0, mimic joints following their master; or one
    /// value per variable), the root link at the origin.
    #[pyo3(signature = (q=None))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: Option<&Bound<'py, PyAny>>,
    ) -> Result<Bound<'py, PyDict>, Error> {
        let q = tree_q(&self.robot, q)?;
        let tree = self.robot.model().tree();
        let mut poses = vec![Isometry3::identity(); tree.link_count()];
        tree.fk_all(&q, &Isometry3::identity(), &mut poses)?;
        let d = PyDict::new(py);
        for (name, pose) in tree.link_names().zip(&poses) {
            d.set_item(name, pose_to_array(py, pose))?;
        }
        Ok(d)
    }

    /// Writes the world pose (4, 4) of every link for `q` (as for `fk`) into
    /// `out`, a float64 array of shape (len(link_names), 4, 4) in the order
    /// of `link_names` (e.g. from `numpy.empty`), and returns nothing: the
    /// form for loops that call FK often, with no dict and no new arrays.
    fn fk_into(&self, q: &Bound<'_, PyAny>, out: &Bound<'_, PyArray3<f64>>) -> Result<(), Error> {
        let q = tree_q(&self.robot, Some(q))?;
        let tree = self.robot.model().tree();
        let n = tree.link_count();
        let mut write = out.try_readwrite().map_err(borrow_error)?;
        let mut a = write.as_array_mut();
        if a.shape() != [n, 4, 4] {
            return Err(Error::Kinematics(format!(
                "out has shape {:?}; fk_into needs ({n}, 4, 4), one pose per link of Robot.link_names",
                a.shape()
            )));
        }
        let mut poses = vec![Isometry3::identity(); n];
        tree.fk_all(&q, &Isometry3::identity(), &mut poses)?;
        if let Some(flat) = a.as_slice_mut() {
            // C-contiguous (numpy.empty's layout): each pose's 16 values row
            // by row, i.e. nalgebra's column-major storage of the transpose.
            for (pose, block) in poses.iter().zip(flat.chunks_exact_mut(16)) {
                block.copy_from_slice(pose.to_homogeneous().transpose().as_slice());
            }
        } else {
            for (k, pose) in poses.iter().enumerate() {
                let m = pose.to_homogeneous();
                for r in 0..4 {
                    for c in 0..4 {
                        a[[k, r, c]] = m[(r, c)];
                    }
                }
            }
        }
        Ok(())
    }

    /// The (6, dof) geometric Jacobian of `chain` at `q` (rows: linear then
    /// angular velocity of the tip, in the chain's root frame).
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        chain: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyArray2<f64>>, Error> {
        self.resolve(chain)?.jacobian(py, q)
    }

    /// Solves IK for `chain` (tip pose `target` (4, 4) in the chain's root
    /// frame) from `q0` (default: the arm's park pose or mid-range). Options
    /// (keyword): position_tolerance, orientation_tolerance, max_iterations,
    /// max_restarts, time_budget (s), damping, stall_iterations,
    /// stall_factor, seed. Raises `IkNotConverged` when no solution is found.
    #[pyo3(signature = (chain, target, q0=None, **options))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        chain: &Bound<'py, PyAny>,
        target: &Bound<'py, PyAny>,
        q0: Option<&Bound<'py, PyAny>>,
        options: Option<&Bound<'py, PyDict>>,
    ) -> Result<IkSolution, Error> {
        let chain = self.resolve(chain)?;
        check_ik_chain(&chain.chain)?;
        let target = pose_arg(target)?;
        let q0 = match q0 {
            Some(q) => chain_q(&self.robot, &chain.chain, q)?,
            None => default_seed(&chain),
        };
        let config = ik_config(options)?;
        let c = &*chain.chain;
        let sol = py.detach(|| {
            let mut ws = IkWorkspace::new(c.dof());
            solve_with(c, &target, &q0, &config, &mut ws)
        })?;
        Ok(IkSolution {
            q: sol.q,
            position_error: sol.position_error,
            orientation_error: sol.orientation_error,
            iterations: sol.iterations,
            restarts: sol.restarts,
        })
    }

    /// IK for N targets (N, 4, 4) on rayon, without the GIL: returns
    /// `(q (N, dof), ok (N,))`. A row that did not converge holds the best
    /// configuration found. `q0` is one seed (dof,) or one per target
    /// (N, dof); `threads` runs on a pool of that many threads (default: all
    /// cores). Every target uses the same options (and seed), so row i equals
    /// `ik(chain, targets[i], ...)` whatever the number of threads.
    #[pyo3(signature = (chain, targets, q0=None, threads=None, **options))]
    fn ik_batch<'py>(
        &self,
        py: Python<'py>,
        chain: &Bound<'py, PyAny>,
        targets: &Bound<'py, PyAny>,
        q0: Option<&Bound<'py, PyAny>>,
        threads: Option<usize>,
        options: Option<&Bound<'py, PyDict>>,
    ) -> Result<IkBatch<'py>, Error> {
        let chain = self.resolve(chain)?;
        check_ik_chain(&chain.chain)?;
        let dof = chain.chain.dof();
        let poses = poses_arg(targets)?;
        let n = poses.len();
        let (seeds, stride) = match q0 {
            None => (default_seed(&chain), 0),
            Some(q) => {
                if let Ok(a) = q.extract::<PyArrayLike2<'_, f64, AllowTypeChange>>() {
                    let a = a.as_array();
                    if a.shape() != [n, dof] {
                        return Err(Error::Kinematics(format!(
                            "q0 has shape {:?}, expected ({n}, {dof}) or ({dof},)",
                            a.shape()
                        )));
                    }
                    (a.iter().copied().collect(), dof)
                } else {
                    (chain_q(&self.robot, &chain.chain, q)?, 0)
                }
            }
        };
        let config = ik_config(options)?;
        if threads == Some(0) {
            return Err(Error::Value("threads must be at least 1".into()));
        }
        let c = &*chain.chain;
        let (q, ok) = py.detach(|| batch(c, &poses, &seeds, stride, &config, threads))?;
        Ok((matrix_to_array(py, n, dof, q)?, PyArray1::from_vec(py, ok)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot({:?}, {} links, {} variables, arms: [{}])",
            self.robot.description().name,
            self.robot.model().links().len(),
            self.robot.variable_count(),
            self.arms
                .iter()
                .map(|a| a.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

/// The batch solve behind `ik_batch`.
fn batch(
    chain: &Chain,
    targets: &[Isometry3<f64>],
    seeds: &[f64],
    stride: usize,
    config: &IkConfig,
    threads: Option<usize>,
) -> Result<(Vec<f64>, Vec<bool>), Error> {
    let dof = chain.dof();
    let mut q = vec![0.0; targets.len() * dof];
    let mut ok = vec![false; targets.len()];
    let one = |ws: &mut IkWorkspace, i: usize, row: &mut [f64], ok: &mut bool| {
        let seed = &seeds[i * stride..i * stride + dof];
        match solve_with(chain, &targets[i], seed, config, ws) {
            Ok(sol) => {
                row.copy_from_slice(&sol.q);
                *ok = true;
            }
            Err(RustIkError::NotConverged { best_q, .. }) if best_q.len() == dof => {
                row.copy_from_slice(&best_q)
            }
            Err(_) => row.fill(f64::NAN),
        }
    };
    let parallel = |q: &mut [f64], ok: &mut [bool]| {
        q.par_chunks_mut(dof)
            .zip(ok.par_iter_mut())
            .enumerate()
            .for_each_init(
                || IkWorkspace::new(dof),
                |ws, (i, (row, ok))| one(ws, i, row, ok),
            );
    };
    match threads {
        Some(1) => {
            let mut ws = IkWorkspace::new(dof);
            for (i, (row, ok)) in q.chunks_mut(dof).zip(ok.iter_mut()).enumerate() {
                one(&mut ws, i, row, ok);
            }
        }
        Some(t) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .map_err(|e| Error::Value(format!("cannot start {t} threads: {e}")))?;
            pool.install(|| parallel(&mut q, &mut ok));
        }
        None => parallel(&mut q, &mut ok),
    }
    Ok((q, ok))
}

/// A kinematic chain from a root link to a tip frame (an arm, or any pair of
/// links of a robot).
#[pyclass(module = "prospect", name = "Chain", frozen)]
#[derive(Clone)]
pub struct PyChain {
    robot: Arc<Robot>,
    chain: Arc<Chain>,
    name: Option<String>,
    park: Option<Vec<f64>>,
}

impl PyChain {
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyArray2<f64>>, Error> {
        let q = chain_q(&self.robot, &self.chain, q)?;
        let mut jac = self.chain.jacobian_buffer();
        self.chain.jacobian(&q, &mut jac)?;
        let n = self.chain.dof();
        let data = (0..6)
            .flat_map(|r| (0..n).map(move |c| (r, c)))
            .map(|(r, c)| jac[(r, c)])
            .collect();
        matrix_to_array(py, 6, n, data)
    }
}

#[pymethods]
impl PyChain {
    /// The arm's name, `None` for a chain given by its links.
    #[getter]
    fn name(&self) -> Option<String> {
        self.name.clone()
    }

    /// The root link.
    #[getter]
    fn root(&self) -> String {
        self.chain.root_link().to_string()
    }

    /// The tip link or frame.
    #[getter]
    fn tip(&self) -> String {
        self.chain.tip_link().to_string()
    }

    /// The number of joint variables.
    #[getter]
    fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// The joints of the chain's variables, root to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.chain.joint_names().map(str::to_string).collect()
    }

    /// Lower limits (dof,); -inf for continuous joints.
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self
            .chain
            .limits()
            .iter()
            .map(|l| l.map_or(f64::NEG_INFINITY, |l| l.lower))
            .collect();
        PyArray1::from_vec(py, v)
    }

    /// Upper limits (dof,); inf for continuous joints.
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self
            .chain
            .limits()
            .iter()
            .map(|l| l.map_or(f64::INFINITY, |l| l.upper))
            .collect();
        PyArray1::from_vec(py, v)
    }

    /// The arm's park pose (dof,), if the description gives one.
    #[getter]
    fn park<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.park.as_ref().map(|p| PyArray1::from_slice(py, p))
    }

    /// The tip pose (4, 4) in the root frame at `q` (dof values or a dict).
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyArray2<f64>>, Error> {
        let q = chain_q(&self.robot, &self.chain, q)?;
        Ok(pose_to_array(py, &self.chain.try_fk(&q)?))
    }

    /// Tip poses (N, 4, 4) for configurations (N, dof), without the GIL.
    fn fk_batch<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLike2<'py, f64, AllowTypeChange>,
    ) -> Result<Bound<'py, numpy::PyArray3<f64>>, Error> {
        let q = q.as_array();
        let dof = self.chain.dof();
        if q.shape()[1] != dof {
            return Err(Error::Kinematics(format!(
                "q has shape {:?}, expected (N, {dof})",
                q.shape()
            )));
        }
        let n = q.shape()[0];
        let flat: Vec<f64> = q.iter().copied().collect();
        let c = &*self.chain;
        let out = py.detach(|| -> Result<Vec<f64>, Error> {
            let mut out = Vec::with_capacity(n * 16);
            for row in flat.chunks(dof.max(1)).take(n) {
                let row = if dof == 0 { &[][..] } else { row };
                let m = c.try_fk(row)?.to_homogeneous();
                out.extend((0..16).map(|k| m[(k / 4, k % 4)]));
            }
            Ok(out)
        })?;
        numpy::ndarray::Array3::from_shape_vec((n, 4, 4), out)
            .map(|a| numpy::IntoPyArray::into_pyarray(a, py))
            .map_err(|e| Error::Value(format!("internal shape error: {e}")))
    }

    /// The (6, dof) geometric Jacobian at `q` (linear then angular velocity
    /// of the tip, in the root frame).
    #[pyo3(name = "jacobian")]
    fn py_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyArray2<f64>>, Error> {
        self.jacobian(py, q)
    }

    fn __repr__(&self) -> String {
        match &self.name {
            Some(n) => format!(
                "Chain({n:?}: {} -> {}, {} dof)",
                self.chain.root_link(),
                self.chain.tip_link(),
                self.chain.dof()
            ),
            None => format!(
                "Chain({} -> {}, {} dof)",
                self.chain.root_link(),
                self.chain.tip_link(),
                self.chain.dof()
            ),
        }
    }
}

/// A successful IK solve.
#[pyclass(module = "prospect", name = "IkSolution", frozen)]
pub struct IkSolution {
    q: Vec<f64>,
    #[pyo3(get)]
    position_error: f64,
    #[pyo3(get)]
    orientation_error: f64,
    #[pyo3(get)]
    iterations: usize,
    #[pyo3(get)]
    restarts: usize,
}

#[pymethods]
impl IkSolution {
    /// The configuration (dof,), inside the limits.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.q)
    }

    fn __repr__(&self) -> String {
        format!(
            "IkSolution(position_error={:.2e}, orientation_error={:.2e}, iterations={}, restarts={})",
            self.position_error, self.orientation_error, self.iterations, self.restarts
        )
    }
}
