//! The one mapping from a planner choice (`scene::planner_choice`: the scene document's
//! `planner` choice, the page's planner panel, `stride experiment`'s configurations) to the
//! simulation's settings and chooser. [`super::experiment::Configuration`] names its rows as
//! choices, so the page and the CLI cannot drift apart.

use super::decision::Chooser;
use super::settings::{Guidance, SimSettings};
use crate::scene::planner_choice::{ChooserKind, PlannerChoice, PlannerSystem};

/// The paper's reading of obstacle distances: the sets as they were tuned on a point agent.
pub const PAPER_DISTANCE_SCALE: f64 = 1.0;
/// The paper's system inflates the obstacles by this much, m (`SimSettings::planning_margin_m`).
pub const PAPER_PLANNING_MARGIN_M: f64 = 0.5;

impl PlannerChoice {
    /// The walk's settings for this choice, from Stride's full walk `base` (which Stride's
    /// walk with every helper on leaves as it is).
    ///
    /// - the paper's system reads obstacle distances unstretched
    ///   ([`PAPER_DISTANCE_SCALE`]) and inflates obstacles by [`PAPER_PLANNING_MARGIN_M`];
    /// - no navigation field: the goal angle is to the goal itself (`Guidance::Direct`);
    /// - in the paper's system with neither the look-ahead nor the progress choice there is
    ///   no look-ahead at all (depth 0, the paper's controller: no arrival choice either);
    ///   otherwise the look-ahead runs at `base`'s depth, its safety override only with
    ///   `lookahead` (off: `safety_override = false`) and the progress choice only with
    ///   `progress_choice` (off: `progress_after_s = ∞`).
    pub fn settings(&self, base: SimSettings) -> SimSettings {
        let mut s = base;
        if self.system == PlannerSystem::Paper {
            s.obstacle_distance_scale = PAPER_DISTANCE_SCALE;
            s.planning_margin_m = PAPER_PLANNING_MARGIN_M;
        }
        if !self.navigation_field {
            s.guidance = Guidance::Direct;
        }
        if self.system == PlannerSystem::Paper && !self.lookahead && !self.progress_choice {
            s.lookahead_depth = 0;
        } else {
            if !self.lookahead {
                s.safety_override = false;
            }
            if !self.progress_choice {
                s.progress_after_s = f64::INFINITY;
            }
        }
        s
    }

    /// Who picks the intervals.
    pub fn chooser(&self) -> Chooser {
        match self.chooser {
            ChooserKind::Policy => Chooser::FuzzyPolicy,
            ChooserKind::Greedy => Chooser::FuzzyGreedy,
            ChooserKind::Random => Chooser::FuzzyRandom,
        }
    }
}

/// The choice a chooser made from one is ([`PlannerChoice::chooser`]'s inverse); `None` for
/// the pure-RL baselines and a policy being learned, which no scene document selects.
pub fn chooser_kind(chooser: &Chooser) -> Option<ChooserKind> {
    match chooser {
        Chooser::FuzzyPolicy => Some(ChooserKind::Policy),
        Chooser::FuzzyGreedy => Some(ChooserKind::Greedy),
        Chooser::FuzzyRandom => Some(ChooserKind::Random),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::document::{PlannerSettings, Scene};
    use crate::sim::experiment::Configuration;
    use stride_test::stride_test;

    /// What each configuration's settings were before they were named as choices (written out
    /// here, not through the mapping): the experiment's output must not move.
    fn as_before(c: Configuration, base: SimSettings) -> SimSettings {
        match c {
            Configuration::PaperFuzzyRl => SimSettings {
                guidance: Guidance::Direct,
                lookahead_depth: 0,
                obstacle_distance_scale: 1.0,
                planning_margin_m: 0.5,
                ..base
            },
            Configuration::NoField => SimSettings {
                guidance: Guidance::Direct,
                ..base
            },
            Configuration::NoLookahead => SimSettings {
                safety_override: false,
                ..base
            },
            Configuration::NoProgress => SimSettings {
                progress_after_s: f64::INFINITY,
                ..base
            },
            _ => base,
        }
    }

    #[stride_test]
    fn the_experiments_configurations_are_choices_with_their_settings() {
        let base = SimSettings::default();
        let route = SimSettings {
            guidance: Guidance::Route,
            lookahead_depth: 2,
            ..base
        };
        let mut choices = 0;
        for c in Configuration::ALL {
            for b in [base, route] {
                assert_eq!(c.settings(b), as_before(c, b), "{}", c.name());
            }
            let Some(choice) = c.choice() else {
                assert!(c.is_pure_rl(), "{}", c.name());
                continue;
            };
            choices += 1;
            // The page's way: the choice written into a scene's `planner` field, read back.
            let mut scene =
                Scene::from_json(r#"{"version":1,"agent":{"position":[0,0]},"goal":[5,0],"obstacles":[]}"#)
                    .unwrap();
            scene.planner = Some(PlannerSettings {
                system: Some(choice.system),
                navigation_field: Some(choice.navigation_field),
                lookahead: Some(choice.lookahead),
                progress_choice: Some(choice.progress_choice),
                chooser: Some(choice.chooser),
                ..PlannerSettings::default()
            });
            let read = Scene::from_json(&scene.to_json()).unwrap().planner_choice();
            assert_eq!(read, choice, "{}", c.name());
            assert_eq!(read.settings(base), as_before(c, base), "{}", c.name());
            assert_eq!(
                chooser_kind(&read.chooser()),
                Some(choice.chooser),
                "{}",
                c.name()
            );
        }
        assert_eq!(choices, 7);
        // The two systems as the page offers them are the experiment's two rows.
        assert_eq!(
            Configuration::PaperFuzzyRl.choice(),
            Some(PlannerChoice::system(PlannerSystem::Paper))
        );
        assert_eq!(Configuration::FuzzyRl.choice(), Some(PlannerChoice::default()));
        assert_eq!(PlannerChoice::default().settings(base), base);
    }

    #[stride_test]
    fn the_papers_system_with_a_helper_switched_on_looks_ahead() {
        let base = SimSettings::default();
        let mut choice = PlannerChoice::system(PlannerSystem::Paper);
        choice.lookahead = true;
        let s = choice.settings(base);
        assert_eq!(s.lookahead_depth, base.lookahead_depth);
        assert!(s.safety_override && s.progress_after_s.is_infinite());
        assert_eq!((s.obstacle_distance_scale, s.guidance), (1.0, Guidance::Direct));
        choice.lookahead = false;
        choice.progress_choice = true;
        choice.navigation_field = true;
        let s = choice.settings(base);
        assert!(!s.safety_override && s.progress_after_s == base.progress_after_s);
        assert_eq!((s.lookahead_depth, s.guidance), (3, Guidance::Field));
    }
}
