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
        SourceKind::Glb | SourceKind::Gltf => crate::io::gltf_import::import_gltf(bytes, base_dir, fps)?,
        #[cfg(feature = "bvh")]
        SourceKind::Bvh => {
            let text = std::str::from_utf8(bytes)
                .map_err(|e| crate::Error::new(format!("BVH: not UTF-8 text: {e}")))?;
            crate::io::bvh::import_bvh(text, fps)?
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

impl crate::io::json_writer::ToJson for SourceKind {
    fn write_json(&self, w: &mut crate::io::json_writer::JsonWriter) {
        w.str(match self {
            SourceKind::Glb => "glb",
            SourceKind::Gltf => "gltf",
            SourceKind::Bvh => "bvh",
        });
    }
}
