//! prospect-world: the geometric world of prospect (see ARCHITECTURE.md).
//!
//! - [`loader`] reads URDF, meshes and robot description files (the only
//!   module that touches files);
//! - a [`Robot`] is a [`RobotModel`] (kinematic tree plus collision shapes)
//!   with its [`RobotDescription`];
//! - an [`Environment`] is a fixed-base URDF (a kitchen) with a BVH over its
//!   shapes and named [`SupportSurface`]s;
//! - a [`World`] is an `Arc`-shared [`StaticWorld`] plus a small
//!   [`WorldState`] that [`World::fork`] copies;
//! - queries: [`World::check`] (robot vs environment, objects, itself;
//!   objects vs environment) naming the colliding pairs,
//!   [`visibility::object_visibility`], [`placement::placement_stability`].
//!
//! ```
//! use std::sync::Arc;
//! use nalgebra::Isometry3;
//! use prospect_world::*;
//!
//! // A one-link "robot" (a box) and an environment of one table top, built
//! // without files.
//! let box_link = |name: &str, size: [f64; 3], z: f64| LinkModel {
//!     name: name.into(),
//!     collisions: vec![CollisionModel { origin: Isometry3::translation(0.0, 0.0, z), geometry: Geometry::Box { size } }],
//! };
//! let robot = UrdfModel { name: "cube".into(), links: vec![box_link("base", [0.4, 0.4, 0.4], 0.2)], ..Default::default() };
//! let robot = Robot::new(RobotModel::new(robot, CollisionMode::Convex)?, RobotDescription::default(), "cube.toml".as_ref())?;
//! let table = UrdfModel { name: "room".into(), links: vec![box_link("table", [1.0, 1.0, 0.05], 0.7)], ..Default::default() };
//! let room = Environment::new(&RobotModel::new(table, CollisionMode::Convex)?, &[])?;
//! let statics = Arc::new(StaticWorld::new(robot, room, vec![])?);
//!
//! let mut world = World::new(statics.clone());
//! let mut scratch = statics.scratch();
//! world.set_base(3.0, 0.0, 0.0)?;
//! assert!(!world.check(&mut scratch, &CollisionQuery::robot())?);
//! let mut fork = world.fork();
//! fork.set_base(0.0, 0.0, 0.0)?;   // under the table: the cube (0..0.4 m) is clear of it (0.675 m)
//! assert!(!fork.check(&mut scratch, &CollisionQuery::robot())?);
//! assert!((fork.surface_region("table")?.z - 0.725).abs() < 1e-6);
//! # Ok::<(), WorldError>(())
//! ```

pub mod bench;
pub mod collision;
pub mod convert;
pub mod description;
pub mod environment;
pub mod error;
pub mod loader;
pub mod object;
pub mod placement;
pub mod robot;
pub mod robot_model;
pub mod shape;
pub mod state;
pub mod surface;
pub mod visibility;
pub mod world;

pub use collision::{Body, CollisionPair, CollisionQuery, CollisionScratch};
pub use description::RobotDescription;
pub use environment::Environment;
pub use error::WorldError;
pub use loader::{CacheDir, LoadConfig};
pub use object::ObjectModel;
pub use robot::Robot;
pub use robot_model::{CollisionModel, JointKind, JointModel, LinkModel, RobotModel, UrdfModel};
pub use shape::{CollisionConfig, CollisionMode, Geometry, MeshData};
pub use state::{Attachment, BasePose, ObjectState, WorldState};
pub use surface::SupportSurface;
pub use world::{NamedPair, StaticWorld, World};
