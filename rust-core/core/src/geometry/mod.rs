//! Ground-plane geometry: obstacle shapes, nearest points, perception, collision.
//!
//! Everything is `f64` in metres on the ground plane `[x, y]`; angles at the interfaces are
//! degrees, positive to the left (counter-clockwise seen from above).

pub mod angles;
pub mod convex_polygon;
pub mod nav_field;
pub mod orca;
pub mod oriented_box;
pub mod perception;
pub mod shape;
pub mod sort;
pub mod spatial_grid;
pub mod visibility;

pub use angles::{bearing_deg, wrap_deg};
pub use convex_polygon::{convex_hull, ConvexPolygon};
pub use oriented_box::OrientedBox;
pub use perception::{perceive, perceive_into, Perception, PerceptionSettings, Sighting};
pub use shape::Shape;
pub use spatial_grid::SpatialGrid;
pub use visibility::{inflated_outline, shortest_path, shortest_path_length};
