//! The shipped default policy (`public/policies/default-policy.json`) must be what
//! `stride train public/motion/default-db.json` produces today (docs/policy.md says how to
//! regenerate it). Native only: it reads files.

#[cfg(all(test, not(target_family = "wasm")))]
mod tests {
    use std::path::Path;

    use crate::motion::database::MotionDb;
    use crate::policy::evaluation::{EvalConfig, EvalReport};
    use crate::policy::hyperparameters::Hyperparameters;
    use crate::policy::lookup::PolicyLookup;
    use crate::policy::policy_file::PolicyFile;
    use crate::policy::trainer::Trainer;

    const REGENERATE: &str = "regenerate it with `stride train public/motion/default-db.json -o public/policies/default-policy.json` (docs/policy.md)";

    #[test]
    fn default_policy_is_current_and_beats_the_baselines() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let Ok(db_text) = std::fs::read_to_string(root.join("public/motion/default-db.json")) else {
            eprintln!("skipping: public/motion/default-db.json does not exist yet");
            return;
        };
        let db: MotionDb = serde_json::from_str(&db_text).expect("the default database parses");
        let policy_text = std::fs::read_to_string(root.join("public/policies/default-policy.json"))
            .unwrap_or_else(|e| panic!("public/policies/default-policy.json: {e}; {REGENERATE}"));
        let policy = PolicyFile::from_json(&policy_text, &db).unwrap_or_else(|e| panic!("{e}; {REGENERATE}"));
        let defaults = Hyperparameters::defaults_for_k(db.k);
        assert_eq!(
            policy.hyperparameters, defaults,
            "the default policy was not trained with the defaults; {REGENERATE}"
        );
        let mut trainer = Trainer::new(db.clone(), defaults).unwrap();
        trainer.train_all();
        assert!(
            trainer.to_policy().to_json() == policy_text,
            "the default policy is stale; {REGENERATE}"
        );
        let lookup = PolicyLookup::new(&policy, &db).unwrap();
        let report = EvalReport::run(&db, &lookup, EvalConfig::default()).unwrap();
        for (name, m) in &report.rows()[1..] {
            assert!(
                report.policy.score < m.score,
                "policy {:?} does not beat {name} {m:?}",
                report.policy
            );
        }
    }
}
