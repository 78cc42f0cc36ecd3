//! Live reload latency of `raytracer view`: the time from the write of the scene file to the
//! first frame of the new scene on screen, in a real window on a virtual X display (Xvfb).
//!
//! Run with `cargo bench --bench reload` (it needs `Xvfb`, as `tests/view.rs` does). For each
//! backend (`gpu`: the kernel on the window's adapter; `cpu`: the reference renderer shown
//! through it) the example scene is opened at 320×180, and the file is saved `RELOADS` times
//! with one colour changed back and forth; each save is timed from just before the write to the
//! window's line `view: reloaded; first frame …` on its stderr, which it prints once the first
//! frame holding samples of the new scene is presented. Printed: the median and the worst, and
//! the median as a ratio against the time this process takes to load the same file itself
//! (parse, check, flatten: `raytracer::live::load`, best of several), the part of a reload that
//! does not depend on the front end.

use raytracer::live::{self, Overrides};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

const RELOADS: usize = 9;
const WIDTH: &str = "320";

/// A child killed on drop.
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn xvfb() -> (Killed, String) {
    let mut child = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-nolisten",
            "tcp",
            "-screen",
            "0",
            "640x480x24",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("Xvfb (apt-get install xvfb)");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    (Killed(child), format!(":{}", line.trim()))
}

/// The best time of loading `scene` in this process.
fn load_time(scene: &Path) -> Duration {
    let overrides = Overrides {
        width: Some(320),
        ..Default::default()
    };
    (0..5)
        .map(|_| {
            let start = Instant::now();
            let loaded = live::load(scene, &overrides);
            assert!(loaded.outcome.is_ok());
            start.elapsed()
        })
        .min()
        .unwrap()
}

/// The reload latencies of `backend`, in the order measured.
fn reloads(display: &str, scene: &Path, backend: &str) -> (Vec<Duration>, String) {
    let mut window = Command::new(env!("CARGO_BIN_EXE_raytracer"))
        .args(["view", scene.to_str().unwrap(), "--backend", backend])
        .args(["--width", WIDTH, "--spp", "100000"])
        .env("DISPLAY", display)
        .env_remove("WAYLAND_DISPLAY")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the raytracer binary");
    let (lines, received) = mpsc::channel();
    let err = window.stderr.take().unwrap();
    let _window = Killed(window);
    std::thread::spawn(move || {
        for line in BufReader::new(err).lines().map_while(Result::ok) {
            if lines.send((Instant::now(), line)).is_err() {
                break;
            }
        }
    });
    let deadline = Instant::now() + Duration::from_secs(300);
    let backend_line = loop {
        let (_, line) = received
            .recv_timeout(deadline.saturating_duration_since(Instant::now()))
            .expect("the window started");
        if line.starts_with("view: rendering on") {
            break line;
        }
    };
    let text = std::fs::read_to_string(scene).unwrap();
    let mut times = Vec::new();
    // The first save is not counted: it waits for the kernel's compilation and the first frame.
    for i in 0..=RELOADS {
        let colour = if i % 2 == 0 { "r = 0.64;" } else { "r = 0.65;" };
        let deadline = written_deadline(i);
        let edited = text.replacen("r = 0.65;", colour, 1);
        while received.try_recv().is_ok() {}
        let written = Instant::now();
        std::fs::write(scene, edited).unwrap();
        let deadline = written + deadline;
        loop {
            let (at, line) = received
                .recv_timeout(deadline.saturating_duration_since(Instant::now()))
                .expect("a reloaded frame");
            if line.starts_with("view: reloaded; first frame") {
                if i > 0 {
                    times.push(at - written);
                }
                break;
            }
        }
        // Let it render a little, as a user would look before the next save.
        std::thread::sleep(Duration::from_millis(300));
    }
    (times, backend_line)
}

/// How long save `i` may take: the first waits for the kernel's compilation.
fn written_deadline(i: usize) -> Duration {
    Duration::from_secs(if i == 0 { 300 } else { 60 })
}

fn main() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("example.cfg");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/example.cfg"),
        &scene,
    )
    .unwrap();
    let load = load_time(&scene);
    let (_xvfb, display) = xvfb();
    println!(
        "reload latency of `view` on the example scene at {WIDTH} wide, from the file's write \
         to the first new frame presented ({RELOADS} saves each)"
    );
    println!(
        "baseline: loading the file (parse, check, flatten) {:.2} ms",
        ms(load)
    );
    println!(
        "{:<8} {:>10} {:>10} {:>14}  adapter",
        "backend", "median ms", "worst ms", "median/load"
    );
    for backend in ["gpu", "cpu"] {
        let (mut times, line) = reloads(&display, &scene, backend);
        times.sort();
        let median = times[times.len() / 2];
        println!(
            "{backend:<8} {:>10.1} {:>10.1} {:>14.1}  {}",
            ms(median),
            ms(*times.last().unwrap()),
            median.as_secs_f64() / load.as_secs_f64(),
            line.trim_start_matches("view: rendering on the ")
        );
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}
