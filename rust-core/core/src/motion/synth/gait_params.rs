//! Gait parameters as functions of speed: cadence, duty factor, pelvis motion, arm swing, foot
//! clearance and foot roll, tabulated at key gaits and interpolated linearly in between.
//! The values follow the usual biomechanics figures for an adult of 1.75 m (walking duty factor
//! about 0.6, running below 0.5 so there is a flight phase, cadence rising with speed).

/// Every parameter of one gait (angles in radians, lengths in metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitParams {
    /// Steps per second (two steps per cycle).
    pub step_frequency: f64,
    /// Fraction of a cycle each foot is on the ground; below 0.5 there is a flight phase.
    pub duty: f64,
    /// Nominal hips height (m); the reach limit of the legs may lower it.
    pub pelvis_height: f64,
    /// Vertical bob amplitude (m): positive = highest at mid-stance (walking, vaulting over
    /// a stiff leg), negative = lowest at mid-stance (running, the leg compresses).
    pub bob: f64,
    /// Lateral sway of the pelvis towards the stance foot (m).
    pub sway: f64,
    /// Pelvic list: the swing side drops (rad).
    pub list: f64,
    /// Pelvic twist: the hip of the forward leg comes forward (rad).
    pub twist: f64,
    /// Total forward lean of the trunk with speed (rad).
    pub lean: f64,
    /// Arm swing amplitude at the shoulder (rad).
    pub arm_swing: f64,
    /// Mean elbow flexion (rad) and its swing with the arm (rad).
    pub elbow_flex: f64,
    pub elbow_swing: f64,
    /// Swing foot lift (m) and where in the swing (0..1) it peaks.
    pub clearance: f64,
    pub lift_peak: f64,
    /// Foot pitch at touchdown (negative = toes up, heel strike; positive = forefoot strike)
    /// and at liftoff (heel up, rolling over the ball), rad.
    pub pitch_touchdown: f64,
    pub pitch_liftoff: f64,
    /// Fractions of the stance spent rolling in (touchdown rocker) and out (heel-off).
    pub rocker_in: f64,
    pub rocker_out: f64,
    /// Lateral distance of each ankle from the path (m).
    pub stance_width: f64,
    /// Fraction of the full leg length the legs may extend to.
    pub reach: f64,
    /// Where in the stance (0..1) the foot is under the hip: before the middle, because the
    /// foot rolling over the ball extends the leg at liftoff but not at touchdown (values
    /// chosen to keep the hips highest where the reach limit binds).
    pub plant_fraction: f64,
}

/// Speeds (m/s) of the tabulated gaits: standing/stepping in place, three walks, jog, run, sprint.
const KEY_SPEEDS: [f64; 7] = [0.0, 0.8, 1.3, 1.8, 2.5, 3.5, 6.0];

/// One row per parameter, one column per key speed; angles in degrees here.
struct Table {
    step_frequency: [f64; 7],
    duty: [f64; 7],
    pelvis_height: [f64; 7],
    bob: [f64; 7],
    sway: [f64; 7],
    list_deg: [f64; 7],
    twist_deg: [f64; 7],
    lean_deg: [f64; 7],
    arm_swing_deg: [f64; 7],
    elbow_flex_deg: [f64; 7],
    elbow_swing_deg: [f64; 7],
    clearance: [f64; 7],
    lift_peak: [f64; 7],
    pitch_touchdown_deg: [f64; 7],
    pitch_liftoff_deg: [f64; 7],
    rocker_in: [f64; 7],
    rocker_out: [f64; 7],
    stance_width: [f64; 7],
    reach: [f64; 7],
    plant_fraction: [f64; 7],
}

const TABLE: Table = Table {
    step_frequency: [1.5, 1.65, 1.9, 2.2, 2.7, 2.9, 3.8],
    duty: [0.65, 0.62, 0.60, 0.58, 0.38, 0.32, 0.22],
    pelvis_height: [0.94, 0.935, 0.93, 0.925, 0.905, 0.90, 0.89],
    bob: [0.004, 0.012, 0.018, 0.022, -0.025, -0.03, -0.025],
    sway: [0.02, 0.025, 0.022, 0.018, 0.012, 0.01, 0.006],
    list_deg: [2.0, 3.0, 4.0, 4.0, 4.0, 4.0, 3.0],
    twist_deg: [2.0, 4.0, 6.0, 8.0, 9.0, 10.0, 12.0],
    lean_deg: [1.0, 2.0, 3.0, 5.0, 8.0, 10.0, 16.0],
    arm_swing_deg: [3.0, 12.0, 20.0, 28.0, 32.0, 38.0, 50.0],
    elbow_flex_deg: [10.0, 12.0, 15.0, 25.0, 70.0, 85.0, 90.0],
    elbow_swing_deg: [2.0, 5.0, 8.0, 12.0, 15.0, 18.0, 25.0],
    clearance: [0.05, 0.06, 0.08, 0.10, 0.16, 0.22, 0.32],
    lift_peak: [0.5, 0.5, 0.45, 0.42, 0.38, 0.36, 0.35],
    pitch_touchdown_deg: [-4.0, -15.0, -20.0, -22.0, -8.0, 5.0, 12.0],
    pitch_liftoff_deg: [10.0, 35.0, 45.0, 55.0, 55.0, 60.0, 65.0],
    rocker_in: [0.15, 0.15, 0.15, 0.15, 0.2, 0.2, 0.25],
    rocker_out: [0.35, 0.45, 0.5, 0.5, 0.55, 0.55, 0.6],
    stance_width: [0.09, 0.085, 0.08, 0.075, 0.06, 0.05, 0.04],
    reach: [0.99, 0.99, 0.99, 0.99, 0.99, 0.99, 0.99],
    plant_fraction: [0.5, 0.42, 0.4, 0.41, 0.32, 0.3, 0.26],
};

/// Linear interpolation in a row at `speed`, clamped to the table's ends.
fn row(values: &[f64; 7], speed: f64) -> f64 {
    // NaN or negative speeds read the first column rather than propagating.
    let speed = if speed.is_finite() { speed.max(0.0) } else { 0.0 };
    for i in 1..KEY_SPEEDS.len() {
        if speed <= KEY_SPEEDS[i] {
            let s = (speed - KEY_SPEEDS[i - 1]) / (KEY_SPEEDS[i] - KEY_SPEEDS[i - 1]);
            return values[i - 1] + s * (values[i] - values[i - 1]);
        }
    }
    values[KEY_SPEEDS.len() - 1]
}

impl GaitParams {
    /// The parameters at `speed` (m/s).
    pub fn for_speed(speed: f64) -> GaitParams {
        let t = &TABLE;
        let deg = |values: &[f64; 7]| row(values, speed).to_radians();
        GaitParams {
            step_frequency: row(&t.step_frequency, speed),
            duty: row(&t.duty, speed),
            pelvis_height: row(&t.pelvis_height, speed),
            bob: row(&t.bob, speed),
            sway: row(&t.sway, speed),
            list: deg(&t.list_deg),
            twist: deg(&t.twist_deg),
            lean: deg(&t.lean_deg),
            arm_swing: deg(&t.arm_swing_deg),
            elbow_flex: deg(&t.elbow_flex_deg),
            elbow_swing: deg(&t.elbow_swing_deg),
            clearance: row(&t.clearance, speed),
            lift_peak: row(&t.lift_peak, speed),
            pitch_touchdown: deg(&t.pitch_touchdown_deg),
            pitch_liftoff: deg(&t.pitch_liftoff_deg),
            rocker_in: row(&t.rocker_in, speed),
            rocker_out: row(&t.rocker_out, speed),
            stance_width: row(&t.stance_width, speed),
            reach: row(&t.reach, speed),
            plant_fraction: row(&t.plant_fraction, speed),
        }
    }

    /// Steps per second at `speed` alone (the integrator asks for it at every substep).
    pub fn step_frequency_at(speed: f64) -> f64 {
        row(&TABLE.step_frequency, speed)
    }

    /// Seconds per gait cycle (two steps).
    pub fn cycle_duration(&self) -> f64 {
        2.0 / self.step_frequency
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn walks_have_double_support_and_runs_a_flight_phase() {
        for v in [0.8, 1.3, 1.8] {
            assert!(GaitParams::for_speed(v).duty > 0.5);
        }
        for v in [2.5, 3.5, 6.0] {
            assert!(GaitParams::for_speed(v).duty < 0.5);
        }
        let mid = GaitParams::for_speed(1.05);
        assert!(mid.step_frequency > 1.6 && mid.step_frequency < 1.85);
        assert_eq!(GaitParams::for_speed(f64::NAN), GaitParams::for_speed(0.0));
        assert_eq!(GaitParams::for_speed(100.0), GaitParams::for_speed(6.0));
    }
}
