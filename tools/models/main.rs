//! Writes the generated models that the scenes of `scenes/` use:
//! `cargo run --example models -- scenes/models` (the default folder). `tests/mesh.rs` checks
//! that the committed files are exactly what this writes.

#[path = "generate.rs"]
mod generate;

use generate::scene_models;
use std::path::{Path, PathBuf};

fn main() {
    let dir: PathBuf = std::env::args_os()
        .nth(1)
        .map_or_else(|| Path::new("scenes/models").to_path_buf(), PathBuf::from);
    if let Err(err) = std::fs::create_dir_all(&dir) {
        eprintln!("error: cannot create {}: {err}", dir.display());
        std::process::exit(1);
    }
    for (name, bytes) in scene_models() {
        let path = dir.join(name);
        if let Err(err) = std::fs::write(&path, bytes) {
            eprintln!("error: cannot write {}: {err}", path.display());
            std::process::exit(1);
        }
        println!("wrote {}", path.display());
    }
}
