//! Input and output variables as declared in FLL: a range and named terms, plus the output's
//! aggregation, defuzzifier and fallbacks. The evaluation state lives in the engine's buffers.

use super::defuzzifier::Defuzzifier;
use super::norm::SNorm;
use super::term::Term;

#[derive(Debug, Clone, PartialEq)]
pub struct InputVariable {
    pub name: String,
    pub description: String,
    pub enabled: bool,
    pub minimum: f64,
    pub maximum: f64,
    /// Clamp values set on this input into `[minimum, maximum]` (NaN stays NaN).
    pub lock_range: bool,
    pub terms: Vec<Term>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct OutputVariable {
    pub name: String,
    pub description: String,
    pub enabled: bool,
    pub minimum: f64,
    pub maximum: f64,
    /// Clamp the defuzzified value into `[minimum, maximum]`.
    pub lock_range: bool,
    pub aggregation: Option<SNorm>,
    pub defuzzifier: Option<Defuzzifier>,
    /// Value when no rule yields one (NaN: "no value").
    pub default_value: f64,
    /// Keep the previous finite value when no rule yields one.
    pub lock_previous: bool,
    pub terms: Vec<Term>,
}

/// fuzzylite's `Op::bound`: clamps into `[min, max]`, leaving NaN as it is.
pub fn bound(x: f64, min: f64, max: f64) -> f64 {
    if x > max {
        max
    } else if x < min {
        min
    } else {
        x
    }
}

impl InputVariable {
    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }
}

impl OutputVariable {
    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }
}
