//! The frame: what an animation frame does (evaluate, refine, draw), the animation clock, and
//! which views are near the viewport (IntersectionObserver, canvas sizes).

use super::*;

pub(super) fn request_frame() {
    FRAME_CB.with(|c| {
        if let (Some(cb), Some(w)) = (c.borrow().as_ref(), dom::window()) {
            let _ = w.request_animation_frame(cb.as_ref().unchecked_ref());
        }
    });
}

/// The canvas views that are drawn only while near the viewport (see [`observe_views`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum View {
    Profile = 0,
    Sweep = 1,
    Animation = 2,
    Histories = 3,
}

impl View {
    pub(super) const ALL: [View; 4] =
        [View::Profile, View::Sweep, View::Animation, View::Histories];

    pub(super) fn canvas_id(self) -> &'static str {
        match self {
            View::Profile => ids::PROFILE_CHART,
            View::Sweep => ids::SWEEP_CHART,
            View::Animation => ids::ANIMATION,
            View::Histories => ids::HISTORY_CHART,
        }
    }

    pub(super) fn of_canvas(id: &str) -> Option<View> {
        View::ALL.into_iter().find(|v| v.canvas_id() == id)
    }
}

/// How far outside the viewport a view counts as near (the IntersectionObserver's root
/// margin): a tenth of the viewport height above and below. The observer reports a view
/// coming near after the frame's layout and the next frame draws it, so a scroll of up to a
/// tenth of the screen a frame finds it drawn; a faster one shows a strip of the previous
/// picture (or of a hidden canvas) for one frame. A whole viewport height, as before, counted
/// the crossing's views as near while the sweep chart was watched during a drag once
/// sections 1 and 2 stood side by side: 5 ms a frame of views nobody could see.
pub(super) const NEAR_MARGIN: &str = "10% 0px 10% 0px";

/// Watches the canvas views and the comfort table: a view far from the viewport (or hidden) is
/// not drawn; when it comes near, it is drawn from the current results before it shows. The
/// watched crossings are simulated only while one of their views (comfort table, side view,
/// time histories) is near, and when one comes near.
///
/// Every canvas of the page (the optimizer's too) is also made `visibility: hidden` while far:
/// with software compositing Chromium copies each painted canvas into a new resource at every
/// commit, drawn or not (about 1 ms a frame of a drag for the crossing's two large canvases on
/// the 2-core VM), and a hidden one is not painted. Visibility leaves the layout alone.
pub(super) fn observe_views() -> Result<(), JsValue> {
    let cb = Closure::<dyn FnMut(js_sys::Array)>::new(|entries: js_sys::Array| {
        with_app(|app| {
            for entry in entries.iter() {
                let Ok(entry) = entry.dyn_into::<web_sys::IntersectionObserverEntry>() else {
                    continue;
                };
                let target = entry.target();
                if let Some(c) = target.dyn_ref::<HtmlCanvasElement>() {
                    let _ = c.style().set_property(
                        "visibility",
                        if entry.is_intersecting() {
                            "visible"
                        } else {
                            "hidden"
                        },
                    );
                }
                let id = target.id();
                if let Some(v) = View::of_canvas(&id) {
                    app.near[v as usize] = entry.is_intersecting();
                } else if id == ids::COMFORT {
                    app.comfort_near = entry.is_intersecting();
                } else if id == ids::VERDICT {
                    app.verdict_near = entry.is_intersecting();
                }
            }
            if app.crossings_stale && app.crossing_views_near() && app.sched.crossings_wanted() {
                request_frame();
            }
            let stale_near = View::ALL
                .iter()
                .any(|v| app.near[*v as usize] && app.stale[*v as usize]);
            let verdict_due = (app.verdict_near && app.verdict_stale) || app.verdict_pending();
            if (stale_near || verdict_due) && app.sched.redraw_wanted() {
                request_frame();
            }
        });
    });
    let init = web_sys::IntersectionObserverInit::new();
    init.set_root_margin(NEAR_MARGIN);
    let observer =
        web_sys::IntersectionObserver::new_with_options(cb.as_ref().unchecked_ref(), &init)?;
    for id in CANVASES
        .into_iter()
        .chain(crate::web::optimize::CANVASES)
        .chain([ids::COMFORT, ids::VERDICT])
    {
        if let Some(e) = by_id::<Element>(id) {
            observer.observe(&e);
        }
    }
    // Both live as long as the page.
    cb.forget();
    std::mem::forget(observer);
    Ok(())
}

/// The canvases of the page's views, whose displayed widths [`dom::client_width`] keeps.
pub(super) const CANVASES: [&str; 6] = [
    ids::PROFILE_CHART,
    ids::SWEEP_CHART,
    ids::ANIMATION,
    ids::HISTORY_CHART,
    "gauge-residuals",
    crate::web::coeffs::CANVAS_ID,
];

/// Watches the view canvases: when one's displayed width changes (window resized, a hidden
/// section shown), its kept width is updated and every view is drawn again.
pub(super) fn observe_canvas_sizes() -> Result<(), JsValue> {
    let cb = Closure::<dyn FnMut(js_sys::Array)>::new(|entries: js_sys::Array| {
        let mut changed = false;
        for entry in entries.iter() {
            let Ok(entry) = entry.dyn_into::<web_sys::ResizeObserverEntry>() else {
                continue;
            };
            let Ok(c) = entry.target().dyn_into::<HtmlCanvasElement>() else {
                continue;
            };
            // The observer runs after layout, so this read is free.
            let id = c.id();
            let old = dom::keep_client_width(&id, c.client_width());
            if id == crate::web::coeffs::CANVAS_ID {
                if old.is_some_and(|old| old != c.client_width()) {
                    crate::web::coeffs::redraw();
                }
            } else {
                changed |= old.is_some_and(|old| old != c.client_width());
            }
        }
        if changed {
            with_app(|app| app.changed());
        }
    });
    let observer = web_sys::ResizeObserver::new(cb.as_ref().unchecked_ref())?;
    for id in CANVASES {
        if let Some(c) = by_id::<Element>(id) {
            observer.observe(&c);
        }
    }
    // Both live as long as the page.
    cb.forget();
    std::mem::forget(observer);
    Ok(())
}

impl Page {
    pub(super) fn on_frame(&mut self, ts: f64) {
        let pending = Pending {
            progress: self.progress.as_ref().is_some_and(|p| !p.complete()),
            fill: self.fill.is_some(),
            bottoming: self.progress.is_none() && self.bottoming.iter().any(Option::is_none),
            verdict: self.verdict_pending(),
        };
        let frame = self.sched.frame(dom::now_ms(), pending);
        match frame.work {
            Work::Compute => self.compute_and_draw(),
            Work::Progress => {
                let t0 = dom::now_ms();
                self.work_t0 = t0;
                if let Err(e) = self.advance_progress() {
                    message(&format!("Evaluation failed: {e}"));
                    self.progress = None;
                }
                self.stale[View::Sweep as usize] = true;
                self.draw_near();
                self.timed("numbers", |app| app.draw_numbers());
                if self.verdict_near {
                    self.draw_verdict_speeds();
                }
                self.record("sweep refinement", dom::now_ms() - t0);
            }
            Work::Fill => {
                let t0 = dom::now_ms();
                if let Err(e) = self.fill_sweeps() {
                    message(&format!("Evaluation failed: {e}"));
                    self.fill = None;
                }
                self.stale[View::Sweep as usize] = true;
                self.draw_near();
                self.timed("numbers", |app| app.draw_numbers());
                if self.verdict_near {
                    self.draw_verdict_speeds();
                }
                self.record("sweep fill (after a drag)", dom::now_ms() - t0);
            }
            Work::Crossings => self.refresh_crossings(),
            Work::Draw => self.draw_near(),
            Work::Bottoming => {
                if let Err(e) = self.compute_bottoming() {
                    message(&format!("Evaluation failed: {e}"));
                    self.bottoming = [Some([None; 3]); 2];
                }
                self.timed("numbers", |app| app.draw_numbers());
            }
            Work::Verdict => self.compute_verdict_lane(),
            Work::Idle => {}
        }
        if frame.request_frame {
            request_frame();
        }
        if self.playing {
            let dt = self
                .last_ts
                .map_or(0.0, |l| (ts - l) / 1000.0)
                .clamp(0.0, 0.1);
            self.last_ts = Some(ts);
            let rate = dom::select_value("rate")
                .and_then(|r| r.parse::<f64>().ok())
                .unwrap_or(0.25);
            self.anim_t += dt * rate;
            let end = self.crossing_end();
            if self.anim_t > end {
                self.anim_t = 0.0;
            }
            set_input(
                "scrub",
                &format!("{:.0}", 1000.0 * self.anim_t / end.max(1e-9)),
            );
            self.draw_crossing();
            self.schedule();
        }
    }

    pub(super) fn toggle_play(&mut self) {
        self.playing = !self.playing;
        self.last_ts = None;
        set_text("play", if self.playing { "Pause" } else { "Play" });
        if self.playing {
            self.schedule();
        }
    }

    pub(super) fn crossing_end(&self) -> f64 {
        self.crossings
            .as_ref()
            .map(|c| {
                c.iter()
                    .filter_map(|x| x.t.last().copied())
                    .fold(0.0, f64::max)
            })
            .unwrap_or(1.0)
            .max(1e-3)
    }
}
