//! The shipped default policy (`public/policies/default-policy.json`) must be what
//! `stride train public/motion/default-db.json --algorithm q` produces today (docs/policy.md
//! says how to regenerate it): the defaults but for the algorithm (SARSA is the default since
//! issue #16; the shipped policy, which every published walk figure was measured with, stays
//! Q-learning until a policy is shown better on the development range). Native only: it reads
//! files.

#[cfg(all(test, not(target_family = "wasm")))]
mod tests {
    use std::path::Path;

    use crate::motion::database::MotionDb;
    use crate::policy::evaluation::{EvalConfig, EvalReport};
    use crate::policy::hyperparameters::{Algorithm, Hyperparameters};
    use crate::policy::lookup::PolicyLookup;
    use crate::policy::policy_file::PolicyFile;
    use crate::policy::trainer::Trainer;

    const REGENERATE: &str = "regenerate it with `stride train public/motion/default-db.json --algorithm q -o public/policies/default-policy.json` (docs/policy.md)";

    #[test]
    fn default_policy_is_current_and_beats_the_baselines() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let Ok(db_text) = std::fs::read_to_string(root.join("public/motion/default-db.json")) else {
            eprintln!("skipping: public/motion/default-db.json does not exist yet");
            return;
        };
        let db = MotionDb::from_json(&db_text).expect("the default database parses");
        let policy_text = std::fs::read_to_string(root.join("public/policies/default-policy.json"))
            .unwrap_or_else(|e| panic!("public/policies/default-policy.json: {e}; {REGENERATE}"));
        let policy = PolicyFile::from_json(&policy_text, &db).unwrap_or_else(|e| panic!("{e}; {REGENERATE}"));
        let defaults = Hyperparameters {
            algorithm: Algorithm::Q,
            ..Hyperparameters::defaults_for_k(db.k)
        };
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
        assert_beats_the_baselines(&db, &policy);
    }

    #[test]
    fn a_policy_trained_on_kaykit_beats_the_baselines() {
        let Some(shared) = crate::test_support::shared_dir() else {
            return;
        };
        let path = shared.join("motion-data/kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb");
        let bytes = std::fs::read(&path).unwrap();
        let (db, _) = MotionDb::build_from_bytes(
            &bytes,
            &path.to_string_lossy(),
            None,
            &crate::motion::build::BuildOptions::default(),
        )
        .unwrap();
        let mut trainer = Trainer::new(db.clone(), Hyperparameters::defaults_for_k(db.k)).unwrap();
        trainer.train_all();
        assert_beats_the_baselines(&db, &trainer.to_policy());
    }

    /// The policy's evaluation score is lower (better) than every baseline controller's.
    fn assert_beats_the_baselines(db: &MotionDb, policy: &PolicyFile) {
        let lookup = PolicyLookup::new(policy, db).unwrap();
        let report = EvalReport::run(db, &lookup, EvalConfig::default()).unwrap();
        for (name, m) in &report.rows()[1..] {
            assert!(
                report.policy.score < m.score,
                "policy {:?} does not beat {name} {m:?}",
                report.policy
            );
        }
    }
}
