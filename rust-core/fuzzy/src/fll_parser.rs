//! Reader of the FuzzyLite Language (FLL), line by line as fuzzylite's `FllImporter`: `#`
//! starts a comment, each line is `key: value`, and `Engine:`, `InputVariable:`,
//! `OutputVariable:` and `RuleBlock:` open sections. Rules are read after every variable, so
//! they may name variables declared further down. Every error names its line.

use super::defuzzifier::Defuzzifier;
use super::engine::{Engine, Site};
use super::norm::{SNorm, TNorm};
use super::rule::{Activation, Rule, RuleBlock};
use super::term::{Term, TermKind};
use super::variable::{InputVariable, OutputVariable};
use crate::{Error, Result};

#[derive(Debug, Clone, Copy)]
enum Section {
    Start,
    Engine,
    Input(usize),
    Output(usize),
    Block(usize),
}

/// Where each part was declared, and the rules waiting for every variable to be known.
#[derive(Debug, Default)]
struct Lines {
    engine: usize,
    inputs: Vec<(usize, bool)>,
    outputs: Vec<(usize, bool)>,
    blocks: Vec<usize>,
    /// (block, line, text)
    rules: Vec<(usize, usize, String)>,
}

#[inline]
fn at(line: usize, message: impl std::fmt::Display) -> Error {
    Error::new(format!("line {line}: {message}"))
}

#[inline]
fn parse_bool(value: &str, key: &str, line: usize) -> Result<bool> {
    match value {
        "true" => Ok(true),
        "false" => Ok(false),
        other => Err(at(line, format!("{key} must be true or false, got '{other}'"))),
    }
}

#[inline]
fn parse_number(word: &str, what: &str, line: usize) -> Result<f64> {
    crate::number::parse_f64(word).ok_or_else(|| at(line, format!("{what}: '{word}' is not a number")))
}

#[inline]
fn parse_range(value: &str, line: usize) -> Result<(f64, f64)> {
    let words: Vec<&str> = value.split_whitespace().collect();
    let [min, max] = words.as_slice() else {
        return Err(at(
            line,
            format!("range needs two numbers (min max), got '{value}'"),
        ));
    };
    Ok((
        parse_number(min, "range minimum", line)?,
        parse_number(max, "range maximum", line)?,
    ))
}

#[inline]
fn parse_term(value: &str, line: usize) -> Result<Term> {
    let mut words = value.split_whitespace();
    let (Some(name), Some(kind)) = (words.next(), words.next()) else {
        return Err(at(line, format!("term needs a name and a type, got '{value}'")));
    };
    let kind = TermKind::parse(kind).map_err(|e| at(line, format!("term '{name}': {e}")))?;
    let parameters = words
        .map(|w| parse_number(w, &format!("term '{name}' parameter"), line))
        .collect::<Result<Vec<f64>>>()?;
    Term::new(name, kind, parameters).map_err(|e| at(line, e))
}

#[inline]
fn check_name(name: &str, what: &str, line: usize) -> Result<()> {
    if name.is_empty() {
        return Err(at(line, format!("{what} needs a name")));
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_alphanumeric() || *c == '_' || *c == '.'))
    {
        return Err(at(
            line,
            format!("{what} name '{name}' contains '{c}' (use letters, digits, _ and .)"),
        ));
    }
    Ok(())
}

#[inline]
fn check_new_variable(
    name: &str,
    inputs: &[InputVariable],
    outputs: &[OutputVariable],
    lines: &Lines,
    line: usize,
) -> Result<()> {
    let earlier = inputs
        .iter()
        .zip(&lines.inputs)
        .map(|(v, l)| (v.name.as_str(), l.0))
        .chain(
            outputs
                .iter()
                .zip(&lines.outputs)
                .map(|(v, l)| (v.name.as_str(), l.0)),
        )
        .find(|(n, _)| *n == name);
    match earlier {
        Some((_, first)) => Err(at(
            line,
            format!("variable '{name}' declared twice (first on line {first})"),
        )),
        None => Ok(()),
    }
}

#[inline]
fn push_term(terms: &mut Vec<Term>, term: Term, variable: &str, line: usize) -> Result<()> {
    if terms.iter().any(|t| t.name == term.name) {
        return Err(at(
            line,
            format!("variable '{variable}' has two terms named '{}'", term.name),
        ));
    }
    terms.push(term);
    Ok(())
}

/// Sets a key that inputs and outputs both have (`description`, `enabled`, `range`,
/// `lock-range`, `term`) on either kind, noting in `$has_range` that the range was given; `false`
/// when the key is none of these. A macro because the two kinds are separate types that only
/// share these field names.
macro_rules! set_variable_key {
    ($v:expr, $key:expr, $value:expr, $line:expr, $has_range:expr) => {
        match $key {
            "description" => {
                $v.description = $value.to_string();
                true
            }
            "enabled" => {
                $v.enabled = parse_bool($value, $key, $line)?;
                true
            }
            "range" => {
                ($v.minimum, $v.maximum) = parse_range($value, $line)?;
                $has_range = true;
                true
            }
            "lock-range" => {
                $v.lock_range = parse_bool($value, $key, $line)?;
                true
            }
            "term" => {
                push_term(&mut $v.terms, parse_term($value, $line)?, &$v.name, $line)?;
                true
            }
            _ => false,
        }
    };
}

#[inline]
pub fn parse(text: &str) -> Result<Engine> {
    // Editors on Windows may start the file with a byte-order mark.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut name = String::new();
    let mut description = String::new();
    let mut inputs: Vec<InputVariable> = Vec::new();
    let mut outputs: Vec<OutputVariable> = Vec::new();
    let mut blocks: Vec<RuleBlock> = Vec::new();
    let mut lines = Lines::default();
    let mut section = Section::Start;

    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let Some((key, value)) = content.split_once(':') else {
            return Err(at(line, format!("expected 'key: value', found '{content}'")));
        };
        let (key, value) = (key.trim(), value.trim());
        match key {
            "Engine" => {
                if lines.engine != 0 {
                    return Err(at(
                        line,
                        format!("second 'Engine:' (the first is on line {})", lines.engine),
                    ));
                }
                lines.engine = line;
                name = value.to_string();
                section = Section::Engine;
                continue;
            }
            "InputVariable" => {
                check_name(value, "InputVariable", line)?;
                check_new_variable(value, &inputs, &outputs, &lines, line)?;
                inputs.push(InputVariable {
                    name: value.to_string(),
                    description: String::new(),
                    enabled: true,
                    minimum: f64::NEG_INFINITY,
                    maximum: f64::INFINITY,
                    lock_range: false,
                    terms: Vec::new(),
                });
                lines.inputs.push((line, false));
                section = Section::Input(inputs.len() - 1);
                continue;
            }
            "OutputVariable" => {
                check_name(value, "OutputVariable", line)?;
                check_new_variable(value, &inputs, &outputs, &lines, line)?;
                outputs.push(OutputVariable {
                    name: value.to_string(),
                    description: String::new(),
                    enabled: true,
                    minimum: f64::NEG_INFINITY,
                    maximum: f64::INFINITY,
                    lock_range: false,
                    aggregation: None,
                    defuzzifier: None,
                    default_value: f64::NAN,
                    lock_previous: false,
                    terms: Vec::new(),
                });
                lines.outputs.push((line, false));
                section = Section::Output(outputs.len() - 1);
                continue;
            }
            "RuleBlock" => {
                blocks.push(RuleBlock {
                    name: value.to_string(),
                    description: String::new(),
                    enabled: true,
                    conjunction: None,
                    disjunction: None,
                    implication: None,
                    activation: Activation::General,
                    rules: Vec::new(),
                });
                lines.blocks.push(line);
                section = Section::Block(blocks.len() - 1);
                continue;
            }
            _ => {}
        }
        match section {
            Section::Start => {
                return Err(at(
                    line,
                    format!("'{key}' before any Engine:, InputVariable:, OutputVariable: or RuleBlock:"),
                ))
            }
            Section::Engine => match key {
                "description" => description = value.to_string(),
                _ => return Err(at(line, format!("unknown key '{key}' in Engine"))),
            },
            Section::Input(i) => {
                let v = &mut inputs[i];
                if !set_variable_key!(v, key, value, line, lines.inputs[i].1) {
                    return Err(at(
                        line,
                        format!("unknown key '{key}' in InputVariable '{}'", v.name),
                    ));
                }
            }
            Section::Output(o) => {
                let v = &mut outputs[o];
                if set_variable_key!(v, key, value, line, lines.outputs[o].1) {
                    continue;
                }
                match key {
                    // `accumulation` and `lock-valid` are fuzzylite 5's names.
                    "aggregation" | "accumulation" => {
                        v.aggregation = SNorm::parse_optional(value).map_err(|e| at(line, e))?
                    }
                    "defuzzifier" => {
                        v.defuzzifier = Defuzzifier::parse_optional(value).map_err(|e| at(line, e))?
                    }
                    "default" => v.default_value = parse_number(value, "default", line)?,
                    "lock-previous" | "lock-valid" => v.lock_previous = parse_bool(value, key, line)?,
                    _ => {
                        return Err(at(
                            line,
                            format!("unknown key '{key}' in OutputVariable '{}'", v.name),
                        ))
                    }
                }
            }
            Section::Block(b) => {
                let block = &mut blocks[b];
                match key {
                    "description" => block.description = value.to_string(),
                    "enabled" => block.enabled = parse_bool(value, key, line)?,
                    "conjunction" => {
                        block.conjunction = TNorm::parse_optional(value).map_err(|e| at(line, e))?
                    }
                    "disjunction" => {
                        block.disjunction = SNorm::parse_optional(value).map_err(|e| at(line, e))?
                    }
                    "implication" => {
                        block.implication = TNorm::parse_optional(value).map_err(|e| at(line, e))?
                    }
                    "activation" => block.activation = Activation::parse(value).map_err(|e| at(line, e))?,
                    "rule" => lines.rules.push((b, line, value.to_string())),
                    _ => {
                        return Err(at(
                            line,
                            format!("unknown key '{key}' in RuleBlock '{}'", block.name),
                        ))
                    }
                }
            }
        }
    }

    if inputs.is_empty() && outputs.is_empty() {
        let last = text.lines().count().max(1);
        return Err(at(
            last,
            "no InputVariable or OutputVariable declared (empty or truncated FLL?)",
        ));
    }
    for (v, &(line, has_range)) in inputs.iter().zip(&lines.inputs) {
        if !has_range {
            return Err(at(
                line,
                format!("InputVariable '{}' has no 'range: min max'", v.name),
            ));
        }
    }
    for (v, &(line, has_range)) in outputs.iter().zip(&lines.outputs) {
        if !has_range {
            return Err(at(
                line,
                format!("OutputVariable '{}' has no 'range: min max'", v.name),
            ));
        }
    }
    let mut rule_lines: Vec<Vec<usize>> = vec![Vec::new(); blocks.len()];
    for (b, line, text) in &lines.rules {
        let rule =
            Rule::parse(text, &inputs, &outputs).map_err(|e| at(*line, format!("{e} in rule '{text}'")))?;
        blocks[*b].rules.push(rule);
        rule_lines[*b].push(*line);
    }
    Engine::validate(&inputs, &outputs, &blocks).map_err(|(site, e)| {
        let line = match site {
            Site::Engine => lines.engine,
            Site::Input(i) => lines.inputs[i].0,
            Site::Output(o) => lines.outputs[o].0,
            Site::Block(b) => lines.blocks[b],
            Site::Rule { block, rule } => rule_lines[block][rule],
        };
        at(line, e)
    })?;
    Ok(Engine::build(&name, &description, inputs, outputs, blocks))
}
