//! `prospect robot check FILE`: loads a robot description and the URDF it
//! names and reports what plans will use (docs/adding-a-robot.md): the base,
//! the torso, each arm's chain, tool frame, joint limits, park and carry
//! poses, the gripper, the hand that derived grasps are for, the camera, the
//! collision shapes per link, and the self-collision pairs that are checked
//! and those in collision in the park pose and in each carry pose. A
//! description that loads but has problems (a park or carry value outside its
//! joint's limits, links in collision in the park or a carry pose) is
//! reported, then refused like any bad input (exit 2).

use std::path::Path;
use std::sync::Arc;

use anyhow::{Result, bail};
use nalgebra::Isometry3;
use prospect_world::loader::load_robot;
use prospect_world::{CollisionQuery, Environment, Robot, StaticWorld, World};
use serde::Serialize;

use crate::args::RobotCheckArgs;
use crate::output::{Table, f, print_json};

/// What `robot check` found.
#[derive(Debug, Serialize)]
struct Report {
    name: String,
    description: String,
    urdf: String,
    links: usize,
    links_with_shapes: usize,
    joint_variables: usize,
    /// `None`: a fixed base.
    base: Option<BaseReport>,
    torso: Option<JointReport>,
    arms: Vec<ArmReport>,
    camera: Option<CameraReport>,
    shapes: Vec<LinkShapes>,
    /// Pairs of links checked for self-collision (all pairs minus the allowed ones).
    self_collision_pairs: usize,
    /// Pairs of links in collision in the park pose (the default configuration).
    park_collisions: Vec<[String; 2]>,
    /// What grasps are derived for (`prospect_fetch_deliver::grasping`).
    hand: Option<HandReport>,
    problems: Vec<String>,
}

#[derive(Debug, Serialize)]
struct HandReport {
    /// The narrowest of the grippers' widest openings.
    max_opening_m: f64,
    /// How far the gripper links reach below the tool frame.
    reach_below_m: f64,
}

#[derive(Debug, Serialize)]
struct BaseReport {
    link: String,
    footprint_radius: f64,
}

#[derive(Debug, Serialize)]
struct JointReport {
    name: String,
    kind: String,
    lower: Option<f64>,
    upper: Option<f64>,
    /// The value in the park pose (the default configuration).
    park: f64,
    /// The value in the arm's carry pose, if it has one.
    carry: Option<f64>,
}

#[derive(Debug, Serialize)]
struct ArmReport {
    name: String,
    root: String,
    tool_frame: String,
    joints: Vec<JointReport>,
    /// An upper bound of the distance from the first joint to the tool frame.
    max_reach_m: f64,
    /// The tool frame in the chain root's frame in the park pose.
    tool_in_root: PoseReport,
    gripper: Option<GripperReport>,
}

#[derive(Debug, Serialize)]
struct GripperReport {
    joints: Vec<String>,
    opening_m: [f64; 2],
    links: Vec<String>,
}

#[derive(Debug, Serialize)]
struct CameraReport {
    frame: String,
    horizontal_fov_deg: f64,
    vertical_fov_deg: f64,
    range_m: [f64; 2],
    pan_joint: Option<String>,
    tilt_joint: Option<String>,
    /// The optical frame in the robot's root frame in the park pose.
    pose: PoseReport,
}

#[derive(Debug, Serialize)]
struct PoseReport {
    xyz: [f64; 3],
    rpy: [f64; 3],
}

#[derive(Debug, Serialize)]
struct LinkShapes {
    link: String,
    shapes: Vec<String>,
}

fn pose_report(p: &Isometry3<f64>) -> PoseReport {
    let t = p.translation.vector;
    let (r, pi, y) = p.rotation.euler_angles();
    PoseReport {
        xyz: [t.x, t.y, t.z],
        rpy: [r, pi, y],
    }
}

/// Runs `prospect robot check`.
pub fn robot_check(a: RobotCheckArgs) -> Result<()> {
    if a.file.is_dir() {
        bail!(
            "{}: is a directory, not a robot description file",
            a.file.display()
        );
    }
    let statics = Arc::new(StaticWorld::new(
        load_robot(&a.file)?,
        Environment::empty(),
        Vec::new(),
    )?);
    let report = check(&statics, &a.file)?;
    if a.json {
        print_json(&serde_json::to_value(&report)?)?;
    } else {
        print_report(&report);
    }
    if !report.problems.is_empty() {
        bail!(
            "{}: {} problem(s): {}",
            a.file.display(),
            report.problems.len(),
            report.problems.join("; ")
        );
    }
    Ok(())
}

fn joint_report(robot: &Robot, name: &str, q: &[f64]) -> Result<JointReport> {
    let v = robot.variable(name)?;
    let var = &robot.model().tree().variables()[v];
    Ok(JointReport {
        name: name.to_string(),
        kind: format!("{:?}", var.kind).to_lowercase(),
        lower: var.limits.map(|l| l.lower),
        upper: var.limits.map(|l| l.upper),
        park: q[v],
        carry: None,
    })
}

fn check(statics: &Arc<StaticWorld>, file: &Path) -> Result<Report> {
    let robot = statics.robot();
    let desc = robot.description();
    let model = robot.model();
    let q = robot.default_configuration();
    let mut problems = Vec::new();
    let mut arms = Vec::new();
    for arm in robot.arms() {
        let d = &arm.description;
        let mut joints = Vec::new();
        for (k, j) in d.joints.iter().enumerate() {
            let mut r = joint_report(robot, j, q)?;
            r.carry = d.carry.get(k).copied();
            let poses = [("park", Some(r.park)), ("carry", r.carry)];
            for (what, value) in poses {
                if let (Some(lo), Some(hi), Some(v)) = (r.lower, r.upper, value)
                    && !(lo..=hi).contains(&v)
                {
                    problems.push(format!(
                        "arm \"{}\": {what} value {v} of {} is outside [{lo}, {hi}]",
                        d.name, r.name
                    ));
                }
            }
            joints.push(r);
        }
        let arm_q: Vec<f64> = arm.chain.tree_variables().iter().map(|&v| q[v]).collect();
        arms.push(ArmReport {
            name: d.name.clone(),
            root: d.root.clone(),
            tool_frame: d.tool_frame.clone(),
            joints,
            max_reach_m: arm.chain.max_reach(),
            tool_in_root: pose_report(&arm.chain.fk(&arm_q)),
            gripper: d.gripper.as_ref().map(|g| GripperReport {
                joints: g.joints.clone(),
                opening_m: g.opening,
                links: g.links.clone(),
            }),
        });
    }
    let world = World::new(statics.clone());
    let camera = match robot.camera() {
        Some(c) => Some(CameraReport {
            frame: c.description.frame.clone(),
            horizontal_fov_deg: c.description.horizontal_fov_deg,
            vertical_fov_deg: c.description.vertical_fov_deg,
            range_m: c.description.range,
            pan_joint: c.description.pan_joint.clone(),
            tilt_joint: c.description.tilt_joint.clone(),
            pose: pose_report(&world.link_pose(&c.description.frame)?),
        }),
        None => None,
    };
    let torso = match &desc.torso {
        Some(t) => Some(joint_report(robot, &t.joint, q)?),
        None => None,
    };
    let mut scratch = statics.scratch();
    let query = CollisionQuery {
        environment: false,
        objects: false,
        objects_environment: false,
        ..CollisionQuery::default()
    };
    world.check(&mut scratch, &query)?;
    let park_collisions: Vec<[String; 2]> = world
        .named_pairs(&scratch)
        .into_iter()
        .map(|p| [p.a.1, p.b.1])
        .collect();
    for [a, b] in &park_collisions {
        problems.push(format!(
            "links \"{a}\" and \"{b}\" collide in the park pose (allow the pair in [collision_filter] if they always touch)"
        ));
    }
    for arm in robot
        .arms()
        .iter()
        .filter(|a| !a.description.carry.is_empty())
    {
        let d = &arm.description;
        let mut carrying = world.fork();
        let joints: Vec<(&str, f64)> = d
            .joints
            .iter()
            .map(String::as_str)
            .zip(d.carry.iter().copied())
            .collect();
        carrying.set_joints(&joints)?;
        carrying.check(&mut scratch, &query)?;
        for p in carrying.named_pairs(&scratch) {
            problems.push(format!(
                "arm \"{}\": links \"{}\" and \"{}\" collide in its carry pose",
                d.name, p.a.1, p.b.1
            ));
        }
    }
    let shapes = robot
        .bodies()
        .iter()
        .map(|b| {
            let link = &model.links()[b.link];
            LinkShapes {
                link: link.name.clone(),
                shapes: link.shapes.iter().map(|(_, s)| s.describe()).collect(),
            }
        })
        .collect();
    Ok(Report {
        name: desc.name.clone(),
        description: file.display().to_string(),
        urdf: model.file().display().to_string(),
        links: model.links().len(),
        links_with_shapes: robot.bodies().len(),
        joint_variables: robot.variable_count(),
        base: desc.base.as_ref().map(|b| BaseReport {
            link: b.link.clone(),
            footprint_radius: b.footprint_radius,
        }),
        torso,
        arms,
        camera,
        shapes,
        self_collision_pairs: robot.self_collision_pairs().len(),
        park_collisions,
        hand: prospect_fetch_deliver::grasping::Hand::of(robot).map(|h| HandReport {
            max_opening_m: h.max_opening,
            reach_below_m: h.reach_below,
        }),
        problems,
    })
}

fn print_report(r: &Report) {
    println!("robot \"{}\" ({})", r.name, r.description);
    println!("  URDF: {}", r.urdf);
    println!(
        "  {} links ({} with collision shapes), {} joint variables",
        r.links, r.links_with_shapes, r.joint_variables
    );
    match &r.base {
        Some(b) => println!(
            "  mobile base: link {} (footprint radius {} m)",
            b.link, b.footprint_radius
        ),
        None => println!("  fixed base: no [base]; plans stand where the scene puts the robot"),
    }
    if let Some(t) = &r.torso {
        println!(
            "  torso: {} {} [{}, {}], park {}",
            t.name,
            t.kind,
            t.lower.map_or("-".into(), |v| f(v, 3)),
            t.upper.map_or("-".into(), |v| f(v, 3)),
            f(t.park, 3)
        );
    }
    for a in &r.arms {
        let p = &a.tool_in_root;
        println!(
            "\narm \"{}\": chain {} -> {} ({} joints, reach <= {} m); tool at park in {}: xyz [{}, {}, {}] rpy [{}, {}, {}]",
            a.name,
            a.root,
            a.tool_frame,
            a.joints.len(),
            f(a.max_reach_m, 3),
            a.root,
            f(p.xyz[0], 3),
            f(p.xyz[1], 3),
            f(p.xyz[2], 3),
            f(p.rpy[0], 3),
            f(p.rpy[1], 3),
            f(p.rpy[2], 3)
        );
        let mut t = Table::new(["joint", "kind", "lower", "upper", "park", "carry"]);
        for j in &a.joints {
            t.row([
                j.name.clone(),
                j.kind.clone(),
                j.lower.map_or("-".into(), |v| f(v, 3)),
                j.upper.map_or("-".into(), |v| f(v, 3)),
                f(j.park, 3),
                j.carry.map_or("-".into(), |v| f(v, 3)),
            ]);
        }
        print!("{}", t.render());
        match &a.gripper {
            Some(g) => println!(
                "gripper: joints [{}], opening {} .. {} m, {} links may touch a grasped object",
                g.joints.join(", "),
                g.opening_m[0],
                g.opening_m[1],
                g.links.len()
            ),
            None => println!("gripper: none"),
        }
    }
    if let Some(h) = &r.hand {
        println!(
            "\nhand (for derived grasps): opens up to {} m, reaches {} m below its tool frame",
            f(h.max_opening_m, 3),
            f(h.reach_below_m, 3)
        );
    }
    match &r.camera {
        Some(c) => println!(
            "\ncamera: {} ({}° x {}°, {} .. {} m), pan {}, tilt {}; at park xyz [{}, {}, {}]",
            c.frame,
            c.horizontal_fov_deg,
            c.vertical_fov_deg,
            c.range_m[0],
            c.range_m[1],
            c.pan_joint.as_deref().unwrap_or("-"),
            c.tilt_joint.as_deref().unwrap_or("-"),
            f(c.pose.xyz[0], 3),
            f(c.pose.xyz[1], 3),
            f(c.pose.xyz[2], 3)
        ),
        None => println!("\ncamera: none (the robot cannot perceive)"),
    }
    println!("\ncollision shapes:");
    let mut t = Table::new(["link", "shapes"]);
    for l in &r.shapes {
        t.row([l.link.clone(), l.shapes.join(", ")]);
    }
    print!("{}", t.render());
    println!(
        "\nself-collision: {} link pairs checked; {} in collision in the park pose",
        r.self_collision_pairs,
        r.park_collisions.len()
    );
    for [a, b] in &r.park_collisions {
        println!("  {a} — {b}");
    }
}
