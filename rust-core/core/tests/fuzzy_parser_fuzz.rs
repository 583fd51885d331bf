//! A short property run of the FLL reader: arbitrary text and random edits of a valid engine
//! must give an engine or an error naming a line, never a panic; whatever reads must
//! evaluate any inputs (NaN, infinities) and write FLL that reads back.
#![cfg(not(target_family = "wasm"))] // native only: a global allocator / proptest

use proptest::prelude::*;
use stride_core::fuzzy::Engine;

const SEED_ENGINE: &str = "\
Engine: fuzz
InputVariable: a
  enabled: true
  range: 0 10
  lock-range: true
  term: lo Triangle 0 0 6
  term: hi Trapezoid 4 8 10 10
  term: mid PiShape 2 4 6 8
InputVariable: b
  range: -1 1
  term: neg ZShape -1 0.5
  term: pos GaussianProduct 0 0.2 0.5 0.3
OutputVariable: m
  range: 0 100
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: false
  term: small Rectangle 0 40
  term: big Sigmoid 60 0.2
OutputVariable: t
  range: -10 10
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  term: k Constant 3
  term: l Linear 0.5 -2 1
RuleBlock: one
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if a is very lo or (b is not neg and a is hi) then m is small and t is k
  rule: if a is mid and b is any then m is somewhat big and t is l with 0.5
";

/// Words an edit may insert: FLL keys, term types, norms, hedges, numbers and punctuation.
const VOCABULARY: &[&str] = &[
    "Engine:",
    "InputVariable:",
    "OutputVariable:",
    "RuleBlock:",
    "range:",
    "term:",
    "rule:",
    "aggregation:",
    "defuzzifier:",
    "default:",
    "lock-range:",
    "enabled:",
    "conjunction:",
    "implication:",
    "if",
    "then",
    "and",
    "or",
    "with",
    "is",
    "very",
    "not",
    "any",
    "(",
    ")",
    "Triangle",
    "Ramp",
    "Linear",
    "Constant",
    "Centroid",
    "Bisector",
    "WeightedSum",
    "Minimum",
    "AlgebraicSum",
    "none",
    "nan",
    "inf",
    "-inf",
    "0",
    "1e308",
    "-1",
    "0.5",
    "1000000000",
    "true",
    "activation:",
    "First",
    "Highest",
    "Proportional",
    "Threshold",
    ">=",
    "false",
    "#",
    ":",
    "\n",
    "a",
    "b",
    "m",
    "t",
    "lo",
    "hi",
    "k",
];

#[derive(Debug, Clone)]
enum Edit {
    Delete { at: usize, len: usize },
    Insert { at: usize, word: usize },
    DuplicateLine { line: usize },
}

fn edit_strategy() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1usize..40).prop_map(|(at, len)| Edit::Delete { at, len }),
        (any::<usize>(), 0..VOCABULARY.len()).prop_map(|(at, word)| Edit::Insert { at, word }),
        any::<usize>().prop_map(|line| Edit::DuplicateLine { line }),
    ]
}

fn apply(text: &str, edit: &Edit) -> String {
    let mut s = text.to_string();
    let boundary = |s: &str, at: usize| {
        let mut at = at % (s.len() + 1);
        while !s.is_char_boundary(at) {
            at -= 1;
        }
        at
    };
    match edit {
        Edit::Delete { at, len } => {
            let start = boundary(&s, *at);
            let end = boundary(&s, (start + len).min(s.len()));
            s.replace_range(start..end.max(start), "");
        }
        Edit::Insert { at, word } => {
            let at = boundary(&s, *at);
            s.insert_str(at, &format!(" {} ", VOCABULARY[*word]));
        }
        Edit::DuplicateLine { line } => {
            let lines: Vec<&str> = s.lines().collect();
            if !lines.is_empty() {
                let i = line % lines.len();
                let mut out: Vec<&str> = lines[..=i].to_vec();
                out.extend_from_slice(&lines[i..]);
                s = out.join("\n");
            }
        }
    }
    s
}

fn exercise(text: &str) -> Result<(), TestCaseError> {
    match Engine::from_fll(text) {
        Err(e) => prop_assert!(e.to_string().starts_with("line "), "error without a line: {e}"),
        Ok(mut engine) => {
            for value in [0.0, 5.0, -3.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300] {
                for i in 0..engine.input_count() {
                    engine.set_input(i, value);
                }
                engine.process();
                for o in 0..engine.output_count() {
                    let _ = engine.output(o);
                    let _ = engine.output_aggregate_samples(o);
                }
            }
            let written = engine.to_fll();
            let again = Engine::from_fll(&written);
            prop_assert!(
                again.is_ok(),
                "written FLL does not read back: {:?}\n{written}",
                again.err()
            );
            prop_assert_eq!(again.map(|e| e.to_fll()).unwrap_or_default(), written);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_text_never_panics(text in "(?s).{0,400}") {
        exercise(&text)?;
    }

    #[test]
    fn edited_engines_never_panic(edits in proptest::collection::vec(edit_strategy(), 1..6)) {
        let text = edits.iter().fold(SEED_ENGINE.to_string(), |t, e| apply(&t, e));
        exercise(&text)?;
    }
}

#[test]
fn seed_engine_reads() {
    // The mutations start from a valid engine, otherwise the run would test little.
    let engine = Engine::from_fll(SEED_ENGINE).expect("seed engine");
    assert_eq!(engine.rule_count(), 2);
}
