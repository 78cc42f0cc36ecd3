//! The CPU-vs-GPU image comparison every twin test uses (the native kernel in `tests/gpu.rs`,
//! the browser's in `tests/serve.rs`, the window's in `tests/view.rs`): two films of the same
//! samples, near-identical up to f32 rounding.
#![allow(dead_code)]

use raytracer::film::Film;

/// Per-pixel comparison of two films of the same samples.
pub struct Diff {
    /// Mean over pixels and channels of |gpu − cpu| of the pixel means.
    pub mean_abs: f64,
    /// Fraction of pixels whose every channel is within the tolerance.
    pub within: f64,
    /// Mean over pixels and channels of the CPU image, for scale.
    pub cpu_mean: f64,
}

/// The measures of a CPU-vs-GPU film comparison; `agree` says why its tolerance is what it is.
pub fn diff(cpu: &Film, gpu: &Film) -> Diff {
    let (cpu, gpu) = (cpu.mean(), gpu.mean());
    let mut abs = 0.0;
    let mut within = 0;
    let mut total = 0.0;
    for (c, g) in cpu.iter().zip(&gpu) {
        let mut ok = true;
        for k in 0..3 {
            let d = (f64::from(g[k]) - f64::from(c[k])).abs();
            abs += d;
            total += f64::from(c[k]);
            ok &= d <= 1e-3 + 1e-3 * f64::from(c[k]).abs();
        }
        within += usize::from(ok);
    }
    let n = cpu.len() as f64;
    Diff {
        mean_abs: abs / (3.0 * n),
        within: within as f64 / n,
        cpu_mean: total / (3.0 * n),
    }
}

/// Near-identity of the two films of `name` (the second rendered by `other`, a GPU named for
/// the message), or a message stating the measures.
pub fn agree(name: &str, cpu: &Film, gpu: &Film, other: &str) -> Result<(), String> {
    assert_eq!(cpu.region(), gpu.region(), "{name}: films of one region");
    let d = diff(cpu, gpu);
    // Identical paths differ only by rounding: the GPU compiler may fuse a·b + c or reorder a
    // sum where Rust does not, about 1e-7 relative per operation, grown over a path's bounces to
    // well under 1e-3 (hence the per-channel tolerance 1e-3 + 1e-3·|cpu|). A path that grazes an
    // edge may be sent another way by such a rounding and change its pixel by a whole sample's
    // worth: 2% of the pixels may differ for that reason, and the mean absolute difference may
    // be at most 1% of the image's mean.
    // Printed on success too (shown with --nocapture): the measures are the report.
    eprintln!(
        "{name}: {:.2}% of pixels within tolerance, mean absolute difference {:.3e}, image mean \
         {:.3e}, {other}",
        100.0 * d.within,
        d.mean_abs,
        d.cpu_mean
    );
    if d.within >= 0.98 && d.mean_abs <= 0.01 * d.cpu_mean.max(1e-3) {
        return Ok(());
    }
    Err(format!(
        "{name}: {other} vs CPU: {:.2}% of pixels within 1e-3 + 1e-3·|cpu| (want ≥ 98%), mean \
         absolute difference {:.3e} (want ≤ 1% of the mean {:.3e})",
        100.0 * d.within,
        d.mean_abs,
        d.cpu_mean
    ))
}
