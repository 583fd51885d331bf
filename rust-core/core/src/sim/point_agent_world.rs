//! A point agent that turns towards the goal and walks there, ignoring obstacles: what the page
//! shows while a character loads; [`super::world::World`] is the simulation of the paper.

use glam::DVec2;

use super::scene_change::SceneChange;
use crate::geometry::angles::wrap_pi as wrap_angle;
use crate::scene::document::Scene;

/// Walking speed of the point agent, m/s.
const WALK_SPEED: f64 = 1.3;
/// Largest turn rate of the point agent, deg/s.
const MAX_TURN_RATE_DEG: f64 = 180.0;
/// The goal counts as reached within this distance, m.
const GOAL_RADIUS: f64 = 0.3;

#[derive(Debug, Clone)]
pub struct PointAgentWorld {
    scene: Scene,
    position: DVec2,
    heading_rad: f64,
    time: f64,
    reached: bool,
}

impl PointAgentWorld {
    pub fn new(scene: Scene) -> PointAgentWorld {
        let position = DVec2::from(scene.agent.position);
        let heading_rad = scene.agent.heading_deg.to_radians();
        PointAgentWorld {
            scene,
            position,
            heading_rad,
            time: 0.0,
            reached: false,
        }
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    pub fn set_goal(&mut self, goal: [f64; 2]) {
        self.scene.goal = goal;
        self.reached = false;
    }

    /// Takes an edited scene (see [`SceneChange`]): a moved start walks again from it; a moved
    /// goal is walked to from here; obstacles are kept for the record (the point agent ignores
    /// them). A scene that does not validate is refused and nothing changes.
    pub fn apply_scene(&mut self, scene: &Scene) -> crate::Result<SceneChange> {
        scene.validate()?;
        if scene.agent != self.scene.agent
            || scene.agents != self.scene.agents
            || scene.seed != self.scene.seed
        {
            *self = PointAgentWorld::new(scene.clone());
            return Ok(SceneChange::Restart);
        }
        let change = if scene.obstacles != self.scene.obstacles {
            SceneChange::Obstacles
        } else if scene.goal != self.scene.goal {
            SceneChange::Goals
        } else {
            SceneChange::Unchanged
        };
        let goal_moved = scene.goal != self.scene.goal;
        self.scene = scene.clone();
        if goal_moved {
            self.reached = false;
        }
        Ok(change)
    }

    /// Advances by `dt` seconds (non-finite or negative steps are ignored).
    pub fn step(&mut self, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) || self.reached {
            return;
        }
        let to_goal = DVec2::from(self.scene.goal) - self.position;
        if to_goal.length() <= GOAL_RADIUS {
            self.reached = true;
            return;
        }
        let desired = libm::atan2(to_goal.y, to_goal.x);
        let error = wrap_angle(desired - self.heading_rad);
        let max_turn = MAX_TURN_RATE_DEG.to_radians() * dt;
        self.heading_rad = wrap_angle(self.heading_rad + error.clamp(-max_turn, max_turn));
        let forward = DVec2::new(libm::cos(self.heading_rad), libm::sin(self.heading_rad));
        self.position += forward * (WALK_SPEED * dt).min(to_goal.length());
        self.time += dt;
    }

    pub fn position(&self) -> [f64; 2] {
        self.position.into()
    }

    pub fn heading_deg(&self) -> f64 {
        self.heading_rad.to_degrees()
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn reached(&self) -> bool {
        self.reached
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    fn scene() -> Scene {
        Scene::from_json(r#"{"version":1,"agent":{"position":[0,0],"heading_deg":90},"goal":[6,2]}"#).unwrap()
    }

    #[stride_test]
    fn point_agent_reaches_the_goal() {
        let mut world = PointAgentWorld::new(scene());
        for _ in 0..60 * 20 {
            world.step(1.0 / 60.0);
        }
        assert!(
            world.reached(),
            "agent at {:?} after {} s",
            world.position(),
            world.time()
        );
        let [x, y] = world.position();
        assert!(((x - 6.0).powi(2) + (y - 2.0).powi(2)).sqrt() <= GOAL_RADIUS + 1e-9);
    }

    #[stride_test]
    fn wrap_angle_stays_in_range() {
        for k in -20..20 {
            let a = wrap_angle(k as f64 * 1.3);
            assert!(
                a > -std::f64::consts::PI - 1e-12 && a <= std::f64::consts::PI + 1e-12,
                "{a}"
            );
        }
        crate::assert_approx!(
            wrap_angle(3.0 * std::f64::consts::PI),
            std::f64::consts::PI,
            1e-12
        );
    }
}
