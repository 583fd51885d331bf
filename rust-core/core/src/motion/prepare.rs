//! Clips made ready for the database, the same way at build time and when a database's source
//! is attached at run time: looping detected, root motion inferred or applied, headings unrolled.

use super::analysis::ClipAnalysis;
use super::classify::Classification;
use super::clip::Clip;
use super::database::ClipInfo;
use super::humanoid::HumanoidMap;
use super::manifest::{ClipManifest, Manifest};
use super::root_motion::{apply_speed, infer_from_feet_smoothed, is_in_place, RootMotionSource};
use super::source::ImportedMotion;

/// What happened to each clip during a build, for `stride motion inspect`.
#[derive(Debug, Clone, PartialEq)]
pub struct ClipOutcome {
    pub name: String,
    /// Intervals contributed; 0 with `reason` when the clip was left out.
    pub intervals: usize,
    pub reason: Option<String>,
    /// The measured class (or the manifest's), with the measures; `None` for a clip left out
    /// before it was measured (skipped by the manifest, a single pose).
    pub classification: Option<Classification>,
    /// Intervals of a kept clip left out because they travel another way than the clip.
    pub off_direction: usize,
}

/// A clip ready for interval detection.
#[derive(Debug)]
pub(crate) struct PreparedClip {
    pub(crate) clip: Clip,
    pub(crate) info: ClipInfo,
    pub(crate) analysis: ClipAnalysis,
    pub(crate) facts: ClipManifest,
    /// The clip with its stance foot planted exactly, when `clip`'s travel inferred from the
    /// feet is averaged ([`infer_from_feet_smoothed`]): contacts are found on it.
    pub(crate) planted: Option<Planted>,
}

/// A clip as inferred with its stance foot planted exactly, and its analysis (whose contacts
/// the played clip's analysis takes, and on which the clip is classified).
#[derive(Debug, Clone)]
pub(crate) struct Planted {
    pub(crate) clip: Clip,
    pub(crate) analysis: ClipAnalysis,
}

impl PreparedClip {
    /// [`Self::planted`]'s clip, or the clip itself when its root is its own.
    pub(crate) fn planted_clip(&self) -> &Clip {
        self.planted.as_ref().map_or(&self.clip, |p| &p.clip)
    }

    /// [`Self::planted`]'s analysis, or the clip's own.
    pub(crate) fn planted_analysis(&self) -> &ClipAnalysis {
        self.planted.as_ref().map_or(&self.analysis, |p| &p.analysis)
    }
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
            facts.class = m.class.or(facts.class);
            facts.include = m.include.or(facts.include);
        }
        let leave = |reason: &str| ClipOutcome {
            name: name.clone(),
            intervals: 0,
            reason: Some(reason.to_string()),
            classification: None,
            off_direction: 0,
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
        let mut planted = None;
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
            let (played, exact) = infer_from_feet_smoothed(skeleton, map, &clip);
            clip = played;
            planted = Some(exact);
            RootMotionSource::Feet
        };
        if looping {
            clip = clip.unrolled_twice();
        }
        let mut analysis = ClipAnalysis::new(skeleton, map, &clip);
        // Contacts where the stance foot is planted exactly, not under the averaged root.
        let planted = planted.map(|exact: Clip| {
            let clip = if looping { exact.unrolled_twice() } else { exact };
            let analysis = ClipAnalysis::new(skeleton, map, &clip);
            Planted { clip, analysis }
        });
        if let Some(exact) = &planted {
            analysis.contacts = exact.analysis.contacts.clone();
        }
        let info = ClipInfo {
            name: name.clone(),
            source_index: index,
            fps: clip.fps,
            frames: clip.frames,
            duration,
            looping,
            root_motion,
            synthesized: None,
        };
        outcomes.push(ClipOutcome {
            name,
            intervals: 0,
            reason: None,
            classification: None,
            off_direction: 0,
        });
        prepared.push(PreparedClip {
            clip,
            info,
            analysis,
            facts,
            planted,
        });
    }
    (prepared, outcomes)
}
