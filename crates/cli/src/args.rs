//! The command line: what `prospect --help` teaches.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Fast plan projection for mobile manipulation robots.
///
/// prospect runs a general transport plan ("bring the milk to the table")
/// several times in a fast geometric copy of the robot's belief state, picks
/// the best successful parameterisation (base poses, arm, grasp) with a cost
/// function, and executes it. Without --scene, every command uses the
/// built-in breakfast scene: a PR2 in a kitchen modelled on the IAI kitchen,
/// transporting milk, cup, breakfast cereal, bowl and spoon to the table.
#[derive(Debug, Parser)]
#[command(name = "prospect", version, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// One scenario run in simulated reality: every object transported, a
    /// summary table like the paper's "one scenario run" and the task tree.
    Run(RunArgs),
    /// Projection only: every rollout of one object's fetch and deliver, with
    /// its parameters, failures, cost and wall time, and the choice.
    Project(ProjectArgs),
    /// The paper's breakfast experiment: N runs without projection and N with,
    /// the four tables and a summary of Figure 7 with 95% confidence intervals.
    Experiment(ExperimentArgs),
    /// Measure the headline figures (kinematics, collision, forks, rollouts).
    Bench(BenchArgs),
    /// Whether each transport of a scene can be done at all: an exhaustive
    /// search over base poses, arms, grasps and torso heights in the belief
    /// without noise, independent of the plans' sampling (docs/feasibility.md).
    Feasibility(FeasibilityArgs),
    /// Robot description files (docs/adding-a-robot.md).
    #[command(subcommand)]
    Robot(RobotCommand),
    /// Scene suites: generated kitchens (docs/generated-kitchens.md).
    #[command(subcommand)]
    Scenes(ScenesCommand),
    /// Print the task trees of a recording (`--record FILE.mcap`): indented,
    /// with statuses and failures.
    Tree(TreeArgs),
    /// Run an introspection query on the task trees of a recording, e.g.
    /// 'action_subtask(P, fetching, T, A), task_outcome(T, succeeded)'.
    Query(QueryArgs),
    /// Run an experiment and write a self-contained HTML report: tables,
    /// Figure-7 bar charts with confidence intervals, a map of the base
    /// poses tried, and the task tree of one run; with --suite, the runs of
    /// `prospect suite` as a page (a row per scene, pooled rows, a
    /// success-rate chart per scene).
    Report(ReportArgs),
    /// The experiment on every scene file under the paths (a directory of
    /// generated kitchens, or hand-written scenes): a row per scene with
    /// the success rates and failures without and with projection,
    /// projection's found rate, its fidelity and wall time, then pooled
    /// rows with 95% intervals.
    ///
    /// Scenes run on every core at once. For projection's wall time on one
    /// thread, run with RAYON_NUM_THREADS=1: with --projection-threads 1
    /// the projections of every scene queue on one shared thread, and their
    /// wall time includes the queue.
    Suite(SuiteArgs),
}

/// `prospect suite PATH...`.
#[derive(Debug, Args)]
pub struct SuiteArgs {
    /// Scene files, or directories searched (recursively) for them.
    #[arg(required = true, value_name = "PATH")]
    pub paths: Vec<PathBuf>,
    /// Scenario runs each way (without and with projection), per scene.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub runs: u32,
    /// The experiment's seed (the same for every scene).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print the report as JSON (`scenes`, `pooled`) instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub projection: ProjectionArgs,
}

/// `prospect robot ...`.
#[derive(Debug, Subcommand)]
pub enum RobotCommand {
    /// Load a robot description and its URDF and report the chains, tool
    /// frames, joint limits, collision shapes and the self-collision pairs in
    /// the park pose; a description with problems exits 2.
    Check(RobotCheckArgs),
}

/// `prospect scenes ...`.
#[derive(Debug, Subcommand)]
pub enum ScenesCommand {
    /// Write N procedurally generated kitchens as scene files: counters
    /// along the walls (some with a sink), tall cabinets, islands, tables;
    /// 3 to 6 objects on the counters (near the edge, deep, near a wall,
    /// beside the sink) to go to tables, islands or other counters. Each
    /// scene is a DIR/kitchen_NNN.toml (run it with `prospect run --scene`)
    /// and its environment DIR/kitchen_NNN.urdf; the object models are
    /// copied to DIR/objects/. Every scene passes the scene loader's checks
    /// (candidates that do not are drawn again), and the same --seed gives
    /// byte-identical files. Example:
    /// `prospect scenes generate --count 50 --seed 1 --out suite`.
    Generate(ScenesGenerateArgs),
}

/// `prospect scenes generate`.
#[derive(Debug, Args)]
pub struct ScenesGenerateArgs {
    /// How many scenes to write (at least 1).
    #[arg(long, value_name = "N")]
    pub count: u64,
    /// Seed of the suite: the same seed writes the same files.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Folder to write into (created if missing; files of the same names are replaced).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Robot description (TOML, docs/robot-description.md): its footprint
    /// sets the passages' width, its gripper the grasps. Default: the
    /// built-in PR2, copied to DIR/robots/pr2/.
    #[arg(long, value_name = "DESCRIPTION.toml")]
    pub robot: Option<PathBuf>,
    /// Candidates drawn per scene before giving up.
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub max_attempts: u32,
    /// Print JSON for scripts instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Keep the scenes whose transports the feasibility oracle finds
    /// infeasible, instead of drawing again: to measure how many transports
    /// of a robot's kitchens are feasible at all (`prospect suite` reports
    /// them). Such a suite is not a valid one.
    #[arg(long)]
    pub keep_infeasible: bool,
}

/// `prospect robot check`.
#[derive(Debug, Args)]
pub struct RobotCheckArgs {
    /// The robot description (TOML, see docs/robot-description.md); it names its URDF.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Print JSON for scripts instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// `prospect feasibility`.
#[derive(Debug, Args)]
#[command(
    after_help = "A transport is feasible when, for one arm and grasp, a base pose \
on the reachable floor exists from which the pick (pre-grasp, grasp, lift) is reachable by \
IK and free of collisions, and a base pose from which the place (pre-place, place, retreat) \
is, with the object in the hand. Example: prospect feasibility --scene \
assets/scenes/breakfast_tiago.toml --json"
)]
pub struct FeasibilityArgs {
    /// Scene file (TOML, see docs/scene.md); the built-in breakfast scene if omitted.
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// Print JSON for scripts instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Spacing of the grid of base positions around the object and the
    /// target (at least 0.01; finer is slower).
    #[arg(long, value_name = "METRES", default_value_t = 0.05, value_parser = metres)]
    pub grid_step: f64,
    /// Step of the base headings at each position (at least 1).
    #[arg(long, value_name = "DEGREES", default_value_t = 15.0, value_parser = degrees)]
    pub yaw_step_deg: f64,
    /// Step of the torso heights through the torso joint's range (at least 0.005).
    #[arg(long, value_name = "METRES", default_value_t = 0.05, value_parser = metres)]
    pub torso_step: f64,
    /// Accept a key pose only if it stays reachable with the target moved
    /// this far in each horizontal direction, as projection's --pose-margin
    /// does (0: any reachable pose).
    #[arg(long, value_name = "METRES", default_value_t = 0.0, value_parser = metres)]
    pub pose_margin: f64,
}

/// Parses an angle step: a finite number of degrees, 1 to 360.
fn degrees(s: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|e| format!("{e}"))?;
    if v.is_finite() && (1.0..=360.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "{v} is not an angle step (a number of degrees, 1 to 360)"
        ))
    }
}

/// `prospect tree`.
#[derive(Debug, Args)]
pub struct TreeArgs {
    /// The recording (MCAP).
    #[arg(value_name = "FILE.mcap")]
    pub file: PathBuf,
    /// Only the streams whose name contains this (e.g. `reality`, `rollout_2`).
    #[arg(long, value_name = "TEXT")]
    pub stream: Option<String>,
    /// Colour the statuses: auto (on a terminal, unless NO_COLOR is set), always, never.
    #[arg(long, value_enum, default_value_t = ColorArg::Auto)]
    pub color: ColorArg,
}

/// `prospect query`.
#[derive(Debug, Args)]
pub struct QueryArgs {
    /// The recording (MCAP).
    #[arg(value_name = "FILE.mcap")]
    pub file: PathBuf,
    /// The query, in the introspection query language (see `prospect_introspect`).
    #[arg(value_name = "QUERY")]
    pub query: String,
    /// Only the streams whose name contains this.
    #[arg(long, value_name = "TEXT")]
    pub stream: Option<String>,
    /// Print JSON for scripts instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// `prospect report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Scene file (TOML); the built-in breakfast scene if omitted.
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// A suite instead of one scene: scene files, or directories searched
    /// (recursively) for them, as `prospect suite` takes them; the page has
    /// a row per scene, the pooled rows and a success-rate chart per scene.
    #[arg(long, value_name = "PATH", num_args = 1.., conflicts_with = "scene")]
    pub suite: Vec<PathBuf>,
    /// Scenario runs each way (per scene with --suite).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub runs: u32,
    /// Seed of the experiment.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub projection: ProjectionArgs,
    /// Where to write the HTML page.
    #[arg(short = 'o', long = "output", value_name = "FILE.html")]
    pub output: PathBuf,
}

/// When `prospect tree` colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ColorArg {
    /// On a terminal, unless NO_COLOR is set.
    Auto,
    /// Always.
    Always,
    /// Never.
    Never,
}

/// Options every scenario command shares.
#[derive(Debug, Args)]
pub struct SceneArgs {
    /// Scene file (TOML, see docs/scene.md); the built-in breakfast scene if omitted.
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// Seed of the run: the same seed gives the same result on any number of threads.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print JSON for scripts instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// `prospect run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Project each object's fetch and deliver before executing it.
    #[arg(long = "projection")]
    pub project: bool,
    #[command(flatten)]
    pub projection: ProjectionArgs,
    /// Do not print the task tree.
    #[arg(long)]
    pub no_tree: bool,
    /// Record the run (reality and every rollout) to this MCAP file for Foxglove.
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
}

/// `prospect project`.
#[derive(Debug, Args)]
pub struct ProjectArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Object (its name in the scene) whose fetch and deliver is projected.
    #[arg(long, default_value = "milk")]
    pub object: String,
    #[command(flatten)]
    pub projection: ProjectionArgs,
    /// Also print the task tree of this rollout.
    #[arg(long, value_name = "INDEX")]
    pub tree: Option<usize>,
    /// Record every rollout to this MCAP file for Foxglove.
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
}

/// `prospect experiment`.
#[derive(Debug, Args)]
pub struct ExperimentArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Scenario runs each way (without and with projection).
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..=10_000_000))]
    pub runs: u32,
    #[command(flatten)]
    pub projection: ProjectionArgs,
    /// Record the first --record-runs runs (each way) to this MCAP file.
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
    /// How many runs (each way) --record records.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1_000), requires = "record")]
    pub record_runs: u32,
    /// Also run the same seeds with projection and the re-projection policy
    /// (threshold --reproject, else 0.02 m) and report them as a third way,
    /// beside the paper's policy.
    #[arg(long)]
    pub with_reprojection: bool,
}

/// How projection runs.
#[derive(Debug, Args)]
pub struct ProjectionArgs {
    /// Rollouts per projection batch (the paper: 4; at most 1000).
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=1_000))]
    pub rollouts: u32,
    /// While no rollout has succeeded, project further batches up to this
    /// many rollouts in all (set it to --rollouts for the paper's single
    /// batch; at most 10000).
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub max_rollouts: u32,
    /// Cost function that ranks successful rollouts.
    #[arg(long, value_enum, default_value_t = CostArg::Distance)]
    pub cost: CostArg,
    /// Re-project before grasping when re-perception moved the object by more
    /// than this many metres (or flipped its axis); off by default (the paper's policy).
    #[arg(long, value_name = "METRES", value_parser = metres)]
    pub reproject: Option<f64>,
    /// Rollouts accept a key pose only if it stays reachable with the target
    /// moved this many metres in each horizontal direction (the expected error
    /// of perception and base placement); 0 accepts any reachable pose (the paper).
    #[arg(long, value_name = "METRES", default_value_t = 0.05, value_parser = metres)]
    pub pose_margin: f64,
    /// A wall-clock budget for each projection, in milliseconds: rollouts
    /// still running then stop at their next motion, and the best rollout
    /// that succeeded in time is chosen (none: the plan reasons on its own).
    /// Off by default: then the result depends on the seed only, not on the
    /// machine.
    #[arg(long, value_name = "MS", value_parser = milliseconds)]
    pub deadline_ms: Option<f64>,
    /// Each projection runs its rollouts on a pool of this many threads
    /// (default: rayon's, one thread per core, or RAYON_NUM_THREADS). 1
    /// runs them one after the other. Without --deadline-ms no result
    /// depends on it.
    #[arg(long = "projection-threads", value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,
}

/// Parses a time budget: a finite number of milliseconds, not negative, at
/// most a day.
fn milliseconds(s: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|e| format!("{e}"))?;
    if v.is_finite() && (0.0..=86_400_000.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "{v} is not a time budget (a finite number of milliseconds, 0 to 86400000)"
        ))
    }
}

/// Parses a distance: a finite number of metres, not negative.
fn metres(s: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|e| format!("{e}"))?;
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(format!(
            "{v} is not a distance (a finite number of metres >= 0)"
        ))
    }
}

/// `prospect bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Print JSON for scripts instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Number of IK targets (seeded random reachable tool poses).
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub targets: u32,
    /// Seed of the generated inputs.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Projections of 4 rollouts per breakfast object, each timed on one
    /// thread and on the pool: more give tighter medians of the rollout and
    /// parallel figures.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub projections: u32,
    /// Untimed runs of each projection before each way (one thread, all
    /// cores) is timed, back to back the same way.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    pub warmups: u32,
}

/// The cost functions the CLI offers (Rust and Python users can pass any).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CostArg {
    /// The paper's heuristic: length of the route current base → pick base → place base, with turning.
    Distance,
    /// The fewest failures in the rollout.
    Failures,
}
