//! `RobotDescription`: what plans need to know about a robot that its URDF
//! does not say (docs/robot-description.md): the base, torso, arms with their
//! chain root and tool frame, grippers, camera, park poses, default joint
//! positions and the link pairs allowed to touch.
//!
//! The description is plain data (deserialised by the loader from TOML);
//! [`RobotDescription::validate`] checks every name against the robot's URDF.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::WorldError;
use crate::robot_model::{JointKind, RobotModel};
use crate::shape::CollisionMode;

/// A robot description file.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RobotDescription {
    /// The robot's name.
    pub name: String,
    /// The URDF, relative to the description file.
    pub urdf: PathBuf,
    /// Extra roots for `package://` URIs, relative to the description file.
    #[serde(default)]
    pub package_paths: Vec<PathBuf>,
    /// How meshes become collision shapes.
    #[serde(default)]
    pub collision: CollisionMode,
    /// The planar mobile base; `None` for a fixed-base robot.
    #[serde(default)]
    pub base: Option<BaseDescription>,
    /// The torso lift joint, if any.
    #[serde(default)]
    pub torso: Option<TorsoDescription>,
    /// The arms.
    #[serde(default)]
    pub arms: Vec<ArmDescription>,
    /// The camera used for perception.
    #[serde(default)]
    pub camera: Option<CameraDescription>,
    /// Joint positions not set by anything else (joint name → value).
    #[serde(default)]
    pub joint_defaults: BTreeMap<String, f64>,
    /// Which link pairs are not checked for self-collision.
    #[serde(default)]
    pub collision_filter: CollisionFilter,
    /// Fixed frames the URDF lacks (a tool frame with the grasp convention's
    /// axes, a camera's optical frame), added to the robot as links without
    /// shapes.
    #[serde(default)]
    pub frames: Vec<FrameDescription>,
}

/// `[[frames]]`: a frame fixed to a link of the URDF.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameDescription {
    /// The new frame's name (a link name that the URDF does not use).
    pub name: String,
    /// The link it is fixed to.
    pub parent: String,
    /// Its position in the parent's frame (metres).
    #[serde(default)]
    pub xyz: [f64; 3],
    /// Its orientation in the parent's frame (roll, pitch, yaw as in URDF).
    #[serde(default)]
    pub rpy: [f64; 3],
}

/// `[base]`: a planar base placed at (x, y, yaw).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseDescription {
    /// The base link; it must be the URDF's root link.
    pub link: String,
    /// The radius of the base's footprint in metres (for costmaps).
    #[serde(default)]
    pub footprint_radius: f64,
}

/// `[torso]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorsoDescription {
    /// The torso joint.
    pub joint: String,
    /// For a key pose at height z the plans set the torso joint to
    /// z − `height_offset` (clamped to its limits): how far above the floor
    /// a key pose is best reached with the torso at 0. Default 0.6 m.
    #[serde(default = "default_height_offset")]
    pub height_offset: f64,
}

fn default_height_offset() -> f64 {
    0.6
}

/// `[[arms]]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmDescription {
    /// The arm's name (e.g. `left`, `right`).
    pub name: String,
    /// The chain's root link.
    pub root: String,
    /// The tool frame (a link) at the chain's tip.
    pub tool_frame: String,
    /// The arm's joints from root to tip.
    pub joints: Vec<String>,
    /// The park pose, one value per joint.
    #[serde(default)]
    pub park: Vec<f64>,
    /// The pose the arm parks in while its gripper holds an object, one
    /// value per joint; the park pose if empty. For an arm whose park pose
    /// folds the hand against the body, where a held object would collide.
    #[serde(default)]
    pub carry: Vec<f64>,
    /// The arm's gripper.
    #[serde(default)]
    pub gripper: Option<GripperDescription>,
}

/// `[arms.gripper]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GripperDescription {
    /// Actuated joints (mimic joints follow them).
    pub joints: Vec<String>,
    /// Minimum and maximum opening in metres.
    pub opening: [f64; 2],
    /// Joint values for the minimum and maximum opening (a linear map).
    pub joint_range: [f64; 2],
    /// Links that may touch a grasped object.
    #[serde(default)]
    pub links: Vec<String>,
}

/// `[camera]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraDescription {
    /// The optical frame: z forward, x right, y down.
    pub frame: String,
    /// Horizontal field of view in degrees.
    pub horizontal_fov_deg: f64,
    /// Vertical field of view in degrees.
    pub vertical_fov_deg: f64,
    /// Near and far range in metres.
    pub range: [f64; 2],
    /// The joint that pans the camera, if any.
    #[serde(default)]
    pub pan_joint: Option<String>,
    /// The joint that tilts the camera, if any.
    #[serde(default)]
    pub tilt_joint: Option<String>,
}

/// `[collision_filter]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionFilter {
    /// Links joined by a joint may touch (default true). Links between them
    /// without collision geometry are skipped: a link may touch its nearest
    /// ancestor that has geometry.
    #[serde(default = "yes")]
    pub adjacent: bool,
    /// Further pairs of links that may touch.
    #[serde(default)]
    pub allow: Vec<[String; 2]>,
    /// Links never checked for collision.
    #[serde(default)]
    pub ignore_links: Vec<String>,
}

fn yes() -> bool {
    true
}

impl Default for CollisionFilter {
    fn default() -> Self {
        CollisionFilter {
            adjacent: true,
            allow: Vec::new(),
            ignore_links: Vec::new(),
        }
    }
}

impl RobotDescription {
    /// The description of a robot that has no description file: a fixed
    /// base, no arms, no camera, adjacent links may touch.
    pub fn minimal(model: &RobotModel) -> RobotDescription {
        RobotDescription {
            name: model.name().to_string(),
            urdf: model.file().to_path_buf(),
            ..RobotDescription::default()
        }
    }

    /// Checks every link and joint name against `model`; `file` is the
    /// description file named in errors.
    pub fn validate(&self, file: &Path, model: &RobotModel) -> Result<(), WorldError> {
        let urdf = model.file_name();
        let err = |table: String, message: String| WorldError::InvalidDescription {
            file: file.to_path_buf(),
            table,
            message,
        };
        let link = |table: &dyn Fn() -> String, key: &str, name: &str| {
            if model.link_index(name).is_some() {
                Ok(())
            } else {
                Err(err(
                    table(),
                    format!("{key} \"{name}\": no such link in {urdf}"),
                ))
            }
        };
        let joint = |table: &dyn Fn() -> String, key: &str, name: &str| match model.joint(name) {
            Some(j) if j.kind == JointKind::Fixed => Err(err(
                table(),
                format!("{key} \"{name}\": is a fixed joint in {urdf}"),
            )),
            Some(_) => Ok(()),
            None => Err(err(
                table(),
                format!("{key} \"{name}\": no such joint in {urdf}"),
            )),
        };
        if let Some(base) = &self.base {
            let t = || "[base]".to_string();
            link(&t, "link", &base.link)?;
            let root = &model.links()[0].name;
            if &base.link != root {
                return Err(err(
                    t(),
                    format!(
                        "link \"{}\": is not the root link of {urdf} (that is \"{root}\")",
                        base.link
                    ),
                ));
            }
            if !(base.footprint_radius.is_finite() && base.footprint_radius >= 0.0) {
                return Err(err(
                    t(),
                    format!(
                        "footprint_radius {} must be finite and non-negative",
                        base.footprint_radius
                    ),
                ));
            }
        }
        if let Some(torso) = &self.torso {
            joint(&|| "[torso]".to_string(), "joint", &torso.joint)?;
            if !torso.height_offset.is_finite() {
                return Err(err(
                    "[torso]".into(),
                    format!("height_offset {} is not finite", torso.height_offset),
                ));
            }
        }
        for (k, arm) in self.arms.iter().enumerate() {
            let t = || format!("[[arms]] \"{}\"", arm.name);
            if self.arms[..k].iter().any(|a| a.name == arm.name) {
                return Err(err(
                    t(),
                    "two arms have this name (plans choose an arm by its name)".into(),
                ));
            }
            link(&t, "root", &arm.root)?;
            link(&t, "tool_frame", &arm.tool_frame)?;
            for j in &arm.joints {
                joint(&t, "joint", j)?;
            }
            for (what, pose) in [("park", &arm.park), ("carry", &arm.carry)] {
                if !pose.is_empty() && pose.len() != arm.joints.len() {
                    return Err(err(
                        t(),
                        format!(
                            "{what} has {} values for {} joints",
                            pose.len(),
                            arm.joints.len()
                        ),
                    ));
                }
                if let Some(v) = pose.iter().find(|v| !v.is_finite()) {
                    return Err(err(t(), format!("{what} value {v} is not finite")));
                }
            }
            if let Some(g) = &arm.gripper {
                let tg = || format!("[[arms]] \"{}\" gripper", arm.name);
                for j in &g.joints {
                    joint(&tg, "joint", j)?;
                }
                for l in &g.links {
                    link(&tg, "link", l)?;
                }
                if g.opening
                    .iter()
                    .chain(&g.joint_range)
                    .any(|v| !v.is_finite())
                    || g.opening[0] >= g.opening[1]
                {
                    return Err(err(
                        tg(),
                        "opening must be finite [min, max] with min < max, joint_range finite"
                            .into(),
                    ));
                }
            }
        }
        if let Some(cam) = &self.camera {
            let t = || "[camera]".to_string();
            link(&t, "frame", &cam.frame)?;
            for j in cam.pan_joint.iter().chain(&cam.tilt_joint) {
                joint(&t, "joint", j)?;
            }
            let fov_ok = |v: f64| v.is_finite() && v > 0.0 && v < 180.0;
            if !fov_ok(cam.horizontal_fov_deg) || !fov_ok(cam.vertical_fov_deg) {
                return Err(err(
                    t(),
                    "fields of view must be in (0, 180) degrees".into(),
                ));
            }
            if !(cam.range[0].is_finite()
                && cam.range[1].is_finite()
                && 0.0 <= cam.range[0]
                && cam.range[0] < cam.range[1])
            {
                return Err(err(
                    t(),
                    format!(
                        "range {:?} must be finite [near, far] with 0 <= near < far",
                        cam.range
                    ),
                ));
            }
        }
        for (name, v) in &self.joint_defaults {
            joint(&|| "[joint_defaults]".to_string(), "joint", name)?;
            if !v.is_finite() {
                return Err(err(
                    "[joint_defaults]".into(),
                    format!("\"{name}\" = {v} is not finite"),
                ));
            }
        }
        let t = || "[collision_filter]".to_string();
        for [a, b] in &self.collision_filter.allow {
            link(&t, "allow", a)?;
            link(&t, "allow", b)?;
        }
        for l in &self.collision_filter.ignore_links {
            link(&t, "ignore_links", l)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;
    use crate::loader::{LoadConfig, load_robot_model, read_description};

    fn data(name: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data")
            .join(name)
    }

    #[test]
    fn two_arms_with_one_name_are_refused() {
        let config = LoadConfig {
            package_paths: vec![data("")],
            ..LoadConfig::default()
        };
        let model = load_robot_model(&data("arm.urdf"), &config).unwrap();
        let mut desc = read_description(&data("arm.toml")).unwrap();
        desc.validate(Path::new("arm.toml"), &model).unwrap();
        desc.arms.push(desc.arms[0].clone());
        let e = desc
            .validate(Path::new("arm.toml"), &model)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("arm.toml: [[arms]] \"main\": two arms have this name"),
            "{e}"
        );
    }
}
