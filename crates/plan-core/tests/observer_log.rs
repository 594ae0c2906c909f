//! The observer sees every status change in order.

use prospect_plan_core::{RunConfig, StatusLog, par};

use crate::fixtures::{Log, mv, mv_fail, program};

#[test]
fn status_log_sees_creation_start_end_and_evaporation() {
    let log = StatusLog::default();
    let config = RunConfig {
        observer: Some(Box::new(log.clone())),
        ..Default::default()
    };
    let r = program(|_, _| {})
        .run(Log::new(), config, |ctx| async move {
            par([
                ctx.perform(mv("long", 3.0)),
                ctx.perform(mv_fail("bad", 1.0, "ptu-goal-unreachable")),
            ])
            .await
        })
        .unwrap();
    assert!(r.outcome.is_err());
    assert_eq!(
        log.lines(),
        [
            "/: - -> created",
            "/: created -> running",
            "moving: - -> created",
            "moving: created -> running",
            "moving#2: - -> created",
            "moving#2: created -> running",
            "moving#2: running -> failed",
            "moving: running -> evaporated",
            "/: running -> failed",
        ]
    );
    let changes = log.changes();
    assert_eq!(changes[6].time.sim.as_secs_f64(), 1.0);
    assert!(
        changes
            .windows(2)
            .all(|w| w[0].time.wall_ns <= w[1].time.wall_ns)
    );
}
