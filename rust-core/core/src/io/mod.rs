//! File formats: glTF/GLB and BVH import, glTF export, JSON documents.

pub mod bvh;
pub mod glb_writer;
pub mod gltf_import;
