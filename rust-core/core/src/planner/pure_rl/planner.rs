//! The pure-RL planner at run time and its file `stride-pure-rl` v1
//! (schema: `docs/schemas/stride-pure-rl.schema.json`): the database it was trained on
//! (fingerprint), the density, the configuration, the state encoding and the sparse Q table.
//!
//! Decision rule: encode the state; if the table has a row for it, play the neighbour with the
//! largest Q value; otherwise fall back to the neighbour whose move, ignoring obstacles, brings
//! the agent closest to the goal plus the smoothness term `β·w_i` (the same values a new row
//! starts from in training, so an untrained planner is exactly this fallback). Fallbacks are
//! counted: [`PureRlPlanner::fallback_rate`].

use std::sync::atomic::{AtomicU64, Ordering};

use serde::Serialize;
use serde_json::Value;

use crate::io::json_path::JsonPath;
use crate::io::json_reader::{FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};

use super::config::{PureRlConfig, MAX_TABLE_ENTRIES};
use super::encoding::StateEncoder;
use super::q_table::{argmax, SparseQTable, TableEntry};
use super::survey::slots_for;
use super::trainer::{self, PureRlTraining};
use crate::geometry::{wrap_deg, Perception, Shape};
use crate::motion::database::{Interval, MotionDb, Neighbor};
use crate::policy::fingerprint::db_fingerprint;
use crate::policy::mdp::check_db;
use crate::policy::policy_file::DatabaseRef;
use crate::scene::generator::Density;

pub const PURE_RL_FORMAT: &str = "stride-pure-rl";
pub const PURE_RL_VERSION: u32 = 1;
/// Larger documents are refused before parsing.
pub const MAX_PLANNER_BYTES: usize = 256 * 1024 * 1024;

/// How the table was made (deterministic figures only: files are byte-identical per seed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct TrainingRecord {
    pub seed: u64,
    pub episodes: u32,
    /// Decisions taken during training.
    pub steps: u64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
struct PlannerFile {
    format: String,
    version: u32,
    database: DatabaseRef,
    /// The environment it was trained in: sparse, semi-cluttered or cluttered.
    density: String,
    config: PureRlConfig,
    encoding: StateEncoder,
    training: TrainingRecord,
    table: Vec<TableEntry>,
}

/// One decision and where it came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Choice {
    /// The interval to play next.
    pub interval: usize,
    /// Its index among the current interval's neighbours (`None`: no neighbour to choose).
    pub neighbor: Option<usize>,
    /// Whether the table knew the state (false: the fallback rule chose).
    pub from_table: bool,
}

#[derive(Debug)]
pub struct PureRlPlanner {
    database: DatabaseRef,
    density: Density,
    config: PureRlConfig,
    encoder: StateEncoder,
    training: TrainingRecord,
    table: SparseQTable,
    decisions: AtomicU64,
    fallbacks: AtomicU64,
}

impl Clone for PureRlPlanner {
    fn clone(&self) -> Self {
        Self {
            database: self.database.clone(),
            density: self.density,
            config: self.config,
            encoder: self.encoder,
            training: self.training,
            table: self.table.clone(),
            decisions: AtomicU64::new(self.decisions.load(Ordering::Relaxed)),
            fallbacks: AtomicU64::new(self.fallbacks.load(Ordering::Relaxed)),
        }
    }
}

impl FromJson for TrainingRecord {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(value, at, &["seed", "episodes", "steps"])?;
        Ok(TrainingRecord {
            seed: o.field("seed")?,
            episodes: o.field("episodes")?,
            steps: o.field("steps")?,
        })
    }
}

impl FromJson for PlannerFile {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(
            value,
            at,
            &[
                "format", "version", "database", "density", "config", "encoding", "training", "table",
            ],
        )?;
        Ok(PlannerFile {
            format: o.field("format")?,
            version: o.field("version")?,
            database: o.field("database")?,
            density: o.field("density")?,
            config: o.field("config")?,
            encoding: o.field("encoding")?,
            training: o.field("training")?,
            table: o.field("table")?,
        })
    }
}

impl PureRlPlanner {
    /// Trains a planner for `density` on seeded layouts of that density (see [`trainer`]).
    pub fn train(
        db: &MotionDb,
        density: Density,
        config: &PureRlConfig,
        seed: u64,
    ) -> crate::Result<(PureRlPlanner, PureRlTraining)> {
        trainer::train(db, density, config, seed)
    }

    /// A planner with an empty table: every decision is the fallback rule.
    pub fn untrained(db: &MotionDb, density: Density, config: &PureRlConfig) -> crate::Result<PureRlPlanner> {
        check_db(db)?;
        config.validate()?;
        let encoder = StateEncoder::new(slots_for(density), config.sensing_range, db.intervals.len())?;
        Ok(Self::assemble(
            db,
            density,
            *config,
            encoder,
            TrainingRecord {
                seed: 0,
                episodes: 0,
                steps: 0,
            },
            SparseQTable::new(),
        ))
    }

    pub(crate) fn assemble(
        db: &MotionDb,
        density: Density,
        config: PureRlConfig,
        encoder: StateEncoder,
        training: TrainingRecord,
        table: SparseQTable,
    ) -> PureRlPlanner {
        PureRlPlanner {
            database: DatabaseRef {
                fingerprint: db_fingerprint(db),
                intervals: db.intervals.len(),
                k: db.k,
            },
            density,
            config,
            encoder,
            training,
            table,
            decisions: AtomicU64::new(0),
            fallbacks: AtomicU64::new(0),
        }
    }

    /// State variables, counted like the paper's Table 1 (ours: `3 + 4·slots`).
    pub fn state_parameters(&self) -> usize {
        self.encoder.state_parameters()
    }

    /// Rows (visited states) in the Q table.
    pub fn table_entries(&self) -> usize {
        self.table.len()
    }

    pub fn density(&self) -> Density {
        self.density
    }

    pub fn config(&self) -> &PureRlConfig {
        &self.config
    }

    pub fn encoder(&self) -> &StateEncoder {
        &self.encoder
    }

    pub fn training(&self) -> &TrainingRecord {
        &self.training
    }

    pub fn table(&self) -> &SparseQTable {
        &self.table
    }

    /// The next interval to play after `current`, given what the agent perceives now
    /// (`perception` from `perceive_into` over `obstacles`, with a sensing range of at least the
    /// planner's `sensing_range`). An interval without successors is replayed; an unknown
    /// `current` restarts from the database's start interval.
    pub fn choose_next(
        &self,
        db: &MotionDb,
        current: usize,
        perception: &Perception,
        obstacles: &[Shape],
    ) -> usize {
        let choice = self.choose_traced(db, current, perception, obstacles);
        self.decisions.fetch_add(1, Ordering::Relaxed);
        if !choice.from_table {
            self.fallbacks.fetch_add(1, Ordering::Relaxed);
        }
        choice.interval
    }

    /// [`Self::choose_next`] without counting, saying whether the table or the fallback chose.
    pub fn choose_traced(
        &self,
        db: &MotionDb,
        current: usize,
        perception: &Perception,
        obstacles: &[Shape],
    ) -> Choice {
        let Some(interval) = db.intervals.get(current) else {
            return Choice {
                interval: super::kinematics::start_interval(db),
                neighbor: None,
                from_table: false,
            };
        };
        if interval.neighbors.is_empty() {
            return Choice {
                interval: current,
                neighbor: None,
                from_table: false,
            };
        }
        let key = self.encoder.encode(current, perception, obstacles);
        let (a, from_table) = match self.table.get(key) {
            Some(q) if q.len() == interval.neighbors.len() => (argmax(q), true),
            _ => (
                fallback_neighbor(interval, db, perception.goal_angle_deg, &self.config),
                false,
            ),
        };
        Choice {
            interval: interval.neighbors[a].id,
            neighbor: Some(a),
            from_table,
        }
    }

    /// Decisions counted by [`Self::choose_next`] since creation or the last reset, and how
    /// many of them fell back (the state was not in the table).
    pub fn fallback_counts(&self) -> (u64, u64) {
        (
            self.decisions.load(Ordering::Relaxed),
            self.fallbacks.load(Ordering::Relaxed),
        )
    }

    /// Fraction of counted decisions that fell back; 0 before any decision.
    pub fn fallback_rate(&self) -> f64 {
        let (d, f) = self.fallback_counts();
        if d == 0 {
            0.0
        } else {
            f as f64 / d as f64
        }
    }

    pub fn reset_fallback_counts(&self) {
        self.decisions.store(0, Ordering::Relaxed);
        self.fallbacks.store(0, Ordering::Relaxed);
    }

    /// The planner document, compact, with a final newline.
    pub fn to_json(&self) -> String {
        let mut text = JsonWriter::to_string(&self.document());
        text.push('\n');
        text
    }

    fn document(&self) -> PlannerFile {
        PlannerFile {
            format: PURE_RL_FORMAT.to_string(),
            version: PURE_RL_VERSION,
            database: self.database.clone(),
            density: self.density.name().to_string(),
            config: self.config,
            encoding: self.encoder,
            training: self.training,
            table: self.table.entries(),
        }
    }

    /// Reads a planner document and checks it against the database it is to drive; anything
    /// malformed, truncated, oversized or made for another database is refused with a message
    /// saying what is wrong.
    pub fn from_json(text: &str, db: &MotionDb) -> crate::Result<Self> {
        Self::parse(text, db).map_err(|e| e.context("pure-RL planner"))
    }

    fn parse(text: &str, db: &MotionDb) -> crate::Result<Self> {
        let value = crate::io::document_header::open_document(
            text,
            "planner",
            PURE_RL_FORMAT,
            PURE_RL_VERSION,
            MAX_PLANNER_BYTES,
        )?;
        let file = <PlannerFile as FromJson>::from_json(&value, &JsonPath::root(""))?;
        file.config.validate()?;
        file.encoding.validate()?;
        let density = Density::from_name(&file.density).map_err(|e| e.context("density"))?;
        check_db(db)?;
        let fingerprint = db_fingerprint(db);
        if file.database.fingerprint != fingerprint {
            crate::bail!(
                "was trained on a different motion database (fingerprint {}, {} intervals, k = {}) than the \
                 one given (fingerprint {fingerprint}, {} intervals, k = {}); retrain it with `stride train-pure-rl`",
                file.database.fingerprint,
                file.database.intervals,
                file.database.k,
                db.intervals.len(),
                db.k
            );
        }
        if file.encoding.intervals != db.intervals.len() {
            crate::bail!(
                "encoding.intervals is {} but the database has {} intervals",
                file.encoding.intervals,
                db.intervals.len()
            );
        }
        if file.encoding.sensing_range != file.config.sensing_range {
            crate::bail!(
                "encoding.sensing_range is {} but config.sensing_range is {}",
                file.encoding.sensing_range,
                file.config.sensing_range
            );
        }
        if file.table.len() > MAX_TABLE_ENTRIES as usize {
            crate::bail!(
                "table has {} rows, more than the {MAX_TABLE_ENTRIES} allowed",
                file.table.len()
            );
        }
        let space = file.encoding.key_space().unwrap_or(u64::MAX);
        for (i, entry) in file.table.iter().enumerate() {
            if entry.key >= space {
                crate::bail!(
                    "table[{i}]: key {} is outside the encoding's {space} keys",
                    entry.key
                );
            }
            let interval = file.encoding.interval_of(entry.key);
            let k = db.intervals[interval].neighbors.len();
            if entry.q.len() != k {
                crate::bail!(
                    "table[{i}] has {} values but its interval {interval} has {k} neighbours",
                    entry.q.len()
                );
            }
        }
        let table = SparseQTable::from_entries(file.table)?;
        Ok(Self::assemble(
            db,
            density,
            file.config,
            file.encoding,
            file.training,
            table,
        ))
    }
}

/// The value a new row starts from, and the fallback's score, of one neighbour: the progress
/// towards the goal its move would make if nothing were in the way (travel · cos of the angle
/// between the goal and the chord of its turn) times `progress_reward`, plus `β·w_i`.
pub fn prior_value(nb: &Neighbor, db: &MotionDb, goal_angle_deg: f64, config: &PureRlConfig) -> f64 {
    let Some(next) = db.intervals.get(nb.id) else {
        return 0.0;
    };
    let travel = next.speed.max(0.0) * next.duration().max(0.0);
    let off = wrap_deg(goal_angle_deg - next.heading_change / 2.0);
    let progress = if travel.is_finite() && off.is_finite() {
        travel * libm::cos(off.to_radians())
    } else {
        0.0
    };
    config.progress_reward * progress + config.beta * nb.weight
}

/// [`prior_value`] of every neighbour of `interval`, in neighbour order.
pub fn prior_values(
    interval: &Interval,
    db: &MotionDb,
    goal_angle_deg: f64,
    config: &PureRlConfig,
) -> Vec<f64> {
    interval
        .neighbors
        .iter()
        .map(|nb| prior_value(nb, db, goal_angle_deg, config))
        .collect()
}

/// The fallback rule: the neighbour with the largest [`prior_value`] (first on ties).
/// Allocation-free, since it runs at every unknown state.
pub fn fallback_neighbor(
    interval: &Interval,
    db: &MotionDb,
    goal_angle_deg: f64,
    config: &PureRlConfig,
) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for (i, nb) in interval.neighbors.iter().enumerate() {
        let v = prior_value(nb, db, goal_angle_deg, config);
        if v > best.1 {
            best = (i, v);
        }
    }
    best.0
}

impl ToJson for TrainingRecord {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("seed", &self.seed);
        w.field("episodes", &self.episodes);
        w.field("steps", &self.steps);
        w.end_object();
    }
}

impl ToJson for PlannerFile {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("format", &self.format);
        w.field("version", &self.version);
        w.field("database", &self.database);
        w.field("density", &self.density);
        w.field("config", &self.config);
        w.field("encoding", &self.encoding);
        w.field("training", &self.training);
        w.field("table", &self.table);
        w.end_object();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::synthetic_db::synthetic_db;
    use crate::test_support::edited_json as edited;
    use stride_test::stride_test;

    fn small_config() -> PureRlConfig {
        PureRlConfig {
            episodes: 40,
            layouts: 4,
            max_steps: 40,
            ..PureRlConfig::default()
        }
    }

    fn trained() -> (MotionDb, PureRlPlanner) {
        let db = synthetic_db(2, 5, 4, 2);
        let (planner, _) = PureRlPlanner::train(&db, Density::Sparse, &small_config(), 7).unwrap();
        (db, planner)
    }

    fn refused(text: &str, db: &MotionDb) -> String {
        match PureRlPlanner::from_json(text, db) {
            Ok(_) => panic!("accepted: {}", &text[..text.len().min(200)]),
            Err(e) => e.message().to_string(),
        }
    }

    #[stride_test]
    fn the_written_document_is_serdes_byte_for_byte() {
        let (_, planner) = trained();
        let serde_text = serde_json::to_string(&planner.document()).unwrap() + "\n";
        assert_eq!(planner.to_json(), serde_text);
    }

    #[stride_test]
    fn same_seed_same_bytes_and_a_round_trip() {
        let (db, a) = trained();
        let (_, b) = trained();
        let text = a.to_json();
        assert_eq!(text, b.to_json());
        assert!(a.table_entries() > 0);
        let back = PureRlPlanner::from_json(&text, &db).unwrap();
        assert_eq!(back.to_json(), text);
        assert_eq!(back.state_parameters(), 11);
        let (other, _) = PureRlPlanner::train(&db, Density::Sparse, &small_config(), 8).unwrap();
        assert_ne!(other.to_json(), text, "another seed trains on other layouts");
    }

    #[stride_test]
    fn state_parameters_grow_with_clutter() {
        let db = synthetic_db(2, 3, 3, 1);
        let counts: Vec<usize> = Density::ALL
            .iter()
            .map(|&d| {
                PureRlPlanner::untrained(&db, d, &PureRlConfig::default())
                    .unwrap()
                    .state_parameters()
            })
            .collect();
        assert!(counts[0] < counts[1] && counts[1] < counts[2], "{counts:?}");
        assert!(counts[0] > 3, "more than the fuzzy+RL controller's 3");
    }

    #[stride_test]
    fn malformed_and_mismatched_documents_are_refused() {
        let (db, p) = trained();
        let text = p.to_json();
        let m = refused(&text[..text.len() / 2], &db);
        assert!(m.contains("truncated"), "{m}");
        assert!(m.starts_with("pure-RL planner: "), "{m}");
        assert!(refused("", &db).contains("not valid JSON"));
        assert!(refused("[1]", &db).contains("not valid JSON"));
        let m = refused(r#"{"format":"stride-policy","version":1}"#, &db);
        assert!(m.contains("expected \"stride-pure-rl\""), "{m}");
        assert!(refused(r#"{"version":1}"#, &db).contains("no \"format\""));
        let m = refused(&edited(&text, |v| v["version"] = 3.into()), &db);
        assert!(m.contains("version is 3"), "{m}");
        let m = refused(&edited(&text, |v| v["surprise"] = 1.into()), &db);
        assert!(m.contains("unknown field `surprise`"), "{m}");
        let m = refused(&edited(&text, |v| v["table"][0]["q"][0] = "x".into()), &db);
        assert_eq!(
            m,
            "pure-RL planner: table[0].q[0]: expected a number, found a string"
        );
        let m = refused(&edited(&text, |v| v["config"]["episodes"] = (-3).into()), &db);
        assert_eq!(
            m,
            "pure-RL planner: config.episodes: expected a non-negative integer, found -3"
        );
        let m = refused(
            &edited(&text, |v| {
                v["encoding"].as_object_mut().unwrap().remove("slots");
            }),
            &db,
        );
        assert_eq!(m, "pure-RL planner: encoding: missing field `slots`");
        let m = refused(&edited(&text, |v| v["training"]["wall_time"] = 1.into()), &db);
        assert!(
            m.starts_with("pure-RL planner: training: unknown field `wall_time`"),
            "{m}"
        );
        let m = refused(&edited(&text, |v| v["density"] = "dense".into()), &db);
        assert!(m.contains("density") && m.contains("dense"), "{m}");
        let m = refused(&edited(&text, |v| v["config"]["gamma"] = 2.0.into()), &db);
        assert!(m.contains("gamma"), "{m}");
        let m = refused(
            &edited(&text, |v| v["encoding"]["sensing_range"] = 9.0.into()),
            &db,
        );
        assert!(m.contains("encoding.sensing_range is 9"), "{m}");
        let m = refused(&edited(&text, |v| v["encoding"]["slots"] = 9.into()), &db);
        assert!(m.contains("slots"), "{m}");
        let m = refused(
            &edited(&text, |v| v["table"][0]["q"] = serde_json::json!([1.0])),
            &db,
        );
        assert!(
            m.contains("table[0] has 1 values") && m.contains("4 neighbours"),
            "{m}"
        );
        let m = refused(&edited(&text, |v| v["table"][0]["key"] = u64::MAX.into()), &db);
        assert!(m.contains("outside the encoding"), "{m}");
        let m = refused(
            &edited(&text, |v| {
                let t = v["table"].as_array_mut().unwrap();
                let first = t[0].clone();
                t.push(first);
            }),
            &db,
        );
        assert!(m.contains("not above the previous key"), "{m}");
        let mut other = db.clone();
        other.intervals[1].neighbors[0].weight += 1e-6;
        let m = refused(&text, &other);
        assert!(m.contains("different motion database"), "{m}");
        let bigger = synthetic_db(3, 5, 4, 2);
        assert!(refused(&text, &bigger).contains("different motion database"));
    }

    #[stride_test]
    fn unknown_states_fall_back_towards_the_goal_and_are_counted() {
        use crate::geometry::perception::Viewer;
        use crate::geometry::{perceive, PerceptionSettings};
        use glam::DVec2;
        let db = synthetic_db(2, 7, 6, 5);
        let planner = PureRlPlanner::untrained(&db, Density::Sparse, &PureRlConfig::default()).unwrap();
        let current = super::super::kinematics::start_interval(&db);
        for (goal, left) in [(DVec2::new(0.0, 5.0), true), (DVec2::new(0.0, -5.0), false)] {
            let viewer = Viewer {
                position: DVec2::ZERO,
                heading_deg: 0.0,
                goal,
                skip: None,
            };
            let seen = perceive(&viewer, &[], None, &PerceptionSettings::default());
            let next = planner.choose_next(&db, current, &seen, &[]);
            assert!(db.intervals[current].neighbors.iter().any(|n| n.id == next));
            let turn = db.intervals[next].heading_change;
            assert!(
                if left { turn > 0.0 } else { turn < 0.0 },
                "goal {goal}: turn {turn}"
            );
        }
        assert_eq!(planner.fallback_counts(), (2, 2));
        assert_eq!(planner.fallback_rate(), 1.0);
        planner.reset_fallback_counts();
        assert_eq!(planner.fallback_rate(), 0.0);
        // An unknown interval restarts rather than panicking.
        let seen = Perception::default();
        let again = planner.choose_next(&db, 10_000, &seen, &[]);
        assert!(again < db.intervals.len());
    }
}
