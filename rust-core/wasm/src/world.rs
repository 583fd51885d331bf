use stride_core::scene::document::Scene;
use stride_core::sim::point_agent_world::PointAgentWorld as World;
use wasm_bindgen::prelude::*;

use crate::js_error;

/// A simulated world built from a scene JSON document.
#[wasm_bindgen]
#[derive(Debug)]
pub struct RawWorld(World);

#[wasm_bindgen]
impl RawWorld {
    /// Parses and validates the scene; a bad scene throws an `Error` naming the field.
    #[wasm_bindgen(constructor)]
    pub fn new(scene_json: &str) -> Result<RawWorld, JsError> {
        let scene = Scene::from_json(scene_json).map_err(js_error)?;
        Ok(RawWorld(World::new(scene)))
    }

    pub fn step(&mut self, dt: f64) {
        self.0.step(dt);
    }

    /// Takes an edited scene and says what it changed, as `RawSimulation.setScene` does.
    #[wasm_bindgen(js_name = setScene)]
    pub fn set_scene(&mut self, scene_json: &str) -> Result<String, JsError> {
        let scene = Scene::from_json(scene_json).map_err(js_error)?;
        Ok(self.0.apply_scene(&scene).map_err(js_error)?.as_str().to_string())
    }

    #[wasm_bindgen(js_name = setGoal)]
    pub fn set_goal(&mut self, x: f64, y: f64) {
        self.0.set_goal([x, y]);
    }

    /// `[x, y, heading_deg]` of the agent.
    #[wasm_bindgen(js_name = agentState)]
    pub fn agent_state(&self) -> Vec<f64> {
        let [x, y] = self.0.position();
        vec![x, y, self.0.heading_deg()]
    }

    pub fn time(&self) -> f64 {
        self.0.time()
    }

    pub fn reached(&self) -> bool {
        self.0.reached()
    }
}
