//! The browser page (wasm32 only): the one place with JS-facing code.
//!
//! [`start`] installs the panic hooks first, restores the design (URL hash, then
//! localStorage, then the default), builds the controls, draws every view once and then marks
//! the page ready (`<body data-ready="true">`). A slider's input event (or a drag of the
//! profile) evaluates and repaints at once when the current frame has not done so yet, so the
//! frame being made shows it; any other change, and any further event in that frame, only
//! updates the [`crate::design::Design`] and asks for an animation frame, which evaluates once: a burst
//! of events costs one evaluation per frame. Every change updates the numbers and every canvas
//! view near the viewport (within a tenth of its height); a view farther away, or hidden, is
//! drawn from the current results when it comes near (an IntersectionObserver says when).
//!
//! Layout: `dom` (DOM helpers), `ids` (the element ids several files name), [`canvas`] (the
//! plotters backend, public for the browser tests), `page` (the page's one owner, `Page`, with
//! one file per job under `page/`: frame, compute, render, events, persist, export, bench),
//! [`coeffs`] (the draggable bar chart of the coefficients), [`optimize`] (the optimize panel:
//! weights, GA/DE, convergence chart; it gets an `optimize::Host` at mount and never imports
//! the page), [`worker`] (the Web Worker that runs the optimizer: the same module instantiated
//! a second time). What a frame does is decided by the core's [`crate::design::scheduler`];
//! the sweep filled in over frames is [`crate::metrics::progressive`].

pub mod canvas;
pub mod coeffs;
mod dom;
mod ids;
pub mod optimize;
mod page;
pub mod worker;

use wasm_bindgen::prelude::*;

pub use page::{bench_promise, render_chart_into};

/// Entry point, run by the wasm-bindgen glue as soon as the module is instantiated.
///
/// Sets `console_error_panic_hook` first (plus a hook that shows the panic on the page), then
/// mounts the app. Errors are returned to JS and shown in `#message`, never unwrapped.
#[wasm_bindgen(start)]
pub fn start() -> Result<(), JsValue> {
    install_panic_hook();
    // The test harness loads this module without the page: mount only where it exists.
    if dom::by_id::<web_sys::Element>(ids::PROFILE_CHART).is_none() {
        return Ok(());
    }
    if let Err(e) = page::mount() {
        let text = e.as_string().unwrap_or_else(|| format!("{e:?}"));
        dom::set_text(ids::MESSAGE, &format!("The page could not start: {text}"));
        return Err(e);
    }
    coeffs::mount();
    optimize::mount(optimize::Host {
        design: page::current_design,
        apply: page::apply_outcome,
    });
    expose_bench()?;
    mark_ready()?;
    run_bench_from_query();
    Ok(())
}

/// `?bench=N` in the URL (`&all=1`: every view drawn) runs [`hump_bench`] once after start and writes its JSON result into
/// `<pre id="bench-result">` (for headless runs that cannot call JS).
fn run_bench_from_query() {
    let search = dom::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    let Some(n) = search
        .trim_start_matches('?')
        .split('&')
        .find_map(|kv| kv.strip_prefix("bench="))
        .and_then(|n| n.parse::<u32>().ok())
    else {
        return;
    };
    let all = search.split(['?', '&']).any(|kv| kv == "all=1");
    wasm_bindgen_futures::spawn_local(async move {
        let text = match wasm_bindgen_futures::JsFuture::from(bench_promise(n, all)).await {
            Ok(v) => js_sys::JSON::stringify(&v)
                .ok()
                .and_then(|s| s.as_string())
                .unwrap_or_default(),
            Err(e) => format!("bench failed: {e:?}"),
        };
        if let Some(doc) = dom::document() {
            if let (Ok(pre), Some(body)) = (doc.create_element("pre"), doc.body()) {
                pre.set_id("bench-result");
                pre.set_text_content(Some(&text));
                let _ = body.append_child(&pre);
            }
        }
    });
}

/// Sets `window.humpBench(steps = 60, allViews = false)` and
/// `window.humpBenchGa(generations = 1000)` (see [`optimize::bench_ga`]; a promise of its
/// report) for the browser benchmark driver.
fn expose_bench() -> Result<(), JsValue> {
    let window = dom::window().ok_or("no window")?;
    let f =
        Closure::<dyn Fn(JsValue, JsValue) -> js_sys::Promise>::new(|n: JsValue, all: JsValue| {
            let steps = n
                .as_f64()
                .filter(|v| v.is_finite() && *v >= 1.0)
                .unwrap_or(60.0);
            bench_promise(steps.min(10_000.0) as u32, all.is_truthy())
        });
    js_sys::Reflect::set(&window, &JsValue::from_str("humpBench"), f.as_ref())?;
    f.forget();
    let f = Closure::<dyn Fn(JsValue) -> js_sys::Promise>::new(|n: JsValue| {
        let generations =
            n.as_f64()
                .filter(|v| v.is_finite() && *v >= 1.0)
                .unwrap_or(1000.0)
                .min(crate::design::optimize::MAX_GENERATIONS as f64) as usize;
        let result = optimize::bench_ga(generations)
            .and_then(|r| serde_wasm_bindgen::to_value(&r).map_err(|e| e.to_string()));
        match result {
            Ok(v) => js_sys::Promise::resolve(&v),
            Err(e) => js_sys::Promise::reject(&JsValue::from_str(&e)),
        }
    });
    js_sys::Reflect::set(&window, &JsValue::from_str("humpBenchGa"), f.as_ref())?;
    f.forget();
    Ok(())
}

/// Installs `console_error_panic_hook` and a hook that tells the user.
pub fn install_panic_hook() {
    console_error_panic_hook::set_once();
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        previous(info);
        dom::set_text(
            ids::MESSAGE,
            &format!(
                "Internal error — the page stopped working: {info}. Reload the page: your \
                 design is kept in the link and in this browser."
            ),
        );
        if let Some(body) = dom::document().and_then(|d| d.body()) {
            let _ = body.dataset().set("panicked", "true");
        }
    }));
}

/// Sets `document.body.dataset.ready = "true"` and writes "ready" into `#status`.
fn mark_ready() -> Result<(), JsValue> {
    let document = dom::document().ok_or_else(|| JsValue::from_str("no window.document"))?;
    if let Some(status) = document.get_element_by_id("status") {
        status.set_text_content(Some("ready"));
    }
    let body = document
        .body()
        .ok_or_else(|| JsValue::from_str("document has no <body>"))?;
    body.dataset().set("ready", "true")
}

/// Benchmark hook (also set as `window.humpBench`): drags `a1` through `steps` scripted
/// input events, each awaited until every view near the viewport is repainted and the frame
/// that shows it rendered (`all_views`: every view, near or not). Resolves to `{steps, p50_ms,
/// p95_ms, max_ms, drawn_p50_ms, next_frame_p50_ms, compute_p50_ms, breakdown,
/// offscreen_skipped, ...}`; [`bench_promise`] says what each time spans.
#[wasm_bindgen(js_name = humpBench)]
pub fn hump_bench(steps: u32, all_views: bool) -> js_sys::Promise {
    bench_promise(steps, all_views)
}
