//! Training the pure-RL planner: tabular Q-learning over the K neighbours of the playing
//! interval, in episodes on seeded random layouts of one density, in the kinematic model.
//!
//! Update (equation (5) in its Q-learning form, as the paper writes it):
//! `Q(s, a) ← (1 − α)·Q(s, a) + α·(R + γ·max_a' Q(s', a'))`, no bootstrap at a terminal move.
//! Reward of a move, in the spirit of equation (4): `β·w_i` (smoothness, w_i the equation (3)
//! weight) `+ progress_reward · (metres gained towards the goal)`, plus `reach_bonus` when the
//! goal is reached or `collision_penalty` on a collision (both end the episode).
//! Exploration: ε-greedy, ε decayed linearly from `epsilon_start` to `epsilon_end`.
//! New rows start from [`prior_values`] (the fallback rule's scores).

use super::config::PureRlConfig;
use super::encoding::StateEncoder;
use super::kinematics::{play_interval, start_interval, MoveOutcome};
use super::layout::{Layout, MAX_TRAINING_LAYOUTS};
use super::planner::{fallback_neighbor, prior_values, PureRlPlanner, TrainingRecord};
use super::q_table::{argmax, SparseQTable};
use super::survey::slots_for;
use crate::geometry::perception::Viewer;
use crate::geometry::{perceive_into, Perception, PerceptionSettings};
use crate::motion::database::MotionDb;
use crate::policy::mdp::check_db;
use crate::scene::generator::Density;
use crate::scene::rng::Rng;

/// Learning-curve points over a run.
const CURVE_POINTS: u32 = 100;

/// One learning-curve point: figures over the episodes since the previous point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PureRlCurvePoint {
    pub episode: u32,
    /// Fraction of those episodes that reached the goal without collision.
    pub success_rate: f64,
    pub collision_rate: f64,
    pub mean_return: f64,
    pub epsilon: f64,
    pub table_entries: usize,
}

impl PureRlCurvePoint {
    pub const CSV_HEADER: &'static str =
        "episode,success_rate,collision_rate,mean_return,epsilon,table_entries";

    pub fn csv_row(&self) -> String {
        format!(
            "{},{:.4},{:.4},{:.4},{:.4},{}",
            self.episode,
            self.success_rate,
            self.collision_rate,
            self.mean_return,
            self.epsilon,
            self.table_entries
        )
    }
}

/// What training cost and how it went (the wall-clock time is not in the planner file).
#[derive(Debug, Clone, PartialEq)]
pub struct PureRlTraining {
    /// Wall-clock seconds of training (0 in WebAssembly, which has no clock here).
    pub seconds: f64,
    pub episodes: u32,
    pub steps: u64,
    pub table_entries: usize,
    pub curve: Vec<PureRlCurvePoint>,
}

impl PureRlTraining {
    pub fn curve_csv(&self) -> String {
        let mut out = String::from(PureRlCurvePoint::CSV_HEADER);
        out.push('\n');
        for p in &self.curve {
            out.push_str(&p.csv_row());
            out.push('\n');
        }
        out
    }
}

/// Trains on `config.layouts` seeded layouts of `density` (episode `e` uses layout
/// `e mod layouts`), with `slots_for(density)` obstacle slots.
pub fn train(
    db: &MotionDb,
    density: Density,
    config: &PureRlConfig,
    seed: u64,
) -> crate::Result<(PureRlPlanner, PureRlTraining)> {
    check_db(db)?;
    config.validate()?;
    if config.layouts > MAX_TRAINING_LAYOUTS {
        crate::bail!(
            "pure-RL config layouts = {} is more than the {MAX_TRAINING_LAYOUTS} allowed",
            config.layouts
        );
    }
    let count = config.layouts.min(config.episodes.max(1));
    let layouts: Vec<Layout> = (0..count).map(|i| Layout::training(density, seed, i)).collect();
    train_on_layouts(db, density, slots_for(density), config, seed, &layouts)
}

/// Trains on the given layouts (episode `e` uses `layouts[e mod len]`).
pub fn train_on_layouts(
    db: &MotionDb,
    density: Density,
    slots: usize,
    config: &PureRlConfig,
    seed: u64,
    layouts: &[Layout],
) -> crate::Result<(PureRlPlanner, PureRlTraining)> {
    check_db(db)?;
    config.validate()?;
    if layouts.is_empty() {
        crate::bail!("pure-RL training needs at least one layout");
    }
    let encoder = StateEncoder::new(slots, config.sensing_range, db.intervals.len())?;
    #[cfg(not(target_family = "wasm"))]
    let started = std::time::Instant::now();
    let mut run = Run {
        db,
        config,
        encoder,
        table: SparseQTable::new(),
        rng: Rng::new(seed ^ 0x7075_7265_726C), // "purerl": keeps this stream apart from the layouts'
        perception: Perception::default(),
        settings: PerceptionSettings {
            agent_radius: config.agent_radius,
            sensing_range: config.sensing_range,
            ..PerceptionSettings::default()
        },
        steps: 0,
    };
    let every = (config.episodes / CURVE_POINTS).max(1);
    let mut curve = Vec::new();
    let (mut reached, mut collided, mut returns, mut in_block) = (0u32, 0u32, 0.0, 0u32);
    for episode in 0..config.episodes {
        let span = config.episodes.saturating_sub(1).max(1);
        let t = (f64::from(episode) / f64::from(span)).min(1.0);
        let epsilon = config.epsilon_start + (config.epsilon_end - config.epsilon_start) * t;
        let layout = &layouts[(episode as usize) % layouts.len()];
        let (outcome, ret) = run.episode(layout, epsilon);
        reached += u32::from(outcome == MoveOutcome::Reached);
        collided += u32::from(outcome == MoveOutcome::Collision);
        returns += ret;
        in_block += 1;
        if (episode + 1) % every == 0 || episode + 1 == config.episodes {
            let n = f64::from(in_block);
            curve.push(PureRlCurvePoint {
                episode: episode + 1,
                success_rate: f64::from(reached) / n,
                collision_rate: f64::from(collided) / n,
                mean_return: returns / n,
                epsilon,
                table_entries: run.table.len(),
            });
            (reached, collided, returns, in_block) = (0, 0, 0.0, 0);
        }
    }
    #[cfg(not(target_family = "wasm"))]
    let seconds = started.elapsed().as_secs_f64();
    #[cfg(target_family = "wasm")]
    let seconds = 0.0;
    let training = PureRlTraining {
        seconds,
        episodes: config.episodes,
        steps: run.steps,
        table_entries: run.table.len(),
        curve,
    };
    let record = TrainingRecord {
        seed,
        episodes: config.episodes,
        steps: run.steps,
    };
    let planner = PureRlPlanner::assemble(db, density, *config, encoder, record, run.table);
    Ok((planner, training))
}

struct Run<'a> {
    db: &'a MotionDb,
    config: &'a PureRlConfig,
    encoder: StateEncoder,
    table: SparseQTable,
    rng: Rng,
    perception: Perception,
    settings: PerceptionSettings,
    steps: u64,
}

impl Run<'_> {
    fn perceive(&mut self, layout: &Layout, pose: super::kinematics::Pose) {
        let viewer = Viewer {
            position: pose.position,
            heading_deg: pose.heading_deg,
            goal: layout.goal,
            skip: None,
        };
        perceive_into(
            &viewer,
            &layout.shapes,
            None,
            &self.settings,
            &mut self.perception,
        );
    }

    /// The row of the current perception's state for `interval`, created from the prior when
    /// new (and the table has room); the Q values, copied so the table can be updated after.
    fn row(&mut self, interval: usize, key: u64) -> Option<Vec<f32>> {
        let (db, config, goal_angle) = (self.db, self.config, self.perception.goal_angle_deg);
        let max = config.max_table_entries as usize;
        self.table
            .row_or_insert(key, max, || {
                prior_values(&db.intervals[interval], db, goal_angle, config)
                    .into_iter()
                    .map(|v| v as f32)
                    .collect()
            })
            .map(|q| q.to_vec())
    }

    /// One episode with ε-greedy exploration; returns how it ended (`Moving` = timed out) and
    /// its undiscounted return.
    fn episode(&mut self, layout: &Layout, epsilon: f64) -> (MoveOutcome, f64) {
        let db = self.db;
        let config = self.config;
        let mut pose = layout.start;
        let mut current = start_interval(db);
        self.perceive(layout, pose);
        let mut key = self.encoder.encode(current, &self.perception, &layout.shapes);
        let mut total = 0.0;
        for _ in 0..config.max_steps {
            let neighbors = &db.intervals[current].neighbors;
            if neighbors.is_empty() {
                break;
            }
            let row = self.row(current, key);
            let action = if self.rng.next_f64() < epsilon {
                self.rng.below(neighbors.len())
            } else {
                match &row {
                    Some(q) => argmax(q),
                    None => {
                        fallback_neighbor(&db.intervals[current], db, self.perception.goal_angle_deg, config)
                    }
                }
            };
            let nb = neighbors[action];
            let before = self.perception.goal_distance;
            let moved = play_interval(
                pose,
                &db.intervals[nb.id],
                layout.goal,
                &layout.shapes,
                config.agent_radius,
                config.goal_radius,
            );
            self.steps += 1;
            pose = moved.pose;
            let after = (layout.goal - pose.position).length();
            let mut reward = config.beta * nb.weight + config.progress_reward * (before - after);
            let terminal = match moved.outcome {
                MoveOutcome::Reached => {
                    reward += config.reach_bonus;
                    true
                }
                MoveOutcome::Collision => {
                    reward += config.collision_penalty;
                    true
                }
                MoveOutcome::Moving => false,
            };
            total += reward;
            let (target, next_key) = if terminal {
                (reward, key)
            } else {
                self.perceive(layout, pose);
                let next_key = self.encoder.encode(nb.id, &self.perception, &layout.shapes);
                let best_next = match self.row(nb.id, next_key) {
                    Some(q) if !q.is_empty() => q.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64,
                    // A full table or a dead end: the prior's best (0 when there is no action).
                    _ => {
                        let best =
                            prior_values(&db.intervals[nb.id], db, self.perception.goal_angle_deg, config)
                                .into_iter()
                                .fold(f64::NEG_INFINITY, f64::max);
                        if best.is_finite() {
                            best
                        } else {
                            0.0
                        }
                    }
                };
                (reward + config.gamma * best_next, next_key)
            };
            if let Some(q) = self.table.get_mut(key) {
                let old = f64::from(q[action]);
                q[action] = ((1.0 - config.alpha) * old + config.alpha * target) as f32;
            }
            if terminal {
                return (moved.outcome, total);
            }
            key = next_key;
            current = nb.id;
        }
        (MoveOutcome::Moving, total)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::synthetic_db::synthetic_db;
    use stride_test::stride_test;

    /// The same bytes natively and as WebAssembly: this hash is checked on both targets.
    #[stride_test]
    fn training_output_is_pinned_across_targets() {
        let db = synthetic_db(2, 5, 4, 11);
        let config = PureRlConfig {
            episodes: 60,
            layouts: 3,
            max_steps: 50,
            ..PureRlConfig::default()
        };
        let (planner, training) = train(&db, Density::SemiCluttered, &config, 2026).unwrap();
        let text = planner.to_json() + &training.curve_csv();
        let hash = crate::policy::fingerprint::fnv1a64(text.as_bytes());
        assert_eq!(hash, 0x4153_b7c8_d7f8_f0e4, "{hash:#018x}");
    }
}
