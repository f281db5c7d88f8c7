//! Issue 14: every physical input has a documented range (`hump::bounds`, docs/reliability.md);
//! a value outside is refused with a message naming the field, the value and the range, in the
//! core's parsers (so in the CLI and the page alike); and every accepted input finishes in
//! bounded time (asserted on step counts, never on the clock).

#[path = "shared/cli.rs"]
mod cli;

use hump::bounds::{self, Bound};
use hump::design::Design;
use hump::error::Error;
use hump::metrics::{speed_grid, Evaluator};
use hump::model::Vehicle;
use hump::optim::de::DeSettings;
use hump::optim::ga::GaSettings;
use hump::optim::objective::HumpSettings;
use hump::optim::saved::SavedRun;
use hump::profile::gauge::{self, LengthUnit};
use hump::profile::{fit, Profile, Ramp};
use hump::sim::{planned_steps, simulate, SimOptions};

/// The error is an invalid parameter naming `field`; its message names the field, the value
/// and the range.
#[track_caller]
fn refused<T: std::fmt::Debug>(result: hump::Result<T>, field: &str, range: &str) -> String {
    let e = result.expect_err("expected a refusal");
    let msg = e.to_string();
    match &e {
        Error::InvalidParameter { field: f, .. } => assert_eq!(f, field, "{msg}"),
        other => panic!("expected an invalid parameter `{field}`, got {other:?}"),
    }
    assert!(msg.contains(range), "`{msg}` lacks the range `{range}`");
    msg
}

#[test]
fn every_bound_refuses_outside_and_accepts_its_ends() {
    let all: &[(&str, Bound)] = &[
        ("SPEED_KMH", bounds::SPEED_KMH),
        ("SPEED_STEP_KMH", bounds::SPEED_STEP_KMH),
        ("SPEED_COUNT", bounds::SPEED_COUNT),
        ("HUMP_LENGTH_M", bounds::HUMP_LENGTH_M),
        ("HUMP_HEIGHT_M", bounds::HUMP_HEIGHT_M),
        ("HEIGHT_M", bounds::HEIGHT_M),
        ("POLYNOMIAL_TERM_M", bounds::POLYNOMIAL_TERM_M),
        ("RAMP_LENGTH_M", bounds::RAMP_LENGTH_M),
        ("PLATEAU_LENGTH_M", bounds::PLATEAU_LENGTH_M),
        ("FOURIER_TERMS", bounds::FOURIER_TERMS),
        ("POLYNOMIAL_DEGREE", bounds::POLYNOMIAL_DEGREE),
        ("GAUGE_READINGS", bounds::GAUGE_READINGS),
        ("SAMPLE_POINTS", bounds::SAMPLE_POINTS),
        ("SAMPLED_LENGTH_M", bounds::SAMPLED_LENGTH_M),
        ("SAMPLE_SPACING_M", bounds::SAMPLE_SPACING_M),
        ("GAUGE_SPACING_M", bounds::GAUGE_SPACING_M),
        ("MASS_KG", bounds::MASS_KG),
        ("INERTIA_KGM2", bounds::INERTIA_KGM2),
        ("STIFFNESS_N_M", bounds::STIFFNESS_N_M),
        ("DAMPING_NS_M", bounds::DAMPING_NS_M),
        ("VEHICLE_LENGTH_M", bounds::VEHICLE_LENGTH_M),
        ("VEHICLE_OFFSET_M", bounds::VEHICLE_OFFSET_M),
        ("TRAVEL_M", bounds::TRAVEL_M),
        ("CLEARANCE_M", bounds::CLEARANCE_M),
        ("TIRE_RADIUS_M", bounds::TIRE_RADIUS_M),
        ("CONTACT_LENGTH_M", bounds::CONTACT_LENGTH_M),
        ("POPULATION", bounds::POPULATION),
        ("GENERATIONS", bounds::GENERATIONS),
        ("WEIGHT", bounds::WEIGHT),
        ("ACCELERATION_MS2", bounds::ACCELERATION_MS2),
        ("DESIRED_G", bounds::DESIRED_G),
        ("EXAGGERATION", bounds::EXAGGERATION),
        ("PINNED_DESIGNS", bounds::PINNED_DESIGNS),
        ("MAX_STEP_S", bounds::MAX_STEP_S),
        ("STEPS_PER_HUMP", bounds::STEPS_PER_HUMP),
        ("SIMULATED_TIME_S", bounds::SIMULATED_TIME_S),
    ];
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/reliability.md"))
        .expect("docs/reliability.md");
    for (name, b) in all {
        assert!(b.min < b.max, "{name}");
        assert!(
            b.check(name, b.min).is_ok() && b.check(name, b.max).is_ok(),
            "{name}"
        );
        let below = b.min - (1e-6 * b.max.abs()).max(1e-9);
        let above = b.max + (1e-6 * b.max.abs()).max(1e-9);
        for v in [below, above, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let msg = b.check("field", v).unwrap_err().to_string();
            assert!(msg.starts_with("`field` = "), "{name}: {msg}");
            assert!(
                msg.contains(&format!("between {} and {}", b.min, b.max)),
                "{name}: {msg}"
            );
        }
        // docs/reliability.md documents every range, by its name.
        assert!(
            doc.contains(&format!("`{name}`")),
            "docs/reliability.md lacks `{name}`"
        );
    }
}

// --- the three absurd inputs ----------------------------------------------------------

#[test]
fn a_crawl_is_refused_by_the_cli_before_it_starts() {
    let err = cli::fails(&[
        "simulate",
        "--vehicle",
        "car",
        "--profile",
        "standard",
        "--speed",
        "0.0001",
    ]);
    assert!(err.contains("speed") && err.contains("0.0001"), "{err}");
    assert!(err.contains("between 1 and 200 km/h"), "{err}");
}

#[test]
fn a_hump_a_million_kilometres_long_is_refused() {
    let err = cli::fails(&[
        "simulate",
        "--vehicle",
        "car",
        "--fourier",
        "0.05",
        "--length",
        "1e9",
        "--speed",
        "30",
    ]);
    assert!(
        err.contains("length_m") && err.contains("1000000000"),
        "{err}"
    );
    assert!(err.contains("between 0.05 and 50 m"), "{err}");
    refused(
        Profile::Sinusoidal {
            length_m: 1e9,
            height_m: 0.075,
        }
        .validate(),
        "length_m",
        "between 0.05 and 50 m",
    );
}

#[test]
fn huge_coefficients_are_refused() {
    for c in ["1e300", "10"] {
        let err = cli::fails(&[
            "sweep",
            "--vehicle",
            "truck",
            "--fourier",
            c,
            "--length",
            "4",
            "--speeds",
            "5:60:5",
        ]);
        assert!(err.contains("coefficients_m[0]"), "{err}");
        assert!(err.contains("between -0.5 and 0.5 m"), "{err}");
    }
}

// --- profiles ---------------------------------------------------------------------------------

#[test]
fn profile_fields_out_of_range_are_refused() {
    let cases: Vec<(Profile, &str, &str)> = vec![
        (
            Profile::Fourier {
                coefficients_m: vec![0.05, 0.6],
                length_m: 4.0,
            },
            "coefficients_m[1]",
            "between -0.5 and 0.5 m",
        ),
        (
            Profile::Fourier {
                coefficients_m: vec![0.001; 201],
                length_m: 4.0,
            },
            "coefficients_m (terms)",
            "between 1 and 200",
        ),
        (
            Profile::Fourier {
                coefficients_m: vec![0.05],
                length_m: 0.01,
            },
            "length_m",
            "between 0.05 and 50 m",
        ),
        (
            Profile::Parabolic {
                length_m: 4.0,
                height_m: 0.7,
            },
            "height_m",
            "between 0.0001 and 0.5 m",
        ),
        (
            Profile::CircularArc {
                length_m: 60.0,
                height_m: 0.1,
            },
            "length_m",
            "between 0.05 and 50 m",
        ),
        (
            Profile::FlatTop {
                height_m: 0.1,
                ramp_length_m: 30.0,
                plateau_length_m: 1.0,
                ramp: Ramp::Linear,
            },
            "ramp_length_m",
            "between 0.01 and 25 m",
        ),
        (
            Profile::FlatTop {
                height_m: 0.1,
                ramp_length_m: 10.0,
                plateau_length_m: 40.0,
                ramp: Ramp::Linear,
            },
            "length (2 ramp_length_m + plateau_length_m)",
            "between 0.05 and 50 m",
        ),
        (
            Profile::Polynomial {
                coefficients: vec![0.0; 14],
                length_m: 4.0,
            },
            "coefficients (degree)",
            "between 0 and 12",
        ),
        (
            Profile::Polynomial {
                coefficients: vec![0.0, 1e300],
                length_m: 4.0,
            },
            "coefficients[1] · length_m^1",
            "between -100 and 100 m",
        ),
        (
            Profile::Polynomial {
                coefficients: vec![0.0, 1.0],
                length_m: 4.0,
            },
            "height at x = 0.515625 m",
            "between -0.5 and 0.5 m",
        ),
        (
            Profile::Sampled {
                x_m: vec![0.0, 1.0, 2.0],
                h_m: vec![0.0, 0.9, 0.0],
            },
            "h_m[1]",
            "between -0.5 and 0.5 m",
        ),
        (
            Profile::Sampled {
                x_m: vec![0.0, 1e-300, 1.0],
                h_m: vec![0.0, 0.1, 0.0],
            },
            "x_m[1] − x_m[0]",
            "between 0.000001 and 54 m",
        ),
        (
            Profile::Sampled {
                x_m: vec![0.0, 100.0],
                h_m: vec![0.0, 0.0],
            },
            "x_m[1] (the length)",
            "between 0.05 and 54 m",
        ),
        (
            Profile::Sampled {
                x_m: (0..500_000).map(|i| i as f64 * 1e-4).collect(),
                h_m: vec![0.0; 500_000],
            },
            "x_m (points)",
            "between 2 and 400001",
        ),
    ];
    for (p, field, range) in cases {
        let text = p.to_json();
        refused(p.validate(), field, range);
        // The JSON reader (CLI files, the page's upload) refuses it the same way.
        refused(Profile::from_json(&text), field, range);
    }
}

#[test]
fn a_link_with_an_absurd_profile_or_speed_is_refused() {
    let d = Design {
        profile: Profile::Fourier {
            coefficients_m: vec![1e300],
            length_m: 4.0,
        },
        ..Design::default()
    };
    let err = Design::from_hash(&d.to_hash()).unwrap_err();
    assert!(
        err.contains("coefficients_m[0]") && err.contains("between -0.5 and 0.5 m"),
        "{err}"
    );
    let mut d = Design::default();
    d.settings.crossing_kmh = 0.0001;
    let err = Design::from_json(&d.to_json()).unwrap_err();
    assert!(
        err.contains("crossing speed") && err.contains("between 1 and 200 km/h"),
        "{err}"
    );
    let mut d = Design::default();
    d.pinned = vec![d.profile.clone(); 17];
    let err = Design::from_json(&d.to_json()).unwrap_err();
    assert!(
        err.contains("pinned designs") && err.contains("between 0 and 16"),
        "{err}"
    );
}

// --- gauge readings and fits ------------------------------------------------------------------

#[test]
fn gauge_spacing_and_reading_count_are_bounded() {
    let err = gauge::parse("80, 60, 40, 60, 80", LengthUnit::Mm, None, Some(1e-9)).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("spacing 1e-9 m") && msg.contains("between 0.001 and 10 m"),
        "{msg}"
    );
    let many = vec!["80"; 20_001].join("\n");
    let msg = gauge::parse(&many, LengthUnit::Mm, None, Some(0.001))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("20001 readings") && msg.contains("between 3 and 20000"),
        "{msg}"
    );
    // Readings of a hump 2 m high: the heights' range is the profile's.
    let r = gauge::parse("0, -2000, 0", LengthUnit::Mm, None, Some(0.5)).unwrap();
    refused(r.to_profile(), "h_m[1]", "between -0.5 and 0.5 m");
}

#[test]
fn fit_degree_and_terms_are_bounded() {
    let x: Vec<f64> = (0..=40).map(|i| i as f64 * 0.1).collect();
    let h: Vec<f64> = x.iter().map(|x| 0.01 * x * (4.0 - x)).collect();
    refused(fit::polynomial(&x, &h, 13), "degree", "between 0 and 12");
    refused(fit::fourier(&x, &h, 201), "terms", "between 1 and 200");
    assert!(fit::polynomial(&x, &h, 12).is_ok());
}

// --- vehicles ---------------------------------------------------------------------------------

#[test]
fn vehicle_values_out_of_range_are_refused() {
    let car = Vehicle::preset("car").unwrap();
    for (key, value, range) in [
        ("m_b", 1e9, "between 1 and 100000 kg"),
        ("m_s", 0.001, "between 1 and 100000 kg"),
        ("i_b", 1e12, "between 0.01 and 10000000 kg·m²"),
        ("k_tf", 1e12, "between 100 and 1000000000 N/m"),
        ("c_sf", 1e9, "between 0 and 10000000 N·s/m"),
        ("b1", 100.0, "between 0.01 and 20 m"),
        ("b3", -50.0, "between -20 and 20 m"),
        ("seat_bump", 5.0, "between 0.001 and 1 m"),
        ("h_gc", 10.0, "between 0.01 and 2 m"),
        ("tire_radius", 0.01, "between 0.1 and 2 m"),
        ("contact_length", 3.0, "between 0.01 and 1 m"),
    ] {
        refused(car.with(key, value), key, range);
        let mut json: serde_json::Value = serde_json::from_str(&car.to_json()).unwrap();
        json[key] = serde_json::json!(value);
        refused(Vehicle::from_json(&json.to_string()), key, range);
    }
    for p in hump::model::presets() {
        p.vehicle
            .validate()
            .unwrap_or_else(|e| panic!("{}: {e}", p.name));
    }
}

// --- speeds, sweeps and the optimizer ---------------------------------------------------------

#[test]
fn speeds_and_speed_grids_are_bounded() {
    let car = Evaluator::new(&Vehicle::preset("car").unwrap()).unwrap();
    let standard = hump::profile::preset("standard").unwrap();
    for v in [0.0001, 0.5, 250.0, f64::NAN] {
        refused(
            car.peak_seat(&standard, v),
            "speed",
            "between 1 and 200 km/h",
        );
    }
    assert!(car.peak_seat(&standard, 1.0).is_ok());
    assert!(car.peak_seat(&standard, 200.0).is_ok());
    refused(
        speed_grid(0.001, 10.0, 1.0),
        "speeds.from",
        "between 1 and 200 km/h",
    );
    refused(
        speed_grid(5.0, 1000.0, 1.0),
        "speeds.to",
        "between 1 and 200 km/h",
    );
    refused(
        speed_grid(5.0, 60.0, 1e-6),
        "speeds.step",
        "between 0.01 and 199 km/h",
    );
    assert_eq!(speed_grid(1.0, 200.0, 0.01).unwrap().len(), 19_901);
}

#[test]
fn optimizer_settings_out_of_range_are_refused() {
    let d = HumpSettings::default();
    refused(
        HumpSettings {
            speeds_kmh: vec![30.0, 300.0],
            ..d.clone()
        }
        .validate(),
        "speeds_kmh[1]",
        "between 1 and 200 km/h",
    );
    refused(
        HumpSettings {
            coefficient_bound_m: 1e300,
            ..d.clone()
        }
        .validate(),
        "coefficient_bound_m",
        "between -0.5 and 0.5 m",
    );
    refused(
        HumpSettings {
            length_bounds_m: (0.5, 1e9),
            ..d.clone()
        }
        .validate(),
        "length_bounds_m.max",
        "between 0.05 and 50 m",
    );
    refused(
        HumpSettings {
            design_speed_kmh: 0.01,
            ..d.clone()
        }
        .validate(),
        "design_speed_kmh",
        "between 1 and 200 km/h",
    );
    refused(
        HumpSettings {
            desired_above_ms2: 1e300,
            ..d
        }
        .validate(),
        "desired_above_ms2",
        "between -100 and 100 m/s²",
    );
    refused(
        GaSettings {
            nind: 100_000,
            ..GaSettings::default()
        }
        .validate(),
        "nind",
        "between 2 and 1000",
    );
    refused(
        GaSettings {
            maxgen: 10_000_000,
            ..GaSettings::default()
        }
        .validate(),
        "maxgen",
        "between 0 and 100000",
    );
    refused(
        DeSettings {
            np: 5000,
            ..DeSettings::default()
        }
        .validate(),
        "np",
        "between 2 and 1000",
    );
}

#[test]
fn a_saved_run_that_does_not_fit_together_is_refused() {
    let p = hump::optim::Sphere::new(vec![(-0.2, 0.2), (0.5, 6.0)], vec![0.0, 3.0]);
    let hs = HumpSettings {
        terms: 1,
        ..HumpSettings::default()
    };
    let ga = GaSettings {
        nind: 4,
        maxgen: 2,
        preci: 8,
        ..GaSettings::default()
    };
    let run = SavedRun::new_ga(hs, ga, &p, 1).unwrap();
    let text = serde_json::to_string(&run).unwrap();
    assert_eq!(SavedRun::from_json(&text).unwrap(), run);
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["version"] = serde_json::json!(7);
    refused(SavedRun::from_json(&v.to_string()), "version", "must be 1");
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["problem"]["terms"] = serde_json::json!(2);
    let e = SavedRun::from_json(&v.to_string()).unwrap_err();
    assert!(matches!(e, Error::Optimizer { .. }), "{e}");
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["run"]["ga"]["state"]["population"][0] = serde_json::json!("0101");
    let e = SavedRun::from_json(&v.to_string()).unwrap_err();
    assert!(e.to_string().contains("4 chromosomes of 16 bits"), "{e}");
}

// --- bounded time -----------------------------------------------------------------------------

#[test]
fn the_slowest_crossing_of_the_longest_hump_is_bounded() {
    let opts = SimOptions::default();
    let truck = Vehicle::preset("truck").unwrap().build().unwrap();
    let wheelbase = truck.wheelbase();
    let slowest = bounds::SPEED_KMH.min / 3.6;
    let steps = planned_steps(bounds::HUMP_LENGTH_M.max, wheelbase, slowest, &opts);
    assert!(steps < 200_000.0, "{steps} steps");
    assert!(steps < bounds::MAX_SIMULATION_STEPS as f64);
    // The general engine takes no more steps than it planned.
    let hump = Profile::FlatTop {
        height_m: 0.075,
        ramp_length_m: 2.0,
        plateau_length_m: 46.0,
        ramp: Ramp::Parabolic,
    };
    let run = simulate(&truck, &hump, slowest, &opts).unwrap();
    assert!(
        run.t.len() as f64 <= steps + 1.0,
        "{} samples, {steps} planned",
        run.t.len()
    );
    assert!(
        run.t.len() as f64 > 0.5 * steps,
        "{} samples, {steps} planned",
        run.t.len()
    );
}

#[test]
fn a_simulation_longer_than_the_step_limit_is_refused_before_it_starts() {
    let car = Vehicle::preset("car").unwrap().build().unwrap();
    let opts = SimOptions {
        max_step_s: 1e-5,
        steps_per_hump: 100_000,
        ..SimOptions::default()
    };
    let hump = Profile::Sinusoidal {
        length_m: 50.0,
        height_m: 0.075,
    };
    let v = 1.0 / 3.6;
    let steps = planned_steps(50.0, car.wheelbase(), v, &opts);
    assert!(steps > bounds::MAX_SIMULATION_STEPS as f64, "{steps}");
    let msg = refused(
        simulate(&car, &hump, v, &opts),
        "simulation steps",
        "more than 2000000 steps",
    );
    assert!(msg.contains("1.000 km/h"), "{msg}");
    refused(
        simulate(
            &car,
            &hump,
            v,
            &SimOptions {
                max_step_s: 1e-9,
                ..SimOptions::default()
            },
        ),
        "max_step_s",
        "between 0.00001 and 0.01 s",
    );
}

#[test]
fn the_cli_holds_enveloping_sizes_to_a_tire_s() {
    for (flag, filter, value, range) in [
        ("--tire-radius", "disc", "5", "between 0.1 and 2 m"),
        (
            "--contact-length",
            "average",
            "0.001",
            "between 0.01 and 1 m",
        ),
    ] {
        let err = cli::fails(&[
            "simulate",
            "--vehicle",
            "car",
            "--profile",
            "standard",
            "--speed",
            "30",
            "--envelope",
            filter,
            flag,
            value,
        ]);
        assert!(err.contains(flag) && err.contains(range), "{err}");
    }
}
