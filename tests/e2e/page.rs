//! The checks, in order, against the page's promised hooks:
//!
//! | hook | kind |
//! | --- | --- |
//! | `a1`…`a5` (cm), `length` (m) | `<input type=range>` |
//! | `preset` | `<select>` whose option values are the core preset names |
//! | `gauge-text`, `gauge-apply` | `<textarea>` and a button |
//! | `speed` (km/h) | `<input type=number>` |
//! | `profile-chart`, `sweep-chart`, `animation` | `<canvas>` |
//! | `liftoff-car`, `liftoff-truck` | text: lift-off speed in km/h, or `none` |
//! | `message` | where errors appear |
//! | `coeff-chart` | `<canvas>`; `data-plot` (plotting area, CSS px), `data-range-cm` |
//! | `opt-algorithm`, `opt-generations` | the optimize panel's `<select>` and number input |
//! | `lane0-preset`, `lane1-preset` | `<select>`s of the vehicle presets (`hump vehicle --list`) |
//! | `lane0-title`, `lane1-title`, `lane0-rider`, … | text: the lane's vehicle and rider |
//! | `lane1-restore`, `lane1-k_sf` … | the restore button, the editor's inputs `lane{k}-{key}` |
//! | `<body data-ready="true">` | the module started |
//!
//! Each check is recorded on its own and the run goes on after a failure (only a page that
//! never becomes ready stops it), so one run names every failing check. Charts are compared by
//! `canvas.toDataURL()`.

use std::path::Path;
use std::time::Duration;

use serde_json::{json, Value};

use crate::say;
use crate::support::{Browser, Step, MAX_WAIT};

mod a11y;
mod calibrate;
mod csp;
mod hostile;
mod reentry;
mod workers;

/// The range inputs of the design.
const RANGES: [&str; 6] = ["a1", "a2", "a3", "a4", "a5", "length"];

/// The core's preset names (`hump::profile::presets`), the `preset` select's option values.
const PRESETS: [&str; 10] = [
    "standard",
    "case1",
    "case2",
    "case3",
    "round-top",
    "watts",
    "seminole",
    "speed-table",
    "short-bump",
    "parabolic",
];

/// Runs every check; returns one line per failed check (empty: all passed).
pub async fn run(dist: &Path) -> Vec<String> {
    let browser = match Browser::start(dist).await {
        Ok(browser) => browser,
        Err(error) => return vec![format!("start: {error}")],
    };
    let mut run = Run {
        browser: &browser,
        failures: Vec::new(),
    };
    run.all().await;
    let failures = run.failures;
    browser.close().await;
    failures
}

struct Run<'a> {
    browser: &'a Browser,
    failures: Vec<String>,
}

impl Run<'_> {
    async fn all(&mut self) {
        let ready = self.browser.open().await;
        let ready_ok = ready.is_ok();
        self.record("page loads and sets body[data-ready=true]", ready)
            .await;
        if !ready_ok {
            say(&format!(
                "e2e: the other checks need a ready page: not run. chromedriver log:\n{}",
                self.browser.driver_log()
            ));
            return;
        }
        self.shot("01-ready").await;
        let hooks = self.hooks().await;
        self.record("the promised hooks exist", hooks).await;
        let options = self.preset_options().await;
        self.record("preset options are the core preset names", options)
            .await;
        let liftoff = self.liftoff_format().await;
        self.record("liftoff-car/-truck read as a number or `none`", liftoff)
            .await;
        let a1 = self.a1_moves_views().await;
        self.record(
            "moving a1 changes the lift-off speeds and the sweep chart",
            a1,
        )
        .await;
        let preset = self.preset_changes_views().await;
        self.record(
            "picking a preset changes the lift-off speeds and the profile chart",
            preset,
        )
        .await;
        let gauge = self.gauge_fit_shown().await;
        self.record(
            "gauge readings + gauge-apply: fit drawn, no error in #message",
            gauge,
        )
        .await;
        let garbage = self.garbage_rejected().await;
        self.record(
            "garbage readings: error in #message, design and lift-off unchanged",
            garbage,
        )
        .await;
        let reload = self.reload_restores().await;
        self.record("a reload restores the design", reload).await;
        let bars = self.bar_drag_moves_a1().await;
        self.record(
            "dragging bar a1 of coeff-chart sets a1, its number box and the profile chart",
            bars,
        )
        .await;
        self.shot("06-bars").await;
        let optimizer = self.optimizer_settings_kept().await;
        self.record("the optimize panel's settings survive a reload", optimizer)
            .await;
        let worker = self.optimizer_in_a_worker().await;
        self.record(
            "the optimizer runs in a worker: the page repaints during a run, Stop/Resume gives \
             the uninterrupted result, \"use this design\" sets the sliders",
            worker,
        )
        .await;
        self.shot("07-optimized").await;
        let fallback = self.optimizer_without_a_worker().await;
        self.record(
            "without Web Workers the optimizer runs in slices on the page and gives the \
             worker's result",
            fallback,
        )
        .await;
        let lanes = self.lanes_pick_any_vehicle().await;
        self.record(
            "each lane picks any preset: the lift-off speed, sweep chart and names follow; an \
             edited vehicle a pick replaced can be restored; a reload keeps the lanes; an old \
             link's truck loads as truck-estimate, unchanged",
            lanes,
        )
        .await;
        self.shot("08-lanes").await;
        let travel = self.travel_limits_shown().await;
        self.record(
            "travel limits: the bottoming speeds read as speeds or `none`, on the linear model's \
             travel by default and with the stops when switched on; the watched crossing \
             reports its stops",
            travel,
        )
        .await;
        self.shot("09-travel").await;
        let views = self.views_follow_the_viewport().await;
        self.record(
            "a far canvas is hidden and is shown when scrolled to; an enveloped sweep fills in \
             over frames to its whole grid",
            views,
        )
        .await;
        let verdict = self.verdict_panel().await;
        self.record(
            "the verdict panel shows the UK badges (pass/fail with values) for the default \
             design, follows a coefficient, gives the comfort-limited speeds, and a reload keeps \
             the chosen rule sets",
            verdict,
        )
        .await;
        let tolerance = self.verdict_tolerance().await;
        self.record(
            "the construction tolerance runs in its worker with progress, is cancelled by an \
             edit, gives P5/P50/P95 and pass rates, and is marked stale after an edit",
            tolerance,
        )
        .await;
        let calibrate = self.calibrate_section().await;
        self.record(
            "the calibrate section: a CSV without t_s is refused with the core's message and the \
             text kept; a synthetic record runs in its worker with progress, draws the overlay \
             and the before/after table, and \"Use this vehicle\" puts the fitted k_sf into the \
             first lane; an edit of the lane cancels a run",
            calibrate,
        )
        .await;
        let reentry = self.reentrant_input_is_kept().await;
        self.record(
            "an input that arrives while the page is at work runs when that work ends (not \
             dropped)",
            reentry,
        )
        .await;
        let storage = self.storage_refuses().await;
        self.record(
            "localStorage that refuses to save: said once, the link keeps the design, said again \
             when saving works",
            storage,
        )
        .await;
        let links = self.megabyte_links().await;
        self.record(
            "a link of a megabyte: garbage refused with a message (the saved design shown), a \
             valid one loads",
            links,
        )
        .await;
        let paste = self.ten_megabyte_paste().await;
        self.record(
            "a 10 MB paste of readings: refused with a message naming the limit, design unchanged",
            paste,
        )
        .await;
        let throws = self.storage_throws_at_start().await;
        self.record(
            "localStorage that throws from the page's first line: the page starts with the \
             link's design (or the default, saying why), edits work and stay in the link",
            throws,
        )
        .await;
        let burst = self.burst_during_a_run().await;
        self.record(
            "250 a1 inputs, one every 6 ms or as fast as the frames allow, while the optimizer \
             runs: frames keep coming, the last input wins and is kept, the run finishes in its \
             worker",
            burst,
        )
        .await;
        let dying = self.workers_die_mid_run().await;
        self.record(
            "workers killed mid-run: the optimizer's run goes on in the page to the \
             uninterrupted result; the tolerance run says it was lost and runs again in a new \
             worker; the design is untouched",
            dying,
        )
        .await;
        let csp = self.content_security_policy().await;
        self.record(
            "the page runs under its Content-Security-Policy: no inline script, nothing refused \
             over the whole run (the optimizer's worker included)",
            csp,
        )
        .await;
        let a11y = self.accessibility().await;
        self.record(
            "axe-core finds no serious or critical accessibility violation with every panel open",
            a11y,
        )
        .await;
        self.shot("99-final").await;
    }

    /// Section 8: after "Start again" (the default design) the UK rows read a value, a limit
    /// and a pass/fail badge in words (once they show the design's length and height, those of
    /// section 1: a panel far from the viewport shows what it last drew until it comes near); a1 at 15 cm makes `height-max` fail with the new value;
    /// the comfort-limited speeds come (a number in km/h or "over 150 km/h", not "…"); ticking
    /// `nl-30` adds its rows and survives a reload. Screenshots at 1280 px and 420 px wide.
    async fn verdict_panel(&self) -> Step {
        let rows =
            "const rows = [...document.querySelectorAll('#verdict-rules-body tr[data-set]')];\
                    return rows.map(r => [r.dataset.set, r.dataset.rule, r.dataset.passed,\
                      r.cells[2].textContent, r.cells[4].textContent]);";
        let uk_ok = format!(
            "const got = (() => {{ {rows} }})();\
             const uk = got.filter(r => r[0] === 'uk');\
             const len = (+document.getElementById('length').value).toFixed(2) + ' m';\
             const cm = document.getElementById('stat-height').textContent.trim();\
             const fresh = uk.some(r => r[1] === 'length-min' && r[3] === len)\
               && uk.some(r => r[1] === 'height-max'\
                 && (parseFloat(r[3]) / 10).toFixed(1) + ' cm' === cm);\
             const ok = fresh && uk.length === 4 && uk.every(r => /^-?[0-9.]+ (mm|m|%)$/.test(r[3])\
               && /(pass|fail)$/.test(r[4]) && (r[2] === 'true') === r[4].endsWith('pass'));\
             return ok ? got : null;"
        );
        self.click("reset-all").await?;
        self.settle().await?;
        self.browser
            .js(
                "scroll to the verdict",
                "document.getElementById('verdict').scrollIntoView();",
                vec![],
            )
            .await?;
        let mut problems = Vec::new();
        let before = self
            .browser
            .wait_until("the UK badges", &uk_ok, vec![], MAX_WAIT)
            .await?;
        say(&format!("e2e:       verdict, default design: {before}"));
        if before.as_array().is_some_and(|r| {
            r.iter()
                .any(|row| row[2] != json!("true") && row[0] == json!("uk"))
        }) {
            problems.push(format!("the default design fails a UK rule: {before}"));
        }
        let comfort = "const t = id => document.getElementById(id).textContent.trim();\
                       const ok = s => /^[0-9.]+ km\\/h$/.test(s) || s === 'over 150 km/h';\
                       const v = [t('verdict-comfort-car'), t('verdict-comfort-truck'),\
                                  t('comfort-car')];\
                       return v.every(ok) ? v : null;";
        match self
            .browser
            .wait_until("the comfort-limited speeds", comfort, vec![], MAX_WAIT)
            .await
        {
            Ok(v) => say(&format!("e2e:       comfort-limited speeds {v}")),
            Err(e) => problems.push(e),
        }
        self.shot("10-verdict").await;
        self.browser
            .js(
                "scroll to the sweep chart",
                "document.getElementById('sweep-chart').scrollIntoView();",
                vec![],
            )
            .await?;
        self.settle().await?;
        self.shot("10-sweep-comfort-marks").await;
        self.browser
            .js(
                "scroll to the verdict",
                "document.getElementById('verdict').scrollIntoView();",
                vec![],
            )
            .await?;
        self.set_value("a1", "15", &["input", "change"]).await?;
        let after = self
            .browser
            .wait_until(
                "height-max to fail",
                &format!(
                    "const got = (() => {{ {rows} }})();\
                     const h = got.find(r => r[0] === 'uk' && r[1] === 'height-max');\
                     return h && h[2] === 'false' && h[4].endsWith('fail') ? got : null;"
                ),
                vec![],
                MAX_WAIT,
            )
            .await;
        match after {
            Ok(v) => {
                say(&format!("e2e:       verdict, a1 = 15 cm: {v}"));
                if v == before {
                    problems.push("the rows did not change with a1".into());
                }
            }
            Err(e) => problems.push(e),
        }
        // Pick a second set; the link and storage keep it.
        self.browser
            .js(
                "tick nl-30",
                "const c = document.getElementById('verdict-set-nl-30'); c.checked = true;\
                 c.dispatchEvent(new Event('change', { bubbles: true }));",
                vec![],
            )
            .await?;
        self.browser
            .wait_until(
                "nl-30 rows",
                "return document.querySelector('#verdict-rules-body tr[data-set=\"nl-30\"]') ? true : null;",
                vec![],
                MAX_WAIT,
            )
            .await?;
        self.browser
            .wait_until(
                "nl-30 to be saved",
                "const d = localStorage.getItem('hump-design');\
                 return d && d.includes('nl-30') ? true : null;",
                vec![],
                Duration::from_secs(10),
            )
            .await?;
        self.browser.reload().await?;
        self.settle().await?;
        let kept = self
            .browser
            .js(
                "read the rule sets after the reload",
                "const c = id => document.getElementById('verdict-set-' + id).checked;\
                 return [c('uk'), c('nl-30'), c('fr-round'),\
                   !!document.querySelector('#verdict-rules-body tr[data-set=\"nl-30\"]')];",
                vec![],
            )
            .await?;
        if kept != json!([true, true, false, true]) {
            problems.push(format!(
                "after a reload [uk, nl-30, fr-round, nl-30 rows] read {kept}"
            ));
        }
        self.browser
            .js(
                "scroll to the verdict",
                "document.getElementById('verdict-rules').scrollIntoView();",
                vec![],
            )
            .await?;
        self.settle().await?;
        self.shot("11-verdict-fail").await;
        // The emergency delay: the fire engine in the second lane, one hump, then a series
        // (which needs a spacing: without one the message says so and nothing changes).
        let delay = async {
            self.set_value("lane1-preset", "fire-engine", &["change"])
                .await?;
            let one = self
                .browser
                .wait_until(
                    "the fire engine's delay",
                    "const t = id => document.getElementById(id).textContent.trim();\
                     const d = t('verdict-delay-truck'), s = t('verdict-total-truck');\
                     return /^[0-9.]+ s$/.test(d) && s.endsWith('(one hump)') ? [d, s] : null;",
                    vec![],
                    MAX_WAIT,
                )
                .await?;
            self.set_value("verdict-count", "3", &["change"]).await?;
            let msg = self.text("message").await?;
            if !msg.contains("hump spacing") {
                return Err(format!(
                    "3 humps without a spacing: the message reads {msg:?}"
                ));
            }
            self.set_value("verdict-spacing", "80", &["change"]).await?;
            let series = self
                .browser
                .wait_until(
                    "the delay over 3 humps",
                    "const s = document.getElementById('verdict-total-truck').textContent.trim();\
                     return /^[0-9.]+ s over 3 humps 80 m apart/.test(s) ? s : null;",
                    vec![],
                    MAX_WAIT,
                )
                .await?;
            say(&format!(
                "e2e:       fire engine: one hump {one}, series {series}"
            ));
            Ok::<(), String>(())
        };
        if let Err(e) = delay.await {
            problems.push(e);
        }
        // A narrow window: the panel stacks.
        let narrow = async {
            self.browser
                .client
                .set_window_size(420, 900)
                .await
                .map_err(|e| format!("resize: {e}"))?;
            self.settle().await?;
            self.browser
                .js(
                    "scroll to the verdict",
                    "document.getElementById('verdict').scrollIntoView();",
                    vec![],
                )
                .await?;
            self.settle().await?;
            self.shot("12-verdict-narrow").await;
            self.browser
                .js(
                    "scroll to the speeds",
                    "document.getElementById('verdict-speeds').scrollIntoView();",
                    vec![],
                )
                .await?;
            self.shot("13-verdict-narrow-speeds").await;
            self.browser
                .client
                .set_window_size(1280, 1000)
                .await
                .map_err(|e| format!("resize: {e}"))
        };
        if let Err(e) = narrow.await {
            problems.push(e);
        }
        join(problems)
    }

    /// Section 8's construction tolerance: a long run shows its progress (samples counted in
    /// the status and the bar) and an edit of the hump cancels it, naming what changed; a short
    /// run gives the spread table (P5/P50/P95 in km/h or "over 150 km/h") and a pass rate per
    /// UK rule; an edit then marks that result stale, naming the hump. Screenshots of both.
    async fn verdict_tolerance(&self) -> Step {
        self.click("reset-all").await?;
        self.settle().await?;
        self.browser
            .js(
                "scroll to the tolerance",
                "document.getElementById('verdict-tolerance').scrollIntoView();",
                vec![],
            )
            .await?;
        let mut problems = Vec::new();
        self.set_value("verdict-tol-samples", "5000", &["change"])
            .await?;
        self.click("verdict-tol-run").await?;
        let progress = self
            .browser
            .wait_until(
                "the tolerance run's progress",
                "const s = document.getElementById('verdict-tol-status').textContent;\
                 const m = /Running in a worker: ([0-9]+) of 5000 built humps/.exec(s);\
                 const bar = +document.getElementById('verdict-tol-progress').getAttribute('value');\
                 const stop = !document.getElementById('verdict-tol-stop').disabled;\
                 return m && +m[1] > 0 && bar === +m[1] && stop ? s : null;",
                vec![],
                MAX_WAIT,
            )
            .await?;
        say(&format!("e2e:       tolerance progress: {progress}"));
        self.shot("14-tolerance-running").await;
        self.set_value("a1", "7.5", &["input", "change"]).await?;
        match self
            .browser
            .wait_until(
                "the run to be cancelled by the edit",
                "const s = document.getElementById('verdict-tol-status').textContent;\
                 return /^Cancelled: the hump changed after [0-9]+ of 5000 samples/.test(s)\
                   && document.getElementById('verdict-tol-stop').disabled ? s : null;",
                vec![],
                Duration::from_secs(10),
            )
            .await
        {
            Ok(v) => say(&format!("e2e:       {v}")),
            Err(e) => problems.push(e),
        }
        self.set_value("verdict-tol-samples", "60", &["change"])
            .await?;
        self.click("verdict-tol-run").await?;
        let result = self
            .browser
            .wait_until(
                "the tolerance result",
                "const box = document.getElementById('verdict-tol-result');\
                 if (box.hidden || box.dataset.stale !== 'false') return null;\
                 const rows = [...document.querySelectorAll('#verdict-tol-body tr')]\
                   .map(r => [...r.cells].map(c => c.textContent.trim()));\
                 const speed = s => /^[0-9.]+ km\\/h$/.test(s) || s === 'over 150 km/h';\
                 const speeds = rows.filter(r => /speed/.test(r[0]));\
                 const rates = [...document.querySelectorAll('#verdict-tol-rules-body tr[data-rule]')]\
                   .map(r => [r.dataset.rule, r.cells[r.cells.length - 1].textContent.trim(),\
                     r.cells[1].textContent.trim()]);\
                 const ok = speeds.length === 4 && speeds.every(r => r.slice(1).every(speed))\
                   && rates.length === 4 && rates.every(r => r[0].startsWith('uk.') && /^[0-9.]+ %$/.test(r[1]) && r[2].length > 0)\
                   && /^60 built humps, seed 1/.test(document.getElementById('verdict-tol-status').textContent);\
                 return ok ? [rows, rates] : null;",
                vec![],
                MAX_WAIT,
            )
            .await?;
        say(&format!("e2e:       tolerance result: {result}"));
        self.shot("15-tolerance-result").await;
        self.set_value("a1", "8", &["input", "change"]).await?;
        match self
            .browser
            .wait_until(
                "the result to be marked stale",
                "const s = document.getElementById('verdict-tol-status').textContent;\
                 const box = document.getElementById('verdict-tol-result');\
                 return box.dataset.stale === 'true' && / Stale: the hump changed/.test(s) ? s : null;",
                vec![],
                Duration::from_secs(10),
            )
            .await
        {
            Ok(v) => say(&format!("e2e:       {v}")),
            Err(e) => problems.push(e),
        }
        self.shot("16-tolerance-stale").await;
        join(problems)
    }

    /// At the top of the page the side view is far (visibility hidden: software compositing
    /// would copy it every frame); scrolled to, it is shown. Then tire enveloping, whose sweep
    /// is filled in over frames: its note ends up saying the whole 2 km/h grid is done, with
    /// the lift-off speeds a number or `none`.
    async fn views_follow_the_viewport(&self) -> Step {
        let visibility =
            "return getComputedStyle(document.getElementById('animation')).visibility;";
        self.browser
            .js("scroll to the top", "window.scrollTo(0, 0);", vec![])
            .await?;
        self.browser
            .wait_until(
                "the far side view to be hidden",
                &format!(
                    "const v = (() => {{ {visibility} }})(); return v === 'hidden' ? v : null;"
                ),
                vec![],
                MAX_WAIT,
            )
            .await?;
        self.browser
            .js(
                "scroll the side view into view",
                "document.getElementById('animation').scrollIntoView();",
                vec![],
            )
            .await?;
        self.browser
            .wait_until(
                "the side view to be shown",
                &format!(
                    "const v = (() => {{ {visibility} }})(); return v === 'visible' ? v : null;"
                ),
                vec![],
                MAX_WAIT,
            )
            .await?;
        self.browser
            .js(
                "scroll the sweep chart into view",
                "document.getElementById('sweep-chart').scrollIntoView({ block: 'end' });",
                vec![],
            )
            .await?;
        self.set_value("enveloping", "moving_average", &["change"])
            .await?;
        let note = self
            .browser
            .wait_until(
                "the enveloped sweep to be complete",
                "const t = document.getElementById('sweep-note').textContent;\
                 return t.includes('(this chart: every 2 km/h)') ? t : null;",
                vec![],
                MAX_WAIT,
            )
            .await?;
        let liftoff = self.liftoff().await?;
        say(&format!(
            "e2e:       enveloped sweep done: {:?}; lift-off {liftoff:?}",
            note.as_str()
                .unwrap_or_default()
                .chars()
                .take(60)
                .collect::<String>()
        ));
        self.set_value("enveloping", "none", &["change"]).await?;
        let ok = |s: &str| s == "none" || s.parse::<f64>().is_ok();
        if ok(&liftoff.0) && ok(&liftoff.1) {
            Ok(())
        } else {
            Err(format!(
                "after the enveloped sweep the lift-off speeds read {liftoff:?}"
            ))
        }
    }

    /// The two lanes (`lane0-preset`, `lane1-preset`): every vehicle preset is offered;
    /// picking the bus for the first lane changes `liftoff-car` and the sweep chart and names
    /// the lane; an edited second vehicle that a pick replaces comes back with
    /// `lane1-restore`; a reload keeps both; a link made before the lanes (version 1, with the
    /// earlier truck's values) shows that truck as `truck-estimate`. Ends with the defaults.
    async fn lanes_pick_any_vehicle(&self) -> Step {
        self.settle().await?;
        self.browser
            .js(
                "scroll the sweep chart into view",
                "document.getElementById('sweep-chart').scrollIntoView({ block: 'end' });",
                vec![],
            )
            .await?;
        let mut problems = Vec::new();
        let options = self
            .browser
            .js(
                "read the lane pickers' options",
                "return [0, 1].map(k => { const el = document.getElementById('lane' + k + '-preset');\
                   return el ? Array.from(el.options, o => o.value) : null; });",
                vec![],
            )
            .await?;
        let names = hump::model::preset_names();
        for (k, lane) in options
            .as_array()
            .cloned()
            .unwrap_or_default()
            .iter()
            .enumerate()
        {
            let got: Vec<&str> = lane
                .as_array()
                .map(|a| a.iter().filter_map(Value::as_str).collect())
                .unwrap_or_default();
            if got != names {
                problems.push(format!("lane{k}-preset offers {got:?}, not {names:?}"));
            }
        }
        // The first lane: the bus.
        let liftoff_before = self.liftoff().await?;
        let sweep_before = self.canvas("sweep-chart").await?;
        self.set_value("lane0-preset", "bus", &["change"]).await?;
        if let Err(e) = self.wait_liftoff_changed(&liftoff_before).await {
            problems.push(e);
        }
        if let Err(e) = self.wait_canvas_changed("sweep-chart", &sweep_before).await {
            problems.push(e);
        }
        let title = self.text("lane0-title").await?;
        let rider = self.text("lane0-rider").await?;
        if !title.contains("bus") || !rider.contains("rear passenger") {
            problems.push(format!(
                "lane 0 reads {title:?} / {rider:?} after picking the bus"
            ));
        }
        // The second lane: edit the truck, then pick the fire engine, then restore.
        self.set_value("lane1-k_sf", "300000", &["change"]).await?;
        self.settle().await?;
        let edited = self.text("lane1-title").await?;
        if !edited.contains("edited truck") {
            problems.push(format!("after an edit lane 1 reads {edited:?}"));
        }
        self.set_value("lane1-preset", "fire-engine", &["change"])
            .await?;
        self.settle().await?;
        let restore = self.text("lane1-restore").await?;
        if !restore.contains("truck (edited)") {
            problems.push(format!("the restore button reads {restore:?}"));
        }
        self.click("lane1-restore").await?;
        self.settle().await?;
        let back = self.value("lane1-k_sf").await?;
        if back != "300000" {
            problems.push(format!("after restoring, lane1-k_sf is {back:?}"));
        }
        // A reload keeps both lanes.
        self.wait_persisted().await?;
        self.browser.reload().await?;
        self.settle().await?;
        let lanes = (
            self.value("lane0-preset").await?,
            self.value("lane1-preset").await?,
            self.text("lane1-title").await?,
        );
        if lanes.0 != "bus" || lanes.1 != "truck" || !lanes.2.contains("edited") {
            problems.push(format!("after a reload the lanes read {lanes:?}"));
        }
        // A link made before the lanes: version 1, {car, truck}, the truck with the 28 keys of
        // MODEL.md 6 only (the earlier truck's values).
        let old_truck = hump::model::Vehicle::preset("truck-estimate")
            .map_err(|e| e.to_string())?
            .to_value();
        let required = &hump::model::HalfTruck::KEYS[..hump::model::HalfTruck::REQUIRED];
        let old_truck: serde_json::Map<String, Value> = old_truck
            .as_object()
            .cloned()
            .unwrap_or_default()
            .into_iter()
            .filter(|(k, _)| k == "kind" || required.contains(&k.as_str()))
            .collect();
        let car = hump::model::Vehicle::preset("car")
            .map_err(|e| e.to_string())?
            .to_value();
        self.browser
            .js(
                "open a version 1 link",
                "const [car, truck] = arguments;\
                 const d = JSON.parse(localStorage.getItem('hump-design'));\
                 d.version = 1; d.vehicles = { car, truck };\
                 const b64 = btoa(unescape(encodeURIComponent(JSON.stringify(d))))\
                   .replace(/\\+/g, '-').replace(/\\//g, '_').replace(/=+$/, '');\
                 location.hash = '#d=' + b64;",
                vec![car, Value::Object(old_truck)],
            )
            .await?;
        self.browser.reload().await?;
        self.settle().await?;
        let old = (
            self.value("lane0-preset").await?,
            self.value("lane1-preset").await?,
            self.text("lane1-title").await?,
            self.text("message").await?,
        );
        say(&format!("e2e:       version 1 link: {old:?}"));
        if old.0 != "car" || old.1 != "truck-estimate" || old.2.contains("edited") {
            problems.push(format!("a version 1 link reads {old:?}"));
        }
        if !old.3.is_empty() {
            problems.push(format!("a version 1 link gives the message {:?}", old.3));
        }
        // Back to the defaults for the checks that follow.
        self.set_value("lane1-preset", "truck", &["change"]).await?;
        self.settle().await?;
        join(problems)
    }

    /// `bottoming-car` / `bottoming-truck` read "none" or "seat 14.8 · rear 85.4 km/h" (their
    /// basis beside them); switching `travel-limits` on refills the sweep with the stops and
    /// says so in `bottoming-basis-*`, and `#flight-report` lists the watched crossing's stops;
    /// switching it off goes back. Ends with travel limits off.
    async fn travel_limits_shown(&self) -> Step {
        let ok = "const ok = t => t === 'none' || /^(seat|front|rear) [0-9.]+( · (front|rear) [0-9.]+)* km\\/h$/.test(t);";
        let read = |id: &str| {
            format!(
                "{ok} const t = document.getElementById('{id}').textContent.trim(); \
                 return ok(t) ? t : null;"
            )
        };
        let mut problems = Vec::new();
        self.settle().await?;
        let linear = self
            .browser
            .wait_until(
                "the linear bottoming speeds",
                &read("bottoming-truck"),
                vec![],
                MAX_WAIT,
            )
            .await?;
        let basis = self.text("bottoming-basis-truck").await?;
        if !basis.contains("travel reaches") {
            problems.push(format!("travel limits off, the basis reads {basis:?}"));
        }
        self.browser
            .js(
                "switch travel limits on",
                "const c = document.getElementById('travel-limits'); c.checked = true;\
                 c.dispatchEvent(new Event('change', { bubbles: true }));",
                vec![],
            )
            .await?;
        self.browser
            .wait_until(
                "the sweep with the stops to be complete",
                "const t = document.getElementById('sweep-note').textContent;\
                 return t.includes('(this chart: every 2 km/h)') ? t : null;",
                vec![],
                MAX_WAIT,
            )
            .await?;
        let stops = (
            self.text("bottoming-truck").await?,
            self.text("bottoming-basis-truck").await?,
        );
        say(&format!(
            "e2e:       bottoming (truck): linear {linear}, with stops {stops:?}"
        ));
        if !stops.1.contains("stops met") {
            problems.push(format!("travel limits on, the basis reads {:?}", stops.1));
        }
        let form_ok = stops.0 == "none" || stops.0.ends_with("km/h");
        if !form_ok {
            problems.push(format!("with stops the bottoming reads {:?}", stops.0));
        }
        self.browser
            .js(
                "scroll the side view into view",
                "document.getElementById('animation').scrollIntoView();",
                vec![],
            )
            .await?;
        let report = self
            .browser
            .wait_until(
                "the crossing's travel-limit report",
                "const e = document.getElementById('flight-report');\
                 return e && !e.hidden && e.textContent.includes('Travel limits:') ? e.textContent : null;",
                vec![],
                MAX_WAIT,
            )
            .await;
        match report {
            Ok(r) => say(&format!(
                "e2e:       {}",
                r.as_str()
                    .unwrap_or_default()
                    .chars()
                    .take(160)
                    .collect::<String>()
            )),
            Err(e) => problems.push(e),
        }
        self.browser
            .js(
                "switch travel limits off",
                "const c = document.getElementById('travel-limits'); c.checked = false;\
                 c.dispatchEvent(new Event('change', { bubbles: true }));\
                 document.getElementById('sweep-chart').scrollIntoView({ block: 'end' });",
                vec![],
            )
            .await?;
        self.browser
            .wait_until(
                "the linear bottoming speeds again",
                &format!(
                    "const b = document.getElementById('bottoming-basis-truck').textContent;\
                     if (!b.includes('travel reaches')) return null; {}",
                    read("bottoming-truck")
                ),
                vec![],
                MAX_WAIT,
            )
            .await?;
        join(problems)
    }

    /// Waits until the page has written the design to localStorage (400 ms after an edit).
    async fn wait_persisted(&self) -> Step {
        self.browser
            .wait_until(
                "the design to be saved",
                "const d = localStorage.getItem('hump-design');\
                 return d && location.hash.length > 3 && d.length > 0 ? true : null;",
                vec![],
                MAX_WAIT,
            )
            .await?;
        tokio::time::sleep(Duration::from_millis(600)).await;
        Ok(())
    }

    /// A fresh page whose `Worker` constructor throws (a browser or policy without module
    /// workers): Start must fall back to slices on the page's thread, say why in
    /// `data-worker-error`, and end at the same best as the worker's run of the same settings
    /// (the panel's settings, seed 7, survive the reload).
    async fn optimizer_without_a_worker(&self) -> Step {
        let with_worker = self.text("opt-best").await?;
        self.browser.reload().await?;
        self.settle().await?;
        self.browser
            .js(
                "take module workers away",
                "window.Worker = function () { throw new Error('no workers in this test'); };",
                vec![],
            )
            .await?;
        self.click("opt-start").await?;
        let (engine, text) = self.wait_run_state("finished").await?;
        let best = self.text("opt-best").await?;
        let why = self.worker_error().await?;
        say(&format!(
            "e2e:       run without workers ({engine}, worker error {why}): {text}; {best}"
        ));
        let mut problems = Vec::new();
        if engine != "page" {
            problems.push(format!("the run says it went to {engine:?}, not the page"));
        }
        if why.as_str().unwrap_or_default().is_empty() {
            problems.push("data-worker-error does not say why the worker is not used".into());
        }
        if best != with_worker {
            problems.push(format!(
                "on the page the run ends at {best:?}, in the worker at {with_worker:?}"
            ));
        }
        join(problems)
    }

    /// Prints the outcome; a failure is kept, with a screenshot named after the check.
    async fn record(&mut self, check: &str, result: Step) {
        match result {
            Ok(()) => say(&format!("e2e: ok    {check}")),
            Err(error) => {
                say(&format!("e2e: FAIL  {check}: {error}"));
                let n = self.failures.len() + 1;
                self.shot(&format!("fail-{n}")).await;
                self.failures.push(format!("- {check}: {error}"));
            }
        }
    }

    async fn shot(&self, name: &str) {
        match self.browser.screenshot(name).await {
            Ok(path) => say(&format!("e2e:       screenshot {}", path.display())),
            Err(error) => say(&format!("e2e:       no screenshot: {error}")),
        }
    }

    // --- the checks ----------------------------------------------------------------------

    async fn hooks(&self) -> Step {
        let problems = self
            .browser
            .js(
                "check the hooks",
                r#"
                const want = arguments[0];
                const problems = [];
                for (const [id, kind] of want) {
                    const el = document.getElementById(id);
                    if (!el) { problems.push('#' + id + ' is missing'); continue; }
                    const tag = el.tagName.toLowerCase();
                    const got = tag === 'input' ? 'input[type=' + el.type + ']' : tag;
                    if (kind !== '*' && got !== kind) {
                        problems.push('#' + id + ' is ' + got + ', expected ' + kind);
                    }
                }
                return problems;
                "#,
                vec![json!([
                    ["a1", "input[type=range]"],
                    ["a2", "input[type=range]"],
                    ["a3", "input[type=range]"],
                    ["a4", "input[type=range]"],
                    ["a5", "input[type=range]"],
                    ["length", "input[type=range]"],
                    ["preset", "select"],
                    ["gauge-text", "textarea"],
                    ["gauge-apply", "*"],
                    ["speed", "input[type=number]"],
                    ["profile-chart", "canvas"],
                    ["sweep-chart", "canvas"],
                    ["animation", "canvas"],
                    ["liftoff-car", "*"],
                    ["liftoff-truck", "*"],
                    ["message", "*"],
                    ["coeff-chart", "canvas"],
                    ["opt-generations", "input[type=number]"],
                    ["opt-algorithm", "select"],
                ])],
            )
            .await?;
        none_or_list(&problems)
    }

    async fn preset_options(&self) -> Step {
        let values = self
            .browser
            .js(
                "read the preset options",
                "const el = document.getElementById('preset');\
                 return el ? Array.from(el.options, o => o.value) : null;",
                vec![],
            )
            .await?;
        let Some(values) = values.as_array() else {
            return Err("#preset is missing".into());
        };
        let values: Vec<&str> = values.iter().filter_map(Value::as_str).collect();
        let missing: Vec<&str> = PRESETS
            .iter()
            .copied()
            .filter(|p| !values.contains(p))
            .collect();
        if missing.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "missing option values {missing:?} (the select has {values:?})"
            ))
        }
    }

    async fn liftoff_format(&self) -> Step {
        self.wait_liftoff_shown().await?;
        let (car, truck) = self.liftoff().await?;
        let mut problems = Vec::new();
        for (id, text) in [("liftoff-car", &car), ("liftoff-truck", &truck)] {
            if !liftoff_text_ok(text) {
                problems.push(format!(
                    "#{id} reads {text:?}, expected a positive number (km/h) or `none`"
                ));
            }
        }
        say(&format!(
            "e2e:       lift-off: car {car:?}, truck {truck:?}"
        ));
        join(problems)
    }

    async fn a1_moves_views(&self) -> Step {
        self.wait_liftoff_shown().await?;
        // As a designer works: the sweep chart in view (the page draws views near the
        // viewport only), the sliders beside it in their sticky column.
        self.browser
            .js(
                "scroll the sweep chart into view",
                "document.getElementById('sweep-chart').scrollIntoView({ block: 'end' });",
                vec![],
            )
            .await?;
        self.settle().await?;
        let range = self.range("a1").await?;
        let target = if range.value < range.max {
            range.max
        } else {
            range.min
        };
        let liftoff_before = self.liftoff().await?;
        let sweep_before = self.canvas("sweep-chart").await?;
        let set = self.set_value("a1", &fmt_num(target), &["input"]).await?;
        say(&format!(
            "e2e:       a1 {} -> {set} cm (range {}..{})",
            range.value, range.min, range.max
        ));
        let mut problems = Vec::new();
        if let Err(e) = self.wait_canvas_changed("sweep-chart", &sweep_before).await {
            problems.push(e);
        }
        if let Err(e) = self.wait_liftoff_changed(&liftoff_before).await {
            problems.push(e);
        }
        join(problems)
    }

    async fn preset_changes_views(&self) -> Step {
        self.settle().await?;
        let current = self.value("preset").await?;
        let options = self
            .browser
            .js(
                "read the preset options",
                "const el = document.getElementById('preset');\
                 return el ? Array.from(el.options, o => o.value) : [];",
                vec![],
            )
            .await?;
        let options: Vec<String> = options
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|v| v.as_str().map(str::to_owned))
                    .collect()
            })
            .unwrap_or_default();
        // A speed table is as different from the default sinusoid-like designs as any.
        let target = ["speed-table", "watts", "case1"]
            .into_iter()
            .find(|p| *p != current && options.iter().any(|o| o == p))
            .ok_or_else(|| format!("no preset to pick (options {options:?})"))?;
        let liftoff_before = self.liftoff().await?;
        let profile_before = self.canvas("profile-chart").await?;
        let set = self
            .set_value("preset", target, &["input", "change"])
            .await?;
        if set != target {
            return Err(format!(
                "#preset did not take the value {target:?} ({set:?})"
            ));
        }
        say(&format!("e2e:       preset {current:?} -> {target:?}"));
        let mut problems = Vec::new();
        if let Err(e) = self
            .wait_canvas_changed("profile-chart", &profile_before)
            .await
        {
            problems.push(e);
        }
        if let Err(e) = self.wait_liftoff_changed(&liftoff_before).await {
            problems.push(e);
        }
        join(problems)
    }

    async fn gauge_fit_shown(&self) -> Step {
        self.settle().await?;
        let profile_before = self.canvas("profile-chart").await?;
        let a1_before = self.value("a1").await?;
        // The readings are in mm. The unit control is no promised hook: set it if it is there.
        let unit = self
            .browser
            .js(
                "set the gauge unit to mm (if the page has #gauge-unit)",
                "const el = document.getElementById('gauge-unit');\
                 if (!el) return null;\
                 el.value = 'mm';\
                 el.dispatchEvent(new Event('input', { bubbles: true }));\
                 el.dispatchEvent(new Event('change', { bubbles: true }));\
                 return el.value;",
                vec![],
            )
            .await?;
        if !unit.is_null() {
            say(&format!("e2e:       #gauge-unit set to {unit}"));
        }
        self.set_value("gauge-text", &gauge_readings_text(), &["input"])
            .await?;
        self.click("gauge-apply").await?;
        let mut problems = Vec::new();
        if let Err(e) = self
            .wait_canvas_changed("profile-chart", &profile_before)
            .await
        {
            problems.push(e);
        }
        self.settle().await?;
        let message = self.text("message").await?;
        if looks_like_error(&message) {
            problems.push(format!("#message shows {message:?}"));
        }
        self.shot("05-gauge-fit").await;
        let a1_after = self.value("a1").await?;
        say(&format!(
            "e2e:       after the fit: a1 {a1_before} -> {a1_after}, #message {message:?}"
        ));
        join(problems)
    }

    async fn garbage_rejected(&self) -> Step {
        self.settle().await?;
        let a1_before = self.value("a1").await?;
        let liftoff_before = self.liftoff().await?;
        self.set_value("gauge-text", "12, 14, oops\nbanana\n", &["input"])
            .await?;
        self.click("gauge-apply").await?;
        let mut problems = Vec::new();
        let message = self
            .browser
            .wait_until(
                "#message to be non-empty",
                "const el = document.getElementById('message');\
                 return el ? el.textContent.trim() : '';",
                vec![],
                Duration::from_secs(10),
            )
            .await;
        match message {
            Ok(text) => say(&format!("e2e:       #message {text}")),
            Err(e) => problems.push(e),
        }
        self.settle().await?;
        let a1_after = self.value("a1").await?;
        if a1_after != a1_before {
            problems.push(format!("a1 changed from {a1_before} to {a1_after}"));
        }
        let liftoff_after = self.liftoff().await?;
        if liftoff_after != liftoff_before {
            problems.push(format!(
                "lift-off changed from {liftoff_before:?} to {liftoff_after:?}"
            ));
        }
        join(problems)
    }

    async fn reload_restores(&self) -> Step {
        self.settle().await?;
        let range = self.range("a1").await?;
        // A value of its own (on the step grid), unlike anything set before.
        let mut target = range.snap(range.min + 0.63 * (range.max - range.min));
        if target == range.value {
            target = range.snap(range.min + 0.37 * (range.max - range.min));
        }
        let stored_before = self.stored_state().await?;
        // A finished drag: input events, then change on release.
        self.set_value("a1", &fmt_num(target), &["input", "change"])
            .await?;
        // The page writes the design to the URL and localStorage; wait for that to happen.
        let stored = self
            .browser
            .wait_until(
                "the URL or localStorage to change",
                "return (location.href + '\\n' + JSON.stringify(Object.assign({}, localStorage)))\
                 !== arguments[0];",
                vec![json!(stored_before)],
                Duration::from_secs(10),
            )
            .await;
        if let Err(e) = &stored {
            say(&format!("e2e:       {e}"));
        }
        self.settle().await?;
        let before = self.design().await?;
        let url_before = self
            .browser
            .js("read the URL", "return location.href;", vec![])
            .await?;
        self.browser.reload().await?;
        self.settle().await?;
        let after = self.design().await?;
        say(&format!(
            "e2e:       design before reload {before:?}, after {after:?} (URL {url_before})"
        ));
        let mut problems = Vec::new();
        for ((id, was), (_, now)) in before.iter().zip(&after) {
            if was != now {
                problems.push(format!("{id} was {was:?}, after the reload {now:?}"));
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            if stored.is_err() {
                problems
                    .push("(neither the URL nor localStorage changed when a1 was set)".to_owned());
            }
            join(problems)
        }
    }

    /// A press, a move and a release on bar a1 (synthetic pointer events at the position the
    /// canvas's `data-plot` and `data-range-cm` give), to a value of its own.
    async fn bar_drag_moves_a1(&self) -> Step {
        self.settle().await?;
        let profile_before = self.canvas("profile-chart").await?;
        let got = self
            .browser
            .js(
                "drag bar a1",
                r#"
                const c = document.getElementById('coeff-chart');
                if (!c || !c.dataset.plot) return null;
                c.scrollIntoView({ block: 'center' });
                const [l, t, r, b] = c.dataset.plot.split(' ').map(Number);
                const R = Number(c.dataset.rangeCm);
                const n = document.querySelectorAll('#coeffs input[type=range][id^=a]').length;
                const a1 = Number(document.getElementById('a1').value);
                const target = a1 > 0 ? -R / 2 : R / 2;
                const box = c.getBoundingClientRect();
                const x = box.left + c.clientLeft + l + (r - l) * 0.5 / n;
                const y = v => box.top + c.clientTop + t + (b - t) * (R - v) / (2 * R);
                const fire = (type, v) => c.dispatchEvent(new PointerEvent(type, {
                    bubbles: true, cancelable: true, pointerId: 5, isPrimary: true,
                    pointerType: 'mouse', clientX: x, clientY: y(v) }));
                fire('pointerdown', a1);
                fire('pointermove', target);
                fire('pointerup', target);
                return [target, Number(document.getElementById('a1').value),
                        document.getElementById('a1-num').value,
                        (b - t) / (2 * R)];
                "#,
                vec![],
            )
            .await?;
        let Some([target, a1, num, px_per_cm]) = got.as_array().map(Vec::as_slice) else {
            return Err(format!("#coeff-chart is missing or not drawn ({got})"));
        };
        let (target, a1, px_per_cm) = (
            target.as_f64().unwrap_or(f64::NAN),
            a1.as_f64().unwrap_or(f64::NAN),
            px_per_cm.as_f64().unwrap_or(f64::NAN),
        );
        say(&format!(
            "e2e:       bar a1 dragged to {target} cm: a1 = {a1}, number box {num}"
        ));
        let mut problems = Vec::new();
        // The pointer lands on whole pixels: one pixel of tolerance.
        let close = (a1 - target).abs() <= 1.0 / px_per_cm + 0.01;
        if !close {
            problems.push(format!("a1 is {a1}, expected about {target}"));
        }
        if num.as_str().and_then(|t| t.parse::<f64>().ok()) != Some(a1) {
            problems.push(format!("a1-num shows {num}, the slider {a1}"));
        }
        if let Err(e) = self
            .wait_canvas_changed("profile-chart", &profile_before)
            .await
        {
            problems.push(e);
        }
        join(problems)
    }

    async fn optimizer_settings_kept(&self) -> Step {
        let stored_before = self.stored_state().await?;
        self.set_value("opt-algorithm", "de", &["change"]).await?;
        self.set_value("opt-generations", "321", &["input", "change"])
            .await?;
        self.browser
            .wait_until(
                "the URL or localStorage to change",
                "return (location.href + '\\n' + JSON.stringify(Object.assign({}, localStorage)))\
                 !== arguments[0];",
                vec![json!(stored_before)],
                Duration::from_secs(10),
            )
            .await?;
        // The write is debounced: let it finish before reloading.
        tokio::time::sleep(Duration::from_millis(600)).await;
        self.browser.reload().await?;
        self.settle().await?;
        let algorithm = self.value("opt-algorithm").await?;
        let generations = self.value("opt-generations").await?;
        let de_shown = self
            .browser
            .js(
                "read #opt-de-fields",
                "return !document.getElementById('opt-de-fields').hidden;",
                vec![],
            )
            .await?;
        say(&format!(
            "e2e:       after the reload: algorithm {algorithm}, generations {generations}"
        ));
        let mut problems = Vec::new();
        if algorithm != "de" {
            problems.push(format!("opt-algorithm is {algorithm:?}, expected \"de\""));
        }
        if generations != "321" {
            problems.push(format!(
                "opt-generations is {generations:?}, expected \"321\""
            ));
        }
        if de_shown != json!(true) {
            problems.push("the DE fields are hidden after the reload".into());
        }
        join(problems)
    }

    async fn optimizer_in_a_worker(&self) -> Step {
        const STRAIGHT: &str = "120";
        for (id, value) in [
            ("opt-case", "1"),
            ("opt-algorithm", "ga"),
            ("opt-population", "30"),
            ("opt-generations", STRAIGHT),
            ("opt-seed", "7"),
        ] {
            self.set_value(id, value, &["input", "change"]).await?;
        }
        // The uninterrupted run.
        self.click("opt-start").await?;
        let (engine, text) = self.wait_run_state("finished").await?;
        let best = self.text("opt-best").await?;
        say(&format!(
            "e2e:       straight run ({engine}): {text}; {best}"
        ));
        let mut problems = Vec::new();
        if engine != "worker" {
            let why = self.worker_error().await?;
            problems.push(format!(
                "the run went on the page's thread, not a worker ({why})"
            ));
        }
        // The same run again, with an input while it runs, stopped and resumed.
        self.click("opt-start").await?;
        self.browser
            .wait_until(
                "the second run to pass generation 10",
                "const m = /^running .*generation (\\d+)/\
                   .exec(document.getElementById('opt-status').textContent);\
                 return m && Number(m[1]) >= 10 ? m[1] : null;",
                vec![],
                MAX_WAIT,
            )
            .await?;
        let sweep = self.canvas("sweep-chart").await?;
        let a1 = self.range("a1").await?;
        let target = if a1.value > a1.min + 1.0 {
            a1.min + 0.5
        } else {
            a1.max - 0.5
        };
        let ms = self
            .browser
            .js_async(
                "an a1 input during the run, until two frames later",
                "const [v, done] = arguments;\
                 const el = document.getElementById('a1');\
                 const t0 = performance.now();\
                 el.value = String(v);\
                 el.dispatchEvent(new Event('input', { bubbles: true }));\
                 requestAnimationFrame(() => requestAnimationFrame(() =>\
                   done(performance.now() - t0)));",
                vec![json!(target)],
            )
            .await?;
        let ms = ms.as_f64().unwrap_or(f64::NAN);
        let running = self.text("opt-status").await?;
        say(&format!(
            "e2e:       a1 input during the run: two frames later after {ms:.1} ms; {running}"
        ));
        if self.canvas("sweep-chart").await? == sweep {
            problems.push("an a1 input during the run did not repaint the sweep chart".into());
        }
        // Generous: the page's own repaint is some tens of ms; a run on the page's thread
        // would hold the frame for the whole run.
        if ms.is_nan() || ms >= 1000.0 {
            problems.push(format!(
                "an a1 input during the run took {ms:.0} ms to show"
            ));
        }
        self.click("opt-stop").await?;
        self.wait_run_state("stopped").await?;
        // The worker stops after the slice it is in (20 ms) and then sends the run as it
        // stopped: from then on nothing moves.
        tokio::time::sleep(Duration::from_millis(400)).await;
        let stopped = self.text("opt-status").await?;
        tokio::time::sleep(Duration::from_millis(500)).await;
        let later = self.text("opt-status").await?;
        say(&format!("e2e:       stopped: {stopped}"));
        if !later.starts_with("stopped") || later.split(',').next() != stopped.split(',').next() {
            problems.push(format!(
                "the run went on after Stop: {stopped:?}, 500 ms later {later:?}"
            ));
        }
        self.click("opt-resume").await?;
        let (_, text) = self.wait_run_state("finished").await?;
        let resumed = self.text("opt-best").await?;
        say(&format!("e2e:       resumed: {text}; {resumed}"));
        if resumed != best {
            problems.push(format!(
                "stopped and resumed, the run ends at {resumed:?}, uninterrupted at {best:?}"
            ));
        }
        // "Use this design": a1 takes the best's a1 (cm).
        self.click("opt-use").await?;
        self.browser.two_frames().await?;
        let a1 = self.value("a1").await?;
        let want = best
            .strip_prefix("Best: a1 = ")
            .and_then(|t| t.split(' ').next())
            .and_then(|t| t.parse::<f64>().ok());
        match (want, a1.parse::<f64>()) {
            (Some(w), Ok(got)) if (w - got).abs() < 0.011 => {}
            _ => problems.push(format!(
                "after \"use this design\" a1 is {a1:?}; the best is {best:?}"
            )),
        }
        join(problems)
    }

    /// Why the optimize panel does not use its worker (`#opt-status[data-worker-error]`).
    async fn worker_error(&self) -> Step<Value> {
        self.browser
            .js(
                "why no worker",
                "return document.getElementById('opt-status').dataset.workerError || '';",
                vec![],
            )
            .await
    }

    /// Waits until `#opt-status` starts with `state`; returns `data-engine` and the text.
    async fn wait_run_state(&self, state: &str) -> Step<(String, String)> {
        let v = self
            .browser
            .wait_until(
                &format!("the run to be {state}"),
                "const el = document.getElementById('opt-status');\
                 const t = el.textContent.trim();\
                 if (/^failed/.test(t)) return [el.dataset.engine || '', t];\
                 return t.startsWith(arguments[0]) ? [el.dataset.engine || '', t] : null;",
                vec![json!(state)],
                MAX_WAIT,
            )
            .await?;
        match v.as_array().map(|a| a.as_slice()) {
            Some([engine, text]) => {
                let text = text.as_str().unwrap_or_default().to_string();
                if !text.starts_with(state) {
                    return Err(format!("expected the run {state}, it says {text:?}"));
                }
                Ok((engine.as_str().unwrap_or_default().to_string(), text))
            }
            _ => Err(format!("unexpected status {v}")),
        }
    }

    // --- page helpers --------------------------------------------------------------------

    async fn value(&self, id: &str) -> Step<String> {
        let v = self
            .browser
            .js(
                &format!("read #{id}.value"),
                "const el = document.getElementById(arguments[0]);\
                 return el ? String(el.value) : null;",
                vec![json!(id)],
            )
            .await?;
        v.as_str()
            .map(str::to_owned)
            .ok_or_else(|| format!("#{id} is missing"))
    }

    async fn text(&self, id: &str) -> Step<String> {
        let v = self
            .browser
            .js(
                &format!("read #{id} text"),
                "const el = document.getElementById(arguments[0]);\
                 return el ? el.textContent.trim() : null;",
                vec![json!(id)],
            )
            .await?;
        v.as_str()
            .map(str::to_owned)
            .ok_or_else(|| format!("#{id} is missing"))
    }

    async fn canvas(&self, id: &str) -> Step<String> {
        let v = self
            .browser
            .js(
                &format!("read #{id} pixels"),
                "const el = document.getElementById(arguments[0]);\
                 return el && el.toDataURL ? el.toDataURL() : null;",
                vec![json!(id)],
            )
            .await?;
        v.as_str()
            .map(str::to_owned)
            .ok_or_else(|| format!("#{id} is missing or not a canvas"))
    }

    /// Sets `.value` and dispatches `events` (bubbling); returns the value the element kept
    /// (a range snaps and clamps).
    async fn set_value(&self, id: &str, value: &str, events: &[&str]) -> Step<String> {
        let v = self
            .browser
            .js(
                &format!("set #{id}"),
                "const [id, value, events] = arguments;\
                 const el = document.getElementById(id);\
                 if (!el) return null;\
                 el.value = value;\
                 for (const e of events) el.dispatchEvent(new Event(e, { bubbles: true }));\
                 return String(el.value);",
                vec![json!(id), json!(value), json!(events)],
            )
            .await?;
        v.as_str()
            .map(str::to_owned)
            .ok_or_else(|| format!("#{id} is missing"))
    }

    async fn click(&self, id: &str) -> Step {
        let v = self
            .browser
            .js(
                &format!("click #{id}"),
                "const el = document.getElementById(arguments[0]);\
                 if (!el) return false; el.click(); return true;",
                vec![json!(id)],
            )
            .await?;
        if v == json!(true) {
            Ok(())
        } else {
            Err(format!("#{id} is missing"))
        }
    }

    async fn range(&self, id: &str) -> Step<Range> {
        let v = self
            .browser
            .js(
                &format!("read #{id} range"),
                "const el = document.getElementById(arguments[0]);\
                 if (!el) return null;\
                 const step = el.step === 'any' || el.step === '' ? 0 : Number(el.step);\
                 return [Number(el.min || 0), Number(el.max || 100), step, Number(el.value)];",
                vec![json!(id)],
            )
            .await?;
        let n: Vec<f64> = v
            .as_array()
            .ok_or_else(|| format!("#{id} is missing"))?
            .iter()
            .map(|x| x.as_f64().unwrap_or(f64::NAN))
            .collect();
        match n[..] {
            [min, max, step, value] if min < max && value.is_finite() => Ok(Range {
                min,
                max,
                step,
                value,
            }),
            _ => Err(format!("#{id} has no usable min/max/value: {v}")),
        }
    }

    async fn liftoff(&self) -> Step<(String, String)> {
        Ok((
            self.text("liftoff-car").await?,
            self.text("liftoff-truck").await?,
        ))
    }

    /// Waits until both lift-off texts read as a number or `none` (the page may show a
    /// placeholder until its first sweep is done). Fails at once if an element is missing.
    async fn wait_liftoff_shown(&self) -> Step {
        self.liftoff().await?;
        self.browser
            .wait_until(
                "#liftoff-car and #liftoff-truck to read as a number or `none`",
                "const ok = id => { const el = document.getElementById(id);\
                   const t = el ? el.textContent.trim() : '';\
                   return t === 'none' || (t !== '' && Number.isFinite(Number(t)));\
                 };\
                 const t = id => document.getElementById(id).textContent.trim();\
                 return ok('liftoff-car') && ok('liftoff-truck')\
                   ? true : [t('liftoff-car'), t('liftoff-truck')].join(' / ');",
                vec![],
                MAX_WAIT,
            )
            .await
            .map(|_| ())
    }

    async fn wait_canvas_changed(&self, id: &str, before: &str) -> Step {
        self.browser
            .wait_until(
                &format!("#{id} to be redrawn differently"),
                "const el = document.getElementById(arguments[0]);\
                 return !!el && !!el.toDataURL && el.toDataURL() !== arguments[1];",
                vec![json!(id), json!(before)],
                MAX_WAIT,
            )
            .await
            .map(|_| ())
    }

    async fn wait_liftoff_changed(&self, before: &(String, String)) -> Step {
        let waited = self
            .browser
            .wait_until(
                "#liftoff-car or #liftoff-truck to change",
                "const t = id => { const el = document.getElementById(id);\
                   return el ? el.textContent.trim() : ''; };\
                 return t('liftoff-car') !== arguments[0] || t('liftoff-truck') !== arguments[1];",
                vec![json!(before.0), json!(before.1)],
                MAX_WAIT,
            )
            .await;
        if waited.is_ok() {
            let (car, truck) = self.liftoff().await?;
            say(&format!(
                "e2e:       lift-off car {:?} -> {car:?}, truck {:?} -> {truck:?}",
                before.0, before.1
            ));
        }
        waited
            .map(|_| ())
            .map_err(|e| format!("{e}; they stayed car {:?}, truck {:?}", before.0, before.1))
    }

    /// Waits (at most 15 s) until the charts, the lift-off speeds and #message have not
    /// changed for about half a second: the page has finished reacting. The animation canvas
    /// is left out (it moves by design). Never fails for a page that keeps changing.
    async fn settle(&self) -> Step {
        self.browser.two_frames().await?;
        let snapshot = "const c = id => { const el = document.getElementById(id);\
                          return el && el.toDataURL ? el.toDataURL() : ''; };\
                        const t = id => { const el = document.getElementById(id);\
                          return el ? el.textContent : ''; };\
                        return [c('profile-chart'), c('sweep-chart'), t('liftoff-car'),\
                                t('liftoff-truck'), t('message')].join('|');";
        let deadline = std::time::Instant::now() + Duration::from_secs(15);
        let mut last = Value::Null;
        let mut same = 0;
        while std::time::Instant::now() < deadline && same < 3 {
            let now = self
                .browser
                .js("snapshot the views", snapshot, vec![])
                .await?;
            if now == last {
                same += 1;
            } else {
                same = 0;
                last = now;
            }
            tokio::time::sleep(Duration::from_millis(150)).await;
        }
        Ok(())
    }

    /// `location.href` and localStorage, one string.
    async fn stored_state(&self) -> Step<String> {
        let v = self
            .browser
            .js(
                "read the URL and localStorage",
                "return location.href + '\\n' + JSON.stringify(Object.assign({}, localStorage));",
                vec![],
            )
            .await?;
        Ok(v.as_str().unwrap_or_default().to_owned())
    }

    /// The values of the design's range inputs (`(missing)` for an absent one).
    async fn design(&self) -> Step<Vec<(&'static str, String)>> {
        let mut out = Vec::new();
        for id in RANGES {
            let value = self.value(id).await.unwrap_or_else(|_| "(missing)".into());
            out.push((id, value));
        }
        Ok(out)
    }
}

/// A range input's bounds, step (0: any) and value.
#[derive(Debug)]
struct Range {
    min: f64,
    max: f64,
    step: f64,
    value: f64,
}

impl Range {
    /// `x` on the input's step grid, inside its bounds.
    fn snap(&self, x: f64) -> f64 {
        let x = if self.step > 0.0 {
            self.min + ((x - self.min) / self.step).round() * self.step
        } else {
            x
        };
        // Strip the float noise of the grid arithmetic.
        let x = (x * 1e9).round() / 1e9;
        x.clamp(self.min, self.max)
    }
}

/// A number the way an `<input>` takes it.
fn fmt_num(x: f64) -> String {
    let s = format!("{x:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// "12.5" (finite, > 0) or "none".
fn liftoff_text_ok(text: &str) -> bool {
    text == "none" || text.parse::<f64>().is_ok_and(|v| v.is_finite() && v > 0.0)
}

/// Whether #message holds an error rather than nothing (or a neutral note).
fn looks_like_error(message: &str) -> bool {
    let lower = message.to_lowercase();
    [
        "error", "invalid", "cannot", "failed", "line ", "expected", "need",
    ]
    .iter()
    .any(|w| lower.contains(w))
}

/// String-gauge readings of a 3.7 m long, 75 mm high circular-arc hump every 0.1 m: one
/// `x y` pair per line, both in mm, y measured down from a string 100 mm above the road (so the
/// end readings are y0 = 100 mm).
fn gauge_readings_text() -> String {
    let (chord, height, y0) = (3.7_f64, 0.075_f64, 100.0_f64);
    let radius = (chord * chord / 4.0 + height * height) / (2.0 * height);
    let mut text = String::from("# x (mm)  y (mm): 3.7 m x 75 mm circular hump\n");
    for i in 0..=37 {
        let x = i as f64 * 0.1;
        let h = ((radius * radius - (x - chord / 2.0).powi(2)).sqrt() - (radius - height)).max(0.0);
        text.push_str(&format!("{:.0} {:.1}\n", x * 1000.0, y0 - h * 1000.0));
    }
    text
}

fn none_or_list(problems: &Value) -> Step {
    let list: Vec<String> = problems
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(str::to_owned))
                .collect()
        })
        .unwrap_or_default();
    join(list)
}

fn join(problems: Vec<String>) -> Step {
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("; "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn liftoff_texts() {
        assert!(liftoff_text_ok("none"));
        assert!(liftoff_text_ok("31.5"));
        assert!(!liftoff_text_ok(""));
        assert!(!liftoff_text_ok("31.5 km/h"));
        assert!(!liftoff_text_ok("NaN"));
        assert!(!liftoff_text_ok("-3"));
    }

    #[test]
    fn gauge_text_is_38_readings_with_100_mm_ends() {
        let text = gauge_readings_text();
        let readings =
            hump::profile::gauge::parse(&text, hump::profile::gauge::LengthUnit::Mm, None, None)
                .unwrap();
        assert_eq!(readings.x_m.len(), 38);
        assert!((readings.y0_m - 0.1).abs() < 1e-12);
        let peak = readings.heights().into_iter().fold(0.0, f64::max);
        assert!((peak - 0.075).abs() < 1e-4, "peak {peak}");
    }

    #[test]
    fn snap_keeps_to_the_grid() {
        let r = Range {
            min: 0.0,
            max: 10.0,
            step: 0.5,
            value: 2.0,
        };
        assert_eq!(r.snap(3.7), 3.5);
        assert_eq!(r.snap(12.0), 10.0);
        assert_eq!(fmt_num(3.5), "3.5");
        assert_eq!(fmt_num(10.0), "10");
    }
}
