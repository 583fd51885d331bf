//! The glTF/GLB importer (`io::gltf_document`, `io::gltf_import`) through `motion::source::import`,
//! the entry the database builder and the page use.
//!
//! Seeds: the shipped character and `../shared`'s characters, each cut down to a few of its
//! animations without meshes (the same nodes, skins, accessors and key data; a case takes
//! well under a millisecond instead of several), and a few cases of the whole shipped file.
//! Mutations: the JSON chunk's tree (generic, and aimed at accessors, buffer views, buffers,
//! samplers, channels, nodes and skins), key times and values in the BIN chunk (NaN, infinite,
//! huge, decreasing), the GLB header's and chunks' lengths and types, truncation, raw bytes,
//! and the same document as `.gltf` text with an embedded base64 buffer.

use serde_json::{json, Value};
use stride_core::io::import::import;
use stride_core::motion::source::SourceKind;

use crate::support::{
    case_count, mutate_bytes, mutate_node, mutate_tree, repo_file, run_cases, shared_file, to_text,
    within_limit, Mutant, Rng, NASTY_NUMBERS,
};

const GLB_MAGIC: u32 = 0x4654_6C67;
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// A GLB taken apart: its JSON document and its BIN chunk.
#[derive(Debug, Clone)]
pub(crate) struct Glb {
    pub json: Value,
    pub bin: Vec<u8>,
}

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"))
}

pub(crate) fn split(bytes: &[u8]) -> Glb {
    assert_eq!(u32_at(bytes, 0), GLB_MAGIC, "a GLB seed");
    let json_len = u32_at(bytes, 12) as usize;
    let json = serde_json::from_slice(&bytes[20..20 + json_len]).expect("seed JSON");
    let bin_at = 20 + json_len;
    let bin = if bin_at + 8 <= bytes.len() {
        let len = u32_at(bytes, bin_at) as usize;
        bytes[bin_at + 8..bin_at + 8 + len].to_vec()
    } else {
        Vec::new()
    };
    Glb { json, bin }
}

/// A GLB file of a JSON text and a BIN chunk, lengths and padding as the format wants them.
pub(crate) fn glb_bytes(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let mut b = bin.to_vec();
    while !b.len().is_multiple_of(4) {
        b.push(0);
    }
    let total = 12 + 8 + j.len() + if b.is_empty() { 0 } else { 8 + b.len() };
    let mut out = Vec::with_capacity(total);
    for word in [GLB_MAGIC, 2, total as u32, j.len() as u32, CHUNK_JSON] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    out.extend_from_slice(&j);
    if !b.is_empty() {
        out.extend_from_slice(&(b.len() as u32).to_le_bytes());
        out.extend_from_slice(&CHUNK_BIN.to_le_bytes());
        out.extend_from_slice(&b);
    }
    out
}

/// `glb` with only the animations `keep` and the accessors they use (their bytes copied into a
/// new BIN chunk, one buffer view each): no meshes, materials or inverse bind matrices.
pub(crate) fn cut_down(glb: &Glb, keep: &[usize]) -> Glb {
    let j = &glb.json;
    let accessors = j["accessors"].as_array().cloned().unwrap_or_default();
    let views = j["bufferViews"].as_array().cloned().unwrap_or_default();
    let mut new_accessors: Vec<Value> = Vec::new();
    let mut new_views: Vec<Value> = Vec::new();
    let mut bin = Vec::new();
    let mut remap = std::collections::BTreeMap::new();
    let mut animations = Vec::new();
    for &a in keep {
        let Some(anim) = j["animations"].get(a) else {
            continue;
        };
        let mut anim = anim.clone();
        for sampler in anim["samplers"].as_array_mut().into_iter().flatten() {
            for key in ["input", "output"] {
                let old = sampler[key].as_u64().expect("accessor index") as usize;
                let new = *remap.entry(old).or_insert_with(|| {
                    let mut acc = accessors[old].clone();
                    let view = &views[acc["bufferView"].as_u64().expect("view") as usize];
                    let components = match acc["type"].as_str() {
                        Some("SCALAR") => 1,
                        Some("VEC3") => 3,
                        _ => 4,
                    };
                    let size = match acc["componentType"].as_u64() {
                        Some(5126) => 4,
                        Some(5122) | Some(5123) => 2,
                        _ => 1,
                    };
                    let element = components * size;
                    let stride = view["byteStride"].as_u64().map_or(element, |s| s as usize);
                    let count = acc["count"].as_u64().expect("count") as usize;
                    let len = stride * (count.max(1) - 1) + element;
                    let from = view["byteOffset"].as_u64().unwrap_or(0) as usize
                        + acc["byteOffset"].as_u64().unwrap_or(0) as usize;
                    while bin.len() % 4 != 0 {
                        bin.push(0);
                    }
                    let mut v = json!({"buffer": 0, "byteOffset": bin.len(), "byteLength": len});
                    if view.get("byteStride").is_some() {
                        v["byteStride"] = view["byteStride"].clone();
                    }
                    bin.extend_from_slice(&glb.bin[from..from + len]);
                    new_views.push(v);
                    acc["bufferView"] = json!(new_views.len() - 1);
                    acc["byteOffset"] = json!(0);
                    new_accessors.push(acc);
                    new_accessors.len() - 1
                });
                sampler[key] = json!(new);
            }
        }
        animations.push(anim);
    }
    let mut nodes = j["nodes"].clone();
    for n in nodes.as_array_mut().into_iter().flatten() {
        if let Some(o) = n.as_object_mut() {
            o.remove("mesh");
            o.remove("skin");
        }
    }
    let mut skins = j["skins"].clone();
    for s in skins.as_array_mut().into_iter().flatten() {
        if let Some(o) = s.as_object_mut() {
            o.remove("inverseBindMatrices");
        }
    }
    let mut out = json!({
        "asset": j["asset"].clone(),
        "nodes": nodes,
        "skins": skins,
        "animations": animations,
        "accessors": new_accessors,
        "bufferViews": new_views,
        "buffers": [{"byteLength": bin.len()}],
    });
    for key in ["scene", "scenes"] {
        if let Some(v) = j.get(key) {
            out[key] = v.clone();
        }
    }
    Glb { json: out, bin }
}

struct Seeds {
    /// Cut-down characters, by name.
    small: Vec<(String, Glb)>,
    /// The whole shipped character.
    whole: Vec<u8>,
}

fn seeds() -> Seeds {
    let whole = std::fs::read(repo_file("public/models/character.glb")).expect("public/models/character.glb");
    let mut files = vec![("character.glb".to_string(), whole.clone())];
    for rel in [
        "kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb",
        "khronos-cesiumman/CesiumMan.glb",
        "threejs-robotexpressive/RobotExpressive.glb",
        "khronos-fox/Fox.glb",
        "quaternius-cyberpunk-cc0/Character.glb",
    ] {
        if let Some(path) = shared_file(&format!("motion-data/{rel}")) {
            files.push((
                rel.rsplit('/').next().unwrap_or(rel).to_string(),
                std::fs::read(path).expect("read"),
            ));
        }
    }
    let mut small = Vec::new();
    for (name, bytes) in files {
        let glb = split(&bytes);
        let n = glb.json["animations"].as_array().map_or(0, Vec::len);
        // The middle animation (CesiumMan's are one joint each: all of them).
        let keep: Vec<usize> = if n <= 20 && name == "CesiumMan.glb" {
            (0..n).collect()
        } else {
            vec![n / 2]
        };
        let cut = cut_down(&glb, &keep);
        small.push((name, cut));
    }
    Seeds { small, whole }
}

fn read(bytes: &[u8]) -> Result<(), String> {
    let kind = if bytes.starts_with(b"glTF") {
        SourceKind::Glb
    } else {
        SourceKind::Gltf
    };
    import(bytes, kind, None, 30.0)
        .map(|_| ())
        .map_err(|e| e.message().to_string())
}

/// A random element of the array `root[section]`, if any.
fn element<'a>(root: &'a mut Value, section: &str, rng: &mut Rng) -> Option<(usize, &'a mut Value)> {
    let items = root.get_mut(section)?.as_array_mut()?;
    if items.is_empty() {
        return None;
    }
    let i = rng.below(items.len());
    Some((i, &mut items[i]))
}

/// An edit aimed at the members the importer sizes and indexes things by.
fn aimed_edit(json: &mut Value, rng: &mut Rng) -> String {
    let (section, keys): (&str, &[&str]) = *rng.pick(&[
        (
            "accessors",
            &[
                "count",
                "byteOffset",
                "componentType",
                "type",
                "bufferView",
                "normalized",
                "sparse",
            ][..],
        ),
        (
            "bufferViews",
            &["byteOffset", "byteLength", "byteStride", "buffer"][..],
        ),
        ("buffers", &["byteLength", "uri"][..]),
        (
            "nodes",
            &["children", "matrix", "translation", "rotation", "scale", "name"][..],
        ),
        ("skins", &["joints"][..]),
        ("animations", &["samplers", "channels", "name", "extras"][..]),
    ]);
    let Some((i, item)) = element(json, section, rng) else {
        return format!("{section}: none to edit");
    };
    let key = *rng.pick(keys);
    let Some(object) = item.as_object_mut() else {
        return format!("{section}[{i}] is not an object");
    };
    let slot = object.entry(key.to_string()).or_insert(Value::from(0));
    // Half the time a number the importer must not trust, else any edit of the member.
    if rng.chance(0.5) && !slot.is_array() {
        let t = *rng.pick(NASTY_NUMBERS);
        *slot = serde_json::from_str(t).unwrap_or(Value::Null);
        return format!("{section}[{i}].{key} = {t}");
    }
    let what = mutate_node(slot, rng);
    format!("{section}[{i}].{key}: {what}")
}

/// Graph edits: cycles, shared children, out-of-range and duplicate joints, crossed samplers.
fn graph_edit(json: &mut Value, rng: &mut Rng) -> String {
    let nodes = json["nodes"].as_array().map_or(0, Vec::len).max(1);
    match rng.below(6) {
        5 => {
            // An accessor's extent and position both changed: a count with an offset.
            let Some((i, acc)) = element(json, "accessors", rng) else {
                return "no accessor".into();
            };
            let count = *rng.pick(&[0u64, 1, 2, 1 << 20, u64::from(u32::MAX), u64::MAX]);
            let offset = *rng.pick(&[0u64, 4, 4096, 1 << 20, u64::from(u32::MAX), u64::MAX]);
            if let Some(acc) = acc.as_object_mut() {
                acc.insert("count".into(), json!(count));
                acc.insert("byteOffset".into(), json!(offset));
            }
            format!("accessors[{i}]: count {count}, byteOffset {offset}")
        }
        0 => {
            // A node made a child of itself or of one of its own descendants' children.
            let (a, b) = (rng.below(nodes), rng.below(nodes));
            match json
                .pointer_mut(&format!("/nodes/{a}"))
                .and_then(Value::as_object_mut)
            {
                Some(node) => match node.get_mut("children").and_then(Value::as_array_mut) {
                    Some(children) => children.push(json!(b)),
                    None => {
                        node.insert("children".into(), json!([b]));
                    }
                },
                None => return format!("nodes[{a}] is not an object"),
            }
            format!("nodes[{a}] given child {b}")
        }
        1 => {
            let j = *rng.pick(&[0, nodes - 1, nodes, usize::MAX >> 1]);
            if let Some(joints) = json.pointer_mut("/skins/0/joints").and_then(Value::as_array_mut) {
                joints.push(json!(j));
            }
            format!("skins[0] given joint {j}")
        }
        2 => {
            let Some((i, anim)) = element(json, "animations", rng) else {
                return "no animation".into();
            };
            let Some(samplers) = anim.get_mut("samplers").and_then(Value::as_array_mut) else {
                return "no samplers".into();
            };
            if samplers.is_empty() {
                return "no samplers".into();
            }
            let s = rng.below(samplers.len());
            let Some(sampler) = samplers[s].as_object_mut() else {
                return "sampler is not an object".into();
            };
            let input = sampler.remove("input").unwrap_or(Value::Null);
            let output = sampler.insert("output".into(), input).unwrap_or(Value::Null);
            sampler.insert("input".into(), output);
            format!("animations[{i}].samplers[{s}]: input and output swapped")
        }
        3 => {
            let Some((i, anim)) = element(json, "animations", rng) else {
                return "no animation".into();
            };
            let how = *rng.pick(&["STEP", "CUBICSPLINE", "LINEAR", "BOGUS"]);
            for s in anim
                .get_mut("samplers")
                .and_then(Value::as_array_mut)
                .into_iter()
                .flatten()
            {
                if let Some(s) = s.as_object_mut() {
                    s.insert("interpolation".into(), json!(how));
                }
            }
            format!("animations[{i}]: every sampler {how}")
        }
        _ => {
            let Some((i, anim)) = element(json, "animations", rng) else {
                return "no animation".into();
            };
            let node = rng.below(nodes + 1);
            let path = *rng.pick(&["translation", "rotation", "scale", "weights", "nope"]);
            for c in anim
                .get_mut("channels")
                .and_then(Value::as_array_mut)
                .into_iter()
                .flatten()
            {
                if let Some(c) = c.as_object_mut().filter(|_| rng.chance(0.3)) {
                    c.insert("target".into(), json!({"node": node, "path": path}));
                }
            }
            format!("animations[{i}]: some channels now drive node {node}'s {path}")
        }
    }
}

/// Key data edits in the BIN chunk: a float of a sampler's input or output made NaN, infinite,
/// huge, negative or out of order.
fn bin_edit(glb: &mut Glb, rng: &mut Rng) -> String {
    let json = &glb.json;
    let Some(anims) = json["animations"].as_array().filter(|a| !a.is_empty()) else {
        return "no animation".into();
    };
    let anim = rng.pick(anims);
    let Some(samplers) = anim["samplers"].as_array().filter(|s| !s.is_empty()) else {
        return "no samplers".into();
    };
    let sampler = rng.pick(samplers);
    let key = *rng.pick(&["input", "output"]);
    let Some(acc) = sampler[key]
        .as_u64()
        .and_then(|a| json["accessors"].get(a as usize))
    else {
        return "sampler without accessor".into();
    };
    let view = &json["bufferViews"][acc["bufferView"].as_u64().unwrap_or(0) as usize];
    let start =
        view["byteOffset"].as_u64().unwrap_or(0) as usize + acc["byteOffset"].as_u64().unwrap_or(0) as usize;
    let len = view["byteLength"].as_u64().unwrap_or(0) as usize;
    if len < 4 || acc["componentType"].as_u64() != Some(5126) {
        return "not float data".into();
    }
    let value = *rng.pick(&[
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        1e30,
        -1e30,
        599.0,
        601.0,
        -5.0,
        0.0,
        f32::MIN_POSITIVE,
    ]);
    let count = if rng.chance(0.2) { len / 4 } else { 1 };
    let first = start + 4 * rng.below(len / 4);
    for k in 0..count {
        let at = if count == 1 { first } else { start + 4 * k };
        let v = if count == 1 { value } else { value - k as f32 };
        if at + 4 <= glb.bin.len() {
            glb.bin[at..at + 4].copy_from_slice(&v.to_le_bytes());
        }
    }
    format!("{key} data at byte {first}: {count} floats set from {value}")
}

/// Edits of the container itself: header and chunk lengths and types, truncation.
fn container_edit(bytes: &mut Vec<u8>, rng: &mut Rng) -> String {
    let n = bytes.len();
    let json_len = u32_at(bytes, 12) as usize;
    let bin_header = 20 + json_len;
    let (at, what) = *rng.pick(&[
        (4, "version"),
        (8, "total length"),
        (12, "JSON chunk length"),
        (16, "JSON chunk type"),
        (bin_header, "BIN chunk length"),
        (bin_header + 4, "BIN chunk type"),
    ]);
    if at + 4 > n {
        bytes.truncate(rng.below(n));
        return format!("truncated to {} bytes", bytes.len());
    }
    let old = u32_at(bytes, at);
    let new = *rng.pick(&[
        0,
        1,
        7,
        old.wrapping_sub(1),
        old.wrapping_add(1),
        old.wrapping_add(4),
        n as u32,
        u32::MAX,
        u32::MAX - 7,
        0x7FFF_FFFF,
        CHUNK_BIN,
        CHUNK_JSON,
    ]);
    bytes[at..at + 4].copy_from_slice(&new.to_le_bytes());
    if rng.chance(0.3) {
        let cut = rng.below(n);
        bytes.truncate(cut);
        return format!("{what} {old} -> {new}, then truncated to {cut} bytes");
    }
    format!("{what} {old} -> {new}")
}

/// The document as `.gltf` text, its buffer embedded as base64.
fn as_gltf_text(glb: &Glb) -> Value {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut data = String::with_capacity(glb.bin.len() * 4 / 3 + 4);
    for chunk in glb.bin.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let v = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..4 {
            data.push(if i <= chunk.len() {
                A[(v >> (18 - 6 * i) & 63) as usize] as char
            } else {
                '='
            });
        }
    }
    let mut json = glb.json.clone();
    if let Some(buffer) = json.pointer_mut("/buffers/0").and_then(Value::as_object_mut) {
        buffer.insert(
            "uri".into(),
            json!(format!("data:application/octet-stream;base64,{data}")),
        );
    }
    json
}

fn mutant(seeds: &Seeds, rng: &mut Rng) -> Mutant {
    if rng.chance(0.003) {
        // The whole shipped file: its header, chunk lengths or raw bytes.
        let mut bytes = seeds.whole.clone();
        let what = if rng.chance(0.5) {
            container_edit(&mut bytes, rng)
        } else {
            mutate_bytes(&mut bytes, rng, b"{}[]\",:0")
        };
        return Mutant {
            description: format!("character.glb (whole): {what}"),
            bytes,
        };
    }
    let (name, seed) = rng.pick(&seeds.small);
    let mut glb = seed.clone();
    let mut steps = Vec::new();
    for _ in 0..*rng.pick(&[1, 1, 1, 2, 3]) {
        steps.push(match rng.below(10) {
            0 | 1 => mutate_tree(&mut glb.json, rng),
            2..=4 => aimed_edit(&mut glb.json, rng),
            5 | 6 => graph_edit(&mut glb.json, rng),
            _ => bin_edit(&mut glb, rng),
        });
    }
    let mut bytes = if rng.chance(0.1) {
        steps.push("as .gltf text".into());
        to_text(&as_gltf_text(&glb)).into_bytes()
    } else {
        glb_bytes(&to_text(&glb.json), &glb.bin)
    };
    if rng.chance(0.15) {
        steps.push(if bytes.starts_with(b"glTF") && rng.chance(0.6) {
            container_edit(&mut bytes, rng)
        } else {
            mutate_bytes(&mut bytes, rng, b"{}[]\",:0123456789")
        });
    }
    Mutant {
        description: format!("{name}: {}", steps.join("; ")),
        bytes,
    }
}

#[test]
#[ignore = "release: scripts/test.sh runs it with --ignored"]
fn gltf_reader_fuzz() {
    let seeds = seeds();
    for (name, glb) in &seeds.small {
        let bytes = glb_bytes(&to_text(&glb.json), &glb.bin);
        read(&bytes).unwrap_or_else(|e| panic!("cut-down {name} does not import: {e}"));
        read(to_text(&as_gltf_text(glb)).as_bytes()).unwrap_or_else(|e| panic!("{name} as .gltf: {e}"));
    }
    read(&seeds.whole).expect("character.glb imports");
    run_cases("glTF/GLB", case_count(10_000), |rng| mutant(&seeds, rng), read);
}

#[test]
fn gltf_seed_cut_down_imports() {
    // The fuzz run's seeds are importable: it mutates working files, not broken ones.
    let seeds = seeds();
    let (_, glb) = &seeds.small[0];
    within_limit("cut-down character", 0, || {
        read(&glb_bytes(&to_text(&glb.json), &glb.bin))
    })
    .unwrap();
}

/// The cut-down shipped character with `edit` applied to its JSON, as GLB bytes.
fn edited_character(edit: impl FnOnce(&mut Value)) -> Vec<u8> {
    let seeds = seeds();
    let mut glb = seeds.small[0].1.clone();
    edit(&mut glb.json);
    glb_bytes(&to_text(&glb.json), &glb.bin)
}

fn refused(what: &str, bytes: &[u8]) -> String {
    within_limit(what, bytes.len(), || read(bytes)).expect_err(what)
}

/// An accessor of no elements whose byteOffset lies past the end of its buffer view: the
/// reader checked the offset only through the elements' extent, and then sliced the view from
/// the offset (a panic).
#[test]
fn gltf_empty_accessor_offset_past_its_view() {
    let bytes = edited_character(|json| {
        let input = json["animations"][0]["samplers"][0]["input"].as_u64().unwrap() as usize;
        json["accessors"][input]["count"] = json!(0);
        json["accessors"][input]["byteOffset"] = json!(1_000_000);
    });
    let e = refused("count 0, byteOffset 1000000", &bytes);
    assert!(e.contains("runs past the end of its buffer"), "{e}");
}

/// The importer itself (without `motion::source::import`'s frame-rate check) refuses a frame
/// rate that would resample a clip to more samples than the cap, or is not a number.
#[test]
fn gltf_absurd_frame_rate() {
    let bytes = edited_character(|_| {});
    for fps in [f32::INFINITY, f32::NAN, 1e9, -1.0, 0.0] {
        let e = within_limit("frame rate", bytes.len(), || {
            stride_core::io::gltf_import::import_gltf(&bytes, None, fps)
        })
        .expect_err("an absurd frame rate");
        assert!(e.message().contains("joint samples accepted"), "{fps}: {e}");
    }
}
