//! The scene document shared by the CLI, the experiments and the page's share links
//! (`docs/schemas/stride-scene.schema.json`). Ground-plane coordinates `[x, y]` in metres.

use serde::{Deserialize, Serialize};

pub const SCENE_VERSION: u32 = 1;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentStart {
    pub position: [f64; 2],
    #[serde(default)]
    pub heading_deg: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum Obstacle {
    Box {
        center: [f64; 2],
        /// Full extents along the box's own x and y axes.
        size: [f64; 2],
        #[serde(default)]
        rotation_deg: f64,
    },
    Cylinder {
        center: [f64; 2],
        radius: f64,
    },
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub version: u32,
    #[serde(default)]
    pub seed: u64,
    pub agent: AgentStart,
    pub goal: [f64; 2],
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
}

impl Scene {
    /// Parses and validates a scene, naming the offending field on error.
    pub fn from_json(text: &str) -> crate::Result<Scene> {
        let scene: Scene =
            serde_json::from_str(text).map_err(|e| crate::Error::new(format!("scene: {e}")))?;
        scene.validate()?;
        Ok(scene)
    }

    pub fn validate(&self) -> crate::Result<()> {
        if self.version != SCENE_VERSION {
            crate::bail!(
                "scene.version: {} is not supported (expected {SCENE_VERSION})",
                self.version
            );
        }
        check_point(&self.agent.position, "scene.agent.position")?;
        check_finite(self.agent.heading_deg, "scene.agent.heading_deg")?;
        check_point(&self.goal, "scene.goal")?;
        for (i, obstacle) in self.obstacles.iter().enumerate() {
            let place = format!("scene.obstacles[{i}]");
            match obstacle {
                Obstacle::Box {
                    center,
                    size,
                    rotation_deg,
                } => {
                    check_point(center, &format!("{place}.center"))?;
                    for (axis, s) in size.iter().enumerate() {
                        if !(s.is_finite() && *s > 0.0) {
                            crate::bail!("{place}.size[{axis}]: {s} must be a positive number");
                        }
                    }
                    check_finite(*rotation_deg, &format!("{place}.rotation_deg"))?;
                }
                Obstacle::Cylinder { center, radius } => {
                    check_point(center, &format!("{place}.center"))?;
                    if !(radius.is_finite() && *radius > 0.0) {
                        crate::bail!("{place}.radius: {radius} must be a positive number");
                    }
                }
            }
        }
        Ok(())
    }
}

fn check_finite(v: f64, place: &str) -> crate::Result<()> {
    if !v.is_finite() {
        crate::bail!("{place}: {v} is not a finite number");
    }
    Ok(())
}

fn check_point(p: &[f64; 2], place: &str) -> crate::Result<()> {
    check_finite(p[0], &format!("{place}[0]"))?;
    check_finite(p[1], &format!("{place}[1]"))
}
