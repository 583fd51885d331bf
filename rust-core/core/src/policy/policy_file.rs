//! The policy JSON document `stride-policy` v1 (schema: `docs/schemas/stride-policy.schema.json`):
//! the database it was trained on (fingerprint), the hyperparameters, and the per-interval
//! tables of sampled states and Q values. Reading refuses anything malformed, truncated,
//! oversized or made for another database with a message saying what is wrong.

use serde::Serialize;
use serde_json::Value;

use super::fingerprint::db_fingerprint;
use super::hyperparameters::Hyperparameters;
use super::mdp::check_db;
use crate::io::json_path::JsonPath;
use crate::io::json_reader::{FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};
use crate::motion::database::MotionDb;

pub const POLICY_FORMAT: &str = "stride-policy";
pub const POLICY_VERSION: u32 = 1;
/// Larger documents are refused before parsing (the default policy is well under 1 MiB).
pub const MAX_POLICY_BYTES: usize = 64 * 1024 * 1024;
/// Sampled states per interval table, and in total, beyond which a policy is refused.
pub const MAX_STATES_PER_TABLE: usize = 100_000;
pub const MAX_STATES_TOTAL: usize = 4_000_000;

/// Which database a policy belongs to.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct DatabaseRef {
    /// [`db_fingerprint`] of the database.
    pub fingerprint: String,
    pub intervals: usize,
    pub k: usize,
}

/// How training went (deterministic figures only, so files are byte-identical per seed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrainingSummary {
    pub steps: u64,
    pub sampled_states: usize,
}

/// The table of one interval: sampled states `[speed error m/s, heading error deg]` and, for
/// each, one Q value per neighbour of the interval (in the database's neighbour order).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolicyTable {
    pub interval: usize,
    pub states: Vec<[f64; 2]>,
    pub q: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolicyFile {
    pub format: String,
    pub version: u32,
    pub database: DatabaseRef,
    pub hyperparameters: Hyperparameters,
    pub training: TrainingSummary,
    pub tables: Vec<PolicyTable>,
}

impl FromJson for DatabaseRef {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(value, at, &["fingerprint", "intervals", "k"])?;
        Ok(DatabaseRef {
            fingerprint: o.field("fingerprint")?,
            intervals: o.field("intervals")?,
            k: o.field("k")?,
        })
    }
}

impl FromJson for TrainingSummary {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(value, at, &["steps", "sampled_states"])?;
        Ok(TrainingSummary {
            steps: o.field("steps")?,
            sampled_states: o.field("sampled_states")?,
        })
    }
}

impl FromJson for PolicyTable {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(value, at, &["interval", "states", "q"])?;
        Ok(PolicyTable {
            interval: o.field("interval")?,
            states: o.field("states")?,
            q: o.field("q")?,
        })
    }
}

impl FromJson for PolicyFile {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(
            value,
            at,
            &[
                "format",
                "version",
                "database",
                "hyperparameters",
                "training",
                "tables",
            ],
        )?;
        Ok(PolicyFile {
            format: o.field("format")?,
            version: o.field("version")?,
            database: o.field("database")?,
            hyperparameters: o.field("hyperparameters")?,
            training: o.field("training")?,
            tables: o.field("tables")?,
        })
    }
}

impl PolicyFile {
    /// Parses and validates a policy document against the database it is to drive.
    pub fn from_json(text: &str, db: &MotionDb) -> crate::Result<Self> {
        let policy = Self::parse(text).map_err(|e| e.context("policy"))?;
        policy.validate_against(db).map_err(|e| e.context("policy"))?;
        Ok(policy)
    }

    /// Parses a policy document and checks it on its own (format, version, shapes, numbers),
    /// without a database.
    pub fn parse(text: &str) -> crate::Result<Self> {
        let value = crate::io::document_header::open_document(
            text,
            "policy",
            POLICY_FORMAT,
            POLICY_VERSION,
            MAX_POLICY_BYTES,
        )?;
        let policy = <PolicyFile as FromJson>::from_json(&value, &JsonPath::root(""))?;
        policy.check_shapes()?;
        Ok(policy)
    }

    fn check_shapes(&self) -> crate::Result<()> {
        self.hyperparameters.validate()?;
        if self.tables.len() != self.database.intervals {
            crate::bail!(
                "has {} tables but says its database has {} intervals",
                self.tables.len(),
                self.database.intervals
            );
        }
        let mut total = 0usize;
        for (index, table) in self.tables.iter().enumerate() {
            let place = format!("tables[{index}]");
            if table.interval != index {
                crate::bail!("{place}: interval is {}, expected {index}", table.interval);
            }
            if table.states.len() > MAX_STATES_PER_TABLE {
                crate::bail!(
                    "{place}: {} sampled states, more than the {MAX_STATES_PER_TABLE} allowed",
                    table.states.len()
                );
            }
            total += table.states.len();
            if total > MAX_STATES_TOTAL {
                crate::bail!("more than {MAX_STATES_TOTAL} sampled states in all");
            }
            if table.q.len() != table.states.len() {
                crate::bail!(
                    "{place}: {} states but {} rows of Q values",
                    table.states.len(),
                    table.q.len()
                );
            }
            if let Some(s) = table
                .states
                .iter()
                .position(|s| !(s[0].is_finite() && s[1].is_finite()))
            {
                crate::bail!("{place}.states[{s}] is not finite");
            }
            if let Some(r) = table.q.iter().position(|row| row.iter().any(|x| !x.is_finite())) {
                crate::bail!("{place}.q[{r}] holds a value that is not finite");
            }
        }
        Ok(())
    }

    /// Refuses a policy made for another database, naming both fingerprints.
    pub fn validate_against(&self, db: &MotionDb) -> crate::Result<()> {
        check_db(db)?;
        let fingerprint = db_fingerprint(db);
        if self.database.fingerprint != fingerprint {
            crate::bail!(
                "was trained on a different motion database (fingerprint {}, {} intervals, k = {}) \
                 than the one given (fingerprint {fingerprint}, {} intervals, k = {}); retrain it with `stride train`",
                self.database.fingerprint,
                self.database.intervals,
                self.database.k,
                db.intervals.len(),
                db.k
            );
        }
        if self.tables.len() != db.intervals.len() {
            crate::bail!(
                "has {} tables but the database has {} intervals",
                self.tables.len(),
                db.intervals.len()
            );
        }
        for (table, interval) in self.tables.iter().zip(&db.intervals) {
            let k = interval.neighbors.len();
            if let Some(r) = table.q.iter().position(|row| row.len() != k) {
                crate::bail!(
                    "tables[{}].q[{r}] has {} values but interval {} has {k} neighbours",
                    table.interval,
                    table.q[r].len(),
                    interval.id
                );
            }
        }
        Ok(())
    }

    /// The policy document, compact, with a final newline.
    pub fn to_json(&self) -> String {
        let mut text = JsonWriter::to_string(self);
        text.push('\n');
        text
    }
}

impl ToJson for DatabaseRef {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("fingerprint", &self.fingerprint);
        w.field("intervals", &self.intervals);
        w.field("k", &self.k);
        w.end_object();
    }
}

impl ToJson for TrainingSummary {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("steps", &self.steps);
        w.field("sampled_states", &self.sampled_states);
        w.end_object();
    }
}

impl ToJson for PolicyTable {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("interval", &self.interval);
        w.field("states", &self.states);
        w.field("q", &self.q);
        w.end_object();
    }
}

impl ToJson for PolicyFile {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("format", &self.format);
        w.field("version", &self.version);
        w.field("database", &self.database);
        w.field("hyperparameters", &self.hyperparameters);
        w.field("training", &self.training);
        w.field("tables", &self.tables);
        w.end_object();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::synthetic_db::synthetic_db;
    use crate::policy::trainer::Trainer;
    use crate::test_support::edited_json as edited;
    use stride_test::stride_test;

    fn trained() -> (MotionDb, String) {
        let db = synthetic_db(2, 3, 3, 6);
        let mut hp = Hyperparameters::defaults_for_k(db.k);
        hp.episodes = 50;
        let mut trainer = Trainer::new(db.clone(), hp).unwrap();
        trainer.train_all();
        (db, trainer.to_policy().to_json())
    }

    fn refused(text: &str, db: &MotionDb) -> String {
        match PolicyFile::from_json(text, db) {
            Ok(_) => panic!("accepted: {}", &text[..text.len().min(200)]),
            Err(e) => e.message().to_string(),
        }
    }

    #[stride_test]
    fn a_written_policy_reads_back_identically() {
        let (db, text) = trained();
        let policy = PolicyFile::from_json(&text, &db).unwrap();
        assert_eq!(policy.to_json(), text);
        assert!(!text.contains("-0.0"));
    }

    #[stride_test]
    fn malformed_and_truncated_documents_are_refused() {
        let (db, text) = trained();
        let m = refused(&text[..text.len() / 2], &db);
        assert!(m.contains("truncated"), "{m}");
        assert!(refused("", &db).contains("not valid JSON"));
        assert!(refused("[1, 2]", &db).contains("not valid JSON"));
        let m = refused(r#"{"format":"stride-motion-db","version":1}"#, &db);
        assert!(m.contains("expected \"stride-policy\""), "{m}");
        assert!(refused(r#"{"version":1}"#, &db).contains("no \"format\""));
        let m = refused(&edited(&text, |v| v["version"] = 2.into()), &db);
        assert!(m.contains("version is 2"), "{m}");
        let m = refused(
            &edited(&text, |v| {
                v.as_object_mut().unwrap().remove("tables").map(|_| ()).unwrap()
            }),
            &db,
        );
        assert!(m.contains("missing field `tables`"), "{m}");
        let m = refused(&edited(&text, |v| v["surprise"] = true.into()), &db);
        assert!(m.contains("unknown field `surprise`"), "{m}");
        let m = refused(
            &edited(&text, |v| v["tables"][0]["states"][0] = serde_json::json!([1.0])),
            &db,
        );
        assert_eq!(
            m,
            "policy: tables[0].states[0]: expected an array of 2 numbers, found 1 elements"
        );
        let m = refused(
            &edited(&text, |v| v["hyperparameters"]["algorithm"] = "td".into()),
            &db,
        );
        assert_eq!(
            m,
            "policy: hyperparameters.algorithm: unknown variant `td`, expected one of `sarsa`, `q`"
        );
        let m = refused(
            &edited(&text, |v| v["database"]["k"] = serde_json::Value::Null),
            &db,
        );
        assert_eq!(
            m,
            "policy: database.k: expected a non-negative integer, found null"
        );
        let m = refused(&edited(&text, |v| v["training"] = 5.into()), &db);
        assert_eq!(m, "policy: training: expected an object, found a number");
        let m = refused(
            &edited(&text, |v| v["hyperparameters"]["alpha"] = (-1.0).into()),
            &db,
        );
        assert!(m.contains("alpha"), "{m}");
        let m = refused(&edited(&text, |v| v["tables"][1]["interval"] = 7.into()), &db);
        assert!(m.contains("tables[1]: interval is 7"), "{m}");
        let m = refused(
            &edited(&text, |v| v["tables"][2]["q"].as_array_mut().unwrap().clear()),
            &db,
        );
        assert!(m.contains("tables[2]") && m.contains("rows of Q"), "{m}");
        let m = refused(
            &edited(&text, |v| v["tables"][3]["q"][0] = serde_json::json!([1.0])),
            &db,
        );
        assert!(
            m.contains("tables[3].q[0] has 1 values but interval 3 has 3 neighbours"),
            "{m}"
        );
        let m = refused(
            &edited(&text, |v| {
                v["tables"].as_array_mut().unwrap().pop().map(|_| ()).unwrap()
            }),
            &db,
        );
        assert!(m.contains("tables but says its database has"), "{m}");
        let m = refused(&text.replacen("[[", "[[1e999,", 1), &db);
        assert!(m.starts_with("policy: "), "{m}");
    }

    #[stride_test]
    fn a_policy_for_another_database_is_refused() {
        let (db, text) = trained();
        let mut other = db.clone();
        other.intervals[0].neighbors[0].cost *= 1.01;
        let m = refused(&text, &other);
        assert!(m.contains("different motion database"), "{m}");
        assert!(
            m.contains(&db_fingerprint(&db)) && m.contains(&db_fingerprint(&other)),
            "{m}"
        );
        let bigger = synthetic_db(3, 3, 3, 6);
        assert!(refused(&text, &bigger).contains("different motion database"));
    }

    #[stride_test]
    fn oversized_tables_are_refused() {
        let (db, text) = trained();
        let many = vec![[0.0, 0.0]; MAX_STATES_PER_TABLE + 1];
        let m = refused(
            &edited(&text, |v| v["tables"][0]["states"] = serde_json::json!(many)),
            &db,
        );
        assert!(m.contains("more than the 100000 allowed"), "{m}");
    }

    #[cfg(not(target_family = "wasm"))]
    #[test]
    fn oversized_documents_are_refused_before_parsing() {
        let (db, _) = trained();
        let huge = " ".repeat(MAX_POLICY_BYTES + 1);
        let m = refused(&huge, &db);
        assert!(m.contains("more than the"), "{m}");
    }
}
