//! Closed-loop training of the animation controller: episodes over generated layouts in the
//! real simulation, the policy being learned choosing the intervals (with ε-greedy
//! exploration) for the commands the fuzzy planner actually issues, through the same dead-end,
//! safety, progress and arrival choices, and equation (5) applied along the transitions the
//! controller actually played ([`Trainer::learn_played`]). The policy so meets the situations
//! it will meet in the walk, where sampled-task training (`policy::trainer`) draws commands
//! from the planner's output terms without a scene.
//!
//! The layouts come from their own range of seeds ([`TRAINING_SEED`]), apart from the
//! experiment's development and report ranges.

use std::sync::Arc;

use super::character::Character;
use super::decision::{Chooser, Learner};
use super::world::{SimSettings, World};
use crate::planner::fuzzy_planner::FuzzyPlanner;
use crate::policy::lookup::PolicyLookup;
use crate::policy::trainer::Trainer;
use crate::scene::generator::{generate, Density};
use crate::scene::outcome::Outcome;

/// The first layout seed of closed-loop training: layouts `3_000_000…`, one density after the
/// other (the experiment's ranges start at 1_000_001 and 1_500_000 and hold 100 000 seeds
/// at most).
pub const TRAINING_SEED: u64 = 3_000_000;

/// How a closed-loop run is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoopConfig {
    /// Walks, one layout each, the densities in turn.
    pub episodes: u32,
    pub first_seed: u64,
    /// ε of the exploration, decayed linearly from the first to the second over the episodes.
    pub epsilon: [f64; 2],
    /// The walks are cut at this length, s (a walk stuck in a corner teaches little more).
    pub time_limit_s: f64,
    /// Taken off a decision's reward per mm/frame of foot-skate measured over the interval
    /// it played (0: equation (4) as it is, and the feet are not measured).
    pub skate_weight: f64,
}

impl Default for ClosedLoopConfig {
    fn default() -> Self {
        ClosedLoopConfig {
            episodes: 600,
            first_seed: TRAINING_SEED,
            epsilon: [0.1, 0.0],
            time_limit_s: 60.0,
            skate_weight: 0.0,
        }
    }
}

/// What a closed-loop run did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ClosedLoopSummary {
    pub episodes: u32,
    pub reached: u32,
    /// Decisions learned from.
    pub decisions: u64,
}

/// Trains `trainer`'s tables in the walk: `config.episodes` walks of `character`, the
/// trainer's policy (rebuilt after every walk) choosing, with `settings` (the full walk's).
/// `character`'s own policy is read only for its task scales (the trainer's must match).
pub fn train_closed_loop(
    character: &Arc<Character>,
    trainer: &mut Trainer,
    config: ClosedLoopConfig,
    settings: SimSettings,
) -> crate::Result<ClosedLoopSummary> {
    let settings = SimSettings {
        time_limit_s: config.time_limit_s,
        measure_feet: config.skate_weight > 0.0,
        trajectory_every: 0,
        ..settings
    };
    let planner = FuzzyPlanner::default();
    let mut summary = ClosedLoopSummary::default();
    let span = f64::from(config.episodes.saturating_sub(1).max(1));
    for e in 0..config.episodes {
        let density = Density::ALL[e as usize % Density::ALL.len()];
        let scene = generate(density, config.first_seed.wrapping_add(u64::from(e)));
        let t = f64::from(e) / span;
        let learner = Learner {
            policy: PolicyLookup::new(&trainer.to_policy(), &character.db)?,
            epsilon: config.epsilon[0] + (config.epsilon[1] - config.epsilon[0]) * t,
        };
        let mut world = World::new(scene, Arc::clone(character), &planner, settings)?;
        world.use_chooser(Chooser::Learning(Arc::new(learner)));
        while !world.finished() {
            world.step();
        }
        let agent = &mut world.agents_mut()[0];
        agent.close_played();
        summary.episodes += 1;
        if agent.outcome() == Some(Outcome::Reached) {
            summary.reached += 1;
        }
        let penalty: Vec<f64> = if config.skate_weight > 0.0 {
            agent
                .played_skate
                .iter()
                .map(|s| config.skate_weight * s)
                .collect()
        } else {
            Vec::new()
        };
        summary.decisions += trainer.learn_played(&agent.played, &penalty) as u64;
    }
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::hyperparameters::Hyperparameters;
    use crate::test_support::default_character;

    /// A few walks teach the tables (the decisions played are learned from) and the same
    /// start gives the same policy to the byte.
    #[test]
    fn walks_teach_the_tables_and_the_same_walks_teach_the_same() {
        let character = default_character();
        let train = || {
            let mut hp = Hyperparameters::defaults_for_k(character.db.k);
            hp.episodes = 2_000;
            let mut trainer = Trainer::new(character.db.clone(), hp).unwrap();
            trainer.train_all();
            let before = trainer.to_policy().to_json();
            let config = ClosedLoopConfig {
                episodes: 3,
                time_limit_s: 20.0,
                ..ClosedLoopConfig::default()
            };
            let summary =
                train_closed_loop(&character, &mut trainer, config, SimSettings::default()).unwrap();
            (before, trainer.to_policy().to_json(), summary)
        };
        let (before, after, summary) = train();
        assert_eq!(summary.episodes, 3);
        assert!(summary.decisions > 10, "{summary:?}");
        assert_ne!(before, after, "the walks changed the tables");
        assert_eq!(train().1, after, "deterministic");
    }
}
