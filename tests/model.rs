//! Vehicle assembly, presets, JSON and modes against REFERENCE_DATA.md and closed forms.

use approx::assert_relative_eq;
use hump::model::{HalfCar, HalfTruck, Vehicle};
use hump::Error;

/// The undamped natural frequencies docs/REFERENCE_DATA.md lists for each preset (rounded).
const FREQUENCIES_HZ: &[(&str, &[f64])] = &[
    ("car", &[1.00, 1.28, 4.25, 11.2, 11.7]),
    ("truck", &[1.07, 1.21, 1.35, 2.28, 3.10, 9.57, 10.2]),
    (
        "truck-estimate",
        &[1.32, 1.60, 1.86, 2.05, 2.63, 10.5, 11.6],
    ),
    ("bus", &[1.04, 1.17, 4.56, 9.21, 9.23]),
    ("bus-driver", &[1.02, 1.18, 1.34, 9.21, 9.23]),
    ("van", &[1.21, 1.44, 4.10, 9.95, 12.6]),
    ("ambulance", &[1.26, 1.53, 5.11, 10.2, 11.0]),
    ("fire-engine", &[1.28, 1.55, 1.73, 6.50, 7.32, 9.40, 9.67]),
    // The calibrated presets (docs/paper-vehicles.md).
    ("paper-car", &[1.354, 1.956, 4.317, 9.781, 11.37]),
    (
        "paper-truck",
        &[1.103, 1.242, 1.697, 2.284, 4.205, 8.655, 9.248],
    ),
];

#[test]
fn preset_frequencies_match_reference_data() {
    let names = hump::model::preset_names();
    assert_eq!(names.len(), FREQUENCIES_HZ.len(), "every preset is listed");
    for (name, want) in FREQUENCIES_HZ {
        let got = Vehicle::preset(name)
            .unwrap()
            .build()
            .unwrap()
            .modes()
            .unwrap()
            .frequencies_hz;
        assert_eq!(got.len(), want.len(), "{name}");
        for (f, r) in got.iter().zip(want.iter()) {
            assert!((f - r).abs() / r < 0.01, "{name}: {f} Hz vs {r} Hz");
        }
    }
}

#[test]
fn preset_frequencies_are_plausible_for_road_vehicles() {
    // REFERENCE_DATA.md 2b: body modes 0.9–2 Hz (comfort band of cars, the "road-friendly"
    // limit of heavy vehicles), wheel or axle hop 8–15 Hz, nothing above 15 Hz.
    for p in hump::model::presets() {
        if p.name == "truck-estimate" {
            continue; // kept to reproduce earlier figures, not as a plausible truck
        }
        let f = p.vehicle.build().unwrap().modes().unwrap().frequencies_hz;
        let n = f.len();
        assert!(
            (0.9..=2.0).contains(&f[0]),
            "{}: first mode {} Hz",
            p.name,
            f[0]
        );
        assert!(
            f[n - 2] >= 8.0 && f[n - 1] <= 15.0,
            "{}: hop modes {} and {} Hz",
            p.name,
            f[n - 2],
            f[n - 1]
        );
    }
}

#[test]
fn car_matrices_match_the_paper_appendix_form() {
    // The car's K from the paper's appendix, written out by hand.
    let c = HalfCar::default();
    let k = Vehicle::Car(c.clone()).build().unwrap().asm.stiffness;
    let e = [
        [c.k_d, -c.k_d, -c.k_d * c.b3, 0.0, 0.0],
        [
            -c.k_d,
            c.k_d + c.k_sf + c.k_sr,
            c.k_d * c.b3 + c.k_sf * c.b1 - c.k_sr * c.b2,
            -c.k_sf,
            -c.k_sr,
        ],
        [
            -c.k_d * c.b3,
            c.k_d * c.b3 + c.k_sf * c.b1 - c.k_sr * c.b2,
            c.k_d * c.b3 * c.b3 + c.k_sf * c.b1 * c.b1 + c.k_sr * c.b2 * c.b2,
            -c.k_sf * c.b1,
            c.k_sr * c.b2,
        ],
        [0.0, -c.k_sf, -c.k_sf * c.b1, c.k_sf + c.k_tf, 0.0],
        [0.0, -c.k_sr, c.k_sr * c.b2, 0.0, c.k_sr + c.k_tr],
    ];
    for i in 0..5 {
        for j in 0..5 {
            assert_relative_eq!(k[(i, j)], e[i][j], epsilon = 1e-9);
        }
    }
}

#[test]
fn static_loads_follow_the_lever_rule() {
    let c = HalfCar::default();
    let m = Vehicle::Car(c.clone()).build().unwrap();
    // Lever rule: body and seat loads shared by the axle distances; wheels on their own axle.
    let g = hump::G;
    let body_front = (c.m_b * c.b2 + c.m_s * (c.b2 + c.b3)) / (c.b1 + c.b2) * g;
    let total = m.weight_n();
    assert_relative_eq!(
        m.static_loads_n[0],
        body_front + c.m_wf * g,
        max_relative = 1e-9
    );
    assert_relative_eq!(
        m.static_loads_n.iter().sum::<f64>(),
        total,
        max_relative = 1e-12
    );
    let t = Vehicle::preset("truck").unwrap().build().unwrap();
    assert_relative_eq!(
        t.static_loads_n.iter().sum::<f64>(),
        t.weight_n(),
        max_relative = 1e-12
    );
    assert!(t.static_loads_n.iter().all(|&w| w > 0.0));
}

#[test]
fn json_round_trip_and_errors_name_the_key() {
    for name in hump::model::preset_names() {
        let v = Vehicle::preset(name).unwrap();
        let back = Vehicle::from_json(&v.to_json()).unwrap();
        assert_eq!(v, back);
    }
    let mut obj = Vehicle::preset("car").unwrap().to_value();
    obj["k_sf"] = serde_json::json!(-1.0);
    match Vehicle::from_value(&obj) {
        Err(Error::InvalidParameter { field, .. }) => assert_eq!(field, "k_sf"),
        other => panic!("{other:?}"),
    }
    obj["k_sf"] = serde_json::json!(1.0);
    obj["k_sff"] = serde_json::json!(1.0);
    assert!(
        matches!(Vehicle::from_value(&obj), Err(Error::UnknownKey { key, .. }) if key == "k_sff")
    );
    let mut obj = Vehicle::preset("truck").unwrap().to_value();
    obj.as_object_mut().unwrap().remove("e");
    assert!(matches!(Vehicle::from_value(&obj), Err(Error::MissingKey { key, .. }) if key == "e"));
    assert!(Vehicle::from_json("{\"kind\": \"car\", ").is_err());
    // MODEL.md 6's keys are required; the 14 travel-limit and tire keys are optional.
    assert_eq!((HalfTruck::REQUIRED, HalfTruck::KEYS.len()), (28, 42));
    assert_eq!((HalfCar::REQUIRED, HalfCar::KEYS.len()), (19, 33));
}

#[test]
fn an_old_vehicle_file_reads_with_its_kinds_travel_limits() {
    // A file of MODEL.md 6's keys only (as written before travel limits existed) reads, its
    // model values as given and the rest from the kind's primary preset.
    let old = Vehicle::preset("truck-estimate").unwrap();
    let mut obj = old.to_value();
    let m = obj.as_object_mut().unwrap();
    for key in &HalfTruck::KEYS[HalfTruck::REQUIRED..] {
        m.remove(*key);
    }
    let back = Vehicle::from_value(&obj).unwrap();
    assert_eq!(back, old, "truck-estimate's travel limits are the truck's");
    assert_eq!(
        hump::model::presets::matching(&back).map(|p| p.name),
        Some("truck-estimate")
    );
    // A file may name itself.
    let mut named = Vehicle::preset("bus").unwrap().to_value();
    named["name"] = serde_json::json!("my bus");
    assert!(Vehicle::from_value(&named).is_ok());
}

#[test]
fn documented_defaults_are_pinned() {
    // The car of REFERENCE_DATA.md 1 and the truck of 2a (Simeon et al. reduced).
    let c = HalfCar::default();
    let got = [
        c.m_b, c.i_b, c.m_wf, c.m_wr, c.k_sf, c.k_sr, c.c_sf, c.c_sr, c.k_tf, c.k_tr, c.b1, c.b2,
        c.m_s, c.k_d, c.c_d, c.b3, c.h_gc,
    ];
    let want = [
        690.0, 1222.0, 40.0, 45.0, 17e3, 22e3, 1500.0, 1500.0, 2e5, 2e5, 1.3, 1.5, 80.0, 50_500.0,
        1000.0, 0.3, 0.15,
    ];
    assert_eq!(got, want);
    let t = HalfTruck::default();
    let got = [
        t.m_s, t.k_d, t.c_d, t.s, t.m_c, t.i_c, t.k_cf, t.c_cf, t.c1, t.c2, t.e, t.m_b, t.i_b,
        t.b1, t.b2, t.k_sf, t.k_sr, t.c_sf, t.c_sr, t.m_wf, t.m_wr, t.k_tf, t.k_tr, t.c_tf, t.c_tr,
        t.h_gc,
    ];
    let want = [
        90.0, 6005.0, 588.0, 0.0, 1100.0, 948.0, 1.357e5, 12_218.0, 0.9, 0.8, 3.8721, 14_850.0,
        52_825.0, 3.5721, 0.9279, 2.711e5, 8.247e5, 38_537.0, 21_593.0, 600.0, 1450.0, 2.2e6,
        4.4e6, 300.0, 600.0, 0.30,
    ];
    assert_eq!(got, want);
    // The merged body of the Simeon truck: chassis 3335 kg at 0, loading area 11 515 kg at
    // −1.46 m (its static equilibrium), inertias 14 313 and 33 000 kg·m².
    let (m2, m5, x5) = (3335.0, 11_515.0, -1.46);
    let xg = m5 * x5 / (m2 + m5);
    let i = 14_313.0 + 33_000.0 + m2 * xg * xg + m5 * (x5 - xg) * (x5 - xg);
    assert_relative_eq!(t.m_b, m2 + m5);
    assert_relative_eq!(t.b1, 2.44 - xg, epsilon = 5e-5);
    assert_relative_eq!(t.b2, 2.06 + xg, epsilon = 5e-5);
    assert_relative_eq!(t.e, 2.74 - xg, epsilon = 5e-5);
    assert_relative_eq!(t.i_b, i, max_relative = 1e-4);
    // Its static axle loads are the published nominal tire forces (47.4 and 129.1 kN for
    // 18 000 kg at g = 9.81) plus the 90 kg seat, at g = 9.80665.
    let loads = Vehicle::preset("truck")
        .unwrap()
        .build()
        .unwrap()
        .static_loads_n;
    assert!((loads[0] - 48_400.0).abs() < 200.0, "front {}", loads[0]);
    assert!((loads[1] - 129_000.0).abs() < 300.0, "rear {}", loads[1]);
}

/// The Simeon et al. truck with its loading area as a body of its own (6 bodies, 9 DOF: seat;
/// cab, chassis and loading area with pitch; two axles). The loading area rests on a vertical
/// front support (chassis x = 0.98 m) and a rear hinge at chassis x = −3.07 m, which the
/// published model makes of two springs in a V (±18.4°) from that point: in the plane's
/// vertical they act at the apex, as one spring of 2 k cos² 18.4° (and 2 d cos² 18.4°) between
/// the chassis point and the loading area's point above it (ξ = −1.61 m, the constrained
/// model's hinge point). `stiffen` scales the loading area's springs and dampers.
fn simeon_with_loading_area(stiffen: f64) -> hump::model::VehicleModel {
    use hump::model::{Body, Connection, Layout, Point, Roles, Tire};
    let t = HalfTruck::default();
    let p = |body, offset| Point { body, offset };
    let body = |name: &str, mass, inertia| Body {
        name: name.into(),
        mass,
        inertia,
    };
    let conn = |name: &str, a, b, stiffness, damping| Connection {
        name: name.into(),
        a,
        b,
        stiffness,
        damping,
    };
    let (seat, cab, chassis, load, wf, wr) = (0, 1, 2, 3, 4, 5);
    // The V's half angle: its springs end 0.30 m either side of the hinge, 0.90 m above it.
    let hinge_cos2 = {
        let phi = (0.30f64).atan2(0.90);
        phi.cos().powi(2)
    };
    let layout = Layout {
        bodies: vec![
            body("seat", t.m_s, None),
            body("cab", 1100.0, Some(948.0)),
            body("chassis", 3335.0, Some(14_313.0)),
            body("loading area", 11_515.0, Some(33_000.0)),
            body("front axle", 600.0, None),
            body("rear axle", 1450.0, None),
        ],
        connections: vec![
            conn("seat", p(seat, 0.0), p(cab, t.s), t.k_d, t.c_d),
            conn(
                "front cab mount",
                p(cab, 0.9),
                p(chassis, 3.64),
                1.357e5,
                12_218.0,
            ),
            conn(
                "rear cab mount",
                p(cab, -0.8),
                p(chassis, 1.94),
                1.357e5,
                12_218.0,
            ),
            conn(
                "loading area front support",
                p(load, 2.44),
                p(chassis, 0.98),
                9.0e5 * stiffen,
                38_500.0 * stiffen,
            ),
            conn(
                "loading area hinge",
                p(load, -1.61),
                p(chassis, -3.07),
                2.0 * 7.7e5 * hinge_cos2 * stiffen,
                2.0 * 33_013.0 * hinge_cos2 * stiffen,
            ),
            conn(
                "front suspension",
                p(chassis, 2.44),
                p(wf, 0.0),
                2.711e5,
                38_537.0,
            ),
            conn(
                "rear suspension",
                p(chassis, -2.06),
                p(wr, 0.0),
                8.247e5,
                21_593.0,
            ),
        ],
        tires: vec![
            Tire {
                name: "front tire".into(),
                wheel: wf,
                lag: 0.0,
                stiffness: 2.2e6,
                damping: 300.0,
            },
            Tire {
                name: "rear tire".into(),
                wheel: wr,
                lag: 4.50,
                stiffness: 4.4e6,
                damping: 600.0,
            },
        ],
    };
    let roles = Roles {
        seat,
        seat_mount: 0,
        reported_body: cab,
        chassis,
        suspensions: [5, 6],
        tires: [0, 1],
        b1: 2.44,
        b2: 2.06,
        h_gc: t.h_gc,
    };
    hump::model::VehicleModel::new("truck with loading area", layout, roles).unwrap()
}

#[test]
fn truck_reduction_is_the_rigid_limit_of_the_published_layout() {
    // Loading area bolted to the chassis: its own modes go to infinity and the rest are the
    // 7-DOF preset's (a check of the merged mass, CG, inertia, b1, b2 and e).
    let merged = Vehicle::preset("truck")
        .unwrap()
        .build()
        .unwrap()
        .modes()
        .unwrap()
        .frequencies_hz;
    let rigid = simeon_with_loading_area(1e5)
        .modes()
        .unwrap()
        .frequencies_hz;
    assert_eq!(rigid.len(), 9);
    for (f, g) in merged.iter().zip(&rigid) {
        assert!(
            (f - g).abs() / f < 2e-3,
            "merged {f} Hz vs rigid limit {g} Hz"
        );
    }
    assert!(
        rigid[7] > 100.0,
        "the loading area's own modes are stiff: {rigid:?}"
    );
    // Static loads: the same vehicle.
    let a = Vehicle::preset("truck")
        .unwrap()
        .build()
        .unwrap()
        .static_loads_n;
    let b = simeon_with_loading_area(1.0).static_loads_n;
    for (x, y) in a.iter().zip(&b) {
        // The preset's lengths are rounded to 0.1 mm.
        assert!((x - y).abs() / x < 1e-4, "static load {x} vs {y}");
    }
}

#[test]
fn merging_the_loading_area_is_conservative_on_the_standard_hump() {
    // docs/REFERENCE_DATA.md 2a: with the loading area on its own heavily damped mounts the
    // seat peaks are lower and the front wheel lifts off later than with it merged, so the
    // 7-DOF preset errs on the harsh side. Figures printed for the docs.
    use hump::metrics::{EvalOptions, Evaluator};
    let seven = Evaluator::new(&Vehicle::preset("truck").unwrap()).unwrap();
    let nine =
        Evaluator::with_options(simeon_with_loading_area(1.0), EvalOptions::default()).unwrap();
    let hump = hump::profile::preset("standard").unwrap();
    let speeds = [10.0, 20.0, 30.0, 40.0, 50.0];
    let a = seven.peak_seats(&hump, &speeds).unwrap();
    let b = nine.peak_seats(&hump, &speeds).unwrap();
    let grid = hump::metrics::speed_grid(5.0, 150.0, 5.0).unwrap();
    let la = seven.liftoff_speed(&hump, &grid, 0.05).unwrap().unwrap();
    let lb = nine.liftoff_speed(&hump, &grid, 0.05).unwrap().unwrap();
    for ((v, x), y) in speeds.iter().zip(&a).zip(&b) {
        println!(
            "{v} km/h: seat merged {:.3} g, separate {:.3} g ({:+.0} %)",
            x / hump::G,
            y / hump::G,
            100.0 * (y / x - 1.0)
        );
    }
    println!("lift-off: merged {la:.1} km/h, separate {lb:.1} km/h");
    for (x, y) in a.iter().zip(&b).skip(1) {
        assert!(y < x, "separate loading area {y} ≥ merged {x}");
    }
    assert!(lb > la + 5.0, "lift-off merged {la}, separate {lb}");
}

/// A hump that lifts a wheel off already at the grid's first speed: the lift-off speed is
/// refined down from it (to the slowest accepted speed, 1 km/h), not reported as the first
/// grid speed. Against a fine grid that starts at 1 km/h (0.1 km/h apart, then bisected).
#[test]
fn liftoff_below_the_first_grid_speed_is_refined_down() {
    use hump::metrics::Evaluator;
    let car = Vehicle::preset("car").unwrap();
    let e = Evaluator::new(&car).unwrap();
    let bump = hump::profile::preset("short-bump").unwrap();
    let coarse: Vec<f64> = (4..=12).map(|i| f64::from(i) * 5.0).collect();
    assert!(
        e.lifts_off(&bump, coarse[0]).unwrap(),
        "the test needs a lift-off at 20 km/h"
    );
    let fine: Vec<f64> = (10..=600).map(|i| f64::from(i) / 10.0).collect();
    let from_coarse = e.liftoff_speed(&bump, &coarse, 0.01).unwrap().unwrap();
    let from_fine = e.liftoff_speed(&bump, &fine, 0.01).unwrap().unwrap();
    assert!(from_coarse < 19.0, "refined down: {from_coarse}");
    assert!(
        (from_coarse - from_fine).abs() <= 0.02,
        "{from_coarse} from 20 km/h up, {from_fine} from 1 km/h up"
    );
    // The sweep's lift-off speed agrees.
    let sweep = e.sweep(&bump, &coarse).unwrap();
    let from_sweep = e
        .liftoff_speed_from_sweep(&bump, &sweep, 0.01)
        .unwrap()
        .unwrap();
    assert_eq!(from_sweep, from_coarse);
}
