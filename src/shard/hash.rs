//! The scene hash: SHA-256 of everything a sample is a function of, the flattened buffers both
//! renderers read (with the frame's camera and every setting in the header) and the frame
//! number, but not the number of samples per pixel, which only says where a render stops. Two
//! partial renders with the same hash hold samples of one image; any difference in the scene,
//! its size, seed, depth or frame changes it.

use crate::layout::SceneBuffers;
use bytemuck::Pod;
use sha2::{Digest, Sha256};
use std::fmt;

/// A scene's SHA-256.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SceneHash(pub [u8; 32]);

/// What the hash covers is versioned: a change to it changes every hash.
const DOMAIN: &[u8] = b"raytracer scene hash 1\0";

impl SceneHash {
    /// The hash of `buffers` rendered as frame `frame`.
    pub fn of(buffers: &SceneBuffers, frame: u32) -> SceneHash {
        // Every field by name: a field added to the buffers fails to compile here until it is
        // hashed too.
        let SceneBuffers {
            header,
            camera,
            primitives,
            transforms,
            materials,
            geometry,
            texels,
            lights,
            bvh_nodes,
            environment,
            bvh_depth,
        } = buffers;
        let mut h = Sha256::new();
        h.update(DOMAIN);
        let mut header = *header;
        header.samples = 0;
        h.update(bytemuck::bytes_of(&header));
        h.update(bytemuck::bytes_of(camera));
        records(&mut h, primitives);
        records(&mut h, transforms);
        records(&mut h, materials);
        records(&mut h, geometry);
        h.update(texels.width.to_le_bytes());
        h.update(texels.height.to_le_bytes());
        h.update(texels.layers.to_le_bytes());
        records(&mut h, &texels.data);
        records(&mut h, lights);
        records(&mut h, bvh_nodes);
        h.update(environment.width.to_le_bytes());
        h.update(environment.height.to_le_bytes());
        records(&mut h, &environment.texels);
        h.update(bvh_depth.to_le_bytes());
        h.update(frame.to_le_bytes());
        SceneHash(h.finalize().into())
    }

    /// Reads the 64 hexadecimal digits `Display` writes.
    pub fn parse(text: &str) -> Option<SceneHash> {
        if text.len() != 64 || !text.is_ascii() {
            return None;
        }
        let mut bytes = [0u8; 32];
        for (i, byte) in bytes.iter_mut().enumerate() {
            *byte = u8::from_str_radix(&text[2 * i..2 * i + 2], 16).ok()?;
        }
        Some(SceneHash(bytes))
    }

    /// The first 12 digits, for messages.
    pub fn short(&self) -> String {
        self.to_string()[..12].to_string()
    }
}

/// A buffer's length, then its bytes, so that records cannot move from one buffer to the next
/// without changing the hash.
fn records<T: Pod>(h: &mut Sha256, records: &[T]) {
    h.update((records.len() as u64).to_le_bytes());
    h.update(bytemuck::cast_slice(records));
}

impl fmt::Display for SceneHash {
    /// 64 lowercase hexadecimal digits.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.iter().try_for_each(|b| write!(f, "{b:02x}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::MemoryResolver;
    use crate::layout::flatten;
    use crate::scene::load_str;

    fn buffers(text: &str) -> SceneBuffers {
        let loaded = load_str("h.cfg", text, &MemoryResolver::new()).unwrap();
        flatten(&loaded.scene).unwrap()
    }

    const SCENE: &str = "camera : { resolution = { width = 8; height = 6; }; samples = 4; \
        look_from = { x = 0; y = 1; z = -5; }; look_at = { x = 0; y = 0; z = 0; }; \
        up = { x = 0; y = 1; z = 0; }; };\n\
        primitives : { spheres = ( { x = 0; y = 0; z = 0; r = 1; \
        material = { name = \"Lambertian\"; color = { r = 0.5; g = 0.5; b = 0.5; }; }; } ); };\n\
        lights : { ambient = 0.5; };\n";

    #[test]
    fn the_hash_is_stable_and_ignores_only_the_sample_count() {
        let a = SceneHash::of(&buffers(SCENE), 0);
        assert_eq!(
            a,
            SceneHash::of(&buffers(SCENE), 0),
            "flattening is deterministic"
        );
        let more = SCENE.replace("samples = 4", "samples = 400");
        assert_eq!(a, SceneHash::of(&buffers(&more), 0));
        assert_ne!(a, SceneHash::of(&buffers(SCENE), 1), "the frame counts");
        for change in [
            SCENE.replace("r = 1;", "r = 1.001;"),
            SCENE.replace("samples = 4;", "samples = 4; seed = 1;"),
            SCENE.replace("samples = 4;", "samples = 4; maxDepth = 7;"),
            SCENE.replace("width = 8", "width = 9"),
            SCENE.replace("ambient = 0.5", "ambient = 0.6"),
            SCENE.replace("y = 1; z = -5", "y = 1; z = -6"),
        ] {
            assert_ne!(a, SceneHash::of(&buffers(&change), 0), "{change}");
        }
        assert_eq!(SceneHash::parse(&a.to_string()), Some(a));
        assert_eq!(a.short().len(), 12);
        assert_eq!(SceneHash::parse("00"), None);
        assert_eq!(SceneHash::parse(&"g".repeat(64)), None);
    }
}
