//! The bar chart of a Fourier hump's coefficients a1..aN (cm), drawn against any
//! [`DrawingBackend`]: one bar per coefficient, a zero line, the value above (or below) each
//! bar and the coefficient's name under the axis. The page draws it beside the sliders and lets
//! the user drag a bar; [`draw_coeff_bars`] returns the [`PlotFrame`] that maps the pointer back
//! to (bar, value): bar n is centred on x = n, the y axis is in cm.
//!
//! When the profile is not a Fourier series the chart draws no bars, only the axis and a
//! caption saying that the coefficients do not apply (`values_cm: None`).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{lighten, ChartError, PlotFrame, DESIGN, FONT};

/// Colour of the bars.
pub const BAR: RGBColor = RGBColor(0x3d, 0x6f, 0x9e);
/// Colour of the bar being dragged (the page's accent).
pub const ACTIVE: RGBColor = RGBColor(0xc8, 0x50, 0x1e);

/// Caption drawn when the coefficients do not apply.
pub const NOT_FOURIER: &str = "not a Fourier series: convert to Fourier to edit coefficients";

/// What the bar chart shows.
#[derive(Clone, Debug, PartialEq)]
pub struct CoeffBars<'a> {
    /// a1..aN in cm; None: the profile is not a Fourier series (no bars, a caption instead).
    pub values_cm: Option<&'a [f64]>,
    /// Number of bar slots (the page's number of terms), at least 1.
    pub terms: usize,
    /// The y axis spans −range_cm..range_cm (see [`axis_range`]); bars past it are cut at
    /// the edge and keep their true value in the label.
    pub range_cm: f64,
    /// 0-based index of the bar being dragged (drawn in [`ACTIVE`]).
    pub active: Option<usize>,
}

/// The half-range of the y axis for `values_cm`: the smallest of 1, 2, 5, 10, 20, 50, … cm
/// that leaves 10 % headroom above the largest |a_n|, at most `max_cm` (the slider bound).
///
/// ```
/// use hump::chart::coeffs::axis_range;
/// assert_eq!(axis_range(&[6.91, 0.31, 0.08, 0.23, -0.02], 20.0), 10.0);
/// assert_eq!(axis_range(&[0.0; 5], 20.0), 1.0);
/// assert_eq!(axis_range(&[-19.5], 20.0), 20.0);
/// ```
pub fn axis_range(values_cm: &[f64], max_cm: f64) -> f64 {
    let top = values_cm
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()))
        * 1.1;
    let mut r = 1.0;
    for step in [2.0, 2.5, 2.0].iter().cycle() {
        if r >= top || r >= max_cm {
            break;
        }
        r *= step;
    }
    r.min(max_cm.max(1.0))
}

/// The label of a value over a bar `bar_px` wide: two decimals on wide bars, one on narrow
/// bars (where a value that rounds to 0 gets no label, so that unused terms stay quiet), none
/// when the bars are too narrow for text. The number boxes always show the exact values.
pub fn value_label(v: f64, bar_px: f64) -> String {
    let text = if bar_px >= 36.0 {
        format!("{v:.2}")
    } else if bar_px >= 24.0 {
        format!("{v:.1}")
    } else {
        return String::new();
    };
    let zero = text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.');
    match (zero, bar_px >= 36.0) {
        (true, true) => text.trim_start_matches('-').to_string(),
        (true, false) => String::new(),
        (false, _) => text,
    }
}

fn err<E: std::fmt::Debug>(e: E) -> ChartError {
    ChartError(format!("{e:?}"))
}

/// Draws the bars filling `area` (the root area of a backend).
pub fn draw_coeff_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    bars: &CoeffBars<'_>,
) -> Result<PlotFrame, ChartError> {
    area.fill(&WHITE).map_err(err)?;
    let (w, _) = area.dim_in_pixel();
    let fs: u32 = if w < 360 { 12 } else { 13 };
    let n = bars.terms.max(1);
    let r = if bars.range_cm.is_finite() && bars.range_cm > 0.0 {
        bars.range_cm
    } else {
        1.0
    };
    let x_range = (0.5, n as f64 + 0.5);
    let mut ctx = ChartBuilder::on(area)
        .caption(
            if w >= 360 && bars.values_cm.is_some() {
                "Fourier coefficients a\u{2099} (cm): drag a bar"
            } else {
                "Fourier coefficients a\u{2099} (cm)"
            },
            (FONT, fs + 1),
        )
        .margin(6)
        .margin_right(10)
        .x_label_area_size(fs + 8)
        .y_label_area_size(fs * 3)
        .build_cartesian_2d(x_range.0..x_range.1, -r..r)
        .map_err(err)?;
    ctx.configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_labels(5)
        .label_style((FONT, fs))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(RGBColor(0xe4, 0xe4, 0xe4))
        .y_label_formatter(&|v| {
            if v.abs() < 1e-9 {
                "0".into()
            } else {
                format!("{v}")
            }
        })
        .draw()
        .map_err(err)?;
    let plot = ctx.plotting_area().clone();
    let (px, py) = plot.get_pixel_range();
    let bar_px = f64::from(px.end - px.start) / n as f64;
    let base = area.get_base_pixel();
    let label_font = (FONT, fs).into_font().color(&DESIGN);
    // The names under the axis, in the root area's pixels.
    for k in 1..=n {
        let (x, _) = plot.map_coordinate(&(k as f64, 0.0));
        area.draw(&Text::new(
            format!("a{k}"),
            (x - base.0, py.end - base.1 + 3),
            label_font.pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(err)?;
    }
    match bars.values_cm {
        Some(values) => {
            for k in 0..n {
                let v = values.get(k).copied().unwrap_or(0.0);
                let x = (k + 1) as f64;
                let shown = v.clamp(-r, r);
                let color = if bars.active == Some(k) { ACTIVE } else { BAR };
                ctx.draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.3, 0.0), (x + 0.3, shown)],
                    lighten(color, 0.25).filled(),
                )))
                .map_err(err)?;
                ctx.draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.3, 0.0), (x + 0.3, shown)],
                    color.stroke_width(1),
                )))
                .map_err(err)?;
                let text = value_label(v, bar_px);
                if !text.is_empty() {
                    // Above a bar that points up, below one that points down; inside the
                    // plot when the bar reaches its edge.
                    let (bx, by) = plot.map_coordinate(&(x, shown));
                    let up = v >= 0.0;
                    let room = if up { by - py.start } else { py.end - by };
                    let (y, vpos) = match (up, room > i32::try_from(fs).unwrap_or(12) + 4) {
                        (true, true) => (by - 2, VPos::Bottom),
                        (true, false) => (by + 2, VPos::Top),
                        (false, true) => (by + 2, VPos::Top),
                        (false, false) => (by - 2, VPos::Bottom),
                    };
                    area.draw(&Text::new(
                        text,
                        (bx - base.0, y - base.1),
                        label_font.pos(Pos::new(HPos::Center, vpos)),
                    ))
                    .map_err(err)?;
                }
            }
        }
        None => {
            let (cx, cy) = plot.map_coordinate(&((x_range.0 + x_range.1) / 2.0, 0.0));
            let (first, second) = NOT_FOURIER.split_once(": ").unwrap_or((NOT_FOURIER, ""));
            let style = (FONT, fs).into_font().color(&DESIGN);
            for (i, line) in [first, second].iter().enumerate() {
                let dy = if i == 0 { -3 } else { 3 };
                let vpos = if i == 0 { VPos::Bottom } else { VPos::Top };
                area.draw(&Text::new(
                    line.to_string(),
                    (cx - base.0, cy - base.1 + dy),
                    style.pos(Pos::new(HPos::Center, vpos)),
                ))
                .map_err(err)?;
            }
        }
    }
    // The zero line on top of the bars' ends.
    ctx.draw_series(LineSeries::new(
        [(x_range.0, 0.0), (x_range.1, 0.0)],
        DESIGN.stroke_width(2),
    ))
    .map_err(err)?;
    area.present().map_err(err)?;
    Ok(PlotFrame {
        px: (px.start, px.end),
        py: (py.start, py.end),
        x: x_range,
        y: (-r, r),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::backend::SVGBackend;

    fn svg(bars: &CoeffBars<'_>, w: u32, h: u32) -> (String, PlotFrame) {
        let mut out = String::new();
        let frame = {
            let area = SVGBackend::with_string(&mut out, (w, h)).into_drawing_area();
            draw_coeff_bars(&area, bars).unwrap()
        };
        (out, frame)
    }

    #[test]
    fn axis_ranges_are_round_and_bounded() {
        assert_eq!(axis_range(&[], 20.0), 1.0);
        assert_eq!(axis_range(&[0.5], 20.0), 1.0);
        assert_eq!(axis_range(&[0.95], 20.0), 2.0);
        assert_eq!(axis_range(&[-3.0], 20.0), 5.0);
        assert_eq!(axis_range(&[6.91], 20.0), 10.0);
        assert_eq!(axis_range(&[12.0], 20.0), 20.0);
        // A fit outside the slider bounds: the axis stops at the bound.
        assert_eq!(axis_range(&[35.0], 20.0), 20.0);
        assert_eq!(axis_range(&[f64::NAN, 1.5], 20.0), 2.0);
    }

    #[test]
    fn bars_names_and_values_are_drawn() {
        let values = [6.91, 0.31, 0.08, 0.23, -0.02];
        let (s, frame) = svg(
            &CoeffBars {
                values_cm: Some(&values),
                terms: 5,
                range_cm: 10.0,
                active: None,
            },
            400,
            200,
        );
        for k in 1..=5 {
            assert!(s.contains(&format!("\na{k}\n")), "a{k} missing");
        }
        assert!(s.contains("\n6.91\n"), "{s}");
        assert!(s.contains("-0.02"), "{s}");
        assert!(!s.contains("Fourier series:"));
        // Bar n sits at x = n: the plot's left edge is x = 0.5, its right edge N + 0.5.
        assert_eq!(frame.x, (0.5, 5.5));
        assert_eq!(frame.y, (-10.0, 10.0));
        let (x, y) = frame.to_data(
            f64::from(frame.px.0 + frame.px.1) / 2.0,
            f64::from(frame.py.0 + frame.py.1) / 2.0,
        );
        assert!((x - 3.0).abs() < 0.05 && y.abs() < 0.2, "({x}, {y})");
    }

    #[test]
    fn narrow_bars_drop_the_value_labels_and_the_active_bar_is_marked() {
        let values = [1.0; 12];
        let (s, _) = svg(
            &CoeffBars {
                values_cm: Some(&values),
                terms: 12,
                range_cm: 2.0,
                active: Some(3),
            },
            300,
            160,
        );
        assert!(s.contains("\na12\n"));
        assert!(!s.contains("\n1.0\n"), "labels on 20 px bars");
        assert!(s.to_lowercase().contains("#c8501e") || s.contains("200,80,30"));
    }

    #[test]
    fn a_non_fourier_profile_gets_the_caption_and_no_bars() {
        let (s, _) = svg(
            &CoeffBars {
                values_cm: None,
                terms: 5,
                range_cm: 1.0,
                active: None,
            },
            400,
            200,
        );
        assert!(s.contains("not a Fourier series"), "{s}");
        assert!(s.contains("convert to Fourier to edit coefficients"), "{s}");
        assert!(!s.contains("\n0.00\n"));
    }

    #[test]
    fn value_labels_fit_the_bar_width() {
        assert_eq!(value_label(6.912, 60.0), "6.91");
        assert_eq!(value_label(-0.02, 60.0), "-0.02");
        assert_eq!(value_label(-0.001, 60.0), "0.00");
        assert_eq!(value_label(0.31, 30.0), "0.3");
        assert_eq!(value_label(-0.04, 30.0), "");
        assert_eq!(value_label(0.0, 30.0), "");
        assert_eq!(value_label(1.0, 20.0), "");
    }
}
