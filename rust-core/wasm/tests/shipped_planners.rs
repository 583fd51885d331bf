//! The pure-RL planners the page ships (`public/planners/`, one per density, made by
//! `scripts/build-planners.sh` with `stride train-pure-rl`: see docs/pure-rl.md) belong to the
//! shipped motion database: when the database is rebuilt they must be trained again, and this test
//! says so. They are generated, not kept in git: in a checkout where the script has not run yet
//! the test skips with a message, except in CI (`CI=true`), where `npm test` makes them first and
//! their absence is a failure. Native only (it reads files).
#![cfg(not(target_family = "wasm"))]

use std::path::Path;

use stride_core::motion::database::MotionDb;
use stride_core::planner::pure_rl::PureRlPlanner;
use stride_core::scene::generator::Density;

#[test]
fn every_shipped_planner_fits_the_shipped_database() {
    let public = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../public");
    let db_json = std::fs::read_to_string(public.join("motion/default-db.json"))
        .expect("public/motion/default-db.json");
    let db = MotionDb::from_json(&db_json).expect("the shipped database parses");
    let paths = Density::ALL.map(|d| public.join(format!("planners/pure-rl-{}.json", d.name())));
    let missing: Vec<String> = paths
        .iter()
        .filter(|p| !p.is_file())
        .map(|p| p.display().to_string())
        .collect();
    if missing.len() == paths.len() && std::env::var("CI").as_deref() != Ok("true") {
        eprintln!(
            "skipping: public/planners/ holds no planner yet (make them with \
             `bash scripts/build-planners.sh`)"
        );
        return;
    }
    assert!(
        missing.is_empty(),
        "missing {} (make them with `bash scripts/build-planners.sh`)",
        missing.join(", ")
    );
    for (density, path) in Density::ALL.into_iter().zip(paths) {
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let planner = PureRlPlanner::from_json(&text, &db).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (make it again for this database: bash scripts/build-planners.sh)",
                path.display()
            )
        });
        assert_eq!(planner.density(), density);
        assert!(planner.table_entries() > 1000, "{}", planner.table_entries());
    }
}
