//! The profile chart: the design, references, fits and measured points, the dip mark.

use plotters::prelude::*;

use super::*;

/// Samples a profile over [−margin, L + margin]: x in m, h in cm.
pub fn sample_cm(profile: &Profile, points: usize, margin_m: f64) -> (Vec<f64>, Vec<f64>) {
    let s = profile.sampler();
    let l = s.length();
    let n = points.max(2);
    let (a, b) = (-margin_m, l + margin_m);
    let x: Vec<f64> = (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect();
    let h = x.iter().map(|&x| 100.0 * s.height(x)).collect();
    (x, h)
}

/// What the profile chart shows beside the design.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ProfileOverlays {
    /// Reference profiles (label, profile), drawn dashed grey.
    pub references: Vec<(String, Profile)>,
    /// Measured points h_i (x m, h m).
    pub measured: Option<(Vec<f64>, Vec<f64>)>,
    /// Fitted curves (label, profile, colour).
    pub fits: Vec<(String, Profile, RGBColor)>,
}

/// The profile chart: the design to scale-aware axes (x in m, h in cm), overlays, a dip mark.
pub fn profile_chart(design: &Profile, overlays: &ProfileOverlays) -> XyChart {
    let l = design.length();
    let mut series = Vec::new();
    for (label, p) in &overlays.references {
        let (x, y) = sample_cm(p, 300, 0.0);
        series.push(Series {
            label: label.clone(),
            x,
            y,
            color: REFERENCE,
            stroke: Stroke::Dashed(2),
        });
    }
    for (label, p, color) in &overlays.fits {
        let (x, y) = sample_cm(p, 300, 0.0);
        series.push(Series {
            label: label.clone(),
            x,
            y,
            color: *color,
            stroke: Stroke::Dashed(2),
        });
    }
    let (x, y) = sample_cm(design, 400, 0.05 * l.max(1.0));
    series.push(Series {
        label: format!("design: {}", design.describe()),
        x,
        y,
        color: DESIGN,
        stroke: Stroke::Solid(3),
    });
    if let Some((xm, hm)) = &overlays.measured {
        series.push(Series {
            label: "measured h = y0 − y".into(),
            x: xm.clone(),
            y: hm.iter().map(|h| 100.0 * h).collect(),
            color: MEASURED,
            stroke: Stroke::Points(4),
        });
    }
    let stats = design.stats();
    let mut markers = Vec::new();
    if let Some(at) = stats.dip_at_m {
        markers.push(Marker {
            x: at,
            y: -100.0 * stats.max_dip_m,
            label: format!("dip {:.1} cm below the road", 100.0 * stats.max_dip_m),
            color: ALARM,
        });
    }
    let x_max = overlays
        .references
        .iter()
        .map(|(_, p)| p.length())
        .chain(
            overlays
                .measured
                .iter()
                .filter_map(|(x, _)| x.last().copied()),
        )
        .fold(l, f64::max);
    let y_hi = series
        .iter()
        .flat_map(|s| s.y.iter())
        .copied()
        .filter(|v| v.is_finite())
        .fold(1.0f64, f64::max);
    let y_lo = series
        .iter()
        .flat_map(|s| s.y.iter())
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::min);
    XyChart {
        title: "Hump profile".into(),
        x_label: "distance along the road x (m)".into(),
        y_label: "height h (cm)".into(),
        x_range: Some((-0.05 * x_max.max(1.0), x_max * 1.05)),
        y_range: Some((y_lo - 0.1 * (y_hi - y_lo) - 0.5, y_hi * 1.45 + 0.5)),
        series,
        markers,
        vlines: Vec::new(),
        fine_grid: true,
    }
}
