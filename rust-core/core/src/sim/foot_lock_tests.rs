//! Tests of `sim/foot_lock.rs` (kept apart: the lock is the file's subject).

use super::*;
use crate::scene::outcome::AgentMetrics;
use crate::sim::animation_player::Playback;
use crate::sim::foot_skate::FootSkate;
use crate::test_support::default_character;
use stride_test::stride_test;

/// One step of a walk through the motion graph (each interval followed by the continuation
/// of one of its neighbours in turn, cross-faded as the world does).
struct Walk {
    character: std::sync::Arc<Character>,
    player: AnimationPlayer,
    position: DVec2,
    heading: f64,
    decisions: usize,
    lock: FootLock,
    rotations: Vec<Quat>,
    translations: Vec<Vec3>,
    metrics: AgentMetrics,
}

impl Walk {
    fn new() -> Walk {
        Walk::of(default_character())
    }

    fn of(character: std::sync::Arc<Character>) -> Walk {
        let player = AnimationPlayer::new(character.start_interval(), character.db.transition_time);
        let rotations = vec![Quat::IDENTITY; character.joint_count()];
        let translations = vec![Vec3::ZERO; character.translated_joints().len()];
        Walk {
            character,
            player,
            position: DVec2::new(1.0, -2.0),
            heading: 0.3,
            decisions: 0,
            lock: FootLock::default(),
            rotations,
            translations,
            metrics: AgentMetrics::new(),
        }
    }

    /// Steps, and returns the feet the lock turned.
    fn step(&mut self) -> [Option<DVec2>; 2] {
        let dt = 1.0 / 60.0;
        let (db, tracks) = (&self.character.db, &self.character.tracks);
        let played = self.player.step(db, tracks, dt);
        let (sin, cos) = libm::sincos(self.heading);
        self.position += played.root.on_ground(sin, cos);
        self.heading += played.root.yaw;
        if played.interval_ended {
            let neighbors = &db.intervals[self.player.current().interval].neighbors;
            let next = neighbors
                .get(self.decisions % neighbors.len().max(1))
                .map_or(0, |n| n.id);
            self.player.start(self.character.continuation(next));
            self.decisions += 1;
        }
        self.lock.step(
            &self.character,
            &self.player,
            (self.position, libm::sincos(self.heading)),
            dt,
            true,
            Some(&mut self.metrics),
        )
    }

    /// The drawn pose's feet on the ground (world), and its hips offset.
    fn drawn_feet(&mut self) -> ([DVec2; 2], Vec3) {
        let (db, tracks) = (&self.character.db, &self.character.tracks);
        let mut hips = self.player.pose(db, tracks, &mut self.rotations);
        let translated = self.character.translated_joints();
        self.player
            .translations(db, tracks, translated, &mut self.translations);
        (self.lock).apply(
            &self.character,
            &mut hips,
            &mut self.rotations,
            &mut self.translations,
        );
        let sincos = libm::sincos(self.heading);
        let feet = self
            .character
            .feet_in_root_frame(hips, &self.rotations, &self.translations)
            .map(|f| to_world(f.x, f.z, self.position, sincos));
        (feet, hips)
    }

    fn planted(&self) -> [bool; 2] {
        self.player.contacts(&self.character.db, &self.character.tracks)
    }
}

#[stride_test]
fn a_planted_foot_stays_within_a_millimetre_of_its_anchor_through_cross_fades() {
    // Every planted step whose anchor the leg can reach keeps the drawn ankle within 1 mm
    // of where it landed; contacts that span a cross-fade are counted. (Beyond reach the
    // leg is straight and the foot slides: measured, not hidden.)
    let mut walk = Walk::new();
    let mut anchors: [Option<DVec2>; 2] = [None; 2];
    let mut faded = [false; 2];
    let mut reachable = [true; 2];
    let (mut contacts, mut held_through_fades, mut out_of_reach_steps) = (0_usize, 0_usize, 0_usize);
    let mut worst_in_reach = 0.0_f64;
    let c = std::sync::Arc::clone(&walk.character);
    let mut animated = vec![Quat::IDENTITY; c.joint_count()];
    for _ in 0..1500 {
        walk.step();
        let (feet, _) = walk.drawn_feet();
        let planted = walk.planted();
        let fading = walk.player.fading().is_some();
        let hips = walk.player.pose(&c.db, &c.tracks, &mut animated);
        for side in 0..2 {
            if !planted[side] {
                if anchors[side].take().is_some() {
                    contacts += 1;
                    held_through_fades += usize::from(faded[side] && reachable[side]);
                }
                (faded[side], reachable[side]) = (false, true);
                continue;
            }
            let anchor = *anchors[side].get_or_insert(feet[side]);
            faded[side] |= fading;
            let offset = |j: usize| c.local_translation(j, &[]);
            let leg = LegPose::new(c.foot_chain(side), (hips, animated[0]), |j| animated[j], offset).unwrap();
            let target = walk.lock.targets()[side].expect("a planted foot is locked");
            let goal = Vec3::new(target.anchor.x as f32, leg.ankle.y, target.anchor.y as f32);
            let reach = (leg.knee - leg.hip).length() + (leg.ankle - leg.knee).length();
            let drift = (feet[side] - anchor).length();
            if (goal - leg.hip).length() < reach - 1e-4 {
                worst_in_reach = worst_in_reach.max(drift);
            } else {
                reachable[side] = false;
                out_of_reach_steps += 1;
            }
        }
    }
    assert!(
        contacts > 40 && held_through_fades > 15,
        "{contacts} contacts, {held_through_fades} held through a cross-fade"
    );
    assert!(
        worst_in_reach <= 1e-3,
        "worst drift within reach {worst_in_reach} m"
    );
    assert!(out_of_reach_steps > 0, "the walk should try the reach too");
}

#[stride_test]
fn the_measured_feet_are_the_drawn_pose_s() {
    // The lock's foot-skate measurement against posing the drawn skeleton whole at every
    // step and keeping both feet: the same feet within a micrometre (the IK's end against
    // its forward kinematics through f32 rotations), the same samples.
    let mut walk = Walk::new();
    let (mut reference_sum, mut reference_samples) = (0.0_f64, 0_u64);
    let mut previous: Option<[DVec2; 2]> = None;
    for _ in 0..1500 {
        let drawn = walk.step();
        let (feet, _) = walk.drawn_feet();
        let planted = walk.planted();
        for side in 0..2 {
            if let Some(d) = drawn[side] {
                assert!((d - feet[side]).length() < 1e-6, "{d} vs {}", feet[side]);
            }
        }
        if let Some(previous) = previous {
            for side in (0..2).filter(|&s| planted[s]) {
                reference_sum += (feet[side] - previous[side]).length();
                reference_samples += 1;
            }
        }
        previous = Some(feet);
    }
    let metrics = &walk.metrics;
    assert_eq!(metrics.skate_samples, reference_samples);
    let mean_difference = (metrics.skate_sum_m - reference_sum).abs() / reference_samples as f64;
    assert!(
        mean_difference < 1e-6,
        "{} vs {reference_sum}",
        metrics.skate_sum_m
    );
    let mm_per_frame = reference_sum / reference_samples as f64 * 1000.0;
    assert!(mm_per_frame < 2.0, "{mm_per_frame} mm/frame");
    // The foot-skate measurement of a rig the lock cannot turn whole, fed the turned feet,
    // measures the same.
    let mut walk = Walk::new();
    let mut lazy = FootSkate::default();
    let mut lazy_metrics = AgentMetrics::new();
    for _ in 0..1500 {
        let drawn = walk.step();
        let sincos = libm::sincos(walk.heading);
        lazy.step(
            &walk.character,
            &walk.player,
            walk.position,
            sincos,
            drawn,
            &mut lazy_metrics,
        );
    }
    assert_eq!(lazy_metrics.skate_samples, walk.metrics.skate_samples);
    let difference = (lazy_metrics.skate_sum_m - walk.metrics.skate_sum_m).abs();
    assert!(difference / reference_samples as f64 <= 1e-6, "{difference}");
}

#[stride_test]
fn the_turned_leg_keeps_its_bone_lengths_and_the_foot_its_orientation() {
    let character = default_character();
    let joints = &character.db.skeleton.joints;
    let mut walk = Walk::new();
    let mut turned = 0;
    for _ in 0..600 {
        walk.step();
        let (db, tracks) = (&character.db, &character.tracks);
        let mut animated = vec![Quat::IDENTITY; character.joint_count()];
        let hips = walk.player.pose(db, tracks, &mut animated);
        let mut drawn = animated.clone();
        let mut drawn_hips = hips;
        walk.lock.apply(&character, &mut drawn_hips, &mut drawn, &mut []);
        for side in 0..2 {
            if walk.lock.targets()[side].is_none() {
                continue;
            }
            turned += 1;
            let leg = character.foot_chain(side);
            let foot = leg
                .foot
                .expect("the default character's feet hang from the shins");
            let chain: Vec<usize> = leg.joints.iter().copied().chain([foot]).collect();
            // World positions and rotations down the chain, both poses.
            let fk = |hips: Vec3, rotations: &[Quat]| {
                let (mut p, mut r) = (hips, rotations[0]);
                let mut out = Vec::new();
                for &j in &chain {
                    p += r * joints[j].bind_translation;
                    r *= rotations[j];
                    out.push((p, r));
                }
                out
            };
            let (a, d) = (fk(hips, &animated), fk(drawn_hips, &drawn));
            for k in 1..chain.len() {
                let bone = |v: &[(Vec3, Quat)]| (v[k].0 - v[k - 1].0).length();
                assert!(
                    (bone(&a) - bone(&d)).abs() < 1e-5,
                    "bone {k}: {} vs {}",
                    bone(&a),
                    bone(&d)
                );
            }
            let (foot_a, foot_d) = (a.last().unwrap().1, d.last().unwrap().1);
            assert!(foot_a.dot(foot_d).abs() > 1.0 - 1e-6, "{foot_a} vs {foot_d}");
            assert!(drawn
                .iter()
                .all(|q| q.is_finite() && (q.length() - 1.0).abs() < 1e-5));
        }
    }
    assert!(turned > 300, "{turned}");
}

/// The default character with its left foot made an IK control bone, as RobotExpressive's
/// and Quaternius' `Foot.L` are: a child of joint 0 placed where the foot is in the bind
/// pose, so that no thigh and shin lie above it (its toes stay its children).
fn with_a_left_foot_control_bone() -> std::sync::Arc<Character> {
    let character = default_character();
    let mut db = character.db.clone();
    let foot = crate::motion::humanoid::HumanoidMap::find(&db.skeleton)
        .unwrap()
        .left_foot;
    let world = db.skeleton.bind_world();
    let (r0, t0) = world[0];
    // Its clips move it by translation where the foot is, relative to joint 0 (the leg's
    // forward kinematics, as the simulation poses it), and turn it as the foot turns.
    let chain = character.foot_chain(0).clone();
    let joints = db.skeleton.joints.clone();
    for clip in &mut db.clips {
        for f in 0..clip.frames {
            let (mut p, mut r) = (Vec3::ZERO, Quat::IDENTITY);
            for &j in &chain.joints {
                p += r * joints[j].bind_translation;
                r *= clip.rotation(f, j);
            }
            let at = f * clip.joint_count + foot;
            clip.translations[at] = p + r * joints[foot].bind_translation;
            clip.rotations[at] = (r * clip.rotations[at]).normalize();
        }
    }
    let joint = &mut db.skeleton.joints[foot];
    joint.parent = Some(0);
    joint.bind_translation = r0.inverse() * (world[foot].1 - t0);
    joint.bind_rotation = (r0.inverse() * world[foot].0).normalize();
    std::sync::Arc::new(Character::new(db, character.policy.clone()).unwrap())
}

#[stride_test]
fn a_foot_control_bone_outside_the_leg_is_held_by_the_leg_it_rests_on() {
    // The lock turns the deforming leg (thigh, shin, the ankle at the shin's end) of a foot
    // that is a control bone, and holds it as it holds the default character's own foot:
    // the same drawn ankles and the same foot-skate on the same walk. (Before, the chain of
    // such a foot had no thigh and shin: the leg was left as animated and the foot-skate
    // measured on the control bone, which the pose carries with the root.)
    let (default, control) = (default_character(), with_a_left_foot_control_bone());
    let (own, leg) = (default.foot_chain(0), control.foot_chain(0));
    assert_eq!(leg.foot, None);
    assert_eq!(leg.joints, own.joints);
    assert!(
        (leg.ankle - own.ankle).length() < 1e-6,
        "{} vs {}",
        leg.ankle,
        own.ankle
    );
    assert!(turns_both_legs(&control));
    let (mut a, mut b) = (Walk::new(), Walk::of(std::sync::Arc::clone(&control)));
    let foot = own.foot.unwrap();
    let mut locked = 0;
    for _ in 0..1500 {
        let (da, db) = (a.step(), b.step());
        for side in 0..2 {
            match (da[side], db[side]) {
                (Some(x), Some(y)) => assert!((x - y).length() < 1e-5, "{x} vs {y}"),
                (x, y) => assert_eq!(x.is_some(), y.is_some()),
            }
        }
        locked += usize::from(db[0].is_some());
        let (mut ra, mut rb) = (a.rotations.clone(), b.rotations.clone());
        let mut ha = a.player.pose(&default.db, &default.tracks, &mut ra);
        let mut hb = b.player.pose(&control.db, &control.tracks, &mut rb);
        let animated_foot = rb[foot];
        let mut tb = vec![Vec3::ZERO; control.translated_joints().len()];
        (b.player).translations(&control.db, &control.tracks, control.translated_joints(), &mut tb);
        a.lock.apply(&default, &mut ha, &mut ra, &mut []);
        b.lock.apply(&control, &mut hb, &mut rb, &mut tb);
        assert!((ha - hb).length() < 1e-5);
        for &j in &own.joints {
            assert!(
                ra[j].dot(rb[j]).abs() > 1.0 - 1e-6,
                "joint {j}: {} vs {}",
                ra[j],
                rb[j]
            );
        }
        // The control bone is not the shin's child: its rotation stays the animation's.
        assert_eq!(rb[foot], animated_foot);
    }
    assert!(locked > 300, "{locked}");
    let (ma, mb) = (&a.metrics, &b.metrics);
    assert_eq!(ma.skate_samples, mb.skate_samples);
    let per_frame = |m: &AgentMetrics| m.skate_sum_m / m.skate_samples as f64;
    assert!((per_frame(ma) - per_frame(mb)).abs() < 1e-6);
    assert!(per_frame(mb) < 2e-3, "{} mm/frame", per_frame(mb) * 1e3);
}

/// Joint `j`'s local translation in interval playback `p`, sampled from its clip by hand
/// (lerped between the frames at its clip time).
fn playback_translation(character: &Character, p: Playback, j: usize) -> Vec3 {
    let it = &character.db.intervals[p.interval];
    let clip = &character.db.clips[it.clip];
    let (from, to, s) = clip.frame_at((it.start + p.time).min(f64::from(clip.duration())));
    clip.translation(from, j).lerp(clip.translation(to, j), s)
}

/// Joint `j`'s local translation in `player`'s blend, by hand: the fading interval's and the
/// current one's lerped by the current one's weight.
fn clip_translation(character: &Character, player: &AnimationPlayer, j: usize) -> Vec3 {
    let current = playback_translation(character, player.current(), j);
    match player.fading() {
        Some(out) => playback_translation(character, out, j).lerp(current, player.current_weight() as f32),
        None => current,
    }
}

#[stride_test]
fn a_foot_control_bone_is_drawn_at_the_locked_ankle_and_translations_follow_the_clips() {
    // The pose carries the control bone's translation: as its clips have it (through
    // cross-fades, blended as rotations are), and, drawn, moved to its leg's ankle: the
    // locked ankle while planted, the turned or animated one otherwise. The default
    // character's pose has no translated joints.
    assert!(default_character().translated_joints().is_empty());
    let character = with_a_left_foot_control_bone();
    let foot = character
        .control_foot(0)
        .expect("the left foot is a control bone");
    assert_eq!(character.control_foot(1), None);
    assert_eq!(character.translated_joints(), &[foot]);
    let slot = character.translation_slot(foot).unwrap();
    let mut walk = Walk::of(std::sync::Arc::clone(&character));
    let (db, tracks) = (&character.db, &character.tracks);
    let n = character.translated_joints().len();
    let (mut planted, mut released, mut blended) = (0, 0, 0);
    let (mut worst, mut animated_off) = (0.0_f32, 0.0_f32);
    let (mut lowest, mut highest) = (f32::INFINITY, f32::NEG_INFINITY);
    for _ in 0..1500 {
        walk.step();
        // The animated pose: the translation is the clips'.
        let mut rotations = vec![Quat::IDENTITY; character.joint_count()];
        let mut translations = vec![Vec3::NAN; n];
        let hips = walk.player.pose(db, tracks, &mut rotations);
        walk.player
            .translations(db, tracks, character.translated_joints(), &mut translations);
        let by_hand = clip_translation(&character, &walk.player, foot);
        assert!(
            (translations[slot] - by_hand).length() < 1e-6,
            "{} vs {by_hand}",
            translations[slot]
        );
        let current_only = playback_translation(&character, walk.player.current(), foot);
        let w = walk.player.current_weight();
        if walk.player.fading().is_some() && w > 0.2 && w < 0.8 && (by_hand - current_only).length() > 1e-3 {
            blended += 1;
        }
        lowest = lowest.min(translations[slot].y);
        highest = highest.max(translations[slot].y);
        let animated_foot = character
            .joint_in_root_frame(foot, hips, &rotations, &translations)
            .0;
        // The drawn pose.
        let mut drawn_hips = hips;
        walk.lock
            .apply(&character, &mut drawn_hips, &mut rotations, &mut translations);
        let drawn_foot = character
            .joint_in_root_frame(foot, drawn_hips, &rotations, &translations)
            .0;
        let drawn_ankle = character.feet_in_root_frame(drawn_hips, &rotations, &translations)[0];
        worst = worst.max((drawn_foot - drawn_ankle).length());
        match walk.lock.targets()[0].map(|t| t.release) {
            Some(0.0) => {
                planted += 1;
                animated_off = animated_off.max((animated_foot - drawn_ankle).length());
            }
            Some(_) => released += 1,
            None => {}
        }
    }
    assert!(
        planted > 300 && released > 20,
        "{planted} planted, {released} released steps"
    );
    assert!(
        worst < 1e-5,
        "a drawn control foot {worst} m from its leg's ankle"
    );
    // Left where the animation has it, the control foot would not be at the locked ankle.
    assert!(animated_off > 2e-3, "{animated_off}");
    // The clips move it (the foot rises and falls in the root frame), and cross-fades blend it.
    assert!(highest - lowest > 0.05, "{lowest}..{highest}");
    assert!(
        blended > 10,
        "{blended} steps of a cross-fade that moves the translation"
    );
}

#[stride_test]
fn a_target_out_of_reach_straightens_the_leg_without_nan() {
    let character = default_character();
    let (db, tracks) = (&character.db, &character.tracks);
    let joints = &db.skeleton.joints;
    let player = AnimationPlayer::new(character.start_interval(), db.transition_time);
    let mut rotations = vec![Quat::IDENTITY; character.joint_count()];
    let hips = player.pose(db, tracks, &mut rotations);
    let chain = character.foot_chain(0);
    let offset = |j: usize| joints[j].bind_translation;
    let leg = LegPose::new(chain, (hips, rotations[0]), |j| rotations[j], offset).unwrap();
    let reach = f64::from((leg.knee - leg.hip).length() + (leg.ankle - leg.knee).length());
    for anchor in [DVec2::new(3.0, 2.0), DVec2::new(0.0, -1.5), DVec2::new(1e6, -1e6)] {
        let turned = leg.turn(LegTarget { anchor, release: 0.0 }, 0.0);
        assert!(turned.thigh.is_finite() && turned.shin.is_finite() && turned.ankle.is_finite());
        let span = f64::from((turned.ankle - leg.hip).length());
        assert!((span - reach).abs() < 1e-4, "{span} vs {reach}");
        // Towards the target over the ground.
        let to = DVec2::new(
            f64::from(turned.ankle.x - leg.hip.x),
            f64::from(turned.ankle.z - leg.hip.z),
        );
        let want = anchor - DVec2::new(f64::from(leg.hip.x), f64::from(leg.hip.z));
        assert!(to.normalize().dot(want.normalize()) > 0.999, "{to} vs {want}");
    }
    // A target just beyond reach is reached with the hips lowered, by no more than the most.
    let hip_ground = DVec2::new(f64::from(leg.hip.x), f64::from(leg.hip.z));
    let height = f64::from(leg.hip.y - leg.ankle.y);
    let across = (reach * reach - height * height).max(0.0).sqrt() + 0.03;
    let beyond = LegTarget {
        anchor: hip_ground + DVec2::new(0.0, across),
        release: 0.0,
    };
    let drop = leg.drop_needed(beyond);
    assert!(drop > 0.0 && drop <= HIPS_DROP_MAX * reach + 1e-9, "{drop}");
    let reached = leg.reached_ankle(beyond, drop);
    assert!(
        (DVec2::new(reached.x, reached.z) - beyond.anchor).length() < 1e-6,
        "{reached}"
    );
    let lowered = leg.turn(beyond, drop);
    assert!((lowered.ankle.as_dvec3() - reached).length() < 1e-5);
    // The chain's own ankle as the target turns (almost) nothing.
    let at = DVec2::new(f64::from(leg.ankle.x), f64::from(leg.ankle.z));
    let same = leg.turn(
        LegTarget {
            anchor: at,
            release: 0.0,
        },
        0.0,
    );
    assert!((same.ankle - leg.ankle).length() < 1e-5);
    assert!(
        same.thigh
            .angle_between(rotations[chain.joints[chain.joints.len() - 2]])
            < 1e-3
    );
}

#[stride_test]
fn the_same_walk_gives_the_same_pose_bits_twice() {
    use crate::planner::fuzzy_planner::FuzzyPlanner;
    use crate::scene::document::Scene;
    use crate::sim::world::{SimSettings, World};
    let character = default_character();
    let scene = Scene::from_json(include_str!("../../../../public/scenes/semi-cluttered.json")).unwrap();
    let world = || {
        World::new(
            scene.clone(),
            std::sync::Arc::clone(&character),
            &FuzzyPlanner::default(),
            SimSettings::default(),
        )
        .unwrap()
    };
    let (mut a, mut b) = (world(), world());
    let n = character.joint_count();
    let (mut ra, mut rb) = (vec![Quat::IDENTITY; n], vec![Quat::IDENTITY; n]);
    let (mut ha, mut hb) = (Vec3::ZERO, Vec3::ZERO);
    let mut locked = 0;
    for _ in 0..300 {
        a.step();
        b.step();
        assert!(a.pose(0, &mut ha, &mut ra, &mut []) && b.pose(0, &mut hb, &mut rb, &mut []));
        let bits = |h: Vec3, r: &[Quat]| {
            let mut v: Vec<u32> = h.to_array().map(f32::to_bits).to_vec();
            v.extend(r.iter().flat_map(|q| q.to_array().map(f32::to_bits)));
            v
        };
        assert_eq!(bits(ha, &ra), bits(hb, &rb));
        locked += a.agents()[0].foot_lock.targets().iter().flatten().count();
    }
    assert!(locked > 100, "{locked}");
}
