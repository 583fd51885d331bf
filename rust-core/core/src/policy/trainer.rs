//! Learning the Q tables with equation (5) (paper §3.2.3):
//! `Q(s_{t−1}, a_{t−1}) ← (1 − α)·Q(s_{t−1}, a_{t−1}) + α·(R + γ·Q(s_t, a_t))`,
//! where the bootstrap value is `Q(s_t, a_t)` of the action actually taken (on-policy SARSA) or
//! `max_a Q(s_t, a)` (the paper's written form, Q-learning), with ε-greedy exploration.
//!
//! Training runs in slices ([`Trainer::train_episodes`]) so that a Web Worker can report
//! progress; the result depends only on the database and the hyperparameters, never on how
//! the episodes were sliced.

use super::command::CommandSampler;
use super::environment::TaskEnv;
use super::fingerprint::db_fingerprint;
use super::hyperparameters::{Algorithm, Hyperparameters};
use super::mdp::{check_db, reward, task_success, TaskScales, TaskState};
use super::policy_file::{DatabaseRef, PolicyFile, TrainingSummary, POLICY_FORMAT, POLICY_VERSION};
use super::q_table::{argmax, QTables};
use crate::motion::database::MotionDb;
use crate::scene::rng::PolicyRng;

/// Decimal places of the Q values written to a policy file (keeps files small; far finer
/// than the differences between actions).
const Q_DECIMALS: i32 = 5;
/// Learning-curve points over a whole run.
const CURVE_POINTS: u32 = 200;
/// Stream labels, so that commands, start intervals and exploration never share random numbers.
const LABEL_COMMANDS: u64 = 1;
const LABEL_STARTS: u64 = 2;
const LABEL_EXPLORATION: u64 = 3;

/// One learning-curve point: means over the episodes since the previous point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// Episodes done when the point was taken.
    pub episode: u32,
    pub mean_reward: f64,
    pub heading_error_deg: f64,
    pub speed_error_mps: f64,
    pub transition_cost: f64,
    pub epsilon: f64,
    pub sampled_states: usize,
}

impl CurvePoint {
    pub const CSV_HEADER: &'static str =
        "episode,mean_reward,heading_error_deg,speed_error_mps,transition_cost,epsilon,sampled_states";

    pub fn csv_row(&self) -> String {
        format!(
            "{},{:.6},{:.4},{:.5},{:.6},{:.5},{}",
            self.episode,
            self.mean_reward,
            self.heading_error_deg,
            self.speed_error_mps,
            self.transition_cost,
            self.epsilon,
            self.sampled_states
        )
    }
}

#[derive(Debug, Default, Clone, Copy)]
struct Block {
    steps: u64,
    reward: f64,
    heading: f64,
    speed: f64,
    cost: f64,
}

/// The previous decision, waiting for the next state to complete its update.
#[derive(Debug, Clone, Copy)]
struct Pending {
    interval: usize,
    sample: usize,
    action: usize,
    reward: f64,
}

#[derive(Debug, Clone)]
pub struct Trainer {
    db: MotionDb,
    hp: Hyperparameters,
    scales: TaskScales,
    tables: QTables,
    env: TaskEnv,
    exploration: PolicyRng,
    episodes_done: u32,
    steps_done: u64,
    block: Block,
    curve_every: u32,
    curve: Vec<CurvePoint>,
    /// Mean equation (3) weight over all neighbour links.
    mean_weight: f64,
}

impl Trainer {
    pub fn new(db: MotionDb, hp: Hyperparameters) -> crate::Result<Self> {
        check_db(&db)?;
        hp.validate()?;
        let tables = QTables::new(&db, hp.state_cell_mps, hp.state_cell_deg);
        Ok(Self {
            scales: hp.scales(),
            tables,
            env: TaskEnv::new(
                CommandSampler::new(
                    PolicyRng::derived(hp.seed, LABEL_COMMANDS),
                    hp.hold_min,
                    hp.hold_max,
                ),
                PolicyRng::derived(hp.seed, LABEL_STARTS),
            ),
            exploration: PolicyRng::derived(hp.seed, LABEL_EXPLORATION),
            episodes_done: 0,
            steps_done: 0,
            block: Block::default(),
            curve_every: (hp.episodes / CURVE_POINTS).max(1),
            curve: Vec::new(),
            mean_weight: mean_weight(&db),
            db,
            hp,
        })
    }

    pub fn db(&self) -> &MotionDb {
        &self.db
    }

    pub fn hyperparameters(&self) -> &Hyperparameters {
        &self.hp
    }

    pub fn episodes_done(&self) -> u32 {
        self.episodes_done
    }

    pub fn is_done(&self) -> bool {
        self.episodes_done >= self.hp.episodes
    }

    /// Fraction of the configured episodes done, in `[0, 1]`.
    pub fn progress(&self) -> f64 {
        if self.hp.episodes == 0 {
            1.0
        } else {
            f64::from(self.episodes_done.min(self.hp.episodes)) / f64::from(self.hp.episodes)
        }
    }

    pub fn curve(&self) -> &[CurvePoint] {
        &self.curve
    }

    /// ε for the current episode: linear from `epsilon_start` to `epsilon_end`.
    fn epsilon(&self) -> f64 {
        let span = self.hp.episodes.saturating_sub(1).max(1);
        let t = (f64::from(self.episodes_done) / f64::from(span)).min(1.0);
        self.hp.epsilon_start + (self.hp.epsilon_end - self.hp.epsilon_start) * t
    }

    /// Runs up to `n` more episodes (never past the configured number) and returns the
    /// progress afterwards.
    pub fn train_episodes(&mut self, n: u32) -> f64 {
        let todo = n.min(self.hp.episodes.saturating_sub(self.episodes_done));
        for _ in 0..todo {
            self.run_episode();
            self.episodes_done += 1;
            if self.episodes_done.is_multiple_of(self.curve_every) || self.episodes_done == self.hp.episodes {
                self.close_block();
            }
        }
        self.progress()
    }

    /// Trains all remaining episodes.
    pub fn train_all(&mut self) {
        self.train_episodes(u32::MAX);
    }

    /// The sample of `state` in `interval`'s table. A new sample starts from the value the
    /// known, deterministic model gives without lookahead: the reward of each action from the
    /// sample's state plus the discounted value of carrying on with average weights and no
    /// further task progress. Learning then adds what lies beyond one move.
    fn sample(&mut self, interval: usize, state: TaskState) -> usize {
        let (sample, created) = self.tables.sample(interval, state);
        if created && self.hp.model_prior {
            let centre = self.tables.state_of(interval, sample);
            let from = &self.db.intervals[interval];
            let carry_on = self.hp.gamma * self.hp.beta * self.mean_weight / (1.0 - self.hp.gamma);
            for (a, q) in self.tables.q_mut(interval, sample).iter_mut().enumerate() {
                let nb = from.neighbors[a];
                let after = centre.after(from, &self.db.intervals[nb.id]);
                let t = task_success(centre, after, self.scales);
                *q = reward(self.hp.beta, nb.weight, self.hp.delta, t) + carry_on;
            }
        }
        sample
    }

    #[inline(always)]
    fn choose(&mut self, interval: usize, sample: usize, epsilon: f64) -> usize {
        let q = self.tables.q(interval, sample);
        if self.exploration.next_f64() < epsilon {
            self.exploration.below(q.len())
        } else {
            argmax(q).unwrap_or(0)
        }
    }

    /// Equation (5) for the pending decision, bootstrapping from `next_value`.
    #[inline(always)]
    fn update(&mut self, pending: Pending, next_value: f64) {
        let (alpha, gamma) = (self.hp.alpha, self.hp.gamma);
        let q = &mut self.tables.q_mut(pending.interval, pending.sample)[pending.action];
        *q = equation_5(*q, alpha, gamma, pending.reward, next_value);
    }

    fn run_episode(&mut self) {
        let epsilon = self.epsilon();
        self.env.reset(&self.db);
        let mut pending: Option<Pending> = None;
        // The state the last move left and its task error: while a command is held the next
        // move starts from that very state, and its error need not be divided out again.
        let mut left: Option<(TaskState, f64)> = None;
        for _ in 0..self.hp.steps_per_episode {
            let (interval, state) = self.env.observe(&self.db);
            if self.db.intervals[interval].neighbors.is_empty() {
                // A dead end: the episode ends and the last move's return is its reward.
                if let Some(p) = pending.take() {
                    self.update(p, 0.0);
                }
                break;
            }
            let sample = self.sample(interval, state);
            let action = self.choose(interval, sample, epsilon);
            if let Some(p) = pending.take() {
                let next_value = bootstrap_value(self.hp.algorithm, self.tables.q(interval, sample), action);
                self.update(p, next_value);
            }
            let Some(mv) = self.env.step(&self.db, action) else {
                break;
            };
            // task_success(mv.before, mv.after), its before-error reused when it can be.
            let before_error = match left {
                Some((state, error)) if same_bits(state, mv.before) => error,
                _ => mv.before.task_error(self.scales),
            };
            let after_error = mv.after.task_error(self.scales);
            left = Some((mv.after, after_error));
            let t = before_error - after_error;
            let r = reward(self.hp.beta, mv.weight, self.hp.delta, t);
            self.block.steps += 1;
            self.block.reward += r;
            self.block.heading += mv.after.heading_error_deg.abs();
            self.block.speed += mv.after.speed_error_mps.abs();
            self.block.cost += mv.cost;
            self.steps_done += 1;
            pending = Some(Pending {
                interval,
                sample,
                action,
                reward: r,
            });
        }
        // The episode is cut off, not over: bootstrap the last decision from where it led.
        if let Some(p) = pending {
            let (interval, state) = self.env.peek();
            let next_value = if self.db.intervals[interval].neighbors.is_empty() {
                0.0
            } else {
                let sample = self.sample(interval, state);
                // SARSA needs the action it would take next; Q-learning ignores it, so only
                // SARSA draws exploration numbers here.
                let action = match self.hp.algorithm {
                    Algorithm::Sarsa => self.choose(interval, sample, epsilon),
                    Algorithm::Q => 0,
                };
                bootstrap_value(self.hp.algorithm, self.tables.q(interval, sample), action)
            };
            self.update(p, next_value);
        }
    }

    /// Closed-loop learning (`sim::closed_loop`): equation (5) along the decisions one walk
    /// actually made, in order. Each is `(interval, state, action, after)`: the interval that
    /// ended, the task state the fuzzy planner's command made, the index of the neighbour the
    /// controller played (whoever chose it: policy, exploration or an override) and the task
    /// state after it ([`TaskState::after`] the played interval). The reward is equation (4)
    /// of that move; each decision bootstraps from the next one's state and played action
    /// (SARSA) or its best action (Q-learning); the walk's last decision, with nothing after
    /// it, is not updated. Returns the decisions learned from.
    ///
    /// `penalty[t]`, when given, is taken off decision `t`'s reward (the closed loop's measured
    /// foot-skate, weighted).
    pub fn learn_played(
        &mut self,
        played: &[(usize, TaskState, usize, TaskState)],
        penalty: &[f64],
    ) -> usize {
        let mut learned = 0;
        for (t, pair) in played.windows(2).enumerate() {
            let (interval, state, action, after) = pair[0];
            let (next_interval, next_state, next_action, _) = pair[1];
            let from = &self.db.intervals[interval];
            let (Some(nb), false) = (
                from.neighbors.get(action).copied(),
                self.db.intervals[next_interval].neighbors.is_empty(),
            ) else {
                continue;
            };
            let task = task_success(state, after, self.scales);
            let r =
                reward(self.hp.beta, nb.weight, self.hp.delta, task) - penalty.get(t).copied().unwrap_or(0.0);
            let sample = self.sample(interval, state);
            let next_sample = self.sample(next_interval, next_state);
            let next_value = bootstrap_value(
                self.hp.algorithm,
                self.tables.q(next_interval, next_sample),
                next_action,
            );
            self.update(
                Pending {
                    interval,
                    sample,
                    action,
                    reward: r,
                },
                next_value,
            );
            self.steps_done += 1;
            learned += 1;
        }
        learned
    }

    fn close_block(&mut self) {
        let b = self.block;
        let n = b.steps.max(1) as f64;
        self.curve.push(CurvePoint {
            episode: self.episodes_done,
            mean_reward: b.reward / n,
            heading_error_deg: b.heading / n,
            speed_error_mps: b.speed / n,
            transition_cost: b.cost / n,
            epsilon: self.epsilon(),
            sampled_states: self.tables.sampled_states(),
        });
        self.block = Block::default();
    }

    /// The policy document for what has been learned so far.
    pub fn to_policy(&self) -> PolicyFile {
        PolicyFile {
            format: POLICY_FORMAT.to_string(),
            version: POLICY_VERSION,
            database: DatabaseRef {
                fingerprint: db_fingerprint(&self.db),
                intervals: self.db.intervals.len(),
                k: self.db.k,
            },
            hyperparameters: self.hp,
            training: TrainingSummary {
                steps: self.steps_done,
                sampled_states: self.tables.sampled_states(),
            },
            tables: self.tables.to_policy_tables(Q_DECIMALS),
        }
    }

    /// The learning curve as CSV (header + one row per point).
    pub fn curve_csv(&self) -> String {
        let mut out = String::from(CurvePoint::CSV_HEADER);
        out.push('\n');
        for p in &self.curve {
            out.push_str(&p.csv_row());
            out.push('\n');
        }
        out
    }
}

/// Whether two states are the same numbers, to the bit (so a cached function of one is the
/// other's).
fn same_bits(a: TaskState, b: TaskState) -> bool {
    a.speed_error_mps.to_bits() == b.speed_error_mps.to_bits()
        && a.heading_error_deg.to_bits() == b.heading_error_deg.to_bits()
}

/// Equation (5): `Q ← (1 − α)·Q + α·(R + γ·Q_next)`.
pub fn equation_5(q: f64, alpha: f64, gamma: f64, reward: f64, next_value: f64) -> f64 {
    (1.0 - alpha) * q + alpha * (reward + gamma * next_value)
}

/// The `Q(s_t, a_t)` equation (5) bootstraps from: the taken action's value for SARSA, the
/// largest value for the paper's max form.
#[inline(always)]
pub fn bootstrap_value(algorithm: Algorithm, q: &[f64], taken: usize) -> f64 {
    match algorithm {
        Algorithm::Sarsa => q.get(taken).copied().unwrap_or(0.0),
        // An interval without neighbours never reaches here; 0 keeps the function total.
        Algorithm::Q if q.is_empty() => 0.0,
        Algorithm::Q => q.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    }
}

fn mean_weight(db: &MotionDb) -> f64 {
    let (sum, n) = db
        .intervals
        .iter()
        .flat_map(|i| i.neighbors.iter())
        .fold((0.0, 0usize), |(s, n), nb| (s + nb.weight, n + 1));
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx;
    use crate::motion::synthetic_db::synthetic_db;
    use stride_test::stride_test;

    fn quick(db: &MotionDb, seed: u64, algorithm: Algorithm) -> Hyperparameters {
        let mut hp = Hyperparameters::defaults_for_k(db.k);
        hp.seed = seed;
        hp.algorithm = algorithm;
        hp.episodes = 300;
        hp
    }

    #[stride_test]
    fn equation_5_on_hand_computed_values() {
        // Q = 2, α = 0.25, γ = 0.9, R = 1.5, Q_next = 4: 0.75·2 + 0.25·(1.5 + 3.6) = 2.775.
        assert_approx!(equation_5(2.0, 0.25, 0.9, 1.5, 4.0), 2.775, 1e-12);
        // α = 1 forgets the old value entirely; γ = 0 ignores the future.
        assert_approx!(equation_5(-7.0, 1.0, 0.5, 1.0, 2.0), 2.0, 1e-12);
        assert_approx!(equation_5(3.0, 0.5, 0.0, 1.0, 100.0), 2.0, 1e-12);
    }

    #[stride_test]
    fn sarsa_bootstraps_from_the_taken_action_and_q_from_the_best() {
        let q = [0.5, 2.0, -1.0];
        assert_approx!(bootstrap_value(Algorithm::Sarsa, &q, 2), -1.0, 0.0);
        assert_approx!(bootstrap_value(Algorithm::Q, &q, 2), 2.0, 0.0);
        // Worked update: Q = 1, α = 0.5, γ = 0.8, R = 0.2 after taking action 2.
        let sarsa = equation_5(1.0, 0.5, 0.8, 0.2, bootstrap_value(Algorithm::Sarsa, &q, 2));
        let max = equation_5(1.0, 0.5, 0.8, 0.2, bootstrap_value(Algorithm::Q, &q, 2));
        assert_approx!(sarsa, 0.5 + 0.5 * (0.2 - 0.8), 1e-12);
        assert_approx!(max, 0.5 + 0.5 * (0.2 + 1.6), 1e-12);
    }

    #[stride_test]
    fn one_update_by_hand_through_the_trainer() {
        let db = synthetic_db(2, 2, 2, 5);
        let mut hp = quick(&db, 1, Algorithm::Q);
        hp.alpha = 0.5;
        hp.gamma = 0.5;
        hp.model_prior = false;
        let mut trainer = Trainer::new(db, hp).unwrap();
        let state = TaskState {
            speed_error_mps: 0.3,
            heading_error_deg: -12.0,
        };
        let sample = trainer.sample(1, state);
        trainer.tables.q_mut(1, sample)[0] = 4.0;
        trainer.update(
            Pending {
                interval: 1,
                sample,
                action: 0,
                reward: 2.0,
            },
            6.0,
        );
        // 0.5·4 + 0.5·(2 + 0.5·6) = 4.5
        assert_approx!(trainer.tables.q(1, sample)[0], 4.5, 1e-12);
        assert_approx!(trainer.tables.q(1, sample)[1], 0.0, 0.0);
    }

    #[stride_test]
    fn the_model_prior_is_the_one_move_value() {
        let db = synthetic_db(3, 3, 3, 2);
        let hp = quick(&db, 1, Algorithm::Q);
        let mut trainer = Trainer::new(db.clone(), hp).unwrap();
        let state = TaskState {
            speed_error_mps: 1.1,
            heading_error_deg: 33.0,
        };
        let sample = trainer.sample(4, state);
        let centre = trainer.tables.state_of(4, sample);
        // Cells are 0.5 m/s x 20 deg, so the centre is (1.25, 30).
        assert_approx!(centre.speed_error_mps, 1.25, 1e-12);
        assert_approx!(centre.heading_error_deg, 30.0, 1e-12);
        let from = &db.intervals[4];
        let carry_on = hp.gamma * hp.beta * mean_weight(&db) / (1.0 - hp.gamma);
        for (a, nb) in from.neighbors.iter().enumerate() {
            let after = centre.after(from, &db.intervals[nb.id]);
            let expected =
                hp.beta * nb.weight + hp.delta * task_success(centre, after, hp.scales()) + carry_on;
            assert_approx!(trainer.tables.q(4, sample)[a], expected, 1e-12);
        }
    }

    #[stride_test]
    fn training_is_deterministic_per_seed_and_independent_of_slicing() {
        let db = synthetic_db(3, 4, 4, 9);
        let hp = quick(&db, 42, Algorithm::Q);
        let mut whole = Trainer::new(db.clone(), hp).unwrap();
        whole.train_all();
        let mut sliced = Trainer::new(db.clone(), hp).unwrap();
        let mut last = 0.0;
        while !sliced.is_done() {
            let p = sliced.train_episodes(37);
            assert!(p > last && p <= 1.0);
            last = p;
        }
        assert_eq!(whole.to_policy().to_json(), sliced.to_policy().to_json());
        assert_eq!(whole.curve_csv(), sliced.curve_csv());
        let mut other_seed = Trainer::new(db, quick(&whole.db, 43, Algorithm::Q)).unwrap();
        other_seed.train_all();
        assert_ne!(whole.to_policy().to_json(), other_seed.to_policy().to_json());
    }

    /// The same bytes natively and as WebAssembly: this hash is checked on both targets.
    #[stride_test]
    fn training_output_is_pinned_across_targets() {
        let db = synthetic_db(3, 4, 4, 9);
        for (algorithm, expected) in [
            (Algorithm::Q, 0x9d2f_37c8_a75e_2ba9_u64),
            (Algorithm::Sarsa, 0x7faf_3fe7_0cb3_d826),
        ] {
            let mut trainer = Trainer::new(db.clone(), quick(&db, 2024, algorithm)).unwrap();
            trainer.train_all();
            let text = trainer.to_policy().to_json() + &trainer.curve_csv();
            let hash = crate::policy::fingerprint::fnv1a64(text.as_bytes());
            assert_eq!(hash, expected, "{algorithm:?}: {hash:#018x}");
        }
    }

    /// A database with what the shipped ones lack: backward and sideways intervals (their
    /// forward speed is negative or 0), a dead end (an interval without neighbours ends the
    /// episode) and an interval with fewer neighbours than K.
    fn varied_db() -> MotionDb {
        use crate::motion::types::Travel;
        let mut db = crate::motion::synthetic_db::clip_db(7, 4, 4, 21);
        for (i, interval) in db.intervals.iter_mut().enumerate() {
            interval.travel = match i % 7 {
                3 => Travel::Backward,
                5 => Travel::Left,
                6 => Travel::Right,
                _ => Travel::Forward,
            };
        }
        db.intervals[9].neighbors.clear();
        db.intervals[14].neighbors.truncate(2);
        db
    }

    /// The trained bits on [`varied_db`], natively and as WebAssembly: every path of an episode
    /// (exploration, dead ends, new sampled states, both bootstraps) reaches these hashes, so a
    /// faster trainer must leave them as they are.
    #[stride_test]
    fn training_output_on_a_varied_database_is_pinned() {
        let db = varied_db();
        for (algorithm, expected) in [
            (Algorithm::Sarsa, 0xf7a1_d100_1838_96d9_u64),
            (Algorithm::Q, 0x9f63_29fa_6538_af38),
        ] {
            let mut hp = quick(&db, 77, algorithm);
            hp.episodes = 3000;
            let mut trainer = Trainer::new(db.clone(), hp).unwrap();
            trainer.train_all();
            let text = trainer.to_policy().to_json() + &trainer.curve_csv();
            let hash = crate::policy::fingerprint::fnv1a64(text.as_bytes());
            assert_eq!(hash, expected, "{algorithm:?}: {hash:#018x}");
        }
    }

    #[stride_test]
    fn sarsa_and_q_learn_different_tables() {
        let db = synthetic_db(3, 3, 3, 4);
        let mut q = Trainer::new(db.clone(), quick(&db, 7, Algorithm::Q)).unwrap();
        let mut sarsa = Trainer::new(db.clone(), quick(&db, 7, Algorithm::Sarsa)).unwrap();
        q.train_all();
        sarsa.train_all();
        assert_ne!(q.to_policy().tables, sarsa.to_policy().tables);
        assert_eq!(sarsa.to_policy().hyperparameters.algorithm, Algorithm::Sarsa);
    }

    #[stride_test]
    fn the_learning_curve_improves() {
        let db = synthetic_db(4, 4, 4, 3);
        let mut hp = quick(&db, 5, Algorithm::Q);
        hp.episodes = 4000;
        hp.model_prior = false;
        let mut trainer = Trainer::new(db, hp).unwrap();
        trainer.train_all();
        let curve = trainer.curve();
        assert_eq!(curve.len(), 200);
        assert_eq!(curve.last().unwrap().episode, 4000);
        let mean =
            |points: &[CurvePoint]| points.iter().map(|p| p.mean_reward).sum::<f64>() / points.len() as f64;
        let (early, late) = (mean(&curve[..20]), mean(&curve[180..]));
        assert!(late > early, "mean reward early {early}, late {late}");
        let csv = trainer.curve_csv();
        assert!(csv.starts_with(CurvePoint::CSV_HEADER));
        assert_eq!(csv.lines().count(), 201);
    }

    #[stride_test]
    fn bad_hyperparameters_are_refused() {
        let db = synthetic_db(2, 2, 2, 1);
        let mut hp = Hyperparameters::defaults_for_k(db.k);
        hp.alpha = f64::NAN;
        let err = Trainer::new(db.clone(), hp).unwrap_err();
        assert!(err.message().contains("alpha"), "{err}");
        hp = Hyperparameters::defaults_for_k(db.k);
        hp.gamma = 1.0;
        assert!(Trainer::new(db, hp).unwrap_err().message().contains("gamma"));
    }
}
