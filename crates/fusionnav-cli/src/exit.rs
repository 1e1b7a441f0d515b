//! Exit codes: one table, the same for every command.
//!
//! | code | meaning |
//! |---|---|
//! | 0 | success |
//! | 1 | bad input (the message names the file and line, the key, or the cell), a limit of the input exceeded, or a failed check (`scen` queries off their optimum) |
//! | 2 | bad command line: unknown flags, and values the command checks itself (a cell outside the map, an output path that cannot be written, a budget flag exceeded) |
//! | 3 | no path exists (`plan`: an answer, not a fault) |
//! | 4 | a simulated episode did not reach the goal (`simulate`, `compare`, `tune`) |

use std::fmt;
use std::process::ExitCode;

/// The exit codes of the table above.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// 0: success.
    Success = 0,
    /// 1: bad input or a failed check.
    Failure = 1,
    /// 2: bad command line.
    Usage = 2,
    /// 3: no path exists.
    NoPath = 3,
    /// 4: an episode did not reach the goal.
    NotReached = 4,
}

impl From<Exit> for ExitCode {
    fn from(e: Exit) -> ExitCode {
        ExitCode::from(e as u8)
    }
}

/// An error in the command line (exit 2) found by the command itself.
#[derive(Debug)]
pub struct Usage(pub String);

impl fmt::Display for Usage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Usage {}

/// A [`Usage`] error from a format string: `return Err(usage!("--x {v}: ..."))`.
#[macro_export]
macro_rules! usage {
    ($($t:tt)*) => {
        anyhow::Error::new($crate::exit::Usage(format!($($t)*)))
    };
}

/// The exit code of an error: [`Exit::Usage`] when a [`Usage`] error is in its chain.
pub fn code_of(err: &anyhow::Error) -> Exit {
    if err.chain().any(|e| e.is::<Usage>()) {
        Exit::Usage
    } else {
        Exit::Failure
    }
}

/// The message of an error and its causes, each printed once: a cause whose text the message
/// already holds (an OS error a file error also shows) is left out.
pub fn message(err: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in err.chain() {
        let s = cause.to_string();
        if text.contains(&s) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&s);
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use anyhow::Context;

    #[test]
    fn causes_once_and_usage_code() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file");
        let e = Err::<(), _>(io)
            .context("x.map: No such file")
            .context("cannot read x.map")
            .unwrap_err();
        assert_eq!(message(&e), "cannot read x.map: x.map: No such file");
        assert_eq!(code_of(&e), Exit::Failure);
        let u = usage!("--start 9,9: outside").context("plan");
        assert_eq!(code_of(&u), Exit::Usage);
    }
}
