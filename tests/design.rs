//! The designer's state natively (src/design): the design and its link codec, lanes and older
//! links, the optimize panel's settings and form, and the time-boxed driver of a run
//! (src/optim/slices.rs). The page reads and shows these; tests/web.rs and tests/web_optim.rs
//! keep what needs a browser.

use hump::design::link;
use hump::design::optimize::{
    case_weights, parse_weights, Algorithm, OptimizeSettings, PanelInput, WeightCase,
};
use hump::design::Design;
use hump::optim::slices::{RunStatus, SliceRunner};
use hump::optim::{Problem, Sphere};
use hump::profile::Profile;

fn sample_design() -> Design {
    let mut d = Design {
        profile: Profile::Fourier {
            coefficients_m: vec![0.05, -0.01, 0.002],
            length_m: 4.5,
        },
        ..Design::default()
    };
    d.settings.crossing_kmh = 42.0;
    d.vehicles.0[0].vehicle = d.vehicles.0[0].vehicle.with("k_sf", 18_000.0).unwrap();
    d.vehicles.0[1] = hump::design::Lane::preset("fire-engine").unwrap();
    d.pinned.push(hump::profile::preset("standard").unwrap());
    d
}

#[test]
fn design_round_trips_through_the_url_hash() {
    let d = sample_design();
    let hash = d.to_hash();
    assert!(hash.starts_with("#d="));
    assert!(hash[3..]
        .bytes()
        .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_'));
    // The page saves the compact JSON and its hash from one serialisation.
    let json = d.to_compact_json();
    assert_eq!(Design::hash_of_json(&json), hash);
    assert_eq!(Design::from_json(&json).unwrap(), d);
    assert_eq!(Design::from_hash(&hash).unwrap(), Some(d));
    assert_eq!(Design::from_hash("").unwrap(), None);
    assert_eq!(Design::from_hash("#section-2").unwrap(), None);
}

#[test]
fn corrupt_hashes_give_errors_that_say_what_is_wrong() {
    let e = Design::from_hash("#d=%%%").unwrap_err();
    assert!(e.contains("base64url"), "{e}");
    let e = Design::from_hash(&format!("#d={}", link::encode(b"{\"version\":1"))).unwrap_err();
    assert!(e.contains("JSON"), "{e}");
    // A valid JSON design with an impossible vehicle value names the key.
    let mut v: serde_json::Value = serde_json::from_str(&sample_design().to_json()).unwrap();
    v["vehicles"][0]["vehicle"]["m_b"] = serde_json::json!(-5.0);
    let e =
        Design::from_hash(&format!("#d={}", link::encode(v.to_string().as_bytes()))).unwrap_err();
    assert!(e.contains("m_b"), "{e}");
}

#[test]
fn base64url_round_trips_every_length() {
    for n in 0..20u8 {
        let data: Vec<u8> = (0..n)
            .map(|i| i.wrapping_mul(37).wrapping_add(200))
            .collect();
        assert_eq!(link::decode(&link::encode(&data)).unwrap(), data);
    }
}

#[test]
fn an_old_link_without_the_new_options_still_decodes_with_the_defaults() {
    use hump::design::TireFilter;
    use hump::sim::unilateral::Contact;
    // A link as the page wrote it before the options existed: settings without `contact`
    // and `enveloping`.
    let mut v = serde_json::to_value(sample_design()).unwrap();
    let settings = v["settings"].as_object_mut().unwrap();
    settings.remove("contact");
    settings.remove("enveloping");
    assert!(!v.to_string().contains("enveloping"));
    let hash = format!("#d={}", link::encode(v.to_string().as_bytes()));
    let d = Design::from_hash(&hash).unwrap().unwrap();
    assert_eq!(d.settings.contact, Contact::Linear);
    assert_eq!(d.settings.enveloping, TireFilter::None);
    assert_eq!(d.settings.crossing_kmh, 42.0);
    // An unknown filter is refused with a message, not a panic.
    let mut bad = serde_json::to_value(sample_design()).unwrap();
    bad["settings"]["enveloping"] = serde_json::json!("sponge");
    let hash = format!("#d={}", link::encode(bad.to_string().as_bytes()));
    assert!(Design::from_hash(&hash).is_err());
}

#[test]
fn a_design_stored_before_the_lanes_loads_its_vehicles_unchanged() {
    use hump::model::Vehicle;
    // A version 1 design: {"car": {...}, "truck": {...}} with the old truck's 28 keys and an
    // edited car.
    let mut car = Vehicle::preset("car").unwrap().to_value();
    car["k_sf"] = serde_json::json!(18_500.0);
    let old_truck = Vehicle::preset("truck-estimate").unwrap();
    let mut truck = old_truck.to_value();
    let model_keys = &hump::model::HalfTruck::KEYS[..hump::model::HalfTruck::REQUIRED];
    truck
        .as_object_mut()
        .unwrap()
        .retain(|k, _| k == "kind" || model_keys.contains(&k.as_str()));
    let mut d: serde_json::Value = serde_json::from_str(&Design::default().to_json()).unwrap();
    d["version"] = serde_json::json!(1);
    d["vehicles"] = serde_json::json!({"car": car, "truck": truck});
    let back = Design::from_json(&d.to_string()).unwrap();
    let [first, second] = &back.vehicles.0;
    assert_eq!(first.preset, "car");
    assert!(first.edited());
    assert_eq!(first.vehicle.get("k_sf"), Some(18_500.0));
    assert_eq!(second.preset, "truck-estimate");
    assert_eq!(
        second.vehicle, old_truck,
        "the old truck's values, unchanged"
    );
    assert!(!second.edited());
    assert_eq!(back.version, 2);
    // It is written back in the new form and reads again.
    assert_eq!(Design::from_json(&back.to_json()).unwrap(), back);
}

#[test]
fn lanes_hold_any_two_vehicles_and_bad_lanes_are_named() {
    let mut d = Design::default();
    d.vehicles.0 = [
        hump::design::Lane::preset("ambulance").unwrap(),
        hump::design::Lane::preset("bus").unwrap(),
    ];
    let back = Design::from_json(&d.to_json()).unwrap();
    assert_eq!(back, d);
    assert_eq!(back.vehicles.0[0].label(), "ambulance, patient");
    let mut v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
    v["vehicles"][1]["preset"] = serde_json::json!("tank");
    let e = Design::from_json(&v.to_string()).unwrap_err();
    assert!(e.contains("tank") && e.contains("second"), "{e}");
    v["vehicles"] = serde_json::json!([v["vehicles"][0].clone()]);
    let e = Design::from_json(&v.to_string()).unwrap_err();
    assert!(e.contains("two lanes"), "{e}");
}

fn design_with_options() -> Design {
    use hump::design::TireFilter;
    use hump::sim::unilateral::Contact;
    let mut d = sample_design();
    d.settings.contact = Contact::Unilateral;
    d.settings.enveloping = TireFilter::RigidDisc;
    d.settings.figure = hump::chart::Figure::Mtvv;
    d
}

#[test]
fn new_options_round_trip_through_the_url_hash_and_json() {
    let d = design_with_options();
    d.validate().unwrap();
    assert_eq!(Design::from_hash(&d.to_hash()).unwrap(), Some(d.clone()));
    let json = d.to_json();
    assert!(json.contains(r#""contact": "unilateral""#), "{json}");
    assert!(json.contains(r#""enveloping": "rigid_disc""#), "{json}");
    assert!(json.contains(r#""figure": "mtvv""#), "{json}");
}

// ---- the optimize panel's form and settings, the slice runner ------------------------------

#[test]
fn paper_cases_and_custom_weights() {
    assert_eq!(case_weights("1", "").unwrap(), [1.0, 1.0, 1.0, 1.0]);
    assert_eq!(case_weights("2", "").unwrap(), [2.0, 1.0, 2.0, 1.0]);
    assert_eq!(case_weights("3", "").unwrap(), [3.5, 3.5, 1.0, 1.0]);
    assert_eq!(
        case_weights("custom", " 1, 2;0.5 3 ").unwrap(),
        [1.0, 2.0, 0.5, 3.0]
    );
}

#[test]
fn bad_custom_weights_say_what_is_wrong() {
    let e = parse_weights("1,2,x").unwrap_err();
    assert!(e.contains("need 4 numbers"), "{e}");
    let e = parse_weights("1,2,x,4").unwrap_err();
    assert!(e.contains("q3 = `x` is not a number"), "{e}");
    let e = parse_weights("1,-2,1,1").unwrap_err();
    assert!(e.contains("q2") && e.contains("≥ 0"), "{e}");
    let e = parse_weights("0,0,0,0").unwrap_err();
    assert!(e.contains("not all four may be 0"), "{e}");
    assert!(parse_weights("1,1,1,inf").is_err());
    assert!(parse_weights("").is_err());
}

fn input() -> PanelInput {
    PanelInput::default()
}

#[test]
fn the_default_form_is_a_quick_ga_run_of_case_one() {
    let plan = input().plan(30.0, 0.6 * hump::G).unwrap();
    assert_eq!(plan.problem.weights, [1.0; 4]);
    assert_eq!(plan.optimizer.max_generations(), 100);
    assert_eq!(plan.seed, None);
    assert!(matches!(
        plan.optimizer,
        hump::design::optimize::Optimizer::Ga(ref s) if s.nind == 30 && s.preci == 24
    ));
}

#[test]
fn bad_inputs_name_their_field_and_never_panic() {
    let cases: Vec<(PanelInput, &str, &str)> = vec![
        (
            PanelInput {
                case: "custom".into(),
                custom_weights: "1,2,x".into(),
                ..input()
            },
            "opt-weights",
            "4 numbers",
        ),
        (
            PanelInput {
                population: "-5".into(),
                ..input()
            },
            "opt-population",
            "whole number from 2",
        ),
        (
            PanelInput {
                algorithm: "de".into(),
                population: "3".into(),
                ..input()
            },
            "opt-population",
            "from 4",
        ),
        (
            PanelInput {
                generations: "1e3".into(),
                ..input()
            },
            "opt-generations",
            "whole number",
        ),
        (
            PanelInput {
                ggap: "1.5".into(),
                ..input()
            },
            "opt-ggap",
            "(0, 1]",
        ),
        (
            PanelInput {
                algorithm: "de".into(),
                cr: "abc".into(),
                ..input()
            },
            "opt-cr",
            "not a number",
        ),
        (
            PanelInput {
                min_length_m: "9".into(),
                ..input()
            },
            "opt-min-length",
            "≤ 6",
        ),
        (
            PanelInput {
                min_liftoff_truck_kmh: "-1".into(),
                ..input()
            },
            "opt-liftoff-truck",
            "between 1 and 200 km/h",
        ),
        (
            PanelInput {
                seed: "12a".into(),
                ..input()
            },
            "opt-seed",
            "not a whole number",
        ),
    ];
    for (form, field, text) in cases {
        let e = form.plan(30.0, 5.88).unwrap_err();
        assert_eq!(e.field, field, "{}", e.message);
        assert!(e.message.contains(text), "{}: {}", field, e.message);
    }
    let ok = PanelInput {
        no_dip: true,
        envelope: true,
        min_length_m: "3".into(),
        min_liftoff_car_kmh: "60".into(),
        seed: "42".into(),
        ..input()
    }
    .plan(30.0, 5.88)
    .unwrap();
    assert_eq!(ok.seed, Some(42));
    assert!(ok.problem.constraints.no_dip);
    assert_eq!(ok.problem.constraints.height_envelope_m, Some((0.025, 0.1)));
    assert_eq!(ok.problem.constraints.min_length_m, Some(3.0));
    assert_eq!(ok.problem.constraints.min_liftoff_car_kmh, Some(60.0));
}

/// A sphere over six variables like the hump problem's.
fn sphere() -> Sphere {
    Sphere::new(
        vec![(-0.2, 0.2), (-0.2, 0.2), (-0.2, 0.2), (0.5, 6.0)],
        vec![0.05, -0.01, 0.0, 4.0],
    )
}

fn plan(generations: &str) -> hump::design::optimize::RunPlan {
    PanelInput {
        generations: generations.into(),
        ..input()
    }
    .plan(30.0, 5.88)
    .unwrap()
}

/// A fake clock that advances `step` ms per reading.
/// Starts a slice runner of `plan` on `problem`.
fn start<P: Problem>(
    plan: &hump::design::optimize::RunPlan,
    problem: &P,
    seed: u64,
) -> Result<SliceRunner, String> {
    SliceRunner::start(&plan.problem, &plan.optimizer, problem, seed)
}

fn clock(step: f64) -> impl FnMut() -> f64 {
    let mut t = 0.0;
    move || {
        t += step;
        t
    }
}

#[test]
fn a_slice_runs_generations_until_the_budget_is_spent() {
    let p = sphere();
    let mut r = start(&plan("50"), &p, 7).unwrap();
    assert_eq!(r.status, RunStatus::Running);
    // 1 ms per generation, 8 ms budget: 8 generations.
    assert_eq!(r.slice(&p, 8.0, &mut clock(1.0)), 8);
    assert_eq!(r.run.generation(), 8);
    // A generation longer than the budget: still one per slice.
    assert_eq!(r.slice(&p, 8.0, &mut clock(40.0)), 1);
    assert_eq!(r.run.generation(), 9);
    let pr = r.progress();
    assert_eq!(pr.max_generation, 50);
    assert_eq!(pr.evaluations, 30 + 9 * 27);
    assert!(pr.elapsed_ms > 0.0);
    assert!(pr.remaining_ms.unwrap() > 0.0);
    // Run to the end: finished, and the best improved on the initial population.
    while r.slice(&p, 8.0, &mut clock(1.0)) > 0 {}
    assert_eq!(r.status, RunStatus::Finished);
    assert_eq!(r.run.generation(), 50);
    let h = r.history();
    assert_eq!(h.len(), 51);
    assert!(h[50].best_objective <= h[0].best_objective);
    assert!(r.best().unwrap().objective < 0.5);
    // A finished runner does nothing more.
    assert_eq!(r.slice(&p, 8.0, &mut clock(1.0)), 0);
}

#[test]
fn stop_and_resume_give_the_uninterrupted_run() {
    let p = sphere();
    let mut straight = start(&plan("30"), &p, 11).unwrap();
    while straight.slice(&p, 8.0, &mut clock(1.0)) > 0 {}

    let mut r = start(&plan("30"), &p, 11).unwrap();
    r.slice(&p, 5.0, &mut clock(1.0));
    r.stop();
    assert_eq!(r.status, RunStatus::Stopped);
    let at = r.run.generation();
    assert_eq!(r.slice(&p, 8.0, &mut clock(1.0)), 0, "stopped: no progress");
    assert_eq!(r.run.generation(), at);
    // Through JSON, as a saved run would go.
    let text = serde_json::to_string(&r.run).unwrap();
    let mut back = SliceRunner::from_run(serde_json::from_str(&text).unwrap());
    back.stop();
    back.resume(None).unwrap();
    while back.slice(&p, 8.0, &mut clock(1.0)) > 0 {}
    assert_eq!(back.run, straight.run);
    // Resuming a finished run needs a higher limit.
    let e = back.resume(Some(30)).unwrap_err();
    assert!(e.contains("raise Generations"), "{e}");
    back.resume(Some(35)).unwrap();
    while back.slice(&p, 8.0, &mut clock(1.0)) > 0 {}
    assert_eq!(back.run.generation(), 35);
}

#[test]
fn de_runs_in_slices_too() {
    let p = sphere();
    let plan = PanelInput {
        algorithm: "de".into(),
        population: "12".into(),
        generations: "20".into(),
        ..input()
    }
    .plan(30.0, 5.88)
    .unwrap();
    let mut r = start(&plan, &p, 3).unwrap();
    while r.slice(&p, 8.0, &mut clock(2.0)) > 0 {}
    assert_eq!(r.run.generation(), 20);
    assert_eq!(r.run.evaluations(), 12 * 21);
    assert_eq!(p.bounds().len(), r.best().unwrap().x.len());
}

// ---- the panel's settings in the design (link, localStorage, JSON) ---------------------------

#[test]
fn the_default_settings_are_the_default_form() {
    let d = OptimizeSettings::default();
    assert_eq!(d.case, WeightCase::CaseI);
    assert_eq!(d.custom_weights, [1.0; 4]);
    assert_eq!(d.algorithm, Algorithm::Ga);
    assert_eq!((d.population, d.generations, d.preci), (30, 100, 24));
    assert_eq!((d.ggap, d.f, d.cr), (0.9, 0.5, 0.9));
    assert!(!d.no_dip && !d.envelope);
    assert_eq!(
        (
            d.min_length_m,
            d.min_liftoff_car_kmh,
            d.min_liftoff_truck_kmh
        ),
        (None, None, None)
    );
    assert_eq!(d.seed, None);
    let form = PanelInput::default();
    assert_eq!(form.custom_weights, "1, 1, 1, 1");
    assert_eq!(form.population, "30");
    assert_eq!(form.ggap, "0.9");
    assert_eq!(form.seed, "");
    assert_eq!(form.settings(None).unwrap(), d);
    d.validate().unwrap();
}

fn custom_settings() -> OptimizeSettings {
    OptimizeSettings {
        case: WeightCase::Custom,
        custom_weights: [2.5, 0.0, 1.0, 0.125],
        algorithm: Algorithm::De,
        population: 24,
        generations: 750,
        ggap: 0.8,
        preci: 20,
        f: 0.65,
        cr: 0.35,
        no_dip: true,
        envelope: true,
        min_length_m: Some(3.7),
        min_liftoff_car_kmh: Some(55.5),
        min_liftoff_truck_kmh: None,
        seed: Some(987_654_321),
    }
}

#[test]
fn settings_round_trip_through_the_form_the_url_and_json() {
    let s = custom_settings();
    s.validate().unwrap();
    // Form and back (what the page shows and reads).
    let form = PanelInput::from(&s);
    assert_eq!(form.custom_weights, "2.5, 0, 1, 0.125");
    assert_eq!(form.min_liftoff_truck_kmh, "");
    assert_eq!(form.settings(None).unwrap(), s);
    // The plan of the form is the run these settings describe.
    let plan = form.plan(30.0, 5.88).unwrap();
    assert_eq!(plan.problem.weights, [2.5, 0.0, 1.0, 0.125]);
    assert_eq!(plan.seed, Some(987_654_321));
    assert!(matches!(
        plan.optimizer,
        hump::design::optimize::Optimizer::De(ref d) if d.np == 24 && d.maxgen == 750 && d.f == 0.65 && d.cr == 0.35
    ));
    assert_eq!(plan.problem.constraints.min_length_m, Some(3.7));
    // The design's link and JSON.
    let d = Design {
        optimize: s.clone(),
        ..Design::default()
    };
    let back = Design::from_hash(&d.to_hash()).unwrap().unwrap();
    assert_eq!(back.optimize, s);
    assert_eq!(back, d);
    assert_eq!(Design::from_json(&d.to_json()).unwrap(), d);
    let json = d.to_json();
    assert!(json.contains(r#""optimize": {"#), "{json}");
    assert!(json.contains(r#""seed": 987654321"#), "{json}");
}

#[test]
fn an_old_design_without_the_optimizer_settings_still_loads() {
    let mut d = Design::default();
    d.settings.crossing_kmh = 44.0;
    let mut v = serde_json::to_value(&d).unwrap();
    v.as_object_mut().unwrap().remove("optimize");
    assert!(!v.to_string().contains("optimize"));
    let hash = format!("#d={}", link::encode(v.to_string().as_bytes()));
    let back = Design::from_hash(&hash).unwrap().unwrap();
    assert_eq!(back.optimize, OptimizeSettings::default());
    assert_eq!(back.settings.crossing_kmh, 44.0);
    let back = Design::from_json(&v.to_string()).unwrap();
    assert_eq!(back.optimize, OptimizeSettings::default());
    // Only some fields: the rest are the defaults.
    v["optimize"] = serde_json::json!({ "algorithm": "de", "population": 12 });
    let back = Design::from_json(&v.to_string()).unwrap();
    assert_eq!(back.optimize.algorithm, Algorithm::De);
    assert_eq!(back.optimize.population, 12);
    assert_eq!(back.optimize.generations, 100);
}

#[test]
fn corrupt_optimizer_settings_are_refused_with_a_message_naming_the_field() {
    let base = serde_json::to_value(Design::default()).unwrap();
    for (key, value, says) in [
        ("population", serde_json::json!(1), "Population"),
        ("generations", serde_json::json!(0), "Generations"),
        (
            "algorithm",
            serde_json::json!("annealing"),
            "optimize.algorithm: unknown variant `annealing`",
        ),
        (
            "case",
            serde_json::json!("7"),
            "optimize.case: unknown variant `7`",
        ),
        ("ggap", serde_json::json!(3.0), "GGAP"),
        ("f", serde_json::json!(9.0), "F"),
        (
            "custom_weights",
            serde_json::json!([0, 0, 0, 0]),
            "not all four",
        ),
        ("min_length_m", serde_json::json!(-2.0), "Minimum length"),
        // Wrong types: serde's message (the page shows it in #message).
        ("seed", serde_json::json!(-4), "expected u64"),
        ("population", serde_json::json!("many"), "expected usize"),
        ("temperature", serde_json::json!(3), "temperature"),
    ] {
        let mut v = base.clone();
        v["optimize"] = serde_json::json!({ key: value });
        let hash = format!("#d={}", link::encode(v.to_string().as_bytes()));
        let e = Design::from_hash(&hash).unwrap_err();
        assert!(e.contains(says), "{key}: {e}");
        assert!(Design::from_json(&v.to_string()).is_err(), "{key}");
    }
    // DE needs at least 4 members.
    let mut v = base.clone();
    v["optimize"] = serde_json::json!({ "algorithm": "de", "population": 3 });
    let e = Design::from_json(&v.to_string()).unwrap_err();
    assert!(e.contains("optimize panel") && e.contains("from 4"), "{e}");
}

#[test]
fn fields_the_run_does_not_use_keep_their_last_good_value_while_typing() {
    let last = custom_settings();
    // DE is chosen: a half-typed GGAP keeps the stored one, a bad F is an error.
    let form = PanelInput {
        ggap: "0.".into(),
        ..PanelInput::from(&last)
    };
    assert_eq!(form.settings(Some(&last)).unwrap(), last);
    assert_eq!(form.settings(None).unwrap_err().field, "opt-ggap");
    let form = PanelInput {
        f: "x".into(),
        ..PanelInput::from(&last)
    };
    assert_eq!(form.settings(Some(&last)).unwrap_err().field, "opt-f");
}

// ---- the link codec against the page's earlier hand-written one ------------------------------

/// The codec every earlier version of the page wrote its links with (kept here as the oracle).
mod earlier {
    const B64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

    pub fn encode(data: &[u8]) -> String {
        let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
        for chunk in data.chunks(3) {
            let b = [
                chunk[0],
                chunk.get(1).copied().unwrap_or(0),
                chunk.get(2).copied().unwrap_or(0),
            ];
            let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
            for i in 0..chunk.len() + 1 {
                out.push(B64[((n >> (18 - 6 * i)) & 63) as usize] as char);
            }
        }
        out
    }
}

#[test]
fn links_written_by_the_earlier_codec_still_load() {
    // Every length and byte pattern: the earlier codec's text decodes to the same bytes, and
    // the new codec writes the very same text (so old and new links are one format).
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    for n in 0..300 {
        let data: Vec<u8> = (0..n)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 24) as u8
            })
            .collect();
        let old = earlier::encode(&data);
        assert_eq!(link::encode(&data), old, "{n} bytes");
        assert_eq!(link::decode(&old).unwrap(), data, "{n} bytes");
    }
    // A whole design in a link of the earlier codec.
    let d = sample_design();
    let json = serde_json::to_string(&d).unwrap();
    let hash = format!("#d={}", earlier::encode(json.as_bytes()));
    assert_eq!(Design::from_hash(&hash).unwrap(), Some(d));
    // What the earlier decoder also took: padding and the standard alphabet.
    assert_eq!(link::decode("-_8=").unwrap(), link::decode("+/8").unwrap());
    let e = link::decode("ab!d").unwrap_err();
    assert!(e.contains("character 3") && e.contains('!'), "{e}");
    assert!(link::decode("a").unwrap_err().contains("truncated"));
}

#[test]
fn an_old_design_without_the_verdict_settings_still_loads() {
    use hump::design::VerdictSettings;
    let mut d = Design::default();
    d.settings.crossing_kmh = 41.0;
    let mut v = serde_json::to_value(&d).unwrap();
    v.as_object_mut().unwrap().remove("verdict");
    assert!(!v.to_string().contains("verdict"));
    let hash = format!("#d={}", link::encode(v.to_string().as_bytes()));
    let back = Design::from_hash(&hash).unwrap().unwrap();
    assert_eq!(back.verdict, VerdictSettings::default());
    assert_eq!(back.verdict.rule_sets, vec!["uk".to_string()]);
    assert_eq!(back.verdict.comfort_limit_g, 0.5);
    assert_eq!(back.verdict.approach_kmh, 50.0);
    assert_eq!(back.settings.crossing_kmh, 41.0);
    assert_eq!(back.verdict.tolerance.samples, 500);
    // Some fields only: the rest are the defaults; the chosen sets survive the link.
    v["verdict"] = serde_json::json!({ "rule_sets": ["uk", "nl-30"], "count": 4 });
    let back = Design::from_json(&v.to_string()).unwrap();
    assert_eq!(back.verdict.rule_sets, vec!["uk", "nl-30"]);
    assert_eq!(back.verdict.count, 4);
    assert_eq!(back.verdict.approach_kmh, 50.0);
    assert_eq!(Design::from_hash(&back.to_hash()).unwrap(), Some(back));
    // Bad values are refused with a message naming them, not a panic.
    for (key, value, says) in [
        (
            "rule_sets",
            serde_json::json!(["zz"]),
            "unknown rule set `zz`",
        ),
        (
            "comfort_limit_g",
            serde_json::json!(-1),
            "comfort threshold",
        ),
        ("count", serde_json::json!(0), "number of humps"),
        (
            "comfort_limit_mtvv_ms2",
            serde_json::json!(0),
            "MTVV comfort threshold",
        ),
        (
            "comfort_measure",
            serde_json::json!("dk"),
            "unknown variant `dk`",
        ),
        ("tolerance", serde_json::json!({ "samples": 0 }), "samples"),
        (
            "tolerance",
            serde_json::json!({ "seed": -1 }),
            "verdict.tolerance.seed",
        ),
        ("speling", serde_json::json!(1), "unknown field `speling`"),
    ] {
        let mut bad = serde_json::to_value(Design::default()).unwrap();
        bad["verdict"][key] = value;
        let e = Design::from_json(&bad.to_string()).unwrap_err();
        assert!(e.contains(says), "{key}: {e}");
    }
}
