//! Time histories of one crossing (seat acceleration, tire loads, underbody gap).

use plotters::prelude::*;

use super::*;

/// Time histories that can be shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum History {
    /// Seat acceleration, g.
    SeatAcc,
    /// Total tire loads front and rear, kN.
    TireLoads,
    /// Smallest underbody gap, cm.
    Gap,
}

/// A time-history chart of one crossing (one vehicle), with a cursor at `cursor_s`.
pub fn history_chart(
    what: History,
    name: &str,
    color: RGBColor,
    crossing: &Crossing,
    cursor_s: Option<f64>,
) -> XyChart {
    let t = crossing.t.clone();
    let (title, y_label, series) = match what {
        History::SeatAcc => (
            format!("{name}: seat acceleration"),
            "seat acceleration (g)",
            vec![Series {
                label: String::new(),
                x: t.clone(),
                y: crossing
                    .probe(probe::SEAT_ACC)
                    .iter()
                    .map(|a| a / G)
                    .collect(),
                color,
                stroke: Stroke::Solid(2),
            }],
        ),
        History::TireLoads => (
            format!("{name}: total tire loads"),
            "tire load (kN)",
            vec![
                Series {
                    label: "front".into(),
                    x: t.clone(),
                    y: crossing
                        .probe(probe::LOAD_FRONT)
                        .iter()
                        .map(|n| n / 1000.0)
                        .collect(),
                    color,
                    stroke: Stroke::Solid(2),
                },
                Series {
                    label: "rear".into(),
                    x: t.clone(),
                    y: crossing
                        .probe(probe::LOAD_REAR)
                        .iter()
                        .map(|n| n / 1000.0)
                        .collect(),
                    color: lighten(color, 0.5),
                    stroke: Stroke::Dashed(2),
                },
                Series {
                    label: "lift-off (0)".into(),
                    x: vec![
                        t.first().copied().unwrap_or(0.0),
                        t.last().copied().unwrap_or(1.0),
                    ],
                    y: vec![0.0, 0.0],
                    color: ALARM,
                    stroke: Stroke::Solid(1),
                },
            ],
        ),
        History::Gap => (
            format!("{name}: underbody gap"),
            "smallest underbody gap (cm)",
            vec![Series {
                label: String::new(),
                x: t.clone(),
                y: crossing.gap.iter().map(|g| 100.0 * g).collect(),
                color,
                stroke: Stroke::Solid(2),
            }],
        ),
    };
    let (lo, hi) = range_of(series.iter().flat_map(|s| s.y.iter())).unwrap_or((0.0, 1.0));
    let lo = if what == History::Gap {
        lo.min(0.0)
    } else {
        lo
    };
    let span = (hi - lo).max(1e-9);
    XyChart {
        title,
        x_label: "time since the front wheel reached the hump (s)".into(),
        y_label: y_label.into(),
        x_range: None,
        y_range: Some((lo - 0.08 * span, hi + 0.3 * span)),
        series,
        markers: Vec::new(),
        vlines: cursor_s
            .map(|c| vec![(c, ALARM, String::new())])
            .unwrap_or_default(),
        fine_grid: false,
    }
}
