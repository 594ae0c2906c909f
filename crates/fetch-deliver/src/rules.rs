//! The reasoning rules that ground the plans' designators: the knowledge
//! preconditions of fetching and delivering in the paper
//! (`robot_base_location`, `arm`, `grasp_type`, `gripper_opening`,
//! `reaching_trajectory`, `grasping_force`, `lifting_trajectory`), as lazy
//! streams of groundings. Each retry of a plan asks for the next solution.
//!
//! A designator may carry *suggestions* (`suggested-pose`,
//! `suggested-grasps`): the parameters projection chose. They come first; the
//! rest of the stream follows, so that when a suggestion fails in reality
//! the plan's own failure handling goes on as without projection.

use std::f64::consts::PI;

use prospect_designators::{Designator, Kind, Rules, Solutions, Value};
use prospect_world::BasePose;

use crate::costmap::Ring;
use crate::domain::Agent;
use crate::grasp::{Grasp, PickKeyPoses, PlaceKeyPoses, pick_key_poses, place_key_poses};
use crate::pose::{base_to_desig, from_desig, to_desig};

/// Room between the fingers and the object when the gripper opens (metres).
pub const GRIPPER_CLEARANCE: f64 = 0.02;

/// The widest the gripper of `arm` opens (its description's
/// `[arms.gripper] opening`); 0 for an arm without a gripper.
pub fn max_gripper_opening(robot: &prospect_world::Robot, arm: &str) -> f64 {
    robot
        .arm(arm)
        .and_then(|a| a.description.gripper.as_ref())
        .map_or(0.0, |g| g.opening[1])
}

/// The torso height for a key pose at height `z`: high surfaces need the
/// torso up, low ones less (a linear rule, `z - offset` clamped to the
/// torso's range; `offset` is the description's `[torso] height_offset`).
pub fn torso_height(range: &Option<(f64, f64)>, z: f64, offset: f64) -> f64 {
    match range {
        Some((lo, hi)) => (z - offset).clamp(*lo, *hi),
        None => 0.0,
    }
}

/// The robot's `[torso] height_offset` (0 without a torso: unused then).
fn torso_offset(agent: &Agent) -> f64 {
    let robot = agent.domain.scene.statics.robot();
    robot
        .description()
        .torso
        .as_ref()
        .map_or(0.0, |t| t.height_offset)
}

/// The share of base locations for picking and placing drawn from the
/// arms' reachability map; the others come from the ring around the object
/// or target, facing it. Evenly: the map knows the robot's reach, the ring
/// keeps the robot facing its work, and each finds bases the other misses
/// (docs/decisions/0014-base-locations-from-the-reachability-map-and-the-ring.md).
pub const MAP_SHARE: f64 = 0.5;

/// Samples a costmap may reject before the stream ends.
const COSTMAP_TRIES: usize = 200;

/// Draws from the reachability map before the stream ends: a draw that the
/// arm's reach bounds reject costs microseconds and is not one of the
/// [`COSTMAP_TRIES`].
const MAP_DRAWS: usize = 10 * COSTMAP_TRIES;

/// Where the robot stands to pick an object up: 0.45–0.85 m from it.
pub const PICK_RING: (f64, f64) = (0.45, 0.85);
/// Where it stands to look at a point of a search surface.
pub const SEARCH_RING: (f64, f64) = (0.9, 1.6);
/// Where it stands to place an object.
pub const PLACE_RING: (f64, f64) = (0.45, 0.85);

/// Registers every rule of the domain.
pub fn register(rules: &mut Rules<Agent>) {
    rules.register_any(Kind::Location, location);
    rules.register(Kind::Action, "picking-up", picking_up);
    rules.register(Kind::Action, "placing", placing);
}

/// The pose stored under `key` of `d`, or of the designator stored there.
pub fn pose_of(d: &Designator, key: &str) -> Option<prospect_designators::Pose> {
    match d.get(key)? {
        Value::Pose(p) => Some(*p),
        Value::Designator(inner) => inner.get_pose("pose").copied(),
        _ => None,
    }
}

/// A tool pose that one arm with one grasp must reach (world frame).
#[derive(Debug, Clone)]
struct Reach {
    arm: String,
    grasp: Grasp,
    /// The grasp turn of a round object (0 for others).
    turn: f64,
    /// The pose the base is drawn for (grasp or place).
    tool: nalgebra::Isometry3<f64>,
    /// Every key pose the arm must reach from that base.
    keys: Vec<nalgebra::Isometry3<f64>>,
}

/// Where a stream of base locations draws from: a ring around a point, or
/// for the tool poses of several arms and grasps the arms' reachability map
/// and the ring, the map first for [`MAP_SHARE`] of the draws and the ring
/// first for the others, the second tried when the first finds no free
/// base (the ring alone when the map reaches none of the poses).
enum Region {
    Ring(Ring),
    Reach(Vec<Reach>, Ring),
}

/// The base locations of a [`Region::Reach`]: for each tool pose the map
/// reaches, its candidate samples that stand on free, reachable floor.
type ReachCandidates = Vec<(Reach, crate::reachability::BaseCandidates)>;

fn reach_candidates(agent: &Agent, reaches: &[Reach]) -> ReachCandidates {
    let domain = &agent.domain;
    let robot = domain.scene.statics.robot();
    let offset = torso_offset(agent);
    let mut q = robot.default_configuration().to_vec();
    reaches
        .iter()
        .filter_map(|r| {
            if let Some(slot) = domain.kinematics.torso.and_then(|v| q.get_mut(v)) {
                *slot = torso_height(&domain.torso_range, r.tool.translation.z, offset);
            }
            let mut c = domain.reachability.bases_for(robot, &r.arm, &r.tool, &q)?;
            // Where the robot cannot stand, no draw of a sample can: the
            // heading's spread does not move the base.
            domain.reachability.retain(&mut c, |x, y| {
                domain.floor_plan.is_free(x, y, domain.footprint)
                    && domain.floor_plan.is_reachable(x, y)
            });
            (!c.is_empty()).then(|| (r.clone(), c))
        })
        .collect()
}

/// A base pose drawn from the map for one of `candidates` (at random, each
/// standing on free, reachable floor), from which the arm may reach all the
/// key poses, and which `accept`s; `None` after [`COSTMAP_TRIES`]
/// rejections by `accept` or [`MAP_DRAWS`] draws.
fn draw_from_map<'c>(
    agent: &Agent,
    candidates: &'c [(Reach, crate::reachability::BaseCandidates)],
    rng: &mut crate::random::Rng,
    mut accept: impl FnMut(BasePose) -> bool,
) -> Option<(BasePose, &'c Reach)> {
    let last = candidates.len().checked_sub(1)?;
    let domain = &agent.domain;
    let robot = domain.scene.statics.robot();
    // The candidates stand on free floor (`reach_candidates`). Drawing and
    // the reach bounds' test take microseconds; only the draws that reach
    // `accept` (a collision test of the parked robot) count as tries.
    let mut tries = 0;
    for _ in 0..MAP_DRAWS {
        let k = ((rng.uniform(0.0, 1.0) * candidates.len() as f64) as usize).min(last);
        let (reach, c) = candidates.get(k)?;
        let Some(b) = domain.reachability.draw(c, rng) else {
            continue;
        };
        if !domain.reachability.may_reach_all(robot, c, b, &reach.keys) {
            continue;
        }
        if accept(b) {
            return Some((b, reach));
        }
        tries += 1;
        if tries == COSTMAP_TRIES {
            break;
        }
    }
    None
}

fn base_stream(d: &Designator, region: Region, count: u32, seed: u64) -> Solutions<Agent> {
    let d = d.clone();
    let mut left = count;
    // The stream is a function of the belief when it began and of its own
    // seed: every sample is drawn from its own random stream and checked
    // against the parked robot of that belief, whatever the plan did in
    // between (a relocation loop's attempts do not change the objects; the
    // robot parks before it drives). The collision buffers and the parked
    // robot's world live as long as the stream; nothing shared is cloned per
    // sample: the rollouts on every core share the domain and the static
    // world, and each clone of theirs bounces a reference count between the
    // cores.
    let mut rng = crate::random::Rng::new(seed);
    let mut scratch = None;
    let mut parked = None;
    let mut candidates: Option<ReachCandidates> = None;
    Solutions::from_fn(move |agent: &mut Agent| {
        if left == 0 {
            return None;
        }
        left -= 1;
        let scratch = scratch.get_or_insert_with(|| agent.domain.scene.statics.scratch());
        let mut footprint =
            ParkedFootprint::new(&mut parked, agent, scratch, d.get_number("torso-height"));
        let (plan, radius) = (&agent.domain.floor_plan, agent.domain.footprint);
        let (ring, reaches) = match &region {
            Region::Ring(ring) => (ring, None),
            Region::Reach(reaches, ring) => (ring, Some(reaches)),
        };
        let candidates = match reaches {
            Some(reaches) => {
                &candidates.get_or_insert_with(|| reach_candidates(agent, reaches))[..]
            }
            None => &[],
        };
        // The map first for MAP_SHARE of the draws, the ring first for the
        // others; when the first finds no free base, the other is tried.
        let map_first = !candidates.is_empty() && rng.uniform(0.0, 1.0) < MAP_SHARE;
        let from_map = |rng: &mut crate::random::Rng, footprint: &mut ParkedFootprint<'_>| {
            let (b, reach) = draw_from_map(agent, candidates, rng, |b| footprint.is_free(b))?;
            let with = Value::List(vec![
                Value::symbol(&reach.arm),
                Value::symbol(reach.grasp.as_str()),
                Value::Number(reach.turn),
            ]);
            Some(
                d.clone()
                    .with("pose", base_to_desig(b))
                    .with("reaching-with", with),
            )
        };
        let from_ring = |rng: &mut crate::random::Rng, footprint: &mut ParkedFootprint<'_>| {
            let b =
                ring.sample_where(plan, radius, rng, COSTMAP_TRIES, |b| footprint.is_free(b))?;
            Some(d.clone().with("pose", base_to_desig(b)))
        };
        if map_first {
            from_map(&mut rng, &mut footprint).or_else(|| from_ring(&mut rng, &mut footprint))
        } else {
            // Without candidates the map draws nothing (and no random number).
            from_ring(&mut rng, &mut footprint).or_else(|| from_map(&mut rng, &mut footprint))
        }
    })
}

/// The robot of the belief with its arms parked, as it drives: a costmap
/// offers only base poses where these shapes touch neither the environment
/// nor an object (the robot's footprint in the map, made exact). The
/// parked robot is the belief's when the stream began, with the torso at
/// the location's `torso-height` (where navigating moves it before it
/// drives), else where the belief has it now.
struct ParkedFootprint<'s> {
    world: Option<&'s mut prospect_world::World>,
    scratch: &'s mut prospect_world::CollisionScratch,
}

impl<'s> ParkedFootprint<'s> {
    /// The belief of `agent` with the arms parked, in `world`: a fork of
    /// the belief made on the first call, kept for the later ones (`None`
    /// inside when the parked state could not be set), its torso moved to
    /// `torso`, or to the belief's.
    fn new(
        world: &'s mut Option<Option<prospect_world::World>>,
        agent: &Agent,
        scratch: &'s mut prospect_world::CollisionScratch,
        torso: Option<f64>,
    ) -> Self {
        let mut world = world
            .get_or_insert_with(|| {
                let belief = agent.pm.belief();
                let mut world = belief.fork();
                let mut state = belief.state().clone();
                agent.domain.kinematics.park(&mut state);
                world.set_state(state).ok().map(|()| world)
            })
            .as_mut();
        let domain = &agent.domain;
        let torso = domain.kinematics.torso.and_then(|v| {
            let name = domain
                .scene
                .statics
                .robot()
                .model()
                .tree()
                .variables()
                .get(v)?;
            let now = *agent.pm.belief().state().q.get(v)?;
            Some((v, &name.name, torso.unwrap_or(now)))
        });
        if let (Some(w), Some((v, name, value))) = (world.as_deref_mut(), torso)
            && w.state().q.get(v) != Some(&value)
            && w.set_joint(name, value).is_err()
        {
            world = None;
        }
        ParkedFootprint { world, scratch }
    }

    /// Whether the parked robot at `b` is free; `true` when it cannot tell
    /// (navigation checks again at the goal).
    fn is_free(&mut self, b: BasePose) -> bool {
        let Some(world) = &mut self.world else {
            return true;
        };
        if world.set_base(b.x, b.y, b.yaw).is_err() {
            return false;
        }
        let query = prospect_world::CollisionQuery {
            self_collision: false,
            objects_environment: false,
            ..prospect_world::CollisionQuery::default()
        }
        .first_only();
        world.check(self.scratch, &query).is_ok_and(|hit| !hit)
    }
}

/// Whether the robot drives (its description has a `[base]`).
fn has_mobile_base(agent: &Agent) -> bool {
    agent
        .domain
        .scene
        .statics
        .robot()
        .description()
        .base
        .is_some()
}

/// Location designators (for a robot without a mobile base, every
/// `reachable-for` and `visible-for` location is where it stands):
/// - `(a location (pose P))`: P itself;
/// - `(suggested-pose P)`: P first, then the rest of the description's stream;
/// - `(reachable-for robot) (object O)`: base poses from which O may be reached;
/// - `(reachable-for robot) (target-pose P)`: base poses to place at P;
/// - `(visible-for robot) (point P)`: base poses from which P may be seen;
/// - `(on S) (target-pose P)`: P, then poses near P on surface S;
/// - `(on S)`: points on support surface S (where to search).
///
/// A pick or place location of a robot with a torso also carries
/// `torso-height`: the torso's height for the object's or target's height
/// ([`torso_height`]), at which navigating drives there and the stream
/// checks the parked robot.
pub fn location(d: &Designator, agent: &mut Agent) -> Solutions<Agent> {
    if (d.has("reachable-for") || d.has("visible-for")) && !has_mobile_base(agent) {
        // A robot without a mobile base has one base location: where it
        // stands. Fetching and delivering then retry other arms and grasps.
        let here = agent.pm.belief().state().base;
        return Solutions::once(
            d.clone()
                .without("suggested-pose")
                .with("pose", base_to_desig(here)),
        );
    }
    // The robot drives to pick or place with its torso at the height for
    // the object or target, so that where it stands, what it sees and how
    // its arms reach do not depend on what it did before.
    if d.has("reachable-for")
        && !d.has("torso-height")
        && agent.domain.torso_range.is_some()
        && let Some(p) = pose_of(d, "target-pose").or_else(|| pose_of(d, "object"))
    {
        let h = torso_height(
            &agent.domain.torso_range,
            p.position[2],
            torso_offset(agent),
        );
        return location(&d.clone().with("torso-height", h), agent);
    }
    if let Some(suggested) = d.get_pose("suggested-pose").copied() {
        let rest = d.clone().without("suggested-pose");
        let first = rest.clone().with("pose", suggested);
        return Solutions::once(first).chain(location(&rest, agent));
    }
    if d.has("pose") && !d.has("reachable-for") && !d.has("visible-for") {
        return Solutions::once(d.clone());
    }
    let retries = agent.domain.retries.clone();
    if d.has("reachable-for") {
        // Placing first: its location names the held object too.
        let (p, radii, reaches, count) = if let Some(p) = pose_of(d, "target-pose") {
            let reaches = held_reaches(d, agent, &p);
            (p, PLACE_RING, reaches, retries.place_locations)
        } else if let Some(p) = pose_of(d, "object") {
            // A round object's map bases are drawn for its grasps as they
            // are and turned by a turn of the stream's own, so that the
            // rollouts reach it from every side (decision 0018).
            let turns = match scene_object(agent, d) {
                Some(o) if o.round => vec![0.0, agent.rng.uniform(-PI, PI)],
                _ => vec![0.0],
            };
            let reaches = pick_reaches(d, agent, &p, &turns);
            (p, PICK_RING, reaches, retries.base_locations)
        } else {
            return Solutions::empty();
        };
        let ring = ring_around(p.position, radii);
        let region = match reaches {
            Some(reaches) => Region::Reach(reaches, ring),
            None => Region::Ring(ring),
        };
        let seed = agent.rng.next_u64();
        return base_stream(d, region, count + 1, seed);
    }
    if d.has("visible-for") {
        if let Some(p) = pose_of(d, "point") {
            let seed = agent.rng.next_u64();
            return base_stream(
                d,
                Region::Ring(ring_around(p.position, SEARCH_RING)),
                3,
                seed,
            );
        }
        return Solutions::empty();
    }
    if let Some(surface) = d.get_symbol("on").map(str::to_owned) {
        if let Some(target) = d.get_pose("target-pose").copied() {
            return near_target(d, target, retries.target_locations);
        }
        return surface_points(d, surface, retries.search_poses + 1);
    }
    Solutions::empty()
}

/// A ring of `(lo, hi)` metres around `point`, facing it.
fn ring_around(point: [f64; 3], (lo, hi): (f64, f64)) -> Ring {
    Ring {
        center: [point[0], point[1]],
        min_radius: lo,
        max_radius: hi,
        yaw_sigma: 0.15,
    }
}

/// The grasp tool poses of picking up the object of location `d` (at
/// `pose`), for every arm and every grasp of the object, at each grasp
/// turn of `turns`; `None` when the scene does not know the object.
fn pick_reaches(
    d: &Designator,
    agent: &Agent,
    pose: &prospect_designators::Pose,
    turns: &[f64],
) -> Option<Vec<Reach>> {
    let object = scene_object(agent, d)?;
    let at = from_desig(pose);
    // `(for-grasps [[arm grasp] ...])`: only those, when the object has any.
    let wanted = arm_grasp_pairs(d, "for-grasps");
    let combos = || {
        agent
            .domain
            .kinematics
            .arms
            .iter()
            .flat_map(|a| object.grasps.iter().map(move |&g| (a.name.as_str(), g)))
    };
    let is_wanted =
        |(a, g): &(&str, Grasp)| wanted.iter().any(|(wa, wg)| wa == a && wg == g.as_str());
    let only_wanted = combos().any(|c| is_wanted(&c));
    Some(
        combos()
            .filter(|c| !only_wanted || is_wanted(c))
            .flat_map(|c| turns.iter().map(move |&t| (c, t)))
            .map(|((arm, grasp), turn)| {
                let k = pick_poses(object, &at, grasp, turn);
                Reach {
                    arm: arm.to_owned(),
                    grasp,
                    turn,
                    tool: k.grasp,
                    keys: vec![k.pre_grasp, k.grasp, k.lift],
                }
            })
            .collect(),
    )
}

/// The tool pose of placing the object of location `d`, held with its arm
/// and grasp, at `target`; `None` when `d` names no held object the scene
/// knows.
fn held_reaches(
    d: &Designator,
    agent: &Agent,
    target: &prospect_designators::Pose,
) -> Option<Vec<Reach>> {
    let held = d.get_designator("object")?;
    let object = scene_object(agent, d)?;
    let arm = held.get_symbol("arm")?.to_owned();
    let grasp = held.get_symbol("grasp")?.parse::<Grasp>().ok()?;
    let turn = held.get_number("grasp-turn").unwrap_or(0.0);
    let k = place_poses(object, &from_desig(target), grasp, turn);
    // The retreat is left out: when it fails, placing goes back up instead.
    Some(vec![Reach {
        arm,
        grasp,
        turn,
        tool: k.place,
        keys: vec![k.pre_place, k.place],
    }])
}

/// The requested target first, then poses within 4 cm and 0.2 rad of it.
fn near_target(d: &Designator, target: prospect_designators::Pose, count: u32) -> Solutions<Agent> {
    let first = d.clone().with("pose", target);
    let d = d.clone();
    let mut left = count;
    Solutions::once(first).chain(Solutions::from_fn(move |agent: &mut Agent| {
        if left == 0 {
            return None;
        }
        left -= 1;
        let t = from_desig(&target);
        let (dx, dy, dyaw) = (
            agent.rng.uniform(-0.04, 0.04),
            agent.rng.uniform(-0.04, 0.04),
            agent.rng.uniform(-0.2, 0.2),
        );
        let moved = nalgebra::Isometry3::new(
            nalgebra::Vector3::new(dx, dy, 0.0),
            nalgebra::Vector3::z() * dyaw,
        );
        let iso = nalgebra::Translation3::from(t.translation.vector)
            * moved
            * nalgebra::Isometry3::from_parts(nalgebra::Translation3::identity(), t.rotation);
        Some(d.clone().with("pose", to_desig(&iso)))
    }))
}

/// Uniform points on a support surface, a little above it.
fn surface_points(d: &Designator, surface: String, count: u32) -> Solutions<Agent> {
    let d = d.clone();
    let mut left = count;
    Solutions::from_fn(move |agent: &mut Agent| {
        if left == 0 {
            return None;
        }
        left -= 1;
        let region = agent.pm.belief().surface_region(&surface).ok()?.clone();
        let u = agent
            .rng
            .uniform(-region.half_extents[0], region.half_extents[0]);
        let v = agent
            .rng
            .uniform(-region.half_extents[1], region.half_extents[1]);
        let [x, y, z] = region.point(u, v);
        Some(d.clone().with(
            "pose",
            prospect_designators::Pose::from_position([x, y, z + 0.05]),
        ))
    })
}

/// The `[[arm grasp] ...]` pairs stored under `key` of `d` (none when the
/// key is absent or holds something else).
fn arm_grasp_pairs(d: &Designator, key: &str) -> Vec<(String, String)> {
    d.get(key)
        .and_then(Value::as_list)
        .unwrap_or_default()
        .iter()
        .filter_map(|pair| match pair.as_list()? {
            [a, g] => Some((a.as_symbol()?.to_owned(), g.as_symbol()?.to_owned())),
            _ => None,
        })
        .collect()
}

/// The object a description names, as the scene knows it.
fn scene_object<'a>(agent: &'a Agent, d: &Designator) -> Option<&'a crate::scene::SceneObject> {
    let name = d
        .get_designator("object")
        .and_then(|o| o.get_symbol("name"))?;
    agent.domain.scene.objects.iter().find(|o| o.name == name)
}

/// Grasping force per object type (newtons): light objects, light grip.
fn grasping_force(object_type: &str) -> f64 {
    match object_type {
        "milk" | "breakfast_cereal" => 50.0,
        "spoon" => 20.0,
        _ => 30.0,
    }
}

fn poses(list: &[nalgebra::Isometry3<f64>]) -> Value {
    Value::List(list.iter().map(|p| Value::Pose(to_desig(p))).collect())
}

/// The key poses with which `picking-up` grounds a pick of `object` at
/// `pose` (world frame) with `grasp` at grasp turn `turn`: grasps are taken
/// relative to the object's grasp frame
/// ([`SceneObject::turned_reference`](crate::scene::SceneObject::turned_reference)).
pub fn pick_poses(
    object: &crate::scene::SceneObject,
    pose: &nalgebra::Isometry3<f64>,
    grasp: Grasp,
    turn: f64,
) -> PickKeyPoses {
    pick_key_poses(
        &(pose * object.turned_reference(grasp, turn)),
        grasp,
        object.half_height,
    )
}

/// How far above its target pose `placing` lets an object go (metres).
pub const RELEASE_HEIGHT: f64 = 0.005;

/// The key poses with which `placing` grounds placing `object`, held with
/// `grasp` at grasp turn `turn`, at `target` (world frame): it lets go
/// [`RELEASE_HEIGHT`] above the target, holding the object as it was
/// grasped (relative to its grasp frame).
pub fn place_poses(
    object: &crate::scene::SceneObject,
    target: &nalgebra::Isometry3<f64>,
    grasp: Grasp,
    turn: f64,
) -> PlaceKeyPoses {
    let t = nalgebra::Translation3::new(0.0, 0.0, RELEASE_HEIGHT)
        * target
        * object.turned_reference(grasp, turn);
    place_key_poses(&t, grasp, object.half_height)
}

/// `picking-up`: every arm with every grasp the object's shape allows, in
/// random order (suggestions first), each with its gripper opening,
/// grasping force, grasp turn (`grasp-turn`: a round object's, from the
/// base location's `reaching-with`, else the chosen rollout's
/// `suggested-turn` for its arm and grasp, else none) and key poses
/// (reaching: pre-grasp and grasp; lifting).
pub fn picking_up(d: &Designator, agent: &mut Agent) -> Solutions<Agent> {
    let Some(object) = scene_object(agent, d).cloned() else {
        return Solutions::empty();
    };
    let Some(pose) = d
        .get_designator("object")
        .and_then(|o| o.get_pose("pose"))
        .copied()
    else {
        return Solutions::empty();
    };
    let arms: Vec<String> = agent
        .domain
        .kinematics
        .arms
        .iter()
        .map(|a| a.name.clone())
        .collect();
    let mut combos: Vec<(String, Grasp)> = arms
        .iter()
        .flat_map(|a| object.grasps.iter().map(move |g| (a.clone(), *g)))
        .collect();
    agent.rng.shuffle(&mut combos);
    // The arm and grasp the base location was drawn for come first:
    // `(reaching-with [arm grasp turn])`.
    let reaching = d.get("reaching-with").and_then(Value::as_list);
    let reaching_turn = reaching.and_then(|l| l.get(2)?.as_number());
    let reaching = reaching.and_then(|l| Some([l.first()?.as_symbol()?, l.get(1)?.as_symbol()?]));
    if let Some([a, g]) = reaching
        && let Some(k) = combos
            .iter()
            .position(|(ca, cg)| ca == a && cg.as_str() == g)
    {
        let first = combos.remove(k);
        combos.insert(0, first);
    }
    // Suggestions first, in their order: `(suggested-grasps [[arm grasp] ...])`.
    let suggested = arm_grasp_pairs(d, "suggested-grasps");
    if !suggested.is_empty() {
        // Only the suggestions, in their order (fetching drops them when
        // they keep failing at other base locations). A robot without a
        // mobile base has no other base location: the rest follow.
        let mut first: Vec<(String, Grasp)> = suggested
            .iter()
            .filter_map(|(sa, sg)| {
                combos
                    .iter()
                    .find(|(a, g)| a == sa && g.as_str() == sg)
                    .cloned()
            })
            .collect();
        if !has_mobile_base(agent) {
            first.extend(
                combos
                    .into_iter()
                    .filter(|c| !first.contains(c))
                    .collect::<Vec<_>>(),
            );
        }
        combos = first;
    }
    let given_arm = d.get_symbol("arm").map(str::to_owned);
    let given_grasp = d.get_symbol("grasp").map(str::to_owned);
    combos.retain(|(a, g)| {
        given_arm.as_ref().is_none_or(|x| x == a)
            && given_grasp.as_ref().is_none_or(|x| x == g.as_str())
    });
    let object_pose = from_desig(&pose);
    let turns: Vec<f64> = if object.round {
        // A round object's grasp turn: the one given (a regrasp), the one
        // the base location was drawn for, the chosen rollout's (for its
        // arm and grasp, at its base), or none.
        let given = d.get_number("grasp-turn");
        let first_suggested = suggested.first();
        let suggested_turn = d.get_number("suggested-turn");
        combos
            .iter()
            .map(|(a, g)| {
                let is = |[sa, sg]: [&str; 2]| sa == a && sg == g.as_str();
                given
                    .or_else(|| reaching_turn.filter(|_| reaching.is_some_and(is)))
                    .or_else(|| {
                        suggested_turn.filter(|_| {
                            first_suggested.is_some_and(|(sa, sg)| is([sa.as_str(), sg.as_str()]))
                        })
                    })
                    .unwrap_or(0.0)
            })
            .collect()
    } else {
        vec![0.0; combos.len()]
    };
    let size = object.grasp_size();
    let base = d
        .clone()
        .without("suggested-grasps")
        .without("suggested-turn");
    let force = grasping_force(&object.object_type);
    let torso = agent.domain.torso_range;
    let offset = torso_offset(agent);
    let robot = agent.domain.scene.statics.robot();
    let openings: Vec<f64> = combos
        .iter()
        .map(|(arm, _)| max_gripper_opening(robot, arm))
        .collect();
    Solutions::from_iter(combos.into_iter().zip(openings).zip(turns).map(
        move |(((arm, grasp), max_opening), turn)| {
            let k = pick_poses(&object, &object_pose, grasp, turn);
            base.clone()
                .with("arm", arm.as_str())
                .with("grasp", grasp.as_str())
                .with("grasp-turn", turn)
                .with(
                    "gripper-opening",
                    grasp.gripper_opening(size, GRIPPER_CLEARANCE, max_opening),
                )
                .with(
                    "torso-height",
                    torso_height(&torso, k.grasp.translation.z, offset),
                )
                .with("grasping-force", force)
                .with("reach-poses", poses(&[k.pre_grasp, k.grasp]))
                .with("lift-poses", poses(&[k.lift]))
        },
    ))
}

/// `placing`: the key poses for the arm and grasp the object is held with
/// (reaching: above and at the target; retreating after release).
pub fn placing(d: &Designator, agent: &mut Agent) -> Solutions<Agent> {
    let Some(object) = scene_object(agent, d).cloned() else {
        return Solutions::empty();
    };
    let held = d.get_designator("object");
    let Some(grasp) = held
        .and_then(|o| o.get_symbol("grasp"))
        .and_then(|g| g.parse::<Grasp>().ok())
    else {
        return Solutions::empty();
    };
    let Some(arm) = held.and_then(|o| o.get_symbol("arm")).map(str::to_owned) else {
        return Solutions::empty();
    };
    let Some(target) = pose_of(d, "target") else {
        return Solutions::empty();
    };
    let turn = held.and_then(|o| o.get_number("grasp-turn")).unwrap_or(0.0);
    let k = place_poses(&object, &from_desig(&target), grasp, turn);
    let torso = agent.domain.torso_range;
    let offset = torso_offset(agent);
    Solutions::once(
        d.clone()
            .with(
                "torso-height",
                torso_height(&torso, k.place.translation.z, offset),
            )
            .with("arm", arm.as_str())
            .with("grasp", grasp.as_str())
            .with("grasp-turn", turn)
            .with("reach-poses", poses(&[k.pre_place, k.place]))
            .with("retreat-poses", poses(&[k.retreat])),
    )
}

/// The base pose a grounded location designator stands for.
pub fn base_pose(d: &Designator) -> Option<BasePose> {
    d.get_pose("pose").map(crate::pose::base_of)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gripper_opens_as_wide_as_its_description_says() {
        let scene = crate::builtin::breakfast().unwrap();
        let robot = scene.statics.robot();
        assert_eq!(max_gripper_opening(robot, "right"), 0.09);
        assert_eq!(max_gripper_opening(robot, "left"), 0.09);
        assert_eq!(max_gripper_opening(robot, "third"), 0.0);
        // The opening asked for a 6 cm side is capped by the gripper's.
        let narrow = Grasp::Left.gripper_opening([0.06, 0.095, 0.2], GRIPPER_CLEARANCE, 0.07);
        assert!((narrow - 0.07).abs() < 1e-12);
    }
}
