//! The tables of the book's Perlin noise ("Ray Tracing: The Next Week", ch. 5): 256 random unit
//! vectors and three permutations of 0..256, made by a fixed-seed generator so that every
//! render of every scene has the same noise, and stored in `geometry` for both renderers:
//! record i is (vector i, perm_x[i]), record 256 + i is (perm_y[i], perm_z[i], 0, 0), the
//! permutation entries as exact f32 integers.

use super::NOISE_POINTS;

/// SplitMix64 (Steele, Lea, Flood 2014): the fixed-seed source of the tables.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A uniform number in [0, 1) with 53 bits.
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The seed of the tables.
const SEED: u64 = 0x5045_524c_494e; // "PERLIN"

/// A permutation of 0..n by the book's `permute` (Fisher-Yates from the end).
fn permutation(rng: &mut SplitMix) -> Vec<u32> {
    let mut p: Vec<u32> = (0..NOISE_POINTS).collect();
    for i in (1..p.len()).rev() {
        let target = (rng.unit() * (i + 1) as f64) as usize;
        p.swap(i, target.min(i));
    }
    p
}

/// A random unit vector: a point of [-1, 1]³ away from the origin, normalised.
fn unit_vector(rng: &mut SplitMix) -> [f32; 3] {
    loop {
        let v = [0, 1, 2].map(|_| 2.0 * rng.unit() - 1.0);
        let len2: f64 = v.iter().map(|x| x * x).sum();
        if len2 > 1e-6 {
            let len = len2.sqrt();
            return v.map(|x| (x / len) as f32);
        }
    }
}

/// The 512 records of the tables.
pub fn noise_tables() -> Vec<[f32; 4]> {
    let mut rng = SplitMix(SEED);
    let vectors: Vec<[f32; 3]> = (0..NOISE_POINTS).map(|_| unit_vector(&mut rng)).collect();
    let (px, py, pz) = (
        permutation(&mut rng),
        permutation(&mut rng),
        permutation(&mut rng),
    );
    let first = vectors
        .iter()
        .zip(&px)
        .map(|(v, &x)| [v[0], v[1], v[2], x as f32]);
    let second = py
        .iter()
        .zip(&pz)
        .map(|(&y, &z)| [y as f32, z as f32, 0.0, 0.0]);
    first.chain(second).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_are_fixed_unit_vectors_and_permutations() {
        let t = noise_tables();
        assert_eq!(t, noise_tables(), "deterministic");
        assert_eq!(t.len(), 512);
        for r in &t[..256] {
            let len = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
            assert!((len - 1.0).abs() < 1e-6);
        }
        let column = |range: std::ops::Range<usize>, k: usize| {
            let mut c: Vec<u32> = t[range].iter().map(|r| r[k] as u32).collect();
            c.sort_unstable();
            c
        };
        let identity: Vec<u32> = (0..256).collect();
        assert_eq!(column(0..256, 3), identity);
        assert_eq!(column(256..512, 0), identity);
        assert_eq!(column(256..512, 1), identity);
        assert_ne!(t[256][0], t[256][1], "the permutations differ");
    }
}
