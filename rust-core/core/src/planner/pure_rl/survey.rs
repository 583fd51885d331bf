//! How many obstacles an agent has within its sensing range in each density's generated
//! layouts: the measurement that sets the number of obstacle slots of the pure-RL state.
//!
//! Samples are taken every [`SAMPLE_SPACING`] m along the shortest collision-free path from
//! start to goal (the visibility graph of `geometry::visibility`), i.e. where an agent that
//! succeeds walks. The slot count of a density is the 90th percentile of the counts, at least
//! 1 and at most [`MAX_SLOTS`].

use glam::DVec2;

use super::encoding::MAX_SLOTS;
use crate::geometry::{shortest_path, Shape};
use crate::scene::generator::{generate, Density};

/// Distance between samples along the path, m.
pub const SAMPLE_SPACING: f64 = 0.5;
/// Survey layouts use seeds from here on, apart from the training and evaluation seeds.
pub const SURVEY_SEED_BASE: u64 = 0x5_0000_0000;
/// The layouts and sensing range the slot counts in [`slots_for`] were measured with.
pub const SURVEY_LAYOUTS: u64 = 60;
pub const SURVEY_SENSING_RANGE: f64 = 2.5;
pub const SURVEY_AGENT_RADIUS: f64 = 0.3;

/// Obstacle slots of the pure-RL state per density: the 90th percentile of the surveyed
/// counts (`survey(density, 60, 2.5, 0.3)`: 2 / 3 / 4; a test re-measures them). A 2.5 m range is the
/// largest tried (2, 2.5, 3 m) whose percentiles grow strictly and fit [`MAX_SLOTS`]: at 3 m they
/// are 2 / 4 / 5.
pub fn slots_for(density: Density) -> usize {
    match density {
        Density::Sparse => 2,
        Density::SemiCluttered => 3,
        Density::Cluttered => 4,
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleSurvey {
    pub layouts: u64,
    pub samples: usize,
    /// Mean count of obstacles within the sensing range.
    pub mean: f64,
    /// 90th percentile (nearest rank) of the count.
    pub p90: usize,
    pub max: usize,
    /// `histogram[n]` = samples that saw `n` obstacles.
    pub histogram: Vec<usize>,
}

impl ObstacleSurvey {
    /// The slot count this survey suggests.
    pub fn slots(&self) -> usize {
        self.p90.clamp(1, MAX_SLOTS)
    }
}

/// Surveys `layouts` generated layouts of `density`.
pub fn survey(density: Density, layouts: u64, sensing_range: f64, agent_radius: f64) -> ObstacleSurvey {
    let mut counts: Vec<usize> = Vec::new();
    for i in 0..layouts {
        let scene = generate(density, SURVEY_SEED_BASE + i);
        let shapes: Vec<Shape> = scene.obstacles.iter().filter_map(|o| o.shape().ok()).collect();
        let start = DVec2::from(scene.agent.position);
        let goal = DVec2::from(scene.goal);
        let Some(path) = shortest_path(start, goal, &shapes, agent_radius) else {
            continue;
        };
        for leg in path.windows(2) {
            let length = (leg[1] - leg[0]).length();
            let steps = (length / SAMPLE_SPACING).ceil().max(1.0) as usize;
            for s in 0..steps {
                let p = leg[0].lerp(leg[1], s as f64 / steps as f64);
                let seen = shapes
                    .iter()
                    .filter(|shape| shape.signed_distance(p) - agent_radius <= sensing_range)
                    .count();
                counts.push(seen);
            }
        }
    }
    let max = counts.iter().copied().max().unwrap_or(0);
    let mut histogram = vec![0; max + 1];
    for &c in &counts {
        histogram[c] += 1;
    }
    let mut sorted = counts.clone();
    crate::geometry::sort::sort_ord(&mut sorted);
    let p90 = if sorted.is_empty() {
        0
    } else {
        // Nearest rank: the smallest count with at least 90% of the samples at or below it.
        sorted[((0.9 * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1]
    };
    ObstacleSurvey {
        layouts,
        samples: counts.len(),
        mean: counts.iter().sum::<usize>() as f64 / counts.len().max(1) as f64,
        p90,
        max,
        histogram,
    }
}

/// Native only: the survey generates 180 layouts, too slow for the WebAssembly run.
#[cfg(all(test, not(target_family = "wasm")))]
mod tests {
    use super::*;

    /// The slot counts are what the survey measures.
    #[test]
    fn slot_counts_are_the_measured_90th_percentiles() {
        let surveys: Vec<ObstacleSurvey> = Density::ALL
            .iter()
            .map(|&d| survey(d, SURVEY_LAYOUTS, SURVEY_SENSING_RANGE, SURVEY_AGENT_RADIUS))
            .collect();
        let mut previous = 0.0;
        for (density, s) in Density::ALL.into_iter().zip(&surveys) {
            eprintln!(
                "{}: {} samples, mean {:.2}, p90 {}, max {}, histogram {:?}",
                density.name(),
                s.samples,
                s.mean,
                s.p90,
                s.max,
                s.histogram
            );
        }
        for (density, s) in Density::ALL.into_iter().zip(&surveys) {
            assert!(s.samples > 1000);
            assert_eq!(s.slots(), slots_for(density), "{}", density.name());
            assert!(s.mean > previous);
            previous = s.mean;
        }
    }
}
