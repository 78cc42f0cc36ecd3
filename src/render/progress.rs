//! `Progress`: what a render has done so far and whether it should stop, shared between the
//! render (which raises the counters), a thread that draws progress, and a Ctrl-C handler (which
//! sets the cancel flag). Both backends report through it the same way. Plain atomics: no
//! locks, so a signal handler or a browser's event loop can touch it.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Counters of a render in progress and its cancel flag. The counters only grow: a renderer
/// called several times with one `Progress` adds to them.
#[derive(Debug, Default)]
pub struct Progress {
    paths: AtomicU64,
    passes: AtomicU64,
    cancel: AtomicBool,
}

impl Progress {
    pub fn new() -> Progress {
        Progress::default()
    }

    /// Asks the render to stop at the end of the current pass. The result then holds the
    /// passes completed, so every pixel holds the same samples.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether `cancel` was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Paths (pixel samples) traced so far, counted as they finish, within passes too.
    pub fn paths(&self) -> u64 {
        self.paths.load(Ordering::Relaxed)
    }

    /// Passes completed so far: a pass adds the same samples to every pixel of the region.
    pub fn passes(&self) -> u64 {
        self.passes.load(Ordering::Acquire)
    }

    /// Counts `paths` more paths traced (by a backend).
    pub fn add_paths(&self, paths: u64) {
        self.paths.fetch_add(paths, Ordering::Relaxed);
    }

    /// Counts one more pass completed (by a backend).
    pub fn finish_pass(&self) {
        self.passes.fetch_add(1, Ordering::Release);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counters_grow_and_cancel_sticks() {
        let p = Progress::new();
        assert!(!p.is_cancelled() && p.paths() == 0 && p.passes() == 0);
        p.add_paths(10);
        p.add_paths(5);
        p.finish_pass();
        p.cancel();
        assert_eq!((p.paths(), p.passes(), p.is_cancelled()), (15, 1, true));
    }
}
