//! The page's "Verdict" panel as data and pure logic (issue 12 section 6): its settings (kept
//! in the link and in storage with the rest of the [`super::Design`]) and what it shows, split
//! by cost as the page schedules it:
//!
//! - [`checks`]: the geometry and the chosen rule sets' pass/fail, cheap (recomputed on every
//!   input while a slider moves);
//! - [`lane_verdict`]: one lane's comfort-limited speed and, for an emergency preset, its
//!   delay (a bisection of crossings, about a sweep's cost: the page does it in a frame of its
//!   own once the design is still, see [`super::scheduler::Work::Verdict`]).
//!
//! ```
//! use hump::design::verdict::{checks, VerdictSettings};
//! let s = VerdictSettings::default();
//! let c = checks(&hump::profile::preset("standard")?, &s).unwrap();
//! assert!(c.rules.iter().all(|r| r.set == "uk" && r.passed));
//! # Ok::<(), hump::Error>(())
//! ```

use serde::{Deserialize, Serialize};

use super::Vehicles;
use crate::metrics::Evaluator;
use crate::profile::Profile;
use crate::verdict::comfort_speed::{
    comfort_speed, ComfortMeasure, ComfortSpeedOptions, DEFAULT_MTVV_MS2, DEFAULT_PEAK_SEAT_G,
};
use crate::verdict::delay::{self, DelayInput, DelayReport};
use crate::verdict::geometry::{measure, Geometry};
use crate::verdict::rules::{self, RuleParams, RuleResult, RuleSet};
use crate::verdict::tolerance::{
    ToleranceOptions, ToleranceReport, ToleranceRun, ToleranceSample, MAX_SAMPLES,
};

/// The presets the panel gives an emergency delay for.
pub const EMERGENCY_PRESETS: [&str; 2] = ["ambulance", "fire-engine"];

/// Most humps in a series.
pub const MAX_COUNT: usize = 1000;

/// The panel's settings (user units: g, km/h, m).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VerdictSettings {
    /// Rule-set ids checked ([`set_choices`]; default `["uk"]`).
    pub rule_sets: Vec<String>,
    /// The comfort measure of the comfort-limited speed (default the peak seat acceleration;
    /// or the ISO 2631-1 MTVV, as `hump check --comfort-measure`).
    pub comfort_measure: ComfortMeasure,
    /// Threshold on the peak seat acceleration, g, in (0, 10] (default
    /// [`DEFAULT_PEAK_SEAT_G`], the verdict's sourced default).
    pub comfort_limit_g: f64,
    /// Threshold on the MTVV, m/s², in (0, 50] (default [`DEFAULT_MTVV_MS2`]). Each measure
    /// keeps its own threshold, so switching back and forth loses neither.
    pub comfort_limit_mtvv_ms2: f64,
    /// Approach speed of the emergency delay, km/h (default 50).
    pub approach_kmh: f64,
    /// Distance between successive humps' leading edges, m (None: one hump).
    pub spacing_m: Option<f64>,
    /// Number of humps at that spacing (default 1).
    pub count: usize,
    /// The construction tolerance run's settings.
    pub tolerance: ToleranceSettings,
}

/// The construction tolerance run's settings (user units: mm, m), as `hump tolerance`'s flags.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ToleranceSettings {
    /// Crest height tolerance ±, mm, in [0, 100] (default 10).
    pub height_tol_mm: f64,
    /// Length tolerance ±, m, in [0, 10] (default 0.1).
    pub length_tol_m: f64,
    /// Built humps drawn, 1 to [`MAX_SAMPLES`] (default 500).
    pub samples: usize,
    /// Seed of the draws, 0 to 2⁵³ (a number box holds no more exactly; default 1).
    pub seed: u64,
}

impl Default for ToleranceSettings {
    fn default() -> Self {
        let d = ToleranceOptions::default();
        ToleranceSettings {
            height_tol_mm: 1000.0 * d.height_tol_m,
            length_tol_m: d.length_tol_m,
            samples: d.samples,
            seed: d.seed,
        }
    }
}

/// Largest seed the page takes (2⁵³: the largest integer a JS number holds exactly).
pub const MAX_SEED: u64 = 1 << 53;

impl ToleranceSettings {
    /// Checks every setting; the message names it (the tolerances against the hump's own
    /// height and length are checked when a run starts, [`ToleranceStepper::new`]).
    pub fn validate(&self) -> Result<(), String> {
        if !(self.height_tol_mm.is_finite() && (0.0..=100.0).contains(&self.height_tol_mm)) {
            return Err(format!(
                "height tolerance must be a number in [0, 100] mm (got {})",
                self.height_tol_mm
            ));
        }
        if !(self.length_tol_m.is_finite() && (0.0..=10.0).contains(&self.length_tol_m)) {
            return Err(format!(
                "length tolerance must be a number in [0, 10] m (got {})",
                self.length_tol_m
            ));
        }
        if !(1..=MAX_SAMPLES).contains(&self.samples) {
            return Err(format!(
                "samples must be a whole number from 1 to {MAX_SAMPLES} (got {})",
                self.samples
            ));
        }
        if self.seed > MAX_SEED {
            return Err(format!(
                "seed must be a whole number from 0 to {MAX_SEED} (got {})",
                self.seed
            ));
        }
        Ok(())
    }
}

impl Default for VerdictSettings {
    fn default() -> Self {
        VerdictSettings {
            rule_sets: vec!["uk".into()],
            comfort_measure: ComfortMeasure::PeakSeat,
            comfort_limit_g: DEFAULT_PEAK_SEAT_G,
            comfort_limit_mtvv_ms2: DEFAULT_MTVV_MS2,
            approach_kmh: 50.0,
            spacing_m: None,
            count: 1,
            tolerance: ToleranceSettings::default(),
        }
    }
}

/// The rule sets the panel offers (id, title): every set of the core that needs no
/// parameter (`dk` needs the user's limits and is left to `hump check`).
pub fn set_choices() -> Vec<(String, String)> {
    rules::rule_sets(&RuleParams::default())
        .into_iter()
        .map(|s| (s.id, s.title))
        .collect()
}

impl VerdictSettings {
    /// Checks every setting; the message names it.
    pub fn validate(&self) -> Result<(), String> {
        let choices = set_choices();
        for id in &self.rule_sets {
            if !choices.iter().any(|(c, _)| c == id) {
                let ids: Vec<&str> = choices.iter().map(|(c, _)| c.as_str()).collect();
                return Err(format!(
                    "unknown rule set `{id}` (sets: {})",
                    ids.join(", ")
                ));
            }
        }
        if !(self.comfort_limit_g.is_finite()
            && self.comfort_limit_g > 0.0
            && self.comfort_limit_g <= 10.0)
        {
            return Err(format!(
                "comfort threshold must be a number in (0, 10] g (got {})",
                self.comfort_limit_g
            ));
        }
        if !(self.comfort_limit_mtvv_ms2.is_finite()
            && self.comfort_limit_mtvv_ms2 > 0.0
            && self.comfort_limit_mtvv_ms2 <= 50.0)
        {
            return Err(format!(
                "MTVV comfort threshold must be a number in (0, 50] m/s² (got {})",
                self.comfort_limit_mtvv_ms2
            ));
        }
        if !(self.approach_kmh.is_finite() && self.approach_kmh > 0.0 && self.approach_kmh <= 200.0)
        {
            return Err(format!(
                "approach speed must be a number in (0, 200] km/h (got {})",
                self.approach_kmh
            ));
        }
        if let Some(s) = self.spacing_m {
            if !(s.is_finite() && s > 0.0 && s <= 10_000.0) {
                return Err(format!(
                    "hump spacing must be a number in (0, 10000] m (got {s})"
                ));
            }
        }
        if !(1..=MAX_COUNT).contains(&self.count) {
            return Err(format!(
                "number of humps must be 1 to {MAX_COUNT} (got {})",
                self.count
            ));
        }
        self.tolerance.validate()
    }

    /// The comfort-limited speed's options: the chosen measure within its threshold.
    pub fn comfort_options(&self) -> ComfortSpeedOptions {
        ComfortSpeedOptions {
            threshold_ms2: match self.comfort_measure {
                ComfortMeasure::PeakSeat => self.comfort_limit_g * crate::G,
                ComfortMeasure::Mtvv => self.comfort_limit_mtvv_ms2,
            },
            ..ComfortSpeedOptions::for_measure(self.comfort_measure)
        }
    }

    /// The threshold as the page shows it: the number, its unit and the measure's words.
    pub fn comfort_threshold(&self) -> (f64, &'static str, &'static str) {
        match self.comfort_measure {
            ComfortMeasure::PeakSeat => (self.comfort_limit_g, "g", "peak seat acceleration"),
            ComfortMeasure::Mtvv => (self.comfort_limit_mtvv_ms2, "m/s²", "ISO 2631-1 MTVV"),
        }
    }
}

/// The cheap part of the verdict: the geometry and each chosen rule's outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct Checks {
    /// The profile's measured geometry.
    pub geometry: Geometry,
    /// Every rule of the chosen sets, in set order.
    pub rules: Vec<RuleResult>,
}

impl Checks {
    /// How many rules pass.
    pub fn passed(&self) -> usize {
        self.rules.iter().filter(|r| r.passed).count()
    }
}

/// Measures `profile` and checks the chosen rule sets (none chosen: no rules).
pub fn checks(profile: &Profile, settings: &VerdictSettings) -> Result<Checks, String> {
    let geometry = measure(profile).map_err(|e| format!("geometry: {e}"))?;
    let rules = if settings.rule_sets.is_empty() {
        Vec::new()
    } else {
        let sets = rules::select(&settings.rule_sets.join(","), &RuleParams::default())
            .map_err(|e| e.to_string())?;
        // The offered sets are geometric: no test car is needed.
        let mut no_car = |_v: f64| -> crate::Result<f64> {
            Err(crate::Error::invalid(
                "rules",
                f64::NAN,
                "an acceleration rule is not offered in the page",
            ))
        };
        rules::evaluate(&sets, &geometry, &mut no_car).map_err(|e| e.to_string())?
    };
    Ok(Checks { geometry, rules })
}

/// One lane's costly part of the verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct LaneVerdict {
    /// Comfort-limited crossing speed, km/h (None: within the threshold up to 150 km/h).
    pub comfort_kmh: Option<f64>,
    /// The emergency delay, for an emergency preset ([`EMERGENCY_PRESETS`]).
    pub delay: Option<LaneDelay>,
}

/// The emergency delay of a lane.
#[derive(Clone, Debug, PartialEq)]
pub struct LaneDelay {
    /// The crossing speed used, km/h (the comfort-limited speed, or the approach speed when
    /// that is within the threshold).
    pub crossing_kmh: f64,
    /// Braking and acceleration used, m/s², and their source.
    pub decel_ms2: f64,
    /// Acceleration, m/s².
    pub accel_ms2: f64,
    /// Where the rates come from.
    pub source: &'static str,
    /// The delay model's result.
    pub report: DelayReport,
}

/// Whether `preset` gets an emergency delay.
pub fn is_emergency(preset: &str) -> bool {
    EMERGENCY_PRESETS.contains(&preset)
}

/// The comfort-limited speed of the lane's vehicle (`ev`, picked as `preset`) on `profile`, and
/// its emergency delay when `preset` is an emergency vehicle (as `hump delay`: brake to the
/// comfort-limited speed, cross for the hump's length plus the wheelbase, accelerate back).
pub fn lane_verdict(
    ev: &Evaluator,
    preset: &str,
    profile: &Profile,
    settings: &VerdictSettings,
) -> Result<LaneVerdict, String> {
    settings.validate()?;
    let comfort_kmh =
        comfort_speed(ev, profile, &settings.comfort_options()).map_err(|e| e.to_string())?;
    let delay = if is_emergency(preset) {
        let class = delay::class_of(preset);
        let approach = settings.approach_kmh;
        let crossing_kmh = comfort_kmh.map_or(approach, |v| v.min(approach));
        let effective = profile.length() + ev.state_space().wheelbase;
        let count = settings.count;
        let input = DelayInput {
            approach_ms: crate::kmh_to_ms(approach),
            crossing_ms: crate::kmh_to_ms(crossing_kmh),
            decel_ms2: class.decel_ms2,
            accel_ms2: class.accel_ms2,
            effective_length_m: effective,
            spacing_m: if count > 1 { settings.spacing_m } else { None },
            count,
        };
        let report = delay::delay(&input).map_err(|e| format!("emergency delay: {e}"))?;
        Some(LaneDelay {
            crossing_kmh,
            decel_ms2: class.decel_ms2,
            accel_ms2: class.accel_ms2,
            source: class.source,
            report,
        })
    } else {
        None
    };
    Ok(LaneVerdict { comfort_kmh, delay })
}

/// Everything a construction tolerance run depends on, taken from the design when it starts
/// (the page's worker gets it; the page keeps it to tell when a result no longer matches).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ToleranceJob {
    /// The designed hump (as drawn: the Monte Carlo varies it, tire enveloping aside).
    pub profile: Profile,
    /// The two lanes' vehicles.
    pub vehicles: Vehicles,
    /// The rule sets whose pass rates are counted.
    pub rule_sets: Vec<String>,
    /// The comfort-limited speed's measure and threshold.
    pub comfort: ComfortSpeedOptions,
    /// The run's settings.
    pub tolerance: ToleranceSettings,
}

impl ToleranceJob {
    /// The job of the design's current state.
    pub fn of(profile: &Profile, vehicles: &Vehicles, settings: &VerdictSettings) -> ToleranceJob {
        ToleranceJob {
            profile: profile.clone(),
            vehicles: vehicles.clone(),
            rule_sets: settings.rule_sets.clone(),
            comfort: settings.comfort_options(),
            tolerance: settings.tolerance.clone(),
        }
    }

    /// What differs between this job and `now` (empty: the same), in words for the page.
    pub fn changes(&self, now: &ToleranceJob) -> Vec<&'static str> {
        let mut c = Vec::new();
        if self.profile != now.profile {
            c.push("the hump");
        }
        if self.vehicles != now.vehicles {
            c.push("the vehicles");
        }
        if self.rule_sets != now.rule_sets {
            c.push("the rule sets");
        }
        if self.comfort != now.comfort {
            c.push("the comfort measure or threshold");
        }
        if self.tolerance != now.tolerance {
            c.push("the tolerance settings");
        }
        c
    }

    /// The core's options: as `hump tolerance` with these flags (the comfort-limited speed
    /// bisected to 0.1 km/h, the smooth error the core's default).
    pub fn options(&self) -> ToleranceOptions {
        let t = &self.tolerance;
        ToleranceOptions {
            height_tol_m: t.height_tol_mm / 1000.0,
            length_tol_m: t.length_tol_m,
            samples: t.samples,
            seed: t.seed,
            comfort: ComfortSpeedOptions {
                tol_kmh: 0.1,
                ..self.comfort.clone()
            },
            ..ToleranceOptions::default()
        }
    }
}

/// A construction tolerance run stepped in time slices (the page's worker runs one slice,
/// then hears its messages): owns what [`ToleranceRun`] borrows and the samples done so far.
///
/// ```
/// use hump::design::{verdict::{ToleranceJob, ToleranceStepper, VerdictSettings}, Vehicles};
/// let mut s = VerdictSettings::default();
/// s.tolerance.samples = 4;
/// let job = ToleranceJob::of(&hump::profile::preset("case1")?, &Vehicles::default(), &s);
/// let mut run = ToleranceStepper::new(&job).unwrap();
/// let mut clock = 0.0;
/// while !run.finished() {
///     run.step(50.0, &mut || { clock += 1.0; clock }).unwrap();
/// }
/// assert_eq!(run.report().unwrap().samples, 4);
/// # Ok::<(), hump::Error>(())
/// ```
pub struct ToleranceStepper {
    profile: Profile,
    evaluators: Vec<Evaluator>,
    sets: Vec<RuleSet>,
    options: ToleranceOptions,
    done: Vec<ToleranceSample>,
}

impl ToleranceStepper {
    /// Builds the vehicles and the rule sets and checks the run (a tolerance as large as the
    /// hump's height or length is refused here, with a message naming it).
    pub fn new(job: &ToleranceJob) -> Result<ToleranceStepper, String> {
        job.tolerance.validate()?;
        let evaluators = job
            .vehicles
            .0
            .iter()
            .map(|lane| {
                Evaluator::new(&lane.vehicle)
                    .map(|e| e.named(lane.label()))
                    .map_err(|e| format!("{}: {e}", lane.label()))
            })
            .collect::<Result<Vec<_>, String>>()?;
        let sets = if job.rule_sets.is_empty() {
            Vec::new()
        } else {
            rules::select(&job.rule_sets.join(","), &RuleParams::default())
                .map_err(|e| e.to_string())?
        };
        let options = job.options();
        ToleranceRun::new(&job.profile, &evaluators, &sets, options.clone())
            .map_err(|e| e.to_string())?;
        Ok(ToleranceStepper {
            profile: job.profile.clone(),
            evaluators,
            sets,
            options,
            done: Vec::new(),
        })
    }

    fn run(&self) -> Result<ToleranceRun<'_>, String> {
        ToleranceRun::new(
            &self.profile,
            &self.evaluators,
            &self.sets,
            self.options.clone(),
        )
        .map_err(|e| e.to_string())
    }

    /// Samples drawn so far.
    pub fn done(&self) -> usize {
        self.done.len()
    }

    /// Samples of the whole run.
    pub fn total(&self) -> usize {
        self.options.samples
    }

    /// Whether every sample is drawn.
    pub fn finished(&self) -> bool {
        self.done() >= self.total()
    }

    /// Draws samples, one at a time, until `budget_ms` have gone by on `now` (at least one;
    /// none once finished).
    pub fn step(&mut self, budget_ms: f64, now: &mut dyn FnMut() -> f64) -> Result<(), String> {
        if self.finished() {
            return Ok(());
        }
        let run = self.run()?;
        let t0 = now();
        let mut drawn = Vec::new();
        let mut i = self.done.len();
        while i < self.options.samples {
            drawn.extend(
                run.samples(i..i + 1)
                    .map_err(|e| format!("sample {}: {e}", i + 1))?,
            );
            i += 1;
            if now() - t0 >= budget_ms {
                break;
            }
        }
        drop(run);
        self.done.extend(drawn);
        Ok(())
    }

    /// The spread of the samples drawn so far (None before the first).
    pub fn report(&self) -> Option<ToleranceReport> {
        if self.done.is_empty() {
            return None;
        }
        self.run().ok().map(|r| r.summarize(&self.done))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Vehicle;
    use crate::profile::preset;

    #[test]
    fn uk_checks_follow_the_height() {
        let s = VerdictSettings::default();
        let ok = checks(&preset("standard").unwrap(), &s).unwrap();
        assert_eq!(ok.rules.len(), 4);
        assert_eq!(ok.passed(), 4);
        let tall = Profile::Sinusoidal {
            length_m: 3.7,
            height_m: 0.12,
        };
        let c = checks(&tall, &s).unwrap();
        let h = c.rules.iter().find(|r| r.id == "height-max").unwrap();
        assert!(!h.passed && (h.value - 120.0).abs() < 1e-6 && h.unit == "mm");
        let none = VerdictSettings {
            rule_sets: Vec::new(),
            ..s
        };
        assert!(checks(&tall, &none).unwrap().rules.is_empty());
    }

    #[test]
    fn bad_settings_are_named() {
        let bad = |f: fn(&mut VerdictSettings), says: &str| {
            let mut s = VerdictSettings::default();
            f(&mut s);
            let e = s.validate().unwrap_err();
            assert!(e.contains(says), "{e}");
        };
        bad(|s| s.rule_sets = vec!["xx".into()], "unknown rule set `xx`");
        bad(|s| s.rule_sets = vec!["dk".into()], "unknown rule set `dk`");
        bad(|s| s.comfort_limit_g = f64::NAN, "comfort threshold");
        bad(|s| s.comfort_limit_mtvv_ms2 = 0.0, "MTVV comfort threshold");
        bad(|s| s.approach_kmh = 0.0, "approach speed");
        bad(|s| s.spacing_m = Some(-1.0), "spacing");
        bad(|s| s.count = 0, "number of humps");
        assert!(set_choices().iter().any(|(id, _)| id == "nl-30"));
    }

    #[test]
    fn a_stepped_tolerance_run_is_the_cores_run_and_names_what_changed() {
        let hump = preset("case1").unwrap();
        let mut s = VerdictSettings::default();
        s.tolerance.samples = 7;
        s.tolerance.seed = 3;
        let vehicles = Vehicles::default();
        let job = ToleranceJob::of(&hump, &vehicles, &s);
        let mut run = ToleranceStepper::new(&job).unwrap();
        assert_eq!((run.done(), run.total()), (0, 7));
        assert!(run.report().is_none());
        // A clock that moves 10 ms per call, read at the start and after each sample: a 25 ms
        // budget is spent after the third (at 40 ms, 30 after the start).
        let mut t = 0.0;
        let mut clock = || {
            t += 10.0;
            t
        };
        run.step(25.0, &mut clock).unwrap();
        assert_eq!(run.done(), 3);
        while !run.finished() {
            run.step(25.0, &mut clock).unwrap();
        }
        assert_eq!(run.done(), 7);
        let stepped = run.report().unwrap();
        // The same as the core's run on all threads at once.
        let evals: Vec<Evaluator> = vehicles
            .0
            .iter()
            .map(|l| Evaluator::new(&l.vehicle).unwrap().named(l.label()))
            .collect();
        let sets = rules::select("uk", &RuleParams::default()).unwrap();
        let whole = ToleranceRun::new(&hump, &evals, &sets, job.options())
            .unwrap()
            .run(2)
            .unwrap();
        assert_eq!(stepped, whole);
        assert_eq!(stepped.vehicles, vec!["car", "truck"]);
        assert_eq!(stepped.pass_rate.len(), 4);
        // What changed is named.
        assert!(job.changes(&job).is_empty());
        let mut other = s.clone();
        other.tolerance.seed = 4;
        other.comfort_measure = ComfortMeasure::Mtvv;
        let taller = Profile::Sinusoidal {
            length_m: 3.7,
            height_m: 0.1,
        };
        assert_eq!(
            job.changes(&ToleranceJob::of(&taller, &vehicles, &other)),
            vec![
                "the hump",
                "the comfort measure or threshold",
                "the tolerance settings"
            ]
        );
        // A tolerance as large as the hump is refused, naming it.
        let mut big = s.clone();
        big.tolerance.height_tol_mm = 99.0;
        let e = ToleranceStepper::new(&ToleranceJob::of(&hump, &vehicles, &big))
            .err()
            .unwrap();
        assert!(e.contains("height tolerance"), "{e}");
    }

    #[test]
    fn tolerance_settings_defaults_and_bad_values() {
        let d = ToleranceSettings::default();
        assert_eq!(
            (d.height_tol_mm, d.length_tol_m, d.samples, d.seed),
            (10.0, 0.1, 500, 1)
        );
        let bad = |f: fn(&mut ToleranceSettings), says: &str| {
            let mut s = VerdictSettings::default();
            f(&mut s.tolerance);
            let e = s.validate().unwrap_err();
            assert!(e.contains(says), "{e}");
        };
        bad(|t| t.height_tol_mm = -1.0, "height tolerance");
        bad(|t| t.length_tol_m = f64::NAN, "length tolerance");
        bad(|t| t.samples = 0, "samples");
        bad(|t| t.seed = MAX_SEED + 1, "seed");
    }

    #[test]
    fn the_mtvv_measure_has_its_own_threshold_and_gives_the_cores_speed() {
        let d = VerdictSettings::default();
        assert_eq!(d.comfort_measure, ComfortMeasure::PeakSeat);
        assert_eq!(d.comfort_limit_mtvv_ms2, DEFAULT_MTVV_MS2);
        assert_eq!(d.comfort_options(), ComfortSpeedOptions::default());
        assert_eq!(d.comfort_threshold(), (0.5, "g", "peak seat acceleration"));
        let m = VerdictSettings {
            comfort_measure: ComfortMeasure::Mtvv,
            comfort_limit_mtvv_ms2: 1.6,
            ..d
        };
        let o = m.comfort_options();
        assert_eq!(o.measure, ComfortMeasure::Mtvv);
        assert_eq!(o.threshold_ms2, 1.6);
        assert_eq!(o.grid_kmh, ComfortSpeedOptions::default().grid_kmh);
        assert_eq!(m.comfort_threshold().1, "m/s²");
        let hump = preset("standard").unwrap();
        let car = Evaluator::new(&Vehicle::preset("car").unwrap()).unwrap();
        let v = lane_verdict(&car, "car", &hump, &m).unwrap();
        assert_eq!(v.comfort_kmh, comfort_speed(&car, &hump, &o).unwrap());
    }

    #[test]
    fn lanes_get_the_comfort_speed_and_emergency_presets_the_delay() {
        let hump = preset("standard").unwrap();
        let s = VerdictSettings::default();
        let car = Evaluator::new(&Vehicle::preset("car").unwrap()).unwrap();
        let v = lane_verdict(&car, "car", &hump, &s).unwrap();
        let expected = comfort_speed(&car, &hump, &s.comfort_options()).unwrap();
        assert_eq!(v.comfort_kmh, expected);
        assert!(v.delay.is_none());
        let fire = Evaluator::new(&Vehicle::preset("fire-engine").unwrap()).unwrap();
        let series = VerdictSettings {
            spacing_m: Some(80.0),
            count: 3,
            ..s.clone()
        };
        let one = lane_verdict(&fire, "fire-engine", &hump, &s).unwrap();
        let three = lane_verdict(&fire, "fire-engine", &hump, &series).unwrap();
        let (d1, d3) = (one.delay.unwrap(), three.delay.unwrap());
        assert!(d1.report.delay_s > 0.0);
        assert!((d1.report.total_delay_s - d1.report.delay_s).abs() < 1e-9);
        assert!(d3.report.total_delay_s > d3.report.delay_s);
        assert_eq!(d1.accel_ms2, 0.62);
        // As `hump delay` computes it.
        let vc = d1.crossing_kmh;
        let by_hand = delay::delay(&DelayInput {
            approach_ms: crate::kmh_to_ms(50.0),
            crossing_ms: crate::kmh_to_ms(vc),
            decel_ms2: 3.0,
            accel_ms2: 0.62,
            effective_length_m: hump.length() + fire.state_space().wheelbase,
            spacing_m: None,
            count: 1,
        })
        .unwrap();
        assert_eq!(d1.report, by_hand);
    }
}
