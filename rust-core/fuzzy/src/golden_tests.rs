//! Differential tests against `../shared/fuzzy-reference/*.golden.csv`: outputs on which
//! pyfuzzylite 8 and fuzzylite 6 agree, with the tolerances of that folder's README.

use super::defuzzifier::Defuzzifier;
use super::Engine;

/// The README's tolerance for one output: 1e-4 of the range for Centroid and Takagi-Sugeno,
/// one sampling step (or 1e-4 of the range, if larger) for the maximum- and bisector-based ones.
fn tolerance(engine: &Engine, output: usize) -> f64 {
    let (min, max) = engine.output_range(output);
    let range = max - min;
    match engine.outputs()[output].defuzzifier {
        Some(Defuzzifier::Centroid(_))
        | Some(Defuzzifier::WeightedAverage(_))
        | Some(Defuzzifier::WeightedSum(_)) => 1e-4 * range,
        Some(d) => (range / d.resolution().unwrap_or(1) as f64).max(1e-4 * range),
        None => 0.0,
    }
}

fn parse_value(text: &str) -> f64 {
    match text.trim() {
        "nan" | "NaN" => f64::NAN,
        other => other
            .parse()
            .unwrap_or_else(|e| panic!("bad number '{other}' in golden CSV: {e}")),
    }
}

/// Evaluates every row of `NAME.golden.csv`; returns (rows, max error / tolerance per output).
/// (output name, max |error|, tolerance)
type OutputReport = (String, f64, f64);

fn check_engine(name: &str) -> Option<(usize, Vec<OutputReport>)> {
    let dir = crate::test_support::shared_dir()?.join("fuzzy-reference");
    let fll = std::fs::read_to_string(dir.join(format!("{name}.fll"))).expect("read FLL");
    let csv = std::fs::read_to_string(dir.join(format!("{name}.golden.csv"))).expect("read golden CSV");
    let mut engine = Engine::from_fll(&fll).unwrap_or_else(|e| panic!("{name}.fll: {e}"));
    let (ni, no) = (engine.input_count(), engine.output_count());
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header.len(), ni + no, "{name}: header {header:?}");
    for (i, column) in header[..ni].iter().enumerate() {
        assert_eq!(*column, engine.input_name(i));
    }
    let tolerances: Vec<f64> = (0..no).map(|o| tolerance(&engine, o)).collect();
    let mut max_error = vec![0.0f64; no];
    let mut rows = 0;
    for (row, line) in lines.enumerate() {
        let values: Vec<f64> = line.split(',').map(parse_value).collect();
        for (i, v) in values[..ni].iter().enumerate() {
            engine.set_input(i, *v);
        }
        engine.process();
        for o in 0..no {
            let (got, want) = (engine.output(o), values[ni + o]);
            if want.is_nan() || got.is_nan() {
                assert!(
                    want.is_nan() && got.is_nan(),
                    "{name} row {} ({line}): output {} = {got}, golden {want}",
                    row + 2,
                    engine.output_name(o)
                );
                continue;
            }
            let error = (got - want).abs();
            assert!(
                error <= tolerances[o],
                "{name} row {} ({line}): output {} = {got}, golden {want}, |diff| {error} > {}",
                row + 2,
                engine.output_name(o),
                tolerances[o]
            );
            max_error[o] = max_error[o].max(error);
        }
        rows += 1;
    }
    assert!(rows > 100, "{name}: only {rows} rows");
    let report = (0..no)
        .map(|o| (engine.output_name(o).to_string(), max_error[o], tolerances[o]))
        .collect();
    Some((rows, report))
}

fn run(name: &str) {
    if let Some((rows, report)) = check_engine(name) {
        for (output, error, tolerance) in report {
            eprintln!(
                "{name}: {rows} rows, output {output}: max |error| {error:.3e} (tolerance {tolerance:.1e})"
            );
        }
    }
}

#[test]
fn golden_nav_bench() {
    run("nav_bench");
}

#[test]
fn golden_layered_nav() {
    run("layered_nav");
}

#[test]
fn golden_shapes_product() {
    run("shapes_product");
}

#[test]
fn golden_tsk() {
    run("tsk");
}

#[test]
fn reference_engines_round_trip_through_fll() {
    let Some(dir) = crate::test_support::shared_dir() else {
        return;
    };
    for name in ["nav_bench", "layered_nav", "shapes_product", "tsk"] {
        let dir = dir.join("fuzzy-reference");
        let fll = std::fs::read_to_string(dir.join(format!("{name}.fll"))).expect("read FLL");
        let mut original = Engine::from_fll(&fll).expect("reads");
        let written = original.to_fll();
        let mut again = Engine::from_fll(&written).unwrap_or_else(|e| panic!("{name}: {e}\n{written}"));
        assert_eq!(again.to_fll(), written, "{name}: writing is not stable");
        let csv = std::fs::read_to_string(dir.join(format!("{name}.golden.csv"))).expect("read CSV");
        for line in csv.lines().skip(1) {
            let values: Vec<f64> = line.split(',').map(parse_value).collect();
            for engine in [&mut original, &mut again] {
                for (i, v) in values.iter().take(engine.input_count()).enumerate() {
                    engine.set_input(i, *v);
                }
                engine.process();
            }
            for o in 0..original.output_count() {
                assert_eq!(
                    original.output(o).to_bits(),
                    again.output(o).to_bits(),
                    "{name}: {line}"
                );
            }
        }
    }
}
