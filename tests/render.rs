//! Scene-level render tests: every canonical scene renders to valid radiance with no invalid
//! sample and no BVH overflow, renders are deterministic and any split merges bit for bit,
//! image files hold the film's numbers, and the `render` command handles its overrides, its
//! output path and bad input. Images are tiny so that the suite stays fast in a debug build.

use raytracer::film::{output::srgb8_bytes, Film};
use raytracer::layout::{flatten, SceneBuffers};
use raytracer::render::{CpuRenderer, Progress, Region, Rendered, Request};
use raytracer::scene;
use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "support/chain.rs"]
mod chain;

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

/// Renders `samples` of `region` (None: the whole image) of `b` on `threads` threads.
fn render_part(
    b: &SceneBuffers,
    samples: std::ops::Range<u32>,
    region: Option<Region>,
    threads: usize,
) -> Rendered {
    let renderer = CpuRenderer::new(b.clone(), Some(threads)).unwrap();
    let region = region.unwrap_or(Region::full(b.header.width, b.header.height));
    let request = Request {
        samples,
        region,
        features: false,
    };
    renderer.render(&request, &Progress::new()).unwrap()
}

/// The film of `samples` of the whole image of `b` on `threads` threads.
fn render(b: &SceneBuffers, samples: std::ops::Range<u32>, threads: usize) -> Film {
    render_part(b, samples, None, threads).film
}

fn example() -> PathBuf {
    scenes_dir().join("example.cfg")
}

#[test]
fn every_scene_renders_valid_radiance_with_no_invalid_sample_and_no_overflow() {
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
        let r = render_part(&b, 0..2, None, 2);
        let name = path.display();
        assert_eq!(r.film.uniform_samples(), Some(2));
        // A NaN or negative sample is dropped and counted: a correct renderer makes none.
        assert_eq!(r.invalid_samples, 0, "{name}: invalid samples");
        assert_eq!(r.overflows, 0, "{name}: BVH stack overflows");
        for (i, p) in r.film.mean().iter().enumerate() {
            assert!(
                p.iter().all(|c| c.is_finite() && *c >= 0.0),
                "{name}: pixel {i} is {p:?}"
            );
        }
        // The image is 12 pixels wide and as tall as the file's ratio makes it.
        let samples = b.header.width * b.header.height * 2;
        assert!(
            r.rays >= samples.into(),
            "{name}: one camera ray per sample at least ({} for {samples} samples)",
            r.rays
        );
        if r.film.sums().iter().flatten().any(|&c| c > 0) {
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
fn a_bvh_stack_overflow_is_counted_and_drops_only_what_it_must() {
    // A tree as deep as the stack is walked whole; one deeper counts one overflow per camera
    // ray, and misses the sphere only where its node is the one dropped.
    for (buffers, per_ray, lit) in chain::overflow_cases() {
        let r = render_part(&buffers, 0..3, None, 2);
        assert_eq!(r.overflows, per_ray * 16 * 3);
        let want = if lit { [0.5; 3] } else { [0.0; 3] };
        assert!(
            r.film.mean().iter().all(|p| *p == want),
            "{:?}",
            r.film.mean()[0]
        );
    }
}

#[test]
fn one_seed_gives_one_film_whatever_the_thread_count() {
    let b = buffers(&example(), 24, 3);
    let one = render(&b, 0..3, 1);
    assert_eq!(one, render(&b, 0..3, 3));
    assert_eq!(one, render(&b, 0..3, 2));
}

#[test]
fn two_seeds_give_two_films() {
    let mut b = buffers(&example(), 24, 3);
    let first = render(&b, 0..3, 2);
    b.header.seed = b.header.seed.wrapping_add(1);
    let second = render(&b, 0..3, 2);
    let differing = first
        .sums()
        .iter()
        .zip(second.sums())
        .filter(|(a, b)| a != b)
        .count();
    // Most lit pixels change; a handful of always-black ones may not.
    assert!(
        differing * 2 > first.sums().len(),
        "only {differing} pixels differ"
    );
}

#[test]
fn split_ranges_and_regions_merge_bit_for_bit_into_the_whole() {
    // The random numbers are keyed by the absolute sample index and the sums are integers, so
    // samples 0..2 and 2..5 of four quadrants of odd sizes are exactly the one-shot film.
    let b = buffers(&example(), 17, 5);
    let (w, h) = (b.header.width, b.header.height);
    let whole = render(&b, 0..5, 2);
    let mut merged = Film::new(Region::full(w, h));
    let (cx, cy) = (7, 4);
    let quadrants = [
        Region {
            x: 0,
            y: 0,
            width: cx,
            height: cy,
        },
        Region {
            x: cx,
            y: 0,
            width: w - cx,
            height: cy,
        },
        Region {
            x: 0,
            y: cy,
            width: cx,
            height: h - cy,
        },
        Region {
            x: cx,
            y: cy,
            width: w - cx,
            height: h - cy,
        },
    ];
    for region in quadrants {
        for samples in [0..2, 2..5] {
            let part = render_part(&b, samples, Some(region), 3);
            assert_eq!(part.film.region(), region);
            merged.merge(&part.film).unwrap();
        }
    }
    assert_eq!(merged, whole);
    assert_eq!(merged.uniform_samples(), Some(5));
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
    let film = render(&b, 0..2, 1);
    assert_eq!((film.width(), film.height()), (16, 9));
    let exr = image::open(dir.path().join("o.exr")).unwrap().to_rgb32f();
    let mean: Vec<f32> = film.mean().into_iter().flatten().collect();
    assert_eq!(
        exr.into_raw(),
        mean,
        "the EXR holds the untouched mean radiance"
    );
    let srgb = srgb8_bytes(&film);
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
    assert_refused(
        &out,
        "film: o.jpg: unknown image extension (expected .png, .ppm or .exr)",
        dir.path(),
        &[],
    );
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

/// `raytracer render SCENE --backend cpu` with `args` in `dir` (8 pixels wide and 1 sample per
/// pixel unless `args` give a size).
fn render_cli(dir: &Path, scene: &str, args: &[&str]) -> std::process::Output {
    let base = ["render", scene, "--backend", "cpu"];
    let size: &[&str] = if args.contains(&"--spp") {
        &[]
    } else {
        &["--width", "8", "--spp", "1"]
    };
    raytracer(dir, &[&base[..], size, args].concat())
}

/// Asserts that a render failed at once with exactly `message` (after `error: `) on stderr, and
/// left `dir` holding only `files`.
fn assert_refused(out: &std::process::Output, message: &str, dir: &Path, files: &[&str]) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(
        err,
        format!("error: {message}\n"),
        "one message, naming the path once"
    );
    assert!(out.stdout.is_empty(), "nothing rendered");
    assert_eq!(files_in(dir), files);
}

#[test]
fn an_output_in_a_missing_directory_fails_at_once_naming_the_path() {
    let dir = tempfile::tempdir().unwrap();
    // A scene that would take minutes: the check comes before any of it.
    let example = example();
    let out = render_cli(
        dir.path(),
        example.to_str().unwrap(),
        &[
            "--spp",
            "100000",
            "--width",
            "64",
            "-o",
            "no/such/dir/o.png",
        ],
    );
    assert_refused(
        &out,
        "film: cannot write no/such/dir/o.png: the directory no/such/dir does not exist",
        dir.path(),
        &[],
    );
}

#[test]
fn an_output_that_is_a_directory_or_under_a_file_fails_at_once() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("d.png")).unwrap();
    std::fs::write(dir.path().join("f"), b"").unwrap();
    let scene = example();
    let scene = scene.to_str().unwrap();
    let out = render_cli(dir.path(), scene, &["-o", "d.png"]);
    assert_refused(
        &out,
        "film: cannot write d.png: it is a directory",
        dir.path(),
        &["d.png", "f"],
    );
    let out = render_cli(dir.path(), scene, &["-o", "f/o.png"]);
    assert_refused(
        &out,
        "film: cannot write f/o.png: f is not a directory",
        dir.path(),
        &["d.png", "f"],
    );
}

#[cfg(unix)]
#[test]
fn an_output_without_write_permission_fails_at_once() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let locked = dir.path().join("locked");
    std::fs::create_dir(&locked).unwrap();
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o555)).unwrap();
    // Permissions do not bind the superuser; sysfs refuses new files to everyone.
    let bound = std::fs::write(locked.join("probe"), b"").is_err();
    let _ = std::fs::remove_file(locked.join("probe"));
    let target = if bound {
        "locked/o.png".to_string()
    } else {
        "/sys/o.png".to_string()
    };
    let scene = example();
    let out = render_cli(dir.path(), scene.to_str().unwrap(), &["-o", &target]);
    assert_refused(
        &out,
        &format!("film: cannot write {target}: permission denied"),
        dir.path(),
        &["locked"],
    );
    assert_eq!(std::fs::read_dir(&locked).unwrap().count(), 0);
    // An existing file that may not be written is refused too (when permissions bind).
    if bound {
        std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o755)).unwrap();
        std::fs::write(locked.join("o.png"), b"old").unwrap();
        std::fs::set_permissions(locked.join("o.png"), std::fs::Permissions::from_mode(0o444))
            .unwrap();
        let out = render_cli(dir.path(), scene.to_str().unwrap(), &["-o", &target]);
        assert_refused(
            &out,
            &format!("film: cannot write {target}: permission denied"),
            dir.path(),
            &["locked"],
        );
        assert_eq!(std::fs::read(locked.join("o.png")).unwrap(), b"old");
    }
}

#[test]
fn the_scene_file_and_the_files_it_includes_are_never_overwritten() {
    let dir = tempfile::tempdir().unwrap();
    let camera = "camera = {\n  resolution = { width = 8; height = 8; };\n  samples = 1;\n  \
                  look_from = { x = 0.0; y = 0.0; z = 0.0; };\n  \
                  look_at = { x = 0.0; y = 0.0; z = -1.0; };\n  \
                  up = { x = 0.0; y = 1.0; z = 0.0; };\n};\n";
    // A scene file named like an image: with no -o, the default output is the file itself.
    let scene = format!("{camera}@include \"light.png\"\n");
    std::fs::write(dir.path().join("scene.png"), &scene).unwrap();
    std::fs::write(
        dir.path().join("light.png"),
        "lights = { ambient = 0.5; };\n",
    )
    .unwrap();
    let out = raytracer(dir.path(), &["render", "scene.png", "--backend", "cpu"]);
    assert_refused(
        &out,
        "cannot write scene.png: it is the scene file; name another output with -o",
        dir.path(),
        &["light.png", "scene.png"],
    );
    let out = raytracer(
        dir.path(),
        &[
            "render",
            "scene.png",
            "--backend",
            "cpu",
            "-o",
            "./light.png",
        ],
    );
    assert_refused(
        &out,
        "cannot write ./light.png: the scene reads it (@include of light.png); name another \
         output with -o",
        dir.path(),
        &["light.png", "scene.png"],
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("scene.png")).unwrap(),
        scene
    );
    // Another name renders.
    let out = raytracer(
        dir.path(),
        &["render", "scene.png", "--backend", "cpu", "-o", "o.png"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn a_thread_count_out_of_range_is_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let scene = example();
    for threads in ["0", "1025", "4000000000"] {
        let out = render_cli(
            dir.path(),
            scene.to_str().unwrap(),
            &["--threads", threads, "-o", "o.png"],
        );
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "a usage error: {err}");
        assert!(
            err.contains(&format!(
                "invalid value '{threads}' for '--threads <THREADS>'"
            )) && err.contains("not in 1..=1024"),
            "{err}"
        );
        assert!(files_in(dir.path()).is_empty());
    }
}

#[cfg(unix)]
#[test]
fn ctrl_c_saves_the_samples_of_the_passes_finished() {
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
        .args(["--spp", "100000", "-o", "o.exr"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // stderr is not a terminal, so progress comes as plain lines, the first when the first
    // pass has finished: from then on an interrupt saves an image.
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut line = String::new();
    while !line.starts_with("progress: ") {
        line.clear();
        assert!(
            err.read_line(&mut line).unwrap() > 0,
            "no `progress:` line on stderr"
        );
    }
    assert!(line.contains("M samples/s, ETA "), "{line}");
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

#[cfg(not(feature = "gpu"))]
#[test]
fn a_build_without_the_gpu_feature_says_so_when_the_gpu_is_asked_for() {
    let dir = tempfile::tempdir().unwrap();
    let scene = example();
    let out = raytracer(
        dir.path(),
        &[
            "render",
            scene.to_str().unwrap(),
            "--backend",
            "gpu",
            "-o",
            "o.png",
        ],
    );
    assert_refused(
        &out,
        "this build has no GPU renderer (it was built without the `gpu` feature); pass \
         --backend cpu",
        dir.path(),
        &[],
    );
    let out = raytracer(dir.path(), &["info"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        stderr(&out),
        "error: this build has no GPU renderer (it was built without the `gpu` feature)\n"
    );
    // The default backend renders on the CPU.
    let out = render_cli(dir.path(), scene.to_str().unwrap(), &["-o", "o.png"]);
    assert!(out.status.success(), "{}", stderr(&out));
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
    let message = "o.png: --aov writes layers of an OpenEXR image; name an .exr output";
    assert_refused(&out, message, dir.path(), &[]);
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
