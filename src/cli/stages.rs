//! What the user sees before the first sample: a large model file's parse (its bytes read) and
//! the BVH build, which take seconds on scenes of millions of triangles. A bar or a spinner on
//! a terminal, plain lines otherwise (a log on a render farm); nothing for a stage that ends
//! quickly.

use std::cell::RefCell;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// A stage shorter than this shows nothing on a terminal.
const QUIET_FOR: Duration = Duration::from_millis(500);
/// A model file at least this large gets plain lines when stderr is not a terminal.
const LARGE_FILE: u64 = 32 << 20;
/// Time between two plain lines of one file's parse.
const LINE_INTERVAL: Duration = Duration::from_secs(10);

/// Shows the parse of the model files a scene names, as `scene::load_file_reporting` reports
/// it: call `report` with each report.
pub struct ModelProgress {
    terminal: bool,
    current: RefCell<Option<FileProgress>>,
}

/// The display of one file's parse.
struct FileProgress {
    name: String,
    start: Instant,
    bar: Option<indicatif::ProgressBar>,
    next_line: Instant,
}

impl Default for ModelProgress {
    fn default() -> Self {
        ModelProgress::new()
    }
}

impl ModelProgress {
    pub fn new() -> ModelProgress {
        ModelProgress {
            terminal: std::io::stderr().is_terminal(),
            current: RefCell::new(None),
        }
    }

    /// `done` of the `total` bytes of the model file `name` are parsed.
    pub fn report(&self, name: &str, done: u64, total: u64) {
        let mut current = self.current.borrow_mut();
        if current.as_ref().is_none_or(|f| f.name != name) {
            *current = Some(FileProgress {
                name: name.to_string(),
                start: Instant::now(),
                bar: None,
                next_line: Instant::now(),
            });
        }
        let Some(file) = current.as_mut() else {
            return;
        };
        if self.terminal {
            if file.bar.is_none() && file.start.elapsed() > QUIET_FOR && done < total {
                file.bar = Some(bytes_bar(name, total));
            }
            if let Some(bar) = &file.bar {
                bar.set_position(done);
                if done >= total {
                    bar.finish_and_clear();
                }
            }
        } else if total >= LARGE_FILE && (done >= total || Instant::now() >= file.next_line) {
            eprintln!("{}", file_line(name, done, total, file.start.elapsed()));
            file.next_line = Instant::now() + LINE_INTERVAL;
        }
        if done >= total {
            *current = None;
        }
    }
}

/// A bar over the `total` bytes of `name`.
fn bytes_bar(name: &str, total: u64) -> indicatif::ProgressBar {
    let template = format!(
        "reading {name} {{percent:>3}}% [{{bar:30}}] {{bytes}} of {{total_bytes}}, ETA {{eta}}"
    );
    let style = indicatif::ProgressStyle::with_template(&template)
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> ");
    indicatif::ProgressBar::new(total).with_style(style)
}

/// One plain line of a file's parse: `reading models/big.obj: 45.0% (50.3 of 111.8 MB), 2.1 s`.
pub fn file_line(name: &str, done: u64, total: u64, elapsed: Duration) -> String {
    let mb = |b: u64| b as f64 / 1e6;
    if done >= total {
        return format!(
            "read {name} ({:.1} MB) in {:.1} s",
            mb(total),
            elapsed.as_secs_f64()
        );
    }
    format!(
        "reading {name}: {:.1}% ({:.1} of {:.1} MB), {:.1} s",
        100.0 * done as f64 / total.max(1) as f64,
        mb(done),
        mb(total),
        elapsed.as_secs_f64()
    )
}

/// Runs `work` (the BVH build over `triangles` triangles and `primitives` other primitives)
/// while a spinner shows it on a terminal after `QUIET_FOR`; without a terminal, a line says
/// when a large build (a million triangles or more) starts and how long it took.
pub fn building<T>(triangles: u64, primitives: u64, work: impl FnOnce() -> T) -> T {
    let plural = |n: u64, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    let what = format!(
        "building the BVHs of {} and {} placed among them",
        plural(triangles, "mesh triangle"),
        plural(primitives, "primitive")
    );
    if !std::io::stderr().is_terminal() {
        let large = triangles >= 1_000_000;
        if large {
            eprintln!("{what}");
        }
        let start = Instant::now();
        let out = work();
        if large {
            eprintln!("built the BVHs in {:.1} s", start.elapsed().as_secs_f64());
        }
        return out;
    }
    let done = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|scope| {
        let spinner = scope.spawn(|| {
            let start = Instant::now();
            let mut bar: Option<indicatif::ProgressBar> = None;
            while !done.load(std::sync::atomic::Ordering::Acquire) {
                std::thread::park_timeout(Duration::from_millis(100));
                if bar.is_none() && start.elapsed() > QUIET_FOR {
                    let b = indicatif::ProgressBar::new_spinner().with_message(what.clone());
                    b.enable_steady_tick(Duration::from_millis(120));
                    bar = Some(b);
                }
            }
            if let Some(b) = bar {
                b.finish_and_clear();
            }
        });
        let _stop = Stop {
            done: &done,
            thread: spinner.thread().clone(),
        };
        work()
    })
}

/// Stops the spinner when dropped: on return and on unwinding alike.
struct Stop<'a> {
    done: &'a std::sync::atomic::AtomicBool,
    thread: std::thread::Thread,
}

impl Drop for Stop<'_> {
    fn drop(&mut self) {
        self.done.store(true, std::sync::atomic::Ordering::Release);
        self.thread.unpark();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plain_line_gives_the_share_read_and_the_time() {
        let l = file_line(
            "m.obj",
            50_300_000,
            111_800_000,
            Duration::from_millis(2100),
        );
        assert_eq!(l, "reading m.obj: 45.0% (50.3 of 111.8 MB), 2.1 s");
        let l = file_line("m.obj", 111_800_000, 111_800_000, Duration::from_secs(5));
        assert_eq!(l, "read m.obj (111.8 MB) in 5.0 s");
    }

    #[test]
    fn the_build_returns_its_result_and_a_panic_propagates() {
        assert_eq!(building(10, 2, || 7), 7);
        let outcome = std::panic::catch_unwind(|| building(10, 2, || -> u32 { panic!("boom") }));
        assert!(outcome.is_err());
    }
}
