//! The gait synthesiser: from a root trajectory and its foot plan, every frame's pose. The
//! hips carry the root motion (the trajectory plus sway and bob) and lean forward with speed
//! and acceleration and sideways into turns (centripetal: atan(v·ω / g)); the pelvis twists and
//! lists with the steps; the trunk counter-rotates; the head keeps level and looks into the
//! turn; the arms swing against the legs; the legs reach their planned feet by two-bone IK, the
//! hips lowered where a leg could not otherwise reach.

use std::f64::consts::TAU;

use glam::{DQuat, DVec3, Quat, Vec3};

use super::foot_plan::{FootPlan, GRAVITY};
use super::gait_params::GaitParams;
use super::humanoid::{humanoid_skeleton, joint, Side, HIP_DROP, HIP_HALF_WIDTH, SHIN_LENGTH, THIGH_LENGTH};
use super::leg_ik::solve_two_bone;
use super::trajectory::{RootProfile, RootTrajectory};
use crate::motion::clip::Clip;
use crate::motion::skeleton::Skeleton;

/// Period (s) of the idle weight shift and breathing; the idle clip is one period long.
pub const IDLE_PERIOD: f64 = 4.0;
/// How far the hips lower smoothly before a reach limit binds (m).
const REACH_SOFTNESS: f64 = 0.02;
/// Most the head turns into a turn (rad) and how far ahead it looks (s).
const HEAD_LOOK_MAX: f64 = 0.35;
const HEAD_LOOK_AHEAD: f64 = 0.3;

/// Polynomial smooth minimum: never above `min(a, b)`, equal to it when `a` and `b` differ by
/// more than `k`, and continuously differentiable (no kink where the reach limit takes over).
fn smooth_min(a: f64, b: f64, k: f64) -> f64 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

fn rx(a: f64) -> DQuat {
    DQuat::from_rotation_x(a)
}
fn ry(a: f64) -> DQuat {
    DQuat::from_rotation_y(a)
}
fn rz(a: f64) -> DQuat {
    DQuat::from_rotation_z(a)
}

/// Synthesises `frames` frames at `fps` of the motion described by `profile`.
#[derive(Debug, Clone)]
pub struct GaitSynthesizer {
    pub skeleton: Skeleton,
    pub trajectory: RootTrajectory,
    pub plan: FootPlan,
}

impl GaitSynthesizer {
    /// Integrates the trajectory over `horizon` seconds (plus margins) and plans the feet.
    pub fn new(profile: RootProfile, horizon: f64) -> GaitSynthesizer {
        let trajectory = RootTrajectory::integrate(profile, horizon);
        let plan = FootPlan::new(&trajectory);
        GaitSynthesizer {
            skeleton: humanoid_skeleton(),
            trajectory,
            plan,
        }
    }

    /// The clip from time 0, `frames` frames at `fps`.
    pub fn clip(&self, name: &str, frames: usize, fps: f32, looping: bool) -> Clip {
        let n = self.skeleton.len();
        let mut rotations = Vec::with_capacity(frames * n);
        let mut translations = Vec::with_capacity(frames * n);
        for f in 0..frames {
            let (r, t) = self.pose(f as f64 / fps as f64);
            rotations.extend(r);
            translations.extend(t);
        }
        Clip {
            name: name.to_string(),
            fps,
            frames,
            joint_count: n,
            rotations,
            translations,
            looping,
        }
    }

    /// Local rotations and translations of every joint at time `t`.
    pub fn pose(&self, t: f64) -> (Vec<Quat>, Vec<Vec3>) {
        let traj = &self.trajectory;
        let root = traj.sample(t);
        let activity = traj.activity(t);
        let params = GaitParams::for_speed(root.speed);
        let phase = root.phase;
        let half_duty = traj.duty / 2.0;
        // +1 at the left foot's mid-stance, -1 at the right's.
        let side_wave = libm::cos(TAU * (phase - half_duty));
        // +1 at each mid-stance.
        let step_wave = libm::cos(2.0 * TAU * (phase - half_duty));
        // +1 when the left leg is forward (left touchdown), -1 for the right.
        let leg_wave = libm::cos(TAU * phase);
        let idle_weight = 1.0 - activity;
        let idle_angle = TAU * t / IDLE_PERIOD;

        let yaw = root.yaw;
        let turn_lean = libm::atan(root.speed * root.turn_rate / GRAVITY);
        let accel_lean = 0.5 * libm::atan(traj.acceleration(t) / GRAVITY);
        let trunk_lean = params.lean + accel_lean;
        let twist = -activity * params.twist * leg_wave;
        let list = activity * params.list * side_wave;
        let sway = activity * params.sway * side_wave + idle_weight * 0.012 * libm::sin(idle_angle);

        // Pelvis: heading, lean into the turn (left turn = lean left = about -Z), list, a
        // third of the forward lean, twist.
        let pelvis_pitch = 0.3 * trunk_lean;
        let pelvis_rotation = (ry(yaw) * rz(-turn_lean + list) * rx(pelvis_pitch) * ry(twist)).normalize();
        let heading = ry(yaw);
        let pelvis_ground = DVec3::new(root.x, 0.0, root.z) + heading * DVec3::new(sway, 0.0, 0.0);
        let mut height = params.pelvis_height + activity * params.bob * step_wave;

        let feet = Side::BOTH.map(|side| self.plan.pose(side, t));
        let hip_offsets =
            Side::BOTH.map(|side| pelvis_rotation * DVec3::new(side.sign() * HIP_HALF_WIDTH, -HIP_DROP, 0.0));
        let leg_length = THIGH_LENGTH + SHIN_LENGTH;
        for side in Side::BOTH {
            let ankle = feet[side as usize].ankle();
            let hip = pelvis_ground + hip_offsets[side as usize];
            let horizontal = DVec3::new(ankle.x - hip.x, 0.0, ankle.z - hip.z).length();
            let reach = params.reach * leg_length;
            let vertical = (reach * reach - horizontal * horizontal).max(0.0).sqrt();
            let highest = ankle.y + vertical - hip_offsets[side as usize].y;
            height = smooth_min(height, highest, REACH_SOFTNESS);
        }
        let pelvis = DVec3::new(pelvis_ground.x, height, pelvis_ground.z);

        let mut rotations: Vec<DQuat> = self
            .skeleton
            .joints
            .iter()
            .map(|j| j.bind_rotation.as_dquat())
            .collect();
        let mut translations: Vec<DVec3> = self
            .skeleton
            .joints
            .iter()
            .map(|j| j.bind_translation.as_dvec3())
            .collect();
        translations[joint::HIPS] = pelvis;
        rotations[joint::HIPS] = pelvis_rotation;

        // Trunk: the rest of the lean, counter-rotation of the shoulders against the pelvis,
        // the list undone, breathing while idle.
        let breath = idle_weight * 0.02 * libm::sin(idle_angle + 1.0);
        rotations[joint::SPINE] = rx(0.35 * trunk_lean) * ry(-0.5 * twist);
        rotations[joint::CHEST] = rx(0.35 * trunk_lean + breath) * ry(-0.9 * twist) * rz(-0.6 * list);
        rotations[joint::NECK] = rx(-0.2 * trunk_lean);
        let neck_world =
            pelvis_rotation * rotations[joint::SPINE] * rotations[joint::CHEST] * rotations[joint::NECK];
        let look = (root.turn_rate * HEAD_LOOK_AHEAD).clamp(-HEAD_LOOK_MAX, HEAD_LOOK_MAX)
            + idle_weight * 0.05 * libm::sin(0.5 * idle_angle);
        let head_world = ry(yaw + look) * rx(0.04 + 0.2 * trunk_lean);
        rotations[joint::HEAD] = (neck_world.inverse() * head_world).normalize();

        // Arms: forward swing is about -X (the hand moves to +Z); opposite to the same-side
        // leg; the hanging direction follows most of the trunk lean back to vertical.
        for side in Side::BOTH {
            let forward = if side == Side::Left { -leg_wave } else { leg_wave };
            let swing = activity * params.arm_swing * forward + 0.8 * trunk_lean;
            let elbow = params.elbow_flex + activity * params.elbow_swing * 0.5 * (1.0 + forward);
            rotations[side.shoulder()] = ry(-side.sign() * 0.06 * activity * forward);
            rotations[side.upper_arm()] = rz(side.sign() * 0.08) * rx(-swing);
            rotations[side.lower_arm()] = rx(-elbow);
        }

        // Legs: two-bone IK to the planned ankle, knee towards where the foot and hips face.
        let pelvis_forward = ry(yaw + twist) * DVec3::Z;
        for side in Side::BOTH {
            let foot = feet[side as usize];
            let hip = pelvis + hip_offsets[side as usize];
            let pole = (ry(foot.yaw) * DVec3::Z + pelvis_forward).normalize_or(DVec3::Z);
            let leg = solve_two_bone(hip, foot.ankle(), pole, THIGH_LENGTH, SHIN_LENGTH);
            rotations[side.upper_leg()] = (pelvis_rotation.inverse() * leg.upper).normalize();
            rotations[side.lower_leg()] = (leg.upper.inverse() * leg.lower).normalize();
            rotations[side.foot()] = (leg.lower.inverse() * foot.rotation()).normalize();
            rotations[side.toes()] = rx(foot.toe_pitch);
        }
        // Computed in f64 (glam's f64 types are scalar on every target, its f32 quaternions are
        // SIMD natively but not in WebAssembly), rounded to the clip's f32 once at the end.
        (
            rotations.iter().map(|q| q.normalize().as_quat()).collect(),
            translations.iter().map(|t| t.as_vec3()).collect(),
        )
    }
}
