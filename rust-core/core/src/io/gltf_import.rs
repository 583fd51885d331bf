//! glTF 2.0 (`.gltf` / `.glb`) import through the `gltf` crate: the largest skin's joint tree
//! becomes the [`Skeleton`] (topologically ordered, the transforms of nodes above the root and
//! uniform node scales folded in, so positions are metres in the world frame), and every
//! animation becomes a [`Clip`] resampled at a fixed rate. Animations that share a name (or
//! are all unnamed, like CesiumMan's one-animation-per-joint) and drive disjoint joints are
//! merged into one clip. Animated scale and morph weights are ignored.

use std::collections::BTreeMap;

use glam::{Mat4, Quat, Vec3, Vec4};
use gltf::animation::util::ReadOutputs;
use gltf::animation::{Interpolation, Property};

use crate::motion::clip::Clip;
use crate::motion::manifest::ClipManifest;
use crate::motion::skeleton::{Joint, Skeleton};
use crate::motion::source::{ImportedClip, ImportedMotion};

/// Longest clip accepted, seconds (guards allocations against corrupt key times).
const MAX_CLIP_SECONDS: f32 = 600.0;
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
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice(bytes)
        .map_err(|e| crate::Error::new(format!("not a valid glTF/GLB file: {e}")))?;
    let buffers = gltf::import_buffers(&document, base_dir, blob)
        .map_err(|e| crate::Error::new(format!("glTF buffers: {e}")))?;
    let mut notes = Vec::new();

    let skin = document
        .skins()
        .max_by_key(|s| (s.joints().count(), std::cmp::Reverse(s.index())))
        .ok_or_else(|| {
            crate::Error::new("the glTF file has no skin: a skinned character (joints) is needed")
        })?;
    if document.skins().count() > 1 {
        notes.push(format!(
            "{} skins: using skin {} with {} joints",
            document.skins().count(),
            skin.index(),
            skin.joints().count()
        ));
    }

    let node_count = document.nodes().count();
    let mut node_parent: Vec<Option<usize>> = vec![None; node_count];
    for node in document.nodes() {
        for child in node.children() {
            node_parent[child.index()] = Some(node.index());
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
    let skin_joints: Vec<usize> = skin.joints().map(|n| n.index()).collect();
    let in_skin: Vec<bool> = {
        let mut v = vec![false; node_count];
        for &j in &skin_joints {
            v[j] = true;
        }
        v
    };
    // Roots: skin joints with no skin joint above them. Keep the one with the most joints.
    let root_of = |j: usize| {
        ancestors(j)
            .into_iter()
            .filter(|&a| in_skin[a])
            .last()
            .unwrap_or(j)
    };
    let mut tree_size: BTreeMap<usize, usize> = BTreeMap::new();
    for &j in &skin_joints {
        *tree_size.entry(root_of(j)).or_default() += 1;
    }
    let (&root, _) = tree_size
        .iter()
        .max_by_key(|(r, n)| (**n, std::cmp::Reverse(**r)))
        .ok_or_else(|| crate::Error::new("the skin has no joints"))?;
    if tree_size.len() > 1 {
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
            .nodes()
            .nth(n)
            .ok_or_else(|| crate::Error::new("node index out of range"))?;
        let children: Vec<usize> = node
            .children()
            .map(|c| c.index())
            .filter(|&c| member[c])
            .collect();
        for c in children.into_iter().rev() {
            stack.push(c);
        }
    }
    let mut joint_of_node: Vec<Option<usize>> = vec![None; node_count];
    for (i, &n) in order.iter().enumerate() {
        joint_of_node[n] = Some(i);
    }

    // Rest transforms. Uniform scale is folded into translations (cumulative down the tree).
    let nodes: Vec<gltf::Node> = document.nodes().collect();
    let rest: Vec<(Vec3, Quat, f32)> = order
        .iter()
        .map(|&n| {
            let (t, r, s) = nodes[n].transform().decomposed();
            (Vec3::from(t), Quat::from_array(r).normalize(), uniform(s))
        })
        .collect();
    // World transform of the root's parent (the armature and anything above it).
    let mut above = Mat4::IDENTITY;
    for a in ancestors(root).into_iter().rev() {
        above *= Mat4::from_cols_array_2d(&nodes[a].transform().matrix());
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
            name: nodes[n]
                .name()
                .map(str::to_string)
                .unwrap_or_else(|| format!("node{n}")),
            parent,
            bind_translation,
            bind_rotation,
        });
    }
    let skeleton = Skeleton { joints };

    // Animations, grouped into clips.
    let get = |b: gltf::Buffer| buffers.get(b.index()).map(|d| &d.0[..]);
    let mut pending: Vec<PendingClip> = Vec::new();
    let mut ignored_nodes = 0usize;
    let mut ignored_scale = 0usize;
    for anim in document.animations() {
        let base_name = anim.name().unwrap_or(UNNAMED).to_string();
        let place = format!("animation {} ('{}')", anim.index(), base_name);
        let mut tracks = Vec::new();
        for channel in anim.channels() {
            let node = channel.target().node().index();
            let Some(joint) = joint_of_node[node] else {
                ignored_nodes += 1;
                continue;
            };
            let property = channel.target().property();
            if !matches!(property, Property::Translation | Property::Rotation) {
                ignored_scale += 1;
                continue;
            }
            let sampler = channel.sampler();
            check_accessor(&sampler.input(), &buffers).map_err(|e| e.context(&place))?;
            check_accessor(&sampler.output(), &buffers).map_err(|e| e.context(&place))?;
            let reader = channel.reader(get);
            let times: Vec<f32> = reader
                .read_inputs()
                .ok_or_else(|| crate::Error::new(format!("{place}: channel without key times")))?
                .collect();
            let values: Vec<Vec4> = match reader.read_outputs() {
                Some(ReadOutputs::Translations(it)) => it.map(|v| Vec3::from(v).extend(0.0)).collect(),
                Some(ReadOutputs::Rotations(r)) => r.into_f32().map(Vec4::from).collect(),
                _ => crate::bail!("{place}: channel output cannot be read"),
            };
            let interpolation = sampler.interpolation();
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
        let stated = parse_extras(anim.extras(), &place, &mut notes);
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

fn node_name(doc: &gltf::Document, n: usize) -> String {
    doc.nodes()
        .nth(n)
        .and_then(|x| x.name().map(str::to_string))
        .unwrap_or_else(|| format!("node{n}"))
}

/// Mean of a scale's components; glTF rigs are uniformly scaled in practice.
fn uniform(s: [f32; 3]) -> f32 {
    (s[0] + s[1] + s[2]) / 3.0
}

/// Checks an accessor's bytes lie inside its buffer, so the `gltf` reader cannot index past
/// the end of a truncated or inconsistent file.
fn check_accessor(accessor: &gltf::Accessor, buffers: &[gltf::buffer::Data]) -> crate::Result<()> {
    if accessor.sparse().is_some() {
        crate::bail!(
            "accessor {}: sparse accessors are not supported in animations",
            accessor.index()
        );
    }
    let Some(view) = accessor.view() else {
        crate::bail!("accessor {} has no buffer view", accessor.index());
    };
    let buffer = buffers
        .get(view.buffer().index())
        .ok_or_else(|| crate::Error::new(format!("accessor {}: missing buffer", accessor.index())))?;
    let size = accessor.size();
    let stride = view.stride().unwrap_or(size);
    let count = accessor.count();
    let needed = if count == 0 {
        0
    } else {
        accessor.offset() + stride * (count - 1) + size
    };
    if needed > view.length() || view.offset() + view.length() > buffer.0.len() {
        crate::bail!(
            "accessor {}: data runs past the end of its buffer (file truncated or inconsistent)",
            accessor.index()
        );
    }
    Ok(())
}

fn parse_extras(extras: &gltf::json::Extras, place: &str, notes: &mut Vec<String>) -> ClipManifest {
    #[derive(serde::Deserialize)]
    struct Stated {
        speed: Option<f64>,
        turn_rate: Option<f64>,
        #[serde(rename = "loop")]
        looping: Option<bool>,
    }
    let Some(raw) = extras else {
        return ClipManifest::default();
    };
    match serde_json::from_str::<Stated>(raw.get()) {
        Ok(s) => {
            let ok = |v: Option<f64>| v.filter(|x| x.is_finite());
            ClipManifest {
                speed: ok(s.speed).filter(|x| *x >= 0.0),
                turn_rate: ok(s.turn_rate),
                looping: s.looping,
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
                Vec4::from(a.slerp(b, s))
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
    let frames = ((t1 - t0) * fps).round() as usize + 1;
    let jc = skeleton.len();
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
    let clip = Clip {
        name: p.name.clone(),
        fps,
        frames,
        joint_count: jc,
        rotations,
        translations,
        looping: false,
    };
    clip.validate()?;
    Ok(clip)
}
