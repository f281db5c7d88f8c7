//! The benchmark hooks (`humpBench`): scripted drags and their timings.

use super::*;

pub(super) fn next_frame() -> js_sys::Promise {
    js_sys::Promise::new(&mut |resolve, _| {
        if let Some(w) = dom::window() {
            let _ = w.request_animation_frame(&resolve);
        }
    })
}

pub(super) fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

/// Resolves in the first task after the current one: inside a frame callback, after that
/// frame's style, layout, paint and commit (a message to oneself is a task, queued behind them).
pub(super) async fn after_rendering() -> Result<(), JsValue> {
    let channel = web_sys::MessageChannel::new()?;
    let arrived = js_sys::Promise::new(&mut |resolve, _| {
        channel.port1().set_onmessage(Some(&resolve));
    });
    channel.port2().post_message(&JsValue::NULL)?;
    wasm_bindgen_futures::JsFuture::from(arrived).await?;
    // Held until here so that the ports live until the message has arrived.
    drop(channel);
    Ok(())
}

/// Unmeasured steps before a bench's drag. The first frames after the switch to `allViews`
/// draw, for the first time, views that were far: canvases take their sizes, fonts are
/// measured, the comfort table is built, new code is compiled (33–38 ms a frame for the first
/// two in a trace, against 18–20 for the rest). A window tall enough to show every view has
/// paid for those at load, not during a drag.
const BENCH_WARMUP_STEPS: i64 = 3;

/// The promise behind `humpBench(steps)`: `steps` scripted `input` events on `a1`, one per
/// frame, each dispatched from a frame callback (as a real drag's events arrive once per
/// frame), after `BENCH_WARMUP_STEPS` (3) unmeasured ones. Per step three times from just before
/// the event:
///
/// - `p50_ms`/`p95_ms`/`max_ms`: until every view near the viewport has been repainted with
///   the new value *and* the browser has rendered the frame that shows it (style, layout,
///   paint, commit): the first task after that frame;
/// - `drawn_p50_ms`/`drawn_p95_ms`: until the page has drawn every near view (its own work);
/// - `next_frame_p50_ms`/`next_frame_p95_ms`: until the next animation frame callback after the
///   event, the measure used before; it cannot be shorter than one frame interval (16.7 ms at
///   60 Hz) however little the page does, as the event is dispatched in a frame callback.
///
/// `offscreen_skipped` counts, per canvas view, the repaints left out because the view was far
/// from the viewport (more than a tenth of the viewport height away, or hidden); such a view is drawn when it
/// comes near. `near_views` lists the views drawn; `crossings_skipped` counts the evaluations
/// that left out the watched crossings because none of their views (comfort table, side view,
/// time histories) was near. With `all_views` every view counts as near for the run: the work
/// of a page that simulates and draws everything each frame, as a window tall enough to show
/// every view does (the verdict panel's tables then wait for the design to rest, as they do
/// whenever the panel is near).
pub fn bench_promise(steps: u32, all_views: bool) -> js_sys::Promise {
    wasm_bindgen_futures::future_to_promise(async move {
        let slider = by_id::<HtmlInputElement>("a1").ok_or("no slider a1 on this page")?;
        let original = slider.value();
        let start: f64 = original.parse().unwrap_or(5.0);
        with_app(|app| {
            app.compute_ms.clear();
            app.phases.clear();
            app.skipped = [0; 4];
            app.crossings_skipped = 0;
            app.bench_all_views = all_views;
        });
        let mut times = Vec::with_capacity(steps as usize);
        let mut drawn = Vec::with_capacity(steps as usize);
        let mut next_frame_times = Vec::with_capacity(steps as usize);
        wasm_bindgen_futures::JsFuture::from(next_frame()).await?;
        let steps_i = i64::from(steps.max(1));
        for i in -BENCH_WARMUP_STEPS..steps_i {
            if i == 0 {
                with_app(|app| {
                    app.compute_ms.clear();
                    app.phases.clear();
                    app.skipped = [0; 4];
                    app.crossings_skipped = 0;
                });
            }
            let phase = i as f64 / steps_i as f64;
            let v = (start + 3.0 * (2.0 * std::f64::consts::PI * phase).sin())
                .clamp(-A_MAX_CM, A_MAX_CM);
            let t0 = dom::now_ms();
            slider.set_value(&format!("{v:.2}"));
            let ev = web_sys::Event::new_with_event_init_dict("input", &{
                let init = web_sys::EventInit::new();
                init.set_bubbles(true);
                init
            })?;
            slider.dispatch_event(&ev)?;
            // Handled at once, or (when this frame has already computed) in the next frame.
            let mut frames = 0;
            while with_app(|app| app.sched.compute_owed()).unwrap_or(false) && frames < 10 {
                wasm_bindgen_futures::JsFuture::from(next_frame()).await?;
                frames += 1;
            }
            let drawn_ms = dom::now_ms() - t0;
            after_rendering().await?;
            let rendered_ms = dom::now_ms() - t0;
            wasm_bindgen_futures::JsFuture::from(next_frame()).await?;
            if i >= 0 {
                drawn.push(drawn_ms);
                times.push(rendered_ms);
                next_frame_times.push(dom::now_ms() - t0);
            }
        }
        slider.set_value(&original);
        let ev = web_sys::Event::new_with_event_init_dict("input", &{
            let init = web_sys::EventInit::new();
            init.set_bubbles(true);
            init
        })?;
        slider.dispatch_event(&ev)?;
        with_app(|app| app.bench_all_views = false);
        let mut compute = with_app(|app| app.compute_ms.clone()).unwrap_or_default();
        compute.sort_by(f64::total_cmp);
        times.sort_by(f64::total_cmp);
        drawn.sort_by(f64::total_cmp);
        next_frame_times.sort_by(f64::total_cmp);
        let out = js_sys::Object::new();
        let set = |k: &str, v: f64| {
            let _ = js_sys::Reflect::set(&out, &JsValue::from_str(k), &JsValue::from_f64(v));
        };
        set("steps", times.len() as f64);
        set("p50_ms", percentile(&times, 0.5));
        set("p95_ms", percentile(&times, 0.95));
        set("max_ms", times.last().copied().unwrap_or(f64::NAN));
        set("drawn_p50_ms", percentile(&drawn, 0.5));
        set("drawn_p95_ms", percentile(&drawn, 0.95));
        set("next_frame_p50_ms", percentile(&next_frame_times, 0.5));
        set("next_frame_p95_ms", percentile(&next_frame_times, 0.95));
        set("compute_p50_ms", percentile(&compute, 0.5));
        set("compute_p95_ms", percentile(&compute, 0.95));
        let (skipped, near, crossings_skipped) =
            with_app(|app| (app.skipped, app.near, app.crossings_skipped)).unwrap_or_default();
        set("crossings_skipped", f64::from(crossings_skipped));
        let offscreen = js_sys::Object::new();
        let near_views = js_sys::Array::new();
        for v in View::ALL {
            let _ = js_sys::Reflect::set(
                &offscreen,
                &JsValue::from_str(v.canvas_id()),
                &JsValue::from_f64(f64::from(skipped[v as usize])),
            );
            if near[v as usize] {
                near_views.push(&JsValue::from_str(v.canvas_id()));
            }
        }
        let _ = js_sys::Reflect::set(&out, &JsValue::from_str("offscreen_skipped"), &offscreen);
        let _ = js_sys::Reflect::set(&out, &JsValue::from_str("near_views"), &near_views);
        // Per part of the frame: "p50 / p95 ms (n runs)".
        let breakdown = js_sys::Object::new();
        for (name, mut v) in with_app(|app| app.phases.clone()).unwrap_or_default() {
            v.sort_by(f64::total_cmp);
            let text = format!(
                "{:.2} / {:.2} ms ({} runs)",
                percentile(&v, 0.5),
                percentile(&v, 0.95),
                v.len()
            );
            let _ = js_sys::Reflect::set(
                &breakdown,
                &JsValue::from_str(name),
                &JsValue::from_str(&text),
            );
        }
        let _ = js_sys::Reflect::set(&out, &JsValue::from_str("breakdown"), &breakdown);
        Ok(out.into())
    })
}
