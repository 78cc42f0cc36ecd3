//! Scene-level render tests: every canonical scene renders to valid radiance, renders are
//! deterministic, image files hold the film's numbers, and the `render` command handles its
//! overrides and bad input. Images are tiny so that the suite stays fast in a debug build.

use raytracer::cpu::render::{render, render_counted, RenderOptions};
use raytracer::film::{tonemap::to_srgb8_image, Film};
use raytracer::layout::{flatten, SceneBuffers};
use raytracer::scene;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

/// The scene at `path`, shrunk to `width` pixels wide (the height keeps the file's ratio) and
/// `spp` samples, flattened.
fn buffers(path: &Path, width: u32, spp: u32) -> SceneBuffers {
    let loaded = scene::load_file(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut scene = loaded.scene;
    let c = &mut scene.camera;
    c.height = ((width as f64 * c.height as f64 / c.width as f64).round() as u32).max(1);
    c.width = width;
    c.samples = spp;
    flatten(&scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn opts(threads: usize) -> RenderOptions {
    RenderOptions {
        threads: Some(threads),
        ..Default::default()
    }
}

fn bits(film: &Film) -> Vec<u32> {
    film.sum.iter().flatten().map(|c| c.to_bits()).collect()
}

fn example() -> PathBuf {
    scenes_dir().join("example.cfg")
}

#[test]
fn every_scene_renders_finite_non_negative_radiance() {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(scenes_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "cfg"))
        .collect();
    paths.sort();
    assert!(
        paths.len() >= 10,
        "the canonical scenes are missing: {paths:?}"
    );
    let mut lit = 0;
    for path in &paths {
        let b = buffers(path, 12, 2);
        let r = render_counted(&b, 0..2, &opts(2));
        assert_eq!(r.film.samples, 2);
        for (i, p) in r.film.mean().iter().enumerate() {
            assert!(
                p.iter().all(|c| c.is_finite() && *c >= 0.0),
                "{}: pixel {i} is {p:?}",
                path.display()
            );
        }
        assert!(
            r.rays >= 12 * 12 * 2,
            "{}: one camera ray per sample at least",
            path.display()
        );
        if r.film.sum.iter().flatten().any(|&c| c > 0.0) {
            lit += 1;
        }
    }
    // A renderer that returned black everywhere would pass the checks above.
    assert!(
        lit * 2 > paths.len(),
        "only {lit} of {} scenes show any light",
        paths.len()
    );
}

#[test]
fn one_seed_gives_one_film_whatever_the_thread_count() {
    let b = buffers(&example(), 24, 3);
    let one = render(&b, 0..3, &opts(1));
    let three = render(&b, 0..3, &opts(3));
    assert_eq!(bits(&one), bits(&three));
    let again = render(&b, 0..3, &opts(2));
    assert_eq!(bits(&one), bits(&again));
}

#[test]
fn two_seeds_give_two_films() {
    let mut b = buffers(&example(), 24, 3);
    let first = render(&b, 0..3, &opts(2));
    b.header.seed = b.header.seed.wrapping_add(1);
    let second = render(&b, 0..3, &opts(2));
    let differing = first
        .sum
        .iter()
        .zip(&second.sum)
        .filter(|(a, b)| a != b)
        .count();
    // Most lit pixels change; a handful of always-black ones may not.
    assert!(
        differing * 2 > first.sum.len(),
        "only {differing} pixels differ"
    );
}

#[test]
fn split_sample_ranges_merge_into_the_whole() {
    // The random numbers are keyed by the absolute sample index, so samples 0..2 and 2..4
    // together are the samples 0..4: same mean, up to float summation order.
    let b = buffers(&example(), 16, 4);
    let whole = render(&b, 0..4, &opts(2));
    let mut halves = render(&b, 0..2, &opts(2));
    halves.merge(&render(&b, 2..4, &opts(2)));
    assert_eq!(halves.samples, 4);
    for (a, b) in whole.sum.iter().flatten().zip(halves.sum.iter().flatten()) {
        assert!((a - b).abs() <= 1e-5 * a.abs().max(1.0), "{a} vs {b}");
    }
}

/// Runs `raytracer ARGS` in `dir`.
fn raytracer(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_raytracer"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn the_cli_writes_the_film_the_library_renders_in_each_format() {
    let dir = tempfile::tempdir().unwrap();
    let scene = example();
    let scene = scene.to_str().unwrap();
    let base = [
        "render",
        scene,
        "--backend",
        "cpu",
        "--width",
        "16",
        "--spp",
        "2",
        "--seed",
        "5",
    ];
    for name in ["o.exr", "o.png", "o.ppm"] {
        let out = raytracer(dir.path(), &[&base[..], &["-o", name]].concat());
        assert!(out.status.success(), "{name}: {}", stderr(&out));
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            stdout.starts_with(&format!("wrote {name}: 16x9, 2 spp")),
            "{stdout}"
        );
        assert!(
            stdout.contains("samples/s") && stdout.contains("rays/s"),
            "{stdout}"
        );
    }
    // The same render through the library: 16 wide keeps 1280×720's ratio, 16×9.
    let mut b = buffers(&example(), 16, 2);
    b.header.seed = 5;
    let film = render(&b, 0..2, &opts(1));
    assert_eq!((film.width, film.height), (16, 9));
    let exr = image::open(dir.path().join("o.exr")).unwrap().to_rgb32f();
    let mean: Vec<f32> = film.mean().into_iter().flatten().collect();
    assert_eq!(
        exr.into_raw(),
        mean,
        "the EXR holds the untouched mean radiance"
    );
    let srgb = to_srgb8_image(&film.mean());
    for name in ["o.png", "o.ppm"] {
        let img = image::open(dir.path().join(name)).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (16, 9));
        assert_eq!(img.into_raw(), srgb, "{name} holds the tone-mapped mean");
    }
    assert_eq!(files_in(dir.path()), ["o.exr", "o.png", "o.ppm"]);
}

#[test]
fn height_alone_keeps_the_ratio_and_the_default_output_is_the_stem() {
    let dir = tempfile::tempdir().unwrap();
    let scene = example();
    let out = raytracer(
        dir.path(),
        &[
            "render",
            scene.to_str().unwrap(),
            "--backend",
            "cpu",
            "--height",
            "9",
            "--spp",
            "1",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let img = image::open(dir.path().join("example.png")).unwrap();
    // 9 · 1280 / 720 = 16.
    assert_eq!((img.width(), img.height()), (16, 9));
}

#[test]
fn a_bad_extension_fails_before_rendering_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let scene = example();
    let out = raytracer(
        dir.path(),
        &["render", scene.to_str().unwrap(), "-o", "o.jpg"],
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("film: o.jpg: unknown image extension (expected .png, .ppm or .exr)"),
        "{}",
        stderr(&out)
    );
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn a_missing_scene_fails_with_its_name_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = raytracer(dir.path(), &["render", "nowhere.cfg", "-o", "o.png"]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains("nowhere.cfg"), "{err}");
    assert!(err.contains("invalid scene, nothing rendered"), "{err}");
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn an_invalid_scene_reports_its_location_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.cfg"), "camera = { samples = ; };\n").unwrap();
    let out = raytracer(dir.path(), &["render", "bad.cfg"]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains("bad.cfg:1:"),
        "the error names file:line:col: {err}"
    );
    assert_eq!(files_in(dir.path()), ["bad.cfg"]);
}

#[test]
fn an_unwritable_output_names_the_path_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let scene = example();
    let out = raytracer(
        dir.path(),
        &[
            "render",
            scene.to_str().unwrap(),
            "--backend",
            "cpu",
            "--width",
            "8",
            "--spp",
            "1",
            "-o",
            "no/such/dir/o.png",
        ],
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("film: no/such/dir/o.png: "),
        "{}",
        stderr(&out)
    );
    assert!(files_in(dir.path()).is_empty());
}

#[cfg(unix)]
#[test]
fn ctrl_c_saves_the_samples_so_far() {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    let dir = tempfile::tempdir().unwrap();
    let scene = example();
    // 100,000 samples of 16×9 pixels take minutes: the interrupt comes long before the end.
    let mut child = Command::new(env!("CARGO_BIN_EXE_raytracer"))
        .current_dir(dir.path())
        .args([
            "render",
            scene.to_str().unwrap(),
            "--backend",
            "cpu",
            "--width",
            "16",
        ])
        .args(["--spp", "100000", "-v", "-o", "o.exr"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The handler is installed before the scene loads, and `-v` prints once it is flattened:
    // from that line on, an interrupt is caught.
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut line = String::new();
    while !line.starts_with("flattened:") {
        line.clear();
        assert!(
            err.read_line(&mut line).unwrap() > 0,
            "no `flattened:` line on stderr"
        );
    }
    // Long enough for the first passes (65,536 pixel-samples each) to finish.
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(130), "{stdout}");
    assert!(stdout.contains("of 100000 samples)"), "{stdout}");
    let img = image::open(dir.path().join("o.exr")).unwrap().to_rgb32f();
    assert_eq!(img.dimensions(), (16, 9));
    assert!(
        img.pixels().any(|p| p.0.iter().any(|&c| c > 0.0)),
        "the saved image is black"
    );
    assert_eq!(files_in(dir.path()), ["o.exr"]);
}

#[test]
fn scene_warnings_are_printed_with_their_location_and_the_render_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    // An 8×8 image under a 16:9 viewport: the scene warns that the image is stretched.
    let cfg = "camera = {\n  resolution = { width = 8; height = 8; };\n  \
               aspectRatio = { width = 16.0; height = 9.0; };\n  samples = 1;\n  \
               look_from = { x = 0.0; y = 0.0; z = 0.0; };\n  \
               look_at = { x = 0.0; y = 0.0; z = -1.0; };\n  \
               up = { x = 0.0; y = 1.0; z = 0.0; };\n};\nlights = { ambient = 0.5; };\n";
    std::fs::write(dir.path().join("wide.cfg"), cfg).unwrap();
    let out = raytracer(
        dir.path(),
        &["render", "wide.cfg", "--backend", "cpu", "-o", "w.exr"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(err.contains("warning: aspectRatio"), "{err}");
    assert!(
        err.contains("wide.cfg:3:"),
        "the warning points at the aspectRatio line: {err}"
    );
    // Nothing to hit: every pixel sees the ambient radiance, exactly.
    let img = image::open(dir.path().join("w.exr")).unwrap().to_rgb32f();
    assert_eq!(img.dimensions(), (8, 8));
    assert!(
        img.pixels().all(|p| p.0 == [0.5; 3]),
        "{:?}",
        img.get_pixel(0, 0)
    );
}

#[test]
fn feature_options_are_refused_before_rendering_when_they_cannot_be_honoured() {
    let dir = tempfile::tempdir().unwrap();
    let scene = example();
    let scene = scene.to_str().unwrap();
    // AOV layers live in an EXR.
    let out = raytracer(
        dir.path(),
        &["render", scene, "--aov", "depth", "-o", "o.png"],
    );
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        stderr(&out),
        "error: o.png: --aov writes layers of an OpenEXR image; name an .exr output\n"
    );
    // A build without the feature says how to get a denoiser; with it, tests/denoise.rs
    // checks a missing library the same way.
    if !cfg!(feature = "denoise") {
        let out = raytracer(dir.path(), &["render", scene, "--denoise", "-o", "o.png"]);
        assert_eq!(out.status.code(), Some(1));
        let err = stderr(&out);
        assert!(err.contains("the `denoise` feature is off"), "{err}");
        assert!(err.contains("tools/install-oidn"), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    assert!(files_in(dir.path()).is_empty());
}
