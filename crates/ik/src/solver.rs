//! Damped-least-squares IK with joint limits and seeded random restarts:
//! [`solve`], its tunables [`IkConfig`], its result [`IkSolution`], and the
//! reusable buffers [`IkWorkspace`].

use std::f64::consts::PI;
use std::time::{Duration, Instant};

use crate::chain::Chain;
use crate::cpu::dispatch;
use crate::error::IkError;
use crate::frame::Frame;
use crate::jacobian::fk_jacobian_body;
use crate::joint::JointKind;
use crate::linalg::dls_step;
use crate::math::{Pose, Real};
use crate::residual::residual;
use crate::rng::SplitMix64;

/// Tunables of [`solve`]. `Default` gives the values the PR2 benchmark was
/// tuned with; the budget is iterations only, so results are deterministic.
#[derive(Debug, Clone, PartialEq)]
pub struct IkConfig {
    /// Success needs the tip within this distance of the target (metres).
    /// Default 1e-5.
    pub position_tolerance: Real,
    /// Success needs the tip orientation within this angle of the target
    /// (radians). Default 1e-5.
    pub orientation_tolerance: Real,
    /// Iterations of one attempt (from the seed or from a random restart)
    /// before the next restart. Default 40.
    pub max_iterations: usize,
    /// Restarts after the first attempt. Default 500.
    pub max_restarts: usize,
    /// Optional wall-time budget, checked between attempts. `None` (the
    /// default) makes the result a function of the inputs only.
    pub time_budget: Option<Duration>,
    /// Damping `λ` of `dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e`. Default 5e-3.
    pub damping: Real,
    /// An attempt that has not reduced its residual by `stall_factor`
    /// within this many iterations is abandoned for a restart. Default 5.
    pub stall_iterations: usize,
    /// See `stall_iterations`: the factor (in `(0, 1]`) by which the squared
    /// residual must shrink to count as progress. Default 0.5.
    pub stall_factor: Real,
    /// How many times a step is re-solved for the free variables after
    /// some hit their limits (0: plain clamping). Default 2.
    pub limit_passes: usize,
    /// Largest change of any variable in one step (radians or metres); a
    /// longer step is shortened as a whole. Default 0.7.
    pub max_step: Real,
    /// Every `perturb_every`-th restart starts near the best configuration
    /// found so far (each variable moved uniformly within
    /// `±perturbation`) instead of anywhere within the limits; 0 disables.
    /// Default 3.
    pub perturb_every: usize,
    /// See `perturb_every` (radians or metres). Default 0.5.
    pub perturbation: Real,
    /// Seed of the restart generator. Default 0.
    pub seed: u64,
}

impl Default for IkConfig {
    fn default() -> Self {
        IkConfig {
            position_tolerance: 1e-5,
            orientation_tolerance: 1e-5,
            max_iterations: 40,
            max_restarts: 500,
            time_budget: None,
            damping: 5e-3,
            stall_iterations: 5,
            stall_factor: 0.5,
            limit_passes: 2,
            max_step: 0.7,
            perturb_every: 3,
            perturbation: 0.5,
            seed: 0,
        }
    }
}

impl IkConfig {
    fn validate(&self) -> Result<(), IkError> {
        let positive = |x: Real| x.is_finite() && x > 0.0;
        if !positive(self.position_tolerance) {
            return Err(IkError::InvalidConfig(
                "position_tolerance must be finite and positive",
            ));
        }
        if !positive(self.orientation_tolerance) {
            return Err(IkError::InvalidConfig(
                "orientation_tolerance must be finite and positive",
            ));
        }
        if self.max_iterations == 0 {
            return Err(IkError::InvalidConfig("max_iterations must be at least 1"));
        }
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return Err(IkError::InvalidConfig(
                "damping must be finite and not negative",
            ));
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return Err(IkError::InvalidConfig("max_step must be positive"));
        }
        if !(self.stall_factor > 0.0 && self.stall_factor <= 1.0) {
            return Err(IkError::InvalidConfig("stall_factor must be in (0, 1]"));
        }
        Ok(())
    }
}

/// A successful solve.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// The configuration, inside the limits; continuous joints are wrapped
    /// to within π of the seed `q0`.
    pub q: Vec<Real>,
    /// Distance of the tip from the target (metres).
    pub position_error: Real,
    /// Angle between the tip and target orientations (radians).
    pub orientation_error: Real,
    /// Iterations spent, summed over all attempts.
    pub iterations: usize,
    /// Random restarts spent.
    pub restarts: usize,
}

/// Reusable buffers of [`solve_with`], so that repeated solves allocate
/// nothing but their result.
#[derive(Debug, Clone, Default)]
pub struct IkWorkspace {
    cols: Vec<[Real; 6]>,
    free_cols: Vec<[Real; 6]>,
    q: Vec<Real>,
    dq: Vec<Real>,
    best_q: Vec<Real>,
}

impl IkWorkspace {
    /// Buffers for chains of up to `dof` variables (they grow on demand).
    pub fn new(dof: usize) -> IkWorkspace {
        IkWorkspace {
            cols: vec![[0.0; 6]; dof],
            free_cols: vec![[0.0; 6]; dof],
            q: vec![0.0; dof],
            dq: vec![0.0; dof],
            best_q: vec![0.0; dof],
        }
    }

    fn resize(&mut self, dof: usize) {
        self.cols.resize(dof, [0.0; 6]);
        self.free_cols.resize(dof, [0.0; 6]);
        self.q.resize(dof, 0.0);
        self.dq.resize(dof, 0.0);
        self.best_q.resize(dof, 0.0);
    }
}

/// Solves IK for `chain`: a configuration inside the limits whose tip pose
/// (in the chain's root frame) is within the tolerances of `target`.
///
/// The first attempt starts at `q0` (clamped into the limits); further
/// attempts start at configurations drawn uniformly within the limits, or
/// every `perturb_every`-th near the best configuration so far, by a
/// generator seeded with `config.seed`, so equal inputs give equal results.
/// Each attempt takes damped-least-squares steps of at most `max_step`;
/// joints a step would push past a limit are set onto it and the others
/// re-solved. An attempt ends when it converges, stalls or uses
/// `max_iterations`.
///
/// On x86-64 CPUs with AVX2 and FMA the loop runs in a build for them
/// (chosen at run time); results are then equal to the portable build's up
/// to rounding, and deterministic on a given machine.
///
/// ```
/// use prospect_ik::{solve, IkConfig, JointKind, JointLimits, JointSpec, KinematicTree, LinkSpec, Pose};
/// use nalgebra::{Unit, Vector3};
///
/// let z = Unit::new_normalize(Vector3::z());
/// let lim = Some(JointLimits { lower: -3.0, upper: 3.0 });
/// let tree = KinematicTree::new(vec![
///     LinkSpec::root("base"),
///     LinkSpec::child("a", "base", JointSpec::movable("j0", JointKind::Revolute, Pose::identity(), z, lim)),
///     LinkSpec::child("b", "a", JointSpec::movable("j1", JointKind::Revolute, Pose::translation(1.0, 0.0, 0.0), z, lim)),
///     LinkSpec::child("tool", "b", JointSpec::fixed("t", Pose::translation(1.0, 0.0, 0.0))),
/// ])?;
/// let chain = tree.chain("base", "tool")?;
/// // A planar arm reaches positions in its plane; ask for a pose it can have.
/// let target = chain.fk(&[0.4, 1.2]);
/// let sol = solve(&chain, &target, &[0.0, 0.5], &IkConfig::default())?;
/// assert!(sol.position_error <= 1e-5 && sol.orientation_error <= 1e-5);
/// assert!(chain.within_limits(&sol.q));
/// # Ok::<(), prospect_ik::IkError>(())
/// ```
pub fn solve(
    chain: &Chain,
    target: &Pose,
    q0: &[Real],
    config: &IkConfig,
) -> Result<IkSolution, IkError> {
    let mut ws = IkWorkspace::new(chain.dof());
    solve_with(chain, target, q0, config, &mut ws)
}

/// [`solve`] with caller-provided buffers.
pub fn solve_with(
    chain: &Chain,
    target: &Pose,
    q0: &[Real],
    config: &IkConfig,
    ws: &mut IkWorkspace,
) -> Result<IkSolution, IkError> {
    config.validate()?;
    chain.check_q(q0)?;
    let finite = target.translation.vector.iter().all(|x| x.is_finite())
        && target.rotation.coords.iter().all(|x| x.is_finite());
    if !finite {
        return Err(IkError::NonFinite {
            what: "target pose".into(),
        });
    }
    ws.resize(chain.dof());
    let target_frame = Frame::from_pose(target);
    let found = search(chain, &target_frame, q0, config, ws);
    if found.converged {
        let mut q = ws.q.clone();
        wrap_continuous(chain, &mut q, q0);
        return Ok(IkSolution {
            q,
            position_error: found.position2.sqrt(),
            orientation_error: found.orientation2.sqrt(),
            iterations: found.iterations,
            restarts: found.restarts,
        });
    }
    let mut best_q = ws.best_q.clone();
    wrap_continuous(chain, &mut best_q, q0);
    Err(IkError::NotConverged {
        position_error: found.position2.sqrt(),
        orientation_error: found.orientation2.sqrt(),
        iterations: found.iterations,
        restarts: found.restarts,
        best_q,
    })
}

/// What [`search`] found: a solution in `ws.q` (`converged`) or the best
/// configuration in `ws.best_q`, with its squared errors.
struct Found {
    converged: bool,
    position2: Real,
    orientation2: Real,
    iterations: usize,
    restarts: usize,
}

dispatch! {
    /// The restart loop of [`solve_with`] on validated inputs.
    fn search(
        chain: &Chain,
        target: &Frame,
        q0: &[Real],
        config: &IkConfig,
        ws: &mut IkWorkspace,
    ) -> Found => search_body
}

/// The number of variables of the arms the solver is specialised for.
const ARM_DOF: usize = 7;

/// The buffers of one search: the workspace's, or arrays on the stack for
/// a chain of [`ARM_DOF`] variables.
struct Bufs<'a> {
    cols: &'a mut [[Real; 6]],
    free_cols: &'a mut [[Real; 6]],
    q: &'a mut [Real],
    dq: &'a mut [Real],
    best_q: &'a mut [Real],
}

#[inline(always)]
fn search_body<const F: bool>(
    chain: &Chain,
    target: &Frame,
    q0: &[Real],
    config: &IkConfig,
    ws: &mut IkWorkspace,
) -> Found {
    if chain.dof() == ARM_DOF
        && let (Ok(lower), Ok(upper)) = (
            <[Real; ARM_DOF]>::try_from(chain.lower.as_slice()),
            <[Real; ARM_DOF]>::try_from(chain.upper.as_slice()),
        )
    {
        // The same search on arrays: with every length a constant, the
        // loops over variables unroll and lose their bounds checks.
        let mut cols = [[0.0; 6]; ARM_DOF];
        let mut free_cols = [[0.0; 6]; ARM_DOF];
        let mut q = [0.0; ARM_DOF];
        let mut dq = [0.0; ARM_DOF];
        let mut best_q = [0.0; ARM_DOF];
        let bufs = Bufs {
            cols: &mut cols,
            free_cols: &mut free_cols,
            q: &mut q,
            dq: &mut dq,
            best_q: &mut best_q,
        };
        let found = search_core::<F>(chain, target, q0, config, bufs, &lower, &upper);
        ws.q.copy_from_slice(&q);
        ws.best_q.copy_from_slice(&best_q);
        return found;
    }
    let IkWorkspace {
        cols,
        free_cols,
        q,
        dq,
        best_q,
    } = ws;
    let bufs = Bufs {
        cols,
        free_cols,
        q,
        dq,
        best_q,
    };
    search_core::<F>(chain, target, q0, config, bufs, &chain.lower, &chain.upper)
}

#[inline(always)]
fn search_core<const F: bool>(
    chain: &Chain,
    target: &Frame,
    q0: &[Real],
    config: &IkConfig,
    mut ws: Bufs<'_>,
    lower: &[Real],
    upper: &[Real],
) -> Found {
    let lambda2 = config.damping * config.damping;
    let tol_p2 = config.position_tolerance * config.position_tolerance;
    let tol_o2 = config.orientation_tolerance * config.orientation_tolerance;
    for (i, q) in ws.q.iter_mut().enumerate() {
        *q = q0[i].max(lower[i]).min(upper[i]);
    }
    let deadline = config.time_budget.map(|d| Instant::now() + d);
    let mut rng = SplitMix64::new(config.seed);
    let mut iterations = 0;
    let mut best = (Real::INFINITY, Real::INFINITY, Real::INFINITY);
    let mut restarts = 0;
    loop {
        let mut progress_mark = Real::INFINITY;
        let mut progress_at = 0;
        for it in 0..config.max_iterations {
            let frame = fk_jacobian_body::<F>(chain, ws.q, ws.cols);
            let r = residual::<F>(target, &frame);
            iterations += 1;
            if r.position2 <= tol_p2 && r.orientation2 <= tol_o2 {
                return Found {
                    converged: true,
                    position2: r.position2,
                    orientation2: r.orientation2,
                    iterations,
                    restarts,
                };
            }
            let err2 = r.norm2();
            if err2 < best.0 {
                best = (err2, r.position2, r.orientation2);
                ws.best_q.copy_from_slice(ws.q);
            }
            if err2 < progress_mark * config.stall_factor {
                progress_mark = err2;
                progress_at = it;
            } else if it - progress_at >= config.stall_iterations {
                break;
            }
            if !limited_step::<F>(
                &mut ws,
                &r.e,
                lambda2,
                lower,
                upper,
                config.limit_passes,
                config.max_step,
            ) {
                break;
            }
        }
        if restarts >= config.max_restarts || deadline.is_some_and(|d| Instant::now() >= d) {
            break;
        }
        restarts += 1;
        if config.perturb_every > 0 && restarts % config.perturb_every == 0 {
            // Local search around the best configuration so far.
            for (i, q) in ws.q.iter_mut().enumerate() {
                let r = config.perturbation;
                *q = (ws.best_q[i] + rng.uniform(-r, r))
                    .max(lower[i])
                    .min(upper[i]);
            }
        } else {
            random_configuration_into(chain, &mut rng, q0, ws.q);
        }
    }
    Found {
        converged: false,
        position2: best.1,
        orientation2: best.2,
        iterations,
        restarts,
    }
}

/// One damped-least-squares step from `ws.q`, respecting the limits: a
/// variable the step would push past a limit is set onto that limit, its
/// share of the motion is subtracted from the residual, and the remaining
/// variables are solved again (up to `passes` times), so redundant joints
/// make up for the clamped ones instead of the step being cut short.
#[inline(always)]
fn limited_step<const F: bool>(
    ws: &mut Bufs<'_>,
    e: &[Real; 6],
    lambda2: Real,
    lower: &[Real],
    upper: &[Real],
    passes: usize,
    max_step: Real,
) -> bool {
    if !dls_step::<F>(ws.cols, e, lambda2, ws.dq) {
        return false;
    }
    let mut copied = false;
    let mut e = *e;
    // The step is linear in e: shrinking both keeps them consistent.
    let largest = ws.dq.iter().fold(0.0, |m: Real, d| m.max(d.abs()));
    if largest > max_step {
        let f = max_step / largest;
        ws.dq.iter_mut().for_each(|d| *d *= f);
        e.iter_mut().for_each(|x| *x *= f);
    }
    for _ in 0..passes {
        let mut violated = false;
        for i in 0..ws.q.len() {
            let target = ws.q[i] + ws.dq[i];
            let bound = if target < lower[i] {
                lower[i]
            } else if target > upper[i] {
                upper[i]
            } else {
                continue;
            };
            if !copied {
                ws.free_cols.copy_from_slice(ws.cols);
                copied = true;
            }
            let fixed = bound - ws.q[i];
            let c = &mut ws.free_cols[i];
            for k in 0..6 {
                e[k] -= fixed * c[k];
            }
            *c = [0.0; 6];
            ws.q[i] = bound;
            violated = true;
        }
        if !violated {
            break;
        }
        if !dls_step::<F>(ws.free_cols, &e, lambda2, ws.dq) {
            return false;
        }
        // Variables set onto a limit have zero columns, hence zero steps.
    }
    for (i, q) in ws.q.iter_mut().enumerate() {
        *q = (*q + ws.dq[i]).max(lower[i]).min(upper[i]);
    }
    true
}

/// Draws a configuration uniformly within the limits; continuous and
/// unbounded rotations in [−π, π), unbounded translations within 1 m of `q0`.
pub(crate) fn random_configuration_into(
    chain: &Chain,
    rng: &mut SplitMix64,
    q0: &[Real],
    out: &mut [Real],
) {
    for (i, q) in out.iter_mut().enumerate() {
        let (lo, hi) = (chain.lower[i], chain.upper[i]);
        let rotational = chain
            .variables()
            .get(i)
            .is_some_and(|v| v.kind != JointKind::Prismatic);
        let center = q0.get(i).copied().unwrap_or(0.0);
        *q = match (lo.is_finite(), hi.is_finite()) {
            (true, true) => rng.uniform(lo, hi),
            (true, false) => rng.uniform(lo, lo + if rotational { 2.0 * PI } else { 1.0 }),
            (false, true) => rng.uniform(hi - if rotational { 2.0 * PI } else { 1.0 }, hi),
            (false, false) if rotational => rng.uniform(-PI, PI),
            (false, false) => rng.uniform(center - 1.0, center + 1.0),
        };
    }
}

/// Wraps each continuous variable to within π of the seed's value.
fn wrap_continuous(chain: &Chain, q: &mut [Real], q0: &[Real]) {
    for (i, v) in chain.variables().iter().enumerate() {
        if v.kind == JointKind::Continuous
            && let (Some(x), Some(&c)) = (q.get_mut(i), q0.get(i))
        {
            let d = *x - c;
            *x = c + (d - (2.0 * PI) * (d / (2.0 * PI)).round());
        }
    }
}
