//! Collision queries: robot vs environment, robot vs objects, robot
//! self-collision and objects vs environment, each naming the colliding pairs.
//!
//! # What "collide" means
//!
//! Two shapes collide when their closed sets intersect: touching (distance 0)
//! counts, as parry's `intersection_test` decides it (GJK on convex shapes,
//! exact for boxes, balls and cylinders up to f32 rounding, ~1e-6 m).
//! [`CollisionQuery::margin`] > 0 makes pairs closer than the margin collide
//! too (a safety distance). Two exceptions, because touching is their normal
//! state: an object resting on the environment or on another object collides
//! only if it penetrates deeper than [`CollisionQuery::resting_tolerance`],
//! and an attached object never collides with the link it is attached to or
//! with its arm's gripper links. A pair of shapes that parry cannot test
//! (none among boxes, cylinders, spheres, hulls, convex decompositions and
//! meshes) counts as colliding when their bounding boxes overlap.
//!
//! # How it is fast
//!
//! [`CollisionScratch::update`] computes the world pose of every link that
//! has shapes ([`Robot::query_fk`]: only the movable joints above those
//! links, fixed joints folded into constant offsets) and, for each of them,
//! a cheap bounding cube: centred on the world centre of the link's
//! precomputed local box, half side the length of that box's half diagonal
//! (slightly padded). The cube contains the link's world bounding box
//! whatever the rotation, so a cube that misses a box proves the link's box
//! misses it too. The environment's BVH is queried once with the box around
//! all cubes; each link tests its cube, then its world bounding box, then
//! its local box as an oriented box (its three face normals as separating
//! axes), against that short candidate list before any narrow-phase test;
//! objects and self-collision pairs get the box and oriented-box tests too.
//! Every one of these tests is conservative (padded against rounding), so
//! the answer and the pairs are those of the narrow phase alone. A link's world
//! box and its shapes' f32 poses are computed only when a query first needs
//! them (once per update). All buffers live in the scratch and are reused.
//!
//! The query functions are pure functions of the poses in the scratch.

use nalgebra::Isometry3;
use parry3d::bounding_volume::{Aabb, BoundingVolume};
use parry3d::math::{Matrix, Pose, Vector};
use parry3d::shape::Shape as ParryShape;

use crate::convert::{iso_from_planar, pose_from_iso};
use crate::environment::Environment;
use crate::error::WorldError;
use crate::object::ObjectModel;
use crate::robot::Robot;
use crate::state::WorldState;

/// Something that can collide.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Body {
    /// A robot link (link index).
    RobotLink(usize),
    /// A movable object (object index).
    Object(usize),
    /// An environment link (link index).
    Environment(usize),
}

/// Two bodies in collision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CollisionPair {
    /// The first body (the robot's or the object's side).
    pub a: Body,
    /// The second body.
    pub b: Body,
}

/// Which checks a query runs and how.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionQuery {
    /// Robot links and attached objects vs the environment.
    pub environment: bool,
    /// Robot links vs objects, and attached objects vs other objects.
    pub objects: bool,
    /// Robot links vs robot links (filtered pairs only).
    pub self_collision: bool,
    /// Free objects vs the environment and each other (penetration deeper
    /// than `resting_tolerance` only).
    pub objects_environment: bool,
    /// Stop at the first colliding pair (the answer is the same, the list of
    /// pairs has one entry).
    pub first_only: bool,
    /// Pairs closer than this (metres) collide too; 0 for touching.
    pub margin: f32,
    /// How deep (metres) a resting object may sink into its support.
    pub resting_tolerance: f32,
}

impl Default for CollisionQuery {
    /// Every check, all pairs reported, no margin, 1 mm resting tolerance.
    fn default() -> Self {
        CollisionQuery {
            environment: true,
            objects: true,
            self_collision: true,
            objects_environment: true,
            first_only: false,
            margin: 0.0,
            resting_tolerance: 1e-3,
        }
    }
}

impl CollisionQuery {
    /// Only the robot (and what it holds) vs the environment.
    pub fn robot_environment() -> Self {
        CollisionQuery {
            objects: false,
            self_collision: false,
            objects_environment: false,
            ..CollisionQuery::default()
        }
    }

    /// Everything the robot touches: environment, objects, itself.
    pub fn robot() -> Self {
        CollisionQuery {
            objects_environment: false,
            ..CollisionQuery::default()
        }
    }

    /// The same query, stopping at the first collision.
    pub fn first_only(self) -> Self {
        CollisionQuery {
            first_only: true,
            ..self
        }
    }
}

/// Reusable buffers of the collision queries: create one per thread or
/// rollout with [`CollisionScratch::new`] and pass it to every query.
#[derive(Debug, Clone)]
pub struct CollisionScratch {
    link_poses: Vec<Isometry3<f64>>,
    /// Per robot body: index of its first shape pose in `shape_poses`.
    shape_start: Vec<u32>,
    shape_poses: Vec<Pose>,
    /// Per robot body: its link's world pose in f32.
    body_poses: Vec<Pose>,
    /// Per robot body: the world centre of its local bounding box.
    body_centers: Vec<Vector>,
    /// Per robot body: the half side of its bounding cube (fixed).
    body_radii: Vec<f32>,
    /// Per robot body: which of `body_aabbs` ([`AABB_FRESH`]) and its
    /// shape poses ([`SHAPES_FRESH`]) match the last update.
    body_fresh: Vec<u8>,
    body_aabbs: Vec<Aabb>,
    robot_aabb: Aabb,
    object_isos: Vec<Isometry3<f64>>,
    object_poses: Vec<Pose>,
    object_aabbs: Vec<Aabb>,
    candidates: Vec<u32>,
    pairs: Vec<CollisionPair>,
}

/// `body_fresh` bit: the body's world bounding box is up to date.
const AABB_FRESH: u8 = 1;
/// `body_fresh` bit: the body's shape poses are up to date.
const SHAPES_FRESH: u8 = 2;

/// Half side of a cube that contains the world bounding box of `local`
/// under any rotation: each world half extent is a row of |R| times the
/// local half extents, at most their length. Padded by far more than the
/// f32 rounding of [`Aabb::transform_by`], so the containment holds for the
/// computed boxes too.
fn cube_radius(local: &Aabb) -> f32 {
    if local.mins.x > local.maxs.x {
        // An invalid (empty) box transforms to an invalid box: nothing to
        // contain, an inverted cube misses everything as it does.
        return f32::NEG_INFINITY;
    }
    local.half_extents().length() * (1.0 + 1e-5) + 1e-5
}

/// Whether the oriented box `local` posed by `pose` (world centre
/// `center`) may meet `aabb`: false only when one of the oriented box's
/// face normals separates the two by more than 0.1 mm (f32 rounding of the
/// narrow phase is ~1e-6 m), so no shapes inside them can touch. The world
/// axes are the bounding box test, done before; the edge cross products are
/// left out (fewer rejections, never a wrong one).
#[inline]
fn obb_may_meet_aabb(local: &Aabb, pose: &Pose, center: Vector, aabb: &Aabb) -> bool {
    const PAD: f32 = 1e-4;
    let r = Matrix::from_quat(pose.rotation);
    let (hb, ha) = (local.half_extents(), aabb.half_extents());
    let t = center - aabb.center();
    for (axis, h) in [(r.x_axis, hb.x), (r.y_axis, hb.y), (r.z_axis, hb.z)] {
        if t.dot(axis).abs() > ha.dot(axis.abs()) + h + PAD {
            return false;
        }
    }
    true
}

impl CollisionScratch {
    /// Buffers sized for `robot` and `objects`.
    pub fn new(robot: &Robot, objects: usize) -> CollisionScratch {
        let mut shape_start = Vec::with_capacity(robot.bodies().len() + 1);
        let mut n = 0u32;
        for b in robot.bodies() {
            shape_start.push(n);
            n += b.shapes.len() as u32;
        }
        shape_start.push(n);
        let bodies = robot.bodies().len();
        CollisionScratch {
            link_poses: vec![Isometry3::identity(); robot.model().links().len()],
            shape_start,
            shape_poses: vec![Pose::IDENTITY; n as usize],
            body_poses: vec![Pose::IDENTITY; bodies],
            body_centers: vec![Vector::ZERO; bodies],
            body_radii: robot
                .bodies()
                .iter()
                .map(|b| cube_radius(&b.local_aabb))
                .collect(),
            body_fresh: vec![0; bodies],
            body_aabbs: vec![Aabb::new_invalid(); bodies],
            robot_aabb: Aabb::new_invalid(),
            object_isos: vec![Isometry3::identity(); objects],
            object_poses: vec![Pose::IDENTITY; objects],
            object_aabbs: vec![Aabb::new_invalid(); objects],
            candidates: Vec::with_capacity(64),
            pairs: Vec::with_capacity(16),
        }
    }

    /// Computes the poses for `state`: FK of the links (base at
    /// `state.base`), each robot body's bounding cube, the objects (attached
    /// ones follow their link). The robot bodies' world boxes and shape
    /// poses follow on demand.
    pub fn update(
        &mut self,
        robot: &Robot,
        objects: &[ObjectModel],
        state: &WorldState,
    ) -> Result<(), WorldError> {
        if self.shape_start.len() != robot.bodies().len() + 1
            || self.object_isos.len() != objects.len()
        {
            *self = CollisionScratch::new(robot, objects.len());
        }
        let root = iso_from_planar(state.base.x, state.base.y, state.base.yaw);
        let fk = robot.query_fk();
        // An object held by a link the subset does not compute needs the
        // whole tree.
        let all = state
            .objects
            .iter()
            .any(|o| o.attached.is_some_and(|a| !fk.computes(a.link)));
        let done = if all {
            robot
                .model()
                .tree()
                .fk_all(&state.q, &root, &mut self.link_poses)
        } else {
            fk.fk(&state.q, &root, &mut self.link_poses)
        };
        done.map_err(|e| WorldError::Kinematics {
            file: robot.model().file().to_path_buf(),
            message: e.to_string(),
        })?;
        let (mut lo, mut hi) = (
            Vector::splat(f32::INFINITY),
            Vector::splat(f32::NEG_INFINITY),
        );
        for (b, body) in robot.bodies().iter().enumerate() {
            let lp32 = pose_from_iso(&self.link_poses[body.link]);
            let c = lp32 * body.local_aabb.center();
            let r = Vector::splat(self.body_radii[b]);
            lo = lo.min(c - r);
            hi = hi.max(c + r);
            self.body_poses[b] = lp32;
            self.body_centers[b] = c;
        }
        self.body_fresh.fill(0);
        self.robot_aabb = Aabb::new(lo, hi);
        for (i, (o, st)) in objects.iter().zip(&state.objects).enumerate() {
            let iso = match st.attached {
                Some(a) => self
                    .link_poses
                    .get(a.link)
                    .map_or(st.pose, |lp| lp * a.relative),
                None => st.pose,
            };
            let frame = pose_from_iso(&iso);
            self.object_isos[i] = iso;
            self.object_poses[i] = pose_from_iso(&(iso * o.shape_offset));
            self.object_aabbs[i] = o.local_aabb.transform_by(&frame);
        }
        Ok(())
    }

    /// The bounding cube of body `b` (contains its world box), loosened by
    /// `margin`.
    #[inline]
    fn body_cube(&self, b: usize, margin: f32) -> Aabb {
        Aabb::from_half_extents(
            self.body_centers[b],
            Vector::splat(self.body_radii[b] + margin),
        )
    }

    /// The world bounding box of body `b`, computed on first use after an
    /// update.
    #[inline]
    fn body_aabb(&mut self, robot: &Robot, b: usize) -> Aabb {
        if self.body_fresh[b] & AABB_FRESH == 0 {
            if let Some(body) = robot.bodies().get(b) {
                self.body_aabbs[b] = body.local_aabb.transform_by(&self.body_poses[b]);
            }
            self.body_fresh[b] |= AABB_FRESH;
        }
        self.body_aabbs[b]
    }

    /// Makes the shape poses of body `b` match the last update.
    #[inline]
    fn ensure_shape_poses(&mut self, robot: &Robot, b: usize) {
        if self.body_fresh[b] & SHAPES_FRESH != 0 {
            return;
        }
        self.body_fresh[b] |= SHAPES_FRESH;
        let Some(body) = robot.bodies().get(b) else {
            return;
        };
        let start = self.shape_start[b] as usize;
        let lp = &self.link_poses[body.link];
        for (k, s) in body.shapes.iter().enumerate() {
            self.shape_poses[start + k] = if s.identity {
                self.body_poses[b]
            } else {
                pose_from_iso(&(lp * s.pose))
            };
        }
    }

    /// World poses of the robot links after the last [`update`](Self::update),
    /// indexed by link index: exact for the links of [`Robot::query_fk`]
    /// (links with shapes, each arm's root, tool frame and gripper links, the
    /// camera frame, the movable joints above them) and for links objects
    /// are attached to; other entries are not kept up to date (use
    /// [`World::link_pose`](crate::World::link_pose) for those).
    pub fn link_poses(&self) -> &[Isometry3<f64>] {
        &self.link_poses
    }

    /// World poses of the objects after the last update.
    pub fn object_poses(&self) -> &[Isometry3<f64>] {
        &self.object_isos
    }

    /// World bounding box of each robot body after the last update
    /// (`robot` is the one of the update).
    pub fn body_aabbs(&mut self, robot: &Robot) -> &[Aabb] {
        for b in 0..self.body_aabbs.len() {
            self.body_aabb(robot, b);
        }
        &self.body_aabbs
    }

    /// World pose of each robot shape of body `body` after the last update
    /// (`robot` is the one of the update).
    pub fn body_shape_poses(&mut self, robot: &Robot, body: usize) -> &[Pose] {
        let (a, b) = (self.shape_start.get(body), self.shape_start.get(body + 1));
        match (a, b) {
            (Some(&a), Some(&b)) => {
                self.ensure_shape_poses(robot, body);
                &self.shape_poses[a as usize..b as usize]
            }
            _ => &[],
        }
    }

    /// The colliding pairs found by the last query.
    pub fn pairs(&self) -> &[CollisionPair] {
        &self.pairs
    }

    /// Number of robot bodies the scratch was sized for.
    pub(crate) fn bodies(&self) -> usize {
        self.body_poses.len()
    }

    /// Index of the first shape of body `b` in the scratch's shape order
    /// (bodies in order, each body's shapes in order).
    pub(crate) fn first_shape(&self, b: usize) -> usize {
        self.shape_start.get(b).map_or(0, |&s| s as usize)
    }

    /// Number of robot shapes of all bodies.
    pub(crate) fn shapes(&self) -> usize {
        self.shape_poses.len()
    }

    /// A cube that contains body `b`'s world bounding box after the last
    /// update, loosened by `margin` (no shape pose needed).
    pub(crate) fn body_bound(&self, b: usize, margin: f32) -> Aabb {
        self.body_cube(b, margin)
    }

    /// World poses of the objects' parry shapes (object pose times shape
    /// offset) after the last update.
    pub(crate) fn object_shape_poses(&self) -> &[Pose] {
        &self.object_poses
    }

    /// World bounding boxes of the objects after the last update.
    pub(crate) fn object_bounds(&self) -> &[Aabb] {
        &self.object_aabbs
    }
}

/// Whether two posed shapes collide (see the module docs).
#[inline]
pub fn shapes_collide(
    p1: &Pose,
    s1: &dyn ParryShape,
    p2: &Pose,
    s2: &dyn ParryShape,
    margin: f32,
) -> bool {
    if margin <= 0.0 {
        parry3d::query::intersection_test(p1, s1, p2, s2).map_or(true, |r| r.intersecting)
    } else {
        parry3d::query::distance(p1, s1, p2, s2).map_or(true, |d| d.distance <= margin)
    }
}

/// Whether two posed shapes penetrate deeper than `tolerance`.
#[inline]
fn shapes_penetrate(
    p1: &Pose,
    s1: &dyn ParryShape,
    p2: &Pose,
    s2: &dyn ParryShape,
    tolerance: f32,
) -> bool {
    match parry3d::query::contact(p1, s1, p2, s2, 0.0) {
        Ok(Some(c)) => c.dist < -tolerance,
        Ok(None) => false,
        Err(_) => true,
    }
}

fn push(pairs: &mut Vec<CollisionPair>, a: Body, b: Body) {
    let p = CollisionPair { a, b };
    if !pairs.contains(&p) {
        pairs.push(p);
    }
}

/// Runs `query` on the poses in `scratch` (call
/// [`CollisionScratch::update`] first). Returns whether anything collides;
/// the pairs are in [`CollisionScratch::pairs`].
pub fn check(
    robot: &Robot,
    env: &Environment,
    objects: &[ObjectModel],
    state: &WorldState,
    scratch: &mut CollisionScratch,
    query: &CollisionQuery,
) -> bool {
    scratch.pairs.clear();
    let stop = |s: &CollisionScratch| query.first_only && !s.pairs.is_empty();
    if query.environment {
        robot_environment(robot, env, scratch, query);
        if stop(scratch) {
            return true;
        }
        attached_environment(env, objects, state, scratch, query);
        if stop(scratch) {
            return true;
        }
    }
    if query.objects {
        robot_objects(robot, objects, state, scratch, query);
        if stop(scratch) {
            return true;
        }
    }
    if query.self_collision {
        self_collision(robot, scratch, query);
        if stop(scratch) {
            return true;
        }
    }
    if query.objects_environment {
        objects_environment(env, objects, state, scratch, query);
    }
    !scratch.pairs.is_empty()
}

/// Robot links vs the environment.
pub fn robot_environment(
    robot: &Robot,
    env: &Environment,
    scratch: &mut CollisionScratch,
    query: &CollisionQuery,
) {
    if env.shapes().is_empty() || robot.bodies().is_empty() {
        return;
    }
    let m = query.margin.max(0.0);
    let robot_aabb = scratch.robot_aabb.loosened(m);
    scratch.candidates.clear();
    scratch
        .candidates
        .extend(env.bvh().intersect_aabb(&robot_aabb));
    if scratch.candidates.is_empty() {
        return;
    }
    let shapes = env.shapes();
    for (b, body) in robot.bodies().iter().enumerate() {
        let cube = scratch.body_cube(b, m);
        for ci in 0..scratch.candidates.len() {
            let Some(e) = shapes.get(scratch.candidates[ci] as usize) else {
                continue;
            };
            if !cube.intersects(&e.aabb) {
                continue;
            }
            let eaabb = e.aabb.loosened(m);
            if !scratch.body_aabb(robot, b).loosened(m).intersects(&e.aabb)
                || !obb_may_meet_aabb(
                    &body.local_aabb,
                    &scratch.body_poses[b],
                    scratch.body_centers[b],
                    &eaabb,
                )
            {
                continue;
            }
            let pair = CollisionPair {
                a: Body::RobotLink(body.link),
                b: Body::Environment(e.link as usize),
            };
            if scratch.pairs.last() == Some(&pair) {
                continue;
            }
            scratch.ensure_shape_poses(robot, b);
            let start = scratch.shape_start[b] as usize;
            for (k, s) in body.shapes.iter().enumerate() {
                let p = &scratch.shape_poses[start + k];
                if body.shapes.len() > 1 && !s.shape.compute_aabb(p).loosened(m).intersects(&e.aabb)
                {
                    continue;
                }
                if shapes_collide(p, s.shape.as_ref(), &e.pose, e.shape.as_ref(), m) {
                    push(&mut scratch.pairs, pair.a, pair.b);
                    if query.first_only {
                        return;
                    }
                    break;
                }
            }
        }
    }
}

/// Attached objects vs the environment.
fn attached_environment(
    env: &Environment,
    objects: &[ObjectModel],
    state: &WorldState,
    scratch: &mut CollisionScratch,
    query: &CollisionQuery,
) {
    let m = query.margin.max(0.0);
    for (i, (o, st)) in objects.iter().zip(&state.objects).enumerate() {
        if st.attached.is_none() {
            continue;
        }
        let aabb = scratch.object_aabbs[i].loosened(m);
        for e in env
            .bvh()
            .intersect_aabb(&aabb)
            .filter_map(|c| env.shapes().get(c as usize))
        {
            if shapes_collide(
                &scratch.object_poses[i],
                o.shape.as_ref(),
                &e.pose,
                e.shape.as_ref(),
                m,
            ) {
                push(
                    &mut scratch.pairs,
                    Body::Object(i),
                    Body::Environment(e.link as usize),
                );
                if query.first_only {
                    return;
                }
            }
        }
    }
}

/// Robot links vs objects (an attached object may touch its gripper), and
/// attached objects vs other objects.
pub fn robot_objects(
    robot: &Robot,
    objects: &[ObjectModel],
    state: &WorldState,
    scratch: &mut CollisionScratch,
    query: &CollisionQuery,
) {
    let m = query.margin.max(0.0);
    for (i, (o, st)) in objects.iter().zip(&state.objects).enumerate() {
        let oaabb = scratch.object_aabbs[i].loosened(m);
        if !oaabb.intersects(&scratch.robot_aabb) && st.attached.is_none() {
            continue;
        }
        let op = scratch.object_poses[i];
        for (b, body) in robot.bodies().iter().enumerate() {
            if let Some(a) = st.attached
                && robot.object_may_touch(a.link, body.link)
            {
                continue;
            }
            if !oaabb.intersects(&scratch.body_cube(b, 0.0))
                || !oaabb.intersects(&scratch.body_aabb(robot, b))
                || !obb_may_meet_aabb(
                    &body.local_aabb,
                    &scratch.body_poses[b],
                    scratch.body_centers[b],
                    &oaabb,
                )
            {
                continue;
            }
            scratch.ensure_shape_poses(robot, b);
            let start = scratch.shape_start[b] as usize;
            let hit = body.shapes.iter().enumerate().any(|(k, s)| {
                shapes_collide(
                    &scratch.shape_poses[start + k],
                    s.shape.as_ref(),
                    &op,
                    o.shape.as_ref(),
                    m,
                )
            });
            if hit {
                push(
                    &mut scratch.pairs,
                    Body::RobotLink(body.link),
                    Body::Object(i),
                );
                if query.first_only {
                    return;
                }
            }
        }
        if st.attached.is_some() {
            for (j, (o2, st2)) in objects.iter().zip(&state.objects).enumerate() {
                if j == i || (st2.attached.is_some() && j < i) {
                    continue;
                }
                if oaabb.intersects(&scratch.object_aabbs[j])
                    && shapes_collide(
                        &op,
                        o.shape.as_ref(),
                        &scratch.object_poses[j],
                        o2.shape.as_ref(),
                        m,
                    )
                {
                    push(&mut scratch.pairs, Body::Object(i), Body::Object(j));
                    if query.first_only {
                        return;
                    }
                }
            }
        }
    }
}

/// Robot links vs robot links, over [`Robot::self_collision_pairs`].
pub fn self_collision(robot: &Robot, scratch: &mut CollisionScratch, query: &CollisionQuery) {
    let m = query.margin.max(0.0);
    let bodies = robot.bodies();
    for &[a, b] in robot.self_collision_pairs() {
        let (a, b) = (a as usize, b as usize);
        let (box_a, box_b) = (scratch.body_aabb(robot, a), scratch.body_aabb(robot, b));
        if !box_a.loosened(m).intersects(&box_b)
            || !obb_may_meet_aabb(
                &bodies[a].local_aabb,
                &scratch.body_poses[a],
                scratch.body_centers[a],
                &box_b.loosened(m),
            )
            || !obb_may_meet_aabb(
                &bodies[b].local_aabb,
                &scratch.body_poses[b],
                scratch.body_centers[b],
                &box_a.loosened(m),
            )
        {
            continue;
        }
        scratch.ensure_shape_poses(robot, a);
        scratch.ensure_shape_poses(robot, b);
        let (sa, sb) = (
            scratch.shape_start[a] as usize,
            scratch.shape_start[b] as usize,
        );
        let hit = bodies[a].shapes.iter().enumerate().any(|(i, s1)| {
            bodies[b].shapes.iter().enumerate().any(|(j, s2)| {
                shapes_collide(
                    &scratch.shape_poses[sa + i],
                    s1.shape.as_ref(),
                    &scratch.shape_poses[sb + j],
                    s2.shape.as_ref(),
                    m,
                )
            })
        });
        if hit {
            push(
                &mut scratch.pairs,
                Body::RobotLink(bodies[a].link),
                Body::RobotLink(bodies[b].link),
            );
            if query.first_only {
                return;
            }
        }
    }
}

/// Free objects vs the environment and vs each other: penetration deeper
/// than the resting tolerance.
pub fn objects_environment(
    env: &Environment,
    objects: &[ObjectModel],
    state: &WorldState,
    scratch: &mut CollisionScratch,
    query: &CollisionQuery,
) {
    let tol = query.resting_tolerance.max(0.0);
    for (i, (o, st)) in objects.iter().zip(&state.objects).enumerate() {
        if st.attached.is_some() {
            continue;
        }
        let op = scratch.object_poses[i];
        let aabb = scratch.object_aabbs[i];
        for e in env
            .bvh()
            .intersect_aabb(&aabb)
            .filter_map(|c| env.shapes().get(c as usize))
        {
            if shapes_penetrate(&op, o.shape.as_ref(), &e.pose, e.shape.as_ref(), tol) {
                push(
                    &mut scratch.pairs,
                    Body::Object(i),
                    Body::Environment(e.link as usize),
                );
                if query.first_only {
                    return;
                }
            }
        }
        for (j, (o2, st2)) in objects.iter().zip(&state.objects).enumerate().skip(i + 1) {
            if st2.attached.is_some() || !aabb.intersects(&scratch.object_aabbs[j]) {
                continue;
            }
            if shapes_penetrate(
                &op,
                o.shape.as_ref(),
                &scratch.object_poses[j],
                o2.shape.as_ref(),
                tol,
            ) {
                push(&mut scratch.pairs, Body::Object(i), Body::Object(j));
                if query.first_only {
                    return;
                }
            }
        }
    }
}
