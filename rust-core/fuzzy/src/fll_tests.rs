//! FLL reading, writing and evaluation tests on engines written here (the shared reference
//! engines are in `golden_tests`).

use super::Engine;
use stride_test::stride_test;

/// Exercises hedges, parentheses, heights, weights, `any`, two blocks, lock-range, a disabled
/// block and Takagi-Sugeno next to Mamdani.
pub(crate) const MIXED: &str = "\
# a test engine
Engine: mixed
  description: two blocks and every hedge
InputVariable: distance
  enabled: true
  range: 0.0 10.0
  lock-range: true
  term: near  Ramp 3.0 0.0
  term: mid   Triangle 1.0 5.0 9.0 0.8
  term: far   SShape 5.0 10.0
InputVariable: bearing
  range: -90 90
  term: left  ZShape -90 0
  term: right SShape 0 90
  term: ahead Gaussian 0 20
OutputVariable: turn
  range: -1 1
  aggregation: AlgebraicSum
  defuzzifier: Centroid 200
  default: 0.0
  lock-range: true
  term: l Trapezoid -1 -1 -0.6 0
  term: s Triangle -0.3 0 0.3
  term: r Trapezoid 0 0.6 1 1
OutputVariable: speed
  range: 0 3
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  term: stop Constant 0
  term: go   Linear 0.2 0 0.5
RuleBlock: steer
  conjunction: AlgebraicProduct
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if distance is very near and (bearing is left or bearing is ahead) then turn is r
  rule: if distance is somewhat near and bearing is right then turn is l with 0.75
  rule: if distance is not near and bearing is any then turn is s
  rule: if distance is extremely mid or distance is seldom far then speed is go
  rule: if distance is near then speed is stop
RuleBlock: unused
  enabled: false
  conjunction: Minimum
  implication: Minimum
  rule: if distance is far and bearing is ahead then turn is very l
";

#[stride_test]
fn reads_every_construct() {
    let mut e = Engine::from_fll(MIXED).unwrap();
    assert_eq!(e.name(), "mixed");
    assert_eq!(e.description(), "two blocks and every hedge");
    assert_eq!((e.input_count(), e.output_count(), e.rule_count()), (2, 2, 6));
    assert_eq!(e.input_index("bearing"), Some(1));
    assert_eq!(e.output_index("speed"), Some(1));
    assert_eq!(e.input_term_names(0), vec!["near", "mid", "far"]);
    e.set_input(0, 1.0);
    e.set_input(1, -30.0);
    e.process();
    // near = 2/3; the first rule: very near = 4/9, times max(left, ahead).
    let near = 2.0 / 3.0;
    let left = e.input_term_degrees(1)[0];
    let ahead = e.input_term_degrees(1)[2];
    crate::assert_approx!(e.input_term_degrees(0)[0], near, 1e-12);
    crate::assert_approx!(e.input_term_degrees(0)[1], 0.8 * 0.0, 1e-12);
    let acts = e.rule_activations().to_vec();
    crate::assert_approx!(acts[0], near * near * left.max(ahead), 1e-12);
    crate::assert_approx!(acts[1], 0.75 * near.sqrt() * 0.0, 1e-12);
    crate::assert_approx!(acts[2], 1.0 / 3.0, 1e-12);
    crate::assert_approx!(acts[5], 0.0, 0.0); // disabled block
    let turn = e.output(0);
    assert!(turn > 0.0 && turn < 1.0, "turn {turn}");
    // speed: only "near -> stop" fires (mid and far are 0), weighted average = 0.
    crate::assert_approx!(e.output(1), 0.0, 1e-12);
    assert_eq!(e.output_aggregate_samples(0).len(), 200);
    assert!(e.output_aggregate_samples(1).is_empty());
    assert_eq!(e.output_sample_points(0)[0], -1.0 + 0.5 * 2.0 / 200.0);
    // lock-range clamps the input.
    e.set_input(0, 50.0);
    assert_eq!(e.input_value(0), 10.0);
    e.process();
    // far = 1: speed = go = 0.2 * 10 + 0.5.
    crate::assert_approx!(e.output(1), 2.5, 1e-12);
}

#[stride_test]
fn writes_fll_that_reads_back_identically() {
    let e = Engine::from_fll(MIXED).unwrap();
    let text = e.to_fll();
    let mut again = Engine::from_fll(&text).unwrap_or_else(|err| panic!("{err}\n{text}"));
    assert_eq!(again.to_fll(), text);
    assert!(text.contains(
        "rule: if distance is very near and ( bearing is left or bearing is ahead ) then turn is r"
    ));
    assert!(text.contains("with 0.75"));
    assert!(text.contains("term: mid Triangle 1.0 5.0 9.0 0.8"));
    let mut e = e;
    for (d, b) in [(0.5, -80.0), (4.0, 10.0), (7.5, 60.0), (f64::NAN, 0.0)] {
        for engine in [&mut e, &mut again] {
            engine.set_input(0, d);
            engine.set_input(1, b);
            engine.process();
        }
        for o in 0..2 {
            assert_eq!(e.output(o).to_bits(), again.output(o).to_bits(), "at {d}, {b}");
        }
    }
}

/// 1-based number of the last line of `text` containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .collect::<Vec<_>>()
        .iter()
        .rposition(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("no line has {needle:?}"))
        + 1
}

fn assert_error(text: &str, needle_line: &str, message: &str) {
    let e = error_of(text);
    let line = line_of(text, needle_line);
    assert!(
        e.starts_with(&format!("line {line}:")) && e.contains(message),
        "expected line {line} and '{message}', got: {e}"
    );
}

fn error_of(text: &str) -> String {
    match Engine::from_fll(text) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[stride_test]
fn malformed_fll_names_the_line() {
    let text = MIXED.replace("then turn is r\n", "then turn is hard_right\n");
    assert_error(
        &text,
        "hard_right",
        "output variable 'turn' has no term 'hard_right'",
    );
    let text = MIXED.replace("then turn is r\n", "then turn is very\n");
    assert_error(&text, "ahead) then turn is very", "has no term 'very'");
    let text = MIXED.replace("(bearing is left or", "(bearing left or");
    assert_error(
        &text,
        "(bearing left",
        "expected 'is' after 'bearing' but found 'left'",
    );
    let text = MIXED.replace("bearing is right then", "heading is right then");
    assert_error(&text, "heading", "unknown input variable 'heading'");
    let text = MIXED.replace("then speed is stop", "then velocity is stop");
    assert_error(&text, "velocity", "unknown output variable 'velocity'");
    let text = MIXED.replace("bearing is ahead)", "bearing is ahead");
    assert_error(&text, "or bearing is ahead then", "where ')' was expected");
    let text = MIXED.replace("with 0.75", "with");
    assert_error(&text, "then turn is l with", "expected a weight");
    let text = MIXED.replace("  range: -90 90\n", "");
    assert_error(&text, "InputVariable: bearing", "'bearing' has no 'range");
    let text = MIXED.replace("Gaussian 0 20", "Gauss 0 20");
    assert_error(&text, "Gauss 0 20", "unknown term type 'Gauss'");
    let text = MIXED.replace("Trapezoid -1 -1 -0.6 0", "Trapezoid -1 -1");
    assert_error(&text, "Trapezoid -1 -1", "needs 4 parameters");
    let text = MIXED.replace("range: 0 3", "range: 0 three");
    assert_error(&text, "three", "'three' is not a number");
    let text = MIXED.replace(
        "  lock-range: true\n  term: near",
        "  lock-rang: true\n  term: near",
    );
    assert_error(&text, "lock-rang:", "unknown key 'lock-rang'");
    let text = MIXED.replace("aggregation: AlgebraicSum", "aggregation: none");
    assert_error(&text, "OutputVariable: turn", "needs an aggregation");
    let text = MIXED.replace("  conjunction: AlgebraicProduct\n", "");
    assert_error(&text, "very near and", "has no conjunction");
    let text = MIXED.replace("defuzzifier: Centroid 200", "defuzzifier: Centroid many");
    assert_error(&text, "Centroid many", "resolution 'many'");
    let text = MIXED.replace("InputVariable: bearing", "InputVariable: distance");
    assert_error(&text, "InputVariable: distance", "declared twice");
    let e = error_of("");
    assert!(e.starts_with("line 1:") && e.contains("no InputVariable"), "{e}");
    let e = error_of("Engine: x\nInputVariable: a b\n");
    assert!(e.starts_with("line 2:"), "{e}");
}

#[stride_test]
fn truncated_fll_is_an_error_or_a_smaller_engine_never_a_panic() {
    // Cut the file at every character: each prefix must either read (a smaller engine) or
    // give an error that names a line.
    let mut errors = 0;
    for cut in (0..MIXED.len()).filter(|&i| MIXED.is_char_boundary(i)) {
        match Engine::from_fll(&MIXED[..cut]) {
            Ok(mut e) => {
                e.process();
            }
            Err(err) => {
                assert!(err.to_string().starts_with("line "), "cut at {cut}: {err}");
                errors += 1;
            }
        }
    }
    assert!(errors > 100, "only {errors} prefixes were rejected");
    let truncated_rule = format!(
        "{}  rule: if distance is\n",
        &MIXED[..MIXED.find("RuleBlock: unused").unwrap()]
    );
    assert_error(&truncated_rule, "rule: if distance is", "rule has no 'then'");
    let truncated_term = format!(
        "{}  rule: if distance is then turn is s",
        &MIXED[..MIXED.find("RuleBlock: unused").unwrap()]
    );
    assert_error(
        &truncated_term,
        "if distance is then",
        "ends where a term of 'distance' was expected",
    );
}

#[stride_test]
fn nan_inputs_follow_fuzzylite() {
    // fuzzylite 6: Minimum ignores a NaN operand, so rules still fire on the defined input;
    // with every input NaN no rule fires and the output takes its default.
    let mut e = Engine::from_fll(MIXED).unwrap();
    e.set_input(0, f64::NAN);
    e.set_input(1, f64::NAN);
    e.process();
    assert!(e.input_term_degrees(0).iter().all(|d| d.is_nan()));
    assert_eq!(e.output(0), 0.0); // default 0
    assert!(e.output(1).is_nan()); // default nan
                                   // out-of-range indices are ignored rather than panicking
    e.set_input(99, 1.0);
    assert!(e.output(99).is_nan());
    assert!(e.input_term_degrees(99).is_empty());
    assert!(e.output_aggregate_samples(99).is_empty());
}

#[stride_test]
fn lock_previous_keeps_the_last_value() {
    let text = "\
Engine: hold
InputVariable: x
  range: 0 1
  term: low Triangle 0 0 0.5
OutputVariable: y
  range: 0 10
  aggregation: Maximum
  defuzzifier: MeanOfMaximum 100
  default: nan
  lock-previous: true
  term: a Triangle 0 2 4
RuleBlock: r
  conjunction: none
  implication: AlgebraicProduct
  rule: if x is low then y is a
";
    let mut e = Engine::from_fll(text).unwrap();
    e.set_input(0, 0.1);
    e.process();
    crate::assert_approx!(e.output(0), 2.0, 0.05 + 1e-12);
    let held = e.output(0);
    e.set_input(0, 0.9); // no rule fires
    e.process();
    assert_eq!(e.output(0), held);
    e.restart();
    e.set_input(0, 0.9);
    e.process();
    assert!(e.output(0).is_nan());
    assert_eq!(e.membership("y", "a", 1.0), Some(0.5));
    assert_eq!(e.membership("x", "nope", 1.0), None);
}

#[stride_test]
fn aggregate_samples_match_a_direct_evaluation_after_every_process() {
    use super::norm::{SNorm, TNorm};
    // Max/min (merged path) and AlgebraicSum/min (per-activation path), inputs moving so that
    // supports grow and shrink between evaluations.
    let max_min = MIXED.replace("aggregation: AlgebraicSum", "aggregation: Maximum");
    for (text, aggregation) in [
        (MIXED.to_string(), SNorm::AlgebraicSum),
        (max_min, SNorm::Maximum),
    ] {
        let mut e = Engine::from_fll(&text).unwrap();
        for (d, b) in [
            (0.2, -80.0),
            (9.0, 80.0),
            (2.0, 0.0),
            (11.0, 0.0),
            (0.5, 40.0),
            (f64::NAN, f64::NAN),
        ] {
            e.set_input(0, d);
            e.set_input(1, b);
            e.process();
            let xs = e.output_sample_points(0).to_vec();
            let activations: Vec<(usize, f64)> = e.output_activations(0).collect();
            for (i, &x) in xs.iter().enumerate() {
                let want = activations.iter().fold(0.0, |acc, &(t, degree)| {
                    aggregation.compute(acc, TNorm::Minimum.compute(e.output_membership(0, t, x), degree))
                });
                let got = e.output_aggregate_samples(0)[i];
                crate::assert_approx!(got, want, 1e-12);
            }
        }
    }
}

#[stride_test]
fn a_term_outside_the_output_range_gives_the_default() {
    let text = "\
Engine: outside
InputVariable: x
  range: 0 1
  term: any_x Rectangle 0 1
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 50
  default: 0.25
  term: far_away Triangle 5 6 7
RuleBlock: r
  implication: Minimum
  rule: if x is any_x then y is far_away
";
    let mut e = Engine::from_fll(text).unwrap();
    e.set_input(0, 0.5);
    e.process();
    assert_eq!(e.rule_activations(), &[1.0]);
    assert_eq!(e.output(0), 0.25);
}

#[stride_test]
fn activation_methods_choose_rules_as_fuzzylite() {
    let engine = |activation: &str| {
        let text = format!(
            "Engine: act
InputVariable: x
  range: 0 1
  term: all Rectangle 0 1
OutputVariable: y
  range: 0 3
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  term: one Constant 1
  term: two Constant 2
  term: three Constant 3
RuleBlock: r
  implication: none
  activation: {activation}
  rule: if x is all then y is one with 0.2
  rule: if x is all then y is two with 0.9
  rule: if x is all then y is three with 0.5
"
        );
        let mut e = Engine::from_fll(&text).unwrap_or_else(|err| panic!("{activation}: {err}"));
        let again = Engine::from_fll(&e.to_fll()).unwrap();
        assert_eq!(again.to_fll(), e.to_fll());
        e.set_input(0, 0.5);
        e.process();
        let fired: Vec<(usize, f64)> = e.output_activations(0).collect();
        fired
    };
    assert_eq!(engine("General"), vec![(0, 0.2), (1, 0.9), (2, 0.5)]);
    assert_eq!(engine("First 2 0.3"), vec![(1, 0.9), (2, 0.5)]);
    assert_eq!(engine("First"), vec![(0, 0.2)]);
    assert_eq!(engine("Last 1 0.0"), vec![(2, 0.5)]);
    assert_eq!(engine("Highest 2"), vec![(1, 0.9), (2, 0.5)]);
    assert_eq!(engine("Lowest"), vec![(0, 0.2)]);
    assert_eq!(engine("Threshold > 0.4"), vec![(1, 0.9), (2, 0.5)]);
    assert_eq!(engine("Threshold < 0.4"), vec![(0, 0.2)]);
    let proportional = engine("Proportional");
    let sum = 0.2 + 0.9 + 0.5;
    for ((_, got), want) in proportional.iter().zip([0.2 / sum, 0.9 / sum, 0.5 / sum]) {
        crate::assert_approx!(*got, want, 1e-15);
    }
    let e = error_of(&MIXED.replace("activation: General", "activation: Strongest 2"));
    assert!(e.contains("unknown activation 'Strongest'"), "{e}");
    let e = error_of(&MIXED.replace("activation: General", "activation: Highest two"));
    assert!(e.contains("'two' is not a number of rules"), "{e}");
}

#[stride_test]
fn process_rows_sums_the_finite_outputs_of_every_row() {
    let mut engine = Engine::from_fll(MIXED).unwrap();
    let rows = [[1.0, -30.0], [8.0, 45.0], [f64::NAN, 0.0]];
    let mut expected = 0.0;
    for row in &rows {
        engine.set_input(0, row[0]);
        engine.set_input(1, row[1]);
        engine.process();
        expected += (0..engine.output_count())
            .map(|o| engine.output(o))
            .filter(|y| y.is_finite())
            .sum::<f64>();
    }
    assert!(expected != 0.0);
    engine.restart();
    let checksum = engine.process_rows(rows.iter().map(|r| r.as_slice()));
    crate::assert_approx!(checksum, expected, 0.0);
}
