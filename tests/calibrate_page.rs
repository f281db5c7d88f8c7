//! The page's calibration (issue 13 section 2) natively: the job and stepper the worker runs,
//! on a synthetic record made by a known vehicle, and the refusals the page shows.

use hump::calibrate::job::{simulated_csv, OVERLAY_POINTS};
use hump::calibrate::{CalibrationJob, CalibrationSettings, CalibrationStepper, Record};
use hump::model::Vehicle;
use hump::profile::preset;

fn job(free: &[&str], csv: &str) -> Result<CalibrationJob, hump::Error> {
    Ok(CalibrationJob {
        vehicle: Vehicle::preset("car")?,
        record_name: "pasted record".into(),
        record: Record::from_csv(csv, "pasted record")?,
        profile_name: "standard".into(),
        profile: preset("standard")?,
        kmh: 30.0,
        free: free.iter().map(|s| s.to_string()).collect(),
        settings: CalibrationSettings {
            population: 8,
            generations: 3,
            polish_iterations: 40,
            ..CalibrationSettings::default()
        },
        seed: 1,
    })
}

fn truth_csv() -> String {
    let truth = Vehicle::preset("car")
        .unwrap()
        .with("k_sf", 21_000.0)
        .unwrap();
    simulated_csv(&truth, &preset("standard").unwrap(), 30.0).unwrap()
}

#[test]
fn a_short_run_in_slices_fits_k_sf_and_reports_progress_with_the_overlay() {
    let csv = truth_csv();
    let j = job(&["k_sf"], &csv).unwrap();
    let mut s = CalibrationStepper::new(&j).unwrap();
    let first = s.progress().unwrap();
    assert_eq!(first.phase, "search");
    assert_eq!(first.generation, 0);
    assert_eq!(first.generations, 3);
    let o = &first.overlay;
    assert_eq!(o.channels.len(), 3);
    assert!(o.t_s.len() <= OVERLAY_POINTS && o.t_s.len() > 100);
    for v in o.measured.iter().chain(&o.fitted).chain(&o.start) {
        assert_eq!(v.len(), o.t_s.len());
    }
    let mut clock = 0.0;
    let mut phases = vec![];
    while !s.finished() {
        // One step per slice: the fake clock moves past the budget every step.
        s.step(1.0, &mut || {
            clock += 2.0;
            clock
        })
        .unwrap();
        let p = s.progress().unwrap();
        assert!(p.best_misfit <= p.start_misfit);
        phases.push(p.phase);
    }
    assert!(phases.iter().any(|p| p == "polish"), "{phases:?}");
    assert_eq!(phases.last().map(String::as_str), Some("done"));
    let last = s.progress().unwrap();
    assert!(
        last.best_misfit < 1e-3 * last.start_misfit,
        "{}",
        last.best_misfit
    );
    let k = last.best.get("k_sf").unwrap();
    assert!((k / 21_000.0 - 1.0).abs() < 0.01, "k_sf {k}");
    // The synthetic record starts when the front wheel reaches the hump.
    assert!(last.overlay.fitted_offset_s.abs() < 0.01);
    let r = s.report().unwrap();
    assert_eq!(r.parameters.len(), 1);
    assert!(r.parameters[0].pinned);
    assert_eq!(r.parameters[0].free.start, 17_000.0);
    // The report survives the trip through serde (the worker posts it).
    let back: hump::calibrate::CalibrationReport =
        serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
    assert_eq!(back.parameters, r.parameters);
}

#[test]
fn the_job_is_refused_with_the_cores_messages() {
    let csv = truth_csv();
    let e = CalibrationStepper::new(&job(&[], &csv).unwrap()).unwrap_err();
    assert!(e.contains("at least one parameter"), "{e}");
    let e = CalibrationStepper::new(&job(&["k_xx"], &csv).unwrap()).unwrap_err();
    assert!(e.contains("unknown parameter `k_xx`"), "{e}");
    // The first 0.2 s of the record: too short for the crossing at 30 km/h.
    let short: String = csv.lines().take(200).collect::<Vec<_>>().join("\n");
    let e = CalibrationStepper::new(&job(&["k_sf"], &short).unwrap()).unwrap_err();
    assert!(e.contains("too short to cover the crossing"), "{e}");
    let mut j = job(&["k_sf"], &csv).unwrap();
    j.seed = u64::MAX;
    let e = CalibrationStepper::new(&j).unwrap_err();
    assert!(e.contains("seed"), "{e}");
    let e = Record::from_csv("t_s,seat\n0,1\n", "pasted record").unwrap_err();
    assert!(e.to_string().contains("no acceleration column"), "{e}");
}
