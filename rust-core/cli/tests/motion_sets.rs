//! `stride` on a set of clip files of one skeleton, end to end, as a user runs it: a folder of
//! BVH takes built into one database, trained, walked with `--source` naming the folder or the
//! files; refused with a message and exit 1 when a file is missing or the skeletons differ.
//! Native only: reads `../shared`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn cmu_dir() -> Option<PathBuf> {
    let dir = repo().join("../shared/motion-data/cmu-mocap-131-start-walk-stop");
    if !dir.join("131_01.bvh").is_file() {
        eprintln!("skipping: ../shared (reference data) is absent");
        return None;
    }
    Some(dir)
}

fn stride(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stride"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("stride runs")
}

fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stride-motion-sets-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_folder_of_takes_builds_trains_and_walks() {
    let Some(dir) = cmu_dir() else { return };
    let work = scratch("walk");
    let (db, policy) = (work.join("db.json"), work.join("policy.json"));
    let out = stride(&["motion", "build", s(&dir), "-o", s(&db)]);
    assert!(out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("intervals from"), "{}", text(&out));
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&db).unwrap()).unwrap();
    assert_eq!(
        doc["source"]["files"],
        serde_json::json!(["131_01.bvh", "131_02.bvh"])
    );

    let out = stride(&["train", s(&db), "-o", s(&policy), "--quiet"]);
    assert!(out.status.success(), "{}", text(&out));

    // The folder, or its files one by one in another order, are the same source.
    let by_folder = stride(&[
        "sim",
        "public/scenes/sparse.json",
        "--json",
        "--db",
        s(&db),
        "--source",
        s(&dir),
        "--policy",
        s(&policy),
    ]);
    assert!(by_folder.status.success(), "{}", text(&by_folder));
    let by_files = stride(&[
        "sim",
        "public/scenes/sparse.json",
        "--json",
        "--db",
        s(&db),
        "--source",
        s(&dir.join("131_02.bvh")),
        "--source",
        s(&dir.join("131_01.bvh")),
        "--policy",
        s(&policy),
    ]);
    assert!(by_files.status.success(), "{}", text(&by_files));
    assert_eq!(by_folder.stdout, by_files.stdout, "the same walk");

    let out = stride(&["motion", "inspect", s(&db), "--source", s(&dir)]);
    assert!(out.status.success(), "{}", text(&out));
    assert!(
        text(&out).contains("source: 131_01.bvh, 131_02.bvh"),
        "{}",
        text(&out)
    );

    // One file of the two is not enough.
    let out = stride(&[
        "sim",
        "public/scenes/sparse.json",
        "--db",
        s(&db),
        "--source",
        s(&dir.join("131_02.bvh")),
        "--policy",
        s(&policy),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(
        text(&out).contains("131_01.bvh: one of the database's source files"),
        "{}",
        text(&out)
    );
    std::fs::remove_dir_all(&work).ok();
}

#[test]
fn sets_that_cannot_be_one_database_are_refused_with_a_message() {
    let Some(dir) = cmu_dir() else { return };
    let work = scratch("refused");
    let db = work.join("db.json");
    let glb = repo().join("public/models/character.glb");
    let out = stride(&[
        "motion",
        "build",
        s(&dir.join("131_01.bvh")),
        s(&glb),
        "-o",
        s(&db),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(
        text(&out).contains("character.glb: its skeleton differs from 131_01.bvh's"),
        "{}",
        text(&out)
    );
    assert!(!db.exists());

    let empty = work.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let out = stride(&["motion", "build", s(&empty), "-o", s(&db)]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(
        text(&out).contains("holds no .glb, .gltf or .bvh file"),
        "{}",
        text(&out)
    );
    std::fs::remove_dir_all(&work).ok();
}
