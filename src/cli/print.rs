//! `print`: how the subcommands print, and what a closed stdout means.
//!
//! A reader that goes away early (`raytracer parse f.cfg --json | head`) closes the pipe, and
//! writing to stdout then fails with "broken pipe". That is no failure of the command: `print`
//! turns it into `StdoutClosed`, on which `cli::main` ends quietly with exit code 0, as the
//! reader asked for no more. Diagnostics go to stderr through `eprint`, which drops what a
//! closed stderr cannot take (there is nowhere left to report it).

use std::io::{ErrorKind, Write};

/// stdout was closed by its reader.
#[derive(Debug, thiserror::Error)]
#[error("stdout was closed")]
pub struct StdoutClosed;

/// Writes `text` to stdout and flushes it.
pub fn print(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(err) if err.kind() == ErrorKind::BrokenPipe => Err(StdoutClosed.into()),
        Err(err) => Err(anyhow::Error::new(err).context("cannot write to stdout")),
    }
}

/// Writes `text` to stderr; a closed or failing stderr is ignored.
pub fn eprint(text: &str) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_all(text.as_bytes()).and_then(|()| err.flush());
}
