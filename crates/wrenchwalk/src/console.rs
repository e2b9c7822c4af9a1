//! The program's one way to stdout and stderr. `println!` panics when the reader has gone
//! (`wrenchwalk walk | head -1`); here a closed stdout is an ordinary outcome: the program stops
//! quietly with [`CLOSED_PIPE_EXIT`], as a program killed by `SIGPIPE` would.

use std::io::{ErrorKind, Write};

/// The exit code when stdout was closed before everything was written: 128 + 13 (`SIGPIPE`),
/// what a shell reports for `cat` or `seq` stopped the same way, so scripts see the usual code
/// (`set -o pipefail` notices the cut, plain pipelines do not). Files under `--out` are complete
/// by then: the program writes them before it prints.
pub(crate) const CLOSED_PIPE_EXIT: u8 = 141;

/// Why printing stopped.
#[derive(Debug)]
pub(crate) enum PrintError {
    /// The reader closed the pipe: stop quietly.
    Closed,
    /// Any other failure (a full disk, say), with its cause.
    Failed(std::io::Error),
}

/// Writes `text` and a newline to stdout, and flushes.
pub(crate) fn print(text: &str) -> Result<(), PrintError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.write_all(b"\n"))
        .and_then(|()| out.flush())
        .map_err(|e| match e.kind() {
            ErrorKind::BrokenPipe => PrintError::Closed,
            _ => PrintError::Failed(e),
        })
}

/// Writes what loading the robot changed in its URDF (a repaired inertia, say) to stderr, one
/// `warning: <file>: <text>` line each; the command goes on.
pub(crate) fn robot_warnings(urdf: &std::path::Path, robot: &wrenchwalk_kinematics::Robot) {
    for w in robot.warnings() {
        eprint(&format!("warning: {}: {w}", urdf.display()));
    }
}

/// Writes `text` and a newline to stderr. Where stderr itself is gone there is nobody left to
/// tell, so its failures are ignored.
pub(crate) fn eprint(text: &str) {
    let mut err = std::io::stderr().lock();
    let _ = err
        .write_all(text.as_bytes())
        .and_then(|()| err.write_all(b"\n"))
        .and_then(|()| err.flush());
}
