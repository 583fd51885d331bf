//! `stride sim SCENE.json [--json]`

use stride_core::sim::scene::Scene;
use stride_core::sim::world::World;

use super::args::{read_text, Args, CliError, CliResult};

/// Simulated seconds before giving up, unless `--time-limit` says otherwise.
const DEFAULT_TIME_LIMIT_S: f64 = 120.0;
const DT: f64 = 1.0 / 60.0;

pub fn run(args: &[String]) -> CliResult {
    let args = Args::parse(args, &["--time-limit"], &["--json"])?;
    let time_limit: f64 = args.parsed("--time-limit", DEFAULT_TIME_LIMIT_S)?;
    let [path] = args.positional.as_slice() else {
        return Err(CliError::Usage(
            "usage: stride sim SCENE.json [--json] [--time-limit SECONDS]".into(),
        ));
    };
    let scene = Scene::from_json(&read_text(path)?).map_err(|e| CliError::Failed(format!("{path}: {e}")))?;
    let mut world = World::new(scene);
    while !world.reached() && world.time() < time_limit {
        world.step(DT);
    }
    let outcome = if world.reached() { "reached" } else { "timeout" };
    if args.has("--json") {
        let out =
            serde_json::json!({ "outcome": outcome, "time_s": world.time(), "position": world.position() });
        println!("{out}");
    } else {
        println!("{outcome} in {:.2} s at {:?}", world.time(), world.position());
    }
    Ok(())
}
