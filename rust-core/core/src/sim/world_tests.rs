//! Tests of the world: walks, collisions, the look-ahead, guidance, crowds, edits and the
//! pure-RL baseline.

use std::sync::Arc;

use glam::{DVec2, Quat, Vec3};
use stride_test::stride_test;

use super::world::*;
use crate::geometry::angles::wrap_pi;
use crate::planner::FuzzyPlanner;
use crate::scene::document::{Obstacle, Scene};
use crate::scene::outcome::Outcome;
use crate::sim::character::Character;
use crate::sim::lookahead::GroundPose;
use crate::sim::point_agent_world::PointAgentWorld;
use crate::test_support::default_character;

/// A world of `scene` (JSON) with the default planner and settings, not yet stepped.
fn world_of(scene: &str, character: &Arc<Character>) -> World {
    World::new(
        Scene::from_json(scene).unwrap(),
        Arc::clone(character),
        &FuzzyPlanner::default(),
        SimSettings::default(),
    )
    .unwrap()
}

fn walk(scene: &str, character: &Arc<Character>) -> World {
    let mut world = world_of(scene, character);
    while !world.finished() {
        world.step();
    }
    world
}

#[stride_test]
fn walks_to_a_goal_in_the_open_and_the_same_scene_gives_the_same_walk() {
    let character = default_character();
    let scene = r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[10,2]}"#;
    let a = walk(scene, &character);
    let agent = &a.agents()[0];
    assert_eq!(
        agent.outcome(),
        Some(Outcome::Reached),
        "ended at {:?}",
        agent.position
    );
    assert!(agent.metrics.transitions > 5);
    assert!(agent.metrics.foot_skate_mm_per_frame().is_finite());
    let b = walk(scene, &character);
    assert_eq!(
        agent.trajectory,
        b.agents()[0].trajectory,
        "same scene, same walk, bit for bit"
    );
}

#[stride_test]
fn a_wall_across_the_way_is_a_collision_or_a_detour_never_a_pass_through() {
    let character = default_character();
    let scene = r#"{"version":1,"agent":{"position":[0,0]},"goal":[8,0],
        "obstacles":[{"shape":"box","center":[4,0],"size":[0.4,12]}]}"#;
    let world = walk(scene, &character);
    let agent = &world.agents()[0];
    // The wall is 12 m long: either the walk ends against it or goes round it.
    let crossed_inside = agent
        .trajectory
        .iter()
        .any(|p| (p[1] - 4.0).abs() < 0.2 && p[2].abs() < 6.0);
    assert!(
        !crossed_inside || agent.outcome() == Some(Outcome::Collision),
        "{:?}",
        agent.outcome()
    );
    assert!(agent.metrics.min_clearance_m < 2.0);
}

/// How agent 0 of `scene` ends with `settings` (no trajectory, no feet: only the outcome).
fn outcome_of(scene: &Scene, character: &Arc<Character>, settings: SimSettings) -> Option<Outcome> {
    let settings = SimSettings {
        trajectory_every: 0,
        measure_feet: false,
        ..settings
    };
    let mut world = World::new(
        scene.clone(),
        Arc::clone(character),
        &FuzzyPlanner::default(),
        settings,
    )
    .unwrap();
    while !world.finished() {
        world.step();
    }
    world.agents()[0].outcome()
}

#[stride_test]
fn the_look_ahead_turns_a_collision_into_a_walk_to_the_goal() {
    // Sparse layout 3: without looking ahead the character walks into an obstacle; with it,
    // the same planner and policy reach the goal.
    let character = default_character();
    let scene = crate::scene::generator::generate(crate::scene::generator::Density::Sparse, 3);
    let run = |lookahead_depth: u32| {
        let settings = SimSettings {
            lookahead_depth,
            ..SimSettings::default()
        };
        outcome_of(&scene, &character, settings)
    };
    assert_eq!(run(0), Some(Outcome::Collision));
    assert_eq!(run(3), Some(Outcome::Reached));
}

#[stride_test]
fn the_navigation_field_leads_out_of_the_pocket_the_direct_goal_angle_gets_stuck_in() {
    // Cluttered layout 13: aiming at the goal itself, avoidance pushes the character north
    // into a pocket and it is stuck; aiming down the field it reaches the goal.
    let character = default_character();
    let scene = crate::scene::generator::generate(crate::scene::generator::Density::Cluttered, 13);
    let run = |guidance: Guidance, obstacle_distance_scale: f64| {
        let settings = SimSettings {
            guidance,
            obstacle_distance_scale,
            ..SimSettings::default()
        };
        outcome_of(&scene, &character, settings)
    };
    assert_eq!(run(Guidance::Direct, 3.0), Some(Outcome::Stuck));
    assert_eq!(run(Guidance::Field, 2.0), Some(Outcome::Reached));
}

#[stride_test]
fn the_report_says_where_the_planner_aims() {
    // A wall between start and goal: the field aims round its end, within 8 m; aiming
    // directly, at the goal.
    let character = default_character();
    let scene = Scene::from_json(
        r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[10,0],
            "obstacles":[{"shape":"box","center":[4,0],"size":[0.4,6],"rotation_deg":0}]}"#,
    )
    .unwrap();
    let aim_after_first_decision = |guidance: Guidance| {
        let settings = SimSettings {
            guidance,
            ..SimSettings::default()
        };
        let mut world = World::new(
            scene.clone(),
            Arc::clone(&character),
            &FuzzyPlanner::default(),
            settings,
        )
        .unwrap();
        while world.agents()[0].metrics.transitions == 0 {
            world.step();
        }
        let report: serde_json::Value = serde_json::from_str(&world.report(0).unwrap()).unwrap();
        let aim = &report["planner"]["aim"];
        DVec2::new(aim[0].as_f64().unwrap(), aim[1].as_f64().unwrap())
    };
    let direct = aim_after_first_decision(Guidance::Direct);
    assert_eq!(direct, DVec2::new(10.0, 0.0));
    let field = aim_after_first_decision(Guidance::Field);
    assert!(field.y.abs() > 3.0 && field.length() <= 8.5, "aim {field}");
}

#[stride_test]
fn after_an_obstacle_moves_a_crowd_rebuilds_its_fields_one_agent_at_a_time() {
    let character = default_character();
    let agents: Vec<String> = (0..5)
        .map(|k| format!(r#"{{"position":[{},6],"goal":[{},-6]}}"#, 2 * k, 2 * k))
        .collect();
    let scene = format!(
        r#"{{"version":1,"agent":{{"position":[0,0]}},"goal":[10,0],"obstacles":[{{"shape":"box","center":[5,0],"size":[1,1]}}],"agents":[{}]}}"#,
        agents.join(",")
    );
    let scene = Scene::from_json(&scene).unwrap();
    let mut world = World::new(scene, character, &FuzzyPlanner::default(), SimSettings::default()).unwrap();
    for _ in 0..90 {
        world.step();
    }
    assert!(
        world.agents().iter().all(|a| a.field.is_some()),
        "every agent has its field"
    );
    let moved = vec![crate::scene::document::Obstacle::Box {
        center: [5.0, 1.0],
        size: [1.0, 1.0],
        rotation_deg: 0.0,
    }];
    world.set_obstacles(moved).unwrap();
    let stale = |w: &World| w.agents().iter().filter(|a| a.fields_stale).count();
    assert_eq!(stale(&world), 6);
    // One step rebuilds at most one agent's fields; a second, 1/60 s later, none.
    world.step();
    assert!(stale(&world) >= 5, "{} stale after one step", stale(&world));
    world.step();
    assert!(stale(&world) >= 5, "{} stale after two steps", stale(&world));
    // Every one is rebuilt in time (at most one every 0.05 s, and only at a decision).
    for _ in 0..120 {
        world.step();
    }
    assert_eq!(stale(&world), 0);
    // A stuck agent tries again when the obstacles change.
    world.agents[3].outcome = Some(Outcome::Stuck);
    world.set_obstacles(Vec::new()).unwrap();
    assert_eq!(world.agents()[3].outcome(), None);
}

#[stride_test]
fn a_crowd_gets_coarser_fields_and_a_large_one_fields_of_goal_tiles() {
    let character = default_character();
    let world_of = |extra: usize| {
        let agents: Vec<String> = (0..extra)
            .map(|k| {
                format!(
                    r#"{{"position":[{},{}],"goal":[{},-5]}}"#,
                    k % 40,
                    5 + k / 40,
                    k % 40
                )
            })
            .collect();
        let scene = format!(
            r#"{{"version":1,"agent":{{"position":[0,0]}},"goal":[10,0],"agents":[{}]}}"#,
            agents.join(",")
        );
        let scene = Scene::from_json(&scene).unwrap();
        World::new(
            scene,
            Arc::clone(&character),
            &FuzzyPlanner::default(),
            SimSettings::default(),
        )
        .unwrap()
    };
    let defaults = SimSettings::default();
    let small = world_of(defaults.field_max_agents - 1);
    assert_eq!(small.settings().guidance, Guidance::Field);
    assert_eq!(small.settings().field.cell_m, defaults.field.cell_m);
    let crowd = world_of(defaults.field_max_agents);
    assert_eq!(crowd.agents().len(), defaults.field_max_agents + 1);
    assert_eq!(crowd.settings().guidance, Guidance::Field);
    assert_eq!(crowd.settings().field.cell_m, defaults.crowd_field_cell_m);
    let large = world_of(defaults.crowd_field_max_agents);
    assert_eq!(large.agents().len(), defaults.crowd_field_max_agents + 1);
    assert_eq!(large.settings().guidance, Guidance::Field);
    assert!(large.fields.tiles() && !crowd.fields.tiles() && !small.fields.tiles());
}

#[stride_test]
fn crowd_agents_see_each_other_and_bad_edits_are_refused() {
    let character = default_character();
    let scene = Scene::from_json(
        r#"{"version":1,"agent":{"position":[0,0]},"goal":[10,0],
            "agents":[{"position":[10,0.1],"heading_deg":180,"goal":[0,0]}]}"#,
    )
    .unwrap();
    let mut world = World::new(scene, character, &FuzzyPlanner::default(), SimSettings::default()).unwrap();
    for _ in 0..60 {
        world.step();
    }
    assert_eq!(world.agents().len(), 2);
    assert!(world.agents().iter().all(|a| a.metrics.min_clearance_m < 10.0));
    let err = world
        .set_obstacles(vec![crate::scene::document::Obstacle::Cylinder {
            center: [1.0, 1.0],
            radius: -1.0,
        }])
        .unwrap_err();
    assert!(err.message().contains("obstacles[0].radius"), "{err}");
    let mut hips = Vec3::ZERO;
    let mut rotations = vec![Quat::IDENTITY; world.character().joint_count()];
    assert!(world.pose(0, &mut hips, &mut rotations, &mut []));
    assert!(hips.y > 0.5 && hips.y < 1.3, "hips height {}", hips.y);
    assert!(rotations.iter().all(|q| (q.length() - 1.0).abs() < 1e-3));
}

#[stride_test]
fn the_pure_rl_baseline_drives_the_same_character() {
    use crate::planner::pure_rl::{planner::PureRlPlanner, PureRlConfig};
    use crate::scene::generator::Density;
    let character = default_character();
    let pure = PureRlPlanner::untrained(&character.db, Density::Sparse, &PureRlConfig::default()).unwrap();
    let scene = Scene::from_json(r#"{"version":1,"agent":{"position":[0,0]},"goal":[6,0]}"#).unwrap();
    let mut world = World::new(scene, character, &FuzzyPlanner::default(), SimSettings::default()).unwrap();
    world.use_pure_rl(Arc::new(pure));
    while !world.finished() {
        world.step();
    }
    let agent = &world.agents()[0];
    assert!(agent.metrics.transitions > 2, "{:?}", agent.metrics);
    assert!(agent.outcome().is_some());
    assert!(agent.position.is_finite());
}

#[stride_test]
fn dead_ends_of_the_motion_graph_are_known() {
    let character = default_character();
    let db = &character.db;
    assert!(character.can_return(character.start_interval()));
    // One neighbour per clip links every interval back to the walk in the default database.
    let dead: Vec<usize> = (0..db.intervals.len())
        .filter(|&i| !character.can_return(i))
        .collect();
    assert!(dead.is_empty(), "dead ends {dead:?}");
    // The paper's plain K nearest left the sprints linked only to sprints: make that graph
    // again and the sprints, and only they, are found to be a dead end.
    let mut closed = db.clone();
    let sprints: Vec<usize> = closed
        .intervals
        .iter()
        .filter(|it| closed.clips[it.clip].name.starts_with("sprint"))
        .map(|it| it.id)
        .collect();
    assert!(sprints.len() > 2);
    for &id in &sprints {
        let others: Vec<usize> = sprints.iter().copied().filter(|&s| s != id).collect();
        for (n, target) in closed.intervals[id]
            .neighbors
            .iter_mut()
            .zip(others.iter().cycle())
        {
            n.id = *target;
        }
    }
    let closed = Character::new(closed, character.policy.clone()).expect("character");
    let dead: Vec<usize> = (0..db.intervals.len())
        .filter(|&i| !closed.can_return(i))
        .collect();
    assert_eq!(dead, sprints);
}

// Native only: two long walks through a cluttered layout take more than the browser test
// runner's 30 s per test in a debug WebAssembly build (the golden tests hold the two
// targets to the same walk).
#[cfg(not(target_family = "wasm"))]
#[test]
fn after_a_while_without_progress_the_controller_walks_down_the_field() {
    // Cluttered layout 16: following the command alone, the character ends facing a
    // cylinder it cannot get round and is stuck; choosing by the field once it has made
    // no progress for 3 s, it gets out and reaches the goal.
    let character = default_character();
    let scene = crate::scene::generator::generate(crate::scene::generator::Density::Cluttered, 16);
    let run = |progress_after_s: f64| {
        let settings = SimSettings {
            progress_after_s,
            ..SimSettings::default()
        };
        outcome_of(&scene, &character, settings)
    };
    assert_eq!(run(f64::INFINITY), Some(Outcome::Stuck));
    assert_eq!(run(3.0), Some(Outcome::Reached));
}

#[stride_test]
fn the_look_ahead_predicts_the_walk_through_its_cross_fades() {
    // In the open, every interval the world plays ends where the look-ahead said it
    // would when it was chosen: the prepared paths are the simulation's own cross-faded
    // root motion, not the clips' alone.
    let character = default_character();
    let scene = Scene::from_json(
        r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[-6,9],"obstacles":[]}"#,
    )
    .unwrap();
    let mut world = World::new(
        scene,
        Arc::clone(&character),
        &FuzzyPlanner::default(),
        SimSettings::default(),
    )
    .unwrap();
    let look = character.lookahead();
    let open = |_: DVec2, _: f64| f64::INFINITY;
    let mut predicted: Option<GroundPose> = None;
    let mut checked = 0;
    let mut last = None;
    while !world.finished() && world.time() < 12.0 {
        world.step();
        let a = &world.agents()[0];
        let decision = a.last_decision();
        if decision != last {
            if let Some(p) = predicted {
                let off = (a.position - p.position).length();
                let turn = wrap_pi(a.heading - p.heading).abs();
                assert!(
                    off < 1e-9 && turn < 1e-9,
                    "{off} m, {turn} rad off the prediction"
                );
                checked += 1;
            }
            let d = decision.expect("a decision");
            let from = GroundPose {
                position: a.position,
                heading: a.heading,
            };
            predicted = Some(
                look.walk(d.from, character.continuation(d.chosen), from, 0.0, &open)
                    .1,
            );
            last = decision;
        }
    }
    assert!(checked >= 8, "{checked} intervals checked");
}

/// What an edit means is decided in one place: goals, obstacles or a restart, and a bad scene
/// changes nothing.
#[stride_test]
fn an_edited_scene_says_what_it_changed() {
    let character = default_character();
    let text = r#"{"version":1,"agent":{"position":[0,0]},"goal":[6,0],
        "agents":[{"position":[0,3],"goal":[6,3]}]}"#;
    let scene = Scene::from_json(text).unwrap();
    let mut world = World::new(
        scene.clone(),
        Arc::clone(&character),
        &FuzzyPlanner::default(),
        SimSettings::default(),
    )
    .unwrap();
    for _ in 0..60 {
        world.step();
    }
    let walked = world.agents()[0].position;
    assert_eq!(world.apply_scene(&scene).unwrap(), SceneChange::Unchanged);

    let mut goals = scene.clone();
    goals.agents[0].goal = [5.0, 4.0];
    assert_eq!(world.apply_scene(&goals).unwrap(), SceneChange::Goals);
    assert_eq!(world.agents()[1].goal, DVec2::new(5.0, 4.0));
    assert_eq!(
        world.agents()[0].position,
        walked,
        "agent 0 walks on from where it is"
    );
    assert!(world.time() > 0.9);

    let mut moved = goals.clone();
    moved.obstacles.push(Obstacle::Cylinder {
        center: [4.0, -2.0],
        radius: 0.5,
    });
    assert_eq!(world.apply_scene(&moved).unwrap(), SceneChange::Obstacles);
    assert_eq!(world.obstacles().len(), 1);
    assert_eq!(world.agents()[0].position, walked);

    let mut bad = moved.clone();
    bad.obstacles.push(Obstacle::Cylinder {
        center: [4.0, 2.0],
        radius: -1.0,
    });
    assert!(world.apply_scene(&bad).is_err());
    assert_eq!(world.obstacles().len(), 1, "a refused scene changes nothing");

    let mut start = moved.clone();
    start.agent.position = [1.0, 0.0];
    assert_eq!(world.apply_scene(&start).unwrap(), SceneChange::Restart);
    assert_eq!(world.time(), 0.0);
    assert_eq!(world.agents()[0].position, DVec2::new(1.0, 0.0));
    assert_eq!(world.agents()[1].goal, DVec2::new(5.0, 4.0));

    // The same edits through the point agent.
    let mut point = PointAgentWorld::new(scene.clone());
    point.step(0.5);
    assert_eq!(point.apply_scene(&scene).unwrap(), SceneChange::Unchanged);
    let mut goal = scene.clone();
    goal.goal = [2.0, 2.0];
    assert_eq!(point.apply_scene(&goal).unwrap(), SceneChange::Goals);
    assert_eq!(
        point.apply_scene(&moved).unwrap(),
        SceneChange::Restart,
        "the crowd's goals moved"
    );
    assert_eq!(point.time(), 0.0);
}

/// Every chooser counts each decision under one reason, the report says what was picked and
/// what was played, and the random chooser's draws come from the scene's seed (the same walk
/// every time, another walk for another seed).
#[stride_test]
fn every_decision_has_one_reason_and_the_random_chooser_is_seeded() {
    let character = default_character();
    let scene = r#"{"version":1,"seed":7,"agent":{"position":[0,0],"heading_deg":0},"goal":[9,1],
        "obstacles":[{"shape":"cylinder","center":[4.5,0.5],"radius":0.8}]}"#;
    let run = |chooser: Chooser, scene: &str| {
        let mut world = world_of(scene, &character);
        world.use_chooser(chooser);
        while !world.finished() {
            world.step();
        }
        world
    };
    for chooser in [Chooser::FuzzyPolicy, Chooser::FuzzyGreedy, Chooser::FuzzyRandom] {
        let world = run(chooser.clone(), scene);
        let agent = &world.agents()[0];
        let counted: u32 = agent.reasons.iter().sum();
        assert_eq!(counted, agent.metrics.transitions, "{chooser:?}");
        let d = agent.last_decision().expect("decided");
        assert_eq!(
            d.policy_choice == d.chosen,
            d.reason == Reason::Policy,
            "{chooser:?} {d:?}"
        );
        let report: serde_json::Value = serde_json::from_str(&world.report(0).unwrap()).unwrap();
        assert_eq!(report["decision"]["policy_choice"], d.policy_choice);
        assert_eq!(report["decision"]["reason"], d.reason.name());
        assert_eq!(
            agent.trajectory,
            run(chooser.clone(), scene).agents()[0].trajectory,
            "{chooser:?}: the same walk"
        );
    }
    let other = scene.replace(r#""seed":7"#, r#""seed":8"#);
    assert_ne!(
        run(Chooser::FuzzyRandom, scene).agents()[0].trajectory,
        run(Chooser::FuzzyRandom, &other).agents()[0].trajectory,
        "another seed, other draws"
    );
}

#[stride_test]
fn the_scenes_planner_choice_walks_fuzzy_rl_and_pure_rl_keeps_the_base_settings() {
    use crate::planner::pure_rl::{planner::PureRlPlanner, PureRlConfig};
    use crate::scene::generator::Density;
    use crate::sim::experiment::Configuration;
    let character = default_character();
    let text = r#"{"version":1,"agent":{"position":[0,0]},"goal":[6,0],
        "planner":{"system":"paper","chooser":"greedy"}}"#;
    let scene = Scene::from_json(text).unwrap();
    let base = SimSettings::default();
    let paper = Configuration::PaperFuzzyRl.settings(base);
    let mut world = World::new(
        scene.clone(),
        Arc::clone(&character),
        &FuzzyPlanner::default(),
        base,
    )
    .unwrap();
    assert_eq!(*world.settings(), paper);
    assert!(matches!(world.chooser(), Chooser::FuzzyGreedy));
    for _ in 0..30 {
        world.step();
    }
    // Pure RL walks as `stride experiment`'s pure-rl row does: with the base settings, anew.
    let pure = PureRlPlanner::untrained(&character.db, Density::Sparse, &PureRlConfig::default()).unwrap();
    world.use_pure_rl(Arc::new(pure));
    assert_eq!((*world.settings(), world.time()), (base, 0.0));
    let mut moved = scene.clone();
    moved.agent.position = [0.5, 0.0];
    assert_eq!(world.apply_scene(&moved).unwrap(), SceneChange::Restart);
    assert!(matches!(world.chooser(), Chooser::PureRl(_)));
    assert_eq!(*world.settings(), base);
    world.use_chooser(Chooser::FuzzyPolicy);
    assert_eq!(*world.settings(), paper);
    // Another choice on a fuzzy + RL walk: the walk starts again with its settings and chooser.
    let mut stride = moved.clone();
    stride.planner = None;
    assert_eq!(world.apply_scene(&stride).unwrap(), SceneChange::Restart);
    assert_eq!(*world.settings(), base);
    assert!(matches!(world.chooser(), Chooser::FuzzyPolicy));
}

/// The shipped engine with the speed layer's `run` term moved down to walking speeds: the same
/// variables, another walk.
fn slower_engine() -> FuzzyPlanner {
    let edited = crate::planner::DEFAULT_ENGINE_FLL.replace(
        "term: run    Triangle  2.500 3.200 3.900",
        "term: run    Triangle  0.500 0.900 1.300",
    );
    assert_ne!(
        edited,
        crate::planner::DEFAULT_ENGINE_FLL,
        "the term to edit is in the engine"
    );
    FuzzyPlanner::new(&edited).unwrap()
}

/// Agent positions after each of `steps` steps, with `change` applied to the world before step
/// `at` (a crowd of two among obstacles, so the planner's every layer is at work).
fn positions_with(steps: usize, at: usize, change: impl Fn(&mut World)) -> Vec<[f64; 4]> {
    let character = default_character();
    let scene = Scene::from_json(
        r#"{"version":1,"seed":3,"agent":{"position":[0,0]},"goal":[12,2],
        "obstacles":[{"shape":"cylinder","center":[5,1],"radius":0.7},
                     {"shape":"box","center":[9,2.5],"size":[1,2],"rotation_deg":30}],
        "agents":[{"position":[0,4],"goal":[12,-1]}]}"#,
    )
    .unwrap();
    let mut world = World::new(
        scene,
        Arc::clone(&character),
        &FuzzyPlanner::default(),
        SimSettings::default(),
    )
    .unwrap();
    let mut out = Vec::new();
    for step in 0..steps {
        if step == at {
            change(&mut world);
        }
        world.step();
        let (a, b) = (&world.agents()[0], &world.agents()[1]);
        out.push([a.position.x, a.position.y, b.position.x, b.position.y]);
    }
    out
}

#[stride_test]
fn an_engine_set_during_the_walk_steers_from_the_next_decision_and_the_same_engine_changes_nothing() {
    let (steps, at) = (480, 120);
    let unchanged = positions_with(steps, at, |_| {});
    let same = positions_with(steps, at, |w| w.set_planner(&FuzzyPlanner::default()));
    assert_eq!(
        unchanged, same,
        "the same engine again: the same walk, bit for bit"
    );
    let edited = positions_with(steps, at, |w| {
        let time = w.time();
        let position = w.agents()[0].position;
        w.set_planner(&slower_engine());
        assert_eq!(w.time(), time, "the walk is not restarted");
        assert_eq!(w.agents()[0].position, position);
    });
    assert_eq!(
        unchanged[..at],
        edited[..at],
        "before the change the walks are the same"
    );
    assert_ne!(unchanged[at..], edited[at..], "after it the edited engine steers");
}

#[stride_test]
fn a_restart_walks_with_the_engine_set_last() {
    let character = default_character();
    let scene = Scene::from_json(
        r#"{"version":1,"agent":{"position":[0,0]},"goal":[10,1],
        "obstacles":[{"shape":"cylinder","center":[5,0.5],"radius":0.6}]}"#,
    )
    .unwrap();
    let build = |planner: &FuzzyPlanner| {
        World::new(
            scene.clone(),
            Arc::clone(&character),
            planner,
            SimSettings::default(),
        )
        .unwrap()
    };
    let mut edited_from_start = build(&slower_engine());
    let mut world = build(&FuzzyPlanner::default());
    for _ in 0..90 {
        world.step();
    }
    world.set_planner(&slower_engine());
    let mut reseeded = scene.clone();
    reseeded.seed += 1;
    assert_eq!(world.apply_scene(&reseeded).unwrap(), SceneChange::Restart);
    let mut again = scene.clone();
    again.seed = scene.seed;
    assert_eq!(world.apply_scene(&again).unwrap(), SceneChange::Restart);
    for _ in 0..300 {
        world.step();
        edited_from_start.step();
    }
    assert_eq!(
        world.agents()[0].trajectory,
        edited_from_start.agents()[0].trajectory,
        "after a restart the world walks with the edited engine"
    );
}

#[stride_test]
fn the_planner_says_when_it_decided_and_its_engine_replays_that_decision() {
    let character = default_character();
    let scene = Scene::from_json(
        r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[10,2],
            "obstacles":[{"shape":"cylinder","center":[4,0.5],"radius":0.5}]}"#,
    )
    .unwrap();
    let mut world = World::new(
        scene,
        Arc::clone(&character),
        &FuzzyPlanner::default(),
        SimSettings::default(),
    )
    .unwrap();
    assert!(
        world.agents()[0].planned_at_s().is_nan(),
        "no decision before the first step"
    );
    let mut times = Vec::new();
    let mut replayed = 0;
    let mut replay =
        crate::fuzzy::Engine::from_fll(crate::planner::fuzzy_planner::DEFAULT_ENGINE_FLL).unwrap();
    while !world.finished() && world.time() < 8.0 {
        world.step();
        let a = &world.agents()[0];
        let t = a.planned_at_s();
        if !t.is_nan() && times.last() != Some(&t) {
            assert!(
                t <= world.time() && t.is_finite(),
                "decided at {t}, now {}",
                world.time()
            );
            times.push(t);
            // The engine's inputs as fed give the engine's outputs as left: what a page
            // evaluating the same FLL on them shows is the core's decision.
            let engine = a.planner().engine();
            for k in 0..engine.input_count() {
                replay.set_input(k, engine.input_value(k));
            }
            replay.process();
            for o in 0..engine.output_count() {
                assert_eq!(
                    replay.output(o).to_bits(),
                    engine.output(o).to_bits(),
                    "output {o} at {t}"
                );
            }
            let trace = a.planner().trace();
            let mask = replay.output(engine.output_index("mask").unwrap());
            let mask = if mask.is_finite() {
                mask.clamp(0.0, 1.0)
            } else {
                0.0
            };
            assert_eq!(trace.mask.to_bits(), mask.to_bits());
            replayed += 1;
        }
    }
    assert!(replayed > 5, "decisions seen: {times:?}");
    assert!(times.windows(2).all(|w| w[0] < w[1]), "{times:?}");
}

#[stride_test]
fn a_walk_says_when_it_ended_in_its_own_time() {
    let character = default_character();
    let scene = r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[6,1]}"#;
    let scene = Scene::from_json(scene).unwrap();
    let mut world = World::new(scene, character, &FuzzyPlanner::default(), SimSettings::default()).unwrap();
    let mut seen_end = f64::NAN;
    while !world.finished() {
        assert!(
            world.agents()[0].ended_at_s().is_nan(),
            "walking at {}",
            world.time()
        );
        world.step();
        seen_end = world.time();
    }
    assert_eq!(
        world.agents()[0].ended_at_s(),
        seen_end,
        "the end of the step that gave the outcome"
    );
    // Stepping on does not move it.
    for _ in 0..30 {
        world.step();
    }
    assert_eq!(world.agents()[0].ended_at_s(), seen_end);
    // A moved goal sets the agent off again: no end until it has one.
    world.set_goal(0, [0.0, 0.0]);
    assert!(world.agents()[0].outcome().is_none());
    assert!(
        world.agents()[0].ended_at_s().is_nan(),
        "no end once it walks again"
    );
    world.step();
    assert!(world.agents()[0].outcome().is_some() || world.agents()[0].ended_at_s().is_nan());
}

#[stride_test]
fn a_start_interval_that_would_run_into_something_is_replaced_at_the_first_step() {
    let character = default_character();
    // The default start walks about 0.6 m: straight on, it touches the post 1 m ahead.
    let blocked = r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[8,0],
        "obstacles":[{"shape":"cylinder","center":[1,0],"radius":0.3}]}"#;
    let open = r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[8,0]}"#;
    let first_decision_s = |scene: &str, lookahead_depth: u32| {
        let mut world = World::new(
            Scene::from_json(scene).unwrap(),
            Arc::clone(&character),
            &FuzzyPlanner::default(),
            SimSettings {
                lookahead_depth,
                ..SimSettings::default()
            },
        )
        .unwrap();
        let mut collided_by_1s = false;
        while !world.finished() && world.time() < 3.0 {
            world.step();
            if world.time() <= 1.0 && world.agents()[0].outcome() == Some(Outcome::Collision) {
                collided_by_1s = true;
            }
        }
        (world.agents()[0].decisions.first().map(|d| d[0]), collided_by_1s)
    };
    let (at, collided) = first_decision_s(blocked, 3);
    assert_eq!(at, Some(0.0), "the blocked start is decided on at once");
    assert!(!collided);
    // Without the look-ahead, the start plays (into the post); in the open, it plays too.
    let (at, collided) = first_decision_s(blocked, 0);
    assert!(at.is_some_and(|t| t > 0.0) || at.is_none(), "{at:?}");
    assert!(collided);
    let (at, _) = first_decision_s(open, 3);
    assert!(at.is_some_and(|t| t > 0.0), "{at:?}");
}

/// Boxed in at the start (a wall 5 cm beyond its disk ahead, walls 0.45 m beyond it to either
/// side), not even the start decision's choice keeps clear (a stop, whose standing end still
/// creeps 9 cm: it walked into the wall within 3 s): the character stands (a standing interval,
/// played from rest) and does not touch the wall.
#[stride_test]
fn a_start_boxed_in_stands_instead_of_walking_into_the_wall() {
    let character = default_character();
    let scene = r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[-8,0],
        "obstacles":[{"shape":"box","center":[0.5,0],"size":[0.3,3],"rotation_deg":0},
                     {"shape":"box","center":[0,0.9],"size":[1.4,0.3],"rotation_deg":0},
                     {"shape":"box","center":[0,-0.9],"size":[1.4,0.3],"rotation_deg":0}]}"#;
    let mut world = world_of(scene, &character);
    world.step();
    let first = world.agents()[0].player.current().interval;
    let it = &character.db.intervals[first];
    assert!(
        character.standing_starts().contains(&first),
        "starts in interval {first} at {} m/s, {} deg/s",
        it.speed,
        it.turn_rate
    );
    while !world.finished() && world.time() < 3.0 {
        world.step();
    }
    assert_ne!(world.agents()[0].outcome(), Some(Outcome::Collision));
}

/// An agent without progress is waiting, not stuck, while another agent still walking stands
/// within `WAITING_RANGE_M` of it: not one that has reached its goal, nor one farther off.
#[stride_test]
fn an_agent_next_to_another_walking_one_is_waiting_not_stuck() {
    let character = default_character();
    let scene = r#"{"version":1,"agent":{"position":[0,0]},"goal":[10,0],
        "agents":[{"position":[0,1.2],"goal":[10,1.2]},
                  {"position":[0,-5],"goal":[10,-5]},
                  {"position":[0,-6.2],"goal":[0,-6.2]}]}"#;
    let mut world = world_of(scene, &character);
    world.step();
    assert_eq!(world.agents()[3].outcome, Some(Outcome::Reached));
    assert!(world.waiting_for_others(0) && world.waiting_for_others(1));
    // Agent 2's only neighbour within range has reached its goal.
    assert!(!world.waiting_for_others(2));
}
