//! A glTF 2.0 binary (GLB) writer for one skinned character: the skeleton as a node
//! hierarchy with a skin (inverse bind matrices), a skinned mesh with PBR metallic-roughness
//! materials, and every clip as an animation (LINEAR rotation channels for the joints that
//! move, translation channels where a joint's translation changes, i.e. the hips' root
//! motion), each with optional `extras`. The JSON is written compactly with sorted keys and the
//! binary chunk laid out in a fixed order, so the same input always gives the same bytes.

use glam::{DMat4, DQuat, Quat, Vec3};
use serde_json::{json, Value};

use crate::motion::clip::Clip;
use crate::motion::skeleton::Skeleton;

/// A PBR metallic-roughness material with a constant base colour.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshMaterial {
    pub name: String,
    pub base_color: [f32; 4],
    pub metallic: f32,
    pub roughness: f32,
}

/// Triangles of one material, indexing the mesh's shared vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshPrimitive {
    pub material: usize,
    pub indices: Vec<u32>,
}

/// A skinned triangle mesh in the bind pose (world space): up to four joints per vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct SkinnedMesh {
    pub name: String,
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub joints: Vec<[u16; 4]>,
    pub weights: Vec<[f32; 4]>,
    pub primitives: Vec<MeshPrimitive>,
    pub materials: Vec<MeshMaterial>,
}

/// A clip and the `extras` object its animation carries (`Value::Null` for none).
#[derive(Debug, Clone, PartialEq)]
pub struct GlbClip {
    pub clip: Clip,
    pub extras: Value,
}

const GLB_MAGIC: u32 = 0x4654_6C67; // "glTF"
const CHUNK_JSON: u32 = 0x4E4F_534A; // "JSON"
const CHUNK_BIN: u32 = 0x004E_4942; // "BIN\0"
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_BYTE: u32 = 5121;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;

/// The binary chunk and the bufferViews / accessors describing it.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    /// Appends `bytes` as a new bufferView (4-byte aligned, as every component type allows).
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        pad_to_four(&mut self.bin, 0);
        let mut view = json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() });
        if let Some(t) = target {
            view["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(view);
        self.views.len() - 1
    }

    fn accessor(&mut self, mut accessor: Value) -> usize {
        if let Some(map) = accessor.as_object_mut() {
            map.retain(|_, v| !v.is_null());
        }
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }
}

/// Pads `bytes` with `fill` to a multiple of four bytes (GLB chunks and bufferViews).
fn pad_to_four(bytes: &mut Vec<u8>, fill: u8) {
    let padding = (4 - bytes.len() % 4) % 4;
    bytes.resize(bytes.len() + padding, fill);
}

fn f32_bytes(values: impl IntoIterator<Item = f32>) -> Vec<u8> {
    values.into_iter().flat_map(f32::to_le_bytes).collect()
}

fn min_max(points: &[Vec3]) -> (Vec3, Vec3) {
    points
        .iter()
        .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        })
}

fn vec3_json(v: Vec3) -> Value {
    json!([v.x as f64, v.y as f64, v.z as f64])
}

fn validate(skeleton: &Skeleton, mesh: &SkinnedMesh, clips: &[GlbClip]) -> crate::Result<()> {
    skeleton.validate()?;
    let n = mesh.positions.len();
    if n == 0 {
        crate::bail!("mesh '{}' has no vertices", mesh.name);
    }
    if mesh.normals.len() != n || mesh.joints.len() != n || mesh.weights.len() != n {
        crate::bail!(
            "mesh '{}': {} positions but {} normals, {} joint sets and {} weight sets",
            mesh.name,
            n,
            mesh.normals.len(),
            mesh.joints.len(),
            mesh.weights.len()
        );
    }
    if mesh.positions.iter().chain(&mesh.normals).any(|p| !p.is_finite()) {
        crate::bail!("mesh '{}' has a non-finite position or normal", mesh.name);
    }
    for (v, (joints, weights)) in mesh.joints.iter().zip(&mesh.weights).enumerate() {
        if let Some(j) = joints.iter().find(|&&j| j as usize >= skeleton.len()) {
            crate::bail!(
                "mesh '{}' vertex {v}: joint {j} but the skeleton has {}",
                mesh.name,
                skeleton.len()
            );
        }
        let sum: f32 = weights.iter().sum();
        if !weights.iter().all(|w| w.is_finite() && *w >= 0.0) || (sum - 1.0).abs() > 1e-4 {
            crate::bail!(
                "mesh '{}' vertex {v}: weights {weights:?} do not sum to 1",
                mesh.name
            );
        }
    }
    if mesh.primitives.is_empty() {
        crate::bail!("mesh '{}' has no primitives", mesh.name);
    }
    for (p, primitive) in mesh.primitives.iter().enumerate() {
        if primitive.material >= mesh.materials.len() {
            crate::bail!(
                "mesh '{}' primitive {p}: material {} does not exist",
                mesh.name,
                primitive.material
            );
        }
        if primitive.indices.len() % 3 != 0 || primitive.indices.iter().any(|&i| i as usize >= n) {
            crate::bail!(
                "mesh '{}' primitive {p}: indices are not whole triangles of existing vertices",
                mesh.name
            );
        }
    }
    for c in clips {
        c.clip.validate()?;
        if c.clip.joint_count != skeleton.len() {
            crate::bail!(
                "clip '{}' animates {} joints but the skeleton has {}",
                c.clip.name,
                c.clip.joint_count,
                skeleton.len()
            );
        }
        if c.clip.frames == 0 {
            crate::bail!("clip '{}' has no frames", c.clip.name);
        }
    }
    Ok(())
}

/// World bind matrices of every joint (parents come first, so one pass). In f64: glam's f32
/// matrices are SIMD natively and scalar in WebAssembly, which would round differently.
fn bind_world_matrices(skeleton: &Skeleton) -> Vec<DMat4> {
    let mut world: Vec<DMat4> = Vec::with_capacity(skeleton.len());
    for joint in &skeleton.joints {
        let local = DMat4::from_rotation_translation(
            joint.bind_rotation.as_dquat().normalize(),
            joint.bind_translation.as_dvec3(),
        );
        let m = match joint.parent {
            Some(p) => world[p] * local,
            None => local,
        };
        world.push(m);
    }
    world
}

/// `q` normalised in f64 (bit-identical on every target).
fn unit(q: Quat) -> DQuat {
    q.as_dquat().normalize()
}

/// Writes the character as GLB bytes. Errors name what is inconsistent (sizes, joint indices,
/// non-finite values); nothing panics on bad input.
pub fn write_glb(skeleton: &Skeleton, mesh: &SkinnedMesh, clips: &[GlbClip]) -> crate::Result<Vec<u8>> {
    validate(skeleton, mesh, clips)?;
    let mut b = Builder::default();
    let joint_count = skeleton.len();

    // Nodes: the joints in skeleton order, then the mesh node.
    let mut nodes: Vec<Value> = skeleton
        .joints
        .iter()
        .map(|j| {
            let r = unit(j.bind_rotation);
            json!({
                "name": j.name,
                "translation": vec3_json(j.bind_translation),
                "rotation": [r.x as f32 as f64, r.y as f32 as f64, r.z as f32 as f64, r.w as f32 as f64],
            })
        })
        .collect();
    for (i, joint) in skeleton.joints.iter().enumerate() {
        if let Some(p) = joint.parent {
            let children = nodes[p]
                .as_object_mut()
                .map(|m| m.entry("children").or_insert_with(|| json!([])));
            if let Some(Value::Array(list)) = children {
                list.push(json!(i));
            }
        }
    }
    let mesh_node = nodes.len();
    nodes.push(json!({ "name": mesh.name, "mesh": 0, "skin": 0 }));

    // Vertex attributes.
    let (lo, hi) = min_max(&mesh.positions);
    let v = b.view(
        &f32_bytes(mesh.positions.iter().flat_map(|p| p.to_array())),
        Some(ARRAY_BUFFER),
    );
    let count = mesh.positions.len();
    let position = b.accessor(json!({
        "bufferView": v, "componentType": FLOAT, "count": count, "type": "VEC3",
        "min": vec3_json(lo), "max": vec3_json(hi),
    }));
    let v = b.view(
        &f32_bytes(mesh.normals.iter().flat_map(|p| p.to_array())),
        Some(ARRAY_BUFFER),
    );
    let normal =
        b.accessor(json!({ "bufferView": v, "componentType": FLOAT, "count": count, "type": "VEC3" }));
    let (joint_bytes, joint_type): (Vec<u8>, u32) = if joint_count <= 256 {
        (
            mesh.joints.iter().flatten().map(|&j| j as u8).collect(),
            UNSIGNED_BYTE,
        )
    } else {
        (
            mesh.joints
                .iter()
                .flatten()
                .flat_map(|j| j.to_le_bytes())
                .collect(),
            UNSIGNED_SHORT,
        )
    };
    let v = b.view(&joint_bytes, Some(ARRAY_BUFFER));
    let joints =
        b.accessor(json!({ "bufferView": v, "componentType": joint_type, "count": count, "type": "VEC4" }));
    let v = b.view(
        &f32_bytes(mesh.weights.iter().flatten().copied()),
        Some(ARRAY_BUFFER),
    );
    let weights =
        b.accessor(json!({ "bufferView": v, "componentType": FLOAT, "count": count, "type": "VEC4" }));

    let mut primitives = Vec::new();
    for primitive in &mesh.primitives {
        let (bytes, component): (Vec<u8>, u32) = if count <= u16::MAX as usize {
            (
                primitive
                    .indices
                    .iter()
                    .flat_map(|&i| (i as u16).to_le_bytes())
                    .collect(),
                UNSIGNED_SHORT,
            )
        } else {
            (
                primitive.indices.iter().flat_map(|i| i.to_le_bytes()).collect(),
                UNSIGNED_INT,
            )
        };
        let v = b.view(&bytes, Some(ELEMENT_ARRAY_BUFFER));
        let indices = b.accessor(json!({
            "bufferView": v, "componentType": component, "count": primitive.indices.len(), "type": "SCALAR",
        }));
        primitives.push(json!({
            "attributes": { "POSITION": position, "NORMAL": normal, "JOINTS_0": joints, "WEIGHTS_0": weights },
            "indices": indices,
            "material": primitive.material,
            "mode": 4,
        }));
    }
    let materials: Vec<Value> = mesh
        .materials
        .iter()
        .map(|m| {
            json!({
                "name": m.name,
                "pbrMetallicRoughness": {
                    "baseColorFactor": m.base_color.map(|c| c as f64),
                    "metallicFactor": m.metallic as f64,
                    "roughnessFactor": m.roughness as f64,
                },
            })
        })
        .collect();

    // Skin.
    let inverse_bind: Vec<f32> = bind_world_matrices(skeleton)
        .iter()
        .flat_map(|m| m.inverse().to_cols_array().map(|x| x as f32))
        .collect();
    let v = b.view(&f32_bytes(inverse_bind), None);
    let ibm =
        b.accessor(json!({ "bufferView": v, "componentType": FLOAT, "count": joint_count, "type": "MAT4" }));

    let animations: Vec<Value> = clips.iter().map(|c| animation(&mut b, skeleton, c)).collect();

    let mut document = json!({
        "asset": { "version": "2.0", "generator": "stride assets" },
        "scene": 0,
        "scenes": [{ "name": "character", "nodes": [0, mesh_node] }],
        "nodes": nodes,
        "meshes": [{ "name": mesh.name, "primitives": primitives }],
        "materials": materials,
        "skins": [{ "name": "skeleton", "inverseBindMatrices": ibm, "joints": (0..joint_count).collect::<Vec<_>>(), "skeleton": 0 }],
        "accessors": [],
        "bufferViews": [],
        "buffers": [],
    });
    if !animations.is_empty() {
        document["animations"] = Value::Array(animations);
    }
    pad_to_four(&mut b.bin, 0);
    document["buffers"] = json!([{ "byteLength": b.bin.len() }]);
    document["accessors"] = Value::Array(std::mem::take(&mut b.accessors));
    document["bufferViews"] = Value::Array(std::mem::take(&mut b.views));

    let mut json_bytes = serde_json::to_vec(&document)?;
    // The JSON chunk is padded with spaces, the binary chunk with zeros (glTF 2.0 §4.4.3).
    pad_to_four(&mut json_bytes, b' ');
    let total = 12 + 8 + json_bytes.len() + 8 + b.bin.len();
    let total = u32::try_from(total).map_err(|_| crate::Error::new("GLB would exceed 4 GiB"))?;
    let mut out = Vec::with_capacity(total as usize);
    out.extend(GLB_MAGIC.to_le_bytes());
    out.extend(2u32.to_le_bytes());
    out.extend(total.to_le_bytes());
    out.extend((json_bytes.len() as u32).to_le_bytes());
    out.extend(CHUNK_JSON.to_le_bytes());
    out.extend(json_bytes);
    out.extend((b.bin.len() as u32).to_le_bytes());
    out.extend(CHUNK_BIN.to_le_bytes());
    out.extend(b.bin);
    Ok(out)
}

/// One clip's animation: a shared time accessor, then per moving joint a rotation channel and
/// (where the translation changes) a translation channel, all in one bufferView.
fn animation(b: &mut Builder, skeleton: &Skeleton, glb_clip: &GlbClip) -> Value {
    let clip = &glb_clip.clip;
    let n = clip.joint_count;
    let times: Vec<f32> = (0..clip.frames).map(|f| f as f32 / clip.fps).collect();
    let mut bytes = f32_bytes(times.iter().copied());
    let mut outputs: Vec<(usize, &str, usize, &str)> = Vec::new(); // (joint, path, byte offset, type)
    for (j, joint) in skeleton.joints.iter().enumerate() {
        let rotations: Vec<Quat> = (0..clip.frames).map(|f| clip.rotations[f * n + j]).collect();
        if rotations.iter().any(|q| *q != joint.bind_rotation) {
            let offset = bytes.len();
            let mut previous = DQuat::IDENTITY;
            for (f, q) in rotations.iter().enumerate() {
                let mut q = unit(*q);
                // q and -q are the same rotation; keep neighbours in one hemisphere so
                // interpolating between keys takes the short way.
                if f > 0 && q.dot(previous) < 0.0 {
                    q = -q;
                }
                previous = q;
                bytes.extend(f32_bytes(q.as_quat().to_array()));
            }
            outputs.push((j, "rotation", offset, "VEC4"));
        }
        let translations: Vec<Vec3> = (0..clip.frames).map(|f| clip.translations[f * n + j]).collect();
        if translations.iter().any(|t| *t != joint.bind_translation) {
            let offset = bytes.len();
            bytes.extend(f32_bytes(translations.iter().flat_map(|t| t.to_array())));
            outputs.push((j, "translation", offset, "VEC3"));
        }
    }
    if outputs.is_empty() {
        // glTF requires at least one channel: a motionless clip keeps the root's rotation.
        let offset = bytes.len();
        for _ in 0..clip.frames {
            bytes.extend(f32_bytes(
                unit(skeleton.joints[0].bind_rotation).as_quat().to_array(),
            ));
        }
        outputs.push((0, "rotation", offset, "VEC4"));
    }
    let view = b.view(&bytes, None);
    let duration = times.last().copied().unwrap_or(0.0);
    let input = b.accessor(json!({
        "bufferView": view, "byteOffset": 0, "componentType": FLOAT, "count": clip.frames, "type": "SCALAR",
        "min": [0.0], "max": [duration as f64],
    }));
    let mut samplers = Vec::new();
    let mut channels = Vec::new();
    for (joint, path, offset, kind) in outputs {
        let output = b.accessor(json!({
            "bufferView": view, "byteOffset": offset, "componentType": FLOAT, "count": clip.frames, "type": kind,
        }));
        channels.push(json!({ "sampler": samplers.len(), "target": { "node": joint, "path": path } }));
        samplers.push(json!({ "input": input, "output": output, "interpolation": "LINEAR" }));
    }
    let mut animation = json!({ "name": clip.name, "samplers": samplers, "channels": channels });
    if !glb_clip.extras.is_null() {
        animation["extras"] = glb_clip.extras.clone();
    }
    animation
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::skeleton::Joint;
    use stride_test::stride_test;

    fn two_joint_character() -> (Skeleton, SkinnedMesh, Vec<GlbClip>) {
        let joint = |name: &str, parent, t: Vec3| Joint {
            name: name.into(),
            parent,
            bind_translation: t,
            bind_rotation: Quat::IDENTITY,
        };
        let skeleton = Skeleton {
            joints: vec![
                joint("root", None, Vec3::new(0.0, 1.0, 0.0)),
                joint("tip", Some(0), Vec3::Y),
            ],
        };
        let mesh = SkinnedMesh {
            name: "tri".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(0.0, 2.0, 0.0)],
            normals: vec![Vec3::Z; 3],
            joints: vec![[0, 0, 0, 0], [0, 1, 0, 0], [1, 0, 0, 0]],
            weights: vec![[1.0, 0.0, 0.0, 0.0], [0.5, 0.5, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]],
            primitives: vec![MeshPrimitive {
                material: 0,
                indices: vec![0, 1, 2],
            }],
            materials: vec![MeshMaterial {
                name: "m".into(),
                base_color: [1.0; 4],
                metallic: 0.0,
                roughness: 1.0,
            }],
        };
        let frames = 3;
        let mut rotations = Vec::new();
        let mut translations = Vec::new();
        for f in 0..frames {
            rotations.extend([Quat::IDENTITY, Quat::from_rotation_x(0.3 * f as f32)]);
            translations.extend([Vec3::new(0.0, 1.0, f as f32), Vec3::Y]);
        }
        let clip = Clip {
            name: "move".into(),
            fps: 30.0,
            frames,
            joint_count: 2,
            rotations,
            translations,
            looping: true,
        };
        (
            skeleton,
            mesh,
            vec![GlbClip {
                clip,
                extras: json!({ "speed": 30.0 }),
            }],
        )
    }

    #[stride_test]
    fn written_glb_loads_with_the_gltf_crate() {
        let (skeleton, mesh, clips) = two_joint_character();
        let bytes = write_glb(&skeleton, &mesh, &clips).unwrap();
        assert_eq!(&bytes[0..4], b"glTF");
        assert_eq!(bytes.len() & 3, 0);
        let (doc, buffers, _) = gltf::import_slice(&bytes).unwrap();
        let skin = doc.skins().next().unwrap();
        assert_eq!(skin.joints().count(), 2);
        let ibm: Vec<[[f32; 4]; 4]> = skin
            .reader(|b| Some(&buffers[b.index()]))
            .read_inverse_bind_matrices()
            .unwrap()
            .collect();
        // Inverse bind of "tip" (world y = 2) moves it back to the origin.
        assert_eq!(ibm[1][3][1], -2.0);
        let animation = doc.animations().next().unwrap();
        assert_eq!(animation.name(), Some("move"));
        // Only the root's translation and the tip's rotation change.
        assert_eq!(animation.channels().count(), 2);
        let extras: Value = serde_json::from_str(animation.extras().as_ref().unwrap().get()).unwrap();
        assert_eq!(extras["speed"], json!(30.0));
        assert_eq!(write_glb(&skeleton, &mesh, &clips).unwrap(), bytes);
    }

    #[stride_test]
    fn inconsistent_input_is_an_error_not_a_panic() {
        let (skeleton, mesh, clips) = two_joint_character();
        let mut bad = mesh.clone();
        bad.joints[1] = [0, 7, 0, 0];
        assert!(write_glb(&skeleton, &bad, &clips)
            .unwrap_err()
            .message()
            .contains("joint 7"));
        let mut bad = mesh.clone();
        bad.weights[0] = [0.5, 0.0, 0.0, 0.0];
        assert!(write_glb(&skeleton, &bad, &clips).is_err());
        let mut bad = mesh.clone();
        bad.primitives[0].indices = vec![0, 1, 5];
        assert!(write_glb(&skeleton, &bad, &clips).is_err());
        let mut bad_clips = clips.clone();
        bad_clips[0].clip.translations[0].x = f32::NAN;
        assert!(write_glb(&skeleton, &mesh, &bad_clips).is_err());
        let mut bad_clips = clips;
        bad_clips[0].clip.joint_count = 1;
        assert!(write_glb(&skeleton, &mesh, &bad_clips).is_err());
    }
}
