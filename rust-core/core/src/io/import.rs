//! The one entry to the character importers: a glTF, GLB or BVH file in, the skeleton and its
//! clips resampled at a fixed frame rate out ([`ImportedMotion`]), validated. The importers
//! build the motion layer's types; nothing in `motion` calls them except through here.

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
