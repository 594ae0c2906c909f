//! Scene files: the one module of this crate that reads files. A scene is
//! data (docs/scene.md): the environment URDF, the robot (its description
//! file and initial base pose), the movable objects with their types, models,
//! poses and grasps, the transports (object, search surface, target pose) and
//! the noise model of the simulated reality.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Isometry3;
use prospect_world::loader::{LoadConfig, load_environment, load_robot, read_urdf};
use prospect_world::{Geometry, ObjectModel, StaticWorld, World};
use serde::Deserialize;

use crate::error::FetchDeliverError;
use crate::grasp::Grasp;
use crate::noise::{NoiseModel, Timing};

/// A movable object of a scene, beyond its geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneObject {
    /// Its unique name, e.g. `milk`.
    pub name: String,
    /// Its type, e.g. `milk`: what designators describe it by.
    pub object_type: String,
    /// The grasps its shape allows.
    pub grasps: Vec<Grasp>,
    /// Half its height (metres): where a top grasp takes it.
    pub half_height: f64,
    /// The extents of its bounding box in its own frame (x, y, z; metres).
    pub size: [f64; 3],
}

/// One transport of a scene: search an object, fetch it, deliver it.
#[derive(Debug, Clone, PartialEq)]
pub struct Transport {
    /// The object's name.
    pub object: String,
    /// The support surface it is searched on.
    pub search_surface: String,
    /// The surface it is delivered to.
    pub target_surface: String,
    /// The object's target pose.
    pub target: Isometry3<f64>,
}

/// A loaded scene: the static world, the ground-truth initial state, and what
/// to do in it.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene's name.
    pub name: String,
    /// The file it was loaded from.
    pub file: PathBuf,
    /// Geometry shared by every fork.
    pub statics: Arc<StaticWorld>,
    /// The true initial state of the world (robot base, joints, object poses).
    pub initial: World,
    /// The movable objects, in the order of the static world.
    pub objects: Vec<SceneObject>,
    /// The transports, in order.
    pub transports: Vec<Transport>,
    /// The simulated reality's noise.
    pub noise: NoiseModel,
    /// The simulated clock's durations.
    pub timing: Timing,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    name: String,
    environment: PathBuf,
    #[serde(default)]
    surfaces: Vec<String>,
    robot: RobotEntry,
    #[serde(default)]
    objects: Vec<ObjectEntry>,
    #[serde(default)]
    transport: Vec<TransportEntry>,
    #[serde(default)]
    noise: NoiseModel,
    #[serde(default)]
    timing: Timing,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotEntry {
    description: PathBuf,
    base: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseEntry {
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectEntry {
    name: String,
    #[serde(rename = "type")]
    object_type: String,
    model: PathBuf,
    pose: PoseEntry,
    grasps: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetEntry {
    surface: String,
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TransportEntry {
    object: String,
    search_surface: String,
    target: TargetEntry,
}

fn pose_of(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        nalgebra::Translation3::new(xyz[0], xyz[1], xyz[2]),
        nalgebra::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

fn all_finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

impl Scene {
    /// Loads a scene file and everything it refers to (paths are relative to
    /// the scene file). Every problem is a [`FetchDeliverError`] that names
    /// the file and the element.
    pub fn load(path: &Path) -> Result<Scene, FetchDeliverError> {
        let io = |e: std::io::Error| FetchDeliverError::Io {
            file: path.to_path_buf(),
            message: e.to_string(),
        };
        if path.is_dir() {
            return Err(FetchDeliverError::Io {
                file: path.to_path_buf(),
                message: "is a directory, not a scene file".into(),
            });
        }
        let text = std::fs::read_to_string(path).map_err(io)?;
        let file: SceneFile =
            toml::from_str(&text).map_err(|e| FetchDeliverError::SceneSyntax {
                file: path.to_path_buf(),
                message: one_line_toml_error(&text, &e),
            })?;
        let dir = path.parent().unwrap_or_else(|| Path::new("."));
        let bad =
            |element: String, message: String| FetchDeliverError::invalid(path, element, message);

        let resolve = |p: &Path, what: &str| -> Result<PathBuf, FetchDeliverError> {
            let full = dir.join(p);
            if full.canonicalize().ok() == path.canonicalize().ok() {
                return Err(bad(
                    what.into(),
                    format!("refers to the scene file itself ({})", p.display()),
                ));
            }
            if full.is_dir() {
                return Err(bad(
                    what.into(),
                    format!("{} is a directory, not a file", full.display()),
                ));
            }
            Ok(full)
        };

        let environment = load_environment(
            &resolve(&file.environment, "environment")?,
            &LoadConfig::default(),
        )?;
        for s in &file.surfaces {
            if environment.surface_region(s).is_err() {
                return Err(bad(
                    "surfaces".into(),
                    format!(
                        "\"{s}\" is not a support surface of the environment (a link with a flat top)"
                    ),
                ));
            }
        }
        let robot = load_robot(&resolve(&file.robot.description, "[robot] description")?)?;
        if !all_finite(&file.robot.base) {
            return Err(bad(
                "[robot] base".into(),
                format!("{:?}: every number must be finite", file.robot.base),
            ));
        }

        let mut models = Vec::new();
        let mut objects = Vec::new();
        let mut poses = Vec::new();
        for o in &file.objects {
            let element = format!("[[objects]] \"{}\"", o.name);
            if objects.iter().any(|x: &SceneObject| x.name == o.name) {
                return Err(bad(element, "two objects have this name".into()));
            }
            if !all_finite(&o.pose.xyz) || !all_finite(&o.pose.rpy) {
                return Err(bad(element, "pose: every number must be finite".into()));
            }
            let (urdf, _) = read_urdf(
                &resolve(&o.model, &format!("{element} model"))?,
                &LoadConfig::default(),
            )?;
            let geometry = urdf
                .links
                .first()
                .and_then(|l| l.collisions.first())
                .map(|c| c.geometry.clone())
                .ok_or_else(|| {
                    bad(
                        element.clone(),
                        format!("model {} has no collision geometry", o.model.display()),
                    )
                })?;
            let half_height = half_height_of(&geometry);
            let mut grasps = Vec::new();
            for g in &o.grasps {
                grasps.push(
                    g.parse::<Grasp>()
                        .map_err(|m| bad(format!("{element} grasps"), m))?,
                );
            }
            if grasps.is_empty() {
                return Err(bad(
                    element,
                    "grasps: an object needs at least one grasp".into(),
                ));
            }
            let model = ObjectModel::new(&o.name, &o.object_type, geometry)?;
            let extents = model.local_aabb.maxs - model.local_aabb.mins;
            let size = [
                f64::from(extents.x),
                f64::from(extents.y),
                f64::from(extents.z),
            ];
            models.push(model);
            poses.push(pose_of(o.pose.xyz, o.pose.rpy));
            objects.push(SceneObject {
                name: o.name.clone(),
                object_type: o.object_type.clone(),
                grasps,
                half_height,
                size,
            });
        }

        let mut transports = Vec::new();
        for t in &file.transport {
            let element = format!("[[transport]] \"{}\"", t.object);
            if !objects.iter().any(|o| o.name == t.object) {
                return Err(bad(
                    element,
                    format!("no object named \"{}\" in [[objects]]", t.object),
                ));
            }
            for s in [&t.search_surface, &t.target.surface] {
                let region = environment.surface_region(s).map_err(|_| {
                    bad(
                        element.clone(),
                        format!("\"{s}\" is not a support surface of the environment"),
                    )
                })?;
                if region.area() <= 0.0 {
                    return Err(bad(element.clone(), format!("surface \"{s}\" is empty")));
                }
            }
            if !all_finite(&t.target.xyz) || !all_finite(&t.target.rpy) {
                return Err(bad(element, "target: every number must be finite".into()));
            }
            transports.push(Transport {
                object: t.object.clone(),
                search_surface: t.search_surface.clone(),
                target_surface: t.target.surface.clone(),
                target: pose_of(t.target.xyz, t.target.rpy),
            });
        }
        file.noise
            .validate()
            .map_err(|m| bad("[noise]".into(), m))?;
        file.timing
            .validate()
            .map_err(|m| bad("[timing]".into(), m))?;

        let statics = Arc::new(StaticWorld::new(robot, environment, models)?);
        let mut initial = World::new(statics.clone());
        initial.set_base(file.robot.base[0], file.robot.base[1], file.robot.base[2])?;
        for (o, pose) in objects.iter().zip(&poses) {
            initial.set_object_pose(&o.name, *pose)?;
        }
        Ok(Scene {
            name: file.name,
            file: path.to_path_buf(),
            statics,
            initial,
            objects,
            transports,
            noise: file.noise,
            timing: file.timing,
        })
    }

    /// The scene object called `name`.
    pub fn object(&self, name: &str) -> Result<&SceneObject, FetchDeliverError> {
        self.objects.iter().find(|o| o.name == name).ok_or_else(|| {
            let known: Vec<&str> = self.objects.iter().map(|o| o.name.as_str()).collect();
            FetchDeliverError::Invalid(format!(
                "{}: no object named \"{name}\" (objects: {})",
                self.file.display(),
                known.join(", ")
            ))
        })
    }

    /// The transport of the object called `name`.
    pub fn transport(&self, name: &str) -> Result<&Transport, FetchDeliverError> {
        self.object(name)?;
        self.transports
            .iter()
            .find(|t| t.object == name)
            .ok_or_else(|| {
                FetchDeliverError::Invalid(format!(
                    "{}: object \"{name}\" has no [[transport]]",
                    self.file.display()
                ))
            })
    }
}

fn half_height_of(geometry: &Geometry) -> f64 {
    match geometry {
        Geometry::Box { size } => size[2] / 2.0,
        Geometry::Cylinder { length, .. } => length / 2.0,
        Geometry::Sphere { radius } => *radius,
        Geometry::Mesh(m) => {
            let (lo, hi) = m
                .vertices
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v[2] as f64), hi.max(v[2] as f64))
                });
            if lo.is_finite() { (hi - lo) / 2.0 } else { 0.0 }
        }
    }
}

/// toml's messages span several lines (a snippet of the file); the CLI wants
/// one line with the position.
fn one_line_toml_error(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim().to_string();
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}
