//! The root trajectory of a synthesised clip: ground position, heading, speed and gait phase
//! over time, integrated finely from a speed / turn-rate profile so that start, stop and turn
//! clips use the same machinery as steady gaits.

use super::gait_params::GaitParams;

/// What the root does over the clip. Turn rates are rad/s, positive = left (counter-clockwise
/// seen from above, about +Y); speeds m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RootProfile {
    /// Standing still, both feet planted.
    Idle,
    /// Constant speed and turn rate; `cycle_frames` frames per gait cycle at `fps`.
    Steady {
        speed: f64,
        turn_rate: f64,
        cycle_frames: usize,
        fps: f64,
    },
    /// Stand for `rest` s, accelerate to `speed` over `ramp` s (steps begin at `rest`).
    Start {
        rest: f64,
        ramp: f64,
        speed: f64,
        cycle_frames: usize,
        fps: f64,
    },
    /// Walk at `speed` for `steady` s, decelerate to rest over `ramp` s, then close the stance.
    Stop {
        steady: f64,
        ramp: f64,
        speed: f64,
        cycle_frames: usize,
        fps: f64,
    },
    /// Stand for `rest` s, then turn by `angle` rad over `duration` s stepping in place.
    TurnInPlace { rest: f64, duration: f64, angle: f64 },
}

/// Smoothstep with zero slope at both ends, clamped to 0..1 outside.
pub fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Derivative of [`smootherstep`] (for a turn rate whose integral is a smooth heading change).
fn smootherstep_slope(x: f64) -> f64 {
    if !(0.0..=1.0).contains(&x) {
        return 0.0;
    }
    30.0 * x * x * (1.0 - x) * (1.0 - x)
}

/// Seconds the gait takes to settle in or out (oscillation amplitudes ramp over it).
const ACTIVITY_RAMP: f64 = 0.35;
/// Integration step (s): 40 steps per 30 fps frame, so frame times fall on samples.
pub const SUBSTEP: f64 = 1.0 / 1200.0;
/// Extra time integrated before 0 and after the clip so foot plans can look past its ends.
const MARGIN: f64 = 2.0;

impl RootProfile {
    fn speed(&self, t: f64) -> f64 {
        match *self {
            RootProfile::Idle | RootProfile::TurnInPlace { .. } => 0.0,
            RootProfile::Steady { speed, .. } => speed,
            RootProfile::Start {
                rest, ramp, speed, ..
            } => speed * smoothstep((t - rest) / ramp),
            RootProfile::Stop {
                steady, ramp, speed, ..
            } => speed * (1.0 - smoothstep((t - steady) / ramp)),
        }
    }

    fn turn_rate(&self, t: f64) -> f64 {
        match *self {
            RootProfile::Steady { turn_rate, .. } => turn_rate,
            RootProfile::TurnInPlace {
                rest,
                duration,
                angle,
            } => angle * smootherstep_slope((t - rest) / duration) / duration,
            _ => 0.0,
        }
    }

    /// Cycles per second of the steady gait this profile is built around (quantised so a
    /// cycle is a whole number of frames), or `None` when it has no steady part.
    fn steady_cycle_rate(&self) -> Option<(f64, f64)> {
        match *self {
            RootProfile::Steady {
                speed,
                cycle_frames,
                fps,
                ..
            }
            | RootProfile::Start {
                speed,
                cycle_frames,
                fps,
                ..
            }
            | RootProfile::Stop {
                speed,
                cycle_frames,
                fps,
                ..
            } => Some((fps / cycle_frames as f64, speed)),
            _ => None,
        }
    }

    /// Gait cycles per second at time `t` given the current speed: the quantised steady
    /// cadence scaled by the speed-dependent cadence so the two agree at the steady speed.
    fn phase_rate(&self, speed: f64) -> f64 {
        match self.steady_cycle_rate() {
            Some((rate, steady_speed)) => {
                rate * GaitParams::step_frequency_at(speed) / GaitParams::step_frequency_at(steady_speed)
            }
            None => GaitParams::step_frequency_at(0.0) / 2.0,
        }
    }

    /// The duty factor used to plan the feet of the whole clip.
    pub fn duty(&self) -> f64 {
        match *self {
            RootProfile::Steady { speed, .. } => GaitParams::for_speed(speed).duty,
            // Start and stop are planned with the walk's duty factor (> 0.5): the gait opens
            // and closes in double support.
            RootProfile::Start { speed, .. } | RootProfile::Stop { speed, .. } => {
                GaitParams::for_speed(speed).duty
            }
            RootProfile::Idle | RootProfile::TurnInPlace { .. } => GaitParams::for_speed(0.0).duty,
        }
    }

    /// Time after which the root is at rest for good (the gait then closes at the next
    /// double support), or `None` if it never stops.
    fn rest_after(&self) -> Option<f64> {
        match *self {
            RootProfile::Stop { steady, ramp, .. } => Some(steady + ramp),
            RootProfile::TurnInPlace { rest, duration, .. } => Some(rest + duration),
            RootProfile::Idle => Some(f64::NEG_INFINITY),
            _ => None,
        }
    }

    /// Time the steps begin and the phase held until then, for clips that start standing.
    fn gait_start(&self, duty: f64) -> Option<(f64, f64)> {
        // A little double support before the first foot lifts (a weight shift): the phase
        // starts 0.02 cycles before that foot's liftoff, both feet in stance.
        match *self {
            RootProfile::Start { rest, .. } => Some((rest, duty - 0.5 - 0.02)),
            RootProfile::TurnInPlace { rest, angle, .. } => {
                // Step first with the foot on the side of the turn (left foot for a left turn).
                Some((
                    rest,
                    if angle >= 0.0 {
                        duty - 0.02
                    } else {
                        duty - 0.5 - 0.02
                    },
                ))
            }
            // Standing: a phase in double support, never advancing.
            RootProfile::Idle => Some((f64::INFINITY, (duty - 0.5) / 2.0)),
            _ => None,
        }
    }
}

/// One integrated sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootSample {
    pub x: f64,
    pub z: f64,
    /// Heading (rad) about +Y; 0 faces +Z, positive turns left.
    pub yaw: f64,
    pub speed: f64,
    pub turn_rate: f64,
    /// Gait phase in cycles: the left foot touches down at integers, the right at halves.
    pub phase: f64,
}

/// The root sampled every [`SUBSTEP`] from `t_min`; at time 0 it is at the origin facing +Z.
#[derive(Debug, Clone, PartialEq)]
pub struct RootTrajectory {
    pub profile: RootProfile,
    pub duty: f64,
    t_min: f64,
    samples: Vec<RootSample>,
    /// When the steps begin (clips that start standing) and when the gait closes.
    pub gait_begin: f64,
    pub gait_end: f64,
}

impl RootTrajectory {
    /// Integrates `profile` over `[-MARGIN, horizon + MARGIN]` with the midpoint rule.
    pub fn integrate(profile: RootProfile, horizon: f64) -> RootTrajectory {
        let duty = profile.duty();
        let t_min = -MARGIN;
        let count = ((horizon + 2.0 * MARGIN) / SUBSTEP).ceil() as usize + 1;
        let start = profile.gait_start(duty);
        let rest_after = profile.rest_after();
        let (gait_begin, mut phase) = match start {
            Some((t, p)) => (t, p),
            // A gait running since before the clip: phase 0 (left touchdown) at time 0.
            None => (
                f64::NEG_INFINITY,
                profile.phase_rate(profile.speed(t_min)) * t_min,
            ),
        };
        let mut gait_end = f64::INFINITY;
        let mut frozen = false;
        let (mut x, mut z, mut yaw) = (0.0f64, 0.0f64, 0.0f64);
        let mut samples = Vec::with_capacity(count);
        for i in 0..count {
            let t = t_min + i as f64 * SUBSTEP;
            samples.push(RootSample {
                x,
                z,
                yaw,
                speed: profile.speed(t),
                turn_rate: profile.turn_rate(t),
                phase,
            });
            let mid = t + 0.5 * SUBSTEP;
            let (v, w) = (profile.speed(mid), profile.turn_rate(mid));
            let yaw_mid = yaw + 0.5 * w * SUBSTEP;
            x += v * SUBSTEP * libm::sin(yaw_mid);
            z += v * SUBSTEP * libm::cos(yaw_mid);
            yaw += w * SUBSTEP;
            if frozen || mid < gait_begin {
                continue;
            }
            let next = phase + profile.phase_rate(v) * SUBSTEP;
            if rest_after.is_some_and(|r| mid >= r) {
                // Close the gait at the next touchdown (a multiple of half a cycle), where
                // both feet are on the ground.
                let close = (phase * 2.0).floor() / 2.0 + 0.5;
                if next >= close {
                    gait_end = t + SUBSTEP * (close - phase) / (next - phase);
                    phase = close;
                    frozen = true;
                    continue;
                }
            }
            phase = next;
        }
        if matches!(profile, RootProfile::Idle) {
            gait_end = f64::NEG_INFINITY;
        }
        let mut trajectory = RootTrajectory {
            profile,
            duty,
            t_min,
            samples,
            gait_begin,
            gait_end,
        };
        trajectory.recentre();
        trajectory
    }

    /// Moves and turns the samples so that the root is at the origin facing +Z at time 0.
    fn recentre(&mut self) {
        let at0 = self.sample(0.0);
        let (s, c) = (libm::sin(-at0.yaw), libm::cos(-at0.yaw));
        for sample in &mut self.samples {
            let (dx, dz) = (sample.x - at0.x, sample.z - at0.z);
            // Rotation about +Y by -yaw0: x' = x cos + z sin, z' = -x sin + z cos.
            sample.x = dx * c + dz * s;
            sample.z = -dx * s + dz * c;
            sample.yaw -= at0.yaw;
        }
    }

    /// The root at time `t` (linear between substeps; clamped to the integrated range).
    pub fn sample(&self, t: f64) -> RootSample {
        let last = self.samples.len() - 1;
        let u = ((t - self.t_min) / SUBSTEP).clamp(0.0, last as f64);
        let i = (u.floor() as usize).min(last.saturating_sub(1));
        let f = u - i as f64;
        let (a, b) = (self.samples[i], self.samples[(i + 1).min(last)]);
        let lerp = |p: f64, q: f64| p + (q - p) * f;
        RootSample {
            x: lerp(a.x, b.x),
            z: lerp(a.z, b.z),
            yaw: lerp(a.yaw, b.yaw),
            speed: lerp(a.speed, b.speed),
            turn_rate: lerp(a.turn_rate, b.turn_rate),
            phase: lerp(a.phase, b.phase),
        }
    }

    /// Speed change per second at `t` (central difference), for leaning with acceleration.
    pub fn acceleration(&self, t: f64) -> f64 {
        let h = 0.05;
        (self.sample(t + h).speed - self.sample(t - h).speed) / (2.0 * h)
    }

    pub fn phase_range(&self) -> (f64, f64) {
        (self.samples[0].phase, self.samples[self.samples.len() - 1].phase)
    }

    /// First time the phase reaches `phase`: `-inf` if it was already past it before the
    /// integrated range (a stance begun while standing), `+inf` if it never gets there.
    pub fn time_at_phase(&self, phase: f64) -> f64 {
        let first = self.samples[0].phase;
        let last = self.samples[self.samples.len() - 1].phase;
        if phase < first || (phase == first && self.gait_begin > self.t_min) {
            return f64::NEG_INFINITY;
        }
        if phase > last {
            return f64::INFINITY;
        }
        // Phase never decreases, so the first sample at or past it is found by bisection.
        let i = self.samples.partition_point(|s| s.phase < phase);
        if i == 0 {
            return self.t_min;
        }
        let (a, b) = (self.samples[i - 1].phase, self.samples[i].phase);
        let f = if b > a { (phase - a) / (b - a) } else { 0.0 };
        self.t_min + (i as f64 - 1.0 + f) * SUBSTEP
    }

    /// 0 while standing, 1 while stepping, ramped smoothly in between: scales the pelvis and
    /// arm oscillations so a clip that starts or ends standing has no pop.
    pub fn activity(&self, t: f64) -> f64 {
        let rise = if self.gait_begin.is_finite() {
            smoothstep((t - self.gait_begin) / ACTIVITY_RAMP)
        } else if self.gait_begin == f64::INFINITY {
            0.0
        } else {
            1.0
        };
        let fall = if self.gait_end.is_finite() {
            smoothstep((self.gait_end - t) / ACTIVITY_RAMP)
        } else if self.gait_end == f64::NEG_INFINITY {
            0.0
        } else {
            1.0
        };
        rise.min(fall)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn steady_turn_follows_a_circle_with_phase_zero_at_time_zero() {
        let w = 30f64.to_radians();
        let profile = RootProfile::Steady {
            speed: 1.3,
            turn_rate: w,
            cycle_frames: 32,
            fps: 30.0,
        };
        let traj = RootTrajectory::integrate(profile, 3.0);
        let s0 = traj.sample(0.0);
        assert!(s0.x.abs() < 1e-12 && s0.z.abs() < 1e-12 && s0.yaw.abs() < 1e-12 && s0.phase.abs() < 1e-9);
        let t = 2.0;
        let s = traj.sample(t);
        // Circle of radius v / w, centre to the left (+X) of the start.
        let r = 1.3 / w;
        crate::assert_approx!(s.x, r * (1.0 - (w * t).cos()), 1e-6);
        crate::assert_approx!(s.z, r * (w * t).sin(), 1e-6);
        crate::assert_approx!(s.phase, t * 30.0 / 32.0, 1e-9);
        crate::assert_approx!(traj.time_at_phase(1.0), 32.0 / 30.0, 1e-9);
    }

    #[stride_test]
    fn stop_closes_the_gait_at_a_touchdown_after_the_root_rests() {
        let profile = RootProfile::Stop {
            steady: 1.0,
            ramp: 1.0,
            speed: 1.3,
            cycle_frames: 32,
            fps: 30.0,
        };
        let traj = RootTrajectory::integrate(profile, 4.0);
        assert!(traj.gait_end >= 2.0 && traj.gait_end < 3.5, "{}", traj.gait_end);
        let end_phase = traj.sample(traj.gait_end + 0.5).phase;
        crate::assert_approx!((end_phase * 2.0).round(), end_phase * 2.0, 1e-9);
        assert_eq!(traj.time_at_phase(end_phase + 0.1), f64::INFINITY);
        assert!(traj.sample(3.9).speed.abs() < 1e-12);
    }
}
