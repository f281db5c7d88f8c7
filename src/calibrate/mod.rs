//! Calibration (issue 13): fits chosen parameters of a vehicle, within bounds, to targets —
//! lift-off speeds on given humps, natural frequencies, and measured crossings (acceleration
//! records whose time origin is unknown).
//!
//! The pieces, argmin style as in [`crate::optim`]:
//! - [`Calibration`] is the [`Problem`]: free parameters in a box, the misfit of a point;
//! - [`CalibrationRun`] advances **one step** per [`CalibrationRun::step`]: a generation of the
//!   project's DE or GA, then one Nelder–Mead iteration of the local polish;
//! - [`Calibration::report`] gives the calibrated vehicle, every target's fitted value against
//!   its measured one, and the identifiability at the optimum (the SVD of the Jacobian).
//!
//! Misfit: the sum of squared weighted residuals, each dimensionless:
//! - lift-off: √w (V_fit − V)/V (no lift-off up to the top of the speed grid counts as the
//!   grid's top);
//! - modes: √w (f_i,fit − f_i)/f_i for the lowest frequencies, as many as given;
//! - a record: √(w / (C·N)) (a_fit − a)/RMS(a) per sample and channel (C channels, N
//!   samples), so its share is w times the mean squared normalised RMS error. The record's
//!   time offset (when the front wheel reached the hump, in the record's clock) is fitted for
//!   every point: a grid over the offsets at which the whole crossing lies inside the record,
//!   refined by golden section.
//!
//! Search variables are the free parameters mapped to [0, 1] over their bounds, logarithmically
//! when both bounds are positive. Evaluations of a generation run on
//! [`Calibration::with_threads`] threads natively; results do not depend on the number.
//! Nothing here reads the clock or entropy: the seed is the caller's.
//!
//! ```
//! use hump::calibrate::{Calibration, CalibrationRun, CalibrationSettings, Target, TargetKind};
//! use hump::model::Vehicle;
//! let start = Vehicle::preset("car")?;
//! let cal = Calibration::new(
//!     start,
//!     &[("k_sf".into(), None)],
//!     vec![Target::new(TargetKind::Modes { hz: vec![1.1] })],
//!     CalibrationSettings { population: 8, generations: 6, polish_iterations: 30, ..Default::default() },
//! )?;
//! let mut run = CalibrationRun::start(&cal, 1)?;
//! while !run.finished() {
//!     run.step(&cal)?; // one generation, or one polish iteration
//! }
//! let report = cal.report(&run.best_x(&cal))?;
//! let f1 = report.vehicle.build()?.modes()?.frequencies_hz[0];
//! assert!((f1 - 1.1).abs() < 1e-3);
//! # Ok::<(), hump::Error>(())
//! ```

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use crate::error::{Error, Result};
use crate::metrics::Evaluator;
use crate::model::{Group, Range, Vehicle};
use crate::optim::de::{De, DeSettings, DeState};
use crate::optim::ga::{Ga, GaSettings, GaState};
use crate::optim::{Evaluation, Problem, Solver};
use crate::profile::Profile;

pub mod job;
pub mod record;

pub use job::{CalibrationJob, CalibrationOverlay, CalibrationProgress, CalibrationStepper};
pub use record::{Channel, Record};

/// What a target is.
#[derive(Clone, Debug, PartialEq)]
pub enum TargetKind {
    /// A lift-off speed on a hump.
    Liftoff {
        /// The hump's name (for reports).
        profile_name: String,
        /// The hump.
        profile: Profile,
        /// The measured lift-off speed, km/h.
        kmh: f64,
    },
    /// The lowest undamped natural frequencies, Hz, ascending.
    Modes {
        /// Frequencies, Hz.
        hz: Vec<f64>,
    },
    /// A measured crossing.
    Measured {
        /// The record's name (its file).
        name: String,
        /// The record.
        record: Record,
        /// The hump's name.
        profile_name: String,
        /// The hump crossed.
        profile: Profile,
        /// The crossing speed, km/h.
        kmh: f64,
    },
}

/// A target with its weight.
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    /// What it is.
    pub kind: TargetKind,
    /// Weight w ≥ 0 (default 1).
    pub weight: f64,
}

impl Target {
    /// A target of weight 1.
    pub fn new(kind: TargetKind) -> Target {
        Target { kind, weight: 1.0 }
    }

    /// `"liftoff"`, `"modes"` or `"measured"`.
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            TargetKind::Liftoff { .. } => "liftoff",
            TargetKind::Modes { .. } => "modes",
            TargetKind::Measured { .. } => "measured",
        }
    }

    /// One line naming the target.
    pub fn label(&self) -> String {
        match &self.kind {
            TargetKind::Liftoff {
                profile_name, kmh, ..
            } => format!("lift-off speed on {profile_name}: {kmh} km/h"),
            TargetKind::Modes { hz } => format!("{} natural frequencies", hz.len()),
            TargetKind::Measured {
                name,
                profile_name,
                kmh,
                ..
            } => format!("record {name} over {profile_name} at {kmh} km/h"),
        }
    }
}

/// Search algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    /// Differential evolution, rand/1/bin ([`crate::optim::de`]).
    De,
    /// The paper's GA ([`crate::optim::ga`]).
    Ga,
}

/// Settings of a calibration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CalibrationSettings {
    /// Search algorithm (default DE).
    pub algorithm: Algorithm,
    /// Population (DE's NP, the GA's NIND; default 20).
    pub population: usize,
    /// Generations of the search (default 40).
    pub generations: usize,
    /// Nelder–Mead iterations of the polish (default 150; 0: none).
    pub polish_iterations: usize,
    /// Speed grid of the lift-off search, km/h (default 5 to 200 by 5).
    pub liftoff_grid_kmh: Vec<f64>,
    /// Bisection tolerance of the lift-off speed during the search, km/h (default 0.05; the
    /// report refines to 0.002).
    pub liftoff_tol_kmh: f64,
}

impl Default for CalibrationSettings {
    fn default() -> Self {
        CalibrationSettings {
            algorithm: Algorithm::De,
            population: 20,
            generations: 40,
            polish_iterations: 150,
            liftoff_grid_kmh: (1..=40).map(|i| 5.0 * i as f64).collect(),
            liftoff_tol_kmh: 0.05,
        }
    }
}

impl CalibrationSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        if self.population < 4 {
            return Err(Error::invalid(
                "population",
                self.population as f64,
                "must be ≥ 4",
            ));
        }
        crate::bounds::POPULATION.check_count("population", self.population)?;
        crate::bounds::GENERATIONS.check_count("generations", self.generations)?;
        crate::bounds::GENERATIONS.check_count("polish_iterations", self.polish_iterations)?;
        if self.liftoff_grid_kmh.is_empty() {
            return Err(Error::invalid("liftoff_grid_kmh", 0.0, "needs a speed"));
        }
        for &s in &self.liftoff_grid_kmh {
            crate::bounds::SPEED_KMH.check("liftoff_grid_kmh", s)?;
        }
        crate::error::positive("liftoff_tol_kmh", self.liftoff_tol_kmh)?;
        Ok(())
    }
}

/// Report tolerance of a lift-off speed, km/h.
pub const REPORT_TOL_KMH: f64 = 0.002;

/// A free parameter: its key, start value and bounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FreeParameter {
    /// Vehicle key (MODEL.md 6).
    pub key: String,
    /// Unit.
    pub unit: String,
    /// Value in the start vehicle.
    pub start: f64,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl FreeParameter {
    fn log_scale(&self) -> bool {
        self.lo > 0.0
    }

    /// Value at u ∈ [0, 1].
    pub fn value(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        if self.log_scale() {
            (self.lo.ln() + u * (self.hi.ln() - self.lo.ln())).exp()
        } else {
            self.lo + u * (self.hi - self.lo)
        }
    }

    /// u ∈ [0, 1] of a value.
    pub fn unit_of(&self, v: f64) -> f64 {
        if self.log_scale() {
            (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }
}

/// A calibration problem: the start vehicle, the free parameters and the targets.
#[derive(Clone, Debug)]
pub struct Calibration {
    start: Vehicle,
    free: Vec<FreeParameter>,
    targets: Vec<Target>,
    settings: CalibrationSettings,
    threads: usize,
}

/// What one point gives: every target's fitted figures and residuals.
#[derive(Clone, Debug, PartialEq)]
struct Fit {
    residuals: Vec<f64>,
    fitted: Vec<Value>,
    offsets: Vec<Option<f64>>,
}

/// The calibrated vehicle and how well it fits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationReport {
    /// The calibrated vehicle (a `--vehicle` file).
    pub vehicle: Vehicle,
    /// Every target: `kind`, `label`, `weight`, `measured`, `fitted` (and for a record its
    /// `offset_s` and `nrmse`).
    pub targets: Vec<Value>,
    /// The misfit at the optimum.
    pub misfit: f64,
    /// The free parameters with start, bounds and fitted value.
    pub parameters: Vec<ParameterFit>,
    /// Identifiability at the optimum.
    pub identifiability: Identifiability,
    /// What should stop an engineer from using the vehicle as it is: a record the fit does
    /// not reproduce (NRMSE above [`POOR_FIT_NRMSE`]), a parameter that ended at a bound.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// A record fitted with a normalised RMS error above this is not reproduced by the model
/// with the free parameters given: a noisy but well-fitted record of a crossing is at a few
/// per cent (an accelerometer's noise and the road's texture), one fitted over the wrong
/// hump or speed at 30–80 %.
pub const POOR_FIT_NRMSE: f64 = 0.2;

/// One free parameter after the fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParameterFit {
    /// Key, unit, start and bounds.
    #[serde(flatten)]
    pub free: FreeParameter,
    /// Fitted value.
    pub fitted: f64,
    /// Whether it ended within 0.1 % (of the search interval) of a bound.
    pub at_bound: bool,
    /// Residual-norm change for a 10 % change of this parameter with every other free
    /// parameter (and record offset) re-fitted, Gauss–Newton estimate (0 when the targets do
    /// not see the parameter apart from others).
    pub sensitivity_10pct: f64,
    /// Whether the targets pin it down: `sensitivity_10pct` ≥ [`PINNED_THRESHOLD`] and no
    /// share in the Jacobian's null space.
    pub pinned: bool,
}

/// A 10 % change of a pinned parameter, the others re-fitted, moves the residual norm by at
/// least this (1 % of a target's relative scale: a lift-off speed or frequency off by 1 %, a
/// record's RMS error by 1 %).
pub const PINNED_THRESHOLD: f64 = 0.01;

/// The Jacobian's singular values and the parameter combinations the targets do not pin.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Identifiability {
    /// Rows (residuals) and columns (free parameters, then one per record offset).
    pub jacobian_shape: (usize, usize),
    /// Singular values of the Jacobian in relative parameters (∂r/∂ln p; offsets in s).
    pub singular_values: Vec<f64>,
    /// Keys the targets do not pin down.
    pub not_pinned: Vec<String>,
    /// One sentence per weakness: which combination of parameters is unseen.
    pub statements: Vec<String>,
}

impl Calibration {
    /// A calibration of `free` parameters of `start` (each key with optional bounds; the
    /// default is a factor of 3 either side of the start value) to `targets`.
    ///
    /// Errors name what is wrong: an unknown parameter or one of another group (travel
    /// limits and tire geometry are not in the linear model the targets see), a parameter
    /// given twice, bounds outside the parameter's physical range or that exclude the start
    /// value, a start value of 0 without bounds, no targets, a bad target.
    pub fn new(
        start: Vehicle,
        free: &[(String, Option<(f64, f64)>)],
        targets: Vec<Target>,
        settings: CalibrationSettings,
    ) -> Result<Calibration> {
        settings.validate()?;
        start.validate()?;
        let params = start.parameters();
        if free.is_empty() {
            return Err(Error::invalid(
                "free",
                0.0,
                "name at least one parameter to fit",
            ));
        }
        let mut out = Vec::with_capacity(free.len());
        for (key, bounds) in free {
            let Some(info) = params.iter().find(|p| p.key == key) else {
                let model: Vec<&str> = params
                    .iter()
                    .filter(|p| p.group == Group::Model)
                    .map(|p| p.key)
                    .collect();
                return Err(Error::Parse {
                    context: "--free".into(),
                    message: format!(
                        "unknown parameter `{key}` for a {}; its parameters are {}",
                        start.kind(),
                        model.join(", ")
                    ),
                });
            };
            if info.group != Group::Model {
                return Err(Error::Parse {
                    context: "--free".into(),
                    message: format!(
                        "`{key}` ({}) is not in the linear model the targets see; only the \
                         model's parameters can be calibrated",
                        info.description
                    ),
                });
            }
            if out.iter().any(|f: &FreeParameter| f.key == *key) {
                return Err(Error::Parse {
                    context: "--free".into(),
                    message: format!("`{key}` is named twice"),
                });
            }
            let v = start.get(key).unwrap_or(f64::NAN);
            let (lo, hi) = match bounds {
                Some(b) => *b,
                None if v > 0.0 => (v / 3.0, v * 3.0),
                None if v < 0.0 => (v * 3.0, v / 3.0),
                None => {
                    return Err(Error::invalid(
                        key.as_str(),
                        v,
                        "the start value is 0, so a factor of 3 gives no range; give --bounds",
                    ))
                }
            };
            let field = format!("bounds of {key}");
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(Error::invalid(
                    field,
                    hi - lo,
                    format!("need finite lower < upper, got {lo}:{hi}"),
                ));
            }
            if v < lo || v > hi {
                return Err(Error::invalid(
                    field,
                    v,
                    format!("the bounds {lo}:{hi} exclude the start value {v} of the vehicle"),
                ));
            }
            let phys = crate::bounds::vehicle_parameter(key, info.unit, info.range == Range::Any);
            let sign_ok = match info.range {
                Range::Positive => lo > 0.0,
                Range::NonNegative => lo >= 0.0,
                Range::Any => true,
            };
            if !sign_ok || !phys.contains(lo) || !phys.contains(hi) {
                return Err(Error::invalid(
                    field,
                    if phys.contains(lo) { hi } else { lo },
                    format!(
                        "{key} {}{}",
                        phys.describe(),
                        match info.range {
                            Range::Positive => " and > 0",
                            Range::NonNegative => " and ≥ 0",
                            Range::Any => "",
                        }
                    ),
                ));
            }
            out.push(FreeParameter {
                key: key.clone(),
                unit: info.unit.to_string(),
                start: v,
                lo,
                hi,
            });
        }
        if targets.is_empty() {
            return Err(Error::invalid(
                "targets",
                0.0,
                "give at least one target (a lift-off speed, natural frequencies or a record)",
            ));
        }
        let dofs = start.build()?.asm.dofs();
        let wheelbase = start.roles().b1 + start.roles().b2;
        for t in &targets {
            crate::bounds::WEIGHT.check("weight", t.weight)?;
            match &t.kind {
                TargetKind::Liftoff {
                    profile,
                    kmh,
                    profile_name,
                } => {
                    profile.validate()?;
                    crate::bounds::SPEED_KMH
                        .check(&format!("lift-off speed on {profile_name}"), *kmh)?;
                }
                TargetKind::Modes { hz } => {
                    if hz.is_empty() || hz.len() > dofs {
                        return Err(Error::invalid(
                            "modes",
                            hz.len() as f64,
                            format!("give 1 to {dofs} frequencies for a {}", start.kind()),
                        ));
                    }
                    for (i, &f) in hz.iter().enumerate() {
                        crate::error::positive(&format!("modes[{}]", i + 1), f)?;
                        if i > 0 && f < hz[i - 1] {
                            return Err(Error::invalid(
                                format!("modes[{}]", i + 1),
                                f,
                                "frequencies must be in ascending order",
                            ));
                        }
                    }
                }
                TargetKind::Measured {
                    name,
                    record,
                    profile,
                    kmh,
                    ..
                } => {
                    record.validate(name)?;
                    profile.validate()?;
                    crate::bounds::SPEED_KMH.check(&format!("speed of {name}"), *kmh)?;
                    let needed = (profile.length() + wheelbase) / crate::kmh_to_ms(*kmh);
                    if record.duration_s() < needed {
                        return Err(Error::Parse {
                            context: name.clone(),
                            message: format!(
                                "the record spans {:.3} s, too short to cover the crossing: \
                                 at {kmh} km/h the {:.2} m hump and the {:.2} m wheelbase take \
                                 {needed:.3} s",
                                record.duration_s(),
                                profile.length(),
                                wheelbase
                            ),
                        });
                    }
                    let work = record_search_work(
                        record,
                        needed,
                        crate::sim::SimOptions::default().settle_s,
                    );
                    if work > crate::bounds::MAX_RECORD_SEARCH {
                        return Err(Error::Parse {
                            context: name.clone(),
                            message: format!(
                                "the record spans {:.1} s with {} samples; searching it for the \
                                 {needed:.2} s crossing would take about {} sample visits per \
                                 candidate vehicle (at most {}): cut it to a few seconds before \
                                 and after the crossing",
                                record.duration_s(),
                                record.t_s.len(),
                                crate::error::Shown(work.round()),
                                crate::error::Shown(crate::bounds::MAX_RECORD_SEARCH)
                            ),
                        });
                    }
                }
            }
        }
        Ok(Calibration {
            start,
            free: out,
            targets,
            settings,
            threads: 1,
        })
    }

    /// Lets a generation's points be evaluated on `threads` threads (natively; the results
    /// are the same for any number).
    pub fn with_threads(mut self, threads: usize) -> Calibration {
        self.threads = threads.max(1);
        self
    }

    /// The free parameters.
    pub fn free(&self) -> &[FreeParameter] {
        &self.free
    }

    /// The targets.
    pub fn targets(&self) -> &[Target] {
        &self.targets
    }

    /// The settings.
    pub fn settings(&self) -> &CalibrationSettings {
        &self.settings
    }

    /// The start vehicle.
    pub fn start(&self) -> &Vehicle {
        &self.start
    }

    /// The start point in search variables.
    pub fn start_x(&self) -> Vec<f64> {
        self.free.iter().map(|f| f.unit_of(f.start)).collect()
    }

    /// The vehicle at search point `x` (each in [0, 1]).
    pub fn vehicle(&self, x: &[f64]) -> Result<Vehicle> {
        let mut v = self.start.clone();
        for (f, &u) in self.free.iter().zip(x) {
            v = v.with(&f.key, f.value(u))?;
        }
        Ok(v)
    }

    /// Misfit at search point `x`.
    pub fn misfit(&self, x: &[f64]) -> Result<f64> {
        let fit = self.fit(x, None, self.settings.liftoff_tol_kmh)?;
        Ok(fit.residuals.iter().map(|r| r * r).sum())
    }

    fn fit(&self, x: &[f64], offsets: Option<&[f64]>, tol: f64) -> Result<Fit> {
        let vehicle = self.vehicle(x)?;
        let eval = Evaluator::new(&vehicle)?;
        let mut fit = Fit {
            residuals: Vec::new(),
            fitted: Vec::new(),
            offsets: Vec::new(),
        };
        let mut record_index = 0;
        for t in &self.targets {
            let sw = t.weight.sqrt();
            match &t.kind {
                TargetKind::Liftoff { profile, kmh, .. } => {
                    let v = eval.liftoff_speed(profile, &self.settings.liftoff_grid_kmh, tol)?;
                    let top = self
                        .settings
                        .liftoff_grid_kmh
                        .iter()
                        .copied()
                        .fold(f64::MIN, f64::max);
                    fit.residuals.push(sw * (v.unwrap_or(top) - kmh) / kmh);
                    fit.fitted.push(json!(v));
                    fit.offsets.push(None);
                }
                TargetKind::Modes { hz } => {
                    let f = eval.model().modes()?.frequencies_hz;
                    for (fi, mi) in f.iter().zip(hz) {
                        fit.residuals.push(sw * (fi - mi) / mi);
                    }
                    fit.fitted.push(json!(f[..hz.len()].to_vec()));
                    fit.offsets.push(None);
                }
                TargetKind::Measured {
                    record,
                    profile,
                    kmh,
                    ..
                } => {
                    let crossing = eval.crossing(profile, *kmh)?;
                    let wheelbase = eval.model().wheelbase();
                    let span = (profile.length() + wheelbase) / crate::kmh_to_ms(*kmh);
                    let given = offsets.map(|o| o[record_index]);
                    let (offset, res) = align(record, &crossing, span, given);
                    let nrmse = res.iter().map(|r| r * r).sum::<f64>().sqrt();
                    let peaks: serde_json::Map<String, Value> = record
                        .channels
                        .iter()
                        .map(|(c, _)| {
                            let p = crossing.probe(c.probe());
                            (
                                format!("peak_{}", c.column()),
                                json!(p.iter().fold(0.0f64, |m, v| m.max(v.abs()))),
                            )
                        })
                        .collect();
                    let mut obj = peaks;
                    obj.insert("offset_s".into(), json!(offset));
                    obj.insert("nrmse".into(), json!(nrmse));
                    fit.fitted.push(Value::Object(obj));
                    fit.residuals.extend(res.iter().map(|r| sw * r));
                    fit.offsets.push(Some(offset));
                    record_index += 1;
                }
            }
        }
        Ok(fit)
    }

    /// The calibrated vehicle at search point `x` with every target's fitted value, the
    /// misfit and the identifiability (lift-off speeds refined to [`REPORT_TOL_KMH`]).
    pub fn report(&self, x: &[f64]) -> Result<CalibrationReport> {
        let fit = self.fit(x, None, REPORT_TOL_KMH)?;
        let misfit = fit.residuals.iter().map(|r| r * r).sum();
        let vehicle = self.vehicle(x)?;
        let targets = self
            .targets
            .iter()
            .zip(&fit.fitted)
            .map(|(t, fitted)| {
                let measured = match &t.kind {
                    TargetKind::Liftoff { kmh, .. } => json!(kmh),
                    TargetKind::Modes { hz } => json!(hz),
                    TargetKind::Measured { record, .. } => {
                        let mut m = serde_json::Map::new();
                        for (c, v) in &record.channels {
                            let p = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                            m.insert(format!("peak_{}", c.column()), json!(p));
                        }
                        Value::Object(m)
                    }
                };
                json!({
                    "kind": t.kind_name(),
                    "label": t.label(),
                    "weight": t.weight,
                    "measured": measured,
                    "fitted": fitted,
                })
            })
            .collect();
        let offsets: Vec<f64> = fit.offsets.iter().flatten().copied().collect();
        let (sens, ident) = self.identifiability(x, &offsets, &fit.residuals)?;
        let parameters: Vec<ParameterFit> = self
            .free
            .iter()
            .zip(x)
            .zip(sens)
            .map(|((f, &u), (s, null_share))| ParameterFit {
                free: f.clone(),
                fitted: f.value(u),
                at_bound: !(0.001..=0.999).contains(&u),
                sensitivity_10pct: s,
                pinned: s >= PINNED_THRESHOLD && null_share < 0.01,
            })
            .collect();
        let mut warnings = Vec::new();
        for (t, fitted) in self.targets.iter().zip(&fit.fitted) {
            let nrmse = fitted.get("nrmse").and_then(Value::as_f64);
            if let (
                TargetKind::Measured {
                    name,
                    kmh,
                    profile_name,
                    ..
                },
                Some(e),
            ) = (&t.kind, nrmse)
            {
                if e > POOR_FIT_NRMSE {
                    warnings.push(format!(
                        "The fit does not reproduce {name}: its RMS error is {:.0} % of the \
                         record's RMS (above {:.0} %). Check that the record crossed {profile_name} \
                         at {kmh} km/h and that its channels are what their columns say, or free \
                         other parameters, before using this vehicle.",
                        100.0 * e,
                        100.0 * POOR_FIT_NRMSE
                    ));
                }
            }
        }
        for p in parameters.iter().filter(|p| p.at_bound) {
            let which = if (p.fitted - p.free.lo).abs() <= (p.fitted - p.free.hi).abs() {
                ("lower", p.free.lo)
            } else {
                ("upper", p.free.hi)
            };
            warnings.push(format!(
                "{} ended at its {} bound ({} {}): the best fit may lie beyond it. Widen the \
                 bound if a value beyond it is physical, or look for what else the targets \
                 ask of it.",
                p.free.key,
                which.0,
                significant(which.1, 5),
                p.free.unit
            ));
        }
        Ok(CalibrationReport {
            vehicle,
            targets,
            misfit,
            parameters,
            identifiability: ident,
            warnings,
        })
    }

    /// For target `index`, a measured record: the time offset fitted for the vehicle at `x`
    /// (when its front wheel reached the hump, on the record's clock) and that vehicle's
    /// simulated channels at the record's times, in the record's channel order (0 outside the
    /// simulated crossing, as the misfit sees them).
    pub fn simulated_record(&self, x: &[f64], index: usize) -> Result<(f64, Vec<Vec<f64>>)> {
        let Some(TargetKind::Measured {
            record,
            profile,
            kmh,
            ..
        }) = self.targets.get(index).map(|t| &t.kind)
        else {
            return Err(Error::invalid(
                "target",
                index as f64,
                "is not a measured record",
            ));
        };
        let eval = Evaluator::new(&self.vehicle(x)?)?;
        let crossing = eval.crossing(profile, *kmh)?;
        let span = (profile.length() + eval.model().wheelbase()) / crate::kmh_to_ms(*kmh);
        let (offset, _) = align(record, &crossing, span, None);
        let channels = record
            .channels
            .iter()
            .map(|(c, _)| {
                let mut out = Vec::new();
                sample_shifted(record, &crossing, c.probe(), offset, &mut out);
                out
            })
            .collect();
        Ok((offset, channels))
    }

    /// Central-difference Jacobian in relative parameters (and record offsets), its SVD, and
    /// per parameter the Gauss–Newton residual change for a 10 % change with the others
    /// re-fitted, and its share in the null space.
    fn identifiability(
        &self,
        x: &[f64],
        offsets: &[f64],
        r0: &[f64],
    ) -> Result<(Vec<(f64, f64)>, Identifiability)> {
        const H: f64 = 0.01; // relative step of a parameter
        const H_T: f64 = 0.002; // step of an offset, s
        let np = self.free.len();
        let n = np + offsets.len();
        let m = r0.len();
        // Points: for each column, + and − perturbations.
        let mut jobs: Vec<(Vec<f64>, Vec<f64>)> = Vec::with_capacity(2 * n);
        let mut steps = Vec::with_capacity(n);
        for j in 0..n {
            for sign in [1.0, -1.0] {
                let mut xv = x.to_vec();
                let mut ov = offsets.to_vec();
                if j < np {
                    let f = &self.free[j];
                    let v = f.value(x[j]);
                    // ±1 % in the parameter itself (may leave the box: the model still holds);
                    // a parameter at 0 steps by 1 % of its bound range instead.
                    let p = if v != 0.0 {
                        v * (1.0 + sign * H)
                    } else {
                        sign * H * (f.hi - f.lo)
                    };
                    xv[j] = f64::NAN;
                    ov.push(p); // carried at the end, see `fit_at`
                } else {
                    ov[j - np] += sign * H_T;
                }
                jobs.push((xv, ov));
            }
            steps.push(if j < np { 2.0 * H } else { 2.0 * H_T });
        }
        let results = parallel_map(self.threads, &jobs, |(xv, ov)| {
            self.fit_at(x, xv, ov, offsets.len())
        });
        let mut jac = DMatrix::<f64>::zeros(m, n);
        for j in 0..n {
            // Central differences; one-sided where a step leaves the parameter's physical range
            // (a damping at 0, say).
            let (hi, lo, step) = match (&results[2 * j], &results[2 * j + 1]) {
                (Ok(p), Ok(q)) => (p.as_slice(), q.as_slice(), steps[j]),
                (Ok(p), Err(_)) => (p.as_slice(), r0, steps[j] / 2.0),
                (Err(_), Ok(q)) => (r0, q.as_slice(), steps[j] / 2.0),
                (Err(e), Err(_)) => return Err(e.clone()),
            };
            if hi.len() != m || lo.len() != m {
                return Err(Error::Numerical {
                    what: "identifiability".into(),
                    reason: "a perturbed point gave a different number of residuals".into(),
                });
            }
            for i in 0..m {
                jac[(i, j)] = (hi[i] - lo[i]) / step;
            }
        }
        let svd = jac.clone().svd(false, true);
        let sv: Vec<f64> = svd.singular_values.iter().copied().collect();
        let vt = svd.v_t.ok_or_else(|| Error::Numerical {
            what: "identifiability".into(),
            reason: "the SVD gave no right singular vectors".into(),
        })?;
        let smax = sv.iter().copied().fold(0.0, f64::max);
        let cutoff = (smax * 1e-6).max(1e-9);
        let mut per = Vec::with_capacity(np);
        for i in 0..np {
            let mut seen = 0.0;
            let mut inv = 0.0;
            for (k, &s) in sv.iter().enumerate() {
                if s > cutoff {
                    let v = vt[(k, i)];
                    seen += v * v;
                    inv += v * v / (s * s);
                }
            }
            let null_share = (1.0 - seen).max(0.0);
            // d(ln p) = 0.1 for a 10 % change.
            let s10 = if inv > 0.0 && null_share < 0.01 {
                0.1 / inv.sqrt()
            } else {
                0.0
            };
            per.push((s10, null_share));
        }
        let mut not_pinned = Vec::new();
        let mut statements = Vec::new();
        for (i, f) in self.free.iter().enumerate() {
            let (s10, null) = per[i];
            if null >= 0.01 {
                not_pinned.push(f.key.clone());
                statements.push(format!(
                    "{} is not pinned down: {:.0} % of it lies in a direction the targets do not \
                     see at all",
                    f.key,
                    100.0 * null
                ));
            } else if s10 < PINNED_THRESHOLD {
                not_pinned.push(f.key.clone());
                statements.push(format!(
                    "{} is not pinned down: a 10 % change, the others re-fitted, moves the \
                     residuals by only {s10:.2e} (threshold {PINNED_THRESHOLD})",
                    f.key
                ));
            }
        }
        // The weakest combinations: right singular vectors of small or missing singular values.
        let rank = sv.iter().filter(|&&s| s > cutoff).count();
        if rank < n {
            statements.push(format!(
                "the targets give {m} residual(s) and rank {rank} for {n} unknown(s) \
                 ({np} parameter(s){}): {} combination(s) are not determined",
                if offsets.is_empty() {
                    String::new()
                } else {
                    format!(" and {} record offset(s)", offsets.len())
                },
                n - rank
            ));
        }
        for (k, &s) in sv.iter().enumerate() {
            if s <= cutoff || s * 0.1 >= PINNED_THRESHOLD {
                continue;
            }
            let combo: Vec<String> = (0..np)
                .filter(|&i| vt[(k, i)].abs() > 0.2)
                .map(|i| format!("{:+.2}·ln {}", vt[(k, i)], self.free[i].key))
                .collect();
            if combo.len() > 1 {
                statements.push(format!(
                    "weakly determined combination {} (singular value {s:.2e})",
                    combo.join(" ")
                ));
            }
        }
        Ok((
            per,
            Identifiability {
                jacobian_shape: (m, n),
                singular_values: sv,
                not_pinned,
                statements,
            },
        ))
    }

    /// Residuals with parameters set directly: `xv[j]` NaN means "take the value carried at
    /// the end of `ov`" (the Jacobian's perturbed parameter), the offsets are `ov[..k]`.
    fn fit_at(&self, x: &[f64], xv: &[f64], ov: &[f64], k: usize) -> Result<Vec<f64>> {
        let mut v = self.start.clone();
        for (j, f) in self.free.iter().enumerate() {
            let value = if xv[j].is_nan() { ov[k] } else { f.value(x[j]) };
            v = v.with(&f.key, value)?;
        }
        let shadow = Calibration {
            start: v,
            free: Vec::new(),
            targets: self.targets.clone(),
            settings: self.settings.clone(),
            threads: 1,
        };
        Ok(shadow.fit(&[], Some(&ov[..k]), REPORT_TOL_KMH)?.residuals)
    }
}

impl Problem for Calibration {
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 1.0); self.free.len()]
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation> {
        // A point whose vehicle cannot be evaluated (modes that do not separate, say) is
        // infeasible rather than the end of the run.
        Ok(match self.misfit(x) {
            Ok(f) if f.is_finite() => Evaluation::feasible(f),
            _ => Evaluation {
                objective: f64::MAX,
                violation: 1.0,
            },
        })
    }

    fn threads(&self) -> usize {
        self.threads
    }
}

/// The record's best time offset (given, or searched), and its unweighted residuals
/// (a_fit − a)/(RMS(a)·√(C·N)), whose sum of squares is the mean squared normalised RMS error
/// over the channels.
pub(crate) fn align(
    record: &Record,
    crossing: &crate::sim::Crossing,
    span_s: f64,
    given: Option<f64>,
) -> (f64, Vec<f64>) {
    let c = record.channels.len().max(1) as f64;
    let n = record.t_s.len().max(1) as f64;
    let scales: Vec<f64> = record
        .channels
        .iter()
        .map(|(_, v)| {
            let rms = (v.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
            1.0 / (rms.max(1e-300) * (c * n).sqrt())
        })
        .collect();
    let mut buf = Vec::new();
    let mut residuals = |offset: f64, out: &mut Vec<f64>| {
        out.clear();
        for ((ch, meas), s) in record.channels.iter().zip(&scales) {
            sample_shifted(record, crossing, ch.probe(), offset, &mut buf);
            out.extend(buf.iter().zip(meas).map(|(p, m)| s * (p - m)));
        }
    };
    // The search's cost is the sum of squares of `residuals`, taken without visiting every
    // sample: outside the simulated crossing the model is 0, so there each residual is the
    // scaled measurement, whose sum of squares comes from a running sum. Each offset then costs
    // the samples the crossing covers (plus a binary search), not the whole record: a minute's
    // record at 1 kHz is 15 000 offsets of a 1 s crossing, 60 times fewer operations.
    let squares = running_squares(record);
    let cost = |offset: f64| window_cost(record, crossing, &scales, &squares, offset);
    let offset = match given {
        Some(o) => o,
        None => {
            let t0 = record.t_s[0];
            let t1 = record.t_s[record.t_s.len() - 1] - span_s;
            let step = record
                .median_step_s()
                .max(0.004)
                .min((t1 - t0).max(0.0) + 1e-12);
            let count = (((t1 - t0) / step).floor() as usize).min(100_000);
            let mut best = (t0, f64::INFINITY);
            for i in 0..=count {
                let o = t0 + i as f64 * step;
                let f = cost(o);
                if f < best.1 {
                    best = (o, f);
                }
            }
            // Golden section on [best − step, best + step].
            let (mut a, mut b) = (best.0 - step, best.0 + step);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
            let (mut f1, mut f2) = (cost(x1), cost(x2));
            for _ in 0..30 {
                if f1 < f2 {
                    b = x2;
                    x2 = x1;
                    f2 = f1;
                    x1 = b - g * (b - a);
                    f1 = cost(x1);
                } else {
                    a = x1;
                    x1 = x2;
                    f1 = f2;
                    x2 = a + g * (b - a);
                    f2 = cost(x2);
                }
            }
            let o = 0.5 * (a + b);
            if cost(o) <= best.1 {
                o
            } else {
                best.0
            }
        }
    };
    let mut res = Vec::new();
    residuals(offset, &mut res);
    (offset, res)
}

/// About how many samples [`align`]'s offset search visits for one candidate: the offsets of
/// its grid (as `align` makes it) times the samples a crossing of `span_s` and its settling
/// (taken as twice `settle_s`) covers, times the channels.
fn record_search_work(record: &Record, span_s: f64, settle_s: f64) -> f64 {
    let dt = record.median_step_s().max(1e-9);
    let offsets = ((record.duration_s() - span_s).max(0.0) / dt.max(0.004)).min(100_000.0) + 1.0;
    let window = ((span_s + 2.0 * settle_s) / dt).min(record.t_s.len() as f64);
    offsets * window * record.channels.len() as f64
}

/// `v` to `digits` significant digits (no exponent: a parameter's value in its unit).
fn significant(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (digits - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.decimals$}")
}

/// Each channel's running sum of squares: element i is the sum over the first i samples.
fn running_squares(record: &Record) -> Vec<Vec<f64>> {
    record
        .channels
        .iter()
        .map(|(_, v)| {
            let mut acc = 0.0;
            std::iter::once(0.0)
                .chain(v.iter().map(|x| {
                    acc += x * x;
                    acc
                }))
                .collect()
        })
        .collect()
}

/// The sum of squares of [`align`]'s residuals at `offset` (each channel scaled by
/// `scales`), visiting only the samples the simulated crossing covers: outside it the model
/// is 0, so each residual there is the scaled measurement, whose squares come from `squares`
/// ([`running_squares`]). An offset then costs the crossing's samples and a binary search,
/// not the whole record: a minute's record at 1 kHz is 15 000 offsets of a 1 s crossing, 60
/// times fewer operations.
fn window_cost(
    record: &Record,
    crossing: &crate::sim::Crossing,
    scales: &[f64],
    squares: &[Vec<f64>],
    offset: f64,
) -> f64 {
    let whole = |q: &Vec<f64>| q.last().copied().unwrap_or(0.0);
    let (Some(&first), Some(&last)) = (crossing.t.first(), crossing.t.last()) else {
        return squares
            .iter()
            .zip(scales)
            .map(|(q, s)| s * s * whole(q))
            .sum();
    };
    // The samples whose shifted time lies in the crossing, as `sample_at` decides it.
    let lo = record.t_s.partition_point(|&t| t - offset < first);
    let hi = record.t_s.partition_point(|&t| t - offset <= last);
    let mut total = 0.0;
    for (((ch, meas), s), q) in record.channels.iter().zip(scales).zip(squares) {
        let outside = (whole(q) - (q[hi] - q[lo])).max(0.0);
        let probe = crossing.probe(ch.probe());
        let mut j = 0;
        let mut inside = 0.0;
        for (t, m) in record.t_s[lo..hi].iter().zip(&meas[lo..hi]) {
            let d = record::interpolate(&crossing.t, probe, t - offset, &mut j) - m;
            inside += d * d;
        }
        total += s * s * (outside + inside);
    }
    total
}

/// The model's probe at the record's times, the front wheel reaching the hump at `offset`
/// on the record's clock.
fn sample_shifted(
    record: &Record,
    crossing: &crate::sim::Crossing,
    probe: usize,
    offset: f64,
    out: &mut Vec<f64>,
) {
    record::sample_at(
        &crossing.t,
        crossing.probe(probe),
        record.t_s.iter().map(|t| t - offset),
        out,
    );
}

/// `f` over `items` on up to `threads` threads natively (one in wasm), results in order.
fn parallel_map<T: Sync, R: Send>(
    threads: usize,
    items: &[T],
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let threads = threads.clamp(1, items.len().max(1));
    if cfg!(target_arch = "wasm32") || threads == 1 {
        return items.iter().map(&f).collect();
    }
    let chunk = items.len().div_ceil(threads);
    let f = &f;
    std::thread::scope(|scope| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .map(|c| scope.spawn(move || c.iter().map(f).collect::<Vec<R>>()))
            .collect();
        let mut out = Vec::with_capacity(items.len());
        for h in handles {
            match h.join() {
                Ok(v) => out.extend(v),
                Err(payload) => std::panic::resume_unwind(payload),
            }
        }
        out
    })
}

/// The search's state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum SearchState {
    /// Differential evolution.
    De(Box<DeState>),
    /// The GA.
    Ga(Box<GaState>),
}

/// A Nelder–Mead simplex in the unit box (points clamped to it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Simplex {
    /// d + 1 points.
    pub points: Vec<Vec<f64>>,
    /// Their misfits.
    pub values: Vec<f64>,
    /// Iterations done.
    pub iterations: usize,
}

/// Where a run is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Phase {
    /// The global search, one generation per step.
    Search(SearchState),
    /// The local polish, one iteration per step.
    Polish(Simplex),
    /// Finished.
    Done {
        /// The best point.
        x: Vec<f64>,
        /// Its misfit.
        misfit: f64,
    },
}

/// What one step did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepReport {
    /// `"search"`, `"polish"` or `"done"`.
    pub phase: String,
    /// Generation or polish iteration.
    pub iteration: usize,
    /// Best misfit so far.
    pub best_misfit: f64,
}

/// A calibration in progress: steps of the search, then of the polish.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationRun {
    /// The seed.
    pub seed: u64,
    /// Where it is.
    pub phase: Phase,
    /// Best misfit after every step.
    pub history: Vec<f64>,
}

impl CalibrationRun {
    /// Starts a run: the initial population of the search (with the start vehicle in place of
    /// its first member, so the search never ends worse than the start).
    pub fn start(problem: &Calibration, seed: u64) -> Result<CalibrationRun> {
        let s = &problem.settings;
        let start_x = problem.start_x();
        let start_eval = problem.evaluate(&start_x)?;
        let phase = match s.algorithm {
            Algorithm::De => {
                let de = de_solver(s)?;
                let mut st = de.init(problem, seed)?;
                st.population[0] = start_x;
                st.evaluations_of_population[0] = start_eval;
                Phase::Search(SearchState::De(Box::new(st)))
            }
            Algorithm::Ga => {
                let ga = ga_solver(s)?;
                let st = ga.init(problem, seed)?;
                Phase::Search(SearchState::Ga(Box::new(st)))
            }
        };
        let mut run = CalibrationRun {
            seed,
            phase,
            history: Vec::new(),
        };
        let b = run.best_misfit(problem);
        run.history.push(b);
        Ok(run)
    }

    /// Whether the run is done.
    pub fn finished(&self) -> bool {
        matches!(self.phase, Phase::Done { .. })
    }

    /// The best point so far (search variables in [0, 1]; [`Calibration::vehicle`] maps
    /// them to a vehicle).
    pub fn best_x(&self, problem: &Calibration) -> Vec<f64> {
        match &self.phase {
            Phase::Search(SearchState::De(st)) => {
                best_of(&st.population, &st.evaluations_of_population)
            }
            Phase::Search(SearchState::Ga(st)) => ga_solver(&problem.settings)
                .map(|g| g.best(st).x)
                .unwrap_or_default(),
            Phase::Polish(sx) => sx.points[argmin(&sx.values)].clone(),
            Phase::Done { x, .. } => x.clone(),
        }
    }

    fn best_misfit(&self, problem: &Calibration) -> f64 {
        match &self.phase {
            Phase::Search(SearchState::De(st)) => de_solver(&problem.settings)
                .map(|d| d.best(st).objective)
                .unwrap_or(f64::NAN),
            Phase::Search(SearchState::Ga(st)) => ga_solver(&problem.settings)
                .map(|g| g.best(st).objective)
                .unwrap_or(f64::NAN),
            Phase::Polish(sx) => sx.values[argmin(&sx.values)],
            Phase::Done { misfit, .. } => *misfit,
        }
    }

    /// One step: a generation of the search, or one polish iteration. A finished run stays
    /// finished.
    pub fn step(&mut self, problem: &Calibration) -> Result<StepReport> {
        let s = &problem.settings;
        let phase = std::mem::replace(
            &mut self.phase,
            Phase::Done {
                x: Vec::new(),
                misfit: f64::NAN,
            },
        );
        let (next, name, iteration) = match phase {
            Phase::Search(SearchState::De(st)) => {
                let de = de_solver(s)?;
                if st.generation >= s.generations {
                    let best = de.best(&st);
                    let g = st.generation;
                    (
                        self.polish_or_done(problem, best.x, best.objective)?,
                        "polish",
                        g,
                    )
                } else {
                    let st = de.next(problem, *st)?;
                    let g = st.generation;
                    (Phase::Search(SearchState::De(Box::new(st))), "search", g)
                }
            }
            Phase::Search(SearchState::Ga(st)) => {
                let ga = ga_solver(s)?;
                if st.generation >= s.generations {
                    let best = ga.best(&st);
                    let g = st.generation;
                    // The GA never saw the start: keep it if it is better.
                    let f0 = problem.misfit(&problem.start_x()).unwrap_or(f64::INFINITY);
                    let (x, f) = if f0 < best.objective {
                        (problem.start_x(), f0)
                    } else {
                        (best.x, best.objective)
                    };
                    (self.polish_or_done(problem, x, f)?, "polish", g)
                } else {
                    let st = ga.next(problem, *st)?;
                    let g = st.generation;
                    (Phase::Search(SearchState::Ga(Box::new(st))), "search", g)
                }
            }
            Phase::Polish(sx) => {
                if sx.iterations >= s.polish_iterations || converged(&sx) {
                    let i = argmin(&sx.values);
                    let it = sx.iterations;
                    (
                        Phase::Done {
                            x: sx.points[i].clone(),
                            misfit: sx.values[i],
                        },
                        "done",
                        it,
                    )
                } else {
                    let sx = nelder_mead_step(problem, sx)?;
                    let it = sx.iterations;
                    (Phase::Polish(sx), "polish", it)
                }
            }
            done @ Phase::Done { .. } => (done, "done", 0),
        };
        self.phase = next;
        let best = self.best_misfit(problem);
        self.history.push(best);
        Ok(StepReport {
            phase: name.into(),
            iteration,
            best_misfit: best,
        })
    }

    fn polish_or_done(&self, problem: &Calibration, x: Vec<f64>, f: f64) -> Result<Phase> {
        if problem.settings.polish_iterations == 0 {
            return Ok(Phase::Done { x, misfit: f });
        }
        // Initial simplex: steps of 5 % of the unit box, inward at the upper bound.
        let d = x.len();
        let mut points = vec![x.clone()];
        for j in 0..d {
            let mut p = x.clone();
            p[j] = if p[j] + 0.05 <= 1.0 {
                p[j] + 0.05
            } else {
                p[j] - 0.05
            };
            points.push(p);
        }
        let vals = parallel_map(problem.threads, &points[1..], |p| problem.misfit(p));
        let mut values = vec![f];
        for v in vals {
            values.push(v.unwrap_or(f64::INFINITY));
        }
        Ok(Phase::Polish(Simplex {
            points,
            values,
            iterations: 0,
        }))
    }
}

fn de_solver(s: &CalibrationSettings) -> Result<De> {
    De::new(DeSettings {
        np: s.population,
        maxgen: s.generations,
        ..DeSettings::default()
    })
}

fn ga_solver(s: &CalibrationSettings) -> Result<Ga> {
    Ga::new(GaSettings {
        nind: s.population,
        maxgen: s.generations,
        preci: 20,
        ..GaSettings::default()
    })
}

fn best_of(pop: &[Vec<f64>], evals: &[Evaluation]) -> Vec<f64> {
    crate::optim::best_index(evals)
        .map(|i| pop[i].clone())
        .unwrap_or_default()
}

fn argmin(v: &[f64]) -> usize {
    (0..v.len())
        .min_by(|&a, &b| v[a].total_cmp(&v[b]))
        .unwrap_or(0)
}

fn converged(sx: &Simplex) -> bool {
    let lo = sx.values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = sx.values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let size = sx
        .points
        .iter()
        .skip(1)
        .map(|p| {
            p.iter()
                .zip(&sx.points[0])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    (hi - lo) <= 1e-12 * (1.0 + lo.abs()) && size < 1e-6 || size < 1e-9
}

/// One Nelder–Mead iteration (standard coefficients 1, 2, 0.5, 0.5), points clamped to
/// the unit box.
fn nelder_mead_step(problem: &Calibration, mut sx: Simplex) -> Result<Simplex> {
    let n = sx.points.len();
    let d = n - 1;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| sx.values[a].total_cmp(&sx.values[b]));
    sx.points = order.iter().map(|&i| sx.points[i].clone()).collect();
    sx.values = order.iter().map(|&i| sx.values[i]).collect();
    let centroid: Vec<f64> = (0..d)
        .map(|j| sx.points[..d].iter().map(|p| p[j]).sum::<f64>() / d as f64)
        .collect();
    let worst = sx.points[d].clone();
    let along = |t: f64| -> Vec<f64> {
        centroid
            .iter()
            .zip(&worst)
            .map(|(c, w)| (c + t * (c - w)).clamp(0.0, 1.0))
            .collect()
    };
    let eval = |p: &[f64]| problem.misfit(p).unwrap_or(f64::INFINITY);
    let xr = along(1.0);
    let fr = eval(&xr);
    let (best, second) = (sx.values[0], sx.values[d - 1]);
    if fr < best {
        let xe = along(2.0);
        let fe = eval(&xe);
        if fe < fr {
            sx.points[d] = xe;
            sx.values[d] = fe;
        } else {
            sx.points[d] = xr;
            sx.values[d] = fr;
        }
    } else if fr < second {
        sx.points[d] = xr;
        sx.values[d] = fr;
    } else {
        let (xc, fc) = if fr < sx.values[d] {
            let p = along(0.5);
            let f = eval(&p);
            (p, f)
        } else {
            let p = along(-0.5);
            let f = eval(&p);
            (p, f)
        };
        if fc < sx.values[d].min(fr) {
            sx.points[d] = xc;
            sx.values[d] = fc;
        } else {
            // Shrink towards the best.
            let b = sx.points[0].clone();
            let shrunk: Vec<Vec<f64>> = sx.points[1..]
                .iter()
                .map(|p| p.iter().zip(&b).map(|(x, y)| y + 0.5 * (x - y)).collect())
                .collect();
            let vals = parallel_map(problem.threads, &shrunk, |p| eval(p));
            for (k, (p, v)) in shrunk.into_iter().zip(vals).enumerate() {
                sx.points[k + 1] = p;
                sx.values[k + 1] = v;
            }
        }
    }
    sx.iterations += 1;
    Ok(sx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_mapping_round_trips_and_hits_the_bounds() {
        let f = FreeParameter {
            key: "k_sf".into(),
            unit: "N/m".into(),
            start: 17_000.0,
            lo: 17_000.0 / 3.0,
            hi: 51_000.0,
        };
        assert!((f.value(0.5) - 17_000.0).abs() < 1e-6);
        assert!((f.value(f.unit_of(30_000.0)) - 30_000.0).abs() < 1e-6);
        assert!((f.value(0.0) - f.lo).abs() < 1e-9 && (f.value(1.0) - f.hi).abs() < 1e-6);
    }

    #[test]
    fn a_record_too_long_to_search_is_refused_before_the_search() {
        // Ten minutes at 250 Hz, three channels: about 5·10^8 sample visits a candidate.
        let n = 600_000 / 4;
        let t_s: Vec<f64> = (0..n).map(|i| i as f64 * 0.004).collect();
        let ch: Vec<f64> = t_s.iter().map(|t| (7.0 * t).sin()).collect();
        let long = Record {
            t_s: t_s.clone(),
            channels: vec![
                (record::Channel::Seat, ch.clone()),
                (record::Channel::Body, ch.clone()),
                (record::Channel::Pitch, ch.clone()),
            ],
        };
        let target = |record: Record| {
            Target::new(TargetKind::Measured {
                name: "log.csv".into(),
                record,
                profile: crate::profile::preset("standard").unwrap(),
                profile_name: "standard".into(),
                kmh: 5.0,
            })
        };
        let car = Vehicle::preset("car").unwrap();
        let free = [("k_sf".to_string(), None)];
        let e = Calibration::new(
            car.clone(),
            &free,
            vec![target(long)],
            CalibrationSettings::default(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("cut it to a few seconds"), "{e}");
        assert!(e.contains("log.csv: the record spans 600.0 s"), "{e}");
        // Its first 20 s are accepted.
        let k = 5_000;
        let short = Record {
            t_s: t_s[..k].to_vec(),
            channels: vec![(record::Channel::Seat, ch[..k].to_vec())],
        };
        assert!(Calibration::new(
            car,
            &free,
            vec![target(short)],
            CalibrationSettings::default()
        )
        .is_ok());
    }

    #[test]
    fn window_cost_is_the_direct_sum_of_squares() {
        // A record that starts before the crossing and runs on after it, with samples on an
        // irregular clock, against the direct sum over every sample (the model 0 outside).
        let car = Vehicle::preset("car").unwrap();
        let eval = Evaluator::new(&car).unwrap();
        let crossing = eval
            .crossing(&crate::profile::preset("standard").unwrap(), 25.0)
            .unwrap();
        let t_end = crossing.t[crossing.t.len() - 1];
        let n = 900;
        let t_s: Vec<f64> = (0..n)
            .map(|i| 3.0 + (i as f64) * (t_end + 2.0) / n as f64 + 1e-4 * ((i * 7) % 5) as f64)
            .collect();
        let seat: Vec<f64> = t_s.iter().map(|t| (3.0 * t).sin() + 0.2).collect();
        let body: Vec<f64> = t_s.iter().map(|t| (1.3 * t).cos()).collect();
        let record = Record {
            t_s,
            channels: vec![(record::Channel::Seat, seat), (record::Channel::Body, body)],
        };
        let scales = [0.7, 1.9];
        let squares = running_squares(&record);
        let mut buf = Vec::new();
        for k in 0..400 {
            // Offsets from well before the record to well after it.
            let offset = -1.0 + k as f64 * (t_end + 8.0) / 400.0;
            let mut direct = 0.0;
            for ((ch, meas), s) in record.channels.iter().zip(scales) {
                sample_shifted(&record, &crossing, ch.probe(), offset, &mut buf);
                direct += buf
                    .iter()
                    .zip(meas)
                    .map(|(p, m)| (s * (p - m)).powi(2))
                    .sum::<f64>();
            }
            let fast = window_cost(&record, &crossing, &scales, &squares, offset);
            assert!(
                (fast - direct).abs() <= 1e-12 * direct.max(1.0),
                "offset {offset}: {fast} vs {direct}"
            );
        }
    }

    #[test]
    fn nelder_mead_polishes_a_quadratic() {
        // Two modes of the car fitted to the car's own: the misfit's optimum is the start.
        let car = Vehicle::preset("car").unwrap();
        let f = car.build().unwrap().modes().unwrap().frequencies_hz;
        let cal = Calibration::new(
            car.with("k_sf", 20_000.0)
                .unwrap()
                .with("k_sr", 19_000.0)
                .unwrap(),
            &[("k_sf".into(), None), ("k_sr".into(), None)],
            vec![Target::new(TargetKind::Modes {
                hz: f[..2].to_vec(),
            })],
            CalibrationSettings {
                population: 8,
                generations: 0,
                polish_iterations: 200,
                ..CalibrationSettings::default()
            },
        )
        .unwrap();
        let mut run = CalibrationRun::start(&cal, 3).unwrap();
        while !run.finished() {
            run.step(&cal).unwrap();
        }
        let v = cal.vehicle(&run.best_x(&cal)).unwrap();
        assert!((v.get("k_sf").unwrap() / 17_000.0 - 1.0).abs() < 1e-3);
        assert!((v.get("k_sr").unwrap() / 22_000.0 - 1.0).abs() < 1e-3);
        // The history never rises.
        assert!(run.history.windows(2).all(|w| w[1] <= w[0] + 1e-15));
    }
}
