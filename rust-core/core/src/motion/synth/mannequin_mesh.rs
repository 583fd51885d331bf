//! The default character's skinned mesh: a low-poly mannequin of tapered, elliptical capsules
//! swept along the bones in the bind pose. Neighbouring capsules overlap at the joints, and
//! their vertices near a joint are shared half and half with the neighbouring bone (smoothly
//! blended over a quarter of the bone), so bending a joint deforms the surface instead of
//! opening a gap. An orange visor on the face shows where the character faces (+Z).

use glam::Vec3;

use super::humanoid::{bind_world_positions, joint, Side};
use crate::io::glb_writer::{MeshMaterial, MeshPrimitive, SkinnedMesh};

/// Sides of every capsule and rings on its body and on each cap.
const SIDES: usize = 10;
const BODY_RINGS: usize = 5;
const CAP_RINGS: usize = 2;
/// Fraction of a bone over which its ends blend into the neighbouring bones.
const BLEND_ZONE: f32 = 0.25;

const BODY: usize = 0;
const DARK: usize = 1;
const MARKER: usize = 2;

/// One capsule: from `start` to `end`, radii (across `side`, across the other axis) at each
/// end, skinned to `joint` and blended into `blend_start` / `blend_end` near the ends.
struct Capsule {
    joint: usize,
    start: Vec3,
    end: Vec3,
    radius_start: (f32, f32),
    radius_end: (f32, f32),
    side: Vec3,
    material: usize,
    blend_start: Option<usize>,
    blend_end: Option<usize>,
}

fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

fn capsules() -> Vec<Capsule> {
    let p = bind_world_positions();
    let x = Vec3::X;
    let mut list = vec![
        Capsule {
            joint: joint::HIPS,
            start: Vec3::new(0.0, 0.87, 0.0),
            end: p[joint::SPINE],
            radius_start: (0.15, 0.10),
            radius_end: (0.14, 0.095),
            side: x,
            material: DARK,
            blend_start: None,
            blend_end: Some(joint::SPINE),
        },
        Capsule {
            joint: joint::SPINE,
            start: p[joint::SPINE],
            end: p[joint::CHEST],
            radius_start: (0.135, 0.095),
            radius_end: (0.145, 0.10),
            side: x,
            material: BODY,
            blend_start: Some(joint::HIPS),
            blend_end: Some(joint::CHEST),
        },
        Capsule {
            joint: joint::CHEST,
            start: p[joint::CHEST],
            end: Vec3::new(0.0, 1.40, 0.0),
            radius_start: (0.15, 0.105),
            radius_end: (0.16, 0.10),
            side: x,
            material: BODY,
            blend_start: Some(joint::SPINE),
            blend_end: None,
        },
        Capsule {
            joint: joint::NECK,
            start: p[joint::NECK] - Vec3::new(0.0, 0.03, 0.0),
            end: p[joint::HEAD] + Vec3::new(0.0, 0.02, 0.0),
            radius_start: (0.05, 0.05),
            radius_end: (0.045, 0.045),
            side: x,
            material: DARK,
            blend_start: Some(joint::CHEST),
            blend_end: Some(joint::HEAD),
        },
        Capsule {
            joint: joint::HEAD,
            start: Vec3::new(0.0, 1.62, 0.005),
            end: Vec3::new(0.0, 1.70, 0.005),
            radius_start: (0.085, 0.095),
            radius_end: (0.085, 0.095),
            side: x,
            material: BODY,
            blend_start: None,
            blend_end: None,
        },
        // The visor: a flat capsule across the face, at eye height, in front.
        Capsule {
            joint: joint::HEAD,
            start: Vec3::new(-0.045, 1.67, 0.085),
            end: Vec3::new(0.045, 1.67, 0.085),
            radius_start: (0.022, 0.02),
            radius_end: (0.022, 0.02),
            side: Vec3::Y,
            material: MARKER,
            blend_start: None,
            blend_end: None,
        },
    ];
    for side in Side::BOTH {
        let s = side.sign() as f32;
        let ankle = p[side.foot()];
        let ball = p[side.toes()];
        list.extend([
            Capsule {
                joint: side.shoulder(),
                start: p[side.shoulder()],
                end: p[side.upper_arm()],
                radius_start: (0.06, 0.06),
                radius_end: (0.055, 0.055),
                side: Vec3::Y,
                material: BODY,
                blend_start: Some(joint::CHEST),
                blend_end: Some(side.upper_arm()),
            },
            Capsule {
                joint: side.upper_arm(),
                start: p[side.upper_arm()],
                end: p[side.lower_arm()],
                radius_start: (0.05, 0.05),
                radius_end: (0.04, 0.04),
                side: x,
                material: BODY,
                blend_start: Some(side.shoulder()),
                blend_end: Some(side.lower_arm()),
            },
            Capsule {
                joint: side.lower_arm(),
                start: p[side.lower_arm()],
                end: p[side.hand()],
                radius_start: (0.038, 0.038),
                radius_end: (0.03, 0.03),
                side: x,
                material: BODY,
                blend_start: Some(side.upper_arm()),
                blend_end: Some(side.hand()),
            },
            Capsule {
                joint: side.hand(),
                start: p[side.hand()] - Vec3::new(0.0, 0.03, 0.0),
                end: p[side.hand()] + Vec3::new(s * 0.005, -0.13, 0.0),
                radius_start: (0.022, 0.04),
                radius_end: (0.018, 0.035),
                side: x,
                material: DARK,
                blend_start: Some(side.lower_arm()),
                blend_end: None,
            },
            Capsule {
                joint: side.upper_leg(),
                start: p[side.upper_leg()],
                end: p[side.lower_leg()],
                radius_start: (0.085, 0.09),
                radius_end: (0.055, 0.055),
                side: x,
                material: BODY,
                blend_start: Some(joint::HIPS),
                blend_end: Some(side.lower_leg()),
            },
            Capsule {
                joint: side.lower_leg(),
                start: p[side.lower_leg()],
                end: ankle,
                radius_start: (0.05, 0.052),
                radius_end: (0.035, 0.035),
                side: x,
                material: BODY,
                blend_start: Some(side.upper_leg()),
                blend_end: Some(side.foot()),
            },
            Capsule {
                joint: side.foot(),
                start: Vec3::new(ankle.x, 0.04, -0.04),
                end: Vec3::new(ankle.x, 0.035, ball.z),
                radius_start: (0.04, 0.04),
                radius_end: (0.045, 0.035),
                side: x,
                material: DARK,
                blend_start: None,
                blend_end: Some(side.toes()),
            },
            Capsule {
                joint: side.toes(),
                start: Vec3::new(ankle.x, 0.03, ball.z),
                end: Vec3::new(ankle.x, 0.025, ball.z + 0.06),
                radius_start: (0.043, 0.03),
                radius_end: (0.04, 0.025),
                side: x,
                material: DARK,
                blend_start: Some(side.foot()),
                blend_end: None,
            },
        ]);
    }
    list
}

/// Joint indices and weights of a vertex `along` (fraction of the bone from its start; the
/// caps lie outside 0..1), the weight summing to exactly 1.
fn skin_weights(capsule: &Capsule, along: f32) -> ([u16; 4], [f32; 4]) {
    let w_start = match capsule.blend_start {
        Some(_) => 0.5 * (1.0 - smoothstep(along / BLEND_ZONE)),
        None => 0.0,
    };
    let w_end = match capsule.blend_end {
        Some(_) => 0.5 * smoothstep((along - (1.0 - BLEND_ZONE)) / BLEND_ZONE),
        None => 0.0,
    };
    let own = 1.0 - w_start - w_end;
    // Influences with weight, heaviest first; unused slots are joint 0 with weight 0 (glTF
    // wants a zero joint index wherever the weight is zero).
    let mut influences: Vec<(u16, f32)> = [
        (Some(capsule.joint), own),
        (capsule.blend_start, w_start),
        (capsule.blend_end, w_end),
    ]
    .into_iter()
    .filter_map(|(j, w)| j.filter(|_| w > 0.0).map(|j| (j as u16, w)))
    .collect();
    crate::geometry::sort::sort_by(&mut influences, |a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut joints = [0u16; 4];
    let mut weights = [0f32; 4];
    for (slot, (j, w)) in influences.into_iter().enumerate() {
        joints[slot] = j;
        weights[slot] = w;
    }
    (joints, weights)
}

/// The mannequin: one vertex set shared by three primitives (body, dark parts, visor).
pub fn mannequin_mesh() -> SkinnedMesh {
    let mut positions = Vec::new();
    let mut joints = Vec::new();
    let mut weights = Vec::new();
    let mut indices: [Vec<u32>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    for capsule in capsules() {
        let axis = capsule.end - capsule.start;
        let length = axis.length().max(1e-4);
        let u = axis / length;
        let side = (capsule.side - u * capsule.side.dot(u)).normalize_or(u.any_orthonormal_vector());
        let other = u.cross(side);
        let base = positions.len() as u32;
        // Rings from the start pole to the end pole: (centre offset along the bone in
        // metres, radius scale, which end's radii).
        let mut rings: Vec<(f32, f32, f32)> = Vec::new();
        let cap_start = 0.5 * (capsule.radius_start.0 + capsule.radius_start.1);
        let cap_end = 0.5 * (capsule.radius_end.0 + capsule.radius_end.1);
        for i in 1..=CAP_RINGS {
            let theta = std::f32::consts::FRAC_PI_2 * i as f32 / (CAP_RINGS + 1) as f32;
            rings.push((-cap_start * libm::cosf(theta), libm::sinf(theta), 0.0));
        }
        for i in 0..BODY_RINGS {
            let s = i as f32 / (BODY_RINGS - 1) as f32;
            rings.push((s * length, 1.0, s));
        }
        for i in (1..=CAP_RINGS).rev() {
            let theta = std::f32::consts::FRAC_PI_2 * i as f32 / (CAP_RINGS + 1) as f32;
            rings.push((length + cap_end * libm::cosf(theta), libm::sinf(theta), 1.0));
        }
        let mut push_vertex = |p: Vec3, along_m: f32| {
            let (j, w) = skin_weights(&capsule, along_m / length);
            positions.push(p);
            joints.push(j);
            weights.push(w);
        };
        push_vertex(capsule.start - u * cap_start, -cap_start);
        for &(along, scale, s) in &rings {
            let r_side = capsule.radius_start.0 + (capsule.radius_end.0 - capsule.radius_start.0) * s;
            let r_other = capsule.radius_start.1 + (capsule.radius_end.1 - capsule.radius_start.1) * s;
            for k in 0..SIDES {
                let phi = std::f32::consts::TAU * k as f32 / SIDES as f32;
                let p = capsule.start
                    + u * along
                    + scale * (side * (r_side * libm::cosf(phi)) + other * (r_other * libm::sinf(phi)));
                push_vertex(p, along);
            }
        }
        push_vertex(capsule.end + u * cap_end, length + cap_end);
        // Triangles, counter-clockwise seen from outside (the frame side, other, u is
        // right-handed, rings run from start to end).
        let out = &mut indices[capsule.material];
        let ring = |r: usize, k: usize| base + 1 + (r * SIDES + k % SIDES) as u32;
        let last_pole = base + 1 + (rings.len() * SIDES) as u32;
        for k in 0..SIDES {
            out.extend([base, ring(0, k + 1), ring(0, k)]);
            for r in 0..rings.len() - 1 {
                out.extend([ring(r, k), ring(r, k + 1), ring(r + 1, k + 1)]);
                out.extend([ring(r, k), ring(r + 1, k + 1), ring(r + 1, k)]);
            }
            let r = rings.len() - 1;
            out.extend([last_pole, ring(r, k), ring(r, k + 1)]);
        }
    }
    let normals = vertex_normals(&positions, &indices);
    let materials = vec![
        MeshMaterial {
            name: "body".into(),
            base_color: [0.78, 0.80, 0.84, 1.0],
            metallic: 0.0,
            roughness: 0.55,
        },
        MeshMaterial {
            name: "dark".into(),
            base_color: [0.20, 0.23, 0.28, 1.0],
            metallic: 0.0,
            roughness: 0.7,
        },
        MeshMaterial {
            name: "face_marker".into(),
            base_color: [1.0, 0.45, 0.08, 1.0],
            metallic: 0.0,
            roughness: 0.4,
        },
    ];
    let primitives = indices
        .into_iter()
        .enumerate()
        .map(|(material, indices)| MeshPrimitive { material, indices })
        .collect();
    SkinnedMesh {
        name: "mannequin".into(),
        positions,
        normals,
        joints,
        weights,
        primitives,
        materials,
    }
}

/// Area-weighted vertex normals (each capsule's vertices are its own, so normals are smooth
/// within a capsule and its silhouette stays round).
fn vertex_normals(positions: &[Vec3], indices: &[Vec<u32>]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for tri in indices.iter().flat_map(|list| list.chunks_exact(3)) {
        let [a, b, c] = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
        let n = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        for i in [a, b, c] {
            normals[i] += n;
        }
    }
    normals.iter().map(|n| n.normalize_or(Vec3::Y)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn weights_sum_to_one_and_reference_real_joints() {
        let mesh = mannequin_mesh();
        assert_eq!(mesh.positions.len(), mesh.weights.len());
        for (j, w) in mesh.joints.iter().zip(&mesh.weights) {
            crate::assert_approx!(w.iter().sum::<f32>(), 1.0, 1e-6);
            assert!(w.iter().all(|x| (0.0..=1.0).contains(x)));
            assert!(j.iter().all(|&i| (i as usize) < joint::COUNT));
        }
        // Every part is there, the mesh stands on the ground and is about 1.75 m tall.
        assert_eq!(mesh.primitives.len(), 3);
        let (lo, hi) = mesh
            .positions
            .iter()
            .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        assert!(lo.y > -0.01 && lo.y < 0.01, "lowest point {}", lo.y);
        assert!(hi.y > 1.7 && hi.y < 1.85, "highest point {}", hi.y);
    }

    #[stride_test]
    fn normals_point_outwards_and_the_visor_faces_forward() {
        let mesh = mannequin_mesh();
        // Each capsule's vertices are consecutive; its normals point away from its centre.
        let per_capsule = 2 + (2 * CAP_RINGS + BODY_RINGS) * SIDES;
        assert_eq!(mesh.positions.len() % per_capsule, 0);
        for (points, normals) in mesh
            .positions
            .chunks(per_capsule)
            .zip(mesh.normals.chunks(per_capsule))
        {
            let centre = points.iter().copied().sum::<Vec3>() / points.len() as f32;
            for (p, n) in points.iter().zip(normals) {
                assert!(n.dot(*p - centre) > 0.0, "normal {n} at {p} points inwards");
            }
        }
        let visor = &mesh.primitives[MARKER].indices;
        assert!(visor.iter().all(|&i| mesh.positions[i as usize].z > 0.05));
    }
}
