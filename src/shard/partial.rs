//! The partial-render file: a region's fixed-point sums and sample counts, losslessly, as a
//! standard single-part scan-line OpenEXR image (ZIP compression) of seven 32-bit unsigned
//! integer channels, with its metadata as text attributes (`meta`).
//!
//! - The data window is the region (its position and size), the display window the full
//!   image, as EXR crops are written.
//! - `count`: each pixel's sample count; `sum.R.hi`, `sum.R.lo` (and G, B): the high and low 32
//!   bits of each channel's `u64` sum in `film::fixed` units (2^24 per unit of radiance).
//! - `raytracer.checksum`: the CRC-32 of the sums (each `u64` little-endian, pixel by pixel, R, G,
//!   B) followed by the counts (each `u32` little-endian), so that damage the EXR decoder cannot
//!   see is still found.
//!
//! Writing is atomic (a temporary file renamed, as every image is); reading checks the
//! metadata, the layout, the checksum and that every pixel holds the samples the part says.

use super::meta::{PartialMeta, FORMAT_ATTRIBUTE};
use super::{PartialError, Problem};
use crate::film::output::{reason, write_atomically_with};
use crate::film::{Film, FilmError};
use crate::render::Region;
use exr::meta::attribute::{AttributeValue, ChannelDescription, IntegerBounds, SampleType, Text};
use exr::meta::header::Header;
use exr::prelude::{
    Encoding, Image, Layer, LayerAttributes, ReadChannels, ReadLayers, ReadSpecificChannel,
    SpecificChannels, Vec2, WritableImage,
};
use std::path::Path;

/// The channels, in the order EXR stores them (sorted by name).
pub const CHANNELS: [&str; 7] = [
    "count", "sum.B.hi", "sum.B.lo", "sum.G.hi", "sum.G.lo", "sum.R.hi", "sum.R.lo",
];

/// One pixel's channels in `CHANNELS` order.
type Pixel = (u32, u32, u32, u32, u32, u32, u32);

/// A partial render: the samples `meta.samples` of every pixel of `meta.region`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Partial {
    pub meta: PartialMeta,
    pub film: Film,
}

impl Partial {
    /// Writes the partial to `path` atomically; with `replace` false, fails (writing nothing)
    /// if a file is there by the time the write completes.
    pub fn write(&self, path: &Path, replace: bool) -> Result<(), PartialError> {
        let film = &self.film;
        let (region, meta) = (film.region(), &self.meta);
        assert_eq!(region, meta.region, "the film is the part's region");
        let checksum = checksum(film);
        let mut attributes = LayerAttributes {
            layer_position: Vec2(region.x as i32, region.y as i32),
            software_name: Some(text(super::meta::RENDERER)),
            ..LayerAttributes::default()
        };
        for (name, value) in meta.attributes(checksum) {
            attributes
                .other
                .insert(Text::from(name), AttributeValue::Text(text(&value)));
        }
        let width = region.width as usize;
        let channels = SpecificChannels::build()
            .with_channel("count")
            .with_channel("sum.B.hi")
            .with_channel("sum.B.lo")
            .with_channel("sum.G.hi")
            .with_channel("sum.G.lo")
            .with_channel("sum.R.hi")
            .with_channel("sum.R.lo")
            .with_pixel_fn(|at: Vec2<usize>| -> Pixel {
                let i = at.y() * width + at.x();
                let [r, g, b] = film.sums()[i];
                let (hi, lo) = (|s: u64| (s >> 32) as u32, |s: u64| s as u32);
                (film.counts()[i], hi(b), lo(b), hi(g), lo(g), hi(r), lo(r))
            });
        let size = (width, region.height as usize);
        let layer = Layer::new(size, attributes, Encoding::SMALL_LOSSLESS, channels);
        let mut image = Image::from_layer(layer);
        image.attributes.display_window =
            IntegerBounds::new((0, 0), (meta.width as usize, meta.height as usize));
        write_atomically_with(path, replace, |writer| {
            image
                .write()
                .non_parallel()
                .to_buffered(writer)
                .map_err(|err| err.to_string())
        })
        .map_err(|err| written(path, err))
    }

    /// Reads and checks the partial render at `path`.
    pub fn read(path: &Path) -> Result<Partial, PartialError> {
        let (meta, recorded) = read_meta_and_checksum(path)?;
        let error = |problem| PartialError {
            path: path.to_path_buf(),
            problem,
        };
        let Region { width, height, .. } = meta.region;
        let image = exr::prelude::read()
            .no_deep_data()
            .largest_resolution_level()
            .specific_channels()
            .required("count")
            .required("sum.B.hi")
            .required("sum.B.lo")
            .required("sum.G.hi")
            .required("sum.G.lo")
            .required("sum.R.hi")
            .required("sum.R.lo")
            .collect_pixels(
                |size: Vec2<usize>, _| {
                    let pixels = size.width() * size.height();
                    (vec![[0u64; 3]; pixels], vec![0u32; pixels], size.width())
                },
                |(sums, counts, w): &mut (Vec<[u64; 3]>, Vec<u32>, usize),
                 at: Vec2<usize>,
                 (n, bh, bl, gh, gl, rh, rl): Pixel| {
                    let i = at.y() * *w + at.x();
                    let word = |hi: u32, lo: u32| u64::from(hi) << 32 | u64::from(lo);
                    sums[i] = [word(rh, rl), word(gh, gl), word(bh, bl)];
                    counts[i] = n;
                },
            )
            .first_valid_layer()
            .all_attributes()
            .non_parallel()
            .from_file(path)
            .map_err(|err| error(Problem::Corrupt(exr_reason(err))))?;
        let (sums, counts, _) = image.layer_data.channel_data.pixels;
        let film = Film::from_parts(meta.region, sums, counts).ok_or_else(|| {
            error(Problem::Layout(
                "its pixel count is not its region's".into(),
            ))
        })?;
        let found = checksum(&film);
        if found != recorded {
            return Err(error(Problem::Checksum { recorded, found }));
        }
        let expected = meta.samples.len() as u32;
        if let Some(i) = film.counts().iter().position(|&c| c != expected) {
            let (x, y) = (i as u32 % width, i as u32 / width);
            debug_assert!(y < height);
            return Err(error(Problem::Count {
                x: meta.region.x + x,
                y: meta.region.y + y,
                found: film.counts()[i],
                expected,
            }));
        }
        Ok(Partial { meta, film })
    }
}

/// The metadata of the partial render at `path`, from its header alone (the pixels are not
/// read): a cheap look at what a file holds before merging or resuming it.
pub fn read_meta(path: &Path) -> Result<PartialMeta, PartialError> {
    read_meta_and_checksum(path).map(|(meta, _)| meta)
}

/// Whether `path` holds a file that calls itself a partial render, whatever else is wrong
/// with it.
pub fn looks_partial(path: &Path) -> bool {
    exr::meta::MetaData::read_from_file(path, false).is_ok_and(|m| {
        m.headers.first().is_some_and(|h| {
            h.own_attributes
                .other
                .contains_key(&Text::from(FORMAT_ATTRIBUTE))
        })
    })
}

/// The metadata, the recorded checksum, and a check of the header's layout against them.
fn read_meta_and_checksum(path: &Path) -> Result<(PartialMeta, u32), PartialError> {
    let error = |problem| PartialError {
        path: path.to_path_buf(),
        problem,
    };
    if let Err(err) = std::fs::metadata(path) {
        return Err(error(Problem::Io(reason(&err))));
    }
    let meta = exr::meta::MetaData::read_from_file(path, false)
        .map_err(|err| error(Problem::NotExr(exr_reason(err))))?;
    let [header] = meta.headers.as_slice() else {
        let parts = meta.headers.len();
        return Err(error(match parts {
            0 => Problem::Foreign,
            _ => Problem::Layout(format!("it has {parts} parts; a partial render has one")),
        }));
    };
    let get = |name: &str| -> Option<String> {
        match header.own_attributes.other.get(&Text::from(name))? {
            AttributeValue::Text(t) => Some(t.to_string()),
            _ => None,
        }
    };
    let (meta, checksum) = PartialMeta::from_attributes(&get).map_err(error)?;
    check_layout(header, &meta).map_err(error)?;
    Ok((meta, checksum))
}

/// The header holds the region's pixels in the seven u32 channels, in one image of the
/// metadata's size.
fn check_layout(header: &Header, meta: &PartialMeta) -> Result<(), Problem> {
    let r = &meta.region;
    let at = header.own_attributes.layer_position;
    let size = header.layer_size;
    if header.deep
        || (at.x(), at.y()) != (r.x as i32, r.y as i32)
        || (size.width(), size.height()) != (r.width as usize, r.height as usize)
    {
        return Err(Problem::Layout(format!(
            "its data window {}×{} at ({}, {}) is not its region {r}",
            size.width(),
            size.height(),
            at.x(),
            at.y()
        )));
    }
    let display = header.shared_attributes.display_window.size;
    if (display.width(), display.height()) != (meta.width as usize, meta.height as usize) {
        return Err(Problem::Layout(format!(
            "its display window {}×{} is not its {}x{} image",
            display.width(),
            display.height(),
            meta.width,
            meta.height
        )));
    }
    let channels: Vec<&ChannelDescription> = header.channels.list.iter().collect();
    let names: Vec<String> = channels.iter().map(|c| c.name.to_string()).collect();
    let all_u32 = channels.iter().all(|c| c.sample_type == SampleType::U32);
    if names != CHANNELS || !all_u32 {
        return Err(Problem::Layout(format!(
            "its channels are {}, not the 32-bit unsigned {}",
            names.join(", "),
            CHANNELS.join(", ")
        )));
    }
    Ok(())
}

/// The CRC-32 of a film's sums (each u64 little-endian, R, G, B per pixel) then its counts
/// (each u32 little-endian).
pub fn checksum(film: &Film) -> u32 {
    let mut h = crc32fast::Hasher::new();
    let mut bytes = Vec::with_capacity(1 << 16);
    for chunk in film.sums().chunks(1 << 11) {
        bytes.clear();
        bytes.extend(chunk.iter().flatten().flat_map(|s| s.to_le_bytes()));
        h.update(&bytes);
    }
    for chunk in film.counts().chunks(1 << 13) {
        bytes.clear();
        bytes.extend(chunk.iter().flat_map(|c| c.to_le_bytes()));
        h.update(&bytes);
    }
    h.finalize()
}

/// An attribute value as EXR text (which holds bytes below 256): characters beyond that become
/// `?`.
fn text(value: &str) -> Text {
    let latin: String = value
        .chars()
        .map(|c| if (c as u32) < 256 { c } else { '?' })
        .collect();
    Text::new_or_none(&latin).unwrap_or_else(|| Text::from("?"))
}

/// The EXR decoder's error, in words.
fn exr_reason(err: exr::error::Error) -> String {
    match err {
        exr::error::Error::Io(io) => reason(&io),
        other => other.to_string(),
    }
}

/// A failed write as a partial-file error naming the path once.
fn written(path: &Path, err: FilmError) -> PartialError {
    let problem = match err {
        FilmError::Taken { .. } => {
            Problem::Io("another file took its place while it was written".to_string())
        }
        FilmError::NotWritable { reason, .. } => Problem::Io(format!("cannot write it: {reason}")),
        other => Problem::Io(other.to_string()),
    };
    PartialError {
        path: path.to_path_buf(),
        problem,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shard::meta::tests::meta;

    /// A partial of `meta()` whose pixels hold distinct sums, some above 2^32.
    fn partial() -> Partial {
        let meta = meta();
        let mut film = Film::new(meta.region);
        let n = meta.samples.len() as u32;
        for i in 0..film.counts().len() {
            let i64 = i as u64;
            film.add(i, [i64 << 33 | 5, i64 * 7 + 1, u64::MAX - i64], n);
        }
        Partial { meta, film }
    }

    #[test]
    fn a_partial_round_trips_bit_for_bit_and_is_a_standard_exr() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.exr");
        let p = partial();
        p.write(&path, false).unwrap();
        assert_eq!(Partial::read(&path).unwrap(), p);
        assert_eq!(read_meta(&path).unwrap(), p.meta);
        assert!(looks_partial(&path));
        // Any EXR reader sees the channels, the crop and the attributes.
        let image = exr::prelude::read_all_flat_layers_from_file(&path).unwrap();
        let layer = &image.layer_data[0];
        assert_eq!(layer.attributes.layer_position, Vec2(8, 0));
        assert_eq!(image.attributes.display_window.size, Vec2(64, 48));
        let names: Vec<String> = layer
            .channel_data
            .list
            .iter()
            .map(|c| c.name.to_string())
            .collect();
        assert_eq!(names, CHANNELS);
        // A second write that must not replace it fails and leaves it as it was.
        let err = p.write(&path, false).unwrap_err().to_string();
        assert!(
            err.ends_with("another file took its place while it was written"),
            "{err}"
        );
        assert_eq!(Partial::read(&path).unwrap(), p);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn truncated_damaged_or_foreign_files_are_refused_with_the_reason() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.exr");
        partial().write(&path, true).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let named = |p: &Path| p.display().to_string();
        let err = |p: &Path| Partial::read(p).unwrap_err();

        let truncated = dir.path().join("truncated.exr");
        std::fs::write(&truncated, &bytes[..bytes.len() * 2 / 3]).unwrap();
        let e = err(&truncated);
        assert_eq!(e.path, truncated);
        assert!(matches!(e.problem, Problem::Corrupt(_)), "{e}");
        assert!(e
            .to_string()
            .starts_with(&format!("{}: its pixel data", named(&truncated))));

        let header_only = dir.path().join("header.exr");
        std::fs::write(&header_only, &bytes[..40]).unwrap();
        assert!(
            matches!(err(&header_only).problem, Problem::NotExr(_)),
            "{}",
            err(&header_only)
        );

        let text = dir.path().join("text.exr");
        std::fs::write(&text, "not an image").unwrap();
        assert!(matches!(err(&text).problem, Problem::NotExr(_)));

        let missing = dir.path().join("missing.exr");
        assert_eq!(
            err(&missing).to_string(),
            format!("{}: no such file or directory", named(&missing))
        );

        let foreign = dir.path().join("image.exr");
        crate::film::write_image(&partial().film, &foreign).unwrap();
        assert_eq!(err(&foreign).problem, Problem::Foreign);
        assert!(!looks_partial(&foreign));
    }

    #[test]
    fn a_flipped_sum_or_count_is_caught() {
        // Damage the decoder cannot see: the file is written whole, with a sum or a count
        // changed after its checksum was taken.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.exr");
        let p = partial();
        let recorded = checksum(&p.film);
        let mut sums = p.film.sums().to_vec();
        sums[5][1] ^= 1 << 40;
        let damaged = Partial {
            film: Film::from_parts(p.meta.region, sums, p.film.counts().to_vec()).unwrap(),
            ..p.clone()
        };
        write_with_checksum(&damaged, recorded, &path);
        let e = Partial::read(&path).unwrap_err();
        assert!(matches!(e.problem, Problem::Checksum { .. }), "{e}");

        let mut counts = p.film.counts().to_vec();
        counts[3] -= 1;
        let film = Film::from_parts(p.meta.region, p.film.sums().to_vec(), counts).unwrap();
        let short = Partial {
            film: film.clone(),
            ..p.clone()
        };
        write_with_checksum(&short, checksum(&film), &path);
        assert_eq!(
            Partial::read(&path).unwrap_err().problem,
            Problem::Count {
                x: 11,
                y: 0,
                found: 19,
                expected: 20
            }
        );
    }

    /// Writes `p` with `recorded` as its checksum, whatever its pixels are.
    fn write_with_checksum(p: &Partial, recorded: u32, path: &Path) {
        p.write(path, true).unwrap();
        let meta = exr::meta::MetaData::read_from_file(path, false).unwrap();
        let other = &meta.headers[0].own_attributes.other;
        let AttributeValue::Text(found) = &other[&Text::from("raytracer.checksum")] else {
            panic!("a text checksum")
        };
        // Rewrite the recorded value in place: the attribute has a fixed width of 8 digits.
        let bytes = std::fs::read(path).unwrap();
        let (old, new) = (found.to_string(), format!("{recorded:08x}"));
        let at = bytes
            .windows(8)
            .position(|w| w == old.as_bytes())
            .expect("the checksum's digits");
        let mut bytes = bytes;
        bytes[at..at + 8].copy_from_slice(new.as_bytes());
        std::fs::write(path, bytes).unwrap();
    }
}
