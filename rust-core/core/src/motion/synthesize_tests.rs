//! Tests of every kind of synthesized clip (`motion/synthesize.rs`): on the stick walker of the
//! classifier's tests (hips, two ankles whose footprints stay put while planted, a head), whose
//! walk is a take that does not loop and whose set has an idle, and on the shared characters.
//! Each checks the measured turn rate or speed of what was made, that its planted feet stay,
//! and how it is marked.

use glam::Vec3;

use super::analysis::ClipAnalysis;
use super::build::BuildOptions;
use super::classify::tests::{clip_of, facing_z, skeleton, standing, walk, Motion, FPS, HALF_WIDTH};
use super::clip::Clip;
use super::database::{ClipInfo, MotionDb, SourceInfo};
use super::footskate::{clip_slides, SkateStats};
use super::humanoid::HumanoidMap;
use super::manifest::ClipManifest;
use super::source::{ImportedClip, ImportedMotion, SourceKind};
use super::synthesize::*;
use super::types::Interval;

/// The walker's set: a 3 s walk at 1.2 m/s that starts and ends moving (not a loop, so its
/// steady steps are the source) and a 2 s idle.
fn walker_set() -> ImportedMotion {
    let idle = clip_of(
        "idle",
        2.0,
        &Motion {
            root: |t| [0.005 * libm::sin(t * 3.0), 0.0],
            yaw: facing_z,
            height: standing,
            steps: false,
        },
    );
    let take = ClipManifest {
        looping: Some(false),
        ..ClipManifest::default()
    };
    ImportedMotion {
        skeleton: skeleton(),
        clips: vec![
            ImportedClip {
                clip: walk(),
                stated: take,
            },
            ImportedClip {
                clip: idle,
                stated: ClipManifest::default(),
            },
        ],
        notes: Vec::new(),
    }
}

fn build_walker() -> MotionDb {
    let source = SourceInfo {
        file: "walker.glb".into(),
        kind: SourceKind::Glb,
        fps: FPS,
        files: Vec::new(),
    };
    MotionDb::build(&walker_set(), source, &BuildOptions::default())
        .unwrap()
        .0
}

fn made(db: &MotionDb, kind: SynthKind) -> Vec<(usize, &ClipInfo, Synthesized)> {
    (db.clip_info.iter().enumerate())
        .filter_map(|(c, info)| Some((c, info, info.synthesized.filter(|s| s.kind == kind)?)))
        .collect()
}

fn intervals_of(db: &MotionDb, clip: usize) -> Vec<&Interval> {
    db.intervals.iter().filter(|i| i.clip == clip).collect()
}

/// Slides of the planted ankles over a clip's intervals, mm/frame.
fn skate(db: &MotionDb, clip: usize) -> SkateStats {
    let values: Vec<f64> = intervals_of(db, clip)
        .iter()
        .flat_map(|i| clip_slides(&db.analyses[clip], db.clips[clip].fps, i.start, i.end))
        .collect();
    SkateStats::from_values(&values)
}

trait SourceClip {
    fn source_index_clip(&self, db: &MotionDb) -> usize;
}
impl SourceClip for ClipInfo {
    /// The database's clip of the file clip this one was made from.
    fn source_index_clip(&self, db: &MotionDb) -> usize {
        (db.clip_info.iter())
            .position(|c| c.synthesized.is_none() && c.source_index == self.source_index)
            .unwrap()
    }
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = values.collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

#[test]
fn the_walkers_take_gets_turns_of_its_steady_steps_with_planted_feet() {
    let db = build_walker();
    let turns = made(&db, SynthKind::Turn);
    let rates: Vec<f64> = turns.iter().map(|t| t.2.turn_rate_deg).collect();
    assert_eq!(rates, TURN_RATES_DEG.to_vec(), "the take's turns");
    for (c, info, s) in &turns {
        let [a, b] = s.span.expect("a take's turn names the steps it was made of");
        assert!(
            a >= 0.0 && b <= 3.0 + 1e-9 && b - a >= 1.0,
            "{}: span {a}-{b}",
            info.name
        );
        assert_eq!(info.source_index, 0);
        assert!(info.name.contains("turn") && info.name.contains(&format!("{a:.2}")));
        let its = intervals_of(&db, *c);
        assert!(its.len() >= 2, "{}", info.name);
        let rate = mean(its.iter().map(|i| i.turn_rate));
        assert!(
            (rate - s.turn_rate_deg).abs() < 6.0,
            "{}: turns {rate} deg/s",
            info.name
        );
        assert!((mean(its.iter().map(|i| i.speed)) - 1.2).abs() < 0.1);
        // The turn is made about the planted foot: single stance does not slide, and in
        // double support the foot about to lift slides the turn times the feet's distance
        // (a step, 0.6 m: 60 deg/s = 21 mm/frame); the contact test also counts a frame or
        // two of a foot landing or lifting, within a leg length of the hips.
        let st = skate(&db, *c);
        assert!(st.count > 20, "{}: {st:?}", info.name);
        let per_m = s.turn_rate_deg.abs().to_radians() / f64::from(FPS) * 1000.0;
        assert!(
            st.max_mm <= per_m * 0.9,
            "{}: {st:?} against {}",
            info.name,
            per_m * 0.9
        );
        assert!(st.mean_mm < 0.25 * per_m * 0.6, "{}: {st:?}", info.name);
    }
}

#[test]
fn a_turn_about_the_planted_foot_keeps_it_still_where_the_root_turn_slides() {
    let clip = walk();
    let map = HumanoidMap::find(&skeleton()).unwrap();
    let a = ClipAnalysis::new(&skeleton(), &map, &clip);
    let planted = turn_warp_planted(&clip, 60.0, &a);
    let about_root = turn_warp(&clip, 60.0);
    let slide = |c: &Clip| {
        let w = ClipAnalysis::new(&skeleton(), &map, c);
        // Single-stance frames of the source: exactly one foot in contact at f and f + 1.
        let mut out = Vec::new();
        for f in 0..c.frames - 1 {
            let held: Vec<usize> = (0..2)
                .filter(|&s| a.contacts[f][s] && a.contacts[f + 1][s])
                .collect();
            if let [side] = held[..] {
                let d = w.feet[f + 1][side] - w.feet[f][side];
                out.push(f64::from(libm::hypotf(d.x, d.z)) * 1000.0);
            }
        }
        SkateStats::from_values(&out)
    };
    let (p, r) = (slide(&planted), slide(&about_root));
    assert!(p.count > 30);
    assert!(p.max_mm < 0.2, "about the planted foot: {p:?}");
    assert!(r.mean_mm > 3.0, "about the root: {r:?}");
    // Both turn the heading at the rate.
    let h = ClipAnalysis::new(&skeleton(), &map, &planted).heading;
    let rate = (h[75] - h[15]).to_degrees() / 2.0;
    assert!((rate - 60.0).abs() < 1.0, "{rate}");
}

#[test]
fn speed_variants_play_the_steps_faster_or_slower_with_planted_feet() {
    let db = build_walker();
    let speeds = made(&db, SynthKind::Speed);
    let scales: Vec<f64> = speeds.iter().map(|s| s.2.speed_scale).collect();
    assert_eq!(scales, SPEED_SCALES.to_vec());
    let source = skate(&db, 0);
    for (c, info, s) in &speeds {
        assert_eq!(s.turn_rate_deg, 0.0);
        assert!(
            info.name.contains(&format!("speed x{:.2}", s.speed_scale)),
            "{}",
            info.name
        );
        let its = intervals_of(&db, *c);
        let speed = mean(its.iter().map(|i| i.speed));
        assert!(
            (speed - 1.2 * s.speed_scale).abs() < 0.04,
            "{}: {speed} m/s",
            info.name
        );
        // Steps last 1 / scale as long.
        let step = mean(its.iter().map(|i| i.end - i.start));
        assert!(
            (step - STEP_S_OF_WALKER / s.speed_scale).abs() < 0.05,
            "{}: steps of {step} s",
            info.name
        );
        // The same planted frames, played faster or slower: a landing foot moving slower for
        // a frame is counted as planted by the contact test, so the mean, not the maximum.
        let st = skate(&db, *c);
        assert!(
            st.mean_mm < source.mean_mm + 0.3,
            "{}: {st:?} against {source:?}",
            info.name
        );
    }
}
const STEP_S_OF_WALKER: f64 = super::classify::tests::STEP_S;

#[test]
fn a_set_with_an_idle_and_no_start_gets_a_start_and_a_stop_holding_a_foot() {
    let db = build_walker();
    let map = HumanoidMap::find(&skeleton()).unwrap();
    let still = super::classify::STILL_SPEED_FACTOR * f64::from(map.leg_length(&skeleton()));
    for kind in [SynthKind::Start, SynthKind::Stop] {
        let m = made(&db, kind);
        assert_eq!(m.len(), 1, "{}", kind.name());
        let (c, info, s) = m[0];
        assert_eq!(s.idle_index, Some(1), "made with the idle");
        assert!(
            info.name.contains("from idle") || info.name.contains("to idle"),
            "{}",
            info.name
        );
        let a = &db.analyses[c];
        let n = a.frames();
        let k = (0.2 * f64::from(FPS)) as usize;
        let speed_over = |f0: usize, f1: usize| {
            let (g0, g1) = (a.ground[f0], a.ground[f1]);
            libm::hypot(g1[0] - g0[0], g1[1] - g0[1]) * f64::from(FPS) / (f1 - f0) as f64
        };
        // The standing end is slow, the walking end at the walk's speed.
        let (standing_end, walking_end) = match kind {
            SynthKind::Start => (speed_over(0, k), speed_over(n - 1 - k, n - 1)),
            _ => (speed_over(n - 1 - k, n - 1), speed_over(0, k)),
        };
        assert!(
            standing_end < 2.0 * still,
            "{}: {standing_end} m/s at the standing end",
            info.name
        );
        assert!(
            walking_end > 0.8,
            "{}: {walking_end} m/s at the walking end",
            info.name
        );
        // Through the crossfade one foot does not move.
        let blend = (BLEND_MIN_S * f64::from(FPS)).round() as usize;
        let frames: Vec<usize> = match kind {
            SynthKind::Start => (0..=blend).collect(),
            _ => (n - 1 - blend..n).collect(),
        };
        let drift = |side: usize| {
            let p0 = a.feet[frames[0]][side];
            frames
                .iter()
                .map(|&f| (a.feet[f][side] - p0).length())
                .fold(0.0f32, f32::max)
        };
        let held = drift(0).min(drift(1));
        assert!(held < 0.002, "{}: the held foot moves {held} m", info.name);
        // The pose ends (starts) as the idle's: the feet side by side.
        let standing_frame = if kind == SynthKind::Start { 0 } else { n - 1 };
        let apart = a.feet[standing_frame][0] - a.feet[standing_frame][1];
        assert!((apart.length() - 2.0 * HALF_WIDTH).abs() < 0.05, "{apart}");
        // A start is one interval; a stop is its step, then the standing it ends with, at rest.
        let its = intervals_of(&db, c);
        if kind == SynthKind::Start {
            assert_eq!(its.len(), 1);
        } else {
            assert_eq!(its.len(), 2, "{}: the step and the standing", info.name);
            let stand = its[1];
            assert!(stand.speed < 0.05 && stand.turn_rate.abs() < 5.0, "{stand:?}");
            assert!((stand.duration() - crate::motion::synthesize::STOP_HOLD_S).abs() < 0.05);
        }
    }
}

#[test]
fn an_idle_turns_on_the_spot_at_its_rates_pivoting_its_feet() {
    let db = build_walker();
    let m = made(&db, SynthKind::TurnInPlace);
    let rates: Vec<f64> = m.iter().map(|t| t.2.turn_rate_deg).collect();
    assert_eq!(rates, TURN_IN_PLACE_DEG.to_vec());
    for (c, info, s) in &m {
        assert_eq!(info.source_index, 1, "made from the idle");
        assert!(info.name.contains("turn in place"));
        let its = intervals_of(&db, *c);
        assert_eq!(its.len(), 2, "2 s in intervals of 1 s");
        for i in &its {
            assert!(i.speed < 0.05, "{}: {} m/s", info.name, i.speed);
            assert!(
                (i.turn_rate - s.turn_rate_deg).abs() < 5.0,
                "{}: {}",
                info.name,
                i.turn_rate
            );
        }
        // Both feet stay planted and pivot about the hips: each slides the turn times its
        // distance from them (0.1 m), no more.
        let st = skate(&db, *c);
        let pivot = s.turn_rate_deg.abs().to_radians() * f64::from(HALF_WIDTH) / f64::from(FPS) * 1000.0;
        assert!(st.count > 100);
        assert!(
            st.max_mm < pivot * 1.1 + 0.2,
            "{}: {st:?} against {pivot}",
            info.name
        );
    }
}

#[test]
fn every_kind_is_made_again_to_the_bit_when_the_source_is_attached() {
    let db = build_walker();
    for kind in SynthKind::ALL {
        assert!(!made(&db, kind).is_empty(), "no {}", kind.name());
    }
    let json = db.to_json();
    let mut back = MotionDb::from_json(&json).unwrap();
    back.attach_imported(&walker_set()).unwrap();
    assert_eq!(back.clips, db.clips);
    assert_eq!(back.to_json(), json);
}

#[test]
fn the_record_reads_old_documents_and_refuses_bad_ones() {
    let read = |s: &str| {
        let v: serde_json::Value = serde_json::from_str(s).unwrap();
        <Synthesized as crate::io::json_reader::FromJson>::from_json(
            &v,
            &crate::io::json_path::JsonPath::root("synthesized"),
        )
    };
    let write = |s: &Synthesized| {
        let mut w = crate::io::json_writer::JsonWriter::compact();
        crate::io::json_writer::ToJson::write_json(s, &mut w);
        w.finish()
    };
    // Written before the other kinds: a turn of the whole clip, and written the same way back.
    let old = read(r#"{"turn_rate_deg": -30}"#).unwrap();
    assert_eq!(old, Synthesized::turn(-30.0, None));
    assert_eq!(write(&old), r#"{"turn_rate_deg":-30.0}"#);
    for s in [
        Synthesized::speed(0.8, Some([1.0, 2.0])),
        Synthesized::start_or_stop(SynthKind::Stop, [0.5, 1.0], 3),
        Synthesized::turn_in_place(90.0, [0.0, 2.0]),
    ] {
        assert_eq!(read(&write(&s)).unwrap(), s, "{}", write(&s));
    }
    assert!(read(r#"{"kind": "start", "turn_rate_deg": 0, "span": [0, 1]}"#).is_err());
    assert!(read(r#"{"kind": "skip", "turn_rate_deg": 0}"#).is_err());
    assert!(read(r#"{"kind": "speed", "turn_rate_deg": 0, "speed_scale": 9}"#).is_err());
    assert!(read(r#"{"turn_rate_deg": 0, "span": [2, 1]}"#).is_err());
    assert!(Synthesized::speed(1.2, None).describe().contains("120%"));
    assert!(Synthesized::turn_in_place(-45.0, [0.0, 2.0])
        .describe()
        .contains("on the spot at -45"));
}

fn shared(rels: &[&str]) -> Option<MotionDb> {
    let dir = crate::test_support::shared_dir()?.join("motion-data");
    let bytes: Vec<(String, Vec<u8>)> = rels
        .iter()
        .map(|r| {
            let p = dir.join(r);
            (p.to_string_lossy().into_owned(), std::fs::read(&p).unwrap())
        })
        .collect();
    let files: Vec<crate::io::import::SourceFile<'_>> = bytes
        .iter()
        .map(|(name, b)| crate::io::import::SourceFile {
            name,
            bytes: b,
            base_dir: None,
        })
        .collect();
    let (db, _) = MotionDb::build_from_files(&files, &BuildOptions::default()).unwrap();
    let json = db.to_json();
    let loaded = MotionDb::load_set(&json, &files).unwrap();
    assert_eq!(loaded.clips, db.clips, "made again on attach");
    Some(db)
}

/// CMU 131's takes start, walk and stop and do not loop: the steady straight steps of each give
/// its turns, which turn at their rates and travel at the walk's speed.
#[test]
fn the_cmu_takes_get_walking_turns_from_their_straight_steps() {
    let Some(db) = shared(&[
        "cmu-mocap-131-start-walk-stop/131_01.bvh",
        "cmu-mocap-131-start-walk-stop/131_02.bvh",
    ]) else {
        return;
    };
    let turns = made(&db, SynthKind::Turn);
    for rate in TURN_RATES_DEG {
        let of_rate: Vec<_> = turns.iter().filter(|t| t.2.turn_rate_deg == rate).collect();
        assert_eq!(of_rate.len(), 2, "one from each take at {rate}");
        for (c, info, s) in of_rate {
            assert!(s.span.is_some(), "{}", info.name);
            let its = intervals_of(&db, *c);
            let r = mean(its.iter().map(|i| i.turn_rate));
            assert!((r - rate).abs() < 8.0, "{}: {r} deg/s", info.name);
            // The planted feet slide no more than in the take itself (4.2 and 3.7 mm/frame
            // mean at 30 fps: the capture's own foot-skate).
            let (own, st) = (skate(&db, info.source_index_clip(&db)), skate(&db, *c));
            assert!(
                st.mean_mm < own.mean_mm + 1.0,
                "{}: {st:?} against the take's {own:?}",
                info.name
            );
        }
    }
    // 131_01's walk is the faster: 1.2-1.3 m/s.
    let fast = turns.iter().find(|t| t.1.name.starts_with("131_01")).unwrap();
    let v = mean(intervals_of(&db, fast.0).iter().map(|i| i.speed));
    assert!((1.0..1.5).contains(&v), "{v}");
    // They start and stop on their own: nothing of that is made.
    assert!(made(&db, SynthKind::Start).is_empty() && made(&db, SynthKind::Stop).is_empty());
}

/// Quaternius' cyberpunk character has an idle but no start, stop or turn on the spot: they are
/// made from its stillest idle (`Idle_Neutral`, not an emote).
#[test]
fn quaternius_starts_stops_and_turns_on_the_spot_from_its_idle() {
    let Some(db) = shared(&["quaternius-cyberpunk-cc0/Character.glb"]) else {
        return;
    };
    for kind in [SynthKind::Start, SynthKind::Stop, SynthKind::TurnInPlace] {
        let m = made(&db, kind);
        assert!(!m.is_empty(), "no {}", kind.name());
        for (c, info, s) in m {
            assert!(info.name.contains("Idle_Neutral"), "{}", info.name);
            let its = intervals_of(&db, c);
            assert!(!its.is_empty());
            if kind == SynthKind::TurnInPlace {
                for i in its {
                    assert!(
                        (i.turn_rate - s.turn_rate_deg).abs() < 8.0,
                        "{}: {}",
                        info.name,
                        i.turn_rate
                    );
                    assert!(i.speed < 0.1);
                }
            }
        }
    }
    let speeds = made(&db, SynthKind::Speed);
    assert!(!speeds.is_empty(), "a walk and two runs are not several speeds");
}

#[test]
fn excerpt_and_time_scale_keep_frames_and_joints() {
    let clip = walk();
    let e = excerpt(&clip, 0.5, 1.5);
    assert_eq!(e.frames, 31);
    assert_eq!(e.translation(0, 0), clip.translation(15, 0));
    assert!(!e.looping);
    let s = time_scale(&clip, 1.25);
    assert_eq!(s.frames, 73);
    let v: Vec3 = s.translation(72, 0) - s.translation(0, 0);
    // The whole 3 s walk (3.6 m) in 2.4 s.
    assert!((v.length() - 3.6).abs() < 0.01, "{v}");
    assert!((s.duration() as f64 - 2.4).abs() < 1e-4);
}

/// The measurement behind the turn-rate cap (`motion/synthesize.rs`, `docs/motion.md`): each
/// shared straight cycle turned about its planted foot at 30-150 deg/s, with the turn per step
/// (how far the planted foot spins on the spot), and the planted ankles' slide before the run
/// time's lock over the source's own (the foot about to lift, dragged through double support).
/// `cargo test --release -p stride-core --lib turn_rate_cap -- --ignored --nocapture`.
#[test]
#[ignore]
fn turn_rate_cap_measured_on_the_shared_cycles() {
    let Some(dir) = crate::test_support::shared_dir() else {
        return;
    };
    let files = [
        "kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb",
        "kaykit-character-animations-cc0/Rig_Medium_MovementAdvanced.glb",
        "threejs-robotexpressive/RobotExpressive.glb",
        "khronos-cesiumman/CesiumMan.glb",
        "quaternius-cyberpunk-cc0/Character.glb",
    ];
    println!("| clip | m/s | step s | rate deg/s | turn per step deg | circle radius, leg lengths | planted slide over the source's, mm/frame (mean / max) |");
    for rel in files {
        let path = dir.join("motion-data").join(rel);
        let bytes = std::fs::read(&path).unwrap();
        let options = BuildOptions {
            synthesize_turns: false,
            ..BuildOptions::default()
        };
        let (db, _) = MotionDb::build_from_bytes(&bytes, &path.to_string_lossy(), None, &options).unwrap();
        let map = HumanoidMap::find(&db.skeleton).unwrap();
        for (c, info) in db.clip_info.iter().enumerate() {
            let its = intervals_of(&db, c);
            let speed = mean(its.iter().map(|i| i.speed));
            let turn = mean(its.iter().map(|i| i.turn_rate));
            if !(info.looping && speed > 0.2 && turn.abs() < STRAIGHT_DEG) {
                continue;
            }
            let step = mean(its.iter().map(|i| i.end - i.start));
            let clip = &db.clips[c];
            let a = &db.analyses[c];
            let slides = |cl: &Clip| {
                let w = ClipAnalysis::new(&db.skeleton, &map, cl);
                let v: Vec<f64> = its
                    .iter()
                    .flat_map(|i| clip_slides(&w, cl.fps, i.start, i.end))
                    .collect();
                SkateStats::from_values(&v)
            };
            let own = slides(clip);
            for rate in [30.0, 60.0, 90.0, 120.0, 150.0] {
                let st = slides(&turn_warp_planted(clip, rate, a));
                println!(
                    "| {} {} | {speed:.2} | {step:.2} | {rate:.0} | {:.0} | {:.2} | {:.2} / {:.2} |",
                    rel.rsplit('/').next().unwrap(),
                    info.name,
                    rate * step,
                    speed / f64::to_radians(rate) / f64::from(map.leg_length(&db.skeleton)),
                    st.mean_mm - own.mean_mm,
                    st.max_mm - own.max_mm
                );
            }
        }
    }
}
