use stride_core::fuzzy::Engine;
use stride_core::io::json_writer::JsonWriter;
use wasm_bindgen::prelude::*;

use crate::js_error;

/// A fuzzy inference engine read from FLL. After `process()`, the introspection getters return
/// what the plots need (term degrees, rule activations, sampled aggregated sets) as copies.
#[wasm_bindgen]
#[derive(Debug)]
pub struct RawEngine(Engine);

#[cfg(feature = "bench")]
/// Milliseconds from `performance.now()` when the host has it (browsers, Node), else `Date.now()`.
pub(crate) fn now_ms() -> f64 {
    let global = js_sys::global();
    if let Ok(performance) = js_sys::Reflect::get(&global, &JsValue::from_str("performance")) {
        if let Ok(now) = js_sys::Reflect::get(&performance, &JsValue::from_str("now")) {
            if let Some(now) = now.dyn_ref::<js_sys::Function>() {
                if let Some(ms) = now.call0(&performance).ok().and_then(|v| v.as_f64()) {
                    return ms;
                }
            }
        }
    }
    js_sys::Date::now()
}

#[wasm_bindgen]
impl RawEngine {
    /// Reads FLL text; a malformed file throws an `Error` naming the line.
    #[wasm_bindgen(constructor)]
    pub fn new(fll: &str) -> Result<RawEngine, JsError> {
        stride_core::io::fll::read_engine(fll)
            .map(RawEngine)
            .map_err(js_error)
    }

    pub fn name(&self) -> String {
        self.0.name().to_string()
    }

    #[wasm_bindgen(js_name = inputCount)]
    pub fn input_count(&self) -> usize {
        self.0.input_count()
    }

    #[wasm_bindgen(js_name = outputCount)]
    pub fn output_count(&self) -> usize {
        self.0.output_count()
    }

    #[wasm_bindgen(js_name = ruleCount)]
    pub fn rule_count(&self) -> usize {
        self.0.rule_count()
    }

    /// Index of the named input, `undefined` when there is none.
    #[wasm_bindgen(js_name = inputIndex)]
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.0.input_index(name)
    }

    #[wasm_bindgen(js_name = outputIndex)]
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.0.output_index(name)
    }

    #[wasm_bindgen(js_name = inputName)]
    pub fn input_name(&self, input: usize) -> String {
        self.0.input_name(input).to_string()
    }

    #[wasm_bindgen(js_name = outputName)]
    pub fn output_name(&self, output: usize) -> String {
        self.0.output_name(output).to_string()
    }

    /// `[min, max]` of an input.
    #[wasm_bindgen(js_name = inputRange)]
    pub fn input_range(&self, input: usize) -> Vec<f64> {
        let (min, max) = self.0.input_range(input);
        vec![min, max]
    }

    /// `[min, max]` of an output.
    #[wasm_bindgen(js_name = outputRange)]
    pub fn output_range(&self, output: usize) -> Vec<f64> {
        let (min, max) = self.0.output_range(output);
        vec![min, max]
    }

    #[wasm_bindgen(js_name = inputTermNames)]
    pub fn input_term_names(&self, input: usize) -> Vec<String> {
        self.0
            .input_term_names(input)
            .into_iter()
            .map(str::to_string)
            .collect()
    }

    #[wasm_bindgen(js_name = outputTermNames)]
    pub fn output_term_names(&self, output: usize) -> Vec<String> {
        self.0
            .output_term_names(output)
            .into_iter()
            .map(str::to_string)
            .collect()
    }

    /// Every rule's text, in the order of `ruleActivations()`.
    #[wasm_bindgen(js_name = ruleTexts)]
    pub fn rule_texts(&self) -> Vec<String> {
        self.0.rule_texts()
    }

    /// The engine's structure as JSON: `{name, inputs: [{name, min, max, terms}], outputs: [...],
    /// rules: [...]}`.
    pub fn describe(&self) -> String {
        let e = &self.0;
        // An unbounded range end is written as null (JSON has no infinity).
        let variable = |w: &mut JsonWriter, name: &str, (min, max): (f64, f64), terms: Vec<&str>| {
            w.begin_object();
            w.field("name", name);
            w.field("min", &min);
            w.field("max", &max);
            w.field("terms", &terms);
            w.end_object();
        };
        let mut w = JsonWriter::compact();
        w.begin_object();
        w.field("name", e.name());
        w.key("inputs");
        w.begin_array();
        for i in 0..e.input_count() {
            variable(&mut w, e.input_name(i), e.input_range(i), e.input_term_names(i));
        }
        w.end_array();
        w.key("outputs");
        w.begin_array();
        for o in 0..e.output_count() {
            variable(
                &mut w,
                e.output_name(o),
                e.output_range(o),
                e.output_term_names(o),
            );
        }
        w.end_array();
        w.field("rules", &e.rule_texts());
        w.end_object();
        w.finish()
    }

    /// Sets one input (NaN allowed; clamped under `lock-range`).
    #[wasm_bindgen(js_name = setInput)]
    pub fn set_input(&mut self, input: usize, value: f64) {
        self.0.set_input(input, value);
    }

    /// Sets the inputs in order from an array (extra values are ignored).
    #[wasm_bindgen(js_name = setInputs)]
    pub fn set_inputs(&mut self, values: &[f64]) {
        for (i, v) in values.iter().enumerate() {
            self.0.set_input(i, *v);
        }
    }

    pub fn process(&mut self) {
        self.0.process();
    }

    /// An output's value (NaN where there is none).
    pub fn output(&self, output: usize) -> f64 {
        self.0.output(output)
    }

    /// Every output's value, FLL order.
    pub fn outputs(&self) -> Vec<f64> {
        (0..self.0.output_count()).map(|o| self.0.output(o)).collect()
    }

    /// After `process()`: the input's degree in each of its terms.
    #[wasm_bindgen(js_name = inputTermDegrees)]
    pub fn input_term_degrees(&self, input: usize) -> Vec<f64> {
        self.0.input_term_degrees(input).to_vec()
    }

    /// After `process()`: every rule's activation degree, all blocks in order.
    #[wasm_bindgen(js_name = ruleActivations)]
    pub fn rule_activations(&self) -> Vec<f64> {
        self.0.rule_activations().to_vec()
    }

    /// After `process()`: the output's aggregated fuzzy set at `outputSamplePoints` (empty for
    /// Takagi-Sugeno outputs).
    #[wasm_bindgen(js_name = outputAggregateSamples)]
    pub fn output_aggregate_samples(&self, output: usize) -> Vec<f64> {
        self.0.output_aggregate_samples(output).to_vec()
    }

    #[wasm_bindgen(js_name = outputSamplePoints)]
    pub fn output_sample_points(&self, output: usize) -> Vec<f64> {
        self.0.output_sample_points(output).to_vec()
    }

    /// Membership of `x` in a term of a named variable; NaN when either name is unknown.
    pub fn membership(&self, variable: &str, term: &str, x: f64) -> f64 {
        self.0.membership(variable, term, x).unwrap_or(f64::NAN)
    }

    /// `points` memberships of an input term evenly spaced over the input's range (ends
    /// included), for drawing its curve.
    #[wasm_bindgen(js_name = inputTermCurve)]
    pub fn input_term_curve(&self, input: usize, term: usize, points: usize) -> Vec<f64> {
        let (min, max) = self.0.input_range(input);
        curve(min, max, points, |x| self.0.input_membership(input, term, x))
    }

    /// Like `inputTermCurve` for an output term.
    #[wasm_bindgen(js_name = outputTermCurve)]
    pub fn output_term_curve(&self, output: usize, term: usize, points: usize) -> Vec<f64> {
        let (min, max) = self.0.output_range(output);
        curve(min, max, points, |x| self.0.output_membership(output, term, x))
    }
}

/// The benchmark (`npm run bench:fuzzy-wasm`), only in the module `scripts/build-wasm.sh --bench`
/// builds (stride-wasm's feature `bench`), not the page's.
#[cfg(feature = "bench")]
#[wasm_bindgen]
impl RawEngine {
    /// Evaluates every row of `inputs` (row-major, `inputCount()` values a row) `runs` times and
    /// returns the mean nanoseconds per evaluation (as `stride fuzzy bench` does natively).
    pub fn bench(&mut self, inputs: &[f64], runs: u32) -> Result<f64, JsError> {
        let width = self.0.input_count().max(1);
        let rows = inputs.len() / width;
        if rows == 0 || runs == 0 {
            return Err(JsError::new("bench needs at least one row of inputs and one run"));
        }
        let mut checksum = 0.0;
        let mut pass = |engine: &mut Engine| checksum += engine.process_rows(inputs.chunks_exact(width));
        pass(&mut self.0); // warm-up, as natively
        let start = now_ms();
        for _ in 0..runs {
            pass(&mut self.0);
        }
        let elapsed_ms = now_ms() - start;
        std::hint::black_box(checksum);
        Ok(elapsed_ms * 1e6 / (rows as f64 * runs as f64))
    }
}

fn curve(min: f64, max: f64, points: usize, f: impl Fn(f64) -> f64) -> Vec<f64> {
    if !(min.is_finite() && max.is_finite()) || points == 0 {
        return Vec::new();
    }
    if points == 1 {
        return vec![f(min)];
    }
    let step = (max - min) / (points - 1) as f64;
    (0..points).map(|i| f(min + step * i as f64)).collect()
}
