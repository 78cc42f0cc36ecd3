//! What a partial render records about itself, beside its sums: which render it is a part of
//! (renderer version, scene hash, seed, image size, frame, samples per pixel), which part
//! (region, the sample range asked for and the one held), and who made it (a render id, the
//! backends). Stored as text attributes of the EXR header, `raytracer.*`, so that `exrheader`
//! shows them; nothing here touches files.

use super::hash::SceneHash;
use super::range::{format_samples, parse_samples};
use super::Problem;
use crate::render::Region;
use crate::scene::limits::MAX_RESOLUTION;
use std::ops::Range;

/// The version of the partial-file format this renderer writes and reads.
pub const FORMAT: u32 = 1;

/// The renderer's version, recorded in every partial: samples are the same only within one.
pub const RENDERER: &str = concat!("raytracer ", env!("CARGO_PKG_VERSION"));

/// Between the backends of `PartialMeta::rendered_on`.
pub const BACKENDS_SEPARATOR: &str = "; ";

/// The metadata of a partial render.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PartialMeta {
    /// `RENDERER` of the renderer that made it.
    pub renderer: String,
    /// The flattened scene and settings, frame included (`SceneHash::of`).
    pub scene_hash: SceneHash,
    pub seed: u32,
    pub frame: u32,
    /// The full image, in pixels.
    pub width: u32,
    pub height: u32,
    /// The samples per pixel of the whole render: a complete merge holds `0..spp` of every pixel.
    pub spp: u32,
    /// The pixels this part covers.
    pub region: Region,
    /// The samples this part was asked for.
    pub requested: Range<u32>,
    /// The samples every pixel of the region holds: `requested.start..c`, `c` below the end
    /// while the render is unfinished (a checkpoint, an interrupted render).
    pub samples: Range<u32>,
    /// Made once per render and kept by its resumptions: two renders writing one file are told
    /// apart by it.
    pub render_id: String,
    /// The backends whose samples it holds: "CPU", or "GPU " and the adapter's name, separated
    /// by `BACKENDS_SEPARATOR` (adapter names hold commas: "llvmpipe (LLVM 15.0.6, 256 bits)").
    pub rendered_on: String,
    /// The scene file's name, for people.
    pub scene: String,
}

/// The attribute names, in the order written.
const NAMES: [&str; 14] = [
    "raytracer.format",
    "raytracer.renderer",
    "raytracer.sceneHash",
    "raytracer.seed",
    "raytracer.frame",
    "raytracer.image",
    "raytracer.spp",
    "raytracer.region",
    "raytracer.requested",
    "raytracer.samples",
    "raytracer.renderId",
    "raytracer.renderedOn",
    "raytracer.scene",
    "raytracer.checksum",
];

/// The attribute that marks a file as a partial render.
pub const FORMAT_ATTRIBUTE: &str = NAMES[0];

impl PartialMeta {
    /// Whether every requested sample is held.
    pub fn is_finished(&self) -> bool {
        self.samples == self.requested
    }

    /// The attributes to write, with the CRC-32 of the sums and counts (`checksum`).
    pub fn attributes(&self, checksum: u32) -> Vec<(&'static str, String)> {
        let r = &self.region;
        let values = [
            FORMAT.to_string(),
            self.renderer.clone(),
            self.scene_hash.to_string(),
            self.seed.to_string(),
            self.frame.to_string(),
            format!("{}x{}", self.width, self.height),
            self.spp.to_string(),
            format!("{},{},{},{}", r.x, r.y, r.width, r.height),
            format_samples(&self.requested),
            format_samples(&self.samples),
            self.render_id.clone(),
            self.rendered_on.clone(),
            self.scene.clone(),
            format!("{checksum:08x}"),
        ];
        NAMES.into_iter().zip(values).collect()
    }

    /// The metadata and checksum read from attributes (`get` looks one up by name).
    pub fn from_attributes(
        get: &dyn Fn(&str) -> Option<String>,
    ) -> Result<(PartialMeta, u32), Problem> {
        let text = |name: &'static str| get(name).ok_or(Problem::MissingAttribute(name));
        let format = text(FORMAT_ATTRIBUTE).map_err(|_| Problem::Foreign)?;
        if format.trim() != FORMAT.to_string() {
            return Err(Problem::FormatVersion(format));
        }
        let bad = |name: &'static str, value: &str| Problem::BadAttribute {
            name,
            value: value.to_string(),
        };
        let number = |name: &'static str| -> Result<u32, Problem> {
            let value = text(name)?;
            value.trim().parse().map_err(|_| bad(name, &value))
        };
        let hash = text("raytracer.sceneHash")?;
        let image = text("raytracer.image")?;
        let (width, height) = image
            .split_once('x')
            .and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?)))
            .ok_or_else(|| bad("raytracer.image", &image))?;
        let region = text("raytracer.region")?;
        let range = |name: &'static str| -> Result<Range<u32>, Problem> {
            let value = text(name)?;
            parse_samples(&value).map_err(|_| bad(name, &value))
        };
        let checksum = text("raytracer.checksum")?;
        let meta = PartialMeta {
            renderer: text("raytracer.renderer")?,
            scene_hash: SceneHash::parse(hash.trim())
                .ok_or_else(|| bad("raytracer.sceneHash", &hash))?,
            seed: number("raytracer.seed")?,
            frame: number("raytracer.frame")?,
            width,
            height,
            spp: number("raytracer.spp")?,
            region: super::range::parse_region(&region)
                .map_err(|_| bad("raytracer.region", &region))?,
            requested: range("raytracer.requested")?,
            samples: range("raytracer.samples").or_else(|err| {
                // An unfinished render that holds no samples yet writes `A..A`.
                let value = text("raytracer.samples")?;
                empty_range(&value).ok_or(err)
            })?,
            render_id: text("raytracer.renderId")?,
            rendered_on: text("raytracer.renderedOn")?,
            scene: text("raytracer.scene")?,
        };
        let checksum = u32::from_str_radix(checksum.trim(), 16)
            .map_err(|_| bad("raytracer.checksum", &checksum))?;
        meta.check()?;
        Ok((meta, checksum))
    }

    /// The promises between the fields: an image no larger than a render's, the region inside
    /// it, the samples held a start of those asked for, and those within the render's samples
    /// per pixel.
    fn check(&self) -> Result<(), Problem> {
        let inconsistent = |why: String| Err(Problem::Inconsistent(why));
        // No render is larger, so a file's header cannot make a reader allocate without bound.
        if self.width > MAX_RESOLUTION || self.height > MAX_RESOLUTION {
            return inconsistent(format!(
                "its {}x{} image is larger than any render ({MAX_RESOLUTION} pixels a side at most)",
                self.width, self.height
            ));
        }
        if !Region::full(self.width, self.height).contains(&self.region) || self.region.is_empty() {
            return inconsistent(format!(
                "its region {} is not part of its {}x{} image",
                self.region, self.width, self.height
            ));
        }
        if self.requested.end > self.spp {
            return inconsistent(format!(
                "its samples {} reach past its {} samples per pixel",
                format_samples(&self.requested),
                self.spp
            ));
        }
        let s = &self.samples;
        if s.start != self.requested.start || s.end > self.requested.end || s.start > s.end {
            return inconsistent(format!(
                "it holds samples {} of its range {}",
                format_samples(s),
                format_samples(&self.requested)
            ));
        }
        Ok(())
    }

    /// What makes `other` part of another render than this one: None when both are parts of
    /// one image (the same renderer, scene hash, seed, frame and image size).
    pub fn other_render(&self, other: &PartialMeta) -> Option<String> {
        if self.renderer != other.renderer {
            return Some(format!(
                "rendered by {} and by {}",
                other.renderer, self.renderer
            ));
        }
        if (self.width, self.height) != (other.width, other.height) {
            return Some(format!(
                "images of {}x{} and {}x{} pixels",
                other.width, other.height, self.width, self.height
            ));
        }
        if self.seed != other.seed {
            return Some(format!("seeds {} and {}", other.seed, self.seed));
        }
        if self.frame != other.frame {
            return Some(format!("frames {} and {}", other.frame, self.frame));
        }
        if self.scene_hash != other.scene_hash {
            return Some(format!(
                "different scenes or settings (scene hashes {}… and {}…)",
                other.scene_hash.short(),
                self.scene_hash.short()
            ));
        }
        None
    }

    /// What makes `other` another shard than this one: None when it is the same part of the
    /// same render (same render, samples per pixel, region and requested samples).
    pub fn other_shard(&self, other: &PartialMeta) -> Option<String> {
        if let Some(why) = self.other_render(other) {
            return Some(why);
        }
        if self.spp != other.spp {
            return Some(format!(
                "it has {} samples per pixel, this render {}",
                other.spp, self.spp
            ));
        }
        if self.region != other.region || self.requested != other.requested {
            return Some(format!(
                "it is samples {} of {}, this render samples {} of {}",
                format_samples(&other.requested),
                other.region,
                format_samples(&self.requested),
                self.region
            ));
        }
        None
    }

    /// `samples 0..256 of 64×64 at (0, 0), frame 0`, for messages.
    pub fn describe(&self) -> String {
        format!(
            "samples {} of {}, frame {}",
            format_samples(&self.samples),
            self.region,
            self.frame
        )
    }
}

/// `A..A`, the empty range of a render that holds no samples yet.
fn empty_range(text: &str) -> Option<Range<u32>> {
    let (a, b) = text.split_once("..")?;
    let (a, b): (u32, u32) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
    (a == b).then_some(a..b)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn meta() -> PartialMeta {
        PartialMeta {
            renderer: RENDERER.to_string(),
            scene_hash: SceneHash([7; 32]),
            seed: 3,
            frame: 2,
            width: 64,
            height: 48,
            spp: 100,
            region: Region {
                x: 8,
                y: 0,
                width: 56,
                height: 48,
            },
            requested: 10..60,
            samples: 10..30,
            render_id: "0123456789abcdef".to_string(),
            rendered_on: "CPU".to_string(),
            scene: "scene.cfg".to_string(),
        }
    }

    type Attributes = Vec<(&'static str, String)>;

    fn lookup<'a>(
        attributes: &'a [(&'static str, String)],
    ) -> impl Fn(&str) -> Option<String> + 'a {
        move |name| {
            attributes
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| v.clone())
        }
    }

    #[test]
    fn metadata_round_trips_through_its_attributes() {
        let m = meta();
        let attributes = m.attributes(0xdead_beef);
        assert_eq!(attributes[0], ("raytracer.format", "1".to_string()));
        let (back, checksum) = PartialMeta::from_attributes(&lookup(&attributes)).unwrap();
        assert_eq!((back, checksum), (m.clone(), 0xdead_beef));
        let empty = PartialMeta {
            samples: 10..10,
            ..m
        };
        let attributes = empty.attributes(0);
        assert_eq!(
            PartialMeta::from_attributes(&lookup(&attributes))
                .unwrap()
                .0,
            empty
        );
    }

    #[test]
    fn missing_malformed_or_inconsistent_attributes_are_named() {
        let m = meta();
        let err = |edit: &dyn Fn(&mut Attributes)| {
            let mut attributes = m.attributes(1);
            edit(&mut attributes);
            let result = PartialMeta::from_attributes(&lookup(&attributes));
            result.unwrap_err().to_string()
        };
        assert_eq!(
            err(&|a| a.retain(|(n, _)| *n != "raytracer.format")),
            "an OpenEXR file, but not a partial render (it has no raytracer.format attribute)"
        );
        assert_eq!(
            err(&|a| a[0].1 = "9".to_string()),
            "a partial render of format 9; this renderer reads format 1"
        );
        assert_eq!(
            err(&|a| a.retain(|(n, _)| *n != "raytracer.seed")),
            "its attribute raytracer.seed is missing"
        );
        assert_eq!(
            err(&|a| a[5].1 = "64by48".to_string()),
            "its attribute raytracer.image is malformed: \"64by48\""
        );
        assert_eq!(
            err(&|a| a[7].1 = "8,0,57,48".to_string()),
            "its metadata are inconsistent: its region 57×48 at (8, 0) is not part of its 64x48 image"
        );
        assert_eq!(
            err(&|a| a[5].1 = "16385x48".to_string()),
            "its metadata are inconsistent: its 16385x48 image is larger than any render (16384 \
             pixels a side at most)"
        );
        assert_eq!(
            err(&|a| a[9].1 = "11..30".to_string()),
            "its metadata are inconsistent: it holds samples 11..30 of its range 10..60"
        );
    }

    #[test]
    fn another_render_and_another_shard_are_told_apart() {
        let a = meta();
        assert_eq!(a.other_shard(&a), None);
        let later = PartialMeta {
            samples: 10..60,
            render_id: "other".to_string(),
            ..a.clone()
        };
        assert_eq!(a.other_shard(&later), None, "the same shard, further on");
        let next = PartialMeta {
            requested: 60..100,
            samples: 60..100,
            ..a.clone()
        };
        assert_eq!(a.other_render(&next), None);
        assert!(a
            .other_shard(&next)
            .unwrap()
            .starts_with("it is samples 60..100 of 56×48"));
        let seed = PartialMeta {
            seed: 4,
            ..a.clone()
        };
        assert_eq!(a.other_render(&seed).unwrap(), "seeds 4 and 3");
        let scene = PartialMeta {
            scene_hash: SceneHash([8; 32]),
            ..a.clone()
        };
        assert_eq!(
            a.other_render(&scene).unwrap(),
            "different scenes or settings (scene hashes 080808080808… and 070707070707…)"
        );
    }
}
