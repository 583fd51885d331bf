//! The paper's experiments (§4, Fig. 2, Table 1): many seeded random layouts of each density,
//! every configuration ([`Configuration`]: the paper's two systems, Stride's full walk and its
//! ablations) walked through the same layouts, aggregated into honest figures: success with its
//! Wilson interval, time and motion quality over the same successful layouts for every row, and
//! who decided the intervals played.

use std::sync::Arc;

use glam::DVec2;
use serde::Serialize;

use super::agent::Reason;
use super::character::Character;
use super::decision::Chooser;
use super::world::{SimSettings, World};
use crate::geometry::visibility::shortest_path_length;
use crate::planner::fuzzy_planner::FuzzyPlanner;
use crate::planner::pure_rl::planner::PureRlPlanner;
use crate::scene::document::Scene;
use crate::scene::generator::{generate, Density};
use crate::scene::outcome::Outcome;
use crate::scene::planner_choice::{ChooserKind, PlannerChoice, PlannerSystem};

/// The first seed of the development range: `stride experiment --seed 1` walks layouts
/// `1_000_001…` (the layouts every walk setting of `SimSettings::default()` was chosen on,
/// docs/walk.md). Tune here.
pub const DEVELOPMENT_SEED: u64 = 1;
/// The first seed of the report range: `--seed 500000` walks layouts `1_500_000…`, which no
/// setting was chosen on. The published figures (docs/experiments/) come from here only.
pub const REPORT_SEED: u64 = 500_000;
/// The layouts of `--seed S` are seeds `S + LAYOUT_SEED_OFFSET, …` (pure RL trains on seeds
/// from `S` up, well below).
pub const LAYOUT_SEED_OFFSET: u64 = 1_000_000;

/// One walk through one layout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    pub seed: u64,
    pub outcome: Outcome,
    pub time_s: f64,
    pub path_length_m: f64,
    /// Walked over shortest collision-free path; `None` unless the goal was reached.
    pub path_length_ratio: Option<f64>,
    pub collisions: u32,
    pub foot_skate_mm_per_frame: f64,
    pub transition_cost: f64,
    /// How many decisions each [`Reason`] settled, by [`Reason::index`].
    pub decisions: [u32; Reason::COUNT],
    pub trajectory: Vec<[f64; 4]>,
}

impl RunResult {
    /// Reached the goal without any collision.
    pub fn succeeded(&self) -> bool {
        self.outcome == Outcome::Reached && self.collisions == 0
    }
}

/// The configurations of `stride experiment`: the paper's two systems, Stride's full walk, and
/// what each part of the walk adds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Configuration {
    /// The paper's fuzzy + RL system as the paper describes it: the goal angle to the goal
    /// itself, no look-ahead (so no safety, progress or arrival choice), no field.
    PaperFuzzyRl,
    /// The paper's pure-RL planner.
    PureRl,
    /// Stride's full walk (the defaults).
    FuzzyRl,
    /// Pure RL given the full walk's help (the field's waypoint as its goal, the same
    /// dead-end, safety, progress and arrival choices).
    PureRlAssisted,
    /// The full walk with the policy replaced by the greedy task choice.
    FuzzyGreedy,
    /// The full walk with the policy replaced by a random neighbour.
    FuzzyRandom,
    /// The full walk aiming at the goal itself (no navigation field, so no progress choice:
    /// it reads the field).
    NoField,
    /// The full walk without the look-ahead's safety override (arrival and progress choices
    /// kept).
    NoLookahead,
    /// The full walk without the progress choice.
    NoProgress,
}

impl Configuration {
    pub const ALL: [Configuration; 9] = [
        Configuration::PaperFuzzyRl,
        Configuration::PureRl,
        Configuration::FuzzyRl,
        Configuration::PureRlAssisted,
        Configuration::FuzzyGreedy,
        Configuration::FuzzyRandom,
        Configuration::NoField,
        Configuration::NoLookahead,
        Configuration::NoProgress,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Configuration::PaperFuzzyRl => "paper-fuzzy-rl",
            Configuration::PureRl => "pure-rl",
            Configuration::FuzzyRl => "fuzzy-rl",
            Configuration::PureRlAssisted => "pure-rl-assisted",
            Configuration::FuzzyGreedy => "fuzzy-greedy",
            Configuration::FuzzyRandom => "fuzzy-random",
            Configuration::NoField => "no-field",
            Configuration::NoLookahead => "no-lookahead",
            Configuration::NoProgress => "no-progress",
        }
    }

    pub fn from_name(name: &str) -> crate::Result<Configuration> {
        match Configuration::ALL.iter().find(|c| c.name() == name) {
            Some(c) => Ok(*c),
            None => crate::bail!(
                "unknown configuration {name:?} ({})",
                Configuration::ALL.map(Configuration::name).join(", ")
            ),
        }
    }

    /// The paper's own systems (the rest are Stride's).
    pub fn is_paper(self) -> bool {
        matches!(self, Configuration::PaperFuzzyRl | Configuration::PureRl)
    }

    /// What the row is, in words.
    pub fn description(self) -> &'static str {
        match self {
            Configuration::PaperFuzzyRl => "the paper's fuzzy + RL as described: goal angle to the goal, no look-ahead, no progress or arrival choice, no field",
            Configuration::PureRl => "the paper's pure-RL planner",
            Configuration::FuzzyRl => "Stride's full walk: fuzzy planner + policy, field waypoint, look-ahead, progress and arrival choices",
            Configuration::PureRlAssisted => "pure RL given the full walk's help: field waypoint as its goal, the same safety, progress and arrival choices",
            Configuration::FuzzyGreedy => "the full walk, the policy replaced by the greedy task choice",
            Configuration::FuzzyRandom => "the full walk, the policy replaced by a random neighbour",
            Configuration::NoField => "the full walk aiming at the goal itself (no field, so no progress choice either)",
            Configuration::NoLookahead => "the full walk without the look-ahead's safety override",
            Configuration::NoProgress => "the full walk without the progress choice",
        }
    }

    /// The planner choice this row is (the page's planner panel offers the same, through the
    /// same mapping, `sim::planner_choice`); `None` for the pure-RL rows.
    pub fn choice(self) -> Option<PlannerChoice> {
        let stride = PlannerChoice::default();
        Some(match self {
            Configuration::PaperFuzzyRl => PlannerChoice::system(PlannerSystem::Paper),
            Configuration::PureRl | Configuration::PureRlAssisted => return None,
            Configuration::FuzzyRl => stride,
            Configuration::FuzzyGreedy => PlannerChoice {
                chooser: ChooserKind::Greedy,
                ..stride
            },
            Configuration::FuzzyRandom => PlannerChoice {
                chooser: ChooserKind::Random,
                ..stride
            },
            Configuration::NoField => PlannerChoice {
                navigation_field: false,
                ..stride
            },
            Configuration::NoLookahead => PlannerChoice {
                lookahead: false,
                ..stride
            },
            Configuration::NoProgress => PlannerChoice {
                progress_choice: false,
                ..stride
            },
        })
    }

    /// The walk's settings for this configuration, from the full walk's `base` (its
    /// [`Configuration::choice`]'s; the pure-RL rows walk with `base`).
    pub fn settings(self, base: SimSettings) -> SimSettings {
        self.choice().map_or(base, |c| c.settings(base))
    }

    /// Who chooses the intervals; `pure` is the pure-RL planner trained for the density.
    pub fn chooser(self, pure: &Arc<PureRlPlanner>) -> Chooser {
        match (self, self.choice()) {
            (Configuration::PureRl, _) => Chooser::PureRl(Arc::clone(pure)),
            (_, Some(choice)) => choice.chooser(),
            _ => Chooser::PureRlAssisted(Arc::clone(pure)),
        }
    }

    /// Whether the pure-RL planner chooses.
    pub fn is_pure_rl(self) -> bool {
        matches!(self, Configuration::PureRl | Configuration::PureRlAssisted)
    }
}

/// Walks the fuzzy + RL character through one scene.
pub fn run_fuzzy_rl(
    scene: &Scene,
    character: &Arc<Character>,
    planner: &FuzzyPlanner,
    settings: SimSettings,
) -> crate::Result<RunResult> {
    run_with(scene, character, planner, Chooser::FuzzyPolicy, settings)
}

/// Walks the character through one scene with the pure-RL baseline choosing the intervals.
pub fn run_pure_rl(
    scene: &Scene,
    character: &Arc<Character>,
    pure: &Arc<PureRlPlanner>,
    settings: SimSettings,
) -> crate::Result<RunResult> {
    run_with(
        scene,
        character,
        &FuzzyPlanner::default(),
        Chooser::PureRl(Arc::clone(pure)),
        settings,
    )
}

/// Walks the character through one scene with `chooser` choosing the intervals.
pub fn run_with(
    scene: &Scene,
    character: &Arc<Character>,
    planner: &FuzzyPlanner,
    chooser: Chooser,
    settings: SimSettings,
) -> crate::Result<RunResult> {
    let mut world = World::new(scene.clone(), Arc::clone(character), planner, settings)?;
    world.use_chooser(chooser);
    while !world.finished() {
        world.step();
    }
    let agent = &world.agents()[0];
    let outcome = agent.outcome().unwrap_or(Outcome::Timeout);
    let m = &agent.metrics;
    let shortest = shortest_path_length(
        DVec2::from(scene.agent.position),
        DVec2::from(scene.goal),
        world.obstacles(),
        settings.agent_radius_m,
    );
    let path_length_ratio = match (outcome, shortest) {
        (Outcome::Reached, Some(s)) if s > 1e-9 => Some(m.path_length_m / s),
        _ => None,
    };
    Ok(RunResult {
        seed: scene.seed,
        outcome,
        time_s: agent.trajectory.last().map_or(world.time(), |p| p[0]),
        path_length_m: m.path_length_m,
        path_length_ratio,
        collisions: m.collisions,
        foot_skate_mm_per_frame: m.foot_skate_mm_per_frame(),
        transition_cost: m.mean_transition_cost(),
        decisions: agent.reasons,
        trajectory: agent.trajectory.clone(),
    })
}

/// The layouts of one density: seeds `seed, seed + 1, …`.
pub fn layouts(density: Density, runs: usize, seed: u64) -> Vec<Scene> {
    (0..runs as u64)
        .map(|k| generate(density, seed.wrapping_add(k)))
        .collect()
}

/// The Wilson score interval (95%) of `successes` out of `n`: `[low, high]`.
pub fn wilson_ci95(successes: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let z = 1.959_963_984_540_054_f64;
    let n = n as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denominator;
    // Exact at the ends (the formula leaves a rounding error of 1e-18 there).
    let low = if successes == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let high = if successes as f64 == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    [low, high]
}

/// Means over a set of runs (the successful runs of some layouts): time, path-length ratio,
/// foot-skate and transition cost; `None` over no run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Means {
    pub layouts: usize,
    pub mean_time_s: Option<f64>,
    pub path_length_ratio: Option<f64>,
    pub foot_skate_mm_per_frame: Option<f64>,
    pub transition_cost: Option<f64>,
}

impl Means {
    pub fn over<'a>(runs: impl Iterator<Item = &'a RunResult>) -> Means {
        let runs: Vec<&RunResult> = runs.collect();
        let mean = |v: Vec<f64>| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
        Means {
            layouts: runs.len(),
            mean_time_s: mean(runs.iter().map(|r| r.time_s).collect()),
            path_length_ratio: mean(runs.iter().filter_map(|r| r.path_length_ratio).collect()),
            foot_skate_mm_per_frame: mean(runs.iter().map(|r| r.foot_skate_mm_per_frame).collect()),
            transition_cost: mean(runs.iter().map(|r| r.transition_cost).collect()),
        }
    }

    /// Over the successful runs of `results` at the layouts `at` (indices).
    pub fn at(results: &[RunResult], at: &[usize]) -> Means {
        Means::over(at.iter().map(|&k| &results[k]).filter(|r| r.succeeded()))
    }
}

/// Aggregates over the runs of one configuration in one density.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub runs: usize,
    /// Reached the goal without any collision, fraction of runs.
    pub success_rate: f64,
    /// Wilson 95% interval of `success_rate`.
    pub success_ci95: [f64; 2],
    /// Runs that ended in a collision.
    pub collisions: usize,
    pub stuck: usize,
    pub timeouts: usize,
    /// Over the compared layouts (those every compared configuration succeeded on, see
    /// [`common_successes`]) that this one succeeded on too: all of them for a compared one.
    pub common: Means,
    /// Over this configuration's own successful runs.
    pub own: Means,
    /// The fraction of all decisions each [`Reason`] settled, by [`Reason::index`].
    pub decisions: [f64; Reason::COUNT],
}

/// The layouts (indices) every one of `results` (one run list per configuration, over the same
/// layouts) succeeded on.
pub fn common_successes(results: &[&[RunResult]]) -> Vec<usize> {
    let n = results.iter().map(|r| r.len()).min().unwrap_or(0);
    (0..n)
        .filter(|&k| results.iter().all(|r| r[k].succeeded()))
        .collect()
}

/// `results`' summary, its time and motion-quality means over the layouts `common`.
pub fn summarize(results: &[RunResult], common: &[usize]) -> Summary {
    let n = results.len();
    let count = |o: Outcome| results.iter().filter(|r| r.outcome == o).count();
    let ok = results.iter().filter(|r| r.succeeded()).count();
    let mut decisions = [0u64; Reason::COUNT];
    for r in results {
        for (total, d) in decisions.iter_mut().zip(r.decisions) {
            *total += u64::from(d);
        }
    }
    let all: u64 = decisions.iter().sum();
    Summary {
        runs: n,
        success_rate: if n == 0 { 0.0 } else { ok as f64 / n as f64 },
        success_ci95: wilson_ci95(ok, n),
        collisions: count(Outcome::Collision),
        stuck: count(Outcome::Stuck),
        timeouts: count(Outcome::Timeout),
        common: Means::at(results, common),
        own: Means::over(results.iter().filter(|r| r.succeeded())),
        decisions: decisions.map(|d| if all == 0 { 0.0 } else { d as f64 / all as f64 }),
    }
}

/// Trajectories of up to three configurations over one layout as an SVG picture (like the
/// paper's Fig. 2): obstacles grey, the runs blue, orange and purple in turn, start and goal
/// marked.
pub fn trajectory_svg(scene: &Scene, runs: &[(&str, &RunResult)]) -> String {
    use std::fmt::Write as _;
    let (mut lo, mut hi) = (
        DVec2::from(scene.agent.position).min(DVec2::from(scene.goal)),
        DVec2::from(scene.agent.position).max(DVec2::from(scene.goal)),
    );
    let shapes: Vec<_> = scene.obstacles.iter().filter_map(|o| o.shape().ok()).collect();
    for s in &shapes {
        let (a, b) = s.aabb();
        lo = lo.min(a);
        hi = hi.max(b);
    }
    for (_, r) in runs {
        for p in &r.trajectory {
            lo = lo.min(DVec2::new(p[1], p[2]));
            hi = hi.max(DVec2::new(p[1], p[2]));
        }
    }
    let (lo, hi) = (lo - DVec2::splat(1.0), hi + DVec2::splat(1.0));
    let scale = 600.0 / (hi - lo).max_element().max(1e-6);
    let size = (hi - lo) * scale;
    // Ground y points up: the picture's y is flipped.
    let xy = |p: DVec2| ((p.x - lo.x) * scale, (hi.y - p.y) * scale);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="0 0 {:.0} {:.0}"><rect width="100%" height="100%" fill="white"/>"#,
        size.x, size.y, size.x, size.y
    );
    for s in &shapes {
        let points: Vec<String> = crate::geometry::visibility::inflated_outline(s, 0.0)
            .iter()
            .map(|p| {
                let (x, y) = xy(*p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            out,
            r##"<polygon points="{}" fill="#9aa0a6"/>"##,
            points.join(" ")
        );
    }
    for ((name, r), colour) in runs.iter().zip(["#1f77b4", "#ff7f0e", "#9467bd"]) {
        let points: Vec<String> = r
            .trajectory
            .iter()
            .map(|p| {
                let (x, y) = xy(DVec2::new(p[1], p[2]));
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            out,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"><title>{name}: {}</title></polyline>"#,
            points.join(" "),
            r.outcome.as_str()
        );
    }
    for (p, colour) in [
        (DVec2::from(scene.agent.position), "#333"),
        (DVec2::from(scene.goal), "#2ca02c"),
    ] {
        let (x, y) = xy(p);
        let _ = writeln!(out, r#"<circle cx="{x:.1}" cy="{y:.1}" r="5" fill="{colour}"/>"#);
    }
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wilson_interval_holds_the_rate_and_stays_inside_0_1() {
        // Wilson (1927) at 95%: 99 of 100 gives [0.9455, 0.9982]; 0 of 100 gives [0, 0.0370].
        let [lo, hi] = wilson_ci95(99, 100);
        assert!(
            (lo - 0.9455).abs() < 1e-4 && (hi - 0.9982).abs() < 1e-4,
            "{lo} {hi}"
        );
        let [lo, hi] = wilson_ci95(0, 100);
        assert!(lo == 0.0 && (hi - 0.0370).abs() < 1e-4, "{lo} {hi}");
        assert_eq!(wilson_ci95(0, 0), [0.0, 1.0]);
    }

    use super::super::settings::Guidance;

    #[test]
    fn configurations_are_named_and_the_paper_rows_are_the_papers() {
        for c in Configuration::ALL {
            assert_eq!(Configuration::from_name(c.name()).unwrap(), c);
        }
        assert!(Configuration::from_name("fuzzy").is_err());
        let paper = Configuration::PaperFuzzyRl.settings(SimSettings::default());
        assert_eq!(
            (
                paper.guidance,
                paper.lookahead_depth,
                paper.obstacle_distance_scale,
                paper.planning_margin_m
            ),
            (Guidance::Direct, 0, 1.0, 0.5)
        );
        assert_eq!(
            Configuration::FuzzyRl.settings(SimSettings::default()),
            SimSettings::default()
        );
    }
}
