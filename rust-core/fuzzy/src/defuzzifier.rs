//! Defuzzifiers: from an output's fuzzy set (or its activated Takagi-Sugeno terms) to a number.
//!
//! Integral defuzzifiers work on the aggregated set sampled at the midpoints of `resolution`
//! equal divisions of the output range, `x_i = min + (i + 0.5) * dx`, as fuzzylite and
//! pyfuzzylite do; ties and empty sets follow pyfuzzylite 8 (NaN when the set is empty).

use crate::Result;

/// Resolution used when the FLL names an integral defuzzifier without one (pyfuzzylite 8's).
pub const DEFAULT_RESOLUTION: usize = 1000;
/// Upper bound on a declared resolution, so a typo cannot ask for gigabytes of samples.
pub const MAX_RESOLUTION: usize = 1_000_000;

/// How a weighted defuzzifier reads its terms. Only Takagi-Sugeno (`z = term(w)`) is
/// supported; `Automatic` is accepted when every term of the output is Constant or Linear.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WeightedType {
    Automatic,
    TakagiSugeno,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Defuzzifier {
    Centroid(usize),
    Bisector(usize),
    MeanOfMaximum(usize),
    SmallestOfMaximum(usize),
    LargestOfMaximum(usize),
    WeightedAverage(WeightedType),
    WeightedSum(WeightedType),
}

impl Defuzzifier {
    /// Reads `Centroid 1000`, `WeightedAverage TakagiSugeno`, ...; `none` gives `None`.
    #[inline]
    pub fn parse_optional(text: &str) -> Result<Option<Defuzzifier>> {
        let mut words = text.split_whitespace();
        let Some(name) = words.next() else {
            return Ok(None);
        };
        let parameter = words.next();
        if let Some(extra) = words.next() {
            crate::bail!("defuzzifier '{name}': unexpected '{extra}' after its parameter");
        }
        let resolution = || -> Result<usize> {
            match parameter {
                None => Ok(DEFAULT_RESOLUTION),
                Some(p) => match p.parse::<usize>() {
                    Ok(r) if (1..=MAX_RESOLUTION).contains(&r) => Ok(r),
                    _ => crate::bail!(
                        "defuzzifier {name}: resolution '{p}' is not a whole number in 1..={MAX_RESOLUTION}"
                    ),
                },
            }
        };
        let weighted = || -> Result<WeightedType> {
            match parameter {
                None | Some("Automatic") => Ok(WeightedType::Automatic),
                Some("TakagiSugeno") => Ok(WeightedType::TakagiSugeno),
                Some("Tsukamoto") => crate::bail!("defuzzifier {name}: Tsukamoto is not supported"),
                Some(p) => crate::bail!(
                    "defuzzifier {name}: unknown type '{p}' (expected TakagiSugeno or Automatic)"
                ),
            }
        };
        Ok(Some(match name {
            "none" => return Ok(None),
            "Centroid" => Defuzzifier::Centroid(resolution()?),
            "Bisector" => Defuzzifier::Bisector(resolution()?),
            "MeanOfMaximum" => Defuzzifier::MeanOfMaximum(resolution()?),
            "SmallestOfMaximum" => Defuzzifier::SmallestOfMaximum(resolution()?),
            "LargestOfMaximum" => Defuzzifier::LargestOfMaximum(resolution()?),
            "WeightedAverage" => Defuzzifier::WeightedAverage(weighted()?),
            "WeightedSum" => Defuzzifier::WeightedSum(weighted()?),
            other => crate::bail!(
                "unknown defuzzifier '{other}' (expected Centroid, Bisector, MeanOfMaximum, \
                 SmallestOfMaximum, LargestOfMaximum, WeightedAverage or WeightedSum)"
            ),
        }))
    }

    /// The FLL text of this defuzzifier (`Centroid 1000`).
    #[inline]
    pub fn to_fll(self) -> String {
        let weighted = |t: WeightedType| match t {
            WeightedType::Automatic => "Automatic",
            WeightedType::TakagiSugeno => "TakagiSugeno",
        };
        match self {
            Defuzzifier::Centroid(r) => format!("Centroid {r}"),
            Defuzzifier::Bisector(r) => format!("Bisector {r}"),
            Defuzzifier::MeanOfMaximum(r) => format!("MeanOfMaximum {r}"),
            Defuzzifier::SmallestOfMaximum(r) => format!("SmallestOfMaximum {r}"),
            Defuzzifier::LargestOfMaximum(r) => format!("LargestOfMaximum {r}"),
            Defuzzifier::WeightedAverage(t) => format!("WeightedAverage {}", weighted(t)),
            Defuzzifier::WeightedSum(t) => format!("WeightedSum {}", weighted(t)),
        }
    }

    /// The sampling resolution of an integral defuzzifier, `None` for weighted ones.
    pub fn resolution(self) -> Option<usize> {
        match self {
            Defuzzifier::Centroid(r)
            | Defuzzifier::Bisector(r)
            | Defuzzifier::MeanOfMaximum(r)
            | Defuzzifier::SmallestOfMaximum(r)
            | Defuzzifier::LargestOfMaximum(r) => Some(r),
            Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_) => None,
        }
    }

    /// Defuzzifies a set sampled as `ys` at `xs`. Only samples in `support` can be non-zero
    /// (the caller knows where the activated terms live); zeros add nothing to any sum, so
    /// restricting the loops to it gives the same result bit for bit.
    pub fn integrate(self, xs: &[f64], ys: &[f64], support: std::ops::Range<usize>) -> f64 {
        // Clamp both ends to the samples, and the start to the end: an empty or inverted
        // support (no term activated inside the range) must give an empty slice, not a panic.
        let end = support.end.min(xs.len()).min(ys.len());
        let support = support.start.min(end)..end;
        let (xs, ys) = (&xs[support.clone()], &ys[support]);
        match self {
            Defuzzifier::Centroid(_) => centroid(xs, ys),
            Defuzzifier::Bisector(_) => bisector(xs, ys),
            Defuzzifier::MeanOfMaximum(_) => of_maximum(xs, ys, Extremum::Mean),
            Defuzzifier::SmallestOfMaximum(_) => of_maximum(xs, ys, Extremum::Smallest),
            Defuzzifier::LargestOfMaximum(_) => of_maximum(xs, ys, Extremum::Largest),
            Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_) => f64::NAN,
        }
    }
}

/// `sum(x y) / sum(y)`, summed in four interleaved lanes: four independent chains of additions
/// run about four times faster than one, and the order is fixed, so results are the same on
/// every platform (they differ from a single running sum by rounding only, ~1e-16 relative).
fn centroid(xs: &[f64], ys: &[f64]) -> f64 {
    let (mut area, mut moment) = ([0.0; 4], [0.0; 4]);
    let (x4, y4) = (xs.chunks_exact(4), ys.chunks_exact(4));
    let (x_rest, y_rest) = (x4.remainder(), y4.remainder());
    for (x, y) in x4.zip(y4) {
        for k in 0..4 {
            moment[k] += x[k] * y[k];
            area[k] += y[k];
        }
    }
    for (&x, &y) in x_rest.iter().zip(y_rest) {
        moment[0] += x * y;
        area[0] += y;
    }
    ((moment[0] + moment[1]) + (moment[2] + moment[3])) / ((area[0] + area[1]) + (area[2] + area[3]))
}

/// pyfuzzylite's bisector: the sample(s) where the normalised cumulative area is closest to
/// one half, averaged when several are equally close. NaN samples count as zero area.
fn bisector(xs: &[f64], ys: &[f64]) -> f64 {
    let total: f64 = ys.iter().filter(|y| !y.is_nan()).sum();
    if total.is_nan() || total <= 0.0 {
        return f64::NAN;
    }
    let (mut cumulative, mut best) = (0.0, f64::INFINITY);
    for &y in ys {
        if !y.is_nan() {
            cumulative += y;
        }
        best = best.min((cumulative / total - 0.5).abs());
    }
    let (mut cumulative, mut sum, mut count) = (0.0, 0.0, 0usize);
    for (&x, &y) in xs.iter().zip(ys) {
        if !y.is_nan() {
            cumulative += y;
        }
        if (cumulative / total - 0.5).abs() == best {
            sum += x;
            count += 1;
        }
    }
    sum / count as f64
}

#[derive(Clone, Copy)]
enum Extremum {
    Mean,
    Smallest,
    Largest,
}

/// pyfuzzylite's maxima: every sample whose (positive) membership equals the largest one.
fn of_maximum(xs: &[f64], ys: &[f64], which: Extremum) -> f64 {
    let y_max = ys.iter().copied().fold(f64::NAN, f64::max);
    if y_max.is_nan() || y_max <= 0.0 {
        return f64::NAN;
    }
    let (mut sum, mut count) = (0.0, 0usize);
    let (mut smallest, mut largest) = (f64::NAN, f64::NAN);
    for (&x, &y) in xs.iter().zip(ys) {
        if y == y_max {
            if count == 0 {
                smallest = x;
            }
            largest = x;
            sum += x;
            count += 1;
        }
    }
    match which {
        Extremum::Mean => sum / count as f64,
        Extremum::Smallest => smallest,
        Extremum::Largest => largest,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn integral_defuzzifiers_on_a_plateau() {
        // A plateau at 0.8 over samples 2..=5 and a lower bump before it.
        let xs: Vec<f64> = (0..10).map(|i| i as f64 + 0.5).collect();
        let ys = [0.0, 0.3, 0.8, 0.8, 0.8, 0.8, 0.0, 0.0, 0.0, 0.0];
        let all = 0..10;
        crate::assert_approx!(
            Defuzzifier::SmallestOfMaximum(10).integrate(&xs, &ys, all.clone()),
            2.5,
            0.0
        );
        crate::assert_approx!(
            Defuzzifier::LargestOfMaximum(10).integrate(&xs, &ys, all.clone()),
            5.5,
            0.0
        );
        crate::assert_approx!(
            Defuzzifier::MeanOfMaximum(10).integrate(&xs, &ys, all.clone()),
            4.0,
            1e-12
        );
        let centroid = (1.5 * 0.3 + (2.5 + 3.5 + 4.5 + 5.5) * 0.8) / (0.3 + 3.2);
        crate::assert_approx!(
            Defuzzifier::Centroid(10).integrate(&xs, &ys, all.clone()),
            centroid,
            1e-12
        );
        crate::assert_approx!(Defuzzifier::Centroid(10).integrate(&xs, &ys, 1..6), centroid, 0.0);
        // cumulative / total: 0, .086, .314, .543, ... -> closest to 1/2 at x = 3.5
        crate::assert_approx!(
            Defuzzifier::Bisector(10).integrate(&xs, &ys, all.clone()),
            3.5,
            0.0
        );
        let empty = [0.0; 10];
        for d in [
            Defuzzifier::Centroid(10),
            Defuzzifier::Bisector(10),
            Defuzzifier::MeanOfMaximum(10),
        ] {
            assert!(d.integrate(&xs, &empty, all.clone()).is_nan());
        }
    }

    #[stride_test]
    fn parses_and_writes_fll() {
        for text in [
            "Centroid 500",
            "Bisector 1000",
            "WeightedAverage TakagiSugeno",
            "WeightedSum Automatic",
        ] {
            let d = Defuzzifier::parse_optional(text).unwrap().unwrap();
            assert_eq!(d.to_fll(), text);
        }
        assert_eq!(
            Defuzzifier::parse_optional("Centroid").unwrap(),
            Some(Defuzzifier::Centroid(1000))
        );
        assert_eq!(Defuzzifier::parse_optional("none").unwrap(), None);
        assert!(Defuzzifier::parse_optional("Centroid -5").is_err());
        assert!(Defuzzifier::parse_optional("Centroid 0").is_err());
        assert!(Defuzzifier::parse_optional("Centriod 100").is_err());
    }
}
