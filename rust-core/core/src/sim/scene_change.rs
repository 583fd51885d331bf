//! What an edit of the scene means to a running simulation.

/// What an edited scene changed, as [`super::world::World::apply_scene`] (and the point
/// agent's) applied it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneChange {
    /// The same scene: nothing was done.
    Unchanged,
    /// Only goals moved: the agents whose goals moved walk on towards their new ones.
    Goals,
    /// The obstacles changed (and perhaps goals): every agent walks on from where it is, with
    /// fields and stuck monitors rebuilt for the new layout.
    Obstacles,
    /// A start, the crowd, the seed or the planner settings changed: the walk starts again
    /// from the scene's starts, at time 0.
    Restart,
}

impl SceneChange {
    pub fn as_str(self) -> &'static str {
        match self {
            SceneChange::Unchanged => "unchanged",
            SceneChange::Goals => "goals",
            SceneChange::Obstacles => "obstacles",
            SceneChange::Restart => "restart",
        }
    }
}
