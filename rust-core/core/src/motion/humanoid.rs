//! Finding the joints locomotion analysis needs (hips, feet, head) in any rig, by name where the
//! names say it and by bind-pose geometry where they do not (CesiumMan's joints are unnamed),
//! and refusing skeletons that are not bipeds (the Fox) with a message that says why; and the
//! leg chains the simulation turns and measures the feet on ([`HumanoidMap::leg_chains`]),
//! also where the feet are IK control bones outside the legs (RobotExpressive, Quaternius).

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

/// One leg as the simulation poses it (`sim/foot_lock.rs`, `sim/foot_skate.rs`): the joints
/// whose rotations place the ankle, from joint 0 (exclusive: its transform is the pose's hips)
/// down to the shin (inclusive), and where the ankle sits in the shin's frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LegChain {
    /// Joints from joint 0 (exclusive) down to the shin (inclusive), parents first; the last
    /// two are the thigh and the shin when there are at least two.
    pub joints: Vec<usize>,
    /// The ankle in the shin's frame, m: the foot joint's bind translation when the foot hangs
    /// from the shin; for a foot control bone elsewhere, where the foot sits in the bind pose.
    pub ankle: glam::Vec3,
    /// The foot joint when it is the shin's child (its rotation turns with the shin); `None`
    /// for a control bone outside the chain.
    pub foot: Option<usize>,
}

impl LegChain {
    /// Whether the chain has a thigh and a shin to turn.
    pub fn has_thigh_and_shin(&self) -> bool {
        self.joints.len() >= 2
    }
}

/// The deforming leg a foot control bone drives must end this close to it: the knee at most
/// this many thigh lengths from the foot's bind position (RobotExpressive: 1.52, Quaternius:
/// 1.10); farther, no leg is taken.
const CONTROL_FOOT_REACH: f32 = 2.0;

impl HumanoidMap {
    /// The leg chains of the two feet, `[left, right]`: the joints from joint 0 down to each
    /// foot's parent when the foot hangs from a thigh and a shin; when it does not (rigs exported with IK
    /// control bones: RobotExpressive's and Quaternius' `Foot.L` are children of the
    /// armature's root, and the leg the mesh follows ends at `LowerLeg.L`), the deforming leg
    /// that ends where the foot is in the bind pose ([`control_foot_leg`]). A foot with neither
    /// gets the chain it has (fewer than two joints: left as animated).
    pub fn leg_chains(&self, skeleton: &Skeleton) -> [LegChain; 2] {
        let own = |foot: usize| {
            let mut joints = Vec::new();
            let mut j = skeleton.joints[foot].parent;
            while let Some(i) = j {
                if i == 0 {
                    break;
                }
                joints.push(i);
                j = skeleton.joints[i].parent;
            }
            joints.reverse();
            LegChain {
                joints,
                ankle: skeleton.joints[foot].bind_translation,
                foot: Some(foot),
            }
        };
        let mut legs = [own(self.left_foot), own(self.right_foot)];
        if legs.iter().any(|l| !l.has_thigh_and_shin()) {
            let world = skeleton.bind_world();
            let feet = [self.left_foot, self.right_foot];
            let found = [0, 1].map(|side| {
                (!legs[side].has_thigh_and_shin())
                    .then(|| control_foot_leg(skeleton, &world, self, feet[side]))
                    .flatten()
            });
            // Both feet on one shin is no leg for either.
            let shins = [0, 1].map(|side| found[side].as_ref().unwrap_or(&legs[side]).joints.last().copied());
            let distinct = shins[0].is_none() || shins[0] != shins[1];
            for (leg, found) in legs.iter_mut().zip(found) {
                if let (true, Some(found)) = (distinct, found) {
                    *leg = found;
                }
            }
        }
        legs
    }
}

/// The deforming leg of a foot control bone `foot` (one without a thigh and shin above it): the
/// shin is the joint nearest the foot in the bind pose among those with a thigh below joint 0
/// that are neither above nor below the foot, that hang from the hips or a joint above them
/// (not from the spine, as arms do: no joint of the chain lies between the hips and the head,
/// nor is the head, above or below it), that stand above the foot, and that are within
/// [`CONTROL_FOOT_REACH`] thigh lengths of it; the ankle is the foot's bind position in that
/// shin's frame (an IK chain's end rests on its target: RobotExpressive's and Quaternius' lie
/// on the shin's axis, and over their walks within 4.6 and 10.5 mm on average of the
/// animated control bone). `None` when no joint qualifies.
fn control_foot_leg(
    skeleton: &Skeleton,
    world: &[(glam::Quat, glam::Vec3)],
    map: &HumanoidMap,
    foot: usize,
) -> Option<LegChain> {
    let joints = &skeleton.joints;
    // Whether `of` is a strict ancestor of `j`.
    let above = |mut j: usize, of: usize| {
        while let Some(p) = joints[j].parent {
            if p == of {
                return true;
            }
            j = p;
        }
        false
    };
    let path = |shin: usize| {
        let mut chain = vec![shin];
        let mut j = joints[shin].parent;
        while let Some(i) = j {
            if i == 0 {
                break;
            }
            chain.push(i);
            j = joints[i].parent;
        }
        chain.reverse();
        chain
    };
    let spine = |j: usize| {
        map.head
            .is_some_and(|head| j == head || above(j, head) || (above(head, j) && above(j, map.hips)))
    };
    let at = world[foot].1;
    let shin = (1..joints.len())
        .filter(|&s| s != foot && !above(foot, s) && !above(s, foot))
        .filter(|&s| joints[s].parent.is_some_and(|t| t != 0))
        .filter(|&s| !path(s).into_iter().any(spine))
        .filter(|&s| {
            let thigh = joints[s].bind_translation.length();
            let gap = (world[s].1 - at).length();
            world[s].1.y > at.y && thigh > 0.0 && gap <= CONTROL_FOOT_REACH * thigh
        })
        .min_by(|&a, &b| {
            let d = |s: usize| (world[s].1 - at).length_squared();
            d(a).total_cmp(&d(b)).then(a.cmp(&b))
        })?;
    let chain = path(shin);
    let (rotation, position) = world[shin];
    let ankle = rotation.inverse() * (at - position);
    ankle.is_finite().then_some(LegChain {
        joints: chain,
        ankle,
        foot: None,
    })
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

    /// A skeleton of `(name, parent, bind translation)` with identity bind rotations.
    fn rig(joints: &[(&str, Option<usize>, [f32; 3])]) -> Skeleton {
        use super::super::skeleton::Joint;
        Skeleton {
            joints: joints
                .iter()
                .map(|&(name, parent, at)| Joint {
                    name: name.to_string(),
                    parent,
                    bind_translation: glam::Vec3::from(at),
                    bind_rotation: glam::Quat::IDENTITY,
                })
                .collect(),
        }
    }

    #[stride_test]
    fn a_foot_under_its_shin_gives_the_chain_from_joint_0() {
        // root -> hips -> thigh -> shin -> foot: the hips are in the chain (joint 0's transform
        // is the pose's hips; the hips' own rotation turns the legs).
        let skeleton = rig(&[
            ("root", None, [0.0, 0.0, 0.0]),
            ("hips", Some(0), [0.0, 0.9, 0.0]),
            ("upperleg.l", Some(1), [0.1, -0.05, 0.0]),
            ("lowerleg.l", Some(2), [0.0, -0.4, 0.0]),
            ("foot.l", Some(3), [0.0, -0.4, 0.0]),
            ("upperleg.r", Some(1), [-0.1, -0.05, 0.0]),
            ("lowerleg.r", Some(5), [0.0, -0.4, 0.0]),
            ("foot.r", Some(6), [0.0, -0.4, 0.0]),
            ("head", Some(1), [0.0, 0.6, 0.0]),
        ]);
        let map = HumanoidMap::find(&skeleton).unwrap();
        let [left, right] = map.leg_chains(&skeleton);
        assert_eq!(left.joints, [1, 2, 3]);
        assert_eq!(right.joints, [1, 5, 6]);
        assert_eq!((left.foot, right.foot), (Some(4), Some(7)));
        assert_eq!(left.ankle, glam::Vec3::new(0.0, -0.4, 0.0));
    }

    /// RobotExpressive's and Quaternius' kind of rig: the feet are IK control bones under the
    /// armature's root, the legs hang from the body above the hips and end at the shins, and
    /// the left hand hangs nearer the left foot (0.38 m) than the knee does (0.46 m).
    fn control_bone_rig() -> Skeleton {
        rig(&[
            ("Root", None, [0.0, 0.0, 0.0]),
            ("Foot.L", Some(0), [0.1, 0.05, 0.1]),
            ("Body", Some(0), [0.0, 0.95, 0.0]),
            ("Hips", Some(2), [0.0, -0.05, 0.0]),
            ("Torso", Some(3), [0.0, 0.3, 0.0]),
            ("Head", Some(4), [0.0, 0.4, 0.0]),
            ("UpperArm.L", Some(4), [0.2, 0.2, 0.0]),
            ("LowerArm.L", Some(6), [0.0, -0.45, 0.0]),
            ("Hand.L", Some(7), [0.0, -0.55, 0.0]),
            ("UpperLeg.L", Some(2), [0.1, -0.05, 0.0]),
            ("LowerLeg.L", Some(9), [0.0, -0.4, 0.0]),
            ("UpperLeg.R", Some(2), [-0.1, -0.05, 0.0]),
            ("LowerLeg.R", Some(11), [0.0, -0.4, 0.0]),
            ("PoleTarget.L", Some(0), [0.1, 0.5, 0.4]),
            ("Foot.R", Some(0), [-0.1, 0.05, -0.1]),
        ])
    }

    #[stride_test]
    fn a_foot_control_bone_outside_the_legs_gets_the_deforming_leg_it_rests_on() {
        let skeleton = control_bone_rig();
        let map = HumanoidMap::find(&skeleton).unwrap();
        assert_eq!((map.left_foot, map.right_foot), (1, 14));
        let [left, right] = map.leg_chains(&skeleton);
        assert_eq!(left.joints, [2, 9, 10], "Body, UpperLeg.L, LowerLeg.L");
        assert_eq!(right.joints, [2, 11, 12], "Body, UpperLeg.R, LowerLeg.R");
        assert_eq!((left.foot, right.foot), (None, None));
        assert!(left.has_thigh_and_shin() && right.has_thigh_and_shin());
        // The ankle is where the foot is in the bind pose, in the shin's frame.
        let world = skeleton.bind_world();
        for (leg, foot) in [(&left, 1), (&right, 14)] {
            let shin = world[*leg.joints.last().unwrap()];
            let ankle = shin.1 + shin.0 * leg.ankle;
            assert!(
                (ankle - world[foot].1).length() < 1e-6,
                "{ankle} vs {}",
                world[foot].1
            );
        }
    }

    #[stride_test]
    fn a_control_bone_with_no_leg_near_it_is_left_without_one() {
        // The same rig with its legs gone: the arms hang by the feet, but hang from the spine.
        let mut skeleton = control_bone_rig();
        skeleton.joints.truncate(9);
        skeleton.joints.push(skeleton.joints[1].clone());
        skeleton.joints[9].name = "Foot.R".into();
        skeleton.joints[9].bind_translation.x = -0.1;
        let map = HumanoidMap::find(&skeleton).unwrap();
        let legs = map.leg_chains(&skeleton);
        assert!(legs.iter().all(|l| !l.has_thigh_and_shin()), "{legs:?}");
    }
}
