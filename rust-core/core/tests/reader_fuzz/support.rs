//! What every reader's fuzz run shares: a seeded PRNG, the case runner (a panic, a case over
//! [`CASE_LIMIT`], an empty error message or an allocation over the case's cap fails the test
//! and prints the case's seed and mutation), structure-aware JSON mutation and raw byte
//! mutation.

use std::alloc::System;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use serde_json::{Map, Value};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Longest a case may take.
pub const CASE_LIMIT: Duration = Duration::from_secs(1);
/// Bytes a case may allocate in all (every allocation and reallocation growth added up), beyond
/// [`ALLOC_PER_INPUT_BYTE`] per byte of its input: a reader that reserves what a length field
/// claims (a frame count, an accessor count) before checking it against the data goes over.
pub const ALLOC_BASE: usize = 96 << 20;
pub const ALLOC_PER_INPUT_BYTE: usize = 48;

/// One case runs at a time in this binary, so that the allocator's counts are the case's own.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// xorshift64* (Vigna): small, fast and the same on every platform.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        // SplitMix64 of the seed, so that neighbouring seeds start far apart (and never at 0).
        let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        Rng((z ^ (z >> 31)) | 1)
    }

    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        ((self.next_u64() >> 11) as f64) / ((1u64 << 53) as f64) < p
    }

    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }

    /// [`Rng::pick`] of a list of words, as the word itself.
    pub fn word<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }
}

/// The run's seed: `STRIDE_FUZZ_SEED`, else `PROPTEST_RNG_SEED` (which scripts/test.sh sets in
/// CI), else a fixed one, so that every run is repeatable.
pub fn base_seed() -> u64 {
    ["STRIDE_FUZZ_SEED", "PROPTEST_RNG_SEED"]
        .iter()
        .find_map(|k| std::env::var(k).ok()?.trim().parse().ok())
        .unwrap_or(20_261_220)
}

/// Cases per reader: `default`, or `STRIDE_FUZZ_CASES` when set (a longer run by hand).
pub fn case_count(default: usize) -> usize {
    std::env::var("STRIDE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(default)
}

/// `../shared/<rel>` (the reference data beside the project), or `None` with a message.
pub fn shared_file(rel: &str) -> Option<PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared");
    if !dir.is_dir() {
        eprintln!("skipping {rel}: ../shared (reference data) is absent");
        return None;
    }
    let path = dir.join(rel);
    path.is_file().then_some(path)
}

/// A file shipped in the repository, relative to its root.
pub fn repo_file(rel: &str) -> PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

/// One mutated input and what was done to it (printed when the case fails).
#[derive(Debug)]
pub struct Mutant {
    pub description: String,
    pub bytes: Vec<u8>,
}

/// What a run saw, for its closing line.
#[derive(Debug, Default)]
pub struct Tally {
    pub ok: usize,
    pub err: usize,
    pub slowest: Duration,
    /// Time inside the reader, all cases.
    pub reading: Duration,
    /// Time making the cases' inputs.
    pub making: Duration,
}

/// Runs `cases` cases of `reader`: case `i` draws its input with `mutate` from an [`Rng`] seeded
/// by the run's seed, the reader's name and `i`, and `read` must return `Ok` or an `Err` with a
/// message, within [`CASE_LIMIT`] and the allocation cap. Fails listing the first failures.
pub fn run_cases(
    reader: &str,
    cases: usize,
    mut mutate: impl FnMut(&mut Rng) -> Mutant,
    read: impl Fn(&[u8]) -> Result<(), String>,
) -> Tally {
    let seed = base_seed() ^ name_hash(reader);
    let only: Option<usize> = std::env::var("STRIDE_FUZZ_CASE")
        .ok()
        .and_then(|v| v.parse().ok());
    let verbose = std::env::var_os("STRIDE_FUZZ_VERBOSE").is_some();
    let started = Instant::now();
    let mut tally = Tally::default();
    let mut failures = Vec::new();
    let mut slowest_case = String::new();
    for i in 0..cases {
        if only.is_some_and(|o| o != i) {
            continue;
        }
        let mut rng = Rng::new(seed.wrapping_add(i as u64));
        let t_make = Instant::now();
        let mutant = mutate(&mut rng);
        tally.making += t_make.elapsed();
        if verbose {
            eprintln!("{reader} case {i}: {}", mutant.description);
        }
        let cap = ALLOC_BASE + ALLOC_PER_INPUT_BYTE * mutant.bytes.len();
        let guard = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
        let region = Region::new(GLOBAL);
        let t0 = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| read(&mutant.bytes)));
        let elapsed = t0.elapsed();
        let stats = region.change();
        drop(guard);
        let allocated = stats.bytes_allocated + stats.bytes_reallocated.max(0) as usize;
        if elapsed > tally.slowest {
            tally.slowest = elapsed;
            slowest_case = format!("case {i}: {}", mutant.description);
        }
        tally.reading += elapsed;
        let problem = match outcome {
            Err(payload) => Some(format!("panicked: {}", panic_message(&payload))),
            Ok(Err(message)) if message.trim().is_empty() => Some("an error without a message".into()),
            _ if elapsed > CASE_LIMIT => Some(format!("took {elapsed:?}, over {CASE_LIMIT:?}")),
            _ if allocated > cap => Some(format!(
                "allocated {allocated} bytes for a {}-byte input, over its cap of {cap}",
                mutant.bytes.len()
            )),
            Ok(Ok(())) => {
                tally.ok += 1;
                None
            }
            Ok(Err(_)) => {
                tally.err += 1;
                None
            }
        };
        if let Some(problem) = problem {
            failures.push(format!(
                "{reader} case {i} (STRIDE_FUZZ_SEED={} STRIDE_FUZZ_CASE={i}): {}\n  mutation: {}",
                base_seed(),
                problem,
                mutant.description
            ));
            if failures.len() >= 8 {
                break;
            }
        }
    }
    let total = started.elapsed();
    eprintln!(
        "{reader}: {} cases in {:.2} s: {:.2} s reading, {:.2} s making inputs ({} Ok, {} Err; slowest {:.1} ms; seed {})",
        tally.ok + tally.err + failures.len(),
        total.as_secs_f64(),
        tally.reading.as_secs_f64(),
        tally.making.as_secs_f64(),
        tally.ok,
        tally.err,
        tally.slowest.as_secs_f64() * 1e3,
        base_seed()
    );
    if verbose {
        eprintln!("{reader}: slowest {slowest_case}");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    tally
}

fn name_hash(name: &str) -> u64 {
    // FNV-1a.
    name.bytes().fold(0xCBF2_9CE4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01B3)
    })
}

pub fn panic_message(payload: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(not a string)".into()
    }
}

/// Runs `read` once as a named regression case would: it must return (not panic) within
/// [`CASE_LIMIT`] and allocate within the cap of an `input_len`-byte input; its result is handed
/// back for the case's own assertions.
pub fn within_limit<T>(what: &str, input_len: usize, read: impl FnOnce() -> T) -> T {
    let guard = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let region = Region::new(GLOBAL);
    let t0 = Instant::now();
    let out = catch_unwind(AssertUnwindSafe(read));
    let elapsed = t0.elapsed();
    let stats = region.change();
    drop(guard);
    let out = out.unwrap_or_else(|p| panic!("{what}: the reader panicked: {}", panic_message(&p)));
    assert!(elapsed <= CASE_LIMIT, "{what}: took {elapsed:?}");
    let allocated = stats.bytes_allocated + stats.bytes_reallocated.max(0) as usize;
    let cap = ALLOC_BASE + ALLOC_PER_INPUT_BYTE * input_len;
    assert!(
        allocated <= cap,
        "{what}: allocated {allocated} bytes, over the cap of {cap}"
    );
    out
}

// ---- JSON: mutations of the parsed value tree ----------------------------------------------

/// Object key marking a duplicate of another member: [`write_json`] writes it under the name
/// after the marker, so the document holds the key twice.
const DUPLICATE: &str = "\u{1}dup:";
/// String standing for a value nested [`DEEP`] levels deep (written by [`write_json`]: a
/// `serde_json::Value` that deep would overflow the stack when dropped).
const NESTED_ARRAYS: &str = "\u{2}nested-arrays";
const NESTED_OBJECTS: &str = "\u{2}nested-objects";
pub const DEEP: usize = 10_000;

/// Numbers that readers get wrong: huge, negative, fractional, beyond `u32`/`u64`/`f32`, tiny.
pub const NASTY_NUMBERS: &[&str] = &[
    "0",
    "-1",
    "1",
    "2",
    "-0.0",
    "0.5",
    "1.5",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e39",
    "-1e39",
    "3.5e38",
    "1e-320",
    "1e-45",
    "255",
    "65536",
    "999999999",
    "4294967295",
    "4294967296",
    "9007199254740993",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775808",
    "1e19",
    "123456789012345678901234567890",
];

/// Strings a number might be replaced with (JSON has no NaN or infinity; files carry them so).
const NASTY_STRINGS: &[&str] = &[
    "NaN",
    "nan",
    "Infinity",
    "-Infinity",
    "inf",
    "",
    "0",
    "1e400",
    "\u{0}",
    "é",
];

/// A random node of `value`: a walk from the root that stops at each level with probability
/// `stop`, else descends into a random child.
fn random_node<'a>(value: &'a mut Value, rng: &mut Rng, stop: f64, path: &mut String) -> &'a mut Value {
    let descend = match value {
        Value::Array(a) => !a.is_empty() && !rng.chance(stop),
        Value::Object(o) => !o.is_empty() && !rng.chance(stop),
        _ => false,
    };
    if !descend {
        return value;
    }
    match value {
        Value::Array(a) => {
            let i = rng.below(a.len());
            path.push_str(&format!("[{i}]"));
            random_node(&mut a[i], rng, stop, path)
        }
        Value::Object(o) => {
            let i = rng.below(o.len());
            let key = o.keys().nth(i).cloned().unwrap_or_default();
            path.push_str(&format!(".{key}"));
            random_node(o.get_mut(&key).expect("key present"), rng, stop, path)
        }
        _ => unreachable!(),
    }
}

fn number(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or(Value::Null)
}

/// One edit of the tree at a random node (or at `node` when given), described in words.
pub fn mutate_tree(root: &mut Value, rng: &mut Rng) -> String {
    let stop = *rng.pick(&[0.05, 0.15, 0.35, 0.7]);
    let mut path = String::from("$");
    let node = random_node(root, rng, stop, &mut path);
    let what = mutate_node(node, rng);
    format!("{path}: {what}")
}

/// One edit of `node` itself, chosen for its kind.
pub fn mutate_node(node: &mut Value, rng: &mut Rng) -> String {
    // A third of the edits whatever the kind: wrong types, deep nesting.
    if rng.chance(0.3) {
        let (replacement, what): (Value, &str) = match rng.below(9) {
            0 => (Value::Null, "null"),
            1 => (Value::Bool(rng.chance(0.5)), "a boolean"),
            2 => (Value::String("x".into()), "a string"),
            3 => (Value::Array(Vec::new()), "an empty array"),
            4 => (Value::Object(Map::new()), "an empty object"),
            5 => (Value::String(NESTED_ARRAYS.into()), "arrays nested 10,000 deep"),
            6 => (Value::String(NESTED_OBJECTS.into()), "objects nested 10,000 deep"),
            7 => (number(rng.word(NASTY_NUMBERS)), "a nasty number"),
            _ => (Value::String((*rng.pick(NASTY_STRINGS)).into()), "a nasty string"),
        };
        let shown = describe(&replacement);
        *node = replacement;
        return format!("replaced by {what} ({shown})");
    }
    match node {
        Value::Number(n) => {
            let x = n.as_f64().unwrap_or(0.0);
            match rng.below(5) {
                0 | 1 => {
                    let t = *rng.pick(NASTY_NUMBERS);
                    *node = number(t);
                    format!("number {x} -> {t}")
                }
                2 => {
                    let t = *rng.pick(NASTY_STRINGS);
                    *node = Value::String(t.into());
                    format!("number {x} -> string {t:?}")
                }
                3 => {
                    let y = x * *rng.pick(&[-1.0, 2.0, 1000.0, 1e-9, 1e30]);
                    *node = serde_json::Number::from_f64(y).map_or(Value::Null, Value::Number);
                    format!("number {x} -> {y}")
                }
                _ => {
                    let y = x + *rng.pick(&[-1.0, 1.0, 0.5]);
                    *node = serde_json::Number::from_f64(y).map_or(Value::Null, Value::Number);
                    format!("number {x} -> {y}")
                }
            }
        }
        Value::Array(items) => {
            let n = items.len();
            match rng.below(7) {
                0 => {
                    items.clear();
                    format!("array of {n} emptied")
                }
                1 if n > 0 => {
                    // A huge array: one element repeated.
                    let len = *rng.pick(&[1_000, 3_000, 10_000, 30_000]);
                    let element = items[rng.below(n)].clone();
                    // Many elements, but not megabytes of text: big elements become a number.
                    let element = if size_hint(&element) * len > 20_000 {
                        Value::from(0)
                    } else {
                        element
                    };
                    items.resize(len.max(n), element);
                    format!("array of {n} grown to {}", items.len())
                }
                2 if n > 0 => {
                    let i = rng.below(n);
                    items.remove(i);
                    format!("array of {n}: element {i} dropped")
                }
                3 if n > 0 => {
                    let i = rng.below(n);
                    let e = items[i].clone();
                    items.insert(i, e);
                    format!("array of {n}: element {i} duplicated")
                }
                4 if n > 1 => {
                    let (i, j) = (rng.below(n), rng.below(n));
                    items.swap(i, j);
                    format!("array of {n}: elements {i} and {j} swapped")
                }
                5 if n > 0 => {
                    let keep = rng.below(n);
                    items.truncate(keep);
                    format!("array of {n} cut to {keep}")
                }
                _ if n > 0 => {
                    let i = rng.below(n);
                    let what = mutate_node(&mut items[i], rng);
                    format!("[{i}]: {what}")
                }
                _ => {
                    items.push(number(rng.word(NASTY_NUMBERS)));
                    "empty array given a number".into()
                }
            }
        }
        Value::Object(map) => {
            let keys: Vec<String> = map.keys().cloned().collect();
            let n = keys.len();
            match rng.below(5) {
                0 if n > 0 => {
                    let k = rng.pick(&keys).clone();
                    map.remove(&k);
                    format!("key {k:?} dropped")
                }
                1 if n > 0 => {
                    let k = rng.pick(&keys).clone();
                    let mut v = map[&k].clone();
                    let what = mutate_node(&mut v, rng);
                    map.insert(format!("{DUPLICATE}{k}"), v);
                    format!("key {k:?} duplicated, the copy {what}")
                }
                2 => {
                    map.insert("unexpected".into(), Value::from(1));
                    "unknown key added".into()
                }
                3 if n > 1 => {
                    // Two members' values exchanged: right types in the wrong places.
                    let (a, b) = (rng.pick(&keys).clone(), rng.pick(&keys).clone());
                    let va = map[&a].clone();
                    let vb = std::mem::replace(map.get_mut(&b).expect("key"), va);
                    map.insert(a.clone(), vb);
                    format!("values of {a:?} and {b:?} swapped")
                }
                _ if n > 0 => {
                    let k = rng.pick(&keys).clone();
                    let what = mutate_node(map.get_mut(&k).expect("key"), rng);
                    format!(".{k}: {what}")
                }
                _ => {
                    map.insert("a".into(), Value::Null);
                    "empty object given a member".into()
                }
            }
        }
        Value::String(s) => {
            let before = s.chars().take(20).collect::<String>();
            match rng.below(4) {
                0 => {
                    *s = "é".repeat(*rng.pick(&[1, 1000, 100_000]));
                    format!("string {before:?} -> long non-ASCII string")
                }
                1 => {
                    s.push_str("\u{0}\"\\");
                    format!("string {before:?} given escapes")
                }
                2 => {
                    s.clear();
                    format!("string {before:?} emptied")
                }
                _ => {
                    let t = *rng.pick(NASTY_NUMBERS);
                    *node = number(t);
                    format!("string {before:?} -> number {t}")
                }
            }
        }
        Value::Bool(b) => {
            let was = *b;
            *node = Value::from(u8::from(!was));
            format!("boolean {was} -> number")
        }
        Value::Null => {
            *node = Value::from(0);
            "null -> 0".into()
        }
    }
}

fn describe(v: &Value) -> String {
    let mut s = String::new();
    write_json(v, &mut s);
    if s.len() > 40 {
        s.truncate(40);
        s.push_str("...");
    }
    s
}

fn size_hint(v: &Value) -> usize {
    match v {
        Value::Array(a) => a.iter().map(size_hint).sum::<usize>() + 1,
        Value::Object(o) => o.values().map(size_hint).sum::<usize>() + 1,
        Value::String(s) if s.starts_with('\u{2}') => DEEP,
        Value::String(s) => s.len() / 8 + 1,
        _ => 1,
    }
}

/// JSON text of `v`, writing the markers of [`mutate_node`] as what they stand for.
pub fn write_json(v: &Value, out: &mut String) {
    match v {
        Value::String(s) if s == NESTED_ARRAYS => {
            out.push_str(&"[".repeat(DEEP));
            out.push('1');
            out.push_str(&"]".repeat(DEEP));
        }
        Value::String(s) if s == NESTED_OBJECTS => {
            out.push_str(&"{\"a\":".repeat(DEEP));
            out.push('1');
            out.push_str(&"}".repeat(DEEP));
        }
        Value::Array(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_json(item, out);
            }
            out.push(']');
        }
        Value::Object(map) => {
            out.push('{');
            for (i, (k, item)) in map.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_string(k.strip_prefix(DUPLICATE).unwrap_or(k), out);
                out.push(':');
                write_json(item, out);
            }
            out.push('}');
        }
        Value::String(s) => write_string(s, out),
        // `Number`'s `Display` is its JSON text.
        Value::Number(n) => {
            use std::fmt::Write;
            let _ = write!(out, "{n}");
        }
        Value::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Value::Null => out.push_str("null"),
    }
}

fn write_string(s: &str, out: &mut String) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                use std::fmt::Write;
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

pub fn to_text(v: &Value) -> String {
    let mut s = String::new();
    write_json(v, &mut s);
    s
}

// ---- raw bytes ------------------------------------------------------------------------------

/// One raw edit of `bytes`: truncation, flipped bits, inserted or deleted runs, a byte from
/// `alphabet` (the format's punctuation) put somewhere.
pub fn mutate_bytes(bytes: &mut Vec<u8>, rng: &mut Rng, alphabet: &[u8]) -> String {
    let n = bytes.len();
    if n == 0 {
        bytes.push(*rng.pick(alphabet));
        return "empty input given a byte".into();
    }
    match rng.below(6) {
        0 => {
            let at = rng.below(n);
            bytes.truncate(at);
            format!("truncated to {at} of {n} bytes")
        }
        1 => {
            let flips = 1 + rng.below(8);
            let mut at = Vec::new();
            for _ in 0..flips {
                let i = rng.below(n);
                bytes[i] ^= 1 << rng.below(8);
                at.push(i);
            }
            format!("bits flipped at bytes {at:?}")
        }
        2 => {
            let at = rng.below(n);
            let len = 1 + rng.below(64.min(n - at));
            bytes.drain(at..at + len);
            format!("{len} bytes deleted at {at}")
        }
        3 => {
            let at = rng.below(n);
            let len = 1 + rng.below(256.min(n - at));
            let run: Vec<u8> = bytes[at..at + len].to_vec();
            let to = rng.below(n);
            bytes.splice(to..to, run);
            format!("{len} bytes from {at} copied to {to}")
        }
        4 => {
            let at = rng.below(n);
            let b = *rng.pick(alphabet);
            bytes[at] = b;
            format!("byte {at} set to {:?}", b as char)
        }
        _ => {
            let at = rng.below(n + 1);
            let len = 1 + rng.below(16);
            let junk: Vec<u8> = (0..len).map(|_| rng.next_u64() as u8).collect();
            bytes.splice(at..at, junk);
            format!("{len} random bytes inserted at {at}")
        }
    }
}

/// JSON punctuation and number characters for [`mutate_bytes`].
pub const JSON_ALPHABET: &[u8] = b"{}[]\",:0123456789.eE-+ntfu\\";

/// A mutant of the JSON document `seed`: one to three tree edits, then sometimes raw edits of
/// the text; a few cases are raw edits only.
pub fn json_mutant(seed: &Value, seed_name: &str, rng: &mut Rng) -> Mutant {
    let mut steps = Vec::new();
    let mut bytes = if rng.chance(0.85) {
        let mut v = seed.clone();
        for _ in 0..*rng.pick(&[1, 1, 1, 2, 2, 3]) {
            steps.push(mutate_tree(&mut v, rng));
        }
        to_text(&v).into_bytes()
    } else {
        to_text(seed).into_bytes()
    };
    if steps.is_empty() || rng.chance(0.1) {
        for _ in 0..*rng.pick(&[1, 1, 2]) {
            steps.push(mutate_bytes(&mut bytes, rng, JSON_ALPHABET));
        }
    }
    Mutant {
        description: format!("{seed_name}: {}", steps.join("; ")),
        bytes,
    }
}

/// `bytes` as the `&str` a text reader takes (invalid UTF-8 replaced, as a browser's decoder or
/// `read_to_string`'s caller would have to).
pub fn text(bytes: &[u8]) -> std::borrow::Cow<'_, str> {
    String::from_utf8_lossy(bytes)
}
