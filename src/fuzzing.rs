//! The entry points of the fuzz targets: each takes arbitrary bytes, feeds them to one parser
//! that reads outside data (and, where cheap, to what uses its result), and checks the
//! result's invariants. None may panic on any input; a panic is a bug. The libFuzzer targets
//! (`fuzz/fuzz_targets/*.rs`, run by `scripts/fuzz.sh`) and the regression replay
//! (`tests/fuzz_regressions.rs`, part of `cargo test`) call these same functions, so a crash
//! the fuzzer found stays fixed without libFuzzer. `docs/reliability.md` has the figures.
//!
//! ```
//! hump::fuzzing::profile_json(br#"{"kind": "sinusoidal", "length_m": 3.7, "height_m": 0.075}"#);
//! hump::fuzzing::profile_json(b"\xff not json");
//! ```

use std::sync::OnceLock;

use crate::calibrate::Record;
use crate::design::optimize::{OptimizeSettings, PanelInput};
use crate::design::Design;
use crate::metrics::Evaluator;
use crate::model::Vehicle;
use crate::optim::saved::{RunState, SavedRun};
use crate::optim::{Problem, Sphere};
use crate::profile::gauge::{self, LengthUnit};
use crate::profile::{fit, Profile};

/// A fuzz entry: takes any bytes, panics only on a bug.
pub type Entry = fn(&[u8]);

/// Every target: its name (the fuzz binary's and the corpus directory's) and its entry.
pub const TARGETS: &[(&str, Entry)] = &[
    ("gauge_text", gauge_text),
    ("profile_json", profile_json),
    ("vehicle_json", vehicle_json),
    ("design_link", design_link),
    ("saved_run", saved_run),
    ("optimizer_settings", optimizer_settings),
    ("parse_then_evaluate", parse_then_evaluate),
    ("measured_record", measured_record),
];

fn text(data: &[u8]) -> std::borrow::Cow<'_, str> {
    String::from_utf8_lossy(data)
}

/// Pasted string-gauge readings. The first byte picks the unit, y0 and the spacing (as the
/// page's and the CLI's options would), the second the fits' degree and terms; the rest is the
/// pasted text. Accepted readings become a profile whose statistics are computed, and are fitted.
pub fn gauge_text(data: &[u8]) {
    let (opts, fits, rest) = match data {
        [a, b, rest @ ..] => (*a, *b, rest),
        _ => (0, 0, data),
    };
    let unit = [LengthUnit::Mm, LengthUnit::Cm, LengthUnit::M][(opts % 3) as usize];
    let y0 = match (opts / 3) % 4 {
        0 => None,
        1 => Some(0.0),
        2 => Some(80.0),
        _ => Some(f64::from(opts) * 1e3),
    };
    let spacing_m = match (opts / 12) % 4 {
        0 => None,
        1 => Some(0.1),
        2 => Some(1e-9),
        _ => Some(f64::from(fits) * 10.0),
    };
    let Ok(readings) = gauge::parse(&text(rest), unit, y0, spacing_m) else {
        return;
    };
    assert_eq!(readings.x_m.len(), readings.y_m.len());
    let Ok(profile) = readings.to_profile() else {
        return;
    };
    check_profile(&profile);
    let h = readings.heights();
    let degree = usize::from(fits % 16);
    let terms = usize::from(fits / 16) + 1;
    for f in [
        fit::polynomial(&readings.x_m, &h, degree),
        fit::fourier(&readings.x_m, &h, terms),
    ]
    .into_iter()
    .flatten()
    {
        assert!(f.rms_residual_m.is_finite() && f.max_residual_m.is_finite());
        f.profile.validate().expect("a fitted profile validates");
    }
}

/// A profile read as JSON (a CLI `--profile` file, the page's JSON upload): accepted profiles
/// give finite statistics and round-trip through JSON exactly.
pub fn profile_json(data: &[u8]) {
    let Ok(profile) = Profile::from_json(&text(data)) else {
        return;
    };
    check_profile(&profile);
    let back = Profile::from_json(&profile.to_json()).expect("a written profile reads back");
    assert_eq!(back, profile);
}

fn check_profile(profile: &Profile) {
    let stats = profile.stats();
    assert!(stats.height_m.is_finite(), "height of {profile:?}");
    assert!(stats.max_slope.is_finite(), "slope of {profile:?}");
    assert!(stats.area_m2.is_finite(), "area of {profile:?}");
    let _ = profile.describe();
}

/// A vehicle read as JSON (a CLI vehicle file, the page's editor and upload): accepted
/// vehicles round-trip and assemble into a model with natural frequencies.
pub fn vehicle_json(data: &[u8]) {
    let Ok(vehicle) = Vehicle::from_json(&text(data)) else {
        return;
    };
    let back = Vehicle::from_json(&vehicle.to_json()).expect("a written vehicle reads back");
    assert_eq!(back, vehicle);
    if let Ok(model) = vehicle.build() {
        let _ = model.modes();
    }
}

/// The page's link (`#d=` + base64url of the design's JSON; the prefix is added when the
/// input lacks it) and the design JSON itself (storage, upload): an accepted design
/// round-trips through the link.
pub fn design_link(data: &[u8]) {
    let text = text(data);
    let hash = if text.starts_with("#d=") {
        text.to_string()
    } else {
        format!("#d={text}")
    };
    for design in [
        Design::from_hash(&hash).ok().flatten(),
        Design::from_json(&text).ok(),
    ]
    .into_iter()
    .flatten()
    {
        let back = Design::from_hash(&design.to_hash())
            .expect("a written link reads back")
            .expect("a written link holds a design");
        assert_eq!(back, design);
    }
}

/// A saved optimizer run (the CLI's `--resume` file, the page's stored run): an accepted run
/// reports, gives its best point and advances two generations on a cheap problem over the same
/// bounds (the hump problem is the same code path with a costlier objective).
pub fn saved_run(data: &[u8]) {
    let Ok(mut run) = SavedRun::from_json(&text(data)) else {
        return;
    };
    let _ = run.report();
    let _ = run.history();
    let _ = run.finished();
    let _ = run.best();
    let bounds = match &run.run {
        RunState::Ga { state, .. } => state.bounds.clone(),
        RunState::De { state, .. } => state.bounds.clone(),
    };
    let centre = bounds.iter().map(|(lo, hi)| 0.5 * (lo + hi)).collect();
    let problem = Sphere::new(bounds, centre);
    assert_eq!(problem.bounds().len(), run.problem.terms + 1);
    run.set_max_generations(run.generation().saturating_add(2));
    for _ in 0..2 {
        if run.finished() || run.step(&problem).is_err() {
            break;
        }
    }
    let text = serde_json::to_string(&run).expect("a run serialises");
    SavedRun::from_json(&text).expect("a written run reads back");
}

/// The optimize panel: its settings as a design keeps them (JSON), or, when the input is not
/// such JSON, the form as typed (one field a line, in the order of [`PanelInput`]'s fields).
/// Accepted settings make a run plan whose problem validates.
pub fn optimizer_settings(data: &[u8]) {
    let input = match serde_json::from_slice::<OptimizeSettings>(data) {
        Ok(settings) => {
            if settings.validate().is_err() {
                return;
            }
            PanelInput::from(&settings)
        }
        Err(_) => {
            let text = text(data);
            let mut lines = text.split('\n').map(str::to_string);
            let mut next = || lines.next().unwrap_or_default();
            PanelInput {
                case: next(),
                custom_weights: next(),
                algorithm: next(),
                population: next(),
                generations: next(),
                ggap: next(),
                preci: next(),
                f: next(),
                cr: next(),
                no_dip: next() == "1",
                envelope: next() == "1",
                min_length_m: next(),
                min_liftoff_car_kmh: next(),
                min_liftoff_truck_kmh: next(),
                seed: next(),
            }
        }
    };
    let _ = input.generation_limit();
    if let Ok(settings) = input.settings(None) {
        settings
            .validate()
            .expect("settings the form accepts validate");
    }
    if let Ok(plan) = input.plan(30.0, 0.6 * crate::G) {
        plan.problem.validate().expect("a plan's problem validates");
    }
}

/// The whole path of a crossing: the first byte picks a vehicle preset, the second a speed
/// (1–200 km/h); the rest is a profile JSON. An accepted profile is crossed once (the closed
/// form or the general engine, whichever the designer would use) and the report's figures
/// are finite.
pub fn parse_then_evaluate(data: &[u8]) {
    let (pick, speed, rest) = match data {
        [a, b, rest @ ..] => (*a, *b, rest),
        _ => return,
    };
    let Ok(profile) = Profile::from_json(&text(rest)) else {
        return;
    };
    let presets = crate::model::presets::preset_names();
    let name = presets[usize::from(pick) % presets.len()];
    let vehicle = Vehicle::preset(name).expect("a preset exists");
    let evaluator = Evaluator::new(&vehicle).expect("a preset assembles");
    let speed_kmh = 1.0 + f64::from(speed) * 199.0 / 255.0;
    if let Ok(seat) = evaluator.peak_seat(&profile, speed_kmh) {
        assert!(
            seat.is_finite(),
            "seat acceleration {seat} of {profile:?} at {speed_kmh}"
        );
    }
}

/// A measured crossing as CSV (`hump calibrate --measured`, the page's calibrate section): an
/// accepted record has strictly increasing times within their bounds and one value a time in
/// every channel. A record that validates is then aligned, as the calibration aligns it,
/// with the car's crossing of the standard hump at 30 km/h (the offset search over the whole
/// record): the offset is finite and so is every residual.
pub fn measured_record(data: &[u8]) {
    let Ok(record) = Record::from_csv(&text(data), "record") else {
        return;
    };
    assert!(record.t_s.windows(2).all(|w| w[0] < w[1]), "{record:?}");
    assert!(record
        .t_s
        .iter()
        .all(|t| crate::bounds::RECORD_TIME_S.contains(*t)));
    assert!(!record.channels.is_empty());
    assert!(record
        .channels
        .iter()
        .all(|(_, v)| v.len() == record.t_s.len() && v.iter().all(|x| x.is_finite())));
    assert!(crate::bounds::RECORD_SPAN_S.contains(record.duration_s()));
    assert!(record.median_step_s() > 0.0);
    if record.validate("record").is_err() {
        return;
    }
    static CROSSING: OnceLock<(crate::sim::Crossing, f64)> = OnceLock::new();
    let (crossing, span_s) = CROSSING.get_or_init(|| {
        let car = Vehicle::preset("car").expect("the car preset");
        let evaluator = Evaluator::new(&car).expect("the car assembles");
        let profile = crate::profile::preset("standard").expect("the standard hump");
        let crossing = evaluator
            .crossing(&profile, 30.0)
            .expect("the car crosses the standard hump");
        let span_s = (profile.length() + evaluator.model().wheelbase()) / crate::kmh_to_ms(30.0);
        (crossing, span_s)
    });
    let (offset, residuals) = crate::calibrate::align(&record, crossing, *span_s, None);
    assert!(offset.is_finite(), "offset {offset} of {record:?}");
    assert_eq!(residuals.len(), record.t_s.len() * record.channels.len());
    assert!(
        residuals.iter().all(|r| r.is_finite()),
        "residuals of {record:?}"
    );
}
