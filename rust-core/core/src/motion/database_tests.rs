//! Tests of the motion database: building, reading, validating and querying it.

use super::build::*;
use super::database::*;
use super::types::*;
use crate::motion::manifest::Manifest;
use crate::motion::root_motion::RootMotionSource;
use crate::motion::synthesize::SynthKind;
use stride_test::stride_test;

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
    let (db, _) = MotionDb::build_from_bytes(&glb, "character.glb", None, &BuildOptions::default()).unwrap();
    assert!(db.intervals.len() >= 46, "{} intervals", db.intervals.len());
    assert!(
        db.to_json() + "\n" == json,
        "public/motion/default-db.json is stale: regenerate it with \
         `stride motion build public/models/character.glb -o public/motion/default-db.json` (docs/motion.md)"
    );
    let loaded = MotionDb::load(&json, &glb).unwrap();
    assert!(
        loaded.intervals.iter().any(|i| i.turn_rate > 20.0) && loaded.intervals.iter().any(|i| i.speed > 5.0)
    );
}

#[test]
fn kaykit_walks_and_runs_become_intervals() {
    let Some((db, report, _)) = kaykit() else { return };
    assert_eq!(db.source.file, "Rig_Medium_MovementBasic.glb");
    let names: Vec<&str> = (db.clip_info.iter())
        .filter(|c| c.synthesized.is_none())
        .map(|c| c.name.as_str())
        .collect();
    // Running_B's root motion, inferred from its feet, goes backward: left out (motion/classify.rs).
    assert_eq!(names, ["Running_A", "Walking_A", "Walking_B", "Walking_C"]);
    let running_b = report.clips.iter().find(|c| c.name == "Running_B").unwrap();
    assert!(running_b
        .reason
        .as_deref()
        .unwrap()
        .starts_with("backward locomotion"));
    assert!(db.intervals.len() >= 8, "{} intervals", db.intervals.len());
    for it in &db.intervals {
        // One neighbour per clip (the file's and the synthesized ones): at most K = 6.
        assert!(
            !it.neighbors.is_empty() && it.neighbors.len() <= db.k.min(db.clip_info.len()),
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
    // The travel inferred from the feet is averaged over 0.1 s (`motion/root_motion.rs`,
    // `SMOOTHING_S`), so a planted foot slides under the root in the clip's own data: 1.3-9.7 mm
    // a frame in the file's clips (Running_A the most), up to 10.3 in the turning variants,
    // whose root's path is bent under legs that still step straight. The run time's foot lock
    // pins them (sim/foot_lock.rs): what is drawn slides 0.03-0.07 mm a frame (docs/walk.md).
    for (s, info) in skate.clips.iter().zip(&db.clip_info) {
        assert!(s.count > 0 && s.mean_mm < 12.0, "{}: {s:?}", info.name);
    }
    // Walking_A's two steps follow each other around the loop.
    let walk: Vec<usize> = db
        .intervals
        .iter()
        .filter(|i| db.clip_info[i.clip].name == "Walking_A")
        .map(|i| i.id)
        .collect();
    assert_eq!(db.successor(walk[0]), Some(walk[1]));
    assert_eq!(db.successor(walk[1]), Some(walk[0]));
    let jump = report.clips.iter().find(|c| c.name == "Jump_Idle").unwrap();
    assert!(jump.reason.as_deref().unwrap().starts_with("a jump"), "{jump:?}");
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
#[stride_test]
fn the_reader_round_trips_and_names_bad_fields() {
    let db = crate::motion::synthetic_db::synthetic_db(2, 3, 3, 4);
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
    let own = |db: &MotionDb| {
        (db.intervals.iter())
            .filter(|i| db.clip_info[i.clip].synthesized.is_none())
            .count()
    };
    assert_eq!(own(&cesium), 2);
    if cfg!(feature = "bvh") {
        let (cmu, _) = build("cmu-mocap-131-start-walk-stop/131_01.bvh")
            .unwrap()
            .unwrap();
        // 11 steps, of which 5 travel backward or sideways (start and stop shuffles): left out.
        assert!(cmu.intervals.len() >= 6, "{} intervals", cmu.intervals.len());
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

/// A set with no turns of its own (KayKit's walks and run) gets turning variants of its straight
/// cycles at the planner's rates, marked with what they were made from; a database read back and
/// attached to its file makes them again to the bit.
#[test]
fn a_set_without_turns_gets_turning_variants_made_again_on_attach() {
    let Some((db, report, bytes)) = kaykit() else {
        return;
    };
    let made: Vec<&ClipInfo> = db.clip_info.iter().filter(|c| c.synthesized.is_some()).collect();
    assert!(!made.is_empty(), "no turning variants");
    // Turns; its walks and run at one speed each are not "several speeds": speed variants.
    assert!(made
        .iter()
        .any(|c| c.synthesized.unwrap().kind == SynthKind::Speed));
    for info in made
        .iter()
        .filter(|c| c.synthesized.unwrap().kind == SynthKind::Turn)
    {
        let rate = info.synthesized.unwrap().turn_rate_deg;
        assert!(crate::motion::synthesize::TURN_RATES_DEG.contains(&rate));
        assert!(info.name.contains("turn"), "{}", info.name);
        assert!(report
            .clips
            .iter()
            .any(|c| c.name == info.name && c.intervals > 0));
        // Its intervals turn the way and at about the rate it was made for.
        let c = db.clip_info.iter().position(|x| x.name == info.name).unwrap();
        let turns: Vec<f64> = db
            .intervals
            .iter()
            .filter(|i| i.clip == c)
            .map(|i| i.turn_rate)
            .collect();
        assert!(!turns.is_empty());
        for t in turns {
            assert!(
                (t - rate).abs() < 12.0,
                "{}: interval turning {t} deg/s",
                info.name
            );
        }
    }
    let json = db.to_json();
    let loaded = MotionDb::load(&json, &bytes).unwrap();
    assert_eq!(
        loaded.clips, db.clips,
        "the attached clips differ from the built ones"
    );
    assert_eq!(loaded.to_json(), json);
    // Off, the set is as the file has it.
    let (bytes, path) = shared_file("kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb").unwrap();
    let options = BuildOptions {
        synthesize_turns: false,
        ..BuildOptions::default()
    };
    let (plain, _) = MotionDb::build_from_bytes(&bytes, &path, None, &options).unwrap();
    assert!(plain.clip_info.iter().all(|c| c.synthesized.is_none()));
}

/// RobotExpressive's walk is in place, its root inferred from its feet. Its feet are IK
/// targets that land still swinging forward; taken as the stance foot at once, such a foot
/// carried the root back in 8 of the walk's 59 frames (two cycles), by up to 10.4 cm. A switch to a
/// foot still moving forward by more than a frame's mean travel now waits (`motion/root_motion.rs`,
/// `SWING_SHARE`): 6 frames, up to 8.3 cm (at a quarter of a frame's travel, none).
#[test]
fn an_inferred_root_does_not_step_back_where_a_landing_foot_still_swings() {
    let Some((bytes, path)) = shared_file("threejs-robotexpressive/RobotExpressive.glb") else {
        return;
    };
    let (db, _) = MotionDb::build_from_bytes(&bytes, &path, None, &BuildOptions::default()).unwrap();
    let c = (db.clip_info.iter())
        .position(|c| c.name == "Walking" && c.synthesized.is_none())
        .expect("the walk is kept");
    let clip = &db.clips[c];
    let root: Vec<glam::Vec3> = (0..clip.frames)
        .map(|f| clip.translation(f, 0).with_y(0.0))
        .collect();
    let travel = (root[clip.frames - 1] - root[0]).normalize();
    let back: Vec<f32> = root
        .windows(2)
        .map(|w| (w[1] - w[0]).dot(travel))
        .filter(|&d| d < -1e-4)
        .collect();
    assert!(back.len() <= 6, "{} frames step back: {back:?}", back.len());
    assert!(back.iter().all(|&d| d > -0.09), "{back:?}");
}

/// Why the inferred travel is averaged: inferred exactly from whichever foot is lower, KayKit's
/// in-place walks surge and stop within each step and step back (MovementAdvanced's root, walked
/// through a sparse layout, covered 24.9 m where its path averaged over 1 s is 19.4 m). Averaged
/// over 0.1 s: Walking_A and Running_A go forward at every frame on a path as long as its chord,
/// Walking_B steps back by at most 1.7 mm once a step (path 0.9% over its chord), no frame's
/// step is over 2.1 times the mean, and the contacts, found where the stance foot is planted
/// exactly, cut the same two steps.
#[test]
fn an_averaged_inferred_root_goes_steadily_forward() {
    let Some((db, _, _)) = kaykit() else {
        return;
    };
    for name in ["Walking_A", "Walking_B", "Running_A"] {
        let c = (db.clip_info.iter())
            .position(|c| c.name == name && c.synthesized.is_none())
            .expect("the clip is kept");
        let clip = &db.clips[c];
        let root: Vec<glam::Vec3> = (0..clip.frames)
            .map(|f| clip.translation(f, 0).with_y(0.0))
            .collect();
        let chord = root[clip.frames - 1] - root[0];
        let travel = chord.normalize();
        let steps: Vec<f32> = root.windows(2).map(|w| (w[1] - w[0]).dot(travel)).collect();
        let path: f32 = root.windows(2).map(|w| (w[1] - w[0]).length()).sum();
        let mean = chord.length() / steps.len() as f32;
        let fastest = steps.iter().copied().fold(0.0, f32::max);
        let back = steps.iter().copied().fold(0.0, f32::min);
        assert!(back > -0.002, "{name}: {steps:?}");
        assert!(
            path <= 1.01 * chord.length(),
            "{name}: path {path} m, chord {}",
            chord.length()
        );
        assert!(
            fastest < 2.5 * mean,
            "{name}: fastest step {fastest} m, mean {mean}"
        );
        assert_eq!(db.intervals.iter().filter(|i| i.clip == c).count(), 2, "{name}");
    }
}
