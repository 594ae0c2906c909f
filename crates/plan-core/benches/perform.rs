//! Benchmarks of the executor and the recorder.
//!
//! Run with `cargo bench -p prospect-plan-core --bench perform`. Each
//! benchmark does 1000 tasks per iteration; divan's item throughput gives
//! the cost per task.

use divan::{Bencher, counter::ItemsCount};
use prospect_designators::{Designator, Kind, Rules, Solutions};
use prospect_plan_core::{
    Ctx, NodeId, PlanResult, Plans, Program, RunConfig, TaskTreeBuilder, Timestamp,
};

const N: usize = 1000;

fn main() {
    divan::main();
}

async fn noop(_ctx: Ctx<()>, _d: Designator) -> PlanResult {
    Ok(None)
}

fn program(with_rule: bool) -> Program<()> {
    let mut plans = Plans::default();
    plans.register_action("noop", noop);
    let mut rules = Rules::default();
    if with_rule {
        rules.register(Kind::Action, "noop", |d: &Designator, _: &mut ()| {
            Solutions::once(d.clone().with("arm", "left"))
        });
    }
    Program::new(plans, rules)
}

/// A run whose top-level code performs `N` no-op actions: everything the
/// executor and recorder add per `perform`.
#[divan::bench(args = [false, true])]
fn perform_noop_plan(bencher: Bencher, with_grounding_rule: bool) {
    let p = program(with_grounding_rule);
    let d = Designator::action("noop").with("object", Designator::object("cup"));
    bencher.counter(ItemsCount::new(N)).bench_local(|| {
        p.run((), RunConfig::default(), |ctx| {
            let d = d.clone();
            async move {
                for _ in 0..N {
                    ctx.perform(d.clone()).await?;
                }
                Ok(())
            }
        })
    });
}

/// The same run without any perform: the fixed cost of a run.
#[divan::bench]
fn empty_run(bencher: Bencher) {
    let p = program(false);
    bencher.bench_local(|| p.run((), RunConfig::default(), |_ctx| async { Ok(()) }));
}

/// Recording alone: create, start and finish `N` tasks.
#[divan::bench]
fn record_tasks(bencher: Bencher) {
    let d = Designator::action("navigating").with("target", Designator::location());
    bencher.counter(ItemsCount::new(N)).bench_local(|| {
        let t = Timestamp::default();
        let mut b = TaskTreeBuilder::new("top-level", t, None);
        for _ in 0..N {
            let id = b.create(
                NodeId::ROOT,
                "navigating",
                Some(Kind::Action),
                "navigating",
                Some(d.clone()),
                t,
            );
            b.start(id, t);
            b.succeed(id, None, t);
        }
        b.finish()
    });
}
