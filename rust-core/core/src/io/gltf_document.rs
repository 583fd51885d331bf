//! The part of a glTF 2.0 document (`.gltf` JSON or `.glb` container) that motion import reads:
//! nodes, skins, animations, accessors, buffer views and buffers. It is read by hand from a
//! `serde_json::Value` rather than through the `gltf` crate, whose derived deserialisers for the
//! whole glTF schema were a fifth of the WebAssembly module (issue #7, docs/benchmarks.md).
//! Every index is checked when the document is read, so later lookups cannot go out of range.

use serde_json::{Map, Value};

/// Magic number of a GLB file ("glTF", little-endian).
const GLB_MAGIC: u32 = 0x4654_6C67;
/// GLB chunk types.
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;
/// Accessor component types (glTF 2.0 §3.6.2.2).
const BYTE: u64 = 5120;
const UNSIGNED_BYTE: u64 = 5121;
const SHORT: u64 = 5122;
const UNSIGNED_SHORT: u64 = 5123;
const FLOAT: u64 = 5126;

/// A node's local transform, as the file states it.
#[derive(Debug, Clone, Copy)]
pub enum NodeTransform {
    /// Column-major 4x4 matrix.
    Matrix([f32; 16]),
    /// Translation, rotation (x, y, z, w), scale.
    Decomposed([f32; 3], [f32; 4], [f32; 3]),
}

#[derive(Debug, Clone)]
pub struct GltfNode {
    pub name: Option<String>,
    pub children: Vec<usize>,
    pub transform: NodeTransform,
}

#[derive(Debug, Clone)]
pub struct GltfSkin {
    pub joints: Vec<usize>,
}

/// What an animation channel drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelPath {
    Translation,
    Rotation,
    Scale,
    Weights,
}

/// How a sampler interpolates between keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    Linear,
    Step,
    CubicSpline,
}

#[derive(Debug, Clone)]
pub struct GltfSampler {
    pub input: usize,
    pub output: usize,
    pub interpolation: Interpolation,
}

#[derive(Debug, Clone)]
pub struct GltfChannel {
    pub sampler: usize,
    pub node: usize,
    pub path: ChannelPath,
}

#[derive(Debug, Clone)]
pub struct GltfAnimation {
    pub name: Option<String>,
    pub samplers: Vec<GltfSampler>,
    pub channels: Vec<GltfChannel>,
    /// The animation's `extras`, when present.
    pub extras: Option<Value>,
}

#[derive(Debug, Clone)]
struct Accessor {
    buffer_view: Option<usize>,
    byte_offset: usize,
    component_type: u64,
    normalized: bool,
    count: usize,
    /// Components per element (1 for SCALAR, 3 for VEC3, ...).
    components: usize,
    sparse: bool,
}

#[derive(Debug, Clone)]
struct BufferView {
    buffer: usize,
    byte_offset: usize,
    byte_length: usize,
    byte_stride: Option<usize>,
}

/// A glTF document with its buffers loaded.
#[derive(Debug, Clone)]
pub struct GltfDocument {
    pub nodes: Vec<GltfNode>,
    pub skins: Vec<GltfSkin>,
    pub animations: Vec<GltfAnimation>,
    accessors: Vec<Accessor>,
    views: Vec<BufferView>,
    buffers: Vec<Vec<u8>>,
}

impl GltfDocument {
    /// Reads a `.glb` or `.gltf` file. `base_dir` resolves external buffer files (native only);
    /// without it only embedded (`data:`) and GLB buffers can be read.
    pub fn parse(bytes: &[u8], base_dir: Option<&std::path::Path>) -> crate::Result<Self> {
        let (json, blob) = if bytes.len() >= 4 && read_u32(bytes, 0) == Some(GLB_MAGIC) {
            split_glb(bytes)?
        } else {
            (bytes, None)
        };
        let text =
            std::str::from_utf8(json).map_err(|e| crate::Error::new(format!("JSON is not UTF-8: {e}")))?;
        let root: Value = serde_json::from_str(text).map_err(|e| crate::Error::new(format!("JSON: {e}")))?;
        let root = root
            .as_object()
            .ok_or_else(|| crate::Error::new("the JSON document is not an object"))?;
        Self::from_root(root, blob, base_dir)
    }

    fn from_root(
        root: &Map<String, Value>,
        blob: Option<&[u8]>,
        base_dir: Option<&std::path::Path>,
    ) -> crate::Result<Self> {
        let mut buffer_index = 0;
        let buffers = each(root, "buffers", |b| {
            buffer_index += 1;
            load_buffer(b, buffer_index - 1, blob, base_dir)
        })?;
        let views = each(root, "bufferViews", |v| {
            Ok(BufferView {
                buffer: index(v, "buffer", buffers.len())?,
                byte_offset: opt_usize(v, "byteOffset")?.unwrap_or(0),
                byte_length: usize_field(v, "byteLength")?,
                byte_stride: opt_usize(v, "byteStride")?,
            })
        })?;
        let accessors = each(root, "accessors", |a| {
            let components = match a.get("type").and_then(Value::as_str) {
                Some("SCALAR") => 1,
                Some("VEC2") => 2,
                Some("VEC3") => 3,
                Some("VEC4") | Some("MAT2") => 4,
                Some("MAT3") => 9,
                Some("MAT4") => 16,
                _ => crate::bail!("type is missing or not a glTF accessor type"),
            };
            let buffer_view = match a.get("bufferView") {
                None => None,
                Some(_) => Some(index(a, "bufferView", views.len())?),
            };
            Ok(Accessor {
                buffer_view,
                byte_offset: opt_usize(a, "byteOffset")?.unwrap_or(0),
                component_type: u64_field(a, "componentType")?,
                normalized: a.get("normalized").and_then(Value::as_bool).unwrap_or(false),
                count: usize_field(a, "count")?,
                components,
                sparse: a.get("sparse").is_some(),
            })
        })?;
        let node_count = list(root, "nodes")?.len();
        let nodes = each(root, "nodes", |n| {
            let children = indices(n, "children", node_count)?;
            let transform = match n.get("matrix") {
                Some(_) => NodeTransform::Matrix(floats(n, "matrix")?),
                None => NodeTransform::Decomposed(
                    opt_floats(n, "translation")?.unwrap_or([0.0; 3]),
                    opt_floats(n, "rotation")?.unwrap_or([0.0, 0.0, 0.0, 1.0]),
                    opt_floats(n, "scale")?.unwrap_or([1.0; 3]),
                ),
            };
            Ok(GltfNode {
                name: n.get("name").and_then(Value::as_str).map(str::to_string),
                children,
                transform,
            })
        })?;
        let skins = each(root, "skins", |s| {
            let joints = indices(s, "joints", node_count)?;
            Ok(GltfSkin { joints })
        })?;
        let animations = each(root, "animations", |a| {
            let samplers = each(a, "samplers", |s| {
                let interpolation = match s.get("interpolation").and_then(Value::as_str) {
                    None | Some("LINEAR") => Interpolation::Linear,
                    Some("STEP") => Interpolation::Step,
                    Some("CUBICSPLINE") => Interpolation::CubicSpline,
                    Some(other) => crate::bail!("unknown interpolation '{other}'"),
                };
                Ok(GltfSampler {
                    input: index(s, "input", accessors.len())?,
                    output: index(s, "output", accessors.len())?,
                    interpolation,
                })
            })?;
            let channels = each(a, "channels", |c| {
                let target = c
                    .get("target")
                    .and_then(Value::as_object)
                    .ok_or_else(|| crate::Error::new("target is missing"))?;
                let path = match target.get("path").and_then(Value::as_str) {
                    Some("translation") => ChannelPath::Translation,
                    Some("rotation") => ChannelPath::Rotation,
                    Some("scale") => ChannelPath::Scale,
                    Some("weights") => ChannelPath::Weights,
                    _ => crate::bail!("target.path is missing or unknown"),
                };
                Ok(GltfChannel {
                    sampler: index(c, "sampler", samplers.len())?,
                    node: index(target, "node", node_count)?,
                    path,
                })
            })?;
            Ok(GltfAnimation {
                name: a.get("name").and_then(Value::as_str).map(str::to_string),
                samplers,
                channels,
                extras: a.get("extras").cloned(),
            })
        })?;
        Ok(Self {
            nodes,
            skins,
            animations,
            accessors,
            views,
            buffers,
        })
    }

    /// Accessor `index` as floats, `components` per element: FLOAT data as it is, normalized
    /// integers mapped to [-1, 1] / [0, 1] as glTF 2.0 §3.11 specifies (for rotations).
    pub fn read_floats(&self, index: usize, components: usize) -> crate::Result<Vec<f32>> {
        let a = self
            .accessors
            .get(index)
            .ok_or_else(|| crate::Error::new(format!("accessor {index} does not exist")))?;
        if a.sparse {
            crate::bail!("accessor {index}: sparse accessors are not supported in animations");
        }
        if a.components != components {
            crate::bail!(
                "accessor {index} has {} components per element, {components} expected",
                a.components
            );
        }
        let (size, decode): (usize, fn(&[u8]) -> f32) = match (a.component_type, a.normalized) {
            (FLOAT, _) => (4, |b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            (BYTE, true) => (1, |b| (b[0] as i8 as f32 / 127.0).max(-1.0)),
            (UNSIGNED_BYTE, true) => (1, |b| b[0] as f32 / 255.0),
            (SHORT, true) => (2, |b| {
                (i16::from_le_bytes([b[0], b[1]]) as f32 / 32767.0).max(-1.0)
            }),
            (UNSIGNED_SHORT, true) => (2, |b| u16::from_le_bytes([b[0], b[1]]) as f32 / 65535.0),
            (t, n) => crate::bail!(
                "accessor {index}: component type {t}{} cannot be read as floats",
                if n { " (normalized)" } else { "" }
            ),
        };
        let Some(view_index) = a.buffer_view else {
            crate::bail!("accessor {index} has no buffer view");
        };
        let view = &self.views[view_index];
        let buffer = &self.buffers[view.buffer];
        let element = size * components;
        let stride = view.byte_stride.unwrap_or(element).max(element);
        // Checked arithmetic: the sizes come from the file and may be absurd.
        let needed = match a.count {
            // No elements, but the offset must still lie in the view (the slice below starts there).
            0 => Some(a.byte_offset),
            n => stride
                .checked_mul(n - 1)
                .and_then(|x| x.checked_add(element))
                .and_then(|x| x.checked_add(a.byte_offset)),
        };
        let view_end = view.byte_offset.checked_add(view.byte_length);
        match (needed, view_end) {
            (Some(needed), Some(end)) if needed <= view.byte_length && end <= buffer.len() => {}
            _ => crate::bail!(
                "accessor {index}: data runs past the end of its buffer (file truncated or inconsistent)"
            ),
        }
        let data = &buffer[view.byte_offset + a.byte_offset..view.byte_offset + view.byte_length];
        let mut out = Vec::with_capacity(a.count * components);
        for k in 0..a.count {
            let start = k * stride;
            for c in 0..components {
                out.push(decode(&data[start + c * size..]));
            }
        }
        Ok(out)
    }
}

fn read_u32(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Splits a GLB file into its JSON chunk and its optional BIN chunk.
fn split_glb(bytes: &[u8]) -> crate::Result<(&[u8], Option<&[u8]>)> {
    let truncated = || crate::Error::new("GLB file truncated");
    let version = read_u32(bytes, 4).ok_or_else(truncated)?;
    if version != 2 {
        crate::bail!("GLB version {version}, only 2 is supported");
    }
    let length = read_u32(bytes, 8).ok_or_else(truncated)? as usize;
    if length > bytes.len() {
        crate::bail!(
            "GLB file truncated: header says {length} bytes, {} present",
            bytes.len()
        );
    }
    let mut chunks = Vec::new();
    let mut at = 12;
    while at < length {
        let size = read_u32(bytes, at).ok_or_else(truncated)? as usize;
        let kind = read_u32(bytes, at + 4).ok_or_else(truncated)?;
        let start = at + 8;
        let data = start
            .checked_add(size)
            .and_then(|end| bytes[..length].get(start..end))
            .ok_or_else(truncated)?;
        chunks.push((kind, data));
        at = start + size;
    }
    match chunks.as_slice() {
        [(CHUNK_JSON, json), rest @ ..] => {
            let blob = rest.iter().find(|(k, _)| *k == CHUNK_BIN).map(|(_, d)| *d);
            Ok((json, blob))
        }
        _ => crate::bail!("GLB file without a JSON chunk first"),
    }
}

/// The bytes of one buffer: embedded `data:` URI, GLB BIN chunk, or external file.
fn load_buffer(
    buffer: &Map<String, Value>,
    index: usize,
    blob: Option<&[u8]>,
    base_dir: Option<&std::path::Path>,
) -> crate::Result<Vec<u8>> {
    let length = usize_field(buffer, "byteLength")?;
    let mut data = match buffer.get("uri").map(|u| u.as_str()) {
        None if index == 0 => blob
            .ok_or_else(|| crate::Error::new("missing binary portion of binary glTF"))?
            .to_vec(),
        None => crate::bail!("no uri and not the GLB buffer"),
        Some(None) => crate::bail!("uri is not a string"),
        Some(Some(uri)) => {
            if let Some(rest) = uri.strip_prefix("data:") {
                let (_, payload) = rest
                    .split_once(";base64,")
                    .ok_or_else(|| crate::Error::new("data URI is not base64"))?;
                decode_base64(payload)?
            } else {
                read_external(uri, base_dir)?
            }
        }
    };
    if data.len() < length {
        crate::bail!(
            "{} bytes of data, byteLength says {length} (file truncated?)",
            data.len()
        );
    }
    data.truncate(length);
    Ok(data)
}

#[cfg(not(target_family = "wasm"))]
fn read_external(uri: &str, base_dir: Option<&std::path::Path>) -> crate::Result<Vec<u8>> {
    let Some(dir) = base_dir else {
        crate::bail!("external buffer '{uri}' cannot be read from an in-memory file");
    };
    let path = dir.join(percent_decode(uri)?);
    std::fs::read(&path).map_err(|e| crate::Error::new(format!("{}: {e}", path.display())))
}

#[cfg(target_family = "wasm")]
fn read_external(uri: &str, _base_dir: Option<&std::path::Path>) -> crate::Result<Vec<u8>> {
    crate::bail!("external buffer '{uri}' cannot be read in the browser: use a .glb or embedded buffers")
}

/// `%xx` escapes of a relative URI (glTF file names with spaces, say).
#[cfg(not(target_family = "wasm"))]
fn percent_decode(uri: &str) -> crate::Result<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| crate::Error::new(format!("bad %-escape in uri '{uri}'")))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| crate::Error::new(format!("uri '{uri}' is not UTF-8")))
}

/// Standard base64 (RFC 4648 §4) with optional padding.
fn decode_base64(text: &str) -> crate::Result<Vec<u8>> {
    let digit = |c: u8| -> crate::Result<u32> {
        Ok(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => crate::bail!("invalid base64 character '{}'", c as char),
        } as u32)
    };
    let body = text.trim_end_matches('=').as_bytes();
    let mut out = Vec::with_capacity(body.len() * 3 / 4);
    for chunk in body.chunks(4) {
        if chunk.len() == 1 {
            crate::bail!("base64 data has a dangling character");
        }
        let mut n = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            n |= digit(c)? << (18 - 6 * i);
        }
        let bytes = n.to_be_bytes();
        out.extend_from_slice(&bytes[1..chunk.len()]);
    }
    Ok(out)
}

/// The array `key` of `object` (empty when absent).
fn list<'a>(object: &'a Map<String, Value>, key: &str) -> crate::Result<&'a [Value]> {
    match object.get(key) {
        None => Ok(&[]),
        Some(Value::Array(items)) => Ok(items),
        Some(_) => crate::bail!("{key} is not an array"),
    }
}

/// Reads every object of the array `key` with `read`, naming the element in errors.
fn each<T>(
    object: &Map<String, Value>,
    key: &str,
    mut read: impl FnMut(&Map<String, Value>) -> crate::Result<T>,
) -> crate::Result<Vec<T>> {
    list(object, key)?
        .iter()
        .enumerate()
        .map(|(i, item)| {
            let item = item
                .as_object()
                .ok_or_else(|| crate::Error::new(format!("{key}[{i}] is not an object")))?;
            read(item).map_err(|e| e.context(format!("{key}[{i}]")))
        })
        .collect()
}

fn u64_field(object: &Map<String, Value>, key: &str) -> crate::Result<u64> {
    object
        .get(key)
        .and_then(Value::as_u64)
        .ok_or_else(|| crate::Error::new(format!("{key} is missing or not a non-negative integer")))
}

fn usize_field(object: &Map<String, Value>, key: &str) -> crate::Result<usize> {
    let v = u64_field(object, key)?;
    usize::try_from(v).map_err(|_| crate::Error::new(format!("{key} {v} is too large")))
}

fn opt_usize(object: &Map<String, Value>, key: &str) -> crate::Result<Option<usize>> {
    match object.get(key) {
        None => Ok(None),
        Some(_) => usize_field(object, key).map(Some),
    }
}

/// A reference to element `key` of an array of `len` elements.
fn index(object: &Map<String, Value>, key: &str, len: usize) -> crate::Result<usize> {
    let i = usize_field(object, key)?;
    if i >= len {
        crate::bail!("{key} {i} is out of range ({len} present)");
    }
    Ok(i)
}

fn indices(object: &Map<String, Value>, key: &str, len: usize) -> crate::Result<Vec<usize>> {
    list(object, key)?
        .iter()
        .map(|v| match v.as_u64() {
            Some(i) if (i as usize) < len && i <= usize::MAX as u64 => Ok(i as usize),
            _ => crate::bail!(
                "{key}: {} is not an index below {len}",
                crate::io::json_reader::shown(v)
            ),
        })
        .collect()
}

fn opt_floats<const N: usize>(object: &Map<String, Value>, key: &str) -> crate::Result<Option<[f32; N]>> {
    match object.get(key) {
        None => Ok(None),
        Some(_) => floats(object, key).map(Some),
    }
}

fn floats<const N: usize>(object: &Map<String, Value>, key: &str) -> crate::Result<[f32; N]> {
    let items = list(object, key)?;
    let mut out = [0.0f32; N];
    if items.len() != N {
        crate::bail!("{key} has {} numbers, {N} expected", items.len());
    }
    for (o, v) in out.iter_mut().zip(items) {
        // glTF numbers are single precision; serde_json's f64 rounds once to f32, as `gltf` did.
        *o = v
            .as_f64()
            .ok_or_else(|| crate::Error::new(format!("{key} holds a non-number")))? as f32;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn base64_round_trips_and_rejects_garbage() {
        assert_eq!(decode_base64("TWFu").unwrap(), b"Man");
        assert_eq!(decode_base64("TWE=").unwrap(), b"Ma");
        assert_eq!(decode_base64("TQ==").unwrap(), b"M");
        assert_eq!(decode_base64("").unwrap(), b"");
        assert!(decode_base64("TW*u").is_err());
        assert!(decode_base64("TWFuT").is_err());
    }

    #[stride_test]
    fn out_of_range_indices_and_bad_glb_are_refused() {
        let bad_child = br#"{"nodes":[{"children":[3]}]}"#;
        let e = GltfDocument::parse(bad_child, None).unwrap_err();
        assert!(
            e.message().contains("nodes[0]") && e.message().contains("below 1"),
            "{e}"
        );
        let bad_sampler = br#"{"nodes":[{}],"animations":[{"samplers":[],"channels":[{"sampler":0,"target":{"node":0,"path":"rotation"}}]}]}"#;
        let e = GltfDocument::parse(bad_sampler, None).unwrap_err();
        assert!(e.message().contains("out of range"), "{e}");
        let mut glb = b"glTF".to_vec();
        glb.extend_from_slice(&2u32.to_le_bytes());
        glb.extend_from_slice(&40u32.to_le_bytes());
        let e = GltfDocument::parse(&glb, None).unwrap_err();
        assert!(e.message().contains("truncated"), "{e}");
    }

    #[stride_test]
    fn normalized_and_strided_accessors_are_read() {
        // Two VEC4 elements of normalized shorts, 12 bytes apart (4 bytes of padding each).
        let mut bytes = Vec::new();
        for v in [[32767i16, -32768, 0, 16384], [0, 0, 0, 32767]] {
            for c in v {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
            bytes.extend_from_slice(&[0; 4]);
        }
        let data: String = {
            const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
            bytes
                .chunks(3)
                .flat_map(|c| {
                    let n = (c[0] as u32) << 16
                        | (*c.get(1).unwrap_or(&0) as u32) << 8
                        | *c.get(2).unwrap_or(&0) as u32;
                    (0..4).map(move |i| {
                        if i <= c.len() {
                            A[(n >> (18 - 6 * i) & 63) as usize] as char
                        } else {
                            '='
                        }
                    })
                })
                .collect()
        };
        let text = format!(
            r#"{{"buffers":[{{"byteLength":24,"uri":"data:application/octet-stream;base64,{data}"}}],
            "bufferViews":[{{"buffer":0,"byteLength":24,"byteStride":12}}],
            "accessors":[{{"bufferView":0,"componentType":5122,"normalized":true,"count":2,"type":"VEC4"}}]}}"#
        );
        let doc = GltfDocument::parse(text.as_bytes(), None).unwrap();
        let v = doc.read_floats(0, 4).unwrap();
        assert_eq!(v.len(), 8);
        crate::assert_approx!(v[0], 1.0, 0.0);
        crate::assert_approx!(v[1], -1.0, 0.0); // -32768 clamps to -1
        crate::assert_approx!(v[3], 16384.0 / 32767.0, 1e-7);
        crate::assert_approx!(v[7], 1.0, 0.0);
        assert!(doc.read_floats(0, 3).is_err());
        assert!(doc.read_floats(1, 4).is_err());
    }
}
