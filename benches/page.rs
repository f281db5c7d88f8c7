//! Browser benchmark of the release bundle: prints figures, asserts nothing.
//!
//! - Latency from an `input` event on `a1` until every view is repainted, p50/p95 over a
//!   scripted drag of a1 ([`STEPS`] steps), the page scrolled to where a designer works: the
//!   sweep chart in view, the (sticky) sliders beside it. With the page's bench hook (`window.humpBench`)
//!   the page measures itself and its figures are printed, twice: as the page runs (views far
//!   from the viewport are left out until they come near; the hook says which and how often),
//!   and with every view simulated and drawn each frame. Either way the drag is also timed
//!   from the driver: each step measured in the page with `performance.now()` from just before
//!   dispatching the event until the second `requestAnimationFrame` callback after it (the
//!   frame that shows the result has been produced), from a1's minimum to its maximum. The
//!   floor of that method, two frames with no event, is printed too.
//! - The bundle size: raw and gzip (level 9) bytes of `dist/*.wasm` and `dist/*.js`.
//! - The paper-size GA run (NIND 30, MAXGEN 1000: 27,030 evaluations, 20 speeds, car and
//!   truck, seed 1): first the pure wasm compute through the page's `window.humpBenchGa` (one
//!   blocking run on the page's thread: evaluations per second in wasm), then the run as a user
//!   sees it: the optimize panel set to the GA, 1000 generations, seed 1, Start, and the
//!   elapsed time the panel reports when it says "finished" (plus the driver's wall time from
//!   the click). Then a second run with a scripted a1 drag during it: input -> second frame
//!   while the optimizer runs, against the same floor. `HUMP_BENCH_MAXGEN=N` shortens both.
//!
//! Runs only when `HUMP_E2E_DIST` names the built bundle (`scripts/bench.sh` sets it):
//!
//! ```text
//! trunk build --release --offline && HUMP_E2E_DIST=dist cargo bench --bench page
//! ```

#[path = "../tests/e2e/support.rs"]
mod support;

use std::fs;
use std::io::Write;
use std::path::Path;

use flate2::write::GzEncoder;
use flate2::Compression;
use serde_json::{json, Value};

use support::{Browser, Step};

/// Steps of the scripted a1 drag.
const STEPS: usize = 60;

fn main() {
    let dist = match support::dist_dir() {
        Ok(Some(dist)) => dist,
        Ok(None) => {
            println!(
                "page bench: SKIPPED: set {}=dist (after `trunk build --release --offline`); \
                 scripts/bench.sh does",
                support::DIST_ENV
            );
            return;
        }
        Err(error) => {
            eprintln!("page bench: {error}");
            std::process::exit(1);
        }
    };
    println!("page bench: bundle {}", dist.display());
    if let Err(error) = bundle_size(&dist) {
        eprintln!("page bench: bundle size: {error}");
        std::process::exit(1);
    }
    let result = support::runtime().block_on(async {
        let browser = Browser::start(&dist).await?;
        let mut result = drag(&browser).await;
        if result.is_ok() {
            result = ga(&browser).await;
        }
        browser.close().await;
        result
    });
    if let Err(error) = result {
        eprintln!("page bench: {error}");
        std::process::exit(1);
    }
}

/// Prints raw and gzip sizes of the bundle's wasm and JS files.
fn bundle_size(dist: &Path) -> Step {
    let mut files: Vec<_> = fs::read_dir(dist)
        .map_err(|e| format!("{}: {e}", dist.display()))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| {
            p.is_file() && matches!(p.extension().and_then(|e| e.to_str()), Some("wasm" | "js"))
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(format!("no .wasm or .js files in {}", dist.display()));
    }
    let (mut raw_total, mut gz_total) = (0, 0);
    println!("bundle (gzip level 9):");
    for file in &files {
        let bytes = fs::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
        let mut gz = GzEncoder::new(Vec::new(), Compression::best());
        gz.write_all(&bytes).map_err(|e| e.to_string())?;
        let gz = gz.finish().map_err(|e| e.to_string())?.len();
        raw_total += bytes.len();
        gz_total += gz;
        let name = file.file_name().unwrap_or_default().to_string_lossy();
        println!("  {name:<40} {:>9} B raw {:>9} B gzip", bytes.len(), gz);
    }
    println!(
        "  {:<40} {raw_total:>9} B raw {gz_total:>9} B gzip ({:.1} KiB)",
        "total wasm + js",
        gz_total as f64 / 1024.0
    );
    Ok(())
}

/// Calls the page's promise-returning hook `window.<call>` (`arg` is its argument): the value
/// it resolves to, or its rejection as the error.
async fn call_hook(browser: &Browser, call: &str, arg: Value) -> Step<Value> {
    let script = format!(
        "const [arg, done] = arguments;\
         Promise.resolve(window.{call})\
           .then(r => done({{ ok: r }}), e => done({{ error: String(e) }}));"
    );
    let result = browser
        .js_async(&format!("window.{call}"), &script, vec![arg])
        .await?;
    match result.get("error") {
        Some(error) => Err(format!("window.{call} failed: {error}")),
        None => Ok(result.get("ok").cloned().unwrap_or(Value::Null)),
    }
}

/// Opens the page and times the drag, through the page's hook when it has one.
async fn drag(browser: &Browser) -> Step {
    browser.open().await?;
    // Where a designer works: the sweep chart in view (its bottom at the window's), the
    // sliders beside it (their column is sticky). Then two frames for the page to learn which
    // views are near.
    let at = browser
        .js_async(
            "scroll the sweep chart into view",
            "const done = arguments[0];\
             const c = document.getElementById('sweep-chart');\
             const r = c.getBoundingClientRect();\
             window.scrollTo(0, Math.max(0, window.scrollY + r.bottom + 8 - window.innerHeight));\
             requestAnimationFrame(() => requestAnimationFrame(() => {\
               const a = document.getElementById('a1').getBoundingClientRect();\
               done({ y: window.scrollY, h: window.innerHeight,\
                      a1_visible: a.top >= 0 && a.bottom <= window.innerHeight });\
             }));",
            vec![],
        )
        .await?;
    println!("page scrolled to the sweep chart: {at}");
    let hook = browser
        .js(
            "look for the bench hook",
            "return typeof window.humpBench === 'function';",
            vec![],
        )
        .await?;
    if hook == json!(true) {
        println!("input -> all views repainted: window.humpBench({STEPS}) (the page's hook)");
        report_hook(&call_hook(browser, "humpBench(arg)", json!(STEPS)).await?);
        println!(
            "input -> all views repainted, every view simulated and drawn each frame: \
             window.humpBench({STEPS}, true)"
        );
        report_hook(&call_hook(browser, "humpBench(arg, true)", json!(STEPS)).await?);
    } else {
        println!("input -> all views repainted: the page has no window.humpBench");
    }
    // Measured from outside as well, so that the figure does not rest on the page's own
    // bookkeeping.
    println!(
        "input -> two frames later, timed by the driver ({STEPS}-step drag of a1, \
         performance.now() around the input event and two animation frames):"
    );
    let range = browser
        .js(
            "read a1",
            "const el = document.getElementById('a1');\
             return el ? [Number(el.min || 0), Number(el.max || 100)] : null;",
            vec![],
        )
        .await?;
    let (min, max) = match range.as_array().map(|a| a.as_slice()) {
        Some([min, max]) => (min.as_f64().unwrap_or(0.0), max.as_f64().unwrap_or(100.0)),
        _ => return Err("#a1 is missing".into()),
    };
    let mut floor = Vec::new();
    for _ in 0..20 {
        floor.push(time_step(browser, None).await?.1);
    }
    // One warm-up step, then the drag.
    time_step(browser, Some(min)).await?;
    let (mut handler, mut repaint) = (Vec::new(), Vec::new());
    for i in 0..STEPS {
        let value = min + (max - min) * i as f64 / (STEPS - 1) as f64;
        let (h, r) = time_step(browser, Some(value)).await?;
        handler.push(h);
        repaint.push(r);
    }
    print_stats("input handler (synchronous)", &mut handler);
    print_stats("input -> second frame after it", &mut repaint);
    print_stats("floor: two frames, no input", &mut floor);
    Ok(())
}

/// The GA figures: the pure compute (the hook) and the panel's run, undisturbed and with a
/// drag of a1 during it.
async fn ga(browser: &Browser) -> Step {
    let generations: usize = std::env::var("HUMP_BENCH_MAXGEN")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    println!("paper-size GA run, NIND 30, MAXGEN {generations}, seed 1:");
    let hook = browser
        .js(
            "look for the GA bench hook",
            "return typeof window.humpBenchGa === 'function';",
            vec![],
        )
        .await?;
    if hook == json!(true) {
        let result = call_hook(browser, "humpBenchGa(arg)", json!(generations)).await?;
        println!("  pure wasm compute on the page's thread (window.humpBenchGa):");
        if let Some(fields) = result.as_object() {
            for (key, value) in fields {
                println!("    {key:<32} {value}");
            }
        }
    } else {
        println!("  pure wasm compute: the page has no window.humpBenchGa");
    }
    // The panel: the paper's settings, a fixed seed, nothing else going on.
    browser
        .js(
            "set the optimize panel",
            "const [n] = arguments;\
             const set = (id, v) => { const el = document.getElementById(id);\
               el.value = String(v);\
               for (const t of ['input', 'change'])\
                 el.dispatchEvent(new Event(t, { bubbles: true })); };\
             set('opt-case', '1'); set('opt-algorithm', 'ga'); set('opt-population', 30);\
             set('opt-generations', n); set('opt-ggap', 0.9); set('opt-preci', 24);\
             set('opt-seed', 1);\
             for (const id of ['opt-no-dip', 'opt-envelope']) {\
               const el = document.getElementById(id);\
               if (el.checked) { el.checked = false;\
                 el.dispatchEvent(new Event('change', { bubbles: true })); } }\
             for (const id of ['opt-min-length', 'opt-liftoff-car', 'opt-liftoff-truck']) set(id, '');\
             return true;",
            vec![json!(generations)],
        )
        .await?;
    let (text, wall) = panel_run(browser, false).await?;
    println!("  in the page (optimize panel, Start until \"finished\", no input meanwhile):");
    println!("    panel says: {text}");
    println!("    driver: click -> \"finished\" {:.2} s", wall / 1e3);
    // Again, with a drag of a1 while it runs: does the page still repaint within a frame?
    panel_run(browser, true).await?;
    Ok(())
}

/// Clicks Start and waits for "finished" (or, with `drag`, drags a1 during the run and then
/// clicks Stop). Returns the panel's status text and the wall time from the click, ms.
async fn panel_run(browser: &Browser, drag: bool) -> Step<(String, f64)> {
    browser
        .js(
            "start the run",
            "window.__humpGaDone = null;\
             const status = document.getElementById('opt-status');\
             const t0 = performance.now();\
             const done = () => { const text = status.textContent;\
               if (/^(finished|failed|stopped)/.test(text)) {\
                 window.__humpGaDone = { ms: performance.now() - t0, text }; mo.disconnect(); } };\
             const mo = new MutationObserver(done);\
             mo.observe(status, { childList: true, characterData: true, subtree: true });\
             document.getElementById('opt-start').click();\
             return true;",
            vec![],
        )
        .await?;
    if drag {
        let range = browser
            .js(
                "read a1",
                "const el = document.getElementById('a1');\
                 return [Number(el.min || 0), Number(el.max || 100)];",
                vec![],
            )
            .await?;
        let (min, max) = match range.as_array().map(|a| a.as_slice()) {
            Some([min, max]) => (min.as_f64().unwrap_or(0.0), max.as_f64().unwrap_or(100.0)),
            _ => return Err("#a1 is missing".into()),
        };
        // Let the run get going, then the floor and the drag while it runs.
        tokio::time::sleep(std::time::Duration::from_millis(500)).await;
        let mut floor = Vec::new();
        for _ in 0..20 {
            floor.push(time_step(browser, None).await?.1);
        }
        let (mut handler, mut repaint) = (Vec::new(), Vec::new());
        for i in 0..STEPS {
            let value = min + (max - min) * i as f64 / (STEPS - 1) as f64;
            let (h, r) = time_step(browser, Some(value)).await?;
            handler.push(h);
            repaint.push(r);
        }
        let status = browser
            .js(
                "read the status",
                "return document.getElementById('opt-status').textContent;",
                vec![],
            )
            .await?;
        let status = status.as_str().unwrap_or_default().to_string();
        println!("  a1 dragged during a run ({STEPS} steps; the run then: {status}):");
        print_stats("input handler (synchronous)", &mut handler);
        print_stats("input -> second frame after it", &mut repaint);
        print_stats("floor: two frames, no input", &mut floor);
        if !status.starts_with("running") {
            println!("    (the run was no longer running at the end of the drag)");
        }
        browser
            .js(
                "stop the run",
                "document.getElementById('opt-stop').click(); return true;",
                vec![],
            )
            .await?;
    }
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(600);
    loop {
        let done = browser
            .js("poll the run", "return window.__humpGaDone;", vec![])
            .await?;
        if let Some(text) = done.get("text").and_then(Value::as_str) {
            let ms = done.get("ms").and_then(Value::as_f64).unwrap_or(f64::NAN);
            return Ok((text.to_string(), ms));
        }
        if std::time::Instant::now() > deadline {
            return Err("the optimize panel did not finish within 600 s".into());
        }
        tokio::time::sleep(std::time::Duration::from_millis(200)).await;
    }
}

/// One step: sets a1 to `value` and dispatches `input` (or, with `None`, nothing), then
/// returns (ms in the synchronous handler, ms until the second animation frame).
async fn time_step(browser: &Browser, value: Option<f64>) -> Step<(f64, f64)> {
    let r = browser
        .js_async(
            "time one input event",
            "const [value, done] = arguments;\
             const el = document.getElementById('a1');\
             const t0 = performance.now();\
             if (value !== null) {\
               el.value = String(value);\
               el.dispatchEvent(new Event('input', { bubbles: true }));\
             }\
             const t1 = performance.now();\
             requestAnimationFrame(() => requestAnimationFrame(() =>\
               done([t1 - t0, performance.now() - t0])));",
            vec![value.map_or(Value::Null, |v| json!(v))],
        )
        .await?;
    match r.as_array().map(|a| a.as_slice()) {
        Some([h, t]) => Ok((
            h.as_f64().unwrap_or(f64::NAN),
            t.as_f64().unwrap_or(f64::NAN),
        )),
        _ => Err(format!("unexpected timing result {r}")),
    }
}

/// Prints what the page's hook returned: `{steps, p50_ms, p95_ms, ...}` field by field, a list
/// of milliseconds summarised, anything else as it came.
fn report_hook(result: &Value) {
    if let Some(fields) = result.as_object().filter(|o| o.contains_key("p50_ms")) {
        for (key, value) in fields {
            match value.as_f64() {
                Some(x) => println!("  {key:<34} {x:>9.2}"),
                None => println!("  {key:<34} {value}"),
            }
        }
        return;
    }
    match result.as_array() {
        Some(list) if !list.is_empty() && list.iter().all(Value::is_number) => {
            let mut ms: Vec<f64> = list.iter().filter_map(Value::as_f64).collect();
            print_stats("input -> all views repainted (hook)", &mut ms);
        }
        _ => println!("  hook result: {result}"),
    }
}

fn print_stats(label: &str, ms: &mut [f64]) {
    ms.sort_by(f64::total_cmp);
    let pct = |p: f64| ms[((ms.len() - 1) as f64 * p).round() as usize];
    let mean = ms.iter().sum::<f64>() / ms.len() as f64;
    println!(
        "  {label:<34} n={:<3} p50 {:>7.2} ms  p95 {:>7.2} ms  min {:>7.2}  max {:>7.2}  mean {:>7.2}",
        ms.len(),
        pct(0.5),
        pct(0.95),
        ms[0],
        ms[ms.len() - 1],
        mean
    );
}
