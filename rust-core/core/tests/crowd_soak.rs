//! A long run of the crowd benchmark: a million agent-steps (100 agents x 10,000 steps, goals
//! re-drawn from the seeded generator whenever reached, collided agents put down again) with
//! no NaN anywhere, no drift of the character off its root, unit joint rotations, and no memory
//! growth once warm (an instrumented global allocator counts the bytes).
//!
//! Too slow for a debug build (about a minute), so it is ignored there and `scripts/test.sh`
//! runs it in release: `cargo test --release -p stride-core --test crowd_soak -- --ignored`
//! (a few seconds).
#![cfg(not(target_family = "wasm"))] // native only: a global allocator

use std::sync::Arc;

use glam::{Quat, Vec3};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};
use std::alloc::System;
use stride_core::motion::database::MotionDb;
use stride_core::planner::fuzzy_planner::FuzzyPlanner;
use stride_core::policy::lookup::PolicyLookup;
use stride_core::sim::character::Character;
use stride_core::sim::crowd_bench::{CrowdBench, CrowdBenchConfig};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

const AGENTS: usize = 100;
const STEPS: u64 = 10_000;
/// Warm after 3,000 steps (50 simulated seconds): the crowd's shared tile fields
/// (`sim/field_cache.rs`) are built as re-drawn goals first fall in each 4 m tile of the square,
/// which takes that long to cover it (after 1,000 steps the cache still grew by 645 KB; after
/// 3,000, 175 KB, and 5.9 KB in the second half).
const WARM_UP_STEPS: u64 = 3_000;
const CHECK_EVERY: u64 = 100;
/// Net heap growth allowed after the warm-up, bytes: buffers may still grow to their high-water
/// mark now and then (a crowd that happens to bunch up), but a leak of one small allocation per
/// agent-step would be megabytes.
const MAX_GROWTH_BYTES: isize = 256 * 1024;
/// And over the second half of the run alone, by when every buffer has long reached its size.
const MAX_LATE_GROWTH_BYTES: isize = 64 * 1024;
/// What one more shared field may add to that: the cache keeps the fields it built (up to its
/// capacity), and a re-drawn goal may still fall in a tile no goal fell in before (two tiles in
/// the second half once the crowd's walk changed, 71,856 bytes with the tiles' 1 m cells and
/// 24 m reach: 36 KB each).
const FIELD_BYTES: isize = 64 * 1024;

fn default_character() -> Arc<Character> {
    let glb = include_bytes!("../../../public/models/character.glb");
    let db_json = include_str!("../../../public/motion/default-db.json");
    let policy_json = include_str!("../../../public/policies/default-policy.json");
    let db = MotionDb::load(db_json, glb).expect("default database loads");
    let policy = PolicyLookup::from_json(policy_json, &db).expect("default policy loads");
    Arc::new(Character::new(db, policy).expect("character"))
}

/// Everything a drawn frame would show is finite and attached to its agent.
fn check(bench: &CrowdBench, rotations: &mut [Quat], step: u64) {
    let world = bench.world();
    // Goals lie inside the square; an agent circling one near the edge may step out a little,
    // but never far (that would be a runaway root).
    let half = bench.side_m();
    for (i, a) in world.agents().iter().enumerate() {
        let m = &a.metrics;
        assert!(
            a.position.is_finite() && a.heading.is_finite() && a.goal.is_finite(),
            "step {step} agent {i}: position {:?} heading {} goal {:?}",
            a.position,
            a.heading,
            a.goal
        );
        assert!(
            a.position.abs().max_element() <= half,
            "step {step} agent {i} ran far out of the square: {:?}",
            a.position
        );
        assert!(
            m.path_length_m.is_finite() && m.skate_sum_m.is_finite() && !m.min_clearance_m.is_nan(),
            "step {step} agent {i}: metrics {m:?}"
        );
        let command = a.command();
        assert!(
            command.turn_deg.is_finite() && command.speed_mps.is_finite(),
            "step {step} agent {i}: {command:?}"
        );
        let mut hips = Vec3::ZERO;
        assert!(world.pose(i, &mut hips, rotations, &mut []));
        // The hips stay over the root (x left, z forward) at a standing or walking height.
        assert!(
            hips.is_finite() && hips.x.abs() < 0.5 && hips.z.abs() < 0.5 && hips.y > 0.4 && hips.y < 1.4,
            "step {step} agent {i}: hips {hips} in the root frame"
        );
        for (j, q) in rotations.iter().enumerate() {
            assert!(
                q.is_finite() && (q.length() - 1.0).abs() < 1e-4,
                "step {step} agent {i} joint {j}: rotation {q} of length {}",
                q.length()
            );
        }
    }
}

#[test]
#[ignore = "a million agent-steps: run in release by scripts/test.sh (--release -- --ignored)"]
fn a_million_agent_steps_stay_finite_attached_and_flat_in_memory() {
    let character = default_character();
    let config = CrowdBenchConfig {
        agents: AGENTS,
        obstacles: 20,
        seed: 2026,
        measure_feet: true,
    };
    let mut bench = CrowdBench::new(Arc::clone(&character), &FuzzyPlanner::default(), config).expect("crowd");
    let mut rotations = vec![Quat::IDENTITY; character.joint_count()];
    let mut region = None;
    let mut late = None;
    let mut fields_at_half = None;
    let mut agent_steps = 0u64;
    for step in 1..=STEPS {
        agent_steps += bench.step() as u64;
        if step == WARM_UP_STEPS {
            region = Some(Region::new(GLOBAL));
        }
        if step == STEPS / 2 {
            late = Some(Region::new(GLOBAL));
            fields_at_half = Some(fields_built(&bench));
        }
        if step % CHECK_EVERY == 0 {
            check(&bench, &mut rotations, step);
        }
    }
    // stats_alloc counts a reallocation's growth in `bytes_allocated` (and a shrink in
    // `bytes_deallocated`) already: the difference is the net change of live heap bytes.
    let net = |stats: stats_alloc::Stats| stats.bytes_allocated as isize - stats.bytes_deallocated as isize;
    let late_stats = late.expect("half-way").change();
    let fields_late = fields_built(&bench) - fields_at_half.expect("half-way");
    let stats = region.expect("warm-up ended").change();
    let (growth, late_growth) = (net(stats), net(late_stats));
    assert!(
        growth <= MAX_GROWTH_BYTES,
        "the heap grew by {growth} bytes over {} steps after the warm-up: {stats:?}",
        STEPS - WARM_UP_STEPS
    );
    assert!(
        late_growth <= MAX_LATE_GROWTH_BYTES + FIELD_BYTES * fields_late as isize,
        "the heap grew by {late_growth} bytes over the last {} steps, {fields_late} fields built: {late_stats:?}",
        STEPS / 2
    );
    assert!(fields_late <= 4, "{fields_late} fields built in the second half");
    assert!(agent_steps >= 990_000, "{agent_steps} walking agent-steps");
    // Goals keep changing: many are reached (or given up) and new ones drawn.
    assert!(
        bench.goals_reached() + bench.collisions() > 100,
        "reached {}, collisions {}",
        bench.goals_reached(),
        bench.collisions()
    );
    eprintln!(
        "soak: {agent_steps} walking agent-steps, {} goals reached, {} collisions, heap growth {growth} bytes after the warm-up ({late_growth} in the second half; {} allocations)",
        bench.goals_reached(),
        bench.collisions(),
        stats.allocations
    );
}

/// New fields built so far, for a goal or tile the cache did not hold.
fn fields_built(bench: &CrowdBench) -> u64 {
    bench.world().field_counts().built
}
