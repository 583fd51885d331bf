//! The motion database: animation intervals cut from clips, each with its K most similar
//! successors (paper §3.2.1, eqs. 1-3). Serialized as `stride-motion-db` v1
//! (schema: `docs/schemas/stride-motion-db.schema.json`).

use glam::{Quat, Vec3};
use serde::Serialize;
use serde_json::Value;

use super::analysis::ClipAnalysis;
use super::clip::Clip;
use super::footskate::{clip_slides, transition_slide, SkateStats};
use super::humanoid::HumanoidMap;
use super::intervals::{detect_cuts, interpolate, is_locomotion, segments};
use super::knn::{neighbors, Search, SearchStats};
use super::manifest::{ClipManifest, Manifest};
use super::root_motion::{apply_speed, infer_from_feet, is_in_place, RootMotionSource};
use super::similarity::{
    joint_weights, CostWeights, IntervalFeatures, StartFrame, DEFAULT_ROOT_WEIGHT, DEFAULT_SAMPLES,
};
use super::skeleton::Skeleton;
use super::source::{import, ImportedMotion, SourceKind, DEFAULT_FPS};
use crate::io::json_path::JsonPath;
use crate::io::json_reader::{variant_index, FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};

pub const MOTION_DB_FORMAT: &str = "stride-motion-db";
pub const MOTION_DB_VERSION: u32 = 1;
/// K of the paper's K nearest neighbours.
pub const DEFAULT_K: usize = 6;
/// Crossfade duration between two intervals, seconds.
pub const DEFAULT_TRANSITION_TIME: f64 = 0.2;
/// Largest K and sample count accepted (guards against absurd arguments).
pub const MAX_K: usize = 64;
pub const MAX_SAMPLES: usize = 64;

/// Which feet are on the ground at the start of an interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactPhase {
    LeftStance,
    RightStance,
    DoubleSupport,
    Flight,
}

/// A possible successor of an interval: its id, the equation (2) cost of the switch and the
/// equation (3) weight `W_n = 1 - cost_n / sum_i cost_i`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Neighbor {
    pub id: usize,
    pub cost: f64,
    pub weight: f64,
}

/// A short segment of a clip between two foot plants.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Interval {
    pub id: usize,
    /// Index into [`MotionDb::clips`].
    pub clip: usize,
    /// Start and end in seconds within the clip.
    pub start: f64,
    pub end: f64,
    pub contact: ContactPhase,
    /// Mean ground speed over the interval, m/s.
    pub speed: f64,
    /// Mean turn rate, deg/s, positive = left.
    pub turn_rate: f64,
    /// Heading change from start to end, degrees, positive = left.
    pub heading_change: f64,
    /// Successors, nearest (lowest cost) first; never the interval itself.
    pub neighbors: Vec<Neighbor>,
}

impl Interval {
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }
}

/// Where the clips of a database come from: they are not stored in the JSON (that would make
/// it megabytes); the run time re-imports them from this file with the same frame rate and
/// manifest, which is deterministic.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SourceInfo {
    /// File name only (no directories), e.g. `character.glb`.
    pub file: String,
    pub kind: SourceKind,
    /// Resampling rate of the clips, frames per second.
    pub fps: f32,
}

/// What the database knows about a clip without its samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClipInfo {
    pub name: String,
    /// Index of the clip among the file's clips (after merging per-joint animations).
    pub source_index: usize,
    pub fps: f32,
    /// Frames of the clip as used (a looping clip is unrolled to two cycles).
    pub frames: usize,
    /// Length of one cycle / of the clip, seconds.
    pub duration: f64,
    pub looping: bool,
    pub root_motion: RootMotionSource,
}

/// Everything the animation controller needs at run time.
///
/// The JSON document holds the skeleton, clip metadata (`clips`: [`ClipInfo`]), the
/// parameters and the intervals with their neighbours. The clip samples (`clips` here, and the
/// per-frame analysis) are filled by [`MotionDb::attach_source`] from the source file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotionDb {
    pub format: String,
    pub version: u32,
    pub source: SourceInfo,
    /// The manifest the database was built with (needed to rebuild the same clips).
    pub manifest: Manifest,
    pub skeleton: Skeleton,
    /// Clip samples, index = [`Interval::clip`]. Not serialized: see [`MotionDb::attach_source`].
    #[serde(skip)]
    pub clips: Vec<Clip>,
    #[serde(rename = "clips")]
    pub clip_info: Vec<ClipInfo>,
    pub k: usize,
    /// Normalized-time samples per interval used by equation (2).
    pub samples: usize,
    /// Crossfade duration between two intervals, seconds.
    pub transition_time: f64,
    /// Equation (1) weight of the root position term, per metre.
    pub root_weight: f64,
    /// Equation (1) joint weights, one per skeleton joint (empty: not recorded).
    pub joint_weights: Vec<f64>,
    pub intervals: Vec<Interval>,
    /// Per-frame analysis of each clip, filled with the clips.
    #[serde(skip)]
    pub analyses: Vec<ClipAnalysis>,
}

impl FromJson for ContactPhase {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let all = [
            ContactPhase::LeftStance,
            ContactPhase::RightStance,
            ContactPhase::DoubleSupport,
            ContactPhase::Flight,
        ];
        Ok(all[variant_index(
            value,
            at,
            &["left_stance", "right_stance", "double_support", "flight"],
        )?])
    }
}

impl FromJson for Neighbor {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::new(value, at)?;
        Ok(Neighbor {
            id: o.field("id")?,
            cost: o.field("cost")?,
            weight: o.field("weight")?,
        })
    }
}

impl FromJson for Interval {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::new(value, at)?;
        Ok(Interval {
            id: o.field("id")?,
            clip: o.field("clip")?,
            start: o.field("start")?,
            end: o.field("end")?,
            contact: o.field("contact")?,
            speed: o.field("speed")?,
            turn_rate: o.field("turn_rate")?,
            heading_change: o.field("heading_change")?,
            neighbors: o.field("neighbors")?,
        })
    }
}

impl FromJson for SourceInfo {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::new(value, at)?;
        Ok(SourceInfo {
            file: o.field("file")?,
            kind: o.field("kind")?,
            fps: o.field("fps")?,
        })
    }
}

impl FromJson for ClipInfo {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::new(value, at)?;
        Ok(ClipInfo {
            name: o.field("name")?,
            source_index: o.field("source_index")?,
            fps: o.field("fps")?,
            frames: o.field("frames")?,
            duration: o.field("duration")?,
            looping: o.field("looping")?,
            root_motion: o.field("root_motion")?,
        })
    }
}

impl FromJson for MotionDb {
    /// The document's members; unknown ones are ignored, and the clips' samples and analyses
    /// are not part of it (`MotionDb::attach_source` adds them).
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::new(value, at)?;
        Ok(MotionDb {
            format: o.field("format")?,
            version: o.field("version")?,
            source: o.field_or_default("source")?,
            manifest: o.field_or_default("manifest")?,
            skeleton: o.field("skeleton")?,
            clips: Vec::new(),
            clip_info: o.field_or_default("clips")?,
            k: o.field("k")?,
            samples: o.field("samples")?,
            transition_time: o.field("transition_time")?,
            root_weight: o.field_or("root_weight", DEFAULT_ROOT_WEIGHT)?,
            joint_weights: o.field_or_default("joint_weights")?,
            intervals: o.field("intervals")?,
            analyses: Vec::new(),
        })
    }
}

impl Default for SourceInfo {
    fn default() -> Self {
        SourceInfo {
            file: String::new(),
            kind: SourceKind::Glb,
            fps: DEFAULT_FPS,
        }
    }
}

impl Default for MotionDb {
    /// An empty database of the current format (for code that assembles one by hand).
    fn default() -> Self {
        MotionDb {
            format: MOTION_DB_FORMAT.into(),
            version: MOTION_DB_VERSION,
            source: SourceInfo::default(),
            manifest: Manifest::default(),
            skeleton: Skeleton { joints: Vec::new() },
            clips: Vec::new(),
            clip_info: Vec::new(),
            k: DEFAULT_K,
            samples: DEFAULT_SAMPLES,
            transition_time: DEFAULT_TRANSITION_TIME,
            root_weight: DEFAULT_ROOT_WEIGHT,
            joint_weights: Vec::new(),
            intervals: Vec::new(),
            analyses: Vec::new(),
        }
    }
}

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
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            k: DEFAULT_K,
            samples: DEFAULT_SAMPLES,
            manifest: Manifest::default(),
            search: Search::Pruned { threads: 2 },
            one_neighbor_per_clip: true,
        }
    }
}

/// What happened to each clip during a build, for `stride motion inspect`.
#[derive(Debug, Clone, PartialEq)]
pub struct ClipOutcome {
    pub name: String,
    /// Intervals contributed; 0 with `reason` when the clip was left out.
    pub intervals: usize,
    pub reason: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct BuildReport {
    pub clips: Vec<ClipOutcome>,
    pub notes: Vec<String>,
    pub search: SearchStats,
}

/// A clip ready for interval detection.
#[derive(Debug)]
pub(crate) struct PreparedClip {
    pub(crate) clip: Clip,
    pub(crate) info: ClipInfo,
    pub(crate) analysis: ClipAnalysis,
    facts: ClipManifest,
}

/// A pose of an interval, in the heading frame at the interval's start (x = left, y = up,
/// z = forward, origin on the ground under the root at the start).
#[derive(Debug, Clone, PartialEq)]
pub struct IntervalPose {
    /// Local rotation of every joint; joint 0's is relative to the start heading frame.
    pub rotations: Vec<Quat>,
    /// Joint 0's local translations are the skeleton's (bind) ones except joint 0, whose
    /// position is `root_position`.
    pub root_position: Vec3,
    /// Smoothed heading change since the interval start, degrees, positive = left.
    pub heading_delta_deg: f64,
}

/// One frame of a clip's root trajectory, in the project's ground-plane convention
/// (`docs/conventions.md`): ground `[x, y]` is world `(x, -z)`, headings are measured from +x,
/// counter-clockwise (left) positive, wrapped to (-180, 180]. A glTF character facing +Z has
/// heading -90.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootSample {
    /// Ground position of joint 0, metres.
    pub position: [f64; 2],
    /// Smoothed heading, degrees.
    pub heading_deg: f64,
}

/// Per-clip and per-transition foot-skate.
#[derive(Debug, Clone, PartialEq)]
pub struct SkateReport {
    /// One per clip (over the clip's intervals).
    pub clips: Vec<SkateStats>,
    /// From the end of A to the start of each neighbour B. Eq. (2) neighbours start in the
    /// phase A starts in, so this is a one-step phase jump.
    pub transitions: SkateStats,
    /// From the end of A to the start of B's successor in B's clip (switching into the
    /// neighbour's motion at the phase where A ends), where B has one.
    pub phase_matched: SkateStats,
}

/// Whether the first and last frames match (a loop): every joint's local rotation within
/// 10 degrees and the root height within 2 cm.
fn looks_looping(clip: &Clip) -> bool {
    if clip.frames < 3 {
        return false;
    }
    let last = clip.frames - 1;
    let angle_ok = (1..clip.joint_count).all(|j| {
        let dot = clip.rotation(0, j).dot(clip.rotation(last, j)).abs().min(1.0);
        2.0 * libm::acosf(dot) < 10f32.to_radians()
    });
    angle_ok && (clip.translation(0, 0).y - clip.translation(last, 0).y).abs() < 0.02
}

/// Applies looping, root motion and unrolling to every clip, in a fixed way so that a build
/// and a later [`MotionDb::attach_source`] produce the same samples.
pub(crate) fn prepare(
    imported: &ImportedMotion,
    manifest: &Manifest,
    map: &HumanoidMap,
) -> (Vec<PreparedClip>, Vec<ClipOutcome>) {
    let skeleton = &imported.skeleton;
    let mut prepared = Vec::new();
    let mut outcomes = Vec::new();
    for (index, ic) in imported.clips.iter().enumerate() {
        let name = ic.clip.name.clone();
        let listed = manifest.clips.get(&name);
        let mut facts = ic.stated.clone();
        if let Some(m) = listed {
            facts.speed = m.speed.or(facts.speed);
            facts.turn_rate = m.turn_rate.or(facts.turn_rate);
            facts.looping = m.looping.or(facts.looping);
            facts.cuts = m.cuts.clone();
            facts.skip = m.skip;
        }
        let leave = |reason: &str| ClipOutcome {
            name: name.clone(),
            intervals: 0,
            reason: Some(reason.to_string()),
        };
        if facts.skip {
            outcomes.push(leave("skipped by the manifest"));
            continue;
        }
        if manifest.only_listed && listed.is_none() {
            outcomes.push(leave("not listed in the manifest (only_listed)"));
            continue;
        }
        if ic.clip.frames < 3 {
            outcomes.push(leave("a single pose, not a motion"));
            continue;
        }
        let looping = facts.looping.unwrap_or_else(|| looks_looping(&ic.clip));
        let mut clip = ic.clip.clone();
        clip.looping = looping;
        let duration = clip.duration() as f64;
        // A clip's own root motion wins; a given speed only drives clips that stay in place.
        let root_motion = if !is_in_place(&clip) {
            RootMotionSource::Clip
        } else if let Some(speed) = facts
            .speed
            .filter(|s| *s > 0.0 || facts.turn_rate.is_some_and(|t| t != 0.0))
        {
            let raw = ClipAnalysis::new(skeleton, map, &clip);
            let h0 = raw.heading.first().copied().unwrap_or(0.0) as f32;
            clip = apply_speed(&clip, h0, speed, facts.turn_rate.unwrap_or(0.0));
            RootMotionSource::Given
        } else {
            clip = infer_from_feet(skeleton, map, &clip);
            RootMotionSource::Feet
        };
        if looping {
            clip = clip.unrolled_twice();
        }
        let analysis = ClipAnalysis::new(skeleton, map, &clip);
        let info = ClipInfo {
            name: name.clone(),
            source_index: index,
            fps: clip.fps,
            frames: clip.frames,
            duration,
            looping,
            root_motion,
        };
        outcomes.push(ClipOutcome {
            name,
            intervals: 0,
            reason: None,
        });
        prepared.push(PreparedClip {
            clip,
            info,
            analysis,
            facts,
        });
    }
    (prepared, outcomes)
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

        let mut intervals: Vec<Interval> = Vec::new();
        let mut features = IntervalFeatures::new(options.samples, skeleton.len());
        let mut clips = Vec::new();
        let mut infos = Vec::new();
        let mut analyses = Vec::new();
        for p in prepared {
            let fps = p.clip.fps;
            let used_duration = p.clip.duration() as f64;
            let segs: Vec<Interval> = match &p.facts.cuts {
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
                    let period = p.info.looping.then_some(p.info.duration);
                    segments(&p.analysis, fps, &cuts, period)
                        .into_iter()
                        .filter(is_locomotion)
                        .collect()
                }
            };
            let outcome = outcomes
                .iter_mut()
                .find(|o| o.name == p.info.name && o.reason.is_none() && o.intervals == 0);
            if segs.is_empty() {
                if let Some(o) = outcome {
                    o.reason =
                        Some("no locomotion: no foot plant starts a step that travels or turns".into());
                }
                continue;
            }
            if let Some(o) = outcome {
                o.intervals = segs.len();
            }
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

    /// Imports `bytes` and builds.
    pub fn build_from_bytes(
        bytes: &[u8],
        file: &str,
        base_dir: Option<&std::path::Path>,
        options: &BuildOptions,
    ) -> crate::Result<(MotionDb, BuildReport)> {
        let kind = SourceKind::from_path(file)?;
        let fps = options.manifest.fps.map_or(DEFAULT_FPS, |f| f as f32);
        let imported = import(bytes, kind, base_dir, fps).map_err(|e| e.context(file))?;
        let name = file.rsplit(['/', '\\']).next().unwrap_or(file).to_string();
        MotionDb::build(
            &imported,
            SourceInfo {
                file: name,
                kind,
                fps,
            },
            options,
        )
        .map_err(|e| e.context(file))
    }

    /// Parses and validates a `stride-motion-db` document (without clip samples).
    pub fn from_json(text: &str) -> crate::Result<MotionDb> {
        let value: serde_json::Value = serde_json::from_str(text)
            .map_err(|e| crate::Error::new(format!("motion database: invalid JSON: {e}")))?;
        match value.get("format").and_then(|f| f.as_str()) {
            Some(MOTION_DB_FORMAT) => {}
            Some(other) => {
                crate::bail!("motion database: format is '{other}', expected '{MOTION_DB_FORMAT}'")
            }
            None => crate::bail!("motion database: missing \"format\": \"{MOTION_DB_FORMAT}\""),
        }
        match value.get("version").and_then(|v| v.as_u64()) {
            Some(v) if v == MOTION_DB_VERSION as u64 => {}
            Some(v) => crate::bail!("motion database: version {v} is not supported (this build reads version {MOTION_DB_VERSION})"),
            None => crate::bail!("motion database: missing a numeric \"version\""),
        }
        let db = <MotionDb as FromJson>::from_json(&value, &JsonPath::root(""))
            .map_err(|e| e.context("motion database"))?;
        db.validate()?;
        Ok(db)
    }

    /// The database document, pretty-printed (`docs/schemas/stride-motion-db.schema.json`).
    pub fn to_json(&self) -> String {
        JsonWriter::to_string_pretty(self)
    }

    /// Checks every index and number a consumer relies on.
    pub fn validate(&self) -> crate::Result<()> {
        self.skeleton
            .validate()
            .map_err(|e| e.context("motion database: skeleton"))?;
        let n = self.intervals.len();
        if !self.joint_weights.is_empty() && self.joint_weights.len() != self.skeleton.len() {
            crate::bail!(
                "motion database: {} joint weights for {} joints",
                self.joint_weights.len(),
                self.skeleton.len()
            );
        }
        if self.joint_weights.iter().any(|w| !(w.is_finite() && *w >= 0.0))
            || !(self.root_weight.is_finite() && self.root_weight >= 0.0)
        {
            crate::bail!("motion database: weights must be finite and non-negative");
        }
        if !(self.transition_time.is_finite() && self.transition_time >= 0.0) {
            crate::bail!(
                "motion database: transition_time {} is not a non-negative number",
                self.transition_time
            );
        }
        if self.samples < 2 || self.samples > MAX_SAMPLES {
            crate::bail!(
                "motion database: samples {} must be between 2 and {MAX_SAMPLES}",
                self.samples
            );
        }
        if self.k > MAX_K {
            crate::bail!("motion database: k {} is over {MAX_K}", self.k);
        }
        // Each clip of the source file once: attaching copies one clip's samples per entry, and
        // one clip listed 30,000 times made gigabytes of copies.
        let mut listed = std::collections::BTreeMap::new();
        for (c, info) in self.clip_info.iter().enumerate() {
            if let Some(first) = listed.insert(info.source_index, c) {
                crate::bail!(
                    "motion database: clips[{c}] ('{}') has the source_index {} of clips[{first}]: each clip of the file is listed once",
                    info.name,
                    info.source_index
                );
            }
        }
        for (c, info) in self.clip_info.iter().enumerate() {
            if !(info.fps.is_finite() && info.fps > 0.0 && info.duration.is_finite() && info.duration >= 0.0)
            {
                crate::bail!(
                    "motion database: clips[{c}] ('{}') has a bad fps or duration",
                    info.name
                );
            }
        }
        for (i, it) in self.intervals.iter().enumerate() {
            let place = format!("motion database: intervals[{i}]");
            if it.id != i {
                crate::bail!("{place}: id {} should be {i} (ids are positions)", it.id);
            }
            let Some(info) = self.clip_info.get(it.clip) else {
                crate::bail!(
                    "{place}: clip {} is out of range ({} clips)",
                    it.clip,
                    self.clip_info.len()
                );
            };
            let clip_len = (info.frames.saturating_sub(1)) as f64 / info.fps as f64;
            let nums = [it.start, it.end, it.speed, it.turn_rate, it.heading_change];
            if nums.iter().any(|x| !x.is_finite()) {
                crate::bail!("{place}: a number is not finite");
            }
            if !(it.start >= 0.0 && it.end > it.start && it.end <= clip_len + 1e-6) {
                crate::bail!(
                    "{place}: start {} / end {} must satisfy 0 <= start < end <= {clip_len:.4}",
                    it.start,
                    it.end
                );
            }
            if it.neighbors.len() > self.k {
                crate::bail!(
                    "{place}: {} neighbours, more than k = {}",
                    it.neighbors.len(),
                    self.k
                );
            }
            let mut last = f64::NEG_INFINITY;
            for (m, nb) in it.neighbors.iter().enumerate() {
                if nb.id >= n {
                    crate::bail!(
                        "{place}.neighbors[{m}]: id {} is out of range ({n} intervals)",
                        nb.id
                    );
                }
                if nb.id == i {
                    crate::bail!("{place}.neighbors[{m}]: an interval cannot be its own neighbour");
                }
                if !(nb.cost.is_finite() && nb.cost >= 0.0 && nb.weight.is_finite()) {
                    crate::bail!(
                        "{place}.neighbors[{m}]: cost {} and weight {} must be finite (cost >= 0)",
                        nb.cost,
                        nb.weight
                    );
                }
                if nb.cost < last {
                    crate::bail!("{place}.neighbors: not sorted nearest first");
                }
                last = nb.cost;
            }
        }
        Ok(())
    }

    /// Re-imports the source file (same frame rate and manifest as the build) and attaches the
    /// clip samples and per-frame analysis. Fails if the file does not match the database.
    pub fn attach_source(&mut self, bytes: &[u8], base_dir: Option<&std::path::Path>) -> crate::Result<()> {
        let imported = import(bytes, self.source.kind, base_dir, self.source.fps)
            .map_err(|e| e.context(&self.source.file))?;
        if imported.skeleton.len() != self.skeleton.len()
            || imported
                .skeleton
                .joints
                .iter()
                .zip(&self.skeleton.joints)
                .any(|(a, b)| a.name != b.name || a.parent != b.parent)
        {
            crate::bail!("{}: its skeleton differs from the database's", self.source.file);
        }
        let map = HumanoidMap::find(&imported.skeleton)?;
        let (prepared, _) = prepare(&imported, &self.manifest, &map);
        let mut clips = Vec::with_capacity(self.clip_info.len());
        let mut analyses = Vec::with_capacity(self.clip_info.len());
        for info in &self.clip_info {
            let Some(p) = prepared.iter().find(|p| p.info.source_index == info.source_index) else {
                crate::bail!("{}: clip '{}' is missing", self.source.file, info.name);
            };
            if p.info.name != info.name || p.clip.frames != info.frames {
                crate::bail!(
                    "{}: clip {} is '{}' with {} frames, the database expects '{}' with {}",
                    self.source.file,
                    info.source_index,
                    p.info.name,
                    p.clip.frames,
                    info.name,
                    info.frames
                );
            }
            clips.push(p.clip.clone());
            analyses.push(p.analysis.clone());
        }
        self.clips = clips;
        self.analyses = analyses;
        Ok(())
    }

    /// Parses a database and attaches its source file in one go.
    pub fn load(json: &str, source_bytes: &[u8]) -> crate::Result<MotionDb> {
        let mut db = MotionDb::from_json(json)?;
        db.attach_source(source_bytes, None)?;
        Ok(db)
    }

    fn require_clips(&self) -> crate::Result<()> {
        if self.clips.len() != self.clip_info.len() || self.analyses.len() != self.clip_info.len() {
            crate::bail!("the motion database has no clip samples yet: attach its source file first");
        }
        Ok(())
    }

    fn interval(&self, id: usize) -> crate::Result<&Interval> {
        self.intervals.get(id).ok_or_else(|| {
            crate::Error::new(format!(
                "interval {id} is out of range ({} intervals)",
                self.intervals.len()
            ))
        })
    }

    /// The pose at local time `t` seconds into interval `id` (clamped to the interval).
    pub fn interval_pose(&self, id: usize, t: f64) -> crate::Result<IntervalPose> {
        self.require_clips()?;
        let it = self.interval(id)?;
        if !t.is_finite() {
            crate::bail!("interval time {t} is not a number");
        }
        let clip = &self.clips[it.clip];
        let analysis = &self.analyses[it.clip];
        let frame = StartFrame::at(analysis, clip.fps, it.start);
        let time = (it.start + t).clamp(it.start, it.end);
        let mut rotations: Vec<Quat> = (0..clip.joint_count)
            .map(|j| clip.sample_rotation(time, j))
            .collect();
        if let Some(r) = rotations.first_mut() {
            *r = frame.root_rotation(*r);
        }
        let heading = interpolate(&analysis.heading, clip.fps, time);
        Ok(IntervalPose {
            rotations,
            root_position: frame.root_position(clip.sample_translation(time, 0)),
            heading_delta_deg: (heading - frame.heading).to_degrees(),
        })
    }

    /// The root's ground position and heading at every frame of clip `clip`.
    pub fn root_trajectory(&self, clip: usize) -> crate::Result<Vec<RootSample>> {
        self.require_clips()?;
        let a = self.analyses.get(clip).ok_or_else(|| {
            crate::Error::new(format!(
                "clip {clip} is out of range ({} clips)",
                self.clips.len()
            ))
        })?;
        Ok(a.ground
            .iter()
            .zip(&a.heading)
            .map(|(g, h)| RootSample {
                position: [g[0], -g[1]],
                // Yaw about +Y from +Z, minus the quarter turn from ground +x to world +Z.
                heading_deg: crate::geometry::angles::wrap_pi(h - std::f64::consts::FRAC_PI_2).to_degrees(),
            })
            .collect())
    }

    /// Foot contact flags `[left, right]` at every frame of clip `clip`.
    pub fn foot_contacts(&self, clip: usize) -> crate::Result<&[[bool; 2]]> {
        self.require_clips()?;
        self.analyses
            .get(clip)
            .map(|a| a.contacts.as_slice())
            .ok_or_else(|| {
                crate::Error::new(format!(
                    "clip {clip} is out of range ({} clips)",
                    self.clips.len()
                ))
            })
    }

    /// The interval that follows `id` in its own clip (starting where `id` ends, wrapping a
    /// loop's second cycle back to the first), if any.
    pub fn successor(&self, id: usize) -> Option<usize> {
        let it = self.intervals.get(id)?;
        let info = self.clip_info.get(it.clip)?;
        let tolerance = 0.5 / info.fps as f64;
        let mut targets = vec![it.end];
        if info.looping {
            targets.push(it.end - info.duration);
        }
        self.intervals
            .iter()
            .find(|j| j.clip == it.clip && targets.iter().any(|t| (j.start - t).abs() < tolerance))
            .map(|j| j.id)
    }

    /// Foot-skate of every clip (over its intervals) and of every stored transition.
    pub fn skate_report(&self) -> crate::Result<SkateReport> {
        self.require_clips()?;
        let mut per_clip: Vec<Vec<f64>> = vec![Vec::new(); self.clips.len()];
        for it in &self.intervals {
            per_clip[it.clip].extend(clip_slides(
                &self.analyses[it.clip],
                self.clips[it.clip].fps,
                it.start,
                it.end,
            ));
        }
        let slide = |from: &Interval, to: &Interval| {
            transition_slide(
                (&self.clips[from.clip], &self.analyses[from.clip], from.end),
                (&self.clips[to.clip], &self.analyses[to.clip], to.start),
                self.transition_time,
            )
        };
        let mut transitions = Vec::new();
        let mut phase_matched = Vec::new();
        for it in &self.intervals {
            for nb in &it.neighbors {
                transitions.extend(slide(it, &self.intervals[nb.id]));
                if let Some(next) = self.successor(nb.id) {
                    phase_matched.extend(slide(it, &self.intervals[next]));
                }
            }
        }
        Ok(SkateReport {
            clips: per_clip.iter().map(|v| SkateStats::from_values(v)).collect(),
            transitions: SkateStats::from_values(&transitions),
            phase_matched: SkateStats::from_values(&phase_matched),
        })
    }

    /// The per-frame analysis of a clip (ground, heading, feet, contacts).
    pub fn analysis(&self, clip: usize) -> Option<&ClipAnalysis> {
        self.analyses.get(clip)
    }
}

#[cfg(all(test, not(target_family = "wasm")))]
mod tests {
    use super::*;

    fn shared_file(rel: &str) -> Option<(Vec<u8>, String)> {
        let dir = crate::test_support::shared_dir()?;
        let path = dir.join("motion-data").join(rel);
        Some((std::fs::read(&path).unwrap(), path.to_string_lossy().into_owned()))
    }

    fn kaykit() -> Option<(MotionDb, BuildReport, Vec<u8>)> {
        let (bytes, path) = shared_file("kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb")?;
        let (db, report) = MotionDb::build_from_bytes(&bytes, &path, None, &BuildOptions::default()).unwrap();
        Some((db, report, bytes))
    }

    /// `public/motion/default-db.json` is what `stride motion build public/models/character.glb`
    /// writes today, and the default character yields at least the paper's 46 intervals.
    #[test]
    fn default_db_is_current() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let (Ok(glb), Ok(json)) = (
            std::fs::read(root.join("public/models/character.glb")),
            std::fs::read_to_string(root.join("public/motion/default-db.json")),
        ) else {
            eprintln!("skipping: the default character or database is absent");
            return;
        };
        let (db, _) =
            MotionDb::build_from_bytes(&glb, "character.glb", None, &BuildOptions::default()).unwrap();
        assert!(db.intervals.len() >= 46, "{} intervals", db.intervals.len());
        assert!(
            db.to_json() + "\n" == json,
            "public/motion/default-db.json is stale: regenerate it with \
             `stride motion build public/models/character.glb -o public/motion/default-db.json` (docs/motion.md)"
        );
        let loaded = MotionDb::load(&json, &glb).unwrap();
        assert!(
            loaded.intervals.iter().any(|i| i.turn_rate > 20.0)
                && loaded.intervals.iter().any(|i| i.speed > 5.0)
        );
    }

    #[test]
    fn kaykit_walks_and_runs_become_intervals() {
        let Some((db, report, _)) = kaykit() else { return };
        assert_eq!(db.source.file, "Rig_Medium_MovementBasic.glb");
        let names: Vec<&str> = db.clip_info.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            ["Running_A", "Running_B", "Walking_A", "Walking_B", "Walking_C"]
        );
        assert!(db.intervals.len() >= 10, "{} intervals", db.intervals.len());
        for it in &db.intervals {
            // One neighbour per clip: five clips, so at most five (K = 6).
            assert!(
                !it.neighbors.is_empty() && it.neighbors.len() <= 5,
                "{:?}",
                it.neighbors
            );
            let mut clips: Vec<usize> = it.neighbors.iter().map(|n| db.intervals[n.id].clip).collect();
            clips.sort_unstable();
            clips.dedup();
            assert_eq!(
                clips.len(),
                it.neighbors.len(),
                "a clip twice among {:?}",
                it.neighbors
            );
            assert!(
                it.speed > 0.3 && it.speed < 5.0,
                "interval {} speed {}",
                it.id,
                it.speed
            );
        }
        // In-place clips get root motion from the planted feet: no foot-skate in a clip.
        assert!(db
            .clip_info
            .iter()
            .all(|c| c.root_motion == RootMotionSource::Feet && c.looping));
        let skate = db.skate_report().unwrap();
        assert!(
            skate.clips.iter().all(|s| s.count > 0 && s.mean_mm < 1.0),
            "{skate:?}"
        );
        // Walking_A's two steps follow each other around the loop.
        let walk: Vec<usize> = db
            .intervals
            .iter()
            .filter(|i| i.clip == 2)
            .map(|i| i.id)
            .collect();
        assert_eq!(db.successor(walk[0]), Some(walk[1]));
        assert_eq!(db.successor(walk[1]), Some(walk[0]));
        let jump = report.clips.iter().find(|c| c.name == "Jump_Idle").unwrap();
        assert!(jump.reason.as_deref().unwrap().contains("no locomotion"));
    }

    #[test]
    fn json_round_trip_and_attach() {
        let Some((db, _, bytes)) = kaykit() else { return };
        let json = db.to_json();
        let mut back = MotionDb::from_json(&json).unwrap();
        assert!(back.clips.is_empty());
        assert!(back
            .interval_pose(0, 0.0)
            .unwrap_err()
            .message()
            .contains("attach"));
        // serde_json reads floats to within an ulp or so, not bit for bit.
        assert_eq!(back.intervals.len(), db.intervals.len());
        for (a, b) in back.intervals.iter().zip(&db.intervals) {
            assert_eq!((a.id, a.clip, a.contact), (b.id, b.clip, b.contact));
            crate::assert_approx!(a.start, b.start, 1e-12);
            let ids = |x: &Interval| x.neighbors.iter().map(|n| n.id).collect::<Vec<_>>();
            assert_eq!(ids(a), ids(b));
            for (na, nb) in a.neighbors.iter().zip(&b.neighbors) {
                crate::assert_approx!(na.cost, nb.cost, 1e-12);
                crate::assert_approx!(na.weight, nb.weight, 1e-12);
            }
        }
        assert_eq!(back.skeleton, db.skeleton);
        back.attach_source(&bytes, None).unwrap();
        assert_eq!(back.clips, db.clips);
        // Pose API: at t = 0 the root is over the start point, heading delta 0; the end of an
        // interval has moved forward (+Z of the start heading frame) by about speed * duration.
        let it = &back.intervals[0];
        let p0 = back.interval_pose(0, 0.0).unwrap();
        assert_eq!(p0.rotations.len(), back.skeleton.len());
        assert!(
            p0.root_position.x.abs() < 0.05 && p0.root_position.z.abs() < 0.05,
            "{:?}",
            p0.root_position
        );
        crate::assert_approx!(p0.heading_delta_deg, 0.0, 1e-9);
        let p1 = back.interval_pose(0, it.duration()).unwrap();
        let forward = p1.root_position.z as f64 - p0.root_position.z as f64;
        crate::assert_approx!(forward, it.speed * it.duration(), 0.05);
        let traj = back.root_trajectory(it.clip).unwrap();
        assert_eq!(traj.len(), back.clips[it.clip].frames);
        assert_eq!(back.foot_contacts(it.clip).unwrap().len(), traj.len());
        assert!(back.interval_pose(999, 0.0).is_err());
        assert!(back.interval_pose(0, f64::NAN).is_err());
    }

    /// The schema in docs/ names every field the builder writes, and requires what it must.
    #[test]
    fn schema_matches_the_written_document() {
        let Some((db, _, _)) = kaykit() else { return };
        let schema_path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../docs/schemas/stride-motion-db.schema.json");
        let schema: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(schema_path).unwrap()).unwrap();
        let doc: serde_json::Value = serde_json::from_str(&db.to_json()).unwrap();
        let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
        let props = &schema["properties"];
        for k in keys(&doc) {
            assert!(props.get(&k).is_some(), "top-level '{k}' missing from the schema");
        }
        for r in schema["required"].as_array().unwrap() {
            assert!(
                doc.get(r.as_str().unwrap()).is_some(),
                "required '{r}' not written"
            );
        }
        let interval_props = &props["intervals"]["items"]["properties"];
        for k in keys(&doc["intervals"][0]) {
            assert!(
                interval_props.get(&k).is_some(),
                "interval '{k}' missing from the schema"
            );
        }
        let clip_props = &props["clips"]["items"]["properties"];
        for k in keys(&doc["clips"][0]) {
            assert!(clip_props.get(&k).is_some(), "clip '{k}' missing from the schema");
        }
    }

    /// The reader without the shared files: a database written and read back is the same, and
    /// a damaged one is refused with the field's path.
    #[cfg_attr(not(target_family = "wasm"), test)]
    #[cfg_attr(target_family = "wasm", wasm_bindgen_test::wasm_bindgen_test)]
    fn the_reader_round_trips_and_names_bad_fields() {
        let db = crate::policy::synthetic_db::synthetic_db(2, 3, 3, 4);
        let json = db.to_json();
        let back = MotionDb::from_json(&json).unwrap();
        assert_eq!(back.to_json(), json);
        assert_eq!(back.intervals, db.intervals);
        assert_eq!(back.skeleton, db.skeleton);
        let good: serde_json::Value = serde_json::from_str(&json).unwrap();
        let refused = |edit: &dyn Fn(&mut serde_json::Value)| {
            let mut v = good.clone();
            edit(&mut v);
            MotionDb::from_json(&v.to_string())
                .unwrap_err()
                .message()
                .to_string()
        };
        assert_eq!(
            refused(&|v| v["intervals"][1]["speed"] = "x".into()),
            "motion database: intervals[1].speed: expected a number, found a string"
        );
        assert_eq!(
            refused(&|v| v["k"] = (-1).into()),
            "motion database: k: expected a non-negative integer, found -1"
        );
        assert_eq!(
            refused(&|v| {
                v.as_object_mut().unwrap().remove("skeleton");
            }),
            "motion database: missing field `skeleton`"
        );
        assert_eq!(
            refused(&|v| v["skeleton"]["joints"][0]["name"] = 3.into()),
            "motion database: skeleton.joints[0].name: expected a string, found a number"
        );
        assert!(refused(&|v| v["source"]["kind"] = "fbx".into()).starts_with(
            "motion database: source.kind: unknown variant `fbx`, expected one of `glb`, `gltf`, `bvh`"
        ));
        // Members it does not know are ignored, as before (the format has no `deny_unknown_fields`).
        let mut extra = good.clone();
        extra["comment"] = "made by hand".into();
        assert!(MotionDb::from_json(&extra.to_string()).is_ok());
    }

    #[test]
    fn loading_rejects_bad_documents() {
        let Some((db, _, _)) = kaykit() else { return };
        let good: serde_json::Value = serde_json::from_str(&db.to_json()).unwrap();
        let check = |edit: &dyn Fn(&mut serde_json::Value), needle: &str| {
            let mut v = good.clone();
            edit(&mut v);
            let e = MotionDb::from_json(&v.to_string()).unwrap_err();
            assert!(e.message().contains(needle), "expected '{needle}' in: {e}");
        };
        check(&|v| v["format"] = "other".into(), "format");
        check(&|v| v["version"] = 2.into(), "version 2");
        check(
            &|v| v["intervals"][0]["neighbors"][0]["id"] = 9999.into(),
            "out of range",
        );
        check(
            &|v| v["intervals"][1]["neighbors"][0]["id"] = 1.into(),
            "own neighbour",
        );
        check(&|v| v["intervals"][0]["clip"] = 77.into(), "clip 77");
        check(
            &|v| v["intervals"][0]["neighbors"][0]["weight"] = "x".into(),
            "motion database: intervals[0].neighbors[0].weight: expected a number, found a string",
        );
        check(
            &|v| {
                v["intervals"][0].as_object_mut().unwrap().remove("contact");
            },
            "motion database: intervals[0]: missing field `contact`",
        );
        check(
            &|v| v["intervals"][0]["contact"] = "hop".into(),
            "intervals[0].contact: unknown variant `hop`, expected one of `left_stance`",
        );
        check(
            &|v| v["skeleton"]["joints"][0]["bind_rotation"] = serde_json::json!([0, 0, 1]),
            "skeleton.joints[0].bind_rotation: expected an array of 4 numbers, found 3 elements",
        );
        check(
            &|v| v["manifest"] = serde_json::json!({"clips": {"walk": {"speed": 1, "pace": 2}}}),
            "manifest.clips.walk: unknown field `pace`",
        );
        let json = db.to_json();
        for cut in [0, 1, json.len() / 2, json.len() - 2] {
            assert!(MotionDb::from_json(&json[..cut]).is_err());
        }
    }

    #[test]
    fn other_shared_files() {
        let build = |rel: &str| {
            let (bytes, path) = shared_file(rel)?;
            Some(MotionDb::build_from_bytes(
                &bytes,
                &path,
                None,
                &BuildOptions::default(),
            ))
        };
        let Some(fox) = build("khronos-fox/Fox.glb") else {
            return;
        };
        assert!(fox.unwrap_err().message().contains("not a humanoid"));
        let knight = build("kaykit-character-animations-cc0/Knight.glb")
            .unwrap()
            .unwrap_err();
        assert!(knight.message().contains("no locomotion"), "{knight}");
        let (cesium, _) = build("khronos-cesiumman/CesiumMan.glb").unwrap().unwrap();
        assert_eq!(cesium.intervals.len(), 2);
        if cfg!(feature = "bvh") {
            let (cmu, _) = build("cmu-mocap-131-start-walk-stop/131_01.bvh")
                .unwrap()
                .unwrap();
            assert!(cmu.intervals.len() >= 8, "{} intervals", cmu.intervals.len());
            assert!(cmu.intervals.iter().all(|i| i.speed < 2.5));
            assert_eq!(cmu.clip_info[0].root_motion, RootMotionSource::Clip);
        } else {
            let e = build("cmu-mocap-131-start-walk-stop/131_01.bvh")
                .unwrap()
                .unwrap_err();
            assert!(
                e.message().contains("BVH import is not part of this build"),
                "{e}"
            );
        }
        let (robot, _) = build("threejs-robotexpressive/RobotExpressive.glb")
            .unwrap()
            .unwrap();
        assert!(robot.clip_info.iter().any(|c| c.name == "Walking"));
    }

    #[test]
    fn manifest_speed_cuts_and_skip() {
        let Some((bytes, path)) = shared_file("kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb")
        else {
            return;
        };
        let manifest = Manifest::from_json(
            r#"{"only_listed": true, "transition_time": 0.3, "clips": {
                "Walking_A": {"speed": 1.2, "turn_rate": 30},
                "Running_A": {"cuts": [0.0, 0.4, 0.8]},
                "Walking_B": {"skip": true}}}"#,
        )
        .unwrap();
        let options = BuildOptions {
            manifest,
            ..BuildOptions::default()
        };
        let (db, report) = MotionDb::build_from_bytes(&bytes, &path, None, &options).unwrap();
        assert_eq!(db.transition_time, 0.3);
        let names: Vec<&str> = db.clip_info.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["Running_A", "Walking_A"]);
        let run: Vec<_> = db.intervals.iter().filter(|i| i.clip == 0).collect();
        assert_eq!(run.len(), 2);
        assert_eq!((run[0].start, run[0].end), (0.0, 0.4));
        for it in db.intervals.iter().filter(|i| i.clip == 1) {
            crate::assert_approx!(it.speed, 1.2, 0.05);
            crate::assert_approx!(it.turn_rate, 30.0, 3.0);
        }
        assert!(report
            .clips
            .iter()
            .any(|c| c.reason.as_deref() == Some("skipped by the manifest")));
        let bad = Manifest::from_json(r#"{"clips": {"x": {"cuts": [0.5, 0.2]}}}"#).unwrap_err();
        assert!(bad.message().contains("increasing"));
        assert!(Manifest::from_json(r#"{"clipz": {}}"#).is_err());
    }
}

impl ToJson for ContactPhase {
    fn write_json(&self, w: &mut JsonWriter) {
        w.str(match self {
            ContactPhase::LeftStance => "left_stance",
            ContactPhase::RightStance => "right_stance",
            ContactPhase::DoubleSupport => "double_support",
            ContactPhase::Flight => "flight",
        });
    }
}

impl ToJson for Neighbor {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("id", &self.id);
        w.field("cost", &self.cost);
        w.field("weight", &self.weight);
        w.end_object();
    }
}

impl ToJson for Interval {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("id", &self.id);
        w.field("clip", &self.clip);
        w.field("start", &self.start);
        w.field("end", &self.end);
        w.field("contact", &self.contact);
        w.field("speed", &self.speed);
        w.field("turn_rate", &self.turn_rate);
        w.field("heading_change", &self.heading_change);
        w.field("neighbors", &self.neighbors);
        w.end_object();
    }
}

impl ToJson for SourceInfo {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("file", &self.file);
        w.field("kind", &self.kind);
        w.field("fps", &self.fps);
        w.end_object();
    }
}

impl ToJson for ClipInfo {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("name", &self.name);
        w.field("source_index", &self.source_index);
        w.field("fps", &self.fps);
        w.field("frames", &self.frames);
        w.field("duration", &self.duration);
        w.field("looping", &self.looping);
        w.field("root_motion", &self.root_motion);
        w.end_object();
    }
}

/// The document: everything but the clip samples and analyses, which live in the source file.
impl ToJson for MotionDb {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("format", &self.format);
        w.field("version", &self.version);
        w.field("source", &self.source);
        w.field("manifest", &self.manifest);
        w.field("skeleton", &self.skeleton);
        w.field("clips", &self.clip_info);
        w.field("k", &self.k);
        w.field("samples", &self.samples);
        w.field("transition_time", &self.transition_time);
        w.field("root_weight", &self.root_weight);
        w.field("joint_weights", &self.joint_weights);
        w.field("intervals", &self.intervals);
        w.end_object();
    }
}
