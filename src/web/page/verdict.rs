//! Section 8, the verdict panel: the rule-set picker and the speeds' settings, the pass/fail
//! badges, the geometry, the comfort-limited speeds and emergency delay, and the setting-out
//! sheet (CSV, print). What it shows is computed by the core (`design::verdict`); the rules
//! and the sheet on every change while the panel is near the viewport, the crossing speeds
//! one lane per frame once the design is still (`Work::Verdict`), "…" meanwhile.

use super::super::optimize::YIELD_TO_INPUT_MS;
use super::super::worker::{FromWorker, ToWorker, WorkerLink};
use super::*;
use crate::design::scheduler::VERDICT_QUIET_MS;
use crate::design::verdict::{self as dv, ToleranceJob, ToleranceSettings, VerdictSettings};
use crate::verdict::comfort_speed::ComfortMeasure;
use crate::verdict::rules::Bound;
use crate::verdict::setout;
use crate::verdict::tolerance::{ToleranceReport, MAX_SAMPLES};

/// The controls of the speeds and delay.
pub(super) const VERDICT_INPUTS: [&str; 5] = [
    "verdict-comfort-measure",
    "verdict-comfort-limit",
    "verdict-approach",
    "verdict-count",
    "verdict-spacing",
];

/// The rule-set picker: one labelled checkbox per set the core offers.
pub(super) fn build_verdict_controls() {
    let (Some(doc), Some(field)) = (dom::document(), by_id::<Element>("verdict-sets")) else {
        return;
    };
    for (id, title) in dv::set_choices() {
        let Ok(label) = doc.create_element("label") else {
            continue;
        };
        label.set_inner_html(&format!(
            r#"<input type="checkbox" id="verdict-set-{0}" value="{0}"> <b>{0}</b> {1}"#,
            dom::escape(&id),
            dom::escape(&title)
        ));
        let _ = field.append_child(&label);
    }
}

/// Sets `innerHTML` of `id` unless it already holds `html` (kept in `cache`).
fn set_html(id: &str, html: String, cache: &mut String) {
    if *cache == html {
        return;
    }
    if let Some(e) = by_id::<Element>(id) {
        e.set_inner_html(&html);
    }
    *cache = html;
}

fn fmt_value(v: f64, unit: &str) -> String {
    let digits = match unit {
        "mm" => 1,
        "m" => 2,
        "%" => 1,
        _ => 2,
    };
    format!("{} {unit}", fmt_num(v, digits))
}

/// The select's value of a measure.
fn measure_value(m: ComfortMeasure) -> &'static str {
    match m {
        ComfortMeasure::PeakSeat => "peak_seat",
        ComfortMeasure::Mtvv => "mtvv",
    }
}

impl Page {
    /// Puts the design's verdict settings into the controls.
    pub(super) fn sync_verdict_controls(&self) {
        let v = &self.design.verdict;
        for (id, _) in dv::set_choices() {
            if let Some(c) = by_id::<HtmlInputElement>(&format!("verdict-set-{id}")) {
                c.set_checked(v.rule_sets.contains(&id));
            }
        }
        if let Some(m) = by_id::<HtmlSelectElement>("verdict-comfort-measure") {
            m.set_value(measure_value(v.comfort_measure));
        }
        self.sync_comfort_threshold();
        set_input("verdict-approach", &v.approach_kmh.to_string());
        set_input("verdict-count", &v.count.to_string());
        set_input(
            "verdict-spacing",
            &v.spacing_m.map_or(String::new(), |s| s.to_string()),
        );
        for id in VERDICT_INPUTS {
            dom::mark_invalid(id, false);
        }
        self.sync_tolerance_controls();
    }

    /// The threshold box shows the chosen measure's number, unit and range.
    fn sync_comfort_threshold(&self) {
        let v = &self.design.verdict;
        let (value, unit, _) = v.comfort_threshold();
        set_input("verdict-comfort-limit", &value.to_string());
        set_text("verdict-comfort-unit", unit);
        if let Some(e) = by_id::<Element>("verdict-comfort-limit") {
            let max = match v.comfort_measure {
                ComfortMeasure::PeakSeat => "10",
                ComfortMeasure::Mtvv => "50",
            };
            let _ = e.set_attribute("max", max);
        }
    }

    /// A verdict control changed: read them all, check, keep (a bad value leaves the last good
    /// settings in force and says which is wrong).
    pub(super) fn on_verdict_settings(&mut self, id: &str) {
        let r: Result<VerdictSettings, String> = (|| {
            let mut s = self.design.verdict.clone();
            s.rule_sets = dv::set_choices()
                .into_iter()
                .map(|(id, _)| id)
                .filter(|id| {
                    by_id::<HtmlInputElement>(&format!("verdict-set-{id}"))
                        .is_some_and(|c| c.checked())
                })
                .collect();
            let measure = match dom::select_value("verdict-comfort-measure").as_deref() {
                Some("mtvv") => ComfortMeasure::Mtvv,
                _ => ComfortMeasure::PeakSeat,
            };
            if measure != s.comfort_measure {
                // The box holds the other measure's threshold: each keeps its own.
                s.comfort_measure = measure;
            } else {
                match measure {
                    ComfortMeasure::PeakSeat => {
                        s.comfort_limit_g =
                            dom::number("verdict-comfort-limit", "comfort threshold (g)")?
                    }
                    ComfortMeasure::Mtvv => {
                        s.comfort_limit_mtvv_ms2 =
                            dom::number("verdict-comfort-limit", "MTVV comfort threshold (m/s²)")?
                    }
                }
            }
            s.approach_kmh = dom::number("verdict-approach", "approach speed (km/h)")?;
            let count = dom::number("verdict-count", "number of humps")?;
            if count.fract() != 0.0 || count < 1.0 {
                return Err(format!(
                    "number of humps must be a whole number ≥ 1 (got {count})"
                ));
            }
            s.count = count.min(1e9) as usize;
            let spacing = dom::input_value("verdict-spacing").unwrap_or_default();
            s.spacing_m = if spacing.trim().is_empty() {
                None
            } else {
                Some(dom::number("verdict-spacing", "hump spacing (m)")?)
            };
            if s.count > 1 && s.spacing_m.is_none() {
                return Err(
                    "hump spacing (m): give the distance between the humps of a series".into(),
                );
            }
            s.validate()?;
            Ok(s)
        })();
        match r {
            Ok(s) => {
                for i in VERDICT_INPUTS {
                    dom::mark_invalid(i, false);
                }
                message("");
                let measure_changed = s.comfort_measure != self.design.verdict.comfort_measure;
                let speeds_changed = s.comfort_options() != self.design.verdict.comfort_options()
                    || s.approach_kmh != self.design.verdict.approach_kmh
                    || s.count != self.design.verdict.count
                    || s.spacing_m != self.design.verdict.spacing_m;
                self.design.verdict = s;
                self.tolerance_sync();
                if measure_changed {
                    self.sync_comfort_threshold();
                }
                if speeds_changed {
                    self.verdict_lanes = [None, None];
                    self.changed();
                } else {
                    // Only the rules: cheap, shown at once.
                    self.draw_verdict();
                    self.schedule_persist();
                }
            }
            Err(e) => {
                if id.starts_with("verdict-set-") {
                    message(&format!("{e}; the last good settings stay in force."));
                } else {
                    dom::mark_invalid(id, true);
                    message(&format!("{e}; the last good settings stay in force."));
                }
            }
        }
    }

    /// The design changed: the panel's crossing speeds are to be computed again.
    pub(super) fn verdict_changed(&mut self) {
        self.verdict_lanes = [None, None];
        self.verdict_stale = true;
        self.verdict_changed_ms = dom::now_ms();
        self.tolerance_sync();
    }

    /// Whether the panel's tables are to be drawn now: stale and near (the benchmark's
    /// `allViews` counts the panel as near, as a window tall enough to show every view does),
    /// and the design still for [`VERDICT_QUIET_MS`].
    /// During a drag the rewritten tables cost the frame their style, layout and paint (about
    /// 10 ms more per frame with the panel on screen, measured with `humpBench`), so they follow
    /// once the drag pauses, with the crossing speeds (`compute_verdict_lane` draws them).
    /// Once both lanes' speeds are in, nothing more will come for this design, so the tables
    /// are drawn then whatever the clock says (the lanes follow the scheduler's own stillness,
    /// which starts at the input, a little before this page's `verdict_changed_ms`).
    pub(super) fn verdict_draw_due(&self) -> bool {
        let still = dom::now_ms() - self.verdict_changed_ms >= VERDICT_QUIET_MS
            || self.verdict_lanes.iter().all(Option::is_some);
        self.verdict_stale && (self.verdict_near || self.bench_all_views) && still
    }

    /// Whether the panel's crossing speeds wait to be computed, and the panel or the sweep
    /// chart (which marks them) is near the viewport.
    pub(super) fn verdict_pending(&self) -> bool {
        (self.verdict_near || self.near[View::Sweep as usize] || self.bench_all_views)
            && self.verdict_lanes.iter().any(Option::is_none)
    }

    /// One lane's comfort-limited speed and delay (the first still to do), then the numbers.
    pub(super) fn compute_verdict_lane(&mut self) {
        let Some(k) = self.verdict_lanes.iter().position(Option::is_none) else {
            return;
        };
        let t0 = dom::now_ms();
        let r = dv::lane_verdict(
            &self.ev[k],
            &self.design.vehicles.0[k].preset,
            self.road(k),
            &self.design.verdict,
        );
        self.record("verdict speeds", dom::now_ms() - t0);
        self.verdict_lanes[k] = Some(r);
        self.draw_verdict_speeds();
        self.stale[View::Sweep as usize] = true;
        self.draw_near();
    }

    /// The comfort-limited speed of lane `k` for the sweep chart (when known).
    pub(super) fn comfort_kmh(&self, k: usize) -> Option<f64> {
        match &self.verdict_lanes[k] {
            Some(Ok(v)) => v.comfort_kmh,
            _ => None,
        }
    }

    /// The rules, the geometry, the speeds and the setting-out sheet.
    pub(super) fn draw_verdict(&mut self) {
        self.verdict_stale = false;
        let t0 = dom::now_ms();
        let profile = &self.design.profile;
        let checks = dv::checks(profile, &self.design.verdict);
        match &checks {
            Ok(c) => {
                let mut rows = String::new();
                for r in &c.rules {
                    let (class, badge) = if r.passed {
                        ("pass", "✓ pass")
                    } else {
                        ("fail", "✗ fail")
                    };
                    let bound = match r.bound {
                        Bound::AtLeast => "≥",
                        Bound::AtMost => "≤",
                    };
                    let _ = write!(
                        rows,
                        r#"<tr data-set="{set}" data-rule="{id}" data-passed="{passed}"><td>{set}</td><th scope="row">{text}</th><td class="num">{value}</td><td class="num">{bound} {limit}</td><td><span class="badge {class}">{badge}</span></td><td class="source">{source} {standing}</td></tr>"#,
                        set = dom::escape(&r.set),
                        id = dom::escape(&r.id),
                        passed = r.passed,
                        text = dom::escape(&r.text),
                        value = fmt_value(r.value, &r.unit),
                        limit = fmt_value(r.limit, &r.unit),
                        source = dom::escape(&r.source),
                        standing = r.standing.tag(),
                    );
                }
                if c.rules.is_empty() {
                    rows.push_str(
                        r#"<tr><td colspan="6">No rule set chosen: pick one above.</td></tr>"#,
                    );
                }
                let mut cache = std::mem::take(&mut self.verdict_html[0]);
                set_html("verdict-rules-body", rows, &mut cache);
                self.verdict_html[0] = cache;
                let summary = if c.rules.is_empty() {
                    "No rule set chosen.".to_string()
                } else {
                    let sets = self.design.verdict.rule_sets.join(", ");
                    let failed: Vec<String> = c
                        .rules
                        .iter()
                        .filter(|r| !r.passed)
                        .map(|r| format!("{} {}", r.set, r.id))
                        .collect();
                    if failed.is_empty() {
                        format!(
                            "Passes every rule of {sets}: {} of {}.",
                            c.passed(),
                            c.rules.len()
                        )
                    } else {
                        format!(
                            "Fails {} of {} rules of {sets}: {}.",
                            failed.len(),
                            c.rules.len(),
                            failed.join(", ")
                        )
                    }
                };
                set_text("verdict-summary", &summary);
                let g = &c.geometry;
                let grad = if g.max_gradient > 0.0 {
                    format!(
                        "{:.1} % (1:{:.0})",
                        100.0 * g.max_gradient,
                        1.0 / g.max_gradient
                    )
                } else {
                    "0 %".into()
                };
                let items = [
                    ("Height", format!("{:.1} mm", 1000.0 * g.height_m)),
                    ("Crest at", format!("{:.2} m", g.crest_at_m)),
                    ("Length", format!("{:.2} m", g.length_m)),
                    ("Plateau (within 1 mm)", format!("{:.2} m", g.plateau_m)),
                    ("Shorter ramp", format!("{:.2} m", g.ramp_length_m)),
                    ("Steepest ramp", grad),
                    ("Lip at the edges", format!("{:.1} mm", 1000.0 * g.lip_m)),
                    ("Dip below the road", format!("{:.1} mm", 1000.0 * g.dip_m)),
                ];
                let mut html = String::new();
                for (dt, dd) in items {
                    let _ = write!(html, "<div><dt>{dt}</dt><dd>{dd}</dd></div>");
                }
                let mut cache = std::mem::take(&mut self.verdict_html[1]);
                set_html("verdict-geometry", html, &mut cache);
                self.verdict_html[1] = cache;
            }
            Err(e) => {
                set_text(
                    "verdict-summary",
                    &format!("The verdict could not be made: {e}"),
                );
            }
        }
        // The sheet reads the geometry the rules were checked on (measured once).
        let sheet = checks.as_ref().map_err(Clone::clone).and_then(|c| {
            setout::setout(profile, &c.geometry, setout::DEFAULT_STEP_M).map_err(|e| e.to_string())
        });
        match sheet {
            Ok(rows) => {
                let mut html = String::new();
                for r in &rows {
                    let _ = write!(
                        html,
                        r#"<tr class="{p}"><td class="num">{:.2}</td><td class="num">{:.1}</td><td>{p}</td></tr>"#,
                        r.chainage_m,
                        r.height_mm,
                        p = r.point.name()
                    );
                }
                let mut cache = std::mem::take(&mut self.verdict_html[2]);
                set_html("verdict-setout-body", html, &mut cache);
                self.verdict_html[2] = cache;
            }
            Err(e) => {
                let mut cache = std::mem::take(&mut self.verdict_html[2]);
                set_html(
                    "verdict-setout-body",
                    format!(
                        r#"<tr><td colspan="3">No sheet: {}</td></tr>"#,
                        dom::escape(&e)
                    ),
                    &mut cache,
                );
                self.verdict_html[2] = cache;
            }
        }
        self.draw_verdict_speeds();
        self.record("verdict", dom::now_ms() - t0);
    }

    /// The lanes' comfort-limited speeds ("…" while to be computed), lift-off speeds and
    /// emergency delays, in the panel and beside the lift-off speeds of section 2.
    pub(super) fn draw_verdict_speeds(&self) {
        let v = &self.design.verdict;
        let (limit, unit, measure) = v.comfort_threshold();
        let mtvv = if v.comfort_measure == ComfortMeasure::Mtvv {
            " The MTVV (1 s running RMS of the Wk-weighted seat acceleration) takes a simulated crossing per speed, so these come a few seconds later than the peak's."
        } else {
            ""
        };
        let mut notes = Vec::new();
        for (k, name) in HOOK_NAMES.iter().enumerate() {
            set_text(&format!("verdict-lane{k}"), &self.label(k));
            set_text(
                &format!("verdict-liftoff-{name}"),
                &self.liftoff[k].map_or("none".to_string(), |v| format!("{} km/h", fmt_num(v, 1))),
            );
            let (comfort, delay, total) = match &self.verdict_lanes[k] {
                None => ("…".to_string(), "…".to_string(), "…".to_string()),
                Some(Err(e)) => {
                    notes.push(format!("{}: {e}", self.label(k)));
                    ("error".into(), "–".into(), "–".into())
                }
                Some(Ok(l)) => {
                    let comfort = l.comfort_kmh.map_or_else(
                        || "over 150 km/h".to_string(),
                        |c| format!("{} km/h", fmt_num(c, 1)),
                    );
                    match &l.delay {
                        None => (comfort, "– (not an emergency vehicle)".into(), "–".into()),
                        Some(d) => {
                            notes.push(format!(
                                "{}: brakes from {} to {} km/h at {} m/s², crosses, accelerates at {} m/s² ({}).",
                                self.label(k),
                                fmt_num(v.approach_kmh, 0),
                                fmt_num(d.crossing_kmh, 1),
                                d.decel_ms2,
                                d.accel_ms2,
                                d.source
                            ));
                            let total = if v.count > 1 {
                                let spacing = v.spacing_m.unwrap_or(f64::NAN);
                                format!(
                                    "{} s over {} humps {} m apart{}",
                                    fmt_num(d.report.total_delay_s, 1),
                                    v.count,
                                    fmt_num(spacing, 0),
                                    if d.report.regains_approach {
                                        String::new()
                                    } else {
                                        format!(
                                            " (never back to {} km/h between them)",
                                            fmt_num(v.approach_kmh, 0)
                                        )
                                    }
                                )
                            } else {
                                format!("{} s (one hump)", fmt_num(d.report.total_delay_s, 1))
                            };
                            (
                                comfort,
                                format!("{} s", fmt_num(d.report.delay_s, 1)),
                                total,
                            )
                        }
                    }
                }
            };
            set_text(&format!("verdict-comfort-{name}"), &comfort);
            set_text(&format!("comfort-{name}"), &comfort);
            set_text(&format!("verdict-delay-{name}"), &delay);
            set_text(&format!("verdict-total-{name}"), &total);
        }
        set_text(
            "verdict-speeds-note",
            &format!(
                "Comfort-limited speed: the highest speed at which the {measure} stays within {limit} {unit}, bisected to 0.05 km/h on a 5–150 km/h grid: the speed a driver who accepts no more discomfort picks, not a V85 from field data.{mtvv} Emergency delay (ambulance, fire engine): time lost against driving at {} km/h. {}",
                fmt_num(v.approach_kmh, 0),
                notes.join(" ")
            ),
        );
    }

    /// Before printing: the profile drawing and the panel show the current design (either may
    /// be stale while far from the viewport).
    pub(super) fn before_print(&mut self) {
        self.draw_if_stale(View::Profile);
        self.draw_verdict();
    }

    /// The setting-out sheet as CSV (the core's format, as `hump setout --csv`).
    pub(super) fn setout_csv(&self) -> Result<String, String> {
        let profile = &self.design.profile;
        let g = crate::verdict::geometry::measure(profile).map_err(|e| format!("geometry: {e}"))?;
        setout::setout(profile, &g, setout::DEFAULT_STEP_M)
            .map(|rows| setout::to_csv(&rows))
            .map_err(|e| e.to_string())
    }
}

// ---------------------------------------------------------------- construction tolerance

/// The inputs of the tolerance run.
pub(super) const TOLERANCE_INPUTS: [&str; 4] = [
    "verdict-tol-height",
    "verdict-tol-length",
    "verdict-tol-samples",
    "verdict-tol-seed",
];

/// The construction tolerance run as the page knows it: the run goes on in a worker of its
/// own (`worker::ToWorker::Tolerance`); the page only shows its progress and its report.
#[derive(Default)]
pub(super) struct TolerancePanel {
    /// The worker, once a run asked for it (dropped when it dies: the next Run starts another).
    link: Option<WorkerLink>,
    /// Tag of the last run sent (messages of another are ignored).
    epoch: u32,
    /// The job of the run going on.
    running: Option<ToleranceJob>,
    /// Samples drawn and of the whole run going on.
    progress: (usize, usize),
    /// The last finished run: its job and its spread.
    result: Option<(ToleranceJob, ToleranceReport)>,
    /// What became of the last run when it did not finish (stopped, cancelled, failed).
    note: Option<String>,
    /// When a pause was last asked of the worker for input, ms.
    yield_sent_ms: f64,
    /// The result's tables as last put into the page.
    html: [String; 2],
}

/// Listens for the tolerance controls and for input (a running worker pauses while the user
/// drags or types, as the optimizer's does).
pub(super) fn wire_tolerance() {
    for id in TOLERANCE_INPUTS {
        dom::listen_id(id, "change", move |_| {
            with_app(|app| app.on_tolerance_settings(Some(id)));
        });
    }
    dom::listen_id("verdict-tol-run", "click", |_| {
        with_app(|app| app.run_tolerance());
    });
    dom::listen_id("verdict-tol-stop", "click", |_| {
        with_app(|app| app.stop_tolerance("Stopped"));
    });
    if let Some(doc) = dom::document() {
        dom::listen(&doc, "input", |_| {
            with_app(|app| app.tolerance_yield());
        });
        dom::listen(&doc, "pointermove", |e| {
            if e.dyn_ref::<web_sys::MouseEvent>()
                .is_some_and(|m| m.buttons() != 0)
            {
                with_app(|app| app.tolerance_yield());
            }
        });
    }
}

/// A speed of the spread ("> 150 km/h": none up to the top of the grid).
fn fmt_spread_kmh(v: Option<f64>, top_kmh: f64) -> String {
    v.map_or_else(
        || format!("over {} km/h", fmt_num(top_kmh, 0)),
        |v| format!("{} km/h", fmt_num(v, 1)),
    )
}

/// A JS error as text.
fn js_text(e: &JsValue) -> String {
    e.as_string()
        .or_else(|| {
            e.dyn_ref::<js_sys::Error>()
                .map(|e| String::from(e.message()))
        })
        .unwrap_or_else(|| format!("{e:?}"))
}

/// A whole number typed into `id`, in `lo..=hi`.
fn whole(id: &str, what: &str, lo: f64, hi: f64) -> Result<f64, String> {
    let v = dom::number(id, what)?;
    if v.fract() != 0.0 || v < lo || v > hi {
        return Err(format!(
            "{what} must be a whole number from {lo} to {hi} (got {v})"
        ));
    }
    Ok(v)
}

impl Page {
    /// Puts the design's tolerance settings into the controls.
    pub(super) fn sync_tolerance_controls(&self) {
        let t = &self.design.verdict.tolerance;
        set_input("verdict-tol-height", &t.height_tol_mm.to_string());
        set_input("verdict-tol-length", &t.length_tol_m.to_string());
        set_input("verdict-tol-samples", &t.samples.to_string());
        set_input("verdict-tol-seed", &t.seed.to_string());
        for id in TOLERANCE_INPUTS {
            dom::mark_invalid(id, false);
        }
    }

    /// Reads the tolerance controls into the design (`changed`: the control the user
    /// changed, flagged when wrong). A bad value leaves the last good settings in force and
    /// says which is wrong; Err when one is.
    pub(super) fn on_tolerance_settings(&mut self, changed: Option<&str>) -> Result<(), String> {
        let mut bad = None;
        let r: Result<ToleranceSettings, String> = (|| {
            let mut t = self.design.verdict.tolerance.clone();
            let mut read = |id: &'static str, f: &mut dyn FnMut() -> Result<(), String>| {
                f().inspect_err(|_| bad = Some(id))
            };
            read("verdict-tol-height", &mut || {
                t.height_tol_mm = dom::number("verdict-tol-height", "height tolerance (mm)")?;
                Ok(())
            })?;
            read("verdict-tol-length", &mut || {
                t.length_tol_m = dom::number("verdict-tol-length", "length tolerance (m)")?;
                Ok(())
            })?;
            read("verdict-tol-samples", &mut || {
                t.samples =
                    whole("verdict-tol-samples", "samples", 1.0, MAX_SAMPLES as f64)? as usize;
                Ok(())
            })?;
            read("verdict-tol-seed", &mut || {
                t.seed = whole("verdict-tol-seed", "seed", 0.0, dv::MAX_SEED as f64)? as u64;
                Ok(())
            })?;
            t.validate()?;
            Ok(t)
        })();
        for id in TOLERANCE_INPUTS {
            dom::mark_invalid(id, false);
        }
        match r {
            Ok(t) => {
                if t != self.design.verdict.tolerance {
                    self.design.verdict.tolerance = t;
                    self.schedule_persist();
                    self.tolerance_sync();
                }
                if changed.is_some() {
                    message("");
                }
                Ok(())
            }
            Err(e) => {
                if let Some(id) = bad.or(changed) {
                    dom::mark_invalid(id, true);
                }
                message(&format!("{e}; the last good settings stay in force."));
                Err(e)
            }
        }
    }

    /// Run: the design as it is now goes to the tolerance worker (started on first use).
    pub(super) fn run_tolerance(&mut self) {
        if self.on_tolerance_settings(None).is_err() {
            return;
        }
        if self.tolerance.link.is_none() {
            let spawned = WorkerLink::spawn_named(
                "hump tolerance",
                |m| {
                    with_app(|app| app.on_tolerance_message(m));
                },
                |e| {
                    with_app(|app| app.on_tolerance_worker_error(e));
                },
            );
            match spawned {
                Ok(link) => self.tolerance.link = Some(link),
                Err(e) => {
                    self.tolerance.note = Some(format!(
                        "The tolerance run needs a Web Worker, and this browser could not start one ({}). The rest of the page works as before; `hump tolerance` gives the same spread.",
                        js_text(&e)
                    ));
                    self.draw_tolerance();
                    return;
                }
            }
        }
        let job = self.tolerance_job();
        let epoch = self.tolerance.epoch.wrapping_add(1);
        let sent = self.tolerance.link.as_ref().map(|l| {
            l.send(&ToWorker::Tolerance {
                epoch,
                job: Box::new(job.clone()),
            })
        });
        match sent {
            Some(Ok(())) => {
                self.tolerance.epoch = epoch;
                self.tolerance.progress = (0, job.tolerance.samples);
                self.tolerance.running = Some(job);
                self.tolerance.note = None;
            }
            Some(Err(e)) => {
                self.tolerance.link = None;
                self.tolerance.note = Some(format!(
                    "The run could not be sent to its worker ({}); press Run to try again.",
                    js_text(&e)
                ));
            }
            None => {}
        }
        self.draw_tolerance();
    }

    /// Stops the run going on (`why` opens the note: "Stopped", or what changed).
    pub(super) fn stop_tolerance(&mut self, why: &str) {
        let Some(job) = self.tolerance.running.take() else {
            return;
        };
        if let Some(l) = &self.tolerance.link {
            let _ = l.send(&ToWorker::StopTolerance {
                epoch: self.tolerance.epoch,
            });
        }
        let (done, total) = self.tolerance.progress;
        self.tolerance.note = Some(format!(
            "{why} after {done} of {total} samples (seed {}): no spread from a part run. Press Run for the current design.",
            job.tolerance.seed
        ));
        self.draw_tolerance();
    }

    /// The user drags or types: a running worker pauses (at most every third of the pause).
    fn tolerance_yield(&mut self) {
        if self.tolerance.running.is_none() {
            return;
        }
        let now = dom::now_ms();
        if now - self.tolerance.yield_sent_ms > YIELD_TO_INPUT_MS / 3.0 {
            self.tolerance.yield_sent_ms = now;
            if let Some(l) = &self.tolerance.link {
                let _ = l.send(&ToWorker::YieldToInput {
                    ms: YIELD_TO_INPUT_MS,
                });
            }
        }
    }

    fn tolerance_job(&self) -> ToleranceJob {
        ToleranceJob::of(
            &self.design.profile,
            &self.design.vehicles,
            &self.design.verdict,
        )
    }

    fn on_tolerance_message(&mut self, m: FromWorker) {
        // Only the current run's messages count, while it runs (a stopped or cancelled run's
        // last messages may still be in flight).
        let ours =
            |epoch: u32, p: &Page| epoch == p.tolerance.epoch && p.tolerance.running.is_some();
        match m {
            FromWorker::ToleranceProgress { epoch, done, total } if ours(epoch, self) => {
                self.tolerance.progress = (done, total);
                self.draw_tolerance_status();
            }
            FromWorker::ToleranceDone { epoch, report } if ours(epoch, self) => {
                if let Some(job) = self.tolerance.running.take() {
                    self.tolerance.progress = (report.samples, report.samples);
                    self.tolerance.result = Some((job, *report));
                    self.tolerance.note = None;
                }
                self.draw_tolerance();
            }
            FromWorker::ToleranceFailed { epoch, message } if ours(epoch, self) => {
                self.tolerance.running = None;
                self.tolerance.note = Some(format!("The run could not be made: {message}"));
                self.draw_tolerance();
            }
            // An older run's, or the optimizer's (not sent to this worker).
            _ => {}
        }
    }

    /// The worker died (failed to load, or panicked): the run is lost, the page goes on, and
    /// the next Run starts a new worker.
    fn on_tolerance_worker_error(&mut self, error: String) {
        self.tolerance.link = None;
        let lost = self.tolerance.running.take().map_or(String::new(), |_| {
            let (done, total) = self.tolerance.progress;
            format!(" The run was lost after {done} of {total} samples.")
        });
        self.tolerance.note = Some(format!(
            "The tolerance worker stopped ({error}).{lost} The rest of the page works as before; press Run to start it again."
        ));
        self.draw_tolerance();
    }

    /// The design or the verdict's settings may have changed: a run going on for another
    /// design is cancelled, a result for another is marked stale.
    pub(super) fn tolerance_sync(&mut self) {
        if self.tolerance.running.is_none() && self.tolerance.result.is_none() {
            return;
        }
        let now = self.tolerance_job();
        if let Some(job) = &self.tolerance.running {
            let changes = job.changes(&now);
            if !changes.is_empty() {
                let why = format!("Cancelled: {} changed", changes.join(", "));
                self.stop_tolerance(&why);
                return;
            }
        }
        self.draw_tolerance_status();
    }

    /// The status line, the progress bar, the buttons and whether the result is stale.
    fn draw_tolerance_status(&self) {
        let t = &self.tolerance;
        let running = t.running.is_some();
        if let Some(b) = by_id::<web_sys::HtmlButtonElement>("verdict-tol-stop") {
            b.set_disabled(!running);
        }
        if let Some(b) = by_id::<web_sys::HtmlButtonElement>("verdict-tol-run") {
            b.set_text_content(Some(if t.result.is_some() || t.note.is_some() {
                "Run again"
            } else {
                "Run"
            }));
        }
        if let Some(p) = by_id::<Element>("verdict-tol-progress") {
            let (done, total) = t.progress;
            let _ = p.set_attribute("max", &total.max(1).to_string());
            let _ = p.set_attribute("value", &done.to_string());
        }
        let changes = t
            .result
            .as_ref()
            .map(|(job, _)| job.changes(&self.tolerance_job()))
            .unwrap_or_default();
        let stale = !changes.is_empty();
        if let Some(e) = by_id::<Element>("verdict-tol-result") {
            let _ = e.set_attribute("data-stale", if stale { "true" } else { "false" });
        }
        // Printed only with a result or a note (not "Not run yet.").
        if let Some(e) = by_id::<Element>("verdict-tol") {
            let shown = running || t.result.is_some() || t.note.is_some();
            let _ = e.set_attribute("data-shown", if shown { "true" } else { "false" });
        }
        let mut status = if let Some(job) = &t.running {
            let (done, total) = t.progress;
            format!(
                "Running in a worker: {done} of {total} built humps (seed {}).",
                job.tolerance.seed
            )
        } else if let Some(note) = &t.note {
            note.clone()
        } else if let Some((job, r)) = &t.result {
            format!(
                "{} built humps, seed {}, height ± {} mm, length ± {} m{}.",
                r.samples,
                r.seed,
                fmt_num(job.tolerance.height_tol_mm, 1),
                fmt_num(job.tolerance.length_tol_m, 2),
                r.readings_noise_m
                    .map_or(", smooth error RMS 3 mm".to_string(), |n| format!(
                        ", the readings' noise {} mm",
                        fmt_num(1000.0 * n, 1)
                    ))
            )
        } else {
            "Not run yet.".to_string()
        };
        if stale {
            let _ = write!(
                status,
                " Stale: {} changed since the result below was made; press Run again for the current design.",
                changes.join(", ")
            );
        } else if running && t.result.is_some() {
            status.push_str(" The result below is the previous run's.");
        }
        set_text("verdict-tol-status", &status);
    }

    /// The status and the result's tables.
    pub(super) fn draw_tolerance(&mut self) {
        self.draw_tolerance_status();
        let Some((job, r)) = &self.tolerance.result else {
            set_hidden("verdict-tol-result", true);
            return;
        };
        let top = job.comfort.grid_kmh.last().copied().unwrap_or(150.0);
        let (_, unit, measure) = {
            let s = VerdictSettings {
                comfort_measure: job.comfort.measure,
                ..VerdictSettings::default()
            };
            s.comfort_threshold()
        };
        let limit = match job.comfort.measure {
            ComfortMeasure::PeakSeat => job.comfort.threshold_ms2 / crate::G,
            ComfortMeasure::Mtvv => job.comfort.threshold_ms2,
        };
        let mut rows = String::new();
        let mut row = |what: String, class: &str, v: [String; 3]| {
            let _ = write!(
                rows,
                r#"<tr><th scope="row" class="{class}">{}</th><td class="num">{}</td><td class="num">{}</td><td class="num">{}</td></tr>"#,
                dom::escape(&what),
                v[0],
                v[1],
                v[2]
            );
        };
        let class = ["car", "truck"];
        for (k, name) in r.vehicles.iter().enumerate() {
            let s = &r.liftoff_kmh[k];
            row(
                format!("Lift-off speed, {name}"),
                class[k.min(1)],
                [s.p5, s.p50, s.p95].map(|v| fmt_spread_kmh(v, top)),
            );
        }
        for (k, name) in r.vehicles.iter().enumerate() {
            let s = &r.comfort_kmh[k];
            row(
                format!(
                    "Comfort-limited speed, {name} ({measure} ≤ {} {unit})",
                    fmt_num(limit, 2)
                ),
                class[k.min(1)],
                [s.p5, s.p50, s.p95].map(|v| fmt_spread_kmh(v, top)),
            );
        }
        row(
            "Built crest height".into(),
            "",
            r.height_m.map(|h| format!("{} mm", fmt_num(1000.0 * h, 1))),
        );
        let mut cache = std::mem::take(&mut self.tolerance.html[0]);
        set_html("verdict-tol-body", rows, &mut cache);
        self.tolerance.html[0] = cache;
        // Each rule in words, as in the rules' table (the report names it `set.id`).
        let texts: Vec<(String, String)> =
            crate::verdict::rules::select(&job.rule_sets.join(","), &Default::default())
                .map(|sets| {
                    sets.iter()
                        .flat_map(|s| &s.rules)
                        .map(|r| (format!("{}.{}", r.set, r.id), r.text.clone()))
                        .collect()
                })
                .unwrap_or_default();
        let mut rules = String::new();
        for (id, rate) in &r.pass_rate {
            let text = texts
                .iter()
                .find(|(k, _)| k == id)
                .map_or(String::new(), |(_, t)| t.clone());
            let _ = write!(
                rules,
                r#"<tr data-rule="{id}"><td>{id}</td><th scope="row">{text}</th><td class="num">{} %</td></tr>"#,
                fmt_num(100.0 * rate, 1),
                id = dom::escape(id),
                text = dom::escape(&text)
            );
        }
        if r.pass_rate.is_empty() {
            rules.push_str(r#"<tr><td colspan="3">No rule set was chosen for this run.</td></tr>"#);
        }
        let mut cache = std::mem::take(&mut self.tolerance.html[1]);
        set_html("verdict-tol-rules-body", rules, &mut cache);
        self.tolerance.html[1] = cache;
        set_text(
            "verdict-tol-caption",
            &format!(
                "Spread over {} built humps (seed {}; nearest-rank percentiles)",
                r.samples, r.seed
            ),
        );
        set_hidden("verdict-tol-result", false);
    }
}
