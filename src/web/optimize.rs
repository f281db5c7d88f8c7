//! The optimize panel (issue 4 item 4): the paper's weight cases or custom weights, the
//! paper's GA or differential evolution with their settings, constraints, a seed; Start, Stop,
//! Resume; progress, a convergence chart, the best hump so far beside the standard hump, and
//! "use this design", which puts the result into the sliders.
//!
//! The page stays responsive while a run goes on: the run goes to a Web Worker
//! ([`super::worker`]: the same wasm module instantiated a second time), which computes with a
//! whole core and posts the run back every [`super::worker::SNAPSHOT_MS`]; the page only shows
//! the snapshots. While the user drags or types, the worker pauses ([`YIELD_TO_INPUT_MS`] after
//! the last input event) and the charts are not redrawn, so the page's repaint has the machine.
//! Where a worker cannot start, the page runs the same [`SliceRunner`] itself, one slice per
//! animation frame: [`SliceRunner::slice`] does generations until a time budget (8 ms) is spent
//! (at least one, even when one generation takes longer). The clock (`performance.now()`) is
//! read here only; the optimizer core never reads it.
//!
//! The panel's settings (not a run) are part of the design ([`OptimizeSettings`] in
//! [`crate::design::Design`]), so the link and localStorage keep them: every edit that checks
//! out is stored, a bad one is flagged and the last good value kept.
//!
//! The pure parts live in the core and are tested natively (tests/design.rs): the settings and
//! the form in [`crate::design::optimize`], the time-boxed driver in [`crate::optim::slices`].
//! tests/web_optim.rs checks the worker's messages and a run in a real worker.

use std::cell::RefCell;
use std::fmt::Write as _;

use plotters::prelude::*;
use serde::Serialize;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{HtmlButtonElement, HtmlCanvasElement, HtmlInputElement};

use super::dom::{self, by_id, set_hidden, set_text};
use super::ids;
use super::worker::{FromWorker, ToWorker, WorkerLink};
use crate::chart::convergence::{draw_convergence, Convergence};
use crate::chart::{self, ProfileOverlays};
use crate::design::optimize::{FieldError, OptimizeSettings, PanelInput};
use crate::design::Vehicles;
use crate::metrics::Evaluator;
use crate::optim::ga::GaSettings;
use crate::optim::objective::{HumpProblem, HumpSettings};
use crate::optim::saved::SavedRun;
use crate::optim::slices::{RunStatus, SliceRunner};
use crate::optim::Problem;
use crate::profile::Profile;
use crate::G;

/// Time budget of one slice of generations, ms (half a 60 Hz frame).
pub const SLICE_BUDGET_MS: f64 = 8.0;

/// The panel's canvases: the convergence chart and the best hump so far.
pub const CANVASES: [&str; 2] = ["opt-convergence", "opt-best-chart"];

/// While the user drags or types elsewhere on the page, slices wait this long after the last
/// input event (ms), so the page's own repaint gets the frame (a generation may take longer
/// than a frame).
pub const YIELD_TO_INPUT_MS: f64 = 150.0;

/// "1 min 05 s", "12.3 s".
pub fn fmt_duration(ms: f64) -> String {
    let s = ms.max(0.0) / 1000.0;
    if s < 60.0 {
        format!("{s:.1} s")
    } else {
        let m = (s / 60.0).floor();
        format!("{m:.0} min {:02.0} s", (s - 60.0 * m).floor())
    }
}

/// The Fourier hump of a design vector [a1..aN, L].
pub fn profile_of(x: &[f64]) -> Option<Profile> {
    let (l, a) = x.split_last()?;
    Some(Profile::Fourier {
        coefficients_m: a.to_vec(),
        length_m: *l,
    })
}

// ---------------------------------------------------------------- the page

struct Panel {
    /// The run as the page knows it: its own (slices) or the worker's last snapshot.
    runner: Option<SliceRunner>,
    /// The problem, for slices on this thread.
    problem: Option<HumpProblem>,
    /// The vehicles of the run, for the worker.
    vehicles: Option<Vehicles>,
    frame_pending: bool,
    worker: Engine,
    /// Tag of the run the worker was last given.
    epoch: u32,
    /// Stop was sent for run `epoch`: its running snapshots still in flight show as stopped.
    stop_sent: bool,
    /// A snapshot arrived while the user was busy and the charts have not shown it yet.
    charts_stale: bool,
}

/// Where runs are computed.
enum Engine {
    /// No run has asked for the worker yet.
    NotStarted,
    /// The worker is up.
    Worker(WorkerLink),
    /// The worker could not start or died (why): runs go in slices on the page's thread.
    Page(String),
}

/// The animation-frame callback that runs a slice.
type FrameCallback = Closure<dyn FnMut(f64)>;

/// What the panel asks of the page that hosts it, handed over at [`mount`]: the panel never
/// imports the page (no import circle inside `web`).
#[derive(Clone, Copy)]
pub struct Host {
    /// A copy of the current design (None when the page is not mounted or busy).
    pub design: fn() -> Option<crate::design::Design>,
    /// Applies an outcome of the panel to the design (at once, or when the page's work in hand
    /// ends); false when the page is not mounted.
    pub apply: fn(Outcome) -> bool,
}

/// What the panel changes in the page's design.
#[derive(Clone, Debug)]
pub enum Outcome {
    /// "Use this design": the profile replaces the design's (and the sliders').
    UseProfile(Profile),
    /// The form's settings, kept in the design (saved with it; nothing is recomputed).
    Settings(OptimizeSettings),
}

thread_local! {
    static HOST: std::cell::Cell<Option<Host>> = const { std::cell::Cell::new(None) };
    static PANEL: RefCell<Option<Panel>> = const { RefCell::new(None) };
    static SLICE_CB: RefCell<Option<FrameCallback>> = const { RefCell::new(None) };
    /// `performance.now()` of the last input event or drag on the page.
    static LAST_INPUT_MS: std::cell::Cell<f64> = const { std::cell::Cell::new(f64::NEG_INFINITY) };
    /// `performance.now()` when the worker was last told to pause for input.
    static LAST_YIELD_SENT_MS: std::cell::Cell<f64> = const { std::cell::Cell::new(f64::NEG_INFINITY) };
}

fn note_input() {
    let now = dom::now_ms();
    LAST_INPUT_MS.with(|c| c.set(now));
    // Tell a running worker to pause; once per third of the pause is enough.
    if now - LAST_YIELD_SENT_MS.with(std::cell::Cell::get) > YIELD_TO_INPUT_MS / 3.0 {
        LAST_YIELD_SENT_MS.with(|c| c.set(now));
        with_panel(|p| {
            if let (Engine::Worker(link), Some(r)) = (&p.worker, &p.runner) {
                if r.status == RunStatus::Running {
                    let _ = link.send(&ToWorker::YieldToInput {
                        ms: YIELD_TO_INPUT_MS,
                    });
                }
            }
        });
    }
}

fn with_panel<R>(f: impl FnOnce(&mut Panel) -> R) -> Option<R> {
    PANEL.with(|cell| {
        let mut guard = cell.try_borrow_mut().ok()?;
        guard.as_mut().map(f)
    })
}

const FIELDS: [&str; 13] = [
    "opt-case",
    "opt-algorithm",
    "opt-weights",
    "opt-population",
    "opt-generations",
    "opt-ggap",
    "opt-preci",
    "opt-f",
    "opt-cr",
    "opt-min-length",
    "opt-liftoff-car",
    "opt-liftoff-truck",
    "opt-seed",
];

fn checked(id: &str) -> bool {
    by_id::<HtmlInputElement>(id).is_some_and(|i| i.checked())
}

fn read_input() -> PanelInput {
    let v = |id: &str| dom::input_value(id).unwrap_or_default();
    PanelInput {
        case: dom::select_value("opt-case").unwrap_or_default(),
        custom_weights: v("opt-weights"),
        algorithm: dom::select_value("opt-algorithm").unwrap_or_default(),
        population: v("opt-population"),
        generations: v("opt-generations"),
        ggap: v("opt-ggap"),
        preci: v("opt-preci"),
        f: v("opt-f"),
        cr: v("opt-cr"),
        no_dip: checked("opt-no-dip"),
        envelope: checked("opt-envelope"),
        min_length_m: v("opt-min-length"),
        min_liftoff_car_kmh: v("opt-liftoff-car"),
        min_liftoff_truck_kmh: v("opt-liftoff-truck"),
        seed: v("opt-seed"),
    }
}

fn say(text: &str) {
    set_text("opt-message", text);
    set_hidden("opt-message", text.is_empty());
}

fn show_error(e: &FieldError) {
    for f in FIELDS {
        dom::mark_invalid(f, f == e.field);
    }
    say(&e.message);
}

fn clear_errors() {
    for f in FIELDS {
        dom::mark_invalid(f, false);
    }
    say("");
}

fn set_disabled(id: &str, disabled: bool) {
    if let Some(b) = by_id::<HtmlButtonElement>(id) {
        b.set_disabled(disabled);
    }
}

/// Mounts the panel if the page has it (`<section id="optimize">`).
pub fn mount(host: Host) {
    if by_id::<web_sys::Element>(ids::OPTIMIZE).is_none() {
        return;
    }
    HOST.with(|h| h.set(Some(host)));
    PANEL.with(|c| {
        *c.borrow_mut() = Some(Panel {
            runner: None,
            problem: None,
            vehicles: None,
            frame_pending: false,
            worker: Engine::NotStarted,
            epoch: 0,
            stop_sent: false,
            charts_stale: false,
        })
    });
    SLICE_CB.with(|c| {
        *c.borrow_mut() = Some(Closure::new(|_ts: f64| {
            with_panel(|p| p.on_frame());
        }))
    });
    // The form shows the design's settings (the link's, the stored ones or the defaults).
    fill_form(&host_design().map(|d| d.optimize).unwrap_or_default());
    // Every edit that checks out goes into the design (and so into the link and
    // localStorage); a committed edit that does not is flagged and the last good value kept.
    dom::listen_id(ids::OPTIMIZE, "input", |_| store_form(false));
    dom::listen_id(ids::OPTIMIZE, "change", |_| store_form(true));
    if let Some(doc) = dom::document() {
        dom::listen(&doc, "input", |_| note_input());
        dom::listen(&doc, "pointermove", |e| {
            if e.dyn_ref::<web_sys::MouseEvent>()
                .is_some_and(|m| m.buttons() != 0)
            {
                note_input();
            }
        });
    }
    dom::listen_id("opt-case", "change", |_| on_form_change());
    dom::listen_id("opt-algorithm", "change", |_| on_form_change());
    dom::listen_id("opt-start", "click", |_| {
        with_panel(|p| p.start());
    });
    dom::listen_id("opt-stop", "click", |_| {
        with_panel(|p| p.stop());
    });
    dom::listen_id("opt-resume", "click", |_| {
        with_panel(|p| p.resume());
    });
    dom::listen_id("opt-use", "click", |_| {
        let best = with_panel(|p| p.runner.as_ref().and_then(|r| r.best())).flatten();
        match best.and_then(|b| profile_of(&b.x)) {
            Some(profile) => {
                if host_apply(Outcome::UseProfile(profile)) {
                    say("");
                    if let Some(e) = by_id::<web_sys::Element>("shape") {
                        e.scroll_into_view();
                    }
                } else {
                    say("The page is not running (it failed to start): reload it.");
                }
            }
            None => say("No result yet: start a run first."),
        }
    });
    on_form_change();
    with_panel(|p| p.draw());
}

/// The host page's current design.
fn host_design() -> Option<crate::design::Design> {
    HOST.with(std::cell::Cell::get).and_then(|h| (h.design)())
}

/// Applies `o` to the host page's design; false when there is no host or it is not mounted.
fn host_apply(o: Outcome) -> bool {
    HOST.with(std::cell::Cell::get)
        .is_some_and(|h| (h.apply)(o))
}

/// Puts `s` into the form (the design was loaded, imported or reset).
pub(crate) fn show_settings(s: &OptimizeSettings) {
    if by_id::<web_sys::Element>(ids::OPTIMIZE).is_none() {
        return;
    }
    fill_form(s);
}

fn fill_form(s: &OptimizeSettings) {
    let form = PanelInput::from(s);
    for (id, value) in [("opt-case", &form.case), ("opt-algorithm", &form.algorithm)] {
        if let Some(sel) = by_id::<web_sys::HtmlSelectElement>(id) {
            sel.set_value(value);
        }
    }
    for (id, value) in [
        ("opt-weights", &form.custom_weights),
        ("opt-population", &form.population),
        ("opt-generations", &form.generations),
        ("opt-ggap", &form.ggap),
        ("opt-preci", &form.preci),
        ("opt-f", &form.f),
        ("opt-cr", &form.cr),
        ("opt-min-length", &form.min_length_m),
        ("opt-liftoff-car", &form.min_liftoff_car_kmh),
        ("opt-liftoff-truck", &form.min_liftoff_truck_kmh),
        ("opt-seed", &form.seed),
    ] {
        dom::set_input(id, value);
    }
    for (id, on) in [("opt-no-dip", form.no_dip), ("opt-envelope", form.envelope)] {
        if let Some(cb) = by_id::<HtmlInputElement>(id) {
            cb.set_checked(on);
        }
    }
    on_form_change();
}

/// Reads the form into the design's optimizer settings when it checks out. `committed`: the
/// edit is finished (a change event), so a bad value is flagged beside the panel.
fn store_form(committed: bool) {
    let Some(last) = host_design().map(|d| d.optimize) else {
        return;
    };
    match read_input().settings(Some(&last)) {
        Ok(s) => {
            if FIELDS.iter().any(|f| {
                by_id::<web_sys::Element>(f)
                    .is_some_and(|e| e.get_attribute("aria-invalid").is_some())
            }) {
                clear_errors();
            }
            if s != last {
                host_apply(Outcome::Settings(s));
            }
        }
        Err(e) => {
            if committed {
                show_error(&FieldError {
                    message: format!("{}; the last good settings are kept.", e.message),
                    ..e
                });
            }
        }
    }
}

fn on_form_change() {
    let custom = dom::select_value("opt-case").as_deref() == Some("custom");
    set_hidden("opt-weights-box", !custom);
    let de = dom::select_value("opt-algorithm").as_deref() == Some("de");
    set_hidden("opt-ga-fields", de);
    set_hidden("opt-de-fields", !de);
    clear_errors();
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

fn draw_seed() -> Result<u64, String> {
    // Nine digits: short enough to type in again, and a run is repeatable from any seed.
    getrandom::u64()
        .map(|s| s % 1_000_000_000)
        .map_err(|e| format!("cannot draw a seed: {e}"))
}

/// A canvas sized to its displayed width (height from `aspect`, at least `min_h`).
fn sized_canvas(id: &str, aspect: f64, min_h: u32) -> Option<HtmlCanvasElement> {
    let c = by_id::<HtmlCanvasElement>(id)?;
    // (These two are not watched by the page's ResizeObserver and redraw at most every
    // 150 ms, so the live width is read.)
    dom::fit_canvas(&c, c.client_width(), aspect, min_h);
    Some(c)
}

impl Panel {
    fn start(&mut self) {
        let input = read_input();
        let Some(design) = host_design() else {
            say("The page is busy; try again.");
            return;
        };
        let s = &design.settings;
        let plan = match input.plan(s.design_kmh, s.desired_g * G) {
            Ok(p) => p,
            Err(e) => {
                show_error(&e);
                return;
            }
        };
        clear_errors();
        let seed = match plan.seed.map_or_else(draw_seed, Ok) {
            Ok(s) => s,
            Err(e) => {
                say(&e);
                return;
            }
        };
        let built = (|| -> Result<(HumpProblem, SliceRunner), String> {
            let lanes = &design.vehicles.0;
            let car = Evaluator::new(&lanes[0].vehicle)
                .map_err(|e| e.to_string())?
                .named(lanes[0].name());
            let truck = Evaluator::new(&lanes[1].vehicle)
                .map_err(|e| e.to_string())?
                .named(lanes[1].name());
            let problem =
                HumpProblem::new(plan.problem.clone(), car, truck).map_err(|e| e.to_string())?;
            let runner = SliceRunner::start(&plan.problem, &plan.optimizer, &problem, seed)?;
            Ok((problem, runner))
        })();
        match built {
            Ok((problem, runner)) => {
                set_text(
                    "opt-seed-used",
                    &format!("Seed {seed} — type it into Seed to repeat this run."),
                );
                self.problem = Some(problem);
                self.runner = Some(runner);
                self.vehicles = Some(design.vehicles.clone());
                self.launch();
            }
            Err(e) => say(&format!("The run could not start: {e}")),
        }
        self.draw();
    }

    fn stop(&mut self) {
        if let Some(r) = &mut self.runner {
            r.stop();
        }
        if let Engine::Worker(link) = &self.worker {
            if link.send(&ToWorker::Stop { epoch: self.epoch }).is_ok() {
                self.stop_sent = true;
            }
        }
        self.draw();
    }

    fn resume(&mut self) {
        let input = read_input();
        let limit = match input.generation_limit() {
            Ok(v) => v,
            Err(e) => {
                show_error(&e);
                return;
            }
        };
        if let Some(r) = &mut self.runner {
            clear_errors();
            match r.resume(Some(limit)) {
                Ok(()) => self.launch(),
                Err(e) => say(&format!("Cannot resume: {e}.")),
            }
        }
        self.draw();
    }

    /// Hands the (running) run to the worker, starting it on first use; where there is no
    /// worker, runs it in slices here.
    fn launch(&mut self) {
        if matches!(self.worker, Engine::NotStarted) {
            self.worker = match WorkerLink::spawn(
                |m| {
                    with_panel(|p| p.on_worker_message(m));
                },
                |e| {
                    with_panel(|p| p.on_worker_error(e));
                },
            ) {
                Ok(link) => Engine::Worker(link),
                Err(e) => Engine::Page(js_text(&e)),
            };
        }
        let (Some(runner), Some(vehicles)) = (&self.runner, &self.vehicles) else {
            return;
        };
        if runner.status != RunStatus::Running {
            return;
        }
        if let Engine::Worker(link) = &self.worker {
            let epoch = self.epoch.wrapping_add(1);
            let sent = link.send(&ToWorker::Run {
                epoch,
                runner: Box::new(runner.clone()),
                vehicles: Box::new(vehicles.clone()),
            });
            match sent {
                Ok(()) => {
                    self.epoch = epoch;
                    self.stop_sent = false;
                    return;
                }
                Err(e) => self.worker = Engine::Page(js_text(&e)),
            }
        }
        self.schedule();
    }

    fn on_worker_message(&mut self, message: FromWorker) {
        match message {
            FromWorker::Snapshot { epoch, mut runner } if epoch == self.epoch => {
                if self.stop_sent && runner.status == RunStatus::Running {
                    runner.stop();
                }
                if let RunStatus::Failed(e) = &runner.status {
                    say(&format!("The run stopped: {e}"));
                }
                let running = runner.status == RunStatus::Running;
                self.runner = Some(*runner);
                let busy =
                    dom::now_ms() - LAST_INPUT_MS.with(std::cell::Cell::get) < YIELD_TO_INPUT_MS;
                if running && busy {
                    // The user is dragging or typing: the status line only; the charts at the
                    // next snapshot.
                    self.charts_stale = true;
                    self.draw_controls();
                } else {
                    self.draw();
                }
            }
            FromWorker::Refused { epoch, message } if epoch == self.epoch => {
                if let Some(r) = &mut self.runner {
                    r.status = RunStatus::Failed(message.clone());
                }
                say(&format!("The run could not start: {message}"));
                self.draw();
            }
            // A run that has been replaced.
            _ => {}
        }
    }

    /// The worker died: the run goes on here from its last snapshot.
    fn on_worker_error(&mut self, error: String) {
        self.worker = Engine::Page(error.clone());
        if let Some(r) = &mut self.runner {
            if self.stop_sent && r.status == RunStatus::Running {
                r.stop();
            }
            if r.status == RunStatus::Running {
                say(&format!(
                    "The optimizer's worker stopped ({error}); the run goes on in the page, \
                     more slowly."
                ));
                self.schedule();
            }
        }
        self.draw();
    }

    fn schedule(&mut self) {
        if self.frame_pending {
            return;
        }
        SLICE_CB.with(|c| {
            if let (Some(cb), Some(w)) = (c.borrow().as_ref(), dom::window()) {
                if w.request_animation_frame(cb.as_ref().unchecked_ref())
                    .is_ok()
                {
                    self.frame_pending = true;
                }
            }
        });
    }

    fn on_frame(&mut self) {
        self.frame_pending = false;
        let (Some(r), Some(p)) = (&mut self.runner, &self.problem) else {
            return;
        };
        if dom::now_ms() - LAST_INPUT_MS.with(std::cell::Cell::get) < YIELD_TO_INPUT_MS {
            // The user is dragging or typing: leave this frame to the page's repaint.
            self.schedule();
            return;
        }
        r.slice(p, SLICE_BUDGET_MS, &mut dom::now_ms);
        let running = r.status == RunStatus::Running;
        if let RunStatus::Failed(e) = &r.status {
            say(&format!("The run stopped: {e}"));
        }
        self.draw();
        if running {
            self.schedule();
        }
    }

    fn draw(&mut self) {
        self.draw_controls();
        self.charts_stale = false;
        if let Err(e) = self.draw_charts() {
            say(&format!("Drawing failed: {e}"));
        }
    }

    /// The buttons, the progress bar and the status lines (not the charts).
    fn draw_controls(&self) {
        let runner = self.runner.as_ref();
        let status = runner.map(|r| r.status.clone());
        set_disabled("opt-stop", status != Some(RunStatus::Running));
        set_disabled(
            "opt-resume",
            !matches!(status, Some(RunStatus::Stopped | RunStatus::Finished)),
        );
        set_disabled("opt-use", runner.and_then(|r| r.best()).is_none());
        if let Some(status) = by_id::<web_sys::HtmlElement>("opt-status") {
            let (engine, why) = match &self.worker {
                Engine::Worker(_) => ("worker", ""),
                Engine::NotStarted => ("page", ""),
                Engine::Page(why) => ("page", why.as_str()),
            };
            let _ = status.dataset().set("engine", engine);
            // Why the worker is not used, for whoever inspects the page.
            let _ = status.dataset().set("workerError", why);
        }
        self.draw_progress();
    }

    fn draw_progress(&self) {
        let Some(r) = &self.runner else {
            set_text("opt-status", "No run yet.");
            return;
        };
        let p = r.progress();
        if let Some(bar) = by_id::<web_sys::Element>("opt-progress") {
            let _ = bar.set_attribute("max", &p.max_generation.max(1).to_string());
            let _ = bar.set_attribute("value", &p.generation.to_string());
        }
        let state = match &r.status {
            RunStatus::Running => "running",
            RunStatus::Stopped => "stopped",
            RunStatus::Finished => "finished",
            RunStatus::Failed(_) => "failed",
        };
        let mut text = format!(
            "{} — generation {} of {}, {} evaluations, {} elapsed",
            state,
            p.generation,
            p.max_generation,
            p.evaluations,
            fmt_duration(p.elapsed_ms)
        );
        if r.status == RunStatus::Running {
            if let Some(left) = p.remaining_ms {
                let _ = write!(text, ", about {} left", fmt_duration(left));
            }
        }
        set_text("opt-status", &text);
        if let Some(b) = r.best() {
            let n = b.x.len().saturating_sub(1);
            let mut t = String::from("Best: ");
            for (i, a) in b.x[..n].iter().enumerate() {
                let _ = write!(t, "a{} = {:+.2} cm, ", i + 1, 100.0 * a);
            }
            let _ = write!(t, "L = {:.2} m; f = {:.4} m/s²", b.x[n], b.objective);
            if b.violation > 0.0 {
                let _ = write!(
                    t,
                    " — still violates the constraints (violation {:.3})",
                    b.violation
                );
            }
            set_text("opt-best", &t);
        } else {
            set_text("opt-best", "");
        }
    }

    fn draw_charts(&self) -> Result<(), String> {
        let history = self.runner.as_ref().map_or(&[][..], |r| r.history());
        let max_generation = self
            .runner
            .as_ref()
            .map_or(100, SliceRunner::max_generations);
        if let Some(c) = sized_canvas(CANVASES[0], 0.55, 220) {
            let backend = super::canvas::FastCanvas::new(c).ok_or("canvas has no 2D context")?;
            draw_convergence(
                &backend.into_drawing_area(),
                &Convergence {
                    history,
                    max_generation,
                    unit: "m/s²",
                },
            )
            .map_err(|e| e.to_string())?;
        }
        if let Some(c) = sized_canvas(CANVASES[1], 0.55, 220) {
            let mut overlays = ProfileOverlays::default();
            if let Ok(s) = crate::profile::preset("standard") {
                overlays.references.push(("standard hump".into(), s));
            }
            let best = self
                .runner
                .as_ref()
                .and_then(|r| r.best())
                .and_then(|b| profile_of(&b.x));
            let (profile, title) = match best {
                Some(p) => (p, "Best hump so far"),
                None => match overlays.references.pop() {
                    Some((_, s)) => (s, "Standard hump (no run yet)"),
                    None => return Ok(()),
                },
            };
            let mut ch = chart::profile_chart(&profile, &overlays);
            ch.title = title.into();
            let backend = super::canvas::FastCanvas::new(c).ok_or("canvas has no 2D context")?;
            chart::draw_xy(&backend.into_drawing_area(), &ch).map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------- the benchmark hook

/// What [`bench_ga`] measured: the paper-size GA run (or `generations` of it) computed straight
/// through on the calling thread, as `cargo bench --bench ga` does natively.
#[derive(Clone, Debug, Serialize)]
pub struct GaBenchReport {
    /// The generation limit (the paper: 1000).
    pub generations: usize,
    /// Objective evaluations done (NIND + generations × 27 for the paper's settings).
    pub evaluations: usize,
    /// Wall time of the run, s.
    pub seconds: f64,
    /// Evaluations per second of the run.
    pub evaluations_per_s: f64,
    /// One objective evaluation (20 speeds × 2 vehicles) of a fixed design, µs (mean of 200).
    pub evaluation_us: f64,
    /// The best objective found, m/s².
    pub best_objective: f64,
    /// One snapshot of the finished run as the worker posts it: converted to a JS value and
    /// back (the worker does the one, the page the other, every worker::SNAPSHOT_MS), ms (mean of 10).
    pub snapshot_ms: f64,
}

/// The benchmark behind `window.humpBenchGa(generations)`: the paper's GA (NIND 30, GGAP 0.9,
/// PRECI 24, Case I, preset car and truck, 20 speeds, seed 1) for `generations` generations,
/// computed in one go on this thread (it blocks the page: a measurement, not a feature), timed
/// with `performance.now()`.
pub fn bench_ga(generations: usize) -> Result<GaBenchReport, String> {
    use crate::model::Vehicle;
    use crate::optim::ga::Ga;
    use crate::optim::{run, Solver};
    let car = Evaluator::new(&Vehicle::preset("car").map_err(|e| e.to_string())?)
        .map_err(|e| e.to_string())?;
    let truck = Evaluator::new(&Vehicle::preset("truck").map_err(|e| e.to_string())?)
        .map_err(|e| e.to_string())?;
    let problem =
        HumpProblem::new(HumpSettings::default(), car, truck).map_err(|e| e.to_string())?;
    let x = [0.075, 0.0, 0.0, 0.0, 0.0, 4.0];
    let m = 200;
    let t = dom::now_ms();
    for _ in 0..m {
        problem.evaluate(&x).map_err(|e| e.to_string())?;
    }
    let evaluation_us = (dom::now_ms() - t) * 1e3 / f64::from(m);
    let ga = Ga::new(GaSettings {
        maxgen: generations,
        ..GaSettings::default()
    })
    .map_err(|e| e.to_string())?;
    let t = dom::now_ms();
    let state = ga.init(&problem, 1).map_err(|e| e.to_string())?;
    let state = run(&ga, &problem, state, &mut []).map_err(|e| e.to_string())?;
    let seconds = (dom::now_ms() - t) / 1e3;
    let best_objective = ga.best(&state).objective;
    let evaluations = state.evaluations;
    let runner = SliceRunner::from_run(SavedRun {
        version: 1,
        problem: HumpSettings::default(),
        vehicles: None,
        run: crate::optim::saved::RunState::Ga {
            settings: GaSettings {
                maxgen: generations,
                ..GaSettings::default()
            },
            state,
        },
    });
    let message = super::worker::FromWorker::Snapshot {
        epoch: 0,
        runner: Box::new(runner),
    };
    let t = dom::now_ms();
    for _ in 0..10 {
        let value = super::worker::to_js(&message).map_err(|e| js_text(&e))?;
        super::worker::from_js::<super::worker::FromWorker>(value)?;
    }
    let snapshot_ms = (dom::now_ms() - t) / 10.0;
    Ok(GaBenchReport {
        generations,
        evaluations,
        seconds,
        evaluations_per_s: evaluations as f64 / seconds,
        evaluation_us,
        best_objective,
        snapshot_ms,
    })
}
