//! BVH (Biovision hierarchy, as used by the CMU motion-capture database) import with root
//! motion. Rotations are Euler angles in degrees applied in the order the `CHANNELS` line
//! lists them (intrinsic: `Zrotation Yrotation Xrotation` is `Rz * Ry * Rx`). `End Site`s are
//! not joints. Lengths are converted to metres with a scale guessed from the skeleton's leg
//! length (see [`unit_scale`]), and the clip is resampled to the requested rate.

use glam::{Quat, Vec3};

use crate::motion::clip::Clip;
use crate::motion::humanoid::HumanoidMap;
use crate::motion::manifest::ClipManifest;
use crate::motion::skeleton::{Joint, Skeleton};
use crate::motion::source::{ImportedClip, ImportedMotion};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Channel {
    Pos(usize),
    Rot(usize),
}

#[derive(Debug)]
struct BvhJoint {
    name: String,
    parent: Option<usize>,
    offset: Vec3,
    channels: Vec<Channel>,
    /// Lowest end point below this joint (for the leg length), relative to it.
    end_offset: Option<Vec3>,
}

struct Tokens<'a> {
    it: std::iter::Peekable<std::str::SplitWhitespace<'a>>,
    /// Lines consumed so far, approximated by tokens for messages.
    count: usize,
}

impl<'a> Tokens<'a> {
    fn next(&mut self, what: &str) -> crate::Result<&'a str> {
        self.count += 1;
        self.it
            .next()
            .ok_or_else(|| crate::Error::new(format!("BVH: file ends early, expected {what}")))
    }
    fn expect(&mut self, word: &str) -> crate::Result<()> {
        let t = self.next(word)?;
        if t.eq_ignore_ascii_case(word) {
            Ok(())
        } else {
            crate::bail!("BVH: expected '{word}', found '{t}' (token {})", self.count)
        }
    }
    fn number(&mut self, what: &str) -> crate::Result<f32> {
        let t = self.next(what)?;
        // Read as the FLL reader reads its numbers (`stride_fuzzy::number`, correctly rounded to
        // f64, then to f32): `str::parse::<f32>` would bring core's own decimal conversion and
        // its tables into the page's module, 14 KB (docs/benchmarks.md). The two roundings can
        // differ from one only at an exact f32 halfway point, which a BVH number of a few
        // digits does not land on.
        let v = stride_fuzzy::number::parse_f64(t)
            .map(|x| x as f32)
            .ok_or_else(|| {
                crate::Error::new(format!(
                    "BVH: {what}: '{t}' is not a number (token {})",
                    self.count
                ))
            })?;
        if !v.is_finite() {
            crate::bail!("BVH: {what}: '{t}' is not finite");
        }
        Ok(v)
    }
}

const MAX_JOINTS: usize = 1024;
/// Most frames a take may state (the CMU takes have a few thousand).
const MAX_FRAMES: f32 = 1.0e6;
/// Longest take accepted, seconds (as for glTF clips): resampling allocates its length times
/// the frame rate.
const MAX_CLIP_SECONDS: f32 = 600.0;
/// Most joint samples (frames x joints) of a take, as read and as resampled: 4 Mi samples,
/// 112 MiB of rotations and translations (ten minutes at 120 fps of a 58-joint skeleton).
const MAX_SAMPLES: usize = 1 << 22;

pub fn import_bvh(text: &str, fps: f32) -> crate::Result<ImportedMotion> {
    let mut tk = Tokens {
        it: text.split_whitespace().peekable(),
        count: 0,
    };
    tk.expect("HIERARCHY")?;
    let mut joints: Vec<BvhJoint> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    let mut channel_count = 0usize;
    // Parse ROOT/JOINT/End Site blocks.
    let first = tk.next("ROOT")?;
    if !first.eq_ignore_ascii_case("ROOT") {
        crate::bail!("BVH: expected 'ROOT', found '{first}'");
    }
    let mut pending_name = Some(tk.next("root name")?.to_string());
    let mut in_end_site = false;
    let mut end_site_offset = Vec3::ZERO;
    loop {
        if let Some(name) = pending_name.take() {
            tk.expect("{")?;
            tk.expect("OFFSET")?;
            let offset = Vec3::new(
                tk.number("OFFSET x")?,
                tk.number("OFFSET y")?,
                tk.number("OFFSET z")?,
            );
            tk.expect("CHANNELS")?;
            let n = tk.number("channel count")?;
            if !(0.0..=6.0).contains(&n) || n.fract() != 0.0 {
                crate::bail!("BVH: joint '{name}' has {n} channels (0 to 6 expected)");
            }
            let mut channels = Vec::new();
            for _ in 0..n as usize {
                let c = tk.next("channel name")?;
                let axis = match c.chars().next().map(|x| x.to_ascii_uppercase()) {
                    Some('X') => 0,
                    Some('Y') => 1,
                    Some('Z') => 2,
                    _ => crate::bail!("BVH: joint '{name}': unknown channel '{c}'"),
                };
                let lower = c.to_ascii_lowercase();
                channels.push(if lower.ends_with("position") {
                    Channel::Pos(axis)
                } else if lower.ends_with("rotation") {
                    Channel::Rot(axis)
                } else {
                    crate::bail!("BVH: joint '{name}': unknown channel '{c}'")
                });
            }
            channel_count += channels.len();
            if joints.len() >= MAX_JOINTS {
                crate::bail!("BVH: more than {MAX_JOINTS} joints");
            }
            joints.push(BvhJoint {
                name,
                parent: stack.last().copied(),
                offset,
                channels,
                end_offset: None,
            });
            stack.push(joints.len() - 1);
            continue;
        }
        let t = tk.next("JOINT, End Site or '}'")?;
        if t.eq_ignore_ascii_case("JOINT") {
            if in_end_site {
                crate::bail!("BVH: JOINT inside an End Site");
            }
            pending_name = Some(tk.next("joint name")?.to_string());
        } else if t.eq_ignore_ascii_case("End") {
            tk.expect("Site")?;
            tk.expect("{")?;
            tk.expect("OFFSET")?;
            end_site_offset = Vec3::new(
                tk.number("OFFSET x")?,
                tk.number("OFFSET y")?,
                tk.number("OFFSET z")?,
            );
            in_end_site = true;
        } else if t == "}" {
            if in_end_site {
                in_end_site = false;
                if let Some(&j) = stack.last() {
                    joints[j].end_offset = Some(end_site_offset);
                }
                continue;
            }
            stack.pop();
            if stack.is_empty() {
                break;
            }
        } else {
            crate::bail!("BVH: unexpected '{t}' in the hierarchy (token {})", tk.count);
        }
    }
    tk.expect("MOTION")?;
    tk.expect("Frames:")?;
    let frames_in = tk.number("frame count")?;
    if frames_in < 1.0 || frames_in.fract() != 0.0 {
        crate::bail!("BVH: frame count {frames_in} is not a positive whole number");
    }
    if frames_in > MAX_FRAMES {
        crate::bail!("BVH: frame count {frames_in} is more than the {MAX_FRAMES} accepted");
    }
    let frames_in = frames_in as usize;
    tk.expect("Frame")?;
    tk.expect("Time:")?;
    let frame_time = tk.number("frame time")?;
    if !(frame_time > 0.0 && frame_time < 10.0) {
        crate::bail!("BVH: frame time {frame_time} s is not positive");
    }
    let jc = joints.len();
    let duration = (frames_in - 1) as f32 * frame_time;
    if duration > MAX_CLIP_SECONDS {
        crate::bail!(
            "BVH: {frames_in} frames of {frame_time} s make a {duration:.0} s take, over the {MAX_CLIP_SECONDS} s limit"
        );
    }
    if frames_in * jc > MAX_SAMPLES {
        crate::bail!(
            "BVH: {frames_in} frames of {jc} joints are more than the {MAX_SAMPLES} joint samples accepted"
        );
    }
    // Reserved for what the text can hold (a value and a separator are two bytes at least), not
    // for what the `Frames:` line claims: a short file saying a million frames is refused when
    // its values run out.
    let mut data = Vec::with_capacity((frames_in * channel_count).min(text.len() / 2 + 1));
    for f in 0..frames_in {
        for _ in 0..channel_count {
            let v = tk
                .number("motion value")
                .map_err(|e| e.context(format!("frame {f} of {frames_in}")))?;
            data.push(v);
        }
    }

    // Local transforms of each source frame.
    let mut rot_in = Vec::with_capacity(frames_in * jc);
    let mut pos_in = Vec::with_capacity(frames_in * jc);
    for f in 0..frames_in {
        let mut k = f * channel_count;
        for joint in &joints {
            let mut pos = joint.offset;
            let mut rot = Quat::IDENTITY;
            let mut has_pos = false;
            for c in &joint.channels {
                let v = data[k];
                k += 1;
                match *c {
                    Channel::Pos(axis) => {
                        if !has_pos {
                            pos = Vec3::ZERO;
                            has_pos = true;
                        }
                        pos[axis] = v;
                    }
                    Channel::Rot(axis) => {
                        rot *= crate::motion::rotation::about_axis(axis, v.to_radians());
                    }
                }
            }
            rot_in.push(rot.normalize());
            pos_in.push(pos);
        }
    }
    let (skeleton, scale, posed_at) = bind_pose(&joints, &rot_in, &pos_in, frames_in);
    for p in &mut pos_in {
        *p *= scale;
    }
    let mut notes = vec![format!(
        "{} joints, {frames_in} frames at {:.1} fps, lengths x {scale} to metres",
        joints.len(),
        1.0 / frame_time
    )];
    if let Some(f) = posed_at {
        notes.push(format!(
            "the rest pose does not stand as a humanoid (offsets along each joint's own axis, a \
             Maya-style joint orient): frame {f}'s pose is the bind pose"
        ));
    }
    // Resample.
    let frames = (duration * fps).round() + 1.0;
    if !(fps > 0.0 && frames * jc as f32 <= MAX_SAMPLES as f32) {
        crate::bail!(
            "BVH: {duration} s at {fps} fps of {jc} joints are more than the {MAX_SAMPLES} joint samples accepted"
        );
    }
    let frames = frames as usize;
    let mut rotations = Vec::with_capacity(frames * jc);
    let mut translations = Vec::with_capacity(frames * jc);
    for f in 0..frames {
        let x = (f as f32 / fps / frame_time).clamp(0.0, (frames_in - 1) as f32);
        let a = (x.floor() as usize).min(frames_in.saturating_sub(2));
        let b = (a + 1).min(frames_in - 1);
        let s = x - a as f32;
        for j in 0..jc {
            rotations
                .push(crate::motion::rotation::slerp(rot_in[a * jc + j], rot_in[b * jc + j], s).normalize());
            translations.push(pos_in[a * jc + j].lerp(pos_in[b * jc + j], s));
        }
    }
    let clip = Clip::imported("take".into(), fps, frames, jc, rotations, translations)?;
    Ok(ImportedMotion {
        skeleton,
        clips: vec![ImportedClip {
            clip,
            stated: ClipManifest::default(),
        }],
        notes,
    })
}

/// The skeleton's bind pose, its unit scale and, when it is not the rest pose, the frame it is.
///
/// BVH's rest pose is the offsets with no rotation. Many files stand upright in it (CMU's), but
/// files from Maya-style rigs give each joint's offset along its own axis (the joint orient
/// folded into the rotations), so the rest pose is a tangle and only the animated pose stands.
/// The humanoid test is therefore made on the rest pose first and then on the evaluated pose
/// of a few frames (the first, a quarter, half and three quarters in); the first that stands as
/// a humanoid is the bind pose, with the unit scale guessed from its leg length. When none
/// does, the rest pose is kept and the database build says why it is not a humanoid.
fn bind_pose(
    joints: &[BvhJoint],
    rot_in: &[Quat],
    pos_in: &[Vec3],
    frames_in: usize,
) -> (Skeleton, f32, Option<usize>) {
    let jc = joints.len();
    let posed = |frame: Option<usize>| -> (Skeleton, f32) {
        let local = |j: usize| match frame {
            // The root stays where the rest pose puts it: its animated place is the clip's.
            Some(f) if joints[j].parent.is_some() => (rot_in[f * jc + j], pos_in[f * jc + j]),
            Some(f) => (rot_in[f * jc + j], joints[j].offset),
            None => (Quat::IDENTITY, joints[j].offset),
        };
        // The leg length: root to the lowest joint or end point, vertically.
        let mut world: Vec<(Quat, Vec3)> = Vec::with_capacity(jc);
        let mut lowest = 0.0f32;
        for (j, joint) in joints.iter().enumerate() {
            let (r, t) = local(j);
            let w = match joint.parent {
                Some(p) => (world[p].0 * r, world[p].1 + world[p].0 * t),
                None => (r, Vec3::ZERO),
            };
            lowest = lowest.min(w.1.y);
            if let Some(e) = joint.end_offset {
                lowest = lowest.min((w.1 + w.0 * e).y);
            }
            world.push(w);
        }
        let scale = unit_scale_for_leg(-lowest);
        let skeleton = Skeleton {
            joints: joints
                .iter()
                .enumerate()
                .map(|(j, joint)| {
                    let (r, t) = local(j);
                    Joint {
                        name: joint.name.clone(),
                        parent: joint.parent,
                        bind_translation: t * scale,
                        bind_rotation: r.normalize(),
                    }
                })
                .collect(),
        };
        (skeleton, scale)
    };
    let rest = posed(None);
    if HumanoidMap::find(&rest.0).is_ok() || frames_in == 0 {
        return (rest.0, rest.1, None);
    }
    for f in [0, frames_in / 4, frames_in / 2, 3 * frames_in / 4] {
        let (skeleton, scale) = posed(Some(f));
        if HumanoidMap::find(&skeleton).is_ok() {
            return (skeleton, scale, Some(f));
        }
    }
    (rest.0, rest.1, None)
}

/// Metres per file unit, from the leg length (root to the lowest end point in the rest pose,
/// vertical component): about 0.9 m for an adult. Files in metres (leg 0.5-1.5), centimetres
/// (50-150), inches (20-60) and the CMU ASF-derived unit (leg 12-20 units of 1/0.45 inch =
/// 5.644 cm, as in the cgspeed conversion of the CMU database) are recognised; anything else is
/// taken as metres.
pub fn unit_scale_for_leg(leg: f32) -> f32 {
    match leg {
        l if (0.5..=1.5).contains(&l) => 1.0,
        l if (50.0..=150.0).contains(&l) => 0.01,
        l if (12.0..20.0).contains(&l) => 0.0254 / 0.45,
        l if (20.0..=60.0).contains(&l) => 0.0254,
        _ => 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    const TINY: &str = "HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT LeftUpLeg
  {
    OFFSET 10 -5 0
    CHANNELS 3 Zrotation Yrotation Xrotation
    End Site
    {
      OFFSET 0 -85 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.5
0 95 0 90 0 0 0 0 0
100 95 0 0 0 0 0 30 0
";

    #[stride_test]
    fn parses_channels_units_and_order() {
        let m = import_bvh(TINY, 2.0).unwrap();
        assert_eq!(m.skeleton.len(), 2);
        let clip = &m.clips[0].clip;
        // 0.5 s at 2 fps: frames at 0, 0.5 s.
        assert_eq!(clip.frames, 2);
        // Leg 90 units (5 + 85) -> centimetres.
        crate::assert_approx!(clip.translation(1, 0).x, 1.0, 1e-6);
        crate::assert_approx!(clip.translation(0, 0).y, 0.95, 1e-6);
        crate::assert_approx!(m.skeleton.joints[1].bind_translation.x, 0.1, 1e-6);
        // Z then Y then X, intrinsic: Rz(90).
        assert!(
            clip.rotation(0, 0)
                .angle_between(Quat::from_rotation_z(90f32.to_radians()))
                < 1e-5
        );
        assert!(
            clip.rotation(1, 1)
                .angle_between(Quat::from_rotation_y(30f32.to_radians()))
                < 1e-5
        );
    }

    #[stride_test]
    fn truncated_or_broken_text_is_an_error() {
        for cut in [0, 5, 40, 120, TINY.len() - 8] {
            assert!(import_bvh(&TINY[..cut], 30.0).is_err(), "cut at {cut}");
        }
        let bad = TINY.replace(
            "Zrotation Yrotation Xrotation\n  JOINT",
            "Zrotation Yrotation Wrotation\n  JOINT",
        );
        assert!(import_bvh(&bad, 30.0)
            .unwrap_err()
            .message()
            .contains("Wrotation"));
        let nan = TINY.replace("100 95", "nan 95");
        assert!(import_bvh(&nan, 30.0).is_err());
    }

    #[cfg(not(target_family = "wasm"))]
    #[test]
    fn cmu_131_imports_with_root_motion() {
        let Some(shared) = crate::test_support::shared_dir() else {
            return;
        };
        let path = shared.join("motion-data/cmu-mocap-131-start-walk-stop/131_01.bvh");
        let text = std::fs::read_to_string(&path).unwrap();
        let m = import_bvh(&text, 30.0).unwrap();
        assert_eq!(m.skeleton.len(), 31);
        let clip = &m.clips[0].clip;
        assert_eq!(clip.frames, (993.0f32 / 120.0 * 30.0).round() as usize + 1);
        // Hips about 0.9 m high; 80 file units of travel = 4.5 m.
        let y = clip.translation(0, 0).y;
        assert!((0.7..1.1).contains(&y), "hips at {y} m");
        let d = clip.translation(clip.frames - 1, 0) - clip.translation(0, 0);
        let travel = (d.x * d.x + d.z * d.z).sqrt();
        assert!((2.0..4.0).contains(&travel), "travel {travel} m");
        for cut in [100, text.len() / 2, text.len() - 20] {
            assert!(import_bvh(&text[..cut], 30.0).is_err(), "cut at {cut}");
        }
    }
}
