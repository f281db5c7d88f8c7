//! The optimizer's Web Worker: the run goes on in a second thread with a whole core, and the
//! page's thread keeps its frames for the user.
//!
//! One wasm module, two instances. The page starts a module worker from a few lines of script
//! (a `Blob`) that import this module's own wasm-bindgen glue (its URL from `import.meta.url`),
//! posts it the page's compiled `WebAssembly.Module`, and the worker instantiates it with
//! `initSync` and calls [`hump_worker`]. So there is no second build target, nothing more to
//! download and nothing to keep in step: the worker runs exactly the page's code.
//!
//! The protocol ([`ToWorker`], [`FromWorker`]; JS values through serde-wasm-bindgen, which
//! keeps a NaN a NaN and the generator's 128-bit position a `BigInt`):
//!
//! ```text
//! page                                   worker
//! Run { epoch, runner, vehicles }  ───▶  builds the problem, runs slices of SLICE_MS
//!                                  ◀───  Snapshot { epoch, runner }   every SNAPSHOT_MS
//! YieldToInput { ms }              ───▶  computes nothing for ms (the user drags or types)
//! Stop { epoch }                   ───▶  stops after the slice it is in
//!                                  ◀───  Snapshot { epoch, runner }   status Stopped
//! ```
//!
//! The verdict panel's construction tolerance run goes to a worker of its own (the same
//! module again), so an optimizer run and a tolerance run never wait on each other:
//!
//! ```text
//! Tolerance { epoch, job }         ───▶  checks the job, draws samples in slices of SLICE_MS
//!                                  ◀───  ToleranceProgress { epoch, done, total } every SNAPSHOT_MS
//!                                  ◀───  ToleranceDone { epoch, report }   (or ToleranceFailed)
//! StopTolerance { epoch }          ───▶  drops the run after the slice it is in
//! ```
//!
//! The calibrate section's run (issue 13) goes to a third worker, for the same reason:
//!
//! ```text
//! Calibrate { epoch, job }         ───▶  checks the job, steps it in slices of SLICE_MS
//!                                  ◀───  CalibrationProgress { epoch, progress } every SNAPSHOT_MS
//!                                  ◀───  CalibrationDone { epoch, report }   (or CalibrationFailed)
//! StopCalibration { epoch }        ───▶  drops the run after the step it is in
//! ```
//!
//! YieldToInput pauses them as it pauses an optimizer run.
//!
//! A run is the panel's [`SliceRunner`], state and all, so a snapshot is a complete run: the
//! page shows it, "use this design" reads its best, and Resume posts it back as the next `Run`
//! (with a new epoch; snapshots of an older epoch are ignored). Between slices the worker
//! yields to its event loop through a `MessageChannel` (a message, not a timer, so no clamping),
//! which is when it hears Stop and YieldToInput.
//!
//! Why yield to input at all, with a core of its own: on a 2-core machine the page's repaint
//! (its own thread plus the browser's raster threads) and the worker share two cores with
//! everything else, and measured under load a drag during a run took twice as long to show as
//! without one. Paused while the user drags, the worker leaves them the machine; the run goes on
//! at full speed between drags.

use std::cell::RefCell;

use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{
    Blob, BlobPropertyBag, DedicatedWorkerGlobalScope, MessageChannel, MessageEvent, Url, Worker,
    WorkerOptions, WorkerType,
};

use crate::calibrate::{
    CalibrationJob, CalibrationProgress, CalibrationReport, CalibrationStepper,
};
use crate::design::verdict::{ToleranceJob, ToleranceStepper};
use crate::design::Vehicles;
use crate::metrics::Evaluator;
use crate::optim::objective::HumpProblem;
use crate::optim::slices::{RunStatus, SliceRunner};
use crate::verdict::tolerance::ToleranceReport;

/// Time the worker computes before it yields to its event loop (to hear Stop or a pause), ms
/// (at least one generation).
pub const SLICE_MS: f64 = 20.0;

/// Least time between two snapshots, ms: how often the page's charts can change (about 7
/// times a second). A whole snapshot of a 1000-generation run costs about 3 ms to convert
/// there and back, so this keeps that near 1 %.
pub const SNAPSHOT_MS: f64 = 150.0;

/// A message to the worker.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ToWorker {
    /// Run `runner` (status Running) for the `vehicles`; replaces any run the worker has.
    Run {
        /// Tag of this run, echoed in its snapshots.
        epoch: u32,
        /// The run (fresh from [`SliceRunner::start`], or resumed).
        runner: Box<SliceRunner>,
        /// The car and the truck the problem is built for.
        vehicles: Box<Vehicles>,
    },
    /// Stop run `epoch` after the current slice (answered by a last snapshot).
    Stop {
        /// The run to stop.
        epoch: u32,
    },
    /// Start the construction tolerance run `job` (replaces any the worker has).
    Tolerance {
        /// Tag of this run, echoed in its messages.
        epoch: u32,
        /// What the run depends on.
        job: Box<ToleranceJob>,
    },
    /// Drop tolerance run `epoch` after the current slice (nothing more is posted for it).
    StopTolerance {
        /// The run to drop.
        epoch: u32,
    },
    /// Start the calibration `job` (replaces any the worker has).
    Calibrate {
        /// Tag of this run, echoed in its messages.
        epoch: u32,
        /// What the run depends on.
        job: Box<CalibrationJob>,
    },
    /// Drop calibration `epoch` after the current step (nothing more is posted for it).
    StopCalibration {
        /// The run to drop.
        epoch: u32,
    },
    /// The user is dragging or typing: compute nothing for `ms` from now.
    YieldToInput {
        /// How long, ms.
        ms: f64,
    },
}

/// A message from the worker.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FromWorker {
    /// The whole run after a chunk (or after Stop).
    Snapshot {
        /// The run's tag.
        epoch: u32,
        /// The run.
        runner: Box<SliceRunner>,
    },
    /// Run `epoch` could not start (its vehicles or settings were refused).
    Refused {
        /// The run's tag.
        epoch: u32,
        /// Why.
        message: String,
    },
    /// Tolerance run `epoch` has drawn `done` of `total` samples.
    ToleranceProgress {
        /// The run's tag.
        epoch: u32,
        /// Samples drawn.
        done: usize,
        /// Samples of the run.
        total: usize,
    },
    /// Tolerance run `epoch` is finished: its spread.
    ToleranceDone {
        /// The run's tag.
        epoch: u32,
        /// The spread of all its samples.
        report: Box<ToleranceReport>,
    },
    /// Tolerance run `epoch` was refused or failed (why; nothing more comes for it).
    ToleranceFailed {
        /// The run's tag.
        epoch: u32,
        /// Why.
        message: String,
    },
    /// Calibration `epoch`: where it is, with the overlay's histories.
    CalibrationProgress {
        /// The run's tag.
        epoch: u32,
        /// Phase, step, misfits, the best vehicle and the chart's data.
        progress: Box<CalibrationProgress>,
    },
    /// Calibration `epoch` is finished: its report.
    CalibrationDone {
        /// The run's tag.
        epoch: u32,
        /// The calibrated vehicle, the fitted parameters, the identifiability.
        report: Box<CalibrationReport>,
    },
    /// Calibration `epoch` was refused or failed (why; nothing more comes for it).
    CalibrationFailed {
        /// The run's tag.
        epoch: u32,
        /// Why.
        message: String,
    },
}

/// A message as the JS value posted (serde-wasm-bindgen, 64- and 128-bit integers as `BigInt`).
pub fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsValue> {
    let s = serde_wasm_bindgen::Serializer::new().serialize_large_number_types_as_bigints(true);
    value
        .serialize(&s)
        .map_err(|e| JsValue::from_str(&e.to_string()))
}

/// A message back from the JS value received.
pub fn from_js<T: for<'de> Deserialize<'de>>(value: JsValue) -> Result<T, String> {
    serde_wasm_bindgen::from_value(value).map_err(|e| e.to_string())
}

// ---------------------------------------------------------------- the worker's side

struct WorkerRun {
    epoch: u32,
    runner: SliceRunner,
    problem: HumpProblem,
    /// `now_ms()` of the last snapshot posted.
    posted_ms: f64,
}

/// The worker's timer callback.
type TimerCallback = Closure<dyn FnMut()>;

struct WorkerTolerance {
    epoch: u32,
    stepper: ToleranceStepper,
    /// `now_ms()` of the last progress posted.
    posted_ms: f64,
}

struct WorkerCalibration {
    epoch: u32,
    stepper: CalibrationStepper,
    /// `now_ms()` of the last progress posted.
    posted_ms: f64,
}

thread_local! {
    static CALIBRATION: RefCell<Option<WorkerCalibration>> = const { RefCell::new(None) };
}

thread_local! {
    static RUN: RefCell<Option<WorkerRun>> = const { RefCell::new(None) };
    static TOLERANCE: RefCell<Option<WorkerTolerance>> = const { RefCell::new(None) };
    /// The channel whose port 2 pings port 1 to run the next slice.
    static TICK: RefCell<Option<MessageChannel>> = const { RefCell::new(None) };
    /// Until when (`now_ms()`) the worker computes nothing: the user is busy.
    static PAUSED_UNTIL: std::cell::Cell<f64> = const { std::cell::Cell::new(f64::NEG_INFINITY) };
    /// A wake-up timer is set (for the end of a pause).
    static WAKE_PENDING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    static WAKE: RefCell<Option<TimerCallback>> = const { RefCell::new(None) };
}

/// `performance.now()` of whichever global this runs in (window or worker).
fn now_ms() -> f64 {
    js_sys::Reflect::get(&js_sys::global(), &JsValue::from_str("performance"))
        .ok()
        .and_then(|p| p.dyn_into::<web_sys::Performance>().ok())
        .map_or(0.0, |p| p.now())
}

fn scope() -> Option<DedicatedWorkerGlobalScope> {
    js_sys::global().dyn_into().ok()
}

fn post(message: &FromWorker) {
    if let (Some(scope), Ok(value)) = (scope(), to_js(message)) {
        let _ = scope.post_message(&value);
    }
}

fn ping() {
    TICK.with(|t| {
        if let Some(channel) = t.borrow().as_ref() {
            let _ = channel.port2().post_message(&JsValue::NULL);
        }
    });
}

/// The worker's entry point (called by the worker's script once the module is instantiated):
/// listens for [`ToWorker`] messages.
#[wasm_bindgen(js_name = humpWorker)]
pub fn hump_worker() -> Result<(), JsValue> {
    let scope = scope().ok_or("humpWorker runs in a dedicated worker only")?;
    let channel = MessageChannel::new()?;
    let tick = Closure::<dyn FnMut(MessageEvent)>::new(|_: MessageEvent| chunk());
    channel
        .port1()
        .set_onmessage(Some(tick.as_ref().unchecked_ref()));
    tick.forget();
    TICK.with(|t| *t.borrow_mut() = Some(channel));
    WAKE.with(|w| {
        *w.borrow_mut() = Some(Closure::new(|| {
            WAKE_PENDING.with(|p| p.set(false));
            chunk();
        }))
    });
    let on_message = Closure::<dyn FnMut(MessageEvent)>::new(|e: MessageEvent| {
        if let Ok(request) = from_js::<ToWorker>(e.data()) {
            on_request(request);
        }
    });
    scope.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    on_message.forget();
    Ok(())
}

fn on_request(request: ToWorker) {
    match request {
        ToWorker::Run {
            epoch,
            runner,
            vehicles,
        } => {
            let [first, second] = &vehicles.0;
            let problem = Evaluator::new(&first.vehicle)
                .and_then(|a| Ok((a.named(first.name()), Evaluator::new(&second.vehicle)?)))
                .and_then(|(a, b)| {
                    HumpProblem::new(runner.run.problem.clone(), a, b.named(second.name()))
                });
            match problem {
                Ok(problem) => {
                    RUN.with(|r| {
                        *r.borrow_mut() = Some(WorkerRun {
                            epoch,
                            runner: *runner,
                            problem,
                            posted_ms: f64::NEG_INFINITY,
                        })
                    });
                    ping();
                }
                Err(e) => post(&FromWorker::Refused {
                    epoch,
                    message: e.to_string(),
                }),
            }
        }
        ToWorker::Stop { epoch } => RUN.with(|r| {
            if let Some(run) = r.borrow_mut().as_mut().filter(|run| run.epoch == epoch) {
                run.runner.stop();
                post(&FromWorker::Snapshot {
                    epoch,
                    runner: Box::new(run.runner.clone()),
                });
            }
        }),
        ToWorker::Tolerance { epoch, job } => match ToleranceStepper::new(&job) {
            Ok(stepper) => {
                post(&FromWorker::ToleranceProgress {
                    epoch,
                    done: 0,
                    total: stepper.total(),
                });
                TOLERANCE.with(|t| {
                    *t.borrow_mut() = Some(WorkerTolerance {
                        epoch,
                        stepper,
                        posted_ms: now_ms(),
                    })
                });
                ping();
            }
            Err(message) => {
                TOLERANCE.with(|t| *t.borrow_mut() = None);
                post(&FromWorker::ToleranceFailed { epoch, message });
            }
        },
        ToWorker::StopTolerance { epoch } => TOLERANCE.with(|t| {
            let mut t = t.borrow_mut();
            if t.as_ref().is_some_and(|run| run.epoch == epoch) {
                *t = None;
            }
        }),
        ToWorker::Calibrate { epoch, job } => on_calibrate(epoch, &job),
        ToWorker::StopCalibration { epoch } => CALIBRATION.with(|c| {
            let mut c = c.borrow_mut();
            if c.as_ref().is_some_and(|run| run.epoch == epoch) {
                *c = None;
            }
        }),
        ToWorker::YieldToInput { ms } => {
            PAUSED_UNTIL.with(|p| p.set(p.get().max(now_ms() + ms.clamp(0.0, 1000.0))));
        }
    }
}

/// Calls [`chunk`] after `ms` (once: a wake-up already set stands).
fn wake_after(ms: f64) {
    if WAKE_PENDING.with(std::cell::Cell::get) {
        return;
    }
    let global = js_sys::global();
    let set = js_sys::Reflect::get(&global, &JsValue::from_str("setTimeout"))
        .ok()
        .and_then(|f| f.dyn_into::<js_sys::Function>().ok());
    WAKE.with(|w| {
        if let (Some(set), Some(cb)) = (set, w.borrow().as_ref()) {
            if set
                .call2(&global, cb.as_ref(), &JsValue::from_f64(ms.ceil()))
                .is_ok()
            {
                WAKE_PENDING.with(|p| p.set(true));
            }
        }
    });
}

/// One slice of the tolerance run (unless the user is busy), progress when due, the report at
/// the end; whether it goes on.
fn tolerance_slice(paused: bool) -> bool {
    TOLERANCE.with(|t| {
        let mut guard = t.borrow_mut();
        let Some(run) = guard.as_mut() else {
            return false;
        };
        if paused {
            return true;
        }
        if let Err(message) = run.stepper.step(SLICE_MS, &mut now_ms) {
            post(&FromWorker::ToleranceFailed {
                epoch: run.epoch,
                message,
            });
            *guard = None;
            return false;
        }
        let now = now_ms();
        let finished = run.stepper.finished();
        if finished || now - run.posted_ms >= SNAPSHOT_MS {
            run.posted_ms = now;
            post(&FromWorker::ToleranceProgress {
                epoch: run.epoch,
                done: run.stepper.done(),
                total: run.stepper.total(),
            });
        }
        if !finished {
            return true;
        }
        match run.stepper.report() {
            Some(report) => post(&FromWorker::ToleranceDone {
                epoch: run.epoch,
                report: Box::new(report),
            }),
            None => post(&FromWorker::ToleranceFailed {
                epoch: run.epoch,
                message: "the run drew no sample".into(),
            }),
        }
        *guard = None;
        false
    })
}

/// Starts calibration `epoch` (its first progress at once: the start vehicle's histories).
fn on_calibrate(epoch: u32, job: &CalibrationJob) {
    let started = CalibrationStepper::new(job).and_then(|mut stepper| {
        let progress = stepper.progress()?;
        Ok((stepper, progress))
    });
    match started {
        Ok((stepper, progress)) => {
            post(&FromWorker::CalibrationProgress {
                epoch,
                progress: Box::new(progress),
            });
            CALIBRATION.with(|c| {
                *c.borrow_mut() = Some(WorkerCalibration {
                    epoch,
                    stepper,
                    posted_ms: now_ms(),
                })
            });
            ping();
        }
        Err(message) => {
            CALIBRATION.with(|c| *c.borrow_mut() = None);
            post(&FromWorker::CalibrationFailed { epoch, message });
        }
    }
}

/// One slice of the calibration (unless the user is busy), progress when due, the report at
/// the end; whether it goes on.
fn calibration_slice(paused: bool) -> bool {
    CALIBRATION.with(|c| {
        let mut guard = c.borrow_mut();
        let Some(run) = guard.as_mut() else {
            return false;
        };
        if paused {
            return true;
        }
        let stepped = run.stepper.step(SLICE_MS, &mut now_ms);
        let now = now_ms();
        let finished = run.stepper.finished();
        let progress = stepped.and_then(|()| {
            if finished || now - run.posted_ms >= SNAPSHOT_MS {
                run.posted_ms = now;
                run.stepper.progress().map(Some)
            } else {
                Ok(None)
            }
        });
        match progress {
            Err(message) => {
                post(&FromWorker::CalibrationFailed {
                    epoch: run.epoch,
                    message,
                });
                *guard = None;
                return false;
            }
            Ok(Some(p)) => post(&FromWorker::CalibrationProgress {
                epoch: run.epoch,
                progress: Box::new(p),
            }),
            Ok(None) => {}
        }
        if !finished {
            return true;
        }
        match run.stepper.report() {
            Ok(report) => post(&FromWorker::CalibrationDone {
                epoch: run.epoch,
                report: Box::new(report),
            }),
            Err(message) => post(&FromWorker::CalibrationFailed {
                epoch: run.epoch,
                message,
            }),
        }
        *guard = None;
        false
    })
}

/// One slice of each run (unless the user is busy), a snapshot when one is due, and the next
/// slice queued while a run goes on.
fn chunk() {
    let paused_for = PAUSED_UNTIL.with(std::cell::Cell::get) - now_ms();
    let tolerance = tolerance_slice(paused_for > 0.0);
    let calibration = calibration_slice(paused_for > 0.0);
    let run = RUN.with(|r| {
        let mut guard = r.borrow_mut();
        let Some(run) = guard.as_mut() else {
            return false;
        };
        if run.runner.status != RunStatus::Running {
            return false;
        }
        if paused_for > 0.0 {
            return true;
        }
        run.runner.slice(&run.problem, SLICE_MS, &mut now_ms);
        let now = now_ms();
        let running = run.runner.status == RunStatus::Running;
        if !running || now - run.posted_ms >= SNAPSHOT_MS {
            run.posted_ms = now;
            post(&FromWorker::Snapshot {
                epoch: run.epoch,
                runner: Box::new(run.runner.clone()),
            });
        }
        running
    });
    if !(run || tolerance || calibration) {
        return;
    }
    if paused_for > 0.0 {
        wake_after(paused_for);
    } else {
        ping();
    }
}

// ---------------------------------------------------------------- the page's side

#[wasm_bindgen]
extern "C" {
    /// `import.meta` of the wasm-bindgen glue module.
    type ImportMeta;
    #[wasm_bindgen(thread_local_v2, js_namespace = import, js_name = meta)]
    static IMPORT_META: ImportMeta;
    #[wasm_bindgen(method, getter)]
    fn url(this: &ImportMeta) -> String;
}

/// The page's end of the worker.
pub struct WorkerLink {
    worker: Worker,
    _on_message: Closure<dyn FnMut(MessageEvent)>,
    _on_error: Closure<dyn FnMut(web_sys::Event)>,
}

impl WorkerLink {
    /// Starts the worker. `on_message` hears its messages; `on_error` hears that it died
    /// (failed to load, or panicked), with a description.
    pub fn spawn(
        on_message: impl FnMut(FromWorker) + 'static,
        on_error: impl FnMut(String) + 'static,
    ) -> Result<WorkerLink, JsValue> {
        Self::spawn_named("hump optimizer", on_message, on_error)
    }

    /// [`WorkerLink::spawn`] with the worker's `name` (as the browser's tools list it).
    pub fn spawn_named(
        name: &str,
        mut on_message: impl FnMut(FromWorker) + 'static,
        mut on_error: impl FnMut(String) + 'static,
    ) -> Result<WorkerLink, JsValue> {
        let glue = IMPORT_META.with(ImportMeta::url);
        let glue = serde_json::to_string(&glue).map_err(|e| JsValue::from_str(&e.to_string()))?;
        // The first message is the module; after it, humpWorker's listener takes over (both
        // run in one task, so no message can slip in between).
        let script = format!(
            "import {{ initSync, humpWorker }} from {glue};\n\
             self.onmessage = (e) => {{ initSync({{ module: e.data }}); humpWorker(); }};\n"
        );
        let parts = js_sys::Array::of1(&JsValue::from_str(&script));
        let options = BlobPropertyBag::new();
        options.set_type("text/javascript");
        let blob = Blob::new_with_str_sequence_and_options(&parts, &options)?;
        let url = Url::create_object_url_with_blob(&blob)?;
        let worker_options = WorkerOptions::new();
        worker_options.set_type(WorkerType::Module);
        worker_options.set_name(name);
        let worker = Worker::new_with_options(&url, &worker_options);
        // The worker has fetched its script once it runs; the URL may go at once.
        let _ = Url::revoke_object_url(&url);
        let worker = worker?;
        let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |e: MessageEvent| {
            match from_js::<FromWorker>(e.data()) {
                Ok(m) => on_message(m),
                Err(e) => web_sys::console::warn_1(&JsValue::from_str(&format!(
                    "worker: unreadable message: {e}"
                ))),
            }
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        let on_error = Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
            let text = e
                .dyn_ref::<web_sys::ErrorEvent>()
                .map(web_sys::ErrorEvent::message)
                .filter(|m| !m.is_empty())
                .unwrap_or_else(|| "the worker could not start".into());
            on_error(text);
        });
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        worker.post_message(&wasm_bindgen::module())?;
        Ok(WorkerLink {
            worker,
            _on_message: on_message,
            _on_error: on_error,
        })
    }

    /// Posts a message to the worker.
    pub fn send(&self, message: &ToWorker) -> Result<(), JsValue> {
        self.worker.post_message(&to_js(message)?)
    }
}

impl Drop for WorkerLink {
    fn drop(&mut self) {
        self.worker.terminate();
    }
}
