//! The render command's feature-buffer options: `--aov albedo,normal,depth` writes the feature
//! buffers as named layers of an EXR output, and `--denoise` runs Intel Open Image Denoise on
//! the finished image, guided by the albedo and normal buffers. Both are checked before any
//! rendering (an AOV needs an EXR; a denoiser needs the `denoise` feature and its library), and
//! applied to the finished image, never to the film's sums.

use crate::denoise::{Denoiser, Input};
use crate::film::features::FeatureImages;
use crate::film::layers::{Layer, Values};
use crate::film::OutputFormat;
use std::path::Path;
use std::time::{Duration, Instant};

/// The options, as `render` takes them.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct FeatureArgs {
    /// Also write these feature buffers as named layers of the EXR output, comma-separated:
    /// `albedo` (albedo.R/G/B: the first non-specular surface's colour, seen through mirrors
    /// and glass), `normal` (normal.X/Y/Z: its world-space normal, facing the camera), `depth`
    /// (depth.Z: distance along the viewing axis, +inf where nothing is hit), `emission`
    /// (emission.R/G/B: the radiance of lights and sky seen directly).
    #[arg(long, value_enum, value_delimiter = ',', value_name = "LIST")]
    pub aov: Vec<Aov>,
    /// Denoise the image with Intel Open Image Denoise (its RT filter on HDR colour, guided by
    /// the prefiltered albedo and normal buffers, on the CPU). Needs a build with the `denoise`
    /// feature; an EXR output keeps the raw image as the layer `noisy`.
    #[arg(long)]
    pub denoise: bool,
}

/// A feature buffer that can be written as a layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, clap::ValueEnum)]
pub enum Aov {
    Albedo,
    Normal,
    Depth,
    Emission,
}

/// What the options ask of a render, checked.
pub struct Plan {
    aovs: Vec<Aov>,
    denoiser: Option<Denoiser>,
}

/// The finished image and what goes beside it.
pub struct Finished {
    /// The image to write: denoised when asked.
    pub color: Vec<[f32; 3]>,
    /// The raw image, when `color` is denoised.
    pub noisy: Option<Vec<[f32; 3]>>,
    /// How long denoising took.
    pub denoise_time: Option<Duration>,
}

impl FeatureArgs {
    /// Checks the options against the output before any rendering: AOV layers need an EXR
    /// output; `--denoise` opens the denoiser now, so that a build without it, or a library
    /// missing at run time, fails at once with the way to get one.
    pub fn prepare(&self, output: &Path, format: OutputFormat) -> anyhow::Result<Plan> {
        let mut aovs = self.aov.clone();
        aovs.sort();
        aovs.dedup();
        if !aovs.is_empty() && format != OutputFormat::Exr {
            anyhow::bail!(
                "{}: --aov writes layers of an OpenEXR image; name an .exr output",
                output.display()
            );
        }
        let denoiser = if self.denoise {
            Some(Denoiser::new()?)
        } else {
            None
        };
        Ok(Plan { aovs, denoiser })
    }
}

impl Plan {
    /// Whether the render must gather feature buffers.
    pub fn needs_features(&self) -> bool {
        !self.aovs.is_empty() || self.denoiser.is_some()
    }

    /// Applies the plan to the mean radiance `color` of a `width × height` image, with the
    /// feature buffers when `needs_features`.
    pub fn finish(
        &self,
        color: Vec<[f32; 3]>,
        features: Option<&FeatureImages>,
    ) -> anyhow::Result<Finished> {
        let Some(denoiser) = &self.denoiser else {
            return Ok(Finished {
                color,
                noisy: None,
                denoise_time: None,
            });
        };
        let Some(features) = features else {
            anyhow::bail!("the render gathered no feature buffers to denoise with");
        };
        let start = Instant::now();
        let denoised = denoiser.denoise(&Input::new(&color, features))?;
        Ok(Finished {
            color: denoised,
            noisy: Some(color),
            denoise_time: Some(start.elapsed()),
        })
    }

    /// The layers of the output image: the colour, the raw image when denoised, and the AOVs
    /// asked for.
    pub fn layers<'a>(
        &self,
        finished: &'a Finished,
        features: Option<&'a FeatureImages>,
    ) -> Vec<Layer<'a>> {
        const RGB: [&str; 3] = ["R", "G", "B"];
        let mut layers = vec![Layer {
            name: "",
            values: Values::Three(RGB, &finished.color),
        }];
        if let Some(noisy) = &finished.noisy {
            layers.push(Layer {
                name: "noisy",
                values: Values::Three(RGB, noisy),
            });
        }
        let Some(f) = features else {
            return layers;
        };
        for aov in &self.aovs {
            layers.push(match aov {
                Aov::Albedo => Layer {
                    name: "albedo",
                    values: Values::Three(RGB, &f.albedo),
                },
                Aov::Normal => Layer {
                    name: "normal",
                    values: Values::Three(["X", "Y", "Z"], &f.normal),
                },
                Aov::Depth => Layer {
                    name: "depth",
                    values: Values::One("Z", &f.depth),
                },
                Aov::Emission => Layer {
                    name: "emission",
                    values: Values::Three(RGB, &f.emission),
                },
            });
        }
        layers
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Wrapper {
        #[command(flatten)]
        args: FeatureArgs,
    }

    fn args(line: &[&str]) -> FeatureArgs {
        Wrapper::parse_from(std::iter::once("render").chain(line.iter().copied())).args
    }

    #[test]
    fn aovs_are_a_comma_separated_list_written_once_each_in_a_fixed_order() {
        let plan = args(&["--aov", "depth,albedo", "--aov", "albedo"])
            .prepare(Path::new("o.exr"), OutputFormat::Exr)
            .unwrap();
        assert_eq!(plan.aovs, vec![Aov::Albedo, Aov::Depth]);
        assert!(plan.needs_features());
        let features = FeatureImages {
            width: 1,
            height: 1,
            albedo: vec![[0.5; 3]],
            normal: vec![[0.0, 1.0, 0.0]],
            depth: vec![2.0],
            emission: vec![[0.0; 3]],
        };
        let finished = plan.finish(vec![[1.0; 3]], Some(&features)).unwrap();
        let names: Vec<&str> = plan
            .layers(&finished, Some(&features))
            .iter()
            .map(|l| l.name)
            .collect();
        assert_eq!(names, ["", "albedo", "depth"]);
        let err = Wrapper::try_parse_from(["render", "--aov", "albedo,shadow"]);
        assert!(err.is_err(), "an unknown buffer is refused");
    }

    #[test]
    fn aovs_need_an_exr_output() {
        let err = args(&["--aov", "normal"])
            .prepare(Path::new("out/o.png"), OutputFormat::Png)
            .err()
            .unwrap();
        assert_eq!(
            err.to_string(),
            "out/o.png: --aov writes layers of an OpenEXR image; name an .exr output"
        );
        let plain = args(&[]).prepare(Path::new("o.png"), OutputFormat::Png);
        assert!(!plain.unwrap().needs_features());
    }

    #[cfg(not(feature = "denoise"))]
    #[test]
    fn denoise_without_the_feature_is_refused_before_rendering() {
        let err = args(&["--denoise"])
            .prepare(Path::new("o.png"), OutputFormat::Png)
            .err()
            .unwrap();
        assert!(err.to_string().contains("--features denoise"), "{err}");
    }
}
