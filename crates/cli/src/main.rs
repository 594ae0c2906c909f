//! The `prospect` command line. Library crates compute; this crate parses
//! arguments, prints tables or JSON, draws progress bars and maps errors to
//! exit codes: 0 on success, 2 for bad input (with a one-line `error: ...`),
//! 1 for anything else.

mod args;
mod bench;
mod commands;
mod output;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    match commands::dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let message = format!("{e:#}").replace('\n', " ");
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
