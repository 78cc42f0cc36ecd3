//! Walker's alias method, built by Vose's algorithm: sampling a discrete distribution in O(1)
//! with one uniform index and one uniform number. It knows nothing of lights; the renderers
//! sample the table where it lands, in the light records (`cpu::lights::pick_light` and its
//! WGSL twin).

/// One column of an alias table: keep this index with probability `prob`, else take `alias`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AliasEntry {
    pub prob: f32,
    pub alias: u32,
}

/// The alias table of the distribution proportional to `weights` (finite, ≥ 0, not all zero).
///
/// Column i, chosen with probability 1/n, keeps i with probability `prob` and otherwise gives
/// `alias`, so that in total i is chosen with probability `weights[i] / Σ weights`. Sums are in
/// f64 so that many small weights do not lose their share.
pub fn alias_table(weights: &[f64]) -> Vec<AliasEntry> {
    let n = weights.len();
    let total: f64 = weights.iter().sum();
    assert!(
        n > 0 && total > 0.0 && total.is_finite(),
        "an alias table needs positive finite total weight"
    );
    // Each column holds 1/n of the probability: scale so that a full column is 1.
    let mut scaled: Vec<f64> = weights.iter().map(|w| w * n as f64 / total).collect();
    let mut table = vec![
        AliasEntry {
            prob: 1.0,
            alias: 0,
        };
        n
    ];
    for (i, e) in table.iter_mut().enumerate() {
        e.alias = i as u32;
    }
    let (mut small, mut large): (Vec<usize>, Vec<usize>) = (0..n).partition(|&i| scaled[i] < 1.0);
    while let (Some(&s), Some(&l)) = (small.last(), large.last()) {
        small.pop();
        table[s] = AliasEntry {
            prob: scaled[s] as f32,
            alias: l as u32,
        };
        // The large column gives the small one what it lacks.
        scaled[l] -= 1.0 - scaled[s];
        if scaled[l] < 1.0 {
            large.pop();
            small.push(l);
        }
    }
    // What is left is full up to rounding: those columns always keep their own index.
    for i in small.into_iter().chain(large) {
        table[i] = AliasEntry {
            prob: 1.0,
            alias: i as u32,
        };
    }
    table
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact probability of each index under the table: 1/n from its own column's keep
    /// chance plus 1/n for each column whose alias it is.
    fn implied_pmf(table: &[AliasEntry]) -> Vec<f64> {
        let n = table.len() as f64;
        let mut p = vec![0.0; table.len()];
        for (i, e) in table.iter().enumerate() {
            p[i] += e.prob as f64 / n;
            p[e.alias as usize] += (1.0 - e.prob as f64) / n;
        }
        p
    }

    #[test]
    fn the_table_implies_the_weights() {
        let weights = [1.0, 0.0, 7.0, 2.0, 0.5, 12.0, 3.0];
        let total: f64 = weights.iter().sum();
        let p = implied_pmf(&alias_table(&weights));
        for (w, p) in weights.iter().zip(&p) {
            assert!((p - w / total).abs() < 1e-6, "{p} vs {}", w / total);
        }
    }

    #[test]
    fn the_renderers_sampling_reproduces_the_pmf() {
        // 200,000 draws on a stratified grid of (u_index, u_keep) through the renderer's own
        // choice of a light: each frequency lies within a few standard errors
        // (√(p(1-p)/N) ≤ 0.0012) of its probability.
        use crate::cpu::lights::pick_light;
        use crate::layout::LightRecord;
        let weights = [5.0, 1.0, 0.25, 3.0, 0.75];
        let total: f64 = weights.iter().sum();
        let records: Vec<LightRecord> = alias_table(&weights)
            .into_iter()
            .map(|e| LightRecord {
                alias_index: e.alias,
                alias_prob: e.prob,
                ..Default::default()
            })
            .collect();
        let (a, b) = (1000, 200);
        let mut counts = [0u32; 5];
        for i in 0..a {
            for j in 0..b {
                let u = (i as f32 + 0.5) / a as f32;
                let v = (j as f32 + 0.5) / b as f32;
                counts[pick_light(&records, 5, u, v) as usize] += 1;
            }
        }
        for (c, w) in counts.iter().zip(weights) {
            let f = *c as f64 / (a * b) as f64;
            assert!((f - w / total).abs() < 0.004, "{f} vs {}", w / total);
        }
    }

    #[test]
    fn a_single_weight_always_wins() {
        let t = alias_table(&[3.0]);
        assert_eq!(
            t,
            vec![AliasEntry {
                prob: 1.0,
                alias: 0
            }]
        );
    }
}
