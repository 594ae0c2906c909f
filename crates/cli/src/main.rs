//! The `prospect` command line. Library crates compute; this crate parses
//! arguments, prints tables or JSON, draws progress bars and maps errors to
//! exit codes: 0 on success, 2 for bad input (with a one-line `error: ...`),
//! 1 for anything else.

#![recursion_limit = "256"] // the bench's one json! of every figure

mod args;
mod bench;
mod commands;
mod feasibility;
mod output;
mod record;
mod report;
mod robot_check;
mod scenes;
mod suite;

use std::process::ExitCode;

/// mimalloc (version 2) instead of the system allocator: a rollout builds
/// and drops many small task-tree nodes, designators and failures, and
/// glibc's malloc spent about a quarter of a rollout's time on them
/// (measured with perf on the breakfast scene). ARCHITECTURE.md,
/// "Allocation", says why version 2.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use clap::Parser;

fn main() -> ExitCode {
    quiet_on_closed_pipe();
    let cli = args::Cli::parse();
    // The main thread is one of the global pool's threads (as many as
    // RAYON_NUM_THREADS or the cores): a projection or an experiment started
    // here runs on it and the others, instead of handing its work to a pool
    // thread and waiting (which, for one projection, costs the pool's start
    // and a wake-up of the order of the projection itself).
    if let Err(e) = rayon::ThreadPoolBuilder::new()
        .use_current_thread()
        .build_global()
    {
        eprintln!("error: cannot start the thread pool: {e}");
        return ExitCode::from(2);
    }
    match commands::dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::from(2)
        }
    }
}

/// `e` and its causes on one line, each cause once: errors that print their
/// source themselves (`WorldError::Io` does) would otherwise repeat it.
fn one_line(e: &anyhow::Error) -> String {
    let mut line = e.to_string();
    for cause in e.chain().skip(1) {
        let cause = cause.to_string();
        if !line.contains(&cause) {
            line.push_str(": ");
            line.push_str(&cause);
        }
    }
    line.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `prospect ... | head` closes stdout early: like other Unix tools, stop
/// quietly then instead of reporting a panic of `println!`.
fn quiet_on_closed_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.starts_with("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(0);
        }
        default(info);
    }));
}

#[cfg(test)]
mod tests {
    /// The kilobytes of this process's memory in transparent huge pages.
    fn anon_huge_kb() -> u64 {
        std::fs::read_to_string("/proc/self/smaps_rollup")
            .unwrap_or_default()
            .lines()
            .find_map(|l| l.strip_prefix("AnonHugePages:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .unwrap_or(0)
    }

    /// Regression: mimalloc asked the kernel for transparent huge pages, and
    /// the first touch of each 2 MiB page stalled a rollout while the kernel
    /// zeroed it (ARCHITECTURE.md, "Allocation"). Where the kernel makes
    /// huge pages only when asked (`madvise`, as on this machine), the
    /// allocator must not ask; elsewhere the test has nothing to check.
    #[test]
    fn the_allocator_asks_for_no_transparent_huge_pages() {
        let mode = std::fs::read_to_string("/sys/kernel/mm/transparent_hugepage/enabled")
            .unwrap_or_default();
        if !mode.contains("[madvise]") {
            return;
        }
        // 256 MiB through the global allocator, every page touched.
        let blocks: Vec<Vec<u8>> = (0..256).map(|_| vec![1u8; 1 << 20]).collect();
        let huge = anon_huge_kb();
        assert!(blocks.iter().all(|b| b[b.len() - 1] == 1));
        assert_eq!(huge, 0, "{huge} kB of this process are in huge pages");
    }
}
