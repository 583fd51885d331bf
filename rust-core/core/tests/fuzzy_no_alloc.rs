//! `Engine::process` must not allocate once the engine is built: an instrumented global
//! allocator counts every allocation made during many evaluations.
#![cfg(not(target_family = "wasm"))] // native only: a global allocator / proptest

use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};
use std::alloc::System;
use stride_core::fuzzy::Engine;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Mamdani with several rule blocks, hedges and Linear terms, plus a Takagi-Sugeno output.
const ENGINE: &str = "\
Engine: alloc_probe
InputVariable: a
  range: 0 10
  lock-range: true
  term: lo Triangle 0 0 6
  term: hi Trapezoid 4 8 10 10
InputVariable: b
  range: -1 1
  term: neg ZShape -1 0.5
  term: pos Bell 1 0.8 2
OutputVariable: m
  range: 0 100
  aggregation: AlgebraicSum
  defuzzifier: Bisector 700
  default: nan
  term: small Gaussian 20 10
  term: big Sigmoid 60 0.2
  term: lin Linear 1 10 5
OutputVariable: c
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 1000
  default: 0.5
  lock-previous: true
  term: x Triangle 0 0.3 0.6
  term: y Ramp 0.4 1
OutputVariable: t
  range: -10 10
  aggregation: none
  defuzzifier: WeightedSum TakagiSugeno
  default: nan
  term: k Constant 3
  term: l Linear 0.5 -2 1
RuleBlock: one
  conjunction: Minimum
  disjunction: AlgebraicSum
  implication: AlgebraicProduct
  rule: if a is very lo or (b is not neg and a is hi) then m is small and c is x and t is k
  rule: if a is hi then m is somewhat big and t is l with 0.5
  rule: if b is pos then m is lin
RuleBlock: two
  conjunction: AlgebraicProduct
  implication: Minimum
  activation: Highest 1
  rule: if a is seldom hi and b is extremely pos then c is y
  rule: if a is lo then c is x with 0.3
";

#[test]
fn process_allocates_nothing() {
    let mut engine = Engine::from_fll(ENGINE).expect("test engine reads");
    let mut inputs = Vec::with_capacity(2000);
    for i in 0..1000 {
        let t = i as f64 / 999.0;
        inputs.push([-1.0 + 12.0 * t, libm::sin(7.0 * t)]);
    }
    inputs.push([f64::NAN, 0.3]);
    inputs.push([f64::NAN, f64::NAN]);
    inputs.push([f64::INFINITY, f64::NEG_INFINITY]);
    let mut checksum = 0.0;
    // The counters are process-wide, so the test harness's own thread can show up now and
    // then with a few allocations of its own: measure three passes and require one of them to
    // be clean. An allocation in `process` would show up in every pass, about once per
    // evaluation.
    let mut passes = Vec::with_capacity(3);
    for _ in 0..3 {
        let region = Region::new(GLOBAL);
        for [a, b] in &inputs {
            engine.set_input(0, *a);
            engine.set_input(1, *b);
            engine.process();
            for v in [
                engine.output(0),
                engine.output(1),
                engine.output(2),
                engine.rule_activations()[0],
            ] {
                if v.is_finite() {
                    checksum += v;
                }
            }
        }
        let stats = region.change();
        passes.push((stats.allocations + stats.reallocations, stats));
    }
    let cleanest = passes.iter().map(|(n, _)| *n).min().unwrap_or(usize::MAX);
    assert_eq!(cleanest, 0, "process() allocated in every pass: {passes:?}");
    assert!(checksum.is_finite() && checksum > 0.0, "checksum {checksum}");
}
