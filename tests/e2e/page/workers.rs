//! The page under hostile conditions, continued (issue 14 section 3): a storage that throws
//! from the first line of the page, rapid-fire input while the optimizer runs in its worker,
//! and the workers dying mid-run. Scripts that must run before the page's own (a throwing
//! `localStorage`, a `Worker` constructor that keeps hold of what it makes) go in through the
//! DevTools protocol (`Page.addScriptToEvaluateOnNewDocument`), and are taken out again
//! whatever the check's outcome.

use std::time::Duration;

use serde_json::{json, Value};

use super::{join, Run};
use crate::say;
use crate::support::{Step, MAX_WAIT};

/// Before the page's scripts: `localStorage` throws as a sandboxed page's or a browser's with
/// storage switched off does (a `SecurityError` from the getter itself).
const THROWING_STORAGE: &str = r#"
Object.defineProperty(window, 'localStorage', {
    configurable: true,
    get() { throw new DOMException('Access is denied for this document.', 'SecurityError'); },
});
"#;

/// Before the page's scripts: every `Worker` made is kept in `window.__humpWorkers` with its
/// name, so that the test can kill it.
const KEEP_WORKERS: &str = r#"
(() => {
    const Real = window.Worker;
    window.__humpWorkers = [];
    function Kept(url, options) {
        const worker = new Real(url, options);
        window.__humpWorkers.push({ name: (options && options.name) || '', worker });
        return worker;
    }
    Kept.prototype = Real.prototype;
    window.Worker = Kept;
})();
"#;

/// Kills the newest worker named `arguments[0]` as a crash would: it stops at once (computes
/// and posts nothing more), and the page hears its `error` event, as it hears a panic or an
/// out-of-memory in the worker.
const KILL_WORKER: &str = r#"
const kept = (window.__humpWorkers || []).filter(w => w.name === arguments[0]);
const last = kept[kept.length - 1];
if (!last) return 'no worker named ' + arguments[0] + ' was made';
last.worker.terminate();
last.worker.dispatchEvent(new ErrorEvent('error', { message: 'killed by the e2e test' }));
return 'killed';
"#;

/// The optimizer's status line's generation (`running … generation N …`).
const GENERATION: &str = "const m = /generation (\\d+)/\
     .exec(document.getElementById('opt-status').textContent);\
     return m ? Number(m[1]) : -1;";

impl Run<'_> {
    /// `localStorage` throws from before the page's first line: the page starts, with the
    /// link's design when there is one (the default otherwise) and a message naming the
    /// browser's error; edits work and are kept in the link.
    pub(super) async fn storage_throws_at_start(&self) -> Step {
        let b = self.browser;
        b.open_with_hash("").await?;
        self.settle().await?;
        self.set_value("a1", "6.25", &["input", "change"]).await?;
        self.settle().await?;
        let link = b
            .js("read the page's link", "return location.hash;", vec![])
            .await?;
        let link = link.as_str().unwrap_or_default().to_string();
        let id = b.run_on_load(THROWING_STORAGE).await?;
        let outcome = self.storage_throws_inner(&link).await;
        let forgotten = b.forget_on_load(&id).await;
        b.open_with_hash("").await?;
        self.settle().await?;
        outcome.and(forgotten)
    }

    async fn storage_throws_inner(&self, link: &str) -> Step {
        let b = self.browser;
        let mut problems = Vec::new();
        // With the link: its design, no word about storage until a save is refused.
        b.open_with_hash(link).await?;
        self.settle().await?;
        let thrown = b
            .js(
                "localStorage to throw",
                "try { window.localStorage; return false; } catch (e) { return e.name; }",
                vec![],
            )
            .await?;
        if thrown != json!("SecurityError") {
            return Err(format!("localStorage did not throw: {thrown}"));
        }
        let a1 = self.value("a1").await?;
        if a1 != "6.25" {
            problems.push(format!("with the link, a1 is {a1}, the link says 6.25"));
        }
        let chart = self.canvas("profile-chart").await?;
        self.set_value("a1", "7", &["input", "change"]).await?;
        let msg = b
            .wait_until(
                "#message to say the design was not saved",
                "const m = document.getElementById('message').textContent;\
                 return m.includes('refused to save') ? m : false;",
                vec![],
                MAX_WAIT,
            )
            .await?;
        let msg = msg.as_str().unwrap_or_default().to_string();
        say(&format!("e2e:       storage throws, a save: {msg}"));
        if !msg.contains("SecurityError") {
            problems.push(format!("the message does not name the error: {msg:?}"));
        }
        self.settle().await?;
        if self.canvas("profile-chart").await? == chart {
            problems
                .push("an edit with the storage throwing did not redraw the profile chart".into());
        }
        let hash = b.js("the link", "return location.hash;", vec![]).await?;
        // Without a link: the default design, and the page says why nothing was restored.
        b.open_with_hash("").await?;
        self.settle().await?;
        let msg = self.text("message").await?;
        say(&format!("e2e:       storage throws, no link: {msg}"));
        if !msg.contains("refuses its storage") || !msg.contains("SecurityError") {
            problems.push(format!(
                "without a link, #message does not say the storage is refused: {msg:?}"
            ));
        }
        // The edited design's link still opens it.
        b.open_with_hash(hash.as_str().unwrap_or_default()).await?;
        self.settle().await?;
        let a1 = self.value("a1").await?;
        if a1 != "7" {
            problems.push(format!(
                "the edited design's link opens with a1 = {a1}, not 7"
            ));
        }
        join(problems)
    }

    /// Rapid-fire input while the optimizer runs in its worker: 250 a1 inputs from a timer of
    /// 6 ms (the browser runs it between frames, so a frame that takes longer than 6 ms takes
    /// one input: under load the burst lasts some seconds). The page keeps drawing frames, the
    /// last input wins (on screen and in the saved link), the run goes on and finishes in the
    /// worker, and no error is shown.
    pub(super) async fn burst_during_a_run(&self) -> Step {
        let b = self.browser;
        b.open_with_hash("").await?;
        self.settle().await?;
        for (id, value) in [
            ("opt-case", "1"),
            ("opt-algorithm", "ga"),
            ("opt-population", "30"),
            ("opt-generations", "400"),
            ("opt-seed", "11"),
        ] {
            self.set_value(id, value, &["input", "change"]).await?;
        }
        self.click("opt-start").await?;
        b.wait_until(
            "the run to pass generation 5",
            &format!("const g = (() => {{ {GENERATION} }})(); return g >= 5 ? g : null;"),
            vec![],
            MAX_WAIT,
        )
        .await?;
        let before = b.js("the generation", GENERATION, vec![]).await?;
        let burst = b
            .js_async(
                "250 a1 inputs from a 6 ms timer, while the run goes on",
                r#"
                const done = arguments[0];
                const el = document.getElementById('a1');
                const lo = +el.min, hi = +el.max;
                let n = 0, frames = 0, worst = 0, last = performance.now();
                const t0 = last;
                const frame = (t) => {
                    worst = Math.max(worst, t - last); last = t; frames++;
                    if (n < 250) requestAnimationFrame(frame);
                };
                requestAnimationFrame(frame);
                const timer = setInterval(() => {
                    n++;
                    // Up and down the whole range; the last value is 5.5 cm.
                    const v = n === 250 ? 5.5 : lo + ((n * 37) % 100) / 100 * (hi - lo);
                    el.value = String(v);
                    el.dispatchEvent(new Event('input', { bubbles: true }));
                    if (n === 250) {
                        clearInterval(timer);
                        el.dispatchEvent(new Event('change', { bubbles: true }));
                        requestAnimationFrame(() => requestAnimationFrame(() => done({
                            ms: performance.now() - t0, frames, worst_frame_ms: worst,
                            value: el.value,
                            number: document.getElementById('a1-num')
                                ? document.getElementById('a1-num').value : null,
                        })));
                    }
                }, 6);
                "#,
                vec![],
            )
            .await?;
        say(&format!("e2e:       burst during a run: {burst}"));
        let mut problems = Vec::new();
        let worst = burst["worst_frame_ms"].as_f64().unwrap_or(f64::NAN);
        // Generous (a loaded 2-core machine): a page that computed every input in full, or
        // waited on the worker, would hold frames for seconds.
        if worst.is_nan() || worst > 1000.0 {
            problems.push(format!("a frame was held {worst:.0} ms during the burst"));
        }
        self.settle().await?;
        let shown = (self.value("a1").await?, self.value("a1-num").await?);
        if shown.0.parse::<f64>().ok() != Some(5.5) || shown.1.parse::<f64>().ok() != Some(5.5) {
            problems.push(format!(
                "after the burst a1 and its number box show {shown:?}, the last input was 5.5"
            ));
        }
        let after = b.js("the generation", GENERATION, vec![]).await?;
        let (engine, status) = self.wait_run_state("finished").await?;
        say(&format!(
            "e2e:       the run: generation {before} before the burst, {after} after it, then \
             {status} ({engine})"
        ));
        if engine != "worker" {
            problems.push(format!("the run left its worker: {engine}"));
        }
        if !status.contains("400") {
            problems.push(format!(
                "the run did not finish its 400 generations: {status}"
            ));
        }
        let message = self.text("message").await?;
        if message.to_lowercase().contains("busy") || message.contains("try again") {
            problems.push(format!("#message after the burst: {message:?}"));
        }
        // The last input is the design kept.
        b.reload().await?;
        self.settle().await?;
        let kept = self.value("a1").await?;
        if kept.parse::<f64>().ok() != Some(5.5) {
            problems.push(format!(
                "after a reload a1 is {kept}, the last input was 5.5"
            ));
        }
        join(problems)
    }

    /// The optimizer's and the tolerance run's workers killed mid-run. The optimizer's run
    /// goes on in the page from its last snapshot and ends where an uninterrupted run ends;
    /// the tolerance run is lost, says so, and the next Run starts a new worker and finishes.
    /// The design is untouched either way.
    pub(super) async fn workers_die_mid_run(&self) -> Step {
        let b = self.browser;
        let id = b.run_on_load(KEEP_WORKERS).await?;
        let outcome = self.workers_die_inner().await;
        let forgotten = b.forget_on_load(&id).await;
        b.open_with_hash("").await?;
        self.settle().await?;
        outcome.and(forgotten)
    }

    async fn workers_die_inner(&self) -> Step {
        let b = self.browser;
        b.open_with_hash("").await?;
        self.settle().await?;
        let kept = b
            .js(
                "the Worker constructor to be wrapped",
                "return Array.isArray(window.__humpWorkers);",
                vec![],
            )
            .await?;
        if kept != json!(true) {
            return Err("the script run before the page did not wrap Worker".into());
        }
        let mut problems = Vec::new();
        for (id, value) in [
            ("opt-case", "1"),
            ("opt-algorithm", "ga"),
            ("opt-population", "30"),
            ("opt-generations", "150"),
            ("opt-seed", "5"),
        ] {
            self.set_value(id, value, &["input", "change"]).await?;
        }
        let design = (self.value("a1").await?, self.text("liftoff-car").await?);
        // The uninterrupted run, in the worker.
        self.click("opt-start").await?;
        let (engine, _) = self.wait_run_state("finished").await?;
        let straight = self.text("opt-best").await?;
        if engine != "worker" {
            return Err(format!(
                "the uninterrupted run went on the {engine}, not a worker"
            ));
        }
        // The same run, its worker killed at generation 20 or later.
        self.click("opt-start").await?;
        b.wait_until(
            "the second run to pass generation 20",
            &format!("const g = (() => {{ {GENERATION} }})(); return g >= 20 ? g : null;"),
            vec![],
            MAX_WAIT,
        )
        .await?;
        let killed = b
            .js(
                "kill the optimizer's worker",
                KILL_WORKER,
                vec![json!("hump optimizer")],
            )
            .await?;
        if killed != json!("killed") {
            return Err(format!("the optimizer's worker: {killed}"));
        }
        let said = b
            .wait_until(
                "the panel to say the worker stopped",
                "const m = document.getElementById('opt-message').textContent;\
                 return m.includes('worker stopped') ? m : null;",
                vec![],
                Duration::from_secs(10),
            )
            .await?;
        say(&format!("e2e:       optimizer worker killed: {said}"));
        if !said
            .as_str()
            .unwrap_or_default()
            .contains("killed by the e2e test")
        {
            problems.push(format!("the message does not say why: {said}"));
        }
        let (engine, status) = self.wait_run_state("finished").await?;
        let after = self.text("opt-best").await?;
        say(&format!("e2e:       then: {status} ({engine}); {after}"));
        if engine != "page" {
            problems.push(format!("after the kill the run says it is on the {engine}"));
        }
        if after != straight {
            problems.push(format!(
                "killed and continued, the run ends at {after:?}; uninterrupted at {straight:?}"
            ));
        }
        let now = (self.value("a1").await?, self.text("liftoff-car").await?);
        if now != design {
            problems.push(format!(
                "the kill changed the design: {design:?} -> {now:?}"
            ));
        }
        // The tolerance run's worker.
        b.js(
            "scroll to the tolerance",
            "document.getElementById('verdict-tolerance').scrollIntoView();",
            vec![],
        )
        .await?;
        self.set_value("verdict-tol-samples", "5000", &["change"])
            .await?;
        self.click("verdict-tol-run").await?;
        b.wait_until(
            "the tolerance run's progress",
            "const s = document.getElementById('verdict-tol-status').textContent;\
             const m = /Running in a worker: ([0-9]+) of 5000/.exec(s);\
             return m && +m[1] > 0 ? s : null;",
            vec![],
            MAX_WAIT,
        )
        .await?;
        let killed = b
            .js(
                "kill the tolerance worker",
                KILL_WORKER,
                vec![json!("hump tolerance")],
            )
            .await?;
        if killed != json!("killed") {
            return Err(format!("the tolerance worker: {killed}"));
        }
        let note = b
            .wait_until(
                "the tolerance section to say its worker stopped",
                "const s = document.getElementById('verdict-tol-status').textContent;\
                 return /tolerance worker stopped \\(killed by the e2e test\\)\\. The run was lost after [0-9]+ of 5000/.test(s)\
                   && document.getElementById('verdict-tol-stop').disabled ? s : null;",
                vec![],
                Duration::from_secs(10),
            )
            .await;
        match note {
            Ok(v) => say(&format!("e2e:       tolerance worker killed: {v}")),
            Err(e) => problems.push(e),
        }
        self.set_value("verdict-tol-samples", "60", &["change"])
            .await?;
        self.click("verdict-tol-run").await?;
        let result = b
            .wait_until(
                "a new tolerance run to finish in a new worker",
                "const box = document.getElementById('verdict-tol-result');\
                 const s = document.getElementById('verdict-tol-status').textContent;\
                 return !box.hidden && box.dataset.stale === 'false' && /^60 built humps/.test(s)\
                   ? [s, window.__humpWorkers.filter(w => w.name === 'hump tolerance').length] : null;",
                vec![],
                MAX_WAIT,
            )
            .await;
        match result {
            Ok(v) => {
                say(&format!("e2e:       tolerance again: {v}"));
                if v.get(1) != Some(&Value::from(2)) {
                    problems.push(format!("the second run did not start a new worker: {v}"));
                }
            }
            Err(e) => problems.push(e),
        }
        let now = (self.value("a1").await?, self.text("liftoff-car").await?);
        if now != design {
            problems.push(format!(
                "the kills changed the design: {design:?} -> {now:?}"
            ));
        }
        join(problems)
    }
}
