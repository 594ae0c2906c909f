//! The reasoning rules: where to stand to open the drawer, and with which
//! arm. Each stream draws from the run's seed, so every rollout tries its
//! own base poses and arms first.

use std::sync::Arc;

use prospect_designators::{Designator, Kind, Rules, Solutions};
use prospect_ik::rng::SplitMix64;
use prospect_world::BasePose;

use crate::process_modules::pose_of_base;
use crate::{DrawerRun, Kitchen};

/// Base poses sampled per location designator.
pub const BASE_SAMPLES: usize = 12;
/// How far in front of the handle the base centre stands (metres).
pub const DISTANCE: (f64, f64) = (0.25, 1.0);
/// How far to the side of the handle (metres, either way).
pub const LATERAL: f64 = 0.5;
/// How far the base may turn away from facing the handle (radians).
pub const TURN: f64 = 0.4;

/// The rules of the domain:
///
/// - `(a location (to-open D) [(pose P)])`: a bound pose first (what
///   projection chose), then [`BASE_SAMPLES`] base poses in front of the
///   drawer, facing it;
/// - `(an action (type grasping) (drawer D) [(arm A)])`: the bound arm
///   first, then the others; unbound, the arms from one that depends on the
///   seed.
pub fn rules() -> Rules<DrawerRun> {
    let mut rules = Rules::default();
    rules.register_any(Kind::Location, |d: &Designator, run: &mut DrawerRun| {
        if d.get_symbol("to-open").is_none() {
            return Solutions::empty();
        }
        let unbound = d.clone().without("pose");
        let sampled = base_poses(run.kitchen.clone(), run.seed)
            .map(move |b| unbound.clone().with("pose", pose_of_base(b)));
        match d.get_pose("pose") {
            Some(_) => Solutions::once(d.clone()).chain(Solutions::from_iter(sampled)),
            None => Solutions::from_iter(sampled),
        }
    });
    rules.register(
        Kind::Action,
        "grasping",
        |d: &Designator, run: &mut DrawerRun| {
            let arms = run.kitchen.arms();
            let first = match d.get_symbol("arm") {
                Some(bound) => arms.iter().position(|a| a == bound).unwrap_or(0),
                None => (run.seed % arms.len() as u64) as usize,
            };
            let order: Vec<String> = (0..arms.len())
                .map(|k| arms[(first + k) % arms.len()].clone())
                .collect();
            let d = d.clone().without("arm");
            Solutions::from_iter(
                order
                    .into_iter()
                    .map(move |arm| d.clone().with("arm", arm.as_str())),
            )
        },
    );
    rules
}

/// [`BASE_SAMPLES`] base poses in front of the drawer of `kitchen`, drawn
/// from `seed`: at a distance in [`DISTANCE`] along the pull, up to
/// [`LATERAL`] to either side, facing the handle within [`TURN`].
pub fn base_poses(kitchen: Arc<Kitchen>, seed: u64) -> impl Iterator<Item = BasePose> + 'static {
    let mut rng = SplitMix64::new(seed);
    let handle = kitchen.handle(0).translation.vector;
    let out = kitchen.pull_direction();
    let side = nalgebra::Vector3::new(-out.y, out.x, 0.0);
    (0..BASE_SAMPLES).map(move |_| {
        let at = handle
            + out * rng.uniform(DISTANCE.0, DISTANCE.1)
            + side * rng.uniform(-LATERAL, LATERAL);
        let facing = (handle.y - at.y).atan2(handle.x - at.x);
        BasePose {
            x: at.x,
            y: at.y,
            yaw: facing + rng.uniform(-TURN, TURN),
        }
    })
}
