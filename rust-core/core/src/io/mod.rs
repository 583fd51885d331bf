//! File formats: glTF/GLB and BVH import, glTF export, JSON documents.

#[cfg(feature = "bvh")]
pub mod bvh;
pub mod document_header;
pub mod fll;
pub mod glb_writer;
pub mod gltf_document;
pub mod gltf_import;
pub mod json_path;
pub mod json_reader;
pub mod json_writer;
#[cfg(test)]
mod json_writer_tests;
