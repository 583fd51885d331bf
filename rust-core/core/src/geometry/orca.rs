//! Optimal reciprocal collision avoidance (ORCA; van den Berg, Guy, Lin and Manocha,
//! "Reciprocal n-body collision avoidance", 2011) between disk agents on the ground plane: each
//! other agent bounds the velocities an agent may take by a half-plane, the agent takes the
//! velocity nearest the one it prefers inside all of them and inside its top speed, and when
//! every agent does the same with half the responsibility, no two disks overlap within the time
//! horizon (for agents that take the velocities they choose).
//!
//! This is the algorithm of the RVO2 library (`Agent::computeNewVelocity` without its obstacle
//! lines, `linearProgram1/2/3`), in `f64` and with nothing but `+ - * /` and square roots, which
//! IEEE 754 rounds correctly everywhere: the same velocities natively and in WebAssembly to the
//! bit. Why not a crate: `dodgy_2d` (the maintained ORCA port) is `f32`, ties its own `glam`
//! version in, and steers round obstacles too, which here is the fuzzy planner's job; the part
//! needed is the 200 lines below. Static obstacles are not lines here: the paper's fuzzy planner
//! keeps avoiding them, and the look-ahead checks both.

use glam::DVec2;

/// Below this, two line directions are taken as parallel (RVO2's `RVO_EPSILON`).
const EPSILON: f64 = 1e-5;

/// Another agent as the avoiding agent sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbour {
    pub position: DVec2,
    pub velocity: DVec2,
    pub radius: f64,
    /// The share of the avoidance the avoiding agent takes on: 0.5 for another agent that
    /// avoids too (ORCA's reciprocity), 1.0 for one that will not (it stands, or ignores us).
    pub responsibility: f64,
}

/// The avoiding agent and what it wants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrcaAgent {
    pub position: DVec2,
    pub velocity: DVec2,
    pub preferred_velocity: DVec2,
    pub radius: f64,
    pub max_speed: f64,
    /// How far ahead the velocities are guaranteed to keep clear, s.
    pub time_horizon_s: f64,
    /// The time step over which an overlap already there is to be resolved, s.
    pub step_s: f64,
}

/// A half-plane of permitted velocities: those on the left of `direction` through `point`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    pub point: DVec2,
    pub direction: DVec2,
}

/// `a x b`, the 2-D cross product.
fn det(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The ORCA half-plane `neighbour` puts on `agent`'s velocity.
pub fn orca_line(agent: &OrcaAgent, neighbour: &Neighbour) -> Line {
    let relative_position = neighbour.position - agent.position;
    let relative_velocity = agent.velocity - neighbour.velocity;
    let dist_sq = relative_position.length_squared();
    let combined_radius = agent.radius + neighbour.radius;
    let combined_radius_sq = combined_radius * combined_radius;
    let (direction, u);
    if dist_sq > combined_radius_sq {
        let inv_horizon = 1.0 / agent.time_horizon_s;
        // From the cut-off centre to the relative velocity.
        let w = relative_velocity - relative_position * inv_horizon;
        let w_length_sq = w.length_squared();
        let dot1 = w.dot(relative_position);
        if dot1 < 0.0 && dot1 * dot1 > combined_radius_sq * w_length_sq {
            // Nearest the cut-off circle.
            let w_length = w_length_sq.sqrt();
            let unit_w = w / w_length;
            direction = DVec2::new(unit_w.y, -unit_w.x);
            u = unit_w * (combined_radius * inv_horizon - w_length);
        } else {
            // Nearest a leg of the cone.
            let leg = (dist_sq - combined_radius_sq).sqrt();
            let p = relative_position;
            direction = if det(p, w) > 0.0 {
                DVec2::new(
                    p.x * leg - p.y * combined_radius,
                    p.x * combined_radius + p.y * leg,
                ) / dist_sq
            } else {
                -DVec2::new(
                    p.x * leg + p.y * combined_radius,
                    -p.x * combined_radius + p.y * leg,
                ) / dist_sq
            };
            u = direction * relative_velocity.dot(direction) - relative_velocity;
        }
    } else {
        // Already overlapping: get apart within one step.
        let inv_step = 1.0 / agent.step_s;
        let w = relative_velocity - relative_position * inv_step;
        let w_length = w.length();
        // Exactly on top of each other with equal velocities: any way apart will do, and the
        // one picked must not depend on anything but the two agents (+x in the agent's frame
        // is arbitrary but the same for both, who then go opposite ways).
        let unit_w = if w_length > 0.0 { w / w_length } else { DVec2::X };
        direction = DVec2::new(unit_w.y, -unit_w.x);
        u = unit_w * (combined_radius * inv_step - w_length);
    }
    Line {
        point: agent.velocity + u * neighbour.responsibility,
        direction,
    }
}

/// The velocity `agent` takes among `neighbours`: the one nearest its preferred velocity that
/// every ORCA half-plane and the top speed allow, or, when the half-planes leave nothing (a
/// dense crowd), the one that violates them least. `lines` is scratch space (cleared).
pub fn orca_velocity(agent: &OrcaAgent, neighbours: &[Neighbour], lines: &mut Vec<Line>) -> DVec2 {
    lines.clear();
    lines.extend(neighbours.iter().map(|n| orca_line(agent, n)));
    let mut result = DVec2::ZERO;
    let failed = linear_program2(
        lines,
        agent.max_speed,
        agent.preferred_velocity,
        false,
        &mut result,
    );
    if failed < lines.len() {
        linear_program3(lines, failed, agent.max_speed, &mut result);
    }
    result
}

/// The optimum on line `line_no` within the disk of `radius`, subject to lines `0..line_no`.
fn linear_program1(
    lines: &[Line],
    line_no: usize,
    radius: f64,
    opt_velocity: DVec2,
    direction_opt: bool,
    result: &mut DVec2,
) -> bool {
    let line = lines[line_no];
    let dot = line.point.dot(line.direction);
    let discriminant = dot * dot + radius * radius - line.point.length_squared();
    if discriminant < 0.0 {
        // The top-speed disk misses the line.
        return false;
    }
    let sqrt_discriminant = discriminant.sqrt();
    let mut t_left = -dot - sqrt_discriminant;
    let mut t_right = -dot + sqrt_discriminant;
    for other in &lines[..line_no] {
        let denominator = det(line.direction, other.direction);
        let numerator = det(other.direction, line.point - other.point);
        if denominator.abs() <= EPSILON {
            // Parallel lines.
            if numerator < 0.0 {
                return false;
            }
            continue;
        }
        let t = numerator / denominator;
        if denominator >= 0.0 {
            t_right = t_right.min(t);
        } else {
            t_left = t_left.max(t);
        }
        if t_left > t_right {
            return false;
        }
    }
    let t = if direction_opt {
        if opt_velocity.dot(line.direction) > 0.0 {
            t_right
        } else {
            t_left
        }
    } else {
        line.direction
            .dot(opt_velocity - line.point)
            .clamp(t_left, t_right)
    };
    *result = line.point + line.direction * t;
    true
}

/// The velocity nearest `opt_velocity` (or, with `direction_opt`, furthest along it) within the
/// disk and on the permitted side of every line; the index of the first line that cannot be
/// met, or `lines.len()` when all are.
fn linear_program2(
    lines: &[Line],
    radius: f64,
    opt_velocity: DVec2,
    direction_opt: bool,
    result: &mut DVec2,
) -> usize {
    *result = if direction_opt {
        // `opt_velocity` is a unit direction here.
        opt_velocity * radius
    } else if opt_velocity.length_squared() > radius * radius {
        opt_velocity.normalize() * radius
    } else {
        opt_velocity
    };
    for (i, line) in lines.iter().enumerate() {
        if det(line.direction, line.point - *result) > 0.0 {
            let kept = *result;
            if !linear_program1(lines, i, radius, opt_velocity, direction_opt, result) {
                *result = kept;
                return i;
            }
        }
    }
    lines.len()
}

/// When no velocity meets every line: the one that minimises the largest violation (the
/// distance past the worst line), from line `begin` on.
fn linear_program3(lines: &[Line], begin: usize, radius: f64, result: &mut DVec2) {
    let mut distance = 0.0;
    let mut projected: Vec<Line> = Vec::with_capacity(lines.len());
    for i in begin..lines.len() {
        let line = lines[i];
        if det(line.direction, line.point - *result) <= distance {
            continue;
        }
        // The result violates line i by more than the worst so far: the velocities that
        // violate the earlier lines no more than line i, projected onto it.
        projected.clear();
        for other in &lines[..i] {
            let determinant = det(line.direction, other.direction);
            let point = if determinant.abs() <= EPSILON {
                if line.direction.dot(other.direction) > 0.0 {
                    // Same direction: line i is the binding one.
                    continue;
                }
                (line.point + other.point) * 0.5
            } else {
                line.point + line.direction * (det(other.direction, line.point - other.point) / determinant)
            };
            projected.push(Line {
                point,
                direction: (other.direction - line.direction).normalize(),
            });
        }
        let kept = *result;
        let inward = DVec2::new(-line.direction.y, line.direction.x);
        if linear_program2(&projected, radius, inward, true, result) < projected.len() {
            // Cannot fail in exact arithmetic; rounding can make it, and the previous result
            // is then the best known.
            *result = kept;
        }
        distance = det(line.direction, line.point - *result);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn agent(position: DVec2, preferred: DVec2) -> OrcaAgent {
        OrcaAgent {
            position,
            velocity: preferred,
            preferred_velocity: preferred,
            radius: 0.3,
            max_speed: 1.5,
            time_horizon_s: 3.0,
            step_s: 0.25,
        }
    }

    fn neighbour_of(a: &OrcaAgent) -> Neighbour {
        Neighbour {
            position: a.position,
            velocity: a.velocity,
            radius: a.radius,
            responsibility: 0.5,
        }
    }

    /// Steps agents with the velocities ORCA gives them and returns the least distance
    /// between any two centres over the run.
    fn simulate(agents: &mut [OrcaAgent], goals: &[DVec2], steps: usize, keep_right_deg: f64) -> f64 {
        let (s, c) = (-keep_right_deg.to_radians()).sin_cos();
        let mut least = f64::INFINITY;
        let mut lines = Vec::new();
        for _ in 0..steps {
            let snapshot: Vec<OrcaAgent> = agents.to_vec();
            for (i, a) in agents.iter_mut().enumerate() {
                let to_goal = goals[i] - a.position;
                let wish = if to_goal.length() > 1.0 {
                    to_goal.normalize()
                } else {
                    to_goal
                };
                a.preferred_velocity = DVec2::new(wish.x * c - wish.y * s, wish.x * s + wish.y * c);
                let neighbours: Vec<Neighbour> = snapshot
                    .iter()
                    .enumerate()
                    .filter(|&(j, o)| j != i && o.position.distance(a.position) < 6.0)
                    .map(|(_, o)| neighbour_of(o))
                    .collect();
                a.velocity = orca_velocity(a, &neighbours, &mut lines);
            }
            for a in agents.iter_mut() {
                a.position += a.velocity * a.step_s;
            }
            for i in 0..agents.len() {
                for j in i + 1..agents.len() {
                    least = least.min(agents[i].position.distance(agents[j].position));
                }
            }
        }
        least
    }

    #[test]
    fn alone_the_preferred_velocity_is_kept_within_the_top_speed() {
        let a = agent(DVec2::ZERO, DVec2::new(1.0, 0.5));
        assert_eq!(orca_velocity(&a, &[], &mut Vec::new()), DVec2::new(1.0, 0.5));
        let fast = OrcaAgent {
            preferred_velocity: DVec2::new(3.0, 4.0),
            ..a
        };
        let v = orca_velocity(&fast, &[], &mut Vec::new());
        assert!((v.length() - 1.5).abs() < 1e-12, "{v}");
        assert!((v.normalize() - DVec2::new(0.6, 0.8)).length() < 1e-12, "{v}");
    }

    #[test]
    fn a_far_neighbour_changes_nothing() {
        let a = agent(DVec2::ZERO, DVec2::new(1.0, 0.0));
        let b = agent(DVec2::new(0.0, 8.0), DVec2::new(1.0, 0.0));
        let v = orca_velocity(&a, &[neighbour_of(&b)], &mut Vec::new());
        assert_eq!(v, DVec2::new(1.0, 0.0));
    }

    #[test]
    fn a_head_on_pair_passes_without_touching() {
        let mut agents = [
            agent(DVec2::new(-5.0, 0.0), DVec2::new(1.0, 0.0)),
            agent(DVec2::new(5.0, 0.0), DVec2::new(-1.0, 0.0)),
        ];
        let goals = [DVec2::new(5.0, 0.0), DVec2::new(-5.0, 0.0)];
        let mut probe = agents;
        simulate(&mut probe, &goals, 20, 0.0);
        // Exactly head-on, both take RVO2's right leg: each passes the other on its right.
        assert!(
            probe[0].position.y < 0.0 && probe[1].position.y > 0.0,
            "{probe:?}"
        );
        let least = simulate(&mut agents, &goals, 80, 0.0);
        assert!(least >= 0.6 - 1e-6, "closest centres {least} m, disks of 0.3 m");
        for (a, g) in agents.iter().zip(goals) {
            assert!(
                a.position.distance(g) < 0.3,
                "{} from its goal",
                a.position.distance(g)
            );
        }
    }

    /// Exactly symmetric, ORCA alone stops the ring half-way, every agent pressing to the
    /// centre (the classic deadlock); turning every wish a few degrees right makes it a vortex
    /// that lets everyone through.
    fn circle(keep_right_deg: f64) -> (f64, usize) {
        let n = 16;
        let mut agents: Vec<OrcaAgent> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                agent(DVec2::new(a.cos(), a.sin()) * 6.0, DVec2::ZERO)
            })
            .collect();
        let goals: Vec<DVec2> = agents.iter().map(|a| -a.position).collect();
        let least = simulate(&mut agents, &goals, 200, keep_right_deg);
        let arrived = agents
            .iter()
            .zip(&goals)
            .filter(|(a, g)| a.position.distance(**g) < 0.5)
            .count();
        (least, arrived)
    }

    #[test]
    fn a_circle_swap_keeps_every_disk_apart_and_keeping_right_lets_it_through() {
        let (least, arrived) = circle(0.0);
        assert!(least >= 0.6 - 1e-3, "closest centres {least} m, disks of 0.3 m");
        assert_eq!(arrived, 0, "the symmetric deadlock");
        let (least, arrived) = circle(10.0);
        assert!(least >= 0.6 - 1e-3, "closest centres {least} m, disks of 0.3 m");
        assert_eq!(arrived, 16, "agents at their goals");
    }

    #[test]
    fn an_overlap_is_pushed_apart() {
        let a = agent(DVec2::ZERO, DVec2::ZERO);
        let b = agent(DVec2::new(0.4, 0.0), DVec2::ZERO);
        let v = orca_velocity(&a, &[neighbour_of(&b)], &mut Vec::new());
        assert!(v.x < 0.0, "moves away from the neighbour on its right: {v}");
        let same = agent(DVec2::ZERO, DVec2::ZERO);
        let v = orca_velocity(&a, &[neighbour_of(&same)], &mut Vec::new());
        assert!(v.is_finite() && v.length() > 0.0, "{v}");
    }

    #[test]
    fn a_neighbour_that_will_not_avoid_gets_the_full_share() {
        let a = agent(DVec2::ZERO, DVec2::new(1.0, 0.0));
        let standing = Neighbour {
            position: DVec2::new(2.0, 0.05),
            velocity: DVec2::ZERO,
            radius: 0.3,
            responsibility: 1.0,
        };
        let half = Neighbour {
            responsibility: 0.5,
            ..standing
        };
        let full = orca_velocity(&a, &[standing], &mut Vec::new());
        let shared = orca_velocity(&a, &[half], &mut Vec::new());
        // The full share turns further from the standing agent's centre.
        let angle = |v: DVec2| v.y.atan2(v.x).abs();
        assert!(angle(full) > angle(shared), "{full} against {shared}");
    }

    #[test]
    fn an_infeasible_crowd_gives_the_least_violating_velocity() {
        // Boxed in on four sides, closing in: no velocity meets every line; the result is
        // still a finite velocity within the top speed.
        let a = agent(DVec2::ZERO, DVec2::new(1.0, 0.0));
        let around: Vec<Neighbour> = [DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y]
            .iter()
            .map(|&d| Neighbour {
                position: d * 0.7,
                velocity: -d,
                radius: 0.3,
                responsibility: 0.5,
            })
            .collect();
        let v = orca_velocity(&a, &around, &mut Vec::new());
        assert!(v.is_finite() && v.length() <= 1.5 + 1e-9, "{v}");
    }
}
