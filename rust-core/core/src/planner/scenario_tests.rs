//! The planner driving a point agent: hand-made hard cases (dead ahead, between two
//! obstacles, a U-shaped trap) and seeded random scenes of each density.

use glam::DVec2;

use super::*;
use crate::geometry::perception::Viewer;
use crate::geometry::{perceive, PerceptionSettings, Shape};
use crate::scene::document::{AgentStart, Obstacle, Scene, SCENE_VERSION};
use crate::scene::generator::Density;
use stride_test::stride_test;

fn scene(start: [f64; 2], heading_deg: f64, goal: [f64; 2], obstacles: Vec<Obstacle>) -> Scene {
    Scene {
        version: SCENE_VERSION,
        seed: 0,
        agent: AgentStart {
            position: start,
            heading_deg,
        },
        goal,
        obstacles,
        agents: Vec::new(),
        planner: None,
    }
}

fn cylinder(x: f64, y: f64, radius: f64) -> Obstacle {
    Obstacle::Cylinder {
        center: [x, y],
        radius,
    }
}

fn wall(x: f64, y: f64, w: f64, h: f64) -> Obstacle {
    Obstacle::Box {
        center: [x, y],
        size: [w, h],
        rotation_deg: 0.0,
    }
}

/// A U open towards -x, centred at (0, 0): the goal lies behind its closed end.
fn u_trap() -> Vec<Obstacle> {
    vec![
        wall(1.5, 0.0, 0.4, 5.0),
        wall(-0.5, 2.3, 4.0, 0.4),
        wall(-0.5, -2.3, 4.0, 0.4),
    ]
}

fn run(scene: &Scene, planner: &mut FuzzyPlanner) -> TrialResult {
    run_trial(scene, planner, &TrialSettings::default(), 0).unwrap()
}

#[stride_test]
fn layers_mask_and_speed_respond_to_distance() {
    let mut planner = FuzzyPlanner::default();
    let settings = PerceptionSettings::default();
    let look = |shapes: &[Shape], goal: DVec2| {
        perceive(
            &Viewer {
                position: DVec2::ZERO,
                heading_deg: 0.0,
                goal,
                skip: None,
            },
            shapes,
            None,
            &settings,
        )
    };
    // Free field, goal to the left: goal seeking alone, turning left, fast.
    let free = planner.plan(&look(&[], DVec2::new(5.0, 5.0)));
    assert_eq!(planner.mask(), 0.0);
    assert!(free.turn_deg > 10.0 && free.speed_mps > 3.0, "{free:?}");
    // An obstacle near in front-right: avoidance masks completely, turning left, slowly.
    let near = [Shape::circle(DVec2::new(1.0, -0.3), 0.3)];
    let dodge = planner.plan(&look(&near, DVec2::new(5.0, -1.0)));
    let trace = *planner.trace();
    assert!(trace.mask > 0.95, "{trace:?}");
    assert!(trace.goal_turn_deg < 0.0 && dodge.turn_deg > 30.0, "{trace:?}");
    assert!(dodge.speed_mps < 1.2, "{dodge:?}");
    // Medium distance: partial mask.
    let medium = [Shape::circle(DVec2::new(2.0, -0.6), 0.3)];
    planner.reset();
    planner.plan(&look(&medium, DVec2::new(5.0, 0.0)));
    let m = planner.mask();
    assert!(m > 0.2 && m < 0.9, "{m}");
}

#[cfg(not(target_family = "wasm"))]
#[test]
fn the_shipped_engine_file_loads() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../public/engines/layered_nav.fll");
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text, DEFAULT_ENGINE_FLL);
    FuzzyPlanner::new(&text).unwrap();
    // The reference single-output form (turn, speed) is accepted too, when present.
    if let Some(shared) = crate::test_support::shared_dir() {
        let reference = std::fs::read_to_string(shared.join("fuzzy-reference/layered_nav.fll")).unwrap();
        let mut planner = FuzzyPlanner::new(&reference).unwrap();
        let cmd = planner.plan(&crate::geometry::Perception {
            goal_angle_deg: 90.0,
            goal_distance: 5.0,
            ..Default::default()
        });
        assert!(cmd.turn_deg > 30.0, "{cmd:?}");
        assert!(planner.mask().is_nan());
    }
    let err = FuzzyPlanner::new("Engine: e\nInputVariable: goal_angle\n  range: -180 180\n").unwrap_err();
    assert!(err.to_string().contains("planner engine"), "{err}");
}

#[stride_test]
fn obstacle_dead_ahead() {
    // A cylinder exactly on the straight line, the agent facing it: the avoidance turns cancel
    // unless the tie is broken.
    let s = scene([-5.0, 0.0], 0.0, [5.0, 0.0], vec![cylinder(0.0, 0.0, 1.0)]);
    let mut planner = FuzzyPlanner::default();
    let r = run(&s, &mut planner);
    assert_eq!(r.outcome, Outcome::Reached, "{r:?}");
    assert!(r.min_clearance_m > 0.0);
    assert!(r.path_length_ratio() < 1.3, "{}", r.path_length_ratio());
    // A box face-on, too.
    let s = scene([-5.0, 0.0], 0.0, [5.0, 0.0], vec![wall(0.0, 0.0, 0.6, 2.0)]);
    let r = run(&s, &mut planner);
    assert_eq!(r.outcome, Outcome::Reached, "{r:?}");
}

#[stride_test]
fn between_two_obstacles() {
    let mut planner = FuzzyPlanner::default();
    // A 1.4 m gap (0.8 m to spare for a 0.6 m agent) straddling the straight line.
    for gap in [1.4, 2.0] {
        let half = gap / 2.0 + 0.8;
        let s = scene(
            [-6.0, 0.0],
            0.0,
            [6.0, 0.0],
            vec![cylinder(0.0, half, 0.8), cylinder(0.0, -half, 0.8)],
        );
        let r = run(&s, &mut planner);
        assert_eq!(r.outcome, Outcome::Reached, "gap {gap}: {r:?}");
        // Through the gap, not round the outside: no longer than 10% over the straight line.
        assert!(
            r.path_length_m < 12.0 * 1.1,
            "gap {gap}: walked {}",
            r.path_length_m
        );
    }
}

#[stride_test]
fn u_shaped_trap_needs_the_escape() {
    let s = scene([-4.0, 0.0], 0.0, [5.0, 0.0], u_trap());
    let mut plain = FuzzyPlanner::default();
    plain.config.disable_escape = true;
    let r = run(&s, &mut plain);
    assert_ne!(
        r.outcome,
        Outcome::Reached,
        "the plain layers escaped the U: {r:?}"
    );
    let mut planner = FuzzyPlanner::default();
    let r = run(&s, &mut planner);
    assert_eq!(r.outcome, Outcome::Reached, "{r:?}");
    assert!(r.wall_following_s > 0.0);
    assert!(r.min_clearance_m > 0.0);
}

#[stride_test]
fn random_scenes_of_each_density() {
    // A few per density here (fast in debug); `many_random_scenes` runs hundreds.
    let mut planner = FuzzyPlanner::default();
    for density in Density::ALL {
        let summary = evaluate_density(density, 4, 1000, &mut planner, &TrialSettings::default()).unwrap();
        assert!(summary.reached >= 3, "{}: {summary:?}", density.name());
    }
}

#[cfg(not(target_family = "wasm"))]
#[test]
#[ignore = "hundreds of scenes: run with --release -- --ignored"]
fn many_random_scenes() {
    let runs: usize = std::env::var("STRIDE_PLANNER_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let mut planner = FuzzyPlanner::default();
    for density in Density::ALL {
        let s = evaluate_density(density, runs, 0, &mut planner, &TrialSettings::default()).unwrap();
        println!("{}: {s}  failures {:?}", density.name(), s.failures);
        assert!(s.success_rate() >= 0.95, "{}: {s:?}", density.name());
    }
}

/// U-shaped traps of several widths and depths, approached at several headings, with and
/// without the escape; prints the counts (`--nocapture`). The plain layers never get out; with
/// wall following the 4.6 m and 6 m wide traps are escaped. The 3 m one (2.6 m inside) is a
/// known weakness: the agent touches the pocket's corner before the escape starts.
#[stride_test]
fn u_traps_of_several_shapes() {
    let mut cases = 0;
    let (mut plain_ok, mut escape_ok, mut wide_ok) = (0, 0, 0);
    for (width, depth) in [(3.0, 3.0), (4.6, 4.0), (6.0, 5.0)] {
        for heading in [-30.0, 0.0, 30.0] {
            let t = 0.4;
            let obstacles = vec![
                wall(depth / 2.0, 0.0, t, width + t),
                wall(0.0, width / 2.0, depth, t),
                wall(0.0, -width / 2.0, depth, t),
            ];
            let s = scene(
                [-depth / 2.0 - 3.0, 0.3],
                heading,
                [depth / 2.0 + 4.0, 0.0],
                obstacles,
            );
            let mut plain = FuzzyPlanner::default();
            plain.config.disable_escape = true;
            let mut planner = FuzzyPlanner::default();
            let (a, b) = (run(&s, &mut plain), run(&s, &mut planner));
            cases += 1;
            plain_ok += usize::from(a.outcome == Outcome::Reached);
            escape_ok += usize::from(b.outcome == Outcome::Reached);
            wide_ok += usize::from(b.outcome == Outcome::Reached && width > 4.0);
            println!(
                "U {width} x {depth} m, heading {heading}: plain {} / escape {} in {:.1} s (wall following {:.1} s, ratio {:.2})",
                a.outcome.as_str(),
                b.outcome.as_str(),
                b.time_s,
                b.wall_following_s,
                b.path_length_ratio()
            );
        }
    }
    println!("U traps: plain layers {plain_ok}/{cases}, with wall following {escape_ok}/{cases}");
    assert_eq!(
        plain_ok, 0,
        "the plain layers escaped a U: the test no longer shows the need"
    );
    assert_eq!(
        wide_ok, 6,
        "wall following must escape the 4.6 m and 6 m wide traps"
    );
}

/// The dead-ahead and two-obstacle cases with and without the tie break, printed.
#[stride_test]
fn dead_ahead_with_and_without_the_tie_break() {
    let mut reached = [0, 0];
    let mut cases = 0;
    for offset in [0.0, 0.02, -0.05, 0.1] {
        for obstacle in [
            cylinder(0.0, offset, 1.0),
            wall(0.0, offset, 0.6, 2.5),
            cylinder(0.0, offset, 0.3),
        ] {
            let s = scene([-5.0, 0.0], 0.0, [5.0, 0.0], vec![obstacle]);
            cases += 1;
            for (k, disable) in [true, false].into_iter().enumerate() {
                let mut planner = FuzzyPlanner::default();
                planner.config.disable_tie_break = disable;
                let r = run(&s, &mut planner);
                reached[k] += usize::from(r.outcome == Outcome::Reached);
                if r.outcome != Outcome::Reached {
                    println!("offset {offset}, tie break {}: {}", !disable, r.outcome.as_str());
                }
            }
        }
    }
    println!(
        "dead ahead: without tie break {}/{cases}, with {}/{cases}",
        reached[0], reached[1]
    );
    assert_eq!(reached[1], cases);
}
