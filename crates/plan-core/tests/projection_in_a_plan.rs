//! A plan projects a segment of itself in runs of its own, on threads, on
//! forks of its state, then executes it with the best parameters: the
//! shape of the paper's with-projected-task-tree, on plan-core alone.

use prospect_designators::{Designator, Kind, Rules, Solutions};
use prospect_plan_core::{
    Ctx, Failure, FailureClass, PlanResult, Plans, Program, Recovery, RetryCounter, RunConfig,
    Status, StatusCounts, with_failure_handling,
};

/// The run state: the "world" (which base x collides) and a seed that
/// orders the sampled base locations differently in every rollout.
#[derive(Debug, Clone)]
struct Fork {
    blocked_below: f64,
    seed: u64,
}

async fn navigating(ctx: Ctx<Fork>, d: Designator) -> PlanResult {
    let x = d
        .get_designator("location")
        .and_then(|l| l.get_number("x"))
        .unwrap();
    ctx.sleep(std::time::Duration::from_secs(1)).await;
    if x < ctx.with(|f| f.blocked_below) {
        return Err(Failure::new(
            FailureClass::NavigationGoalInCollision,
            "blocked",
        ));
    }
    Ok(None)
}

async fn fetching(ctx: Ctx<Fork>, d: Designator) -> PlanResult {
    let mut retries = RetryCounter::new(10);
    let mut loc = ctx.reference(d.get_designator("robot-location").unwrap())?;
    with_failure_handling(
        &mut loc,
        async |loc: &mut Designator| {
            ctx.perform(Designator::action("navigating").with("location", loc.clone()))
                .await
        },
        async |loc: &mut Designator, f: Failure| {
            if retries.take()
                && let Ok(Some(next)) = ctx.next_solution(loc)
            {
                *loc = next;
                return Recovery::Retry;
            }
            Recovery::Fail(f)
        },
    )
    .await
}

/// Projects fetching four times, picks the rollout whose successful
/// navigation needed the least retries, and performs fetching with that
/// base location.
async fn transporting(ctx: Ctx<Fork>, _d: Designator) -> PlanResult {
    let program = ctx.program();
    let base = ctx.with(|f| f.clone());
    let fetch = Designator::action("fetching").with("robot-location", Designator::location());
    let best = ctx
        .task("with-projected-task-tree", |ctx| async move {
            let reports: Vec<_> = std::thread::scope(|s| {
                let handles: Vec<_> = (0..4)
                    .map(|i| {
                        let (program, fetch) = (&program, fetch.clone());
                        let fork = Fork {
                            seed: i,
                            ..base.clone()
                        };
                        s.spawn(move || {
                            program.run(fork, RunConfig::default(), |c| async move {
                                c.perform(fetch).await
                            })
                        })
                    })
                    .collect();
                handles.into_iter().map(|h| h.join().unwrap()).collect()
            });
            let best = reports
                .iter()
                .filter_map(|r| r.as_ref().ok())
                .filter(|r| r.outcome.is_ok())
                .min_by_key(|r| r.tree.len())
                .and_then(|r| {
                    r.tree
                        .nodes()
                        .iter()
                        .rfind(|n| n.name == "navigating" && n.status == Status::Succeeded)
                })
                .and_then(|n| n.designator()?.get_designator("location").cloned());
            let _ = ctx;
            best.ok_or_else(|| {
                Failure::new(FailureClass::ObjectUnfetchable, "no rollout succeeded")
            })
        })
        .await?;
    ctx.perform(Designator::action("fetching").with("robot-location", best))
        .await
}

#[test]
fn projected_parameters_make_the_real_run_succeed_first_time() {
    let mut plans = Plans::default();
    plans.register_action("navigating", navigating);
    plans.register_action("fetching", fetching);
    plans.register_action("transporting", transporting);
    let mut rules: Rules<Fork> = Rules::default();
    rules.register_any(Kind::Location, |d: &Designator, f: &mut Fork| {
        let d = d.clone();
        let seed = f.seed;
        Solutions::from_iter((0..8u64).map(move |i| {
            let x = ((i + seed * 3) % 8) as f64;
            d.clone().with("x", x)
        }))
    });
    let counts = StatusCounts::default();
    let report = Program::new(plans, rules)
        .perform_with(
            Fork {
                blocked_below: 5.0,
                seed: 0,
            },
            Designator::action("transporting"),
            RunConfig {
                observer: Some(Box::new(counts.clone())),
                ..Default::default()
            },
        )
        .unwrap();
    assert!(report.outcome.is_ok(), "{}", report.tree);
    // The real run navigates once, with the projected location (x ≥ 5).
    assert_eq!(
        counts.count_named("navigating", Status::Failed),
        0,
        "{}",
        report.tree
    );
    assert_eq!(counts.count_named("navigating", Status::Succeeded), 1);
    assert_eq!(
        counts.count("transporting/with-projected-task-tree", Status::Succeeded),
        1
    );
    let nav = report
        .tree
        .find(&"transporting/fetching/navigating".into())
        .unwrap();
    let x = nav
        .designator()
        .unwrap()
        .get_designator("location")
        .unwrap()
        .get_number("x")
        .unwrap();
    assert!(x >= 5.0);
}
