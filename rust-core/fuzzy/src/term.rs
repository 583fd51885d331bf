//! Linguistic terms: a name and a membership function, with fuzzylite's shapes and parameter
//! order (`term: near Trapezoid 0 0 0.5 1.5`).

use crate::Result;

/// The membership function family of a term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TermKind {
    Triangle,
    Trapezoid,
    Rectangle,
    Ramp,
    Gaussian,
    GaussianProduct,
    Bell,
    Sigmoid,
    SShape,
    ZShape,
    PiShape,
    /// Takagi-Sugeno: a constant value.
    Constant,
    /// Takagi-Sugeno: `c0*in0 + c1*in1 + ... (+ constant)` over the engine's input values.
    Linear,
}

const KINDS: [(TermKind, &str, usize); 13] = [
    (TermKind::Triangle, "Triangle", 3),
    (TermKind::Trapezoid, "Trapezoid", 4),
    (TermKind::Rectangle, "Rectangle", 2),
    (TermKind::Ramp, "Ramp", 2),
    (TermKind::Gaussian, "Gaussian", 2),
    (TermKind::GaussianProduct, "GaussianProduct", 4),
    (TermKind::Bell, "Bell", 3),
    (TermKind::Sigmoid, "Sigmoid", 2),
    (TermKind::SShape, "SShape", 2),
    (TermKind::ZShape, "ZShape", 2),
    (TermKind::PiShape, "PiShape", 4),
    (TermKind::Constant, "Constant", 1),
    (TermKind::Linear, "Linear", 0),
];

impl TermKind {
    #[inline]
    pub fn parse(name: &str) -> Result<TermKind> {
        match KINDS.iter().find(|(_, n, _)| *n == name) {
            Some((k, _, _)) => Ok(*k),
            None => {
                let names: Vec<&str> = KINDS.iter().map(|(_, n, _)| *n).collect();
                crate::bail!(
                    "unknown term type '{name}' (expected one of {})",
                    names.join(", ")
                )
            }
        }
    }

    pub fn name(self) -> &'static str {
        KINDS
            .iter()
            .find(|(k, _, _)| *k == self)
            .map_or("", |(_, n, _)| n)
    }

    /// Number of shape parameters (a trailing extra one is the height), or 0 for `Linear`,
    /// which takes any number of coefficients.
    pub fn parameter_count(self) -> usize {
        KINDS
            .iter()
            .find(|(k, _, _)| *k == self)
            .map_or(0, |(_, _, c)| *c)
    }

    /// Whether the membership depends on the engine's inputs rather than on `x` alone.
    pub fn is_dynamic(self) -> bool {
        self == TermKind::Linear
    }
}

/// A named membership function.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    pub name: String,
    pub kind: TermKind,
    /// Shape parameters in FLL order (coefficients for `Linear`), without the height.
    pub parameters: Vec<f64>,
    /// Scales the membership; 1 unless the FLL gives one more parameter than the shape needs.
    pub height: f64,
}

impl Term {
    /// Builds a term from FLL parameters, checking their count (one extra is the height).
    #[inline]
    pub fn new(name: &str, kind: TermKind, mut parameters: Vec<f64>) -> Result<Term> {
        let needed = kind.parameter_count();
        let mut height = 1.0;
        match kind {
            TermKind::Linear => {}
            TermKind::Constant if parameters.len() != 1 => {
                crate::bail!(
                    "term '{name}': Constant needs 1 parameter, got {}",
                    parameters.len()
                )
            }
            _ if parameters.len() == needed + 1 => height = parameters.pop().unwrap_or(1.0),
            _ if parameters.len() != needed => crate::bail!(
                "term '{name}': {} needs {needed} parameters (or {} with a height), got {}",
                kind.name(),
                needed + 1,
                parameters.len()
            ),
            _ => {}
        }
        Ok(Term {
            name: name.to_string(),
            kind,
            parameters,
            height,
        })
    }

    /// The membership degree of `x`; `inputs` are the engine's current input values, used only
    /// by `Linear`. NaN in, NaN out (except `Constant`/`Linear`, which ignore `x`).
    pub fn membership(&self, x: f64, inputs: &[f64]) -> f64 {
        let p = &self.parameters;
        let h = self.height;
        let at = |i: usize| p.get(i).copied().unwrap_or(f64::NAN);
        match self.kind {
            TermKind::Constant => return at(0),
            TermKind::Linear => {
                // fuzzylite: the first coefficients multiply the inputs in order, and one more
                // coefficient than there are inputs is the constant.
                let mut y = 0.0;
                for (c, v) in p.iter().zip(inputs) {
                    y += c * v;
                }
                if p.len() > inputs.len() {
                    y += p[p.len() - 1];
                }
                return y;
            }
            _ => {}
        }
        if x.is_nan() {
            return f64::NAN;
        }
        match self.kind {
            TermKind::Triangle => {
                let (a, b, c) = (at(0), at(1), at(2));
                if x < a || x > c {
                    0.0
                } else if x == b {
                    h
                } else if x < b {
                    if a == f64::NEG_INFINITY {
                        h
                    } else {
                        h * (x - a) / (b - a)
                    }
                } else if c == f64::INFINITY {
                    h
                } else {
                    h * (c - x) / (c - b)
                }
            }
            TermKind::Trapezoid => {
                let (a, b, c, d) = (at(0), at(1), at(2), at(3));
                if x < a || x > d {
                    0.0
                } else if x < b {
                    if a == f64::NEG_INFINITY {
                        h
                    } else {
                        h * 1.0_f64.min((x - a) / (b - a))
                    }
                } else if x <= c {
                    h
                } else if x < d {
                    if d == f64::INFINITY {
                        h
                    } else {
                        h * (d - x) / (d - c)
                    }
                } else if d == f64::INFINITY {
                    h
                } else {
                    0.0
                }
            }
            TermKind::Rectangle => {
                if x < at(0) || x > at(1) {
                    0.0
                } else {
                    h
                }
            }
            TermKind::Ramp => {
                let (start, end) = (at(0), at(1));
                if start == end {
                    0.0
                } else if start < end {
                    if x <= start {
                        0.0
                    } else if x >= end {
                        h
                    } else {
                        h * (x - start) / (end - start)
                    }
                } else if x >= start {
                    0.0
                } else if x <= end {
                    h
                } else {
                    h * (start - x) / (start - end)
                }
            }
            TermKind::Gaussian => {
                let (mean, sd) = (at(0), at(1));
                h * libm::exp(-(x - mean) * (x - mean) / (2.0 * sd * sd))
            }
            TermKind::GaussianProduct => {
                let (mean_a, sd_a, mean_b, sd_b) = (at(0), at(1), at(2), at(3));
                let a = if x < mean_a {
                    libm::exp(-(x - mean_a) * (x - mean_a) / (2.0 * sd_a * sd_a))
                } else {
                    1.0
                };
                let b = if x > mean_b {
                    libm::exp(-(x - mean_b) * (x - mean_b) / (2.0 * sd_b * sd_b))
                } else {
                    1.0
                };
                h * a * b
            }
            TermKind::Bell => {
                let (center, width, slope) = (at(0), at(1), at(2));
                h / (1.0 + libm::pow(((x - center) / width).abs(), 2.0 * slope))
            }
            TermKind::Sigmoid => {
                let (inflection, slope) = (at(0), at(1));
                h / (1.0 + libm::exp(-slope * (x - inflection)))
            }
            TermKind::SShape => h * s_shape(x, at(0), at(1)),
            TermKind::ZShape => h * z_shape(x, at(0), at(1)),
            TermKind::PiShape => h * s_shape(x, at(0), at(1)) * z_shape(x, at(2), at(3)),
            TermKind::Constant | TermKind::Linear => f64::NAN,
        }
    }
}

/// fuzzylite's S-shaped spline from 0 at `start` to 1 at `end`.
fn s_shape(x: f64, start: f64, end: f64) -> f64 {
    if x <= start {
        0.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        2.0 * t * t
    } else if x < end {
        let t = (x - end) / (end - start);
        1.0 - 2.0 * t * t
    } else {
        1.0
    }
}

/// fuzzylite's Z-shaped spline from 1 at `start` to 0 at `end`.
fn z_shape(x: f64, start: f64, end: f64) -> f64 {
    if x <= start {
        1.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        1.0 - 2.0 * t * t
    } else if x < end {
        let t = (x - end) / (end - start);
        2.0 * t * t
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    fn term(kind: &str, p: &[f64]) -> Term {
        Term::new("t", TermKind::parse(kind).unwrap(), p.to_vec()).unwrap()
    }

    #[stride_test]
    fn shapes_have_fuzzylite_values() {
        let m = |t: &Term, x: f64| t.membership(x, &[]);
        let tri = term("Triangle", &[0.0, 1.0, 3.0]);
        crate::assert_approx!(m(&tri, 0.5), 0.5, 1e-15);
        crate::assert_approx!(m(&tri, 2.0), 0.5, 1e-15);
        crate::assert_approx!(m(&tri, 1.0), 1.0, 1e-15);
        crate::assert_approx!(m(&tri, 3.5), 0.0, 1e-15);
        let trap = term("Trapezoid", &[-180.0, -180.0, -75.0, -30.0]);
        crate::assert_approx!(m(&trap, -180.0), 1.0, 1e-15);
        crate::assert_approx!(m(&trap, -52.5), 0.5, 1e-15);
        let ramp_down = term("Ramp", &[1.0, -1.0]);
        crate::assert_approx!(m(&ramp_down, 0.0), 0.5, 1e-15);
        crate::assert_approx!(m(&ramp_down, -2.0), 1.0, 1e-15);
        let s = term("SShape", &[0.0, 2.0]);
        crate::assert_approx!(m(&s, 0.5), 0.125, 1e-15);
        crate::assert_approx!(m(&s, 1.5), 0.875, 1e-15);
        let z = term("ZShape", &[0.0, 2.0]);
        crate::assert_approx!(m(&z, 0.5), 0.875, 1e-15);
        let pi = term("PiShape", &[0.0, 2.0, 4.0, 6.0]);
        crate::assert_approx!(m(&pi, 3.0), 1.0, 1e-15);
        crate::assert_approx!(m(&pi, 5.5), 0.125, 1e-15);
        let bell = term("Bell", &[5.0, 2.0, 3.0]);
        crate::assert_approx!(m(&bell, 7.0), 0.5, 1e-15);
        let sig = term("Sigmoid", &[7.0, 1.5]);
        crate::assert_approx!(m(&sig, 7.0), 0.5, 1e-15);
        let g = term("Gaussian", &[0.0, 2.0]);
        crate::assert_approx!(m(&g, 2.0), (-0.5f64).exp(), 1e-15);
        let gp = term("GaussianProduct", &[-0.5, 0.3, 0.5, 0.3]);
        crate::assert_approx!(m(&gp, 0.0), 1.0, 1e-15);
        let half = term("Triangle", &[0.0, 1.0, 2.0, 0.5]);
        crate::assert_approx!(half.height, 0.5, 0.0);
        crate::assert_approx!(m(&half, 1.0), 0.5, 1e-15);
        assert!(m(&tri, f64::NAN).is_nan());
        let lin = term("Linear", &[2.0, 3.0, 1.0]);
        crate::assert_approx!(lin.membership(f64::NAN, &[1.0, 10.0]), 33.0, 1e-12);
    }

    #[stride_test]
    fn wrong_parameter_counts_are_errors() {
        let e = Term::new("near", TermKind::Trapezoid, vec![0.0, 1.0]).unwrap_err();
        assert!(e.message().contains("Trapezoid needs 4"), "{e}");
        assert!(TermKind::parse("Triangel")
            .unwrap_err()
            .message()
            .contains("Triangel"));
    }
}
