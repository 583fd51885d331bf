//! The one entry to the character importers: a glTF, GLB or BVH file in, the skeleton and its
//! clips resampled at a fixed frame rate out ([`ImportedMotion`]), validated. The importers
//! build the motion layer's types; nothing in `motion` calls them except through here.

use crate::motion::skeleton::Skeleton;
use crate::motion::source::{ImportedMotion, SourceKind};

/// Imports `bytes` of the given kind. `base_dir` resolves a `.gltf` file's external buffers
/// (None in the browser, where only embedded data works).
pub fn import(
    bytes: &[u8],
    kind: SourceKind,
    base_dir: Option<&std::path::Path>,
    fps: f32,
) -> crate::Result<ImportedMotion> {
    if !(fps.is_finite() && (1.0..=480.0).contains(&fps)) {
        crate::bail!("frame rate {fps} must be between 1 and 480");
    }
    let imported = match kind {
        SourceKind::Glb | SourceKind::Gltf => super::gltf_import::import_gltf(bytes, base_dir, fps)?,
        #[cfg(feature = "bvh")]
        SourceKind::Bvh => {
            let text = std::str::from_utf8(bytes)
                .map_err(|e| crate::Error::new(format!("BVH: not UTF-8 text: {e}")))?;
            super::bvh::import_bvh(text, fps)?
        }
        #[cfg(not(feature = "bvh"))]
        SourceKind::Bvh => crate::bail!("BVH import is not part of this build (the page reads glTF and GLB)"),
    };
    imported.skeleton.validate()?;
    for c in &imported.clips {
        c.clip.validate()?;
    }
    Ok(imported)
}

/// One file of a source set: its name (a path or a bare file name; the extension gives its
/// kind), its bytes, and the folder that resolves a `.gltf` file's external buffers.
#[derive(Debug, Clone, Copy)]
pub struct SourceFile<'a> {
    pub name: &'a str,
    pub bytes: &'a [u8],
    pub base_dir: Option<&'a std::path::Path>,
}

/// The file name without its folders.
pub fn file_name(path: &str) -> &str {
    path.rsplit(['/', '\\']).next().unwrap_or(path)
}

/// The file name without its folders and its extension (`walks/131_02.bvh` -> `131_02`).
fn file_stem(path: &str) -> &str {
    let name = file_name(path);
    name.rsplit_once('.').map_or(name, |(stem, _)| stem)
}

/// Imports several files of one skeleton as one set of clips: the skeletons must have the same
/// joints (by name, with the same parents, in any order; the first file's order and rest pose
/// are kept), the clips follow in file order. One file imports exactly as [`import`] does. In a set, a BVH file's one clip is named
/// after its file (`131_02`), and a clip whose name another file already used is prefixed with
/// its file's name (`walk/Take 001`), so that a manifest can name every clip.
pub fn import_set(files: &[SourceFile<'_>], fps: f32) -> crate::Result<ImportedMotion> {
    let Some((first, rest)) = files.split_first() else {
        crate::bail!("no source file given");
    };
    let open = |f: &SourceFile<'_>| -> crate::Result<ImportedMotion> {
        let kind = SourceKind::from_path(f.name)?;
        import(f.bytes, kind, f.base_dir, fps).map_err(|e| e.context(f.name))
    };
    let mut set = open(first)?;
    if rest.is_empty() {
        return Ok(set);
    }
    let name_bvh_clips = |m: &mut ImportedMotion, f: &SourceFile<'_>| {
        if SourceKind::from_path(f.name).is_ok_and(|k| k == SourceKind::Bvh) {
            for c in &mut m.clips {
                c.clip.name = file_stem(f.name).to_string();
            }
        }
    };
    name_bvh_clips(&mut set, first);
    for n in &mut set.notes {
        *n = format!("{}: {n}", file_name(first.name));
    }
    for f in rest {
        let mut part = open(f)?;
        let order = joint_order(&set.skeleton, first.name, &part.skeleton, f.name)?;
        name_bvh_clips(&mut part, f);
        for mut c in part.clips {
            reorder_joints(&mut c.clip, &order);
            if set.clips.iter().any(|k| k.clip.name == c.clip.name) {
                c.clip.name = format!("{}/{}", file_stem(f.name), c.clip.name);
            }
            if set.clips.iter().any(|k| k.clip.name == c.clip.name) {
                crate::bail!(
                    "{}: clip '{}' is named like a clip of another file of the set",
                    file_name(f.name),
                    c.clip.name
                );
            }
            set.clips.push(c);
        }
        set.notes.extend(
            part.notes
                .into_iter()
                .map(|n| format!("{}: {n}", file_name(f.name))),
        );
    }
    Ok(set)
}

/// Where each of `a`'s joints is in `b` (`order[j]` is `b`'s index of `a`'s joint `j`), when
/// `b` has the same joints, by name, with the same parents: exports of one rig do not always
/// list its nodes in one order (KayKit's animation packs of one rig do not). Fails naming the
/// first joint that differs otherwise.
fn joint_order(a: &Skeleton, a_file: &str, b: &Skeleton, b_file: &str) -> crate::Result<Vec<usize>> {
    let (a_file, b_file) = (file_name(a_file), file_name(b_file));
    let parent_name = |s: &Skeleton, j: usize| -> String {
        s.joints[j]
            .parent
            .and_then(|p| s.joints.get(p))
            .map_or_else(|| "none".to_string(), |p| format!("'{}'", p.name))
    };
    let index_in = |s: &Skeleton, name: &str| s.joints.iter().position(|j| j.name == name);
    let mut order = Vec::with_capacity(a.len());
    for (j, ja) in a.joints.iter().enumerate() {
        let Some(k) = index_in(b, &ja.name) else {
            crate::bail!(
                "{b_file}: its skeleton differs from {a_file}'s: {a_file}'s joint {j} '{}' is not in it (its joint {j} is {}); the files of a set must share one skeleton",
                ja.name,
                b.joints.get(j).map_or_else(|| "missing".to_string(), |jb| format!("'{}'", jb.name))
            );
        };
        if parent_name(a, j) != parent_name(b, k) {
            crate::bail!(
                "{b_file}: its skeleton differs from {a_file}'s at joint '{}': its parent is {} where {a_file} has {}; the files of a set must share one skeleton",
                ja.name,
                parent_name(b, k),
                parent_name(a, j)
            );
        }
        order.push(k);
    }
    if let Some(extra) = b.joints.iter().find(|jb| index_in(a, &jb.name).is_none()) {
        crate::bail!(
            "{b_file}: its skeleton differs from {a_file}'s: joint '{}' is not in {a_file}; the files of a set must share one skeleton",
            extra.name
        );
    }
    Ok(order)
}

/// `clip`'s joint columns put in the order `order` gives (see [`joint_order`]).
fn reorder_joints(clip: &mut crate::motion::clip::Clip, order: &[usize]) {
    if order.iter().enumerate().all(|(j, &k)| j == k) {
        return;
    }
    let n = clip.joint_count;
    let mut rotations = Vec::with_capacity(clip.rotations.len());
    let mut translations = Vec::with_capacity(clip.translations.len());
    for f in 0..clip.frames {
        for &k in order {
            rotations.push(clip.rotations[f * n + k]);
            translations.push(clip.translations[f * n + k]);
        }
    }
    clip.rotations = rotations;
    clip.translations = translations;
}
