//! A process-module stand-in and helpers shared by the tests.

use std::time::Duration;

use prospect_designators::{Designator, Rules};
use prospect_plan_core::{Ctx, Failure, PlanResult, Plans, Program, TaskTree};

/// The run state: a log of what the process module did.
pub type Log = Vec<String>;

/// `(a motion (type moving) (name n) (seconds s) (fail class)?)`: waits `s`
/// simulated seconds, then fails with `class` or logs `n done`.
pub async fn moving(ctx: Ctx<Log>, d: Designator) -> PlanResult {
    let secs = d.get_number("seconds").unwrap_or(1.0);
    ctx.sleep(Duration::from_secs_f64(secs)).await;
    let name = d.get_symbol("name").unwrap_or("?").to_owned();
    if let Some(class) = d.get_symbol("fail") {
        return Err(Failure::new(
            class.parse().unwrap(),
            format!("{name} scripted"),
        ));
    }
    ctx.with(|log| log.push(format!("{name} done")));
    Ok(None)
}

/// A moving motion.
pub fn mv(name: &str, seconds: f64) -> Designator {
    Designator::motion("moving")
        .with("name", name)
        .with("seconds", seconds)
}

/// A moving motion that fails with `class` after `seconds`.
pub fn mv_fail(name: &str, seconds: f64, class: &str) -> Designator {
    mv(name, seconds).with("fail", class)
}

/// A program with the moving process module and whatever `extra` adds.
pub fn program(extra: impl FnOnce(&mut Plans<Log>, &mut Rules<Log>)) -> Program<Log> {
    let mut plans = Plans::default();
    plans.register_motion("moving", moving);
    let mut rules = Rules::default();
    extra(&mut plans, &mut rules);
    Program::new(plans, rules)
}

/// `path status` per task, in creation order (the root is `/`).
pub fn statuses(tree: &TaskTree) -> Vec<String> {
    tree.nodes()
        .iter()
        .map(|n| format!("{} {}", n.path, n.status))
        .collect()
}

/// The simulated start and end seconds of the task at `path`.
pub fn span(tree: &TaskTree, path: &str) -> (f64, Option<f64>) {
    let n = tree.find(&path.into()).unwrap();
    (
        n.started.unwrap().sim.as_secs_f64(),
        n.ended.map(|e| e.sim.as_secs_f64()),
    )
}
