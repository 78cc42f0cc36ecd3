//! `raytracer view` as a user sees it: a real window on a virtual X display (Xvfb), drawn with
//! wgpu on lavapipe. The window writes each frame it presents when the accumulation pauses or
//! a diagnostic appears (read back from the presented surface texture); the frame matches the
//! CPU render of the same seed and samples, tone mapped as the window does. A save of the scene
//! brings the new image, a broken save the diagnostic over the kept image (and on stderr, as
//! `check` prints it), and the fix a new image again. Without Xvfb the tests fail, saying how to
//! install it (`tools/test` does).

#[path = "support/live.rs"]
mod live;

use live::{binary, cpu_film, edit, numbered, wait_for, Running};
use raytracer::film::tonemap::to_srgb8;
use raytracer::film::Film;
use raytracer::live::Overrides;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

/// The image: big enough for a line of the diagnostic, small for lavapipe and the CPU.
const WIDTH: u32 = 96;
const SPP: u32 = 2;
/// The first frame waits for the megakernel to compile on lavapipe, on a loaded machine.
const FIRST_FRAME: Duration = Duration::from_secs(180);
const NEXT_FRAME: Duration = Duration::from_secs(60);

/// A virtual X display, ended on drop.
struct Xvfb {
    /// Kept for its drop, which ends the server.
    _running: Running,
    display: String,
}

fn xvfb() -> Xvfb {
    let mut command = Command::new("Xvfb");
    command
        .args([
            "-displayfd",
            "1",
            "-nolisten",
            "tcp",
            "-screen",
            "0",
            "640x480x24",
        ])
        .stdout(Stdio::piped());
    if which("Xvfb").is_none() {
        panic!("no `Xvfb` for the window: install it (`apt-get install xvfb`, as tools/test does)");
    }
    let mut running = Running::start(command);
    // Xvfb writes the display number it took once it is ready for clients.
    let mut line = String::new();
    BufReader::new(running.child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let number = line.trim();
    assert!(
        !number.is_empty() && number.bytes().all(|b| b.is_ascii_digit()),
        "Xvfb gave no display: {line:?}; its stderr:\n{}",
        running.stderr()
    );
    Xvfb {
        display: format!(":{number}"),
        _running: running,
    }
}

fn which(program: &str) -> Option<PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|dir| dir.join(program))
            .find(|p| p.is_file())
    })
}

/// The window on `display` for a copy of the example scene in `dir`, writing its frames to
/// `dir/frames`; the window, the scene's path and the frames' directory.
fn open_window(display: &Xvfb, dir: &Path, backend: &str) -> (Running, PathBuf, PathBuf) {
    let scene = dir.join("example.cfg");
    std::fs::copy("scenes/example.cfg", &scene).unwrap();
    let frames = dir.join("frames");
    std::fs::create_dir(&frames).unwrap();
    let mut command = binary();
    command
        .args(["view", scene.to_str().unwrap(), "--backend", backend])
        .args(["--width", &WIDTH.to_string(), "--spp", &SPP.to_string()])
        .arg("--snapshots")
        .arg(&frames)
        .arg("--output")
        .arg(dir.join("saved"))
        .env("DISPLAY", &display.display)
        .env_remove("WAYLAND_DISPLAY")
        .stdout(Stdio::null());
    (Running::start(command), scene, frames)
}

/// A frame the window presented: its state, generation and RGB pixels.
struct Frame {
    state: String,
    generation: u64,
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

/// Waits for the first frame after the `seen`-th that `wanted` accepts; it and the count read.
fn next_frame(
    window: &mut Running,
    dir: &Path,
    seen: usize,
    timeout: Duration,
    wanted: impl Fn(&Frame) -> bool,
) -> (Frame, usize) {
    let mut read = seen;
    wait_for(window, "the window's frame", timeout, || {
        for (base, meta) in numbered(dir).into_iter().skip(read) {
            read += 1;
            let image = image::open(base.with_extension("png")).unwrap().to_rgb8();
            let frame = Frame {
                state: meta["state"].as_str().unwrap().to_string(),
                generation: meta["generation"].as_u64().unwrap(),
                width: image.width(),
                height: image.height(),
                rgb: image.into_raw(),
            };
            if wanted(&frame) {
                return Some((frame, read));
            }
        }
        None
    })
}

fn done(generation: u64) -> impl Fn(&Frame) -> bool {
    move |f| f.state == "done" && f.generation == generation
}

/// The CPU film as the window shows it: each pixel's mean, sRGB-encoded to 8 bits.
fn shown(film: &Film) -> Vec<u8> {
    film.mean().iter().flat_map(|p| p.map(to_srgb8)).collect()
}

/// The window's frame against the CPU's image: each channel within one level (the twins'
/// rounding can move a value across a level's edge) in all but 2% of the pixels, as the
/// native diff allows a grazing path to go another way; the mean difference under 1% of the
/// mean level.
fn assert_shows(name: &str, frame: &Frame, cpu: &Film) {
    assert_eq!(
        (frame.width, frame.height),
        (cpu.width(), cpu.height()),
        "{name}: size"
    );
    let expected = shown(cpu);
    let pixels = expected.len() / 3;
    let mut within = 0;
    let (mut abs, mut total) = (0u64, 0u64);
    for (f, c) in frame.rgb.chunks(3).zip(expected.chunks(3)) {
        let d: Vec<u64> = f
            .iter()
            .zip(c)
            .map(|(&a, &b)| u64::from(a.abs_diff(b)))
            .collect();
        within += usize::from(d.iter().all(|&d| d <= 1));
        abs += d.iter().sum::<u64>();
        total += c.iter().map(|&v| u64::from(v)).sum::<u64>();
    }
    let share = within as f64 / pixels as f64;
    let (mean_abs, mean) = (
        abs as f64 / (3 * pixels) as f64,
        total as f64 / (3 * pixels) as f64,
    );
    eprintln!(
        "{name}: {:.2}% of pixels within one level, mean difference {mean_abs:.3} of mean {mean:.1}",
        100.0 * share
    );
    assert!(
        share >= 0.98 && mean_abs <= 0.01 * mean.max(1.0),
        "{name}: the window's frame vs the CPU image: {:.2}% of pixels within one level (want \
         ≥ 98%), mean difference {mean_abs:.3} (want ≤ 1% of the mean {mean:.1})",
        100.0 * share
    );
}

fn overrides() -> Overrides {
    Overrides {
        width: Some(WIDTH),
        spp: Some(SPP),
        ..Default::default()
    }
}

#[test]
fn the_window_on_lavapipe_shows_the_cpu_image_and_follows_every_save() {
    let display = xvfb();
    let dir = tempfile::tempdir().unwrap();
    let (mut window, scene, frames) = open_window(&display, dir.path(), "gpu");

    let (first, seen) = next_frame(&mut window, &frames, 0, FIRST_FRAME, done(1));
    assert_shows(
        "example in the window",
        &first,
        &cpu_film(&scene, &overrides()),
    );
    stderr_line(&mut window, "view: rendering on the GPU");

    edit(&scene, "r = 0.65;", "r = 0.1;");
    let (second, seen) = next_frame(&mut window, &frames, seen, NEXT_FRAME, done(2));
    assert_shows(
        "example edited, in the window",
        &second,
        &cpu_film(&scene, &overrides()),
    );
    assert_ne!(first.rgb, second.rgb, "the save changed the image");

    // A broken save: the image stays above the diagnostic's panel, which holds text; stderr
    // has what `check` prints.
    edit(&scene, "samples = 100;", "samples = 100 oops;");
    let (broken, seen) = next_frame(&mut window, &frames, seen, NEXT_FRAME, |f| {
        f.state == "broken"
    });
    let row = 3 * broken.width as usize;
    let half = broken.height as usize / 2;
    assert_eq!(
        broken.rgb[..half * row],
        second.rgb[..half * row],
        "the image is kept"
    );
    let text = broken.rgb[half * row..]
        .chunks(3)
        .filter(|p| *p == [255, 214, 214])
        .count();
    assert!(text > 20, "the panel shows text ({text} text pixels)");
    let check = binary().arg("check").arg(&scene).output().unwrap();
    let report = String::from_utf8(check.stderr).unwrap();
    assert!(report.contains("example.cfg:"), "{report}");
    let collected = window.stderr.clone();
    let stderr = wait_for(&mut window, "the diagnostic on stderr", NEXT_FRAME, || {
        let text = collected.lock().unwrap().clone();
        text.contains(&report).then_some(text)
    });
    assert!(stderr.contains("error"), "{stderr}");

    edit(&scene, "samples = 100 oops;", "samples = 100;");
    let (fixed, _) = next_frame(&mut window, &frames, seen, NEXT_FRAME, done(3));
    assert_eq!(fixed.rgb, second.rgb, "the same scene shows the same image");
    drop(window);
    drop(display);
}

/// Waits for the window's stderr to hold `text`: it is read on a thread of its own, which on a
/// loaded machine may lag behind the frames.
fn stderr_line(window: &mut Running, text: &str) {
    let collected = window.stderr.clone();
    wait_for(window, text, NEXT_FRAME, || {
        collected.lock().unwrap().contains(text).then_some(())
    });
}

#[test]
fn with_only_a_software_adapter_the_window_renders_on_the_cpu() {
    let display = xvfb();
    let dir = tempfile::tempdir().unwrap();
    let (mut window, scene, frames) = open_window(&display, dir.path(), "auto");
    let (frame, _) = next_frame(&mut window, &frames, 0, FIRST_FRAME, done(1));
    stderr_line(&mut window, "view: rendering on the CPU");
    // The CPU renders the same film whatever its tiles: the frame is the CPU image exactly.
    assert_eq!(frame.rgb, shown(&cpu_film(&scene, &overrides())));
    drop(window);
    drop(display);
}

#[test]
fn help_lists_every_key_and_the_flags() {
    let out = binary().args(["view", "--help"]).output().unwrap();
    assert!(out.status.success());
    let help = String::from_utf8(out.stdout).unwrap();
    assert!(help.contains(raytracer::view::keys::HELP), "{help}");
    for flag in [
        "--output",
        "--backend",
        "--adapter",
        "--threads",
        "--spp",
        "--width",
        "--height",
        "--seed",
    ] {
        assert!(help.contains(flag), "{flag} in {help}");
    }
    assert!(
        !help.contains("--snapshots"),
        "the tests' flag stays hidden"
    );
}
