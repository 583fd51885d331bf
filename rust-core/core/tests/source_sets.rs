//! Databases built from a set of files of one skeleton: the KayKit rig's two animation packs,
//! the CMU 131 start/walk/stop takes, and sets that must be refused (skeletons that differ,
//! a file missing at load time). Native only: they read `../shared`.

use std::path::PathBuf;

use stride_core::io::import::SourceFile;
use stride_core::motion::build::BuildOptions;
use stride_core::motion::database::MotionDb;

fn shared(rel: &str) -> Option<(String, Vec<u8>)> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/motion-data")
        .join(rel);
    if !path.is_file() {
        eprintln!("skipping: ../shared (reference data) is absent");
        return None;
    }
    Some((path.to_string_lossy().into_owned(), std::fs::read(&path).unwrap()))
}

fn files(set: &[(String, Vec<u8>)]) -> Vec<SourceFile<'_>> {
    set.iter()
        .map(|(name, bytes)| SourceFile {
            name,
            bytes,
            base_dir: None,
        })
        .collect()
}

fn kaykit() -> Option<Vec<(String, Vec<u8>)>> {
    Some(vec![
        shared("kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb")?,
        shared("kaykit-character-animations-cc0/Rig_Medium_MovementAdvanced.glb")?,
    ])
}

fn cmu() -> Option<Vec<(String, Vec<u8>)>> {
    Some(vec![
        shared("cmu-mocap-131-start-walk-stop/131_01.bvh")?,
        shared("cmu-mocap-131-start-walk-stop/131_02.bvh")?,
    ])
}

#[test]
fn two_glb_packs_of_one_rig_make_one_database_of_both() {
    let Some(set) = kaykit() else { return };
    let options = BuildOptions::default();
    let (both, report) = MotionDb::build_from_files(&files(&set), &options).unwrap();
    let (basic, basic_report) = MotionDb::build_from_files(&files(&set[..1]), &options).unwrap();
    let (advanced, advanced_report) = MotionDb::build_from_files(&files(&set[1..]), &options).unwrap();
    assert_eq!(
        both.source.files,
        ["Rig_Medium_MovementBasic.glb", "Rig_Medium_MovementAdvanced.glb"]
    );
    assert!(basic.source.files.is_empty(), "one file is recorded as before");
    // Every clip of both files is surveyed, in file order. (What is synthesized depends on
    // what the set as a whole lacks: a set with more speeds gets no speed variants, so only the
    // files' own clips add up.)
    let own = |r: &stride_core::motion::build::BuildReport, db: &MotionDb| {
        r.clips.len() - db.clip_info.iter().filter(|c| c.synthesized.is_some()).count()
    };
    assert_eq!(
        own(&report, &both),
        own(&basic_report, &basic) + own(&advanced_report, &advanced)
    );
    let names: Vec<&str> = report.clips.iter().map(|c| c.name.as_str()).collect();
    let mut unique = names.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(
        unique.len(),
        names.len(),
        "clip names are unique in a set: {names:?}"
    );
    // The set has at least the kept clips of each pack.
    let kept =
        |r: &stride_core::motion::build::BuildReport| r.clips.iter().filter(|c| c.intervals > 0).count();
    assert!(
        kept(&report) >= kept(&basic_report).max(kept(&advanced_report)),
        "set keeps {} clips, the packs {} and {}",
        kept(&report),
        kept(&basic_report),
        kept(&advanced_report)
    );
    assert!(both.intervals.len() > basic.intervals.len().max(advanced.intervals.len()));
}

#[test]
fn a_set_database_loads_from_its_files_in_any_order_and_not_from_fewer() {
    let Some(set) = cmu() else { return };
    let (db, _) = MotionDb::build_from_files(&files(&set), &BuildOptions::default()).unwrap();
    assert_eq!(db.source.files, ["131_01.bvh", "131_02.bvh"]);
    let clip_names: Vec<&str> = db.clip_info.iter().map(|c| c.name.as_str()).collect();
    assert!(
        clip_names.iter().all(|n| n.starts_with("131_0")),
        "a BVH file's clip is named after its file in a set: {clip_names:?}"
    );
    let json = db.to_json();
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(
        doc["source"]["files"],
        serde_json::json!(["131_01.bvh", "131_02.bvh"])
    );

    let mut reversed = files(&set);
    reversed.reverse();
    let loaded = MotionDb::load_set(&json, &reversed).unwrap();
    assert_eq!(
        loaded.clips, db.clips,
        "the same samples whatever the order the files are given in"
    );
    assert_eq!(loaded.intervals, db.intervals);

    let err = MotionDb::load_set(&json, &files(&set[1..]))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("131_01.bvh") && err.contains("not among those given"),
        "{err}"
    );
    let err = MotionDb::load(&json, &set[0].1).unwrap_err().to_string();
    assert!(err.contains("built from 2 files"), "{err}");
}

#[test]
fn skeletons_that_differ_are_refused_naming_the_first_joint() {
    let (Some(cmu), Some(kaykit)) = (cmu(), kaykit()) else {
        return;
    };
    let mixed = [cmu[0].clone(), kaykit[0].clone()];
    let err = MotionDb::build_from_files(&files(&mixed), &BuildOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("Rig_Medium_MovementBasic.glb: its skeleton differs from 131_01.bvh's: 131_01.bvh's joint 0 'Hips' is not in it"),
        "{err}"
    );

    // The same take with one joint renamed, as another export of the skeleton might name it.
    let text = String::from_utf8(cmu[1].1.clone()).unwrap();
    assert!(text.contains("JOINT LeftAnkle"));
    let renamed = (
        "renamed.bvh".to_string(),
        text.replace("JOINT LeftAnkle", "JOINT LeftFoot").into_bytes(),
    );
    let set = [cmu[0].clone(), renamed];
    let err = MotionDb::build_from_files(&files(&set), &BuildOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("renamed.bvh: its skeleton differs from 131_01.bvh's: 131_01.bvh's joint 4 'LeftAnkle' is not in it (its joint 4 is 'LeftFoot')"),
        "{err}"
    );

    let twice = [cmu[0].clone(), cmu[0].clone()];
    let err = MotionDb::build_from_files(&files(&twice), &BuildOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("given twice"), "{err}");
}

#[test]
fn a_file_listing_the_rig_in_another_order_keeps_every_joint_its_motion() {
    use stride_core::io::import::{import, import_set};
    use stride_core::motion::source::SourceKind;
    let Some(set) = kaykit() else { return };
    let merged = import_set(&files(&set), 30.0).unwrap();
    let alone = import(&set[1].1, SourceKind::Glb, None, 30.0).unwrap();
    assert_ne!(
        merged.skeleton.joints.iter().map(|j| &j.name).collect::<Vec<_>>(),
        alone.skeleton.joints.iter().map(|j| &j.name).collect::<Vec<_>>(),
        "the two packs list the rig's joints in different orders (the case under test)"
    );
    let mut compared = 0;
    for c in &alone.clips {
        let m = merged
            .clips
            .iter()
            .find(|k| k.clip.name == c.clip.name || k.clip.name.ends_with(&format!("/{}", c.clip.name)))
            .unwrap_or_else(|| panic!("clip {} is in the set", c.clip.name));
        for (j, joint) in alone.skeleton.joints.iter().enumerate() {
            let k = merged
                .skeleton
                .joints
                .iter()
                .position(|x| x.name == joint.name)
                .unwrap();
            for f in 0..c.clip.frames {
                assert_eq!(
                    m.clip.rotation(f, k),
                    c.clip.rotation(f, j),
                    "{} frame {f} joint {}",
                    c.clip.name,
                    joint.name
                );
                assert_eq!(m.clip.translation(f, k), c.clip.translation(f, j));
            }
        }
        compared += 1;
    }
    assert!(compared > 0);
}
