//! File formats: glTF/GLB and BVH import, glTF export, JSON documents.

pub mod glb_writer;
