//! `stride bench sim [--agents N] [--obstacles M] [--steps S] [--seed X] [--feet on|off|both]
//! [--rounds R] [--json]`: the crowd benchmark of `stride_core::sim::crowd_bench`, the real
//! world (planner, policy, animation) with every agent walking, timed natively. With
//! `--feet both` (the default) the foot-skate measurement is run on and off side by side, round
//! after round, since the machine may be shared: the medians of the rounds are what counts.

use std::time::Instant;

use stride_core::planner::fuzzy_planner::FuzzyPlanner;
use stride_core::sim::crowd_bench::{CrowdBench, CrowdBenchConfig, CrowdBenchReport};

use super::args::{Args, CliError, CliResult};
use super::defaults::{load_character, CHARACTER_FLAGS};

const USAGE: &str = "usage: stride bench sim [--agents N] [--obstacles M] [--steps S] [--seed X] [--feet on|off|both] [--rounds R] [--warmup W] [--json] [--db DB.json --source FILE|DIR ... --policy POLICY.json]";

pub fn run(args: &[String]) -> CliResult {
    let mut value_flags = vec![
        "--agents",
        "--obstacles",
        "--steps",
        "--seed",
        "--feet",
        "--rounds",
        "--warmup",
    ];
    value_flags.extend(CHARACTER_FLAGS);
    let args = Args::parse(args, &value_flags, &["--json", "--help"])?;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    if !args.positional.is_empty() {
        return Err(CliError::Usage(USAGE.into()));
    }
    let defaults = CrowdBenchConfig::default();
    let agents: usize = args.parsed("--agents", defaults.agents)?;
    let obstacles: usize = args.parsed("--obstacles", defaults.obstacles)?;
    let steps: u64 = args.parsed("--steps", 300)?;
    let seed: u64 = args.parsed("--seed", defaults.seed)?;
    let rounds: usize = args.parsed("--rounds", 3)?;
    let warmup: u64 = args.parsed("--warmup", 60)?;
    let feet: &[bool] = match args.value("--feet").unwrap_or("both") {
        "both" => &[true, false],
        "on" => &[true],
        "off" => &[false],
        other => {
            return Err(CliError::Usage(format!(
                "--feet {other}: expected on, off or both"
            )))
        }
    };
    if agents == 0 || steps == 0 || rounds == 0 {
        return Err(CliError::Usage(format!(
            "--agents, --steps and --rounds must be positive\n{USAGE}"
        )));
    }
    let character = load_character(&args)?;
    let planner = FuzzyPlanner::default();
    let mut benches = feet
        .iter()
        .map(|&measure_feet| {
            let config = CrowdBenchConfig {
                agents,
                obstacles,
                seed,
                measure_feet,
            };
            CrowdBench::new(character.clone(), &planner, config)
        })
        .collect::<stride_core::Result<Vec<_>>>()?;
    let origin = Instant::now();
    let mut clock = || origin.elapsed().as_secs_f64();
    // Warm-up: the buffers reach their size and the first decisions are made.
    for bench in &mut benches {
        bench.run(warmup, &mut clock);
    }
    let mut reports: Vec<Vec<CrowdBenchReport>> = vec![Vec::new(); benches.len()];
    let mut cpu_ns: Vec<Vec<f64>> = vec![Vec::new(); benches.len()];
    for _ in 0..rounds {
        for ((bench, out), cpu) in benches.iter_mut().zip(reports.iter_mut()).zip(cpu_ns.iter_mut()) {
            let cpu_start = thread_cpu_ns();
            let report = bench.run(steps, &mut clock);
            // The scheduler's counter moves in ticks: too coarse for a run of a few ms.
            if let (Some(a), Some(b), true) = (cpu_start, thread_cpu_ns(), report.wall_s > 0.2) {
                cpu.push((b - a) / (report.agents as f64 * steps as f64));
            }
            out.push(report);
        }
    }
    let summaries: Vec<serde_json::Value> = reports
        .iter()
        .zip(&cpu_ns)
        .map(|(r, cpu)| {
            let mut s = summary(r);
            s["cpu_ns_per_agent_step"] = serde_json::json!((!cpu.is_empty()).then(|| median(cpu)));
            s
        })
        .collect();
    if args.has("--json") {
        crate::out!("{}", serde_json::json!({ "runs": summaries }));
    } else {
        crate::out!(
            "{agents} agents, {obstacles} obstacles ({:.0} m square), {steps} steps x {rounds} rounds after {warmup} warm-up steps:",
            benches[0].side_m()
        );
        for (r, cpu) in reports.iter().zip(&cpu_ns) {
            let ns: Vec<f64> = r.iter().map(|x| x.ns_per_agent_step).collect();
            let last = totals(r);
            crate::out!(
                "  foot-skate measurement {}: {:.0} ns per agent-step wall (median; rounds {}), {} ns CPU time; {} decisions, {} goals reached, {} stuck, {} collisions, state {:016x}",
                if r[0].measure_feet { "on " } else { "off" },
                median(&ns),
                ns.iter().map(|x| format!("{x:.0}")).collect::<Vec<_>>().join(" "),
                if cpu.is_empty() { "n/a".to_string() } else { format!("{:.0}", median(cpu)) },
                last.decisions,
                last.goals_reached,
                last.stuck,
                last.collisions,
                last.state_hash
            );
        }
    }
    Ok(())
}

/// Median, then totals of the outcome counts over the rounds.
fn summary(rounds: &[CrowdBenchReport]) -> serde_json::Value {
    let ns: Vec<f64> = rounds.iter().map(|r| r.ns_per_agent_step).collect();
    let walking: Vec<f64> = rounds.iter().map(|r| r.ns_per_walking_agent_step).collect();
    let t = totals(rounds);
    serde_json::json!({
        "measure_feet": rounds[0].measure_feet,
        "agents": rounds[0].agents,
        "obstacles": rounds[0].obstacles,
        "steps": rounds[0].steps,
        "rounds": rounds.len(),
        "side_m": rounds[0].side_m,
        "ns_per_agent_step": median(&ns),
        "ns_per_agent_step_rounds": ns,
        "ns_per_walking_agent_step": median(&walking),
        "walking_agent_steps": t.walking_agent_steps,
        "decisions": t.decisions,
        "goals_reached": t.goals_reached,
        "stuck": t.stuck,
        "collisions": t.collisions,
        "state_hash": format!("{:016x}", t.state_hash),
    })
}

fn totals(rounds: &[CrowdBenchReport]) -> CrowdBenchReport {
    let mut t = rounds[0];
    for r in &rounds[1..] {
        t.walking_agent_steps += r.walking_agent_steps;
        t.decisions += r.decisions;
        t.goals_reached += r.goals_reached;
        t.stuck += r.stuck;
        t.collisions += r.collisions;
        t.state_hash = r.state_hash;
    }
    t
}

/// Nanoseconds this thread has run on a CPU (Linux's `/proc/thread-self/schedstat`), or `None`
/// elsewhere: on a shared machine the wall time also counts the time other processes had the
/// core, the CPU time does not.
fn thread_cpu_ns() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}
