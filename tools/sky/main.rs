//! Writes the generated environment map of `scenes/sky.cfg`:
//! `cargo run --example sky -- scenes/sky.hdr` (the default path). `tests/environment.rs`
//! checks that the committed file is exactly what this writes.

#[path = "generate.rs"]
mod generate;

use std::path::PathBuf;

fn main() {
    let path = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from("scenes/sky.hdr"), PathBuf::from);
    let (w, h) = generate::SKY_SIZE;
    if let Err(err) = std::fs::write(&path, generate::sky_hdr(w, h)) {
        eprintln!("error: cannot write {}: {err}", path.display());
        std::process::exit(1);
    }
    println!("wrote {}", path.display());
}
