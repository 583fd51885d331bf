//! Writer of the FuzzyLite Language in fuzzylite's layout, with numbers in the shortest form
//! that reads back to the same `f64` (so a written engine evaluates identically).

use std::fmt::Write;

use super::engine::Engine;
use super::number_format::format_number;
use super::term::Term;

#[inline]
fn term_line(out: &mut String, t: &Term) {
    let _ = write!(out, "  term: {} {}", t.name, t.kind.name());
    for p in &t.parameters {
        let _ = write!(out, " {}", format_number(*p));
    }
    if t.height != 1.0 {
        let _ = write!(out, " {}", format_number(t.height));
    }
    out.push('\n');
}

#[inline]
fn optional(name: Option<&'static str>) -> &'static str {
    name.unwrap_or("none")
}

/// The lines every variable starts with, for inputs and outputs alike: a macro because the two
/// kinds are separate types that only share these field names.
macro_rules! write_variable_head {
    ($out:expr, $section:literal, $v:expr) => {
        let _ = writeln!($out, "{}: {}", $section, $v.name);
        if !$v.description.is_empty() {
            let _ = writeln!($out, "  description: {}", $v.description);
        }
        let _ = writeln!($out, "  enabled: {}", $v.enabled);
        let _ = writeln!(
            $out,
            "  range: {} {}",
            format_number($v.minimum),
            format_number($v.maximum)
        );
        let _ = writeln!($out, "  lock-range: {}", $v.lock_range);
    };
}

#[inline]
pub fn write(engine: &Engine) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "Engine: {}", engine.name());
    if !engine.description().is_empty() {
        let _ = writeln!(out, "  description: {}", engine.description());
    }
    for v in engine.inputs() {
        write_variable_head!(out, "InputVariable", v);
        for t in &v.terms {
            term_line(&mut out, t);
        }
    }
    for v in engine.outputs() {
        write_variable_head!(out, "OutputVariable", v);
        let _ = writeln!(
            out,
            "  aggregation: {}",
            optional(v.aggregation.map(|a| a.name()))
        );
        let defuzzifier = v.defuzzifier.map_or("none".to_string(), |d| d.to_fll());
        let _ = writeln!(out, "  defuzzifier: {defuzzifier}");
        let _ = writeln!(out, "  default: {}", format_number(v.default_value));
        let _ = writeln!(out, "  lock-previous: {}", v.lock_previous);
        for t in &v.terms {
            term_line(&mut out, t);
        }
    }
    for block in engine.rule_blocks() {
        let _ = writeln!(out, "RuleBlock: {}", block.name);
        if !block.description.is_empty() {
            let _ = writeln!(out, "  description: {}", block.description);
        }
        let _ = writeln!(out, "  enabled: {}", block.enabled);
        let _ = writeln!(
            out,
            "  conjunction: {}",
            optional(block.conjunction.map(|n| n.name()))
        );
        let _ = writeln!(
            out,
            "  disjunction: {}",
            optional(block.disjunction.map(|n| n.name()))
        );
        let _ = writeln!(
            out,
            "  implication: {}",
            optional(block.implication.map(|n| n.name()))
        );
        let _ = writeln!(out, "  activation: {}", block.activation.to_fll());
        for rule in &block.rules {
            let _ = writeln!(out, "  rule: {}", rule.to_text(engine.inputs(), engine.outputs()));
        }
    }
    out
}
