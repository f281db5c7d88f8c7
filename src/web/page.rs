//! The page's one owner: one [`Page`] behind a thread-local cell, input handlers that edit
//! the design and ask for a frame, and the frame that evaluates and repaints.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::fmt::Write as _;

use plotters::prelude::*;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{
    Element, HtmlCanvasElement, HtmlInputElement, HtmlSelectElement, HtmlTextAreaElement,
};

use super::canvas::FastCanvas;
use super::dom::{self, by_id, set_hidden, set_input, set_text};
use super::ids;
use crate::chart::{self, Figure, History, PlotFrame, ProfileOverlays, SideGeometry, SweepLine};
use crate::design::fields::{field_of, Kind, Value, SETTINGS};
use crate::design::scheduler::{Input, Pending, Scheduler, Work};
use crate::design::{Design, TireFilter, STORAGE_KEY};
use crate::metrics::comfort::{comfort, ComfortReaction, ComfortReport};
use crate::metrics::progressive::{Lane, ProgressiveSweep, Stage, SPEED_TOL_KMH};
use crate::metrics::travel::LinearTravel;
use crate::metrics::{speed_grid, thinned, Evaluator, SpeedSweep};
use crate::model::{Group, Range, Vehicle};
use crate::profile::envelope::envelope_with_step;
use crate::profile::gauge::{self, GaugeReadings, LengthUnit};
use crate::profile::{fit, presets, Profile};
use crate::sim::closed_form::Want;
use crate::sim::piecewise::{simulate_piecewise, PiecewiseOptions, StopReport};
use crate::sim::unilateral::{Contact, TireFlights};
use crate::sim::{probe, Crossing};

mod bench;
mod calibrate;
mod compute;
mod events;
mod export;
mod frame;
mod persist;
mod render;
mod verdict;

use calibrate::*;
use compute::*;
use events::*;
use frame::*;
use persist::*;
use verdict::*;

pub use bench::bench_promise;
pub use render::render_chart_into;

/// Slider bounds of the coefficients, cm (the paper's GA bounds).
const A_MAX_CM: f64 = 20.0;
/// Slider bounds of the length, m: the paper's (0, 6] with 0.3 m as the usable minimum.
const L_MIN_M: f64 = 0.3;
const L_MAX_M: f64 = 6.0;
/// Most Fourier terms the sliders offer.
const MAX_TERMS: usize = 12;
/// The lanes' names in the hooks the page promises (`liftoff-car` is the first lane's lift-off
/// speed, `liftoff-truck` the second's, whatever vehicles they hold).
const HOOK_NAMES: [&str; 2] = ["car", "truck"];
/// Grid step of an enveloped road, m: coarser than the core's 2 mm default so that the
/// general engine's sweeps stay interactive (the filters' sizes are 0.12–0.5 m).
const ENVELOPE_STEP_M: f64 = 0.01;
/// Sweep step when a figure or an option needs a simulated crossing per speed (km/h); such a
/// sweep is filled in over frames (see [`ProgressiveSweep`]).
const COARSE_MTVV_KMH: f64 = 5.0;
const COARSE_ENVELOPED_KMH: f64 = 2.0;

/// What the piecewise engine adds to a crossing: wheel flights (unilateral tires) and the
/// travel limits' report (stops hit, the rider off the seat).
struct Flights {
    airborne: [Vec<bool>; 2],
    tires: [TireFlights; 2],
    /// Unilateral tires were simulated (else the flights are empty by construction).
    unilateral: bool,
    stops: Option<StopReport>,
}

struct GaugeFit {
    readings: GaugeReadings,
    measured: Profile,
    poly: fit::Fit,
    fourier: fit::Fit,
}

struct Page {
    design: Design,
    ev: [Evaluator; 2],
    standard: Option<Profile>,
    ref_sweeps: Vec<(String, [SpeedSweep; 2])>,
    /// What the reference sweeps computed (a figure that needs more recomputes them).
    ref_want: Want,
    sweeps: Option<[SpeedSweep; 2]>,
    liftoff: [Option<f64>; 2],
    crossings: Option<[Crossing; 2]>,
    /// Per lane, the side view's extent over the whole watched crossing, with the
    /// exaggeration it was taken at: what keeps the drawing's scale put while it plays. Taken
    /// once per crossing (cleared when the crossings are), not at every frame of the playback.
    side_extents: std::cell::Cell<Option<(f64, [chart::SideExtent; 2])>>,
    /// Enveloped roads (profile, lead-in m) per vehicle; None: point contact.
    roads: [Option<(Profile, f64)>; 2],
    /// MTVV per sweep speed (m/s²), when that figure is shown.
    mtvv: Option<[Vec<f64>; 2]>,
    /// How the sweep grid was coarsened (shown on the chart), empty when it was not.
    grid_note: String,
    /// The sweep being filled in over frames, for the options that simulate a crossing per
    /// speed (tire enveloping, MTVV); None otherwise.
    progress: Option<ProgressiveSweep>,
    /// The speeds a drag's thinned sweep left out, to be swept and merged in once the design
    /// rests (see [`crate::metrics::thinned`]); None: the sweeps hold the whole grid.
    fill: Option<Vec<f64>>,
    /// What the last point-contact sweep cost per speed, both lanes together, ms (NaN before
    /// the first): the drag's stride is chosen from it.
    sweep_ms_per_speed: f64,
    /// When this frame's evaluation began (dom::now_ms): a sweep in progress stops
    /// [`PROGRESS_BUDGET_MS`] after it.
    work_t0: f64,
    /// Unilateral flights of the watched crossings.
    flights: Option<[Flights; 2]>,
    /// ISO 2631 comfort of the watched crossings.
    comforts: Option<[ComfortReport; 2]>,
    /// The comfort table's cells as last put into the page (row-major, car then truck); empty
    /// until the table is built.
    comfort_cells: Vec<String>,
    gauge: Option<GaugeFit>,
    profile_frame: Option<PlotFrame>,
    dragging: bool,
    terms: usize,
    // Animation.
    anim_t: f64,
    playing: bool,
    last_ts: Option<f64>,
    /// What each frame does (the flags of what changed; see [`Scheduler`]).
    sched: Scheduler,
    /// Per [`View`]: near the viewport (drawn each frame), and not drawn since its data changed.
    near: [bool; 4],
    stale: [bool; 4],
    /// The comfort table (a view of the crossings) is near the viewport.
    comfort_near: bool,
    /// The crossings were not simulated for the current design (their views were all far).
    crossings_stale: bool,
    /// Crossing simulations skipped because their views were far (the benchmark says).
    crossings_skipped: u32,
    /// Per [`View`]: draws skipped because it was far from the viewport (the benchmark says).
    skipped: [u32; 4],
    /// The benchmark asked for every view to be drawn, near or not.
    bench_all_views: bool,
    refs_stale: bool,
    compute_ms: Vec<f64>,
    /// Milliseconds of each part of the recent frames, by name (the benchmark's breakdown).
    phases: Vec<(&'static str, Vec<f64>)>,
    persist_timer: Option<i32>,
    /// The last save to localStorage failed (said once; the link keeps the design).
    storage_failed: bool,
    /// The pending save of the input sections' fields (`design::workspace`).
    workspace_timer: Option<i32>,
    /// The last save of those fields failed (said once).
    workspace_failed: bool,
    /// Per lane: the edited vehicle that picking a preset replaced, until it is restored or
    /// the lane is edited again (nothing the user made is lost to a pick).
    replaced: [Option<crate::design::Lane>; 2],
    /// Per lane: the linear model's travel against the vehicle's limits (built when first
    /// needed after the lane changed).
    travel: [Option<LinearTravel>; 2],
    /// Per lane: the bottoming speeds (seat, front, rear; km/h or None) of the current design,
    /// or None while they are to be computed.
    bottoming: [Option<[Option<f64>; 3]>; 2],
    /// The verdict panel (section 8) is near the viewport.
    verdict_near: bool,
    /// The panel was not drawn since the design changed (it was far).
    verdict_stale: bool,
    /// Per lane: the comfort-limited speed and emergency delay, or None while to be computed.
    verdict_lanes: [Option<Result<crate::design::verdict::LaneVerdict, String>>; 2],
    /// The panel's tables as last put into the page (rules, geometry, sheet).
    verdict_html: [String; 3],
    /// The panel's construction tolerance run (in a worker of its own).
    tolerance: TolerancePanel,
    /// `now_ms()` of the last design change (the panel's tables wait for stillness).
    verdict_changed_ms: f64,
    /// The calibrate section (section 5; its run in a worker of its own).
    calibrate: CalibratePanel,
}

/// A persistent JS callback.
type Callback<A> = RefCell<Option<Closure<dyn FnMut(A)>>>;
/// A persistent JS callback of a timer (no argument).
type TimerCallback = RefCell<Option<Closure<dyn FnMut()>>>;

thread_local! {
    static APP: RefCell<Option<Page>> = const { RefCell::new(None) };
    static FRAME_CB: Callback<f64> = const { RefCell::new(None) };
    static PERSIST_CB: TimerCallback = const { RefCell::new(None) };
    static WORKSPACE_CB: TimerCallback = const { RefCell::new(None) };
}

/// Work handed to the app while it was busy, run in order when it is free.
type Queued = Box<dyn FnOnce(&mut Page)>;

thread_local! {
    static QUEUED: RefCell<VecDeque<Queued>> = const { RefCell::new(VecDeque::new()) };
}

/// Runs `f` on the app if it is mounted and not busy (never re-entrant), then whatever was
/// queued meanwhile ([`on_app`]). None: not mounted, or busy (for a query that cannot wait).
fn with_app<R>(f: impl FnOnce(&mut Page) -> R) -> Option<R> {
    APP.with(|cell| {
        let mut guard = cell.try_borrow_mut().ok()?;
        let app = guard.as_mut()?;
        let r = f(app);
        run_queued(app);
        Some(r)
    })
}

/// Runs `f` on the app now or, when an event arrives while the app is at work (an event that
/// the app's own work dispatched, or a callback of the optimize panel during a frame), as
/// soon as that work ends, in the order they came: a user's action is never dropped and the
/// app is never re-entered. Nothing runs before the app is mounted.
fn on_app(f: impl FnOnce(&mut Page) + 'static) {
    let mut f = Some(f);
    APP.with(|cell| {
        if let Ok(mut guard) = cell.try_borrow_mut() {
            if let (Some(app), Some(f)) = (guard.as_mut(), f.take()) {
                f(app);
                run_queued(app);
            }
        }
    });
    if let Some(f) = f {
        // Busy: queued for the end of the work in hand (`with_app` and `on_app` run it).
        QUEUED.with(|q| q.borrow_mut().push_back(Box::new(f)));
    }
}

/// Runs the work queued while the app was busy, including any queued by it.
fn run_queued(app: &mut Page) {
    while let Some(g) = QUEUED.with(|q| q.borrow_mut().pop_front()) {
        g(app);
    }
}

fn message(text: &str) {
    set_text(ids::MESSAGE, text);
    if let Some(e) = by_id::<Element>(ids::MESSAGE) {
        let class = if text.is_empty() { "" } else { "shown" };
        if e.get_attribute("class").as_deref() != Some(class) {
            let _ = e.set_attribute("class", class);
        }
    }
}

fn fmt_num(v: f64, digits: usize) -> String {
    format!("{v:.digits$}")
}

/// Mounts the app into the page's DOM (index.html).
pub fn mount() -> Result<(), JsValue> {
    let (design, note) = initial_design();
    let app = Page::new(design)?;
    APP.with(|c| *c.borrow_mut() = Some(app));
    FRAME_CB.with(|c| {
        *c.borrow_mut() = Some(Closure::new(|ts: f64| {
            with_app(|app| app.on_frame(ts));
        }))
    });
    PERSIST_CB.with(|c| {
        *c.borrow_mut() = Some(Closure::new(|| {
            with_app(|app| {
                app.persist_timer = None;
                app.persist();
            });
        }))
    });
    WORKSPACE_CB.with(|c| {
        *c.borrow_mut() = Some(Closure::new(|| {
            on_app(|app| {
                app.workspace_timer = None;
                app.save_workspace();
            });
        }))
    });
    build_static_controls();
    build_verdict_controls();
    wire();
    wire_tolerance();
    wire_calibrate();
    wire_workspace();
    observe_canvas_sizes()?;
    observe_views()?;
    let kept = with_app(|app| {
        app.rebuild_sliders();
        app.sync_controls();
        app.sync_verdict_controls();
        app.build_vehicle_editors();
        app.build_calibrate_free();
        let kept = app.restore_workspace();
        app.compute_and_draw();
        kept
    })
    .unwrap_or_default();
    message(format!("{note} {kept}").trim());
    Ok(())
}

/// A copy of the current design (the optimize panel reads the vehicles and settings).
pub(crate) fn current_design() -> Option<Design> {
    with_app(|app| app.design.clone())
}

/// Applies an outcome of the optimize panel: "use this design" puts the profile into the
/// design and the sliders via [`Page::replace_design`]; settings are kept in the design (saved
/// with it, nothing recomputed). Applied at once, or as soon as the page's work in hand ends
/// ([`on_app`]); false only when the page is not mounted.
pub(crate) fn apply_outcome(o: crate::web::optimize::Outcome) -> bool {
    use crate::web::optimize::Outcome;
    if APP.with(|c| c.try_borrow().is_ok_and(|a| a.is_none())) {
        return false;
    }
    on_app(move |app| match o {
        Outcome::UseProfile(profile) => {
            let mut d = app.design.clone();
            d.profile = profile;
            app.replace_design(d);
        }
        Outcome::Settings(s) => {
            app.design.optimize = s;
            app.schedule_persist();
        }
    });
    true
}

impl Page {
    fn new(design: Design) -> Result<Page, JsValue> {
        let ev = [
            Evaluator::new(&design.vehicles.0[0].vehicle).map_err(|e| e.to_string())?,
            Evaluator::new(&design.vehicles.0[1].vehicle).map_err(|e| e.to_string())?,
        ];
        let terms = match &design.profile {
            Profile::Fourier { coefficients_m, .. } => coefficients_m.len().clamp(1, MAX_TERMS),
            _ => 5,
        };
        Ok(Page {
            design,
            ev,
            standard: crate::profile::preset("standard").ok(),
            ref_sweeps: Vec::new(),
            ref_want: Want::Seat,
            sweeps: None,
            liftoff: [None, None],
            crossings: None,
            side_extents: std::cell::Cell::new(None),
            roads: [None, None],
            mtvv: None,
            grid_note: String::new(),
            progress: None,
            fill: None,
            sweep_ms_per_speed: f64::NAN,
            work_t0: 0.0,
            flights: None,
            comforts: None,
            comfort_cells: Vec::new(),
            gauge: None,
            profile_frame: None,
            dragging: false,
            terms,
            anim_t: 0.0,
            playing: false,
            last_ts: None,
            sched: Scheduler::default(),
            // Until the observer reports, every view counts as near.
            near: [true; 4],
            stale: [false; 4],
            skipped: [0; 4],
            comfort_near: true,
            crossings_stale: false,
            crossings_skipped: 0,
            bench_all_views: false,
            refs_stale: true,
            compute_ms: Vec::new(),
            phases: Vec::new(),
            persist_timer: None,
            storage_failed: false,
            workspace_timer: None,
            workspace_failed: false,
            replaced: [None, None],
            travel: [None, None],
            bottoming: [None, None],
            verdict_near: true,
            verdict_stale: true,
            verdict_lanes: [None, None],
            verdict_html: Default::default(),
            tolerance: TolerancePanel::default(),
            calibrate: CalibratePanel::default(),
            verdict_changed_ms: f64::NEG_INFINITY,
        })
    }

    /// Adds one measurement of the part `name` (ms) to the breakdown.
    fn record(&mut self, name: &'static str, ms: f64) {
        match self.phases.iter_mut().find(|(n, _)| *n == name) {
            Some((_, v)) => {
                if v.len() >= 500 {
                    v.remove(0);
                }
                v.push(ms);
            }
            None => self.phases.push((name, vec![ms])),
        }
    }

    /// Runs `f` and records its time under `name`.
    fn timed<R>(&mut self, name: &'static str, f: impl FnOnce(&mut Page) -> R) -> R {
        let t0 = dom::now_ms();
        let r = f(self);
        self.record(name, dom::now_ms() - t0);
        r
    }

    fn vehicle(&self, k: usize) -> &Vehicle {
        &self.design.vehicles.0[k].vehicle
    }

    /// The lane's label in legends, captions and tables: "car", "bus, rear passenger".
    fn label(&self, k: usize) -> String {
        self.design.vehicles.0[k].label()
    }

    /// The lane's name in file columns: "bus", "car_edited" (`_1`, `_2` when both are alike).
    fn column_tag(&self, k: usize) -> String {
        let tag = |i: usize| {
            let l = &self.design.vehicles.0[i];
            let base = l.preset.replace('-', "_");
            if l.edited() {
                format!("{base}_edited")
            } else {
                base
            }
        };
        if tag(0) == tag(1) {
            format!("{}_{}", tag(k), k + 1)
        } else {
            tag(k)
        }
    }

    /// Something changed: evaluate and repaint in the next frame, save soon.
    fn changed(&mut self) {
        if self.sched.changed(dom::now_ms()) {
            request_frame();
        }
        self.schedule_persist();
    }

    /// A slider or the profile drag changed the design: evaluate and repaint at once when this
    /// frame has not done so yet (the result then shows in the frame being made, not the next
    /// one), else in the next frame; either way at most one evaluation per frame.
    fn changed_now(&mut self) {
        let (now, request) = match self.sched.input(dom::now_ms()) {
            Input::ComputeNow { request_frame } => (true, request_frame),
            Input::Deferred { request_frame } => (false, request_frame),
        };
        if now {
            self.compute_and_draw();
        }
        if request {
            request_frame();
        }
        self.schedule_persist();
    }

    /// Asks for a frame (the animation, a view that needs one), unless one is pending.
    fn schedule(&mut self) {
        if self.sched.request_frame() {
            request_frame();
        }
    }
}
