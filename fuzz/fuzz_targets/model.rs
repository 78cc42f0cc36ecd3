//! Fuzz target: `scene::model::load` on arbitrary bytes, read as an OBJ, a glTF or a GLB file
//! by the first byte, with a reader that offers one MTL library and one binary buffer. Every
//! outcome is used, so that a panic anywhere in reading a model (in this crate, `tobj` or
//! `gltf`) shows; every mesh it returns must hold only in-range indices.
//!
//! Seed it with the generated models: `cargo fuzz run model fuzz/corpus/model scenes/models`
//! (each file's first byte then picks its format, so seeds are best prefixed by 0, 1 or 2).

#![no_main]

use libfuzzer_sys::fuzz_target;
use raytracer::scene::model;

fuzz_target!(|data: &[u8]| {
    let Some((&kind, bytes)) = data.split_first() else {
        return;
    };
    let name = ["m.obj", "m.gltf", "m.glb"][usize::from(kind % 3)];
    let read = |path: &str| -> Result<(String, Vec<u8>), String> {
        match path {
            "m.mtl" => Ok((path.to_string(), b"newmtl a\nKd 0.5 0.5 0.5\nKe 1 1 1\n".to_vec())),
            "m.bin" => Ok((path.to_string(), (0..=255u8).cycle().take(4096).collect())),
            _ => Err(format!("cannot read `{path}`")),
        }
    };
    match model::load(name, bytes, &read, &model::quiet) {
        Ok(m) => {
            for mesh in &m.meshes {
                let n = mesh.positions.len() as u32;
                assert!(mesh.triangles.iter().flatten().all(|&i| i < n), "index out of range");
                assert!(mesh.positions.iter().all(|p| p.is_finite()));
            }
            for &(mesh, _) in &m.placements {
                assert!(mesh < m.meshes.len(), "placement of a missing mesh");
            }
        }
        Err(err) => {
            let _ = err.to_string();
        }
    }
});
