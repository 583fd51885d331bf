//! `stride`: the command-line face of the core. Every subcommand reports bad input as a message
//! on stderr and a non-zero exit, never a panic.

mod cmd;

use std::process::ExitCode;

const USAGE: &str = "\
stride - locomotion planning with fuzzy and reinforcement-learned planners

USAGE:
    stride <COMMAND> [ARGS]

COMMANDS:
    sim SCENE.json [--json]     walk the default character through a scene (fuzzy planner + RL policy)
    experiment [--runs N] [--seed S] -o DIR   the paper's experiments: results.json and report.md
    fuzzy eval ENGINE.fll INPUTS.csv            evaluate an FLL engine on every input row (CSV out)
    fuzzy bench ENGINE.fll INPUTS [--runs N] [--json]   mean nanoseconds per evaluation
    fuzzy inputs ENGINE.fll [--count N] [--fld] deterministic input rows for eval/bench
    scene-gen DENSITY [--seed S] [-o FILE]
                                a seeded random scene: sparse, semi-cluttered or cluttered
    train DB.json -o POLICY.json [--seed S] [--episodes N] [--algorithm sarsa|q]
                                train the animation controller (writes POLICY.curve.csv too)
    eval-policy DB.json POLICY.json [--json]
                                score a policy against the random and greedy baselines
    plot-curve CURVE.csv -o CURVE.svg
                                draw a learning curve from `stride train` as an SVG
    motion build INPUT -o DB.json    build a motion database from a .glb/.gltf/.bvh file
    motion inspect INPUT        summarize joints, clips, intervals and foot-skate
    motion bench-knn INPUT      time the K-nearest-neighbour search (--intervals 5000)
    assets [-o DIR]             write the default character DIR/character.glb (public/models)
    planner-eval [--runs N] [--seed S] [--json]
                                the fuzzy planner alone over N random scenes of each density
    bench sim [--agents N] [--obstacles M] [--steps S] [--seed X] [--feet on|off|both] [--json]
                                the crowd benchmark: ns per agent-step of the full simulation
    crowd-bench --scenario circle|crossing|bottleneck|preset-sparse|preset-semi|preset-cluttered
                --agents N [--obstacles] [--seed S] [--json] [--write-scene FILE]
                                a crowd scenario of the literature walked to its end: reached,
                                contacts between agents and with obstacles, stuck, time, ns/agent-step
    perception-bench [--agents N] [--obstacles M] [--steps S] [--json]
                                ns per agent-step of perception and of a fuzzy decision
    train-pure-rl DB.json --density D -o PLANNER.json [--episodes N] [--seed S]
                                train the pure-RL baseline on one density and evaluate it on all
    help                        print this message

Run `stride <COMMAND> --help` for a command's options.";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((command, rest)) = args.split_first() else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    let result = match command.as_str() {
        "sim" => cmd::sim::run(rest),
        "experiment" => cmd::experiment::run(rest),
        "fuzzy" => cmd::fuzzy::run(rest),
        "scene-gen" => cmd::scene_gen::run(rest),
        "train" => cmd::train::run(rest),
        "eval-policy" => cmd::eval_policy::run(rest),
        "plot-curve" => cmd::plot_curve::run(rest),
        "assets" => cmd::assets::run(rest),
        "perception-bench" => cmd::perception_bench::run(rest),
        "bench" => cmd::bench::run(rest),
        "crowd-bench" => cmd::crowd_bench::run(rest),
        "planner-eval" => cmd::planner_eval::run(rest),
        "train-pure-rl" => cmd::train_pure_rl::run(rest),
        "motion" => cmd::motion::run(rest),
        "help" | "--help" | "-h" => {
            crate::out!("{USAGE}");
            Ok(())
        }
        other => Err(cmd::CliError::Usage(format!(
            "unknown command '{other}'\n\n{USAGE}"
        ))),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(cmd::CliError::Usage(msg)) => {
            eprintln!("stride: {msg}");
            ExitCode::from(2)
        }
        Err(cmd::CliError::Failed(msg)) => {
            eprintln!("stride: {msg}");
            ExitCode::from(1)
        }
    }
}
