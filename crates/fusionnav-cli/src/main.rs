//! `fusionnav`: plan, simulate and compare robot navigation on occupancy-grid maps.
//!
//! Exit codes: 0 success; 1 bad input or a failed check (the message names the file, line, key
//! or cell); 2 bad command line; 3 no path exists (an answer, not a fault); 4 a simulated
//! episode ended without reaching the goal.

mod args;
mod baselines;
mod cmd;
mod output;

use clap::Parser;
use std::process::ExitCode;

/// Exit code of `plan` when no path exists.
pub const EXIT_NO_PATH: u8 = 3;

/// Exit code of `simulate` when the robot did not reach the goal.
pub const EXIT_NOT_REACHED: u8 = 4;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    match cmd::run(cli) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}
