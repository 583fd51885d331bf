//! The reinforcement-learned animation controller (paper §3.2.2-3.2.3).
