//! `stride train DB.json -o POLICY.json [--seed S] [--episodes N] [--algorithm sarsa|q]`
//!
//! Trains the animation controller on a motion database and writes the policy plus its
//! learning curve (`POLICY.curve.csv`) beside it. Same database and options, same bytes.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use stride_core::motion::database::MotionDb;
use stride_core::policy::hyperparameters::{Algorithm, Hyperparameters};
use stride_core::policy::trainer::Trainer;
use stride_core::sim::closed_loop::ClosedLoopConfig;

use super::args::{read_text, Args, CliError, CliResult};

const USAGE: &str =
    "usage: stride train DB.json -o POLICY.json [--seed S] [--episodes N] [--algorithm sarsa|q]
                    [--beta B] [--delta D] [--closed-loop N [--source FILE] [--closed-loop-seed S]] [--quiet]
  --algorithm A         sarsa (default: equation (5) bootstraps from the action taken next) or q
                        (from the best action; the shipped default policy's)
  --beta B, --delta D   the weights of equation (4): similarity weight and task success
                        (defaults 1 and gamma / ((1 - gamma) K))
  --episodes N          sampled-task episodes (100000; 0 to learn in the walk only)
  --closed-loop N       then N walks over generated layouts (seeds 3000000…, the densities in
                        turn) in the real simulation: the fuzzy planner's commands, the
                        controller's look-ahead, equation (5) along the transitions played
  --skate-weight W      in the closed loop, take W per mm/frame of the foot-skate measured over
                        the interval played off each decision's reward (0)
  --source FILE|DIR     the clips DB.json was built from, repeated for a set of files or a folder
                        (default: the built-in character)";
/// Progress-bar updates over a run.
const PROGRESS_STEPS: u32 = 100;

pub fn run(args: &[String]) -> CliResult {
    let args = Args::parse(
        args,
        &[
            "-o",
            "--seed",
            "--episodes",
            "--algorithm",
            "--beta",
            "--delta",
            "--closed-loop",
            "--closed-loop-seed",
            "--skate-weight",
            "--source",
        ],
        &["--quiet", "--help"],
    )?;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    let ([db_path], Some(out)) = (args.positional.as_slice(), args.value("-o")) else {
        return Err(CliError::Usage(USAGE.into()));
    };
    // The command line is checked before any file is read.
    let defaults = Hyperparameters::defaults_for_k(1);
    let seed = args.parsed("--seed", defaults.seed)?;
    let episodes = args.parsed("--episodes", defaults.episodes)?;
    let algorithm = match args.value("--algorithm") {
        Some(name) => Algorithm::parse(name).map_err(|e| CliError::Usage(e.to_string()))?,
        None => defaults.algorithm,
    };
    let beta: Option<f64> = args
        .value("--beta")
        .map(|_| args.parsed("--beta", 0.0))
        .transpose()?;
    let delta: Option<f64> = args
        .value("--delta")
        .map(|_| args.parsed("--delta", 0.0))
        .transpose()?;
    for (flag, value) in [("--beta", beta), ("--delta", delta)] {
        if value.is_some_and(|v| !v.is_finite() || v < 0.0) {
            return Err(CliError::Usage(format!("{flag} must be a number at least 0")));
        }
    }
    let closed_loop: u32 = args.parsed("--closed-loop", 0)?;
    let closed_loop_seed: u64 =
        args.parsed("--closed-loop-seed", stride_core::sim::closed_loop::TRAINING_SEED)?;
    let skate_weight: f64 = args.parsed("--skate-weight", 0.0)?;
    if !(skate_weight.is_finite() && skate_weight >= 0.0) {
        return Err(CliError::Usage(
            "--skate-weight must be a number at least 0".into(),
        ));
    }
    let db = load_db(db_path)?;
    let mut hp = Hyperparameters::defaults_for_k(db.k);
    hp.beta = beta.unwrap_or(hp.beta);
    hp.delta = delta.unwrap_or(hp.delta);
    hp.seed = seed;
    hp.episodes = episodes;
    hp.algorithm = algorithm;
    let started = Instant::now();
    let mut trainer = Trainer::new(db, hp).map_err(|e| CliError::Failed(format!("{db_path}: {e}")))?;
    let show_progress = !args.has("--quiet") && std::io::stderr().is_terminal();
    let slice = (hp.episodes / PROGRESS_STEPS).max(1);
    while !trainer.is_done() {
        let progress = trainer.train_episodes(slice);
        if show_progress {
            draw_progress(progress, trainer.episodes_done(), hp.episodes);
        }
    }
    if show_progress {
        eprintln!();
    }
    let closed = if closed_loop > 0 {
        Some(walk_and_learn(
            &args,
            db_path,
            &mut trainer,
            ClosedLoopConfig {
                episodes: closed_loop,
                first_seed: closed_loop_seed,
                skate_weight,
                ..ClosedLoopConfig::default()
            },
        )?)
    } else {
        None
    };
    let seconds = started.elapsed().as_secs_f64();
    let policy = trainer.to_policy();
    write_text(Path::new(out), &policy.to_json())?;
    let curve_path = curve_path(Path::new(out));
    write_text(&curve_path, &trainer.curve_csv())?;
    let last = trainer.curve().last().copied();
    // Written with `writeln!` and errors ignored: a closed pipe (`| head`) after the files are
    // written is not a failure, and `println!` would panic on it.
    let mut out_stream = std::io::stdout().lock();
    let _ = writeln!(
        out_stream,
        "trained {} episodes ({} decisions, {}) in {seconds:.2} s: {} sampled states",
        hp.episodes,
        policy.training.steps,
        hp.algorithm.name(),
        policy.training.sampled_states
    );
    if let Some(p) = last {
        let _ = writeln!(
            out_stream,
            "last curve point: mean reward {:.4}, heading error {:.2} deg, speed error {:.3} m/s",
            p.mean_reward, p.heading_error_deg, p.speed_error_mps
        );
    }
    if let Some(c) = closed {
        let _ = writeln!(
            out_stream,
            "closed loop: {} walks from layout seed {closed_loop_seed} ({} reached the goal), {} decisions learned from",
            c.episodes, c.reached, c.decisions
        );
    }
    let _ = writeln!(
        out_stream,
        "policy -> {out}\nlearning curve -> {}",
        curve_path.display()
    );
    Ok(())
}

/// The closed-loop part of `stride train`: the character from DB.json and `--source` (the
/// built-in character's clips by default), then `episodes` walks (`sim::closed_loop`).
fn walk_and_learn(
    args: &Args,
    db_path: &str,
    trainer: &mut Trainer,
    config: ClosedLoopConfig,
) -> CliResult<stride_core::sim::closed_loop::ClosedLoopSummary> {
    use stride_core::policy::lookup::PolicyLookup;
    use stride_core::sim::character::Character;
    use stride_core::sim::closed_loop::train_closed_loop;
    let sources = args.values("--source");
    let text = read_text(db_path)?;
    let db = if sources.is_empty() {
        MotionDb::load(&text, super::defaults::CHARACTER_GLB)
    } else {
        MotionDb::load_set(&text, &super::sources::Sources::read(&sources)?.as_files())
    }
    .map_err(|e| CliError::Failed(format!("{db_path} with its clips: {e}")))?;
    let policy = PolicyLookup::new(&trainer.to_policy(), &db).map_err(|e| CliError::Failed(e.to_string()))?;
    let character =
        std::sync::Arc::new(Character::new(db, policy).map_err(|e| CliError::Failed(e.to_string()))?);
    train_closed_loop(
        &character,
        trainer,
        config,
        stride_core::sim::world::SimSettings::default(),
    )
    .map_err(|e| CliError::Failed(format!("closed-loop training: {e}")))
}

/// Reads and checks a `stride-motion-db` document.
pub fn load_db(path: &str) -> CliResult<MotionDb> {
    let text = read_text(path)?;
    let db = MotionDb::from_json(&text).map_err(|e| CliError::Failed(format!("{path}: {e}")))?;
    stride_core::policy::mdp::check_db(&db).map_err(|e| CliError::Failed(format!("{path}: {e}")))?;
    Ok(db)
}

/// `POLICY.json` -> `POLICY.curve.csv`.
pub fn curve_path(policy: &Path) -> PathBuf {
    let stem = policy
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    policy.with_file_name(format!("{stem}.curve.csv"))
}

pub fn write_text(path: &Path, text: &str) -> CliResult {
    std::fs::write(path, text).map_err(|e| CliError::Failed(format!("cannot write {}: {e}", path.display())))
}

fn draw_progress(progress: f64, done: u32, total: u32) {
    const WIDTH: usize = 40;
    let filled = ((progress * WIDTH as f64).round() as usize).min(WIDTH);
    let mut err = std::io::stderr();
    // A failed progress write must not fail training.
    let _ = write!(
        err,
        "\r[{}{}] {:3.0}% episode {done}/{total}",
        "#".repeat(filled),
        "-".repeat(WIDTH - filled),
        progress * 100.0
    );
    let _ = err.flush();
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_core::motion::synthetic_db::synthetic_db;

    fn scratch_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("stride-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn strings(args: &[&str]) -> Vec<String> {
        args.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn train_is_byte_identical_per_seed_and_eval_reads_it() {
        let dir = scratch_dir("train");
        let db = dir.join("db.json");
        std::fs::write(&db, serde_json::to_string(&synthetic_db(3, 3, 3, 1)).unwrap()).unwrap();
        let db = db.to_str().unwrap();
        let (a, b) = (dir.join("a.json"), dir.join("b.json"));
        for out in [&a, &b] {
            run(&strings(&[
                db,
                "-o",
                out.to_str().unwrap(),
                "--seed",
                "9",
                "--episodes",
                "200",
            ]))
            .unwrap();
        }
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
        let curve = std::fs::read_to_string(dir.join("a.curve.csv")).unwrap();
        assert!(curve.starts_with("episode,mean_reward,"));
        run(&strings(&[
            db,
            "-o",
            b.to_str().unwrap(),
            "--seed",
            "10",
            "--episodes",
            "200",
        ]))
        .unwrap();
        assert_ne!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
        super::super::eval_policy::run(&strings(&[db, a.to_str().unwrap(), "--json", "--sequences", "3"]))
            .unwrap();
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn bad_command_lines_and_files_are_errors() {
        assert!(matches!(run(&strings(&["db.json"])), Err(CliError::Usage(_))));
        let bad_algorithm = run(&strings(&["db.json", "-o", "p.json", "--algorithm", "td"]));
        assert!(matches!(bad_algorithm, Err(CliError::Usage(m)) if m.contains("unknown algorithm")));
        assert!(matches!(
            run(&strings(&["db.json", "-o", "p.json", "--episodes", "x"])),
            Err(CliError::Usage(_))
        ));
        let missing = run(&strings(&["/nonexistent/db.json", "-o", "p.json"]));
        assert!(matches!(missing, Err(CliError::Failed(m)) if m.contains("cannot read")));
        let dir = scratch_dir("bad");
        let db = dir.join("db.json");
        std::fs::write(&db, "{\"format\":\"stride-motion-db\"").unwrap();
        let truncated = run(&strings(&[db.to_str().unwrap(), "-o", "p.json"]));
        assert!(matches!(truncated, Err(CliError::Failed(m)) if m.contains("motion database")));
        std::fs::write(&db, serde_json::to_string(&synthetic_db(2, 2, 2, 1)).unwrap()).unwrap();
        let policy = dir.join("p.json");
        std::fs::write(
            &policy,
            "{\"format\":\"stride-policy\",\"version\":1,\"tables\":[",
        )
        .unwrap();
        let eval =
            super::super::eval_policy::run(&strings(&[db.to_str().unwrap(), policy.to_str().unwrap()]));
        assert!(matches!(eval, Err(CliError::Failed(m)) if m.contains("truncated")));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn the_curve_sits_beside_the_policy() {
        assert_eq!(curve_path(Path::new("out/p.json")), Path::new("out/p.curve.csv"));
        assert_eq!(curve_path(Path::new("p")), Path::new("p.curve.csv"));
    }
}
