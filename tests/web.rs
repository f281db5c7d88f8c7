//! Browser tests: the crate compiled to wasm32 and run in headless Chromium.
//!
//! `CHROMEDRIVER=/usr/bin/chromedriver cargo test --target wasm32-unknown-unknown --no-default-features --test web`
//! (scripts/test.sh does this; .cargo/config.toml names wasm-bindgen-test-runner as the runner
//! and webdriver.json holds Chromium's arguments). Natively this file compiles to nothing.
#![cfg(target_arch = "wasm32")]

use hump::profile::Profile;
use hump::web::state::{base64url_decode, base64url_encode, Design};
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn unit_conversions_work_in_the_browser() {
    assert_eq!(hump::kmh_to_ms(36.0), 10.0);
    assert_eq!(hump::ms_to_kmh(10.0), 36.0);
}

#[wasm_bindgen_test]
fn standard_gravity_is_exact() {
    assert_eq!(hump::G, 9.80665);
}

fn sample_design() -> Design {
    let mut d = Design::default();
    d.profile = Profile::Fourier {
        coefficients_m: vec![0.05, -0.01, 0.002],
        length_m: 4.5,
    };
    d.settings.crossing_kmh = 42.0;
    d.vehicles.car = d.vehicles.car.with("k_sf", 18_000.0).unwrap();
    d.pinned.push(hump::profile::preset("standard").unwrap());
    d
}

#[wasm_bindgen_test]
fn design_round_trips_through_serde_wasm_bindgen() {
    let d = sample_design();
    let ser = serde_wasm_bindgen::Serializer::json_compatible();
    let js = serde::Serialize::serialize(&d, &ser).unwrap();
    assert!(js.is_object());
    let back: Design = serde_wasm_bindgen::from_value(js).unwrap();
    assert_eq!(back, d);
}

#[wasm_bindgen_test]
fn design_round_trips_through_the_url_hash() {
    let d = sample_design();
    let hash = d.to_hash();
    assert!(hash.starts_with("#d="));
    assert!(hash[3..]
        .bytes()
        .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_'));
    assert_eq!(Design::from_hash(&hash).unwrap(), Some(d));
    assert_eq!(Design::from_hash("").unwrap(), None);
    assert_eq!(Design::from_hash("#section-2").unwrap(), None);
}

#[wasm_bindgen_test]
fn corrupt_hashes_give_errors_that_say_what_is_wrong() {
    let e = Design::from_hash("#d=%%%").unwrap_err();
    assert!(e.contains("base64url"), "{e}");
    let e = Design::from_hash(&format!("#d={}", base64url_encode(b"{\"version\":1"))).unwrap_err();
    assert!(e.contains("JSON"), "{e}");
    // A valid JSON design with an impossible vehicle value names the key.
    let mut v: serde_json::Value = serde_json::from_str(&sample_design().to_json()).unwrap();
    v["vehicles"]["car"]["m_b"] = serde_json::json!(-5.0);
    let e = Design::from_hash(&format!(
        "#d={}",
        base64url_encode(v.to_string().as_bytes())
    ))
    .unwrap_err();
    assert!(e.contains("m_b"), "{e}");
}

#[wasm_bindgen_test]
fn base64url_round_trips_every_length() {
    for n in 0..20u8 {
        let data: Vec<u8> = (0..n)
            .map(|i| i.wrapping_mul(37).wrapping_add(200))
            .collect();
        assert_eq!(base64url_decode(&base64url_encode(&data)).unwrap(), data);
    }
}

#[wasm_bindgen_test]
fn the_sweep_chart_renders_into_a_canvas_in_the_dom() {
    let doc = web_sys::window().unwrap().document().unwrap();
    let c: web_sys::HtmlCanvasElement = doc.create_element("canvas").unwrap().dyn_into().unwrap();
    c.set_id("test-sweep-canvas");
    c.set_width(640);
    c.set_height(360);
    doc.body().unwrap().append_child(&c).unwrap();
    hump::web::render_chart_into(
        "test-sweep-canvas",
        &hump::profile::preset("standard").unwrap(),
    )
    .unwrap();
    // Something other than white was drawn.
    let ctx: web_sys::CanvasRenderingContext2d =
        c.get_context("2d").unwrap().unwrap().dyn_into().unwrap();
    let data = ctx.get_image_data(0.0, 0.0, 640.0, 360.0).unwrap().data();
    let dark = data.chunks(4).filter(|p| p[0] < 128 && p[3] > 0).count();
    assert!(dark > 500, "only {dark} dark pixels");
    assert!(hump::web::render_chart_into(
        "no-such-canvas",
        &Profile::Sinusoidal {
            length_m: 3.7,
            height_m: 0.075
        }
    )
    .is_err());
}

fn design_with_options() -> Design {
    use hump::sim::unilateral::Contact;
    use hump::web::state::TireFilter;
    let mut d = sample_design();
    d.settings.contact = Contact::Unilateral;
    d.settings.enveloping = TireFilter::RigidDisc;
    d.settings.figure = "mtvv".into();
    d
}

#[wasm_bindgen_test]
fn new_options_round_trip_through_the_url_hash_and_serde_wasm_bindgen() {
    let d = design_with_options();
    d.validate().unwrap();
    assert_eq!(Design::from_hash(&d.to_hash()).unwrap(), Some(d.clone()));
    let ser = serde_wasm_bindgen::Serializer::json_compatible();
    let js = serde::Serialize::serialize(&d, &ser).unwrap();
    let back: Design = serde_wasm_bindgen::from_value(js).unwrap();
    assert_eq!(back, d);
    let json = d.to_json();
    assert!(json.contains(r#""contact": "unilateral""#), "{json}");
    assert!(json.contains(r#""enveloping": "rigid_disc""#), "{json}");
}

#[wasm_bindgen_test]
fn an_old_link_without_the_new_options_still_decodes_with_the_defaults() {
    use hump::sim::unilateral::Contact;
    use hump::web::state::TireFilter;
    // A link as the page wrote it before the options existed: settings without `contact`
    // and `enveloping`.
    let mut v = serde_json::to_value(sample_design()).unwrap();
    let settings = v["settings"].as_object_mut().unwrap();
    settings.remove("contact");
    settings.remove("enveloping");
    assert!(!v.to_string().contains("enveloping"));
    let hash = format!("#d={}", base64url_encode(v.to_string().as_bytes()));
    let d = Design::from_hash(&hash).unwrap().unwrap();
    assert_eq!(d.settings.contact, Contact::Linear);
    assert_eq!(d.settings.enveloping, TireFilter::None);
    assert_eq!(d.settings.crossing_kmh, 42.0);
    // An unknown filter is refused with a message, not a panic.
    let mut bad = serde_json::to_value(sample_design()).unwrap();
    bad["settings"]["enveloping"] = serde_json::json!("sponge");
    let hash = format!("#d={}", base64url_encode(bad.to_string().as_bytes()));
    assert!(Design::from_hash(&hash).is_err());
}
