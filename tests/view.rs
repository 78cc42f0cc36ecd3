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
use raytracer::layout::camera::camera_record;
use raytracer::live::{Overrides, Ready};
use raytracer::render::{CpuRenderer, Progress, Region, Request};
use raytracer::scene::{Camera, MAX_RESOLUTION};
use raytracer::view::{dolly, fly, look, orbit, zoom};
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
            // Not reset when the last client leaves: each xdotool call is a client that
            // comes and goes, and a window connecting during a reset would find no server.
            "-noreset",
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
    let (mut command, scene, frames) = view_command(display, dir, backend);
    command.stdout(Stdio::null());
    (Running::start(command), scene, frames)
}

/// The command of `open_window`, its stdout left to the caller, with the scene and frames.
fn view_command(display: &Xvfb, dir: &Path, backend: &str) -> (Command, PathBuf, PathBuf) {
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
        .env_remove("WAYLAND_DISPLAY");
    (command, scene, frames)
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

// The window's keys, mouse and resizing, sent through the X server's XTEST extension by
// `xdotool` as a user's would be. The window renders on the CPU (drawn through lavapipe), so
// each frame is exactly the CPU image of the camera the test moves in step, with the same
// functions the window calls.

/// `xdotool` on `display` with `args`: its output, and whether it succeeded.
fn xdotool(display: &Xvfb, args: &[&str]) -> (bool, String) {
    if which("xdotool").is_none() {
        panic!("no `xdotool` to drive the window: install it (`apt-get install xdotool`, as tools/test does)");
    }
    let out = Command::new("xdotool")
        .args(args)
        .env("DISPLAY", &display.display)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    (out.status.success(), text)
}

/// The scene as the window loads it, to render on the CPU from any camera.
struct Twin {
    ready: Ready,
}

impl Twin {
    fn load(scene: &Path) -> Twin {
        let loaded = raytracer::live::load(scene, &overrides());
        let ready = loaded
            .outcome
            .unwrap_or_else(|broken| panic!("{}", broken.report));
        Twin { ready }
    }

    fn home(&self) -> Camera {
        self.ready.scene.camera.clone()
    }

    /// The CPU film of the scene seen from `camera`, samples `[0, spp)`.
    fn film(&self, camera: &Camera) -> Film {
        let mut buffers = self.ready.buffers.clone();
        buffers.camera = camera_record(camera).unwrap();
        buffers.header.width = camera.width;
        buffers.header.height = camera.height;
        let samples = buffers.header.samples;
        let region = Region::full(camera.width, camera.height);
        let renderer = CpuRenderer::new(buffers, Some(2)).unwrap();
        let request = Request {
            samples: 0..samples,
            region,
            features: false,
        };
        renderer.render(&request, &Progress::new()).unwrap().film
    }
}

/// A window driven by the test: the display, the window, its id, where it writes, and the
/// camera it should show.
struct Session {
    window: Running,
    id: String,
    dir: PathBuf,
    frames: PathBuf,
    seen: usize,
    twin: Twin,
    camera: Camera,
    display: Xvfb,
    _temp: tempfile::TempDir,
}

impl Session {
    /// A window on the CPU backend over a new display, once it shows its first image (checked).
    fn open() -> Session {
        let display = xvfb();
        let temp = tempfile::tempdir().unwrap();
        let dir = temp.path().to_path_buf();
        let (mut command, scene, frames) = view_command(&display, &dir, "cpu");
        command.stdout(std::fs::File::create(dir.join("stdout")).unwrap());
        let mut window = Running::start(command);
        let id = wait_for(&mut window, "the window on the display", NEXT_FRAME, || {
            let (found, ids) = xdotool(&display, &["search", "--name", "^example\\.cfg"]);
            found
                .then(|| ids.lines().next().map(str::to_string))
                .flatten()
        });
        let twin = Twin::load(&scene);
        let camera = twin.home();
        let mut session = Session {
            window,
            id,
            dir,
            frames,
            seen: 0,
            twin,
            camera,
            display,
            _temp: temp,
        };
        session.expect("the first image", |_| {});
        // The pointer rests inside the window, which has the keyboard's focus.
        session.xdo(&["mousemove", "--window", &session.id.clone(), "5", "5"]);
        session.xdo(&["windowfocus", "--sync", &session.id.clone()]);
        session
    }

    fn xdo(&self, args: &[&str]) {
        let (ok, _) = xdotool(&self.display, args);
        assert!(ok, "xdotool {args:?} failed");
    }

    /// Sends `input` (xdotool's commands, `WIN` standing for the window's id), moves the
    /// test's camera by `change`, and checks the next image is the CPU image of that camera.
    fn send(&mut self, name: &str, input: &[&str], change: impl FnOnce(&mut Camera)) {
        let id = self.id.clone();
        let args: Vec<&str> = input
            .iter()
            .map(|&a| if a == "WIN" { id.as_str() } else { a })
            .collect();
        self.xdo(&args);
        self.expect(name, change);
    }

    /// Moves the test's camera by `change`; the next finished frame is its CPU image.
    fn expect(&mut self, name: &str, change: impl FnOnce(&mut Camera)) -> Frame {
        change(&mut self.camera);
        let (frame, seen) = next_frame(
            &mut self.window,
            &self.frames,
            self.seen,
            NEXT_FRAME,
            done(1),
        );
        self.seen = seen;
        let expected = shown(&self.twin.film(&self.camera));
        assert_eq!(
            (frame.width, frame.height),
            (self.camera.width, self.camera.height),
            "{name}: the frame's size"
        );
        let differ = frame
            .rgb
            .chunks(3)
            .zip(expected.chunks(3))
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            differ,
            0,
            "{name}: pixels unlike the CPU image of {:?}; the window's stderr:\n{}",
            self.camera,
            self.window.stderr()
        );
        frame
    }

    /// How many frames the window has written.
    fn written(&self) -> usize {
        numbered(&self.frames).len()
    }
}

#[test]
fn every_camera_key_moves_the_camera_as_help_says() {
    let mut s = Session::open();
    s.send("W", &["key", "w"], |c| fly(c, 1.0, 0.0, 0.0, false));
    s.send("S", &["key", "s"], |c| fly(c, -1.0, 0.0, 0.0, false));
    s.send("A", &["key", "a"], |c| fly(c, 0.0, -1.0, 0.0, false));
    s.send("D", &["key", "d"], |c| fly(c, 0.0, 1.0, 0.0, false));
    s.send("Q", &["key", "q"], |c| fly(c, 0.0, 0.0, -1.0, false));
    s.send("E", &["key", "e"], |c| fly(c, 0.0, 0.0, 1.0, false));
    s.send("shift+W", &["key", "shift+w"], |c| {
        fly(c, 1.0, 0.0, 0.0, true)
    });
    s.send("shift+D", &["key", "shift+d"], |c| {
        fly(c, 0.0, 1.0, 0.0, true)
    });
    s.send("W after shift", &["key", "w"], |c| {
        fly(c, 1.0, 0.0, 0.0, false)
    });
    s.send("[", &["key", "bracketleft"], |c| zoom(c, 1.0 / 1.1));
    s.send("]", &["key", "bracketright"], |c| zoom(c, 1.1));
    s.send("]", &["key", "bracketright"], |c| zoom(c, 1.1));
    let home = s.twin.home();
    s.send("R", &["key", "r"], |c| *c = home);
    s.xdo(&["key", "Escape"]);
    assert_exits_cleanly(&mut s.window);
}

#[test]
fn dragging_orbits_or_looks_and_the_wheel_moves_in_and_out() {
    let mut s = Session::open();
    let drag = |button: &'static str, from: [&'static str; 2], to: [&'static str; 2]| {
        [
            "mousemove",
            "--window",
            "WIN",
            from[0],
            from[1],
            "mousedown",
            button,
            "mousemove",
            "--window",
            "WIN",
            to[0],
            to[1],
            "mouseup",
            button,
        ]
    };
    s.send("left drag", &drag("1", ["20", "20"], ["50", "30"]), |c| {
        orbit(c, 30.0, 10.0)
    });
    s.send(
        "left drag back",
        &drag("1", ["50", "30"], ["40", "10"]),
        |c| orbit(c, -10.0, -20.0),
    );
    s.send("right drag", &drag("3", ["40", "10"], ["30", "25"]), |c| {
        look(c, -10.0, 15.0)
    });
    let mut shifted = vec!["keydown", "shift"];
    shifted.extend(drag("1", ["30", "25"], ["60", "20"]));
    shifted.extend(["keyup", "shift"]);
    s.send("shift+left drag", &shifted, |c| look(c, 30.0, -5.0));
    // A wheel without scroll axes (as XTEST's) is buttons 4 and 5, which winit turns into a
    // line's step on the press and another on the release: a click is two steps.
    let twice = |c: &mut Camera, steps: f32| {
        dolly(c, steps);
        dolly(c, steps);
    };
    s.send("wheel up", &["click", "4"], |c| twice(c, 1.0));
    s.send("wheel down", &["click", "5"], |c| twice(c, -1.0));
    s.send("wheel down", &["click", "5"], |c| twice(c, -1.0));
    // Motion without a button moves nothing: the next change is only the key's.
    s.xdo(&["mousemove", "--window", &s.id.clone(), "70", "40"]);
    s.send("W after a plain motion", &["key", "w"], |c| {
        fly(c, 1.0, 0.0, 0.0, false)
    });
}

#[test]
fn resizing_the_window_renders_at_its_new_size() {
    let mut s = Session::open();
    s.send(
        "narrower and taller",
        &["windowsize", "WIN", "64", "48"],
        |c| c.resize(Some(64), Some(48), MAX_RESOLUTION),
    );
    s.send("W at the new size", &["key", "w"], |c| {
        fly(c, 1.0, 0.0, 0.0, false)
    });
    s.send("wider", &["windowsize", "WIN", "120", "40"], |c| {
        c.resize(Some(120), Some(40), MAX_RESOLUTION)
    });
    // R brings the file's camera back at the window's size.
    let home = s.twin.home();
    s.send("R at the new size", &["key", "r"], |c| {
        *c = home;
        c.resize(Some(120), Some(40), MAX_RESOLUTION);
    });
}

/// The title of the window `id` (samples, rate, backend, state).
fn title_of(display: &Xvfb, id: &str) -> String {
    let (ok, title) = xdotool(display, &["getwindowname", id]);
    assert!(ok, "the window's title");
    title.trim_end().to_string()
}

/// What the window in `dir` printed on stdout so far.
fn printed(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("stdout")).unwrap()
}

/// Waits for the window to exit on its own; it must exit with status 0.
fn assert_exits_cleanly(window: &mut Running) {
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = window.child.try_wait().unwrap() {
            break status;
        }
        assert!(
            start.elapsed() < NEXT_FRAME,
            "the window is still open; its stderr:\n{}",
            window.stderr()
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success(), "{status}; stderr:\n{}", window.stderr());
}

#[test]
fn the_keys_pause_save_print_and_quit() {
    let mut s = Session::open();
    let id = s.id.clone();

    // Space pauses: a move shows nothing new until Space resumes, then its image.
    s.xdo(&["key", "space"]);
    let title = wait_for(&mut s.window, "the paused title", NEXT_FRAME, || {
        Some(title_of(&s.display, &s.id)).filter(|t| t.ends_with(", paused"))
    });
    assert!(title.starts_with("example.cfg: "), "{title}");
    let written = s.written();
    s.xdo(&["key", "w"]);
    std::thread::sleep(Duration::from_millis(500));
    // P while paused saves the moved camera's image as it stands: not one sample yet.
    s.xdo(&["key", "p"]);
    let (png, exr) = (s.dir.join("saved.png"), s.dir.join("saved.exr"));
    let saved = format!("saved {} and {}", png.display(), exr.display());
    let stdout = wait_for(&mut s.window, "the paused save", NEXT_FRAME, || {
        Some(printed(&s.dir)).filter(|t| t.contains("saved "))
    });
    assert_eq!(
        stdout,
        format!("{saved} (0 spp)\n"),
        "nothing renders while paused"
    );
    assert_eq!(s.written(), written, "no frame while paused");
    s.send("Space again", &["key", "space"], |c| {
        fly(c, 1.0, 0.0, 0.0, false)
    });
    let title = title_of(&s.display, &s.id);
    assert!(
        title.contains(&format!(": {SPP}/{SPP} spp, ")) && title.ends_with(", done"),
        "{title}"
    );

    // P saves what the window shows: the PNG is the frame, the EXR the CPU film's mean.
    s.xdo(&["key", "p"]);
    wait_for(&mut s.window, "the save", NEXT_FRAME, || {
        printed(&s.dir)
            .contains(&format!("{saved} ({SPP} spp)\n"))
            .then_some(())
    });
    let film = s.twin.film(&s.camera);
    let saved = image::open(&png).unwrap().to_rgb8();
    assert_eq!(saved.dimensions(), (film.width(), film.height()));
    assert!(
        saved.into_raw() == shown(&film),
        "the PNG is the image shown"
    );
    let linear = image::open(&exr).unwrap().to_rgb32f().into_raw();
    let mean: Vec<f32> = film.mean().iter().flatten().copied().collect();
    assert!(linear == mean, "the EXR is the film's mean radiance");

    // C writes the camera moved by W, which the scene file reads back as that camera.
    s.xdo(&["key", "c"]);
    let snippet = s.dir.join("saved.camera.cfg");
    let text = raytracer::live::camera_snippet(&s.camera);
    wait_for(&mut s.window, "the camera snippet", NEXT_FRAME, || {
        printed(&s.dir)
            .contains(&format!("wrote {}:\n{text}", snippet.display()))
            .then_some(())
    });
    assert_eq!(std::fs::read_to_string(&snippet).unwrap(), text);

    // H prints the keys; N says there is no denoiser in this build.
    s.xdo(&["key", "h"]);
    wait_for(&mut s.window, "the keys on stdout", NEXT_FRAME, || {
        printed(&s.dir)
            .contains(raytracer::view::keys::HELP)
            .then_some(())
    });
    #[cfg(not(feature = "denoise"))]
    {
        s.xdo(&["key", "n"]);
        let collected = s.window.stderr.clone();
        wait_for(&mut s.window, "the denoiser's absence", NEXT_FRAME, || {
            let text = collected.lock().unwrap().clone();
            text.contains("view: no denoiser: ").then_some(())
        });
    }

    // Esc quits with status 0; the window is gone from the display.
    s.xdo(&["key", "Escape"]);
    assert_exits_cleanly(&mut s.window);
    let (found, _) = xdotool(&s.display, &["search", "--name", "^example\\.cfg"]);
    assert!(!found, "no window {id} is left");
}
