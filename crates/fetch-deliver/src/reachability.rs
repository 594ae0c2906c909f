//! An inverse-reachability model of the robot's arms, conditioned on the
//! grasp: where the base can stand for an arm to put its tool at a given
//! pose, sampled from the robot's own kinematics instead of a hand-set ring
//! (docs/reachability.md).
//!
//! [`ReachabilityMap::new`] samples joint values of every arm uniformly
//! within their limits, with a fixed seed, and keeps each sample's tool
//! pose in the arm's root frame. A grasp of an upright object fixes the
//! tool's orientation up to a turn about the vertical: the world's up
//! direction, seen from the tool, is the same for every object yaw (one
//! direction for the side grasps, another for the top grasp). The samples
//! are sorted into one *family* per such direction (the samples whose up
//! direction lies within [`UP_TOLERANCE`] of it), each sorted by height.
//!
//! To reach a tool pose `T` (world frame) with an arm, a base location is a
//! sample of `T`'s family whose tool height, with the torso where the plans'
//! torso rule sets it, is within [`Z_TOLERANCE`] of `T`'s; the base heading
//! turns the sample's tool orientation onto `T`'s, and the base position
//! brings its tool onto `T`. Rollouts still check every key pose with IK
//! and collisions: the model only proposes where to stand.

use std::f64::consts::PI;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use prospect_world::{BasePose, Robot};

use crate::grasp::Grasp;
use crate::random::Rng;

/// Joint samples per arm.
pub const SAMPLES_PER_ARM: usize = 200_000;

/// A sample belongs to a family when its up direction is within this angle
/// (radians) of the family's.
pub const UP_TOLERANCE: f64 = 0.35;

/// A sample reaches a tool pose's height when its own is within this
/// (metres).
pub const Z_TOLERANCE: f64 = 0.03;

/// The spread (standard deviation, radians) of a drawn base heading about
/// its sample's. The samples are a finite set: where furniture leaves free
/// only a region of bases smaller than the spacing between them, the
/// samples alone miss it. Turning the base about its centre swings the tool
/// along an arc that the arm's redundancy absorbs, so the draw spreads the
/// heading and keeps the sample's position
/// (docs/decisions/0016-map-draws-spread-the-heading.md).
pub const SPREAD_RAD: f64 = 0.2;

/// One joint sample of an arm: its tool pose in the arm's root frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sample {
    /// The tool pose in the arm chain's root frame.
    tool: Isometry3<f64>,
    /// The tool's height above the chain root's origin, in the robot's
    /// root orientation.
    height: f64,
}

/// The samples of one arm whose up direction is one family's, by height.
#[derive(Debug, Clone, PartialEq)]
struct Family {
    /// The world's up direction in the tool frame.
    up: Vector3<f64>,
    /// Samples, sorted by `height`.
    samples: Vec<Sample>,
}

/// Where one arm's tool reaches.
#[derive(Debug, Clone, PartialEq)]
struct ArmReach {
    /// The arm's name.
    name: String,
    /// The arm's index in `Robot::arms`.
    index: usize,
    /// One family per distinct up direction of the grasps.
    families: Vec<Family>,
}

/// Where the robot's tools reach relative to its base, by grasp family.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachabilityMap {
    arms: Vec<ArmReach>,
}

/// The world's up direction in the frame of `rotation`.
fn up_in(rotation: &UnitQuaternion<f64>) -> Vector3<f64> {
    rotation.inverse() * Vector3::z()
}

/// The distinct up directions of the tool over every grasp of an upright
/// object.
fn grasp_ups() -> Vec<Vector3<f64>> {
    let mut ups: Vec<Vector3<f64>> = Vec::new();
    for g in Grasp::ALL {
        let up = up_in(&g.object_to_tool(0.1).rotation);
        if ups.iter().all(|u| u.dot(&up) < 1.0 - 1e-9) {
            ups.push(up);
        }
    }
    ups
}

impl ReachabilityMap {
    /// Samples the arms of `robot` (see the module docs) with the robot's
    /// default configuration for every joint outside the arm chains. A
    /// robot without arms has an empty map, which reaches nothing.
    pub fn new(robot: &Robot) -> ReachabilityMap {
        let tree = robot.model().tree();
        let root = Isometry3::identity();
        let ups = grasp_ups();
        let cos_tolerance = UP_TOLERANCE.cos();
        let mut arms = Vec::new();
        for (index, arm) in robot.arms().iter().enumerate() {
            let Ok(mount) = tree.fk_link(robot.default_configuration(), &root, arm.root_link)
            else {
                continue;
            };
            let limits: Vec<(f64, f64)> = arm
                .chain
                .limits()
                .iter()
                .map(|l| l.map_or((-PI, PI), |l| (l.lower, l.upper)))
                .collect();
            let mut families: Vec<Family> = ups
                .iter()
                .map(|&up| Family {
                    up,
                    samples: Vec::new(),
                })
                .collect();
            let mut rng = Rng::new(0x5eed_0000 + index as u64);
            let mut q = vec![0.0; limits.len()];
            for _ in 0..SAMPLES_PER_ARM {
                for (x, &(lo, hi)) in q.iter_mut().zip(&limits) {
                    *x = rng.uniform(lo, hi);
                }
                let tool = arm.chain.fk(&q);
                if !tool.translation.vector.iter().all(|v| v.is_finite()) {
                    continue;
                }
                let up = up_in(&(mount.rotation * tool.rotation));
                let height = (mount.rotation * tool.translation.vector).z;
                for family in &mut families {
                    if family.up.dot(&up) >= cos_tolerance {
                        family.samples.push(Sample { tool, height });
                    }
                }
            }
            for family in &mut families {
                family.samples.sort_by(|a, b| a.height.total_cmp(&b.height));
            }
            arms.push(ArmReach {
                name: arm.description.name.clone(),
                index,
                families,
            });
        }
        ReachabilityMap { arms }
    }

    /// How many samples the families of arm `arm` hold (0 for an unknown
    /// arm).
    pub fn samples(&self, arm: &str) -> usize {
        self.arm(arm)
            .map_or(0, |a| a.families.iter().map(|f| f.samples.len()).sum())
    }

    fn arm(&self, name: &str) -> Option<&ArmReach> {
        self.arms.iter().find(|a| a.name == name)
    }

    /// The samples from which arm `arm` may put its tool at `tool` (world
    /// frame), with the robot's joints outside the arm at `q` (the torso
    /// where the plans will set it): `None` when no sample of the arm has
    /// the tool's orientation family at its height.
    pub fn bases_for(
        &self,
        robot: &Robot,
        arm: &str,
        tool: &Isometry3<f64>,
        q: &[f64],
    ) -> Option<BaseCandidates> {
        let a = self.arms.iter().position(|a| a.name == arm)?;
        let reach = &self.arms[a];
        let mount = robot
            .model()
            .tree()
            .fk_link(
                q,
                &Isometry3::identity(),
                robot.arms().get(reach.index)?.root_link,
            )
            .ok()?;
        let up = up_in(&tool.rotation);
        let (f, family) = reach
            .families
            .iter()
            .enumerate()
            .max_by(|(_, a), (_, b)| a.up.dot(&up).total_cmp(&b.up.dot(&up)))?;
        if family.up.dot(&up) < UP_TOLERANCE.cos() {
            return None;
        }
        // A sample's height in the base frame is the mount's plus its own
        // (a torso that only lifts does not turn the mount).
        let wanted = tool.translation.z - mount.translation.z;
        let lo = family
            .samples
            .partition_point(|s| s.height < wanted - Z_TOLERANCE);
        let hi = family
            .samples
            .partition_point(|s| s.height <= wanted + Z_TOLERANCE);
        (lo < hi).then(|| BaseCandidates {
            arm: a,
            family: f,
            samples: (lo..hi).collect(),
            mount,
            tool: *tool,
        })
    }

    /// The base pose of a sample of `candidates` drawn at random: its
    /// heading turns the sample's tool orientation onto the wanted one about
    /// the vertical (the closest such turn), its position brings the tool
    /// there, and the heading is then spread by [`SPREAD_RAD`] (a draw from a
    /// kernel density over the samples). `None` when `candidates` are empty
    /// or not of this map.
    pub fn draw(&self, candidates: &BaseCandidates, rng: &mut Rng) -> Option<BasePose> {
        let n = candidates.samples.len();
        let k = ((rng.uniform(0.0, 1.0) * n as f64) as usize).min(n.checked_sub(1)?);
        let b = self.base_of(candidates, *candidates.samples.get(k)?)?;
        Some(BasePose {
            yaw: b.yaw + rng.normal(SPREAD_RAD),
            ..b
        })
    }

    /// Keeps only the samples of `candidates` whose base position (which
    /// the heading's spread does not move) `keep` accepts: a test made once
    /// per sample instead of once per draw.
    pub fn retain(&self, candidates: &mut BaseCandidates, mut keep: impl FnMut(f64, f64) -> bool) {
        let mut samples = std::mem::take(&mut candidates.samples);
        samples.retain(|&i| {
            self.placement(candidates, i)
                .is_some_and(|(_, _, x, y)| keep(x, y))
        });
        candidates.samples = samples;
    }

    /// The base pose from which sample `index` of the family of
    /// `candidates` puts its tool on the wanted pose (see
    /// [`ReachabilityMap::draw`], before the spread).
    fn base_of(&self, candidates: &BaseCandidates, index: usize) -> Option<BasePose> {
        let (c, s, x, y) = self.placement(candidates, index)?;
        Some(BasePose {
            x,
            y,
            yaw: s.atan2(c),
        })
    }

    /// The cosine and sine of the base heading, and the base position, of
    /// [`ReachabilityMap::base_of`]: the heading is the turn about the
    /// vertical closest to the one that maps the sample's tool orientation
    /// onto the wanted one, the position brings the tool there.
    fn placement(&self, candidates: &BaseCandidates, index: usize) -> Option<(f64, f64, f64, f64)> {
        let sample = self
            .arms
            .get(candidates.arm)?
            .families
            .get(candidates.family)?
            .samples
            .get(index)?;
        let in_base = candidates.mount * sample.tool;
        let turn = (candidates.tool.rotation * in_base.rotation.inverse()).to_rotation_matrix();
        let m = turn.matrix();
        let (s, c) = (m[(1, 0)] - m[(0, 1)], m[(0, 0)] + m[(1, 1)]);
        // Entries of a rotation matrix: no overflow to guard against.
        let r = (s * s + c * c).sqrt();
        // A turn by π about a horizontal axis has no closest turn about the
        // vertical: any heading is as close.
        let (s, c) = if r > 1e-12 {
            (s / r, c / r)
        } else {
            (0.0, 1.0)
        };
        let p = in_base.translation.vector;
        Some((
            c,
            s,
            candidates.tool.translation.x - (c * p.x - s * p.y),
            candidates.tool.translation.y - (s * p.x + c * p.y),
        ))
    }
}

impl ReachabilityMap {
    /// Whether every pose of `poses` (world frame) passes the reach bounds
    /// of the arm of `candidates` (`Chain::may_reach`) with the base at
    /// `base`: a cheap test that rejects a base before any IK.
    pub fn may_reach_all(
        &self,
        robot: &Robot,
        candidates: &BaseCandidates,
        base: BasePose,
        poses: &[Isometry3<f64>],
    ) -> bool {
        let Some(arm) = self
            .arms
            .get(candidates.arm)
            .and_then(|a| robot.arms().get(a.index))
        else {
            return false;
        };
        let b = Isometry3::new(Vector3::new(base.x, base.y, 0.0), Vector3::z() * base.yaw);
        let mount = b * candidates.mount;
        poses.iter().all(|p| arm.chain.may_reach(&mount.inv_mul(p)))
    }
}

/// The samples of one arm of a [`ReachabilityMap`] that reach one tool
/// pose's orientation family and height.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseCandidates {
    arm: usize,
    family: usize,
    /// Indices of the samples, in the family's order.
    samples: Vec<usize>,
    /// The arm's root frame in the base frame.
    mount: Isometry3<f64>,
    /// The tool pose to reach (world frame).
    tool: Isometry3<f64>,
}

impl BaseCandidates {
    /// How many samples there are.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_side_and_top_grasps_are_two_families() {
        let ups = grasp_ups();
        assert_eq!(ups.len(), 2, "{ups:?}");
    }

    #[test]
    fn a_drawn_base_puts_the_pr2_tool_near_the_wanted_pose() {
        let scene = crate::builtin::breakfast().unwrap();
        let robot = scene.statics.robot();
        let map = ReachabilityMap::new(robot);
        assert!(map.samples("right") > 1000, "{}", map.samples("right"));
        assert_eq!(map.samples("nose"), 0);
        // A front grasp at counter height, the object facing +x.
        let tool = Isometry3::translation(1.5, 0.4, 0.85);
        let q = robot.default_configuration();
        let candidates = map.bases_for(robot, "right", &tool, q).unwrap();
        assert!(candidates.len() > 20, "{}", candidates.len());
        let mut rng = Rng::new(3);
        let mut in_bounds = 0;
        for _ in 0..100 {
            let b = map.draw(&candidates, &mut rng).unwrap();
            let d = (b.x - tool.translation.x).hypot(b.y - tool.translation.y);
            assert!(d < 1.2, "{b:?}");
            // From most draws the grasp passes the arm's reach bounds: the
            // spread heading swings some of them out of the arm's reach.
            if map.may_reach_all(robot, &candidates, b, &[tool]) {
                in_bounds += 1;
            }
        }
        assert!(in_bounds >= 70, "{in_bounds} of 100 draws within reach");
        // The same seed draws the same base.
        let draw = |seed| map.draw(&candidates, &mut Rng::new(seed)).unwrap();
        assert_eq!(draw(11), draw(11));
        // Retained samples draw only bases whose position passes the test,
        // whatever the spread heading; none retained, nothing drawn.
        let mut west = candidates.clone();
        map.retain(&mut west, |x, _| x < tool.translation.x);
        assert!(
            !west.is_empty() && west.len() < candidates.len(),
            "{}",
            west.len()
        );
        for seed in 0..50 {
            let b = map.draw(&west, &mut Rng::new(seed)).unwrap();
            assert!(b.x < tool.translation.x, "{b:?}");
        }
        let mut none = candidates.clone();
        map.retain(&mut none, |_, _| false);
        assert!(none.is_empty() && map.draw(&none, &mut rng).is_none());
        // Out of reach in height: no candidates.
        let ceiling = Isometry3::translation(1.5, 0.4, 3.0);
        assert!(map.bases_for(robot, "right", &ceiling, q).is_none());
    }
}
