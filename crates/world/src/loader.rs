//! The only module of `prospect-world` that reads files: URDF (urdf-rs),
//! meshes (mesh-loader: STL, COLLADA, OBJ) and robot description TOML.
//!
//! # Mesh paths
//!
//! A mesh `filename` is resolved as follows:
//! - `package://NAME/rest`: for each directory `D` of the search path
//!   ([`LoadConfig::package_paths`], then every ancestor of the URDF's
//!   folder), `D/NAME/rest`, and `D/rest` when `D` itself is named `NAME`
//!   (the package folder). The first existing file wins.
//! - `file:///abs/path`: that path.
//! - anything else: relative to the URDF's folder (or absolute).
//!
//! # Mesh units and axes
//!
//! `<mesh scale>` multiplies the vertices. COLLADA files honour
//! `<unit meter>` (applied by mesh-loader) and `<up_axis>`: `Y_UP` and
//! `X_UP` files are rotated so that their up axis becomes +z, as ROS tools do.
//! All sub-meshes of a file form one geometry, which becomes a collision
//! shape in its link's [`CollisionMode`] ([`LoadConfig::collision`] and
//! [`LoadConfig::link_collision`]): one convex hull, a convex decomposition,
//! or the exact triangles.
//!
//! # The decomposition cache
//!
//! A convex decomposition ([`crate::shape::convex_parts`]) takes from
//! milliseconds to seconds per mesh, so the loader keeps each on disk, in
//! `decompositions/` under [`LoadConfig::cache`] (by default
//! `$PROSPECT_CACHE_DIR`, else `$XDG_CACHE_HOME/prospect`, else
//! `~/.cache/prospect`: [`default_cache_dir`]). An entry is named by a
//! 128-bit FNV-1a hash of the mesh's scaled, z-up vertices and triangles,
//! the decomposition's parameters and [`DECOMPOSITION_FORMAT`], and carries a
//! checksum. A cache that cannot be read or written, or an entry that is
//! corrupt, never fails a load: the decomposition is computed again, and
//! [`LoadStats::cache_problems`] says what happened.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use nalgebra::{Unit, Vector3};

use crate::convert::iso_from_xyz_rpy;
use crate::description::RobotDescription;
use crate::environment::Environment;
use crate::error::WorldError;
use crate::object::ObjectModel;
use crate::robot::Robot;
use crate::robot_model::{CollisionModel, JointKind, JointModel, LinkModel, RobotModel, UrdfModel};
use crate::shape::{CollisionConfig, CollisionMode, Geometry, MeshData};

/// How to load a URDF.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadConfig {
    /// Directories searched for `package://` URIs, in order.
    pub package_paths: Vec<PathBuf>,
    /// How meshes become collision shapes: convex hulls (default), convex
    /// decompositions or exact triangle meshes.
    pub collision: CollisionMode,
    /// Per-link exceptions to [`collision`](Self::collision), by link name
    /// (a name that is not a link of the URDF is an error).
    pub link_collision: BTreeMap<String, CollisionMode>,
    /// Where convex decompositions are cached.
    pub cache: CacheDir,
    /// Also load every `<visual>` mesh (to check that they exist and parse;
    /// their geometry is not kept). Off by default.
    pub check_visual_meshes: bool,
}

impl LoadConfig {
    /// [`collision`](Self::collision) with its per-link exceptions.
    pub fn collision_config(&self) -> CollisionConfig {
        CollisionConfig {
            default: self.collision,
            links: self.link_collision.clone(),
        }
    }
}

/// Where the loader keeps convex decompositions (module doc).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum CacheDir {
    /// [`default_cache_dir`], from the environment variables.
    #[default]
    FromEnvironment,
    /// This folder (created when missing).
    At(PathBuf),
    /// No disk cache: every load computes its decompositions.
    Off,
}

impl CacheDir {
    /// The folder, if there is one.
    pub fn folder(&self) -> Option<PathBuf> {
        match self {
            CacheDir::FromEnvironment => default_cache_dir(),
            CacheDir::At(p) => Some(p.clone()),
            CacheDir::Off => None,
        }
    }
}

/// prospect's cache folder: `$PROSPECT_CACHE_DIR`, else
/// `$XDG_CACHE_HOME/prospect`, else `$HOME/.cache/prospect` (empty
/// variables count as unset); `None` without any of them.
pub fn default_cache_dir() -> Option<PathBuf> {
    let var = |name: &str| std::env::var_os(name).filter(|v| !v.is_empty());
    if let Some(dir) = var("PROSPECT_CACHE_DIR") {
        return Some(PathBuf::from(dir));
    }
    if let Some(dir) = var("XDG_CACHE_HOME") {
        return Some(PathBuf::from(dir).join("prospect"));
    }
    var("HOME").map(|home| PathBuf::from(home).join(".cache").join("prospect"))
}

/// What a URDF load read, for reports.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LoadStats {
    /// Distinct mesh files read, by lower-case extension.
    pub meshes_by_format: Vec<(String, usize)>,
    /// Collision elements in the URDF.
    pub collision_elements: usize,
    /// Visual meshes checked (when [`LoadConfig::check_visual_meshes`]).
    pub visual_meshes_checked: usize,
    /// Convex decompositions computed (not found in the cache).
    pub decompositions_computed: usize,
    /// Convex decompositions read from the cache.
    pub decompositions_cached: usize,
    /// Why the cache was not used where it could have been: an entry that
    /// was corrupt or could not be read, one that could not be written. The
    /// load went on without it.
    pub cache_problems: Vec<String>,
}

/// Reads a URDF and every collision mesh it references into a file-free
/// [`UrdfModel`].
pub fn read_urdf(path: &Path, config: &LoadConfig) -> Result<(UrdfModel, LoadStats), WorldError> {
    let text = std::fs::read_to_string(path).map_err(|e| WorldError::io(path, e))?;
    // urdf-rs reads elements inside XML comments (e.g. a commented-out
    // second `<limit>`), so comments are removed first.
    // urdfdom (ROS) reads the first of repeated joint elements (the IAI
    // kitchen has joints with two `<limit>`s); urdf-rs rejects them, so the
    // repeats are dropped first.
    let robot = urdf_rs::read_from_string(&first_joint_elements(&strip_xml_comments(&text)))
        .map_err(|e| WorldError::MalformedUrdf {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
    if let Some(name) = config
        .link_collision
        .keys()
        .find(|name| !robot.links.iter().any(|l| &l.name == *name))
    {
        return Err(WorldError::UnknownCollisionLink {
            file: path.to_path_buf(),
            link: name.clone(),
        });
    }
    let collision = config.collision_config();
    let mut meshes = MeshCache::new(path, config);
    let mut links = Vec::with_capacity(robot.links.len());
    let mut stats = LoadStats::default();
    for link in &robot.links {
        let mut collisions = Vec::with_capacity(link.collision.len());
        let mode = collision.mode(&link.name);
        for (i, c) in link.collision.iter().enumerate() {
            let element = format!("link \"{}\" collision {i}", link.name);
            let geometry = meshes.geometry(&c.geometry, &element, mode, &mut stats)?;
            collisions.push(CollisionModel {
                origin: iso_from_xyz_rpy(c.origin.xyz.0, c.origin.rpy.0),
                geometry,
            });
            stats.collision_elements += 1;
        }
        if config.check_visual_meshes {
            for (i, v) in link.visual.iter().enumerate() {
                if let urdf_rs::Geometry::Mesh { .. } = v.geometry {
                    let element = format!("link \"{}\" visual {i}", link.name);
                    meshes.geometry(&v.geometry, &element, CollisionMode::Convex, &mut stats)?;
                    stats.visual_meshes_checked += 1;
                }
            }
        }
        links.push(LinkModel {
            name: link.name.clone(),
            collisions,
        });
    }
    let mut joints = Vec::with_capacity(robot.joints.len());
    for j in &robot.joints {
        let el = || format!("joint \"{}\"", j.name);
        let kind = match &j.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            other => {
                return Err(WorldError::invalid_urdf(
                    path,
                    el(),
                    format!("joint type {other:?} is not supported"),
                ));
            }
        };
        let a = j.axis.xyz.0;
        let axis = Vector3::new(a[0], a[1], a[2]);
        let axis = if kind == JointKind::Fixed {
            Vector3::x_axis()
        } else if axis.iter().all(|v| v.is_finite()) && axis.norm() > 1e-9 {
            Unit::new_normalize(axis)
        } else {
            return Err(WorldError::invalid_urdf(
                path,
                el(),
                format!("axis {a:?} is not a finite non-zero vector"),
            ));
        };
        let limits = match kind {
            JointKind::Revolute | JointKind::Prismatic => {
                let (lo, hi) = (j.limit.lower, j.limit.upper);
                if lo.is_nan() || hi.is_nan() {
                    return Err(WorldError::invalid_urdf(
                        path,
                        el(),
                        "limit is not a number",
                    ));
                }
                Some((lo, hi))
            }
            _ => None,
        };
        let origin = j
            .origin
            .xyz
            .0
            .iter()
            .chain(&j.origin.rpy.0)
            .all(|v| v.is_finite());
        if !origin {
            return Err(WorldError::invalid_urdf(path, el(), "origin is not finite"));
        }
        let mimic = match &j.mimic {
            Some(m) => {
                let mult = m.multiplier.unwrap_or(1.0);
                let off = m.offset.unwrap_or(0.0);
                if !mult.is_finite() || !off.is_finite() {
                    return Err(WorldError::invalid_urdf(
                        path,
                        el(),
                        "mimic multiplier or offset is not finite",
                    ));
                }
                Some((m.joint.clone(), mult, off))
            }
            None => None,
        };
        joints.push(JointModel {
            name: j.name.clone(),
            kind,
            parent: j.parent.link.clone(),
            child: j.child.link.clone(),
            origin: iso_from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0),
            axis,
            limits,
            mimic,
        });
    }
    let mut by_format: HashMap<String, usize> = HashMap::new();
    for p in meshes.cache.keys() {
        let ext =
            p.0.extension()
                .map(|e| e.to_string_lossy().to_lowercase())
                .unwrap_or_default();
        *by_format.entry(ext).or_default() += 1;
    }
    stats.meshes_by_format = by_format.into_iter().collect();
    stats.meshes_by_format.sort();
    Ok((
        UrdfModel {
            name: robot.name,
            file: path.to_path_buf(),
            links,
            joints,
        },
        stats,
    ))
}

/// Loads a URDF as a [`RobotModel`] (kinematics and collision shapes).
pub fn load_robot_model(path: &Path, config: &LoadConfig) -> Result<RobotModel, WorldError> {
    let (urdf, _) = read_urdf(path, config)?;
    RobotModel::new(urdf, config.collision_config())
}

/// Reads a robot description TOML file (without checking it against a URDF).
pub fn read_description(path: &Path) -> Result<RobotDescription, WorldError> {
    let text = std::fs::read_to_string(path).map_err(|e| WorldError::io(path, e))?;
    toml::from_str(&text).map_err(|e| WorldError::MalformedDescription {
        file: path.to_path_buf(),
        message: one_line_toml_error(&text, &e),
    })
}

/// A TOML error on one line, `line L, column C: message` (toml's own
/// messages quote the file over several lines); the message alone if the
/// error has no position. `text` is the text that failed to parse.
///
/// ```
/// let text = "a = 1\nb = [1,\n";
/// let e = toml::from_str::<toml::Table>(text).unwrap_err();
/// let line = prospect_world::loader::one_line_toml_error(text, &e);
/// assert!(line.starts_with("line 2, column 8: unclosed array"), "{line}");
/// assert!(!line.contains('\n'), "{line}");
/// ```
pub fn one_line_toml_error(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}

/// Loads a robot from its description file: the description, the URDF it
/// names (relative to the description), its meshes, the description's extra
/// `[[frames]]`, and checks the names.
///
/// ```no_run
/// # fn main() -> Result<(), prospect_world::WorldError> {
/// let robot = prospect_world::loader::load_robot(std::path::Path::new("assets/robots/pr2/pr2.toml"))?;
/// println!("{} links", robot.model().links().len());
/// # Ok(()) }
/// ```
pub fn load_robot(description: &Path) -> Result<Robot, WorldError> {
    load_described(description, &LoadConfig::default(), None)
}

/// Loads a robot from its description file with extra `package://` roots
/// (searched before the description's `package_paths`) and a collision mode
/// that override the description's.
pub fn load_robot_with(description: &Path, config: &LoadConfig) -> Result<Robot, WorldError> {
    load_described(description, config, Some(config.collision))
}

/// [`load_robot`] and [`load_robot_with`]: `collision` overrides the
/// description's mode when given.
fn load_described(
    description: &Path,
    config: &LoadConfig,
    collision: Option<CollisionMode>,
) -> Result<Robot, WorldError> {
    let desc = read_description(description)?;
    let dir = description.parent().unwrap_or_else(|| Path::new("."));
    let expand = |key: &str, p: &Path| {
        expand_path(p).map_err(|message| WorldError::InvalidDescription {
            file: description.to_path_buf(),
            table: key.to_string(),
            message,
        })
    };
    let mut cfg = config.clone();
    cfg.collision = collision.unwrap_or(desc.collision);
    for p in &desc.package_paths {
        cfg.package_paths
            .push(dir.join(expand("package_paths", p)?));
    }
    let urdf_path = dir.join(expand("urdf", &desc.urdf)?);
    let (mut urdf, _) = read_urdf(&urdf_path, &cfg)?;
    add_frames(&mut urdf, &desc, description)?;
    let model = RobotModel::new(urdf, cfg.collision_config())?;
    Robot::new(model, desc, description)
}

/// Adds the description's `[[frames]]` to `urdf`: each a link without
/// shapes, fixed to its parent link.
fn add_frames(
    urdf: &mut UrdfModel,
    desc: &RobotDescription,
    description: &Path,
) -> Result<(), WorldError> {
    let urdf_name = urdf
        .file
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    for f in &desc.frames {
        let err = |message: String| WorldError::InvalidDescription {
            file: description.to_path_buf(),
            table: format!("[[frames]] \"{}\"", f.name),
            message,
        };
        if urdf.links.iter().any(|l| l.name == f.name) {
            return Err(err(format!("a link of {urdf_name} already has this name")));
        }
        if !urdf.links.iter().any(|l| l.name == f.parent) {
            return Err(err(format!(
                "parent \"{}\": no such link in {urdf_name}",
                f.parent
            )));
        }
        if !f.xyz.iter().chain(&f.rpy).all(|v| v.is_finite()) {
            return Err(err("xyz and rpy must be finite".into()));
        }
        urdf.links.push(LinkModel {
            name: f.name.clone(),
            collisions: Vec::new(),
        });
        urdf.joints.push(JointModel {
            name: format!("{}_joint", f.name),
            kind: JointKind::Fixed,
            parent: f.parent.clone(),
            child: f.name.clone(),
            origin: iso_from_xyz_rpy(f.xyz, f.rpy),
            axis: Vector3::x_axis(),
            limits: None,
            mimic: None,
        });
    }
    Ok(())
}

/// `path` with every `${NAME}` replaced by the value of the environment
/// variable `NAME`: how a description or scene file refers to files of an
/// installed package (e.g. `${PROSPECT_EXAMPLE_ROBOT_DATA}/example-robot-data/...`).
/// An unset or empty variable, or an unclosed `${`, is an error message
/// that names the variable.
///
/// ```
/// # use std::path::Path;
/// let p = prospect_world::loader::expand_path(Path::new("a/${PROSPECT_NOT_SET_ANYWHERE}/b"));
/// assert!(p.unwrap_err().contains("PROSPECT_NOT_SET_ANYWHERE is not set"));
/// ```
pub fn expand_path(path: &Path) -> Result<PathBuf, String> {
    let Some(text) = path.to_str() else {
        return Ok(path.to_path_buf());
    };
    if !text.contains("${") {
        return Ok(path.to_path_buf());
    }
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find("${") {
        out.push_str(&rest[..start]);
        let Some(len) = rest[start + 2..].find('}') else {
            return Err(format!("\"{text}\": \"${{\" without a closing \"}}\""));
        };
        let name = &rest[start + 2..start + 2 + len];
        match std::env::var(name) {
            Ok(v) if !v.is_empty() => out.push_str(&v),
            _ => {
                return Err(format!(
                    "\"{text}\": environment variable {name} is not set (set it to the folder the path expects, see docs/adding-a-robot.md)"
                ));
            }
        }
        rest = &rest[start + 2 + len + 1..];
    }
    out.push_str(rest);
    Ok(PathBuf::from(out))
}

/// Loads a robot that has no description file: kinematics and collision
/// shapes only (fixed base, no arms, adjacent links may touch).
pub fn load_robot_urdf(urdf: &Path, config: &LoadConfig) -> Result<Robot, WorldError> {
    let model = load_robot_model(urdf, config)?;
    let desc = RobotDescription::minimal(&model);
    Robot::new(model, desc, urdf)
}

/// Loads an environment (a fixed-base URDF such as a kitchen), its joints at
/// zero (clamped into their limits).
pub fn load_environment(urdf: &Path, config: &LoadConfig) -> Result<Environment, WorldError> {
    let model = load_robot_model(urdf, config)?;
    Environment::new(&model, &[])
}

/// Loads an object model from a URDF of one link with one `<collision>`
/// element (its origin is the object's frame offset).
pub fn load_object(urdf: &Path, name: &str, kind: &str) -> Result<ObjectModel, WorldError> {
    let (model, _) = read_urdf(urdf, &LoadConfig::default())?;
    let collisions: Vec<&CollisionModel> = model.links.iter().flat_map(|l| &l.collisions).collect();
    match collisions.as_slice() {
        [c] => ObjectModel::with_origin(name, kind, c.geometry.clone(), c.origin),
        other => Err(WorldError::invalid_urdf(
            urdf,
            "robot",
            format!(
                "an object model needs exactly one <collision> element, this one has {}",
                other.len()
            ),
        )),
    }
}

type MeshKey = (PathBuf, [u64; 3]);

struct MeshCache<'a> {
    urdf: &'a Path,
    config: &'a LoadConfig,
    cache: HashMap<MeshKey, MeshData>,
    /// Convex decompositions made or read in this load.
    parts: HashMap<MeshKey, Vec<MeshData>>,
    /// The decomposition cache folder, resolved once.
    folder: Option<PathBuf>,
}

impl<'a> MeshCache<'a> {
    fn new(urdf: &'a Path, config: &'a LoadConfig) -> Self {
        MeshCache {
            urdf,
            config,
            cache: HashMap::new(),
            parts: HashMap::new(),
            folder: config.cache.folder(),
        }
    }

    /// The geometry of `g`; a mesh of a link in mode
    /// [`CollisionMode::Decomposition`] as its convex parts.
    fn geometry(
        &mut self,
        g: &urdf_rs::Geometry,
        element: &str,
        mode: CollisionMode,
        stats: &mut LoadStats,
    ) -> Result<Geometry, WorldError> {
        Ok(match g {
            urdf_rs::Geometry::Box { size } => Geometry::Box { size: size.0 },
            urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
                radius: *radius,
                length: *length,
            },
            urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
            urdf_rs::Geometry::Capsule { .. } => {
                return Err(WorldError::invalid_urdf(
                    self.urdf,
                    element,
                    "capsule geometry is not supported",
                ));
            }
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let scale = scale.as_ref().map(|s| s.0).unwrap_or([1.0; 3]);
                if scale.iter().any(|s| !s.is_finite() || *s == 0.0) {
                    return Err(WorldError::invalid_urdf(
                        self.urdf,
                        element,
                        format!("mesh scale {scale:?} must be finite and non-zero"),
                    ));
                }
                let file = self.resolve(filename, element)?;
                let key = (file.clone(), scale.map(f64::to_bits));
                let bad = |message: String| WorldError::BadMesh {
                    file: self.urdf.to_path_buf(),
                    element: element.to_string(),
                    mesh: file.clone(),
                    message,
                };
                let mesh = match self.cache.get(&key) {
                    Some(m) => m.clone(),
                    None => {
                        let mesh = read_mesh(&file, scale).map_err(bad)?;
                        self.cache.insert(key.clone(), mesh.clone());
                        mesh
                    }
                };
                if mode != CollisionMode::Decomposition {
                    return Ok(Geometry::Mesh(mesh));
                }
                if let Some(parts) = self.parts.get(&key) {
                    return Ok(Geometry::ConvexParts(parts.clone()));
                }
                let parts = cached_convex_parts(&mesh, self.folder.as_deref(), stats)
                    .map_err(|m| bad(format!("convex decomposition: {m}")))?;
                self.parts.insert(key, parts.clone());
                Geometry::ConvexParts(parts)
            }
        })
    }

    fn resolve(&self, uri: &str, element: &str) -> Result<PathBuf, WorldError> {
        let candidates = mesh_candidates(uri, self.urdf, &self.config.package_paths);
        candidates
            .iter()
            .find(|p| p.is_file())
            .cloned()
            .ok_or_else(|| WorldError::MeshNotFound {
                file: self.urdf.to_path_buf(),
                element: element.to_string(),
                uri: uri.to_string(),
                looked_in: candidates,
            })
    }
}

/// Every path where the mesh `uri` of the URDF `urdf` may be, in order.
pub fn mesh_candidates(uri: &str, urdf: &Path, package_paths: &[PathBuf]) -> Vec<PathBuf> {
    let urdf_dir = urdf.parent().unwrap_or_else(|| Path::new("."));
    if let Some(rest) = uri.strip_prefix("package://") {
        let (name, rel) = rest.split_once('/').unwrap_or((rest, ""));
        let mut out = Vec::new();
        let ancestors: Vec<PathBuf> = std::path::absolute(urdf_dir)
            .unwrap_or_else(|_| urdf_dir.to_path_buf())
            .ancestors()
            .map(Path::to_path_buf)
            .collect();
        for dir in package_paths.iter().chain(ancestors.iter()) {
            out.push(dir.join(name).join(rel));
            if dir.file_name().is_some_and(|n| n == name) {
                out.push(dir.join(rel));
            }
        }
        out
    } else if let Some(abs) = uri.strip_prefix("file://") {
        vec![PathBuf::from(abs)]
    } else {
        vec![urdf_dir.join(uri)]
    }
}

/// `text` without its `<!-- ... -->` comments (an unterminated comment is
/// left in place for the XML parser to report).
fn strip_xml_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find("<!--") {
        let Some(len) = rest[start + 4..].find("-->") else {
            break;
        };
        out.push_str(&rest[..start]);
        rest = &rest[start + 4 + len + 3..];
    }
    out.push_str(rest);
    out
}

/// `text` with only the first of each repeated self-closing child element
/// (`<limit/>`, `<origin/>`, `<axis/>`, ...) of every `<joint>`.
fn first_joint_elements(text: &str) -> String {
    const TAGS: [&str; 7] = [
        "limit",
        "origin",
        "axis",
        "mimic",
        "dynamics",
        "calibration",
        "safety_controller",
    ];
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find("<joint") {
        let Some(len) = rest[start..].find("</joint>") else {
            break;
        };
        let end = start + len;
        out.push_str(&rest[..start]);
        let mut block = rest[start..end].to_string();
        for tag in TAGS {
            let open = format!("<{tag}");
            let mut seen = false;
            let mut from = 0;
            while let Some(i) = block[from..].find(&open).map(|i| i + from) {
                let after = block[i + open.len()..].chars().next();
                let Some(close) = block[i..].find("/>").map(|c| c + i + 2) else {
                    break;
                };
                if !matches!(after, Some(c) if c.is_whitespace() || c == '/')
                    || block[i..close].contains('>') && !block[i..close].ends_with("/>")
                {
                    from = i + open.len();
                    continue;
                }
                if seen {
                    block.replace_range(i..close, "");
                    from = i;
                } else {
                    seen = true;
                    from = close;
                }
            }
        }
        out.push_str(&block);
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

/// The version of the decomposition cache's entries (their layout and the
/// decomposition they hold): part of every entry's name, so that a change
/// of either leaves old entries unused.
pub const DECOMPOSITION_FORMAT: u32 = 1;

const DECOMPOSITION_MAGIC: &[u8; 8] = b"PRSPCVXD";

/// 128-bit FNV-1a.
struct Fnv128(u128);

impl Fnv128 {
    fn new() -> Self {
        Fnv128(0x6c62_272e_07bb_0142_62b8_2175_6295_c58d)
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u128::from(*b);
            self.0 = self
                .0
                .wrapping_mul(0x0000_0000_0100_0000_0000_0000_0000_013b);
        }
    }
}

/// The cache key of `mesh`'s decomposition: its vertices and triangles,
/// the decomposition's parameters and [`DECOMPOSITION_FORMAT`].
fn decomposition_key(mesh: &MeshData) -> u128 {
    let mut h = Fnv128::new();
    h.write(&DECOMPOSITION_FORMAT.to_le_bytes());
    h.write(format!("{:?}", crate::shape::decomposition_parameters()).as_bytes());
    h.write(&(mesh.vertices.len() as u64).to_le_bytes());
    for v in mesh.vertices.iter().flatten() {
        h.write(&v.to_le_bytes());
    }
    h.write(&(mesh.triangles.len() as u64).to_le_bytes());
    for i in mesh.triangles.iter().flatten() {
        h.write(&i.to_le_bytes());
    }
    h.0
}

/// `mesh`'s convex parts from the cache in `folder`, or computed (and
/// stored there).
fn cached_convex_parts(
    mesh: &MeshData,
    folder: Option<&Path>,
    stats: &mut LoadStats,
) -> Result<Vec<MeshData>, String> {
    let Some(folder) = folder else {
        stats.decompositions_computed += 1;
        return crate::shape::convex_parts(mesh);
    };
    let key = decomposition_key(mesh);
    let file = folder
        .join("decompositions")
        .join(format!("{key:032x}.bin"));
    match std::fs::read(&file) {
        Ok(bytes) => match decode_parts(&bytes, key) {
            Ok(parts) => {
                stats.decompositions_cached += 1;
                return Ok(parts);
            }
            Err(why) => stats.cache_problems.push(format!(
                "{}: corrupt cache entry ({why}), computed again",
                file.display()
            )),
        },
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => stats.cache_problems.push(format!(
            "{}: cannot read the cache entry ({e}), computed again",
            file.display()
        )),
    }
    let parts = crate::shape::convex_parts(mesh)?;
    stats.decompositions_computed += 1;
    if let Err(e) = write_atomically(&file, &encode_parts(&parts, key)) {
        stats.cache_problems.push(format!(
            "{}: cannot write the cache entry: {e}",
            file.display()
        ));
    }
    Ok(parts)
}

/// Writes `bytes` to a temporary file beside `file` and renames it, so that
/// a reader never sees half an entry.
fn write_atomically(file: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let tmp = file.with_extension(format!("tmp{}", std::process::id()));
    let written = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, file));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// A cache entry: magic, format, key, the parts (vertex count, vertices,
/// triangle count, triangles; little-endian), and the FNV-1a checksum of
/// all that.
fn encode_parts(parts: &[MeshData], key: u128) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(DECOMPOSITION_MAGIC);
    out.extend_from_slice(&DECOMPOSITION_FORMAT.to_le_bytes());
    out.extend_from_slice(&key.to_le_bytes());
    out.extend_from_slice(&(parts.len() as u32).to_le_bytes());
    for p in parts {
        out.extend_from_slice(&(p.vertices.len() as u32).to_le_bytes());
        for v in p.vertices.iter().flatten() {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&(p.triangles.len() as u32).to_le_bytes());
        for i in p.triangles.iter().flatten() {
            out.extend_from_slice(&i.to_le_bytes());
        }
    }
    let mut h = Fnv128::new();
    h.write(&out);
    out.extend_from_slice(&h.0.to_le_bytes());
    out
}

/// The parts of a cache entry written by [`encode_parts`] for `key`, or why
/// it is not one.
fn decode_parts(bytes: &[u8], key: u128) -> Result<Vec<MeshData>, String> {
    let body_len = bytes
        .len()
        .checked_sub(16)
        .ok_or("shorter than its header")?;
    let (body, sum) = bytes.split_at(body_len);
    let mut h = Fnv128::new();
    h.write(body);
    if sum != h.0.to_le_bytes() {
        return Err("checksum mismatch".into());
    }
    let mut r = Reader(body);
    if r.take(8)? != DECOMPOSITION_MAGIC {
        return Err("not a decomposition cache entry".into());
    }
    if r.u32()? != DECOMPOSITION_FORMAT {
        return Err("another format version".into());
    }
    if r.take(16)? != key.to_le_bytes() {
        return Err("written for another mesh".into());
    }
    let n = r.u32()? as usize;
    let mut parts = Vec::with_capacity(n.min(1024));
    for _ in 0..n {
        let nv = r.u32()? as usize;
        let mut vertices = Vec::with_capacity(nv.min(r.0.len() / 12));
        for _ in 0..nv {
            let v = [r.f32()?, r.f32()?, r.f32()?];
            if v.iter().any(|c| !c.is_finite()) {
                return Err("a vertex is not finite".into());
            }
            vertices.push(v);
        }
        let nt = r.u32()? as usize;
        let mut triangles = Vec::with_capacity(nt.min(r.0.len() / 12));
        for _ in 0..nt {
            let t = [r.u32()?, r.u32()?, r.u32()?];
            if t.iter().any(|&i| i as usize >= nv) {
                return Err("a triangle refers to a vertex that does not exist".into());
            }
            triangles.push(t);
        }
        if nv < 4 || nt == 0 {
            return Err("a part without volume".into());
        }
        parts.push(MeshData {
            vertices,
            triangles,
        });
    }
    if !r.0.is_empty() {
        return Err("trailing bytes".into());
    }
    if parts.is_empty() {
        return Err("no parts".into());
    }
    Ok(parts)
}

/// Reads little-endian values off the front of a byte slice.
struct Reader<'a>(&'a [u8]);

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.0.len() < n {
            return Err("truncated".into());
        }
        let (head, rest) = self.0.split_at(n);
        self.0 = rest;
        Ok(head)
    }

    fn u32(&mut self) -> Result<u32, String> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn f32(&mut self) -> Result<f32, String> {
        self.u32().map(f32::from_bits)
    }
}

/// Reads a mesh file into z-up metres, scaled by `scale`.
fn read_mesh(file: &Path, scale: [f64; 3]) -> Result<MeshData, String> {
    let bytes = std::fs::read(file).map_err(|e| format!("cannot read: {e}"))?;
    let ext = file
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    let loader = mesh_loader::Loader::default();
    let scene = match ext.as_str() {
        "stl" => loader.load_stl_from_slice(&bytes, file),
        "dae" => loader.load_collada_from_slice(&bytes, file),
        "obj" => loader.load_obj_from_slice(&bytes, file),
        other => {
            return Err(format!(
                "unsupported mesh format \"{other}\" (STL, DAE and OBJ are)"
            ));
        }
    }
    .map_err(|e| format!("cannot parse: {e}"))?;
    let up = if ext == "dae" {
        collada_up_axis(&bytes)
    } else {
        UpAxis::Z
    };
    let mut mesh = MeshData::default();
    for m in &scene.meshes {
        let base = mesh.vertices.len() as u32;
        mesh.vertices.extend(m.vertices.iter().map(|v| {
            let [x, y, z] = up.to_z_up(*v);
            [
                (x as f64 * scale[0]) as f32,
                (y as f64 * scale[1]) as f32,
                (z as f64 * scale[2]) as f32,
            ]
        }));
        mesh.triangles.extend(
            m.faces
                .iter()
                .map(|f| [f[0] + base, f[1] + base, f[2] + base]),
        );
    }
    if mesh.triangles.is_empty() {
        return Err("no triangles".into());
    }
    Ok(mesh)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum UpAxis {
    X,
    Y,
    Z,
}

impl UpAxis {
    /// COLLADA's axis conventions (right, up, towards the viewer) mapped to
    /// z-up: Y_UP (x, y, z) → (x, −z, y); X_UP (x, y, z) → (−y, −z, x).
    fn to_z_up(self, [x, y, z]: [f32; 3]) -> [f32; 3] {
        match self {
            UpAxis::Z => [x, y, z],
            UpAxis::Y => [x, -z, y],
            UpAxis::X => [-y, -z, x],
        }
    }
}

/// The `<asset><up_axis>` of a COLLADA document (Y_UP when absent, as the
/// COLLADA specification says).
fn collada_up_axis(bytes: &[u8]) -> UpAxis {
    let text = String::from_utf8_lossy(bytes);
    let Some(start) = text.find("<up_axis>") else {
        return UpAxis::Y;
    };
    let rest = &text[start + "<up_axis>".len()..];
    let value = rest.split('<').next().unwrap_or("").trim();
    match value {
        "X_UP" => UpAxis::X,
        "Z_UP" => UpAxis::Z,
        _ => UpAxis::Y,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn package_uri_candidates() {
        let c = mesh_candidates(
            "package://pkg/meshes/a.stl",
            Path::new("/x/y/robot.urdf"),
            &[PathBuf::from("/share"), PathBuf::from("/other/pkg")],
        );
        assert_eq!(c[0], PathBuf::from("/share/pkg/meshes/a.stl"));
        assert_eq!(c[1], PathBuf::from("/other/pkg/pkg/meshes/a.stl"));
        assert_eq!(c[2], PathBuf::from("/other/pkg/meshes/a.stl"));
        assert_eq!(
            mesh_candidates("m/a.stl", Path::new("/x/r.urdf"), &[]),
            vec![PathBuf::from("/x/m/a.stl")]
        );
    }

    #[test]
    fn description_errors_are_one_line_with_the_position() {
        let dir = std::env::temp_dir().join(format!("prospect-desc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("robot.toml");
        std::fs::write(
            &file,
            "name = \"r\"\nurdf = \"r.urdf\"\n\n[base]\nlnk = \"x\"\n",
        )
        .unwrap();
        let e = read_description(&file).unwrap_err().to_string();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(!e.contains('\n'), "{e}");
        assert!(
            e.contains(
                "robot.toml: malformed robot description: line 5, column 1: unknown field `lnk`"
            ),
            "{e}"
        );
    }

    #[test]
    fn environment_variables_in_paths() {
        // Cargo sets CARGO_MANIFEST_DIR for the test process too.
        let dir = std::env::var("CARGO_MANIFEST_DIR").unwrap();
        assert_eq!(
            expand_path(Path::new("${CARGO_MANIFEST_DIR}/x.urdf")).unwrap(),
            PathBuf::from(format!("{dir}/x.urdf"))
        );
        assert_eq!(
            expand_path(Path::new("plain/x.urdf")).unwrap(),
            PathBuf::from("plain/x.urdf")
        );
        let e = expand_path(Path::new("${CARGO_MANIFEST_DIR/x")).unwrap_err();
        assert!(e.contains("without a closing"), "{e}");
    }

    #[test]
    fn frames_are_added_and_checked() {
        let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
        let config = LoadConfig {
            package_paths: vec![data.clone()],
            ..LoadConfig::default()
        };
        let (urdf, _) = read_urdf(&data.join("arm.urdf"), &config).unwrap();
        let mut desc = read_description(&data.join("arm.toml")).unwrap();
        let parent = urdf.links[0].name.clone();
        desc.frames.push(crate::description::FrameDescription {
            name: "extra_frame".into(),
            parent: parent.clone(),
            xyz: [0.1, 0.0, 0.0],
            rpy: [0.0, 0.0, 0.0],
        });
        let mut with = urdf.clone();
        add_frames(&mut with, &desc, Path::new("arm.toml")).unwrap();
        let model = RobotModel::new(with, CollisionMode::Convex).unwrap();
        assert!(model.link_index("extra_frame").is_some());
        desc.frames[0].parent = "no_such_link".into();
        let e = add_frames(&mut urdf.clone(), &desc, Path::new("arm.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(
                "arm.toml: [[frames]] \"extra_frame\": parent \"no_such_link\": no such link"
            ),
            "{e}"
        );
        desc.frames[0].parent = parent.clone();
        desc.frames[0].name = parent;
        let e = add_frames(&mut urdf.clone(), &desc, Path::new("arm.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("already has this name"), "{e}");
    }

    #[test]
    fn comments_are_stripped() {
        assert_eq!(strip_xml_comments("a<!-- <limit/> -->b<!--c-->d"), "abd");
        assert_eq!(strip_xml_comments("a<!-- open"), "a<!-- open");
    }

    #[test]
    fn repeated_joint_elements_keep_the_first() {
        let x = r#"<joint name="j"><limit lower="0" upper="1"/><limit lower="0" upper="0"/><axis xyz="1 0 0"/></joint><link name="a"/>"#;
        assert_eq!(
            first_joint_elements(x),
            r#"<joint name="j"><limit lower="0" upper="1"/><axis xyz="1 0 0"/></joint><link name="a"/>"#
        );
    }

    #[test]
    fn up_axis() {
        assert_eq!(
            collada_up_axis(b"<asset><up_axis>Z_UP</up_axis></asset>"),
            UpAxis::Z
        );
        assert_eq!(collada_up_axis(b"<asset></asset>"), UpAxis::Y);
        // Y_UP: the file's +y is up.
        assert_eq!(UpAxis::Y.to_z_up([0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]);
        assert_eq!(UpAxis::X.to_z_up([1.0, 0.0, 0.0]), [0.0, 0.0, 1.0]);
    }
}
