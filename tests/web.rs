//! Browser tests: the crate compiled to wasm32 and run in headless Chromium.
//!
//! `CHROMEDRIVER=/usr/bin/chromedriver cargo test --target wasm32-unknown-unknown --no-default-features --test web`
//! (scripts/test.sh does this; .cargo/config.toml names wasm-bindgen-test-runner as the runner
//! and webdriver.json holds Chromium's arguments). Natively this file compiles to nothing.
#![cfg(target_arch = "wasm32")]

use hump::design::Design;
use hump::profile::Profile;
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

/// A 2 px × 200 px test canvas in the document, with its 2D context.
fn line_canvas(
    id: &str,
) -> (
    web_sys::HtmlCanvasElement,
    web_sys::CanvasRenderingContext2d,
) {
    let doc = web_sys::window().unwrap().document().unwrap();
    let c: web_sys::HtmlCanvasElement = doc.create_element("canvas").unwrap().dyn_into().unwrap();
    c.set_id(id);
    c.set_width(200);
    c.set_height(200);
    doc.body().unwrap().append_child(&c).unwrap();
    let ctx = c.get_context("2d").unwrap().unwrap().dyn_into().unwrap();
    (c, ctx)
}

/// Darkness (255 − red) of every pixel of a 200 × 200 canvas, row by row.
fn darkness(ctx: &web_sys::CanvasRenderingContext2d) -> Vec<f64> {
    let data = ctx.get_image_data(0.0, 0.0, 200.0, 200.0).unwrap().data();
    data.chunks(4).map(|p| 255.0 - f64::from(p[0])).collect()
}

/// Per inked column in 40..160, the ink-weighted mean row and the ink's spread (RMS about
/// it), px: their averages over those columns, and the ink of the whole canvas.
fn line_position_and_width(ink: &[f64]) -> (f64, f64, f64) {
    let (mut pos, mut width, mut n) = (0.0, 0.0, 0.0);
    for x in 40..160 {
        let col: Vec<(f64, f64)> = (0..200).map(|y| (y as f64, ink[y * 200 + x])).collect();
        let m: f64 = col.iter().map(|c| c.1).sum();
        if m <= 0.0 {
            continue;
        }
        let mean = col.iter().map(|c| c.0 * c.1).sum::<f64>() / m;
        let var = col.iter().map(|c| (c.0 - mean).powi(2) * c.1).sum::<f64>() / m;
        pos += mean;
        width += var.sqrt();
        n += 1.0;
    }
    (pos / n, width / n, ink.iter().sum())
}

#[wasm_bindgen_test]
fn an_opaque_two_pixel_line_covers_what_a_plain_two_pixel_stroke_covers() {
    use plotters::prelude::*;
    // The page's backend draws an opaque 2 px line as four 1 px strokes half a pixel apart
    // (src/web/canvas.rs); it must put its ink where the browser's own 2 px stroke does (mean
    // position within 0.05 px) and about as much of it: a 2 × 2 brush is heavier on a slant
    // (measured in headless Chromium: spread up to 11 %, ink up to 17 % more at slopes of
    // 1/4 to 3/4, the same when level or near 45°), so within 15 % and 20 %.
    let lines: [[(i32, i32); 2]; 8] = [
        [(10, 100), (190, 100)],
        [(10, 78), (190, 123)],
        [(10, 60), (190, 140)],
        [(10, 150), (190, 30)],
        [(10, 168), (190, 33)],
        [(10, 20), (190, 190)],
        [(10, 10), (190, 199)],
        [(60, 10), (140, 190)],
    ];
    for (i, l) in lines.iter().enumerate() {
        let (brush, _) = line_canvas(&format!("brush-line-{i}"));
        {
            let be = hump::web::canvas::FastCanvas::new(brush.clone()).unwrap();
            let area = be.into_drawing_area();
            area.fill(&WHITE).unwrap();
            area.draw(&PathElement::new(l.to_vec(), BLACK.stroke_width(2)))
                .unwrap();
            area.present().unwrap();
        }
        let bctx: web_sys::CanvasRenderingContext2d = brush
            .get_context("2d")
            .unwrap()
            .unwrap()
            .dyn_into()
            .unwrap();
        let (_, plain) = line_canvas(&format!("plain-line-{i}"));
        plain.set_fill_style_str("#fff");
        plain.fill_rect(0.0, 0.0, 200.0, 200.0);
        plain.set_stroke_style_str("#000");
        plain.set_line_width(2.0);
        plain.begin_path();
        plain.move_to(f64::from(l[0].0), f64::from(l[0].1));
        plain.line_to(f64::from(l[1].0), f64::from(l[1].1));
        plain.stroke();
        let (bp, bw, bt) = line_position_and_width(&darkness(&bctx));
        let (pp, pw, pt) = line_position_and_width(&darkness(&plain));
        assert!(bt > 0.0 && pt > 0.0, "line {i}: no ink");
        assert!(
            (bp - pp).abs() < 0.05,
            "line {i}: brush at row {bp:.3}, stroke at {pp:.3}"
        );
        assert!(
            (bw / pw - 1.0).abs() < 0.15,
            "line {i}: spread {bw:.3} against {pw:.3} px"
        );
        assert!(
            (bt / pt - 1.0).abs() < 0.2,
            "line {i}: ink {bt:.0} against {pt:.0}"
        );
    }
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

// ---- the mounted page: coefficient bars and the optimize panel's settings ---------------------

/// Mounts index.html's body into this test page once and starts the app on it (no CSS: the
/// canvases keep their HTML sizes).
fn mount_page() -> web_sys::Document {
    let doc = web_sys::window().unwrap().document().unwrap();
    if doc.get_element_by_id("profile-chart").is_none() {
        let html = include_str!("../index.html");
        let body = html
            .split("<body>")
            .nth(1)
            .and_then(|b| b.split("</body>").next())
            .unwrap();
        let page = doc.create_element("div").unwrap();
        page.set_inner_html(body);
        doc.body().unwrap().append_child(&page).unwrap();
        hump::web::start().unwrap();
    }
    doc
}

fn input(id: &str) -> web_sys::HtmlInputElement {
    web_sys::window()
        .unwrap()
        .document()
        .unwrap()
        .get_element_by_id(id)
        .unwrap_or_else(|| panic!("no #{id}"))
        .dyn_into()
        .unwrap()
}

fn fire(id: &str, event: &str) {
    let init = web_sys::EventInit::new();
    init.set_bubbles(true);
    let e = web_sys::Event::new_with_event_init_dict(event, &init).unwrap();
    input(id).dispatch_event(&e).unwrap();
}

/// A pointer event at the viewport point (x, y) on the coefficient chart.
fn pointer(kind: &str, (x, y): (f64, f64)) {
    let init = web_sys::PointerEventInit::new();
    init.set_bubbles(true);
    init.set_cancelable(true);
    init.set_pointer_id(7);
    init.set_pointer_type("touch");
    init.set_is_primary(true);
    init.set_client_x(x.round() as i32);
    init.set_client_y(y.round() as i32);
    let e = web_sys::PointerEvent::new_with_event_init_dict(kind, &init).unwrap();
    let c = web_sys::window()
        .unwrap()
        .document()
        .unwrap()
        .get_element_by_id("coeff-chart")
        .unwrap();
    c.dispatch_event(&e).unwrap();
}

async fn sleep_ms(ms: i32) {
    let p = js_sys::Promise::new(&mut |resolve, _| {
        web_sys::window()
            .unwrap()
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms)
            .unwrap();
    });
    wasm_bindgen_futures::JsFuture::from(p).await.unwrap();
}

fn num(id: &str) -> f64 {
    input(id).value().parse().unwrap()
}

/// The design the page last saved to localStorage.
fn stored_design() -> Design {
    let text = web_sys::window()
        .unwrap()
        .local_storage()
        .unwrap()
        .unwrap()
        .get_item(hump::design::STORAGE_KEY)
        .unwrap()
        .expect("nothing saved");
    Design::from_json(&text).unwrap()
}

fn chart_label() -> String {
    mount_page()
        .get_element_by_id("coeff-chart")
        .unwrap()
        .get_attribute("aria-label")
        .unwrap_or_default()
}

#[wasm_bindgen_test]
async fn dragging_a_coefficient_bar_moves_the_slider_the_number_box_and_the_saved_design() {
    mount_page();
    // Start from a known Fourier design through a preset.
    let preset: web_sys::HtmlSelectElement = mount_page()
        .get_element_by_id("preset")
        .unwrap()
        .dyn_into()
        .unwrap();
    preset.set_value("case3");
    preset
        .dispatch_event(&web_sys::Event::new("change").unwrap())
        .unwrap();
    assert!(
        (num("a1") - 6.91).abs() < 0.01,
        "a1 = {}",
        input("a1").value()
    );
    assert!(chart_label().contains("a1 +6.91"), "{}", chart_label());

    // Press on bar a1 at 4 cm, drag it to −3 cm, release.
    pointer(
        "pointerdown",
        hump::web::coeffs::bar_point(1, 4.0).expect("bars drawn"),
    );
    assert!(
        (num("a1") - 4.0).abs() < 0.2,
        "a1 = {}",
        input("a1").value()
    );
    assert_eq!(input("a1-num").value(), input("a1").value());
    pointer(
        "pointermove",
        hump::web::coeffs::bar_point(1, -3.0).unwrap(),
    );
    assert!(
        (num("a1") + 3.0).abs() < 0.2,
        "a1 = {}",
        input("a1").value()
    );
    assert_eq!(input("a1-num").value(), input("a1").value());
    pointer("pointerup", hump::web::coeffs::bar_point(1, -3.0).unwrap());
    let a1 = num("a1");
    assert!(
        chart_label().contains(&format!("a1 {a1:+.2}")),
        "{}",
        chart_label()
    );
    // The other coefficients stayed.
    assert!((num("a2") - 0.31).abs() < 0.01);
    // Past the slider's bound the value is clamped to it.
    pointer("pointerdown", hump::web::coeffs::bar_point(2, 1.0).unwrap());
    pointer(
        "pointermove",
        hump::web::coeffs::bar_point(2, 80.0).unwrap(),
    );
    pointer("pointerup", hump::web::coeffs::bar_point(2, 80.0).unwrap());
    assert_eq!(num("a2"), 20.0);
    // Saved like a slider change (the page writes after 400 ms of quiet).
    sleep_ms(700).await;
    let Profile::Fourier { coefficients_m, .. } = stored_design().profile else {
        panic!("not a Fourier design");
    };
    assert!(
        (coefficients_m[0] - a1 / 100.0).abs() < 1e-9,
        "{coefficients_m:?}"
    );
    assert!((coefficients_m[1] - 0.2).abs() < 1e-9, "{coefficients_m:?}");

    // Sliders move the bars too.
    input("a3").set_value("-5");
    fire("a3", "input");
    fire("a3", "change");
    assert!(chart_label().contains("a3 -5.00"), "{}", chart_label());

    // A shape that is not a Fourier series: no bars, a caption, and a press changes nothing.
    preset.set_value("speed-table");
    preset
        .dispatch_event(&web_sys::Event::new("change").unwrap())
        .unwrap();
    assert!(
        chart_label().contains("convert to Fourier to edit coefficients"),
        "{}",
        chart_label()
    );
    let before = input("a1").value();
    pointer("pointerdown", hump::web::coeffs::bar_point(1, 5.0).unwrap());
    pointer("pointerup", hump::web::coeffs::bar_point(1, 5.0).unwrap());
    assert_eq!(input("a1").value(), before);
    assert!(!matches!(
        stored_design_after(700).await.profile,
        Profile::Fourier { .. }
    ));
}

async fn stored_design_after(ms: i32) -> Design {
    sleep_ms(ms).await;
    stored_design()
}

#[wasm_bindgen_test]
async fn the_optimize_panel_settings_are_saved_and_bad_ones_are_flagged() {
    mount_page();
    let population = input("opt-population");
    population.set_value("57");
    fire("opt-population", "input");
    fire("opt-population", "change");
    input("opt-seed").set_value("1234");
    fire("opt-seed", "change");
    let envelope = input("opt-envelope");
    envelope.set_checked(true);
    fire("opt-envelope", "change");
    let d = stored_design_after(700).await;
    assert_eq!(d.optimize.population, 57);
    assert_eq!(d.optimize.seed, Some(1234));
    assert!(d.optimize.envelope);
    // The link carries them too.
    let hash = web_sys::window().unwrap().location().hash().unwrap();
    assert_eq!(
        Design::from_hash(&hash).unwrap().unwrap().optimize,
        d.optimize
    );
    // A bad value is flagged; the last good one stays in the design.
    population.set_value("1");
    fire("opt-population", "change");
    assert_eq!(
        population.get_attribute("aria-invalid").as_deref(),
        Some("true")
    );
    let msg = mount_page()
        .get_element_by_id("opt-message")
        .unwrap()
        .text_content()
        .unwrap_or_default();
    assert!(
        msg.contains("Population") && msg.contains("last good"),
        "{msg}"
    );
    assert_eq!(stored_design_after(700).await.optimize.population, 57);
    // Correcting it clears the flag.
    population.set_value("40");
    fire("opt-population", "change");
    assert_eq!(population.get_attribute("aria-invalid"), None);
    assert_eq!(stored_design_after(700).await.optimize.population, 40);
}
