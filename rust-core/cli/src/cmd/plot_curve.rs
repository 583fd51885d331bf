//! `stride plot-curve CURVE.csv -o CURVE.svg`
//!
//! Draws a learning curve written by `stride train` as a self-contained SVG: mean reward per
//! decision, heading error and speed error against the episode, one panel each.

use super::args::{read_text, Args, CliError, CliResult};
use super::train::write_text;

const USAGE: &str = "usage: stride plot-curve CURVE.csv -o CURVE.svg";
const WIDTH: f64 = 720.0;
const PANEL_HEIGHT: f64 = 170.0;
const MARGIN_LEFT: f64 = 70.0;
const MARGIN_RIGHT: f64 = 20.0;
const MARGIN_TOP: f64 = 40.0;
const GAP: f64 = 40.0;

/// (column, label, colour) of each panel.
const PANELS: [(&str, &str, &str); 3] = [
    ("mean_reward", "mean reward per decision (eq. 4)", "#1f77b4"),
    ("heading_error_deg", "heading error (deg)", "#d62728"),
    ("speed_error_mps", "speed error (m/s)", "#2ca02c"),
];

pub fn run(args: &[String]) -> CliResult {
    let args = Args::parse(args, &["-o"], &["--help"])?;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    let ([csv_path], Some(out)) = (args.positional.as_slice(), args.value("-o")) else {
        return Err(CliError::Usage(USAGE.into()));
    };
    let csv = read_text(csv_path)?;
    let svg = curve_svg(&csv).map_err(|e| CliError::Failed(format!("{csv_path}: {e}")))?;
    write_text(std::path::Path::new(out), &svg)?;
    crate::out!("learning curve plot -> {out}");
    Ok(())
}

/// Columns of the CSV by name, every value parsed.
fn parse_csv(csv: &str) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let mut lines = csv.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<String> = lines
        .next()
        .ok_or("empty file")?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let mut columns = vec![Vec::new(); header.len()];
    for (row, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != header.len() {
            return Err(format!(
                "row {}: {} values, the header has {}",
                row + 2,
                cells.len(),
                header.len()
            ));
        }
        for (c, cell) in cells.iter().enumerate() {
            let v: f64 = cell
                .trim()
                .parse()
                .map_err(|_| format!("row {}, column {}: '{cell}' is not a number", row + 2, header[c]))?;
            if !v.is_finite() {
                return Err(format!("row {}, column {}: not finite", row + 2, header[c]));
            }
            columns[c].push(v);
        }
    }
    if columns.first().is_none_or(|c| c.is_empty()) {
        return Err("no data rows".into());
    }
    Ok((header, columns))
}

pub fn curve_svg(csv: &str) -> Result<String, String> {
    let (header, columns) = parse_csv(csv)?;
    let column = |name: &str| -> Result<&Vec<f64>, String> {
        header
            .iter()
            .position(|h| h == name)
            .map(|i| &columns[i])
            .ok_or_else(|| format!("no '{name}' column (is this a learning curve from `stride train`?)"))
    };
    let episodes = column("episode")?;
    let height = MARGIN_TOP + PANELS.len() as f64 * (PANEL_HEIGHT + GAP);
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{height}\" \
         viewBox=\"0 0 {WIDTH} {height}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">Learning curve ({} points, {} episodes)</text>\n",
        WIDTH / 2.0,
        episodes.len(),
        episodes.last().copied().unwrap_or(0.0)
    );
    let x_range = range_of(episodes);
    for (p, (name, label, colour)) in PANELS.iter().enumerate() {
        let ys = column(name)?;
        let top = MARGIN_TOP + p as f64 * (PANEL_HEIGHT + GAP);
        let y_range = range_of(ys);
        let plot_w = WIDTH - MARGIN_LEFT - MARGIN_RIGHT;
        let sx = |x: f64| MARGIN_LEFT + (x - x_range.0) / (x_range.1 - x_range.0) * plot_w;
        let sy = |y: f64| top + PANEL_HEIGHT - (y - y_range.0) / (y_range.1 - y_range.0) * PANEL_HEIGHT;
        svg.push_str(&format!(
            "<rect x=\"{MARGIN_LEFT}\" y=\"{top}\" width=\"{plot_w}\" height=\"{PANEL_HEIGHT}\" fill=\"none\" stroke=\"#888\"/>\n\
             <text x=\"{MARGIN_LEFT}\" y=\"{}\">{label}</text>\n",
            top - 6.0
        ));
        for t in ticks(y_range) {
            let y = sy(t);
            svg.push_str(&format!(
                "<line x1=\"{MARGIN_LEFT}\" x2=\"{}\" y1=\"{y:.1}\" y2=\"{y:.1}\" stroke=\"#eee\"/>\n\
                 <text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>\n",
                MARGIN_LEFT + plot_w,
                MARGIN_LEFT - 6.0,
                y + 4.0,
                tick_label(t)
            ));
        }
        for t in ticks(x_range) {
            let x = sx(t);
            svg.push_str(&format!(
                "<text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\n",
                top + PANEL_HEIGHT + 15.0,
                tick_label(t)
            ));
        }
        let points: Vec<String> = episodes
            .iter()
            .zip(ys)
            .map(|(&x, &y)| format!("{:.1},{:.1}", sx(x), sy(y)))
            .collect();
        svg.push_str(&format!(
            "<polyline fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.5\" points=\"{}\"/>\n",
            points.join(" ")
        ));
    }
    svg.push_str(&format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">episode</text>\n</svg>\n",
        WIDTH / 2.0,
        height - 8.0
    ));
    Ok(svg)
}

/// Min and max, widened when flat so the scale never divides by zero.
fn range_of(values: &[f64]) -> (f64, f64) {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if hi - lo > 1e-12 * lo.abs().max(1.0) {
        (lo, hi)
    } else {
        (lo - 0.5, hi + 0.5)
    }
}

/// About five round tick values inside `range` (steps of 1, 2 or 5 times a power of ten).
// A picture's axis, never a walk: std's `powf` is fine here.
#[allow(clippy::disallowed_methods)]
fn ticks(range: (f64, f64)) -> Vec<f64> {
    let span = range.1 - range.0;
    let raw = span / 5.0;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * power)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * power);
    let mut t = (range.0 / step).ceil() * step;
    let mut out = Vec::new();
    while t <= range.1 + step * 1e-9 && out.len() < 20 {
        out.push(t);
        t += step;
    }
    out
}

fn tick_label(v: f64) -> String {
    if v.abs() >= 1000.0 && v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".into()
        } else {
            s.into()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plots_a_curve_and_refuses_bad_csv() {
        let csv = "episode,mean_reward,heading_error_deg,speed_error_mps\n10,0.5,30,1.2\n20,0.8,20,0.9\n30,0.9,18,0.8\n";
        let svg = curve_svg(csv).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<polyline").count(), 3);
        assert!(curve_svg("episode,mean_reward\n1,x\n")
            .unwrap_err()
            .contains("not a number"));
        assert!(curve_svg("a,b\n1,2\n")
            .unwrap_err()
            .contains("no 'episode' column"));
        assert!(curve_svg("").unwrap_err().contains("empty"));
        assert!(curve_svg("episode,mean_reward\n1\n")
            .unwrap_err()
            .contains("row 2"));
    }

    #[test]
    fn ticks_are_round_and_inside() {
        assert_eq!(ticks((0.0, 10.0)), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = ticks((0.13, 0.91));
        assert!(t.iter().all(|v| (0.13..=0.91).contains(v)) && t.len() >= 3);
    }
}
