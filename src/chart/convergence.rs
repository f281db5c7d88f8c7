//! The convergence chart of an optimizer run: the best and the mean objective of every
//! generation on a log scale, drawn against any [`DrawingBackend`] (the page's canvas, SVG in
//! the native tests).
//!
//! Generations whose best member is still infeasible (some constraint violated) are drawn as
//! red points: their objective is real but not yet admissible. The mean is over the feasible
//! members only ([`GenerationReport::mean_feasible_objective`]), so it starts where the first
//! feasible member appears. Values ≤ 0 cannot be shown on a log scale and are left out.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{lighten, ChartError, ALARM, DESIGN, FONT};
use crate::optim::GenerationReport;

/// Colour of the best-objective line.
pub const BEST: RGBColor = DESIGN;
/// Colour of the mean-objective line.
pub const MEAN: RGBColor = RGBColor(0x2a, 0x8a, 0x3a);

/// What the convergence chart shows.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Convergence<'a> {
    /// The run's history, one report per generation (generation 0 first).
    pub history: &'a [GenerationReport],
    /// The generation limit of the run: the x axis spans 0..=this (at least the last
    /// generation drawn), so the chart also shows how far the run has to go.
    pub max_generation: usize,
    /// Unit of the objective for the axis label (e.g. "m/s²").
    pub unit: &'a str,
}

/// The points (generation, value) of a series that a log axis can show.
fn positive(points: impl Iterator<Item = (usize, f64)>) -> Vec<(f64, f64)> {
    points
        .filter(|(_, v)| v.is_finite() && *v > 0.0)
        .map(|(g, v)| (g as f64, v))
        .collect()
}

/// Best objectives of feasible generations, best of infeasible ones, means.
type SplitSeries = (Vec<(f64, f64)>, Vec<(f64, f64)>, Vec<(f64, f64)>);

/// Splits the history into the series the chart draws.
pub fn series(history: &[GenerationReport]) -> SplitSeries {
    let feasible = positive(
        history
            .iter()
            .filter(|r| r.best_violation <= 0.0)
            .map(|r| (r.generation, r.best_objective)),
    );
    let infeasible = positive(
        history
            .iter()
            .filter(|r| r.best_violation > 0.0 || r.best_violation.is_nan())
            .map(|r| (r.generation, r.best_objective)),
    );
    let mean = positive(
        history
            .iter()
            .map(|r| (r.generation, r.mean_feasible_objective)),
    );
    (feasible, infeasible, mean)
}

/// The y range of a log axis that holds every value, widened to whole decades where the data
/// span less than one.
pub fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (0.1, 10.0);
    }
    let (mut lo, mut hi) = (lo.log10().floor(), hi.log10().ceil());
    if hi - lo < 1.0 {
        hi = lo + 1.0;
    }
    if hi - lo > 12.0 {
        lo = hi - 12.0;
    }
    (10f64.powf(lo), 10f64.powf(hi))
}

/// A tick label of the log axis: plain numbers from 0.01 to 10⁵, else `1e-3` style.
pub fn fmt_log_label(v: f64) -> String {
    if (0.01..1e5).contains(&v) {
        let t = format!("{v:.2}");
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.0e}")
    }
}

/// Draws the convergence chart filling `area`.
pub fn draw_convergence<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Convergence<'_>,
) -> Result<(), ChartError> {
    let err = |e: &dyn std::fmt::Debug| ChartError(format!("{e:?}"));
    area.fill(&WHITE).map_err(|e| err(&e))?;
    let (w, _) = area.dim_in_pixel();
    let font = if w < 500 { 12 } else { 14 };
    let (feasible, infeasible, mean) = series(chart.history);
    let last = chart.history.last().map_or(0, |r| r.generation);
    let x_max = chart.max_generation.max(last).max(1) as f64;
    let (y_lo, y_hi) = log_range(
        feasible
            .iter()
            .chain(&infeasible)
            .chain(&mean)
            .map(|&(_, v)| v),
    );
    let unit = if chart.unit.is_empty() {
        String::new()
    } else {
        format!(" ({})", chart.unit)
    };
    let mut c = ChartBuilder::on(area)
        .caption("Convergence", (FONT, font + 2))
        .margin(8)
        .margin_right(font * 2)
        .x_label_area_size(font * 3)
        .y_label_area_size(font * 5)
        .build_cartesian_2d(0.0..x_max, (y_lo..y_hi).log_scale())
        .map_err(|e| err(&e))?;
    c.configure_mesh()
        .x_desc("generation")
        .y_desc(format!("objective f{unit}"))
        .label_style((FONT, font))
        .axis_desc_style((FONT, font))
        .light_line_style(lighten(BEST, 0.92))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| fmt_log_label(*v))
        .draw()
        .map_err(|e| err(&e))?;
    if !mean.is_empty() {
        c.draw_series(LineSeries::new(mean.iter().copied(), MEAN.stroke_width(1)))
            .map_err(|e| err(&e))?
            .label("mean (feasible members)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], MEAN.stroke_width(1)));
    }
    if !feasible.is_empty() {
        c.draw_series(LineSeries::new(
            feasible.iter().copied(),
            BEST.stroke_width(2),
        ))
        .map_err(|e| err(&e))?
        .label("best")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BEST.stroke_width(2)));
    }
    if !infeasible.is_empty() {
        c.draw_series(
            infeasible
                .iter()
                .map(|&p| Circle::new(p, 2, ALARM.filled())),
        )
        .map_err(|e| err(&e))?
        .label("best, still infeasible")
        .legend(|(x, y)| Circle::new((x + 9, y), 3, ALARM.filled()));
    }
    if feasible.is_empty() && infeasible.is_empty() {
        let (w, h) = area.dim_in_pixel();
        area.draw(&Text::new(
            "no generation yet",
            (w as i32 / 2 - 50, h as i32 / 2),
            (FONT, font),
        ))
        .map_err(|e| err(&e))?;
    } else {
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FONT, font))
            .background_style(WHITE.mix(0.85))
            .border_style(lighten(BEST, 0.7))
            .draw()
            .map_err(|e| err(&e))?;
    }
    area.present().map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::backend::SVGBackend;

    fn report(generation: usize, best: f64, violation: f64, mean: f64) -> GenerationReport {
        GenerationReport {
            generation,
            evaluations: 30 + 27 * generation,
            best_objective: best,
            best_violation: violation,
            mean_feasible_objective: mean,
            feasible: usize::from(violation <= 0.0),
        }
    }

    fn svg(chart: &Convergence<'_>) -> String {
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, (640, 320)).into_drawing_area();
            draw_convergence(&root, chart).unwrap();
        }
        out
    }

    fn texts(svg: &str) -> Vec<String> {
        svg.split('>')
            .filter_map(|part| part.split('<').next())
            .map(|t| t.trim().to_string())
            .filter(|t| !t.is_empty())
            .collect()
    }

    #[test]
    fn draws_best_mean_and_infeasible_points_with_legend() {
        let h = vec![
            report(0, 400.0, 12.0, f64::NAN),
            report(1, 300.0, 3.0, f64::NAN),
            report(2, 40.0, 0.0, 90.0),
            report(3, 20.0, 0.0, 50.0),
            report(4, 12.7, 0.0, 30.0),
        ];
        let out = svg(&Convergence {
            history: &h,
            max_generation: 100,
            unit: "m/s²",
        });
        let t = texts(&out);
        for want in [
            "Convergence",
            "generation",
            "objective f (m/s²)",
            "best",
            "mean (feasible members)",
            "best, still infeasible",
        ] {
            assert!(t.iter().any(|s| s == want), "missing {want:?} in {t:?}");
        }
        // Two infeasible generations as circles (plus one in the legend).
        assert_eq!(out.matches("<circle").count(), 3);
        // The x axis runs to the generation limit.
        assert!(t.iter().any(|s| s == "100"), "{t:?}");
        // The mean line in its colour.
        assert!(out.to_lowercase().contains("#2a8a3a"));
    }

    #[test]
    fn empty_history_draws_axes_and_a_note() {
        let out = svg(&Convergence {
            history: &[],
            max_generation: 10,
            unit: "",
        });
        assert!(texts(&out).iter().any(|s| s == "no generation yet"));
        assert!(!out.to_lowercase().contains("#2a8a3a"));
        assert!(!texts(&out).iter().any(|s| s == "best"));
    }

    #[test]
    fn zero_and_nan_values_are_left_out_not_a_panic() {
        let h = vec![
            report(0, 0.0, 0.0, f64::NAN),
            report(1, f64::NAN, 0.0, 0.0),
            report(2, 1e-3, 0.0, 2e-3),
        ];
        let (f, i, m) = series(&h);
        assert_eq!(f, vec![(2.0, 1e-3)]);
        assert!(i.is_empty());
        assert_eq!(m, vec![(2.0, 2e-3)]);
        let _ = svg(&Convergence {
            history: &h,
            max_generation: 2,
            unit: "m/s²",
        });
    }

    #[test]
    fn log_labels_read_as_plain_numbers() {
        assert_eq!(fmt_log_label(10.0), "10");
        assert_eq!(fmt_log_label(1000.0), "1000");
        assert_eq!(fmt_log_label(0.1), "0.1");
        assert_eq!(fmt_log_label(1e-3), "1e-3");
        assert_eq!(fmt_log_label(1e6), "1e6");
    }

    #[test]
    fn log_range_covers_whole_decades() {
        assert_eq!(log_range([12.7, 415.0].into_iter()), (10.0, 1000.0));
        assert_eq!(log_range([5.0, 5.0].into_iter()), (1.0, 10.0));
        assert_eq!(log_range(std::iter::empty()), (0.1, 10.0));
        let (lo, hi) = log_range([1e-30, 1.0].into_iter());
        assert!((hi / lo - 1e12).abs() / 1e12 < 1e-9);
    }
}
