//! Grasps from the object's shape and the robot's hand: which grasps a
//! gripper can take an object with, and how high on it a side grasp must
//! hold it so that the hand clears the surface the object stands on
//! (docs/scene.md, "Grasps").
//!
//! Two properties of the hand decide, both read from the robot: how wide
//! its gripper opens (the description's `[arms.gripper] opening`), and how
//! far its geometry reaches below the tool frame when the tool is upright
//! ([`Hand::reach_below`], from the bounding boxes of the gripper's links
//! in the robot's default configuration). A parallel gripper reaches a
//! little below its fingers' centre line; a hand whose thumb hangs under
//! its palm reaches far below it, and must take a low object from above.

use nalgebra::{Isometry3, Point3, Translation3};
use prospect_world::{Geometry, Robot};

use crate::grasp::Grasp;

/// How far above the surface an object stands on (metres) the lowest part
/// of the hand stays in a side grasp, and how far below the object's top
/// the grasp point stays.
pub const SIDE_GRASP_CLEARANCE: f64 = 0.02;

/// A round object too wide for the gripper is taken from above at its rim:
/// its grasp frame is this far (metres) inside the rim.
pub const RIM_INSET: f64 = 0.02;

/// What the grasps of an object depend on, of the robot's hand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hand {
    /// The widest the gripper opens (metres): the narrowest of the arms'
    /// maximum openings.
    pub max_opening: f64,
    /// How far (metres) the gripper's links reach below the tool frame
    /// along its `-z` (the palm's "down"): the largest over the arms.
    pub reach_below: f64,
}

impl Hand {
    /// The hand of `robot`'s arms, `None` when it has no arm with a
    /// gripper.
    ///
    /// Each gripper link's bounding box (in its link frame) is put into the
    /// tool frame at the robot's default configuration; `reach_below` is
    /// the lowest corner's depth below the tool frame.
    pub fn of(robot: &Robot) -> Option<Hand> {
        let model = robot.model();
        let q = robot.default_configuration();
        let root = Isometry3::identity();
        let mut hand: Option<Hand> = None;
        for arm in robot.arms() {
            let Some(gripper) = &arm.description.gripper else {
                continue;
            };
            let tool = model.tree().fk_link(q, &root, arm.tool_link).ok()?;
            let tool_inv = tool.inverse();
            let mut below: f64 = 0.0;
            for &link in &arm.gripper_links {
                let Some(body) = robot.body_of_link(link).map(|b| &robot.bodies()[b]) else {
                    continue;
                };
                let Ok(pose) = model.tree().fk_link(q, &root, link) else {
                    continue;
                };
                let in_tool = tool_inv * pose;
                let (lo, hi) = (body.local_aabb.mins, body.local_aabb.maxs);
                for corner in 0..8 {
                    let pick = |axis: usize| {
                        f64::from(if corner & (1 << axis) == 0 {
                            lo[axis]
                        } else {
                            hi[axis]
                        })
                    };
                    let p = in_tool * Point3::new(pick(0), pick(1), pick(2));
                    below = below.max(-p.z);
                }
            }
            let opening = gripper.opening[1];
            hand = Some(match hand {
                None => Hand {
                    max_opening: opening,
                    reach_below: below,
                },
                Some(h) => Hand {
                    max_opening: h.max_opening.min(opening),
                    reach_below: h.reach_below.max(below),
                },
            });
        }
        hand
    }

    /// How far (metres) a side grasp's point must be raised above the
    /// grasp frame of an object `half_height` high above its centre, whose
    /// grasp frame is `frame_z` above the centre, for the hand's lowest
    /// part to stay [`SIDE_GRASP_CLEARANCE`] above the object's bottom.
    ///
    /// ```
    /// use prospect_fetch_deliver::grasping::Hand;
    /// // A hand whose thumb hangs 11 cm below the tool frame, on a 20 cm box:
    /// let hand = Hand { max_opening: 0.09, reach_below: 0.11 };
    /// assert!((hand.side_grasp_raise(0.1, 0.0) - 0.03).abs() < 1e-12);
    /// // A parallel gripper reaching 1 cm below: no raise.
    /// let gripper = Hand { max_opening: 0.09, reach_below: 0.01 };
    /// assert_eq!(gripper.side_grasp_raise(0.1, 0.0), 0.0);
    /// ```
    pub fn side_grasp_raise(&self, half_height: f64, frame_z: f64) -> f64 {
        (self.reach_below + SIDE_GRASP_CLEARANCE - (half_height + frame_z)).max(0.0)
    }

    /// Whether a side grasp raised by `raise` above a grasp frame `frame_z`
    /// above the centre still holds the object at least
    /// [`SIDE_GRASP_CLEARANCE`] below its top.
    fn side_grasp_fits(half_height: f64, frame_z: f64, raise: f64) -> bool {
        frame_z + raise <= half_height - SIDE_GRASP_CLEARANCE + 1e-9
    }
}

/// The grasps derived for an object, and where on it they are taken.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasping {
    /// The grasps, in [`Grasp::ALL`]'s order.
    pub grasps: Vec<Grasp>,
    /// The grasp frame in the object's frame: the identity, or at the rim
    /// of a round object too wide for the gripper.
    pub grasp_frame: Isometry3<f64>,
}

/// The grasps with which `hand` can take an object of `geometry` (its
/// collision shape, centred on its frame), with the grasp frame `given`
/// if the scene sets one:
/// - a grasp whose fingers close across a side no wider than the gripper
///   opens ([`Grasp::width_across_fingers`]);
/// - a side grasp only where, raised by [`Hand::side_grasp_raise`], it
///   still holds the object [`SIDE_GRASP_CLEARANCE`] below its top;
/// - when none fits, an upright cylinder no higher than its radius (a
///   bowl, a plate) is taken from above at its rim, [`RIM_INSET`] inside
///   it, unless the scene set the grasp frame.
///
/// `None` when the hand can take the object with none, or when its shape is
/// neither a box nor a cylinder (list its grasps in the scene then).
///
/// ```
/// use prospect_fetch_deliver::grasping::{Hand, grasps_for};
/// use prospect_world::Geometry;
/// let hand = Hand { max_opening: 0.09, reach_below: 0.02 };
/// // A milk carton 6 x 9.5 x 20 cm: only across its 6 cm.
/// let milk = grasps_for(&Geometry::Box { size: [0.06, 0.095, 0.2] }, &hand, None).unwrap();
/// let names: Vec<&str> = milk.grasps.iter().map(|g| g.as_str()).collect();
/// assert_eq!(names, ["left", "right"]);
/// // A bowl 16 cm across: from above, at its rim.
/// let bowl = grasps_for(&Geometry::Cylinder { radius: 0.08, length: 0.055 }, &hand, None).unwrap();
/// assert!((bowl.grasp_frame.translation.x + 0.06).abs() < 1e-12);
/// ```
pub fn grasps_for(
    geometry: &Geometry,
    hand: &Hand,
    given: Option<&Isometry3<f64>>,
) -> Option<Grasping> {
    let (size, round) = match *geometry {
        Geometry::Box { size } => (size, false),
        Geometry::Cylinder { radius, length } => ([2.0 * radius, 2.0 * radius, length], true),
        _ => return None,
    };
    let frame = given.copied().unwrap_or_else(Isometry3::identity);
    let across = frame_extents(&frame, size);
    let half_height = across[2] / 2.0;
    let frame_z = frame.translation.z;
    let raise = hand.side_grasp_raise(half_height, frame_z);
    let grasps: Vec<Grasp> = Grasp::ALL
        .into_iter()
        .filter(|g| g.width_across_fingers(across) <= hand.max_opening + 1e-9)
        .filter(|g| *g == Grasp::Top || Hand::side_grasp_fits(half_height, frame_z, raise))
        .collect();
    if !grasps.is_empty() {
        return Some(Grasping {
            grasps,
            grasp_frame: frame,
        });
    }
    let radius = size[0] / 2.0;
    if round && given.is_none() && size[2] <= radius {
        return Some(Grasping {
            grasps: vec![Grasp::Top],
            grasp_frame: Isometry3::from_parts(
                Translation3::new(-(radius - RIM_INSET), 0.0, 0.0),
                nalgebra::UnitQuaternion::identity(),
            ),
        });
    }
    None
}

/// The extents (x, y, z) of a box of `size`, centred and axis-aligned in
/// an object's frame, along the axes of `frame` (a frame in the object's).
pub fn frame_extents(frame: &Isometry3<f64>, size: [f64; 3]) -> [f64; 3] {
    let r = frame.rotation.to_rotation_matrix();
    let along = r.matrix().abs().transpose() * nalgebra::Vector3::from(size);
    [along.x, along.y, along.z]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(g: Option<Grasping>) -> Option<Vec<&'static str>> {
        g.map(|g| g.grasps.iter().map(|x| x.as_str()).collect())
    }

    #[test]
    fn grasps_follow_the_shape_and_the_opening() {
        let gripper = Hand {
            max_opening: 0.09,
            reach_below: 0.02,
        };
        let cup = Geometry::Cylinder {
            radius: 0.04,
            length: 0.09,
        };
        assert_eq!(
            names(grasps_for(&cup, &gripper, None)),
            Some(vec!["front", "back", "left", "right", "top"])
        );
        let narrow = Hand {
            max_opening: 0.07,
            ..gripper
        };
        assert_eq!(names(grasps_for(&cup, &narrow, None)), None);
        // A sphere's grasps cannot be derived.
        assert_eq!(
            names(grasps_for(
                &Geometry::Sphere { radius: 0.03 },
                &gripper,
                None
            )),
            None
        );
    }

    #[test]
    fn a_hand_reaching_far_below_takes_low_objects_from_above() {
        let palm = Hand {
            max_opening: 0.09,
            reach_below: 0.11,
        };
        // A cup 9 cm high: a side grasp would need its point 8.5 cm up.
        let cup = Geometry::Cylinder {
            radius: 0.04,
            length: 0.09,
        };
        assert_eq!(names(grasps_for(&cup, &palm, None)), Some(vec!["top"]));
        // A 30 cm box: the side grasps stay, taken at their centre.
        let cereal = Geometry::Box {
            size: [0.05, 0.2, 0.3],
        };
        assert_eq!(
            names(grasps_for(&cereal, &palm, None)),
            Some(vec!["left", "right"])
        );
        assert_eq!(palm.side_grasp_raise(0.15, 0.0), 0.0);
        // A grasp frame the scene raised already needs less.
        assert!((palm.side_grasp_raise(0.1, 0.04)).abs() < 1e-12);
    }

    #[test]
    fn a_given_grasp_frame_is_kept_and_turns_the_sides() {
        let gripper = Hand {
            max_opening: 0.09,
            reach_below: 0.02,
        };
        let milk = Geometry::Box {
            size: [0.06, 0.095, 0.2],
        };
        let turned = Isometry3::from_parts(
            Translation3::identity(),
            nalgebra::UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2),
        );
        let g = grasps_for(&milk, &gripper, Some(&turned)).unwrap();
        assert_eq!(g.grasp_frame, turned);
        assert_eq!(
            names(Some(g)),
            Some(vec!["front", "back", "top"]),
            "turned a quarter, the 6 cm side is across the front grasp's fingers"
        );
        // A wide bowl with a given frame is not moved to its rim.
        let bowl = Geometry::Cylinder {
            radius: 0.08,
            length: 0.055,
        };
        assert!(grasps_for(&bowl, &gripper, Some(&Isometry3::identity())).is_none());
    }
}
