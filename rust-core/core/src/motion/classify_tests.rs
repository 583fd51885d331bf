//! Tests of the clip classifier: clips made here from a stick walker (hips, two ankles, a head)
//! whose feet are planted where a walk would plant them, and the shared characters.

use glam::{Quat, Vec3};

use super::*;
use crate::motion::build::{BuildOptions, BuildReport};
use crate::motion::database::{MotionDb, SourceInfo};
use crate::motion::manifest::{ClipManifest, Manifest};
use crate::motion::prepare::ClipOutcome;
use crate::motion::skeleton::{Joint, Skeleton};
use crate::motion::source::{ImportedClip, ImportedMotion, SourceKind};
use stride_test::stride_test;

pub(crate) const FPS: f32 = 30.0;
pub(crate) const HIPS: f32 = 0.9;
pub(crate) const STEP_S: f64 = 0.5;
pub(crate) const HALF_WIDTH: f32 = 0.1;

fn joint(name: &str, parent: Option<usize>, at: Vec3) -> Joint {
    Joint {
        name: name.into(),
        parent,
        bind_translation: at,
        bind_rotation: Quat::IDENTITY,
    }
}

/// Hips (joint 0), two ankles on the ground and a head: a leg of 0.9 m facing +Z.
pub(crate) fn skeleton() -> Skeleton {
    Skeleton {
        joints: vec![
            joint("Hips", None, Vec3::new(0.0, HIPS, 0.0)),
            joint("LeftFoot", Some(0), Vec3::new(HALF_WIDTH, -HIPS, 0.0)),
            joint("RightFoot", Some(0), Vec3::new(-HALF_WIDTH, -HIPS, 0.0)),
            joint("Head", Some(0), Vec3::new(0.0, 0.6, 0.0)),
        ],
    }
}

/// How the stick walker moves: the hips' ground position and facing yaw at time `t`, the hips
/// height, and whether the feet step (alternately, every [`STEP_S`]).
pub(crate) struct Motion {
    pub(crate) root: fn(f64) -> [f64; 2],
    pub(crate) yaw: fn(f64) -> f64,
    pub(crate) height: fn(f64) -> f64,
    pub(crate) steps: bool,
}

fn facing_left(yaw: f64) -> Vec3 {
    Vec3::new(libm::cos(yaw) as f32, 0.0, -libm::sin(yaw) as f32)
}

/// A foot's world position at `t`: planted for 1.2 steps where the root is half-way through
/// that stance (offset sideways), swinging for 0.8 steps to the next footprint, 9 cm high.
fn foot(m: &Motion, side: usize, t: f64) -> Vec3 {
    let lateral = if side == 0 { HALF_WIDTH } else { -HALF_WIDTH };
    let print = |land: f64| {
        let mid = land + 0.6 * STEP_S;
        let r = (m.root)(mid);
        Vec3::new(r[0] as f32, 0.0, r[1] as f32) + facing_left((m.yaw)(mid)) * lateral
    };
    if !m.steps {
        return print(t - 0.6 * STEP_S);
    }
    let cycle = 2.0 * STEP_S;
    let phase = t - side as f64 * STEP_S;
    let k = libm::floor(phase / cycle);
    let land = k * cycle + side as f64 * STEP_S;
    let since = t - land;
    if since <= 1.2 * STEP_S {
        return print(land);
    }
    let u = ((since - 1.2 * STEP_S) / (0.8 * STEP_S)) as f32;
    let s = u * u * (3.0 - 2.0 * u);
    let (a, b) = (print(land), print(land + cycle));
    a.lerp(b, s) + Vec3::Y * (0.09 * libm::sinf(std::f32::consts::PI * u))
}

pub(crate) fn clip_of(name: &str, seconds: f64, m: &Motion) -> Clip {
    let frames = (seconds * FPS as f64).round() as usize + 1;
    let mut rotations = Vec::new();
    let mut translations = Vec::new();
    for f in 0..frames {
        let t = f as f64 / FPS as f64;
        let r = (m.root)(t);
        let hips = Vec3::new(r[0] as f32, (m.height)(t) as f32, r[1] as f32);
        let turn = Quat::from_rotation_y((m.yaw)(t) as f32);
        rotations.extend([turn, Quat::IDENTITY, Quat::IDENTITY, Quat::IDENTITY]);
        translations.push(hips);
        for side in [0, 1] {
            translations.push(turn.inverse() * (foot(m, side, t) - hips));
        }
        translations.push(Vec3::new(0.0, 0.6, 0.0));
    }
    Clip::imported(name.into(), FPS, frames, 4, rotations, translations).unwrap()
}

fn reversed(clip: &Clip, name: &str) -> Clip {
    let n = clip.joint_count;
    let mut out = clip.clone();
    out.name = name.into();
    for f in 0..clip.frames {
        let from = (clip.frames - 1 - f) * n;
        out.rotations[f * n..(f + 1) * n].copy_from_slice(&clip.rotations[from..from + n]);
        out.translations[f * n..(f + 1) * n].copy_from_slice(&clip.translations[from..from + n]);
    }
    out
}

pub(crate) fn standing(_: f64) -> f64 {
    HIPS as f64
}
pub(crate) fn facing_z(_: f64) -> f64 {
    0.0
}

pub(crate) fn walk() -> Clip {
    clip_of(
        "walk",
        3.0,
        &Motion {
            root: |t| [0.0, 1.2 * t],
            yaw: facing_z,
            height: |t| HIPS as f64 - 0.02 * libm::cos(t * std::f64::consts::TAU / STEP_S),
            steps: true,
        },
    )
}

/// Every kind of clip the classifier tells apart, in a file of their own.
fn library() -> ImportedMotion {
    let walk = walk();
    let clips = vec![
        reversed(&walk, "walk_reversed"),
        walk,
        clip_of(
            "strafe_left",
            3.0,
            &Motion {
                root: |t| [0.9 * t, 0.0],
                yaw: facing_z,
                height: standing,
                steps: true,
            },
        ),
        clip_of(
            "turn_walking",
            3.0,
            &Motion {
                // A circle of radius 1 m at 1 rad/s: facing along the path.
                root: |t| [1.0 - libm::cos(t), libm::sin(t)],
                yaw: |t| t,
                height: standing,
                steps: true,
            },
        ),
        clip_of(
            "turn_in_place",
            3.0,
            &Motion {
                root: |_| [0.0, 0.0],
                yaw: |t| 0.8 * t,
                height: standing,
                steps: true,
            },
        ),
        clip_of(
            "fall",
            1.5,
            &Motion {
                root: |_| [0.0, 0.0],
                yaw: facing_z,
                height: |t| HIPS as f64 - 0.75 * (t / 1.5).min(1.0),
                steps: false,
            },
        ),
        clip_of(
            "idle",
            2.0,
            &Motion {
                root: |t| [0.005 * libm::sin(t * 3.0), 0.0],
                yaw: facing_z,
                height: standing,
                steps: false,
            },
        ),
        jump(),
    ];
    ImportedMotion {
        skeleton: skeleton(),
        clips: clips
            .into_iter()
            .map(|clip| ImportedClip {
                clip,
                stated: ClipManifest::default(),
            })
            .collect(),
        notes: Vec::new(),
    }
}

/// A standing long jump: both feet push off together at 0.5 s, fly 0.5 s, land together,
/// travelling 1 m/s forward with the hips.
fn jump() -> Clip {
    let frames = (2.0 * FPS) as usize + 1;
    let (mut rotations, mut translations) = (Vec::new(), Vec::new());
    for f in 0..frames {
        let t = f as f64 / FPS as f64;
        let flight = ((t - 0.5) / 0.5).clamp(0.0, 1.0);
        let z = 1.0 * flight as f32;
        let lift = 0.3 * libm::sinf(std::f32::consts::PI * flight as f32);
        rotations.extend([Quat::IDENTITY; 4]);
        translations.push(Vec3::new(0.0, HIPS + lift, z));
        translations.push(Vec3::new(HALF_WIDTH, -HIPS, 0.0));
        translations.push(Vec3::new(-HALF_WIDTH, -HIPS, 0.0));
        translations.push(Vec3::new(0.0, 0.6, 0.0));
    }
    Clip::imported("jump".into(), FPS, frames, 4, rotations, translations).unwrap()
}

fn outcome<'a>(report: &'a BuildReport, name: &str) -> &'a ClipOutcome {
    report.clips.iter().find(|c| c.name == name).unwrap()
}

fn class_of(report: &BuildReport, name: &str) -> Classification {
    outcome(report, name).classification.clone().unwrap()
}

#[stride_test]
fn each_kind_of_clip_is_told_apart_by_measurement() {
    let report = MotionDb::survey_imported(&library(), &Manifest::default()).unwrap();
    let walk = class_of(&report, "walk");
    assert_eq!(
        (walk.class, walk.measures.travel),
        (ClipClass::Locomotion, Travel::Forward)
    );
    crate::assert_approx!(walk.measures.speed, 1.2, 0.05);
    assert!(walk.measures.turn_rate.abs() < 1.0, "{walk:?}");
    assert!(outcome(&report, "walk").reason.is_none() && outcome(&report, "walk").intervals >= 4);

    // The same walk played backwards: same feet, travel reversed.
    let back = class_of(&report, "walk_reversed");
    assert_eq!(
        (back.class, back.measures.travel),
        (ClipClass::Locomotion, Travel::Backward)
    );
    crate::assert_approx!(back.measures.speed, 1.2, 0.05);
    let reason = outcome(&report, "walk_reversed").reason.clone().unwrap();
    assert!(reason.starts_with("backward locomotion: 1.2"), "{reason}");

    let strafe = class_of(&report, "strafe_left");
    assert_eq!(
        (strafe.class, strafe.measures.travel),
        (ClipClass::Locomotion, Travel::Left)
    );
    crate::assert_approx!(strafe.measures.direction_deg, 90.0, 2.0);
    assert!(outcome(&report, "strafe_left").reason.is_some());

    let turn = class_of(&report, "turn_walking");
    assert_eq!(
        (turn.class, turn.measures.travel),
        (ClipClass::Turn, Travel::Forward)
    );
    crate::assert_approx!(turn.measures.turn_rate, 1f64.to_degrees(), 2.0);
    assert!(turn.why.contains("while walking"), "{}", turn.why);
    let in_place = class_of(&report, "turn_in_place");
    assert_eq!(in_place.class, ClipClass::Turn);
    crate::assert_approx!(in_place.measures.turn_rate, 0.8f64.to_degrees(), 2.0);
    assert!(in_place.why.contains("in place"), "{}", in_place.why);
    assert!(outcome(&report, "turn_in_place").intervals > 0);

    let fall = class_of(&report, "fall");
    assert_eq!(fall.class, ClipClass::Fall);
    assert!(fall.why.starts_with("fall: the hips drop 0.75 m"), "{}", fall.why);

    let idle = class_of(&report, "idle");
    assert_eq!(idle.class, ClipClass::Idle);
    assert!(idle.why.starts_with("idle: the root travels 0.0"), "{}", idle.why);

    let jump = class_of(&report, "jump");
    assert_eq!(jump.class, ClipClass::Action);
    assert!(
        jump.why
            .starts_with("a jump: both feet leave the ground together"),
        "{}",
        jump.why
    );

    for name in ["fall", "idle", "jump"] {
        let o = outcome(&report, name);
        assert_eq!(
            (o.intervals, o.reason.as_deref()),
            (0, Some(o.classification.as_ref().unwrap().why.as_str()))
        );
    }
}

fn build(manifest: Manifest) -> (MotionDb, BuildReport) {
    let source = SourceInfo {
        file: "walker.glb".into(),
        kind: SourceKind::Glb,
        fps: FPS,
        files: Vec::new(),
    };
    MotionDb::build(
        &library(),
        source,
        &BuildOptions {
            manifest,
            // Classification alone: no turning variants (motion/synthesize.rs).
            synthesize_turns: false,
            ..BuildOptions::default()
        },
    )
    .unwrap()
}

#[stride_test]
fn only_forward_locomotion_is_kept_unless_the_manifest_says() {
    let (db, _) = build(Manifest::default());
    let names: Vec<&str> = db.clip_info.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["walk", "turn_walking", "turn_in_place"]);
    assert!(db.intervals.iter().all(|i| i.travel == Travel::Forward));

    // `include: true` keeps the backward walk, with its direction; `class` forces one.
    let mut manifest = Manifest::default();
    manifest.clips.insert(
        "walk_reversed".into(),
        ClipManifest {
            include: Some(true),
            ..ClipManifest::default()
        },
    );
    manifest.clips.insert(
        "turn_in_place".into(),
        ClipManifest {
            class: Some(ClipClass::Action),
            ..ClipManifest::default()
        },
    );
    let (db, report) = build(manifest);
    let back = db
        .clip_info
        .iter()
        .position(|c| c.name == "walk_reversed")
        .unwrap();
    let backs: Vec<&crate::motion::types::Interval> =
        db.intervals.iter().filter(|i| i.clip == back).collect();
    assert!(
        !backs.is_empty() && backs.iter().all(|i| i.travel == Travel::Backward),
        "{backs:?}"
    );
    assert!(backs.iter().all(|i| i.forward_speed() < -1.0));
    let forced = outcome(&report, "turn_in_place");
    assert_eq!(forced.classification.as_ref().unwrap().class, ClipClass::Action);
    assert!(forced
        .reason
        .as_deref()
        .unwrap()
        .starts_with("action by the manifest (measured turn"));

    // The direction is written only when it is not forward, and read back; a database
    // without the field reads as forward.
    let json = db.to_json();
    assert_eq!(json.matches("\"travel\":").count(), backs.len());
    // As serde_json writes it (the writer tests' rule for every document).
    let serde = serde_json::to_string(&db).unwrap();
    assert_eq!(crate::io::json_writer::JsonWriter::to_string(&db), serde);
    let again = MotionDb::from_json(&json).unwrap();
    assert_eq!(
        again
            .intervals
            .iter()
            .filter(|i| i.travel == Travel::Backward)
            .count(),
        backs.len()
    );
    let old = crate::test_support::edited_json(&json, |v| {
        for it in v["intervals"].as_array_mut().unwrap() {
            it.as_object_mut().unwrap().remove("travel");
        }
    });
    assert!(!old.contains("\"travel\""));
    assert!(MotionDb::from_json(&old)
        .unwrap()
        .intervals
        .iter()
        .all(|i| i.travel == Travel::Forward));
}

#[stride_test]
fn directions_are_measured_from_the_facing() {
    let still = 0.01;
    // Facing +Z (yaw 0): +Z is forward, +X left.
    assert_eq!(direction_of([0.0, 1.0], 0.0, still).1, Travel::Forward);
    assert_eq!(direction_of([1.0, 0.0], 0.0, still).1, Travel::Left);
    assert_eq!(direction_of([-1.0, 0.0], 0.0, still).1, Travel::Right);
    assert_eq!(direction_of([0.0, -1.0], 0.0, still).1, Travel::Backward);
    // Facing +X (yaw 90 deg): +X forward, -Z left.
    let yaw = std::f64::consts::FRAC_PI_2;
    assert_eq!(direction_of([1.0, 0.0], yaw, still).1, Travel::Forward);
    assert_eq!(direction_of([0.0, -1.0], yaw, still).1, Travel::Left);
    crate::assert_approx!(direction_of([0.0, -1.0], yaw, still).0, 90.0, 1e-9);
    // Within the cones, and a step that hardly moves.
    assert_eq!(direction_of([0.5, 1.0], 0.0, still).1, Travel::Forward);
    assert_eq!(direction_of([0.7, -1.0], 0.0, still).1, Travel::Backward);
    assert_eq!(direction_of([0.0, -0.005], 0.0, still).1, Travel::Forward);
}

#[cfg(not(target_family = "wasm"))]
fn shared_report(rel: &str) -> Option<BuildReport> {
    let dir = crate::test_support::shared_dir()?;
    let path = dir.join("motion-data").join(rel);
    let bytes = std::fs::read(&path).unwrap();
    let file = path.to_string_lossy().into_owned();
    Some(MotionDb::survey(&bytes, &file, None, &BuildOptions::default()).unwrap())
}

/// The classes of the shared clips that `docs/motion.md` lists: every clip named here must
/// measure as said (skipped when `../shared` is absent).
#[cfg(not(target_family = "wasm"))]
#[test]
fn shared_clips_measure_as_documented() {
    use ClipClass::*;
    type Expected = (&'static str, ClipClass, Travel);
    let expect: &[(&str, &[Expected])] = &[
        (
            "kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb",
            &[
                ("Walking_A", Locomotion, Travel::Forward),
                ("Running_A", Locomotion, Travel::Forward),
                ("Jump_Idle", Action, Travel::Forward),
                ("Jump_Full_Short", Action, Travel::Forward),
            ],
        ),
        (
            "kaykit-character-animations-cc0/Rig_Medium_MovementAdvanced.glb",
            &[
                ("Walking_Backwards", Locomotion, Travel::Backward),
                ("Running_Strafe_Left", Locomotion, Travel::Left),
                ("Running_Strafe_Right", Locomotion, Travel::Right),
                ("Sneaking", Locomotion, Travel::Forward),
            ],
        ),
        (
            "kaykit-character-animations-cc0/Rig_Medium_General.glb",
            &[
                ("Death_A", Fall, Travel::Forward),
                ("Idle_A", Idle, Travel::Forward),
            ],
        ),
        (
            "threejs-robotexpressive/RobotExpressive.glb",
            &[
                ("Walking", Locomotion, Travel::Forward),
                ("Running", Locomotion, Travel::Forward),
                ("Idle", Idle, Travel::Forward),
                ("Dance", Idle, Travel::Forward),
                ("Jump", Action, Travel::Forward),
            ],
        ),
        (
            "quaternius-cyberpunk-cc0/Character.glb",
            &[
                ("CharacterArmature|Walk", Locomotion, Travel::Forward),
                ("CharacterArmature|Run_Back", Locomotion, Travel::Backward),
                ("CharacterArmature|Run_Left", Locomotion, Travel::Left),
                ("CharacterArmature|Run_Right", Locomotion, Travel::Right),
                ("CharacterArmature|Roll", Action, Travel::Left),
            ],
        ),
        (
            "khronos-cesiumman/CesiumMan.glb",
            &[("animation", Locomotion, Travel::Forward)],
        ),
        (
            "cmu-mocap-131-start-walk-stop/131_02.bvh",
            &[("take", Locomotion, Travel::Forward)],
        ),
    ];
    for (file, clips) in expect {
        let Some(report) = shared_report(file) else { return };
        for (name, class, travel) in *clips {
            let c = class_of(&report, name);
            assert_eq!(
                (c.class, c.measures.travel),
                (*class, *travel),
                "{file} {name}: {}",
                c.why
            );
        }
    }
    // A death is a fall, never a turn, whatever it spins.
    let report = shared_report("threejs-robotexpressive/RobotExpressive.glb").unwrap();
    let death = class_of(&report, "Death");
    assert_eq!(death.class, ClipClass::Fall, "{}", death.why);
    assert!(death.measures.turn_rate.abs() > 100.0);
    let report = shared_report("quaternius-cyberpunk-cc0/Character.glb").unwrap();
    assert_eq!(
        class_of(&report, "CharacterArmature|Death").class,
        ClipClass::Fall
    );
}
