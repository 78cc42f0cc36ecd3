//! Merging partial renders: every part's metadata is read and checked first (one render, no
//! overlap, what is missing), so that a refused merge reads no pixels and writes nothing; then
//! the parts are read (a few at a time, in parallel) and their integer sums added into one
//! film, which is the one-shot render's film bit for bit when the parts cover the image.

use super::cover::{self, Missing, Piece};
use super::meta::{PartialMeta, BACKENDS_SEPARATOR};
use super::partial::{read_meta, Partial};
use super::range::format_samples;
use super::{MergeError, PartialError, Problem};
use crate::film::Film;
use crate::render::Region;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Mutex;

/// A part to merge: its file and metadata.
#[derive(Debug, Clone)]
pub struct Part {
    pub path: PathBuf,
    pub meta: PartialMeta,
}

/// The metadata of every part, read from their headers.
pub fn read_parts(paths: &[PathBuf]) -> Result<Vec<Part>, MergeError> {
    if paths.is_empty() {
        return Err(MergeError::NoParts);
    }
    paths
        .iter()
        .map(|path| {
            Ok(Part {
                path: path.clone(),
                meta: read_meta(path)?,
            })
        })
        .collect()
}

/// The parts grouped by frame, in frame order.
pub fn by_frame(parts: Vec<Part>) -> BTreeMap<u32, Vec<Part>> {
    let mut frames: BTreeMap<u32, Vec<Part>> = BTreeMap::new();
    for part in parts {
        frames.entry(part.meta.frame).or_default().push(part);
    }
    frames
}

/// A checked set of parts of one image.
#[derive(Debug)]
pub struct Plan {
    pub parts: Vec<Part>,
    /// The image's size and frame, and the samples per pixel a complete merge holds: the most
    /// any part was made for.
    pub width: u32,
    pub height: u32,
    pub frame: u32,
    pub spp: u32,
    /// What the parts leave out.
    pub missing: Missing,
    /// The backends the parts were rendered on, each once.
    pub rendered_on: Vec<String>,
}

impl Plan {
    /// Checks that `parts` are of one render (one frame, one scene and settings) and that no two
    /// overlap, and measures what they leave out.
    pub fn new(parts: Vec<Part>) -> Result<Plan, MergeError> {
        let first = parts.first().ok_or(MergeError::NoParts)?;
        for part in &parts[1..] {
            if part.meta.frame != first.meta.frame {
                return Err(MergeError::Frames {
                    part: part.path.clone(),
                    part_frame: part.meta.frame,
                    first: first.path.clone(),
                    first_frame: first.meta.frame,
                });
            }
            if let Some(why) = first.meta.other_render(&part.meta) {
                return Err(MergeError::Mismatch {
                    part: part.path.clone(),
                    first: first.path.clone(),
                    why,
                });
            }
        }
        let pieces: Vec<Piece> = parts
            .iter()
            .map(|p| Piece {
                region: p.meta.region,
                samples: p.meta.samples.clone(),
            })
            .collect();
        if let Some((i, j, region, samples)) = cover::first_overlap(&pieces) {
            return Err(MergeError::Overlap {
                a: parts[i].path.clone(),
                b: parts[j].path.clone(),
                samples: format_samples(&samples),
                region,
            });
        }
        let (width, height, frame) = (first.meta.width, first.meta.height, first.meta.frame);
        let spp = parts.iter().map(|p| p.meta.spp).max().unwrap_or(0);
        let missing = cover::missing(width, height, spp, &pieces);
        let mut rendered_on: Vec<String> = Vec::new();
        for backend in parts
            .iter()
            .flat_map(|p| p.meta.rendered_on.split(BACKENDS_SEPARATOR))
        {
            if !rendered_on.iter().any(|b| b == backend) {
                rendered_on.push(backend.to_string());
            }
        }
        Ok(Plan {
            parts,
            width,
            height,
            frame,
            spp,
            missing,
            rendered_on,
        })
    }

    /// Why the parts are not the whole render, when they are not: how much is missing, an
    /// example, and the parts that are unfinished.
    pub fn incomplete(&self) -> Option<String> {
        let m = &self.missing;
        if m.samples == 0 {
            return None;
        }
        let mut text = format!(
            "{:.2}% of the samples are in no part ({} of the {} pixel samples of {}x{} pixels at \
             {} samples per pixel)",
            m.percent(),
            m.samples,
            m.total,
            self.width,
            self.height,
            self.spp
        );
        if let Some((region, samples)) = &m.example {
            text += &format!(
                ", among them samples {} of the pixels {region}",
                format_samples(samples)
            );
        }
        let unfinished: Vec<String> = self
            .parts
            .iter()
            .filter(|p| !p.meta.is_finished())
            .map(|p| {
                format!(
                    "{} holds samples {} of its {} (an unfinished render: run it again to resume it)",
                    p.path.display(),
                    format_samples(&p.meta.samples),
                    format_samples(&p.meta.requested)
                )
            })
            .collect();
        if !unfinished.is_empty() {
            text += &format!("; {}", unfinished.join("; "));
        }
        Some(text)
    }

    /// Reads every part and adds its sums into a film of the whole image. A part whose file
    /// changed since its header was read is refused.
    pub fn load(&self) -> Result<Film, MergeError> {
        let film = Mutex::new(Film::new(Region::full(self.width, self.height)));
        self.parts.par_iter().try_for_each(|part| {
            let read = Partial::read(&part.path)?;
            if read.meta != part.meta {
                return Err(MergeError::Part(PartialError {
                    path: part.path.clone(),
                    problem: Problem::Io("it changed while the parts were merged".to_string()),
                }));
            }
            let mut film = film.lock().expect("no merge panics while holding the film");
            film.merge(&read.film)?;
            Ok(())
        })?;
        Ok(film.into_inner().expect("the lock is free"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shard::meta::tests::meta;

    /// A part of `meta()`'s render: `samples` of `region` written to `name` in `dir`, every
    /// pixel's sums a function of its position and of the samples, as renders of one scene are.
    fn part(
        dir: &std::path::Path,
        name: &str,
        region: Region,
        samples: std::ops::Range<u32>,
    ) -> PathBuf {
        let m = PartialMeta {
            region,
            requested: samples.clone(),
            samples: samples.clone(),
            ..meta()
        };
        let mut film = Film::new(region);
        for y in 0..region.height {
            for x in 0..region.width {
                let (px, py) = (u64::from(region.x + x), u64::from(region.y + y));
                let sum: u64 = samples
                    .clone()
                    .map(|s| px * 1000 + py * 10 + u64::from(s))
                    .sum();
                film.add(
                    film.index(x, y),
                    [sum, sum * 3, samples.len() as u64],
                    samples.len() as u32,
                );
            }
        }
        let path = dir.join(name);
        Partial { meta: m, film }.write(&path, true).unwrap();
        path
    }

    fn region(x: u32, y: u32, width: u32, height: u32) -> Region {
        Region {
            x,
            y,
            width,
            height,
        }
    }

    #[test]
    fn any_split_of_ranges_and_regions_merges_into_the_same_film() {
        let dir = tempfile::tempdir().unwrap();
        let whole = part(dir.path(), "whole.exr", Region::full(64, 48), 0..100);
        let split = [
            part(dir.path(), "a.exr", region(0, 0, 64, 20), 0..100),
            part(dir.path(), "b.exr", region(0, 20, 30, 28), 0..37),
            part(dir.path(), "c.exr", region(0, 20, 30, 28), 37..100),
            part(dir.path(), "d.exr", region(30, 20, 34, 28), 0..100),
        ];
        let one = Plan::new(read_parts(&[whole]).unwrap()).unwrap();
        let many = Plan::new(read_parts(&split).unwrap()).unwrap();
        assert_eq!((many.incomplete(), many.spp), (None, 100));
        assert!(
            many.load().unwrap() == one.load().unwrap(),
            "the merged films differ"
        );
        assert_eq!(many.rendered_on, ["CPU"]);
    }

    #[test]
    fn overlaps_and_gaps_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let a = part(dir.path(), "a.exr", Region::full(64, 48), 0..60);
        let b = part(dir.path(), "b.exr", region(10, 10, 4, 4), 50..70);
        let err = Plan::new(read_parts(&[a.clone(), b]).unwrap()).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!(
                "merge: {} and {} overlap: both hold samples 50..60 of the pixels 4×4 at (10, 10)",
                a.display(),
                dir.path().join("b.exr").display()
            )
        );
        let c = part(dir.path(), "c.exr", region(0, 0, 64, 40), 60..100);
        let plan = Plan::new(read_parts(&[a, c]).unwrap()).unwrap();
        assert_eq!(
            plan.incomplete().unwrap(),
            "6.67% of the samples are in no part (20480 of the 307200 pixel samples of 64x48 \
             pixels at 100 samples per pixel), among them samples 60..100 of the pixels 64×8 at \
             (0, 40)"
        );
        // What is there merges, each pixel with its own samples.
        let film = plan.load().unwrap();
        assert_eq!(film.counts()[film.index(0, 0)], 100);
        assert_eq!(film.counts()[film.index(0, 47)], 60);
    }
}
