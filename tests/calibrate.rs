//! `hump calibrate` (issue 13 section 1) end to end and through the library: each target kind
//! alone recovers the parameters that made it, checked against an independent computation;
//! a synthetic record (a known vehicle, noise, an unknown time offset) recovers the
//! identifiable parameters and names the one it cannot see; bad input is refused with a
//! message.

#[path = "shared/cli.rs"]
mod cli;

use cli::*;
use hump::calibrate::{Calibration, CalibrationRun, CalibrationSettings, Target, TargetKind};
use hump::metrics::{EvalOptions, Evaluator};
use hump::model::Vehicle;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};

fn car() -> Vehicle {
    Vehicle::preset("car").unwrap()
}

fn small() -> CalibrationSettings {
    CalibrationSettings {
        population: 10,
        generations: 8,
        polish_iterations: 80,
        ..CalibrationSettings::default()
    }
}

fn run_to_end(cal: &Calibration, seed: u64) -> CalibrationRun {
    let mut run = CalibrationRun::start(cal, seed).unwrap();
    let mut steps = 0;
    while !run.finished() {
        run.step(cal).unwrap();
        steps += 1;
        assert!(steps < 10_000, "the run does not finish");
    }
    run
}

/// Smallest singular value of K − ω²M relative to ‖K‖: zero (to rounding) exactly at a
/// natural frequency. An independent check of the fitted frequencies (no eigen-solver).
fn det_residual(v: &Vehicle, hz: f64) -> f64 {
    let m = v.build().unwrap();
    let w2 = (2.0 * std::f64::consts::PI * hz).powi(2);
    let k = &m.asm.stiffness;
    let a = DMatrix::from_fn(k.nrows(), k.ncols(), |i, j| {
        k[(i, j)] - if i == j { w2 * m.asm.mass[i] } else { 0.0 }
    });
    let sv = a.singular_values();
    sv.min() / k.norm()
}

#[test]
fn modes_alone_recover_two_stiffnesses() {
    let truth = car()
        .with("k_sf", 21_000.0)
        .unwrap()
        .with("k_sr", 26_000.0)
        .unwrap();
    let f = truth.build().unwrap().modes().unwrap().frequencies_hz;
    let cal = Calibration::new(
        car(),
        &[("k_sf".into(), None), ("k_sr".into(), None)],
        vec![Target::new(TargetKind::Modes {
            hz: f[..2].to_vec(),
        })],
        small(),
    )
    .unwrap()
    .with_threads(2);
    let run = run_to_end(&cal, 5);
    let r = cal.report(&run.best_x(&cal)).unwrap();
    let ksf = r.vehicle.get("k_sf").unwrap();
    let ksr = r.vehicle.get("k_sr").unwrap();
    assert!((ksf / 21_000.0 - 1.0).abs() < 2e-3, "k_sf {ksf}");
    assert!((ksr / 26_000.0 - 1.0).abs() < 2e-3, "k_sr {ksr}");
    // The fitted vehicle's frequencies are natural frequencies of its M, K: det(K − ω²M) = 0.
    let fitted: Vec<f64> = r.targets[0]["fitted"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for (fi, ti) in fitted.iter().zip(&f) {
        assert!((fi / ti - 1.0).abs() < 1e-4, "{fi} vs {ti}");
        assert!(
            det_residual(&r.vehicle, *fi) < 1e-9,
            "{fi} Hz is not a root"
        );
        // A frequency 1 % off is not a root (the check can fail).
        assert!(det_residual(&r.vehicle, fi * 1.01) > 1e-6);
    }
    assert!(
        r.identifiability.not_pinned.is_empty(),
        "{:?}",
        r.identifiability
    );
    assert!(r.parameters.iter().all(|p| p.pinned));
}

#[test]
fn same_seed_same_run_on_any_number_of_threads() {
    let target = vec![Target::new(TargetKind::Modes {
        hz: vec![1.05, 1.3],
    })];
    let free = [("k_sf".to_string(), None), ("m_b".to_string(), None)];
    let settings = CalibrationSettings {
        polish_iterations: 10,
        ..small()
    };
    let a = Calibration::new(car(), &free, target.clone(), settings.clone()).unwrap();
    let b = a.clone().with_threads(3);
    let ra = run_to_end(&a, 11);
    let rb = run_to_end(&b, 11);
    assert_eq!(ra, rb);
    // Steps do not make it worse.
    assert!(ra.history.windows(2).all(|w| w[1] <= w[0]));
}

#[test]
fn liftoff_alone_recovers_the_body_mass() {
    // On the standard hump the car's lift-off speed rises steadily with its body mass (on
    // case1 it does not: the rear tire's smallest load grazes zero from 90 to 103 km/h, so
    // the lift-off speed jumps with small changes; docs/calibrate.md).
    let hump = hump::profile::preset("standard").unwrap();
    let grid: Vec<f64> = (1..=40).map(|i| 5.0 * i as f64).collect();
    let truth = car().with("m_b", 760.0).unwrap();
    let v_true = Evaluator::new(&truth)
        .unwrap()
        .liftoff_speed(&hump, &grid, 0.001)
        .unwrap()
        .unwrap();
    let cal = Calibration::new(
        car(),
        &[("m_b".into(), None)],
        vec![Target::new(TargetKind::Liftoff {
            profile_name: "standard".into(),
            profile: hump.clone(),
            kmh: v_true,
        })],
        CalibrationSettings {
            population: 6,
            generations: 6,
            polish_iterations: 40,
            liftoff_tol_kmh: 0.002,
            ..CalibrationSettings::default()
        },
    )
    .unwrap()
    .with_threads(2);
    let run = run_to_end(&cal, 2);
    let r = cal.report(&run.best_x(&cal)).unwrap();
    let fitted = r.targets[0]["fitted"].as_f64().unwrap();
    assert!((fitted - v_true).abs() < 0.05, "{fitted} vs {v_true}");
    let m = r.vehicle.get("m_b").unwrap();
    assert!((m / 760.0 - 1.0).abs() < 0.005, "m_b {m}");
    assert!(r.parameters[0].pinned, "{:?}", r.parameters);
    // Independent check: the general engine (no closed form) finds the same lift-off speed.
    let general = Evaluator::with_options(
        r.vehicle.build().unwrap(),
        EvalOptions {
            closed_form: false,
            ..EvalOptions::default()
        },
    )
    .unwrap()
    .liftoff_speed(&hump, &grid, 0.01)
    .unwrap()
    .unwrap();
    assert!(
        (general - v_true).abs() < 0.3,
        "general engine {general} vs {v_true}"
    );
}

/// A record of `truth` crossing `profile` at `kmh`: seat and body accelerations on a 2 ms
/// grid, `lead_s` of rest before the hump, Gaussian noise of `noise` × each channel's RMS
/// (seeded), and the logger's clock starting at `clock0_s`.
fn synthetic_record(
    truth: &Vehicle,
    profile: &str,
    kmh: f64,
    lead_s: f64,
    clock0_s: f64,
    noise: f64,
) -> String {
    let eval = Evaluator::new(truth).unwrap();
    let c = eval
        .crossing(&hump::profile::preset(profile).unwrap(), kmh)
        .unwrap();
    let t_end = c.t[c.t.len() - 1];
    let dt = 0.002;
    let n = ((lead_s + t_end) / dt) as usize;
    let chans = [hump::sim::probe::SEAT_ACC, hump::sim::probe::BODY_ACC];
    let interp = |p: usize, t: f64| -> f64 {
        if t < 0.0 {
            return 0.0;
        }
        let y = c.probe(p);
        let j = c.t.partition_point(|&x| x <= t).clamp(1, c.t.len() - 1);
        let w = (t - c.t[j - 1]) / (c.t[j] - c.t[j - 1]);
        y[j - 1] + w.clamp(0.0, 1.0) * (y[j] - y[j - 1])
    };
    let rms: Vec<f64> = chans
        .iter()
        .map(|&p| {
            let y = c.probe(p);
            (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt()
        })
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
    let mut gauss = || {
        // Box–Muller.
        let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-12), rng.random());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    let mut out = String::from("t_s,seat_acc_ms2,body_acc_ms2\n");
    for i in 0..n {
        let t = i as f64 * dt - lead_s;
        let a = interp(chans[0], t) + noise * rms[0] * gauss();
        let b = interp(chans[1], t) + noise * rms[1] * gauss();
        out.push_str(&format!("{:.6},{a:.6},{b:.6}\n", t + lead_s + clock0_s));
    }
    out
}

#[test]
fn synthetic_record_recovers_the_front_suspension_and_its_offset() {
    let truth = car()
        .with("k_sf", 21_000.0)
        .unwrap()
        .with("c_sf", 1_900.0)
        .unwrap();
    let csv = synthetic_record(&truth, "standard", 30.0, 0.6, 12.345, 0.02);
    let file = temp_file("crossing.csv", &csv);
    let out_file = file.with_file_name("calibrated.json");
    let v = ok_json(&[
        "calibrate",
        "--vehicle",
        "car",
        "--free",
        "k_sf,c_sf,h_gc",
        "--measured",
        path_str(&file),
        "--profile",
        "standard",
        "--speed",
        "30",
        "--population",
        "10",
        "--generations",
        "8",
        "--polish",
        "80",
        "--threads",
        "2",
        "--output",
        path_str(&out_file),
        "--json",
    ]);
    for key in ["vehicle", "targets", "misfit"] {
        assert!(!v[key].is_null(), "{key}: {v}");
    }
    let t = &array(&v, "targets")[0];
    assert_eq!(t["kind"], "measured");
    assert!(t["measured"]["peak_seat_acc_ms2"].is_number(), "{t}");
    assert!(t["fitted"]["peak_seat_acc_ms2"].is_number(), "{t}");
    let ksf = num(&v["vehicle"]["k_sf"]);
    let csf = num(&v["vehicle"]["c_sf"]);
    assert!((ksf / 21_000.0 - 1.0).abs() < 0.03, "k_sf {ksf}");
    assert!((csf / 1_900.0 - 1.0).abs() < 0.05, "c_sf {csf}");
    // The front wheel reached the hump 0.6 s into the record, at 12.945 s on its clock.
    let offset = num(&t["fitted"]["offset_s"]);
    assert!((offset - 12.945).abs() < 0.004, "offset {offset}");
    // The residual is the noise: 2 % of each channel's RMS.
    let nrmse = num(&t["fitted"]["nrmse"]);
    assert!(nrmse < 0.06, "nrmse {nrmse}");
    // The underbody clearance does not change an acceleration: not pinned, and said so.
    let not_pinned: Vec<&str> = array(&v["identifiability"], "not_pinned")
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    assert_eq!(not_pinned, vec!["h_gc"]);
    // A record the fit reproduces gets no warning about it.
    let warnings = array(&v, "warnings");
    assert!(
        !warnings
            .iter()
            .any(|w| w.as_str().unwrap().contains("does not reproduce")),
        "{warnings:?}"
    );
    // The written vehicle is a --vehicle file.
    let modes = ok_json(&["modes", "--vehicle", path_str(&out_file), "--json"]);
    assert!(modes.is_object(), "{modes}");
}

#[test]
fn text_output_lists_targets_parameters_and_the_vehicle() {
    let out = ok(&[
        "calibrate",
        "--vehicle",
        "car",
        "--free",
        "k_sf,k_sr,i_b",
        "--modes",
        "1.05",
        "--population",
        "6",
        "--generations",
        "3",
        "--polish",
        "20",
    ]);
    for s in [
        "Targets",
        "modes",
        "Misfit",
        "k_sf",
        "Identifiability",
        "not pinned down",
        "\"kind\": \"car\"",
    ] {
        assert!(out.contains(s), "missing {s}: {out}");
    }
}

#[test]
fn ga_search_works_too() {
    let v = ok_json(&[
        "calibrate",
        "--vehicle",
        "truck",
        "--free",
        "k_sf",
        "--modes",
        "1.0",
        "--algorithm",
        "ga",
        "--population",
        "8",
        "--generations",
        "5",
        "--polish",
        "40",
        "--json",
    ]);
    let f = num(&array(&v["targets"][0], "fitted")[0]);
    assert!((f - 1.0).abs() < 1e-3, "{f}");
}

// ---------------------------------------------------------------- bad input

#[test]
fn bad_input_is_refused_with_a_message() {
    let base = ["calibrate", "--vehicle", "car", "--modes", "1.1"];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        fails(&a)
    };
    let e = with(&["--free", "k_zz"]);
    assert!(
        e.contains("unknown parameter `k_zz`") && e.contains("k_sf"),
        "{e}"
    );
    let e = with(&["--free", "k_cf"]);
    assert!(e.contains("unknown parameter `k_cf`"), "{e}");
    let e = with(&["--free", "seat_bump"]);
    assert!(e.contains("not in the linear model"), "{e}");
    let e = with(&["--free", "k_sf", "--bounds", "k_sf:20000:30000"]);
    assert!(e.contains("exclude the start value 17000"), "{e}");
    let e = with(&["--free", "k_sf", "--bounds", "k_sr:20000:30000"]);
    assert!(e.contains("not among the --free"), "{e}");
    let e = with(&["--free", "k_sf", "--bounds", "k_sf:30000:10000"]);
    assert!(e.contains("lower < upper"), "{e}");
    let e = with(&["--free", "c_tf"]);
    assert!(e.contains("start value is 0"), "{e}");
    let e = with(&["--free", "k_sf", "--bounds", "k_sf:-5:30000"]);
    assert!(e.contains("bounds of k_sf"), "{e}");
    let e = fails(&["calibrate", "--vehicle", "car", "--free", "k_sf"]);
    assert!(e.contains("no target"), "{e}");
    let e = fails(&[
        "calibrate",
        "--vehicle",
        "car",
        "--free",
        "k_sf",
        "--liftoff",
        "case1",
    ]);
    assert!(e.contains("PROFILE:KMH"), "{e}");
    let e = fails(&[
        "calibrate",
        "--vehicle",
        "car",
        "--free",
        "k_sf",
        "--liftoff",
        "nohump:50",
    ]);
    assert!(e.contains("nohump"), "{e}");
    let e = fails(&[
        "calibrate",
        "--vehicle",
        "car",
        "--free",
        "k_sf",
        "--modes",
        "1,2,3,4,5,6",
    ]);
    assert!(e.contains("1 to 5 frequencies"), "{e}");

    // A CSV without a time column.
    let no_t = temp_file("no-time.csv", "time,seat_acc_ms2\n0,0\n0.1,1\n");
    let rec = |p: &std::path::Path| {
        fails(&[
            "calibrate",
            "--vehicle",
            "car",
            "--free",
            "k_sf",
            "--measured",
            path_str(p),
            "--profile",
            "standard",
            "--speed",
            "30",
        ])
    };
    let e = rec(&no_t);
    assert!(
        e.contains("no time column") && e.contains("no-time.csv"),
        "{e}"
    );
    // A record too short to cover the crossing: 3.7 m + 2.8 m at 30 km/h take 0.78 s.
    let mut short = String::from("t_s,seat_acc_ms2\n");
    for i in 0..100 {
        short.push_str(&format!(
            "{},{}\n",
            i as f64 * 0.005,
            (i as f64 * 0.1).sin()
        ));
    }
    let e = rec(&temp_file("short.csv", &short));
    assert!(
        e.contains("too short to cover the crossing") && e.contains("0.780 s"),
        "{e}"
    );
    // --measured without its --speed.
    let e = fails(&[
        "calibrate",
        "--vehicle",
        "car",
        "--free",
        "k_sf",
        "--measured",
        path_str(&no_t),
        "--profile",
        "standard",
    ]);
    assert!(e.contains("as many --profile and --speed"), "{e}");
}

// ---------------------------------------------------------------- the paper's vehicles

/// Lift-off speed (km/h) of a preset on a preset hump: grid 5..200 by 5, bisection to 0.01.
fn liftoff(vehicle: &str, hump: &str) -> f64 {
    let grid: Vec<f64> = (1..=40).map(|i| 5.0 * i as f64).collect();
    Evaluator::new(&Vehicle::preset(vehicle).unwrap())
        .unwrap()
        .liftoff_speed(&hump::profile::preset(hump).unwrap(), &grid, 0.01)
        .unwrap()
        .unwrap_or(f64::INFINITY)
}

#[test]
fn paper_truck_meets_table_5_within_2_kmh() {
    for (hump, paper) in [("case1", 52.0), ("case2", 51.0), ("case3", 101.0)] {
        let v = liftoff("paper-truck", hump);
        assert!(
            (v - paper).abs() <= 2.0,
            "{hump}: {v} km/h vs the paper's {paper}"
        );
    }
}

#[test]
fn paper_car_meets_case_iii_and_misses_i_and_ii_as_documented() {
    // docs/paper-vehicles.md: Case III within 2 km/h; Cases I and II 2.9 and 2.6 km/h off (no
    // car in the stated ranges was found meeting all three), in the paper's order (II < I < III).
    let [v1, v2, v3] = ["case1", "case2", "case3"].map(|h| liftoff("paper-car", h));
    assert!((v3 - 83.0).abs() <= 2.0, "case3 {v3}");
    assert!(
        (v1 - 55.1).abs() < 0.1 && (v2 - 53.6).abs() < 0.1,
        "{v1} {v2}"
    );
    assert!(v2 < v1 && v1 < v3);
    // Every calibrated value is inside the bounds its standing states.
    let preset = hump::model::presets::find("paper-car").unwrap();
    for info in preset.vehicle.parameters() {
        let s = preset.standing(info.key);
        assert!(!s.is_empty(), "{}", info.key);
        if let Some(b) = s.split("bounds ").nth(1) {
            let range = b.split_whitespace().next().unwrap();
            let (lo, hi) = range.split_once('–').unwrap();
            let v = preset.vehicle.get(info.key).unwrap();
            let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
            assert!(v >= lo && v <= hi, "{} = {v} outside {lo}–{hi}", info.key);
        }
    }
}

#[test]
fn a_parameter_fitted_at_zero_still_gets_a_sensitivity() {
    // The car's rear tire damping starts at 0 (its lower bound): the Jacobian steps one-sided
    // by 1 % of the range instead of a relative step of 0, and the damping is seen.
    let v = ok_json(&[
        "calibrate",
        "--vehicle",
        "car",
        "--free",
        "c_tr",
        "--bounds",
        "c_tr:0:2000",
        "--liftoff",
        "standard:78.4",
        "--population",
        "4",
        "--generations",
        "0",
        "--polish",
        "0",
        "--json",
    ]);
    let p = &array(&v, "parameters")[0];
    assert_eq!(num(&p["fitted"]), 0.0, "{p}");
    assert!(num(&p["sensitivity_10pct"]) > 0.0, "{p}");
}

#[test]
fn the_paper_vehicles_brake_and_accelerate_as_their_classes() {
    use hump::verdict::delay::class_of;
    assert_eq!(class_of("paper-truck").class, class_of("truck").class);
    assert_eq!(class_of("paper-car").class, class_of("car").class);
}

/// The record of a crossing of the standard hump fitted as if it had crossed the Case I hump:
/// no vehicle reproduces it, and the report says so (text and JSON), as it says which
/// parameter ended at a bound.
#[test]
fn a_record_fitted_over_the_wrong_hump_is_flagged() {
    let csv = synthetic_record(&car(), "standard", 30.0, 0.5, 0.0, 0.02);
    let file = temp_file("wrong-hump.csv", &csv);
    let args = [
        "calibrate",
        "--vehicle",
        "car",
        "--free",
        "k_sf,c_sf",
        "--measured",
        path_str(&file),
        "--profile",
        "case1",
        "--speed",
        "30",
        "--population",
        "8",
        "--generations",
        "4",
        "--polish",
        "20",
        "--threads",
        "2",
    ];
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = ok_json(&with_json);
    let nrmse = num(&array(&v, "targets")[0]["fitted"]["nrmse"]);
    assert!(nrmse > hump::calibrate::POOR_FIT_NRMSE, "nrmse {nrmse}");
    let warnings: Vec<&str> = array(&v, "warnings")
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("does not reproduce") && w.contains("crossed case1 at 30 km/h")),
        "{warnings:?}"
    );
    let text = ok(&args);
    assert!(
        text.contains("Warnings:\n- The fit does not reproduce"),
        "{text}"
    );
}
