//! Workloads for the neighbour-search benchmark: many intervals cut from real clips at
//! deterministic pseudo-random places (a golden-ratio sequence, so no RNG is needed), the way a
//! large motion-capture database would have them.

use super::humanoid::HumanoidMap;
use super::manifest::Manifest;
use super::prepare::prepare;
use super::similarity::{joint_weights, CostWeights, IntervalFeatures, DEFAULT_ROOT_WEIGHT};
use super::source::ImportedMotion;

/// Fractional part of `k * golden ratio` (and of a second, independent irrational), in [0, 1).
fn weyl(k: usize, alpha: f64) -> f64 {
    (k as f64 * alpha).fract()
}

/// `count` intervals of 0.3-0.8 s spread over all clips of `imported` (proportionally to their
/// length), with their equation (2) features and the default equation (1) weights.
pub fn bench_features(
    imported: &ImportedMotion,
    count: usize,
    samples: usize,
) -> crate::Result<(IntervalFeatures, CostWeights)> {
    let map = HumanoidMap::find(&imported.skeleton)?;
    let (prepared, _) = prepare(imported, &Manifest::default(), &map);
    let usable: Vec<_> = prepared.iter().filter(|p| p.clip.duration() > 0.9).collect();
    if usable.is_empty() {
        crate::bail!("no clip longer than 0.9 s to cut benchmark intervals from");
    }
    let total: f64 = usable.iter().map(|p| p.clip.duration() as f64).sum();
    let mut features = IntervalFeatures::new(samples, imported.skeleton.len());
    for k in 0..count {
        // Pick a clip by length, then a start and a length inside it.
        let mut x = weyl(k, 0.618_033_988_749_895) * total;
        let mut chosen = usable[usable.len() - 1];
        for p in &usable {
            let d = p.clip.duration() as f64;
            if x < d {
                chosen = p;
                break;
            }
            x -= d;
        }
        let d = chosen.clip.duration() as f64;
        let len = 0.3 + 0.5 * weyl(k, std::f64::consts::SQRT_2 - 1.0);
        let start = weyl(k, 0.754_877_666_246_692_7) * (d - len).max(0.0);
        features.push(&chosen.clip, &chosen.analysis, start, (start + len).min(d));
    }
    Ok((
        features,
        CostWeights {
            root: DEFAULT_ROOT_WEIGHT,
            joints: joint_weights(&imported.skeleton),
        },
    ))
}
