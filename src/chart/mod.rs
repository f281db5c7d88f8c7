//! Charts of the designer, drawn with plotters against any [`DrawingBackend`] (no web types):
//! the page draws them on canvases, the native tests into SVG strings.
//!
//! - [`XyChart`] + [`draw_xy`]: every line chart (profile, speed sweep, time histories). The
//!   builders [`profile_chart`], [`sweep_chart`] and [`history_chart`] fill one in from core
//!   types; [`draw_xy`] returns the [`PlotFrame`] so that the caller can map pointer positions
//!   back to data (dragging the profile).
//! - [`SideView`] + [`draw_side_view`]: one frame of the crossing animation, a pure function of
//!   the vehicle's geometry, its displacements q at that instant and the road.
//! - [`coeffs`]: the bar chart of the Fourier coefficients (dragged in the page);
//!   [`convergence`]: an optimizer run's best and mean objective per generation;
//!   [`draw_calibration`]: a calibration's measured and fitted time histories.
//!
//! Text uses the backend's fonts: the browser's on a canvas; plotters' built-in size estimate
//! and SVG `<text>` natively (no font files: the `ttf` feature is off).
//!
//! Files: `xy.rs` (the line chart and its drawing), `legend.rs` (legends that hide no data),
//! `profile.rs`, `sweep.rs` and `history.rs` (the builders), `side.rs` (the side view),
//! `polyline.rs` (the exact reduction of a pixel polyline, which the page's canvas backend strokes),
//! `coeffs.rs`, `convergence.rs`; this file holds the colours, the error and what they share.

use std::fmt;

use plotters::prelude::*;

use crate::metrics::SpeedSweep;
use crate::model::Vehicle;
use crate::profile::Profile;
use crate::sim::{probe, Crossing};
use crate::G;

mod calibration;
pub mod coeffs;
pub mod convergence;
mod history;
mod legend;
pub mod polyline;
mod profile;
mod side;
mod sweep;
#[cfg(test)]
mod tests;
mod xy;

pub use calibration::*;
pub use history::*;
#[allow(unused_imports)]
use legend::*;
pub use profile::*;
pub use side::*;
#[allow(unused_imports)]
use side::*;
pub use sweep::*;
pub use xy::*;

/// Colour of the car in every chart.
pub const CAR: RGBColor = RGBColor(0x1f, 0x5f, 0xbf);
/// Colour of the truck in every chart.
pub const TRUCK: RGBColor = RGBColor(0xd9, 0x6a, 0x00);
/// Colour of the design under edit.
pub const DESIGN: RGBColor = RGBColor(0x20, 0x20, 0x20);
/// Colour of references (the standard hump, pinned designs, the desired step).
pub const REFERENCE: RGBColor = RGBColor(0x88, 0x88, 0x88);
/// Colour of warnings (dips, contact, lift-off).
pub const ALARM: RGBColor = RGBColor(0xcc, 0x10, 0x10);
/// Colour of measured points and fits.
pub const MEASURED: RGBColor = RGBColor(0x2a, 0x8a, 0x3a);

/// Font family of all chart text.
const FONT: &str = "sans-serif";

/// A drawing failed in the backend.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartError(pub String);

impl fmt::Display for ChartError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "chart: {}", self.0)
    }
}

impl std::error::Error for ChartError {}

/// `c` mixed with white (`f` = 0: unchanged, 1: white).
pub fn lighten(c: RGBColor, f: f64) -> RGBColor {
    let m = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * f).round() as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

fn err<E: fmt::Debug>(e: E) -> ChartError {
    ChartError(format!("{e:?}"))
}

/// Font size that stays readable on small canvases.
fn font_px(width: u32) -> u32 {
    if width < 500 {
        12
    } else {
        15
    }
}

/// A number with as many decimals as it has (up to 6), without float noise: a tick label
/// reads "20" rather than "20.0", a step of 0.25 keeps both digits, 0.1 + 0.2 is "0.3".
pub fn plain_number(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}
