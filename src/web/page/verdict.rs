//! Section 8, the verdict panel: the rule-set picker and the speeds' settings, the pass/fail
//! badges, the geometry, the comfort-limited speeds and emergency delay, and the setting-out
//! sheet (CSV, print). What it shows is computed by the core (`design::verdict`); the rules
//! and the sheet on every change while the panel is near the viewport, the crossing speeds
//! one lane per frame once the design is still (`Work::Verdict`), "…" meanwhile.

use super::*;
use crate::design::verdict::{self as dv, VerdictSettings};
use crate::verdict::rules::Bound;
use crate::verdict::setout;

/// The controls of the speeds and delay.
pub(super) const VERDICT_INPUTS: [&str; 4] = [
    "verdict-comfort-g",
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

impl Page {
    /// Puts the design's verdict settings into the controls.
    pub(super) fn sync_verdict_controls(&self) {
        let v = &self.design.verdict;
        for (id, _) in dv::set_choices() {
            if let Some(c) = by_id::<HtmlInputElement>(&format!("verdict-set-{id}")) {
                c.set_checked(v.rule_sets.contains(&id));
            }
        }
        set_input("verdict-comfort-g", &v.comfort_limit_g.to_string());
        set_input("verdict-approach", &v.approach_kmh.to_string());
        set_input("verdict-count", &v.count.to_string());
        set_input(
            "verdict-spacing",
            &v.spacing_m.map_or(String::new(), |s| s.to_string()),
        );
        for id in VERDICT_INPUTS {
            dom::mark_invalid(id, false);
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
            s.comfort_limit_g = dom::number("verdict-comfort-g", "comfort threshold (g)")?;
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
                let speeds_changed = s.comfort_limit_g != self.design.verdict.comfort_limit_g
                    || s.approach_kmh != self.design.verdict.approach_kmh
                    || s.count != self.design.verdict.count
                    || s.spacing_m != self.design.verdict.spacing_m;
                self.design.verdict = s;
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
                "Comfort-limited speed: the highest speed at which the peak seat acceleration stays within {} g, bisected to 0.05 km/h on a 5–150 km/h grid: the speed a driver who accepts no more discomfort picks, not a V85 from field data. Emergency delay (ambulance, fire engine): time lost against driving at {} km/h. {}",
                v.comfort_limit_g,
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
