//! `stride fuzzy eval|bench|inputs`: evaluate an FLL engine over a table of inputs, time it, or
//! make a deterministic table of inputs for it.

use std::io::Write;
use std::time::Instant;

use stride_core::fuzzy::Engine;

use super::args::{read_text, Args, CliError, CliResult};

const USAGE: &str = "\
usage: stride fuzzy eval ENGINE.fll INPUTS.csv
       stride fuzzy bench ENGINE.fll INPUTS [--runs N] [--json]
       stride fuzzy inputs ENGINE.fll [--count N] [--fld]

eval    prints CSV: the input names then the output names (FLL order), one row per input row,
        full precision, `nan` where an output has no value. INPUTS.csv has a header naming the
        engine's inputs (other columns, such as golden outputs, are ignored).
bench   evaluates every row of INPUTS (CSV, or fuzzylite's whitespace-separated FLD with a
        header line) N times (default 10) and prints the mean nanoseconds per evaluation
        (`{\"ns_per_evaluation\": ...}` with --json).
inputs  prints N (default 10000) deterministic input rows spread over the inputs' ranges
        (a Weyl sequence, the same on every machine), as CSV or with --fld as FLD.";

pub fn run(args: &[String]) -> CliResult {
    let Some((sub, rest)) = args.split_first() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    match sub.as_str() {
        "eval" => eval(rest),
        "bench" => bench(rest),
        "inputs" => inputs(rest),
        "--help" | "-h" | "help" => {
            crate::out!("{USAGE}");
            Ok(())
        }
        other => Err(CliError::Usage(format!(
            "unknown fuzzy subcommand '{other}'\n\n{USAGE}"
        ))),
    }
}

fn load_engine(path: &str) -> CliResult<Engine> {
    Engine::from_fll(&read_text(path)?).map_err(|e| CliError::Failed(format!("{path}: {e}")))
}

/// `nan`, `inf`, `-inf`, else the shortest text that reads back to the same number, with an
/// exponent for very small or large magnitudes (as Python's `repr`, which wrote the golden files).
fn format_number(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:?}")
    }
}

fn parse_number(text: &str) -> Option<f64> {
    match text {
        "nan" | "NaN" | "NAN" => Some(f64::NAN),
        _ => text.parse::<f64>().ok(),
    }
}

/// The engine's input values of every row of a CSV or FLD table whose header names them.
fn read_table(path: &str, engine: &Engine) -> CliResult<Vec<Vec<f64>>> {
    let text = read_text(path)?;
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(CliError::Failed(format!(
            "{path}: empty, expected a header naming the inputs"
        )));
    };
    let comma = header.contains(',');
    let split = |line: &str| -> Vec<String> {
        if comma {
            line.split(',').map(|s| s.trim().to_string()).collect()
        } else {
            line.split_whitespace().map(str::to_string).collect()
        }
    };
    let columns = split(header);
    let mut picks = Vec::with_capacity(engine.input_count());
    for i in 0..engine.input_count() {
        let name = engine.input_name(i);
        match columns.iter().position(|c| c == name) {
            Some(c) => picks.push(c),
            None => {
                return Err(CliError::Failed(format!(
                    "{path}: the header has no column '{name}' (columns: {})",
                    columns.join(", ")
                )))
            }
        }
    }
    let mut rows = Vec::new();
    for (index, line) in lines {
        let cells = split(line);
        let mut row = Vec::with_capacity(picks.len());
        for (i, &c) in picks.iter().enumerate() {
            let name = engine.input_name(i);
            let Some(cell) = cells.get(c) else {
                return Err(CliError::Failed(format!(
                    "{path} line {}: {} cells, no value for '{name}'",
                    index + 1,
                    cells.len()
                )));
            };
            let Some(value) = parse_number(cell) else {
                return Err(CliError::Failed(format!(
                    "{path} line {}: '{cell}' for '{name}' is not a number (use nan for no value)",
                    index + 1
                )));
            };
            row.push(value);
        }
        rows.push(row);
    }
    Ok(rows)
}

fn write_failed(e: std::io::Error) -> CliError {
    CliError::Failed(format!("cannot write to stdout: {e}"))
}

fn eval(args: &[String]) -> CliResult {
    let args = Args::parse(args, &[], &[])?;
    let [fll, table] = args.positional.as_slice() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    let mut engine = load_engine(fll)?;
    let rows = read_table(table, &engine)?;
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let names: Vec<&str> = (0..engine.input_count())
        .map(|i| engine.input_name(i))
        .chain((0..engine.output_count()).map(|o| engine.output_name(o)))
        .collect();
    writeln!(out, "{}", names.join(",")).map_err(write_failed)?;
    let mut line = String::new();
    for row in rows {
        for (i, v) in row.iter().enumerate() {
            engine.set_input(i, *v);
        }
        engine.process();
        line.clear();
        let outputs = (0..engine.output_count()).map(|o| engine.output(o));
        for (k, v) in row.iter().copied().chain(outputs).enumerate() {
            if k > 0 {
                line.push(',');
            }
            line.push_str(&format_number(v));
        }
        writeln!(out, "{line}").map_err(write_failed)?;
    }
    out.flush().map_err(write_failed)
}

fn bench(args: &[String]) -> CliResult {
    let args = Args::parse(args, &["--runs"], &["--json"])?;
    let runs: usize = args.parsed("--runs", 10)?;
    let [fll, table] = args.positional.as_slice() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    if runs == 0 {
        return Err(CliError::Usage("--runs must be at least 1".into()));
    }
    let mut engine = load_engine(fll)?;
    let rows = read_table(table, &engine)?;
    if rows.is_empty() {
        return Err(CliError::Failed(format!("{table}: no input rows")));
    }
    let mut checksum = 0.0;
    let mut pass = |engine: &mut Engine| checksum += engine.process_rows(rows.iter().map(Vec::as_slice));
    pass(&mut engine); // warm-up: caches and branch predictors, as fuzzylite's own first run
    let start = Instant::now();
    for _ in 0..runs {
        pass(std::hint::black_box(&mut engine));
    }
    let elapsed = start.elapsed().as_secs_f64();
    let evaluations = runs * rows.len();
    let ns = elapsed * 1e9 / evaluations as f64;
    std::hint::black_box(checksum);
    if args.has("--json") {
        let out = serde_json::json!({
            "engine": engine.name(),
            "ns_per_evaluation": ns,
            "evaluations": evaluations,
            "rows": rows.len(),
            "runs": runs,
        });
        crate::out!("{out}");
    } else {
        crate::out!(
            "{}: {} rows x {runs} runs: {ns:.1} ns per evaluation",
            engine.name(),
            rows.len()
        );
    }
    Ok(())
}

fn inputs(args: &[String]) -> CliResult {
    let args = Args::parse(args, &["--count"], &["--fld"])?;
    let count: usize = args.parsed("--count", 10_000)?;
    let [fll] = args.positional.as_slice() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    let engine = load_engine(fll)?;
    let separator = if args.has("--fld") { " " } else { "," };
    // Additive recurrence with irrational steps (square roots of primes): a deterministic,
    // evenly spread cover of the input box without a random generator.
    const STEPS: [f64; 8] = [
        std::f64::consts::SQRT_2,
        1.732_050_807_568_877_2,
        2.236_067_977_499_79,
        2.645_751_311_064_590_7,
        3.316_624_790_355_4,
        3.605_551_275_463_989,
        4.123_105_625_617_661,
        4.358_898_943_540_674,
    ];
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let names: Vec<&str> = (0..engine.input_count()).map(|i| engine.input_name(i)).collect();
    writeln!(out, "{}", names.join(separator)).map_err(write_failed)?;
    let mut cells = Vec::with_capacity(names.len());
    for k in 0..count {
        cells.clear();
        for i in 0..engine.input_count() {
            let (min, max) = engine.input_range(i);
            let (min, max) = if min.is_finite() && max.is_finite() {
                (min, max)
            } else {
                (-1.0, 1.0)
            };
            let u = ((k as f64 + 0.5) * STEPS[i % STEPS.len()] * (1 + i / STEPS.len()) as f64).fract();
            // 10% beyond each end of the range, so out-of-range handling is measured too.
            let span = max - min;
            cells.push(format_number(min - 0.1 * span + 1.2 * span * u));
        }
        writeln!(out, "{}", cells.join(separator)).map_err(write_failed)?;
    }
    out.flush().map_err(write_failed)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ENGINE: &str = "\
Engine: t
InputVariable: a
  range: 0 1
  term: lo Ramp 1 0
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 10
  term: small Triangle 0 0 0.5
RuleBlock: r
  implication: Minimum
  rule: if a is lo then y is small
";

    fn table(name: &str, text: &str) -> String {
        let path = std::env::temp_dir().join(format!("stride-fuzzy-{}-{name}", std::process::id()));
        std::fs::write(&path, text).expect("write temp table");
        path.to_string_lossy().into_owned()
    }

    #[test]
    fn tables_read_csv_and_fld_with_nan_and_extra_columns() {
        let engine = Engine::from_fll(ENGINE).unwrap();
        let csv = table("ok.csv", "y,a\n0.3,0.25\nnan,nan\n");
        let rows = read_table(&csv, &engine).unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0], vec![0.25]);
        assert!(rows[1][0].is_nan());
        let fld = table("ok.fld", "a y\n0.5 1\n\n0.75 2\n");
        assert_eq!(read_table(&fld, &engine).unwrap(), vec![vec![0.5], vec![0.75]]);
    }

    #[test]
    fn bad_tables_are_errors_naming_the_place() {
        let engine = Engine::from_fll(ENGINE).unwrap();
        let message = |r: CliResult<Vec<Vec<f64>>>| match r {
            Err(CliError::Failed(m)) => m,
            other => panic!("expected a failure, got {other:?}"),
        };
        let m = message(read_table(&table("word.csv", "a\n0.5\nabc\n"), &engine));
        assert!(
            m.contains("line 3") && m.contains("'abc' for 'a' is not a number"),
            "{m}"
        );
        let m = message(read_table(&table("column.csv", "b\n0.5\n"), &engine));
        assert!(m.contains("no column 'a'"), "{m}");
        let m = message(read_table(&table("short.csv", "y,a\n0.5\n"), &engine));
        assert!(m.contains("no value for 'a'"), "{m}");
        let m = message(read_table(&table("empty.csv", ""), &engine));
        assert!(m.contains("empty"), "{m}");
    }

    #[test]
    fn numbers_print_in_full_precision() {
        assert_eq!(format_number(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(format_number(f64::NAN), "nan");
        assert_eq!(format_number(f64::NEG_INFINITY), "-inf");
        assert_eq!(format_number(-180.0), "-180.0");
        assert_eq!(format_number(-9.6968185115496e-16), "-9.6968185115496e-16");
    }
}
