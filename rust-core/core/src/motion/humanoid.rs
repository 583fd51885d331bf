//! Finding the joints locomotion analysis needs (hips, feet, head) in any rig, by name where the
//! names say it and by bind-pose geometry where they do not (CesiumMan's joints are unnamed),
//! and refusing skeletons that are not bipeds (the Fox) with a message that says why.

use super::skeleton::Skeleton;

/// The joints of a biped that contact detection and headings use.
#[derive(Debug, Clone, PartialEq)]
pub struct HumanoidMap {
    pub hips: usize,
    pub left_foot: usize,
    pub right_foot: usize,
    pub head: Option<usize>,
    /// Yaw the character faces in the bind pose, radians (0 = +Z, the glTF convention). Taken
    /// from the feet (ankle to toe) when the feet have a child joint; CesiumMan faces +X.
    pub facing: f32,
}

/// Lower-case name with separators removed, for matching `foot.l`, `LeftFoot`, `b_LeftFoot01`.
fn squash(name: &str) -> String {
    name.chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .collect::<String>()
        .to_ascii_lowercase()
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Left,
    Right,
}

fn side_of(name: &str) -> Option<Side> {
    let lower = name.to_ascii_lowercase();
    let squashed = squash(name);
    if squashed.contains("left") {
        return Some(Side::Left);
    }
    if squashed.contains("right") {
        return Some(Side::Right);
    }
    // Suffix/prefix conventions: `foot.l`, `foot_L`, `L_foot`, `LFoot` (CMU `LHipJoint`).
    let ends = |suffixes: &[&str]| suffixes.iter().any(|s| lower.ends_with(s));
    let starts = |prefixes: &[&str]| prefixes.iter().any(|s| lower.starts_with(s));
    if ends(&[".l", "_l", " l", "-l"]) || starts(&["l_", "l.", "l "]) {
        return Some(Side::Left);
    }
    if ends(&[".r", "_r", " r", "-r"]) || starts(&["r_", "r.", "r "]) {
        return Some(Side::Right);
    }
    let first = name.chars().next();
    let second = name.chars().nth(1);
    match (first, second) {
        (Some('L'), Some(c)) if c.is_ascii_uppercase() => Some(Side::Left),
        (Some('R'), Some(c)) if c.is_ascii_uppercase() => Some(Side::Right),
        _ => None,
    }
}

fn is_foot(name: &str) -> bool {
    let s = squash(name);
    (s.contains("foot") || s.contains("ankle")) && !s.contains("end") && !s.contains("ik")
}

impl HumanoidMap {
    /// Finds hips, feet and head, then checks the skeleton is an upright biped.
    pub fn find(skeleton: &Skeleton) -> crate::Result<HumanoidMap> {
        skeleton.validate()?;
        let world = skeleton.bind_world();
        let height = |j: usize| world[j].1.y;
        let depths = skeleton.depths();
        let names: Vec<&str> = skeleton.joints.iter().map(|j| j.name.as_str()).collect();

        let hips = names
            .iter()
            .position(|n| {
                let s = squash(n);
                (s.contains("hips") || s.contains("pelvis") || s == "hip" || s.ends_with("hip01"))
                    && side_of(n).is_none()
            })
            .unwrap_or(0);

        // Feet by name: the shallowest foot-named joint on each side (the ankle, not a toe).
        let pick = |side: Side| {
            (0..names.len())
                .filter(|&i| is_foot(names[i]) && side_of(names[i]) == Some(side))
                .min_by_key(|&i| (depths[i], i))
        };
        let (mut left, mut right) = (pick(Side::Left), pick(Side::Right));
        let hips_height = height(hips);
        let children = skeleton.children();
        let lowest = (0..names.len()).map(height).fold(f32::INFINITY, f32::min);
        let facing_of = |a: usize, b: usize| -> f32 {
            // Ankle-to-toe direction of both feet, averaged; +Z when the feet have no child.
            let mut fwd = glam::Vec3::ZERO;
            for foot in [a, b] {
                if let Some(&toe) = children[foot].first() {
                    fwd += world[toe].1 - world[foot].1;
                }
            }
            if fwd.x * fwd.x + fwd.z * fwd.z > 1e-8 {
                // libm, as in `heading::yaw_of`: the same bits natively and in WebAssembly.
                libm::atan2f(fwd.x, fwd.z)
            } else {
                0.0
            }
        };
        let mut facing = 0.0;
        if left.is_none() || right.is_none() {
            // Geometry: the two leg branches below the hips; on each, the shallowest joint below a
            // quarter of the hips' height is the ankle. Which is left follows from the facing.
            let branch = |mut j: usize| {
                while let Some(p) = skeleton.joints[j].parent {
                    if p == hips {
                        return Some(j);
                    }
                    j = p;
                }
                None
            };
            let mut ankles: Vec<(usize, usize)> = Vec::new(); // (branch, ankle)
            for i in 0..names.len() {
                if i == hips || height(i) - lowest >= 0.25 * (hips_height - lowest) {
                    continue;
                }
                let Some(b) = branch(i) else { continue };
                match ankles.iter_mut().find(|(br, _)| *br == b) {
                    Some(entry) => {
                        if (depths[i], i) < (depths[entry.1], entry.1) {
                            entry.1 = i;
                        }
                    }
                    None => ankles.push((b, i)),
                }
            }
            if ankles.len() >= 2 {
                crate::geometry::sort::sort_by(&mut ankles, |a, b| {
                    height(a.1).total_cmp(&height(b.1)).then(a.1.cmp(&b.1))
                });
                let (a, b) = (ankles[0].1, ankles[1].1);
                facing = facing_of(a, b);
                // Left of a character facing yaw f is the direction yaw f + 90 degrees.
                let left_dir = glam::Vec3::new(
                    libm::sinf(facing + std::f32::consts::FRAC_PI_2),
                    0.0,
                    libm::cosf(facing + std::f32::consts::FRAC_PI_2),
                );
                let a_is_left = (world[a].1 - world[b].1).dot(left_dir) > 0.0;
                let (l, r) = if a_is_left { (a, b) } else { (b, a) };
                left = left.or(Some(l));
                right = right.or(Some(r));
            }
        } else if let (Some(l), Some(r)) = (left, right) {
            facing = facing_of(l, r);
        }
        let head = names
            .iter()
            .position(|n| squash(n).contains("head") && !squash(n).contains("end"));
        let mut missing = Vec::new();
        if left.is_none() {
            missing
                .push("a left foot (a joint named like 'foot.l'/'LeftFoot', or a low joint on the +X side)");
        }
        if right.is_none() {
            missing.push(
                "a right foot (a joint named like 'foot.r'/'RightFoot', or a low joint on the -X side)",
            );
        }
        let (Some(left_foot), Some(right_foot)) = (left, right) else {
            crate::bail!("not a humanoid skeleton: missing {}", missing.join(" and "));
        };
        let map = HumanoidMap {
            hips,
            left_foot,
            right_foot,
            head,
            facing,
        };
        map.check_biped(skeleton, &world)?;
        Ok(map)
    }

    /// An upright biped has its hips clearly above its feet and its head (when it has one)
    /// clearly above its hips, and no other limb (front legs) reaching the ground.
    fn check_biped(&self, skeleton: &Skeleton, world: &[(glam::Quat, glam::Vec3)]) -> crate::Result<()> {
        let name = |j: usize| skeleton.joints[j].name.as_str();
        let foot_y = world[self.left_foot].1.y.min(world[self.right_foot].1.y);
        let leg = world[self.hips].1.y - foot_y;
        if leg.is_nan() || leg <= 1e-4 {
            crate::bail!(
                "not a humanoid skeleton: hips '{}' are not above the feet '{}'/'{}' in the bind pose",
                name(self.hips),
                name(self.left_foot),
                name(self.right_foot)
            );
        }
        if let Some(head) = self.head {
            let above = world[head].1.y - world[self.hips].1.y;
            if above < 0.3 * leg {
                crate::bail!(
                    "not a humanoid skeleton (a quadruped?): head '{}' is {:.2} leg lengths above the hips '{}', \
                     an upright biped needs at least 0.3",
                    name(head),
                    above / leg,
                    name(self.hips)
                );
            }
        }
        for (i, joint) in skeleton.joints.iter().enumerate() {
            let s = squash(&joint.name);
            let is_hand = s.contains("hand") || s.contains("wrist") || s.contains("forearm");
            if is_hand && world[i].1.y - foot_y < 0.15 * leg {
                crate::bail!(
                    "not a humanoid skeleton (a quadruped?): '{}' reaches the ground like a foot in the bind pose",
                    joint.name
                );
            }
        }
        Ok(())
    }

    /// Leg length: hips height above the lower foot in the bind pose, metres.
    pub fn leg_length(&self, skeleton: &Skeleton) -> f32 {
        let world = skeleton.bind_world();
        world[self.hips].1.y - world[self.left_foot].1.y.min(world[self.right_foot].1.y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn sides_from_common_conventions() {
        assert_eq!(side_of("foot.l"), Some(Side::Left));
        assert_eq!(side_of("RightAnkle"), Some(Side::Right));
        assert_eq!(side_of("b_LeftFoot01_017"), Some(Side::Left));
        assert_eq!(side_of("LHipJoint"), Some(Side::Left));
        assert_eq!(side_of("Foot.R"), Some(Side::Right));
        assert_eq!(side_of("hips"), None);
        assert_eq!(side_of("Hips"), None);
    }
}
