//! The navigation command the fuzzy planner gives the animation controller, and a sampler of
//! training and evaluation commands that behaves like the planner: values concentrated where
//! the planner's output terms peak, held for a few decisions, then changed.

use crate::scene::rng::PolicyRng;

/// The fuzzy planner's output range (the `turn` and `speed` output variables of the default
/// engine): turns in degrees, positive = left; speeds in metres per second.
pub const TURN_RANGE_DEG: (f64, f64) = (-90.0, 90.0);
pub const SPEED_RANGE_MPS: (f64, f64) = (0.0, 6.0);

/// What the planner asks for: turn this many degrees relative to the current heading, and
/// move at this ground speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    pub turn_deg: f64,
    pub speed_mps: f64,
}

/// Draws planner-like commands, each held for `hold_min..=hold_max` decisions.
#[derive(Debug, Clone)]
pub struct CommandSampler {
    rng: PolicyRng,
    hold_min: u32,
    hold_max: u32,
    current: Command,
    remaining: u32,
    /// [`thresholds`] of `TURN_TERMS` and `SPEED_TERMS`, worked out once rather than at
    /// every draw.
    turn_thresholds: [f64; 5],
    speed_thresholds: [f64; 5],
}

/// The peaks of the planner's output terms (turn: straight, left/right, hard left/right;
/// speed: stop, slow, walk, run, sprint) with how often the sampler picks them, plus a
/// uniform share so that every value in range is seen.
const TURN_TERMS: [(f64, f64, f64); 5] = [
    // (centre, half width, probability)
    (0.0, 8.0, 0.30),
    (25.0, 25.0, 0.175),
    (-25.0, 25.0, 0.175),
    (62.5, 27.5, 0.10),
    (-62.5, 27.5, 0.10),
];
const TURN_UNIFORM_SHARE: f64 = 0.15;
const SPEED_TERMS: [(f64, f64, f64); 5] = [
    (0.0, 0.3, 0.08),
    (0.6, 0.4, 0.12),
    (1.3, 0.4, 0.32),
    (3.2, 0.7, 0.23),
    (5.25, 0.75, 0.10),
];
const SPEED_UNIFORM_SHARE: f64 = 0.15;

impl CommandSampler {
    /// `hold_min..=hold_max` decisions per command (at least 1).
    pub fn new(rng: PolicyRng, hold_min: u32, hold_max: u32) -> Self {
        let hold_min = hold_min.max(1);
        let hold_max = hold_max.max(hold_min);
        let mut sampler = Self {
            rng,
            hold_min,
            hold_max,
            current: Command {
                turn_deg: 0.0,
                speed_mps: 0.0,
            },
            remaining: 0,
            turn_thresholds: thresholds(&TURN_TERMS, TURN_UNIFORM_SHARE),
            speed_thresholds: thresholds(&SPEED_TERMS, SPEED_UNIFORM_SHARE),
        };
        sampler.draw();
        sampler
    }

    /// The command for the next decision and whether it is new (just changed).
    #[inline(always)]
    pub fn next_command(&mut self) -> (Command, bool) {
        if self.remaining == 0 {
            self.draw();
            self.remaining -= 1;
            return (self.current, true);
        }
        self.remaining -= 1;
        (self.current, false)
    }

    /// Forces a fresh command at the next call (a new episode).
    pub fn reset(&mut self) {
        self.remaining = 0;
    }

    fn draw(&mut self) {
        let turn = sample_terms(
            &mut self.rng,
            &TURN_TERMS,
            &self.turn_thresholds,
            TURN_UNIFORM_SHARE,
            TURN_RANGE_DEG,
        );
        let speed = sample_terms(
            &mut self.rng,
            &SPEED_TERMS,
            &self.speed_thresholds,
            SPEED_UNIFORM_SHARE,
            SPEED_RANGE_MPS,
        );
        self.current = Command {
            turn_deg: turn,
            speed_mps: speed,
        };
        let span = (self.hold_max - self.hold_min + 1) as usize;
        self.remaining = self.hold_min + self.rng.below(span) as u32;
    }
}

/// The running sums a draw compares with to pick a term: term `i` is picked when a uniform
/// number less the uniform share is below entry `i` (and no earlier one).
fn thresholds(terms: &[(f64, f64, f64); 5], uniform_share: f64) -> [f64; 5] {
    let total: f64 = terms.iter().map(|t| t.2).sum();
    let mut acc = 0.0;
    terms.map(|term| {
        acc += term.2 / total * (1.0 - uniform_share);
        acc
    })
}

/// A triangular draw around one term's peak (the shape of the planner's triangle terms), or a
/// uniform draw over the whole range, clamped into the range. `thresholds` are the terms'
/// [`thresholds`].
fn sample_terms(
    rng: &mut PolicyRng,
    terms: &[(f64, f64, f64); 5],
    thresholds: &[f64; 5],
    uniform_share: f64,
    range: (f64, f64),
) -> f64 {
    let mut u = rng.next_f64();
    let value = if u < uniform_share {
        rng.range(range.0, range.1)
    } else {
        u -= uniform_share;
        let mut pick = terms[terms.len() - 1];
        for (term, &acc) in terms.iter().zip(thresholds) {
            if u < acc {
                pick = *term;
                break;
            }
        }
        // The sum of two uniforms is triangular on [-1, 1].
        let tri = rng.next_f64() + rng.next_f64() - 1.0;
        pick.0 + pick.1 * tri
    };
    value.clamp(range.0, range.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn commands_stay_in_the_planner_range_and_are_held() {
        let mut sampler = CommandSampler::new(PolicyRng::new(7), 2, 5);
        let mut run = 0u32;
        let mut changes = 0;
        for i in 0..5000 {
            let (c, new) = sampler.next_command();
            assert!((TURN_RANGE_DEG.0..=TURN_RANGE_DEG.1).contains(&c.turn_deg));
            assert!((SPEED_RANGE_MPS.0..=SPEED_RANGE_MPS.1).contains(&c.speed_mps));
            if new {
                if i > 0 {
                    assert!((2..=5).contains(&run), "held for {run} decisions");
                }
                run = 0;
                changes += 1;
            }
            run += 1;
        }
        // Mean hold of 3.5 decisions.
        assert!((1100..1800).contains(&changes), "{changes} changes");
    }

    #[stride_test]
    fn commands_concentrate_on_the_planner_terms() {
        let mut sampler = CommandSampler::new(PolicyRng::new(3), 1, 1);
        let n = 20_000;
        let mut straight = 0;
        let mut walk = 0;
        for _ in 0..n {
            let (c, _) = sampler.next_command();
            straight += usize::from(c.turn_deg.abs() < 8.0);
            walk += usize::from((0.9..1.7).contains(&c.speed_mps));
        }
        // 30 % straight term (+ a little uniform), 32 % walk term (+ a little uniform).
        assert!((0.25..0.36).contains(&(straight as f64 / n as f64)));
        assert!((0.25..0.38).contains(&(walk as f64 / n as f64)));
    }
}
