//! Ground-plane geometry: obstacle shapes, nearest points, perception, collision.
