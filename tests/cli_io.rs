//! The command line's input and output bounds: a stdout closed by its reader ends every
//! printing subcommand quietly (exit 0, nothing on stderr, no panic); an input past
//! `config::MAX_INPUT_BYTES` is refused without being read to its end; a scene with thousands
//! of errors on one long line prints a bounded report that still counts them all.

use raytracer::config::{MAX_EXCERPT_CHARS, MAX_SHOWN_DIAGNOSTICS};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn raytracer() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_raytracer"));
    command.current_dir(env!("CARGO_MANIFEST_DIR"));
    command
}

fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

/// Runs `command` with a stdout whose reader is already gone, so that its first write fails
/// with a broken pipe, whatever the timing.
fn with_closed_stdout(command: &mut Command) -> Output {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    command
        .stdout(Stdio::from(writer))
        .stderr(Stdio::piped())
        .output()
        .expect("run raytracer")
}

fn assert_quiet(out: &Output, what: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{what}: {stderr}");
    assert!(!stderr.contains("panicked"), "{what}: {stderr}");
    assert!(!stderr.contains("stdout"), "{what}: {stderr}");
}

#[test]
fn a_closed_stdout_ends_parse_and_check_quietly() {
    let out = with_closed_stdout(
        raytracer()
            .args(["parse", "--json"])
            .arg(scene("example.cfg")),
    );
    assert_quiet(&out, "parse --json");
    assert!(out.stderr.is_empty());
    let out = with_closed_stdout(raytracer().arg("parse").arg(scene("example.cfg")));
    assert_quiet(&out, "parse");
    assert!(out.stderr.is_empty());
    let out = with_closed_stdout(raytracer().arg("check").arg(scene("example.cfg")));
    assert_quiet(&out, "check");
    assert!(out.stderr.is_empty());
}

/// `info` lists GPU adapters, so it exists in builds with the `gpu` feature.
#[cfg(feature = "gpu")]
#[test]
fn a_closed_stdout_ends_info_quietly() {
    // `info` may show what the Vulkan loader prints on stderr, but nothing of its own.
    let out = with_closed_stdout(raytracer().arg("info"));
    assert_quiet(&out, "info");
}

#[test]
fn a_closed_stdout_after_a_render_keeps_the_image_and_exits_0() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let image = dir.path().join("sphere.png");
    let out = with_closed_stdout(
        raytracer()
            .args(["render", "--backend", "cpu", "--spp", "1", "--width", "8"])
            .arg(scene("sphere.cfg"))
            .arg("-o")
            .arg(&image),
    );
    assert_quiet(&out, "render");
    let written = image::open(&image).expect("the image was written");
    assert_eq!(written.width(), 8);
}

#[test]
fn writes_into_the_pipe_of_these_tests_fail() {
    // The pipe really is closed: a shell's `echo` into it dies of SIGPIPE, so the commands
    // above meet a broken pipe too.
    use std::os::unix::process::ExitStatusExt;
    let out = with_closed_stdout(Command::new("sh").args(["-c", "echo x"]));
    assert_eq!(out.status.signal(), Some(13), "{:?}", out.status);
}

#[test]
fn an_endless_input_is_refused_after_the_limit() {
    for command in ["check", "parse"] {
        let out = raytracer()
            .args([command, "/dev/zero"])
            .output()
            .expect("run");
        assert_eq!(out.status.code(), Some(1), "{command}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.starts_with("error: `/dev/zero` is larger than the input limit of 1 GiB\n"),
            "{command}: {stderr}"
        );
    }
}

#[test]
fn thousands_of_errors_on_one_long_line_print_a_bounded_report() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let path = dir.path().join("many.cfg");
    let spheres: Vec<String> = (0..3000)
        .map(|i| format!("{{ x = 0.0; y = 0.0; z = 0.0; r = 1.0; color = {{ r = 0.5; g = 0.5; b = 0.5; }}; colour{i} = 1; }}"))
        .collect();
    let text = format!(
        "camera = {{ look_from = {{ x = 0.0; y = 0.0; z = -5.0; }}; look_at = {{ x = 0.0; y = 0.0; z = 0.0; }}; up = {{ x = 0.0; y = 1.0; z = 0.0; }}; }};\n\
         primitives = {{ spheres = ({}); }};\n",
        spheres.join(", ")
    );
    std::fs::write(&path, &text).expect("write the scene");
    let out = raytracer().arg("check").arg(&path).output().expect("run");
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        stderr.matches("error: unknown key").count(),
        MAX_SHOWN_DIAGNOSTICS,
        "{stderr}"
    );
    let name = path.display();
    assert!(
        stderr.ends_with(&format!(
            "note: 2980 more errors not shown (at most 20 are printed)\n\n{name}: invalid scene (3000 errors)\n"
        )),
        "{stderr}"
    );
    // Each diagnostic shows a window of the 200 kB line, not the line.
    let longest = stderr.lines().map(|l| l.chars().count()).max().unwrap_or(0);
    assert!(
        longest <= MAX_EXCERPT_CHARS + 10,
        "a line of {longest} characters"
    );
    assert!(stderr.len() < 20_000, "{} bytes", stderr.len());
    assert!(text.len() > 200_000);
}
