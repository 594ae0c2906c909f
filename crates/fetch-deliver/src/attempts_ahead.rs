//! Fetch attempts computed ahead: a core that has no rollout left to start
//! runs the next base-location attempts of a rollout still fetching, each
//! in a run of its own, and the rollout grafts them when it gets there.
//!
//! Why: a batch of rollouts ends with its longest rollout running alone,
//! and most of a long rollout is fetching's relocations (up to 50 base
//! locations, where the cup's and the bowl's rollouts spend most of their
//! time). A
//! whole rollout cannot be split, but its attempts can: every attempt
//! starts from the fetch's start state with only the base moved, draws from
//! a random stream of its own, and stands at the k-th base location of a
//! stream that is a function of the belief it began with (see
//! `plans::fetching` and `relocation`). So attempt k is a function of the
//! base it starts from, known before attempt k-1 ends (where attempt k-1
//! drove to).
//!
//! How:
//! - A rollout in a parallel batch takes its random stream just before
//!   fetching's base-location stream begins (`BeforeStream`; the belief it
//!   begins with is the fetch's start state), and opens a `LoopAhead` on
//!   the batch's `AttemptBoard`.
//! - A worker with no rollout left to start (`AttemptBoard::help`) keeps
//!   its own list of the open loops and looks at one only when its rollout
//!   has moved on (so that its waiting takes no lock and the rollouts on
//!   the other cores share nothing they write at every attempt). It takes
//!   the lowest free attempt after the rollout's own next one (the first
//!   after the one the rollout runs that nobody has taken: the rollout
//!   grafts the taken ones on its way there), first replays the
//!   base-location stream up to it on copies of its own, then runs it from
//!   the start state with the base where the attempt before it drove to.
//!   So the two alternate: while the rollout runs one attempt, the worker
//!   runs the one after.
//! - The rollout, at attempt k: grafts it if it was computed from the base
//!   the rollout stands at and the base location it would use
//!   ([`prospect_plan_core::Ctx::graft`]); waits for it if it is being
//!   computed; runs it itself otherwise. When the loop ends, what is still
//!   being computed or replayed for it stops at its next motion or sample.
//!
//! Nothing is used unless its inputs are the rollout's own, bit for bit,
//! and grafting records exactly what running it in place records: so the
//! trees, outcomes and choices are the same on one thread and on many
//! (`tests/scenarios/determinism.rs` compares them, with every attempt
//! computed apart and with attempts computed ahead on idle cores). What a
//! worker computed and the rollout does not use is time of a core that had
//! nothing else to do.
//!
//! Only fetching's relocations are split. A place attempt (drive, place)
//! costs little more than moving its task tree and world from the other
//! core, and restarting each of delivering's target locations from the
//! delivery's start state changes the rollouts, whose lengths then balance
//! worse; docs/decisions/0005 has the figures, and `prospect bench` measures
//! what attempts ahead buy (`parallel_efficiency` against
//! `parallel_efficiency_attempts_ahead_off`).

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use prospect_designators::{Designator, Resolver};
use prospect_plan_core::{Report, RunConfig};
use prospect_world::{BasePose, World};

use crate::domain::{Agent, Domain};
use crate::projection::Projection;
use crate::rules::base_pose;

/// Attempts grafted in this process so far (for benchmarks and tests).
static GRAFTED: AtomicU64 = AtomicU64::new(0);

/// How many fetch attempts computed apart rollouts have used (grafted) in
/// this process so far.
pub fn attempts_grafted() -> u64 {
    GRAFTED.load(Ordering::Relaxed)
}

/// How far past the rollout's own next attempt a worker computes.
const WINDOW: u32 = 3;

/// When rollouts compute fetch attempts ahead on other cores.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum AttemptsAhead {
    /// Never: every rollout runs every attempt itself.
    Off,
    /// When a core has no rollout left to start (the default): it computes
    /// attempts of the rollouts still fetching. Only from a caller outside
    /// any rayon pool (a pool's threads have other work to steal), without
    /// a deadline and without recording.
    #[default]
    OnIdleCores,
    /// Every attempt after the first is computed apart and grafted, by the
    /// rollout itself if no other core did: slower, for checking that
    /// grafting changes nothing.
    Always,
}

/// What every attempt of one fetch starts from (see `plans::fetching`).
#[derive(Debug)]
pub(crate) struct AttemptInputs {
    /// The object to fetch, as believed when fetching began.
    pub object: Designator,
    /// The picking-up action to ground at each base location.
    pub pick_up: Designator,
    /// The seed each attempt's streams derive from.
    pub fetch_seed: u64,
    /// The state every attempt starts from (only the base moves), if the
    /// backend can go back to it.
    pub start: Option<World>,
}

/// The attempts of the fetches running in one batch of rollouts.
pub(crate) struct AttemptBoard {
    open: Mutex<Vec<Arc<LoopAhead>>>,
    /// The batch's domain and process modules as its rollouts have them
    /// (any world): what runs apart acts through copies of these.
    domain: Arc<Domain>,
    template: Mutex<Projection>,
    always: bool,
    /// Bumped when a loop opens or closes. An idle worker keeps its own
    /// list of the open loops, refreshed when this changes, and looks at a
    /// loop only when its rollout moved on: so its waiting touches no lock
    /// and nothing a rollout writes, and the rollouts on the other cores
    /// share nothing they write at every attempt.
    version: AtomicU64,
    /// Unique in the process (a worker's list belongs to one board).
    id: u64,
}

/// A worker's view of the board it helps: the board's id and version, and
/// each open loop with the attempt its rollout was at when the worker last
/// looked (`u32::MAX`: look again).
struct View {
    board: u64,
    version: u64,
    loops: Vec<(Arc<LoopAhead>, u32)>,
}

thread_local! {
    static VIEW: RefCell<View> = const {
        RefCell::new(View {
            board: u64::MAX,
            version: u64::MAX,
            loops: Vec::new(),
        })
    };
}

/// One fetch (its relocation loop) whose attempts others may compute.
pub(crate) struct LoopAhead {
    /// Unique in the process (a worker's replay belongs to one loop).
    id: u64,
    /// What every attempt starts from (its `start` is `Some`).
    inputs: Arc<AttemptInputs>,
    /// The location designator the base locations come from.
    location: Designator,
    /// The rollout's random stream from before that stream began: with
    /// the start state (the belief the stream began with), where a worker
    /// replays the stream from.
    before_stream: BeforeStream,
    /// Attempts beyond this index never run.
    limit: u32,
    /// The attempt the rollout runs or waits for (written under `state`'s
    /// lock; idle workers poll it without).
    rollout_at: AtomicU32,
    /// Set when the loop ends: nobody takes its attempts any more, and a
    /// worker replaying its base-location stream stops at the next sample,
    /// so that the batch need not wait for it.
    ended: AtomicBool,
    state: Mutex<Attempts>,
}

impl std::fmt::Debug for LoopAhead {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LoopAhead")
            .field("limit", &self.limit)
            .finish_non_exhaustive()
    }
}

#[derive(Default)]
struct Attempts {
    slots: BTreeMap<u32, Slot>,
}

/// An attempt taken by a worker (an attempt the rollout runs itself has
/// none: workers take only attempts after the rollout's own next one).
enum Slot {
    /// A worker computes it. The flag, set when the loop ends, stops that
    /// at its next motion, so that no worker is still busy with it when
    /// the batch ends. It is the attempt's own, not the loop's `ended`: the
    /// process modules of a grafted attempt go on in the rollout, and must
    /// not fail once the loop has ended.
    Computing(Arc<AtomicBool>),
    /// Computed.
    Done(Box<Computed>),
    /// Could not be computed: the rollout runs it.
    Failed,
}

/// What a rollout's base-location stream begins from, besides the belief
/// (the loop's start state): the agent's random stream and seed, taken
/// just before.
#[derive(Debug)]
pub(crate) struct BeforeStream {
    /// The agent's random stream.
    pub rng: crate::random::Rng,
    /// The agent's seed.
    pub seed: u64,
}

/// An attempt computed apart, with the inputs it was computed from.
struct Computed {
    report: Report<Agent>,
    location: Designator,
    start_base: BasePose,
}

thread_local! {
    /// A worker's replay of the base-location stream of the fetch it helps.
    static REPLAY: RefCell<Option<Replay>> = const { RefCell::new(None) };
}

struct Replay {
    /// The [`LoopAhead::id`] it replays.
    id: u64,
    agent: Agent,
    resolver: Resolver<Agent>,
    /// This worker's copies of the loop's designators, sharing nothing with
    /// the rollout's: the plans clone them all the time, and clones of
    /// shared ones would update reference counts the rollout updates too.
    location: Designator,
    inputs: Arc<AttemptInputs>,
}

impl std::fmt::Debug for AttemptBoard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AttemptBoard")
            .field("always", &self.always)
            .finish_non_exhaustive()
    }
}

impl AttemptBoard {
    /// A board for one batch whose rollouts act through process modules
    /// like `template` (any world; copied for what runs apart); `always`
    /// computes every attempt apart.
    pub(crate) fn new(
        domain: Arc<Domain>,
        template: Projection,
        always: bool,
    ) -> Arc<AttemptBoard> {
        Arc::new(AttemptBoard {
            open: Mutex::new(Vec::new()),
            domain,
            template: Mutex::new(template),
            always,
            version: AtomicU64::new(0),
            id: {
                static IDS: AtomicU64 = AtomicU64::new(0);
                IDS.fetch_add(1, Ordering::Relaxed)
            },
        })
    }

    /// Opens a fetch whose attempts `0..limit` start from `inputs` (with a
    /// start state), with base locations from `location` grounded in
    /// `before_stream`.
    pub(crate) fn open(
        &self,
        inputs: Arc<AttemptInputs>,
        location: Designator,
        before_stream: BeforeStream,
        limit: u32,
    ) -> Arc<LoopAhead> {
        static IDS: AtomicU64 = AtomicU64::new(0);
        let fetch = Arc::new(LoopAhead {
            id: IDS.fetch_add(1, Ordering::Relaxed),
            inputs,
            location,
            before_stream,
            limit,
            rollout_at: AtomicU32::new(0),
            ended: AtomicBool::new(false),
            state: Mutex::new(Attempts::default()),
        });
        if let Ok(mut open) = self.open.lock() {
            open.push(fetch.clone());
        }
        self.version.fetch_add(1, Ordering::Release);
        fetch
    }

    /// An agent acting on `world` through a copy of the batch's process
    /// modules, with the random stream and seed of `before`.
    fn agent_on(
        &self,
        world: World,
        before: &BeforeStream,
        cancelled: &Arc<AtomicBool>,
    ) -> Option<Agent> {
        let pm = self.template.lock().ok()?.fork_on(world, cancelled.clone());
        let mut agent = Agent::new(Box::new(pm), self.domain.clone(), before.seed);
        agent.rng = before.rng.clone();
        Some(agent)
    }

    /// Closes `fetch`: nobody computes its attempts any more.
    pub(crate) fn close(&self, fetch: &Arc<LoopAhead>) {
        fetch.ended.store(true, Ordering::Release);
        if let Ok(mut s) = fetch.state.lock() {
            for slot in s.slots.values() {
                if let Slot::Computing(cancelled) = slot {
                    cancelled.store(true, Ordering::Relaxed);
                }
            }
            s.slots.clear();
        }
        if let Ok(mut open) = self.open.lock() {
            open.retain(|f| !Arc::ptr_eq(f, fetch));
        }
        self.version.fetch_add(1, Ordering::Release);
    }

    /// Computes one attempt ahead for an open fetch; `false` if there was
    /// none to compute.
    pub(crate) fn help(&self) -> bool {
        let next = VIEW.with(|v| {
            let mut v = v.borrow_mut();
            let version = self.version.load(Ordering::Acquire);
            if v.board != self.id || v.version != version {
                let open = self.open.lock().ok()?;
                *v = View {
                    board: self.id,
                    version,
                    loops: open.iter().map(|l| (l.clone(), u32::MAX)).collect(),
                };
            }
            if v.loops.is_empty() {
                // Nothing to replay for now: let go of the copy of a
                // rollout's state (and of the domain it holds).
                REPLAY.with(|r| r.borrow_mut().take());
            }
            v.loops.iter_mut().find_map(|(l, seen)| {
                let at = l.rollout_at.load(Ordering::Acquire);
                if at == *seen {
                    return None;
                }
                *seen = at;
                l.claimable().map(|k| {
                    // Look at it again next time: there may be more.
                    *seen = u32::MAX;
                    (l.clone(), k)
                })
            })
        });
        let Some((l, k)) = next else {
            return false;
        };
        // Replay the base locations up to there first, claiming nothing: a
        // rollout may wait for an attempt being computed, never for this.
        let _ = l.location(self, k);
        if let Some((k, cancelled)) = l.claim_ahead() {
            l.compute(self, k, &cancelled);
        }
        true
    }

    /// The attempt `k` of `fetch`, computed apart from inputs that are the
    /// rollout's own (it stands at `base` and would use `location`), if
    /// there is one: waits while a worker computes it; computes it here
    /// when the board computes every attempt apart. `None`: run it in place.
    pub(crate) fn computed(
        &self,
        fetch: &LoopAhead,
        k: u32,
        location: &Designator,
        base: BasePose,
    ) -> Option<Report<Agent>> {
        loop {
            let done = {
                let mut s = fetch.state.lock().ok()?;
                fetch.rollout_at.store(k, Ordering::Release);
                match s.slots.remove(&k) {
                    Some(Slot::Done(c)) => Some(c),
                    Some(Slot::Computing(c)) => {
                        s.slots.insert(k, Slot::Computing(c));
                        None
                    }
                    None if self.always => {
                        let cancelled = Arc::new(AtomicBool::new(false));
                        s.slots.insert(k, Slot::Computing(cancelled.clone()));
                        drop(s);
                        fetch.compute(self, k, &cancelled);
                        continue;
                    }
                    Some(Slot::Failed) | None => return None,
                }
            };
            match done {
                Some(c) => {
                    let same_location = c.location.get_pose("pose") == location.get_pose("pose")
                        && c.location.solution_index() == location.solution_index();
                    let usable = same_location && c.start_base == base;
                    if usable {
                        GRAFTED.fetch_add(1, Ordering::Relaxed);
                    }
                    return usable.then_some(c.report);
                }
                None => std::thread::yield_now(),
            }
        }
    }
}

/// The attempt a worker takes when the rollout is at attempt `at` of a loop
/// of `limit` attempts and `taken(k)` says which are taken: the lowest free
/// one after the rollout's own next attempt (the first after `at` that
/// nobody has taken: the rollout grafts the taken ones on its way), within
/// [`WINDOW`] of it, so that the two alternate.
fn attempt_to_take(at: u32, limit: u32, taken: impl Fn(u32) -> bool) -> Option<u32> {
    let own = (at.saturating_add(1)..limit).find(|&k| !taken(k))?;
    let from = own.saturating_add(1);
    let to = from.saturating_add(WINDOW).min(limit);
    (from..to).find(|&k| !taken(k))
}

impl LoopAhead {
    /// The lowest attempt a worker may compute: after the rollout's own
    /// next one, within the window and the limit, not taken.
    fn claimable(&self) -> Option<u32> {
        let s = self.state.lock().ok()?;
        self.free_ahead(&s)
    }

    fn free_ahead(&self, s: &Attempts) -> Option<u32> {
        if self.ended.load(Ordering::Acquire) {
            return None;
        }
        let at = self.rollout_at.load(Ordering::Acquire);
        attempt_to_take(at, self.limit, |k| s.slots.contains_key(&k))
    }

    /// Claims [`claimable`](Self::claimable)'s attempt.
    fn claim_ahead(&self) -> Option<(u32, Arc<AtomicBool>)> {
        let mut s = self.state.lock().ok()?;
        let k = self.free_ahead(&s)?;
        let cancelled = Arc::new(AtomicBool::new(false));
        s.slots.insert(k, Slot::Computing(cancelled.clone()));
        Some((k, cancelled))
    }

    /// Computes attempt `k` (claimed) and leaves it in its slot.
    fn compute(&self, board: &AttemptBoard, k: u32, cancelled: &Arc<AtomicBool>) {
        let computed = catch_unwind(AssertUnwindSafe(|| self.run_apart(board, k, cancelled)))
            .ok()
            .flatten();
        if let Ok(mut s) = self.state.lock()
            && !self.ended.load(Ordering::Acquire)
        {
            let slot = computed.map_or(Slot::Failed, |c| Slot::Done(Box::new(c)));
            s.slots.insert(k, slot);
        }
    }

    /// The base location of attempt `k` (solution `k` of the stream),
    /// replayed on this thread's copy of the rollout's state, and this
    /// thread's copy of the inputs.
    fn location(&self, board: &AttemptBoard, k: u32) -> Option<(Designator, Arc<AttemptInputs>)> {
        REPLAY.with(|r| {
            let mut r = r.borrow_mut();
            if r.as_ref().is_none_or(|replay| replay.id != self.id) {
                let agent = board.agent_on(
                    self.inputs.start.as_ref()?.fork(),
                    &self.before_stream,
                    &Arc::new(AtomicBool::new(false)),
                )?;
                let resolver = Resolver::new(agent.domain.program.rules().clone());
                *r = Some(Replay {
                    id: self.id,
                    agent,
                    resolver,
                    location: self.location.unshared(),
                    inputs: Arc::new(AttemptInputs {
                        object: self.inputs.object.unshared(),
                        pick_up: self.inputs.pick_up.unshared(),
                        fetch_seed: self.inputs.fetch_seed,
                        start: self.inputs.start.as_ref().map(World::fork),
                    }),
                });
            }
            let replay = r.as_mut()?;
            // One solution at a time (those computed before are kept), to
            // stop as soon as the loop ends.
            let mut location = None;
            for n in 0..=k {
                if self.ended.load(Ordering::Acquire) {
                    return None;
                }
                location = replay
                    .resolver
                    .solution(&replay.location, n, &mut replay.agent)
                    .ok()
                    .flatten();
            }
            Some((location?, replay.inputs.clone()))
        })
    }

    /// Runs attempt `k` in a run of its own, from the start state with the
    /// base where attempt `k - 1` drove to (as computed, if it was, else
    /// the base location it drove to).
    fn run_apart(
        &self,
        board: &AttemptBoard,
        k: u32,
        cancelled: &Arc<AtomicBool>,
    ) -> Option<Computed> {
        let previous = k.checked_sub(1)?;
        let (location, inputs) = self.location(board, k)?;
        let computed_before = self
            .state
            .lock()
            .ok()
            .and_then(|s| match s.slots.get(&previous) {
                Some(Slot::Done(c)) => Some(c.report.state.pm.belief().state().base),
                _ => None,
            });
        let start_base = match computed_before {
            Some(b) => b,
            None => base_pose(&self.location(board, previous)?.0)?,
        };
        let mut world = inputs.start.as_ref()?.fork();
        world
            .set_base(start_base.x, start_base.y, start_base.yaw)
            .ok()?;
        let agent = board.agent_on(world, &self.before_stream, cancelled)?;
        let program = agent.domain.program.clone();
        let at = location.clone();
        let report = program
            .run(
                agent,
                RunConfig {
                    root_name: "attempt".into(),
                    observer: None,
                },
                async move |ctx| crate::plans::fetch_attempt(ctx, inputs, k, at).await,
            )
            .ok()?;
        Some(Computed {
            report,
            location,
            start_base,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::attempt_to_take;

    #[test]
    fn a_worker_takes_the_attempt_after_the_rollouts_own_next_one() {
        // Nothing taken: the rollout runs 0, its next is 1, the worker takes 2.
        assert_eq!(attempt_to_take(0, 51, |_| false), Some(2));
        // Regression: with 2 computed while the rollout still runs 1, the
        // rollout's own next is 3, so the worker takes 4 (it took 3 before,
        // and the rollout waited for it).
        assert_eq!(attempt_to_take(1, 51, |k| k == 2), Some(4));
        // Several taken in a row are skipped on the way.
        assert_eq!(attempt_to_take(1, 51, |k| (2..=4).contains(&k)), Some(6));
        // Within the window after the rollout's next one, and the limit.
        assert_eq!(attempt_to_take(0, 51, |k| (2..=4).contains(&k)), None);
        assert_eq!(attempt_to_take(48, 51, |_| false), Some(50));
        assert_eq!(attempt_to_take(49, 51, |_| false), None);
        assert_eq!(attempt_to_take(50, 51, |_| false), None);
    }
}
