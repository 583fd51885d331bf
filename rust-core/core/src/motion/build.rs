//! Building the motion database: clips prepared (looping, root motion, unrolling), cut into
//! intervals at foot plants, compared with equation (2) and linked to their K nearest
//! neighbours with equation (3) weights.

use super::analysis::ClipAnalysis;
use super::classify::{classify, interval_travel, Classification};
use super::database::{
    ClipInfo, MotionDb, SourceInfo, DEFAULT_K, DEFAULT_TRANSITION_TIME, MAX_K, MAX_SAMPLES, MOTION_DB_FORMAT,
    MOTION_DB_VERSION,
};
use super::humanoid::HumanoidMap;
use super::intervals::{detect_cuts, is_locomotion, segments};
use super::knn::{neighbors, Search, SearchStats};
use super::manifest::Manifest;
pub use super::prepare::ClipOutcome;
use super::prepare::{prepare, PreparedClip};
use super::similarity::{joint_weights, CostWeights, IntervalFeatures, DEFAULT_ROOT_WEIGHT, DEFAULT_SAMPLES};
use super::skeleton::Skeleton;
use super::source::{ImportedMotion, SourceKind, DEFAULT_FPS};
use super::synthesize::{is_straight_cycle, mean_motion, missing_rates, turn_warp, Synthesized};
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
    /// Turning variants of straight cycles for the turn rates the set lacks
    /// (`motion/synthesize.rs`); `stride motion build --no-synthesis` turns it off.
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

        let mut selected = select(prepared, &mut outcomes, skeleton, &map)?;
        if options.synthesize_turns {
            selected = add_turns(selected, &mut outcomes, skeleton, &map);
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
        let clip_of: Vec<usize> = intervals.iter().map(|it| it.clip).collect();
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
fn select(
    prepared: Vec<PreparedClip>,
    outcomes: &mut [ClipOutcome],
    skeleton: &Skeleton,
    map: &HumanoidMap,
) -> crate::Result<Vec<(PreparedClip, Vec<Interval>)>> {
    let mut selected = Vec::new();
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
    Ok(selected)
}

/// `selected` with turning variants of its straight forward cycles for the rates the set lacks
/// (`motion/synthesize.rs`), each after its source clip, with its outcome in the report. A clip
/// the manifest cuts or includes by hand is left as it is.
fn add_turns(
    selected: Vec<(PreparedClip, Vec<Interval>)>,
    outcomes: &mut Vec<ClipOutcome>,
    skeleton: &Skeleton,
    map: &HumanoidMap,
) -> Vec<(PreparedClip, Vec<Interval>)> {
    let kept: Vec<f64> = (selected.iter())
        .flat_map(|(_, segs)| segs.iter().map(|s| s.turn_rate))
        .collect();
    let rates = missing_rates(&kept);
    let mut out = Vec::with_capacity(selected.len());
    for (p, segs) in selected {
        let mut variants = Vec::new();
        let straight = mean_motion(&segs).filter(|&(speed, turn)| is_straight_cycle(&p.clip, speed, turn));
        if let (Some(_), None, None) = (straight, &p.facts.cuts, p.facts.include) {
            for &rate in &rates {
                let clip = turn_warp(&p.clip, rate);
                let analysis = ClipAnalysis::new(skeleton, map, &clip);
                let period = p.info.looping.then_some(p.info.duration);
                let cuts = detect_cuts(&analysis, clip.fps, p.info.looping);
                let segs: Vec<Interval> = segments(&analysis, clip.fps, &cuts, period)
                    .into_iter()
                    .filter(is_locomotion)
                    .collect();
                if segs.is_empty() {
                    continue;
                }
                let info = ClipInfo {
                    name: clip.name.clone(),
                    frames: clip.frames,
                    synthesized: Some(Synthesized { turn_rate_deg: rate }),
                    ..p.info.clone()
                };
                outcomes.push(ClipOutcome {
                    name: info.name.clone(),
                    intervals: segs.len(),
                    reason: None,
                    classification: None,
                    off_direction: 0,
                });
                let facts = p.facts.clone();
                variants.push((
                    PreparedClip {
                        clip,
                        info,
                        analysis,
                        facts,
                    },
                    segs,
                ));
            }
        }
        out.push((p, segs));
        out.extend(variants);
    }
    out
}

/// The clip's measured class, or the manifest's `class` over it (the measures are kept).
fn class_of(p: &PreparedClip, skeleton: &Skeleton, map: &HumanoidMap, period: Option<f64>) -> Classification {
    let mut c = classify(skeleton, map, &p.clip, &p.analysis, period);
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
