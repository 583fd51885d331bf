//! A joint hierarchy with its bind pose: the contract between importers, the motion
//! synthesiser, the database and the front end (which maps joints to three.js bones by name).

use glam::{Quat, Vec3};
use serde::Serialize;
use serde_json::Value;

use crate::io::json_path::JsonPath;
use crate::io::json_reader::{FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};

/// One joint: its name, its parent (an index into [`Skeleton::joints`], always smaller than
/// the joint's own index) and its local bind transform relative to the parent.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Joint {
    pub name: String,
    pub parent: Option<usize>,
    pub bind_translation: Vec3,
    pub bind_rotation: Quat,
}

/// Joints in topological order (parents before children); joint 0 is the root (hips).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Skeleton {
    pub joints: Vec<Joint>,
}

impl FromJson for Joint {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::new(value, at)?;
        Ok(Joint {
            name: o.field("name")?,
            parent: o.field_or_default("parent")?,
            bind_translation: o.field("bind_translation")?,
            bind_rotation: o.field("bind_rotation")?,
        })
    }
}

impl FromJson for Skeleton {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        Ok(Skeleton {
            joints: JsonObject::new(value, at)?.field("joints")?,
        })
    }
}

impl Skeleton {
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Depth of each joint in the hierarchy (root = 0).
    pub fn depths(&self) -> Vec<usize> {
        let mut depth = vec![0usize; self.joints.len()];
        for (i, joint) in self.joints.iter().enumerate() {
            if let Some(p) = joint.parent {
                depth[i] = depth[p] + 1;
            }
        }
        depth
    }

    /// Children of every joint, in joint order.
    pub fn children(&self) -> Vec<Vec<usize>> {
        let mut children = vec![Vec::new(); self.joints.len()];
        for (i, joint) in self.joints.iter().enumerate() {
            if let Some(p) = joint.parent {
                children[p].push(i);
            }
        }
        children
    }

    /// Length of the bone from each joint's parent to the joint (0 for the root), metres.
    pub fn bone_lengths(&self) -> Vec<f32> {
        self.joints
            .iter()
            .map(|j| {
                if j.parent.is_some() {
                    j.bind_translation.length()
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// World-space bind transform (rotation, position) of every joint.
    pub fn bind_world(&self) -> Vec<(Quat, Vec3)> {
        let mut world: Vec<(Quat, Vec3)> = Vec::with_capacity(self.joints.len());
        for joint in &self.joints {
            let local = (joint.bind_rotation, joint.bind_translation);
            let w = match joint.parent {
                Some(p) => {
                    let (pr, pt) = world[p];
                    ((pr * local.0).normalize(), pt + pr * local.1)
                }
                None => local,
            };
            world.push(w);
        }
        world
    }

    /// Checks the invariants the rest of the core relies on.
    pub fn validate(&self) -> crate::Result<()> {
        if self.joints.is_empty() {
            crate::bail!("skeleton has no joints");
        }
        for (i, joint) in self.joints.iter().enumerate() {
            match joint.parent {
                None if i != 0 => {
                    crate::bail!("joint {i} ({}) has no parent but is not the root", joint.name)
                }
                Some(p) if p >= i => {
                    crate::bail!(
                        "joint {i} ({}) has parent {p}, which does not come before it",
                        joint.name
                    )
                }
                _ => {}
            }
            if !(joint.bind_translation.is_finite() && joint.bind_rotation.is_finite()) {
                crate::bail!("joint {i} ({}) has a non-finite bind transform", joint.name);
            }
        }
        Ok(())
    }
}

impl ToJson for Joint {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("name", &self.name);
        w.field("parent", &self.parent);
        w.field("bind_translation", &self.bind_translation);
        w.field("bind_rotation", &self.bind_rotation);
        w.end_object();
    }
}

impl ToJson for Skeleton {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("joints", &self.joints);
        w.end_object();
    }
}
