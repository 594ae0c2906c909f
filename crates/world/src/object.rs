//! Movable objects: a name, a type (e.g. `milk`, `cup`), a shape and its
//! collision data. Where an object is (its pose, or the gripper link it is
//! attached to) is dynamic state, kept in [`crate::WorldState`].
//!
//! An object's frame is the frame of its geometry: the centre of a box,
//! cylinder (axis along z) or sphere, the mesh origin of a mesh.

use parry3d::bounding_volume::Aabb;
use parry3d::shape::SharedShape;

use crate::error::WorldError;
use crate::shape::{CollisionMode, Geometry, Shape};

/// What an object is, without where it is.
#[derive(Clone)]
pub struct ObjectModel {
    /// Unique name, e.g. `milk-1`.
    pub name: String,
    /// Its type, e.g. `milk`.
    pub kind: String,
    /// The geometry it was built from.
    pub geometry: Geometry,
    /// The parry shape, posed in the object frame by `shape_offset`.
    pub shape: SharedShape,
    /// The parry shape's pose in the object frame (the geometry's origin,
    /// and for cylinders the turn from parry's y axis to z).
    pub shape_offset: nalgebra::Isometry3<f64>,
    /// The bounding box of the shape in the object frame.
    pub local_aabb: Aabb,
}

impl std::fmt::Debug for ObjectModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObjectModel")
            .field("name", &self.name)
            .field("kind", &self.kind)
            .field("geometry", &self.geometry)
            .finish()
    }
}

impl ObjectModel {
    /// Builds an object (meshes become convex hulls).
    ///
    /// ```
    /// use prospect_world::{Geometry, ObjectModel};
    /// let milk = ObjectModel::new("milk-1", "milk", Geometry::Box { size: [0.06, 0.09, 0.2] })?;
    /// assert_eq!(milk.kind, "milk");
    /// # Ok::<(), prospect_world::WorldError>(())
    /// ```
    pub fn new(name: &str, kind: &str, geometry: Geometry) -> Result<ObjectModel, WorldError> {
        ObjectModel::with_origin(name, kind, geometry, nalgebra::Isometry3::identity())
    }

    /// Builds an object whose geometry sits at `origin` in the object frame.
    pub fn with_origin(
        name: &str,
        kind: &str,
        geometry: Geometry,
        origin: nalgebra::Isometry3<f64>,
    ) -> Result<ObjectModel, WorldError> {
        let mut s = Shape::new(
            &geometry,
            CollisionMode::Convex,
            &format!("object \"{name}\""),
        )?;
        s.offset = origin * s.offset;
        let local_aabb = s
            .local_aabb
            .transform_by(&crate::convert::pose_from_iso(&s.offset));
        Ok(ObjectModel {
            name: name.to_string(),
            kind: kind.to_string(),
            geometry,
            shape: s.shape,
            shape_offset: s.offset,
            local_aabb,
        })
    }
}
