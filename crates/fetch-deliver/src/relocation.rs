//! A relocation loop whose attempts are independent: fetching from one base
//! location after another (CRAM's relocation).
//!
//! Each attempt starts from the loop's start state with only the base where
//! the attempt before it left it, and samples from a random stream of its
//! own ([`begin`]), so that it is a function of its index, its base location
//! and the base it starts from. In a parallel batch of rollouts that lets
//! other cores compute attempts ahead ([`crate::attempts_ahead`]): the loop
//! opens itself on the batch's board ([`Ahead::open`]) and, before running
//! an attempt in place, asks for it computed ahead ([`grafted`]), which it
//! is if its inputs are the rollout's own.

use std::sync::Arc;

use prospect_designators::Designator;
use prospect_plan_core::{Ctx, PlanResult};
use prospect_world::World;

use crate::attempts_ahead::{AttemptBoard, AttemptInputs, BeforeStream, LoopAhead};
use crate::domain::Agent;
use crate::random::Rng;
use crate::seed::derive_seed;

/// Starts attempt `k` of a loop seeded with `loop_seed` whose attempts
/// start from `start`: the agent's random stream and the process modules'
/// are the attempt's own, and a backend that can goes back to `start`,
/// keeping the base.
pub(crate) fn begin(agent: &mut Agent, loop_seed: u64, k: u32, start: Option<&World>) {
    let seed = derive_seed(loop_seed, u64::from(k));
    agent.rng = Rng::new(seed);
    agent.pm.begin_attempt(start, derive_seed(seed, 1));
}

/// A fetch's relocation loop open on a batch's attempt board, closed when dropped
/// (when the loop ends, however it ends).
pub(crate) struct Ahead {
    lp: Arc<LoopAhead>,
    board: Arc<AttemptBoard>,
}

impl Ahead {
    /// Before the loop's base-location stream begins: what to replay it
    /// from, if the run computes attempts ahead.
    pub(crate) fn before_stream(ctx: &Ctx<Agent>) -> Option<(Arc<AttemptBoard>, BeforeStream)> {
        ctx.with(|a| {
            let board = a.attempts_ahead.clone()?;
            let before = BeforeStream {
                rng: a.rng.clone(),
                seed: a.seed,
            };
            Some((board, before))
        })
    }

    /// Opens the fetch whose attempts start from `inputs`, with base
    /// locations from `location` (grounded in what
    /// [`Ahead::before_stream`] took), at most `limit` of them.
    pub(crate) fn open(
        before: Option<(Arc<AttemptBoard>, BeforeStream)>,
        inputs: &Arc<AttemptInputs>,
        location: &Designator,
        limit: u32,
    ) -> Option<Ahead> {
        let (board, before) = before?;
        inputs.start.as_ref()?;
        let lp = board.open(inputs.clone(), location.clone(), before, limit);
        Some(Ahead { lp, board })
    }
}

impl Drop for Ahead {
    fn drop(&mut self) {
        self.board.close(&self.lp);
    }
}

/// Attempt `k` at base location `loc` as another core computed it ahead,
/// grafted, if its inputs are the rollout's own (the base it stands at, the
/// same base location); `None`: run it in place.
pub(crate) fn grafted(
    ctx: &Ctx<Agent>,
    ahead: Option<&Ahead>,
    k: u32,
    loc: &Designator,
) -> Option<PlanResult> {
    let a = ahead.filter(|_| k > 0)?;
    let base = ctx.with(|s| s.pm.belief().state().base);
    let computed = a.board.computed(&a.lp, k, loc, base)?;
    Some(ctx.graft(computed, |mine, theirs| {
        mine.pm = theirs.pm;
        mine.rng = theirs.rng;
    }))
}
