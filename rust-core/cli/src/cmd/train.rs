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

use super::args::{read_text, Args, CliError, CliResult};

const USAGE: &str =
    "usage: stride train DB.json -o POLICY.json [--seed S] [--episodes N] [--algorithm sarsa|q] [--quiet]";
/// Progress-bar updates over a run.
const PROGRESS_STEPS: u32 = 100;

pub fn run(args: &[String]) -> CliResult {
    let args = Args::parse(
        args,
        &["-o", "--seed", "--episodes", "--algorithm"],
        &["--quiet", "--help"],
    )?;
    if args.has("--help") {
        println!("{USAGE}");
        return Ok(());
    }
    let ([db_path], Some(out)) = (args.positional.as_slice(), args.value("-o")) else {
        return Err(CliError::Usage(USAGE.into()));
    };
    let db = load_db(db_path)?;
    let mut hp = Hyperparameters::defaults_for_k(db.k);
    hp.seed = args.parsed("--seed", hp.seed)?;
    hp.episodes = args.parsed("--episodes", hp.episodes)?;
    if let Some(name) = args.value("--algorithm") {
        hp.algorithm = Algorithm::parse(name).map_err(|e| CliError::Usage(e.to_string()))?;
    }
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
    let seconds = started.elapsed().as_secs_f64();
    let policy = trainer.to_policy();
    write_text(Path::new(out), &policy.to_json())?;
    let curve_path = curve_path(Path::new(out));
    write_text(&curve_path, &trainer.curve_csv())?;
    let last = trainer.curve().last().copied();
    println!(
        "trained {} episodes ({} decisions, {}) in {seconds:.2} s: {} sampled states",
        hp.episodes,
        policy.training.steps,
        hp.algorithm.name(),
        policy.training.sampled_states
    );
    if let Some(p) = last {
        println!(
            "last curve point: mean reward {:.4}, heading error {:.2} deg, speed error {:.3} m/s",
            p.mean_reward, p.heading_error_deg, p.speed_error_mps
        );
    }
    println!("policy -> {out}\nlearning curve -> {}", curve_path.display());
    Ok(())
}

/// Reads and checks a `stride-motion-db` document.
pub fn load_db(path: &str) -> CliResult<MotionDb> {
    let text = read_text(path)?;
    let db: MotionDb = serde_json::from_str(&text)
        .map_err(|e| CliError::Failed(format!("{path}: not a motion database: {e}")))?;
    if db.format != stride_core::motion::database::MOTION_DB_FORMAT {
        return Err(CliError::Failed(format!(
            "{path}: format is '{}', expected '{}'",
            db.format,
            stride_core::motion::database::MOTION_DB_FORMAT
        )));
    }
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
