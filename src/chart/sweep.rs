//! The sweep chart: one figure against speed for both vehicles, with references, the desired
//! step, lift-off marks and comfort-limited speeds.

use plotters::prelude::*;

use super::*;

/// Figures a sweep chart can show against speed (in JSON its [`Figure::key`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Figure {
    /// Peak seat acceleration (g).
    #[default]
    #[serde(rename = "seat")]
    SeatAcc,
    /// Peak body (truck: cab) pitch acceleration (rad/s²).
    #[serde(rename = "pitch")]
    PitchAcc,
    /// Suspension working space, the larger of front and rear (cm).
    #[serde(rename = "sws")]
    Sws,
    /// Smallest total tire load, the smaller of front and rear (kN).
    #[serde(rename = "tire")]
    MinTireLoad,
    /// Dynamic ground clearance (cm).
    #[serde(rename = "clearance")]
    Clearance,
    /// ISO 2631-1 maximum transient vibration value of the seat (m/s²). It needs a time
    /// history per speed: a sweep does not hold it, so the caller passes the values
    /// ([`SweepLine::values`]); [`Figure::values`] gives NaN.
    #[serde(rename = "mtvv")]
    Mtvv,
}

impl Figure {
    /// Every figure, in menu order.
    pub const ALL: [Figure; 6] = [
        Figure::SeatAcc,
        Figure::PitchAcc,
        Figure::Sws,
        Figure::MinTireLoad,
        Figure::Clearance,
        Figure::Mtvv,
    ];

    /// Short key (menu values, CSV headers).
    pub fn key(self) -> &'static str {
        match self {
            Figure::SeatAcc => "seat",
            Figure::PitchAcc => "pitch",
            Figure::Sws => "sws",
            Figure::MinTireLoad => "tire",
            Figure::Clearance => "clearance",
            Figure::Mtvv => "mtvv",
        }
    }

    /// What a sweep must compute for this figure: the seat chart and the lift-off speed need
    /// the seat acceleration and the tire loads; only the clearance needs the underbody scan.
    pub fn want(self) -> crate::sim::closed_form::Want {
        use crate::sim::closed_form::Want;
        match self {
            Figure::SeatAcc | Figure::MinTireLoad | Figure::Mtvv => Want::SeatAndLoads,
            Figure::PitchAcc | Figure::Sws => Want::NoGap,
            Figure::Clearance => Want::All,
        }
    }

    /// The figure of a key.
    pub fn from_key(key: &str) -> Option<Figure> {
        Figure::ALL.into_iter().find(|f| f.key() == key)
    }

    /// Axis label with unit.
    pub fn label(self) -> &'static str {
        match self {
            Figure::SeatAcc => "peak seat acceleration (g)",
            Figure::PitchAcc => "peak pitch acceleration (rad/s²)",
            Figure::Sws => "suspension working space (cm)",
            Figure::MinTireLoad => "smallest tire load (kN)",
            Figure::Clearance => "smallest underbody gap (cm)",
            Figure::Mtvv => "ISO 2631 MTVV of the seat (m/s²)",
        }
    }

    /// The figure's value for each speed of a sweep, in the axis unit.
    pub fn values(self, sweep: &SpeedSweep) -> Vec<f64> {
        sweep
            .reports
            .iter()
            .map(|r| match self {
                Figure::SeatAcc => r.peak_seat_acc_ms2 / G,
                Figure::PitchAcc => r.peak_pitch_acc_rads2,
                Figure::Sws => 100.0 * r.sws_m[0].max(r.sws_m[1]),
                Figure::MinTireLoad => r.min_tire_load_n[0].min(r.min_tire_load_n[1]) / 1000.0,
                Figure::Clearance => 100.0 * r.min_gap_m,
                Figure::Mtvv => f64::NAN,
            })
            .collect()
    }
}

/// One vehicle's sweep on the sweep chart.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepLine<'a> {
    /// "car" or "truck" (legend).
    pub name: &'a str,
    /// Colour.
    pub color: RGBColor,
    /// The design's sweep.
    pub sweep: &'a SpeedSweep,
    /// Lift-off speed, km/h.
    pub liftoff_kmh: Option<f64>,
    /// Comfort-limited crossing speed, km/h (the verdict's): a dashed vertical line and a
    /// labelled mark where the curve meets it; None, or outside the sweep's speeds: not shown.
    pub comfort_kmh: Option<f64>,
    /// Reference sweeps (label, sweep), drawn dashed.
    pub references: Vec<(String, &'a SpeedSweep)>,
    /// The figure's values at the sweep's speeds when the sweep does not hold them
    /// ([`Figure::Mtvv`]); None: [`Figure::values`].
    pub values: Option<&'a [f64]>,
}

/// The desired step of the paper's objective: 0 up to the design speed, `above_g` beyond.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Desired {
    /// Design speed, km/h.
    pub design_kmh: f64,
    /// Desired peak seat acceleration above it, g.
    pub above_g: f64,
}

pub(super) fn interp(x: &[f64], y: &[f64], at: f64) -> f64 {
    match x.iter().position(|&v| v >= at) {
        None => y.last().copied().unwrap_or(f64::NAN),
        Some(0) => y.first().copied().unwrap_or(f64::NAN),
        Some(i) => {
            let t = (at - x[i - 1]) / (x[i] - x[i - 1]);
            y[i - 1] + t * (y[i] - y[i - 1])
        }
    }
}

/// The sweep chart: one figure against speed for every vehicle, references, the desired step
/// (seat acceleration only) and labelled lift-off marks.
pub fn sweep_chart(figure: Figure, lines: &[SweepLine<'_>], desired: Option<Desired>) -> XyChart {
    let mut series = Vec::new();
    let mut markers = Vec::new();
    let mut vlines = Vec::new();
    let mut x_range: Option<(f64, f64)> = None;
    for line in lines {
        for (label, sweep) in &line.references {
            series.push(Series {
                label: format!("{}, {}", line.name, label),
                x: sweep.speeds_kmh.clone(),
                y: figure.values(sweep),
                color: lighten(line.color, 0.45),
                stroke: Stroke::Dashed(2),
            });
        }
    }
    for line in lines {
        let x = line.sweep.speeds_kmh.clone();
        let y = line
            .values
            .map_or_else(|| figure.values(line.sweep), <[f64]>::to_vec);
        if let (Some(&a), Some(&b)) = (x.first(), x.last()) {
            x_range = Some(x_range.map_or((a, b), |(lo, hi)| (lo.min(a), hi.max(b))));
        }
        if let Some(v) = line.liftoff_kmh {
            markers.push(Marker {
                x: v,
                y: interp(&x, &y, v),
                label: format!("{} lift-off {:.1} km/h", line.name, v),
                color: line.color,
            });
        }
        let within =
            |v: f64| x.first().is_some_and(|&a| v >= a) && x.last().is_some_and(|&b| v <= b);
        if let Some(v) = line.comfort_kmh.filter(|&v| within(v)) {
            vlines.push((v, line.color, String::new()));
            markers.push(Marker {
                x: v,
                y: interp(&x, &y, v),
                label: format!("{} comfort-limited {:.1} km/h", line.name, v),
                color: line.color,
            });
        }
        series.push(Series {
            label: line.name.to_string(),
            x,
            y,
            color: line.color,
            stroke: Stroke::Solid(3),
        });
    }
    if let (Some(d), Figure::SeatAcc, Some((lo, hi))) = (desired, figure, x_range) {
        let v = d.design_kmh.clamp(lo, hi);
        series.insert(
            0,
            Series {
                label: format!(
                    "desired: 0 up to {:.0} km/h, {:.2} g above",
                    d.design_kmh, d.above_g
                ),
                x: vec![lo, v, v, hi],
                y: vec![0.0, 0.0, d.above_g, d.above_g],
                color: REFERENCE,
                stroke: Stroke::Solid(2),
            },
        );
    }
    let (y_lo, y_hi) = range_of(series.iter().flat_map(|s| s.y.iter())).unwrap_or((0.0, 1.0));
    let y_lo = if matches!(
        figure,
        Figure::SeatAcc | Figure::PitchAcc | Figure::Sws | Figure::Mtvv
    ) {
        0.0
    } else {
        y_lo
    };
    let span = (y_hi - y_lo).max(1e-9);
    XyChart {
        title: format!(
            "{} vs speed",
            figure.label().split(" (").next().unwrap_or("")
        ),
        x_label: "speed (km/h)".into(),
        y_label: figure.label().into(),
        x_range,
        // Headroom for the legend at the top left.
        y_range: Some((y_lo - 0.04 * span, y_hi + 0.45 * span)),
        series,
        markers,
        vlines,
        fine_grid: true,
    }
}
