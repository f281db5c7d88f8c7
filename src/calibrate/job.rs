//! A calibration to one measured crossing as the page runs it (issue 13, section 2):
//! [`CalibrationJob`] is everything the run depends on (serialisable, so the page's worker
//! gets it whole and the page keeps it to tell what a result was made for);
//! [`CalibrationStepper`] advances the run in time slices and gives its progress with the
//! histories of the overlay chart ([`CalibrationOverlay`]); at the end, the report.
//!
//! Like [`crate::design::verdict::ToleranceStepper`], nothing here reads the clock: the
//! caller passes one in.
//!
//! ```
//! use hump::calibrate::{CalibrationJob, CalibrationSettings, CalibrationStepper, Record};
//! use hump::model::Vehicle;
//! use hump::profile::preset;
//! let car = Vehicle::preset("car")?;
//! let truth = car.with("k_sf", 21_000.0)?;
//! let profile = preset("standard")?;
//! let csv = hump::calibrate::job::simulated_csv(&truth, &profile, 30.0)?;
//! let job = CalibrationJob {
//!     vehicle: car,
//!     record_name: "crossing.csv".into(),
//!     record: Record::from_csv(&csv, "crossing.csv")?,
//!     profile_name: "standard".into(),
//!     profile,
//!     kmh: 30.0,
//!     free: vec!["k_sf".into()],
//!     settings: CalibrationSettings {
//!         population: 6, generations: 2, polish_iterations: 20, ..Default::default()
//!     },
//!     seed: 1,
//! };
//! let mut stepper = CalibrationStepper::new(&job).expect("a good job");
//! let mut clock = 0.0;
//! while !stepper.finished() {
//!     // A slice of 20 (pretend) ms: the fake clock moves 5 ms a step.
//!     stepper.step(20.0, &mut || { clock += 5.0; clock }).expect("a step");
//! }
//! let progress = stepper.progress().expect("progress");
//! assert!(progress.best_misfit <= progress.start_misfit);
//! let report = stepper.report().expect("a report");
//! assert_eq!(report.parameters[0].free.key, "k_sf");
//! # Ok::<(), hump::Error>(())
//! ```

use serde::{Deserialize, Serialize};

use super::{
    Calibration, CalibrationReport, CalibrationRun, CalibrationSettings, Channel, Phase, Record,
    SearchState, Target, TargetKind,
};
use crate::error::Result;
use crate::model::Vehicle;
use crate::profile::Profile;

/// Most points of each series the overlay carries (a longer record is thinned by a whole
/// stride: a chart a thousand pixels wide shows no more).
pub const OVERLAY_POINTS: usize = 1500;

/// Largest seed the page takes (a whole number a JS number holds exactly).
pub const MAX_SEED: u64 = 1 << 53;

/// Everything a calibration to one measured crossing depends on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationJob {
    /// The start vehicle (the lane's, as it was when the run started).
    pub vehicle: Vehicle,
    /// The record's name (its file, or "pasted record").
    pub record_name: String,
    /// The measured crossing.
    pub record: Record,
    /// The hump's name ("the current design" or a preset's).
    pub profile_name: String,
    /// The hump crossed.
    pub profile: Profile,
    /// The crossing speed, km/h.
    pub kmh: f64,
    /// The free parameters (MODEL.md 6 keys; default bounds, a factor of 3 either side).
    pub free: Vec<String>,
    /// Population, generations, polish.
    pub settings: CalibrationSettings,
    /// The seed of the search.
    pub seed: u64,
}

impl CalibrationJob {
    /// The calibration problem (errors name what is wrong: a parameter, bounds, a record too
    /// short for the crossing).
    pub fn calibration(&self) -> Result<Calibration> {
        if self.seed > MAX_SEED {
            return Err(crate::Error::invalid(
                "seed",
                self.seed as f64,
                format!("must be a whole number from 0 to {MAX_SEED}"),
            ));
        }
        let free: Vec<(String, Option<(f64, f64)>)> =
            self.free.iter().map(|k| (k.clone(), None)).collect();
        Calibration::new(
            self.vehicle.clone(),
            &free,
            vec![Target::new(TargetKind::Measured {
                name: self.record_name.clone(),
                record: self.record.clone(),
                profile_name: self.profile_name.clone(),
                profile: self.profile.clone(),
                kmh: self.kmh,
            })],
            self.settings.clone(),
        )
    }
}

/// The overlay chart's data: the measured channels and the simulated ones of the best and
/// the start vehicle, on the record's clock (each vehicle's crossing placed at its own fitted
/// offset), thinned to at most [`OVERLAY_POINTS`] points.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationOverlay {
    /// Times, s (the record's clock).
    pub t_s: Vec<f64>,
    /// The channels, in the record's order.
    pub channels: Vec<Channel>,
    /// Measured values per channel.
    pub measured: Vec<Vec<f64>>,
    /// The best vehicle's simulated values per channel.
    pub fitted: Vec<Vec<f64>>,
    /// The start vehicle's simulated values per channel.
    pub start: Vec<Vec<f64>>,
    /// The best vehicle's fitted offset, s (its front wheel reached the hump then).
    pub fitted_offset_s: f64,
    /// The start vehicle's fitted offset, s.
    pub start_offset_s: f64,
}

/// Where a run is, for the page's status line and chart.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationProgress {
    /// `"search"`, `"polish"` or `"done"`.
    pub phase: String,
    /// Generations of the search done.
    pub generation: usize,
    /// Generations of the search in all.
    pub generations: usize,
    /// Polish iterations done.
    pub polish: usize,
    /// Polish iterations at most (the polish stops early once its simplex has collapsed).
    pub polish_max: usize,
    /// The start vehicle's misfit.
    pub start_misfit: f64,
    /// The best misfit so far.
    pub best_misfit: f64,
    /// The best vehicle so far.
    pub best: Vehicle,
    /// The chart's histories.
    pub overlay: CalibrationOverlay,
}

/// A calibration going on: its problem, its run and the chart's histories.
#[derive(Clone, Debug)]
pub struct CalibrationStepper {
    calibration: Calibration,
    run: CalibrationRun,
    start_misfit: f64,
    /// Every `stride`-th sample goes into the overlay.
    stride: usize,
    /// The start vehicle's offset and thinned channels.
    start: (f64, Vec<Vec<f64>>),
    /// The point the overlay's fitted histories are of, and them.
    best: Option<(Vec<f64>, f64, Vec<Vec<f64>>)>,
}

fn thin(v: &[f64], stride: usize) -> Vec<f64> {
    v.iter().step_by(stride.max(1)).copied().collect()
}

impl CalibrationStepper {
    /// Checks the job and starts the run (the initial population is evaluated here).
    pub fn new(job: &CalibrationJob) -> std::result::Result<CalibrationStepper, String> {
        let calibration = job.calibration().map_err(|e| e.to_string())?;
        let run = CalibrationRun::start(&calibration, job.seed).map_err(|e| e.to_string())?;
        let x0 = calibration.start_x();
        let start_misfit = calibration.misfit(&x0).map_err(|e| e.to_string())?;
        let stride = job.record.t_s.len().div_ceil(OVERLAY_POINTS).max(1);
        let (offset, channels) = calibration
            .simulated_record(&x0, 0)
            .map_err(|e| e.to_string())?;
        let start = (offset, channels.iter().map(|c| thin(c, stride)).collect());
        Ok(CalibrationStepper {
            calibration,
            run,
            start_misfit,
            stride,
            start,
            best: None,
        })
    }

    /// Steps (generations, then polish iterations) until `budget_ms` of `now` have passed,
    /// at least one; none once finished.
    pub fn step(
        &mut self,
        budget_ms: f64,
        now: &mut dyn FnMut() -> f64,
    ) -> std::result::Result<(), String> {
        let t0 = now();
        while !self.run.finished() {
            self.run
                .step(&self.calibration)
                .map_err(|e| e.to_string())?;
            if now() - t0 >= budget_ms {
                break;
            }
        }
        Ok(())
    }

    /// Whether the run is done.
    pub fn finished(&self) -> bool {
        self.run.finished()
    }

    /// The calibration problem.
    pub fn calibration(&self) -> &Calibration {
        &self.calibration
    }

    /// Where the run is, with the best vehicle's histories (simulated again only when the
    /// best point moved).
    pub fn progress(&mut self) -> std::result::Result<CalibrationProgress, String> {
        let x = self.run.best_x(&self.calibration);
        if self.best.as_ref().is_none_or(|(bx, _, _)| *bx != x) {
            let (offset, channels) = self
                .calibration
                .simulated_record(&x, 0)
                .map_err(|e| e.to_string())?;
            let channels = channels.iter().map(|c| thin(c, self.stride)).collect();
            self.best = Some((x.clone(), offset, channels));
        }
        let best = self.calibration.vehicle(&x).map_err(|e| e.to_string())?;
        let s = self.calibration.settings();
        let (phase, generation, polish) = match &self.run.phase {
            Phase::Search(SearchState::De(st)) => ("search", st.generation, 0),
            Phase::Search(SearchState::Ga(st)) => ("search", st.generation, 0),
            Phase::Polish(sx) => ("polish", s.generations, sx.iterations),
            Phase::Done { .. } => ("done", s.generations, 0),
        };
        let record = match &self.calibration.targets()[0].kind {
            TargetKind::Measured { record, .. } => Some(record),
            _ => None,
        };
        let (t_s, channels, measured) = record.map_or_else(
            || (Vec::new(), Vec::new(), Vec::new()),
            |r| {
                (
                    thin(&r.t_s, self.stride),
                    r.channels.iter().map(|(c, _)| *c).collect(),
                    r.channels
                        .iter()
                        .map(|(_, v)| thin(v, self.stride))
                        .collect(),
                )
            },
        );
        let (fitted_offset_s, fitted) = self
            .best
            .as_ref()
            .map(|(_, o, c)| (*o, c.clone()))
            .unwrap_or_default();
        Ok(CalibrationProgress {
            phase: phase.into(),
            generation,
            generations: s.generations,
            polish,
            polish_max: s.polish_iterations,
            start_misfit: self.start_misfit,
            best_misfit: self.run.history.last().copied().unwrap_or(f64::NAN),
            best,
            overlay: CalibrationOverlay {
                t_s,
                channels,
                measured,
                fitted,
                start: self.start.1.clone(),
                fitted_offset_s,
                start_offset_s: self.start.0,
            },
        })
    }

    /// The report of the best point (the finished run's result): the calibrated vehicle,
    /// the fitted values and the identifiability.
    pub fn report(&self) -> std::result::Result<CalibrationReport, String> {
        self.calibration
            .report(&self.run.best_x(&self.calibration))
            .map_err(|e| e.to_string())
    }
}

/// The CSV `hump simulate --csv` writes for `vehicle` crossing `profile` at `kmh`, with the
/// columns a record reads (`t_s`, `seat_acc_ms2`, `body_acc_ms2`, `pitch_acc_rads2`): a
/// synthetic record for tests and examples.
pub fn simulated_csv(vehicle: &Vehicle, profile: &Profile, kmh: f64) -> Result<String> {
    use std::fmt::Write as _;
    let eval = crate::metrics::Evaluator::new(vehicle)?;
    let c = eval.crossing(profile, kmh)?;
    let mut out = String::from("t_s,seat_acc_ms2,body_acc_ms2,pitch_acc_rads2\n");
    let probes = [Channel::Seat, Channel::Body, Channel::Pitch].map(|ch| c.probe(ch.probe()));
    for (i, t) in c.t.iter().enumerate() {
        let _ = writeln!(
            out,
            "{t},{},{},{}",
            probes[0][i], probes[1][i], probes[2][i]
        );
    }
    Ok(out)
}
