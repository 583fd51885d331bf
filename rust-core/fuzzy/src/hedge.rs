//! Hedges: modifiers of a membership degree placed between `is` and the term (`x is very near`).
//! Definitions are fuzzylite's.

/// A hedge of a proposition. Hedges are applied right to left: in `x is not very near` the
/// degree of `near` is squared first, then negated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hedge {
    Not,
    Very,
    Somewhat,
    Extremely,
    Seldom,
    /// `x is any`: degree 1 whatever the value; takes the place of the term.
    Any,
}

impl Hedge {
    #[inline]
    pub fn parse(word: &str) -> Option<Hedge> {
        Some(match word {
            "not" => Hedge::Not,
            "very" => Hedge::Very,
            "somewhat" => Hedge::Somewhat,
            "extremely" => Hedge::Extremely,
            "seldom" => Hedge::Seldom,
            "any" => Hedge::Any,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Hedge::Not => "not",
            Hedge::Very => "very",
            Hedge::Somewhat => "somewhat",
            Hedge::Extremely => "extremely",
            Hedge::Seldom => "seldom",
            Hedge::Any => "any",
        }
    }

    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Hedge::Not => 1.0 - x,
            Hedge::Very => x * x,
            Hedge::Somewhat => x.sqrt(),
            Hedge::Extremely => {
                if x <= 0.5 {
                    2.0 * x * x
                } else {
                    let y = 1.0 - x;
                    1.0 - 2.0 * y * y
                }
            }
            Hedge::Seldom => {
                if x <= 0.5 {
                    (0.5 * x).sqrt()
                } else {
                    1.0 - (0.5 * (1.0 - x)).sqrt()
                }
            }
            Hedge::Any => 1.0,
        }
    }
}

/// Applies `hedges` (as written, left to right) to `degree`, innermost (rightmost) first.
#[inline]
pub fn apply_all(hedges: &[Hedge], degree: f64) -> f64 {
    hedges.iter().rev().fold(degree, |d, h| h.apply(d))
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn hedges_match_fuzzylite_definitions() {
        crate::assert_approx!(Hedge::Very.apply(0.5), 0.25, 1e-15);
        crate::assert_approx!(Hedge::Somewhat.apply(0.25), 0.5, 1e-15);
        crate::assert_approx!(Hedge::Extremely.apply(0.25), 0.125, 1e-15);
        crate::assert_approx!(Hedge::Extremely.apply(0.75), 0.875, 1e-15);
        crate::assert_approx!(Hedge::Seldom.apply(0.5), 0.5, 1e-15);
        crate::assert_approx!(Hedge::Seldom.apply(0.875), 0.75, 1e-15);
        // "not very": square first, then negate.
        crate::assert_approx!(apply_all(&[Hedge::Not, Hedge::Very], 0.5), 0.75, 1e-15);
        assert_eq!(Hedge::parse("very"), Some(Hedge::Very));
        assert_eq!(Hedge::parse("near"), None);
    }
}
