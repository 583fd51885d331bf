//! The BVH importer (`io::bvh`, cargo feature `bvh`, on by default) through
//! `motion::source::import`.
//!
//! Seeds: a take written from the shipped character (its skeleton and a clip as BVH channels,
//! so the run needs nothing outside the repository) and `../shared`'s CMU takes cut to their
//! first 30 frames, plus a few cases of a whole CMU take. Mutations: the frame count
//! (`Frames: 999999999`) and frame time, channel counts and names, hierarchy nesting (blocks
//! duplicated into themselves, chains of thousands of joints, braces dropped or added), OFFSET
//! and motion numbers (nan, inf, 1e400, 3.4e38), rows cut or doubled, truncation, raw bytes.
#![cfg(feature = "bvh")]

use glam::EulerRot;
use stride_core::io::import::import;
use stride_core::motion::source::SourceKind;

use crate::support::{
    case_count, mutate_bytes, repo_file, run_cases, shared_file, within_limit, Mutant, Rng,
};

/// The shipped character's skeleton and its first clip's first frames, as BVH text in metres.
fn take_of_the_shipped_character() -> String {
    let glb = std::fs::read(repo_file("public/models/character.glb")).expect("public/models/character.glb");
    let m = import(&glb, SourceKind::Glb, None, 30.0).expect("character.glb imports");
    let joints = &m.skeleton.joints;
    let clip = &m.clips[m.clips.len() / 2].clip;
    let mut text = String::from("HIERARCHY\n");
    fn block(j: usize, depth: usize, joints: &[stride_core::motion::skeleton::Joint], text: &mut String) {
        let pad = "  ".repeat(depth);
        let word = if j == 0 { "ROOT" } else { "JOINT" };
        let o = joints[j].bind_translation;
        text.push_str(&format!(
            "{pad}{word} {}\n{pad}{{\n",
            joints[j].name.replace(' ', "_")
        ));
        text.push_str(&format!("{pad}  OFFSET {} {} {}\n", o.x, o.y, o.z));
        if j == 0 {
            text.push_str(&format!(
                "{pad}  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
            ));
        } else {
            text.push_str(&format!("{pad}  CHANNELS 3 Zrotation Yrotation Xrotation\n"));
        }
        let children: Vec<usize> = (0..joints.len())
            .filter(|&c| joints[c].parent == Some(j))
            .collect();
        if children.is_empty() {
            text.push_str(&format!(
                "{pad}  End Site\n{pad}  {{\n{pad}    OFFSET 0 -0.05 0\n{pad}  }}\n"
            ));
        }
        for c in children {
            block(c, depth + 1, joints, text);
        }
        text.push_str(&format!("{pad}}}\n"));
    }
    block(0, 0, joints, &mut text);
    // Channels in the order the hierarchy lists the joints (depth first).
    let mut order = Vec::new();
    let mut stack = vec![0usize];
    while let Some(j) = stack.pop() {
        order.push(j);
        let children: Vec<usize> = (0..joints.len())
            .filter(|&c| joints[c].parent == Some(j))
            .collect();
        stack.extend(children.into_iter().rev());
    }
    let frames = clip.frames.min(20);
    text.push_str(&format!(
        "MOTION\nFrames: {frames}\nFrame Time: {}\n",
        1.0 / clip.fps
    ));
    for f in 0..frames {
        let mut row = Vec::new();
        for &j in &order {
            if j == 0 {
                let t = clip.translation(f, 0);
                row.extend([t.x, t.y, t.z]);
            }
            let (z, y, x) = clip.rotation(f, j).to_euler(EulerRot::ZYX);
            row.extend([z.to_degrees(), y.to_degrees(), x.to_degrees()]);
        }
        let row: Vec<String> = row.iter().map(|v| format!("{v:.4}")).collect();
        text.push_str(&row.join(" "));
        text.push('\n');
    }
    text
}

/// A BVH take cut to its first `frames` frames (the `Frames:` line says so).
fn first_frames(text: &str, frames: usize) -> String {
    let (head, motion) = text.split_once("MOTION").expect("a MOTION section");
    let mut lines = motion.lines().filter(|l| !l.trim().is_empty());
    let mut out = format!("{head}MOTION\n");
    lines.next(); // Frames:
    out.push_str(&format!("Frames: {frames}\n"));
    out.push_str(lines.next().expect("Frame Time line"));
    out.push('\n');
    for line in lines.take(frames) {
        out.push_str(line);
        out.push('\n');
    }
    out
}

struct Seeds {
    small: Vec<(String, String)>,
    whole: Option<String>,
}

fn seeds() -> Seeds {
    let mut small = vec![("character take".to_string(), take_of_the_shipped_character())];
    let mut whole = None;
    for name in ["131_01.bvh", "131_02.bvh"] {
        if let Some(path) = shared_file(&format!("motion-data/cmu-mocap-131-start-walk-stop/{name}")) {
            let text = std::fs::read_to_string(path).expect("read");
            small.push((format!("{name} (30 frames)"), first_frames(&text, 30)));
            whole.get_or_insert(text);
        }
    }
    Seeds { small, whole }
}

fn read(bytes: &[u8]) -> Result<(), String> {
    import(bytes, SourceKind::Bvh, None, 30.0)
        .map(|_| ())
        .map_err(|e| e.message().to_string())
}

const FRAME_COUNTS: &[&str] = &[
    "0",
    "-1",
    "1",
    "2",
    "31",
    "999999999",
    "1000000",
    "1e6",
    "1e7",
    "1.5",
    "nan",
    "inf",
    "1e400",
    "",
    "abc",
];
const FRAME_TIMES: &[&str] = &[
    "0",
    "-0.0083",
    "1e-30",
    "1e-45",
    "9.99",
    "10",
    "0.6",
    "nan",
    "inf",
    "1e400",
    "0.0083333",
    "",
];
const CHANNEL_COUNTS: &[&str] = &[
    "0",
    "1",
    "3",
    "5",
    "6",
    "7",
    "99",
    "-1",
    "6.5",
    "nan",
    "999999999",
];
const CHANNEL_NAMES: &[&str] = &[
    "Wrotation",
    "Xposition",
    "Zrotation",
    "rotation",
    "Xrot",
    "XPOSITION",
    "{",
    "}",
];
const NUMBERS: &[&str] = &[
    "nan", "inf", "-inf", "1e400", "-1e400", "3.4e38", "-3.4e38", "1e30", "1e-45", "0", "100", "-2000", "x",
    "0x10", "1,5", "--1", "1e", ".", "NaN",
];

/// Index of a random line whose first word is `word` (case-insensitive), if any.
fn line_starting(lines: &[String], word: &str, rng: &mut Rng) -> Option<usize> {
    let found: Vec<usize> = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| {
            l.split_whitespace()
                .next()
                .is_some_and(|w| w.eq_ignore_ascii_case(word))
        })
        .map(|(i, _)| i)
        .collect();
    (!found.is_empty()).then(|| *rng.pick(&found))
}

/// Replaces word `k` of line `i` (or appends when short).
fn set_word(lines: &mut [String], i: usize, k: usize, to: &str) -> String {
    let mut words: Vec<String> = lines[i].split_whitespace().map(str::to_string).collect();
    let old = words.get(k).cloned().unwrap_or_default();
    if k < words.len() {
        words[k] = to.to_string();
    } else {
        words.push(to.to_string());
    }
    lines[i] = words.join(" ");
    format!("line {i} word {k}: {old:?} -> {to:?}")
}

/// The line range of the block opened by the JOINT/ROOT at line `i` (to its closing brace).
fn block_end(lines: &[String], i: usize) -> usize {
    let mut depth = 0i32;
    for (k, l) in lines.iter().enumerate().skip(i) {
        for c in l.chars() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        return k;
                    }
                }
                _ => {}
            }
        }
    }
    lines.len() - 1
}

fn first_motion_row(lines: &[String]) -> usize {
    lines
        .iter()
        .position(|l| l.trim_start().starts_with("Frame Time"))
        .map_or(lines.len(), |i| i + 1)
}

fn edit(lines: &mut Vec<String>, rng: &mut Rng) -> String {
    match rng.below(11) {
        0 => match line_starting(lines, "Frames:", rng) {
            Some(i) => set_word(lines, i, 1, rng.word(FRAME_COUNTS)),
            None => "no Frames line".into(),
        },
        1 => match line_starting(lines, "Frame", rng) {
            Some(i) => set_word(lines, i, 2, rng.word(FRAME_TIMES)),
            None => "no Frame Time line".into(),
        },
        2 => match line_starting(lines, "CHANNELS", rng) {
            Some(i) => set_word(lines, i, 1, rng.word(CHANNEL_COUNTS)),
            None => "no CHANNELS line".into(),
        },
        3 => match line_starting(lines, "CHANNELS", rng) {
            Some(i) => {
                let k = 2 + rng.below(6);
                set_word(lines, i, k, rng.word(CHANNEL_NAMES))
            }
            None => "no CHANNELS line".into(),
        },
        4 => match line_starting(lines, "OFFSET", rng) {
            Some(i) => {
                let k = 1 + rng.below(3);
                set_word(lines, i, k, rng.word(NUMBERS))
            }
            None => "no OFFSET line".into(),
        },
        5 => {
            // A joint's block copied into itself: one level deeper each time.
            match line_starting(lines, "JOINT", rng) {
                Some(i) => {
                    let end = block_end(lines, i);
                    let block: Vec<String> = lines[i..=end].to_vec();
                    let at = i + 2 + rng.below(end - i);
                    let at = at.min(end);
                    lines.splice(at..at, block);
                    format!("block of line {i}..={end} copied into itself at {at}")
                }
                None => "no JOINT".into(),
            }
        }
        6 => {
            // A chain of joints, with or without channels of their own.
            let n = *rng.pick(&[50, 1_000, 1_100, 5_000]);
            let channels = if rng.chance(0.5) {
                "CHANNELS 0"
            } else {
                "CHANNELS 3 Zrotation Yrotation Xrotation"
            };
            let Some(i) = line_starting(lines, "JOINT", rng) else {
                return "no JOINT".into();
            };
            let mut chain = Vec::with_capacity(4 * n + 4);
            for k in 0..n {
                chain.push(format!("JOINT chain{k}"));
                chain.push("{".into());
                chain.push("OFFSET 0 -0.001 0".into());
                chain.push(channels.into());
            }
            chain.extend([
                "End Site".into(),
                "{".into(),
                "OFFSET 0 -0.01 0".into(),
                "}".into(),
            ]);
            chain.extend(std::iter::repeat_n("}".to_string(), n));
            let at = (i + 4).min(lines.len());
            lines.splice(at..at, chain);
            format!("a chain of {n} joints ({channels}) inserted at line {at}")
        }
        7 => {
            let braces: Vec<usize> = (0..first_motion_row(lines))
                .filter(|&i| lines[i].trim() == "}" || lines[i].trim() == "{")
                .collect();
            if braces.is_empty() {
                return "no braces".into();
            }
            let i = *rng.pick(&braces);
            match rng.below(3) {
                0 => {
                    let l = lines.remove(i);
                    format!("line {i} {l:?} removed")
                }
                1 => {
                    lines.insert(i, "}".into());
                    format!("'}}' inserted at line {i}")
                }
                _ => {
                    let what = *rng.pick(&["End Site", "JOINT x", "ROOT again", "End Site\n{\nOFFSET 0 0 0"]);
                    lines.insert(i, what.into());
                    format!("{what:?} inserted at line {i}")
                }
            }
        }
        8 | 9 => {
            // Motion numbers.
            let first = first_motion_row(lines);
            if first >= lines.len() {
                return "no motion rows".into();
            }
            let i = first + rng.below(lines.len() - first);
            let words = lines[i].split_whitespace().count().max(1);
            match rng.below(5) {
                0 => {
                    lines.remove(i);
                    format!("motion row {i} removed")
                }
                1 => {
                    let l = lines[i].clone();
                    lines.insert(i, l);
                    format!("motion row {i} doubled")
                }
                2 => {
                    let mut w: Vec<&str> = lines[i].split_whitespace().collect();
                    let k = rng.below(words.min(w.len().max(1)));
                    if k < w.len() {
                        w.remove(k);
                    }
                    lines[i] = w.join(" ");
                    format!("motion row {i}: value {k} removed")
                }
                _ => {
                    let k = rng.below(words);
                    set_word(lines, i, k, rng.word(NUMBERS))
                }
            }
        }
        _ => {
            let k = line_starting(lines, "MOTION", rng).unwrap_or(0);
            let l = lines.remove(k);
            format!("line {k} {l:?} removed")
        }
    }
}

fn mutant(seeds: &Seeds, rng: &mut Rng) -> Mutant {
    if let Some(whole) = seeds.whole.as_ref().filter(|_| rng.chance(0.003)) {
        let mut lines: Vec<String> = whole.lines().map(str::to_string).collect();
        let what = edit(&mut lines, rng);
        return Mutant {
            description: format!("131_01.bvh (whole): {what}"),
            bytes: lines.join("\n").into_bytes(),
        };
    }
    let (name, text) = rng.pick(&seeds.small);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut steps = Vec::new();
    for _ in 0..*rng.pick(&[1, 1, 1, 2, 3]) {
        steps.push(edit(&mut lines, rng));
    }
    let mut bytes = lines.join("\n").into_bytes();
    if rng.chance(0.15) {
        steps.push(mutate_bytes(&mut bytes, rng, b"{}\n \t0123456789.-eE"));
    }
    Mutant {
        description: format!("{name}: {}", steps.join("; ")),
        bytes,
    }
}

#[test]
#[ignore = "release: scripts/test.sh runs it with --ignored"]
fn bvh_reader_fuzz() {
    let seeds = seeds();
    for (name, text) in &seeds.small {
        read(text.as_bytes()).unwrap_or_else(|e| panic!("seed {name} does not import: {e}"));
    }
    run_cases("BVH", case_count(10_000), |rng| mutant(&seeds, rng), read);
}

#[test]
fn bvh_seed_take_imports() {
    let text = take_of_the_shipped_character();
    within_limit("character take", text.len(), || read(text.as_bytes())).unwrap();
}

/// A two-joint take: `frames` and `frame_time` as given, `channels` per joint, `rows` rows of
/// zeros.
fn tiny_take(frames: &str, frame_time: &str, channels: usize, rows: usize) -> String {
    let names = [
        "Xposition",
        "Yposition",
        "Zposition",
        "Zrotation",
        "Yrotation",
        "Xrotation",
    ];
    let list = names[..channels].join(" ");
    let row = vec!["0"; 2 * channels].join(" ");
    format!(
        "HIERARCHY\nROOT Hips\n{{\nOFFSET 0 0 0\nCHANNELS {channels} {list}\nJOINT Leg\n{{\nOFFSET 0 -0.5 0\n\
         CHANNELS {channels} {list}\nEnd Site\n{{\nOFFSET 0 -0.4 0\n}}\n}}\n}}\nMOTION\nFrames: {frames}\n\
         Frame Time: {frame_time}\n{}",
        format!("{row}\n").repeat(rows)
    )
}

fn refused(what: &str, text: &str) -> String {
    within_limit(what, text.len(), || read(text.as_bytes())).expect_err(what)
}

/// Found by the run: `Frames: 1000000` over 30 rows of data reserved a million rows of values
/// (384 MB for the CMU skeleton) before reading the first.
#[test]
fn bvh_frame_count_beyond_the_data() {
    let e = refused("a million frames claimed", &tiny_take("1000000", "1e-9", 6, 30));
    assert!(
        e.contains("file ends early") && e.contains("frame 30 of 1000000"),
        "{e}"
    );
    let e = refused("a billion frames claimed", &tiny_take("999999999", "1e-9", 6, 30));
    assert!(e.contains("more than the 1000000 accepted"), "{e}");
    let e = refused(
        "a million frames of 1/120 s",
        &tiny_take("1000000", "0.0083333", 6, 30),
    );
    assert!(e.contains("over the 600 s limit"), "{e}");
}

/// Joints without channels need no motion values, so only the stated caps stand between a
/// short file and clips of `frames x joints` samples.
#[test]
fn bvh_long_take_without_channels() {
    let e = refused("1e6 frames of 9.99 s", &tiny_take("1000000", "9.99", 0, 0));
    assert!(e.contains("over the 600 s limit"), "{e}");
    let mut five = String::from("HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 0\n");
    for k in 1..5 {
        five.push_str(&format!("JOINT j{k}\n{{\nOFFSET 0 -0.2 0\nCHANNELS 0\n"));
    }
    five.push_str(&"}\n".repeat(5));
    five.push_str("MOTION\nFrames: 1000000\nFrame Time: 1e-9\n");
    let e = refused("1e6 frames of 5 joints", &five);
    assert!(e.contains("joint samples accepted"), "{e}");
    // At the limits, still a take.
    within_limit("600 s", 0, || read(tiny_take("601", "1", 0, 0).as_bytes())).expect("a 600 s take");
}

/// The importer itself (without `motion::source::import`'s frame-rate check) refuses a frame
/// rate that would resample to more samples than the cap, or is not a number.
#[test]
fn bvh_absurd_frame_rate() {
    let text = tiny_take("2", "0.5", 6, 2);
    for fps in [f32::INFINITY, f32::NAN, 1e30, -1.0] {
        let e = within_limit("frame rate", text.len(), || {
            stride_core::io::bvh::import_bvh(&text, fps)
        })
        .expect_err("an absurd frame rate");
        assert!(e.message().contains("joint samples accepted"), "{fps}: {e}");
    }
}
