//! `stride motion build|inspect|bench-knn`: the motion database from glTF/GLB or BVH files.

use std::path::Path;
use std::time::Instant;

use stride_core::io::import::import;
use stride_core::motion::build::BuildOptions;
use stride_core::motion::database::{MotionDb, DEFAULT_K};
use stride_core::motion::knn::{neighbors, Search};
use stride_core::motion::knn_bench::bench_features;
use stride_core::motion::manifest::Manifest;
use stride_core::motion::similarity::DEFAULT_SAMPLES;
use stride_core::motion::source::{SourceKind, DEFAULT_FPS};

use super::args::{read_text, Args, CliError, CliResult};
use super::sources::Sources;

const USAGE: &str = "\
usage:
    stride motion build INPUT.glb|.gltf|.bvh|DIR ... [--manifest M.json] [--k 6] [--samples 8] [--all-neighbors] [--no-synthesis] -o DB.json
    stride motion inspect INPUT.glb|.gltf|.bvh|DIR ... [--manifest M.json] [--k 6] [--samples 8] [--all-neighbors] [--no-synthesis] [--measures]
        (--all-neighbors: the paper's plain K nearest; by default at most one neighbour per clip;
         --no-synthesis: no turning variants of straight cycles for the turn rates the set lacks;
         --measures: what each clip's class was measured from;
         several inputs, or a folder of them, make one database of one skeleton)
    stride motion inspect DB.json --source INPUT.glb|DIR [--source ...]
    stride motion bench-knn INPUT.glb|.gltf|.bvh [--intervals 5000] [--samples 8] [--k 6] [--threads 2] [--repeat 3] [--check]";

pub fn run(args: &[String]) -> CliResult {
    let Some((sub, rest)) = args.split_first() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    match sub.as_str() {
        "build" => build(rest),
        "inspect" => inspect(rest),
        "bench-knn" => bench(rest),
        "--help" | "-h" | "help" => {
            crate::out!("{USAGE}");
            Ok(())
        }
        other => Err(CliError::Usage(format!(
            "unknown motion subcommand '{other}'\n{USAGE}"
        ))),
    }
}

fn read_bytes(path: &str) -> CliResult<Vec<u8>> {
    std::fs::read(path).map_err(|e| CliError::Failed(format!("cannot read {path}: {e}")))
}

fn options(args: &Args) -> CliResult<BuildOptions> {
    let manifest = match args.value("--manifest") {
        Some(path) => {
            Manifest::from_json(&read_text(path)?).map_err(|e| CliError::Failed(format!("{path}: {e}")))?
        }
        None => Manifest::default(),
    };
    Ok(BuildOptions {
        k: args.parsed("--k", DEFAULT_K)?,
        samples: args.parsed("--samples", DEFAULT_SAMPLES)?,
        manifest,
        one_neighbor_per_clip: !args.has("--all-neighbors"),
        synthesize_turns: !args.has("--no-synthesis"),
        ..BuildOptions::default()
    })
}

fn build_db(inputs: &Sources, args: &Args) -> CliResult<(MotionDb, stride_core::motion::build::BuildReport)> {
    Ok(MotionDb::build_from_files(&inputs.as_files(), &options(args)?)?)
}

fn build(args: &[String]) -> CliResult {
    let args = Args::parse(
        args,
        &["--manifest", "--k", "--samples", "-o"],
        &["--all-neighbors", "--no-synthesis"],
    )?;
    let (false, Some(out)) = (args.positional.is_empty(), args.value("-o")) else {
        return Err(CliError::Usage(USAGE.into()));
    };
    let inputs = Sources::read(&args.positional.iter().map(String::as_str).collect::<Vec<_>>())?;
    let (db, report) = build_db(&inputs, &args)?;
    std::fs::write(out, db.to_json() + "\n")
        .map_err(|e| CliError::Failed(format!("cannot write {out}: {e}")))?;
    let used = report.clips.iter().filter(|c| c.intervals > 0).count();
    crate::out!(
        "{out}: {} intervals from {used} of {} clips, k = {}",
        db.intervals.len(),
        report.clips.len(),
        db.k
    );
    // What was left out, by measured class (`stride motion inspect` says why, clip by clip).
    let mut left: std::collections::BTreeMap<String, usize> = std::collections::BTreeMap::new();
    for c in report.clips.iter().filter(|c| c.reason.is_some()) {
        let key = match &c.classification {
            Some(k) if k.class.is_locomotion() => format!("{} {}", k.measures.travel.name(), k.class.name()),
            Some(k) => k.class.name().to_string(),
            None => "skipped or a single pose".to_string(),
        };
        *left.entry(key).or_default() += 1;
    }
    let off: usize = report.clips.iter().map(|c| c.off_direction).sum();
    if !left.is_empty() || off > 0 {
        let mut parts: Vec<String> = left.iter().map(|(k, n)| format!("{n} {k}")).collect();
        if off > 0 {
            parts.push(format!("{off} step(s) of kept clips travelling another way"));
        }
        crate::out!("left out: {}", parts.join(", "));
    }
    Ok(())
}

fn inspect(args: &[String]) -> CliResult {
    let args = Args::parse(
        args,
        &["--manifest", "--k", "--samples", "--source"],
        &["--all-neighbors", "--no-synthesis", "--measures"],
    )?;
    let positional: Vec<&str> = args.positional.iter().map(String::as_str).collect();
    let (db, report, names) = if let [input] = positional.as_slice() {
        if input.to_ascii_lowercase().ends_with(".json") {
            let sources = args.values("--source");
            if sources.is_empty() {
                return Err(CliError::Usage(
                    "inspecting a database needs --source FILE (its glTF/BVH file, repeated for a set, or their folder)"
                        .into(),
                ));
            }
            let mut db = MotionDb::from_json(&read_text(input)?)
                .map_err(|e| CliError::Failed(format!("{input}: {e}")))?;
            let files = Sources::read(&sources)?;
            db.attach_sources(&files.as_files())?;
            // The file's clips by index, for what the synthesized clips were made from.
            let options = BuildOptions {
                manifest: db.manifest.clone(),
                ..BuildOptions::default()
            };
            let names = MotionDb::survey_files(&files.as_files(), &options)
                .map(|r| r.clips.iter().map(|c| c.name.clone()).collect())
                .unwrap_or_default();
            (db, None, names)
        } else {
            with_names(built_or_surveyed(&positional, &args)?)
        }
    } else if positional.is_empty() {
        return Err(CliError::Usage(USAGE.into()));
    } else {
        with_names(built_or_surveyed(&positional, &args)?)
    };
    print!(
        "{}",
        summary(&db, report.as_ref(), &names, args.has("--measures"))?
    );
    Ok(())
}

/// The database of `inputs`, or, when no clip gives intervals (no locomotion at all), what
/// every clip is, then the build's error.
fn built_or_surveyed(
    inputs: &[&str],
    args: &Args,
) -> CliResult<(MotionDb, Option<stride_core::motion::build::BuildReport>)> {
    let sources = Sources::read(inputs)?;
    match build_db(&sources, args) {
        Ok((db, report)) => Ok((db, Some(report))),
        Err(e) => {
            if let Ok(r) = MotionDb::survey_files(&sources.as_files(), &options(args)?) {
                print!("{}", clip_table(&r, args.has("--measures")));
            }
            Err(e)
        }
    }
}

/// A build's database and report with the file's clip names in file order (the report lists
/// them first).
fn with_names(
    (db, report): (MotionDb, Option<stride_core::motion::build::BuildReport>),
) -> (
    MotionDb,
    Option<stride_core::motion::build::BuildReport>,
    Vec<String>,
) {
    let names = report
        .as_ref()
        .map(|r| r.clips.iter().map(|c| c.name.clone()).collect())
        .unwrap_or_default();
    (db, report, names)
}

/// `file_clips`: the file's clip names by index (what synthesized clips were made from).
fn summary(
    db: &MotionDb,
    report: Option<&stride_core::motion::build::BuildReport>,
    file_clips: &[String],
    measures: bool,
) -> CliResult<String> {
    use std::fmt::Write;
    let mut s = String::new();
    let names: Vec<&str> = db.skeleton.joints.iter().map(|j| j.name.as_str()).collect();
    let _ = writeln!(
        s,
        "source: {} ({:?}, resampled at {} fps)",
        db.source.file_names().join(", "),
        db.source.kind,
        db.source.fps
    );
    let _ = writeln!(s, "skeleton: {} joints: {}", names.len(), names.join(", "));
    if let Some(r) = report {
        for n in &r.notes {
            let _ = writeln!(s, "note: {n}");
        }
        s.push_str(&clip_table(r, measures));
    }
    let skate = db.skate_report()?;
    let _ = writeln!(s, "clips used: {}", db.clip_info.len());
    for (c, info) in db.clip_info.iter().enumerate() {
        let st = skate.clips[c];
        let _ = writeln!(
            s,
            "  [{c}] {:<24} {:.2} s{} root motion: {:?}; foot-skate {:.2} mm/frame mean, {:.2} max over {} planted frames",
            info.name,
            info.duration,
            if info.looping { " loop" } else { "" },
            info.root_motion,
            st.mean_mm,
            st.max_mm,
            st.count
        );
        if let Some(synth) = info.synthesized {
            // The source is a file clip: the report lists them first, in file order (an idle
            // turned on the spot is not in the database).
            let name_of = |i: usize| match file_clips.get(i) {
                Some(c) => c.clone(),
                None => (db.clip_info.iter())
                    .find(|c| c.synthesized.is_none() && c.source_index == i)
                    .map_or(format!("the file's clip {i}"), |c| c.name.clone()),
            };
            let idle = synth
                .idle_index
                .map_or(String::new(), |i| format!(" and {}", name_of(i)));
            let _ = writeln!(
                s,
                "        synthesized ({}) from {}{idle}: {}",
                synth.kind.name(),
                name_of(info.source_index),
                synth.describe()
            );
        }
    }
    let _ = writeln!(
        s,
        "{}",
        abilities_line(&stride_core::motion::abilities::Abilities::measure(db))
    );
    let _ = writeln!(
        s,
        "intervals: {} (k = {}, samples = {}, crossfade {} s)",
        db.intervals.len(),
        db.k,
        db.samples,
        db.transition_time
    );
    for it in &db.intervals {
        let nb: Vec<String> = it
            .neighbors
            .iter()
            .map(|n| format!("{}:{:.2}", n.id, n.cost))
            .collect();
        let _ = writeln!(
            s,
            "  #{:<4} {:<22} {:6.3}-{:6.3} s {:<15} {:5.2} m/s {:<8} {:7.1} deg/s  -> {}",
            it.id,
            db.clip_info[it.clip].name,
            it.start,
            it.end,
            format!("{:?}", it.contact),
            it.speed,
            it.travel.name(),
            it.turn_rate,
            nb.join(" ")
        );
    }
    let t = skate.transitions;
    let _ = writeln!(
        s,
        "transition foot-skate (end of A -> start of neighbour B): {:.2} mm/frame mean, {:.2} max over {} transitions with a shared planted foot",
        t.mean_mm, t.max_mm, t.count
    );
    let p = skate.phase_matched;
    let _ = writeln!(
        s,
        "transition foot-skate (end of A -> B's successor in its clip): {:.2} mm/frame mean, {:.2} max over {}",
        p.mean_mm, p.max_mm, p.count
    );
    Ok(s)
}

/// Every clip of the file with its class, measures and what the build made of it.
fn clip_table(r: &stride_core::motion::build::BuildReport, measures: bool) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "clips in file: {}", r.clips.len());
    for c in &r.clips {
        let class = c
            .classification
            .as_ref()
            .map_or_else(|| "-".to_string(), |k| k.summary());
        let fate = match &c.reason {
            Some(reason) => format!("left out: {reason}"),
            None if c.off_direction > 0 => format!(
                "{} intervals ({} step(s) travelling another way left out)",
                c.intervals, c.off_direction
            ),
            None => format!("{} intervals", c.intervals),
        };
        let _ = writeln!(s, "  {:<28} {class:<52} {fate}", c.name);
        if measures {
            if let Some(k) = &c.classification {
                let m = &k.measures;
                let _ = writeln!(
                    s,
                    "  {:<28} over {:.2} s: forward {:+.2} left {:+.2} m/s, head {:+.0} deg from the hips; hips drop {:+.2}, head over hips >= {} leg lengths (leg {:.3} m); {} stance changes; {:.2} s in the air; {}",
                    "",
                    m.duration,
                    m.forward_mps,
                    m.left_mps,
                    m.look_offset_deg,
                    m.hips_drop / m.leg_length,
                    m.head_over_hips.map_or_else(|| "-".to_string(), |h| format!("{h:+.2}")),
                    m.leg_length,
                    m.steps,
                    m.flight_s,
                    m.unmatched_travel.map_or_else(
                        || "no foot planted while the root moves".to_string(),
                        |u| format!("the planted foot slides {:.0}% of the travel", 100.0 * u)
                    )
                );
            }
        }
    }
    s
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench(args: &[String]) -> CliResult {
    let args = Args::parse(
        args,
        &["--intervals", "--samples", "--k", "--threads", "--repeat"],
        &["--check"],
    )?;
    let [input] = args.positional.as_slice() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    let count: usize = args.parsed("--intervals", 5000)?;
    let samples: usize = args.parsed("--samples", DEFAULT_SAMPLES)?;
    let k: usize = args.parsed("--k", DEFAULT_K)?;
    let threads: usize = args.parsed("--threads", 2)?;
    let repeat: usize = args.parsed("--repeat", 3)?;
    if !(2..=1_000_000).contains(&count)
        || !(2..=64).contains(&samples)
        || !(1..=64).contains(&k)
        || repeat == 0
    {
        return Err(CliError::Usage(
            "--intervals 2.., --samples 2..64, --k 1..64, --repeat 1..".into(),
        ));
    }
    let kind = SourceKind::from_path(input)?;
    let imported = import(&read_bytes(input)?, kind, Path::new(input).parent(), DEFAULT_FPS)?;
    let t0 = Instant::now();
    let (features, weights) = bench_features(&imported, count, samples)?;
    crate::out!(
        "{input}: {count} intervals x {samples} samples x {} joints (features in {:.2} s)",
        features.joints,
        t0.elapsed().as_secs_f64()
    );
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..repeat {
        let t = Instant::now();
        let (rows, stats) = neighbors(&features, &weights, k, Search::Pruned { threads }, None);
        times.push(t.elapsed().as_secs_f64());
        last = Some((rows, stats));
    }
    let (rows, stats) = last.ok_or_else(|| CliError::Failed("no run".into()))?;
    crate::out!(
        "pruned, {threads} threads: median {:.3} s over {repeat} runs; {} of {} pairs evaluated ({:.2}%)",
        median(&mut times),
        stats.evaluations,
        stats.pairs,
        100.0 * stats.evaluations as f64 / stats.pairs.max(1) as f64
    );
    if args.has("--check") {
        let t = Instant::now();
        let (brute, _) = neighbors(&features, &weights, k, Search::BruteForce, None);
        let bt = t.elapsed().as_secs_f64();
        let same = brute == rows;
        crate::out!("brute force, 1 thread: {bt:.3} s; identical lists: {same}");
        if !same {
            return Err(CliError::Failed(
                "pruned and brute-force neighbours differ".into(),
            ));
        }
    }
    Ok(())
}

/// What the character can do, as its intervals measure it (`motion::abilities`).
fn abilities_line(a: &stride_core::motion::abilities::Abilities) -> String {
    let stop = a
        .stopping_distance_m
        .map_or("cannot stop within 4 intervals".to_string(), |d| {
            format!("stops within {d:.2} m")
        });
    format!(
        "abilities: walks {:.2}-{:.2} m/s (typically {:.2}), turns up to {:.0} deg/s while walking (radius {:.2} m at its slowest){}, decides every {:.2} s (median), {stop}",
        a.slowest_walk_mps,
        a.top_speed_mps,
        a.typical_walk_mps,
        a.max_turn_rate_deg_s,
        a.turn_radius_m(),
        if a.turns_on_the_spot { ", turns on the spot" } else { "" },
        a.decision_interval_s,
    )
}
