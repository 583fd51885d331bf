//! What an importer hands to the database builder: a skeleton and clips resampled at a fixed
//! frame rate, plus the per-clip facts the file itself states (glTF animation `extras`).

use super::clip::Clip;
use super::manifest::ClipManifest;
use super::skeleton::Skeleton;

/// Default resampling rate, frames per second.
pub const DEFAULT_FPS: f32 = 30.0;

/// Supported source formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SourceKind {
    Glb,
    Gltf,
    Bvh,
}

impl crate::io::json_reader::FromJson for SourceKind {
    fn from_json(value: &serde_json::Value, at: &crate::io::json_path::JsonPath) -> crate::Result<Self> {
        let all = [SourceKind::Glb, SourceKind::Gltf, SourceKind::Bvh];
        Ok(all[crate::io::json_reader::variant_index(value, at, &["glb", "gltf", "bvh"])?])
    }
}

impl SourceKind {
    /// From a file name's extension (`.glb`, `.gltf`, `.bvh`, any case).
    pub fn from_path(path: &str) -> crate::Result<SourceKind> {
        let lower = path.to_ascii_lowercase();
        if lower.ends_with(".glb") {
            Ok(SourceKind::Glb)
        } else if lower.ends_with(".gltf") {
            Ok(SourceKind::Gltf)
        } else if lower.ends_with(".bvh") {
            Ok(SourceKind::Bvh)
        } else {
            crate::bail!("{path}: unsupported file type (expected .glb, .gltf or .bvh)")
        }
    }
}

/// One imported clip and what the file says about it.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedClip {
    pub clip: Clip,
    /// From glTF animation `extras` (`speed`, `turn_rate`, `loop`); empty for BVH.
    pub stated: ClipManifest,
}

/// The result of importing one file.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedMotion {
    pub skeleton: Skeleton,
    pub clips: Vec<ImportedClip>,
    /// Things worth telling a person (joints dropped, channels ignored), in file order.
    pub notes: Vec<String>,
}

impl crate::io::json_writer::ToJson for SourceKind {
    fn write_json(&self, w: &mut crate::io::json_writer::JsonWriter) {
        w.str(match self {
            SourceKind::Glb => "glb",
            SourceKind::Gltf => "gltf",
            SourceKind::Bvh => "bvh",
        });
    }
}
