//! glTF 2.0 (`.gltf` / `.glb`) import (read by [`GltfDocument`]): the largest skin's joint tree
//! becomes the [`Skeleton`] (topologically ordered, the transforms of nodes above the root and
//! uniform node scales folded in, so positions are metres in the world frame), and every
//! animation becomes a [`Clip`] resampled at a fixed rate. Animations that share a name (or
//! are all unnamed, like CesiumMan's one-animation-per-joint) and drive disjoint joints are
//! merged into one clip. Animated scale and morph weights are ignored.

use glam::{Mat4, Quat, Vec3, Vec4};

use crate::io::gltf_document::{ChannelPath as Property, GltfDocument, Interpolation, NodeTransform};
use crate::io::json_path::JsonPath;
use crate::io::json_reader::JsonObject;

use crate::motion::clip::Clip;
use crate::motion::manifest::ClipManifest;
use crate::motion::skeleton::{Joint, Skeleton};
use crate::motion::source::{ImportedClip, ImportedMotion};

/// Longest clip accepted, seconds (guards allocations against corrupt key times).
const MAX_CLIP_SECONDS: f32 = 600.0;
/// Most joint samples (frames x joints) of a resampled clip: 4 Mi samples, 112 MiB of rotations
/// and translations (ten minutes at 120 fps of a 58-joint skeleton).
const MAX_CLIP_SAMPLES: usize = 1 << 22;
/// Name given to unnamed animations.
const UNNAMED: &str = "animation";

/// One animation channel, read and checked.
#[derive(Debug)]
struct Track {
    joint: usize,
    property: Property,
    interpolation: Interpolation,
    times: Vec<f32>,
    /// xyz(w): translations use the first three components.
    values: Vec<Vec4>,
}

#[derive(Debug)]
struct PendingClip {
    name: String,
    tracks: Vec<Track>,
    stated: ClipManifest,
}

pub fn import_gltf(
    bytes: &[u8],
    base_dir: Option<&std::path::Path>,
    fps: f32,
) -> crate::Result<ImportedMotion> {
    let document = GltfDocument::parse(bytes, base_dir)
        .map_err(|e| crate::Error::new(format!("not a valid glTF/GLB file: {}", e.message())))?;
    let mut notes = Vec::new();

    let (skin_index, skin) = document
        .skins
        .iter()
        .enumerate()
        .max_by_key(|(i, s)| (s.joints.len(), std::cmp::Reverse(*i)))
        .ok_or_else(|| {
            crate::Error::new("the glTF file has no skin: a skinned character (joints) is needed")
        })?;
    if document.skins.len() > 1 {
        notes.push(format!(
            "{} skins: using skin {} with {} joints",
            document.skins.len(),
            skin_index,
            skin.joints.len()
        ));
    }

    let node_count = document.nodes.len();
    let mut node_parent: Vec<Option<usize>> = vec![None; node_count];
    for (index, node) in document.nodes.iter().enumerate() {
        for &child in &node.children {
            node_parent[child] = Some(index);
        }
    }
    let ancestors = |mut n: usize| {
        let mut chain = Vec::new();
        let mut guard = 0;
        while let Some(p) = node_parent[n] {
            chain.push(p);
            n = p;
            guard += 1;
            if guard > node_count {
                break; // a cycle in a malformed file; validation normally rejects it
            }
        }
        chain
    };
    let skin_joints: Vec<usize> = skin.joints.clone();
    let in_skin: Vec<bool> = {
        let mut v = vec![false; node_count];
        for &j in &skin_joints {
            v[j] = true;
        }
        v
    };
    // Roots: skin joints with no skin joint above them. Keep the one with the most joints.
    let root_of = |j: usize| ancestors(j).into_iter().rev().find(|&a| in_skin[a]).unwrap_or(j);
    let mut tree_size = vec![0usize; node_count];
    for &j in &skin_joints {
        tree_size[root_of(j)] += 1;
    }
    let (root, _) = tree_size
        .iter()
        .enumerate()
        .filter(|(_, n)| **n > 0)
        .max_by_key(|(r, n)| (**n, std::cmp::Reverse(*r)))
        .ok_or_else(|| crate::Error::new("the skin has no joints"))?;
    if tree_size.iter().filter(|n| **n > 0).count() > 1 {
        let dropped: Vec<String> = skin_joints
            .iter()
            .filter(|&&j| root_of(j) != root)
            .map(|&j| node_name(&document, j))
            .collect();
        notes.push(format!(
            "skin joints outside the main tree dropped ({}): {}",
            dropped.len(),
            dropped.join(", ")
        ));
    }
    // Joint set: the root's skin joints and any node between them and the root.
    let mut member = vec![false; node_count];
    for &j in &skin_joints {
        if root_of(j) == root {
            member[j] = true;
            for a in ancestors(j) {
                if a == root {
                    break;
                }
                member[a] = true;
            }
        }
    }
    // Pre-order walk: parents come before children.
    let mut order: Vec<usize> = Vec::new();
    let mut stack = vec![root];
    while let Some(n) = stack.pop() {
        if order.len() > node_count {
            crate::bail!("glTF node hierarchy has a cycle");
        }
        order.push(n);
        let node = document
            .nodes
            .get(n)
            .ok_or_else(|| crate::Error::new("node index out of range"))?;
        let children: Vec<usize> = node.children.iter().copied().filter(|&c| member[c]).collect();
        for c in children.into_iter().rev() {
            stack.push(c);
        }
    }
    let mut joint_of_node: Vec<Option<usize>> = vec![None; node_count];
    for (i, &n) in order.iter().enumerate() {
        joint_of_node[n] = Some(i);
    }

    // Rest transforms. Uniform scale is folded into translations (cumulative down the tree).
    let nodes = &document.nodes;
    let rest: Vec<(Vec3, Quat, f32)> = order
        .iter()
        .map(|&n| {
            let (t, r, s) = decomposed(nodes[n].transform);
            (t, r.normalize(), uniform(s.to_array()))
        })
        .collect();
    // World transform of the root's parent (the armature and anything above it).
    let mut above = Mat4::IDENTITY;
    for a in ancestors(root).into_iter().rev() {
        above *= matrix(nodes[a].transform);
    }
    let (above_scale3, above_rot, above_pos) = above.to_scale_rotation_translation();
    let above_scale = uniform(above_scale3.to_array());
    if !(above_scale.is_finite() && above_scale > 0.0 && above_rot.is_finite() && above_pos.is_finite()) {
        crate::bail!("the transform above the skeleton root is degenerate (zero or non-finite scale)");
    }
    // Scale applying to each joint's translation: the parent's cumulative scale.
    let mut cum_scale = vec![1.0f32; order.len()];
    let mut parent_scale = vec![above_scale; order.len()];
    let mut joints = Vec::with_capacity(order.len());
    for (i, &n) in order.iter().enumerate() {
        let parent = node_parent[n].and_then(|p| joint_of_node[p]);
        let ps = parent.map_or(above_scale, |p| cum_scale[p]);
        parent_scale[i] = ps;
        cum_scale[i] = ps * rest[i].2;
        let (t, r, _) = rest[i];
        let (bind_translation, bind_rotation) = if parent.is_none() {
            (above_pos + above_rot * (t * ps), (above_rot * r).normalize())
        } else {
            (t * ps, r)
        };
        joints.push(Joint {
            name: nodes[n].name.clone().unwrap_or_else(|| format!("node{n}")),
            parent,
            bind_translation,
            bind_rotation,
        });
    }
    let skeleton = Skeleton { joints };

    // Animations, grouped into clips.
    let mut pending: Vec<PendingClip> = Vec::new();
    let mut ignored_nodes = 0usize;
    let mut ignored_scale = 0usize;
    for (anim_index, anim) in document.animations.iter().enumerate() {
        let base_name = anim.name.as_deref().unwrap_or(UNNAMED).to_string();
        let place = format!("animation {} ('{}')", anim_index, base_name);
        let mut tracks = Vec::new();
        for channel in &anim.channels {
            let Some(joint) = joint_of_node[channel.node] else {
                ignored_nodes += 1;
                continue;
            };
            let property = channel.path;
            if !matches!(property, Property::Translation | Property::Rotation) {
                ignored_scale += 1;
                continue;
            }
            // The document checked that sampler and accessor indices are in range.
            let sampler = &anim.samplers[channel.sampler];
            let times = document
                .read_floats(sampler.input, 1)
                .map_err(|e| e.context(format!("{place}: key times")))?;
            let values: Vec<Vec4> = if property == Property::Translation {
                let v = document
                    .read_floats(sampler.output, 3)
                    .map_err(|e| e.context(format!("{place}: translations")))?;
                v.chunks_exact(3)
                    .map(|c| Vec3::from_slice(c).extend(0.0))
                    .collect()
            } else {
                let v = document
                    .read_floats(sampler.output, 4)
                    .map_err(|e| e.context(format!("{place}: rotations")))?;
                v.chunks_exact(4).map(Vec4::from_slice).collect()
            };
            let interpolation = sampler.interpolation;
            let per_key = if interpolation == Interpolation::CubicSpline {
                3
            } else {
                1
            };
            if times.is_empty() || values.len() != times.len() * per_key {
                crate::bail!(
                    "{place}: {} key times but {} values for {:?} interpolation",
                    times.len(),
                    values.len(),
                    interpolation
                );
            }
            if times.iter().any(|t| !t.is_finite()) || times.windows(2).any(|w| w[1] < w[0]) {
                crate::bail!("{place}: key times are not finite and increasing");
            }
            if values.iter().any(|v| !v.is_finite()) {
                crate::bail!("{place}: a key value is not finite");
            }
            tracks.push(Track {
                joint,
                property,
                interpolation,
                times,
                values,
            });
        }
        if tracks.is_empty() {
            notes.push(format!("{place}: drives no joint of the skeleton, skipped"));
            continue;
        }
        let stated = parse_extras(anim.extras.as_ref(), &place, &mut notes);
        // Merge into an earlier animation of the same name that drives other joints.
        let targets = |ts: &[Track]| {
            ts.iter()
                .map(|t| (t.joint, t.property == Property::Rotation))
                .collect::<Vec<_>>()
        };
        let mine = targets(&tracks);
        let mergeable = pending.iter_mut().rev().find(|p| {
            (p.name == base_name || p.name.starts_with(&format!("{base_name}#")))
                && !targets(&p.tracks).iter().any(|t| mine.contains(t))
        });
        match mergeable {
            Some(p) if p.name == base_name => p.tracks.extend(tracks),
            _ => {
                let same = pending
                    .iter()
                    .filter(|p| p.name == base_name || p.name.starts_with(&format!("{base_name}#")))
                    .count();
                let name = if same == 0 {
                    base_name
                } else {
                    format!("{base_name}#{same}")
                };
                pending.push(PendingClip { name, tracks, stated });
            }
        }
    }
    if ignored_nodes > 0 {
        notes.push(format!(
            "{ignored_nodes} channels drive nodes outside the skeleton, ignored"
        ));
    }
    if ignored_scale > 0 {
        notes.push(format!("{ignored_scale} scale/morph channels ignored"));
    }

    let clips = pending
        .into_iter()
        .map(|p| {
            let clip = resample(&p, &skeleton, &rest, &parent_scale, (above_rot, above_pos), fps)?;
            Ok(ImportedClip {
                clip,
                stated: p.stated,
            })
        })
        .collect::<crate::Result<Vec<_>>>()?;
    Ok(ImportedMotion {
        skeleton,
        clips,
        notes,
    })
}

fn node_name(doc: &GltfDocument, n: usize) -> String {
    doc.nodes
        .get(n)
        .and_then(|x| x.name.clone())
        .unwrap_or_else(|| format!("node{n}"))
}

/// A node's transform as translation, rotation, scale (a matrix is decomposed).
fn decomposed(t: NodeTransform) -> (Vec3, Quat, Vec3) {
    match t {
        NodeTransform::Matrix(m) => {
            let (s, r, t) = Mat4::from_cols_array(&m).to_scale_rotation_translation();
            (t, r, s)
        }
        NodeTransform::Decomposed(t, r, s) => (Vec3::from(t), Quat::from_array(r), Vec3::from(s)),
    }
}

/// A node's transform as a matrix, T * R * S as glTF composes it.
fn matrix(t: NodeTransform) -> Mat4 {
    match t {
        NodeTransform::Matrix(m) => Mat4::from_cols_array(&m),
        NodeTransform::Decomposed(t, r, s) => {
            Mat4::from_translation(Vec3::from(t))
                * Mat4::from_quat(Quat::from_array(r))
                * Mat4::from_scale(Vec3::from(s))
        }
    }
}

/// Mean of a scale's components; glTF rigs are uniformly scaled in practice.
fn uniform(s: [f32; 3]) -> f32 {
    (s[0] + s[1] + s[2]) / 3.0
}

fn parse_extras(extras: Option<&serde_json::Value>, place: &str, notes: &mut Vec<String>) -> ClipManifest {
    let Some(raw) = extras else {
        return ClipManifest::default();
    };
    // Other members of `extras` are the file's own business; only these three are read.
    let stated = || -> crate::Result<(Option<f64>, Option<f64>, Option<bool>)> {
        let root = JsonPath::root("");
        let o = JsonObject::new(raw, &root)?;
        Ok((
            o.field_or_default("speed")?,
            o.field_or_default("turn_rate")?,
            o.field_or_default("loop")?,
        ))
    };
    match stated() {
        Ok((speed, turn_rate, looping)) => {
            let ok = |v: Option<f64>| v.filter(|x| x.is_finite());
            ClipManifest {
                speed: ok(speed).filter(|x| *x >= 0.0),
                turn_rate: ok(turn_rate),
                looping,
                ..ClipManifest::default()
            }
        }
        Err(e) => {
            notes.push(format!("{place}: extras ignored ({e})"));
            ClipManifest::default()
        }
    }
}

/// Value of a track at time `t`.
fn sample_track(track: &Track, t: f32) -> Vec4 {
    let times = &track.times;
    let n = times.len();
    let cubic = track.interpolation == Interpolation::CubicSpline;
    let value = |k: usize| {
        if cubic {
            track.values[3 * k + 1]
        } else {
            track.values[k]
        }
    };
    if t <= times[0] || n == 1 {
        return value(0);
    }
    if t >= times[n - 1] {
        return value(n - 1);
    }
    // First key strictly after t; k0 = the one before.
    let k1 = times.partition_point(|&x| x <= t).clamp(1, n - 1);
    let k0 = k1 - 1;
    let dt = times[k1] - times[k0];
    let s = if dt > 0.0 { (t - times[k0]) / dt } else { 0.0 };
    let rotation = track.property == Property::Rotation;
    match track.interpolation {
        Interpolation::Step => value(k0),
        Interpolation::Linear => {
            if rotation {
                let a = Quat::from_vec4(value(k0)).normalize();
                let b = Quat::from_vec4(value(k1)).normalize();
                Vec4::from(crate::motion::rotation::slerp(a, b, s))
            } else {
                value(k0).lerp(value(k1), s)
            }
        }
        Interpolation::CubicSpline => {
            // glTF Appendix C: Hermite with out-tangent b_k of key k and in-tangent a_{k+1}.
            let (s2, s3) = (s * s, s * s * s);
            let v0 = track.values[3 * k0 + 1];
            let b0 = track.values[3 * k0 + 2];
            let a1 = track.values[3 * k1];
            let v1 = track.values[3 * k1 + 1];
            let mut v = v0 * (2.0 * s3 - 3.0 * s2 + 1.0)
                + b0 * dt * (s3 - 2.0 * s2 + s)
                + v1 * (-2.0 * s3 + 3.0 * s2)
                + a1 * dt * (s3 - s2);
            if rotation {
                v = v.normalize_or(value(k0));
            }
            v
        }
    }
}

fn resample(
    p: &PendingClip,
    skeleton: &Skeleton,
    rest: &[(Vec3, Quat, f32)],
    parent_scale: &[f32],
    above: (Quat, Vec3),
    fps: f32,
) -> crate::Result<Clip> {
    let t0 = p.tracks.iter().map(|t| t.times[0]).fold(f32::INFINITY, f32::min);
    let t1 = p
        .tracks
        .iter()
        .map(|t| *t.times.last().unwrap_or(&0.0))
        .fold(f32::NEG_INFINITY, f32::max);
    if t1 - t0 > MAX_CLIP_SECONDS {
        crate::bail!(
            "clip '{}' is {:.0} s long, over the {MAX_CLIP_SECONDS} s limit",
            p.name,
            t1 - t0
        );
    }
    let jc = skeleton.len();
    let frames = ((t1 - t0) * fps).round() + 1.0;
    if !(fps > 0.0 && frames * jc as f32 <= MAX_CLIP_SAMPLES as f32) {
        crate::bail!(
            "clip '{}': {:.1} s at {fps} fps of {jc} joints are more than the {MAX_CLIP_SAMPLES} joint samples accepted",
            p.name,
            t1 - t0
        );
    }
    let frames = frames as usize;
    let mut rotations = Vec::with_capacity(frames * jc);
    let mut translations = Vec::with_capacity(frames * jc);
    // Per joint: which track drives translation / rotation.
    let mut t_track: Vec<Option<&Track>> = vec![None; jc];
    let mut r_track: Vec<Option<&Track>> = vec![None; jc];
    for tr in &p.tracks {
        match tr.property {
            Property::Translation => t_track[tr.joint] = Some(tr),
            _ => r_track[tr.joint] = Some(tr),
        }
    }
    for f in 0..frames {
        let t = (t0 + f as f32 / fps).min(t1);
        for j in 0..jc {
            let mut tr = t_track[j].map_or(rest[j].0, |k| sample_track(k, t).truncate());
            let mut rot = r_track[j].map_or(rest[j].1, |k| Quat::from_vec4(sample_track(k, t)).normalize());
            tr *= parent_scale[j];
            if j == 0 {
                tr = above.1 + above.0 * tr;
                rot = (above.0 * rot).normalize();
            }
            translations.push(tr);
            rotations.push(rot);
        }
    }
    Clip::imported(p.name.clone(), fps, frames, jc, rotations, translations)
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    fn base64(bytes: &[u8]) -> String {
        const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut out = String::new();
        for chunk in bytes.chunks(3) {
            let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
            let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
            for i in 0..4 {
                if i <= chunk.len() {
                    out.push(A[(n >> (18 - 6 * i) & 63) as usize] as char);
                } else {
                    out.push('=');
                }
            }
        }
        out
    }

    /// A five-joint biped whose hips rotate with STEP keys and whose left leg translates with
    /// CUBICSPLINE keys (value 0 -> 0 with out-tangent 1: midpoint value 0.125), as `.gltf`
    /// JSON with an embedded buffer. `with_skin = false` leaves the skin out.
    fn tiny_gltf(with_skin: bool) -> String {
        let mut floats: Vec<f32> = vec![0.0, 1.0]; // times
        let q = Quat::from_rotation_y(0.5);
        floats.extend_from_slice(&[0.0, 0.0, 0.0, 1.0, q.x, q.y, q.z, q.w]); // STEP rotations
                                                                             // CUBICSPLINE: (in, value, out) per key.
        floats.extend_from_slice(&[0.0, 0.0, 0.0, 0.1, -0.1, 0.0, 1.0, 0.0, 0.0]);
        floats.extend_from_slice(&[0.0, 0.0, 0.0, 0.1, -0.1, 0.0, 0.0, 0.0, 0.0]);
        let bytes: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
        let skin = if with_skin {
            r#","skins":[{"joints":[0,1,2,3,4]}]"#
        } else {
            ""
        };
        format!(
            r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
            "nodes":[{{"name":"hips","translation":[0,0.9,0],"children":[1,3]}},
              {{"name":"upperleg.l","translation":[0.1,-0.1,0],"children":[2]}},
              {{"name":"foot.l","translation":[0,-0.75,0]}},
              {{"name":"upperleg.r","translation":[-0.1,-0.1,0],"children":[4]}},
              {{"name":"foot.r","translation":[0,-0.75,0]}}]{skin},
            "buffers":[{{"byteLength":{len},"uri":"data:application/octet-stream;base64,{data}"}}],
            "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":8}},{{"buffer":0,"byteOffset":8,"byteLength":32}},
              {{"buffer":0,"byteOffset":40,"byteLength":72}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[1]}},
              {{"bufferView":1,"componentType":5126,"count":2,"type":"VEC4"}},
              {{"bufferView":2,"componentType":5126,"count":6,"type":"VEC3"}}],
            "animations":[{{"name":"test","samplers":[{{"input":0,"output":1,"interpolation":"STEP"}},
                {{"input":0,"output":2,"interpolation":"CUBICSPLINE"}}],
              "channels":[{{"sampler":0,"target":{{"node":0,"path":"rotation"}}}},
                {{"sampler":1,"target":{{"node":1,"path":"translation"}}}}]}}]}}"#,
            len = bytes.len(),
            data = base64(&bytes)
        )
    }

    #[stride_test]
    fn step_and_cubicspline_are_resampled() {
        let m = import_gltf(tiny_gltf(true).as_bytes(), None, 30.0).unwrap();
        assert_eq!(m.skeleton.len(), 5);
        assert_eq!(m.skeleton.joints[0].name, "hips");
        let clip = &m.clips[0].clip;
        assert_eq!((clip.name.as_str(), clip.frames), ("test", 31));
        // STEP: the first key holds until t = 1.
        assert!(clip.rotation(15, 0).angle_between(Quat::IDENTITY) < 1e-6);
        assert!(clip.rotation(30, 0).angle_between(Quat::from_rotation_y(0.5)) < 1e-5);
        // CUBICSPLINE at s = 0.5: 0.125 * out-tangent * dt.
        crate::assert_approx!(clip.translation(15, 1).x, 0.1 + 0.125, 1e-6);
        // Joints without channels keep the rest pose; the root is in world space.
        crate::assert_approx!(clip.translation(15, 0).y, 0.9, 1e-6);
        crate::assert_approx!(clip.translation(15, 2).y, -0.75, 1e-6);
    }

    #[stride_test]
    fn skinless_and_malformed_files_are_refused() {
        let e = import_gltf(tiny_gltf(false).as_bytes(), None, 30.0).unwrap_err();
        assert!(e.message().contains("no skin"), "{e}");
        let text = tiny_gltf(true);
        for cut in [0, 10, text.len() / 2, text.len() - 3] {
            let e = import_gltf(&text.as_bytes()[..cut], None, 30.0).unwrap_err();
            assert!(e.message().contains("glTF"), "{e}");
        }
    }

    /// Truncated copies of every real GLB in `../shared`: an error each time, never a panic.
    #[cfg(not(target_family = "wasm"))]
    #[test]
    fn truncated_real_files_give_errors() {
        let Some(shared) = crate::test_support::shared_dir() else {
            return;
        };
        let dir = shared.join("motion-data");
        for file in [
            "kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb",
            "khronos-cesiumman/CesiumMan.glb",
            "threejs-robotexpressive/RobotExpressive.glb",
            "khronos-fox/Fox.glb",
        ] {
            let bytes = std::fs::read(dir.join(file)).unwrap();
            for cut in [12, 20, 100, bytes.len() / 3, bytes.len() / 2, bytes.len() - 1] {
                let r = import_gltf(&bytes[..cut], None, 30.0);
                assert!(r.is_err(), "{file} cut at {cut} imported");
            }
        }
    }

    #[cfg(not(target_family = "wasm"))]
    #[test]
    fn real_files_import() {
        let Some(shared) = crate::test_support::shared_dir() else {
            return;
        };
        let dir = shared.join("motion-data");
        let load = |f: &str| import_gltf(&std::fs::read(dir.join(f)).unwrap(), None, 30.0).unwrap();
        let kaykit = load("kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb");
        assert_eq!(kaykit.skeleton.len(), 23);
        assert_eq!(kaykit.clips.len(), 11);
        let walk = kaykit.clips.iter().find(|c| c.clip.name == "Walking_A").unwrap();
        assert_eq!(walk.clip.frames, 33); // 1.0667 s at 30 fps
                                          // CesiumMan: 19 one-joint animations merged into one clip.
        let cesium = load("khronos-cesiumman/CesiumMan.glb");
        assert_eq!(cesium.skeleton.len(), 19);
        assert_eq!(cesium.clips.len(), 1);
        assert_eq!(cesium.clips[0].clip.frames, 61);
        // RobotExpressive: 100x armature scale folded in, so the hips are about 1-2 m high.
        let robot = load("threejs-robotexpressive/RobotExpressive.glb");
        assert_eq!(robot.clips.len(), 14);
        let hips = robot.skeleton.index_of("Hips").unwrap();
        let y = robot.skeleton.bind_world()[hips].1.y;
        assert!((0.5..3.0).contains(&y), "hips at {y} m");
        // The Fox imports as a skeleton; the humanoid check refuses it later.
        let fox = load("khronos-fox/Fox.glb");
        assert_eq!(fox.clips.len(), 3);
        let e = crate::motion::humanoid::HumanoidMap::find(&fox.skeleton).unwrap_err();
        assert!(e.message().contains("not a humanoid"), "{e}");
    }
}
