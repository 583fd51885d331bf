//! T-norms (conjunction, implication) and S-norms (disjunction, aggregation) as fuzzylite 6
//! defines them.
//!
//! `Minimum` and `Maximum` ignore a NaN operand exactly like fuzzylite's `Op::min`/`Op::max`
//! (and Rust's `f64::min`/`f64::max`): fuzzylite 6 evaluates `nan and 0.7` to 0.7, so a rule
//! still fires on its other, defined, propositions. The arithmetic norms propagate NaN.

use crate::Result;

/// A triangular norm: `and`, and the implication of a rule's degree onto its consequent term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TNorm {
    Minimum,
    AlgebraicProduct,
    BoundedDifference,
    DrasticProduct,
    EinsteinProduct,
    HamacherProduct,
    NilpotentMinimum,
}

/// A triangular conorm: `or`, and the aggregation of activated terms into an output's fuzzy set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SNorm {
    Maximum,
    AlgebraicSum,
    BoundedSum,
    DrasticSum,
    EinsteinSum,
    HamacherSum,
    NilpotentMaximum,
    NormalizedSum,
    UnboundedSum,
}

const TNORMS: [(TNorm, &str); 7] = [
    (TNorm::Minimum, "Minimum"),
    (TNorm::AlgebraicProduct, "AlgebraicProduct"),
    (TNorm::BoundedDifference, "BoundedDifference"),
    (TNorm::DrasticProduct, "DrasticProduct"),
    (TNorm::EinsteinProduct, "EinsteinProduct"),
    (TNorm::HamacherProduct, "HamacherProduct"),
    (TNorm::NilpotentMinimum, "NilpotentMinimum"),
];

const SNORMS: [(SNorm, &str); 9] = [
    (SNorm::Maximum, "Maximum"),
    (SNorm::AlgebraicSum, "AlgebraicSum"),
    (SNorm::BoundedSum, "BoundedSum"),
    (SNorm::DrasticSum, "DrasticSum"),
    (SNorm::EinsteinSum, "EinsteinSum"),
    (SNorm::HamacherSum, "HamacherSum"),
    (SNorm::NilpotentMaximum, "NilpotentMaximum"),
    (SNorm::NormalizedSum, "NormalizedSum"),
    (SNorm::UnboundedSum, "UnboundedSum"),
];

/// Reads an optional norm: `none` or an empty value means "no operator".
#[inline]
fn parse_optional<T: Copy>(text: &str, table: &[(T, &str)], what: &str) -> Result<Option<T>> {
    let text = text.trim();
    if text.is_empty() || text == "none" {
        return Ok(None);
    }
    match table.iter().find(|(_, name)| *name == text) {
        Some((norm, _)) => Ok(Some(*norm)),
        None => {
            let names: Vec<&str> = table.iter().map(|(_, n)| *n).collect();
            crate::bail!(
                "unknown {what} '{text}' (expected none or one of {})",
                names.join(", ")
            )
        }
    }
}

impl TNorm {
    #[inline]
    pub fn parse_optional(text: &str) -> Result<Option<TNorm>> {
        parse_optional(text, &TNORMS, "T-norm")
    }

    pub fn name(self) -> &'static str {
        TNORMS.iter().find(|(n, _)| *n == self).map_or("", |(_, s)| s)
    }

    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => a.min(b),
            TNorm::AlgebraicProduct => a * b,
            TNorm::BoundedDifference => 0.0_f64.max(a + b - 1.0),
            TNorm::DrasticProduct => {
                if a.max(b) == 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
            TNorm::EinsteinProduct => (a * b) / (2.0 - (a + b - a * b)),
            TNorm::HamacherProduct => {
                if a + b != 0.0 {
                    (a * b) / (a + b - a * b)
                } else {
                    0.0
                }
            }
            TNorm::NilpotentMinimum => {
                if a + b > 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
        }
    }
}

impl SNorm {
    #[inline]
    pub fn parse_optional(text: &str) -> Result<Option<SNorm>> {
        parse_optional(text, &SNORMS, "S-norm")
    }

    pub fn name(self) -> &'static str {
        SNORMS.iter().find(|(n, _)| *n == self).map_or("", |(_, s)| s)
    }

    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => a.max(b),
            SNorm::AlgebraicSum => a + b - a * b,
            SNorm::BoundedSum => 1.0_f64.min(a + b),
            SNorm::DrasticSum => {
                if a.min(b) == 0.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                if a * b != 1.0 {
                    (a + b - 2.0 * a * b) / (1.0 - a * b)
                } else {
                    1.0
                }
            }
            SNorm::NilpotentMaximum => {
                if a + b < 1.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::NormalizedSum => (a + b) / 1.0_f64.max(a.max(b)),
            SNorm::UnboundedSum => a + b,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn norms_satisfy_their_boundary_conditions() {
        // T(a, 1) = a and S(a, 0) = a for every norm: the aggregation relies on S(a, 0) = a to
        // skip samples outside a term's support.
        for &(t, name) in &TNORMS {
            for a in [0.0, 0.25, 0.5, 1.0] {
                crate::assert_approx!(t.compute(a, 1.0), a, 1e-12);
                crate::assert_approx!(t.compute(a, 0.0), 0.0, 1e-12);
            }
            assert_eq!(TNorm::parse_optional(name).unwrap(), Some(t));
        }
        for &(s, name) in &SNORMS {
            for a in [0.0, 0.25, 0.5, 1.0] {
                crate::assert_approx!(s.compute(a, 0.0), a, 1e-12);
            }
            assert_eq!(SNorm::parse_optional(name).unwrap(), Some(s));
        }
        assert_eq!(TNorm::parse_optional("none").unwrap(), None);
        assert!(SNorm::parse_optional("Maximun")
            .unwrap_err()
            .message()
            .contains("Maximun"));
    }

    #[stride_test]
    fn minimum_and_maximum_ignore_nan_like_fuzzylite() {
        assert_eq!(TNorm::Minimum.compute(f64::NAN, 0.7), 0.7);
        assert_eq!(SNorm::Maximum.compute(0.3, f64::NAN), 0.3);
        assert!(TNorm::AlgebraicProduct.compute(f64::NAN, 0.7).is_nan());
    }
}
