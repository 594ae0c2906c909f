//! Scene files: the one module of this crate that reads files. A scene is
//! data (docs/scene.md): the environment URDF, the robot (its description
//! file and initial base pose), the movable objects with their types, models,
//! poses and grasps, the transports (object, search surface, target pose) and
//! the noise model of the simulated reality. Paths are relative to the
//! scene file and may name environment variables as `${NAME}`
//! ([`expand_path`]).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Isometry3;
use prospect_world::loader::{
    LoadConfig, expand_path, load_environment, load_robot, one_line_toml_error, read_urdf,
};
use prospect_world::{
    Body, CollisionConfig, CollisionMode, CollisionQuery, Geometry, ObjectModel, StaticWorld,
    SupportSurface, World, WorldError,
};
use serde::Deserialize;

use crate::error::FetchDeliverError;
use crate::grasp::Grasp;
use crate::grasping::{Hand, frame_extents, grasps_for};
use crate::noise::{NoiseModel, Timing};

/// A movable object of a scene, beyond its geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneObject {
    /// Its unique name, e.g. `milk`.
    pub name: String,
    /// Its type, e.g. `milk`: what designators describe it by.
    pub object_type: String,
    /// Its grasps: the scene's `grasps`, or those derived from its shape
    /// and the robot's hand ([`crate::grasping::grasps_for`]).
    pub grasps: Vec<Grasp>,
    /// Half its height (metres): where a top grasp takes it.
    pub half_height: f64,
    /// The extents of its bounding box in its own frame (x, y, z; metres).
    pub size: [f64; 3],
    /// Where on the object its grasps are taken: a frame in the object's
    /// frame (the scene's `grasp_frame`, identity by default). Every grasp
    /// is the tool's pose relative to it: a grasp frame at a bowl's rim
    /// makes a top grasp take the rim, one raised above the centre makes
    /// a side grasp take a box higher up.
    pub grasp_frame: Isometry3<f64>,
    /// How far (metres) above the grasp frame a side grasp takes it, for
    /// the robot's hand to clear the surface the object stands on
    /// ([`crate::grasping::Hand::side_grasp_raise`]).
    pub side_grasp_raise: f64,
    /// Whether its shape is an upright cylinder, unchanged by a turn about
    /// its vertical axis: its grasps may then be taken at any
    /// [grasp turn](SceneObject::turned_reference) (a bowl's rim anywhere
    /// around, a cup from any side).
    pub round: bool,
}

impl SceneObject {
    /// The frame that `grasp` is taken relative to, in the object's frame:
    /// the grasp frame, raised by [`SceneObject::side_grasp_raise`] for a
    /// side grasp.
    pub fn grasp_reference(&self, grasp: Grasp) -> Isometry3<f64> {
        if grasp == Grasp::Top || self.side_grasp_raise == 0.0 {
            self.grasp_frame
        } else {
            self.grasp_frame * nalgebra::Translation3::new(0.0, 0.0, self.side_grasp_raise)
        }
    }

    /// The frame that `grasp` is taken relative to, turned by `turn`
    /// (radians) about the object's vertical axis: the grasp reference
    /// itself for an object that is not [round](SceneObject::round), whose
    /// grasps do not turn.
    ///
    /// ```
    /// use nalgebra::Isometry3;
    /// use prospect_fetch_deliver::grasp::Grasp;
    /// use prospect_fetch_deliver::scene::SceneObject;
    /// let mut bowl = SceneObject {
    ///     name: "bowl".into(),
    ///     object_type: "bowl".into(),
    ///     grasps: vec![Grasp::Top],
    ///     half_height: 0.0275,
    ///     size: [0.16, 0.16, 0.055],
    ///     grasp_frame: Isometry3::translation(-0.06, 0.0, 0.0), // at its rim
    ///     side_grasp_raise: 0.0,
    ///     round: true,
    /// };
    /// // Half a turn takes the rim grasp to the opposite side.
    /// let half = bowl.turned_reference(Grasp::Top, std::f64::consts::PI);
    /// assert!((half.translation.x - 0.06).abs() < 1e-12);
    /// // A box's grasps do not turn.
    /// bowl.round = false;
    /// assert_eq!(bowl.turned_reference(Grasp::Top, 1.0), bowl.grasp_reference(Grasp::Top));
    /// ```
    pub fn turned_reference(&self, grasp: Grasp, turn: f64) -> Isometry3<f64> {
        let reference = self.grasp_reference(grasp);
        if !self.round || turn == 0.0 {
            return reference;
        }
        Isometry3::rotation(nalgebra::Vector3::z() * turn) * reference
    }

    /// The extents of its bounding box along the axes of its grasp frame
    /// (x, y, z; metres): what the gripper's fingers close across.
    pub fn grasp_size(&self) -> [f64; 3] {
        frame_extents(&self.grasp_frame, self.size)
    }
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
    #[serde(default = "environment_collision")]
    collision: CollisionConfig,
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
    #[serde(default)]
    grasps: Option<Vec<String>>,
    #[serde(default)]
    grasp_frame: Option<PoseEntry>,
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

/// How a scene's environment meshes become collision shapes when the scene
/// does not say: convex decompositions, which keep sinks, shelves and the
/// space under table tops open (docs/scene.md).
pub const DEFAULT_ENVIRONMENT_COLLISION: CollisionMode = CollisionMode::Decomposition;

fn environment_collision() -> CollisionConfig {
    DEFAULT_ENVIRONMENT_COLLISION.into()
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
    /// Whether the file at `path` is a scene file: TOML with an
    /// `environment` and at least one `[[transport]]` (not a robot
    /// description, say). It does not check the scene: [`Scene::load`] does.
    ///
    /// ```
    /// use prospect_fetch_deliver::Scene;
    /// let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
    /// assert!(Scene::is_scene_file(&assets.join("scenes/breakfast.toml")));
    /// assert!(!Scene::is_scene_file(&assets.join("robots/pr2/pr2.toml")));
    /// ```
    pub fn is_scene_file(path: &Path) -> bool {
        std::fs::read_to_string(path)
            .ok()
            .and_then(|t| t.parse::<toml::Table>().ok())
            .is_some_and(|t| t.contains_key("environment") && t.contains_key("transport"))
    }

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
            let full = dir.join(expand_path(p).map_err(|m| bad(what.into(), m))?);
            // Two paths that do not exist are not the same file.
            if let (Ok(a), Ok(b)) = (full.canonicalize(), path.canonicalize())
                && a == b
            {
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
            if !full.exists() {
                return Err(bad(
                    what.into(),
                    format!("{} does not exist", full.display()),
                ));
            }
            Ok(full)
        };

        let environment = load_environment(
            &resolve(&file.environment, "environment")?,
            &LoadConfig {
                collision: file.collision.default,
                link_collision: file.collision.links.clone(),
                ..LoadConfig::default()
            },
        )
        .map_err(|e| match e {
            WorldError::UnknownCollisionLink { file: urdf, link } => bad(
                "collision".into(),
                format!(
                    "links: \"{link}\" is not a link of {}",
                    urdf.file_name().map_or_else(
                        || urdf.display().to_string(),
                        |n| n.to_string_lossy().into_owned()
                    )
                ),
            ),
            e => e.into(),
        })?;
        let known_surfaces = || {
            let names: Vec<&str> = environment
                .surfaces()
                .iter()
                .map(|s| s.name.as_str())
                .collect();
            names.join(", ")
        };
        for s in &file.surfaces {
            if environment.surface_region(s).is_err() {
                return Err(bad(
                    "surfaces".into(),
                    format!(
                        "\"{s}\" is not a support surface of the environment (a link with a flat top; it has: {})",
                        known_surfaces()
                    ),
                ));
            }
        }
        let robot = load_robot(&resolve(&file.robot.description, "[robot] description")?)?;
        let hand = Hand::of(&robot);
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
            if o.name.trim().is_empty() {
                return Err(bad(element, "name must not be empty".into()));
            }
            if o.object_type.trim().is_empty() {
                return Err(bad(element, "type must not be empty".into()));
            }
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
            let given_frame = match &o.grasp_frame {
                Some(g) if !all_finite(&g.xyz) || !all_finite(&g.rpy) => {
                    return Err(bad(
                        element,
                        "grasp_frame: every number must be finite".into(),
                    ));
                }
                Some(g) => Some(pose_of(g.xyz, g.rpy)),
                None => None,
            };
            let (grasps, grasp_frame) = match &o.grasps {
                Some(list) => {
                    let mut grasps = Vec::new();
                    for g in list {
                        grasps.push(
                            g.parse::<Grasp>()
                                .map_err(|m| bad(format!("{element} grasps"), m))?,
                        );
                    }
                    if grasps.is_empty() {
                        return Err(bad(
                            element,
                            "grasps: an object needs at least one grasp (leave `grasps` out to derive them from its shape)".into(),
                        ));
                    }
                    (grasps, given_frame.unwrap_or_else(Isometry3::identity))
                }
                None => {
                    let derived = hand
                        .as_ref()
                        .and_then(|h| grasps_for(&geometry, h, given_frame.as_ref()))
                        .ok_or_else(|| {
                            bad(
                                element.clone(),
                                format!(
                                    "grasps: none can be derived for model {} and the robot's gripper{}; list them in `grasps`",
                                    o.model.display(),
                                    hand.as_ref().map_or(String::new(), |h| format!(
                                        " (opening up to {:.3} m, reaching {:.3} m below its tool frame)",
                                        h.max_opening, h.reach_below
                                    ))
                                ),
                            )
                        })?;
                    (derived.grasps, derived.grasp_frame)
                }
            };
            let model = ObjectModel::new(&o.name, &o.object_type, geometry.clone())
                .map_err(|e| bad(element.clone(), format!("model {}: {e}", o.model.display())))?;
            let extents = model.local_aabb.maxs - model.local_aabb.mins;
            let size = [
                f64::from(extents.x),
                f64::from(extents.y),
                f64::from(extents.z),
            ];
            let half_height = half_height_of(&geometry);
            let side_grasp_raise = hand.as_ref().map_or(0.0, |h| {
                let along_frame = frame_extents(&grasp_frame, size);
                h.side_grasp_raise(along_frame[2] / 2.0, grasp_frame.translation.z)
            });
            models.push(model);
            poses.push(pose_of(o.pose.xyz, o.pose.rpy));
            objects.push(SceneObject {
                name: o.name.clone(),
                object_type: o.object_type.clone(),
                grasps,
                half_height,
                size,
                grasp_frame,
                side_grasp_raise,
                round: matches!(geometry, Geometry::Cylinder { .. }),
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
            for (key, s) in [
                ("search_surface", &t.search_surface),
                ("target surface", &t.target.surface),
            ] {
                let region = environment.surface_region(s).map_err(|_| {
                    bad(
                        element.clone(),
                        format!(
                            "{key} \"{s}\" is not a support surface of the environment (it has: {})",
                            known_surfaces()
                        ),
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
        check_poses(path, &initial, &transports)?;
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

/// How far (metres) the robot's base may be outside the bounding box of the
/// environment's shapes.
const BASE_MARGIN: f64 = 5.0;

/// How far (metres) above its surface an object's lowest point may be and
/// still count as resting on it.
const REST_TOLERANCE: f64 = 0.02;

/// Checks where things are in the initial state `world`: the robot's base
/// near the environment and clear of it and of the objects, every object
/// clear of the environment and of the others, resting on the search
/// surface of its transport within some arm's reach, and every target
/// resting on its surface, clear of the environment, within reach.
fn check_poses(
    path: &Path,
    world: &World,
    transports: &[Transport],
) -> Result<(), FetchDeliverError> {
    let bad = |element: String, message: String| FetchDeliverError::invalid(path, element, message);
    let statics = world.statics();
    let env = statics.environment();
    let b = world.state().base;
    if let Some([x0, y0, x1, y1]) = env.shapes().iter().fold(None, |acc: Option<[f64; 4]>, s| {
        let (lo, hi) = (s.aabb.mins, s.aabb.maxs);
        let [a, b, c, d] = acc.unwrap_or([
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ]);
        Some([
            a.min(f64::from(lo.x)),
            b.min(f64::from(lo.y)),
            c.max(f64::from(hi.x)),
            d.max(f64::from(hi.y)),
        ])
    }) {
        let m = BASE_MARGIN;
        if !(x0 - m <= b.x && b.x <= x1 + m && y0 - m <= b.y && b.y <= y1 + m) {
            return Err(bad(
                "[robot] base".into(),
                format!(
                    "{:?} is far outside the environment (its shapes span x {x0:.2} .. {x1:.2}, y {y0:.2} .. {y1:.2})",
                    [b.x, b.y, b.yaw]
                ),
            ));
        }
    }
    let mut scratch = statics.scratch();
    let only = |environment: bool, objects: bool, objects_environment: bool| CollisionQuery {
        environment,
        objects,
        self_collision: false,
        objects_environment,
        ..CollisionQuery::default()
    };
    if world.check(&mut scratch, &only(true, true, false))?
        && let Some(p) = world.named_pairs(&scratch).first()
    {
        return Err(bad(
            "[robot] base".into(),
            format!(
                "the robot at {:?} collides: link \"{}\" with {} \"{}\"",
                [b.x, b.y, b.yaw],
                p.a.1,
                body_kind(p.b.0),
                p.b.1
            ),
        ));
    }
    if world.check(&mut scratch, &only(false, false, true))?
        && let Some(p) = world.named_pairs(&scratch).first()
    {
        return Err(bad(
            format!("[[objects]] \"{}\"", p.a.1),
            format!("pose: it is inside {} \"{}\"", body_kind(p.b.0), p.b.1),
        ));
    }
    let reach = tool_heights(world);
    for t in transports {
        let i = statics.object_index(&t.object)?;
        let model = &statics.objects()[i];
        let surface = world.surface_region(&t.search_surface)?;
        let pose = world.object_pose(&t.object)?;
        let element = format!("[[objects]] \"{}\"", t.object);
        rests_on(model, &pose, surface, reach).map_err(|m| {
            bad(
                element,
                format!("pose: {m} (its [[transport]] searches it there)"),
            )
        })?;
        let element = format!("[[transport]] \"{}\"", t.object);
        let target = world.surface_region(&t.target_surface)?;
        rests_on(model, &t.target, target, reach)
            .map_err(|m| bad(element.clone(), format!("target: {m}")))?;
        let mut at_target = world.fork();
        at_target.set_object_pose(&t.object, t.target)?;
        at_target.check(&mut scratch, &only(false, false, true))?;
        let hit = scratch.pairs().iter().find_map(|p| match (p.a, p.b) {
            (Body::Object(o), Body::Environment(_)) if o == i => Some(statics.body_name(p.b)),
            _ => None,
        });
        if let Some(link) = hit {
            return Err(bad(
                element,
                format!("target: the object there is inside environment link \"{link}\""),
            ));
        }
    }
    Ok(())
}

/// `environment link` or `object`: what a [`prospect_world::NamedPair`]'s
/// kind is, in a message.
fn body_kind(kind: &str) -> &str {
    if kind == "environment" {
        "environment link"
    } else {
        kind
    }
}

/// Whether `model` at `pose` rests on `surface` (its centre above it, its
/// lowest point no more than [`REST_TOLERANCE`] above it) and some part of
/// it is within the heights `reach` that a tool frame can reach; the
/// message says what is wrong.
fn rests_on(
    model: &ObjectModel,
    pose: &Isometry3<f64>,
    surface: &SupportSurface,
    reach: Option<(f64, f64)>,
) -> Result<(), String> {
    let (x, y) = (pose.translation.x, pose.translation.y);
    let (lo, hi) = z_range(model, pose);
    let name = &surface.name;
    if !surface.contains(x, y, 0.0) {
        return Err(format!(
            "its centre ({x:.3}, {y:.3}) is not on surface \"{name}\""
        ));
    }
    if lo - surface.z > REST_TOLERANCE {
        return Err(format!(
            "it floats {:.3} m above surface \"{name}\" (its lowest point at z {lo:.3} m, the surface at {:.3} m)",
            lo - surface.z,
            surface.z
        ));
    }
    if let Some((low, high)) = reach
        && (hi < low || lo > high)
    {
        return Err(format!(
            "at z {lo:.2} .. {hi:.2} m it is out of every arm's reach (tool frames reach z {low:.2} .. {high:.2} m at most)"
        ));
    }
    Ok(())
}

/// The lowest and highest z of the bounding box of `model` at `pose` (a
/// bound: the box's corners, not the shape's points).
fn z_range(model: &ObjectModel, pose: &Isometry3<f64>) -> (f64, f64) {
    let (a, b) = (model.local_aabb.mins, model.local_aabb.maxs);
    let mut range = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..8 {
        let corner = nalgebra::Point3::new(
            f64::from(if k & 1 == 0 { a.x } else { b.x }),
            f64::from(if k & 2 == 0 { a.y } else { b.y }),
            f64::from(if k & 4 == 0 { a.z } else { b.z }),
        );
        let z = (pose * corner).z;
        range = (range.0.min(z), range.1.max(z));
    }
    range
}

/// The lowest and highest z that any tool frame of the robot can reach over
/// the torso's range (a bound: each arm's reach sphere around its first
/// joint); `None` when the robot has no arm.
fn tool_heights(world: &World) -> Option<(f64, f64)> {
    let robot = world.statics().robot();
    let mut w = world.fork();
    let torso = robot.description().torso.as_ref().and_then(|t| {
        let (lo, hi) = robot.model().joint(&t.joint)?.limits?;
        Some((t.joint.as_str(), [lo, hi]))
    });
    let mut range: Option<(f64, f64)> = None;
    for value in torso.map_or(vec![None], |(_, v)| v.map(Some).to_vec()) {
        if let (Some((joint, _)), Some(v)) = (torso, value) {
            w.set_joint(joint, v).ok()?;
        }
        for arm in robot.arms() {
            let root = w.link_pose(robot.link_name(arm.root_link)).ok()?;
            let centre = root * nalgebra::Point3::from(arm.chain.reach_center());
            let r = arm.chain.max_reach();
            let (lo, hi) = range.unwrap_or((f64::INFINITY, f64::NEG_INFINITY));
            range = Some((lo.min(centre.z - r), hi.max(centre.z + r)));
        }
    }
    range
}

fn half_height_of(geometry: &Geometry) -> f64 {
    match geometry {
        Geometry::Box { size } => size[2] / 2.0,
        Geometry::Cylinder { length, .. } => length / 2.0,
        Geometry::Sphere { radius } => *radius,
        Geometry::Mesh(m) => half_height_of_vertices(std::slice::from_ref(m)),
        Geometry::ConvexParts(parts) => half_height_of_vertices(parts),
    }
}

/// Half the height of the vertices of `meshes` (0 without vertices).
fn half_height_of_vertices(meshes: &[prospect_world::MeshData]) -> f64 {
    let (lo, hi) = meshes
        .iter()
        .flat_map(|m| &m.vertices)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v[2] as f64), hi.max(v[2] as f64))
        });
    if lo.is_finite() { (hi - lo) / 2.0 } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-object scene on the repository's assets, with `edits` applied
    /// (`(old, new)`: `old` must occur).
    fn load_edited(name: &str, edits: &[(&str, &str)]) -> Result<Scene, FetchDeliverError> {
        let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
        let text = format!(
            r#"name = "t"
environment = "{a}/kitchen/kitchen.urdf"
[robot]
description = "{a}/robots/pr2/pr2.toml"
base = [0.3, 0.5, 0.0]
[[objects]]
name = "milk"
type = "milk"
model = "{a}/objects/milk.urdf"
pose = {{ xyz = [1.32, 0.10, 0.95] }}
grasps = ["front"]
[[transport]]
object = "milk"
search_surface = "sink_area_surface"
target = {{ surface = "dining_table_surface", xyz = [-0.86, -0.95, 0.84] }}
"#,
            a = assets.display()
        );
        let mut text = text;
        for (old, new) in edits {
            assert!(text.contains(old), "{old}");
            text = text.replacen(old, new, 1);
        }
        let dir =
            std::env::temp_dir().join(format!("prospect-scene-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("scene.toml");
        std::fs::write(&file, text).unwrap();
        let scene = Scene::load(&file);
        std::fs::remove_dir_all(&dir).unwrap();
        scene
    }

    #[test]
    fn grasps_left_out_are_derived_from_the_shape_and_the_hand() {
        let derived = load_edited("derived", &[("grasps = [\"front\"]\n", "")]).unwrap();
        let milk = &derived.objects[0];
        // The 1 l carton is 9.5 cm across its front: too wide for the
        // PR2's 9 cm gripper; 6 cm across its sides.
        let names: Vec<&str> = milk.grasps.iter().map(|g| g.as_str()).collect();
        assert_eq!(names, ["left", "right"]);
        assert_eq!(milk.grasp_frame, Isometry3::identity());
        // 20 cm high: the PR2's fingers clear the counter at its centre.
        assert_eq!(milk.side_grasp_raise, 0.0);

        let bowl = load_edited(
            "derived-bowl",
            &[
                ("grasps = [\"front\"]\n", ""),
                ("objects/milk.urdf", "objects/bowl.urdf"),
                ("0.95] }", "0.8775] }"),
                ("-0.95, 0.84]", "-0.95, 0.7675]"),
            ],
        )
        .unwrap();
        let o = &bowl.objects[0];
        assert_eq!(o.grasps, [Grasp::Top]);
        assert!(
            (o.grasp_frame.translation.x + 0.06).abs() < 1e-9,
            "{:?}",
            o.grasp_frame
        );
    }

    #[test]
    fn side_grasps_are_raised_for_the_hand_to_clear_the_surface() {
        // The cup, 9 cm high: the PR2's gripper reaches 3 cm below its tool
        // frame, so a side grasp takes the cup 2 cm higher than its centre
        // minus the clearance left: about 5 mm above it.
        let cup = load_edited(
            "raise-cup",
            &[
                ("objects/milk.urdf", "objects/cup.urdf"),
                ("0.95] }", "0.895] }"),
                ("-0.95, 0.84]", "-0.95, 0.785]"),
            ],
        )
        .unwrap();
        let o = &cup.objects[0];
        assert!(
            o.side_grasp_raise > 0.002 && o.side_grasp_raise < 0.01,
            "{}",
            o.side_grasp_raise
        );
        let front = o.grasp_reference(Grasp::Front);
        assert!((front.translation.z - o.side_grasp_raise).abs() < 1e-12);
        assert_eq!(o.grasp_reference(Grasp::Top), o.grasp_frame);
    }

    #[test]
    fn grasp_frames_are_read_and_checked() {
        let grasps = "grasps = [\"front\"]";
        let plain = load_edited("plain", &[]).unwrap();
        assert_eq!(plain.objects[0].grasp_frame, Isometry3::identity());
        assert_eq!(plain.objects[0].grasp_size(), plain.objects[0].size);
        let turned = load_edited(
            "frame",
            &[(
                grasps,
                "grasps = [\"front\"]\ngrasp_frame = { xyz = [0.0, 0.0, 0.04], rpy = [0, 0, 1.5707963267948966] }",
            )],
        )
        .unwrap();
        let o = &turned.objects[0];
        assert!((o.grasp_frame.translation.z - 0.04).abs() < 1e-12);
        // A quarter turn about z swaps the extents along x and y.
        let (s, g) = (o.size, o.grasp_size());
        assert!(
            (g[0] - s[1]).abs() < 1e-6 && (g[1] - s[0]).abs() < 1e-6 && (g[2] - s[2]).abs() < 1e-6
        );
        let e = load_edited(
            "nan",
            &[(
                grasps,
                "grasps = [\"front\"]\ngrasp_frame = { xyz = [nan, 0.0, 0.0] }",
            )],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("[[objects]] \"milk\": grasp_frame: every number must be finite"),
            "{e}"
        );
    }

    #[test]
    fn where_things_are_is_checked() {
        load_edited("ok", &[]).unwrap();
        let pose = "xyz = [1.32, 0.10, 0.95]";
        let target = "xyz = [-0.86, -0.95, 0.84]";
        let base = "base = [0.3, 0.5, 0.0]";
        for (name, edits, expected) in [
            (
                "wall",
                &[(pose, "xyz = [1.82, 0.10, 0.95]")][..],
                "[[objects]] \"milk\": pose: it is inside environment link \"wall_east\"",
            ),
            (
                "floats",
                &[(pose, "xyz = [1.32, 0.10, 3.95]")][..],
                "[[objects]] \"milk\": pose: it floats 3.000 m above surface \"sink_area_surface\"",
            ),
            (
                "off",
                &[(pose, "xyz = [40.0, 30.0, 0.95]")][..],
                "is not on surface \"sink_area_surface\"",
            ),
            (
                "reach",
                &[
                    (pose, "xyz = [1.905, 0.5, 2.6]"),
                    (
                        "search_surface = \"sink_area_surface\"",
                        "search_surface = \"wall_east\"",
                    ),
                ][..],
                "out of every arm's reach",
            ),
            (
                "target",
                &[(target, "xyz = [-0.86, -0.95, 0.80]")][..],
                "[[transport]] \"milk\": target: the object there is inside environment link",
            ),
            (
                "robot",
                &[(base, "base = [-1.0, 0.9, 0.0]")][..],
                "[robot] base: the robot at [-1.0, 0.9, 0.0] collides: link \"base_link\" with environment link \"kitchen_island\"",
            ),
            (
                "far",
                &[(base, "base = [1e300, 0.5, 0.0]")][..],
                "[robot] base: [1e300, 0.5, 0.0] is far outside the environment",
            ),
            (
                "type",
                &[("type = \"milk\"", "type = \" \"")][..],
                "[[objects]] \"milk\": type must not be empty",
            ),
            (
                "missing",
                &[("objects/milk.urdf", "objects/milk-not-there.urdf")][..],
                "milk-not-there.urdf does not exist",
            ),
            (
                "surface",
                &[(
                    "search_surface = \"sink_area_surface\"",
                    "search_surface = \"\"",
                )][..],
                "search_surface \"\" is not a support surface of the environment (it has: ",
            ),
        ] {
            let e = match load_edited(name, edits) {
                Ok(_) => panic!("{name}: loaded"),
                Err(e) => e.to_string(),
            };
            assert!(e.contains(expected), "{name}: {e}");
        }
    }

    #[test]
    fn the_environment_collision_mode_is_read() {
        let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
        let dir = std::env::temp_dir().join(format!("prospect-scene-{}-modes", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // A closed box 5 m away from the robot, as a mesh.
        let mut obj = String::new();
        for k in 0..8 {
            let (x, y, z) = (
                5.0 + (k & 1) as f64,
                (k >> 1 & 1) as f64,
                (k >> 2 & 1) as f64,
            );
            obj.push_str(&format!("v {x} {y} {z}\n"));
        }
        for [a, b, c, d] in [
            [1, 3, 4, 2],
            [5, 6, 8, 7],
            [1, 2, 6, 5],
            [3, 7, 8, 4],
            [1, 5, 7, 3],
            [2, 4, 8, 6],
        ] {
            obj.push_str(&format!("f {a} {b} {c}\nf {a} {c} {d}\n"));
        }
        std::fs::write(dir.join("block.obj"), obj).unwrap();
        std::fs::write(
            dir.join("room.urdf"),
            r#"<robot name="room"><link name="floor"/><link name="block"><collision><geometry><mesh filename="block.obj"/></geometry></collision></link>
<joint name="j" type="fixed"><parent link="floor"/><child link="block"/></joint></robot>"#,
        )
        .unwrap();
        let load = |collision: &str| {
            let file = dir.join("scene.toml");
            std::fs::write(
                &file,
                format!(
                    "name = \"t\"\nenvironment = \"room.urdf\"\n{collision}\n[robot]\ndescription = \"{}/robots/pr2/pr2.toml\"\nbase = [0.0, 0.0, 0.0]\n",
                    assets.display()
                ),
            )
            .unwrap();
            Scene::load(&file)
        };
        let block = |scene: &Scene| {
            let env = scene.statics.environment();
            let shape = &env.shapes()[0].shape;
            (
                shape.as_convex_polyhedron().is_some(),
                shape.as_trimesh().is_some(),
            )
        };
        assert_eq!(
            block(&load("collision = \"convex\"").unwrap()),
            (true, false)
        );
        assert_eq!(block(&load("collision = \"mesh\"").unwrap()), (false, true));
        let per_link = load("collision = { default = \"mesh\", links = { block = \"convex\" } }");
        assert_eq!(block(&per_link.unwrap()), (true, false));
        let e = load("collision = { default = \"mesh\", links = { blok = \"convex\" } }")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("scene.toml")
                && e.contains("collision")
                && e.contains("\"blok\" is not a link of room.urdf"),
            "{e}"
        );
        let e = load("collision = \"hull\"").unwrap_err().to_string();
        assert!(
            e.contains("line 3") && e.contains("\"decomposition\""),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
