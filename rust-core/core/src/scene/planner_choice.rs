//! Which planner walks the scene, as the scene document says it (`scene.planner`'s `system`,
//! `navigation_field`, `lookahead`, `progress_choice` and `chooser`): the paper's system as the
//! paper describes it or Stride's walk, each of the walk's helpers on or off, and who picks
//! the interval among the neighbours. The page's planner panel and `stride experiment`'s
//! configurations are both such a choice; `sim::planner_choice` turns one into the
//! simulation's settings and chooser (the one mapping, so the two cannot drift).

use serde::Serialize;
use serde_json::Value;

use crate::io::json_path::JsonPath;
use crate::io::json_reader::{expected, FromJson};
use crate::io::json_writer::{JsonWriter, ToJson};

/// The system a choice starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlannerSystem {
    /// Stride's walk: the paper's planner read for a character (obstacle distances stretched),
    /// the look-ahead's arrival choice, and by default every helper.
    #[default]
    Stride,
    /// The paper's system as described: obstacle distances as the sets were tuned (scale 1),
    /// obstacles inflated by 0.5 m, and by default no helper (no look-ahead at all).
    Paper,
}

/// Who picks the next interval among the ended interval's neighbours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChooserKind {
    /// The learned policy (the paper's animation controller).
    #[default]
    Policy,
    /// The greedy task choice: the neighbour whose step leaves the least task error.
    Greedy,
    /// A neighbour drawn from the scene's seeded generator.
    Random,
}

/// A resolved choice: every part said (the document's absent fields filled in from
/// [`PlannerSystem`]'s defaults by [`PlannerChoice::resolve`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlannerChoice {
    pub system: PlannerSystem,
    /// The goal-seeking layer aims down the navigation field (off: at the goal itself).
    pub navigation_field: bool,
    /// The look-ahead replaces a choice that would run into something (the safety override).
    pub lookahead: bool,
    /// After a while without progress the neighbour leading furthest down the field plays
    /// (it reads the field: without one it never acts).
    pub progress_choice: bool,
    pub chooser: ChooserKind,
}

impl Default for PlannerChoice {
    /// Stride's walk, what a scene without a `planner` choice walks with.
    fn default() -> Self {
        PlannerChoice::system(PlannerSystem::Stride)
    }
}

impl PlannerChoice {
    /// `system` with its own defaults: every helper for Stride's walk, none for the paper's.
    pub fn system(system: PlannerSystem) -> PlannerChoice {
        let on = system == PlannerSystem::Stride;
        PlannerChoice {
            system,
            navigation_field: on,
            lookahead: on,
            progress_choice: on,
            chooser: ChooserKind::Policy,
        }
    }

    /// The choice a document's fields say, absent ones from `system`'s defaults.
    pub fn resolve(
        system: Option<PlannerSystem>,
        navigation_field: Option<bool>,
        lookahead: Option<bool>,
        progress_choice: Option<bool>,
        chooser: Option<ChooserKind>,
    ) -> PlannerChoice {
        let d = PlannerChoice::system(system.unwrap_or_default());
        PlannerChoice {
            system: d.system,
            navigation_field: navigation_field.unwrap_or(d.navigation_field),
            lookahead: lookahead.unwrap_or(d.lookahead),
            progress_choice: progress_choice.unwrap_or(d.progress_choice),
            chooser: chooser.unwrap_or(d.chooser),
        }
    }
}

impl PlannerSystem {
    pub const ALL: [PlannerSystem; 2] = [PlannerSystem::Stride, PlannerSystem::Paper];

    pub fn name(self) -> &'static str {
        match self {
            PlannerSystem::Stride => "stride",
            PlannerSystem::Paper => "paper",
        }
    }
}

impl ChooserKind {
    pub const ALL: [ChooserKind; 3] = [ChooserKind::Policy, ChooserKind::Greedy, ChooserKind::Random];

    pub fn name(self) -> &'static str {
        match self {
            ChooserKind::Policy => "policy",
            ChooserKind::Greedy => "greedy",
            ChooserKind::Random => "random",
        }
    }
}

/// One of `names` as a string; an unknown one is named with the list:
/// `scene.planner.chooser: "best" must be one of policy, greedy, random`.
fn one_of<T: Copy>(value: &Value, at: &JsonPath, all: &[T], name: fn(T) -> &'static str) -> crate::Result<T> {
    let Value::String(text) = value else {
        return Err(expected(value, at, "a string"));
    };
    all.iter().copied().find(|v| name(*v) == text).ok_or_else(|| {
        let list = all.iter().map(|v| name(*v)).collect::<Vec<_>>().join(", ");
        // At most 40 characters of what was given: a long string cannot make a long message.
        let shown: String = text.chars().take(40).collect();
        at.error(format_args!("{shown:?} must be one of {list}"))
    })
}

impl FromJson for PlannerSystem {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        one_of(value, at, &PlannerSystem::ALL, PlannerSystem::name)
    }
}

impl FromJson for ChooserKind {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        one_of(value, at, &ChooserKind::ALL, ChooserKind::name)
    }
}

impl ToJson for PlannerSystem {
    fn write_json(&self, w: &mut JsonWriter) {
        w.str(self.name());
    }
}

impl ToJson for ChooserKind {
    fn write_json(&self, w: &mut JsonWriter) {
        w.str(self.name());
    }
}
