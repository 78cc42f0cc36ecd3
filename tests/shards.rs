//! Partial renders through the CLI: shards of samples, regions and frames merge into exactly the
//! one-shot render; `merge` refuses other renders, overlaps, gaps, and corrupt, truncated or
//! foreign files, naming the file and writing nothing; a killed render continues from its
//! checkpoint to the image one run makes; two renders sharing an output are caught. Images are
//! tiny so that the suite stays fast in a debug build.

use raytracer::shard::Partial;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn scene(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name);
    path.to_str().unwrap().to_string()
}

/// `raytracer ARGS` in `dir`.
fn raytracer(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_raytracer"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

/// `raytracer ARGS` in `dir`, which must succeed.
fn ok(dir: &Path, args: &[&str]) -> String {
    let out = raytracer(dir, args);
    assert!(out.status.success(), "{args:?}: {}", stderr(&out));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// `raytracer ARGS` in `dir`, which must fail with exit code 1, print `message` and leave the
/// directory's files as they were.
fn refused(dir: &Path, args: &[&str], message: &str) {
    refused_with(1, dir, args, message);
}

/// As `refused`, with exit code `code` (2: the command line's parser refused an option).
fn refused_with(code: i32, dir: &Path, args: &[&str], message: &str) {
    let before = files_in(dir);
    let out = raytracer(dir, args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
    assert!(err.contains(message), "{args:?}:\n{err}\nwants: {message}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(files_in(dir), before, "{args:?} wrote or removed a file");
}

fn stderr(out: &Output) -> String {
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

/// The pixels of an EXR image as the bits of their 32-bit floats.
fn exr_bits(path: &Path) -> Vec<u32> {
    let img = image::open(path).unwrap().to_rgb32f();
    img.as_raw().iter().map(|c| c.to_bits()).collect()
}

/// The example scene at 24×16 pixels and `spp` samples, on the CPU.
fn example_args(spp: &str) -> Vec<String> {
    let args = [
        "--backend",
        "cpu",
        "--width",
        "24",
        "--height",
        "16",
        "--spp",
        spp,
    ];
    let mut all = vec!["render".to_string(), scene("example.cfg")];
    all.extend(args.iter().map(|s| s.to_string()));
    all
}

fn with<'a>(base: &'a [String], more: &[&'a str]) -> Vec<&'a str> {
    base.iter()
        .map(String::as_str)
        .chain(more.iter().copied())
        .collect()
}

#[test]
fn sample_shards_and_region_shards_merge_into_the_one_shot_render_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = example_args("12");
    ok(d, &with(&base, &["-o", "one.exr"]));
    ok(d, &with(&base, &["--partial", "-o", "whole.exr"]));
    for i in 0..3 {
        let shard = format!("{i}/3");
        ok(d, &with(&base, &["--shard", &shard, "-o", "s-{shard}.exr"]));
    }
    let merged = ok(
        d,
        &[
            "merge",
            "s-0000.exr",
            "s-0001.exr",
            "s-0002.exr",
            "-o",
            "m.exr",
        ],
    );
    assert!(merged.starts_with("merged 3 parts into m.exr: 24x16, 12 samples per pixel"));
    assert_eq!(exr_bits(&d.join("m.exr")), exr_bits(&d.join("one.exr")));
    // Regions of unequal sizes, each split into its own sample ranges.
    let pieces = [
        ("0,0,10,16", "0..12"),
        ("10,0,14,7", "0..5"),
        ("10,0,14,7", "5..12"),
        ("10,7,14,9", "0..1"),
        ("10,7,14,9", "1..12"),
    ];
    let mut names = Vec::new();
    for (i, (region, samples)) in pieces.iter().enumerate() {
        let name = format!("r{i}.exr");
        ok(
            d,
            &with(
                &base,
                &["--region", region, "--samples", samples, "-o", &name],
            ),
        );
        names.push(name);
    }
    let mut args: Vec<&str> = vec!["merge"];
    args.extend(names.iter().map(String::as_str));
    ok(d, &[&args[..], &["-o", "r.exr"]].concat());
    assert_eq!(exr_bits(&d.join("r.exr")), exr_bits(&d.join("one.exr")));
    // The parts' exact sums add up to those of the whole.
    let whole = Partial::read(&d.join("whole.exr")).unwrap().film;
    let mut sum = raytracer::film::Film::new(whole.region());
    for name in ["s-0000.exr", "s-0001.exr", "s-0002.exr"] {
        sum.merge(&Partial::read(&d.join(name)).unwrap().film)
            .unwrap();
    }
    assert_eq!(sum, whole);
}

#[test]
fn merge_refuses_other_renders_overlaps_and_gaps_naming_the_part() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = example_args("8");
    for (name, extra) in [
        ("a.exr", &["--samples", "0..4"][..]),
        ("b.exr", &["--samples", "4..8"]),
        ("c.exr", &["--samples", "2..6"]),
        ("seed.exr", &["--samples", "4..8", "--seed", "9"]),
    ] {
        ok(d, &with(&base, &[extra, &["-o", name]].concat()));
    }
    // The same scene but for one setting: another scene hash.
    let text = std::fs::read_to_string(scene("example.cfg")).unwrap();
    let deeper = text.replacen("camera :\n{", "camera :\n{\n  maxDepth = 3;", 1);
    assert_ne!(deeper, text);
    std::fs::write(d.join("depth.cfg"), deeper).unwrap();
    let mut depth = base.clone();
    depth[1] = "depth.cfg".to_string();
    ok(d, &with(&depth, &["--samples", "4..8", "-o", "depth.exr"]));
    let other = [
        "--backend",
        "cpu",
        "--width",
        "24",
        "--height",
        "16",
        "--spp",
        "8",
    ];
    let sphere = scene("sphere.cfg");
    ok(
        d,
        &[
            &["render", &sphere][..],
            &other,
            &["--samples", "4..8", "-o", "sphere.exr"],
        ]
        .concat(),
    );
    fn merge<'a>(parts: &[&'a str]) -> Vec<&'a str> {
        [&["merge"][..], parts, &["-o", "out.png"]].concat()
    }
    refused(
        d,
        &merge(&["a.exr", "seed.exr"]),
        "merge: seed.exr and a.exr are parts of different renders: seeds 9 and 0",
    );
    refused(d, &merge(&["a.exr", "depth.exr"]), "merge: depth.exr and a.exr are parts of different renders: different scenes or settings (scene hashes ");
    refused(
        d,
        &merge(&["a.exr", "sphere.exr"]),
        "merge: sphere.exr and a.exr are parts of different renders:",
    );
    refused(
        d,
        &merge(&["a.exr", "b.exr", "c.exr"]),
        "merge: a.exr and c.exr overlap: both hold samples 2..4 of the pixels 24×16 at (0, 0)",
    );
    refused(
        d,
        &merge(&["a.exr", "a.exr", "b.exr"]),
        "merge: a.exr and a.exr overlap",
    );
    refused(d, &merge(&["b.exr"]), "merge: the parts do not cover the image: 50.00% of the samples are in no part (1536 of the 3072 pixel samples of 24x16 pixels at 8 samples per pixel), among them samples 0..4 of the pixels 24×16 at (0, 0); --allow-partial writes");
    refused(
        d,
        &["merge", "a.exr", "b.exr", "-o", "a.exr"],
        "cannot write a.exr: it is one of the parts",
    );
    let out = raytracer(d, &["merge", "b.exr", "--allow-partial", "-o", "half.exr"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("warning: 50.00% of the samples are in no part"));
    ok(
        d,
        &with(
            &base,
            &["--samples", "4..8", "--partial", "-o", "b-again.exr"],
        ),
    );
    // The mean of the samples there are: those of the part alone.
    ok(
        d,
        &["merge", "b-again.exr", "--allow-partial", "-o", "again.exr"],
    );
    assert_eq!(
        exr_bits(&d.join("half.exr")),
        exr_bits(&d.join("again.exr"))
    );
}

/// `part.exr` with its bytes changed by `damage`, written to `name`.
fn damaged(d: &Path, name: &str, damage: impl Fn(&mut Vec<u8>)) {
    let mut bytes = std::fs::read(d.join("b.exr")).unwrap();
    damage(&mut bytes);
    std::fs::write(d.join(name), bytes).unwrap();
}

#[test]
fn corrupt_truncated_and_foreign_files_are_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = example_args("8");
    ok(d, &with(&base, &["--samples", "0..4", "-o", "a.exr"]));
    ok(d, &with(&base, &["--samples", "4..8", "-o", "b.exr"]));
    ok(d, &with(&base, &["-o", "image.exr"]));
    let len = std::fs::read(d.join("b.exr")).unwrap().len();
    damaged(d, "truncated.exr", |b| b.truncate(len * 2 / 3));
    damaged(d, "flipped.exr", |b| b[len - 40] ^= 0x10);
    damaged(d, "empty.exr", |b| b.clear());
    std::fs::write(d.join("text.exr"), "not an image\n").unwrap();
    // A sum changed where the decoder cannot see it: the recorded checksum no longer fits.
    damaged(d, "checksum.exr", |b| {
        let name = b"raytracer.checksum\0string\0";
        let at = b.windows(name.len()).position(|w| w == name).unwrap() + name.len() + 4;
        b[at] = if b[at] == b'0' { b'1' } else { b'0' };
    });
    let cases = [
        ("truncated.exr", "truncated.exr: its pixel data cannot be read, the file is truncated or corrupt"),
        ("flipped.exr", "flipped.exr: its pixel data cannot be read, the file is truncated or corrupt"),
        (
            "checksum.exr",
            "checksum.exr: its pixel data do not match their checksum",
        ),
        ("empty.exr", "empty.exr: not a readable OpenEXR file"),
        ("text.exr", "text.exr: not a readable OpenEXR file"),
        ("image.exr", "image.exr: an OpenEXR file, but not a partial render (it has no raytracer.format attribute)"),
        ("missing.exr", "missing.exr: "),
    ];
    for (file, message) in cases {
        refused(
            d,
            &["merge", "a.exr", file, "-o", "out.exr"],
            &format!("error: merge: {message}"),
        );
        refused(
            d,
            &with(&base, &["--resume", file, "-o", "out.exr"]),
            &format!("error: cannot resume: {message}"),
        );
        refused(
            d,
            &with(&base, &["--resume", file]),
            &format!("error: cannot resume: {message}"),
        );
    }
}

#[test]
fn two_renders_given_one_output_are_told_apart() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = example_args("8");
    ok(d, &with(&base, &["--shard", "0/2", "-o", "part.exr"]));
    let before = std::fs::read(d.join("part.exr")).unwrap();
    refused(d, &with(&base, &["--shard", "1/2", "-o", "part.exr"]), "error: part.exr already holds a partial render of another shard (it is samples 0..4 of 24×16 at (0, 0), this render samples 4..8 of 24×16 at (0, 0)): two renders must not share an output");
    refused(
        d,
        &with(&base, &["--seed", "3", "--shard", "0/2", "-o", "part.exr"]),
        "error: part.exr already holds a partial render of another shard (seeds 0 and 3)",
    );
    assert_eq!(std::fs::read(d.join("part.exr")).unwrap(), before);
    // Ranges, regions and outputs that cannot be honoured are refused before any work.
    let cases: [(&[&str], &str); 5] = [
        (
            &["--samples", "4..9"],
            "--samples 4..9 reaches past the render's 8 samples per pixel",
        ),
        (
            &["--region", "20,0,5,16"],
            "--region 5×16 at (20, 0) is not part of the 24x16 image",
        ),
        (
            &["--samples", "0..4", "--shard", "0/2"],
            "--samples and a shard both choose the samples: give one",
        ),
        (
            &["--shard", "0/9"],
            "9 shards of 8 samples per pixel: give at least one sample per shard",
        ),
        (
            &["--frame", "1"],
            "--frame 1 is past the scene's 1 frame (0 to 0)",
        ),
    ];
    for (options, message) in cases {
        refused(
            d,
            &with(&base, &[options, &["-o", "x.exr"]].concat()),
            message,
        );
    }
    refused(d, &with(&base, &["--samples", "0..4", "-o", "x.png"]), "x.png: a partial render (samples 0..4 of 8 over the pixels 24×16 at (0, 0)) is written as OpenEXR");
    let parse = "shard 2 of 2 does not exist: shards are numbered 0 to 1";
    refused_with(
        2,
        d,
        &with(&base, &["--shard", "2/2", "-o", "x.exr"]),
        parse,
    );
}

/// Starts `raytracer ARGS` in `dir`, kills it (SIGKILL, as a pre-empted node's job) once
/// `checkpoint` exists, and waits for it to end.
fn kill_after_checkpoint(dir: &Path, args: &[&str], checkpoint: &Path) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_raytracer"))
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !checkpoint.exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the render ended before a checkpoint"
        );
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no checkpoint after a minute"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
}

/// The samples a partial render holds.
fn held(path: &Path) -> std::ops::Range<u32> {
    Partial::read(path).unwrap().meta.samples
}

#[test]
fn a_killed_render_continues_from_its_checkpoint_to_the_one_shot_image() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Enough samples that the render runs for a few seconds, checkpointed every 100 ms.
    let base = example_args("1500");
    ok(d, &with(&base, &["-o", "one.exr"]));
    let args = with(&base, &["--checkpoint-every", "100ms", "-o", "image.exr"]);
    let checkpoint: PathBuf = d.join("image.partial.exr");
    kill_after_checkpoint(d, &args, &checkpoint);
    let before = held(&checkpoint);
    assert!(
        before.start == 0 && before.end > 0 && before.end < 1500,
        "{before:?}"
    );
    assert!(!d.join("image.exr").exists());
    let out = raytracer(d, &args);
    assert!(out.status.success(), "{}", stderr(&out));
    let message = format!(
        "continuing image.partial.exr: it holds samples 0..{} of 0..1500",
        before.end
    );
    assert!(stderr(&out).contains(&message), "{}", stderr(&out));
    assert_eq!(exr_bits(&d.join("image.exr")), exr_bits(&d.join("one.exr")));
    assert_eq!(
        files_in(d),
        ["image.exr", "one.exr"],
        "the checkpoint is removed"
    );

    // A partial output is its own checkpoint, continued by --resume and merged as usual.
    let args = with(
        &base,
        &[
            "--samples",
            "0..1500",
            "--checkpoint-every",
            "100ms",
            "-o",
            "p.exr",
        ],
    );
    kill_after_checkpoint(d, &args, &d.join("p.exr"));
    let before = held(&d.join("p.exr"));
    assert!(before.end < 1500, "{before:?}");
    ok(
        d,
        &[
            "render",
            &scene("example.cfg"),
            "--backend",
            "cpu",
            "--resume",
            "p.exr",
        ],
    );
    assert_eq!(held(&d.join("p.exr")), 0..1500);
    ok(d, &["merge", "p.exr", "-o", "merged.exr"]);
    assert_eq!(
        exr_bits(&d.join("merged.exr")),
        exr_bits(&d.join("one.exr"))
    );
}

#[test]
fn frames_split_among_tasks_merge_into_each_frames_one_shot_render() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let turntable = scene("turntable.cfg");
    let base = [
        "render",
        &turntable,
        "--backend",
        "cpu",
        "--width",
        "12",
        "--height",
        "8",
    ];
    // 8 frames × 2 shards dealt out to 3 tasks.
    for task in 0..3 {
        let shard = format!("{task}/3");
        let split = [
            "--shard",
            &shard,
            "--split",
            "frames",
            "--shards-per-frame",
            "2",
        ];
        ok(
            d,
            &[&base[..], &split, &["-o", "f-{frame}-{shard}.exr"]].concat(),
        );
    }
    assert_eq!(files_in(d).len(), 16);
    let parts: Vec<String> = files_in(d);
    let mut args: Vec<&str> = vec!["merge"];
    args.extend(parts.iter().map(String::as_str));
    let merged = ok(d, &[&args[..], &["-o", "frame-{frame}.exr"]].concat());
    assert_eq!(merged.lines().count(), 8, "{merged}");
    for frame in [0u32, 3, 7] {
        let f = frame.to_string();
        let one = format!("one-{frame}.exr");
        ok(d, &[&base[..], &["--frame", &f, "-o", &one]].concat());
        let image = d.join(format!("frame-{frame:04}.exr"));
        assert_eq!(exr_bits(&image), exr_bits(&d.join(&one)), "frame {frame}");
    }
    assert_ne!(
        exr_bits(&d.join("one-0.exr")),
        exr_bits(&d.join("one-3.exr")),
        "the camera moves"
    );
    refused(
        d,
        &["merge", &parts[0], &parts[2], "-o", "x.exr"],
        "is frame 1 and",
    );
    refused(
        d,
        &[&base[..], &["--frame", "8", "-o", "x.exr"]].concat(),
        "--frame 8 is past the scene's 8 frames (0 to 7)",
    );
}

#[test]
fn a_kubernetes_index_renders_its_shard_and_the_manifest_counts_agree() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = example_args("8");
    let render = |index: &str, count: Option<&str>, name: &str| {
        let mut args = with(&base, &["--shard-from-env", "-o", name]);
        args.extend(count.map(|c| ["--shard-count", c]).into_iter().flatten());
        let mut command = Command::new(env!("CARGO_BIN_EXE_raytracer"));
        command
            .current_dir(d)
            .args(&args)
            .env("JOB_COMPLETION_INDEX", index);
        command.env_remove("SLURM_ARRAY_TASK_ID").output().unwrap()
    };
    for index in ["0", "1"] {
        let out = render(index, Some("2"), &format!("k{index}.exr"));
        assert!(out.status.success(), "{}", stderr(&out));
    }
    assert_eq!(held(&d.join("k1.exr")), 4..8);
    ok(d, &with(&base, &["-o", "one.exr"]));
    ok(d, &["merge", "k0.exr", "k1.exr", "-o", "m.exr"]);
    assert_eq!(exr_bits(&d.join("m.exr")), exr_bits(&d.join("one.exr")));
    let out = render("0", None, "none.exr");
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("pass --shard-count N, the Job's .spec.completions"));

    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/k8s/render-job.yaml");
    let text = std::fs::read_to_string(manifest).unwrap();
    let value = |key: &str| {
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(key))
            .unwrap();
        line.trim_start()[key.len()..].trim().to_string()
    };
    assert_eq!(value("completions:"), value("- --shard-count="));
    assert_eq!(value("completionMode:"), "Indexed");
}

#[test]
fn a_second_render_into_a_running_renders_output_is_caught_at_the_next_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = example_args("3000");
    let args = with(
        &base,
        &[
            "--samples",
            "0..3000",
            "--checkpoint-every",
            "100ms",
            "-o",
            "p.exr",
        ],
    );
    let spawn = || {
        Command::new(env!("CARGO_BIN_EXE_raytracer"))
            .current_dir(d)
            .args(&args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    // The same task submitted twice: the second continues the first's checkpoint, and the
    // first, finding the file is no longer its own, stops rather than overwrite it.
    let mut first = spawn();
    let start = Instant::now();
    while !d.join("p.exr").exists() {
        assert!(
            first.try_wait().unwrap().is_none(),
            "the render ended before a checkpoint"
        );
        assert!(start.elapsed() < Duration::from_secs(60), "no checkpoint");
        std::thread::sleep(Duration::from_millis(20));
    }
    let second = spawn().wait_with_output().unwrap();
    assert!(second.status.success(), "{}", stderr(&second));
    let first = first.wait_with_output().unwrap();
    let err = stderr(&first);
    assert_eq!(first.status.code(), Some(1), "{err}");
    assert!(
        err.contains("p.exr was written by another render (samples 0..")
            && err.contains(
                "while this one ran: two renders share this output path; nothing written"
            ),
        "{err}"
    );
    assert_eq!(held(&d.join("p.exr")), 0..3000);
}
