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
use super::intervals::interpolate;
use super::manifest::Manifest;
use super::prepare::prepare;
use super::root_motion::RootMotionSource;
use super::similarity::{StartFrame, DEFAULT_ROOT_WEIGHT, DEFAULT_SAMPLES};
use super::skeleton::Skeleton;
use super::source::{ImportedMotion, SourceKind, DEFAULT_FPS};
use super::synthesize::{Synthesized, MAX_VARIANTS_PER_CLIP};
use crate::io::import::{file_name, import, import_set, SourceFile};
use crate::io::json_path::JsonPath;
use crate::io::json_reader::{FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};

pub use super::types::{ContactPhase, Interval, Neighbor};

pub const MOTION_DB_FORMAT: &str = "stride-motion-db";
pub const MOTION_DB_VERSION: u32 = 1;
/// K of the paper's K nearest neighbours.
pub const DEFAULT_K: usize = 6;
/// Crossfade duration between two intervals, seconds.
pub const DEFAULT_TRANSITION_TIME: f64 = 0.2;
/// Largest K and sample count accepted (guards against absurd arguments).
pub const MAX_K: usize = 64;
pub const MAX_SAMPLES: usize = 64;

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
    /// Every file of a set built from several (`file` is the first), in the order their clips
    /// follow; empty for a database of one file.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub files: Vec<String>,
}

impl SourceInfo {
    /// The names of the files the clips come from, in order.
    pub fn file_names(&self) -> Vec<&str> {
        if self.files.is_empty() {
            vec![self.file.as_str()]
        } else {
            self.files.iter().map(String::as_str).collect()
        }
    }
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
    /// Made by the build from the source clip `source_index` (`motion/synthesize.rs`); made
    /// again the same way when the source is attached.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub synthesized: Option<Synthesized>,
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

impl FromJson for SourceInfo {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::new(value, at)?;
        Ok(SourceInfo {
            file: o.field("file")?,
            kind: o.field("kind")?,
            fps: o.field("fps")?,
            files: o.field_or_default("files")?,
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
            synthesized: o.field_or_default("synthesized")?,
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
            files: Vec::new(),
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

impl MotionDb {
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
        // Each clip of the source file once, and each of its synthesized variants once:
        // attaching copies one clip's samples per entry, and one clip listed 30,000 times made
        // gigabytes of copies. A file clip has at most the synthesizer's rates as variants.
        // The first clip listed again, and where it was listed first: the clips in the order of
        // what they list (a stable sort of indices: a map's code was 1-2 KB of the module).
        let key = |c: usize| {
            let info = &self.clip_info[c];
            (info.source_index, info.synthesized.map(|s| s.key()))
        };
        let order = crate::geometry::sort::stable_order(self.clip_info.len(), &|a, b| key(a).cmp(&key(b)));
        let again = order
            .windows(2)
            .filter(|w| key(w[0]) == key(w[1]))
            .map(|w| (w[1], w[0]))
            .min();
        if let Some((c, first)) = again {
            let info = &self.clip_info[c];
            crate::bail!(
                "motion database: clips[{c}] ('{}') has the source_index {} of clips[{first}]: each clip of the file (and each synthesized variant) is listed once",
                info.name,
                info.source_index
            );
        }
        let variants = self.clip_info.iter().filter(|i| i.synthesized.is_some()).count();
        let originals = self.clip_info.len() - variants;
        if variants > originals.max(1) * MAX_VARIANTS_PER_CLIP {
            crate::bail!(
                "motion database: {variants} synthesized clips from {originals} file clips (at most {MAX_VARIANTS_PER_CLIP} each)"
            );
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
    /// clip samples and per-frame analysis. Fails if the file does not match the database. A
    /// database built from several files needs [`MotionDb::attach_sources`].
    pub fn attach_source(&mut self, bytes: &[u8], base_dir: Option<&std::path::Path>) -> crate::Result<()> {
        if !self.source.files.is_empty() {
            crate::bail!(
                "the database was built from {} files ({}): give every one of them",
                self.source.files.len(),
                self.source.files.join(", ")
            );
        }
        let imported = import(bytes, self.source.kind, base_dir, self.source.fps)
            .map_err(|e| e.context(&self.source.file))?;
        self.attach_imported(&imported)
    }

    /// [`MotionDb::attach_source`] for a database of one file or of several: each file the
    /// database names is found among `files` by its file name (order does not matter); one file
    /// given for a one-file database is taken whatever its name.
    pub fn attach_sources(&mut self, files: &[SourceFile<'_>]) -> crate::Result<()> {
        if self.source.files.is_empty() {
            let [one] = files else {
                crate::bail!(
                    "the database was built from one file ({}), {} given",
                    self.source.file,
                    files.len()
                );
            };
            return self.attach_source(one.bytes, one.base_dir);
        }
        let mut ordered = Vec::with_capacity(self.source.files.len());
        for want in &self.source.files {
            let Some(f) = files.iter().find(|f| file_name(f.name) == want.as_str()) else {
                crate::bail!(
                    "{want}: one of the database's source files ({}) is not among those given",
                    self.source.files.join(", ")
                );
            };
            ordered.push(*f);
        }
        if let Some(extra) = files
            .iter()
            .find(|f| !self.source.files.iter().any(|w| w.as_str() == file_name(f.name)))
        {
            crate::bail!(
                "{}: not one of the database's source files ({})",
                file_name(extra.name),
                self.source.files.join(", ")
            );
        }
        let imported = import_set(&ordered, self.source.fps)?;
        self.attach_imported(&imported)
    }

    pub(crate) fn attach_imported(&mut self, imported: &ImportedMotion) -> crate::Result<()> {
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
        let (prepared, _) = prepare(imported, &self.manifest, &map);
        let mut clips = Vec::with_capacity(self.clip_info.len());
        let mut analyses = Vec::with_capacity(self.clip_info.len());
        for info in &self.clip_info {
            let Some(p) = prepared.iter().find(|p| p.info.source_index == info.source_index) else {
                crate::bail!("{}: clip '{}' is missing", self.source.file, info.name);
            };
            if let Some(synth) = info.synthesized {
                let idle = match synth.idle_index {
                    Some(i) => match prepared.iter().find(|p| p.info.source_index == i) {
                        Some(idle) => Some(idle),
                        None => crate::bail!(
                            "{}: the idle clip {i} of '{}' is missing",
                            self.source.file,
                            info.name
                        ),
                    },
                    None => None,
                };
                let clip = synth.make(&p.clip, idle.map(|i| &i.clip), &imported.skeleton, &map)?;
                if clip.name != info.name || clip.frames != info.frames {
                    crate::bail!(
                        "{}: synthesized clip '{}' came out as '{}' with {} frames, the database expects {}",
                        self.source.file,
                        info.name,
                        clip.name,
                        clip.frames,
                        info.frames
                    );
                }
                analyses.push(super::build::synthesized_analysis(
                    &synth,
                    &clip,
                    p,
                    idle,
                    &imported.skeleton,
                    &map,
                )?);
                clips.push(clip);
                continue;
            }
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

    /// Parses a database and attaches its source files in one go ([`MotionDb::attach_sources`]).
    pub fn load_set(json: &str, files: &[SourceFile<'_>]) -> crate::Result<MotionDb> {
        let mut db = MotionDb::from_json(json)?;
        db.attach_sources(files)?;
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

    /// [`Self::successor`] of every interval.
    pub fn successors(&self) -> Vec<Option<usize>> {
        (0..self.intervals.len()).map(|id| self.successor(id)).collect()
    }

    /// The transitions the simulation plays, interval by interval: to what follows each of its
    /// neighbours in its clip (the neighbour itself when nothing does), in the neighbours'
    /// order; `successors` is [`Self::successors`], found once by the caller.
    pub fn played_transitions(&self, successors: &[Option<usize>]) -> Vec<Vec<usize>> {
        let n = self.intervals.len();
        let continuation = |id: usize| successors.get(id).copied().flatten().unwrap_or(id);
        self.intervals
            .iter()
            .map(|it| {
                it.neighbors
                    .iter()
                    .map(|nb| continuation(nb.id))
                    .filter(|&to| to < n)
                    .collect()
            })
            .collect()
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

impl ToJson for SourceInfo {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("file", &self.file);
        w.field("kind", &self.kind);
        w.field("fps", &self.fps);
        if !self.files.is_empty() {
            w.field("files", &self.files);
        }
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
        w.field_if_some("synthesized", &self.synthesized);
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
