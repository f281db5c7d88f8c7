//! # hump — a road-hump designer
//!
//! Plane (half) vehicle models crossing road humps, after "Evaluation of local humps and a new
//! hump design" (Cairo): a 5-DOF half car with seat and a 7-DOF half truck with cab and seat,
//! Fourier-series and standard humps, string-gauge readings, ride-comfort and safety metrics,
//! and the paper's genetic-algorithm optimizer. The contract for every number is
//! `docs/MODEL.md`.
//!
//! Layout (dependencies point one way):
//! - [`bounds`]: the documented range of every physical input, which every parser checks.
//! - [`calibrate`]: fits vehicle parameters to lift-off speeds, natural frequencies and
//!   measured crossings, with the identifiability at the optimum.
//! - [`model`]: vehicles as bodies, connections and tires → M, C, K; presets with sources.
//! - [`profile`]: hump shapes, gauge readings and fits.
//! - [`sim`]: time integration (exact discretisation and a closed-form path for harmonic humps).
//! - [`metrics`]: peaks, lift-off, clearance, speed sweeps.
//! - [`optim`]: the objective (eq. 6), the paper's GA, differential evolution, saved runs and
//!   their time-boxed driver, reports.
//! - [`chart`]: plotters drawings of profiles, sweeps, time histories and the side view,
//!   generic over the drawing backend.
//! - [`design`]: the designer's state (profile, the two lanes' vehicles, view and optimizer
//!   settings), its link codec and the optimize panel's form, pure and native.
//! - [`verdict`]: rules, comfort-limited speeds, emergency delay, construction tolerance and
//!   the setting-out sheet.
//! - `web` (wasm32 only): the browser page.

pub mod bounds;
pub mod calibrate;
pub mod chart;
pub mod design;
pub mod error;
pub mod fuzzing;
pub mod metrics;
pub mod model;
pub mod optim;
pub mod profile;
pub mod sim;
pub mod verdict;

#[cfg(target_arch = "wasm32")]
pub mod web;

pub use error::{Error, Result};

/// Standard gravity, m/s² (the unit "g" in the user interface).
pub const G: f64 = 9.80665;

/// km/h → m/s.
pub fn kmh_to_ms(v_kmh: f64) -> f64 {
    v_kmh / 3.6
}

/// m/s → km/h.
pub fn ms_to_kmh(v_ms: f64) -> f64 {
    v_ms * 3.6
}
