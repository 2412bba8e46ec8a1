//! Standard output as every subcommand writes its report to it.

use std::io::{self, StdoutLock, Write};

/// Standard output, locked for the subcommand, whose write errors say that they are standard
/// output's (`cannot write to standard output: No space left on device (os error 28)` under
/// `> file` on a full disk) and keep their kind, so that a closed pipe still ends quietly
/// ([`Failure::is_broken_pipe`](crate::failure::Failure::is_broken_pipe)).
pub struct Stdout(StdoutLock<'static>);

/// Standard output for a subcommand's report.
pub fn stdout() -> Stdout {
    Stdout(io::stdout().lock())
}

/// What the errors of [`Stdout`] begin with.
const WHAT: &str = "cannot write to standard output";

/// The error `e` of a write to standard output, saying so (once: a buffer over [`Stdout`]
/// may hand back an error it already named).
fn named(e: io::Error) -> io::Error {
    if e.to_string().starts_with(WHAT) {
        return e;
    }
    io::Error::new(e.kind(), format!("{WHAT}: {e}"))
}

impl Write for Stdout {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0.write(buf).map_err(named)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.0.write_all(buf).map_err(named)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.0.flush().map_err(named)
    }
}
