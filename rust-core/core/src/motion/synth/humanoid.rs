//! The default character's skeleton: 21 joints with conventional names, every bind rotation
//! the identity (so a bind translation is also the bone's direction in the world), the
//! character standing on the ground at the origin facing +Z with +Y up (glTF conventions).
//! Its left side is +X.

use glam::{DVec3, Quat, Vec3};

use crate::motion::skeleton::{Joint, Skeleton};

/// Joint indices of [`humanoid_skeleton`], in its topological order.
pub mod joint {
    pub const HIPS: usize = 0;
    pub const SPINE: usize = 1;
    pub const CHEST: usize = 2;
    pub const NECK: usize = 3;
    pub const HEAD: usize = 4;
    pub const LEFT_SHOULDER: usize = 5;
    pub const LEFT_UPPER_ARM: usize = 6;
    pub const LEFT_LOWER_ARM: usize = 7;
    pub const LEFT_HAND: usize = 8;
    pub const RIGHT_SHOULDER: usize = 9;
    pub const RIGHT_UPPER_ARM: usize = 10;
    pub const RIGHT_LOWER_ARM: usize = 11;
    pub const RIGHT_HAND: usize = 12;
    pub const LEFT_UPPER_LEG: usize = 13;
    pub const LEFT_LOWER_LEG: usize = 14;
    pub const LEFT_FOOT: usize = 15;
    pub const LEFT_TOES: usize = 16;
    pub const RIGHT_UPPER_LEG: usize = 17;
    pub const RIGHT_LOWER_LEG: usize = 18;
    pub const RIGHT_FOOT: usize = 19;
    pub const RIGHT_TOES: usize = 20;
    pub const COUNT: usize = 21;
}

/// Which leg (or arm): indices into per-side arrays are `Side::Left as usize` etc.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Left = 0,
    Right = 1,
}

impl Side {
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// +1 for the left side (+X), -1 for the right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    pub fn upper_leg(self) -> usize {
        [joint::LEFT_UPPER_LEG, joint::RIGHT_UPPER_LEG][self as usize]
    }
    pub fn lower_leg(self) -> usize {
        [joint::LEFT_LOWER_LEG, joint::RIGHT_LOWER_LEG][self as usize]
    }
    pub fn foot(self) -> usize {
        [joint::LEFT_FOOT, joint::RIGHT_FOOT][self as usize]
    }
    pub fn toes(self) -> usize {
        [joint::LEFT_TOES, joint::RIGHT_TOES][self as usize]
    }
    pub fn shoulder(self) -> usize {
        [joint::LEFT_SHOULDER, joint::RIGHT_SHOULDER][self as usize]
    }
    pub fn upper_arm(self) -> usize {
        [joint::LEFT_UPPER_ARM, joint::RIGHT_UPPER_ARM][self as usize]
    }
    pub fn lower_arm(self) -> usize {
        [joint::LEFT_LOWER_ARM, joint::RIGHT_LOWER_ARM][self as usize]
    }
    pub fn hand(self) -> usize {
        [joint::LEFT_HAND, joint::RIGHT_HAND][self as usize]
    }
}

/// Bind-pose hip height above the ground (m).
pub const HIPS_HEIGHT: f64 = 0.95;
/// Thigh length: hip joint to knee (m).
pub const THIGH_LENGTH: f64 = 0.42;
/// Shin length: knee to ankle (m).
pub const SHIN_LENGTH: f64 = 0.42;
/// Height of the ankle joint above the ground with the foot flat (m).
pub const ANKLE_HEIGHT: f64 = 0.08;
/// Half the distance between the hip joints (m).
pub const HIP_HALF_WIDTH: f64 = 0.09;
/// Hip joint below the hips (root) joint (m).
pub const HIP_DROP: f64 = 0.03;
/// Toes joint (the ball of the foot, the pivot of heel-off) relative to the ankle.
pub const BALL_FROM_ANKLE: DVec3 = DVec3::new(0.0, -0.05, 0.13);
/// The heel's sole point (the pivot of a heel strike) relative to the ankle.
pub const HEEL_FROM_ANKLE: DVec3 = DVec3::new(0.0, -ANKLE_HEIGHT, -0.05);

/// Bind positions in the world (m), parents given by index; the names follow the usual
/// humanoid convention (hips as root, spine, chest, neck, head, then the limbs).
const JOINTS: [(&str, Option<usize>, [f64; 3]); joint::COUNT] = [
    ("hips", None, [0.0, HIPS_HEIGHT, 0.0]),
    ("spine", Some(joint::HIPS), [0.0, 1.05, 0.0]),
    ("chest", Some(joint::SPINE), [0.0, 1.20, 0.0]),
    ("neck", Some(joint::CHEST), [0.0, 1.45, 0.0]),
    ("head", Some(joint::NECK), [0.0, 1.55, 0.0]),
    ("left_shoulder", Some(joint::CHEST), [0.04, 1.41, 0.0]),
    ("left_upper_arm", Some(joint::LEFT_SHOULDER), [0.19, 1.41, 0.0]),
    ("left_lower_arm", Some(joint::LEFT_UPPER_ARM), [0.215, 1.13, 0.0]),
    ("left_hand", Some(joint::LEFT_LOWER_ARM), [0.235, 0.88, 0.0]),
    ("right_shoulder", Some(joint::CHEST), [-0.04, 1.41, 0.0]),
    ("right_upper_arm", Some(joint::RIGHT_SHOULDER), [-0.19, 1.41, 0.0]),
    (
        "right_lower_arm",
        Some(joint::RIGHT_UPPER_ARM),
        [-0.215, 1.13, 0.0],
    ),
    ("right_hand", Some(joint::RIGHT_LOWER_ARM), [-0.235, 0.88, 0.0]),
    (
        "left_upper_leg",
        Some(joint::HIPS),
        [HIP_HALF_WIDTH, HIPS_HEIGHT - HIP_DROP, 0.0],
    ),
    (
        "left_lower_leg",
        Some(joint::LEFT_UPPER_LEG),
        [HIP_HALF_WIDTH, ANKLE_HEIGHT + SHIN_LENGTH, 0.0],
    ),
    (
        "left_foot",
        Some(joint::LEFT_LOWER_LEG),
        [HIP_HALF_WIDTH, ANKLE_HEIGHT, 0.0],
    ),
    (
        "left_toes",
        Some(joint::LEFT_FOOT),
        [
            HIP_HALF_WIDTH,
            ANKLE_HEIGHT + BALL_FROM_ANKLE.y,
            BALL_FROM_ANKLE.z,
        ],
    ),
    (
        "right_upper_leg",
        Some(joint::HIPS),
        [-HIP_HALF_WIDTH, HIPS_HEIGHT - HIP_DROP, 0.0],
    ),
    (
        "right_lower_leg",
        Some(joint::RIGHT_UPPER_LEG),
        [-HIP_HALF_WIDTH, ANKLE_HEIGHT + SHIN_LENGTH, 0.0],
    ),
    (
        "right_foot",
        Some(joint::RIGHT_LOWER_LEG),
        [-HIP_HALF_WIDTH, ANKLE_HEIGHT, 0.0],
    ),
    (
        "right_toes",
        Some(joint::RIGHT_FOOT),
        [
            -HIP_HALF_WIDTH,
            ANKLE_HEIGHT + BALL_FROM_ANKLE.y,
            BALL_FROM_ANKLE.z,
        ],
    ),
];

/// World-space bind position of every joint.
pub fn bind_world_positions() -> Vec<Vec3> {
    JOINTS
        .iter()
        .map(|(_, _, p)| DVec3::from_array(*p).as_vec3())
        .collect()
}

/// The default character's skeleton (bind rotations all identity).
pub fn humanoid_skeleton() -> Skeleton {
    let world = bind_world_positions();
    let joints = JOINTS
        .iter()
        .enumerate()
        .map(|(i, (name, parent, _))| Joint {
            name: (*name).to_string(),
            parent: *parent,
            bind_translation: match parent {
                Some(p) => world[i] - world[*p],
                None => world[i],
            },
            bind_rotation: Quat::IDENTITY,
        })
        .collect();
    Skeleton { joints }
}

/// World transforms (position, rotation) of every joint from local rotations and translations
/// given in skeleton order. Parents come before children, so one forward pass suffices.
pub fn world_transforms(skeleton: &Skeleton, rotations: &[Quat], translations: &[Vec3]) -> Vec<(Vec3, Quat)> {
    let mut world: Vec<(Vec3, Quat)> = Vec::with_capacity(skeleton.len());
    for (i, joint) in skeleton.joints.iter().enumerate() {
        let local = (translations[i], rotations[i]);
        let transform = match joint.parent {
            Some(p) if p < world.len() => {
                let (pp, pr) = world[p];
                (pp + pr * local.0, (pr * local.1).normalize())
            }
            _ => local,
        };
        world.push(transform);
    }
    world
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn skeleton_has_conventional_joints_in_topological_order() {
        let skeleton = humanoid_skeleton();
        assert!((20..=25).contains(&skeleton.len()), "{} joints", skeleton.len());
        skeleton.validate().unwrap();
        assert_eq!(skeleton.joints[0].name, "hips");
        for name in [
            "spine",
            "chest",
            "neck",
            "head",
            "left_shoulder",
            "right_upper_arm",
            "left_lower_arm",
            "right_hand",
            "left_upper_leg",
            "right_lower_leg",
            "left_foot",
            "right_toes",
        ] {
            assert!(skeleton.index_of(name).is_some(), "missing {name}");
        }
        for side in Side::BOTH {
            assert_eq!(skeleton.joints[side.foot()].parent, Some(side.lower_leg()));
        }
    }

    #[stride_test]
    fn bind_pose_forward_kinematics_reproduces_the_bind_positions() {
        let skeleton = humanoid_skeleton();
        let rotations: Vec<Quat> = skeleton.joints.iter().map(|j| j.bind_rotation).collect();
        let translations: Vec<Vec3> = skeleton.joints.iter().map(|j| j.bind_translation).collect();
        let world = world_transforms(&skeleton, &rotations, &translations);
        for (w, expected) in world.iter().zip(bind_world_positions()) {
            assert!((w.0 - expected).length() < 1e-6);
        }
        // The left side is +X when facing +Z.
        assert!(world[joint::LEFT_HAND].0.x > 0.0);
        assert!(world[joint::LEFT_TOES].0.z > world[joint::LEFT_FOOT].0.z);
    }
}
