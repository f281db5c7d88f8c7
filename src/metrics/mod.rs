//! Metrics of crossings (MODEL.md 2.4–2.5 and 3): peaks, tire loads and lift-off, ground
//! clearance, speed sweeps, the lift-off speed and the critical speed.
//!
//! [`Evaluator`] holds one vehicle, prepared once (state space, modal form), and evaluates
//! profiles at speeds. Harmonic humps (Fourier, sinusoidal) go through the closed-form path;
//! every other shape through the exact-discretisation engine.
//!
//! ```
//! use hump::{metrics::Evaluator, model::Vehicle, profile::preset};
//! let car = Evaluator::new(&Vehicle::preset("car").unwrap()).unwrap();
//! let hump = preset("standard").unwrap();
//! let r = car.report(&hump, 30.0).unwrap();
//! assert!(r.peak_seat_acc_ms2 > 0.5 && r.liftoff.is_none());
//! ```

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::model::{Vehicle, VehicleModel};
use crate::profile::Profile;
use crate::sim::closed_form::{Extremes, Modal, Want};
use crate::sim::{probe, simulate_state_space, Crossing, SimOptions, StateSpace};
use crate::{kmh_to_ms, ms_to_kmh};
pub mod comfort;
pub mod export;
pub mod progressive;
pub mod thinned;
pub mod travel;

/// Which wheel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axle {
    /// Front wheel (axle).
    Front,
    /// Rear wheel (axle).
    Rear,
}

/// A wheel leaving the road (total tire load ≤ 0) in the linear model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LiftOff {
    /// The first wheel to lift off.
    pub axle: Axle,
    /// When, s after the front wheel reaches the hump.
    pub t_s: f64,
    /// Where that wheel is, m from the hump's leading edge.
    pub x_m: f64,
}

/// Figures of one crossing at one speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CrossingReport {
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Peak |seat acceleration|, m/s².
    pub peak_seat_acc_ms2: f64,
    /// Peak |vertical acceleration| of the body (truck: cab), m/s².
    pub peak_body_acc_ms2: f64,
    /// Peak |pitch acceleration| of the body (truck: cab), rad/s².
    pub peak_pitch_acc_rads2: f64,
    /// Suspension working space: peak |deflection| front, rear, m.
    pub sws_m: [f64; 2],
    /// Smallest total tire load front, rear, N (negative: the linear model pulls on the road).
    pub min_tire_load_n: [f64; 2],
    /// First lift-off, if any.
    pub liftoff: Option<LiftOff>,
    /// Dynamic ground clearance: smallest underbody gap, m.
    pub min_gap_m: f64,
    /// When and where (ξ from the chassis CG, m) that gap occurs.
    pub min_gap_at: (f64, f64),
    /// The underbody touches the hump (gap ≤ 0).
    pub underbody_contact: bool,
}

/// Figures against speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedSweep {
    /// Speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// One report per speed.
    pub reports: Vec<CrossingReport>,
}

impl SpeedSweep {
    /// The first grid speed with a lift-off, km/h.
    pub fn first_liftoff_kmh(&self) -> Option<f64> {
        self.reports
            .iter()
            .find(|r| r.liftoff.is_some())
            .map(|r| r.speed_kmh)
    }

    /// Peak seat accelerations, m/s².
    pub fn peak_seat_acc(&self) -> Vec<f64> {
        self.reports.iter().map(|r| r.peak_seat_acc_ms2).collect()
    }
}

/// Evaluation settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EvalOptions {
    /// Options of the general engine.
    pub sim: SimOptions,
    /// Largest base sample step of the closed-form path, s (default 0.01; smaller when the
    /// fastest mode or road harmonic needs 8 samples a period; the step then grows where fast
    /// components have died out, see [`crate::sim::closed_form`]).
    pub closed_form_step_s: f64,
    /// Use the closed-form path for harmonic humps (default true).
    pub closed_form: bool,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            sim: SimOptions::default(),
            closed_form_step_s: 0.01,
            closed_form: true,
        }
    }
}

/// The evaluation path of one profile.
enum Path<'a> {
    /// Closed form in the modes, with the profile's harmonics.
    Closed(&'a Modal, crate::profile::Harmonics),
    /// The general engine.
    General,
}

/// One vehicle prepared for evaluation.
#[derive(Clone, Debug)]
pub struct Evaluator {
    model: VehicleModel,
    ss: StateSpace,
    modal: Option<Modal>,
    opts: EvalOptions,
    first_omega: f64,
}

impl Evaluator {
    /// Builds the vehicle with default options.
    pub fn new(vehicle: &Vehicle) -> Result<Evaluator> {
        Self::with_options(vehicle.build()?, EvalOptions::default())
    }

    /// Builds from an assembled model.
    pub fn with_options(model: VehicleModel, opts: EvalOptions) -> Result<Evaluator> {
        opts.sim.validate()?;
        crate::error::positive("closed_form_step_s", opts.closed_form_step_s)?;
        let ss = StateSpace::new(&model)?;
        // A vehicle whose modes cannot be separated still works through the general engine.
        let modal = if opts.closed_form {
            Modal::new(&ss).ok()
        } else {
            None
        };
        let first_omega = model.first_omega()?;
        Ok(Evaluator {
            model,
            ss,
            modal,
            opts,
            first_omega,
        })
    }

    /// The same evaluator under another name (the vehicle's label in reports: a preset name
    /// or a file).
    pub fn named(mut self, name: impl Into<String>) -> Evaluator {
        self.model.name = name.into();
        self
    }

    /// The vehicle's name (its kind unless [`Evaluator::named`] gave another).
    pub fn name(&self) -> &str {
        &self.model.name
    }

    /// The assembled vehicle.
    pub fn model(&self) -> &VehicleModel {
        &self.model
    }

    /// The state space.
    pub fn state_space(&self) -> &StateSpace {
        &self.ss
    }

    /// The options.
    pub fn options(&self) -> &EvalOptions {
        &self.opts
    }

    /// Critical speed V_cr = ω₁ L / π (paper eq. 3), km/h.
    pub fn critical_speed_kmh(&self, profile: &Profile) -> f64 {
        ms_to_kmh(self.first_omega * profile.length() / std::f64::consts::PI)
    }

    /// Whether `profile` will use the closed-form path.
    pub fn uses_closed_form(&self, profile: &Profile) -> bool {
        self.modal.is_some() && profile.harmonics().is_some()
    }

    /// Full time histories at `speed_kmh` (general engine).
    pub fn crossing(&self, profile: &Profile, speed_kmh: f64) -> Result<Crossing> {
        check_speed(speed_kmh)?;
        simulate_state_space(&self.ss, profile, kmh_to_ms(speed_kmh), &self.opts.sim)
    }

    /// How `profile` is evaluated: validated (and its harmonics taken) once for any number of
    /// speeds.
    fn path(&self, profile: &Profile) -> Result<Path<'_>> {
        match (&self.modal, profile.harmonics()) {
            (Some(m), Some(h)) => {
                profile.validate()?;
                Ok(Path::Closed(m, h))
            }
            _ => Ok(Path::General),
        }
    }

    fn extremes_on(
        &self,
        path: &Path<'_>,
        profile: &Profile,
        speed_kmh: f64,
        want: Want,
    ) -> Result<Extremes> {
        check_speed(speed_kmh)?;
        match path {
            Path::Closed(m, h) => m.extremes(
                h,
                profile,
                kmh_to_ms(speed_kmh),
                self.opts.closed_form_step_s,
                want,
            ),
            Path::General => Ok(self.crossing(profile, speed_kmh)?.extremes()),
        }
    }

    fn extremes(&self, profile: &Profile, speed_kmh: f64, want: Want) -> Result<Extremes> {
        self.extremes_on(&self.path(profile)?, profile, speed_kmh, want)
    }

    /// Extremes at each speed, the profile prepared once.
    fn extremes_many(
        &self,
        profile: &Profile,
        speeds_kmh: &[f64],
        want: Want,
    ) -> Result<Vec<Extremes>> {
        let path = self.path(profile)?;
        speeds_kmh
            .iter()
            .map(|&s| self.extremes_on(&path, profile, s, want))
            .collect()
    }

    /// Peak seat acceleration (m/s²) at each speed (km/h): [`Evaluator::peak_seat`] over a
    /// grid, with the profile checked once.
    pub fn peak_seats(&self, profile: &Profile, speeds_kmh: &[f64]) -> Result<Vec<f64>> {
        Ok(self
            .extremes_many(profile, speeds_kmh, Want::Seat)?
            .iter()
            .map(|ex| ex.abs_max[probe::SEAT_ACC])
            .collect())
    }

    /// Peak seat acceleration (m/s²) and smallest front and rear tire loads (N) at each speed
    /// (km/h): [`Evaluator::seat_and_loads`] over a grid.
    pub fn seats_and_loads(
        &self,
        profile: &Profile,
        speeds_kmh: &[f64],
    ) -> Result<Vec<(f64, [f64; 2])>> {
        Ok(self
            .extremes_many(profile, speeds_kmh, Want::SeatAndLoads)?
            .iter()
            .map(|ex| {
                (
                    ex.abs_max[probe::SEAT_ACC],
                    [ex.min[probe::LOAD_FRONT], ex.min[probe::LOAD_REAR]],
                )
            })
            .collect())
    }

    /// Every figure at one speed.
    pub fn report(&self, profile: &Profile, speed_kmh: f64) -> Result<CrossingReport> {
        self.report_with(profile, speed_kmh, Want::All)
    }

    /// The figures `want` asks for at one speed (those not computed are NaN). The general
    /// engine computes everything whatever `want` says.
    pub fn report_with(
        &self,
        profile: &Profile,
        speed_kmh: f64,
        want: Want,
    ) -> Result<CrossingReport> {
        let ex = self.extremes(profile, speed_kmh, want)?;
        Ok(self.to_report(&ex, speed_kmh))
    }

    /// A report from a simulated crossing (the same figures [`Evaluator::report`] gives, from
    /// the general engine's histories).
    pub fn report_of(&self, crossing: &Crossing) -> CrossingReport {
        self.to_report(&crossing.extremes(), ms_to_kmh(crossing.speed_ms))
    }

    /// Peak seat acceleration (m/s²) and smallest tire loads (N) only: the optimizer's fast
    /// evaluation.
    pub fn seat_and_loads(&self, profile: &Profile, speed_kmh: f64) -> Result<(f64, [f64; 2])> {
        let ex = self.extremes(profile, speed_kmh, Want::SeatAndLoads)?;
        Ok((
            ex.abs_max[probe::SEAT_ACC],
            [ex.min[probe::LOAD_FRONT], ex.min[probe::LOAD_REAR]],
        ))
    }

    /// Peak seat acceleration only (m/s²): the optimizer's objective without constraints.
    pub fn peak_seat(&self, profile: &Profile, speed_kmh: f64) -> Result<f64> {
        Ok(self.extremes(profile, speed_kmh, Want::Seat)?.abs_max[probe::SEAT_ACC])
    }

    fn to_report(&self, ex: &Extremes, speed_kmh: f64) -> CrossingReport {
        let v = kmh_to_ms(speed_kmh);
        let lag = self.ss.wheelbase;
        let liftoff = match ex.liftoff_s {
            [None, None] => None,
            [f, r] => {
                let (axle, t) = match (f, r) {
                    (Some(a), Some(b)) if b < a => (Axle::Rear, b),
                    (Some(a), _) => (Axle::Front, a),
                    (None, Some(b)) => (Axle::Rear, b),
                    (None, None) => unreachable!(),
                };
                let x = v * t - if axle == Axle::Rear { lag } else { 0.0 };
                Some(LiftOff {
                    axle,
                    t_s: t,
                    x_m: x,
                })
            }
        };
        CrossingReport {
            speed_kmh,
            peak_seat_acc_ms2: ex.abs_max[probe::SEAT_ACC],
            peak_body_acc_ms2: ex.abs_max[probe::BODY_ACC],
            peak_pitch_acc_rads2: ex.abs_max[probe::PITCH_ACC],
            sws_m: [ex.abs_max[probe::SWS_FRONT], ex.abs_max[probe::SWS_REAR]],
            min_tire_load_n: [ex.min[probe::LOAD_FRONT], ex.min[probe::LOAD_REAR]],
            liftoff,
            min_gap_m: ex.min_gap.0,
            min_gap_at: (ex.min_gap.1, ex.min_gap.2),
            underbody_contact: ex.min_gap.0 <= 0.0,
        }
    }

    /// Reports at each speed (km/h).
    pub fn sweep(&self, profile: &Profile, speeds_kmh: &[f64]) -> Result<SpeedSweep> {
        self.sweep_with(profile, speeds_kmh, Want::All)
    }

    /// Reports with only the figures `want` asks for at each speed (km/h); the others are NaN.
    pub fn sweep_with(
        &self,
        profile: &Profile,
        speeds_kmh: &[f64],
        want: Want,
    ) -> Result<SpeedSweep> {
        let reports = self
            .extremes_many(profile, speeds_kmh, want)?
            .iter()
            .zip(speeds_kmh)
            .map(|(ex, &s)| self.to_report(ex, s))
            .collect();
        Ok(SpeedSweep {
            speeds_kmh: speeds_kmh.to_vec(),
            reports,
        })
    }

    /// Whether any wheel lifts off at `speed_kmh`.
    pub fn lifts_off(&self, profile: &Profile, speed_kmh: f64) -> Result<bool> {
        let (_, loads) = self.seat_and_loads(profile, speed_kmh)?;
        Ok(loads[0] <= 0.0 || loads[1] <= 0.0)
    }

    /// Lift-off speed (km/h): the lowest speed on `grid` at which a wheel lifts off, refined by
    /// bisection against the grid point below it to `tol_kmh`. When a wheel lifts off already
    /// at the grid's first speed, the refinement goes down from there to the slowest accepted
    /// speed ([`crate::bounds::SPEED_KMH`], 1 km/h), which is returned when a wheel lifts off
    /// even there. None when no wheel lifts off on the grid.
    pub fn liftoff_speed(
        &self,
        profile: &Profile,
        grid_kmh: &[f64],
        tol_kmh: f64,
    ) -> Result<Option<f64>> {
        crate::error::positive("tolerance", tol_kmh)?;
        let mut below = None;
        for &s in grid_kmh {
            if self.lifts_off(profile, s)? {
                return Ok(Some(match below {
                    None => self.below_first(profile, s, tol_kmh)?,
                    Some(lo) => self.bisect(profile, lo, s, tol_kmh)?,
                }));
            }
            below = Some(s);
        }
        Ok(None)
    }

    /// The lift-off speed when a wheel lifts off at `first`, the lowest speed looked at: refined
    /// down to the slowest accepted speed.
    fn below_first(&self, profile: &Profile, first: f64, tol_kmh: f64) -> Result<f64> {
        let slowest = crate::bounds::SPEED_KMH.min;
        if first <= slowest || self.lifts_off(profile, slowest)? {
            return Ok(slowest);
        }
        self.bisect(profile, slowest, first, tol_kmh)
    }

    /// Lift-off speed from a finished sweep (no repeated grid evaluations).
    pub fn liftoff_speed_from_sweep(
        &self,
        profile: &Profile,
        sweep: &SpeedSweep,
        tol_kmh: f64,
    ) -> Result<Option<f64>> {
        let idx = sweep.reports.iter().position(|r| r.liftoff.is_some());
        match idx {
            None => Ok(None),
            Some(0) => Ok(Some(self.below_first(
                profile,
                sweep.speeds_kmh[0],
                tol_kmh,
            )?)),
            Some(i) => Ok(Some(self.bisect(
                profile,
                sweep.speeds_kmh[i - 1],
                sweep.speeds_kmh[i],
                tol_kmh,
            )?)),
        }
    }

    fn bisect(&self, profile: &Profile, mut lo: f64, mut hi: f64, tol: f64) -> Result<f64> {
        while hi - lo > tol {
            let mid = 0.5 * (lo + hi);
            if self.lifts_off(profile, mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(hi)
    }
}

/// A crossing speed within [`crate::bounds::SPEED_KMH`].
fn check_speed(speed_kmh: f64) -> Result<()> {
    crate::bounds::SPEED_KMH
        .check("speed", speed_kmh)
        .map(|_| ())
}

/// A speed grid FROM:TO:STEP (km/h), inclusive of TO when it falls on the grid; FROM and TO
/// within [`crate::bounds::SPEED_KMH`], STEP within [`crate::bounds::SPEED_STEP_KMH`].
pub fn speed_grid(from: f64, to: f64, step: f64) -> Result<Vec<f64>> {
    use crate::bounds::{SPEED_COUNT, SPEED_KMH, SPEED_STEP_KMH};
    crate::error::positive("speeds.from", from)?;
    crate::error::positive("speeds.step", step)?;
    SPEED_KMH.check("speeds.from", from)?;
    SPEED_KMH.check("speeds.to", to)?;
    SPEED_STEP_KMH.check("speeds.step", step)?;
    if to < from {
        return Err(Error::invalid(
            "speeds.to",
            to,
            format!("must be ≥ FROM ({from})"),
        ));
    }
    let n = ((to - from) / step + 1e-9).floor() as usize;
    SPEED_COUNT.check_count("speeds (count)", n + 1)?;
    Ok((0..=n).map(|i| from + i as f64 * step).collect())
}
