//! The book's Perlin noise ("Ray Tracing: The Next Week", ch. 5): random unit vectors at the
//! lattice points, chosen through three permutations, their dot products with the offsets mixed
//! trilinearly under Hermite smoothing; turbulence as 7 octaves of it; the marble pattern
//! 0.5·(1 + sin(scale·z + 10·turb(p))), and the smooth and turbulent patterns of the book's
//! earlier steps (`noise_value`), all three one loop of octaves. The tables are
//! `layout::noise`'s, in `geometry` from the material's `image` record. The twin of
//! `shaders/noise.wgsl`.

use super::trig::sin;
use crate::layout::{MaterialRecord, NOISE_POINTS, NOISE_SMOOTH, NOISE_TURBULENCE};
use glam::{Vec3, Vec4};

/// The lattice index `i` (a whole f32) modulo 256, computed exactly in f32 for |i| < 2²⁴
/// (the book's `& 255` on an int).
fn lattice(i: f32) -> u32 {
    let n = NOISE_POINTS as f32;
    let r = i - n * (i / n).floor();
    if r.is_nan() || r < 0.0 {
        return 0;
    }
    (r as u32).min(NOISE_POINTS - 1)
}

/// Noise in [-1, 1] at `p`, tables from `geometry[base..]`. The permutations' entries of the
/// cell's two x, two y and two z lattice planes are read once each, then each corner's vector.
pub fn perlin(geometry: &[[f32; 4]], base: u32, p: Vec3) -> f32 {
    let f = p.floor();
    let (u, v, w) = (p.x - f.x, p.y - f.y, p.z - f.z);
    let (uu, vv, ww) = (
        u * u * (3.0 - 2.0 * u),
        v * v * (3.0 - 2.0 * v),
        w * w * (3.0 - 2.0 * w),
    );
    let record = |k: u32| Vec4::from(geometry[(base + k) as usize]);
    let perm = |offset: u32, word: usize, at: f32| record(offset + lattice(at))[word] as u32;
    let px = [perm(0, 3, f.x), perm(0, 3, f.x + 1.0)];
    let py = [perm(NOISE_POINTS, 0, f.y), perm(NOISE_POINTS, 0, f.y + 1.0)];
    let pz = [perm(NOISE_POINTS, 1, f.z), perm(NOISE_POINTS, 1, f.z + 1.0)];
    let (uvw, fade) = (Vec3::new(u, v, w), Vec3::new(uu, vv, ww));
    let corner = |entry: u32, ijk: Vec3| perlin_corner(record(entry).truncate(), ijk, uvw, fade);
    // The corners in the order (di, dj, dk) = (0, 0, 0), (0, 0, 1), (0, 1, 0), ... (1, 1, 1),
    // written out as the kernel's.
    let mut accum = 0.0;
    accum += corner(px[0] ^ py[0] ^ pz[0], Vec3::new(0.0, 0.0, 0.0));
    accum += corner(px[0] ^ py[0] ^ pz[1], Vec3::new(0.0, 0.0, 1.0));
    accum += corner(px[0] ^ py[1] ^ pz[0], Vec3::new(0.0, 1.0, 0.0));
    accum += corner(px[0] ^ py[1] ^ pz[1], Vec3::new(0.0, 1.0, 1.0));
    accum += corner(px[1] ^ py[0] ^ pz[0], Vec3::new(1.0, 0.0, 0.0));
    accum += corner(px[1] ^ py[0] ^ pz[1], Vec3::new(1.0, 0.0, 1.0));
    accum += corner(px[1] ^ py[1] ^ pz[0], Vec3::new(1.0, 1.0, 0.0));
    accum += corner(px[1] ^ py[1] ^ pz[1], Vec3::new(1.0, 1.0, 1.0));
    accum
}

/// The term of the cell's corner `ijk` (each 0 or 1) whose vector is `c`: its dot with the
/// offset from the corner, weighted by the faded distances `fade`.
fn perlin_corner(c: Vec3, ijk: Vec3, uvw: Vec3, fade: Vec3) -> f32 {
    let (i, j, k) = (ijk.x, ijk.y, ijk.z);
    let weight = Vec3::new(uvw.x - i, uvw.y - j, uvw.z - k);
    (i * fade.x + (1.0 - i) * (1.0 - fade.x))
        * (j * fade.y + (1.0 - j) * (1.0 - fade.y))
        * (k * fade.z + (1.0 - k) * (1.0 - fade.z))
        * c.dot(weight)
}

/// The octaves of turbulence, as the book's default.
pub const TURBULENCE_DEPTH: u32 = 7;

/// Σ 2⁻ⁱ·noise(2ⁱ·p) over `depth` octaves.
pub fn octaves(geometry: &[[f32; 4]], base: u32, p: Vec3, depth: u32) -> f32 {
    let mut accum = 0.0;
    let mut q = p;
    let mut weight = 1.0;
    for _ in 0..depth {
        accum += weight * perlin(geometry, base, q);
        weight *= 0.5;
        q *= 2.0;
    }
    accum
}

/// The material's noise pattern (`wrap`: `NOISE_*`) at `p`, each one sum of octaves (so that
/// the kernel holds one copy of the noise): smooth 0.5·(1 + noise(scale·p)), one octave;
/// turbulence |octaves(scale·p)|; marble 0.5·(1 + sin(scale·z + 10·|octaves(p)|)).
pub fn noise_value(geometry: &[[f32; 4]], m: &MaterialRecord, p: Vec3) -> f32 {
    let (q, depth) = match m.wrap {
        NOISE_SMOOTH => (m.scale * p, 1),
        NOISE_TURBULENCE => (m.scale * p, TURBULENCE_DEPTH),
        _ => (p, TURBULENCE_DEPTH),
    };
    let sum = octaves(geometry, m.image, q, depth);
    match m.wrap {
        NOISE_SMOOTH => 0.5 * (1.0 + sum),
        NOISE_TURBULENCE => sum.abs(),
        _ => 0.5 * (1.0 + sin(m.scale * p.z + 10.0 * sum.abs())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::noise::noise_tables;
    use crate::layout::NOISE_MARBLE;

    /// The book's noise as it writes it: every corner reads its three permutation entries.
    fn book_perlin(geometry: &[[f32; 4]], base: u32, p: Vec3) -> f32 {
        let f = p.floor();
        let (u, v, w) = (p.x - f.x, p.y - f.y, p.z - f.z);
        let (uu, vv, ww) = (
            u * u * (3.0 - 2.0 * u),
            v * v * (3.0 - 2.0 * v),
            w * w * (3.0 - 2.0 * w),
        );
        let record = |k: u32| Vec4::from(geometry[(base + k) as usize]);
        let mut accum = 0.0;
        for di in 0..2u32 {
            for dj in 0..2u32 {
                for dk in 0..2u32 {
                    let px = record(lattice(f.x + di as f32)).w as u32;
                    let py = record(NOISE_POINTS + lattice(f.y + dj as f32)).x as u32;
                    let pz = record(NOISE_POINTS + lattice(f.z + dk as f32)).y as u32;
                    let c = record(px ^ py ^ pz).truncate();
                    let (i, j, k) = (di as f32, dj as f32, dk as f32);
                    let weight = Vec3::new(u - i, v - j, w - k);
                    accum += (i * uu + (1.0 - i) * (1.0 - uu))
                        * (j * vv + (1.0 - j) * (1.0 - vv))
                        * (k * ww + (1.0 - k) * (1.0 - ww))
                        * c.dot(weight);
                }
            }
        }
        accum
    }

    /// The book's turbulence over `book_perlin`.
    fn book_turbulence(geometry: &[[f32; 4]], p: Vec3) -> f32 {
        let (mut accum, mut q, mut weight) = (0.0, p, 1.0);
        for _ in 0..TURBULENCE_DEPTH {
            accum += weight * book_perlin(geometry, 0, q);
            weight *= 0.5;
            q *= 2.0;
        }
        accum.abs()
    }

    fn material(wrap: u32) -> MaterialRecord {
        MaterialRecord {
            scale: 4.0,
            wrap,
            ..MaterialRecord::default()
        }
    }

    #[test]
    fn noise_is_zero_on_the_lattice_bounded_and_continuous() {
        let t = noise_tables();
        // At a lattice point every offset but its own corner's is weighted 0, and its own is 0.
        for p in [
            Vec3::ZERO,
            Vec3::new(3.0, -7.0, 250.0),
            Vec3::new(-1e4, 5e3, 1.0),
        ] {
            assert_eq!(perlin(&t, 0, p), 0.0, "{p}");
        }
        let mut worst_step = 0.0f32;
        for i in 0..2000 {
            let p = Vec3::new(i as f32 * 0.013, 0.37, -2.1);
            let a = perlin(&t, 0, p);
            assert!(a.abs() <= 1.0, "{a}");
            worst_step = worst_step.max((perlin(&t, 0, p + Vec3::X * 1e-3) - a).abs());
        }
        assert!(worst_step < 5e-3, "{worst_step}");
        let turb = octaves(&t, 0, Vec3::new(0.3, 0.6, 0.9), TURBULENCE_DEPTH).abs();
        assert!(turb > 0.0 && turb < 2.0, "{turb}");
    }

    #[test]
    fn reading_each_permutation_entry_once_is_the_book_s_noise_bit_for_bit() {
        let t = noise_tables();
        for i in 0..4000 {
            let s = i as f32;
            // Cells on both sides of zero, far from it, and points on the lattice planes.
            let p = Vec3::new(s * 0.173 - 300.0, (s * 0.71).sin() * 40.0, -s * 2.5 + 0.5);
            assert_eq!(
                perlin(&t, 0, p).to_bits(),
                book_perlin(&t, 0, p).to_bits(),
                "{p}"
            );
            let q = Vec3::new(s.floor() - 2000.0, -0.0, 1e6 + s);
            assert_eq!(
                perlin(&t, 0, q).to_bits(),
                book_perlin(&t, 0, q).to_bits(),
                "{q}"
            );
        }
    }

    #[test]
    fn marble_lies_in_the_unit_interval_and_varies() {
        let t = noise_tables();
        let m = material(NOISE_MARBLE);
        let values: Vec<f32> = (0..500)
            .map(|i| noise_value(&t, &m, Vec3::new(0.1, 0.2, i as f32 * 0.01)))
            .collect();
        assert!(values.iter().all(|v| (0.0..=1.0).contains(v)));
        let (lo, hi) = values
            .iter()
            .fold((1.0f32, 0.0f32), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        assert!(lo < 0.1 && hi > 0.9, "{lo} {hi}");
    }

    #[test]
    fn the_three_patterns_are_the_books_formulas_bit_for_bit() {
        let t = noise_tables();
        let (smooth, turb, marbled) = (
            material(NOISE_SMOOTH),
            material(NOISE_TURBULENCE),
            material(NOISE_MARBLE),
        );
        for i in 0..200 {
            let p = Vec3::new(0.1 + i as f32 * 0.037, 0.2, -0.3 + i as f32 * 0.011);
            let s = noise_value(&t, &smooth, p);
            assert_eq!(
                s.to_bits(),
                (0.5 * (1.0 + book_perlin(&t, 0, 4.0 * p))).to_bits()
            );
            assert!((0.0..=1.0).contains(&s), "{s}");
            let turbulence = book_turbulence(&t, 4.0 * p);
            assert_eq!(noise_value(&t, &turb, p).to_bits(), turbulence.to_bits());
            let marble = 0.5 * (1.0 + sin(4.0 * p.z + 10.0 * book_turbulence(&t, p)));
            assert_eq!(noise_value(&t, &marbled, p).to_bits(), marble.to_bits());
        }
    }
}
