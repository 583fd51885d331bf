//! FLL (FuzzyLite Language) engines read and written through stride-core, for the binding.
//!
//! The FLL reader and writer (`stride_fuzzy::fll_parser`, `fll_writer`) are `#[inline]`, so
//! they are compiled in the crate that calls them, at its opt-level: in the page's build
//! stride-core is at "z" and the fuzzy engine's crate at 2 (rust-core/Cargo.toml). Every caller
//! outside stride-core goes through these two functions, so the module holds one copy of the
//! reader, compiled for size (a second copy in the binding had cost 20 KB, docs/benchmarks.md).

use crate::fuzzy::Engine;
use crate::Result;

/// [`Engine::from_fll`]: reads an engine written in FLL; errors name the line.
pub fn read_engine(text: &str) -> Result<Engine> {
    Engine::from_fll(text)
}

/// [`Engine::to_fll`]: writes the engine in FLL; [`read_engine`] reads it back to the same engine.
pub fn write_engine(engine: &Engine) -> String {
    engine.to_fll()
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    const FLL: &str = "\
Engine: probe
InputVariable: distance
  range: 0 10
  term: near Triangle 0 0 5
  term: far Triangle 3 10 10
OutputVariable: speed
  range: 0 2
  aggregation: Maximum
  defuzzifier: Centroid 200
  default: nan
  term: slow Triangle 0 0 1
  term: fast Triangle 1 2 2
RuleBlock: rules
  implication: Minimum
  rule: if distance is near then speed is slow
  rule: if distance is far then speed is fast
";

    #[stride_test]
    fn reads_what_it_writes_and_names_the_line_of_an_error() {
        let mut engine = read_engine(FLL).expect("engine");
        let text = write_engine(&engine);
        let mut again = read_engine(&text).expect("written engine");
        assert_eq!(write_engine(&again), text);
        for e in [&mut engine, &mut again] {
            e.set_input(0, 1.0);
            e.process();
        }
        assert!(
            engine.output(0) < 1.0,
            "near gives slow, got {}",
            engine.output(0)
        );
        assert_eq!(engine.output(0).to_bits(), again.output(0).to_bits());
        let e = read_engine("Engine: x\nInputVariable: a\n  range: 1 banana\n").unwrap_err();
        assert!(e.message().contains("line 3"), "{}", e.message());
    }
}
