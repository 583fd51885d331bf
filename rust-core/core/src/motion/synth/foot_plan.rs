//! Where and when each foot is on the ground: stances derived from the gait phase (a foot is
//! down for the first `duty` of its cycle), each planted under the hip at mid-stance beside the
//! root path, and swings between consecutive stances. A stance foot does not move: it rolls
//! over the heel at touchdown and over the ball (toes joint) at liftoff, each pivot fixed.

use glam::{DQuat, DVec3};

use super::gait_params::GaitParams;
use super::humanoid::{Side, ANKLE_HEIGHT, BALL_FROM_ANKLE, HEEL_FROM_ANKLE};
use super::trajectory::{smoothstep, RootTrajectory};

/// Gravity (m/s²), for the lean into turns.
pub const GRAVITY: f64 = 9.81;
/// How far the feet move out of a turn per unit of centripetal acceleration over gravity
/// (m): the body leans in, so its support is outside the hips' path.
const TURN_FOOT_SHIFT: f64 = 0.3;
/// Toe-out of each foot (rad).
const TOE_OUT: f64 = 0.07;

/// One foot plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stance {
    /// Touchdown and liftoff (s); infinite when the foot was already down before the gait
    /// began or stays down after it ends.
    pub t_on: f64,
    pub t_off: f64,
    /// Position of the ball (toes joint) with the foot flat, and the foot's heading.
    pub ball: DVec3,
    pub yaw: f64,
    pub pitch_touchdown: f64,
    pub pitch_liftoff: f64,
    /// Seconds of rolling over the heel (or forefoot) after touchdown and over the ball
    /// before liftoff.
    pub rocker_in: f64,
    pub rocker_out: f64,
    /// Lift and peak time of the swing that ends in this stance.
    pub clearance: f64,
    pub lift_peak: f64,
}

/// A foot's pose: the flat-foot ball position it is rolled about, heading and pitch
/// (positive = heel up, rolling about the ball; negative = toes up, rolling about the heel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPose {
    pub ball_flat: DVec3,
    pub yaw: f64,
    pub pitch: f64,
    /// Local pitch of the toes joint (keeps the toes flat while the heel is up).
    pub toe_pitch: f64,
    pub in_contact: bool,
}

impl FootPose {
    pub fn rotation(&self) -> DQuat {
        DQuat::from_rotation_y(self.yaw) * DQuat::from_rotation_x(self.pitch)
    }

    /// Where the ankle joint is.
    pub fn ankle(&self) -> DVec3 {
        let flat = DQuat::from_rotation_y(self.yaw);
        let rolled = self.rotation();
        if self.pitch >= 0.0 {
            self.ball_flat - rolled * BALL_FROM_ANKLE
        } else {
            let heel = self.ball_flat + flat * (HEEL_FROM_ANKLE - BALL_FROM_ANKLE);
            heel - rolled * HEEL_FROM_ANKLE
        }
    }
}

/// The stances of both feet over a trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct FootPlan {
    pub stances: [Vec<Stance>; 2],
}

/// Smallest signed difference of two angles (rad), in (-pi, pi]. Not
/// `geometry::angles::wrap_pi(to - from)`: that one adds pi before wrapping, which rounds
/// differently in the last bits, and the committed `public/models/character.glb` was synthesised
/// with this one (swapping them changes the file).
fn angle_difference(to: f64, from: f64) -> f64 {
    let d = (to - from).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

/// Quintic ease (minimum jerk): zero velocity and acceleration at both ends, so a foot
/// arrives at its plant without sliding into it.
fn minimum_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
}

impl FootPlan {
    pub fn new(trajectory: &RootTrajectory) -> FootPlan {
        let duty = trajectory.duty;
        let (phase_min, phase_max) = trajectory.phase_range();
        let mut stances: [Vec<Stance>; 2] = [Vec::new(), Vec::new()];
        for side in Side::BOTH {
            // The left foot touches down at whole phases, the right half a cycle later.
            let offset = if side == Side::Left { 0.0 } else { 0.5 };
            let first = phase_min.floor() as i64 - 1;
            let last = phase_max.ceil() as i64 + 1;
            for k in first..=last {
                let on_phase = k as f64 + offset;
                let t_on = trajectory.time_at_phase(on_phase);
                let t_off = trajectory.time_at_phase(on_phase + duty);
                if t_off == f64::NEG_INFINITY || t_on == f64::INFINITY || t_on >= t_off {
                    continue;
                }
                stances[side as usize].push(plant(trajectory, side, t_on, t_off));
            }
        }
        FootPlan { stances }
    }

    /// The pose of one foot at time `t`.
    pub fn pose(&self, side: Side, t: f64) -> FootPose {
        let stances = &self.stances[side as usize];
        // Index of the first stance that has not ended by `t`.
        let i = stances.partition_point(|s| s.t_off < t);
        if i < stances.len() && stances[i].t_on <= t {
            return stance_pose(&stances[i], t);
        }
        match (i.checked_sub(1).map(|j| &stances[j]), stances.get(i)) {
            (Some(a), Some(b)) => swing_pose(a, b, t),
            // Outside the planned range (never reached by frames inside the clip).
            (Some(a), None) => stance_pose(a, a.t_off),
            (None, Some(b)) => stance_pose(b, b.t_on),
            (None, None) => FootPose {
                ball_flat: DVec3::new(
                    side.sign() * 0.09,
                    ANKLE_HEIGHT + BALL_FROM_ANKLE.y,
                    BALL_FROM_ANKLE.z,
                ),
                yaw: 0.0,
                pitch: 0.0,
                toe_pitch: 0.0,
                in_contact: true,
            },
        }
    }
}

/// The plant of one stance: beside the path, under the hip a little before mid-stance.
fn plant(trajectory: &RootTrajectory, side: Side, t_on: f64, t_off: f64) -> Stance {
    let anchor_params = |t: f64| GaitParams::for_speed(trajectory.sample(t).speed);
    let nominal = |t: f64| {
        let p = anchor_params(t);
        p.duty * p.cycle_duration()
    };
    // A stance open at one end belongs to standing: anchor it where the root stands.
    let anchor = match (t_on.is_finite(), t_off.is_finite()) {
        (true, true) => {
            let fraction = anchor_params(0.5 * (t_on + t_off)).plant_fraction;
            t_on + fraction * (t_off - t_on)
        }
        (false, true) => {
            if trajectory.gait_begin.is_finite() {
                trajectory.gait_begin
            } else {
                t_off - 0.5 * nominal(t_off)
            }
        }
        (true, false) => {
            if trajectory.gait_end.is_finite() && trajectory.gait_end >= t_on {
                trajectory.gait_end
            } else {
                t_on + 0.5 * nominal(t_on)
            }
        }
        (false, false) => 0.0,
    };
    let root = trajectory.sample(anchor);
    let params = anchor_params(anchor);
    let duration = if t_on.is_finite() && t_off.is_finite() {
        t_off - t_on
    } else {
        nominal(anchor)
    };
    let centripetal = root.speed * root.turn_rate / GRAVITY;
    let lateral = side.sign() * params.stance_width - TURN_FOOT_SHIFT * centripetal;
    let heading = DQuat::from_rotation_y(root.yaw);
    let ankle = DVec3::new(root.x, ANKLE_HEIGHT, root.z) + heading * DVec3::new(lateral, 0.0, 0.0);
    let yaw = root.yaw + side.sign() * TOE_OUT;
    Stance {
        t_on,
        t_off,
        ball: ankle + DQuat::from_rotation_y(yaw) * BALL_FROM_ANKLE,
        yaw,
        pitch_touchdown: if t_on.is_finite() {
            params.pitch_touchdown
        } else {
            0.0
        },
        pitch_liftoff: if t_off.is_finite() {
            params.pitch_liftoff
        } else {
            0.0
        },
        rocker_in: params.rocker_in * duration,
        rocker_out: params.rocker_out * duration,
        clearance: params.clearance,
        lift_peak: params.lift_peak,
    }
}

fn stance_pose(stance: &Stance, t: f64) -> FootPose {
    let since_on = t - stance.t_on;
    let until_off = stance.t_off - t;
    let pitch = if stance.rocker_in > 0.0 && since_on < stance.rocker_in {
        stance.pitch_touchdown * (1.0 - smoothstep(since_on / stance.rocker_in))
    } else if stance.rocker_out > 0.0 && until_off < stance.rocker_out {
        stance.pitch_liftoff * (1.0 - smoothstep(until_off / stance.rocker_out))
    } else {
        0.0
    };
    FootPose {
        ball_flat: stance.ball,
        yaw: stance.yaw,
        pitch,
        toe_pitch: -pitch.max(0.0),
        in_contact: true,
    }
}

fn swing_pose(from: &Stance, to: &Stance, t: f64) -> FootPose {
    let s = ((t - from.t_off) / (to.t_on - from.t_off)).clamp(0.0, 1.0);
    let ease = smoothstep(s);
    // Warp time so the lift peaks at `lift_peak` (early for runs: the heel kicks up behind).
    let exponent = libm::log(0.5) / libm::log(to.lift_peak.clamp(0.05, 0.95));
    let lift = libm::sin(std::f64::consts::PI * libm::pow(s, exponent));
    let bump = lift * lift;
    let mut ball = from.ball.lerp(to.ball, minimum_jerk(s));
    ball.y += to.clearance * bump;
    FootPose {
        ball_flat: ball,
        yaw: from.yaw + angle_difference(to.yaw, from.yaw) * ease,
        pitch: from.pitch_liftoff + (to.pitch_touchdown - from.pitch_liftoff) * ease,
        toe_pitch: -from.pitch_liftoff.max(0.0) * (1.0 - smoothstep(s / 0.5)),
        in_contact: false,
    }
}

#[cfg(test)]
mod tests {
    use super::super::trajectory::RootProfile;
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn steady_walk_alternates_feet_and_pivots_stay_put() {
        let profile = RootProfile::Steady {
            speed: 1.3,
            turn_rate: 0.0,
            cycle_frames: 32,
            fps: 30.0,
        };
        let traj = RootTrajectory::integrate(profile, 3.0);
        let plan = FootPlan::new(&traj);
        let left = &plan.stances[0];
        let right = &plan.stances[1];
        assert!(left.len() >= 4 && right.len() >= 4);
        // Consecutive left plants are one stride (speed x cycle) apart.
        let stride = (left[2].ball - left[1].ball).length();
        crate::assert_approx!(stride, 1.3 * 32.0 / 30.0, 1e-3);
        // The heel-off pivot (ball) does not move within a stance.
        let st = left[2];
        for k in 0..=10 {
            let t = st.t_on + (st.t_off - st.t_on) * k as f64 / 10.0;
            let pose = plan.pose(Side::Left, t);
            assert!(pose.in_contact);
            // The rolled foot's pivot (ball when the heel is up, heel when the toes are up)
            // is where the flat foot put it.
            let ankle = pose.ankle();
            let flat = DQuat::from_rotation_y(st.yaw);
            if pose.pitch >= 0.0 {
                assert!((ankle + pose.rotation() * BALL_FROM_ANKLE - st.ball).length() < 1e-5);
            } else {
                let heel = st.ball + flat * (HEEL_FROM_ANKLE - BALL_FROM_ANKLE);
                assert!((ankle + pose.rotation() * HEEL_FROM_ANKLE - heel).length() < 1e-5);
            }
        }
        let mid_swing = plan.pose(Side::Left, 0.5 * (left[2].t_off + left[3].t_on));
        assert!(!mid_swing.in_contact && mid_swing.ball_flat.y > st.ball.y + 0.03);
    }
}
