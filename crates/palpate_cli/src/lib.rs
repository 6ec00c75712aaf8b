//! The `palpate` binary's commands, as library functions the binary (and
//! tests) call: each returns its output text and an [`Outcome`], or a
//! [`CliError`] for input it cannot use.
//!
//! Exit codes (set by `main.rs`): 0 all well, 1 problems found (`check`;
//! `grasp`: no grasp found),
//! 2 unusable input (message on stderr, nothing run), 3 the run completed
//! but an output file could not be written (the table is printed all the
//! same), 130 interrupted by SIGINT or SIGTERM (the partial table is
//! printed; the journal holds the finished trials).

pub mod check;
pub mod compare;
pub mod fk;
pub mod grasp;
pub mod merge;
pub mod package_path;
pub mod plot;
pub mod progress;
pub mod quality;
pub mod trial;
pub mod trials;

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// Set by the binary's SIGINT/SIGTERM handler: runs start no new trial once
/// it is set.
pub static STOP: AtomicBool = AtomicBool::new(false);

/// How a command ended when it could run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Everything is well (exit code 0).
    Ok,
    /// The command ran and found problems it reported (exit code 1).
    ProblemsFound,
    /// The run completed, but an output file could not be written (exit
    /// code 3).
    OutputFailed,
    /// A signal stopped the run; the output is partial (exit code 130, as
    /// a shell reports SIGINT).
    Interrupted,
}

impl Outcome {
    /// The process exit code.
    #[must_use]
    pub fn exit_code(self) -> u8 {
        match self {
            Self::Ok => 0,
            Self::ProblemsFound => 1,
            Self::OutputFailed => 3,
            Self::Interrupted => 130,
        }
    }
}

/// Input a command cannot use (exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A file could not be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file (`-` for standard input).
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The input is malformed; the message names the file and what is
    /// wrong.
    #[error("{0}")]
    BadInput(String),
}

impl CliError {
    /// The exit code of this error.
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        2
    }
}

/// Reads a file, or standard input for `-`.
pub fn read_input(path: &Path) -> Result<String, CliError> {
    let result = if path == Path::new("-") {
        std::io::read_to_string(std::io::stdin())
    } else {
        std::fs::read_to_string(path)
    };
    result.map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })
}
