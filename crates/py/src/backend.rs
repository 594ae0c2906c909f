//! A process-module backend written in Python: the `ProcessModules` trait
//! of `prospect-fetch-deliver` over a Python object with methods, so that
//! prospect's plans (with projection) can drive a real robot.
//!
//! Each motion is first checked and carried out in the robot's belief world
//! (the projection backend's geometry: the base goal against the floor plan
//! and collisions, IK and collisions at every key pose), as a robot's own
//! planners would refuse an impossible goal. Then the Python method of the
//! same name, if the object has one, performs it:
//!
//! | method | arguments | returns |
//! |---|---|---|
//! | `navigate` | `x, y, yaw` | seconds taken, or `None` |
//! | `park_arms` | | seconds or `None` |
//! | `move_torso` | `height` | seconds or `None` |
//! | `look_at` | `(x, y, z)` | seconds or `None` |
//! | `detect` | `object_type` | `[(object name, (4, 4) pose), ...]` |
//! | `move_arm` | `arm, key_poses (K, 4, 4), touching` | seconds or `None` |
//! | `set_gripper` | `arm, opening` | seconds or `None` |
//! | `grip` | `arm, object, force` | seconds or `None` |
//! | `release` | `arm` | seconds or `None` |
//!
//! `None` takes the belief's estimate of the duration. A missing method is
//! carried out in the belief only. After each motion, an optional
//! `localize()` returning `(x, y, yaw)` and an optional `joint_states()`
//! returning `{joint: value}` correct the belief with what the robot
//! reports. A detection puts the object where the robot saw it.
//!
//! A method that raises fails the motion, and the belief goes back to where
//! it was: `prospect.PlanFailure(failure_class, message)` with that class
//! (a name of the paper's, or of a class the domain added: the domain
//! program's `failure_classes`), any other `Exception` as the motion's
//! low-level failure class (`navigation-low-level-failure`,
//! `manipulation-low-level-failure`, ...) with the exception's type and
//! message. A `PlanFailure` whose class the domain does not know is also
//! the motion's low-level failure, never a guess: its message says so and
//! the name is kept as the detail `unknown-failure-class`. The plans handle
//! these as any other failure. A `BaseException` that is not an `Exception`
//! (`KeyboardInterrupt`, `SystemExit`) stops the run: every later motion
//! fails at once and the run raises it.

use std::sync::{Arc, Mutex};
use std::time::Duration;

use nalgebra::{Isometry3, Point3};
use numpy::{AllowTypeChange, PyArrayLike2};
use prospect_fetch_deliver::Domain;
use prospect_fetch_deliver::process_module::{Detection, ProcessModules};
use prospect_fetch_deliver::projection::Projection;
use prospect_plan_core::{Failure, FailureClass, FailureClasses};
use prospect_world::{BasePose, World};
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays::{pose_from_view, pose_to_array};
use crate::errors::PlanFailure;

/// A Python error that must end the run (not a plan failure): the first
/// one raised is kept and raised again when the run returns.
#[derive(Clone, Default)]
pub struct Fatal(Arc<Mutex<Option<PyErr>>>);

impl Fatal {
    /// Keeps `e` if no error is kept yet.
    pub fn set(&self, e: PyErr) {
        if let Ok(mut slot) = self.0.lock()
            && slot.is_none()
        {
            *slot = Some(e);
        }
    }

    /// Whether an error is kept.
    pub fn is_set(&self) -> bool {
        self.0.lock().map(|s| s.is_some()).unwrap_or(true)
    }

    /// The kept error, taken out.
    pub fn take(&self) -> Option<PyErr> {
        self.0.lock().ok().and_then(|mut s| s.take())
    }
}

/// Process modules that forward every motion to a Python object.
pub struct PythonBackend {
    inner: Projection,
    object: Py<PyAny>,
    domain: Arc<Domain>,
    fatal: Fatal,
}

/// The failure a Python exception raised in `method` becomes (`class` is
/// the motion's low-level class; `classes` name a `PlanFailure`'s class).
fn failure_of(
    py: Python<'_>,
    method: &str,
    class: FailureClass,
    classes: &FailureClasses,
    e: &PyErr,
    fatal: &Fatal,
) -> Failure {
    if e.is_instance_of::<PlanFailure>(py) {
        let args = e.value(py).getattr("args").ok();
        let get = |i: usize| -> Option<String> {
            args.as_ref()
                .and_then(|a| a.get_item(i).ok())
                .and_then(|v| v.extract::<String>().ok())
        };
        let class_name = get(0).unwrap_or_default();
        let message = get(1).unwrap_or_default();
        return match classes.from_name(&class_name) {
            Some(c) => Failure::new(c, format!("{method}: {message}")),
            None => Failure::new(
                class,
                format!(
                    "{method}: PlanFailure with unknown failure class \"{class_name}\": {message}"
                ),
            )
            .with_detail(
                "unknown-failure-class",
                prospect_designators::Value::String(class_name),
            ),
        };
    }
    if !e.is_instance_of::<PyException>(py) {
        fatal.set(e.clone_ref(py));
    }
    let kind = e
        .get_type(py)
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "exception".into());
    Failure::new(
        class,
        format!(
            "Python process module {method} raised {kind}: {}",
            e.value(py)
        ),
    )
}

/// A duration from what a Python method returned: seconds, or `None` for
/// `default`.
fn duration_of(
    method: &str,
    value: &Bound<'_, PyAny>,
    default: Duration,
    class: FailureClass,
) -> Result<Duration, Failure> {
    if value.is_none() {
        return Ok(default);
    }
    match value.extract::<f64>() {
        Ok(s) if s.is_finite() && s >= 0.0 => Ok(Duration::from_secs_f64(s)),
        _ => Err(Failure::new(
            class,
            format!(
                "Python process module {method} returned {value}, expected seconds >= 0 or None"
            ),
        )),
    }
}

impl PythonBackend {
    /// A backend over the Python object `object`, acting in `belief`.
    pub fn new(
        domain: Arc<Domain>,
        belief: World,
        object: Py<PyAny>,
        fatal: Fatal,
    ) -> PythonBackend {
        let inner = Projection::new(
            belief,
            domain.kinematics.clone(),
            domain.scene.timing.clone(),
        );
        PythonBackend {
            inner,
            object,
            domain,
            fatal,
        }
    }

    /// Runs `belief` (the motion in the belief world), then the Python
    /// method `method` with `args`; on a Python failure the belief is put
    /// back. `args` builds the arguments with the GIL held.
    fn motion<T>(
        &mut self,
        method: &str,
        class: FailureClass,
        belief: impl FnOnce(&mut Projection) -> Result<T, Failure>,
        args: impl for<'py> FnOnce(Python<'py>) -> PyResult<Bound<'py, PyTuple>>,
        finish: impl for<'py> FnOnce(&Bound<'py, PyAny>, T) -> Result<T, Failure>,
    ) -> Result<T, Failure> {
        if self.fatal.is_set() {
            return Err(Failure::new(
                class,
                format!("{method}: the run was stopped"),
            ));
        }
        let before = self.inner.belief().fork();
        let planned = belief(&mut self.inner)?;
        let domain = self.domain.clone();
        let classes = domain.program.failure_classes();
        let outcome = Python::attach(|py| -> Result<T, Failure> {
            let object = self.object.clone_ref(py);
            let obj = object.bind(py);
            let call = || -> PyResult<Option<Bound<'_, PyAny>>> {
                if !obj.hasattr(method)? {
                    return Ok(None);
                }
                Ok(Some(obj.call_method1(method, args(py)?)?))
            };
            let result = match call() {
                Ok(None) => return Ok(planned),
                Ok(Some(r)) => finish(&r, planned)?,
                Err(e) => return Err(failure_of(py, method, class, classes, &e, &self.fatal)),
            };
            self.read_back(obj)
                .map_err(|e| failure_of(py, method, class, classes, &e, &self.fatal))?;
            Ok(result)
        });
        if outcome.is_err() {
            *self.inner.belief_mut() = before;
        }
        outcome
    }

    /// Corrects the belief with the robot's `localize()` and
    /// `joint_states()`, if it has them.
    fn read_back(&mut self, obj: &Bound<'_, PyAny>) -> PyResult<()> {
        let world = self.inner.belief_mut();
        if obj.hasattr("localize")? {
            let (x, y, yaw): (f64, f64, f64) = obj.call_method0("localize")?.extract()?;
            world
                .set_base(x, y, yaw)
                .map_err(|e| PyException::new_err(format!("localize: {e}")))?;
        }
        if obj.hasattr("joint_states")? {
            let states = obj.call_method0("joint_states")?;
            let d = states.cast::<PyDict>()?;
            let mut values: Vec<(String, f64)> = Vec::with_capacity(d.len());
            for (k, v) in d.iter() {
                values.push((k.extract()?, v.extract()?));
            }
            let refs: Vec<(&str, f64)> = values.iter().map(|(k, v)| (k.as_str(), *v)).collect();
            world
                .set_joints(&refs)
                .map_err(|e| PyException::new_err(format!("joint_states: {e}")))?;
        }
        Ok(())
    }
}

fn seconds(
    method: &'static str,
    class: FailureClass,
) -> impl for<'py> FnOnce(&Bound<'py, PyAny>, Duration) -> Result<Duration, Failure> {
    move |r, planned| duration_of(method, r, planned, class)
}

impl ProcessModules for PythonBackend {
    fn belief(&self) -> &World {
        self.inner.belief()
    }

    fn navigate(&mut self, goal: BasePose) -> Result<Duration, Failure> {
        let class = FailureClass::NavigationLowLevel;
        self.motion(
            "navigate",
            class,
            |p| p.navigate(goal),
            |py| PyTuple::new(py, [goal.x, goal.y, goal.yaw]),
            seconds("navigate", class),
        )
    }

    fn park_arms(&mut self) -> Result<Duration, Failure> {
        let class = FailureClass::ManipulationLowLevel;
        self.motion(
            "park_arms",
            class,
            |p| p.park_arms(),
            |py| Ok(PyTuple::empty(py)),
            seconds("park_arms", class),
        )
    }

    fn move_torso(&mut self, height: f64) -> Result<Duration, Failure> {
        let class = FailureClass::ManipulationLowLevel;
        self.motion(
            "move_torso",
            class,
            |p| p.move_torso(height),
            |py| PyTuple::new(py, [height]),
            seconds("move_torso", class),
        )
    }

    fn look_at(&mut self, point: Point3<f64>) -> Result<Duration, Failure> {
        let class = FailureClass::PtuLowLevel;
        self.motion(
            "look_at",
            class,
            |p| p.look_at(point),
            |py| PyTuple::new(py, [PyTuple::new(py, [point.x, point.y, point.z])?]),
            seconds("look_at", class),
        )
    }

    fn detect(&mut self, object_type: &str) -> Result<(Vec<Detection>, Duration), Failure> {
        let class = FailureClass::PerceptionLowLevel;
        let has = Python::attach(|py| self.object.bind(py).hasattr("detect").unwrap_or(false));
        if !has {
            return self.inner.detect(object_type);
        }
        let perception_s = self.domain.scene.timing.perception_s;
        let ty = object_type.to_owned();
        let found = self.motion(
            "detect",
            class,
            |_| Ok(Vec::new()),
            |py| PyTuple::new(py, [ty.as_str()]),
            |r, _| {
                let items: Vec<(String, Bound<'_, PyAny>)> = r.extract().map_err(|e| {
                    Failure::new(
                        class,
                        format!("Python process module detect returned {r}, expected [(object name, (4, 4) pose), ...]: {e}"),
                    )
                })?;
                items
                    .into_iter()
                    .enumerate()
                    .map(|(i, (object, pose))| {
                        let a: PyArrayLike2<'_, f64, AllowTypeChange> = pose.extract().map_err(|e| {
                            Failure::new(class, format!("detect: pose {i}: {e}"))
                        })?;
                        let pose = pose_from_view(a.as_array(), &|| format!("detect: pose {i}"))
                            .map_err(|e| Failure::new(class, format!("{}", PyErr::from(e))))?;
                        Ok(Detection {
                            object,
                            object_type: object_type.to_owned(),
                            pose,
                        })
                    })
                    .collect()
            },
        )?;
        if found.is_empty() {
            return Err(Failure::new(
                FailureClass::PerceptionObjectNotFound,
                format!("no {object_type} in view"),
            ));
        }
        let world = self.inner.belief_mut();
        for d in &found {
            world.set_object_pose(&d.object, d.pose).map_err(|e| {
                Failure::new(
                    class,
                    format!("detect: the robot saw \"{}\": {e}", d.object),
                )
            })?;
        }
        Ok((found, Duration::from_secs_f64(perception_s.max(0.0))))
    }

    fn move_arm(
        &mut self,
        arm: &str,
        key_poses: &[Isometry3<f64>],
        touching: Option<&str>,
    ) -> Result<Duration, Failure> {
        let class = FailureClass::ManipulationLowLevel;
        let arm_name = arm.to_owned();
        let touch = touching.map(str::to_owned);
        let poses = key_poses.to_vec();
        self.motion(
            "move_arm",
            class,
            |p| p.move_arm(arm, key_poses, touching),
            move |py| {
                let arrays: Vec<_> = poses.iter().map(|p| pose_to_array(py, p)).collect();
                let stacked = py.import("numpy")?.call_method1("stack", (arrays,))?;
                PyTuple::new(
                    py,
                    [
                        arm_name.into_pyobject(py)?.into_any(),
                        stacked,
                        touch.into_pyobject(py)?.into_any(),
                    ],
                )
            },
            seconds("move_arm", class),
        )
    }

    fn set_gripper(&mut self, arm: &str, opening: f64) -> Result<Duration, Failure> {
        let class = FailureClass::GripperLowLevel;
        let a = arm.to_owned();
        self.motion(
            "set_gripper",
            class,
            |p| p.set_gripper(arm, opening),
            move |py| {
                PyTuple::new(
                    py,
                    [
                        a.into_pyobject(py)?.into_any(),
                        opening.into_pyobject(py)?.into_any(),
                    ],
                )
            },
            seconds("set_gripper", class),
        )
    }

    fn grip(&mut self, arm: &str, object: &str, force: f64) -> Result<Duration, Failure> {
        let class = FailureClass::GripperLowLevel;
        let (a, o) = (arm.to_owned(), object.to_owned());
        self.motion(
            "grip",
            class,
            |p| p.grip(arm, object, force),
            move |py| {
                PyTuple::new(
                    py,
                    [
                        a.into_pyobject(py)?.into_any(),
                        o.into_pyobject(py)?.into_any(),
                        force.into_pyobject(py)?.into_any(),
                    ],
                )
            },
            seconds("grip", class),
        )
    }

    fn release(&mut self, arm: &str) -> Result<Duration, Failure> {
        let class = FailureClass::GripperLowLevel;
        let a = arm.to_owned();
        self.motion(
            "release",
            class,
            |p| p.release(arm),
            move |py| PyTuple::new(py, [a.as_str()]),
            seconds("release", class),
        )
    }
}
