//! The pure-RL planners the page ships (`public/planners/`, one per density, made by
//! `stride train-pure-rl`: see docs/pure-rl.md) belong to the shipped motion database: when the
//! database is rebuilt they must be trained again, and this test says so. Native only (it reads
//! files).
#![cfg(not(target_family = "wasm"))]

use std::path::Path;

use stride_core::motion::database::MotionDb;
use stride_core::planner::pure_rl::PureRlPlanner;
use stride_core::sim::scene_gen::Density;

#[test]
fn every_shipped_planner_fits_the_shipped_database() {
    let public = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../public");
    let db_json = std::fs::read_to_string(public.join("motion/default-db.json"))
        .expect("public/motion/default-db.json");
    let db = MotionDb::from_json(&db_json).expect("the shipped database parses");
    for density in Density::ALL {
        let path = public.join(format!("planners/pure-rl-{}.json", density.name()));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let planner = PureRlPlanner::from_json(&text, &db).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (retrain: stride train-pure-rl public/motion/default-db.json --density {} \
                 -o public/planners/pure-rl-{}.json --seed 1 --episodes 5000)",
                path.display(),
                density.name(),
                density.name()
            )
        });
        assert_eq!(planner.density(), density);
        assert!(planner.table_entries() > 1000, "{}", planner.table_entries());
    }
}
