//! Evaluating a pure-RL planner in the kinematic model on held-out seeded layouts: success
//! rate (reached without collision), collisions, timeouts, how often the table did not know the
//! state (fallback rate), and the same for a planner trained on one density and run on another
//! (the cross-environment result the paper only claims).

use super::kinematics::{play_interval, start_interval, MoveOutcome};
use super::layout::Layout;
use super::planner::PureRlPlanner;
use crate::geometry::perception::Viewer;
use crate::geometry::{perceive_into, Perception, PerceptionSettings};
use crate::motion::database::MotionDb;
use crate::scene::generator::Density;

/// Figures of one planner over a set of layouts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvalSummary {
    pub runs: usize,
    pub reached: usize,
    pub collisions: usize,
    /// Neither reached nor collided within `max_steps` decisions.
    pub timeouts: usize,
    /// `reached / runs`: reaching ends a run, so a reached run had no collision.
    pub success_rate: f64,
    /// Fraction of decisions taken by the fallback rule (state not in the table).
    pub fallback_rate: f64,
    /// Mean simulated time of the reached runs, s (0 when none reached).
    pub mean_time_s: f64,
    /// Mean path walked in the reached runs, m.
    pub mean_path_m: f64,
}

/// How one run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunResult {
    pub outcome: MoveOutcome,
    pub decisions: u64,
    pub fallbacks: u64,
    pub time_s: f64,
    pub path_m: f64,
}

/// Runs `planner` greedily on one layout, at most `max_steps` decisions.
pub fn run_layout(planner: &PureRlPlanner, db: &MotionDb, layout: &Layout, max_steps: u32) -> RunResult {
    let config = planner.config();
    let settings = PerceptionSettings {
        agent_radius: config.agent_radius,
        sensing_range: config.sensing_range,
        ..PerceptionSettings::default()
    };
    let mut perception = Perception::default();
    let mut pose = layout.start;
    let mut current = start_interval(db);
    let mut result = RunResult {
        outcome: MoveOutcome::Moving,
        decisions: 0,
        fallbacks: 0,
        time_s: 0.0,
        path_m: 0.0,
    };
    for _ in 0..max_steps {
        let viewer = Viewer {
            position: pose.position,
            heading_deg: pose.heading_deg,
            goal: layout.goal,
            skip: None,
        };
        perceive_into(&viewer, &layout.shapes, None, &settings, &mut perception);
        let choice = planner.choose_traced(db, current, &perception, &layout.shapes);
        result.decisions += 1;
        result.fallbacks += u64::from(!choice.from_table);
        let next = &db.intervals[choice.interval];
        let moved = play_interval(
            pose,
            next,
            layout.goal,
            &layout.shapes,
            config.agent_radius,
            config.goal_radius,
        );
        result.path_m += moved.walked;
        let full = next.speed.max(0.0) * next.duration().max(0.0);
        // A move cut short by reaching or hitting takes the matching part of the interval.
        result.time_s += if full > 0.0 {
            next.duration() * (moved.walked / full).min(1.0)
        } else {
            next.duration().max(0.0)
        };
        pose = moved.pose;
        current = choice.interval;
        if moved.outcome != MoveOutcome::Moving {
            result.outcome = moved.outcome;
            break;
        }
    }
    result
}

/// Evaluates `planner` on `layouts` (with the planner's own `max_steps`).
pub fn evaluate_layouts(planner: &PureRlPlanner, db: &MotionDb, layouts: &[Layout]) -> EvalSummary {
    let mut s = EvalSummary {
        runs: layouts.len(),
        reached: 0,
        collisions: 0,
        timeouts: 0,
        success_rate: 0.0,
        fallback_rate: 0.0,
        mean_time_s: 0.0,
        mean_path_m: 0.0,
    };
    let (mut decisions, mut fallbacks) = (0u64, 0u64);
    for layout in layouts {
        let r = run_layout(planner, db, layout, planner.config().max_steps);
        decisions += r.decisions;
        fallbacks += r.fallbacks;
        match r.outcome {
            MoveOutcome::Reached => {
                s.reached += 1;
                s.mean_time_s += r.time_s;
                s.mean_path_m += r.path_m;
            }
            MoveOutcome::Collision => s.collisions += 1,
            MoveOutcome::Moving => s.timeouts += 1,
        }
    }
    if s.reached > 0 {
        s.mean_time_s /= s.reached as f64;
        s.mean_path_m /= s.reached as f64;
    }
    s.success_rate = s.reached as f64 / s.runs.max(1) as f64;
    s.fallback_rate = fallbacks as f64 / decisions.max(1) as f64;
    s
}

/// The `runs` held-out layouts of `density` (seeds apart from every training seed).
pub fn held_out_layouts(density: Density, runs: usize) -> Vec<Layout> {
    (0..runs as u64).map(|i| Layout::held_out(density, i)).collect()
}

/// Evaluates `planner` on `runs` held-out layouts of `density` (which may differ from the
/// density it was trained on: the cross-environment figure).
pub fn evaluate(planner: &PureRlPlanner, db: &MotionDb, density: Density, runs: usize) -> EvalSummary {
    evaluate_layouts(planner, db, &held_out_layouts(density, runs))
}

/// `planner` on `runs` held-out layouts of every density, in `Density::ALL` order: its own
/// environment and the two it was not trained in.
pub fn cross_density(planner: &PureRlPlanner, db: &MotionDb, runs: usize) -> [(Density, EvalSummary); 3] {
    Density::ALL.map(|d| (d, evaluate(planner, db, d, runs)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;
    use crate::motion::synthetic_db::synthetic_db;
    use crate::planner::pure_rl::config::PureRlConfig;
    use crate::planner::pure_rl::kinematics::Pose;
    use crate::planner::pure_rl::trainer::train_on_layouts;
    use glam::DVec2;
    use stride_test::stride_test;

    /// A cylinder right between start and goal: walking straight at the goal hits it.
    fn blocked() -> Layout {
        Layout {
            shapes: vec![Shape::circle(DVec2::new(3.0, 0.0), 0.8)],
            start: Pose {
                position: DVec2::ZERO,
                heading_deg: 0.0,
            },
            goal: DVec2::new(6.5, 0.0),
        }
    }

    #[stride_test]
    fn training_beats_an_untrained_table_on_a_blocked_path() {
        let db = synthetic_db(2, 7, 6, 3);
        let config = PureRlConfig {
            episodes: 600,
            max_steps: 60,
            epsilon_start: 0.5,
            epsilon_end: 0.0,
            ..PureRlConfig::default()
        };
        let layouts = [blocked()];
        let untrained = PureRlPlanner::untrained(&db, Density::Sparse, &config).unwrap();
        let before = evaluate_layouts(&untrained, &db, &layouts);
        assert_eq!(before.collisions, 1, "{before:?}");
        assert_eq!(before.fallback_rate, 1.0);
        let (trained, training) = train_on_layouts(&db, Density::Sparse, 1, &config, 4, &layouts).unwrap();
        let after = evaluate_layouts(&trained, &db, &layouts);
        assert_eq!(after.reached, 1, "{after:?}, curve {:?}", training.curve.last());
        assert_eq!(after.fallback_rate, 0.0);
        assert_eq!(training.table_entries, trained.table_entries());
        assert!(training.steps > 600);
    }

    #[stride_test]
    fn cross_density_covers_every_environment_with_held_out_layouts() {
        let db = synthetic_db(2, 5, 4, 3);
        let untrained = PureRlPlanner::untrained(&db, Density::Sparse, &PureRlConfig::default()).unwrap();
        let rows = cross_density(&untrained, &db, 2);
        assert_eq!(rows.map(|r| r.0), Density::ALL);
        for (_, s) in rows {
            assert_eq!(s.runs, 2);
            assert_eq!(s.reached + s.collisions + s.timeouts, 2);
            assert_eq!(s.fallback_rate, 1.0);
        }
        // Held-out layouts are never the training ones.
        let train = crate::planner::pure_rl::layout::Layout::training(Density::Sparse, 0, 0);
        assert_ne!(held_out_layouts(Density::Sparse, 1)[0], train);
    }
}
