//! Wiring events: the controls' listeners and what each input does to the design.

use super::*;

pub(super) fn build_static_controls() {
    for k in 0..2 {
        if let (Some(sel), Some(doc)) = (
            by_id::<HtmlSelectElement>(&format!("lane{k}-preset")),
            dom::document(),
        ) {
            for p in crate::model::presets() {
                if let Ok(o) = doc.create_element("option") {
                    let _ = o.set_attribute("value", p.name);
                    let _ = o.set_attribute("title", p.title);
                    o.set_text_content(Some(&format!("{} ({})", p.name, p.rider)));
                    let _ = sel.append_child(&o);
                }
            }
        }
    }
    if let Some(sel) = by_id::<HtmlSelectElement>(ids::PRESET) {
        let doc = dom::document();
        if let Some(doc) = doc {
            let add = |value: &str, text: &str| {
                if let Ok(o) = doc.create_element("option") {
                    let _ = o.set_attribute("value", value);
                    o.set_text_content(Some(text));
                    let _ = sel.append_child(&o);
                }
            };
            add("", "— custom design —");
            for p in presets() {
                add(p.name, p.title);
            }
        }
    }
}

pub(super) fn wire() {
    // Sliders and number boxes of the coefficients (delegated: rows are rebuilt).
    dom::listen_id("coeffs", "input", |e| {
        let Some(id) = target_id(&e) else { return };
        on_app(move |app| app.on_coeff_input(&id, false));
    });
    dom::listen_id("coeffs", "change", |e| {
        let Some(id) = target_id(&e) else { return };
        on_app(move |app| app.on_coeff_input(&id, true));
    });
    dom::listen_id(ids::PRESET, "change", |_| {
        on_app(move |app| app.on_preset());
    });
    dom::listen_id("to-fourier", "click", |_| {
        on_app(move |app| app.convert_to_fourier());
    });
    dom::listen_id("add-term", "click", |_| {
        on_app(move |app| app.change_terms(1));
    });
    dom::listen_id("remove-term", "click", |_| {
        on_app(move |app| app.change_terms(-1));
    });
    dom::listen_id("pin", "click", |_| {
        on_app(move |app| {
            if app.design.pinned.len() >= 4 {
                app.design.pinned.remove(0);
            }
            app.design.pinned.push(app.design.profile.clone());
            app.refs_stale = true;
            app.changed();
        });
    });
    dom::listen_id("unpin", "click", |_| {
        on_app(move |app| {
            app.design.pinned.clear();
            app.refs_stale = true;
            app.changed();
        });
    });
    for f in &SETTINGS {
        let id = f.id;
        dom::listen_id(id, "change", move |_| {
            on_app(move |app| app.on_settings(id));
        });
        if f.live {
            dom::listen_id(id, "input", move |_| {
                on_app(move |app| app.on_settings(id));
            });
        }
    }
    // Profile drag.
    if let Some(c) = by_id::<web_sys::EventTarget>(ids::PROFILE_CHART) {
        dom::listen(&c, "pointerdown", |e| {
            let Ok(pe) = e.dyn_into::<web_sys::PointerEvent>() else {
                return;
            };
            if let Some(t) = pe.target().and_then(|t| t.dyn_into::<Element>().ok()) {
                let _ = t.set_pointer_capture(pe.pointer_id());
            }
            pe.prevent_default();
            on_app(move |app| {
                app.dragging = true;
                app.drag_to(&pe);
            });
        });
        dom::listen(&c, "pointermove", |e| {
            let Ok(pe) = e.dyn_into::<web_sys::PointerEvent>() else {
                return;
            };
            on_app(move |app| {
                if app.dragging {
                    app.drag_to(&pe);
                }
            });
        });
        for ev in ["pointerup", "pointercancel"] {
            dom::listen(&c, ev, |_| {
                on_app(move |app| {
                    if app.dragging {
                        app.dragging = false;
                        app.changed();
                    }
                });
            });
        }
    }
    // Playback.
    dom::listen_id("play", "click", |_| {
        on_app(move |app| app.toggle_play());
    });
    dom::listen_id("scrub", "input", |_| {
        on_app(move |app| {
            let f = dom::number("scrub", "time").unwrap_or(0.0) / 1000.0;
            app.playing = false;
            set_text("play", "Play");
            app.anim_t = f * app.crossing_end();
            app.draw_crossing();
        });
    });
    // Gauge.
    // A paste or drop too large for the readings box is refused before the browser inserts it
    // (laying out ten million characters freezes the page for tens of seconds); text that got
    // in another way (a script, a form restore) is taken out again at once.
    dom::bound_text_box("gauge-text", crate::bounds::GAUGE_TEXT_CHARS, |n, what| {
        message(&gauge_text_refused(n, what));
    });
    dom::listen_id("gauge-apply", "click", |_| {
        on_app(move |app| app.on_gauge_apply());
    });
    dom::listen_id("gauge-use-fourier", "click", |_| {
        on_app(move |app| app.use_gauge(true));
    });
    dom::listen_id("gauge-use-measured", "click", |_| {
        on_app(move |app| app.use_gauge(false));
    });
    // Vehicles: the lanes' pickers (section 2) and editors (section 5).
    for k in 0..2 {
        dom::listen_id(&format!("lane{k}-preset"), "change", move |_| {
            on_app(move |app| app.on_lane_preset(k));
        });
        dom::listen_id(&format!("lane{k}-restore"), "click", move |_| {
            on_app(move |app| app.restore_lane(k));
        });
        dom::listen_id(&format!("vehicle-lane{k}"), "change", move |e| {
            let Some(id) = target_id(&e) else { return };
            if id == format!("lane{k}-upload") {
                upload(e, move |text| {
                    on_app(move |app| app.load_vehicle(k, &text));
                });
                return;
            }
            on_app(move |app| app.on_vehicle_param(k, &id));
        });
        dom::listen_id(&format!("vehicle-lane{k}"), "click", move |e| {
            let Some(id) = target_id(&e) else { return };
            on_app(move |app| app.on_vehicle_button(k, &id));
        });
    }
    // The verdict panel (section 8).
    dom::listen_id("verdict-sets", "change", |e| {
        let id = target_id(&e).unwrap_or_default();
        on_app(move |app| app.on_verdict_settings(&id));
    });
    for id in VERDICT_INPUTS {
        dom::listen_id(id, "change", move |_| {
            on_app(move |app| app.on_verdict_settings(id));
        });
    }
    dom::listen_id("verdict-csv", "click", |_| {
        on_app(move |app| match app.setout_csv() {
            Ok(csv) => report(dom::download_text("hump-setout.csv", "text/csv", &csv)),
            Err(e) => message(&format!("No setting-out sheet: {e}")),
        });
    });
    dom::listen_id("verdict-print", "click", |_| {
        on_app(move |app| app.before_print());
        if let Some(w) = dom::window() {
            let _ = w.print();
        }
    });
    if let Some(w) = dom::window() {
        dom::listen(&w, "beforeprint", |_| {
            on_app(move |app| app.before_print());
        });
    }
    // Keep and share.
    dom::listen_id("export-json", "click", |_| {
        on_app(move |app| {
            report(dom::download_text(
                "hump-design.json",
                "application/json",
                &app.design.to_json(),
            ))
        });
    });
    dom::listen_id("import-json", "change", |e| {
        upload(e, |text| {
            on_app(move |app| match Design::from_json(&text) {
                Ok(d) => {
                    app.replace_design(d);
                    message("Design imported.");
                }
                Err(err) => message(&format!(
                    "Import failed, the design on screen is unchanged: {err}"
                )),
            });
        });
    });
    dom::listen_id("export-sweep", "click", |_| {
        on_app(move |app| {
            report(dom::download_text(
                "hump-sweep.csv",
                "text/csv",
                &app.sweep_csv(),
            ))
        });
    });
    dom::listen_id("export-history", "click", |_| {
        on_app(move |app| {
            app.refresh_crossings();
            report(dom::download_text(
                "hump-crossing.csv",
                "text/csv",
                &app.history_csv(),
            ))
        });
    });
    for (button, canvas) in [
        ("png-profile", ids::PROFILE_CHART),
        ("png-sweep", ids::SWEEP_CHART),
        ("png-animation", ids::ANIMATION),
        ("png-history", ids::HISTORY_CHART),
    ] {
        dom::listen_id(button, "click", move |_| {
            // A view far from the viewport may not show the latest results yet.
            if let Some(v) = View::of_canvas(canvas) {
                on_app(move |app| app.draw_if_stale(v));
            }
            if let Some(c) = by_id::<HtmlCanvasElement>(canvas) {
                match c.to_data_url() {
                    Ok(url) => report(dom::download_url(&format!("hump-{canvas}.png"), &url)),
                    Err(e) => report(Err(e)),
                }
            }
        });
    }
    dom::listen_id("reset-all", "click", |_| {
        on_app(move |app| {
            app.replace_design(Design::default());
            message("Started again from the default design.");
        });
    });
    if let Some(w) = dom::window() {
        dom::listen(&w, "resize", |_| {
            on_app(move |app| app.changed());
        });
    }
}

/// The message for a readings text over [`crate::bounds::GAUGE_TEXT_CHARS`].
fn gauge_text_refused(chars: f64, what: &str) -> String {
    format!(
        "The readings text would be {:.1} million characters; the readings box {}: {what}. \
         Paste at most {} readings.",
        chars / 1e6,
        crate::bounds::GAUGE_TEXT_CHARS.describe(),
        crate::bounds::GAUGE_READINGS.max
    )
}

pub(super) fn report(r: Result<(), JsValue>) {
    if let Err(e) = r {
        message(&format!(
            "Export failed: {}",
            e.as_string().unwrap_or_else(|| format!("{e:?}"))
        ));
    }
}

pub(super) fn target_id(e: &web_sys::Event) -> Option<String> {
    e.target()
        .and_then(|t| t.dyn_into::<Element>().ok())
        .map(|el| el.id())
        .filter(|id| !id.is_empty())
}

/// Reads the file chosen in the event's file input as text and hands it to `f`.
pub(super) fn upload(e: web_sys::Event, f: impl FnOnce(String) + 'static) {
    let Some(input) = e
        .target()
        .and_then(|t| t.dyn_into::<HtmlInputElement>().ok())
    else {
        return;
    };
    let Some(file) = input.files().and_then(|l| l.get(0)) else {
        return;
    };
    input.set_value("");
    wasm_bindgen_futures::spawn_local(async move {
        match wasm_bindgen_futures::JsFuture::from(file.text()).await {
            Ok(v) => f(v.as_string().unwrap_or_default()),
            Err(_) => message("The file could not be read."),
        }
    });
}

impl Page {
    // ---------- shape ----------

    pub(super) fn rebuild_sliders(&mut self) {
        let Some(doc) = dom::document() else { return };
        let Some(box_) = by_id::<Element>("coeffs") else {
            return;
        };
        let mut html = String::new();
        for n in 1..=self.terms {
            let _ = write!(
                html,
                r#"<div class="slider"><label for="a{n}">a<sub>{n}</sub></label><input id="a{n}" type="range" min="-{A_MAX_CM}" max="{A_MAX_CM}" step="0.01" aria-describedby="a{n}-unit"><input id="a{n}-num" type="number" min="-{A_MAX_CM}" max="{A_MAX_CM}" step="0.01" aria-label="a{n} in cm"><span id="a{n}-unit">cm</span></div>"#
            );
        }
        let _ = write!(
            html,
            r#"<div class="slider"><label for="length">L</label><input id="length" type="range" min="{L_MIN_M}" max="{L_MAX_M}" step="0.01" aria-describedby="length-unit"><input id="length-num" type="number" min="{L_MIN_M}" max="{L_MAX_M}" step="0.01" aria-label="length L in m"><span id="length-unit">m</span></div>"#
        );
        box_.set_inner_html(&html);
        let _ = doc;
        self.sync_controls();
    }

    /// Coefficients (cm) and length (m) the sliders show for the current profile.
    pub(super) fn slider_values(&self) -> (Vec<f64>, f64) {
        let fourier = match &self.design.profile {
            p @ Profile::Fourier { .. } => Some(p.clone()),
            p => p.to_fourier(self.terms).ok(),
        };
        match fourier {
            Some(Profile::Fourier {
                coefficients_m,
                length_m,
            }) => (coefficients_m.iter().map(|a| 100.0 * a).collect(), length_m),
            _ => (vec![0.0; self.terms], self.design.profile.length()),
        }
    }

    /// Puts the design's values into every control.
    pub(super) fn sync_controls(&mut self) {
        let (a, l) = self.slider_values();
        for n in 1..=self.terms {
            let v = a.get(n - 1).copied().unwrap_or(0.0);
            set_input(&format!("a{n}"), &fmt_num(v, 2));
            set_input(&format!("a{n}-num"), &fmt_num(v, 2));
            dom::mark_invalid(&format!("a{n}-num"), false);
        }
        set_input(ids::LENGTH, &fmt_num(l, 2));
        set_input("length-num", &fmt_num(l, 2));
        dom::mark_invalid("length-num", false);
        let is_fourier = matches!(self.design.profile, Profile::Fourier { .. });
        set_hidden("nonfourier", is_fourier);
        let matching = presets()
            .into_iter()
            .find(|p| p.profile == self.design.profile);
        if let Some(sel) = by_id::<HtmlSelectElement>(ids::PRESET) {
            sel.set_value(matching.as_ref().map_or("", |p| p.name));
        }
        set_text(
            "preset-source",
            &matching.map_or(String::new(), |p| format!("Source: {}", p.source)),
        );
        for f in &SETTINGS {
            match self.design.settings.get(f.id) {
                Some(Value::Text(t)) => match f.kind {
                    Kind::Select => {
                        if let Some(sel) = by_id::<HtmlSelectElement>(f.id) {
                            sel.set_value(&t);
                        }
                    }
                    _ => set_input(f.id, &t),
                },
                Some(Value::Checked(c)) => {
                    if let Some(cb) = by_id::<HtmlInputElement>(f.id) {
                        cb.set_checked(c);
                    }
                }
                None => {}
            }
        }
        crate::web::coeffs::show(&self.design.profile, self.terms);
    }

    pub(super) fn on_coeff_input(&mut self, id: &str, committed: bool) {
        let (is_num, base) = match id.strip_suffix("-num") {
            Some(b) => (true, b),
            None => (false, id),
        };
        let (mut a, mut l) = self.slider_values();
        a.resize(self.terms, 0.0);
        let what = if base == ids::LENGTH {
            "L (m)".to_string()
        } else {
            format!("{base} (cm)")
        };
        let value = match dom::number(id, &what) {
            Ok(v) => v,
            Err(e) => {
                if committed || !is_num {
                    dom::mark_invalid(id, true);
                    message(&format!("{e}; the design on screen is unchanged."));
                }
                return;
            }
        };
        if base == ids::LENGTH {
            if !(L_MIN_M..=L_MAX_M).contains(&value) {
                dom::mark_invalid(id, true);
                message(&format!(
                    "L = {value} m is outside [{L_MIN_M}, {L_MAX_M}] m; the design on screen is unchanged."
                ));
                return;
            }
            l = value;
        } else if let Some(n) = base.strip_prefix('a').and_then(|n| n.parse::<usize>().ok()) {
            if n == 0 || n > self.terms {
                return;
            }
            if value.abs() > A_MAX_CM {
                dom::mark_invalid(id, true);
                message(&format!(
                    "{base} = {value} cm is outside [−{A_MAX_CM}, {A_MAX_CM}] cm; the design on screen is unchanged."
                ));
                return;
            }
            a[n - 1] = value;
        } else {
            return;
        }
        dom::mark_invalid(id, false);
        let other = if is_num {
            base.to_string()
        } else {
            format!("{base}-num")
        };
        set_input(&other, &fmt_num(value, 2));
        self.design.profile = Profile::Fourier {
            coefficients_m: a.iter().map(|c| c / 100.0).collect(),
            length_m: l,
        };
        message("");
        self.after_profile_edit();
    }

    pub(super) fn after_profile_edit(&mut self) {
        let is_fourier = matches!(self.design.profile, Profile::Fourier { .. });
        set_hidden("nonfourier", is_fourier);
        let matching = presets()
            .into_iter()
            .find(|p| p.profile == self.design.profile);
        if let Some(sel) = by_id::<HtmlSelectElement>(ids::PRESET) {
            // Left alone when unchanged (each set invalidates the select's style per frame).
            let name = matching.as_ref().map_or("", |p| p.name);
            if sel.value() != name {
                sel.set_value(name);
            }
        }
        set_text(
            "preset-source",
            &matching.map_or(String::new(), |p| format!("Source: {}", p.source)),
        );
        crate::web::coeffs::show(&self.design.profile, self.terms);
        self.changed_now();
    }

    pub(super) fn on_preset(&mut self) {
        let name = dom::select_value(ids::PRESET).unwrap_or_default();
        let Some(p) = presets().into_iter().find(|p| p.name == name) else {
            return;
        };
        self.design.profile = p.profile;
        if let Profile::Fourier { coefficients_m, .. } = &self.design.profile {
            self.terms = coefficients_m.len().clamp(1, MAX_TERMS);
        }
        self.rebuild_sliders();
        message("");
        self.changed();
    }

    pub(super) fn convert_to_fourier(&mut self) {
        match self.design.profile.to_fourier(self.terms) {
            Ok(p) => {
                self.design.profile = p;
                self.sync_controls();
                message("Converted to Fourier sliders (least-squares projection).");
                self.changed();
            }
            Err(e) => message(&format!("Could not convert: {e}")),
        }
    }

    pub(super) fn change_terms(&mut self, delta: i32) {
        let (a, l) = self.slider_values();
        let n = (self.terms as i32 + delta).clamp(1, MAX_TERMS as i32) as usize;
        if n == self.terms {
            return;
        }
        self.terms = n;
        let mut a = a;
        a.resize(n, 0.0);
        if matches!(self.design.profile, Profile::Fourier { .. }) {
            self.design.profile = Profile::Fourier {
                coefficients_m: a.iter().map(|c| c / 100.0).collect(),
                length_m: l,
            };
        }
        self.rebuild_sliders();
        self.changed();
    }

    /// Dragging the profile: the smallest change of the coefficients (least norm) that puts
    /// the curve through the pointer at its x.
    pub(super) fn drag_to(&mut self, pe: &web_sys::PointerEvent) {
        let (Some(frame), Some(c)) = (
            self.profile_frame,
            by_id::<HtmlCanvasElement>(ids::PROFILE_CHART),
        ) else {
            return;
        };
        let sx = f64::from(c.width()) / f64::from(c.client_width().max(1));
        let sy = f64::from(c.height()) / f64::from(c.client_height().max(1));
        let (x, h_cm) = frame.to_data(f64::from(pe.offset_x()) * sx, f64::from(pe.offset_y()) * sy);
        let (mut a, l) = self.slider_values();
        a.resize(self.terms, 0.0);
        if !(x > 0.0 && x < l) {
            return;
        }
        let s: Vec<f64> = (1..=a.len())
            .map(|n| (n as f64 * std::f64::consts::PI * x / l).sin())
            .collect();
        let h_now: f64 = a.iter().zip(&s).map(|(a, s)| a * s).sum();
        let norm: f64 = s.iter().map(|v| v * v).sum();
        if norm < 1e-9 {
            return;
        }
        let k = (h_cm - h_now) / norm;
        for (ai, si) in a.iter_mut().zip(&s) {
            *ai = (*ai + k * si).clamp(-A_MAX_CM, A_MAX_CM);
        }
        self.design.profile = Profile::Fourier {
            coefficients_m: a.iter().map(|c| c / 100.0).collect(),
            length_m: l,
        };
        self.sync_controls();
        self.changed_now();
    }

    // ---------- settings ----------

    pub(super) fn on_settings(&mut self, id: &str) {
        let mut s = self.design.settings.clone();
        let value = match field_of(id).map(|f| f.kind) {
            Some(Kind::Checkbox) => {
                Value::Checked(by_id::<HtmlInputElement>(id).is_some_and(|c| c.checked()))
            }
            Some(Kind::Select) => Value::Text(dom::select_value(id).unwrap_or_default()),
            _ => Value::Text(dom::input_value(id).unwrap_or_default()),
        };
        let r = s.set(id, &value);
        match r {
            Ok(()) => {
                dom::mark_invalid(id, false);
                let sweep_changed = s.speed_from_kmh != self.design.settings.speed_from_kmh
                    || s.speed_to_kmh != self.design.settings.speed_to_kmh
                    || s.speed_step_kmh != self.design.settings.speed_step_kmh;
                self.design.settings = s;
                if sweep_changed {
                    self.refs_stale = true;
                }
                message("");
                self.changed();
            }
            Err(e) => {
                dom::mark_invalid(id, true);
                message(&format!("{e}; the last good settings stay in force."));
            }
        }
    }

    // ---------- gauge ----------

    pub(super) fn on_gauge_apply(&mut self) {
        let text = by_id::<HtmlTextAreaElement>("gauge-text")
            .map(|t| t.value())
            .unwrap_or_default();
        let unit: LengthUnit = dom::select_value("gauge-unit")
            .and_then(|u| u.parse().ok())
            .unwrap_or(LengthUnit::Cm);
        let opt = |id: &str, what: &str| -> Result<Option<f64>, String> {
            let t = dom::input_value(id).unwrap_or_default();
            if t.trim().is_empty() {
                Ok(None)
            } else {
                dom::number(id, what).map(Some)
            }
        };
        let r: Result<GaugeFit, String> = (|| {
            let y0 = opt("gauge-y0", "y0")?;
            let spacing = opt("gauge-spacing", "spacing (m)")?;
            let readings = gauge::parse(&text, unit, y0, spacing).map_err(|e| e.to_string())?;
            let measured = readings.to_profile().map_err(|e| e.to_string())?;
            let Profile::Sampled { x_m, h_m } = &measured else {
                return Err("unexpected profile kind".into());
            };
            let degree = fit::DEFAULT_DEGREE.min(x_m.len().saturating_sub(1)).max(1);
            let terms = fit::DEFAULT_TERMS.min(x_m.len().saturating_sub(1)).max(1);
            let poly = fit::polynomial(x_m, h_m, degree).map_err(|e| e.to_string())?;
            let fourier = fit::fourier(x_m, h_m, terms).map_err(|e| e.to_string())?;
            Ok(GaugeFit {
                readings,
                measured,
                poly,
                fourier,
            })
        })();
        match r {
            Ok(g) => {
                dom::mark_invalid("gauge-text", false);
                set_text(
                    "gauge-report",
                    &format!(
                        "{} points over {:.2} m, highest {:.1} cm. Polynomial fit: RMS residual {:.2} mm, max {:.2} mm. Fourier fit ({} terms): RMS {:.2} mm, max {:.2} mm.",
                        g.readings.x_m.len(),
                        g.measured.length(),
                        100.0 * g.measured.stats().height_m,
                        1000.0 * g.poly.rms_residual_m,
                        1000.0 * g.poly.max_residual_m,
                        match &g.fourier.profile { Profile::Fourier { coefficients_m, .. } => coefficients_m.len(), _ => 0 },
                        1000.0 * g.fourier.rms_residual_m,
                        1000.0 * g.fourier.max_residual_m,
                    ),
                );
                self.gauge = Some(g);
                for id in ["gauge-use-fourier", "gauge-use-measured"] {
                    if let Some(b) = by_id::<web_sys::HtmlButtonElement>(id) {
                        b.set_disabled(false);
                    }
                }
                message("");
                self.draw_gauge();
                let _ = self.draw_profile();
            }
            Err(e) => {
                dom::mark_invalid("gauge-text", true);
                message(&format!(
                    "Gauge readings not used — {e}. The design on screen is unchanged."
                ));
            }
        }
    }

    pub(super) fn use_gauge(&mut self, fourier: bool) {
        let Some(g) = &self.gauge else { return };
        if fourier {
            let p = g.fourier.profile.clone();
            if let Profile::Fourier {
                coefficients_m,
                length_m,
            } = &p
            {
                if *length_m > L_MAX_M || coefficients_m.iter().any(|a| a.abs() * 100.0 > A_MAX_CM)
                {
                    message("Note: the fitted shape lies outside the slider bounds; the number boxes show its true values.");
                }
                self.terms = coefficients_m.len().clamp(1, MAX_TERMS);
            }
            self.design.profile = p;
        } else {
            self.design.profile = g.measured.clone();
        }
        self.rebuild_sliders();
        self.after_profile_edit();
    }

    // ---------- vehicles ----------

    /// The lanes' editors (section 5): a header naming the lane's preset and topology, the
    /// buttons, the modes and a table of every parameter (the model's, then the travel limits
    /// and the tire geometry), with the preset's value and its standing beside each.
    pub(super) fn build_vehicle_editors(&self) {
        for k in 0..2 {
            let lane = &self.design.vehicles.0[k];
            let v = &lane.vehicle;
            let Some(box_) = by_id::<Element>(&format!("vehicle-lane{k}")) else {
                continue;
            };
            let topology = match v {
                Vehicle::Car(_) => "5-DOF half car with seat",
                Vehicle::Truck(_) => "7-DOF cab-over half truck with cab and seat",
            };
            let preset = lane.preset_entry();
            let mut html = format!(
                r#"<h3 class="lane{k}">{} {}</h3><p class="note">{topology}; the seat is the {}'s. {}</p><div class="row"><button id="lane{k}-reset" type="button">Reset to {}</button><button id="lane{k}-download" type="button">Download JSON</button><label class="file">Upload JSON <input id="lane{k}-upload" type="file" accept=".json,application/json"></label></div><p id="lane{k}-modes" class="note"></p><table class="params"><thead><tr><th>parameter</th><th>value</th><th>unit</th><th>preset value · standing · range</th></tr></thead><tbody>"#,
                if k == 0 {
                    "First vehicle:"
                } else {
                    "Second vehicle:"
                },
                dom::escape(&lane.name()),
                lane.rider(),
                preset
                    .as_ref()
                    .map_or(String::new(), |p| dom::escape(p.title)),
                dom::escape(&lane.preset),
            );
            let mut group = None;
            for p in v.parameters() {
                if group != Some(p.group) {
                    group = Some(p.group);
                    let heading = match p.group {
                        Group::Model => "The plane model (docs/MODEL.md 2)",
                        Group::Travel => {
                            "Travel limits (used when they are switched on in section 3)"
                        }
                        Group::Tire => "Tire geometry (the defaults of tire enveloping)",
                    };
                    let _ = write!(
                        html,
                        r#"<tr class="group"><th colspan="4">{heading}</th></tr>"#
                    );
                }
                let val = v.get(p.key).unwrap_or(f64::NAN);
                let def = preset
                    .as_ref()
                    .and_then(|q| q.vehicle.get(p.key))
                    .map_or("–".to_string(), |d| d.to_string());
                let standing = preset.as_ref().map_or("", |q| q.standing(p.key));
                let range = match p.range {
                    Range::Positive => "> 0",
                    Range::NonNegative => "≥ 0",
                    Range::Any => "any",
                };
                let _ = write!(
                    html,
                    r#"<tr><td><label for="lane{k}-{key}"><code>{key}</code> {desc}</label></td><td><input id="lane{k}-{key}" type="number" step="any" value="{val}" aria-describedby="lane{k}-{key}-err"><span id="lane{k}-{key}-err" class="err" role="alert"></span></td><td>{unit}</td><td class="standing">{def} · {standing} · {range}</td></tr>"#,
                    key = p.key,
                    desc = p.description,
                    unit = p.unit,
                    standing = dom::escape(standing),
                );
            }
            html.push_str("</tbody></table>");
            box_.set_inner_html(&html);
            self.show_modes(k);
        }
        self.sync_lanes();
    }

    /// The lanes' pickers, titles and restore buttons (section 2) and their names in the
    /// optimize panel, as the design holds them.
    pub(super) fn sync_lanes(&self) {
        set_text(
            "opt-lane-names",
            &format!(
                "{}, {}",
                self.design.vehicles.0[0].name(),
                self.design.vehicles.0[1].name()
            ),
        );
        for k in 0..2 {
            let lane = &self.design.vehicles.0[k];
            if let Some(sel) = by_id::<HtmlSelectElement>(&format!("lane{k}-preset")) {
                if sel.value() != lane.preset {
                    sel.set_value(&lane.preset);
                }
            }
            set_text(
                &format!("lane{k}-title"),
                &format!(
                    "{}{} lift-off speed",
                    if lane.edited() { "edited " } else { "" },
                    lane.preset
                ),
            );
            set_text(
                &format!("lane{k}-rider"),
                &format!("rider: {}", lane.rider()),
            );
            set_text(&format!("opt-lane{k}-name"), &lane.name());
            let restore = self.replaced[k].as_ref().map(|l| l.name());
            set_hidden(&format!("lane{k}-restore"), restore.is_none());
            if let Some(name) = restore {
                set_text(&format!("lane{k}-restore"), &format!("Restore the {name}"));
            }
        }
    }

    pub(super) fn show_modes(&self, k: usize) {
        let text = match self.ev[k].model().modes() {
            Ok(m) => format!(
                "Undamped natural frequencies: {} Hz. Static axle loads {} kN.",
                m.frequencies_hz
                    .iter()
                    .map(|f| format!("{f:.2}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                self.ev[k]
                    .model()
                    .static_loads_n
                    .iter()
                    .map(|w| format!("{:.1}", w / 1000.0))
                    .collect::<Vec<_>>()
                    .join(" / ")
            ),
            Err(e) => e.to_string(),
        };
        set_text(&format!("lane{k}-modes"), &text);
    }

    /// Puts `lane` into lane `k` (after checking that it builds): every view of it goes stale.
    pub(super) fn set_lane(&mut self, k: usize, lane: crate::design::Lane) -> Result<(), String> {
        let ev = Evaluator::new(&lane.vehicle).map_err(|e| e.to_string())?;
        self.ev[k] = ev;
        self.travel[k] = None;
        self.design.vehicles.0[k] = lane;
        self.refs_stale = true;
        // The comfort table is headed by the lanes' labels.
        self.comfort_cells.clear();
        self.show_modes(k);
        self.sync_lanes();
        self.changed();
        self.calibration_lane_changed(k);
        Ok(())
    }

    pub(super) fn set_vehicle(&mut self, k: usize, v: Vehicle) -> Result<(), String> {
        let mut lane = self.design.vehicles.0[k].clone();
        lane.vehicle = v;
        // An edit makes the replaced vehicle's restore moot: the user has moved on.
        self.replaced[k] = None;
        self.set_lane(k, lane)
    }

    /// The lane's picker: the chosen preset replaces the lane's vehicle; an edited vehicle it
    /// replaces can be restored.
    pub(super) fn on_lane_preset(&mut self, k: usize) {
        let Some(name) = dom::select_value(&format!("lane{k}-preset")) else {
            return;
        };
        let old = self.design.vehicles.0[k].clone();
        if name == old.preset && !old.edited() {
            return;
        }
        match crate::design::Lane::preset(&name) {
            Ok(lane) => {
                let label = lane.label();
                if let Err(e) = self.set_lane(k, lane) {
                    message(&format!("{name}: {e}"));
                    self.sync_lanes();
                    return;
                }
                self.replaced[k] = old.edited().then_some(old);
                self.build_vehicle_editors();
                message(&format!(
                    "{} vehicle: {label}.{}",
                    if k == 0 { "First" } else { "Second" },
                    if self.replaced[k].is_some() {
                        " The edited vehicle it replaced can be restored with the button beside the picker."
                    } else {
                        ""
                    }
                ));
            }
            Err(e) => {
                message(&e);
                self.sync_lanes();
            }
        }
    }

    pub(super) fn restore_lane(&mut self, k: usize) {
        let Some(lane) = self.replaced[k].take() else {
            return;
        };
        let name = lane.name();
        match self.set_lane(k, lane) {
            Ok(()) => {
                self.build_vehicle_editors();
                message(&format!("Restored the {name}."));
            }
            Err(e) => message(&format!("Could not restore the {name}: {e}")),
        }
    }

    pub(super) fn on_vehicle_param(&mut self, k: usize, id: &str) {
        let Some(key) = id.strip_prefix(&format!("lane{k}-")) else {
            return;
        };
        if self.vehicle(k).get(key).is_none() {
            return; // the picker or a button, not a parameter
        }
        let name = self.design.vehicles.0[k].name();
        let err_id = format!("{id}-err");
        let r = dom::number(id, key).and_then(|v| {
            let nv = self.vehicle(k).with(key, v).map_err(|e| e.to_string())?;
            self.set_vehicle(k, nv)
        });
        match r {
            Ok(()) => {
                set_text(&err_id, "");
                dom::mark_invalid(id, false);
                message("");
                // The header says "edited" now (or no longer).
                if let Some(h) = by_id::<Element>(&format!("vehicle-lane{k}"))
                    .and_then(|b| b.query_selector("h3").ok().flatten())
                {
                    h.set_text_content(Some(&format!(
                        "{} {}",
                        if k == 0 {
                            "First vehicle:"
                        } else {
                            "Second vehicle:"
                        },
                        self.design.vehicles.0[k].name()
                    )));
                }
            }
            Err(e) => {
                set_text(&err_id, &e);
                dom::mark_invalid(id, true);
                message(&format!("{name}: {e}; the last good values stay in use."));
            }
        }
    }

    pub(super) fn on_vehicle_button(&mut self, k: usize, id: &str) {
        let preset = self.design.vehicles.0[k].preset.clone();
        if id == format!("lane{k}-reset") {
            match crate::design::Lane::preset(&preset) {
                Ok(lane) => {
                    let old = self.design.vehicles.0[k].clone();
                    if let Err(e) = self.set_lane(k, lane) {
                        message(&e);
                    }
                    self.replaced[k] = old.edited().then_some(old);
                    self.build_vehicle_editors();
                }
                Err(e) => message(&e),
            }
        } else if id == format!("lane{k}-download") {
            let mut value = self.vehicle(k).to_value();
            value["name"] = serde_json::Value::from(self.design.vehicles.0[k].name());
            report(dom::download_text(
                &format!("{}.json", self.column_tag(k)),
                "application/json",
                &serde_json::to_string_pretty(&value).unwrap_or_default(),
            ));
        }
    }

    /// A vehicle file into lane `k`, of either topology. A file that holds a preset's values
    /// exactly is shown under that preset's name.
    pub(super) fn load_vehicle(&mut self, k: usize, text: &str) {
        let which = if k == 0 { "first" } else { "second" };
        let r = Vehicle::from_json(text)
            .map_err(|e| e.to_string())
            .and_then(|v| {
                let preset = crate::model::presets::matching(&v)
                    .map(|p| p.name.to_string())
                    .unwrap_or_else(|| match (&v, self.vehicle(k)) {
                        // An edited vehicle of the lane's own topology stays under its preset.
                        (Vehicle::Car(_), Vehicle::Car(_))
                        | (Vehicle::Truck(_), Vehicle::Truck(_)) => {
                            self.design.vehicles.0[k].preset.clone()
                        }
                        (Vehicle::Car(_), _) => "car".into(),
                        (Vehicle::Truck(_), _) => "truck".into(),
                    });
                self.replaced[k] = None;
                self.set_lane(k, crate::design::Lane { preset, vehicle: v })
            });
        match r {
            Ok(()) => {
                self.build_vehicle_editors();
                message(&format!(
                    "{} vehicle loaded: {}.",
                    if k == 0 { "First" } else { "Second" },
                    self.label(k)
                ));
            }
            Err(e) => message(&format!(
                "Vehicle file not used: {e}. The {which} vehicle stays as it was."
            )),
        }
    }

    // ---------- keep and share ----------

    pub(super) fn replace_design(&mut self, d: Design) {
        let ev = (|| -> Result<[Evaluator; 2], String> {
            Ok([
                Evaluator::new(&d.vehicles.0[0].vehicle).map_err(|e| e.to_string())?,
                Evaluator::new(&d.vehicles.0[1].vehicle).map_err(|e| e.to_string())?,
            ])
        })();
        match ev {
            Ok(ev) => {
                self.ev = ev;
                self.terms = match &d.profile {
                    Profile::Fourier { coefficients_m, .. } => {
                        coefficients_m.len().clamp(1, MAX_TERMS)
                    }
                    _ => 5,
                };
                self.design = d;
                self.replaced = [None, None];
                self.travel = [None, None];
                self.comfort_cells.clear();
                crate::web::optimize::show_settings(&self.design.optimize);
                self.refs_stale = true;
                self.rebuild_sliders();
                self.build_vehicle_editors();
                self.calibration_lane_changed(0);
                self.calibration_lane_changed(1);
                self.sync_verdict_controls();
                self.changed();
            }
            Err(e) => message(&format!("Design not used: {e}")),
        }
    }
}
