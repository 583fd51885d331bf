mod scratch {
    use crate::policy::evaluation::*;
    use crate::policy::lookup::PolicyLookup;
    use crate::policy::hyperparameters::{Algorithm, Hyperparameters};
    use crate::policy::synthetic_db::synthetic_db;
    use crate::policy::trainer::Trainer;
    fn env(name: &str, d: f64) -> f64 {
        std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(d)
    }
    #[test]
    #[ignore]
    fn scratch_tune() {
        let db = synthetic_db(
            env("NS", 7.0) as usize,
            env("NT", 7.0) as usize,
            env("K", 6.0) as usize,
            11,
        );
        let mut hp = Hyperparameters::defaults_for_k(db.k);
        hp.episodes = env("EP", 20000.0) as u32;
        hp.state_cell_mps = env("CV", 0.5);
        hp.state_cell_deg = env("CH", 20.0);
        hp.alpha = env("ALPHA", 0.2);
        hp.gamma = env("GAMMA", 0.8);
        hp.beta = env("BETA", 1.0);
        hp.delta = env("DELTA", hp.gamma / ((1.0 - hp.gamma) * db.k as f64));
        hp.epsilon_start = env("EPS0", 0.3);
        if env("SARSA", 0.0) > 0.0 {
            hp.algorithm = Algorithm::Sarsa;
        }
        let t0 = std::time::Instant::now();
        let mut trainer = Trainer::new(db.clone(), hp).unwrap();
        trainer.train_all();
        let policy = trainer.to_policy();
        eprintln!(
            "train {:?} states {}",
            t0.elapsed(),
            policy.training.sampled_states
        );
        let lookup = PolicyLookup::new(&policy, &db).unwrap();
        let report = EvalReport::run(&db, &lookup, EvalConfig::default()).unwrap();
        for (name, m) in report.rows() {
            eprintln!(
                "{name:18} score {:.3} heading {:.2} speed {:.3} cost {:.3}",
                m.score, m.heading_error_deg, m.speed_error_mps, m.transition_cost
            );
        }
    }
}
mod scratch_write {
    #[test]
    #[ignore]
    fn write_synthetic() {
        let db = crate::policy::synthetic_db::synthetic_db(7, 7, 6, 11);
        std::fs::write(std::env::var("OUT").unwrap(), serde_json::to_string(&db).unwrap()).unwrap();
    }
}
