//! The training and evaluation task: a character playing intervals of a database while a
//! planner-like [`CommandSampler`] issues commands. Training and evaluation share it, so the
//! policy is judged on exactly the task it learned.

use super::command::CommandSampler;
use super::mdp::TaskState;
use crate::motion::database::MotionDb;
use crate::scene::rng::PolicyRng;

/// What one decision did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Move {
    pub from: usize,
    pub to: usize,
    pub before: TaskState,
    pub after: TaskState,
    /// Equation (2) cost and equation (3) weight of the chosen neighbour.
    pub cost: f64,
    pub weight: f64,
}

/// The episode state. The database is passed to each call rather than borrowed for the
/// environment's life, so an owner (the trainer) can keep both side by side.
#[derive(Debug, Clone)]
pub struct TaskEnv {
    commands: CommandSampler,
    starts: PolicyRng,
    current: usize,
    state: TaskState,
}

impl TaskEnv {
    /// Every `db` given to the methods must have passed [`super::mdp::check_db`].
    pub fn new(commands: CommandSampler, starts: PolicyRng) -> Self {
        Self {
            commands,
            starts,
            current: 0,
            state: TaskState {
                speed_error_mps: 0.0,
                heading_error_deg: 0.0,
            },
        }
    }

    /// Starts an episode on a random interval with a fresh command.
    pub fn reset(&mut self, db: &MotionDb) {
        self.current = self.starts.below(db.intervals.len());
        self.commands.reset();
    }

    /// The state the next decision is taken in: a changed command resets the errors to the
    /// new command seen from the playing interval; a held command keeps the errors the last
    /// move left.
    #[inline(always)]
    pub fn observe(&mut self, db: &MotionDb) -> (usize, TaskState) {
        let (command, is_new) = self.commands.next_command();
        if is_new {
            self.state =
                TaskState::from_command(command.turn_deg, command.speed_mps, &db.intervals[self.current]);
        }
        (self.current, self.state)
    }

    /// The state as it stands, without drawing a command (for bootstrapping at the end).
    pub fn peek(&self) -> (usize, TaskState) {
        (self.current, self.state)
    }

    /// Plays neighbour `action` of the current interval. `None` when there is no such
    /// neighbour (an interval without successors ends the episode).
    #[inline(always)]
    pub fn step(&mut self, db: &MotionDb, action: usize) -> Option<Move> {
        let from = &db.intervals[self.current];
        let neighbor = *from.neighbors.get(action)?;
        let to = &db.intervals[neighbor.id];
        let before = self.state;
        let after = before.after(from, to);
        let mv = Move {
            from: self.current,
            to: neighbor.id,
            before,
            after,
            cost: neighbor.cost,
            weight: neighbor.weight,
        };
        self.current = neighbor.id;
        self.state = after;
        Some(mv)
    }
}
