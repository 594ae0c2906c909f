//! Putting down: after a delivery failed for good, the robot frees its hand
//! so that the transports after it are not hampered by the object it still
//! holds. It places the object where it was found, else on the nearest spot
//! of a support surface of the scene, with the delivering plan's own
//! reasoning and recovery, else from where it stands. The transport still
//! counts as failed.

use prospect_designators::{Designator, Pose};
use prospect_plan_core::{Ctx, Failure, FailureClass, PlanResult};

use super::missing;
use crate::domain::Agent;
use crate::pose::{from_desig, to_desig};

/// How far inside a surface's edges a put-down spot lies, beyond the
/// object's own half width (metres): the gripper needs the room.
const EDGE_CLEARANCE_M: f64 = 0.03;

/// At most this many surfaces are tried after the place the object was
/// found, nearest first.
const SURFACES_TRIED: usize = 3;

/// Putting down `(object O) (found-at P)`: O is the held object's
/// designator (with its arm and grasp), P where it was found. The spots are
/// P, then the spot nearest the robot on each support surface of the
/// scene's transports (the nearest surfaces first), each with the object
/// unturned and turned by quarter turns. Each is tried as a delivering
/// target (driving to base locations around it), then, if none worked, by
/// placing from where the robot stands;
/// fails with `object-undeliverable` ("could not put the object down") when
/// none worked.
pub(super) async fn putting_down(ctx: Ctx<Agent>, d: Designator) -> PlanResult {
    let object = d
        .get_designator("object")
        .ok_or_else(|| missing("object", &d))?
        .clone();
    let found = d.get_pose("found-at").copied();
    let spots: Vec<(String, Pose)> = ctx
        .with(|a| put_down_spots(a, &object, found))
        .into_iter()
        .flat_map(turned)
        .collect();
    let mut last = None;
    // From base locations around each spot, as delivering reasons.
    for (surface, pose) in &spots {
        let target = Designator::location()
            .with("on", surface.as_str())
            .with("target-pose", *pose);
        let deliver = Designator::action("delivering")
            .with("object", object.clone())
            .with("target", target);
        match ctx.perform(deliver).await {
            Ok(_) => return Ok(None),
            Err(f) if f.is_recoverable() => last = Some(f),
            Err(f) => return Err(f),
        }
    }
    // Then from where the robot stands, without driving: a robot whose
    // parked arm collides with what it holds cannot drive anywhere with it.
    for (_, pose) in &spots {
        let place = Designator::action("placing")
            .with("object", object.clone())
            .with("target", Designator::location().with("pose", *pose));
        match ctx.perform(place).await {
            Ok(_) => return Ok(None),
            Err(f) if f.is_recoverable() => last = Some(f),
            Err(f) => return Err(f),
        }
    }
    let failure = Failure::new(
        FailureClass::ObjectUndeliverable,
        "could not put the object down",
    );
    Err(match last {
        Some(cause) => cause.escalate(
            FailureClass::ObjectUndeliverable,
            "could not put the object down",
        ),
        None => failure,
    })
}

/// `spot` with the object turned about the vertical by a quarter turn at a
/// time (unturned first): the hand holds the object from one side, and a
/// turned object lets the robot place it from another side of the spot.
fn turned((surface, pose): (String, Pose)) -> impl Iterator<Item = (String, Pose)> {
    let iso = from_desig(&pose);
    (0..4).map(move |k| {
        let turn = nalgebra::UnitQuaternion::from_axis_angle(
            &nalgebra::Vector3::z_axis(),
            f64::from(k) * std::f64::consts::FRAC_PI_2,
        );
        let turned = nalgebra::Isometry3::from_parts(iso.translation, turn * iso.rotation);
        (surface.clone(), to_desig(&turned))
    })
}

/// Where to put `object` down, in order: where it was found (on the surface
/// that holds that spot), then the spot nearest the robot's base on each of
/// the scene's support surfaces, nearest first; each with the surface's
/// name.
fn put_down_spots(agent: &Agent, object: &Designator, found: Option<Pose>) -> Vec<(String, Pose)> {
    let Some(scene_object) = object
        .get_symbol("name")
        .and_then(|n| agent.domain.scene.objects.iter().find(|o| o.name == n))
    else {
        return Vec::new();
    };
    let belief = agent.pm.belief();
    let mut names: Vec<&str> = Vec::new();
    for t in &agent.domain.scene.transports {
        for s in [t.search_surface.as_str(), t.target_surface.as_str()] {
            if !names.contains(&s) {
                names.push(s);
            }
        }
    }
    let surfaces: Vec<_> = names
        .iter()
        .filter_map(|n| belief.surface_region(n).ok())
        .collect();
    let upright = found.map(|p| from_desig(&p).rotation).unwrap_or_default();
    let mut spots = Vec::new();
    if let Some(p) = found {
        let iso = from_desig(&p);
        let (x, y) = (iso.translation.x, iso.translation.y);
        if let Some(s) = surfaces.iter().find(|s| s.contains(x, y, 0.0)) {
            spots.push((s.name.clone(), p));
        }
    }
    let base = belief.state().base;
    let margin = 0.5 * scene_object.size[0].max(scene_object.size[1]) + EDGE_CLEARANCE_M;
    let mut nearest: Vec<(f64, String, Pose)> = surfaces
        .iter()
        .filter(|s| s.half_extents[0] > margin && s.half_extents[1] > margin)
        .map(|s| {
            let [u, v] = s.local(base.x, base.y);
            let u = u.clamp(-(s.half_extents[0] - margin), s.half_extents[0] - margin);
            let v = v.clamp(-(s.half_extents[1] - margin), s.half_extents[1] - margin);
            let [x, y, z] = s.point(u, v);
            let iso = nalgebra::Isometry3::from_parts(
                nalgebra::Translation3::new(x, y, z + scene_object.half_height),
                upright,
            );
            (
                (x - base.x).hypot(y - base.y),
                s.name.clone(),
                to_desig(&iso),
            )
        })
        .collect();
    nearest.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
    spots.extend(
        nearest
            .into_iter()
            .take(SURFACES_TRIED)
            .map(|(_, name, pose)| (name, pose)),
    );
    spots
}
