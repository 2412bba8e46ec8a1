//! Why a subcommand failed, as one readable line and an exit code.

use std::fmt;

use encroute::fault::{push_cause, Fault};

/// The exit codes of `plan` (documented in `plan --help` and the README).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// 1: an internal error or anything not covered below.
    Internal = 1,
    /// 2: the command line is wrong (clap's own code for usage errors, also used for option
    /// values only the command can check, such as an unknown object class).
    Usage = 2,
    /// 3: a chart could not be read (missing file, not S-57, malformed data).
    Chart = 3,
    /// 4: the grid could not be built (region outside the charts, cell size too small for the
    /// memory limit, no coverage).
    Grid = 4,
    /// 5: no route: an endpoint is blocked or outside the grid, or the goal is unreachable.
    Route = 5,
    /// 6: an output file could not be written.
    Output = 6,
    /// 7: a route check found a danger in a leg's corridor or a leg outside every chart's
    /// coverage (`plan check`, `plan route --check`; with `--strict`, a warning too).
    NotClean = 7,
}

impl From<Fault> for Exit {
    /// The exit code of a kind of failure ([`Fault::exit_code`] is the documented number).
    fn from(fault: Fault) -> Self {
        match fault {
            Fault::Option => Exit::Usage,
            Fault::Chart => Exit::Chart,
            Fault::Grid => Exit::Grid,
            Fault::Endpoint | Fault::NoRoute => Exit::Route,
            Fault::Output => Exit::Output,
            _ => Exit::Internal,
        }
    }
}

/// A failed subcommand: the exit code and the error with its causes.
#[derive(Debug)]
pub struct Failure {
    /// The exit code.
    pub exit: Exit,
    /// What went wrong; printed with its causes joined by ": ".
    pub error: anyhow::Error,
}

impl Failure {
    /// A failure with the given exit code.
    pub fn new(exit: Exit, error: impl Into<anyhow::Error>) -> Self {
        Self {
            exit,
            error: error.into(),
        }
    }

    /// A failure from a message.
    pub fn msg(exit: Exit, message: impl fmt::Display) -> Self {
        Self::new(exit, anyhow::anyhow!("{message}"))
    }

    /// A usage failure from a message.
    pub fn usage(message: impl fmt::Display) -> Self {
        Self::msg(Exit::Usage, message)
    }

    /// The same failure headed by `context` (`start 2 of 3: …`), with the same exit code.
    pub fn context(self, context: impl fmt::Display + Send + Sync + 'static) -> Self {
        Self {
            exit: self.exit,
            error: self.error.context(context),
        }
    }

    /// True when the failure is a closed pipe on stdout (e.g. `plan features … | head`): the
    /// reader has what it wanted, so `plan` ends quietly.
    pub fn is_broken_pipe(&self) -> bool {
        self.error.chain().any(|e| {
            e.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
        })
    }
}

impl fmt::Display for Failure {
    /// One line, as the library words every error ([`encroute::fault::one_line`]): the error
    /// and its causes joined by ": " (a cause whose text the line already holds is left out),
    /// line breaks folded to spaces.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut line = String::new();
        for cause in self.error.chain() {
            push_cause(&mut line, &cause.to_string());
        }
        f.write_str(&line.replace(['\n', '\r'], " "))
    }
}

/// Attaches an exit code to any error.
pub trait OrExit<T> {
    /// Maps the error to a [`Failure`] with exit code `exit`.
    fn or_exit(self, exit: Exit) -> Result<T, Failure>;
}

impl<T, E: Into<anyhow::Error>> OrExit<T> for Result<T, E> {
    fn or_exit(self, exit: Exit) -> Result<T, Failure> {
        self.map_err(|e| Failure::new(exit, e))
    }
}
