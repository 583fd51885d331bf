//! The crowd benchmark (`stride_core::sim::crowd_bench`) in the browser: the same scene and loop
//! as `stride bench sim`, timed with `performance.now()`.

use stride_core::planner::fuzzy_planner::FuzzyPlanner;
use stride_core::sim::crowd_bench::{CrowdBench, CrowdBenchConfig};
use wasm_bindgen::prelude::*;

use crate::character::RawCharacter;
use crate::fuzzy::now_ms;
use crate::js_error;

#[wasm_bindgen]
#[derive(Debug)]
pub struct RawCrowdBench(CrowdBench);

#[wasm_bindgen]
impl RawCrowdBench {
    /// `agents` agents of `character` among `obstacles` of the paper's obstacles, seeded by
    /// `seed` (a `u32`, so that JavaScript passes a plain number); `measure_feet` turns the
    /// foot-skate measurement on. Throws the core's message for a bad size.
    #[wasm_bindgen(constructor)]
    pub fn new(
        character: &RawCharacter,
        agents: usize,
        obstacles: usize,
        seed: u32,
        measure_feet: bool,
    ) -> Result<RawCrowdBench, JsError> {
        let config = CrowdBenchConfig {
            agents,
            obstacles,
            seed: u64::from(seed),
            measure_feet,
        };
        CrowdBench::new(character.0.clone(), &FuzzyPlanner::default(), config)
            .map(RawCrowdBench)
            .map_err(js_error)
    }

    /// Runs `steps` steps and returns the report as JSON (`ns_per_agent_step`, outcome
    /// counts, `state_hash`), the same fields `stride bench sim --json` gives per round.
    pub fn run(&mut self, steps: u32) -> String {
        let mut clock = || now_ms() / 1000.0;
        self.0.run(u64::from(steps), &mut clock).to_json()
    }

    /// The hash of every agent's state (hex), to check that the browser walked as natively.
    #[wasm_bindgen(js_name = stateHash)]
    pub fn state_hash(&self) -> String {
        format!("{:016x}", self.0.state_hash())
    }
}
