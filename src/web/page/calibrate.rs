//! The calibrate section under the vehicle editors (issue 13, section 2): a measured crossing
//! pasted or uploaded, the hump and the speed, the free parameters ticked; the run goes on in
//! a worker of its own (`worker::ToWorker::Calibrate`, the core's
//! [`crate::calibrate::CalibrationStepper`]), the page shows its progress, the overlay of
//! measured and fitted histories, the before/after table, and "Use this vehicle" puts the
//! result into its lane as an edited vehicle (kept in the link and storage like any edit).
//!
//! A run is for the lane's vehicle as it was at Run: editing that lane cancels it, and marks a
//! result stale.

use super::super::optimize::YIELD_TO_INPUT_MS;
use super::super::worker::{FromWorker, ToWorker, WorkerLink};
use super::render::{canvas, draw_on};
use super::*;
use crate::calibrate::job::MAX_SEED;
use crate::calibrate::{
    CalibrationJob, CalibrationProgress, CalibrationReport, CalibrationSettings, Record,
};

/// Parameters ticked by default (those of them the vehicle has): the suspensions, which a
/// crossing's accelerations see best.
const DEFAULT_FREE: [&str; 4] = ["k_sf", "c_sf", "k_sr", "c_sr"];

/// The hump picker's value for the design on screen.
const HUMP_DESIGN: &str = "design";

/// The calibrate section as the page knows it.
#[derive(Default)]
pub(super) struct CalibratePanel {
    /// The worker, once a run asked for it (dropped when it dies: the next Run starts another).
    link: Option<WorkerLink>,
    /// Tag of the last run sent (messages of another are ignored).
    epoch: u32,
    /// The lane and job of the run going on.
    running: Option<(usize, CalibrationJob)>,
    /// The last progress of the run going on (or of the last run).
    progress: Option<CalibrationProgress>,
    /// The last finished run: its lane, job and report.
    result: Option<(usize, CalibrationJob, CalibrationReport)>,
    /// What became of the last run when it did not finish (stopped, cancelled, failed).
    note: Option<String>,
    /// When a pause was last asked of the worker for input, ms.
    yield_sent_ms: f64,
    /// The keys the checkboxes were built for.
    free_keys: Vec<String>,
}

/// The message for a record text over [`crate::bounds::RECORD_TEXT_CHARS`].
fn record_text_refused(chars: f64, what: &str) -> String {
    format!(
        "The record has {} characters; the box takes {} ({}): {what}.",
        chars,
        crate::bounds::RECORD_TEXT_CHARS.describe(),
        crate::bounds::RECORD_TEXT_CHARS.reason,
    )
}

/// A whole number typed into `id`, in `lo..=hi`.
fn whole_number(id: &str, what: &str, lo: f64, hi: f64) -> Result<f64, String> {
    let v = dom::number(id, what)?;
    if v.fract() != 0.0 || v < lo || v > hi {
        return Err(format!(
            "{what} must be a whole number from {lo} to {hi} (got {v})"
        ));
    }
    Ok(v)
}

/// A value with about five significant digits, without float noise.
fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if v.abs() < 1e-3 || v.abs() >= 1e7 {
        return format!("{v:.3e}");
    }
    let d = (4 - v.abs().log10().floor() as i32).clamp(0, 9) as usize;
    chart::plain_number(format!("{v:.d$}").parse().unwrap_or(v))
}

/// A JS error as text.
fn js_error_text(e: &JsValue) -> String {
    e.as_string()
        .or_else(|| {
            e.dyn_ref::<js_sys::Error>()
                .map(|e| String::from(e.message()))
        })
        .unwrap_or_else(|| format!("{e:?}"))
}

/// The controls that do not depend on the design (the hump picker), and the listeners.
pub(super) fn wire_calibrate() {
    if let Some(sel) = by_id::<HtmlSelectElement>(ids::CAL_HUMP) {
        let mut html =
            format!(r#"<option value="{HUMP_DESIGN}" selected>the current design</option>"#);
        for p in crate::profile::presets() {
            let _ = write!(
                html,
                r#"<option value="{n}">{n}: {t}</option>"#,
                n = dom::escape(p.name),
                t = dom::escape(p.title)
            );
        }
        sel.set_inner_html(&html);
    }
    dom::listen_id(ids::CAL_LANE, "change", |_| {
        with_app(|app| app.build_calibrate_free());
    });
    dom::listen_id(ids::CAL_RUN, "click", |_| {
        with_app(|app| app.run_calibration());
    });
    dom::listen_id(ids::CAL_STOP, "click", |_| {
        with_app(|app| app.stop_calibration("Stopped"));
    });
    dom::listen_id(ids::CAL_USE, "click", |_| {
        with_app(|app| app.use_calibrated());
    });
    dom::listen_id(ids::CAL_FILE, "change", |e| {
        upload(e, |text| {
            let n = text.encode_utf16().count() as f64;
            if !crate::bounds::RECORD_TEXT_CHARS.contains(n) {
                set_text(
                    ids::CAL_STATUS,
                    &record_text_refused(n, "the file was not put in; the box is as it was"),
                );
                return;
            }
            if let Some(t) = by_id::<HtmlTextAreaElement>(ids::CAL_TEXT) {
                t.set_value(&text);
            }
            set_text(ids::CAL_STATUS, "Record uploaded; press Run.");
        });
    });
    // A paste or drop too large for the box is refused before the browser inserts it, as the
    // readings box does; text that got in another way is taken out again.
    dom::bound_text_box(
        ids::CAL_TEXT,
        crate::bounds::RECORD_TEXT_CHARS,
        |n, what| {
            set_text(ids::CAL_STATUS, &record_text_refused(n, what));
        },
    );
    if let Some(doc) = dom::document() {
        dom::listen(&doc, "input", |_| {
            with_app(|app| app.calibration_yield());
        });
        dom::listen(&doc, "pointermove", |e| {
            if e.dyn_ref::<web_sys::MouseEvent>()
                .is_some_and(|m| m.buttons() != 0)
            {
                with_app(|app| app.calibration_yield());
            }
        });
    }
}

impl Page {
    /// The free-parameter keys whose boxes are ticked.
    pub(super) fn ticked_keys(&self) -> Vec<String> {
        self.calibrate
            .free_keys
            .iter()
            .filter(|key| {
                by_id::<HtmlInputElement>(&format!("{}-{key}", ids::CAL_FREE))
                    .is_some_and(|c| c.checked())
            })
            .cloned()
            .collect()
    }

    /// Ticks exactly the free-parameter boxes whose keys are in `keys` (the kept inputs).
    pub(super) fn tick_free(&self, keys: &[String]) {
        for key in &self.calibrate.free_keys {
            if let Some(c) = by_id::<HtmlInputElement>(&format!("{}-{key}", ids::CAL_FREE)) {
                c.set_checked(keys.iter().any(|t| t == key));
            }
        }
    }

    /// The lane the section calibrates.
    fn calibrate_lane(&self) -> usize {
        match dom::select_value(ids::CAL_LANE).as_deref() {
            Some("1") => 1,
            _ => 0,
        }
    }

    /// The free-parameter checkboxes of the chosen lane's vehicle (the model's parameters;
    /// ticks kept for the keys both vehicles have).
    pub(super) fn build_calibrate_free(&mut self) {
        let k = self.calibrate_lane();
        let v = self.vehicle(k);
        let params: Vec<_> = v
            .parameters()
            .into_iter()
            .filter(|p| p.group == Group::Model)
            .collect();
        let keys: Vec<String> = params.iter().map(|p| p.key.to_string()).collect();
        if keys == self.calibrate.free_keys {
            return;
        }
        let first = self.calibrate.free_keys.is_empty();
        let ticked: Vec<String> = self.ticked_keys();
        let Some(box_) = by_id::<Element>(ids::CAL_FREE) else {
            return;
        };
        let mut html = String::from("<legend>Free parameters</legend>");
        for p in &params {
            let on = if first {
                DEFAULT_FREE.contains(&p.key)
            } else {
                ticked.iter().any(|t| t == p.key)
            };
            let _ = write!(
                html,
                r#"<label title="{desc} ({unit})"><input id="{id}-{key}" type="checkbox" value="{key}"{checked}> <code>{key}</code></label> "#,
                id = ids::CAL_FREE,
                key = p.key,
                desc = dom::escape(p.description),
                unit = p.unit,
                checked = if on { " checked" } else { "" },
            );
        }
        box_.set_inner_html(&html);
        self.calibrate.free_keys = keys;
    }

    /// The job the controls describe, or what is wrong with them (the text stays as typed).
    fn calibration_job(&self) -> Result<(usize, CalibrationJob), String> {
        let k = self.calibrate_lane();
        let text = by_id::<HtmlTextAreaElement>(ids::CAL_TEXT)
            .map(|t| t.value())
            .unwrap_or_default();
        if text.trim().is_empty() {
            return Err("Paste or upload a measured crossing (CSV) first.".into());
        }
        let record_name = "the record".to_string();
        let record = Record::from_csv(&text, &record_name).map_err(|e| e.to_string())?;
        let hump = dom::select_value(ids::CAL_HUMP).unwrap_or_else(|| HUMP_DESIGN.into());
        let (profile_name, profile) = if hump == HUMP_DESIGN {
            (
                "the current design".to_string(),
                self.design.profile.clone(),
            )
        } else {
            (
                hump.clone(),
                crate::profile::preset(&hump).map_err(|e| e.to_string())?,
            )
        };
        let kmh = dom::number(ids::CAL_SPEED, "speed (km/h)")?;
        let free: Vec<String> = self.ticked_keys();
        if free.is_empty() {
            return Err("Tick at least one free parameter.".into());
        }
        let settings = CalibrationSettings {
            generations: whole_number(ids::CAL_GENERATIONS, "generations", 0.0, 10_000.0)? as usize,
            population: whole_number(ids::CAL_POPULATION, "population", 4.0, 1_000.0)? as usize,
            polish_iterations: whole_number(ids::CAL_POLISH, "polish iterations", 0.0, 10_000.0)?
                as usize,
            ..CalibrationSettings::default()
        };
        let seed = whole_number(ids::CAL_SEED, "seed", 0.0, MAX_SEED as f64)? as u64;
        let job = CalibrationJob {
            vehicle: self.vehicle(k).clone(),
            record_name,
            record,
            profile_name,
            profile,
            kmh,
            free,
            settings,
            seed,
        };
        // The core's checks here, so that a bad job is named at once (the worker checks again).
        job.calibration().map_err(|e| e.to_string())?;
        Ok((k, job))
    }

    /// Run: the job goes to the calibration worker (started on first use).
    pub(super) fn run_calibration(&mut self) {
        let (k, job) = match self.calibration_job() {
            Ok(j) => j,
            Err(e) => {
                self.calibrate.note = Some(format!("Not run: {e}"));
                self.draw_calibration_status();
                return;
            }
        };
        if self.calibrate.link.is_none() {
            let spawned = WorkerLink::spawn_named(
                "hump calibration",
                |m| {
                    with_app(|app| app.on_calibration_message(m));
                },
                |e| {
                    with_app(|app| app.on_calibration_worker_error(e));
                },
            );
            match spawned {
                Ok(link) => self.calibrate.link = Some(link),
                Err(e) => {
                    self.calibrate.note = Some(format!(
                        "The calibration needs a Web Worker, and this browser could not start one ({}). `hump calibrate` does the same natively.",
                        js_error_text(&e)
                    ));
                    self.draw_calibration_status();
                    return;
                }
            }
        }
        let epoch = self.calibrate.epoch.wrapping_add(1);
        let sent = self.calibrate.link.as_ref().map(|l| {
            l.send(&ToWorker::Calibrate {
                epoch,
                job: Box::new(job.clone()),
            })
        });
        match sent {
            Some(Ok(())) => {
                self.calibrate.epoch = epoch;
                self.calibrate.running = Some((k, job));
                self.calibrate.progress = None;
                self.calibrate.note = None;
            }
            Some(Err(e)) => {
                self.calibrate.link = None;
                self.calibrate.note = Some(format!(
                    "The run could not be sent to its worker ({}); press Run to try again.",
                    js_error_text(&e)
                ));
            }
            None => {}
        }
        self.draw_calibration_status();
    }

    /// Stops the run going on (`why` opens the note: "Stopped", or what changed).
    pub(super) fn stop_calibration(&mut self, why: &str) {
        if self.calibrate.running.take().is_none() {
            return;
        }
        if let Some(l) = &self.calibrate.link {
            let _ = l.send(&ToWorker::StopCalibration {
                epoch: self.calibrate.epoch,
            });
        }
        self.calibrate.note = Some(format!(
            "{why} at {}: no result from a part run. Press Run to start again.",
            self.calibrate
                .progress
                .as_ref()
                .map_or("the start".to_string(), progress_text)
        ));
        self.draw_calibration_status();
    }

    /// The user drags or types: a running worker pauses (at most every third of the pause).
    fn calibration_yield(&mut self) {
        if self.calibrate.running.is_none() {
            return;
        }
        let now = dom::now_ms();
        if now - self.calibrate.yield_sent_ms > YIELD_TO_INPUT_MS / 3.0 {
            self.calibrate.yield_sent_ms = now;
            if let Some(l) = &self.calibrate.link {
                let _ = l.send(&ToWorker::YieldToInput {
                    ms: YIELD_TO_INPUT_MS,
                });
            }
        }
    }

    fn on_calibration_message(&mut self, m: FromWorker) {
        let ours =
            |epoch: u32, p: &Page| epoch == p.calibrate.epoch && p.calibrate.running.is_some();
        match m {
            FromWorker::CalibrationProgress { epoch, progress } if ours(epoch, self) => {
                self.calibrate.progress = Some(*progress);
                self.draw_calibration_status();
                self.draw_calibration_chart();
            }
            FromWorker::CalibrationDone { epoch, report } if ours(epoch, self) => {
                if let Some((k, job)) = self.calibrate.running.take() {
                    self.calibrate.result = Some((k, job, *report));
                    self.calibrate.note = None;
                }
                self.draw_calibration();
            }
            FromWorker::CalibrationFailed { epoch, message } if ours(epoch, self) => {
                self.calibrate.running = None;
                self.calibrate.note = Some(format!("Not run: {message}"));
                self.draw_calibration_status();
            }
            _ => {}
        }
    }

    /// The worker died (failed to load, or panicked): the run is lost, the page goes on, and
    /// the next Run starts a new worker.
    fn on_calibration_worker_error(&mut self, error: String) {
        self.calibrate.link = None;
        let lost = if self.calibrate.running.take().is_some() {
            " The run was lost."
        } else {
            ""
        };
        self.calibrate.note = Some(format!(
            "The calibration worker stopped ({error}).{lost} The rest of the page works as before; press Run to start it again."
        ));
        self.draw_calibration_status();
    }

    /// Lane `k`'s vehicle changed: a run for its old vehicle is cancelled, a result for it
    /// goes stale, the checkboxes follow the vehicle's parameters.
    pub(super) fn calibration_lane_changed(&mut self, k: usize) {
        let cancel = self
            .calibrate
            .running
            .as_ref()
            .is_some_and(|(lane, job)| *lane == k && job.vehicle != *self.vehicle(k));
        if cancel {
            self.stop_calibration(&format!(
                "Cancelled: the {} vehicle changed",
                if k == 0 { "first" } else { "second" }
            ));
        }
        self.build_calibrate_free();
        self.draw_calibration_status();
    }

    /// Use this vehicle: the calibrated vehicle into its lane, as an edit.
    pub(super) fn use_calibrated(&mut self) {
        let Some((k, _, report)) = &self.calibrate.result else {
            return;
        };
        let (k, v) = (*k, report.vehicle.clone());
        match self.set_vehicle(k, v) {
            Ok(()) => {
                self.build_vehicle_editors();
                let text = format!(
                    "The calibrated vehicle is in the {} lane ({}); section 5 shows its values, the link and this browser keep it.",
                    if k == 0 { "first" } else { "second" },
                    self.label(k)
                );
                self.calibrate.note = Some(text.clone());
                message(&text);
            }
            Err(e) => {
                self.calibrate.note = Some(format!("The calibrated vehicle was not used: {e}"));
            }
        }
        self.draw_calibration_status();
    }

    /// Status, chart and result.
    fn draw_calibration(&mut self) {
        self.draw_calibration_status();
        self.draw_calibration_chart();
        self.draw_calibration_result();
    }

    fn draw_calibration_status(&self) {
        let c = &self.calibrate;
        let running = c.running.is_some();
        if let Some(b) = by_id::<web_sys::HtmlButtonElement>(ids::CAL_STOP) {
            b.set_disabled(!running);
        }
        if let Some(p) = by_id::<Element>(ids::CAL_PROGRESS) {
            let (done, total) = c.progress.as_ref().map_or((0, 1), |p| {
                (p.generation + p.polish, p.generations + p.polish_max)
            });
            let done = if c.result.is_some() && !running {
                total
            } else {
                done
            };
            let _ = p.set_attribute("max", &total.max(1).to_string());
            let _ = p.set_attribute("value", &done.to_string());
        }
        let stale = c.result.as_ref().is_some_and(|(k, job, r)| {
            job.vehicle != *self.vehicle(*k) && r.vehicle != *self.vehicle(*k)
        });
        if let Some(e) = by_id::<Element>(ids::CAL_RESULT) {
            let _ = e.set_attribute("data-stale", if stale { "true" } else { "false" });
        }
        let mut status = if running {
            format!(
                "Running in a worker: {}.",
                c.progress
                    .as_ref()
                    .map_or("starting".to_string(), progress_text)
            )
        } else if let Some(note) = &c.note {
            note.clone()
        } else if let Some((k, job, r)) = &c.result {
            format!(
                "Done: the {} vehicle fitted to {} over {} at {} km/h, misfit {} (start {}).",
                if *k == 0 { "first" } else { "second" },
                job.record_name,
                job.profile_name,
                sig(job.kmh),
                sig(r.misfit),
                c.progress
                    .as_ref()
                    .map_or("–".into(), |p| sig(p.start_misfit)),
            )
        } else {
            "Not run yet.".to_string()
        };
        if stale {
            status.push_str(" Stale: the lane's vehicle changed since this result was made.");
        }
        set_text(ids::CAL_STATUS, &status);
    }

    fn draw_calibration_chart(&self) {
        let Some(p) = &self.calibrate.progress else {
            return;
        };
        let k = self
            .calibrate
            .running
            .as_ref()
            .map(|r| r.0)
            .or(self.calibrate.result.as_ref().map(|r| r.0))
            .unwrap_or(0);
        let color = if k == 0 { chart::CAR } else { chart::TRUCK };
        let rows = p.overlay.channels.len().max(1) as f64;
        if let Some(c) = canvas(ids::CAL_CHART, 0.22 * rows + 0.1, 240) {
            if let Err(e) = draw_on(&c, |a| chart::draw_calibration(a, &p.overlay, color)) {
                message(&e);
            }
        }
    }

    fn draw_calibration_result(&self) {
        let Some((_, job, r)) = &self.calibrate.result else {
            set_hidden(ids::CAL_RESULT, true);
            return;
        };
        let mut rows = String::new();
        for p in &r.parameters {
            let f = &p.free;
            let change = if f.start != 0.0 {
                format!(" ({:+.1} %)", 100.0 * (p.fitted / f.start - 1.0))
            } else {
                String::new()
            };
            let pinned = if p.pinned {
                format!(
                    "yes (a 10 % change moves the residuals by {})",
                    sig(p.sensitivity_10pct)
                )
            } else {
                "no: not pinned down".to_string()
            };
            let _ = write!(
                rows,
                r#"<tr data-key="{key}"><th scope="row"><code>{key}</code></th><td>{unit}</td><td class="num">{start}</td><td class="num">{lo} … {hi}</td><td class="num cal-fitted">{fitted}{change}{bound}</td><td>{pinned}</td></tr>"#,
                key = dom::escape(&f.key),
                unit = dom::escape(&f.unit),
                start = sig(f.start),
                lo = sig(f.lo),
                hi = sig(f.hi),
                fitted = sig(p.fitted),
                bound = if p.at_bound { " at a bound" } else { "" },
            );
        }
        if let Some(b) = by_id::<Element>(ids::CAL_PARAMS_BODY) {
            b.set_inner_html(&rows);
        }
        let start = self
            .calibrate
            .progress
            .as_ref()
            .map(|p| p.start_misfit)
            .unwrap_or(f64::NAN);
        let fitted = r.targets.first().and_then(|t| t.get("fitted"));
        let offset = fitted
            .and_then(|f| f.get("offset_s"))
            .and_then(serde_json::Value::as_f64);
        let nrmse = fitted
            .and_then(|f| f.get("nrmse"))
            .and_then(serde_json::Value::as_f64);
        set_text(
            ids::CAL_MISFIT,
            &format!(
                "Misfit (mean squared NRMSE over the channels): before {}, after {}. NRMSE before {}, after {}. The front wheel reached the hump at {} s on the record's clock. Seed {}, {} generations of {}, polish up to {}.",
                sig(start),
                sig(r.misfit),
                sig(start.sqrt()),
                nrmse.map_or("–".into(), sig),
                offset.map_or("–".into(), chart::seconds),
                job.seed,
                job.settings.generations,
                job.settings.population,
                job.settings.polish_iterations,
            ),
        );
        let mut notes: String = r
            .warnings
            .iter()
            .map(|s| {
                format!(
                    "<li class=\"warn\"><strong>Warning:</strong> {}</li>",
                    dom::escape(s)
                )
            })
            .collect();
        if r.identifiability.statements.is_empty() {
            notes.push_str("<li>Every free parameter is pinned down by the record.</li>");
        }
        for s in &r.identifiability.statements {
            notes.push_str(&format!("<li>{}</li>", dom::escape(s)));
        }
        if let Some(b) = by_id::<Element>(ids::CAL_NOTES) {
            b.set_inner_html(&notes);
        }
        set_hidden(ids::CAL_RESULT, false);
    }
}

/// "generation 12 of 40, misfit 0.0123" or "polish 30 (at most 150), misfit …".
fn progress_text(p: &CalibrationProgress) -> String {
    match p.phase.as_str() {
        "search" => format!(
            "generation {} of {}, misfit {}",
            p.generation,
            p.generations,
            sig(p.best_misfit)
        ),
        "polish" => format!(
            "polish iteration {} (at most {}), misfit {}",
            p.polish,
            p.polish_max,
            sig(p.best_misfit)
        ),
        _ => format!(
            "done, misfit {}; the report is being made",
            sig(p.best_misfit)
        ),
    }
}
