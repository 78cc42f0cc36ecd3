//! Fuzz target: `scene::load_str` on arbitrary UTF-8, with an in-memory resolver offering a
//! valid camera section to include. Every outcome is used (the summary of a loaded scene, every
//! diagnostic rendered, the layout of a loaded one) so that a panic anywhere in loading,
//! reporting or flattening shows, and a scene the loader accepts but `layout` refuses fails.
//!
//! Seed it with the real scenes so that mutations start from valid structure:
//! `cargo fuzz run scene fuzz/corpus/scene scenes tests/scene/err tests/scene/warn`.

#![no_main]

use libfuzzer_sys::fuzz_target;
use raytracer::config::MemoryResolver;
use raytracer::scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let resolver = MemoryResolver::new().with_file(
        "camera.cfg",
        "camera : { look_from = { x = 0; y = 0; z = -5; }; look_at = { x = 0; y = 0; z = 0; }; \
         up = { x = 0; y = 1; z = 0; }; };\n",
    );
    match scene::load_str("fuzz.cfg", text, &resolver) {
        Ok(loaded) => {
            let _ = raytracer::cli::check::summary("fuzz.cfg", &loaded.scene);
            let _ = loaded.rendered_warnings();
            for object in &loaded.scene.objects {
                assert!(
                    (object.material.0 as usize) < loaded.scene.materials.len(),
                    "an object's material id is out of the material table"
                );
                assert!(
                    scene::Transform::invert(&object.world_from_object()).is_ok(),
                    "a loaded transform must be invertible in 32-bit floats"
                );
            }
            // Whatever the loader accepts, the layout accepts (what `check` promises `render`).
            if let Err(err) = raytracer::layout::flatten(&loaded.scene) {
                panic!("a loaded scene does not lay out: {err}");
            }
        }
        Err(err) => {
            assert!(!err.diagnostics.is_empty(), "a failed load has no diagnostic");
            let _ = err.to_string();
        }
    }
});
