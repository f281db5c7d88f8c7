//! Rendering: the canvases (profile, sweep, side view, time histories, gauge), the comfort
//! table and the numbers.

use super::*;

/// The bands as coloured labels ("a" / "b" when two overlap).
pub(super) fn bands_html(bands: &[ComfortReaction]) -> String {
    if bands.is_empty() {
        return "–".into();
    }
    bands
        .iter()
        .map(|r| {
            format!(
                r#"<span class="band band-{}">{}</span>"#,
                r.index(),
                r.label()
            )
        })
        .collect::<Vec<_>>()
        .join(" / ")
}

/// Row labels of the comfort table (HTML).
pub(super) const COMFORT_ROWS: [&str; 7] = [
    "peak seat acc. (paper)",
    "a<sub>w</sub> (weighted RMS, crossing + 1 s)",
    "MTVV (τ = 1 s)",
    "VDV",
    "crest factor",
    "reaction to MTVV",
    "reaction to a<sub>w</sub>",
];

/// The comfort table with empty cells `comfort-{row}-{k}` (k: the lane) and caption
/// `comfort-caption`, headed by the lanes' labels, and the legend of the ISO 2631-1 bands.
pub(super) fn comfort_table_html(labels: [&str; 2]) -> String {
    let mut html = format!(
        r#"<table class="comfort-table"><caption id="comfort-caption"></caption><thead><tr><th scope="col">figure</th><th class="car">{}</th><th class="truck">{}</th></tr></thead><tbody>"#,
        dom::escape(labels[0]),
        dom::escape(labels[1])
    );
    for (row, label) in COMFORT_ROWS.iter().enumerate() {
        // The rows of numbers hold their markup here, so that a frame changes only their text
        // (`comfort-{row}-{k}-v`, with the unit around it): new markup each frame would be
        // styled and laid out anew.
        let cell = |k: usize| match row {
            0 | 1 | 4 => {
                format!(r#"<td id="comfort-{row}-{k}"><span id="comfort-{row}-{k}-v"></span></td>"#)
            }
            2 => format!(
                r#"<td id="comfort-{row}-{k}"><b><span id="comfort-{row}-{k}-v"></span> m/s²</b></td>"#
            ),
            3 => format!(
                r#"<td id="comfort-{row}-{k}"><span id="comfort-{row}-{k}-v"></span> m/s<sup>1.75</sup></td>"#
            ),
            _ => format!(r#"<td id="comfort-{row}-{k}"></td>"#),
        };
        let _ = write!(html, r#"<tr><th>{label}</th>{}{}</tr>"#, cell(0), cell(1));
    }
    html.push_str(
        "</tbody></table><p class=\"note bands\">ISO 2631-1 Annex C comfort reactions (m/s², the bands overlap): ",
    );
    for r in ComfortReaction::ALL {
        let (lo, hi) = r.range_ms2();
        let range = if hi.is_finite() {
            format!("{lo}–{hi}")
        } else {
            format!("> {lo}")
        };
        let _ = write!(
            html,
            r#"<span class="band band-{}">{range} {}</span> "#,
            r.index(),
            r.label()
        );
    }
    html.push_str("</p>");
    html
}

/// A canvas sized to its displayed width (height from `aspect`, at least `min_h`), or None.
pub(super) fn canvas(id: &str, aspect: f64, min_h: u32) -> Option<HtmlCanvasElement> {
    let c = by_id::<HtmlCanvasElement>(id)?;
    dom::fit_canvas(&c, dom::client_width(&c), aspect, min_h);
    Some(c)
}

pub(super) fn draw_on<T>(
    c: &HtmlCanvasElement,
    f: impl FnOnce(&DrawingArea<FastCanvas, plotters::coord::Shift>) -> Result<T, chart::ChartError>,
) -> Result<T, String> {
    let backend = FastCanvas::new(c.clone()).ok_or("canvas has no 2D context")?;
    let area = backend.into_drawing_area();
    f(&area).map_err(|e| e.to_string())
}

/// Draws the sweep chart of the default car and truck crossing `profile` into the canvas with
/// id `canvas_id` (browser tests use it on a canvas they create).
pub fn render_chart_into(canvas_id: &str, profile: &Profile) -> Result<(), JsValue> {
    let c = by_id::<HtmlCanvasElement>(canvas_id).ok_or("no such canvas")?;
    let speeds = speed_grid(5.0, 120.0, 5.0).map_err(|e| e.to_string())?;
    let mut sweeps = Vec::new();
    let mut lifts = Vec::new();
    for name in ["car", "truck"] {
        let v = Vehicle::preset(name).map_err(|e| e.to_string())?;
        let ev = Evaluator::new(&v).map_err(|e| e.to_string())?;
        let s = ev.sweep(profile, &speeds).map_err(|e| e.to_string())?;
        lifts.push(
            ev.liftoff_speed_from_sweep(profile, &s, 0.05)
                .map_err(|e| e.to_string())?,
        );
        sweeps.push(s);
    }
    let lines = [
        SweepLine {
            name: "car",
            color: chart::CAR,
            sweep: &sweeps[0],
            liftoff_kmh: lifts[0],
            comfort_kmh: None,
            references: vec![],
            values: None,
        },
        SweepLine {
            name: "truck",
            color: chart::TRUCK,
            sweep: &sweeps[1],
            liftoff_kmh: lifts[1],
            comfort_kmh: None,
            references: vec![],
            values: None,
        },
    ];
    let ch = chart::sweep_chart(Figure::SeatAcc, &lines, None);
    draw_on(&c, |a| chart::draw_xy(a, &ch))
        .map(|_| ())
        .map_err(JsValue::from)
}

impl Page {
    /// Shows new results: the numbers, and every canvas view near the viewport; the others are
    /// left stale and drawn when they come near ([`observe_views`]).
    pub(super) fn draw_all(&mut self) {
        self.stale = [true; 4];
        self.verdict_stale = true;
        self.draw_near();
        self.timed("numbers", |app| app.draw_numbers());
    }

    /// Draws the stale views that are near the viewport, counts the others as skipped.
    pub(super) fn draw_near(&mut self) {
        if self.verdict_draw_due() {
            self.draw_verdict();
        }
        let mut errors = Vec::new();
        for v in View::ALL {
            if !self.stale[v as usize] {
                continue;
            }
            if !self.near[v as usize] && !self.bench_all_views {
                self.skipped[v as usize] += 1;
                continue;
            }
            if let Err(e) = self.draw_view(v) {
                errors.push(e);
            }
        }
        if !errors.is_empty() {
            message(&errors.join("; "));
        }
    }

    /// Draws one view now (timed for the benchmark's breakdown).
    pub(super) fn draw_view(&mut self, v: View) -> Result<(), String> {
        self.stale[v as usize] = false;
        match v {
            View::Profile => self.timed("draw profile", |app| app.draw_profile()),
            View::Sweep => self.timed("draw sweep", |app| app.draw_sweep()),
            View::Animation => {
                self.timed("draw animation", |app| app.draw_animation());
                Ok(())
            }
            View::Histories => {
                self.timed("draw histories", |app| app.draw_histories());
                Ok(())
            }
        }
    }

    /// Draws `v` if it is stale (a PNG export reads the canvas).
    pub(super) fn draw_if_stale(&mut self, v: View) {
        if matches!(v, View::Animation | View::Histories) {
            self.refresh_crossings();
        }
        if self.stale[v as usize] {
            if let Err(e) = self.draw_view(v) {
                message(&e);
            }
        }
    }

    /// The ISO 2631 comfort table beside the peak seat acceleration, and the flights of the
    /// unilateral tires. The table is built once; later results change its cells in place
    /// (rebuilding it made the browser style and lay out new nodes every frame).
    pub(super) fn draw_comfort(&mut self) {
        let (Some(cf), Some(cr)) = (&self.comforts, &self.crossings) else {
            return;
        };
        if self.comfort_cells.is_empty() {
            if let Some(e) = by_id::<Element>(ids::COMFORT) {
                let labels = [self.label(0), self.label(1)];
                e.set_inner_html(&comfort_table_html([&labels[0], &labels[1]]));
                self.comfort_cells = vec![String::new(); 2 * COMFORT_ROWS.len()];
            }
        }
        let v = self.design.settings.crossing_kmh;
        set_text(
            "comfort-caption",
            &format!(
                "Ride at {v} km/h ({} tires{}{}): ISO 2631-1, Wk-weighted seat acceleration",
                match self.design.settings.contact {
                    Contact::Linear => "linear",
                    Contact::Unilateral => "unilateral",
                },
                match self.design.settings.enveloping {
                    TireFilter::None => String::new(),
                    f => format!(", {} enveloping", f.key().replace('_', " ")),
                },
                if self.design.settings.travel_limits {
                    ", travel limits"
                } else {
                    ""
                }
            ),
        );
        let peak = |c: &Crossing| {
            c.probes[probe::SEAT_ACC]
                .iter()
                .fold(0.0f64, |m, a| m.max(a.abs()))
        };
        for k in 0..2 {
            let a = peak(&cr[k]);
            let warn = cf[k].crest_warning;
            // Rows of numbers: text only (the units are in the table's markup).
            let texts = [
                format!("{a:.2} m/s² ({:.2} g)", a / crate::G),
                format!("{:.3} m/s²", cf[k].a_w_ms2),
                format!("{:.3}", cf[k].mtvv_ms2),
                format!("{:.3}", cf[k].vdv_ms175),
                if warn {
                    format!(
                        "{:.1} ⚠ above 9: the RMS method is not adequate, judge by MTVV and VDV",
                        cf[k].crest_factor
                    )
                } else {
                    format!("{:.1} (≤ 9)", cf[k].crest_factor)
                },
            ];
            for (row, text) in texts.iter().enumerate() {
                set_text(&format!("comfort-{row}-{k}-v"), text);
            }
            if let Some(e) = by_id::<Element>(&format!("comfort-4-{k}")) {
                if e.class_list().contains("alarm") != warn {
                    let _ = e.class_list().toggle_with_force("alarm", warn);
                }
            }
            // The band rows change only when a figure crosses a band's edge.
            let bands = [
                bands_html(&cf[k].reactions_mtvv),
                bands_html(&cf[k].reactions),
            ];
            for (i, html) in bands.into_iter().enumerate() {
                let row = texts.len() + i;
                let slot = 2 * row + k;
                if self.comfort_cells.get(slot) == Some(&html) {
                    continue;
                }
                if let Some(e) = by_id::<Element>(&format!("comfort-{row}-{k}")) {
                    e.set_inner_html(&html);
                }
                if let Some(old) = self.comfort_cells.get_mut(slot) {
                    *old = html;
                }
            }
        }
        let flights = match &self.flights {
            None => String::new(),
            Some(f) => {
                let mut lines = Vec::new();
                let stops: Vec<String> = (0..2)
                    .filter_map(|k| f[k].stops.as_ref().map(|st| (k, st)))
                    .map(|(k, st)| {
                        let mut bits: Vec<String> = st
                            .hits
                            .iter()
                            .map(|h| {
                                format!(
                                    "{} {} stop at t = {:.2} s for {:.0} ms, peak {}",
                                    h.at.name(),
                                    h.side.name(),
                                    h.start_s,
                                    1000.0 * h.duration_s,
                                    if h.peak_force_n >= 1000.0 {
                                        format!("{:.1} kN", h.peak_force_n / 1000.0)
                                    } else {
                                        format!("{:.0} N", h.peak_force_n)
                                    }
                                )
                            })
                            .collect();
                        let off = &st.separations;
                        if !off.flights.is_empty() {
                            bits.push(format!(
                                "the {} leaves the seat for {:.0} ms",
                                self.design.vehicles.0[k].rider(),
                                1000.0 * off.airborne_s
                            ));
                        }
                        if bits.is_empty() {
                            format!("{}: no stop met", self.label(k))
                        } else {
                            format!("{}: {}", self.label(k), bits.join(", "))
                        }
                    })
                    .collect();
                if !stops.is_empty() {
                    lines.push(format!("Travel limits: {}.", stops.join("; ")));
                }
                let mut parts = Vec::new();
                for k in 0..2 {
                    if !f[k].unilateral {
                        continue;
                    }
                    for (w, axle) in ["front", "rear"].into_iter().enumerate() {
                        let t = &f[k].tires[w];
                        let static_n = cr[k].probes[if w == 0 {
                            probe::LOAD_FRONT
                        } else {
                            probe::LOAD_REAR
                        }]
                        .first()
                        .copied()
                        .unwrap_or(f64::NAN);
                        parts.push(if t.flights.is_empty() {
                            format!("{} {axle}: stays on the road", self.label(k))
                        } else {
                            format!(
                                "{} {axle}: airborne {:.3} s in {} flight{}, landing load up to {} (static {:.1} kN)",
                                self.label(k),
                                t.airborne_s,
                                t.flights.len(),
                                if t.flights.len() == 1 { "" } else { "s" },
                                t.max_landing_load_n.map_or("– (still airborne)".to_string(), |n| format!("{:.1} kN", n / 1000.0)),
                                static_n / 1000.0
                            )
                        });
                    }
                }
                if !parts.is_empty() {
                    lines.push(format!("Unilateral tires: {}.", parts.join("; ")));
                }
                lines.join(" ")
            }
        };
        set_text("flight-report", &flights);
        set_hidden("flight-report", flights.is_empty());
    }

    pub(super) fn draw_numbers(&mut self) {
        self.draw_comfort();
        let st = self.design.profile.stats();
        set_text("stat-height", &format!("{:.1} cm", 100.0 * st.height_m));
        set_text("stat-length", &format!("{:.2} m", st.length_m));
        set_text(
            "stat-slope",
            &format!(
                "{:.1} % (1:{:.0})",
                100.0 * st.max_slope,
                1.0 / st.max_slope.max(1e-9)
            ),
        );
        let dip = match st.dip_at_m {
            Some(x) => format!(
                "⚠ {:.2} cm at x = {:.2} m — dips below the road",
                100.0 * st.max_dip_m,
                x
            ),
            None => "none".into(),
        };
        set_text("stat-dip", &dip);
        if let Some(e) = by_id::<Element>("stat-dip") {
            let _ = e.set_attribute("class", if st.dip_at_m.is_some() { "alarm" } else { "" });
        }
        let stops_in = self.design.settings.travel_limits;
        for (k, name) in HOOK_NAMES.iter().enumerate() {
            let text = match &self.bottoming[k] {
                None => "…".to_string(),
                Some(b) => {
                    let parts: Vec<String> = ["seat", "front", "rear"]
                        .iter()
                        .zip(b)
                        .filter_map(|(n, v)| v.map(|v| format!("{n} {}", fmt_num(v, 1))))
                        .collect();
                    if parts.is_empty() {
                        "none".to_string()
                    } else {
                        format!("{} km/h", parts.join(" · "))
                    }
                }
            };
            set_text(&format!("bottoming-{name}"), &text);
            set_text(
                &format!("bottoming-basis-{name}"),
                if stops_in {
                    "stops met from"
                } else {
                    "travel reaches a stop from"
                },
            );
            set_text(
                &format!("liftoff-{name}"),
                &self.liftoff[k].map_or("none".to_string(), |v| fmt_num(v, 1)),
            );
            set_text(
                &format!("critical-{name}"),
                &fmt_num(self.ev[k].critical_speed_kmh(&self.design.profile), 0),
            );
        }
        let s = &self.design.settings;
        set_text(
            "sweep-note",
            &format!(
                "Speeds {}–{} km/h every {} km/h{}. Lift-off speeds (linear tires) refined to 0.05 km/h; \"none\" means no wheel lifts off in this range. Above a lift-off speed the linear model is no longer physical.{}{}{}",
                s.speed_from_kmh,
                s.speed_to_kmh,
                s.speed_step_kmh,
                if self.grid_note.is_empty() { String::new() } else { format!(" (this chart: {})", self.grid_note) },
                if s.enveloping == TireFilter::None { "" } else { " Tire enveloping makes the road a sampled profile: every speed is a simulated crossing (general engine, slower), so the grid is coarsened to 2 km/h and filled in over a few frames, coarse to fine, so that the page stays responsive; the reference humps stay point contact." },
                if self.figure() == Figure::Mtvv { " MTVV needs a time history per speed: the grid is coarsened to 5 km/h and filled in over a few frames, coarse to fine; linear tires." } else { "" },
                if s.travel_limits {
                    " Travel limits are in the model: every speed is a crossing with the vehicles' stops (the seat's stroke and each axle's travel end in stiff, damped stops; the rider can leave the seat), filled in over frames; the bottoming speed is the lowest at which a stop is met."
                } else {
                    " Bottoming: the lowest speed at which the linear model's travel (seat, front or rear) reaches the vehicle's stops; switch travel limits on to put the stops in the model."
                },
            ),
        );
        let v = s.crossing_kmh;
        let mut past = Vec::new();
        for k in 0..2 {
            if let Some(l) = self.liftoff[k] {
                if v >= l {
                    past.push(format!(
                        "the {} lifts a wheel off from {l:.1} km/h",
                        self.design.vehicles.0[k].name()
                    ));
                }
            }
        }
        if past.is_empty() || self.design.settings.contact == Contact::Unilateral {
            set_hidden("physical", true);
        } else {
            set_text(
                "physical",
                &format!(
                    "At {v} km/h {}: past the lift-off speed the linear model is no longer physical (it pulls the wheel onto the road).",
                    past.join(" and ")
                ),
            );
            set_hidden("physical", false);
        }
    }

    pub(super) fn draw_profile(&mut self) -> Result<(), String> {
        let mut ov = ProfileOverlays::default();
        if self.design.settings.show_standard {
            if let Some(s) = &self.standard {
                ov.references.push(("standard hump".into(), s.clone()));
            }
        }
        for (i, p) in self.design.pinned.iter().enumerate() {
            ov.references.push((format!("pin {}", i + 1), p.clone()));
        }
        if let Some(g) = &self.gauge {
            if let Profile::Sampled { x_m, h_m } = &g.measured {
                ov.measured = Some((x_m.clone(), h_m.clone()));
            }
            ov.fits.push((
                "polynomial fit".into(),
                g.poly.profile.clone(),
                chart::MEASURED,
            ));
            ov.fits.push((
                "Fourier fit".into(),
                g.fourier.profile.clone(),
                RGBColor(0x8a, 0x2a, 0xa0),
            ));
        }
        let ch = chart::profile_chart(&self.design.profile, &ov);
        let c = canvas(ids::PROFILE_CHART, 0.5, 240).ok_or("no profile chart")?;
        self.profile_frame = Some(draw_on(&c, |a| chart::draw_xy(a, &ch))?);
        Ok(())
    }

    /// The figure the sweep chart shows.
    pub(super) fn figure(&self) -> Figure {
        self.design.settings.figure
    }

    pub(super) fn draw_sweep(&self) -> Result<(), String> {
        let Some(sw) = &self.sweeps else {
            return Ok(());
        };
        let figure = self.figure();
        let labels = [self.label(0), self.label(1)];
        let lines: Vec<SweepLine<'_>> = (0..2)
            .map(|k| SweepLine {
                name: &labels[k],
                color: if k == 0 { chart::CAR } else { chart::TRUCK },
                sweep: &sw[k],
                liftoff_kmh: self.liftoff[k],
                comfort_kmh: self.comfort_kmh(k),
                // References are point-contact sweeps of the shown figure; MTVV has none.
                references: if figure == Figure::Mtvv {
                    Vec::new()
                } else {
                    self.ref_sweeps
                        .iter()
                        .filter(|(l, _)| self.design.settings.show_standard || l != "standard hump")
                        .map(|(l, s)| (l.clone(), &s[k]))
                        .collect()
                },
                values: self.mtvv.as_ref().map(|m| m[k].as_slice()),
            })
            .collect();
        let s = &self.design.settings;
        let ch = chart::sweep_chart(
            figure,
            &lines,
            Some(chart::Desired {
                design_kmh: s.design_kmh,
                above_g: s.desired_g,
            }),
        );
        let mut ch = ch;
        let mut notes = Vec::new();
        if s.enveloping != TireFilter::None {
            notes.push(format!("{} tires", s.enveloping.key().replace('_', " ")));
        }
        if s.travel_limits {
            notes.push("with stops".to_string());
        }
        if !self.grid_note.is_empty() {
            // The chart's title gets the grid; how far along it is goes into the note under it.
            let grid = self.grid_note.split(", ").next().unwrap_or_default();
            let filling = self.progress.as_ref().is_some_and(|p| !p.complete());
            notes.push(if filling {
                format!("{grid}, filling in")
            } else {
                grid.to_string()
            });
        }
        let c = canvas(ids::SWEEP_CHART, 0.45, 320).ok_or("no sweep chart")?;
        if !notes.is_empty() {
            // A narrow chart has room for a short name and the notes only.
            let name = if c.width() < 640 {
                match figure {
                    Figure::SeatAcc => "seat acc.",
                    Figure::PitchAcc => "pitch acc.",
                    Figure::Sws => "SWS",
                    Figure::MinTireLoad => "tire load",
                    Figure::Clearance => "clearance",
                    Figure::Mtvv => "MTVV",
                }
                .to_string()
            } else {
                ch.title.clone()
            };
            ch.title = format!("{name} ({})", notes.join(", "));
        }
        draw_on(&c, |a| chart::draw_xy(a, &ch))?;
        Ok(())
    }

    /// Index of the sample at or before `t`.
    pub(super) fn sample_at(c: &Crossing, t: f64) -> usize {
        match c.t.iter().position(|&x| x > t) {
            Some(0) => 0,
            Some(i) => i - 1,
            None => c.t.len().saturating_sub(1),
        }
    }

    /// The side view and the time histories, timed separately.
    /// The crossing's views at a new time (playback, scrubbing); far ones wait until near.
    pub(super) fn draw_crossing(&mut self) {
        for v in [View::Animation, View::Histories] {
            self.stale[v as usize] = true;
        }
        self.draw_near();
    }

    pub(super) fn draw_animation(&self) {
        let Some(cr) = &self.crossings else { return };
        let t = self.anim_t;
        set_text("time-readout", &format!("{t:.2} s"));
        let v = self.design.settings.crossing_kmh;
        let ex = self.design.settings.exaggeration;
        // Over the whole crossing, so that the scale stays put while it plays.
        let extents = match self.side_extents.get() {
            Some((at, e)) if at == ex => e,
            _ => {
                let e = [0, 1].map(|k| {
                    let c = &cr[k];
                    chart::side_extent(
                        &SideGeometry::of(self.vehicle(k)),
                        &self.design.profile,
                        c.t.iter()
                            .zip(&c.q)
                            .map(|(t, q)| (c.speed_ms * t, q.as_slice())),
                        ex,
                    )
                });
                self.side_extents.set(Some((ex, e)));
                e
            }
        };
        if let Some(c) = canvas(ids::ANIMATION, 0.5, 360) {
            let r = draw_on(&c, |area| {
                let halves = area.split_evenly((2, 1));
                for (k, half) in halves.iter().enumerate() {
                    let c = &cr[k];
                    let mut g = SideGeometry::of(self.vehicle(k));
                    g.color = if k == 0 { chart::CAR } else { chart::TRUCK };
                    let i = Self::sample_at(c, t);
                    let empty = Vec::new();
                    let q = c.q.get(i).unwrap_or(&empty);
                    let mut loads = [
                        c.probes[probe::LOAD_FRONT].get(i).copied().unwrap_or(1.0),
                        c.probes[probe::LOAD_REAR].get(i).copied().unwrap_or(1.0),
                    ];
                    // Unilateral tires: a flying wheel is marked, one on the road is not.
                    if let Some(f) = &self.flights {
                        for (w, load) in loads.iter_mut().enumerate() {
                            let up = f[k].airborne[w].get(i).copied().unwrap_or(false);
                            *load = if up { 0.0 } else { load.max(1.0) };
                        }
                    }
                    let wb = g.b1 + g.b2;
                    let view = chart::SideView {
                        geometry: &g,
                        profile: &self.design.profile,
                        x_front: c.speed_ms * c.t.get(i).copied().unwrap_or(0.0),
                        q,
                        loads_n: loads,
                        exaggeration: ex,
                        vertical_scale: 4.0,
                        extent: Some(extents[k]),
                        x_range: chart::side_range(&self.design.profile, wb),
                        stops: self.side_stops(k, i),
                        caption: format!(
                            "{} at {v} km/h, t = {:.2} s",
                            self.label(k),
                            c.t.get(i).copied().unwrap_or(0.0)
                        ),
                    };
                    chart::draw_side_view(half, &view)?;
                }
                Ok(())
            });
            if let Err(e) = r {
                message(&e);
            }
        }
    }

    /// The side view's travel-limit marks of lane `k` at sample `i` of its crossing.
    pub(super) fn side_stops(&self, k: usize, i: usize) -> chart::SideStops {
        let Some(st) = self.flights.as_ref().and_then(|f| f[k].stops.as_ref()) else {
            return chart::SideStops::default();
        };
        let at = |j: usize, side: usize| st.engaged[j][side].get(i).copied().unwrap_or(false);
        chart::SideStops {
            engaged: std::array::from_fn(|j| {
                if at(j, 0) {
                    Some(chart::StopMark::Bump)
                } else if at(j, 1) {
                    Some(chart::StopMark::Rebound)
                } else {
                    None
                }
            }),
            rider_off: st.off_seat.get(i).copied().unwrap_or(false),
            shown: true,
        }
    }

    pub(super) fn draw_histories(&self) {
        let Some(cr) = &self.crossings else { return };
        let t = self.anim_t;
        if let Some(c) = canvas(ids::HISTORY_CHART, 0.62, 480) {
            let wide = c.width() >= 700;
            // Narrow screens stack the six panels: give each a readable height.
            if !wide && dom::client_width(&c) > 0 && c.height() != 6 * 210 {
                c.set_height(6 * 210);
            }
            let r = draw_on(&c, |area| {
                let cells = if wide {
                    area.split_evenly((3, 2))
                } else {
                    area.split_evenly((6, 1))
                };
                let kinds = [History::SeatAcc, History::TireLoads, History::Gap];
                let labels = [self.label(0), self.label(1)];
                for (row, what) in kinds.iter().enumerate() {
                    for (k, (crossing, label)) in cr.iter().zip(&labels).enumerate() {
                        let idx = if wide { row * 2 + k } else { k * 3 + row };
                        let color = if k == 0 { chart::CAR } else { chart::TRUCK };
                        let ch = chart::history_chart(*what, label, color, crossing, Some(t));
                        chart::draw_xy(&cells[idx], &ch)?;
                    }
                }
                Ok(())
            });
            if let Err(e) = r {
                message(&e);
            }
        }
    }

    pub(super) fn draw_gauge(&self) {
        let Some(g) = &self.gauge else { return };
        let Profile::Sampled { x_m, .. } = &g.measured else {
            return;
        };
        let ch = chart::XyChart {
            title: "Residuals of the fits (measured − fit)".into(),
            x_label: "x (m)".into(),
            y_label: "residual (mm)".into(),
            series: vec![
                chart::Series {
                    label: "polynomial".into(),
                    x: x_m.clone(),
                    y: g.poly.residuals_m.iter().map(|r| 1000.0 * r).collect(),
                    color: chart::MEASURED,
                    stroke: chart::Stroke::Points(4),
                },
                chart::Series {
                    label: "Fourier".into(),
                    x: x_m.clone(),
                    y: g.fourier.residuals_m.iter().map(|r| 1000.0 * r).collect(),
                    color: RGBColor(0x8a, 0x2a, 0xa0),
                    stroke: chart::Stroke::Points(3),
                },
            ],
            fine_grid: true,
            ..Default::default()
        };
        if let Some(c) = canvas("gauge-residuals", 0.42, 220) {
            if let Err(e) = draw_on(&c, |a| chart::draw_xy(a, &ch)) {
                message(&e);
            }
        }
    }
}
