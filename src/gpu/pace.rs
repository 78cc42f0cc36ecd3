//! How long the device takes per path, measured from the submissions it completes (by their
//! timestamp queries where the device has them, `timer`; else wall time between completions:
//! with several submissions in flight the device is never idle between them), and the dispatch
//! and submission sizes that gives: dispatches of about
//! `Pace::dispatch_target`, never more than the budget's worst-case bound, and submissions of
//! several dispatches. Images do not depend on it (any split of the work sums to the same
//! integers); only the number of dispatches does. It knows nothing of the device.

use std::time::Duration;

/// Dispatches each submission holds at most (the frame's parameter slots hold
/// `MAX_DISPATCHES_PER_SUBMIT` per submission in flight).
pub const MAX_DISPATCHES_PER_SUBMIT: u32 = 32;

/// Submissions in flight at most: the host waits only on the oldest, so the device always has
/// the next one queued.
pub const SUBMISSIONS_IN_FLIGHT: usize = 3;

/// The time per path measured so far, and what one dispatch and one submission aim at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pace {
    /// Device seconds per path (pixel sample), once measured.
    pub seconds_per_path: Option<f64>,
    /// What one dispatch aims at: far below every operating system's GPU watchdog (about 2 s).
    pub dispatch_target: Duration,
    /// What one submission aims at.
    pub submit_target: Duration,
}

impl Pace {
    /// Nothing measured yet, aiming dispatches at `dispatch_target` and submissions at three
    /// times that.
    pub fn new(dispatch_target: Duration) -> Pace {
        Pace {
            seconds_per_path: None,
            dispatch_target,
            submit_target: 3 * dispatch_target,
        }
    }

    /// Takes in a submission of `paths` paths that took `elapsed` on the device. The newest
    /// measure counts for half, so that the pace follows a scene that gets slower.
    pub fn observe(&mut self, paths: u64, elapsed: Duration) {
        if paths == 0 || elapsed.is_zero() {
            return;
        }
        let measured = elapsed.as_secs_f64() / paths as f64;
        self.seconds_per_path = Some(match self.seconds_per_path {
            Some(old) => 0.5 * (old + measured),
            None => measured,
        });
    }

    /// The paths one dispatch may trace: about `dispatch_target` of work once measured, and
    /// never more than `bound` (the budget's worst case). (A plan still gives a dispatch at
    /// least one row.)
    pub fn paths_per_dispatch(&self, bound: u64) -> u64 {
        let Some(per_path) = self.seconds_per_path else {
            return bound;
        };
        let aimed = (self.dispatch_target.as_secs_f64() / per_path).round() as u64;
        aimed.clamp(1, bound.max(1))
    }

    /// The dispatches of `paths` paths each that one submission may hold: about
    /// `submit_target` of work, 1 to `MAX_DISPATCHES_PER_SUBMIT`.
    pub fn dispatches_per_submit(&self, paths: u64) -> u32 {
        let Some(per_path) = self.seconds_per_path else {
            return 1;
        };
        let dispatch = per_path * paths.max(1) as f64;
        let n = (self.submit_target.as_secs_f64() / dispatch).round();
        (n as u32).clamp(1, MAX_DISPATCHES_PER_SUBMIT)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dispatches_aim_at_the_target_within_the_bound_and_submissions_hold_several() {
        let mut pace = Pace::new(Duration::from_millis(20));
        assert_eq!(
            pace.paths_per_dispatch(5000),
            5000,
            "the bound until measured"
        );
        assert_eq!(pace.dispatches_per_submit(5000), 1);
        // 1000 paths in 10 ms: 10 µs a path, 2000 paths in 20 ms.
        pace.observe(1000, Duration::from_millis(10));
        assert_eq!(pace.paths_per_dispatch(5000), 2000);
        assert_eq!(pace.paths_per_dispatch(1500), 1500, "never over the bound");
        assert_eq!(pace.dispatches_per_submit(2000), 3);
        assert_eq!(pace.dispatches_per_submit(1), MAX_DISPATCHES_PER_SUBMIT);
        // Twice as slow: the estimate moves halfway, to 15 µs.
        pace.observe(1000, Duration::from_millis(20));
        let per_path = pace.seconds_per_path.unwrap();
        assert!((per_path - 15e-6).abs() < 1e-12, "{per_path}");
        assert_eq!(pace.paths_per_dispatch(5000), 1333);
    }
}
