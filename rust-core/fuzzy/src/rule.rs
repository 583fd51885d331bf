//! Rules (`if A is x and (B is very y or C is z) then O is w with 0.5`) and rule blocks.
//!
//! The antecedent is compiled to postfix so that evaluating it needs only a preallocated stack.
//! As in fuzzylite, `and` and `or` have the same precedence and group from the left; use
//! parentheses to say otherwise.

use super::hedge::Hedge;
use super::norm::{SNorm, TNorm};
use super::variable::{InputVariable, OutputVariable};
use crate::Result;

/// One step of a postfix antecedent.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// Push the degree of `input is [hedges] term`; `term` is `None` for `is any`.
    Proposition {
        input: usize,
        term: Option<usize>,
        hedges: Vec<Hedge>,
    },
    And,
    Or,
}

/// `output is [hedges] term` in a consequent.
#[derive(Debug, Clone, PartialEq)]
pub struct Conclusion {
    pub output: usize,
    pub term: usize,
    pub hedges: Vec<Hedge>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    pub antecedent: Vec<Step>,
    pub conclusions: Vec<Conclusion>,
    pub weight: f64,
}

/// How a rule block decides which rules fire, as fuzzylite's activation methods. In every one a
/// rule fires only with a degree > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Activation {
    /// Every rule (fuzzylite's default).
    General,
    /// The first `rules` rules, in order, whose degree is at least `threshold`.
    First { rules: usize, threshold: f64 },
    /// The last `rules` rules, in reverse order, whose degree is at least `threshold`.
    Last { rules: usize, threshold: f64 },
    /// The `rules` rules of highest degree, highest first.
    Highest { rules: usize },
    /// The `rules` rules of lowest (positive) degree, lowest first.
    Lowest { rules: usize },
    /// Every rule, its degree divided by the sum of the block's degrees.
    Proportional,
    /// The rules whose degree compares with `value` as `comparison` says.
    Threshold { comparison: Comparison, value: f64 },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Comparison {
    Less,
    LessOrEqual,
    Equal,
    NotEqual,
    GreaterOrEqual,
    Greater,
}

const COMPARISONS: [(Comparison, &str); 6] = [
    (Comparison::Less, "<"),
    (Comparison::LessOrEqual, "<="),
    (Comparison::Equal, "=="),
    (Comparison::NotEqual, "!="),
    (Comparison::GreaterOrEqual, ">="),
    (Comparison::Greater, ">"),
];

impl Comparison {
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Comparison::Less => a < b,
            Comparison::LessOrEqual => a <= b,
            Comparison::Equal => a == b,
            Comparison::NotEqual => a != b,
            Comparison::GreaterOrEqual => a >= b,
            Comparison::Greater => a > b,
        }
    }

    #[inline]
    fn symbol(self) -> &'static str {
        COMPARISONS
            .iter()
            .find(|(c, _)| *c == self)
            .map_or(">=", |(_, s)| s)
    }
}

impl Activation {
    /// Reads `General`, `First 2 0.1`, `Highest 3`, `Threshold >= 0.5`, ... (fuzzylite's
    /// defaults for omitted parameters: 1 rule, threshold 0, `>=`).
    #[inline]
    pub fn parse(text: &str) -> Result<Activation> {
        let words: Vec<&str> = text.split_whitespace().collect();
        let Some((&name, params)) = words.split_first() else {
            return Ok(Activation::General);
        };
        let count = |i: usize| -> Result<usize> {
            match params.get(i) {
                None => Ok(1),
                Some(p) => p.parse::<usize>().map_err(|_| {
                    crate::Error::new(format!("activation {name}: '{p}' is not a number of rules"))
                }),
            }
        };
        let number = |i: usize| -> Result<f64> {
            match params.get(i) {
                None => Ok(0.0),
                Some(p) => match crate::number::parse_f64(p) {
                    Some(v) if !v.is_nan() => Ok(v),
                    _ => crate::bail!("activation {name}: '{p}' is not a threshold"),
                },
            }
        };
        let most = |n: usize| -> Result<()> {
            if params.len() > n {
                crate::bail!("activation {name}: unexpected '{}'", params[n]);
            }
            Ok(())
        };
        Ok(match name {
            "General" | "none" => {
                most(0)?;
                Activation::General
            }
            "First" | "Last" => {
                most(2)?;
                let (rules, threshold) = (count(0)?, number(1)?);
                if name == "First" {
                    Activation::First { rules, threshold }
                } else {
                    Activation::Last { rules, threshold }
                }
            }
            "Highest" | "Lowest" => {
                most(1)?;
                let rules = count(0)?;
                if name == "Highest" {
                    Activation::Highest { rules }
                } else {
                    Activation::Lowest { rules }
                }
            }
            "Proportional" => {
                most(0)?;
                Activation::Proportional
            }
            "Threshold" => {
                most(2)?;
                let (comparison, value) = match params {
                    [] => (Comparison::GreaterOrEqual, 0.0),
                    [one] => match COMPARISONS.iter().find(|(_, s)| s == one) {
                        Some((c, _)) => (*c, 0.0),
                        None => (Comparison::GreaterOrEqual, number(0)?),
                    },
                    [c, _] => match COMPARISONS.iter().find(|(_, s)| s == c) {
                        Some((c, _)) => (*c, number(1)?),
                        None => crate::bail!("activation Threshold: unknown comparison '{c}' (<, <=, ==, !=, >=, >)"),
                    },
                    _ => crate::bail!("activation Threshold: too many parameters"),
                };
                Activation::Threshold { comparison, value }
            }
            other => crate::bail!(
                "unknown activation '{other}' (expected General, First, Last, Highest, Lowest, Proportional or Threshold)"
            ),
        })
    }

    #[inline]
    pub fn to_fll(self) -> String {
        use super::number_format::format_number as n;
        match self {
            Activation::General => "General".into(),
            Activation::First { rules, threshold } => format!("First {rules} {}", n(threshold)),
            Activation::Last { rules, threshold } => format!("Last {rules} {}", n(threshold)),
            Activation::Highest { rules } => format!("Highest {rules}"),
            Activation::Lowest { rules } => format!("Lowest {rules}"),
            Activation::Proportional => "Proportional".into(),
            Activation::Threshold { comparison, value } => {
                format!("Threshold {} {}", comparison.symbol(), n(value))
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct RuleBlock {
    pub name: String,
    pub description: String,
    pub enabled: bool,
    pub conjunction: Option<TNorm>,
    pub disjunction: Option<SNorm>,
    pub implication: Option<TNorm>,
    pub activation: Activation,
    pub rules: Vec<Rule>,
}

impl Rule {
    /// Parses a rule's text against the engine's variables.
    #[inline]
    pub fn parse(text: &str, inputs: &[InputVariable], outputs: &[OutputVariable]) -> Result<Rule> {
        let spaced = text.replace('(', " ( ").replace(')', " ) ");
        let tokens: Vec<&str> = spaced.split_whitespace().collect();
        if tokens.first() != Some(&"if") {
            crate::bail!("a rule starts with 'if'");
        }
        let Some(then_at) = tokens.iter().position(|t| *t == "then") else {
            crate::bail!("rule has no 'then'");
        };
        let with_at = tokens.iter().position(|t| *t == "with");
        let consequent_end = with_at.unwrap_or(tokens.len());
        if consequent_end < then_at {
            crate::bail!("'with' must come after the consequent");
        }
        let weight = match with_at {
            None => 1.0,
            Some(at) => match &tokens[at + 1..] {
                [w] => match crate::number::parse_f64(w) {
                    Some(w) if w.is_finite() => w,
                    _ => crate::bail!("rule weight '{w}' is not a finite number"),
                },
                [] => crate::bail!("rule ends after 'with': expected a weight"),
                [_, extra, ..] => crate::bail!("unexpected '{extra}' after the rule weight"),
            },
        };
        let mut parser = AntecedentParser {
            tokens: &tokens[1..then_at],
            at: 0,
            inputs,
            outputs,
            steps: Vec::new(),
        };
        parser.expression()?;
        if let Some(extra) = parser.tokens.get(parser.at) {
            crate::bail!("unexpected '{extra}' in the antecedent");
        }
        let conclusions = parse_consequent(&tokens[then_at + 1..consequent_end], outputs)?;
        Ok(Rule {
            antecedent: parser.steps,
            conclusions,
            weight,
        })
    }

    /// Deepest stack the antecedent needs.
    pub fn stack_depth(&self) -> usize {
        let (mut depth, mut deepest) = (0usize, 0usize);
        for step in &self.antecedent {
            match step {
                Step::Proposition { .. } => depth += 1,
                Step::And | Step::Or => depth = depth.saturating_sub(1),
            }
            deepest = deepest.max(depth);
        }
        deepest
    }

    pub fn uses_and(&self) -> bool {
        self.antecedent.contains(&Step::And)
    }

    pub fn uses_or(&self) -> bool {
        self.antecedent.contains(&Step::Or)
    }

    /// The rule in FLL, with parentheses only where grouping differs from left to right.
    #[inline]
    pub fn to_text(&self, inputs: &[InputVariable], outputs: &[OutputVariable]) -> String {
        // Rebuild infix from postfix: each stack entry is (text, is_compound).
        let mut stack: Vec<(String, bool)> = Vec::new();
        for step in &self.antecedent {
            match step {
                Step::Proposition { input, term, hedges } => {
                    let var = &inputs[*input];
                    let mut text = format!("{} is", var.name);
                    for h in hedges {
                        text.push(' ');
                        text.push_str(h.name());
                    }
                    if let Some(t) = term {
                        text.push(' ');
                        text.push_str(&var.terms[*t].name);
                    }
                    stack.push((text, false));
                }
                Step::And | Step::Or => {
                    let word = if *step == Step::And { "and" } else { "or" };
                    let (right, right_compound) = stack.pop().unwrap_or_default();
                    let (left, _) = stack.pop().unwrap_or_default();
                    let right = if right_compound {
                        format!("( {right} )")
                    } else {
                        right
                    };
                    stack.push((format!("{left} {word} {right}"), true));
                }
            }
        }
        let antecedent = stack.pop().map(|(t, _)| t).unwrap_or_default();
        let consequent: Vec<String> = self
            .conclusions
            .iter()
            .map(|c| {
                let var = &outputs[c.output];
                let mut text = format!("{} is", var.name);
                for h in &c.hedges {
                    text.push(' ');
                    text.push_str(h.name());
                }
                text.push(' ');
                text.push_str(&var.terms[c.term].name);
                text
            })
            .collect();
        let mut text = format!("if {antecedent} then {}", consequent.join(" and "));
        if self.weight != 1.0 {
            text.push_str(&format!(" with {:?}", self.weight));
        }
        text
    }
}

struct AntecedentParser<'a> {
    tokens: &'a [&'a str],
    at: usize,
    inputs: &'a [InputVariable],
    outputs: &'a [OutputVariable],
    steps: Vec<Step>,
}

impl<'a> AntecedentParser<'a> {
    #[inline]
    fn peek(&self) -> Option<&'a str> {
        self.tokens.get(self.at).copied()
    }

    #[inline]
    fn next(&mut self, expected: &str) -> Result<&'a str> {
        match self.tokens.get(self.at) {
            Some(&t) => {
                self.at += 1;
                Ok(t)
            }
            None => crate::bail!("the antecedent ends where {expected} was expected"),
        }
    }

    /// expression := primary (("and" | "or") primary)*
    #[inline]
    fn expression(&mut self) -> Result<()> {
        self.primary()?;
        while let Some(word) = self.peek() {
            let step = match word {
                "and" => Step::And,
                "or" => Step::Or,
                _ => break,
            };
            self.at += 1;
            self.primary()?;
            self.steps.push(step);
        }
        Ok(())
    }

    /// primary := "(" expression ")" | VARIABLE "is" hedge* (TERM | "any")
    #[inline]
    fn primary(&mut self) -> Result<()> {
        let token = self.next("a variable or '('")?;
        if token == "(" {
            self.expression()?;
            return match self.next("')'")? {
                ")" => Ok(()),
                other => crate::bail!("expected ')' but found '{other}'"),
            };
        }
        let name = token;
        let Some(input) = self.inputs.iter().position(|v| v.name == name) else {
            if self.outputs.iter().any(|v| v.name == name) {
                crate::bail!("output variable '{name}' in an antecedent is not supported");
            }
            crate::bail!("unknown input variable '{name}'");
        };
        match self.next("'is'")? {
            "is" => {}
            other => crate::bail!("expected 'is' after '{name}' but found '{other}'"),
        }
        let mut hedges = Vec::new();
        loop {
            let word = self.next(&format!("a term of '{name}'"))?;
            let ends_here = matches!(self.peek(), None | Some("and" | "or" | ")"));
            if word == "any" && ends_here {
                hedges.push(Hedge::Any);
                self.steps.push(Step::Proposition {
                    input,
                    term: None,
                    hedges,
                });
                return Ok(());
            }
            match Hedge::parse(word) {
                Some(hedge) if !ends_here && hedge != Hedge::Any => hedges.push(hedge),
                _ => {
                    let Some(term) = self.inputs[input].term_index(word) else {
                        crate::bail!("input variable '{name}' has no term '{word}'");
                    };
                    self.steps.push(Step::Proposition {
                        input,
                        term: Some(term),
                        hedges,
                    });
                    return Ok(());
                }
            }
        }
    }
}

/// consequent := VARIABLE "is" hedge* TERM ("and" VARIABLE "is" hedge* TERM)*
#[inline]
fn parse_consequent(tokens: &[&str], outputs: &[OutputVariable]) -> Result<Vec<Conclusion>> {
    if tokens.is_empty() {
        crate::bail!("rule has nothing after 'then'");
    }
    let mut conclusions = Vec::new();
    for part in tokens.split(|t| *t == "and") {
        let [name, rest @ ..] = part else {
            crate::bail!("empty conclusion around 'and' in the consequent");
        };
        let Some(output) = outputs.iter().position(|v| v.name == *name) else {
            crate::bail!("unknown output variable '{name}'");
        };
        let [is, words @ ..] = rest else {
            crate::bail!("the consequent ends after '{name}': expected 'is'");
        };
        if *is != "is" {
            crate::bail!("expected 'is' after '{name}' but found '{is}'");
        }
        let Some((term_name, hedge_words)) = words.split_last() else {
            crate::bail!("the consequent ends after '{name} is': expected a term");
        };
        let mut hedges = Vec::new();
        for w in hedge_words {
            match Hedge::parse(w) {
                Some(h) if h != Hedge::Any => hedges.push(h),
                _ => crate::bail!("'{w}' is not a hedge (in the conclusion on '{name}')"),
            }
        }
        let Some(term) = outputs[output].term_index(term_name) else {
            crate::bail!("output variable '{name}' has no term '{term_name}'");
        };
        conclusions.push(Conclusion { output, term, hedges });
    }
    Ok(conclusions)
}
