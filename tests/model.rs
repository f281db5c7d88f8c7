//! Vehicle assembly, presets, JSON and modes against REFERENCE_DATA.md and closed forms.

use approx::assert_relative_eq;
use hump::model::{HalfCar, HalfTruck, Vehicle};
use hump::Error;

#[test]
fn preset_frequencies_match_reference_data() {
    // REFERENCE_DATA.md 1 and 2 quote these (rounded) undamped frequencies.
    let car = Vehicle::preset("car")
        .unwrap()
        .build()
        .unwrap()
        .modes()
        .unwrap();
    for (f, r) in car
        .frequencies_hz
        .iter()
        .zip([1.00, 1.28, 4.25, 11.2, 11.7])
    {
        assert!((f - r).abs() / r < 0.01, "car {f} vs {r}");
    }
    let truck = Vehicle::preset("truck")
        .unwrap()
        .build()
        .unwrap()
        .modes()
        .unwrap();
    for (f, r) in truck
        .frequencies_hz
        .iter()
        .zip([1.32, 1.60, 1.86, 2.05, 2.63, 10.5, 11.6])
    {
        assert!((f - r).abs() / r < 0.01, "truck {f} vs {r}");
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
    for name in Vehicle::PRESETS {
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
    assert!(HalfTruck::KEYS.len() == 28 && HalfCar::KEYS.len() == 19);
}

#[test]
fn documented_defaults_are_pinned() {
    // Every default named in REFERENCE_DATA.md 1–2.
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
        t.m_s, t.k_d, t.c_d, t.s, t.m_c, t.i_c, t.k_cf, t.c_cf, t.c1, t.e, t.m_b, t.i_b, t.b1,
        t.b2, t.k_sf, t.k_sr, t.c_sf, t.c_sr, t.m_wf, t.m_wr, t.k_tf, t.k_tr, t.c_tf, t.c_tr,
        t.h_gc,
    ];
    let want = [
        100.0, 15_800.0, 750.0, 0.4, 1000.0, 750.0, 80e3, 3000.0, 0.8, 2.7, 9500.0, 40e3, 2.6, 1.6,
        6e5, 7.5e5, 2e4, 2.5e4, 550.0, 800.0, 1.75e6, 3.5e6, 5000.0, 1e4, 0.25,
    ];
    assert_eq!(got, want);
}
