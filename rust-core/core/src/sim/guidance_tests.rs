//! Tests of the shared navigation fields (`sim/field_cache.rs`, `sim/guidance.rs`): agents with
//! one goal share one field, a moved obstacle rebuilds each shared field once, and a crowd of a
//! thousand is guided round the obstacles, the same on every run.

use std::sync::Arc;

use stride_test::stride_test;

use super::world::*;
use crate::planner::FuzzyPlanner;
use crate::scene::document::{Obstacle, Scene};
use crate::test_support::default_character;

fn world_of(scene: &str) -> World {
    let scene = Scene::from_json(scene).unwrap();
    World::new(
        scene,
        default_character(),
        &FuzzyPlanner::default(),
        SimSettings::default(),
    )
    .unwrap()
}

/// Six agents: agent 0 and agents 1-4 walk to (10, 0), agent 5 to (10, 5), round a box.
const SHARED_GOALS: &str = r#"{"version":1,"agent":{"position":[0,0]},"goal":[10,0],
    "obstacles":[{"shape":"box","center":[5,0],"size":[1,3]}],
    "agents":[{"position":[0,1.5],"goal":[10,0]},{"position":[0,-1.5],"goal":[10,0]},
              {"position":[-1.5,3],"goal":[10,0]},{"position":[-1.5,-3],"goal":[10,0]},
              {"position":[0,5],"goal":[10,5]}]}"#;

fn same(
    a: &Option<Arc<crate::geometry::nav_field::NavField>>,
    b: &Option<Arc<crate::geometry::nav_field::NavField>>,
) -> bool {
    matches!((a, b), (Some(a), Some(b)) if Arc::ptr_eq(a, b))
}

#[stride_test]
fn agents_with_one_goal_share_its_fields_and_others_have_their_own() {
    let mut world = world_of(SHARED_GOALS);
    for _ in 0..90 {
        world.step();
    }
    let a = world.agents();
    assert!(a.iter().all(|a| a.field.is_some() && a.progress_field.is_some()));
    for k in 1..5 {
        assert!(same(&a[0].field, &a[k].field), "agent {k} shares agent 0's field");
        assert!(
            same(&a[0].progress_field, &a[k].progress_field),
            "and its progress field"
        );
    }
    assert!(!same(&a[0].field, &a[5].field), "another goal, another field");
    assert!(!same(&a[0].progress_field, &a[5].progress_field));
    assert!(!same(&a[0].field, &a[0].progress_field));
    // Two goals, a guiding and a progress field each: four built, whatever the agents.
    let counts = world.fields.counts();
    assert_eq!(counts.built, 4, "{counts:?}");
    assert_eq!(counts.rebuilt, 0, "{counts:?}");
    // A goal moved onto the others' takes their fields, built again larger where the agent
    // stands off their grid (agent 5 is at y = 5, the grid reaches y = 4.8): not a new field.
    world.set_goal(5, [10.0, 0.0]);
    for _ in 0..60 {
        world.step();
    }
    let counts = world.fields.counts();
    assert_eq!(counts.built, 4, "{counts:?}");
    assert!(counts.grown >= 1, "{counts:?}");
    let a = &world.agents()[5];
    assert!(a.progress_field.as_ref().is_some_and(|f| f.contains(a.position)));
}

#[stride_test]
fn a_moved_obstacle_rebuilds_each_shared_field_once() {
    let mut world = world_of(SHARED_GOALS);
    for _ in 0..90 {
        world.step();
    }
    let before = world.fields.counts();
    let old = Arc::clone(world.agents()[0].field.as_ref().unwrap());
    world
        .set_obstacles(vec![Obstacle::Box {
            center: [5.0, 1.0],
            size: [1.0, 3.0],
            rotation_deg: 0.0,
        }])
        .unwrap();
    assert!(world.agents().iter().all(|a| a.fields_stale));
    for _ in 0..180 {
        world.step();
    }
    let a = world.agents();
    assert!(a.iter().all(|a| !a.fields_stale), "every agent has fresh fields");
    for k in 1..5 {
        assert!(
            same(&a[0].field, &a[k].field),
            "agent {k} shares the rebuilt field"
        );
    }
    assert!(!Arc::ptr_eq(&old, a[0].field.as_ref().unwrap()), "a new field");
    let counts = world.fields.counts();
    // Two goals' two fields, rebuilt once each: not once per agent (which would be 12).
    assert_eq!(counts.rebuilt - before.rebuilt, 4, "{counts:?}");
    assert_eq!(counts.built, before.built, "{counts:?}");
}

// The thousand-agent tests run natively only: as a debug WebAssembly test they would block the
// page past the test runner's webdriver timeout. Native and WebAssembly walk tile fields the same
// by the crowd hash of `trajectory_golden_tests` (120 agents, guided by goal tiles).
#[cfg(not(target_family = "wasm"))]
mod thousand_agents {
    use super::*;
    use crate::sim::crowd_bench::{CrowdBench, CrowdBenchConfig};
    use crate::sim::field_aim::field_aim;

    fn thousand() -> (World, CrowdBench) {
        let config = CrowdBenchConfig {
            agents: 1000,
            obstacles: 50,
            seed: 3,
            measure_feet: false,
        };
        let bench = CrowdBench::new(default_character(), &FuzzyPlanner::default(), config).unwrap();
        let world = World::new(
            bench.world().scene().clone(),
            default_character(),
            &FuzzyPlanner::default(),
            *bench.world().settings(),
        )
        .unwrap();
        (world, bench)
    }

    #[stride_test]
    fn every_agent_of_a_thousand_is_guided_round_the_obstacles() {
        let (mut world, _) = thousand();
        assert_eq!(world.settings().guidance, Guidance::Field);
        assert!(world.fields.tiles());
        let radius = world.settings().agent_radius_m;
        let mut path = Vec::new();
        let mut hidden = 0;
        for i in 0..world.agents().len() {
            let field = world.field(i);
            let a = &world.agents()[i];
            assert!(a.progress_field.is_some(), "agent {i} has its tile's field");
            let tile = world.tile_rect(a.goal);
            let sees = crate::sim::route::in_sight(a.position, a.goal, world.obstacles(), radius + 0.15);
            let in_tile = a.position.cmpge(tile.0).all() && a.position.cmplt(tile.1).all();
            if sees || in_tile {
                assert!(field.is_none(), "agent {i} aims at its goal itself");
                continue;
            }
            hidden += 1;
            let field = field.expect("a field where the goal is hidden");
            let aim = field_aim(&field, a.position, world.obstacles(), radius, &mut path)
                .unwrap_or_else(|| panic!("agent {i} at {} has a way to its tile", a.position));
            assert_ne!(aim, a.goal, "agent {i}");
            // Down the field: nearer the goal's tile along the obstacles than where it stands.
            assert!(
                field.walking_distance(aim) < field.walking_distance(a.position),
                "agent {i}: aim {aim} from {}",
                a.position
            );
        }
        assert!(hidden > 50, "{hidden} agents of 1,000 do not see their goals");
        // One field per goal tile, not per agent.
        let tiles: std::collections::BTreeSet<_> = world
            .agents()
            .iter()
            .map(|a| {
                let t = world.tile_rect(a.goal).0;
                (t.x.to_bits(), t.y.to_bits())
            })
            .collect();
        assert_eq!(world.fields.counts().built as usize, tiles.len());
        assert!(tiles.len() < 700, "{} tiles", tiles.len());
    }

    #[stride_test]
    fn a_crowd_of_a_thousand_walks_the_same_on_every_run_and_a_drag_rebuilds_only_near_it() {
        let run = || {
            let (_, mut bench) = thousand();
            for _ in 0..20 {
                bench.step();
            }
            bench.state_hash()
        };
        assert_eq!(run(), run());
        // A moved obstacle makes stale only the tile fields whose ground it is on.
        let (mut world, _) = thousand();
        for _ in 0..2 {
            world.step();
        }
        let held = world.fields.len();
        let mut obstacles = world.scene().obstacles.clone();
        if let Obstacle::Box { center, .. } | Obstacle::Cylinder { center, .. } = &mut obstacles[0] {
            center[0] += 0.5;
        }
        world.set_obstacles(obstacles).unwrap();
        let kept = world.fields.counts().kept as usize;
        assert!(kept > 0 && kept < held, "{kept} of {held} tile fields kept");
        // Rebuilt over steps, a step's cells at a time, each once.
        let before = world.fields.counts().rebuilt;
        world.step();
        let first = world.fields.counts().rebuilt - before;
        assert!(
            first >= 1 && (first as usize) < held - kept,
            "{first} rebuilt in one step"
        );
        // Until every stale field is rebuilt (a step's budget at a time: a few hundred steps
        // at most for this crowd's tiles).
        let fresh = |w: &World| {
            w.agents()
                .iter()
                .all(|a| a.outcome().is_some() || !a.fields_stale)
        };
        let mut steps = 1;
        while !fresh(&world) && steps < 400 {
            world.step();
            steps += 1;
        }
        let rebuilt = (world.fields.counts().rebuilt - before) as usize;
        assert!(rebuilt <= held - kept, "{rebuilt} rebuilt, {} stale", held - kept);
        assert!(fresh(&world), "stale fields left after {steps} steps");
        let walking = world.agents().iter().filter(|a| a.outcome().is_none()).count();
        assert!(
            walking > 500,
            "{walking} agents still walking after {steps} steps"
        );
    }

    #[stride_test]
    fn fields_no_agent_holds_are_evicted_beyond_the_capacity() {
        let (world, _) = thousand();
        let settings = SimSettings {
            field_cache_capacity: 16,
            ..*world.settings()
        };
        let mut world = World::new(
            world.scene().clone(),
            default_character(),
            &FuzzyPlanner::default(),
            settings,
        )
        .unwrap();
        world.step();
        // Every agent holds its tile's field: none can go, whatever the capacity.
        let held = world.fields.len();
        assert!(held > 16 && world.fields.counts().evicted == 0);
        // Send the first 200 agents to one goal: the tiles only they walked to are let go.
        for i in 0..200 {
            world.set_goal(i, [0.5, 0.5]);
        }
        world.step();
        let counts = world.fields.counts();
        assert!(counts.evicted > 0, "{counts:?}");
        let still_held: std::collections::BTreeSet<_> =
            world.agents().iter().filter_map(|a| a.progress_key).collect();
        assert_eq!(world.fields.len(), still_held.len().max(16), "{counts:?}");
    }
}
