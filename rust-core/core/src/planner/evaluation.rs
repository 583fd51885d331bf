//! The planner alone over many seeded random scenes of one density: success rate, collisions
//! and path length ratio. Used by the tests and by `stride planner-eval`.

use super::fuzzy_planner::FuzzyPlanner;
use super::trial::{run_trial, Outcome, TrialSettings};
use crate::scene::generator::{generate, Density};

#[derive(Debug, Clone, PartialEq, Default)]
pub struct EvaluationSummary {
    pub runs: usize,
    pub reached: usize,
    pub collisions: usize,
    pub stuck: usize,
    pub timeouts: usize,
    /// Mean of walked / shortest collision-free path over the runs that reached the goal.
    pub mean_path_length_ratio: f64,
    pub mean_time_s: f64,
    /// Seeds of the runs that did not reach the goal, with their outcome.
    pub failures: Vec<(u64, &'static str)>,
}

impl EvaluationSummary {
    pub fn success_rate(&self) -> f64 {
        if self.runs == 0 {
            0.0
        } else {
            self.reached as f64 / self.runs as f64
        }
    }
}

/// One line of counts, as `stride planner-eval` prints it (the failures are left out).
impl std::fmt::Display for EvaluationSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "reached {}/{} ({:.1}%)  collisions {}  stuck {}  timeouts {}  path ratio {:.3}  mean time {:.1} s",
            self.reached,
            self.runs,
            100.0 * self.success_rate(),
            self.collisions,
            self.stuck,
            self.timeouts,
            self.mean_path_length_ratio,
            self.mean_time_s
        )
    }
}

/// Runs scenes `generate(density, first_seed + k)` for `k` in `0..runs`, each with `planner`
/// (reset before each scene).
pub fn evaluate_density(
    density: Density,
    runs: usize,
    first_seed: u64,
    planner: &mut FuzzyPlanner,
    settings: &TrialSettings,
) -> crate::Result<EvaluationSummary> {
    let mut summary = EvaluationSummary {
        runs,
        ..Default::default()
    };
    let (mut ratio_sum, mut time_sum) = (0.0, 0.0);
    for k in 0..runs as u64 {
        let seed = first_seed.wrapping_add(k);
        let scene = generate(density, seed);
        let result = run_trial(&scene, planner, settings, 0)?;
        match result.outcome {
            Outcome::Reached => {
                summary.reached += 1;
                time_sum += result.time_s;
                let ratio = result.path_length_ratio();
                if ratio.is_finite() {
                    ratio_sum += ratio;
                }
            }
            Outcome::Collision => summary.collisions += 1,
            Outcome::Stuck => summary.stuck += 1,
            Outcome::Timeout => summary.timeouts += 1,
        }
        if result.outcome != Outcome::Reached {
            summary.failures.push((seed, result.outcome.as_str()));
        }
    }
    let n = summary.reached.max(1) as f64;
    summary.mean_path_length_ratio = ratio_sum / n;
    summary.mean_time_s = time_sum / n;
    Ok(summary)
}
