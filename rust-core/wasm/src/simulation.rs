use std::sync::Arc;

use glam::DVec2;
use js_sys::{Float32Array, Float64Array};
use stride_core::geometry::visibility::shortest_path_length;
use stride_core::planner::fuzzy_planner::FuzzyPlanner;
use stride_core::policy::fingerprint::db_fingerprint;
use stride_core::scene::document::Scene;
use stride_core::sim::world::{SceneChange, SimSettings, World};
use wasm_bindgen::prelude::*;

use crate::character::RawCharacter;
use crate::js_error;
use crate::pose_buffer::PoseBuffer;
use crate::pure_rl::RawPureRlPlanner;

/// A world of agents walking through a scene.
#[wasm_bindgen]
#[derive(Debug)]
pub struct RawSimulation {
    world: World,
    poses: PoseBuffer,
    pending: f64,
}

#[wasm_bindgen]
impl RawSimulation {
    /// `engine_fll`: the planner's FLL engine, or undefined for the default one.
    #[wasm_bindgen(constructor)]
    pub fn new(
        scene_json: &str,
        character: &RawCharacter,
        engine_fll: Option<String>,
    ) -> Result<RawSimulation, JsError> {
        let scene = Scene::from_json(scene_json).map_err(js_error)?;
        let planner = match engine_fll {
            Some(text) => FuzzyPlanner::new(&text).map_err(js_error)?,
            None => FuzzyPlanner::default(),
        };
        let settings = SimSettings {
            time_limit_s: f64::INFINITY,
            ..SimSettings::default()
        };
        let world = World::new(scene, Arc::clone(&character.0), &planner, settings).map_err(js_error)?;
        let poses = PoseBuffer::new(character.0.joint_count(), character.0.translated_joints().len());
        Ok(RawSimulation {
            world,
            poses,
            pending: 0.0,
        })
    }

    /// Advances by `dt` seconds of simulated time, in the core's fixed steps (the remainder
    /// carries over to the next call, so the walk does not depend on the frame rate).
    pub fn step(&mut self, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        // At most one simulated second per call, so a stalled tab cannot freeze the page.
        self.pending = (self.pending + dt).min(1.0);
        let fixed = self.world.settings().dt;
        while self.pending >= fixed {
            self.world.step();
            self.pending -= fixed;
        }
    }

    /// Runs exactly `steps` fixed steps.
    #[wasm_bindgen(js_name = stepFixed)]
    pub fn step_fixed(&mut self, steps: u32) {
        for _ in 0..steps.min(1_000_000) {
            self.world.step();
        }
    }

    pub fn dt(&self) -> f64 {
        self.world.settings().dt
    }

    pub fn time(&self) -> f64 {
        self.world.time()
    }

    #[wasm_bindgen(js_name = agentCount)]
    pub fn agent_count(&self) -> usize {
        self.world.agents().len()
    }

    /// Per agent `[x, y, heading_deg]`.
    #[wasm_bindgen(js_name = agentStates)]
    pub fn agent_states(&self) -> Float64Array {
        let mut v = Vec::with_capacity(self.world.agents().len() * 3);
        for a in self.world.agents() {
            v.extend([a.position.x, a.position.y, a.heading_deg()]);
        }
        Float64Array::from(v.as_slice())
    }

    /// `running`, `reached`, `collision`, `stuck` or `timeout`.
    pub fn outcome(&self, agent: usize) -> String {
        match self.world.agents().get(agent).and_then(|a| a.outcome()) {
            None => "running".into(),
            Some(o) => o.as_str().into(),
        }
    }

    /// When agent `i`'s walk ended (reached, collision, stuck, timeout), simulation s: the
    /// same at every speed and frame rate of the page. NaN while it walks.
    #[wasm_bindgen(js_name = endedAt)]
    pub fn ended_at(&self, agent: usize) -> f64 {
        self.world
            .agents()
            .get(agent)
            .map_or(f64::NAN, |a| a.ended_at_s())
    }

    #[wasm_bindgen(js_name = jointNames)]
    pub fn joint_names(&self) -> Vec<String> {
        self.world
            .character()
            .db
            .skeleton
            .joints
            .iter()
            .map(|j| j.name.clone())
            .collect()
    }

    /// `[desired_turn_deg, desired_speed_mps]` of the planner's last command.
    pub fn command(&self, agent: usize) -> Float64Array {
        let v = self
            .world
            .agents()
            .get(agent)
            .map_or_else(Vec::new, |a| vec![a.command().turn_deg, a.command().speed_mps]);
        Float64Array::from(v.as_slice())
    }

    /// The planner engine's inputs as last fed, in FLL order (for the membership plots).
    #[wasm_bindgen(js_name = plannerInputs)]
    pub fn planner_inputs(&self, agent: usize) -> Float64Array {
        let v = self.world.agents().get(agent).map_or_else(Vec::new, |a| {
            let engine = a.planner().engine();
            (0..engine.input_count()).map(|k| engine.input_value(k)).collect()
        });
        Float64Array::from(v.as_slice())
    }

    /// The engine's outputs as the planner's last evaluation left them, in FLL order (the
    /// defuzzified values before the planner blends and limits them).
    #[wasm_bindgen(js_name = plannerOutputs)]
    pub fn planner_outputs(&self, agent: usize) -> Float64Array {
        let v = self.world.agents().get(agent).map_or_else(Vec::new, |a| {
            let engine = a.planner().engine();
            (0..engine.output_count()).map(|k| engine.output(k)).collect()
        });
        Float64Array::from(v.as_slice())
    }

    /// The simulation time of agent `i`'s last planner decision, s (NaN before the first, with
    /// the pure-RL baseline, or for no such agent): cheap enough to ask every frame.
    #[wasm_bindgen(js_name = plannerDecidedAt)]
    pub fn planner_decided_at(&self, agent: usize) -> f64 {
        self.world
            .agents()
            .get(agent)
            .map_or(f64::NAN, |a| a.planned_at_s())
    }

    /// The planner's last decision as it used it: `[decided_at_s, goal_turn_deg,
    /// avoid_turn_deg, mask, layer_speed_mps, turn_deg, speed_mps, wall_following,
    /// clearance_m]`. `decided_at_s` is the simulation time of the evaluation (NaN before the
    /// first, and always with the pure-RL baseline); `goal_turn`, `avoid_turn` and `mask` are
    /// the layers' outputs as the planner read them (NaN for a single-turn engine);
    /// `turn_deg`/`speed_mps` the command after the masking, the wall-following escape and the
    /// speed limits; `wall_following` 1 when the escape overrode the layers; `clearance_m` the
    /// obstacle's clearance before the planner's distance scaling. Empty for no such agent.
    #[wasm_bindgen(js_name = plannerDecision)]
    pub fn planner_decision(&self, agent: usize) -> Float64Array {
        let v = self.world.agents().get(agent).map_or_else(Vec::new, |a| {
            let t = a.planner().trace();
            vec![
                a.planned_at_s(),
                t.goal_turn_deg,
                t.avoid_turn_deg,
                t.mask,
                t.layer_speed_mps,
                a.command().turn_deg,
                a.command().speed_mps,
                if t.wall_following { 1.0 } else { 0.0 },
                t.obstacle_distance,
            ]
        });
        Float64Array::from(v.as_slice())
    }

    /// Nearest surface point of each obstacle the agent perceived at its last decision,
    /// `[x, y]` pairs.
    #[wasm_bindgen(js_name = perceivedPoints)]
    pub fn perceived_points(&self, agent: usize) -> Float64Array {
        let v = self.world.agents().get(agent).map_or_else(Vec::new, |a| {
            a.perception()
                .sightings
                .iter()
                .flat_map(|s| [s.point.x, s.point.y])
                .collect()
        });
        Float64Array::from(v.as_slice())
    }

    /// The animation controller's last decision: `[playing, chosen, k, neighbour ids…,
    /// weights…, Q-values…]` (NaN for a Q-value the policy has no state for).
    #[wasm_bindgen(js_name = controllerState)]
    pub fn controller_state(&self, agent: usize) -> Float64Array {
        let Some(a) = self.world.agents().get(agent) else {
            return Float64Array::new_with_length(0);
        };
        let playing = a.player().current().interval as f64;
        let Some(d) = a.last_decision() else {
            return Float64Array::from([playing, f64::NAN, 0.0].as_slice());
        };
        let character = self.world.character();
        let neighbors = &character.db.intervals[d.from].neighbors;
        let mut v = vec![playing, d.chosen as f64, neighbors.len() as f64];
        v.extend(neighbors.iter().map(|n| n.id as f64));
        v.extend(neighbors.iter().map(|n| n.weight));
        v.extend((0..neighbors.len()).map(|k| {
            d.policy_state
                .and_then(|s| character.policy.q_value(s, k))
                .unwrap_or(f64::NAN)
        }));
        Float64Array::from(v.as_slice())
    }

    /// The animation controller's last decision as JSON, `null` before the first:
    /// `{"count", "from", "pick", "played", "reason"}`: how many decisions the agent has made,
    /// the interval that ended, the chooser's own pick, the interval played and why they
    /// differ (`policy` when they do not; `safety`, `progress`, `arrival`, `dead_end`).
    pub fn decision(&self, agent: usize) -> String {
        let Some((a, d)) = self
            .world
            .agents()
            .get(agent)
            .and_then(|a| Some((a, a.last_decision()?)))
        else {
            return "null".to_string();
        };
        let count: u32 = a.reasons.iter().sum();
        format!(
            r#"{{"count":{count},"from":{},"pick":{},"played":{},"reason":"{}"}}"#,
            d.from,
            d.policy_choice,
            d.chosen,
            d.reason.name()
        )
    }

    /// `{time_s, distance_m, transitions, foot_skate_mm_per_frame, …}` of agent `i` as JSON.
    pub fn metrics(&self, agent: usize) -> String {
        self.world.report(agent).unwrap_or_else(|| "null".to_string())
    }

    /// The pose of agent `i`: each joint's local rotation `[x, y, z, w]` (joint 0: the hips
    /// relative to the character's root frame), then the hips position `[x, y, z]` in that
    /// frame (x left, y up, z forward), then the local translation `[x, y, z]` of each joint
    /// of [`RawSimulation::translated_joints`] in that order (none for the default character).
    /// The root frame itself is the agent's ground position and heading from `agentStates`.
    pub fn pose(&mut self, i: usize) -> Float32Array {
        self.poses.poses(&self.world, i..i + 1)
    }

    /// The joints (ascending, none of them joint 0) whose local translations end each pose
    /// ([`RawSimulation::pose`]): those the character's clips move from the bind pose, and
    /// feet that are IK control bones (the foot lock puts them at their legs' ankles).
    #[wasm_bindgen(js_name = translatedJoints)]
    pub fn translated_joints(&self) -> Vec<u32> {
        let joints = self.world.character().translated_joints();
        joints.iter().map(|&j| j as u32).collect()
    }

    /// Replaces the fuzzy planner's FLL engine of every agent from its next decision on,
    /// without restarting the walk (`World::set_planner`); restarts keep it. A broken engine
    /// (the message names its line) or one lacking the planner's variables (the message names
    /// them) throws and the engine in force stays.
    #[wasm_bindgen(js_name = setEngine)]
    pub fn set_engine(&mut self, engine_fll: &str) -> Result<(), JsError> {
        let planner = FuzzyPlanner::new(engine_fll).map_err(js_error)?;
        self.world.set_planner(&planner);
        Ok(())
    }

    #[wasm_bindgen(js_name = setGoal)]
    pub fn set_goal(&mut self, i: usize, x: f64, y: f64) {
        self.world.set_goal(i, [x, y]);
    }

    /// Takes an edited scene: the core decides what it changed and applies it
    /// (`World::apply_scene`), and says which: `"unchanged"`, `"goals"` (the agents walk on
    /// to their moved goals), `"obstacles"` (they walk on from where they are) or `"restart"`
    /// (a start, the crowd or the planner settings changed: the walk starts again at time 0).
    /// A bad scene throws and changes nothing.
    #[wasm_bindgen(js_name = setScene)]
    pub fn set_scene(&mut self, scene_json: &str) -> Result<String, JsError> {
        let scene = Scene::from_json(scene_json).map_err(js_error)?;
        let change = self.world.apply_scene(&scene).map_err(js_error)?;
        if change == SceneChange::Restart {
            self.pending = 0.0;
        }
        Ok(change.as_str().to_string())
    }
}

/// The page's crowds, compare mode, metrics and overlays.
#[wasm_bindgen]
impl RawSimulation {
    /// Lets the pure-RL baseline choose every agent's intervals from now on (compare mode).
    /// Refused when the planner was trained on another character's motion database.
    #[wasm_bindgen(js_name = usePureRl)]
    pub fn use_pure_rl(&mut self, planner: &RawPureRlPlanner) -> Result<(), JsError> {
        if db_fingerprint(&self.world.character().db) != planner.fingerprint {
            return Err(JsError::new(
                "pure-RL planner: it was trained on another motion database than this simulation's character",
            ));
        }
        self.world.use_pure_rl(Arc::clone(&planner.planner));
        Ok(())
    }

    /// The poses of agents `0..count` (clamped to the agent count), one after the other, each
    /// laid out as [`RawSimulation::pose`]: one copy across the boundary for a whole crowd.
    pub fn poses(&mut self, count: usize) -> Float32Array {
        let count = count.min(self.world.agents().len());
        self.poses.poses(&self.world, 0..count)
    }

    /// Length of the shortest collision-free path for the agents' disk from `(x0, y0)` to
    /// `(x1, y1)` among the current obstacles (visibility graph), m: the denominator of the
    /// path-length ratio. NaN when an end is inside an obstacle or no path exists.
    #[wasm_bindgen(js_name = shortestPathLength)]
    pub fn shortest_path_length(&self, x0: f64, y0: f64, x1: f64, y1: f64) -> f64 {
        shortest_path_length(
            DVec2::new(x0, y0),
            DVec2::new(x1, y1),
            self.world.obstacles(),
            self.world.settings().agent_radius_m,
        )
        .unwrap_or(f64::NAN)
    }

    /// Radius of the agents' disk, m.
    #[wasm_bindgen(js_name = agentRadius)]
    pub fn agent_radius(&self) -> f64 {
        self.world.settings().agent_radius_m
    }

    /// The obstacle agent `i` avoids (the nearest in its forward sector at its last decision):
    /// `[index, min x, min y, max x, max y]` with its ground-plane bounding box; an index at or
    /// past the obstacle count is another agent (`index - obstacles` is that agent). Empty when
    /// nothing is in the sector.
    #[wasm_bindgen(js_name = perceivedObstacle)]
    pub fn perceived_obstacle(&self, agent: usize) -> Float64Array {
        let Some(s) = self
            .world
            .agents()
            .get(agent)
            .and_then(|a| a.perception().nearest_in_sector)
        else {
            return Float64Array::new_with_length(0);
        };
        let obstacles = self.world.obstacles();
        let (lo, hi) = match obstacles.get(s.index) {
            Some(shape) => shape.aabb(),
            None => {
                // Another agent: its disk, seen from its centre.
                let Some(other) = s
                    .index
                    .checked_sub(obstacles.len())
                    .and_then(|j| self.world.agents().get(j))
                else {
                    return Float64Array::new_with_length(0);
                };
                let r = DVec2::splat(self.world.settings().agent_radius_m);
                (other.position - r, other.position + r)
            }
        };
        Float64Array::from([s.index as f64, lo.x, lo.y, hi.x, hi.y].as_slice())
    }
}

/// A seeded random layout of the paper's environments: `sparse`, `semi-cluttered` or
/// `cluttered`, as scene JSON.
#[wasm_bindgen(js_name = generateScene)]
pub fn generate_scene(density: &str, seed: u64) -> Result<String, JsError> {
    let density = stride_core::scene::generator::Density::from_name(density).map_err(js_error)?;
    Ok(stride_core::scene::generator::generate(density, seed).to_json())
}

/// Checks an FLL engine as the fuzzy planner would take it (`FuzzyPlanner::new`): throws the
/// core's message (the line of a fault, or the variables the planner reads that it lacks).
#[wasm_bindgen(js_name = checkPlannerEngine)]
pub fn check_planner_engine(engine_fll: &str) -> Result<(), JsError> {
    FuzzyPlanner::new(engine_fll).map(|_| ()).map_err(js_error)
}

/// The shipped engine (`public/engines/layered_nav.fll`, embedded in the core): what a
/// simulation built without an engine walks with.
#[wasm_bindgen(js_name = defaultPlannerEngine)]
pub fn default_planner_engine() -> String {
    stride_core::planner::DEFAULT_ENGINE_FLL.to_string()
}
