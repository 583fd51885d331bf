//! The project's own default character: a humanoid skeleton, a skinned mannequin mesh and
//! locomotion clips made by procedural gait synthesis (phase-based foot plans, analytic
//! two-bone leg IK, root motion on the hips). `docs/character.md` describes the method.
//!
//! Transcendental functions here come from `libm` (and glam is built with its `libm` feature)
//! rather than the platform's maths library, so the native build and the WebAssembly build
//! generate the same bytes.

pub mod clip_library;
pub mod clip_metrics;
pub mod foot_plan;
pub mod gait;
pub mod gait_params;
pub mod humanoid;
pub mod leg_ik;
pub mod mannequin_mesh;
pub mod trajectory;
