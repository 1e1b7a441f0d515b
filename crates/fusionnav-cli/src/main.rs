//! `fusionnav`: plan, simulate and compare robot navigation on occupancy-grid maps.
//!
//! Exit codes: the table of [`exit`], the same for every command.

mod args;
mod baselines;
mod cmd;
mod config;
mod exit;
mod output;
mod outputs;

use clap::Parser;
use std::process::ExitCode;

/// Exit code of `plan` when no path exists ([`exit::Exit::NoPath`]).
pub const EXIT_NO_PATH: u8 = exit::Exit::NoPath as u8;

/// Exit code of `simulate` when the robot did not reach the goal ([`exit::Exit::NotReached`]).
pub const EXIT_NOT_REACHED: u8 = exit::Exit::NotReached as u8;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    match cmd::run(cli) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {}", exit::message(&err));
            exit::code_of(&err).into()
        }
    }
}
