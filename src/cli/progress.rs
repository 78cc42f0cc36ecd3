//! Drawing a render's `Progress` on stderr while the render runs: a bar when stderr is a
//! terminal, plain periodic lines otherwise (a log on a render farm), from a thread of its own
//! that ends when the render does, also when the render panics. The same for both backends.

use crate::render::Progress;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::Thread;
use std::time::{Duration, Instant};

/// How often the drawing thread looks at the counters.
const POLL: Duration = Duration::from_millis(100);
/// Renders shorter than this never show a bar.
const BAR_DELAY: Duration = Duration::from_millis(500);
/// Time between two plain lines; the first comes when the first pass finishes.
pub const LINE_INTERVAL: Duration = Duration::from_secs(10);

/// Runs `work` while a thread draws `progress` out of `total` paths on stderr (`backend` names
/// the renderer on the bar). The thread stops when `work` returns or unwinds, so a panic in
/// the render propagates instead of leaving the process waiting on the drawing thread.
pub fn with_progress<T>(
    progress: &Progress,
    total: u64,
    backend: &str,
    work: impl FnOnce() -> T,
) -> T {
    let finished = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let drawer = scope.spawn(|| draw(progress, total, backend, &finished));
        let _stop = StopOnDrop {
            finished: &finished,
            thread: drawer.thread().clone(),
        };
        work()
    })
}

/// Sets the flag and wakes the drawing thread when dropped: on return and on unwinding alike.
struct StopOnDrop<'a> {
    finished: &'a AtomicBool,
    thread: Thread,
}

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        self.finished.store(true, Ordering::Release);
        self.thread.unpark();
    }
}

/// Draws until `finished`: a bar on a terminal, plain lines elsewhere.
fn draw(progress: &Progress, total: u64, backend: &str, finished: &AtomicBool) {
    let start = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    let mut bar: Option<indicatif::ProgressBar> = None;
    let mut next_line: Option<Instant> = None;
    while !finished.load(Ordering::Acquire) {
        std::thread::park_timeout(POLL);
        if finished.load(Ordering::Acquire) {
            break;
        }
        if terminal {
            if bar.is_none() && start.elapsed() > BAR_DELAY {
                bar = Some(progress_bar(total, backend));
            }
            if let Some(bar) = &bar {
                bar.set_position(progress.paths());
            }
        } else if progress.passes() > 0 && next_line.is_none_or(|t| Instant::now() >= t) {
            eprintln!("{}", line(progress.paths(), total, start.elapsed()));
            next_line = Some(Instant::now() + LINE_INTERVAL);
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
}

/// A bar over `total` paths, with the rate in millions of samples per second.
fn progress_bar(total: u64, backend: &str) -> indicatif::ProgressBar {
    let template = format!(
        "{{percent:>3}}% [{{bar:40}}] {{elapsed_precise}} elapsed, ETA {{eta}}, {{rate}} ({backend})"
    );
    let style = indicatif::ProgressStyle::with_template(&template)
        .expect("the progress template is valid")
        .with_key(
            "rate",
            |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.3} M samples/s", state.per_sec() / 1e6);
            },
        )
        .progress_chars("=> ");
    indicatif::ProgressBar::new(total).with_style(style)
}

/// One plain progress line: `progress: 12.5%, 1.234 M samples/s, ETA 0:01:23`.
pub fn line(done: u64, total: u64, elapsed: Duration) -> String {
    let secs = elapsed.as_secs_f64().max(1e-9);
    let rate = done as f64 / secs;
    let percent = 100.0 * done as f64 / total.max(1) as f64;
    let eta = if rate > 0.0 {
        let left = total.saturating_sub(done) as f64 / rate;
        clock(left.round() as u64)
    } else {
        "unknown".to_string()
    };
    format!(
        "progress: {percent:.1}%, {:.3} M samples/s, ETA {eta}",
        rate / 1e6
    )
}

/// `h:mm:ss`.
fn clock(secs: u64) -> String {
    format!("{}:{:02}:{:02}", secs / 3600, secs / 60 % 60, secs % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plain_line_gives_the_percentage_the_rate_and_the_time_left() {
        let l = line(2_500_000, 10_000_000, Duration::from_secs(2));
        assert_eq!(l, "progress: 25.0%, 1.250 M samples/s, ETA 0:00:06");
        let l = line(1_000, 10_000_000, Duration::from_millis(100));
        assert_eq!(l, "progress: 0.0%, 0.010 M samples/s, ETA 0:16:40");
        assert!(line(0, 10, Duration::ZERO).ends_with("ETA unknown"));
    }

    #[test]
    fn a_panicking_render_stops_the_drawing_thread_and_propagates() {
        // Run on a thread of its own, so that a hang fails the test instead of blocking it.
        let (sent, received) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let progress = Progress::new();
            progress.finish_pass();
            let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                with_progress(&progress, 10, "CPU", || -> u32 { panic!("boom") })
            }));
            let _ = sent.send(outcome.is_err());
        });
        let panicked = received
            .recv_timeout(Duration::from_secs(10))
            .expect("with_progress returned after the render panicked");
        assert!(panicked, "the panic reaches the caller");
    }

    #[test]
    fn the_result_of_the_work_is_returned() {
        let progress = Progress::new();
        assert_eq!(with_progress(&progress, 1, "CPU", || 7), 7);
    }
}
