//! The CPU-only build (`cargo test --no-default-features --test cpu_only`, a step of
//! `tools/test`): a binary built without the `gpu` feature links no GPU crate, renders on the
//! CPU, and refuses a request for the GPU with an error that names the missing feature, writing
//! nothing. In a default build (with `gpu`) this file holds no tests: the checks are of the other
//! build.
#![cfg(not(feature = "gpu"))]

use std::path::Path;
use std::process::Command;

const BINARY: &str = env!("CARGO_BIN_EXE_raytracer");

fn scene() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/example.cfg")
}

/// True when `haystack` holds `needle`.
fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

#[test]
fn the_binary_holds_no_gpu_crate() {
    let binary = std::fs::read(BINARY).expect("the binary");
    // A linked crate leaves its name in the symbols and panic locations of the binary (the
    // default build holds each of these many times over).
    for name in ["wgpu_core", "wgpu_hal", "wgpu_types", "naga::front"] {
        assert!(
            !contains(&binary, name.as_bytes()),
            "{name} is linked into the CPU-only binary"
        );
    }
}

#[test]
fn it_renders_on_the_cpu() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("example.png");
    let run = Command::new(BINARY)
        .args([
            "render", "--width", "32", "--height", "18", "--spp", "4", "-o",
        ])
        .arg(&out)
        .arg(scene())
        .output()
        .expect("run the binary");
    assert!(run.status.success(), "{run:?}");
    let image = image::open(&out).expect("a PNG").to_rgb8();
    assert_eq!(image.dimensions(), (32, 18));
    let lit = image
        .pixels()
        .filter(|p| p.0.iter().any(|&c| c > 16))
        .count();
    assert!(lit > 32 * 18 / 2, "only {lit} pixels are lit");
}

#[test]
fn a_request_for_the_gpu_is_an_error_that_names_the_feature() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("gpu.png");
    for args in [
        &["render", "--backend", "gpu"][..],
        &["render", "--adapter", "nvidia"],
    ] {
        let run = Command::new(BINARY)
            .args(args)
            .arg("-o")
            .arg(&out)
            .arg(scene())
            .output()
            .expect("run the binary");
        assert_eq!(run.status.code(), Some(1), "{run:?}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(
            stderr.contains("built without the `gpu` feature); pass --backend cpu"),
            "{stderr}"
        );
        assert!(!out.exists(), "no image is written");
    }
    let info = Command::new(BINARY).arg("info").output().expect("run info");
    assert_eq!(info.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&info.stderr).contains("without the `gpu` feature"));
}
