//! Hump profiles: the height h(x) ≥ 0 of the road over 0 ≤ x ≤ L (x from the hump's leading
//! edge, metres), zero outside. See MODEL.md section 1 and REFERENCE_DATA.md section 3.
//!
//! [`Profile`] is one serde enum (tagged by `kind`) so a design round-trips through JSON, the URL
//! and the CLI. `gauge` parses pasted string-gauge readings; `fit` turns measured points into a
//! polynomial or a Fourier sine series.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

pub mod fit;
pub mod gauge;
mod presets;

pub use presets::{preset, presets, Preset};

/// Shape of the ramps of a flat-top hump (speed table).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ramp {
    /// Straight ramps (constant slope H / L_r).
    Linear,
    /// Each ramp is one half of a circular ("Watts") arc of length 2 L_r and height H.
    Arc,
    /// Each ramp is a parabola with zero slope at the top: h = H (1 − (1 − x/L_r)²).
    Parabolic,
}

/// A hump profile. All lengths in metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Profile {
    /// h(x) = Σ_{n=1..N} a_n sin(nπx/L) (paper eq. 8).
    Fourier {
        /// a_1..a_N in metres (N ≥ 1).
        coefficients_m: Vec<f64>,
        /// L, metres (> 0).
        length_m: f64,
    },
    /// h(x) = H sin²(πx/L): the paper's "standard" hump (zero slope at both ends).
    Sinusoidal {
        /// L, metres.
        length_m: f64,
        /// H, metres.
        height_m: f64,
    },
    /// The circular arc through (0,0), (L/2,H), (L,0); radius R = (L²/4 + H²)/(2H).
    CircularArc {
        /// L, metres.
        length_m: f64,
        /// H, metres.
        height_m: f64,
    },
    /// h(x) = 4H x (L − x)/L².
    Parabolic {
        /// L, metres.
        length_m: f64,
        /// H, metres.
        height_m: f64,
    },
    /// Flat-top hump: ramp up over L_r, plateau L_f at height H, ramp down over L_r.
    /// Total length 2 L_r + L_f.
    FlatTop {
        /// H, metres.
        height_m: f64,
        /// L_r, metres (> 0).
        ramp_length_m: f64,
        /// L_f, metres (≥ 0).
        plateau_length_m: f64,
        /// Ramp shape.
        ramp: Ramp,
    },
    /// h(x) = Σ_k c_k x^k on [0, L] (c_0 first; c_k in m^(1−k)).
    Polynomial {
        /// c_0..c_K.
        coefficients: Vec<f64>,
        /// L, metres.
        length_m: f64,
    },
    /// Measured points kept as they are: h is the natural cubic spline through (x_i, h_i)
    /// with x_0 = 0 and x strictly increasing; L = x_last.
    Sampled {
        /// x_i, metres, x_0 = 0, strictly increasing, at least 2 points.
        x_m: Vec<f64>,
        /// h_i, metres.
        h_m: Vec<f64>,
    },
}

/// Geometric summary every profile reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProfileStats {
    /// Highest point, metres.
    pub height_m: f64,
    /// Length L, metres.
    pub length_m: f64,
    /// Steepest slope max |dh/dx| (dimensionless, 0.1 = 1:10).
    pub max_slope: f64,
    /// Depth of the deepest point below the road (≥ 0; 0 when h ≥ 0 everywhere), metres.
    pub max_dip_m: f64,
    /// x of that deepest point (None when there is no dip), metres.
    pub dip_at_m: Option<f64>,
    /// Cross-section area ∫ h dx, m².
    pub area_m2: f64,
}

/// A profile written as constant + harmonics on [0, L]:
/// h(x) = c0 + Σ_j (s_j sin(k_j x) + c_j cos(k_j x)) for 0 ≤ x ≤ L, 0 outside.
/// Used by the closed-form solver.
#[derive(Clone, Debug, PartialEq)]
pub struct Harmonics {
    /// L, metres.
    pub length_m: f64,
    /// Constant term c0, metres.
    pub constant_m: f64,
    /// (k_j rad/m, s_j m, c_j m), k_j > 0.
    pub terms: Vec<(f64, f64, f64)>,
}
