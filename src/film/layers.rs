//! Multi-layer OpenEXR images: the colour as the plain `R`, `G`, `B` channels that every viewer
//! shows, and further named layers as `layer.channel` channels of the same part (`albedo.R`,
//! `normal.X`, `depth.Z`, ...), the naming Blender's compositor, Nuke and OIDN's own tools read
//! as layers. It knows nothing of what the layers hold.

use exr::prelude::{
    AnyChannel, AnyChannels, Encoding, FlatSamples, Image, Layer as ExrLayer, LayerAttributes,
    WritableImage,
};
use std::io::{Seek, Write};

/// One layer of an image: a name ("" for the colour itself), its channel names, and one value
/// per channel per pixel, row-major from the top-left.
#[derive(Debug, Clone, Copy)]
pub struct Layer<'a> {
    pub name: &'a str,
    pub values: Values<'a>,
}

/// A layer's values: three channels per pixel, or one.
#[derive(Debug, Clone, Copy)]
pub enum Values<'a> {
    /// Three channels with these names (`["R", "G", "B"]`, `["X", "Y", "Z"]`).
    Three([&'a str; 3], &'a [[f32; 3]]),
    /// One channel with this name (`"Z"`).
    One(&'a str, &'a [f32]),
}

impl Layer<'_> {
    /// The layer's channels as (full name, values), one value per pixel each.
    fn channels(&self) -> Vec<(String, Vec<f32>)> {
        let full = |channel: &str| {
            if self.name.is_empty() {
                channel.to_string()
            } else {
                format!("{}.{channel}", self.name)
            }
        };
        match self.values {
            Values::Three(names, pixels) => (0..3)
                .map(|c| (full(names[c]), pixels.iter().map(|p| p[c]).collect()))
                .collect(),
            Values::One(name, pixels) => vec![(full(name), pixels.to_vec())],
        }
    }

    fn len(&self) -> usize {
        match self.values {
            Values::Three(_, pixels) => pixels.len(),
            Values::One(_, pixels) => pixels.len(),
        }
    }
}

/// Encodes a `width × height` image of `layers` as one OpenEXR part of f32 channels (lossless
/// ZIP compression). Every layer must hold one value per pixel per channel.
pub fn encode_exr<W: Write + Seek>(
    width: u32,
    height: u32,
    layers: &[Layer<'_>],
    writer: W,
) -> Result<(), String> {
    let pixels = width as usize * height as usize;
    if pixels == 0 {
        return Err("an image has at least one pixel".to_string());
    }
    let mut channels = Vec::new();
    for layer in layers {
        if layer.len() != pixels {
            return Err(format!(
                "the layer {:?} has {} pixels where the image has {pixels}",
                layer.name,
                layer.len()
            ));
        }
        for (name, values) in layer.channels() {
            channels.push(AnyChannel::new(name.as_str(), FlatSamples::F32(values)));
        }
    }
    let layer = ExrLayer::new(
        (width as usize, height as usize),
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(channels.into()),
    );
    Image::from_layer(layer)
        .write()
        .non_parallel()
        .to_buffered(writer)
        .map_err(|err| err.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use exr::prelude::{read_all_flat_layers_from_file, FlatSamples};

    #[test]
    fn named_layers_come_back_under_their_names() {
        let rgb = [[0.5, 1.0, 2.0], [0.0, 0.25, 8.0]];
        let normal = [[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]];
        let depth = [3.5, f32::INFINITY];
        let layers = [
            Layer {
                name: "",
                values: Values::Three(["R", "G", "B"], &rgb),
            },
            Layer {
                name: "normal",
                values: Values::Three(["X", "Y", "Z"], &normal),
            },
            Layer {
                name: "depth",
                values: Values::One("Z", &depth),
            },
        ];
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("layers.exr");
        let file = std::fs::File::create(&path).unwrap();
        encode_exr(2, 1, &layers, std::io::BufWriter::new(file)).unwrap();

        let image = read_all_flat_layers_from_file(&path).unwrap();
        let channels = &image.layer_data[0].channel_data.list;
        let get = |name: &str| -> Vec<f32> {
            let c = channels
                .iter()
                .find(|c| c.name.to_string() == name)
                .unwrap_or_else(|| panic!("no channel {name}"));
            match &c.sample_data {
                FlatSamples::F32(v) => v.clone(),
                other => panic!("{name} is not f32: {other:?}"),
            }
        };
        assert_eq!(get("R"), vec![0.5, 0.0]);
        assert_eq!(get("B"), vec![2.0, 8.0]);
        assert_eq!(get("normal.X"), vec![0.0, -1.0]);
        assert_eq!(get("normal.Z"), vec![1.0, 0.0]);
        assert_eq!(get("depth.Z"), vec![3.5, f32::INFINITY]);
        assert_eq!(channels.len(), 7);
        // An ordinary reader still sees the colour.
        let back = image::open(&path).unwrap().to_rgb32f().into_raw();
        assert_eq!(back, vec![0.5, 1.0, 2.0, 0.0, 0.25, 8.0]);
    }

    #[test]
    fn a_layer_of_the_wrong_size_is_refused() {
        let rgb = [[0.5f32; 3]; 3];
        let layers = [Layer {
            name: "albedo",
            values: Values::Three(["R", "G", "B"], &rgb),
        }];
        let err = encode_exr(2, 2, &layers, std::io::Cursor::new(Vec::new())).unwrap_err();
        assert_eq!(
            err,
            "the layer \"albedo\" has 3 pixels where the image has 4"
        );
    }
}
