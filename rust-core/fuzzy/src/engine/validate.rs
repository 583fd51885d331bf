//! The checks an engine's parts must pass before its evaluation buffers are built
//! ([`Engine::new`], the FLL reader): unique names, terms that exist, rules that refer to
//! them, each failure placed at the [`Site`] the FLL reader names the line of.

use super::{Engine, Site};
use crate::defuzzifier::{Defuzzifier, WeightedType};
use crate::rule::{RuleBlock, Step};
use crate::term::TermKind;
use crate::variable::{InputVariable, OutputVariable};
use crate::{Error, Result};

impl Engine {
    /// Checks what evaluation relies on, naming the offending part.
    #[inline]
    pub(crate) fn validate(
        inputs: &[InputVariable],
        outputs: &[OutputVariable],
        blocks: &[RuleBlock],
    ) -> std::result::Result<(), (Site, Error)> {
        let mut names: Vec<&str> = Vec::new();
        for (i, v) in inputs.iter().enumerate() {
            if names.contains(&v.name.as_str()) {
                return Err((
                    Site::Input(i),
                    Error::new(format!("variable '{}' declared twice", v.name)),
                ));
            }
            names.push(&v.name);
            if v.minimum.is_nan() || v.maximum.is_nan() || v.minimum > v.maximum {
                return Err((
                    Site::Input(i),
                    Error::new(format!(
                        "input variable '{}': range {} {} is not min <= max",
                        v.name, v.minimum, v.maximum
                    )),
                ));
            }
            check_terms(&v.name, v.terms.iter().map(|t| t.name.as_str())).map_err(|e| (Site::Input(i), e))?;
        }
        for (o, v) in outputs.iter().enumerate() {
            let site = Site::Output(o);
            if names.contains(&v.name.as_str()) {
                return Err((site, Error::new(format!("variable '{}' declared twice", v.name))));
            }
            names.push(&v.name);
            check_terms(&v.name, v.terms.iter().map(|t| t.name.as_str())).map_err(|e| (site, e))?;
            let Some(defuzzifier) = v.defuzzifier else {
                return Err((
                    site,
                    Error::new(format!("output variable '{}' has no defuzzifier", v.name)),
                ));
            };
            match defuzzifier {
                Defuzzifier::WeightedAverage(t) | Defuzzifier::WeightedSum(t) => {
                    if t == WeightedType::Automatic {
                        if let Some(term) = v
                            .terms
                            .iter()
                            .find(|t| !matches!(t.kind, TermKind::Constant | TermKind::Linear))
                        {
                            return Err((
                                site,
                                Error::new(format!(
                                    "output variable '{}': term '{}' ({}) is not Takagi-Sugeno (Constant or \
                                     Linear); Tsukamoto is not supported",
                                    v.name,
                                    term.name,
                                    term.kind.name()
                                )),
                            ));
                        }
                    }
                }
                _ => {
                    if !(v.minimum.is_finite() && v.maximum.is_finite() && v.minimum < v.maximum) {
                        return Err((
                            site,
                            Error::new(format!(
                                "output variable '{}': {} needs a finite range with min < max, got {} {}",
                                v.name,
                                defuzzifier.to_fll(),
                                v.minimum,
                                v.maximum
                            )),
                        ));
                    }
                    if v.aggregation.is_none() {
                        return Err((
                            site,
                            Error::new(format!(
                                "output variable '{}': {} needs an aggregation operator",
                                v.name,
                                defuzzifier.to_fll()
                            )),
                        ));
                    }
                }
            }
        }
        for (b, block) in blocks.iter().enumerate() {
            for (r, rule) in block.rules.iter().enumerate() {
                let site = Site::Rule { block: b, rule: r };
                if rule.uses_and() && block.conjunction.is_none() {
                    return Err((
                        site,
                        Error::new(format!(
                            "rule uses 'and' but rule block '{}' has no conjunction",
                            block.name
                        )),
                    ));
                }
                if rule.uses_or() && block.disjunction.is_none() {
                    return Err((
                        site,
                        Error::new(format!(
                            "rule uses 'or' but rule block '{}' has no disjunction",
                            block.name
                        )),
                    ));
                }
                for c in &rule.conclusions {
                    let Some(out) = outputs.get(c.output) else {
                        return Err((site, Error::new("rule concludes on a missing output")));
                    };
                    if out.terms.get(c.term).is_none() {
                        return Err((site, Error::new("rule concludes on a missing term")));
                    }
                    let integral = out.defuzzifier.and_then(|d| d.resolution()).is_some();
                    if integral && block.implication.is_none() {
                        return Err((
                            site,
                            Error::new(format!(
                                "rule concludes on '{}' ({}) but rule block '{}' has no implication",
                                out.name,
                                out.defuzzifier.map(|d| d.to_fll()).unwrap_or_default(),
                                block.name
                            )),
                        ));
                    }
                }
                for step in &rule.antecedent {
                    if let Step::Proposition { input, term, .. } = step {
                        let ok = inputs
                            .get(*input)
                            .is_some_and(|v| !term.is_some_and(|t| t >= v.terms.len()));
                        if !ok {
                            return Err((site, Error::new("rule refers to a missing input or term")));
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

#[inline]
fn check_terms<'a>(variable: &str, names: impl Iterator<Item = &'a str>) -> Result<()> {
    let mut seen: Vec<&str> = Vec::new();
    for n in names {
        if seen.contains(&n) {
            crate::bail!("variable '{variable}' has two terms named '{n}'");
        }
        seen.push(n);
    }
    Ok(())
}
