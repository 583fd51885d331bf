//! The default character's clip list: idle; walks at 0.8, 1.3 and 1.8 m/s, jog 2.5, run 3.5
//! and sprint 6.0, each straight and turning left and right at two rates; start and stop;
//! turns in place. Names encode the parameters (`walk_1.3_turn_left_30`), and each clip
//! carries the same parameters as glTF `extras`.

use serde_json::json;

use super::gait::{GaitSynthesizer, IDLE_PERIOD};
use super::gait_params::GaitParams;
use super::humanoid::humanoid_skeleton;
use super::mannequin_mesh::mannequin_mesh;
use super::trajectory::RootProfile;
use crate::io::glb_writer::{write_glb, GlbClip};
use crate::motion::clip::Clip;

/// Frame rate of every synthesised clip.
pub const FPS: f32 = 30.0;

/// The gaits: name, speed (m/s), turn rates (deg/s) and whole cycles per clip.
const GAITS: [(&str, f64, [f64; 2], usize); 6] = [
    ("walk", 0.8, [30.0, 60.0], 2),
    ("walk", 1.3, [30.0, 60.0], 2),
    ("walk", 1.8, [30.0, 60.0], 2),
    ("jog", 2.5, [30.0, 60.0], 2),
    ("run", 3.5, [30.0, 60.0], 2),
    ("sprint", 6.0, [10.0, 20.0], 2),
];
/// The walk that start, stop and the database's transitions are built around (m/s).
const START_STOP_SPEED: f64 = 1.3;
/// Angle (deg) and duration (s) of the turns in place.
const TURN_IN_PLACE_DEG: f64 = 90.0;
const TURN_IN_PLACE_S: f64 = 1.6;

/// One clip's parameters, also written to its glTF `extras`.
#[derive(Debug, Clone, PartialEq)]
pub struct ClipInfo {
    pub name: String,
    /// `idle`, `walk`, `jog`, `run`, `sprint`, `start`, `stop` or `turn_in_place`.
    pub gait: String,
    /// Steady speed (m/s): of the gait, or the walk a start reaches / a stop leaves.
    pub speed: f64,
    /// Steady turn rate (deg/s, positive = left); for turns in place, the mean rate.
    pub turn_rate: f64,
    /// Planned heading change over the clip (deg).
    pub heading_change: f64,
    pub looping: bool,
    /// Whole gait cycles in a looping clip (0 otherwise).
    pub cycles: usize,
    /// Seconds of the steady part (start..end) where speed and turn rate hold.
    pub steady: (f64, f64),
}

impl ClipInfo {
    pub fn extras(&self) -> serde_json::Value {
        json!({
            "gait": self.gait,
            "speed": self.speed,
            "turn_rate": self.turn_rate,
            "heading_change": self.heading_change,
            "loop": self.looping,
            "cycles": self.cycles,
            "steady_start": self.steady.0,
            "steady_end": self.steady.1,
        })
    }
}

/// Frames per gait cycle at `speed`, rounded so a loop is a whole number of frames.
fn cycle_frames(speed: f64) -> usize {
    (GaitParams::for_speed(speed).cycle_duration() * FPS as f64)
        .round()
        .max(2.0) as usize
}

fn frames_for(duration: f64) -> usize {
    (duration * FPS as f64).round() as usize + 1
}

fn speed_label(speed: f64) -> String {
    format!("{speed:.1}")
}

/// Synthesises one clip: the profile over enough time, cut to `duration` seconds.
fn synthesize(info: ClipInfo, profile: RootProfile, duration: f64) -> (Clip, ClipInfo) {
    let synth = GaitSynthesizer::new(profile, duration);
    let clip = synth.clip(&info.name, frames_for(duration), FPS, info.looping);
    (clip, info)
}

fn steady_clip(gait: &str, speed: f64, turn_deg: f64, cycles: usize) -> (Clip, ClipInfo) {
    let frames = cycle_frames(speed);
    let name = match turn_deg {
        t if t > 0.0 => format!("{gait}_{}_turn_left_{}", speed_label(speed), t.round()),
        t if t < 0.0 => format!("{gait}_{}_turn_right_{}", speed_label(speed), (-t).round()),
        _ => format!("{gait}_{}", speed_label(speed)),
    };
    let duration = (cycles * frames) as f64 / FPS as f64;
    let profile = RootProfile::Steady {
        speed,
        turn_rate: turn_deg.to_radians(),
        cycle_frames: frames,
        fps: FPS as f64,
    };
    let info = ClipInfo {
        name,
        gait: gait.to_string(),
        speed,
        turn_rate: turn_deg,
        heading_change: turn_deg * duration,
        looping: true,
        cycles,
        steady: (0.0, duration),
    };
    synthesize(info, profile, duration)
}

fn idle_clip() -> (Clip, ClipInfo) {
    let info = ClipInfo {
        name: "idle".into(),
        gait: "idle".into(),
        speed: 0.0,
        turn_rate: 0.0,
        heading_change: 0.0,
        looping: true,
        cycles: 1,
        steady: (0.0, IDLE_PERIOD),
    };
    synthesize(info, RootProfile::Idle, IDLE_PERIOD)
}

fn start_clip() -> (Clip, ClipInfo) {
    let (rest, ramp) = (0.4, 1.2);
    let frames = cycle_frames(START_STOP_SPEED);
    let profile = RootProfile::Start {
        rest,
        ramp,
        speed: START_STOP_SPEED,
        cycle_frames: frames,
        fps: FPS as f64,
    };
    // End at the left touchdown one whole cycle after the speed is reached, the phase where
    // the steady walk clips begin.
    let probe = GaitSynthesizer::new(profile, rest + ramp + 4.0);
    let traj = &probe.trajectory;
    let end_phase = traj.sample(rest + ramp).phase.ceil() + 1.0;
    let end = traj.time_at_phase(end_phase);
    let steady_from = traj.time_at_phase(end_phase - 1.0);
    let duration = (end * FPS as f64).round() / FPS as f64;
    let info = ClipInfo {
        name: "start_walk".into(),
        gait: "start".into(),
        speed: START_STOP_SPEED,
        turn_rate: 0.0,
        heading_change: 0.0,
        looping: false,
        cycles: 0,
        steady: (steady_from, duration),
    };
    synthesize(info, profile, duration)
}

fn stop_clip() -> (Clip, ClipInfo) {
    let frames = cycle_frames(START_STOP_SPEED);
    let steady = frames as f64 / FPS as f64;
    let profile = RootProfile::Stop {
        steady,
        ramp: 1.0,
        speed: START_STOP_SPEED,
        cycle_frames: frames,
        fps: FPS as f64,
    };
    let probe = GaitSynthesizer::new(profile, steady + 4.0);
    // Stand for a moment after the feet close.
    let duration = ((probe.trajectory.gait_end + 0.5) * FPS as f64).round() / FPS as f64;
    let info = ClipInfo {
        name: "stop_walk".into(),
        gait: "stop".into(),
        speed: START_STOP_SPEED,
        turn_rate: 0.0,
        heading_change: 0.0,
        looping: false,
        cycles: 0,
        steady: (0.0, steady),
    };
    synthesize(info, profile, duration)
}

fn turn_in_place_clip(left: bool) -> (Clip, ClipInfo) {
    let angle = if left {
        TURN_IN_PLACE_DEG
    } else {
        -TURN_IN_PLACE_DEG
    };
    let rest = 0.3;
    let profile = RootProfile::TurnInPlace {
        rest,
        duration: TURN_IN_PLACE_S,
        angle: angle.to_radians(),
    };
    let probe = GaitSynthesizer::new(profile, rest + TURN_IN_PLACE_S + 3.0);
    let duration = ((probe.trajectory.gait_end + 0.4) * FPS as f64).round() / FPS as f64;
    let direction = if left { "left" } else { "right" };
    let info = ClipInfo {
        name: format!("turn_in_place_{direction}_{}", TURN_IN_PLACE_DEG.round()),
        gait: "turn_in_place".into(),
        speed: 0.0,
        turn_rate: angle / TURN_IN_PLACE_S,
        heading_change: angle,
        looping: false,
        cycles: 0,
        steady: (rest, rest + TURN_IN_PLACE_S),
    };
    synthesize(info, profile, duration)
}

/// Every clip of the default character, in a fixed order.
pub fn default_clips() -> Vec<(Clip, ClipInfo)> {
    let mut clips = vec![idle_clip()];
    for (gait, speed, rates, cycles) in GAITS {
        clips.push(steady_clip(gait, speed, 0.0, cycles));
        for rate in rates {
            clips.push(steady_clip(gait, speed, rate, cycles));
            clips.push(steady_clip(gait, speed, -rate, cycles));
        }
    }
    clips.push(start_clip());
    clips.push(stop_clip());
    clips.push(turn_in_place_clip(true));
    clips.push(turn_in_place_clip(false));
    clips
}

/// The default character (skeleton, mannequin) with `clips` as GLB bytes.
pub fn character_glb(clips: &[(Clip, ClipInfo)]) -> crate::Result<Vec<u8>> {
    let skeleton = humanoid_skeleton();
    let mesh = mannequin_mesh();
    let clips: Vec<GlbClip> = clips
        .iter()
        .map(|(clip, info)| GlbClip {
            extras: info.extras(),
            clip: clip.clone(),
        })
        .collect();
    write_glb(&skeleton, &mesh, &clips)
}

/// The whole default character with [`default_clips`] as GLB bytes: what `stride assets`
/// writes to `public/models/character.glb`.
pub fn default_character_glb() -> crate::Result<Vec<u8>> {
    character_glb(&default_clips())
}

#[cfg(test)]
mod tests {
    use std::sync::OnceLock;

    use super::super::clip_metrics::ClipMetrics;
    use super::*;
    use stride_test::stride_test;

    /// The library is synthesised once for all tests (it takes a moment in debug builds).
    fn library() -> &'static [(Clip, ClipInfo)] {
        static LIBRARY: OnceLock<Vec<(Clip, ClipInfo)>> = OnceLock::new();
        LIBRARY.get_or_init(default_clips)
    }

    fn glb() -> &'static [u8] {
        static GLB: OnceLock<Vec<u8>> = OnceLock::new();
        GLB.get_or_init(|| default_character_glb().unwrap())
    }

    #[stride_test]
    fn every_clip_is_valid_with_unique_parameter_names() {
        let clips = library();
        let mut names: Vec<&str> = clips.iter().map(|(c, _)| c.name.as_str()).collect();
        for expected in [
            "idle",
            "walk_0.8",
            "walk_1.3",
            "walk_1.8",
            "jog_2.5",
            "run_3.5",
            "sprint_6.0",
            "walk_1.3_turn_left_30",
            "run_3.5_turn_right_60",
            "sprint_6.0_turn_left_20",
            "start_walk",
            "stop_walk",
            "turn_in_place_left_90",
            "turn_in_place_right_90",
        ] {
            assert!(names.contains(&expected), "missing clip {expected}");
        }
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), clips.len());
        for (clip, info) in clips {
            clip.validate().unwrap();
            assert_eq!(clip.fps, FPS);
            assert_eq!(clip.joint_count, humanoid_skeleton().len());
            assert_eq!(clip.looping, info.looping);
        }
    }

    #[stride_test]
    fn stance_feet_stay_planted_within_a_centimetre() {
        let skeleton = humanoid_skeleton();
        for (clip, info) in library() {
            let m = ClipMetrics::measure(&skeleton, clip);
            assert!(
                m.max_skate < 0.01,
                "{}: foot-skate {:.4} m",
                clip.name,
                m.max_skate
            );
            // Whole cycles: at least two steps (a contact of each foot).
            if info.cycles > 0 && info.gait != "idle" {
                assert!(
                    m.contacts >= 2 * info.cycles,
                    "{}: {} contacts",
                    clip.name,
                    m.contacts
                );
            }
        }
    }

    #[stride_test]
    fn loops_end_in_their_first_pose_moved_by_the_root_motion() {
        for (clip, info) in library().iter().filter(|(_, i)| i.looping) {
            let last = clip.frames - 1;
            for j in 1..clip.joint_count {
                let (a, b) = (clip.rotation(0, j), clip.rotation(last, j));
                assert!(
                    a.dot(b).abs() > 1.0 - 1e-6,
                    "{}: joint {j} does not close the loop",
                    clip.name
                );
            }
            let (h0, h1) = (clip.translation(0, 0), clip.translation(last, 0));
            crate::assert_approx!(h0.y, h1.y, 1e-4);
            // The root turned by the clip's heading change and nothing else.
            let turn = glam::Quat::from_rotation_y(info.heading_change.to_radians() as f32);
            let expected = turn * clip.rotation(0, 0);
            assert!(
                expected.dot(clip.rotation(last, 0)).abs() > 1.0 - 1e-5,
                "{}: root rotation",
                clip.name
            );
        }
    }

    #[stride_test]
    fn the_skate_measure_catches_a_sliding_foot() {
        let skeleton = humanoid_skeleton();
        let (walk, _) = library().iter().find(|(c, _)| c.name == "walk_1.3").unwrap();
        let mut sliding = walk.clone();
        // Drag the whole body (feet included) 3 mm per frame sideways.
        for f in 0..sliding.frames {
            sliding.translations[f * sliding.joint_count].x += 0.003 * f as f32;
        }
        let m = ClipMetrics::measure(&skeleton, &sliding);
        assert!(m.max_skate > 0.01, "skate {} not detected", m.max_skate);
    }

    #[stride_test]
    fn measured_speed_and_turn_rate_match_the_names() {
        let skeleton = humanoid_skeleton();
        for (clip, info) in library() {
            let m = ClipMetrics::measure(&skeleton, clip);
            match info.gait.as_str() {
                "idle" => assert!(
                    m.speed < 0.05 && m.heading_change.abs() < 0.5,
                    "{}: {m:?}",
                    clip.name
                ),
                "turn_in_place" => {
                    assert!(
                        (m.heading_change as f64 - info.heading_change).abs() < 0.05 * 90.0,
                        "{m:?}"
                    );
                    assert!(m.speed < 0.1, "{}: drifts at {} m/s", clip.name, m.speed);
                }
                "start" | "stop" => {
                    // The steady part walks at the named speed; the other end stands still.
                    let (a, b) = info.steady;
                    let (fa, fb) = (
                        (a * FPS as f64).ceil() as usize,
                        (b * FPS as f64).floor() as usize,
                    );
                    let part = slice_frames(clip, fa, fb.min(clip.frames - 1));
                    let steady = ClipMetrics::measure(&skeleton, &part);
                    assert!(
                        (steady.speed as f64 - info.speed).abs() < 0.05 * info.speed,
                        "{}: {steady:?}",
                        clip.name
                    );
                    let rest = if info.gait == "start" {
                        clip.translation(0, 0) - clip.translation(6, 0)
                    } else {
                        clip.translation(clip.frames - 1, 0) - clip.translation(clip.frames - 7, 0)
                    };
                    assert!(rest.x.hypot(rest.z) < 0.02, "{}: not at rest", clip.name);
                }
                _ => {
                    let tolerance = 0.05 * info.speed;
                    assert!(
                        (m.speed as f64 - info.speed).abs() < tolerance,
                        "{}: speed {}",
                        clip.name,
                        m.speed
                    );
                    let rate_tolerance = (0.05 * info.turn_rate.abs()).max(0.5);
                    assert!(
                        (m.turn_rate as f64 - info.turn_rate).abs() < rate_tolerance,
                        "{}: turn rate {}",
                        clip.name,
                        m.turn_rate
                    );
                }
            }
        }
    }

    /// Frames `a..=b` of `clip` as a clip of their own.
    fn slice_frames(clip: &Clip, a: usize, b: usize) -> Clip {
        let n = clip.joint_count;
        Clip {
            frames: b + 1 - a,
            rotations: clip.rotations[a * n..(b + 1) * n].to_vec(),
            translations: clip.translations[a * n..(b + 1) * n].to_vec(),
            ..clip.clone()
        }
    }

    #[stride_test]
    fn the_body_leans_into_turns_and_forward_with_speed() {
        let clip = |name: &str| &library().iter().find(|(c, _)| c.name == name).unwrap().0;
        // Mean sideways tilt of the hips' up axis: +X (left) in a left turn.
        let tilt = |c: &Clip| {
            (0..c.frames)
                .map(|f| {
                    let q = c.rotation(f, 0);
                    let (s, co) = super::super::clip_metrics::heading_of(q).sin_cos();
                    let up = q * glam::Vec3::Y;
                    // The left axis of the heading frame is (cos, 0, -sin).
                    up.x * co - up.z * s
                })
                .sum::<f32>()
                / c.frames as f32
        };
        assert!(tilt(clip("walk_1.3_turn_left_60")) > 0.05);
        assert!(tilt(clip("walk_1.3_turn_right_60")) < -0.05);
        assert!(tilt(clip("walk_1.3_turn_left_60")) > tilt(clip("walk_1.3_turn_left_30")));
        // Chest forward lean grows with speed.
        let lean = |c: &Clip| {
            let skeleton = humanoid_skeleton();
            let n = c.joint_count;
            let world =
                super::super::humanoid::world_transforms(&skeleton, &c.rotations[..n], &c.translations[..n]);
            let up = world[super::super::humanoid::joint::CHEST].1 * glam::Vec3::Y;
            up.z
        };
        assert!(lean(clip("sprint_6.0")) > lean(clip("run_3.5")));
        assert!(lean(clip("run_3.5")) > lean(clip("walk_0.8")));
    }

    #[stride_test]
    fn arms_swing_against_the_legs() {
        use super::super::humanoid::joint;
        let (clip, _) = library().iter().find(|(c, _)| c.name == "walk_1.3").unwrap();
        let skeleton = humanoid_skeleton();
        let n = clip.joint_count;
        let mut correlation = 0.0f32;
        for f in 0..clip.frames {
            let world = super::super::humanoid::world_transforms(
                &skeleton,
                &clip.rotations[f * n..(f + 1) * n],
                &clip.translations[f * n..(f + 1) * n],
            );
            let hips = world[0].0;
            // Forward offsets of the left hand and the left ankle from the hips.
            correlation += (world[joint::LEFT_HAND].0.z - hips.z) * (world[joint::LEFT_FOOT].0.z - hips.z);
        }
        assert!(correlation < 0.0, "left hand moves with the left foot");
    }

    #[stride_test]
    fn generation_is_deterministic_and_under_a_megabyte() {
        let again = default_character_glb().unwrap();
        assert!(again == glb(), "two generations differ");
        assert!(glb().len() < 1_000_000, "{} bytes", glb().len());
    }

    #[stride_test]
    fn the_character_loads_with_the_gltf_crate() {
        let (doc, buffers, _) = gltf::import_slice(glb()).unwrap();
        let skin = doc.skins().next().unwrap();
        let names: Vec<&str> = skin.joints().filter_map(|j| j.name()).collect();
        assert_eq!(names.len(), humanoid_skeleton().len());
        assert_eq!(names[0], "hips");
        let reader = skin.reader(|b| Some(&buffers[b.index()]));
        assert_eq!(reader.read_inverse_bind_matrices().unwrap().count(), names.len());
        let mesh = doc.meshes().next().unwrap();
        for primitive in mesh.primitives() {
            let bounds = primitive.bounding_box();
            assert!(bounds.min[1] > -0.01 && bounds.max[1] > 1.7);
            assert!(primitive.get(&gltf::Semantic::Joints(0)).is_some());
            assert!(primitive.get(&gltf::Semantic::Weights(0)).is_some());
        }
        assert_eq!(doc.animations().count(), library().len());
        for animation in doc.animations() {
            let extras: serde_json::Value =
                serde_json::from_str(animation.extras().as_ref().unwrap().get()).unwrap();
            assert!(
                extras["speed"].is_number() && extras["turn_rate"].is_number() && extras["loop"].is_boolean()
            );
            let translation = animation.channels().find(|c| {
                c.target().node().index() == 0
                    && c.target().property() == gltf::animation::Property::Translation
            });
            let moves = extras["speed"].as_f64().unwrap() > 0.0;
            assert!(
                !moves || translation.is_some(),
                "{:?} has no root motion",
                animation.name()
            );
        }
    }

    /// "The generated files are reproduced exactly by the command": the committed asset is
    /// byte for byte what the generator makes now. The file is compiled into the test, so the
    /// WebAssembly run checks that the browser build generates the very same bytes.
    #[stride_test]
    fn committed_character_matches_the_generator() {
        let committed: &[u8] = include_bytes!("../../../../../public/models/character.glb");
        let generated = glb();
        let first_difference = committed.iter().zip(generated).position(|(a, b)| a != b);
        assert!(
            committed == generated,
            "public/models/character.glb is stale ({} bytes committed, {} generated, first difference at byte \
             {first_difference:?}): run `stride assets` from the repository root",
            committed.len(),
            generated.len()
        );
    }
}
