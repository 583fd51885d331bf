//! The inference engine: fuzzylite's Mamdani and Takagi-Sugeno evaluation over preallocated
//! buffers, plus the introspection a front end plots (term degrees, rule activations, sampled
//! aggregated sets).
//!
//! One evaluation (`process`) follows fuzzylite 6's `Engine::process`: every input term's degree
//! is computed once; each enabled rule block fires its rules in order (degree = weight x
//! antecedent; a rule with a positive degree adds one activated term per conclusion, consequent
//! hedges modifying the running degree as fuzzylite does); each output aggregates its
//! activated terms and defuzzifies, then falls back to the previous value (`lock-previous`)
//! and the default, and is clamped (`lock-range`), as pyfuzzylite 8 orders them.
//!
//! Speed without changing a bit of the result: integral outputs sample every term once at
//! build time at the defuzzifier's midpoints, so `process` combines tables instead of calling
//! membership functions; and since every T-norm gives 0 for a 0 membership and every S-norm
//! leaves the set unchanged when combined with 0 (on [0, 1]), a term only touches the samples
//! of its own support.

use std::ops::Range;

use super::defuzzifier::Defuzzifier;
use super::hedge;
use super::norm::{SNorm, TNorm};
use super::rule::{Activation, RuleBlock, Step};
use super::variable::{bound, InputVariable, OutputVariable};
use crate::Result;

mod validate;

/// Where a validation error belongs, so the FLL reader can name the line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Site {
    Engine,
    Input(usize),
    Output(usize),
    Block(usize),
    Rule { block: usize, rule: usize },
}

/// A term activated by a rule: which term, its degree and how to imply it.
#[derive(Debug, Clone, Copy)]
struct Activated {
    term: usize,
    degree: f64,
    implication: TNorm,
}

/// Precomputed sampling of an output with an integral defuzzifier.
#[derive(Debug, Clone)]
struct Sampling {
    /// Midpoints `min + (i + 0.5) dx`.
    xs: Vec<f64>,
    /// `terms x resolution` memberships; empty rows for dynamic (Linear) terms.
    tables: Vec<Vec<f64>>,
    /// Index range where each term's table is non-zero.
    supports: Vec<Range<usize>>,
    /// Whether each term's table lies in [0, 1] (so skipping zero samples is exact).
    unit: Vec<bool>,
}

#[derive(Debug, Clone)]
pub struct Engine {
    name: String,
    description: String,
    inputs: Vec<InputVariable>,
    outputs: Vec<OutputVariable>,
    blocks: Vec<RuleBlock>,
    // --- evaluation state, all allocated in `new` ---
    input_values: Vec<f64>,
    term_degrees: Vec<f64>,
    term_offsets: Vec<usize>,
    rule_activations: Vec<f64>,
    rule_offsets: Vec<usize>,
    activated: Vec<Vec<Activated>>,
    sampling: Vec<Option<Sampling>>,
    aggregates: Vec<Vec<f64>>,
    /// Per output and term, the largest degree it was activated with (see `aggregate`).
    merged: Vec<Vec<f64>>,
    /// Per output, the samples of the aggregated set that may be non-zero.
    dirty: Vec<Range<usize>>,
    /// Scratch flags for the Highest and Lowest activations, one per rule of the largest block.
    chosen: Vec<bool>,
    output_values: Vec<f64>,
    previous_values: Vec<f64>,
    stack: Vec<f64>,
}

impl Engine {
    /// Validates the parts and allocates every buffer an evaluation needs.
    #[inline]
    pub fn new(
        name: &str,
        description: &str,
        inputs: Vec<InputVariable>,
        outputs: Vec<OutputVariable>,
        blocks: Vec<RuleBlock>,
    ) -> Result<Engine> {
        Self::validate(&inputs, &outputs, &blocks).map_err(|(_, e)| e)?;
        Ok(Self::build(name, description, inputs, outputs, blocks))
    }

    /// Allocates the evaluation buffers of validated parts.
    #[inline]
    pub(crate) fn build(
        name: &str,
        description: &str,
        inputs: Vec<InputVariable>,
        outputs: Vec<OutputVariable>,
        blocks: Vec<RuleBlock>,
    ) -> Engine {
        let mut term_offsets = vec![0];
        for v in &inputs {
            term_offsets.push(term_offsets.last().copied().unwrap_or(0) + v.terms.len());
        }
        let mut rule_offsets = vec![0];
        for b in &blocks {
            rule_offsets.push(rule_offsets.last().copied().unwrap_or(0) + b.rules.len());
        }
        let mut conclusions_per_output = vec![0usize; outputs.len()];
        let mut stack_depth = 1;
        for rule in blocks.iter().flat_map(|b| &b.rules) {
            stack_depth = stack_depth.max(rule.stack_depth());
            for c in &rule.conclusions {
                conclusions_per_output[c.output] += 1;
            }
        }
        let sampling: Vec<Option<Sampling>> = outputs.iter().map(sample_output).collect();
        let aggregates = sampling
            .iter()
            .map(|s| s.as_ref().map_or(Vec::new(), |s| vec![0.0; s.xs.len()]))
            .collect();
        Engine {
            name: name.to_string(),
            description: description.to_string(),
            input_values: vec![f64::NAN; inputs.len()],
            term_degrees: vec![f64::NAN; term_offsets.last().copied().unwrap_or(0)],
            term_offsets,
            rule_activations: vec![0.0; rule_offsets.last().copied().unwrap_or(0)],
            rule_offsets,
            activated: conclusions_per_output
                .iter()
                .map(|&n| Vec::with_capacity(n))
                .collect(),
            sampling,
            aggregates,
            merged: outputs.iter().map(|v| vec![0.0; v.terms.len()]).collect(),
            dirty: vec![0..0; outputs.len()],
            chosen: vec![false; blocks.iter().map(|b| b.rules.len()).max().unwrap_or(0)],
            output_values: vec![f64::NAN; outputs.len()],
            previous_values: vec![f64::NAN; outputs.len()],
            stack: Vec::with_capacity(stack_depth),
            inputs,
            outputs,
            blocks,
        }
    }

    /// Reads an engine written in the FuzzyLite Language; errors name the line.
    #[inline]
    pub fn from_fll(text: &str) -> Result<Engine> {
        super::fll_parser::parse(text)
    }

    /// Writes the engine in the FuzzyLite Language; `from_fll` reads it back to the same engine.
    #[inline]
    pub fn to_fll(&self) -> String {
        super::fll_writer::write(self)
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn description(&self) -> &str {
        &self.description
    }

    pub fn inputs(&self) -> &[InputVariable] {
        &self.inputs
    }

    pub fn outputs(&self) -> &[OutputVariable] {
        &self.outputs
    }

    pub fn rule_blocks(&self) -> &[RuleBlock] {
        &self.blocks
    }

    pub fn input_count(&self) -> usize {
        self.inputs.len()
    }

    pub fn output_count(&self) -> usize {
        self.outputs.len()
    }

    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| v.name == name)
    }

    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|v| v.name == name)
    }

    /// The input's name, `""` past the last input.
    pub fn input_name(&self, input: usize) -> &str {
        self.inputs.get(input).map_or("", |v| v.name.as_str())
    }

    /// The output's name, `""` past the last output.
    pub fn output_name(&self, output: usize) -> &str {
        self.outputs.get(output).map_or("", |v| v.name.as_str())
    }

    /// `(min, max)` of an input, NaNs past the last input.
    pub fn input_range(&self, input: usize) -> (f64, f64) {
        self.inputs
            .get(input)
            .map_or((f64::NAN, f64::NAN), |v| (v.minimum, v.maximum))
    }

    /// `(min, max)` of an output, NaNs past the last output.
    pub fn output_range(&self, output: usize) -> (f64, f64) {
        self.outputs
            .get(output)
            .map_or((f64::NAN, f64::NAN), |v| (v.minimum, v.maximum))
    }

    /// Term names of an input in FLL order (empty past the last input).
    pub fn input_term_names(&self, input: usize) -> Vec<&str> {
        self.inputs
            .get(input)
            .map_or(Vec::new(), |v| v.terms.iter().map(|t| t.name.as_str()).collect())
    }

    /// Term names of an output in FLL order (empty past the last output).
    pub fn output_term_names(&self, output: usize) -> Vec<&str> {
        self.outputs
            .get(output)
            .map_or(Vec::new(), |v| v.terms.iter().map(|t| t.name.as_str()).collect())
    }

    /// Total number of rules over every block, the length of `rule_activations`.
    pub fn rule_count(&self) -> usize {
        self.rule_activations.len()
    }

    /// Every rule's FLL text, in the order of `rule_activations`.
    #[inline]
    pub fn rule_texts(&self) -> Vec<String> {
        self.blocks
            .iter()
            .flat_map(|b| b.rules.iter().map(|r| r.to_text(&self.inputs, &self.outputs)))
            .collect()
    }

    /// Membership of `x` in `term` of the input or output variable `variable` (inputs are
    /// searched first), for drawing term curves; `None` when either name is unknown.
    /// Linear terms use the current input values.
    pub fn membership(&self, variable: &str, term: &str, x: f64) -> Option<f64> {
        if let Some(v) = self.inputs.iter().find(|v| v.name == variable) {
            return v
                .terms
                .iter()
                .find(|t| t.name == term)
                .map(|t| t.membership(x, &self.input_values));
        }
        let v = self.outputs.iter().find(|v| v.name == variable)?;
        v.terms
            .iter()
            .find(|t| t.name == term)
            .map(|t| t.membership(x, &self.input_values))
    }

    /// Membership of `x` in term `term` of input `input`; NaN when out of bounds.
    pub fn input_membership(&self, input: usize, term: usize, x: f64) -> f64 {
        self.inputs
            .get(input)
            .and_then(|v| v.terms.get(term))
            .map_or(f64::NAN, |t| t.membership(x, &self.input_values))
    }

    /// Membership of `x` in term `term` of output `output`; NaN when out of bounds.
    pub fn output_membership(&self, output: usize, term: usize, x: f64) -> f64 {
        self.outputs
            .get(output)
            .and_then(|v| v.terms.get(term))
            .map_or(f64::NAN, |t| t.membership(x, &self.input_values))
    }

    /// Sets an input (clamped into its range under `lock-range`; NaN allowed). An index past
    /// the last input is ignored.
    pub fn set_input(&mut self, input: usize, value: f64) {
        if let (Some(slot), Some(v)) = (self.input_values.get_mut(input), self.inputs.get(input)) {
            *slot = if v.lock_range {
                bound(value, v.minimum, v.maximum)
            } else {
                value
            };
        }
    }

    /// The input's current value (after `lock-range`), NaN past the last input.
    pub fn input_value(&self, input: usize) -> f64 {
        self.input_values.get(input).copied().unwrap_or(f64::NAN)
    }

    /// The output's value after the last `process`; NaN where there is no value.
    pub fn output(&self, output: usize) -> f64 {
        self.output_values.get(output).copied().unwrap_or(f64::NAN)
    }

    /// After `process`: the input's degree in each of its terms, FLL order.
    pub fn input_term_degrees(&self, input: usize) -> &[f64] {
        match (self.term_offsets.get(input), self.term_offsets.get(input + 1)) {
            (Some(&a), Some(&b)) => &self.term_degrees[a..b],
            _ => &[],
        }
    }

    /// After `process`: every rule's activation degree (weight x antecedent), all blocks in
    /// order; 0 for rules of disabled blocks.
    pub fn rule_activations(&self) -> &[f64] {
        &self.rule_activations
    }

    /// After `process`: the output's aggregated fuzzy set at `output_sample_points`; empty for
    /// Takagi-Sugeno outputs, which have no set to draw.
    pub fn output_aggregate_samples(&self, output: usize) -> &[f64] {
        self.aggregates.get(output).map_or(&[], |a| a.as_slice())
    }

    /// Where `output_aggregate_samples` is sampled: the defuzzifier's midpoints.
    pub fn output_sample_points(&self, output: usize) -> &[f64] {
        match self.sampling.get(output) {
            Some(Some(s)) => &s.xs,
            _ => &[],
        }
    }

    /// After `process`: `(term, degree)` of every term activated for the output, in firing order
    /// (the Takagi-Sugeno weights).
    pub fn output_activations(&self, output: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.activated
            .get(output)
            .into_iter()
            .flatten()
            .map(|a| (a.term, a.degree))
    }

    /// Evaluates each row (one value per input, in order) and returns the sum of the finite
    /// outputs: the benchmarks' pass (`stride fuzzy bench` and the WebAssembly one), which
    /// reads every output so that the evaluation cannot be optimised away.
    pub fn process_rows<'a>(&mut self, rows: impl IntoIterator<Item = &'a [f64]>) -> f64 {
        let mut checksum = 0.0;
        for row in rows {
            for (i, v) in row.iter().enumerate() {
                self.set_input(i, *v);
            }
            self.process();
            for o in 0..self.output_count() {
                let y = self.output(o);
                if y.is_finite() {
                    checksum += y;
                }
            }
        }
        checksum
    }

    /// Forgets outputs' previous values (for `lock-previous`) and sets every value to NaN.
    pub fn restart(&mut self) {
        self.input_values.fill(f64::NAN);
        self.output_values.fill(f64::NAN);
        self.previous_values.fill(f64::NAN);
    }

    /// One evaluation of the current inputs. Allocates nothing.
    pub fn process(&mut self) {
        let Engine {
            inputs,
            outputs,
            blocks,
            input_values,
            term_degrees,
            term_offsets,
            rule_activations,
            rule_offsets,
            activated,
            sampling,
            aggregates,
            merged,
            dirty,
            chosen,
            output_values,
            previous_values,
            stack,
            ..
        } = self;

        for (i, v) in inputs.iter().enumerate() {
            let x = input_values[i];
            let degrees = &mut term_degrees[term_offsets[i]..term_offsets[i + 1]];
            for (d, t) in degrees.iter_mut().zip(&v.terms) {
                *d = t.membership(x, input_values);
            }
        }
        for a in activated.iter_mut() {
            a.clear();
        }

        for (b, block) in blocks.iter().enumerate() {
            let activations = &mut rule_activations[rule_offsets[b]..rule_offsets[b + 1]];
            if !block.enabled {
                activations.fill(0.0);
                continue;
            }
            let conjunction = block.conjunction.unwrap_or(TNorm::Minimum);
            let disjunction = block.disjunction.unwrap_or(SNorm::Maximum);
            let implication = block.implication.unwrap_or(TNorm::Minimum);
            for (rule, slot) in block.rules.iter().zip(activations.iter_mut()) {
                stack.clear();
                for step in &rule.antecedent {
                    match step {
                        Step::Proposition { input, term, hedges } => {
                            let degree = if !inputs[*input].enabled {
                                0.0
                            } else {
                                let raw = match term {
                                    Some(t) => term_degrees[term_offsets[*input] + t],
                                    None => f64::NAN, // `any`: the Any hedge makes it 1
                                };
                                hedge::apply_all(hedges, raw)
                            };
                            stack.push(degree);
                        }
                        Step::And | Step::Or => {
                            let right = stack.pop().unwrap_or(f64::NAN);
                            let left = stack.pop().unwrap_or(f64::NAN);
                            stack.push(if *step == Step::And {
                                conjunction.compute(left, right)
                            } else {
                                disjunction.compute(left, right)
                            });
                        }
                    }
                }
                *slot = rule.weight * stack.pop().unwrap_or(f64::NAN);
            }
            let mut fire = |r: usize, degree: f64| {
                // NaN > 0 is false: a rule whose degree is undefined does not fire.
                if degree > 0.0 {
                    fire_rule(&block.rules[r], degree, implication, outputs, activated);
                }
            };
            match block.activation {
                Activation::General => {
                    for (r, &d) in activations.iter().enumerate() {
                        fire(r, d);
                    }
                }
                Activation::First { rules, threshold } | Activation::Last { rules, threshold } => {
                    let first = matches!(block.activation, Activation::First { .. });
                    let mut fired = 0;
                    for k in 0..activations.len() {
                        let r = if first { k } else { activations.len() - 1 - k };
                        let d = activations[r];
                        if fired < rules && d > 0.0 && d >= threshold {
                            fire(r, d);
                            fired += 1;
                        }
                    }
                }
                Activation::Highest { rules } | Activation::Lowest { rules } => {
                    let highest = matches!(block.activation, Activation::Highest { .. });
                    let chosen = &mut chosen[..activations.len()];
                    chosen.fill(false);
                    for _ in 0..rules {
                        let mut best: Option<usize> = None;
                        for (r, &d) in activations.iter().enumerate() {
                            if chosen[r] || d.is_nan() || d <= 0.0 {
                                continue;
                            }
                            let better = match best {
                                None => true,
                                Some(b) if highest => d > activations[b],
                                Some(b) => d < activations[b],
                            };
                            if better {
                                best = Some(r);
                            }
                        }
                        let Some(r) = best else { break };
                        chosen[r] = true;
                        fire(r, activations[r]);
                    }
                }
                Activation::Proportional => {
                    let sum: f64 = activations.iter().filter(|d| !d.is_nan()).sum();
                    for (r, d) in activations.iter_mut().enumerate() {
                        *d /= sum;
                        fire(r, *d);
                    }
                }
                Activation::Threshold { comparison, value } => {
                    for (r, &d) in activations.iter().enumerate() {
                        if comparison.holds(d, value) {
                            fire(r, d);
                        }
                    }
                }
            }
        }

        for (o, v) in outputs.iter().enumerate() {
            if !v.enabled {
                continue;
            }
            let acts = &activated[o];
            let mut y = match (&sampling[o], v.defuzzifier) {
                (Some(s), Some(defuzzifier)) => {
                    let aggregation = v.aggregation.unwrap_or(SNorm::Maximum);
                    let agg = &mut aggregates[o];
                    // Only the samples the previous evaluation touched can be non-zero.
                    let stale = dirty[o].start.min(agg.len())..dirty[o].end.min(agg.len());
                    if stale.start < stale.end {
                        agg[stale].fill(0.0);
                    }
                    let support =
                        aggregate(agg, s, &v.terms, acts, aggregation, &mut merged[o], input_values);
                    dirty[o] = support.clone();
                    if acts.is_empty() {
                        f64::NAN
                    } else if matches!(defuzzifier, Defuzzifier::Bisector(_)) {
                        // its tie rule looks at every sample, zeros included
                        defuzzifier.integrate(&s.xs, agg, 0..agg.len())
                    } else {
                        defuzzifier.integrate(&s.xs, agg, support)
                    }
                }
                (_, Some(Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_))) => {
                    if acts.is_empty() {
                        f64::NAN
                    } else {
                        let (mut sum, mut weights) = (0.0, 0.0);
                        for a in acts {
                            let z = v.terms[a.term].membership(a.degree, input_values);
                            sum += a.degree * z;
                            weights += a.degree;
                        }
                        if matches!(v.defuzzifier, Some(Defuzzifier::WeightedAverage(_))) {
                            sum / weights
                        } else {
                            sum
                        }
                    }
                }
                _ => f64::NAN,
            };
            let current = output_values[o];
            if current.is_finite() {
                previous_values[o] = current;
            }
            if !y.is_finite() && v.lock_previous {
                y = previous_values[o];
            }
            if !y.is_finite() && !v.default_value.is_nan() {
                y = v.default_value;
            }
            if v.lock_range {
                y = bound(y, v.minimum, v.maximum);
            }
            output_values[o] = y;
        }
    }
}

/// Samples every static term of an integral output at the defuzzifier's midpoints.
#[inline]
fn sample_output(v: &OutputVariable) -> Option<Sampling> {
    let n = v.defuzzifier?.resolution()?;
    let dx = (v.maximum - v.minimum) / n as f64;
    let xs: Vec<f64> = (0..n).map(|i| v.minimum + (i as f64 + 0.5) * dx).collect();
    let mut tables = Vec::with_capacity(v.terms.len());
    let mut supports = Vec::with_capacity(v.terms.len());
    let mut unit = Vec::with_capacity(v.terms.len());
    for t in &v.terms {
        if t.kind.is_dynamic() {
            tables.push(Vec::new());
            supports.push(0..n);
            unit.push(false);
            continue;
        }
        let table: Vec<f64> = xs.iter().map(|&x| t.membership(x, &[])).collect();
        let first = table.iter().position(|&y| y != 0.0);
        let last = table.iter().rposition(|&y| y != 0.0);
        supports.push(match (first, last) {
            (Some(a), Some(b)) => a..b + 1,
            _ => 0..0,
        });
        unit.push(table.iter().all(|y| (0.0..=1.0).contains(y)));
        tables.push(table);
    }
    Some(Sampling {
        xs,
        tables,
        supports,
        unit,
    })
}

/// Aggregates the activated terms of an integral output into `agg` (all zeros on entry) and
/// returns the index range outside which `agg` stayed zero.
///
/// With Maximum aggregation and a Minimum or AlgebraicProduct implication shared by every
/// activation, a term activated several times is drawn once with its largest degree:
/// `max_k imp(t, d_k) = imp(t, max_k d_k)` holds exactly in floating point because both
/// implications are monotone in `d` and correctly rounded; the result is bit for bit the one
/// of drawing each activation in turn.
fn aggregate(
    agg: &mut [f64],
    s: &Sampling,
    terms: &[super::term::Term],
    acts: &[Activated],
    aggregation: SNorm,
    merged: &mut [f64],
    input_values: &[f64],
) -> Range<usize> {
    let n = agg.len();
    let mut support = n..0;
    let widen = |support: &mut Range<usize>, r: &Range<usize>| {
        *support = support.start.min(r.start)..support.end.max(r.end);
    };
    let implication = acts.first().map(|a| a.implication);
    let mergeable = aggregation == SNorm::Maximum
        && matches!(implication, Some(TNorm::Minimum | TNorm::AlgebraicProduct))
        && acts
            .iter()
            .all(|a| Some(a.implication) == implication && (0.0..=1.0).contains(&a.degree) && s.unit[a.term]);
    if mergeable {
        let implication = implication.unwrap_or(TNorm::Minimum);
        merged.fill(0.0);
        for a in acts {
            merged[a.term] = merged[a.term].max(a.degree);
        }
        for (t, &degree) in merged.iter().enumerate() {
            if degree > 0.0 {
                let r = s.supports[t].clone();
                max_implied(&mut agg[r.clone()], &s.tables[t][r.clone()], degree, implication);
                widen(&mut support, &r);
            }
        }
        return support;
    }
    for a in acts {
        let term = &terms[a.term];
        if term.kind.is_dynamic() {
            let value = term.membership(f64::NAN, input_values);
            accumulate_constant(agg, value, a.degree, a.implication, aggregation);
            widen(&mut support, &(0..n));
        } else {
            // Skipping samples where the table is 0 is exact when implication(0, d) = 0 and the
            // values stay in [0, 1], where every S-norm has S(a, 0) = a.
            let exact_skip = s.unit[a.term]
                && (0.0..=1.0).contains(&a.degree)
                && a.implication.compute(0.0, a.degree) == 0.0;
            let r = if exact_skip {
                s.supports[a.term].clone()
            } else {
                0..n
            };
            accumulate(
                &mut agg[r.clone()],
                &s.tables[a.term][r.clone()],
                a.degree,
                a.implication,
                aggregation,
            );
            widen(&mut support, &r);
        }
    }
    support
}

/// `agg[i] = max(agg[i], implication(table[i], degree))` for tables and degrees in [0, 1], where
/// no NaN can occur and a plain comparison is the same as fuzzylite's NaN-aware max/min (and
/// compiles to one instruction per operation).
#[inline]
fn max_implied(agg: &mut [f64], table: &[f64], degree: f64, implication: TNorm) {
    if implication == TNorm::Minimum {
        for (a, &t) in agg.iter_mut().zip(table) {
            let b = if t < degree { t } else { degree };
            *a = if b > *a { b } else { *a };
        }
    } else {
        for (a, &t) in agg.iter_mut().zip(table) {
            let b = t * degree;
            *a = if b > *a { b } else { *a };
        }
    }
}

/// Adds one activated term per conclusion of a fired rule on an enabled output.
fn fire_rule(
    rule: &super::rule::Rule,
    degree: f64,
    implication: TNorm,
    outputs: &[OutputVariable],
    activated: &mut [Vec<Activated>],
) {
    let mut running = degree;
    for c in &rule.conclusions {
        if outputs[c.output].enabled {
            // fuzzylite modifies the running degree, so a hedge on one conclusion carries to
            // the next ones.
            running = hedge::apply_all(&c.hedges, running);
            activated[c.output].push(Activated {
                term: c.term,
                degree: running,
                implication,
            });
        }
    }
}

/// `agg[i] = aggregation(agg[i], implication(table[i], degree))`, with the common operator
/// pairs written out so the loop compiles to straight-line (vectorisable) code.
#[inline]
fn accumulate(agg: &mut [f64], table: &[f64], degree: f64, implication: TNorm, aggregation: SNorm) {
    match (implication, aggregation) {
        (TNorm::Minimum, SNorm::Maximum) => {
            for (a, &t) in agg.iter_mut().zip(table) {
                *a = a.max(t.min(degree));
            }
        }
        (TNorm::AlgebraicProduct, SNorm::Maximum) => {
            for (a, &t) in agg.iter_mut().zip(table) {
                *a = a.max(t * degree);
            }
        }
        (TNorm::AlgebraicProduct, SNorm::AlgebraicSum) => {
            for (a, &t) in agg.iter_mut().zip(table) {
                let b = t * degree;
                *a = *a + b - *a * b;
            }
        }
        _ => {
            for (a, &t) in agg.iter_mut().zip(table) {
                *a = aggregation.compute(*a, implication.compute(t, degree));
            }
        }
    }
}

/// `accumulate` for a term whose membership is the same at every sample (Linear).
fn accumulate_constant(agg: &mut [f64], value: f64, degree: f64, implication: TNorm, aggregation: SNorm) {
    let b = implication.compute(value, degree);
    for a in agg.iter_mut() {
        *a = aggregation.compute(*a, b);
    }
}
