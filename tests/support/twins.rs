//! The CPU-vs-GPU image comparison every twin test uses (the native kernel in `tests/gpu.rs`,
//! the browser's in `tests/browser.rs`): two films of the same samples, near-identical up to f32
//! rounding, the closer on lavapipe, which rounds as the CPU does.
#![allow(dead_code)]

use raytracer::film::Film;

/// Per-pixel comparison of two films of the same samples.
pub struct Diff {
    /// Mean over pixels and channels of |gpu − cpu| of the pixel means.
    pub mean_abs: f64,
    /// Largest |gpu − cpu| / max(1, |cpu|) over pixels and channels.
    pub max_rel: f64,
    /// Fraction of pixels whose every channel is within the tolerance given to `diff`.
    pub within: f64,
    /// Mean over pixels and channels of the CPU image, for scale.
    pub cpu_mean: f64,
}

/// The measures of a CPU-vs-GPU film comparison, `within` counting the pixels within `pixel +
/// pixel·|cpu|`; `agree` says why its tolerances are what they are.
pub fn diff(cpu: &Film, gpu: &Film, pixel: f64) -> Diff {
    let (cpu, gpu) = (cpu.mean(), gpu.mean());
    let mut abs = 0.0;
    let mut max_rel = 0.0f64;
    let mut within = 0;
    let mut total = 0.0;
    for (c, g) in cpu.iter().zip(&gpu) {
        let mut ok = true;
        for k in 0..3 {
            let d = (f64::from(g[k]) - f64::from(c[k])).abs();
            max_rel = max_rel.max(d / f64::from(c[k]).abs().max(1.0));
            abs += d;
            total += f64::from(c[k]);
            ok &= d <= pixel + pixel * f64::from(c[k]).abs();
        }
        within += usize::from(ok);
    }
    let n = cpu.len() as f64;
    Diff {
        mean_abs: abs / (3.0 * n),
        max_rel,
        within: within as f64 / n,
        cpu_mean: total / (3.0 * n),
    }
}

/// The largest difference lavapipe may show in a pixel of the same samples, relative to the
/// CPU's value (at least 1 absolute); see `agree`.
pub const SOFTWARE_TOLERANCE: f64 = 5e-7;

/// The largest mean absolute difference lavapipe may show over an image of the same samples,
/// relative to the CPU image's mean (at least 1 absolute); see `agree`.
pub const SOFTWARE_MEAN_TOLERANCE: f64 = 5e-8;

/// The measures `d` of `name` against `other` within `pixel` (the largest difference of a
/// channel, relative, at least 1 absolute) and `mean` (the mean absolute difference, relative to
/// the image's mean, at least 1 absolute), or a message stating them.
fn within(name: &str, d: &Diff, other: &str, pixel: f64, mean: f64) -> Result<(), String> {
    let mean_rel = d.mean_abs / d.cpu_mean.abs().max(1.0);
    if d.max_rel <= pixel && mean_rel <= mean {
        return Ok(());
    }
    Err(format!(
        "{name}: {other} vs CPU: a pixel differs by {:.3e} (relative, at least 1 absolute; want \
         ≤ {pixel:e}), mean absolute difference {:.3e} (want ≤ {mean:e}·max(1, mean))",
        d.max_rel, d.mean_abs
    ))
}

/// Near-identity of the films of `name` within explicit tolerances (see `within`), for an
/// adapter whose agreement was measured apart from tests/gpu.rs's (SwiftShader in the browser).
pub fn agree_within(
    name: &str,
    cpu: &Film,
    gpu: &Film,
    other: &str,
    pixel: f64,
    mean: f64,
) -> Result<(), String> {
    assert_eq!(cpu.region(), gpu.region(), "{name}: films of one region");
    let d = diff(cpu, gpu, pixel);
    eprintln!(
        "{name}: mean absolute difference {:.3e}, largest {:.3e}, image mean {:.3e}, {other}",
        d.mean_abs, d.max_rel, d.cpu_mean
    );
    within(name, &d, other, pixel, mean)
}

/// The per-channel tolerance of a pixel rendered on a GPU (relative, 1e-3 absolute at least):
/// see `agree_on_a_gpu`.
pub const GPU_PIXEL_TOLERANCE: f64 = 1e-3;

/// Near-identity of the two films of `name`, the second rendered by `other` (named for the
/// message; `exact` when it computes as the CPU does: lavapipe), or a message stating the
/// measures.
pub fn agree(name: &str, cpu: &Film, gpu: &Film, other: &str, exact: bool) -> Result<(), String> {
    if !exact {
        return agree_on_a_gpu(name, cpu, gpu, other, GPU_PIXEL_TOLERANCE);
    }
    let d = report(name, cpu, gpu, other, GPU_PIXEL_TOLERANCE);
    // lavapipe computes as the CPU does, bar a few operations WGSL rounds differently
    // (division and square root within 2.5 ulp, the transcendental functions): over the 128
    // comparisons of tests/gpu.rs (every scene of `scenes/`, the furnaces, the closed surfaces,
    // the moved and scaled box, the lit floors) no channel of any pixel differed by more than
    // 1.79e-7 (relative, at least 1 absolute) and the mean absolute difference of no image
    // exceeded 9.8e-9, and every path cast the same rays. So every pixel must be within 5e-7
    // and the mean within 5e-8 (relative, at least 1 absolute): a path sent another way in a
    // rarely hit shape changes its pixel by a whole sample's worth, and the mean by that over
    // the pixel count, far more.
    within(name, &d, other, SOFTWARE_TOLERANCE, SOFTWARE_MEAN_TOLERANCE)
}

/// Near-identity of the two films of `name` as an adapter that rounds otherwise than the CPU
/// renders them (a GPU; SwiftShader): at least 98% of the pixels with every channel within
/// `pixel + pixel·|cpu|`, and the mean absolute difference at most 1% of the image's mean.
pub fn agree_on_a_gpu(
    name: &str,
    cpu: &Film,
    gpu: &Film,
    other: &str,
    pixel: f64,
) -> Result<(), String> {
    let d = report(name, cpu, gpu, other, pixel);
    // A hardware GPU may fuse a·b + c or reorder a sum where Rust does not, about 1e-7
    // relative per operation, grown over a path's bounces to well under 1e-3 (hence
    // `GPU_PIXEL_TOLERANCE`). A path that grazes an edge may be sent another way by such a
    // rounding and change its pixel by a whole sample's worth: 2% of the pixels may differ
    // for that reason, and the mean absolute difference may be at most 1% of the image's
    // mean. No hardware GPU has run these tests yet; SwiftShader, whose square root, division
    // and transcendental functions round otherwise, is held to the same (its figures:
    // tests/gpu.rs, `exact_adapter`).
    if d.within >= 0.98 && d.mean_abs <= 0.01 * d.cpu_mean.max(1e-3) {
        return Ok(());
    }
    Err(format!(
        "{name}: {other} vs CPU: {:.2}% of pixels within {pixel:e} + {pixel:e}·|cpu| (want ≥ \
         98%), mean absolute difference {:.3e} (want ≤ 1% of the mean {:.3e})",
        100.0 * d.within,
        d.mean_abs,
        d.cpu_mean
    ))
}

/// The measures of the two films of `name` (`diff`), printed on success too (shown with
/// --nocapture): the measures are the report.
fn report(name: &str, cpu: &Film, gpu: &Film, other: &str, pixel: f64) -> Diff {
    assert_eq!(cpu.region(), gpu.region(), "{name}: films of one region");
    let d = diff(cpu, gpu, pixel);
    eprintln!(
        "{name}: {:.2}% of pixels within {pixel:e}, mean absolute difference {:.3e}, largest \
         {:.3e}, image mean {:.3e}, {other}",
        100.0 * d.within,
        d.mean_abs,
        d.max_rel,
        d.cpu_mean
    );
    d
}
