//! File formats, in two rooms. At the bottom with `scene` and `geometry`, the documents: JSON
//! read and written by hand (`json_reader`, `json_writer`, `json_path`, `document_header`), the
//! glTF container (`gltf_document`) and FLL engines (`fll`). In the motion layer, the character
//! files, which build and write `motion`'s types: the importers behind one entry
//! (`import`: `gltf_import`, `bvh`) and the GLB writer (`glb_writer`).

#[cfg(feature = "bvh")]
pub mod bvh;
pub mod document_header;
pub mod fll;
pub mod glb_writer;
pub mod gltf_document;
pub mod gltf_import;
pub mod import;
pub mod json_path;
pub mod json_reader;
pub mod json_writer;
