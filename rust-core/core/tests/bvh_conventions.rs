//! BVH files of the conventions motion capture comes in, made here from a real CMU take: the same
//! motion written Maya-style (every joint's rest offset along its own X, a joint orient folded
//! into the rotations, so the rest pose is not upright; six channels on every joint). Imported,
//! it must give the same motion, joint for joint, as the CMU original, and build a database.

use std::path::PathBuf;

use glam::{EulerRot, Quat, Vec3};
use stride_core::io::import::import;
use stride_core::motion::build::BuildOptions;
use stride_core::motion::database::{MotionDb, SourceInfo};
use stride_core::motion::humanoid::HumanoidMap;
use stride_core::motion::source::{ImportedMotion, SourceKind};

fn cmu_take() -> Option<(PathBuf, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/motion-data/cmu-mocap-131-start-walk-stop");
    let path = dir.join("131_02.bvh");
    if !path.is_file() {
        eprintln!("skipping: ../shared (reference data) is absent");
        return None;
    }
    let text = std::fs::read_to_string(&path).unwrap();
    Some((path, text))
}

const FPS: f32 = 30.0;

fn children(m: &ImportedMotion) -> Vec<Vec<usize>> {
    let mut c = vec![Vec::new(); m.skeleton.joints.len()];
    for (j, joint) in m.skeleton.joints.iter().enumerate() {
        if let Some(p) = joint.parent {
            c[p].push(j);
        }
    }
    c
}

/// World positions of every joint of frame `f`.
fn world_positions(m: &ImportedMotion, f: usize) -> Vec<Vec3> {
    let clip = &m.clips[0].clip;
    let mut rot = vec![Quat::IDENTITY; m.skeleton.joints.len()];
    let mut pos = vec![Vec3::ZERO; m.skeleton.joints.len()];
    for (j, joint) in m.skeleton.joints.iter().enumerate() {
        let (t, r) = (clip.translation(f, j), clip.rotation(f, j));
        match joint.parent {
            Some(p) => {
                pos[j] = pos[p] + rot[p] * t;
                rot[j] = rot[p] * r;
            }
            None => {
                pos[j] = t;
                rot[j] = r;
            }
        }
    }
    pos
}

/// `m` written as a Maya-style BVH in `units_per_metre` units: each joint's frame turned (`orient`) so that its
/// first child's offset lies along its local +X, six channels on every joint.
fn maya_style(m: &ImportedMotion, units_per_metre: f32) -> String {
    let kids = children(m);
    let joints = &m.skeleton.joints;
    let orient: Vec<Quat> = (0..joints.len())
        .map(|j| {
            kids[j]
                .iter()
                .map(|&c| joints[c].bind_translation)
                .find(|d| d.length() > 1e-4)
                .map_or(Quat::IDENTITY, |d| {
                    Quat::from_rotation_arc(Vec3::X, d.normalize())
                })
        })
        .collect();
    let parent_orient = |j: usize| joints[j].parent.map_or(Quat::IDENTITY, |p| orient[p]);
    let mut text = String::from("HIERARCHY\n");
    fn write_joint(
        j: usize,
        depth: usize,
        m: &ImportedMotion,
        kids: &[Vec<usize>],
        parent_orient: &dyn Fn(usize) -> Quat,
        units: f32,
        text: &mut String,
    ) {
        let pad = "  ".repeat(depth);
        let joint = &m.skeleton.joints[j];
        let kind = if joint.parent.is_none() { "ROOT" } else { "JOINT" };
        let offset = parent_orient(j).inverse() * joint.bind_translation * units;
        text.push_str(&format!("{pad}{kind} {}\n{pad}{{\n", joint.name));
        text.push_str(&format!("{pad}  OFFSET {} {} {}\n", offset.x, offset.y, offset.z));
        text.push_str(&format!(
            "{pad}  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        ));
        if kids[j].is_empty() {
            text.push_str(&format!(
                "{pad}  End Site\n{pad}  {{\n{pad}    OFFSET {} 0 0\n{pad}  }}\n",
                0.05 * units
            ));
        }
        for &c in &kids[j] {
            write_joint(c, depth + 1, m, kids, parent_orient, units, text);
        }
        text.push_str(&format!("{pad}}}\n"));
    }
    write_joint(0, 0, m, &kids, &parent_orient, units_per_metre, &mut text);
    let clip = &m.clips[0].clip;
    text.push_str(&format!(
        "MOTION\nFrames: {}\nFrame Time: {}\n",
        clip.frames,
        1.0 / FPS
    ));
    for f in 0..clip.frames {
        let mut row = Vec::new();
        for (j, o) in orient.iter().enumerate() {
            let p = parent_orient(j);
            let position = p.inverse() * clip.translation(f, j) * units_per_metre;
            let local = p.inverse() * clip.rotation(f, j) * *o;
            let (z, x, y) = local.to_euler(EulerRot::ZXY);
            row.extend([
                position.x,
                position.y,
                position.z,
                z.to_degrees(),
                x.to_degrees(),
                y.to_degrees(),
            ]);
        }
        text.push_str(&row.iter().map(|v| format!("{v}")).collect::<Vec<_>>().join(" "));
        text.push('\n');
    }
    text
}

#[test]
fn euler_zxy_is_the_order_the_channels_are_read_in() {
    let q = Quat::from_rotation_z(0.3) * Quat::from_rotation_x(-0.7) * Quat::from_rotation_y(1.1);
    let (z, x, y) = q.to_euler(EulerRot::ZXY);
    assert!(
        (z - 0.3).abs() < 1e-5 && (x + 0.7).abs() < 1e-5 && (y - 1.1).abs() < 1e-5,
        "{z} {x} {y}"
    );
}

#[test]
fn a_maya_oriented_bvh_with_six_channels_everywhere_imports_as_the_same_motion() {
    let Some((path, text)) = cmu_take() else { return };
    let original = import(text.as_bytes(), SourceKind::Bvh, None, FPS).unwrap();
    // In metres and in centimetres (the unit is guessed from the standing pose's leg length).
    for units in [1.0, 100.0] {
        let maya = maya_style(&original, units);
        assert!(maya.contains("CHANNELS 6"));
        let imported = import(maya.as_bytes(), SourceKind::Bvh, None, FPS).unwrap_or_else(|e| {
            panic!(
                "{}: the Maya-style rewrite ({units} units/m) is refused: {}",
                path.display(),
                e.message()
            )
        });
        assert!(
            imported
                .notes
                .iter()
                .any(|n| n.contains("rest pose does not stand")),
            "{:?}",
            imported.notes
        );
        HumanoidMap::find(&imported.skeleton)
            .unwrap_or_else(|e| panic!("not taken for a humanoid: {}", e.message()));
        let frames = original.clips[0].clip.frames;
        assert_eq!(imported.clips[0].clip.frames, frames);
        let mut worst = 0.0f32;
        for f in (0..frames).step_by(7) {
            let (a, b) = (world_positions(&original, f), world_positions(&imported, f));
            for (p, q) in a.iter().zip(&b) {
                worst = worst.max((*p - *q).length());
            }
        }
        assert!(
            worst < 2e-3,
            "{units} units/m: joints lie up to {worst} m apart from the original's"
        );
        if units == 1.0 {
            build(&imported);
        }
    }
}

fn build(imported: &ImportedMotion) {
    let (db, _) = MotionDb::build(
        imported,
        SourceInfo {
            file: "131_02-maya.bvh".into(),
            kind: SourceKind::Bvh,
            fps: FPS,
            files: Vec::new(),
        },
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("no database from the Maya-style take: {}", e.message()));
    assert!(db.intervals.len() > 3, "{} intervals", db.intervals.len());
}
