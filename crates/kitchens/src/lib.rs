//! prospect-kitchens: procedurally generated kitchens, written as ordinary
//! scene files (docs/scene.md) to measure how general prospect's plans are
//! beyond the breakfast scene they were tuned on (docs/generated-kitchens.md).
//!
//! A kitchen is drawn from the parts of real kitchens ([`layout`]):
//! counters along the walls (some with a sink: a basin of boxes, so it stays
//! concave), tall cabinets, islands whose tops may overhang, tables on
//! legs; every passage at least the robot's base width (the diameter of its
//! footprint) plus 10 cm, the robot starting in free floor. 3 to 6 objects
//! ([`objects`]) stand on counters, easy and hard (near the edge, deep,
//! near a wall, beside the sink), with the grasps their shapes allow the
//! robot's gripper, and go to tables, islands or other counters.
//!
//! [`generate`] writes each scene, loads it as every command would
//! ([`prospect_fetch_deliver::Scene::load`] and
//! [`prospect_fetch_deliver::Domain::new`]), asks the caller's acceptance
//! check (a feasibility oracle), and draws again from the seed until a
//! candidate passes: the same options give byte-identical files.
//!
//! ```no_run
//! use prospect_kitchens::{GenerateOptions, generate};
//! let options = GenerateOptions::new(5, 1, "suite".into());
//! let report = generate(&options, |_scene: &std::path::Path| Ok::<bool, std::io::Error>(true), |_| {})?;
//! println!("{} scenes, {} candidates rejected by the loader", report.scenes.len(), report.rejected.loader);
//! # Ok::<(), prospect_kitchens::KitchenError>(())
//! ```
#![warn(missing_docs)]

pub mod error;
pub mod files;
pub mod geometry;
pub mod layout;
pub mod objects;

use std::path::{Component, Path, PathBuf};

use prospect_fetch_deliver::random::Rng;
use prospect_fetch_deliver::{Domain, Scene};
use prospect_world::{Environment, StaticWorld, World};

pub use error::KitchenError;

use crate::geometry::mm;
use crate::layout::{Builder, Layout};
use crate::objects::{Model, Shape};
use prospect_fetch_deliver::grasping::{Hand, grasps_for};

/// A passage is at least the robot's base width plus this (metres).
pub const PASSAGE_MARGIN: f64 = 0.10;

/// The robot starts at least this far (metres) beyond its park pose's
/// horizontal reach from every piece of furniture and wall.
pub const START_MARGIN: f64 = 0.05;

/// What to generate.
#[derive(Debug, Clone, PartialEq)]
pub struct GenerateOptions {
    /// How many scenes (at least 1).
    pub count: usize,
    /// The seed: the same seed gives the same files.
    pub seed: u64,
    /// The folder to write into (created if missing).
    pub out: PathBuf,
    /// The robot description; `None`: the built-in PR2, copied into
    /// `out/robots/pr2/`.
    pub robot: Option<PathBuf>,
    /// Candidates tried per scene before giving up (at least 1).
    pub max_attempts: usize,
}

impl GenerateOptions {
    /// `count` scenes from `seed` into `out`, for the built-in PR2, up to
    /// 200 candidates each.
    pub fn new(count: usize, seed: u64, out: PathBuf) -> GenerateOptions {
        GenerateOptions {
            count,
            seed,
            out,
            robot: None,
            max_attempts: 200,
        }
    }
}

/// One scene written.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedScene {
    /// Its name (the file's stem), e.g. `kitchen_000`.
    pub name: String,
    /// The scene file.
    pub file: PathBuf,
    /// The environment URDF.
    pub environment: PathBuf,
    /// How many objects it transports.
    pub objects: usize,
    /// Which candidate was accepted (1 = the first).
    pub attempts: usize,
}

/// How many candidates were rejected, and by what.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Rejections {
    /// The draw gave no kitchen: a passage too narrow, no free spot for an
    /// object, a target or the robot.
    pub layout: usize,
    /// The written scene did not pass the scene loader's checks.
    pub loader: usize,
    /// The caller's acceptance check (feasibility) said no.
    pub accept: usize,
}

/// What [`generate`] wrote.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GenerateReport {
    /// The scenes, in order.
    pub scenes: Vec<GeneratedScene>,
    /// The rejected candidates.
    pub rejected: Rejections,
    /// The loader's message for each candidate it rejected.
    pub loader_messages: Vec<String>,
    /// The robot description the scenes name.
    pub robot: PathBuf,
    /// The robot's base width (metres): its footprint's diameter.
    pub base_width: f64,
    /// The narrowest passage allowed (metres).
    pub passage: f64,
}

/// What the generator needs to know of the robot.
#[derive(Debug, Clone, PartialEq)]
struct RobotInfo {
    footprint_radius: f64,
    park_radius: f64,
    hand: Hand,
}

/// Generates `options.count` scenes into `options.out`; `accept` is asked
/// about each scene file that loads (return `Ok(false)` to reject it:
/// another candidate is drawn), `progress` is told of each scene written.
pub fn generate<E>(
    options: &GenerateOptions,
    mut accept: impl FnMut(&Path) -> Result<bool, E>,
    mut progress: impl FnMut(&GeneratedScene),
) -> Result<GenerateReport, KitchenError>
where
    E: Into<Box<dyn std::error::Error + Send + Sync>>,
{
    if options.count == 0 {
        return Err(KitchenError::InvalidOptions(
            "count 0: generate at least one scene".into(),
        ));
    }
    if options.max_attempts == 0 {
        return Err(KitchenError::InvalidOptions(
            "max_attempts 0: try at least one candidate per scene".into(),
        ));
    }
    // The robot first: a bad description writes nothing.
    let given = match &options.robot {
        Some(file) => Some((file.clone(), robot_info(file)?)),
        None => None,
    };
    let out = &options.out;
    if out.exists() && !out.is_dir() {
        return Err(KitchenError::Io {
            path: out.clone(),
            message: "exists and is not a folder: the output must be a folder".into(),
        });
    }
    std::fs::create_dir_all(out).map_err(|e| KitchenError::Io {
        path: out.clone(),
        message: format!("cannot create the output folder: {e}"),
    })?;
    let (robot_file, robot_ref, robot) = match given {
        Some((file, info)) => {
            let reference = relative_to(out, &file)?;
            (file, reference, info)
        }
        None => {
            let file = copy_builtin_robot(out)?;
            let info = robot_info(&file)?;
            (file, "robots/pr2/pr2.toml".to_string(), info)
        }
    };
    let models = write_models(out, &robot.hand)?;
    let base_width = 2.0 * robot.footprint_radius;
    let passage = mm(base_width + PASSAGE_MARGIN);
    let mut report = GenerateReport {
        robot: robot_file,
        base_width,
        passage,
        ..GenerateReport::default()
    };
    for index in 0..options.count {
        let name = format!("kitchen_{index:03}");
        let file = out.join(format!("{name}.toml"));
        let urdf = out.join(format!("{name}.urdf"));
        let scene_seed = prospect_plan_core::derive_seed(options.seed, index as u64);
        let mut last = String::new();
        let mut done = None;
        for attempt in 0..options.max_attempts {
            let seed = prospect_plan_core::derive_seed(scene_seed, attempt as u64);
            let mut rng = Rng::new(seed);
            let drawn = Builder::new(&mut rng, passage).build().and_then(|layout| {
                let items = objects::place(&mut rng, &layout, &models)?;
                let base = start_pose(&mut rng, &layout, &robot)?;
                Ok((layout, items, base))
            });
            let (layout, items, base) = match drawn {
                Ok(d) => d,
                Err(why) => {
                    report.rejected.layout += 1;
                    last = why;
                    continue;
                }
            };
            let text = files::SceneText {
                name: &name,
                environment: &format!("{name}.urdf"),
                robot: &robot_ref,
                base,
                objects: "objects",
                seed,
            };
            write(&urdf, &files::environment_urdf(&name, &layout))?;
            write(&file, &files::scene_toml(&text, &layout, &items))?;
            if let Err(e) = Scene::load(&file).and_then(Domain::new) {
                report.rejected.loader += 1;
                last = e.to_string();
                report.loader_messages.push(last.clone());
                continue;
            }
            // The acceptance check (a feasibility oracle) sees the scene as written.
            let accepted = accept(&file).map_err(|e| KitchenError::Accept {
                file: file.clone(),
                source: e.into(),
            })?;
            if !accepted {
                report.rejected.accept += 1;
                last = "the acceptance check said no".into();
                continue;
            }
            done = Some(GeneratedScene {
                name: name.clone(),
                file: file.clone(),
                environment: urdf.clone(),
                objects: items.len(),
                attempts: attempt + 1,
            });
            break;
        }
        let Some(scene) = done else {
            // Leave no rejected candidate behind.
            let _ = std::fs::remove_file(&file);
            let _ = std::fs::remove_file(&urdf);
            return Err(KitchenError::Exhausted {
                scene: name,
                attempts: options.max_attempts,
                last,
            });
        };
        progress(&scene);
        report.scenes.push(scene);
    }
    Ok(report)
}

fn write(path: &Path, text: &str) -> Result<(), KitchenError> {
    std::fs::write(path, text).map_err(|e| KitchenError::io(path, &e))
}

/// Loads the robot description `file` and reads what the generator needs.
fn robot_info(file: &Path) -> Result<RobotInfo, KitchenError> {
    let bad = |message: String| KitchenError::Robot {
        file: file.to_path_buf(),
        message,
    };
    if !file.is_file() {
        return Err(bad(if file.exists() {
            "is not a file".into()
        } else {
            "no such robot description file".into()
        }));
    }
    let robot = prospect_world::loader::load_robot(file).map_err(|e| bad(e.to_string()))?;
    let description = robot.description();
    let footprint_radius = description
        .base
        .as_ref()
        .map(|b| b.footprint_radius)
        .filter(|r| *r > 0.0)
        .ok_or_else(|| {
            bad("has no [base] footprint_radius: a kitchen is for a mobile robot".into())
        })?;
    let hand = Hand::of(&robot).ok_or_else(|| bad("has no arm with a gripper".into()))?;
    let statics = std::sync::Arc::new(
        StaticWorld::new(robot, Environment::empty(), Vec::new())
            .map_err(|e| bad(e.to_string()))?,
    );
    let world = World::new(statics.clone());
    let robot = statics.robot();
    let mut park_radius = footprint_radius;
    for body in robot.bodies() {
        let pose = world
            .link_pose(robot.link_name(body.link))
            .map_err(|e| bad(e.to_string()))?;
        let (lo, hi) = (body.local_aabb.mins, body.local_aabb.maxs);
        for k in 0..8 {
            let corner = nalgebra::Point3::new(
                f64::from(if k & 1 == 0 { lo.x } else { hi.x }),
                f64::from(if k & 2 == 0 { lo.y } else { hi.y }),
                f64::from(if k & 4 == 0 { lo.z } else { hi.z }),
            );
            let p = pose * corner;
            park_radius = park_radius.max(p.x.hypot(p.y));
        }
    }
    Ok(RobotInfo {
        footprint_radius,
        park_radius,
        hand,
    })
}

/// The built-in PR2 (its description and URDF), copied into `out/robots/pr2/`.
fn copy_builtin_robot(out: &Path) -> Result<PathBuf, KitchenError> {
    let assets = prospect_fetch_deliver::builtin::assets_dir().map_err(|e| KitchenError::Io {
        path: out.to_path_buf(),
        message: e.to_string(),
    })?;
    let dir = out.join("robots/pr2");
    std::fs::create_dir_all(&dir).map_err(|e| KitchenError::io(&dir, &e))?;
    for name in ["pr2.toml", "pr2.urdf"] {
        let from = assets.join("robots/pr2").join(name);
        let text = std::fs::read_to_string(&from).map_err(|e| KitchenError::io(&from, &e))?;
        write(&dir.join(name), &text)?;
    }
    Ok(dir.join("pr2.toml"))
}

/// Writes the object models into `out/objects/` and returns those the
/// robot's `hand` can take, with their grasps.
fn write_models(out: &Path, hand: &Hand) -> Result<Vec<Model>, KitchenError> {
    let dir = out.join("objects");
    std::fs::create_dir_all(&dir).map_err(|e| KitchenError::io(&dir, &e))?;
    let mut models = Vec::new();
    for (name, text) in objects::MODELS {
        let file = dir.join(format!("{name}.urdf"));
        write(&file, text)?;
        let model = prospect_world::loader::load_object(&file, name, name).map_err(|e| {
            KitchenError::Model {
                name: (*name).into(),
                message: e.to_string(),
            }
        })?;
        let shape = Shape::of(&model.geometry).ok_or_else(|| KitchenError::Model {
            name: (*name).into(),
            message: "is neither a box nor a cylinder".into(),
        })?;
        if let Some(grasping) = grasps_for(&model.geometry, hand, None) {
            models.push(Model {
                name: (*name).into(),
                shape,
                grasping,
            });
        }
    }
    if models.len() < 3 {
        return Err(KitchenError::InvalidOptions(format!(
            "the robot's gripper (opening up to {:.3} m, reaching {:.3} m below its tool frame) can take only {} of the object models; a scene needs 3",
            hand.max_opening,
            hand.reach_below,
            models.len()
        )));
    }
    Ok(models)
}

/// A start pose in free floor: at least the robot's park reach plus
/// [`START_MARGIN`] from every piece of furniture and wall.
fn start_pose(rng: &mut Rng, layout: &Layout, robot: &RobotInfo) -> Result<[f64; 3], String> {
    let need = robot.park_radius + START_MARGIN;
    for _ in 0..300 {
        let x = mm(rng.uniform(need, layout.size[0] - need));
        let y = mm(rng.uniform(need, layout.size[1] - need));
        if layout.clearance(x, y) >= need {
            let yaw =
                (rng.uniform(-std::f64::consts::PI, std::f64::consts::PI) * 1e4).round() / 1e4;
            return Ok([x, y, yaw]);
        }
    }
    Err(format!(
        "no free floor {need:.2} m from everything for the robot's start"
    ))
}

/// `to` as a path relative to the folder `from` (both made absolute);
/// `/`-separated, as the scene file writes it.
fn relative_to(from: &Path, to: &Path) -> Result<String, KitchenError> {
    let abs = |p: &Path| p.canonicalize().map_err(|e| KitchenError::io(p, &e));
    let (from, to) = (abs(from)?, abs(to)?);
    let a: Vec<Component> = from.components().collect();
    let b: Vec<Component> = to.components().collect();
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut parts: Vec<String> = vec!["..".into(); a.len() - common];
    parts.extend(
        b[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    Ok(parts.join("/"))
}
