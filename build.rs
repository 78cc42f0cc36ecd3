//! Assembles the WGSL megakernel: every `shaders/*.wgsl`, sorted by name and concatenated, is
//! written to `$OUT_DIR/render.wgsl` with the start line of each file in
//! `$OUT_DIR/shader_files.rs`, then parsed and validated with naga, so a broken shader fails
//! `cargo build` with its own file name and line. It knows nothing of the renderer beyond the
//! capabilities the device is asked for (none beyond WebGPU's baseline).
//!
//! With the `denoise` feature it also records where Open Image Denoise lives (`$OIDN_DIR/lib`,
//! the directory the `oidn` crate links from) as an rpath of every binary, so that a built
//! binary finds the library without a library path being set.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[path = "src/gpu/source_map.rs"]
mod source_map;

use source_map::FileStart;

/// The name naga's diagnostics give the assembled source; rewritten to the original files.
const ASSEMBLED: &str = "render.wgsl";

fn main() {
    link_denoiser();
    println!("cargo:rerun-if-changed=shaders");
    let dir = Path::new("shaders");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("shaders/ is part of the package")
        .map(|entry| entry.expect("shaders/ is readable").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "wgsl"))
        .collect();
    paths.sort();

    let mut source = String::new();
    let mut names = Vec::new();
    let mut first_lines = Vec::new();
    for path in &paths {
        println!("cargo:rerun-if-changed={}", path.display());
        let text = std::fs::read_to_string(path)
            .unwrap_or_else(|err| panic!("cannot read {}: {err}", path.display()));
        names.push(path.display().to_string());
        first_lines.push(source.matches('\n').count() as u32 + 1);
        source.push_str(&text);
        if !text.ends_with('\n') {
            source.push('\n');
        }
    }
    let files: Vec<FileStart<'_>> = names
        .iter()
        .zip(&first_lines)
        .map(|(name, &first_line)| FileStart { name, first_line })
        .collect();

    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    std::fs::write(out_dir.join("render.wgsl"), &source).expect("OUT_DIR is writable");
    let mut table = String::from("&[\n");
    for file in &files {
        writeln!(
            table,
            "    FileStart {{ name: {:?}, first_line: {} }},",
            file.name, file.first_line
        )
        .expect("writing to a String cannot fail");
    }
    table.push(']');
    std::fs::write(out_dir.join("shader_files.rs"), table).expect("OUT_DIR is writable");

    if let Err(report) = validate(&source, &files) {
        eprintln!("{report}");
        // Cargo shows a build script's stderr only in verbose mode; its `cargo:warning` lines
        // always reach the user, so the report goes there too, one line each.
        for line in report.lines() {
            println!("cargo:warning={line}");
        }
        std::process::exit(1);
    }
}

/// Parses and validates the assembled source; on error, a report naming the original file.
fn validate(source: &str, files: &[FileStart<'_>]) -> Result<(), String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|err| {
        let at = err
            .location(source)
            .map(|loc| (loc.line_number, loc.line_position));
        report(
            files,
            "parse",
            at,
            &err.emit_to_string_with_path(source, ASSEMBLED),
        )
    })?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|err| {
        let at = err
            .location(source)
            .map(|loc| (loc.line_number, loc.line_position));
        report(
            files,
            "validation",
            at,
            &err.emit_to_string_with_path(source, ASSEMBLED),
        )
    })?;
    Ok(())
}

/// With the `denoise` feature: an rpath to `$OIDN_DIR/lib` (made absolute), where the `oidn`
/// crate found the library to link. Without `OIDN_DIR` the crate asks pkg-config, whose
/// libraries are on the loader's own path, so no rpath is needed; a missing library fails the
/// crate's build with its own message.
fn link_denoiser() {
    println!("cargo:rerun-if-env-changed=OIDN_DIR");
    if std::env::var_os("CARGO_FEATURE_DENOISE").is_none() {
        return;
    }
    let Some(dir) = std::env::var_os("OIDN_DIR").filter(|d| !d.is_empty()) else {
        println!(
            "cargo:warning=the denoise feature without OIDN_DIR links Open Image Denoise through \
             pkg-config; `eval \"$(tools/install-oidn)\"` installs it and sets OIDN_DIR"
        );
        return;
    };
    let lib = PathBuf::from(dir).join("lib");
    let lib = std::fs::canonicalize(&lib).unwrap_or_else(|err| {
        panic!(
            "OIDN_DIR: {} is not a directory ({err}); `eval \"$(tools/install-oidn)\"` installs \
             Open Image Denoise and sets OIDN_DIR",
            lib.display()
        )
    });
    println!("cargo:rerun-if-changed={}", lib.display());
    println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib.display());
}

/// The headline `shaders/x.wgsl:LINE:COL: WGSL <stage> error` and the rewritten diagnostic.
fn report(files: &[FileStart<'_>], stage: &str, at: Option<(u32, u32)>, rendered: &str) -> String {
    let place = at
        .and_then(|(line, col)| {
            source_map::locate(files, line).map(|(name, line)| format!("{name}:{line}:{col}: "))
        })
        .unwrap_or_default();
    format!(
        "{place}WGSL {stage} error\n{}",
        source_map::rewrite(files, ASSEMBLED, rendered)
    )
}
