//! The fuzzy binding exercised as WebAssembly in headless Chromium.
#![cfg(target_family = "wasm")]

use stride_wasm::RawEngine;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

const ENGINE: &str = "\
Engine: probe
InputVariable: d
  range: 0 4
  term: near Ramp 2 0
  term: far Ramp 1 4
OutputVariable: speed
  range: 0 3
  aggregation: Maximum
  defuzzifier: Centroid 300
  default: nan
  term: slow Triangle 0 0 1.5
  term: fast Triangle 1.5 3 3
RuleBlock: r
  conjunction: Minimum
  implication: Minimum
  rule: if d is near then speed is slow
  rule: if d is far then speed is fast
";

#[wasm_bindgen_test]
fn engine_evaluates_and_exposes_its_plots() {
    let mut e = RawEngine::new(ENGINE).unwrap();
    assert_eq!(e.input_index("d"), Some(0));
    e.set_inputs(&[3.5]);
    e.process();
    assert!(e.output(0) > 1.5, "{}", e.output(0));
    assert_eq!(e.input_term_degrees(0).len(), 2);
    assert_eq!(e.rule_activations().len(), 2);
    assert_eq!(e.output_aggregate_samples(0).len(), 300);
    // near = Ramp 2 0 over [0, 4] at x = 0, 1, 2, 3, 4
    assert_eq!(e.input_term_curve(0, 0, 5), vec![1.0, 0.5, 0.0, 0.0, 0.0]);
    assert_eq!(e.membership("d", "near", 1.0), 0.5);
    assert!(e.membership("d", "nope", 1.0).is_nan());
    #[cfg(feature = "bench")]
    assert!(e.bench(&[0.5, 1.5, 2.5, 3.5], 10).unwrap() > 0.0);
    assert!(RawEngine::new("Engine: x\nInputVariable: a\n  term: t Gauss 1 2\n").is_err());
}
