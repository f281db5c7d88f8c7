//! The calibration overlay (issue 13): per channel of a measured crossing, the measured
//! values, the fitted vehicle's simulated ones and the start vehicle's (dashed), on the
//! record's clock, one panel per channel.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::*;
use crate::calibrate::{CalibrationOverlay, Channel};

/// The y-axis label (with unit) of a record's channel.
pub fn channel_label(c: Channel) -> &'static str {
    match c {
        Channel::Seat => "seat acc. (m/s²)",
        Channel::Body => "body acc. (m/s²)",
        Channel::Pitch => "pitch acc. (rad/s²)",
    }
}

/// A time to the millisecond, "0.000" rather than "-0.000".
pub fn seconds(v: f64) -> String {
    let s = format!("{v:.3}");
    if s == "-0.000" {
        "0.000".into()
    } else {
        s
    }
}

/// The channel in words.
fn channel_name(c: Channel) -> &'static str {
    match c {
        Channel::Seat => "Seat acceleration",
        Channel::Body => "Body acceleration",
        Channel::Pitch => "Pitch acceleration",
    }
}

/// One panel per channel of `overlay`: measured (green), the fitted vehicle (`color`) and
/// the start vehicle (grey, dashed).
pub fn calibration_charts(overlay: &CalibrationOverlay, color: RGBColor) -> Vec<XyChart> {
    let o = overlay;
    // A logger's clock (epoch seconds, say) would make every tick label ten digits long: the
    // axis then counts from the record's first sample, and its label says where that is.
    let t0 = match o.t_s.first() {
        Some(&t) if t.abs() >= 1000.0 => t,
        _ => 0.0,
    };
    let t: Vec<f64> = o.t_s.iter().map(|x| x - t0).collect();
    let x_label = if t0 == 0.0 {
        "time on the record's clock (s)".to_string()
    } else {
        format!("time on the record's clock − {} (s)", seconds(t0))
    };
    o.channels
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            let mut series = Vec::new();
            if let Some(s) = o.start.get(i) {
                series.push(Series {
                    label: format!(
                        "start vehicle (hump at {} s)",
                        seconds(o.start_offset_s - t0)
                    ),
                    x: t.clone(),
                    y: s.clone(),
                    color: REFERENCE,
                    stroke: Stroke::Dashed(1),
                });
            }
            if let Some(m) = o.measured.get(i) {
                series.push(Series {
                    label: "measured".into(),
                    x: t.clone(),
                    y: m.clone(),
                    // Wide and light, so that a close fit drawn over it leaves it visible.
                    color: lighten(MEASURED, 0.25),
                    stroke: Stroke::Solid(5),
                });
            }
            if let Some(f) = o.fitted.get(i) {
                series.push(Series {
                    label: format!("fitted (hump at {} s)", seconds(o.fitted_offset_s - t0)),
                    x: t.clone(),
                    y: f.clone(),
                    color,
                    stroke: Stroke::Solid(2),
                });
            }
            let (lo, hi) = range_of(series.iter().flat_map(|s| s.y.iter())).unwrap_or((-1.0, 1.0));
            let span = (hi - lo).max(1e-9);
            XyChart {
                title: format!("{}: measured and fitted ({})", channel_name(c), c.column()),
                x_label: x_label.clone(),
                y_label: channel_label(c).into(),
                x_range: None,
                // Headroom on top for the legend.
                y_range: Some((lo - 0.08 * span, hi + 0.45 * span)),
                series,
                markers: Vec::new(),
                vlines: vec![(o.fitted_offset_s - t0, color, String::new())],
                fine_grid: true,
            }
        })
        .collect()
}

/// Draws the overlay's panels stacked in `area`.
pub fn draw_calibration<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    overlay: &CalibrationOverlay,
    color: RGBColor,
) -> Result<(), ChartError> {
    area.fill(&WHITE).map_err(err)?;
    let charts = calibration_charts(overlay, color);
    if charts.is_empty() {
        return Ok(());
    }
    let cells = area.split_evenly((charts.len(), 1));
    for (cell, ch) in cells.iter().zip(&charts) {
        draw_xy(cell, ch)?;
    }
    Ok(())
}
