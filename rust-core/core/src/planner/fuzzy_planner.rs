//! The layered fuzzy planner: perception -> (goal seeking, obstacle avoidance, mask, speed)
//! through an FLL engine -> a desired turn and speed, with the dead-ahead tie break and the
//! wall-following escape around it.

use crate::fuzzy::Engine;
use crate::geometry::{Perception, Sighting};

use super::dead_ahead::{DeadAheadSettings, DeadAheadTieBreak};
use super::trap_escape::{EscapeState, TrapEscape, TrapEscapeSettings};

/// The shipped engine (`public/engines/layered_nav.fll`), embedded so WebAssembly has it too.
pub static DEFAULT_ENGINE_FLL: &str = include_str!("../../../../public/engines/layered_nav.fll");

/// Clearance fed when no obstacle is in front, m (the top of `obstacle_distance`'s range).
pub const NO_OBSTACLE_DISTANCE: f64 = 10.0;

/// The planner's navigation command for the animation controller.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Desired change of heading, degrees, positive = turn left.
    pub turn_deg: f64,
    /// Desired speed, m/s (about 0.8 walk to 6 sprint).
    pub speed_mps: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerConfig {
    pub dead_ahead: DeadAheadSettings,
    pub escape: TrapEscapeSettings,
    /// Turn off the wall-following escape (to measure the plain layers).
    pub disable_escape: bool,
    /// Turn off the dead-ahead hysteresis (to measure the plain layers).
    pub disable_tie_break: bool,
    /// Which obstacle in the forward sector the avoidance layer reacts to: the one with the
    /// smallest `clearance * (1 + side_weight * |bearing| / 90)`. With 0 it is simply the nearest;
    /// with 1 a wall 3 m straight ahead outranks a wall 1.8 m abeam, so a corridor's end is
    /// seen before it is nearer than the corridor's sides.
    pub side_weight: f64,
    /// Obstacles with |bearing| up to this are avoided, degrees.
    pub sector_half_angle_deg: f64,
    /// Boxed in: obstacles on both sides ahead within this clearance, m, whose bearings are less
    /// than `boxed_in_spread_deg` apart (a corner, not a gap one passes through). Avoiding one at
    /// a time would swing between them, so the wall follower takes over at once.
    pub boxed_in_clearance: f64,
    pub boxed_in_spread_deg: f64,
    /// The engine reads the clearance of an obstacle straight ahead divided by this (less
    /// towards the side, not at all abeam: see `plan`). The FLL's distance sets are
    /// metres for the agent they were shaped on (one that turns at 180 deg/s and stops at
    /// once); an agent that turns slower must start avoiding farther off, which stretching
    /// the sets by this factor does without a second FLL file.
    pub obstacle_distance_scale: f64,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            dead_ahead: DeadAheadSettings::default(),
            escape: TrapEscapeSettings::default(),
            disable_escape: false,
            disable_tie_break: false,
            side_weight: 1.0,
            sector_half_angle_deg: 100.0,
            boxed_in_clearance: 0.3,
            boxed_in_spread_deg: 110.0,
            obstacle_distance_scale: 1.0,
        }
    }
}

/// Everything the last `plan` computed, for plots and tests.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlanTrace {
    pub goal_angle_deg: f64,
    /// Inputs as fed to the engine (obstacle bearing after the tie break).
    pub obstacle_distance: f64,
    pub obstacle_bearing_deg: f64,
    /// The goal-seeking layer's turn, degrees.
    pub goal_turn_deg: f64,
    /// The obstacle-avoidance layer's turn, degrees.
    pub avoid_turn_deg: f64,
    /// How much avoidance masks goal seeking, 0 (not at all) to 1 (completely). NaN for a
    /// single-output engine whose rules blend the layers themselves.
    pub mask: f64,
    /// The speed layer's output, m/s.
    pub layer_speed_mps: f64,
    /// The committed dead-ahead side (+1 left, -1 right), if any.
    pub committed_side: Option<f64>,
    /// True while the wall-following escape overrides the layers.
    pub wall_following: bool,
    pub command: Command,
}

/// Which outputs the engine has.
#[derive(Debug, Clone, Copy)]
enum Outputs {
    /// `goal_turn`, `avoid_turn`, `mask`, `speed`: the planner blends the layers.
    Layered {
        goal_turn: usize,
        avoid_turn: usize,
        mask: usize,
        speed: usize,
    },
    /// `turn` and `speed`: the rules blend the layers (like the reference `layered_nav.fll`).
    Single { turn: usize, speed: usize },
}

#[derive(Debug, Clone)]
pub struct FuzzyPlanner {
    engine: Engine,
    goal_angle: usize,
    obstacle_distance: usize,
    obstacle_bearing: usize,
    outputs: Outputs,
    pub config: PlannerConfig,
    tie_break: DeadAheadTieBreak,
    escape: TrapEscape,
    trace: PlanTrace,
}

impl Default for FuzzyPlanner {
    /// The planner with the shipped engine (which the core's tests parse, so this cannot fail
    /// in a released build; should it, the message says so).
    fn default() -> Self {
        match FuzzyPlanner::new(DEFAULT_ENGINE_FLL) {
            Ok(planner) => planner,
            Err(e) => panic!("the shipped public/engines/layered_nav.fll is broken: {e}"),
        }
    }
}

/// The inputs the planner feeds, in the order it reads them.
pub const PLANNER_INPUTS: [&str; 3] = ["goal_angle", "obstacle_distance", "obstacle_bearing"];

/// `names` as the message lists them: `` `a` ``, `` `a` and `b` ``, `` `a`, `b` and `c` ``.
fn listed(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

/// The plural of `word` when there are `n`.
fn counted(n: usize, word: &str) -> String {
    if n == 1 {
        word.to_string()
    } else {
        format!("{word}s")
    }
}

impl FuzzyPlanner {
    /// A planner from FLL text. The engine needs inputs `goal_angle` (deg), `obstacle_distance`
    /// (clearance, m) and `obstacle_bearing` (deg), and either outputs `goal_turn`,
    /// `avoid_turn`, `mask` and `speed` (layers blended by the planner) or `turn` and `speed`.
    /// An engine that lacks any of them is refused with a message naming every one missing
    /// (`planner engine: no input variables `goal_angle` and `obstacle_bearing`; no output
    /// variable `speed``); a broken FLL text with the reader's message, which names the line.
    pub fn new(engine_fll: &str) -> crate::Result<FuzzyPlanner> {
        let engine = Engine::from_fll(engine_fll).map_err(|e| e.context("planner engine"))?;
        let mut missing = Vec::new();
        let inputs: Vec<Option<usize>> = PLANNER_INPUTS.iter().map(|n| engine.input_index(n)).collect();
        let absent: Vec<&str> = (PLANNER_INPUTS.iter().zip(&inputs))
            .filter(|(_, i)| i.is_none())
            .map(|(n, _)| *n)
            .collect();
        if !absent.is_empty() {
            missing.push(format!(
                "no input {} {}",
                counted(absent.len(), "variable"),
                listed(&absent)
            ));
        }
        let out = |name: &str| engine.output_index(name);
        let layered = (out("goal_turn"), out("avoid_turn"), out("mask"));
        let (turn, speed) = (out("turn"), out("speed"));
        let outputs = match (layered, turn, speed) {
            ((Some(goal_turn), Some(avoid_turn), Some(mask)), _, Some(speed)) => Some(Outputs::Layered {
                goal_turn,
                avoid_turn,
                mask,
                speed,
            }),
            (_, Some(turn), Some(speed)) => Some(Outputs::Single { turn, speed }),
            _ => {
                let mut absent = Vec::new();
                if speed.is_none() {
                    absent.push("speed");
                }
                let has_turn = turn.is_some() || matches!(layered, (Some(_), Some(_), Some(_)));
                if !has_turn {
                    // The layered outputs the engine lacks (`turn` would stand for all three).
                    let have = [layered.0, layered.1, layered.2];
                    let names = ["goal_turn", "avoid_turn", "mask"];
                    absent.extend(
                        (names.iter().zip(have))
                            .filter(|(_, i)| i.is_none())
                            .map(|(n, _)| *n),
                    );
                }
                let alternative = if has_turn {
                    ""
                } else {
                    " (or `turn` instead of `goal_turn`, `avoid_turn` and `mask`)"
                };
                missing.push(format!(
                    "no output {} {}{alternative}",
                    counted(absent.len(), "variable"),
                    listed(&absent)
                ));
                None
            }
        };
        let (Some(outputs), [Some(goal_angle), Some(obstacle_distance), Some(obstacle_bearing)]) =
            (outputs, inputs.as_slice())
        else {
            crate::bail!(
                "planner engine: {}; the planner reads inputs {} and outputs `goal_turn`, `avoid_turn`, `mask` and `speed` (or `turn` and `speed`)",
                missing.join("; "),
                listed(&PLANNER_INPUTS)
            );
        };
        let (goal_angle, obstacle_distance, obstacle_bearing) =
            (*goal_angle, *obstacle_distance, *obstacle_bearing);
        Ok(FuzzyPlanner {
            engine,
            goal_angle,
            obstacle_distance,
            obstacle_bearing,
            outputs,
            config: PlannerConfig::default(),
            tie_break: DeadAheadTieBreak::default(),
            escape: TrapEscape::default(),
            trace: PlanTrace::default(),
        })
    }

    /// This planner with `other`'s engine and settings, keeping its own walk so far: the
    /// dead-ahead commitment, the wall follower and the last trace (an engine edited while an
    /// agent walks takes over at its next decision, not from a fresh start).
    pub fn with_engine_of(&self, other: &FuzzyPlanner) -> FuzzyPlanner {
        FuzzyPlanner {
            tie_break: self.tie_break.clone(),
            escape: self.escape.clone(),
            trace: self.trace,
            ..other.clone()
        }
    }

    /// Forgets the hysteresis and the progress monitor (call when the goal changes).
    pub fn reset(&mut self) {
        self.tie_break.reset();
        self.escape.reset();
        self.trace = PlanTrace::default();
    }

    pub fn engine(&self) -> &Engine {
        &self.engine
    }

    /// What the last `plan` computed.
    pub fn trace(&self) -> &PlanTrace {
        &self.trace
    }

    pub fn mask(&self) -> f64 {
        self.trace.mask
    }

    pub fn escape_state(&self) -> EscapeState {
        self.escape.state()
    }

    /// One decision. Non-finite perception values give a "stop, straight" command rather
    /// than NaN.
    pub fn plan(&mut self, perception: &Perception) -> Command {
        let sighting = self.most_threatening(perception);
        let sighting = sighting.as_ref();
        let goal_angle = finite_or(perception.goal_angle_deg, 0.0);
        let distance = match sighting {
            Some(s) => finite_or(s.clearance, 0.0).clamp(0.0, NO_OBSTACLE_DISTANCE),
            None => NO_OBSTACLE_DISTANCE,
        };
        let bearing = if self.config.disable_tie_break {
            sighting.map_or(0.0, |s| s.bearing_deg)
        } else {
            self.tie_break
                .bearing_to_feed(sighting, goal_angle, &self.config.dead_ahead)
        };
        let bearing = finite_or(bearing, 0.0);
        self.engine.set_input(self.goal_angle, goal_angle);
        let scale = self.config.obstacle_distance_scale;
        let scaled = if scale.is_finite() && scale > 0.0 {
            // Only what lies ahead is closed in on: the stretch fades with the cosine of the
            // bearing (the closing speed), so an obstacle abeam is read at its true distance
            // and does not push the agent away from a gap it is walking through.
            let ahead = libm::cos(bearing.to_radians()).max(0.0);
            distance / (1.0 + (scale - 1.0) * ahead)
        } else {
            distance
        };
        self.engine.set_input(self.obstacle_distance, scaled);
        self.engine.set_input(self.obstacle_bearing, bearing);
        self.engine.process();
        let value = |i: usize, fallback: f64| finite_or(self.engine.output(i), fallback);
        let (goal_turn, avoid_turn, mask, turn, speed) = match self.outputs {
            Outputs::Layered {
                goal_turn,
                avoid_turn,
                mask,
                speed,
            } => {
                let (g, a) = (value(goal_turn, 0.0), value(avoid_turn, 0.0));
                let m = value(mask, 0.0).clamp(0.0, 1.0);
                // The paper's masking: avoidance overrides goal seeking by the mask's degree.
                (g, a, m, m * a + (1.0 - m) * g, value(speed, 0.0))
            }
            Outputs::Single { turn, speed } => {
                let t = value(turn, 0.0);
                (f64::NAN, f64::NAN, f64::NAN, t, value(speed, 0.0))
            }
        };
        let mut command = Command {
            turn_deg: turn,
            speed_mps: speed.max(0.0),
        };
        let preferred_side = self.tie_break.committed_side().or_else(|| {
            // Avoidance turning one way means the wall is on the other: follow it there.
            (mask > 0.2 && avoid_turn.abs() > 1.0).then(|| avoid_turn.signum())
        });
        let mut wall_following = false;
        if !self.config.disable_escape {
            if let Some(side) = self.boxed_in(perception) {
                self.escape.start_following(perception, side);
            }
            if let Some((t, s)) = self
                .escape
                .update(perception, preferred_side, &self.config.escape)
            {
                command = Command {
                    turn_deg: t,
                    speed_mps: s.min(speed.max(self.config.escape.speed * 0.5)),
                };
                wall_following = true;
            }
        }
        if !(command.turn_deg.is_finite() && command.speed_mps.is_finite()) {
            command = Command::default();
        }
        self.trace = PlanTrace {
            goal_angle_deg: goal_angle,
            obstacle_distance: distance,
            obstacle_bearing_deg: bearing,
            goal_turn_deg: goal_turn,
            avoid_turn_deg: avoid_turn,
            mask,
            layer_speed_mps: speed,
            committed_side: self.tie_break.committed_side(),
            wall_following,
            command,
        };
        command
    }
}

impl FuzzyPlanner {
    /// When boxed in, the wall-following side: turn away from the obstacle more in front (a
    /// wall kept on the left means turning right, side -1).
    fn boxed_in(&self, p: &Perception) -> Option<f64> {
        let near = |s: &&Sighting| {
            s.clearance < self.config.boxed_in_clearance
                && s.bearing_deg.abs() <= self.config.sector_half_angle_deg
        };
        // Only when the way to the goal is blocked: passing through a gap is not being boxed in.
        if p.goal_path_free >= p.goal_distance.min(1.0) {
            return None;
        }
        let left = p
            .sightings
            .iter()
            .filter(near)
            .filter(|s| s.bearing_deg > 0.0)
            .map(|s| s.bearing_deg)
            .reduce(f64::min)?;
        let right = p
            .sightings
            .iter()
            .filter(near)
            .filter(|s| s.bearing_deg <= 0.0)
            .map(|s| s.bearing_deg)
            .reduce(f64::max)?;
        if left - right >= self.config.boxed_in_spread_deg {
            return None;
        }
        Some(if left < -right { -1.0 } else { 1.0 })
    }

    /// The obstacle the avoidance layer reacts to (see `PlannerConfig::side_weight`), from the
    /// sightings in the forward sector; the nearest in the sector when sightings are not recorded.
    fn most_threatening(&self, p: &Perception) -> Option<Sighting> {
        let nearest = p.nearest_in_sector?;
        // Never narrower than the perception's own sector, which chose `nearest`.
        let half = self.config.sector_half_angle_deg.max(nearest.bearing_deg.abs());
        let weight = |s: &Sighting| {
            s.clearance.max(0.0) * (1.0 + self.config.side_weight * s.bearing_deg.abs() / 90.0)
        };
        let mut best = nearest;
        let mut best_w = weight(&nearest);
        for s in &p.sightings {
            if s.bearing_deg.abs() <= half {
                let w = weight(s);
                if w < best_w {
                    best = *s;
                    best_w = w;
                }
            }
        }
        Some(best)
    }
}

fn finite_or(v: f64, fallback: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        fallback
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    fn message(fll: &str) -> String {
        match FuzzyPlanner::new(fll) {
            Ok(_) => panic!("the engine was accepted"),
            Err(e) => e.to_string(),
        }
    }

    #[stride_test]
    fn an_engine_without_the_variables_the_planner_reads_is_refused_naming_them() {
        let renamed = DEFAULT_ENGINE_FLL
            .replace("goal_angle", "goal_bearing")
            .replace("obstacle_bearing", "obstacle_side")
            .replace("speed", "pace");
        let m = message(&renamed);
        assert!(
            m.contains("no input variables `goal_angle` and `obstacle_bearing`"),
            "{m}"
        );
        assert!(m.contains("no output variable `speed`"), "{m}");
        let inputs_clause = m.split(';').next().unwrap();
        assert!(!inputs_clause.contains("obstacle_distance"), "{m}");

        let no_mask = DEFAULT_ENGINE_FLL.replace("mask", "blend");
        let m = message(&no_mask);
        assert!(m.contains("no output variable `mask` (or `turn`"), "{m}");
        assert!(!m.contains("no input"), "{m}");

        // `turn` and `speed` suffice.
        let single = "Engine: single\nInputVariable: goal_angle\n  range: -180 180\n  term: z Triangle -10 0 10\n\
            InputVariable: obstacle_distance\n  range: 0 10\n  term: far Triangle 0 10 20\n\
            InputVariable: obstacle_bearing\n  range: -180 180\n  term: z Triangle -10 0 10\n\
            OutputVariable: turn\n  range: -90 90\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  term: s Triangle -8 0 8\n\
            OutputVariable: speed\n  range: 0 6\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  term: w Triangle 1 1.3 1.7\n\
            RuleBlock: r\n  implication: Minimum\n  activation: General\n  rule: if goal_angle is z then turn is s\n  rule: if obstacle_distance is far then speed is w\n";
        if let Err(e) = FuzzyPlanner::new(single) {
            panic!("{e}");
        }
        let m = message(&single.replace("obstacle_distance", "clearance"));
        assert!(m.contains("no input variable `obstacle_distance`"), "{m}");
    }

    #[stride_test]
    fn a_broken_engine_is_refused_with_the_line_of_the_fault() {
        let broken = DEFAULT_ENGINE_FLL.replacen(
            "term: zero      Triangle  -10.000 0.000 10.000",
            "term: zero      Triangle  -10.000 zero 10.000",
            1,
        );
        let line = 1 + DEFAULT_ENGINE_FLL
            .lines()
            .position(|l| l.contains("term: zero      Triangle"))
            .unwrap();
        let m = message(&broken);
        assert!(m.starts_with("planner engine: "), "{m}");
        assert!(m.contains(&format!("line {line}:")), "{m}");
    }

    #[stride_test]
    fn with_engine_of_keeps_the_walk_and_takes_the_engine_and_settings() {
        let mut walking = FuzzyPlanner::default();
        walking.config.side_weight = 0.25;
        let mut other =
            FuzzyPlanner::new(&DEFAULT_ENGINE_FLL.replace("2.500 3.200 3.900", "0.5 0.9 1.3")).unwrap();
        other.config.side_weight = 0.75;
        let taken = walking.with_engine_of(&other);
        assert_eq!(taken.config.side_weight, 0.75);
        assert_eq!(taken.engine().to_fll(), other.engine().to_fll());
        assert_eq!(taken.trace(), walking.trace());
    }
}
