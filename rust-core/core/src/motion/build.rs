//! Building the motion database: clips prepared (looping, root motion, unrolling), cut into
//! intervals at foot plants, compared with equation (2) and linked to their K nearest
//! neighbours with equation (3) weights.

use super::analysis::ClipAnalysis;
use super::classify::{classify, interval_travel, Classification};
use super::classify::{ClipClass, STILL_SPEED_FACTOR};
use super::clip::Clip;
use super::database::{
    ClipInfo, MotionDb, SourceInfo, DEFAULT_K, DEFAULT_TRANSITION_TIME, MAX_K, MAX_SAMPLES, MOTION_DB_FORMAT,
    MOTION_DB_VERSION,
};
use super::humanoid::HumanoidMap;
use super::intervals::{detect_cuts, is_locomotion, segments, MIN_INTERVAL_S};
use super::knn::{neighbors, Search, SearchStats};
use super::manifest::Manifest;
pub use super::prepare::ClipOutcome;
use super::prepare::{prepare, PreparedClip};
use super::similarity::{joint_weights, CostWeights, IntervalFeatures, DEFAULT_ROOT_WEIGHT, DEFAULT_SAMPLES};
use super::skeleton::Skeleton;
use super::source::{ImportedMotion, SourceKind, DEFAULT_FPS};
use super::synthesize::{
    has_several_speeds, is_straight_cycle, mean_motion, missing_in_place_rates, missing_rates,
    missing_scales, steady_run, SynthKind, Synthesized, IN_PLACE_INTERVAL_S, STOP_HOLD_S, TURN_IN_PLACE_S,
};
use super::types::{Interval, Travel};
use crate::io::import::{file_name, import, import_set, SourceFile};

/// Options of [`MotionDb::build`].
#[derive(Debug, Clone, PartialEq)]
pub struct BuildOptions {
    pub k: usize,
    pub samples: usize,
    pub manifest: Manifest,
    pub search: Search,
    /// At most one neighbour from each clip (the nearest of it); `false` is the paper's plain
    /// K nearest. See [`super::knn`] for why the default keeps clips apart.
    pub one_neighbor_per_clip: bool,
    /// What the set lacks, synthesized (`motion/synthesize.rs`): turning and speed variants of
    /// its straight cycles and straight steps, starts, stops and turns on the spot from its
    /// idle; `stride motion build --no-synthesis` turns it off.
    pub synthesize_turns: bool,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            k: DEFAULT_K,
            samples: DEFAULT_SAMPLES,
            manifest: Manifest::default(),
            search: Search::Pruned { threads: 2 },
            one_neighbor_per_clip: true,
            synthesize_turns: true,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct BuildReport {
    pub clips: Vec<ClipOutcome>,
    pub notes: Vec<String>,
    pub search: SearchStats,
}

impl MotionDb {
    /// Builds the database: clips -> intervals -> equation (2) -> K nearest neighbours with
    /// equation (3) weights.
    pub fn build(
        imported: &ImportedMotion,
        source: SourceInfo,
        options: &BuildOptions,
    ) -> crate::Result<(MotionDb, BuildReport)> {
        if options.k == 0 || options.k > MAX_K {
            crate::bail!("k = {} must be between 1 and {MAX_K}", options.k);
        }
        if options.samples < 2 || options.samples > MAX_SAMPLES {
            crate::bail!(
                "samples = {} must be between 2 and {MAX_SAMPLES}",
                options.samples
            );
        }
        options.manifest.validate()?;
        let skeleton = &imported.skeleton;
        let map = HumanoidMap::find(skeleton)?;
        let (prepared, mut outcomes) = prepare(imported, &options.manifest, &map);

        let mut weights = joint_weights(skeleton);
        for (name, w) in &options.manifest.joint_weights {
            let j = skeleton.index_of(name).ok_or_else(|| {
                crate::Error::new(format!(
                    "manifest: joint_weights names '{name}', which is not a joint"
                ))
            })?;
            weights[j] = *w;
        }
        let cost_weights = CostWeights {
            root: options.manifest.root_weight.unwrap_or(DEFAULT_ROOT_WEIGHT),
            joints: weights.clone(),
        };

        let (mut selected, idles) = select(prepared, &mut outcomes, skeleton, &map)?;
        if options.synthesize_turns {
            selected = add_variants(selected, idles, &mut outcomes, skeleton, &map)?;
        }
        let mut intervals: Vec<Interval> = Vec::new();
        let mut features = IntervalFeatures::new(options.samples, skeleton.len());
        let mut clips = Vec::new();
        let mut infos = Vec::new();
        let mut analyses = Vec::new();
        for (p, segs) in selected {
            let clip_index = clips.len();
            for s in segs {
                features.push(&p.clip, &p.analysis, s.start, s.end);
                intervals.push(Interval {
                    id: intervals.len(),
                    clip: clip_index,
                    ..s
                });
            }
            clips.push(p.clip);
            infos.push(p.info);
            analyses.push(p.analysis);
        }
        if intervals.is_empty() {
            let reasons: Vec<String> = outcomes
                .iter()
                .map(|o| format!("{}: {}", o.name, o.reason.as_deref().unwrap_or("no intervals")))
                .collect();
            crate::bail!(
                "no locomotion found in {} clip(s) ({})",
                outcomes.len(),
                if reasons.is_empty() {
                    "the file has no animations".to_string()
                } else {
                    reasons.join("; ")
                }
            );
        }
        if intervals.len() < 2 {
            crate::bail!("only one locomotion interval found: at least two are needed to link neighbours");
        }
        // A speed variant is its source's poses played faster or slower: one group with its
        // source, or the three fill a straight step's row and leave its turns out (KayKit
        // MovementAdvanced's `Crouching` then had no turn among its six and walked straight).
        let group: Vec<usize> = (infos.iter().enumerate())
            .map(|(c, info)| match info.synthesized {
                Some(s) if s.kind == SynthKind::Speed => (infos.iter())
                    .position(|o| o.synthesized.is_none() && o.source_index == info.source_index)
                    .unwrap_or(c),
                _ => c,
            })
            .collect();
        let clip_of: Vec<usize> = intervals.iter().map(|it| group[it.clip]).collect();
        let groups = options.one_neighbor_per_clip.then_some(clip_of.as_slice());
        let (rows, stats) = neighbors(&features, &cost_weights, options.k, options.search, groups);
        for (interval, row) in intervals.iter_mut().zip(rows) {
            interval.neighbors = row;
        }
        let db = MotionDb {
            format: MOTION_DB_FORMAT.into(),
            version: MOTION_DB_VERSION,
            source,
            manifest: options.manifest.clone(),
            skeleton: skeleton.clone(),
            clips,
            clip_info: infos,
            k: options.k.min(intervals.len() - 1),
            samples: options.samples,
            transition_time: options
                .manifest
                .transition_time
                .unwrap_or(DEFAULT_TRANSITION_TIME),
            root_weight: cost_weights.root,
            joint_weights: weights,
            intervals,
            analyses,
        };
        db.validate()?;
        Ok((
            db,
            BuildReport {
                clips: outcomes,
                notes: imported.notes.clone(),
                search: stats,
            },
        ))
    }

    /// What a build would make of every clip, without linking neighbours, and without failing
    /// when no clip gives intervals: for `stride motion inspect` on a file of emotes, and for
    /// the page. The outcomes are those [`MotionDb::build`] reports.
    pub fn survey(
        bytes: &[u8],
        file: &str,
        base_dir: Option<&std::path::Path>,
        options: &BuildOptions,
    ) -> crate::Result<BuildReport> {
        let kind = SourceKind::from_path(file)?;
        let fps = options.manifest.fps.map_or(DEFAULT_FPS, |f| f as f32);
        let imported = import(bytes, kind, base_dir, fps).map_err(|e| e.context(file))?;
        MotionDb::survey_imported(&imported, &options.manifest).map_err(|e| e.context(file))
    }

    /// [`MotionDb::survey`] of clips already imported.
    pub fn survey_imported(imported: &ImportedMotion, manifest: &Manifest) -> crate::Result<BuildReport> {
        manifest.validate()?;
        let map = HumanoidMap::find(&imported.skeleton)?;
        let (prepared, mut outcomes) = prepare(imported, manifest, &map);
        select(prepared, &mut outcomes, &imported.skeleton, &map)?;
        Ok(BuildReport {
            clips: outcomes,
            notes: imported.notes.clone(),
            search: SearchStats::default(),
        })
    }

    /// Imports `bytes` and builds.
    pub fn build_from_bytes(
        bytes: &[u8],
        file: &str,
        base_dir: Option<&std::path::Path>,
        options: &BuildOptions,
    ) -> crate::Result<(MotionDb, BuildReport)> {
        let one = SourceFile {
            name: file,
            bytes,
            base_dir,
        };
        MotionDb::build_from_files(&[one], options)
    }

    /// Imports a set of files of one skeleton ([`import_set`]) and builds one database of all
    /// their clips; the database names every file, and loading it needs them all.
    pub fn build_from_files(
        files: &[SourceFile<'_>],
        options: &BuildOptions,
    ) -> crate::Result<(MotionDb, BuildReport)> {
        let Some(first) = files.first() else {
            crate::bail!("no source file given");
        };
        let kind = SourceKind::from_path(first.name)?;
        let fps = options.manifest.fps.map_or(DEFAULT_FPS, |f| f as f32);
        let names: Vec<String> = files.iter().map(|f| file_name(f.name).to_string()).collect();
        if let Some((i, dup)) = names.iter().enumerate().find(|(i, n)| names[..*i].contains(n)) {
            crate::bail!(
                "{dup}: given twice (as file {} and {} of the set)",
                names.iter().position(|n| n == dup).unwrap_or(0) + 1,
                i + 1
            );
        }
        let imported = import_set(files, fps)?;
        let place = if files.len() == 1 {
            first.name.to_string()
        } else {
            names.join(", ")
        };
        let source = SourceInfo {
            file: names[0].clone(),
            kind,
            fps,
            files: if names.len() > 1 { names } else { Vec::new() },
        };
        MotionDb::build(&imported, source, options).map_err(|e| e.context(&place))
    }

    /// [`MotionDb::survey`] of a set of files.
    pub fn survey_files(files: &[SourceFile<'_>], options: &BuildOptions) -> crate::Result<BuildReport> {
        let fps = options.manifest.fps.map_or(DEFAULT_FPS, |f| f as f32);
        let imported = import_set(files, fps)?;
        MotionDb::survey_imported(&imported, &options.manifest)
    }
}

/// The clips that give intervals, each with its interval candidates (ids and neighbours not
/// yet set), in file order: every clip classified (`motion/classify.rs`), clips whose class is
/// left out by default (or by the manifest) dropped with the reason on their outcome, then cut
/// at foot plants, keeping the steps that travel or turn the clip's way.
/// The idle clips left out (not by the manifest) come back second, for the synthesis.
#[allow(clippy::type_complexity)]
fn select(
    prepared: Vec<PreparedClip>,
    outcomes: &mut [ClipOutcome],
    skeleton: &Skeleton,
    map: &HumanoidMap,
) -> crate::Result<(Vec<(PreparedClip, Vec<Interval>)>, Vec<PreparedClip>)> {
    let mut selected = Vec::new();
    let mut idles = Vec::new();
    for p in prepared {
        let fps = p.clip.fps;
        let used_duration = p.clip.duration() as f64;
        let Some(outcome) = outcomes.iter_mut().find(|o| {
            o.name == p.info.name && o.reason.is_none() && o.intervals == 0 && o.classification.is_none()
        }) else {
            continue;
        };
        let period = p.info.looping.then_some(p.info.duration);
        let class = class_of(&p, skeleton, map, period);
        let kept = p.facts.include.unwrap_or_else(|| class.kept_by_default());
        outcome.classification = Some(class.clone());
        if !kept {
            outcome.reason = Some(left_out_because(&class, p.facts.include.is_some()));
            if class.class == ClipClass::Idle && p.facts.include.is_none() {
                idles.push(p);
            }
            continue;
        }
        let mut segs: Vec<Interval> = match &p.facts.cuts {
            Some(cuts) => {
                if let Some(bad) = cuts.iter().find(|&&t| t > used_duration + 1e-6) {
                    crate::bail!(
                        "manifest: clips.{}.cuts: {bad} s is past the clip's end ({used_duration:.3} s)",
                        p.info.name
                    );
                }
                segments(&p.analysis, fps, cuts, None)
            }
            None => {
                let cuts = detect_cuts(&p.analysis, fps, p.info.looping);
                segments(&p.analysis, fps, &cuts, period)
                    .into_iter()
                    .filter(is_locomotion)
                    .collect()
            }
        };
        // A step of a forward clip that travels another way (a shuffle back before a start)
        // would be played as forward: left out unless the manifest keeps the whole clip.
        // Directions are measured against where the character looks, as the clip's.
        let look = class.measures.look_offset_deg.to_radians();
        for s in &mut segs {
            s.travel = interval_travel(&p.analysis, fps, s.start, s.end, look);
        }
        if p.facts.include != Some(true) {
            let before = segs.len();
            segs.retain(|s| s.travel == Travel::Forward);
            outcome.off_direction = before - segs.len();
        }
        if segs.is_empty() {
            outcome.reason = Some(if outcome.off_direction > 0 {
                format!(
                    "no forward step: {} step(s) travel another way than the clip's facing",
                    outcome.off_direction
                )
            } else {
                "no locomotion: no foot plant starts a step that travels or turns".into()
            });
            continue;
        }
        outcome.intervals = segs.len();
        selected.push((p, segs));
    }
    Ok((selected, idles))
}

/// A straight part of a kept clip to make variants of: a looping cycle whole, or the steady
/// steps of a take that starts and stops (`span`, with its cuts from the span's start).
struct StraightSource {
    /// Index into the selected clips.
    clip: usize,
    span: Option<[f64; 2]>,
    cuts: Vec<f64>,
    speed: f64,
    /// The first and last step, seconds of the clip: where a start or a stop is made.
    first_step: [f64; 2],
    last_step: [f64; 2],
}

/// `selected` with what the set lacks synthesized (`motion/synthesize.rs`), each variant after
/// its source clip and the turns on the spot last, with their outcomes in the report:
/// - turns at the rates no kept interval turns at, of every straight source;
/// - when the set has fewer than several speeds, speed variants of every straight source at
///   the scales no kept straight step travels at;
/// - when no kept clip starts (stops) from standing and the set has an idle, a start (stop)
///   into (out of) the slowest straight source, from (to) the stillest idle;
/// - when no kept interval turns on the spot, the stillest idle turned at the rates lacking.
///
/// A clip the manifest cuts or includes by hand is not a source.
fn add_variants(
    selected: Vec<(PreparedClip, Vec<Interval>)>,
    idles: Vec<PreparedClip>,
    outcomes: &mut Vec<ClipOutcome>,
    skeleton: &Skeleton,
    map: &HumanoidMap,
) -> crate::Result<Vec<(PreparedClip, Vec<Interval>)>> {
    let kept: Vec<&Interval> = selected.iter().flat_map(|(_, segs)| segs.iter()).collect();
    let leg = f64::from(map.leg_length(skeleton));
    let still = STILL_SPEED_FACTOR * leg;
    // Only a walking turn covers a rate: CMU 131's standing shuffles turn 15-23 deg/s at
    // 0.05-0.11 m/s and gave its walk no turns.
    let walking: Vec<f64> = (kept.iter())
        .filter(|s| s.speed >= WALKING_FACTOR * leg)
        .map(|s| s.turn_rate)
        .collect();
    let rates = missing_rates(&walking);
    let in_place = missing_in_place_rates(
        &kept.iter().map(|s| (s.speed, s.turn_rate)).collect::<Vec<_>>(),
        still,
    );

    let mut sources = Vec::new();
    for (c, (p, segs)) in selected.iter().enumerate() {
        if p.facts.cuts.is_some() || p.facts.include.is_some() || segs.is_empty() {
            continue;
        }
        if p.clip.looping {
            let Some((speed, turn)) = mean_motion(segs) else {
                continue;
            };
            if is_straight_cycle(&p.clip, speed, turn) {
                let first = [segs[0].start, segs[0].end];
                sources.push(StraightSource {
                    clip: c,
                    span: None,
                    cuts: Vec::new(),
                    speed,
                    first_step: first,
                    last_step: first,
                });
            }
        } else if let Some((a, b)) = steady_run(segs) {
            let run = &segs[a..=b];
            let t0 = run[0].start;
            let mut cuts: Vec<f64> = run.iter().map(|s| s.start - t0).collect();
            cuts.push(run[run.len() - 1].end - t0);
            let speed = run.iter().map(|s| s.speed).sum::<f64>() / run.len() as f64;
            sources.push(StraightSource {
                clip: c,
                span: Some([t0, run[run.len() - 1].end]),
                cuts,
                speed,
                first_step: [run[0].start, run[0].end],
                last_step: [run[run.len() - 1].start, run[run.len() - 1].end],
            });
        }
    }
    let straight_speeds: Vec<f64> = (kept.iter())
        .filter(|s| s.travel.is_forward() && s.turn_rate.abs() < super::synthesize::STRAIGHT_DEG)
        .map(|s| s.speed)
        .collect();
    let source_speeds: Vec<f64> = sources.iter().map(|s| s.speed).collect();
    let make_speeds = !has_several_speeds(&source_speeds);
    let idle = stillest(&idles);
    let (starts, stops) = (
        !selected.iter().any(|(p, _)| at_rest(p, true)),
        !selected.iter().any(|(p, _)| at_rest(p, false)),
    );

    // One start and one stop, into and out of the slowest straight walk: one of each for
    // every walk and run filled each other's neighbour rows (they all begin or end standing),
    // and Quaternius' walk went from stop to stop and never turned.
    let slowest = (0..sources.len()).min_by(|&a, &b| sources[a].speed.total_cmp(&sources[b].speed));
    let mut variants: Vec<Vec<(PreparedClip, Vec<Interval>)>> =
        (0..selected.len()).map(|_| Vec::new()).collect();
    for (i, src) in sources.iter().enumerate() {
        let p = &selected[src.clip].0;
        let mut recipes: Vec<Synthesized> = rates.iter().map(|&r| Synthesized::turn(r, src.span)).collect();
        if make_speeds {
            for scale in missing_scales(src.speed, &straight_speeds) {
                recipes.push(Synthesized::speed(scale, src.span));
            }
        }
        if let (Some(idle), true) = (idle, Some(i) == slowest) {
            if starts {
                recipes.push(Synthesized::start_or_stop(
                    SynthKind::Start,
                    src.first_step,
                    idle.info.source_index,
                ));
            }
            if stops {
                recipes.push(Synthesized::start_or_stop(
                    SynthKind::Stop,
                    src.last_step,
                    idle.info.source_index,
                ));
            }
        }
        for recipe in recipes {
            let clip = recipe.make(&p.clip, idle.map(|i| &i.clip), skeleton, map)?;
            let analysis = synthesized_analysis(&recipe, &clip, p, idle, skeleton, map)?;
            if let Some(v) = variant(p, clip, analysis, recipe, &src.cuts) {
                variants[src.clip].push(v);
            }
        }
    }
    let mut last = Vec::new();
    if let Some(idle) = idle {
        let span = [0.0, f64::from(idle.clip.duration()).min(TURN_IN_PLACE_S)];
        for &rate in &in_place {
            let recipe = Synthesized::turn_in_place(rate, span);
            let clip = recipe.make(&idle.clip, None, skeleton, map)?;
            let analysis = synthesized_analysis(&recipe, &clip, idle, None, skeleton, map)?;
            if let Some(v) = variant(idle, clip, analysis, recipe, &[]) {
                last.push(v);
            }
        }
    }
    let mut out = Vec::with_capacity(selected.len());
    for ((p, segs), vs) in selected.into_iter().zip(variants) {
        out.push((p, segs));
        out.extend(vs);
    }
    out.extend(last);
    for (p, segs) in &out {
        if p.info.synthesized.is_some() {
            outcomes.push(ClipOutcome {
                name: p.info.name.clone(),
                intervals: segs.len(),
                reason: None,
                classification: None,
                off_direction: 0,
            });
        }
    }
    Ok(out)
}

/// A synthesized clip made ready: analysed and cut into intervals, or `None` when none of
/// them is locomotion.
/// - a looping cycle's turn or speed variant: cut at its foot plants, as a looping clip;
/// - the straight steps of a take: at `cuts` (scaled with a speed variant's playback);
/// - a turn on the spot: into equal intervals of about [`IN_PLACE_INTERVAL_S`];
/// - a start: one interval; a stop: its step, then the standing it ends with.
fn variant(
    source: &PreparedClip,
    clip: Clip,
    analysis: ClipAnalysis,
    recipe: Synthesized,
    cuts: &[f64],
) -> Option<(PreparedClip, Vec<Interval>)> {
    let fps = clip.fps;
    let len = f64::from(clip.duration());
    let whole_loop = recipe.span.is_none() && clip.looping;
    let duration = if whole_loop {
        source.info.duration / recipe.speed_scale
    } else {
        len
    };
    let segs: Vec<Interval> = match recipe.kind {
        SynthKind::Turn | SynthKind::Speed if whole_loop => {
            let cuts = detect_cuts(&analysis, fps, true);
            segments(&analysis, fps, &cuts, Some(duration))
        }
        SynthKind::Turn | SynthKind::Speed => {
            let cuts: Vec<f64> = cuts.iter().map(|t| (t / recipe.speed_scale).min(len)).collect();
            segments(&analysis, fps, &cuts, None)
        }
        SynthKind::TurnInPlace => {
            let n = ((len / IN_PLACE_INTERVAL_S).round() as usize).max(1);
            let cuts: Vec<f64> = (0..=n).map(|i| len * i as f64 / n as f64).collect();
            segments(&analysis, fps, &cuts, None)
        }
        SynthKind::Start => segments(&analysis, fps, &[0.0, len], None),
        // The step to standing, then the standing it ends with (`STOP_HOLD_S`).
        SynthKind::Stop => {
            let stand = (len - STOP_HOLD_S).max(0.0);
            if stand >= MIN_INTERVAL_S {
                segments(&analysis, fps, &[0.0, stand, len], None)
            } else {
                segments(&analysis, fps, &[0.0, len], None)
            }
        }
    };
    let last = segs.len().saturating_sub(1);
    let segs: Vec<Interval> = segs
        .into_iter()
        .enumerate()
        .filter(|(k, s)| {
            (is_locomotion(s) && s.travel.is_forward())
                || (recipe.kind == SynthKind::Stop && *k == last && *k > 0)
        })
        .map(|(_, s)| s)
        .collect();
    if segs.is_empty() {
        return None;
    }
    let info = ClipInfo {
        name: clip.name.clone(),
        frames: clip.frames,
        duration,
        looping: whole_loop,
        synthesized: Some(recipe),
        ..source.info.clone()
    };
    let facts = source.facts.clone();
    Some((
        PreparedClip {
            clip,
            info,
            analysis,
            facts,
            planted: None,
        },
        segs,
    ))
}

/// The analysis of `clip`, made by `recipe` from `source` (and `idle`), with its contacts
/// found on the same recipe made from the sources' exactly planted clips
/// ([`PreparedClip::planted`]): under an averaged root a planted foot slides a little, and a
/// turn's or a speed variant's steps would no longer be found. The same at build and at attach
/// time ([`MotionDb::attach_source`](super::database::MotionDb::attach_source)).
pub(crate) fn synthesized_analysis(
    recipe: &Synthesized,
    clip: &Clip,
    source: &PreparedClip,
    idle: Option<&PreparedClip>,
    skeleton: &Skeleton,
    map: &HumanoidMap,
) -> crate::Result<ClipAnalysis> {
    let mut analysis = ClipAnalysis::new(skeleton, map, clip);
    if source.planted.is_some() || idle.is_some_and(|i| i.planted.is_some()) {
        let exact = recipe.make(
            source.planted_clip(),
            idle.map(PreparedClip::planted_clip),
            skeleton,
            map,
        )?;
        if exact.frames == clip.frames {
            analysis.contacts = ClipAnalysis::new(skeleton, map, &exact).contacts;
        }
    }
    Ok(analysis)
}

/// The stillest idle: the least joint rotation from frame to frame (a standing idle, not an
/// emote); the first in file order of equals.
fn stillest(idles: &[PreparedClip]) -> Option<&PreparedClip> {
    let motion = |p: &PreparedClip| {
        let c = &p.clip;
        let mut sum = 0.0f64;
        for f in 1..c.frames {
            for j in 1..c.joint_count {
                let d = c.rotation(f, j).dot(c.rotation(f - 1, j)).abs().min(1.0);
                sum += f64::from(2.0 * libm::acosf(d));
            }
        }
        sum / (c.frames.max(2) - 1) as f64
    };
    idles
        .iter()
        .filter(|p| p.clip.frames >= 3)
        .map(|p| (motion(p), p))
        .fold(None, |best: Option<(f64, &PreparedClip)>, (m, p)| match best {
            Some((b, _)) if b <= m => best,
            _ => Some((m, p)),
        })
        .map(|(_, p)| p)
}

/// A kept interval covers a turn rate only when it travels at least this many leg lengths a
/// second: between the still speed (0.12) and the slowest walk of the shared sets (0.84 L/s,
/// CesiumMan; CMU 131_02's mostly standing take travels 0.19 L/s).
pub const WALKING_FACTOR: f64 = 0.5;

/// How long the root must be still at a clip's end to start or stop there, s.
pub const AT_REST_S: f64 = 0.2;

/// Whether a kept clip that does not loop starts (`at_start`) or ends from standing: its root
/// travels slower than the still speed (0.12 leg lengths a second) over [`AT_REST_S`] there.
fn at_rest(p: &PreparedClip, at_start: bool) -> bool {
    if p.info.looping || p.info.synthesized.is_some() {
        return false;
    }
    let g = &p.analysis.ground;
    let n = g.len();
    let k = ((AT_REST_S * f64::from(p.clip.fps)).round() as usize).max(1);
    if n <= k {
        return false;
    }
    let (a, b) = if at_start { (0, k) } else { (n - 1 - k, n - 1) };
    let d = libm::hypot(g[b][0] - g[a][0], g[b][1] - g[a][1]);
    let still = STILL_SPEED_FACTOR * f64::from(p.analysis.leg_length);
    d / AT_REST_S < still
}

/// The clip's measured class, or the manifest's `class` over it (the measures are kept).
fn class_of(p: &PreparedClip, skeleton: &Skeleton, map: &HumanoidMap, period: Option<f64>) -> Classification {
    // Measured as the clip was inferred, its stance foot planted exactly: how far a planted
    // foot slides is the animation's, not the averaged root's.
    let mut c = classify(skeleton, map, p.planted_clip(), p.planted_analysis(), period);
    if let Some(forced) = p.facts.class {
        if forced != c.class {
            c.why = format!(
                "{} by the manifest (measured {}: {})",
                forced.name(),
                c.class.name(),
                c.why
            );
            c.class = forced;
        }
    }
    c
}

/// Why a classified clip is left out, for the build report.
fn left_out_because(c: &Classification, by_manifest: bool) -> String {
    if by_manifest {
        return format!("left out by the manifest (include: false); {}", c.why);
    }
    if c.class.is_locomotion() {
        // Kept classes are left out only for their direction.
        return format!(
            "{} {}: {:.2} m/s, {:+.0} deg from where the character looks (the manifest's `include: true` keeps it)",
            c.measures.travel.name(),
            c.class.name(),
            c.measures.speed,
            c.measures.direction_deg
        );
    }
    c.why.clone()
}
