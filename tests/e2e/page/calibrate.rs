//! The calibrate section (issue 13 section 2): a CSV that is not a record is refused with
//! the core's message and the text stays; a synthetic record (the car with k_sf 21 000 N/m,
//! simulated by the library here, natively) fitted for k_sf alone in a short run shows its
//! progress in the worker, the overlay chart, the before/after table, and "Use this vehicle"
//! puts the fitted k_sf into the first lane's editor; a long run is cancelled by an edit of
//! the lane's k_sf. With `HUMP_E2E_CAL_BENCH=1` a run with
//! the default settings (40 generations of 20, polish 150) for k_sf and c_sf, as the first
//! calibration of `benches/calibrate.rs`, is timed as well.

use std::time::Instant;

use super::Run;
use crate::say;
use crate::support::{Step, MAX_WAIT};

/// The synthetic record: what `hump simulate --csv` writes for the car with k_sf 21 000 N/m
/// over the standard hump at 30 km/h.
fn synthetic_record() -> Result<String, String> {
    let truth = hump::model::Vehicle::preset("car")
        .and_then(|v| v.with("k_sf", 21_000.0))
        .map_err(|e| e.to_string())?;
    let profile = hump::profile::preset("standard").map_err(|e| e.to_string())?;
    hump::calibrate::job::simulated_csv(&truth, &profile, 30.0).map_err(|e| e.to_string())
}

impl Run<'_> {
    pub(super) async fn calibrate_section(&self) -> Step {
        let b = self.browser;
        self.click("reset-all").await?;
        self.settle().await?;
        b.js(
            "open the calibrate section",
            "const d = document.getElementById('calibrate'); d.open = true;\
             document.getElementById('cal-text').scrollIntoView(); return true;",
            vec![],
        )
        .await?;
        let mut problems = Vec::new();
        // A CSV that is not a record: the core's message, the text kept.
        let bad = "time,seat_acc_ms2\n0,1\n0.1,2\n";
        self.set_value("cal-text", bad, &["input"]).await?;
        self.click("cal-run").await?;
        let status = self.text("cal-status").await?;
        if !status.starts_with("Not run:") || !status.contains("no time column") {
            problems.push(format!("a CSV without t_s: status {status:?}"));
        }
        if self.value("cal-text").await? != bad {
            problems.push("the bad CSV's text was not kept".into());
        }
        // The synthetic record, k_sf alone, a short run.
        let csv = synthetic_record()?;
        self.set_value("cal-text", &csv, &["input"]).await?;
        self.set_value("cal-hump", "standard", &["change"]).await?;
        self.set_value("cal-speed", "30", &["change"]).await?;
        self.set_value("cal-generations", "3", &["change"]).await?;
        self.set_value("cal-population", "8", &["change"]).await?;
        self.set_value("cal-polish", "40", &["change"]).await?;
        b.js(
            "tick k_sf alone",
            "for (const c of document.querySelectorAll('#cal-free input[type=checkbox]'))\
               c.checked = c.value === 'k_sf';\
             return true;",
            vec![],
        )
        .await?;
        let blank = self.canvas("cal-chart").await?;
        let t0 = Instant::now();
        self.click("cal-run").await?;
        let progress = b
            .wait_until(
                "the calibration's progress",
                "const s = document.getElementById('cal-status').textContent;\
                 const stop = !document.getElementById('cal-stop').disabled;\
                 return /^Running in a worker: (generation [0-9]+ of 3|polish iteration [0-9]+)/.test(s)\
                   && stop ? s : null;",
                vec![],
                MAX_WAIT,
            )
            .await?;
        say(&format!("e2e:       calibration progress: {progress}"));
        let result = b
            .wait_until(
                "the calibration's result",
                "const box = document.getElementById('cal-result');\
                 if (box.hidden) return null;\
                 const row = document.querySelector('#cal-params-body tr[data-key=k_sf]');\
                 if (!row) return null;\
                 return { cells: [...row.cells].map(c => c.textContent.trim()),\
                          misfit: document.getElementById('cal-misfit').textContent,\
                          status: document.getElementById('cal-status').textContent };",
                vec![],
                MAX_WAIT,
            )
            .await?;
        let wall = t0.elapsed();
        say(&format!(
            "e2e:       calibration (k_sf, 3 generations of 8, polish 40) in {:.1} s: {result}",
            wall.as_secs_f64()
        ));
        let cells: Vec<String> = result["cells"]
            .as_array()
            .map(|a| {
                a.iter()
                    .map(|c| c.as_str().unwrap_or("").to_string())
                    .collect()
            })
            .unwrap_or_default();
        let fitted: Option<f64> = cells
            .get(4)
            .and_then(|c| c.split_whitespace().next())
            .and_then(|v| v.parse().ok());
        if cells.get(2).map(String::as_str) != Some("17000")
            || !fitted.is_some_and(|k| (k / 21_000.0 - 1.0).abs() < 0.01)
            || !cells.get(5).is_some_and(|c| c.starts_with("yes"))
        {
            problems.push(format!("the k_sf row: {cells:?}"));
        }
        if !result["misfit"]
            .as_str()
            .is_some_and(|m| m.contains("before") && m.contains("after"))
        {
            problems.push(format!("the misfit line: {}", result["misfit"]));
        }
        // The overlay is drawn: changed from the blank canvas, with many coloured pixels.
        let drawn = self.canvas("cal-chart").await?;
        let coloured = b
            .js(
                "count the overlay's coloured pixels",
                "const c = document.getElementById('cal-chart');\
                 const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;\
                 let n = 0;\
                 for (let i = 0; i < d.length; i += 4)\
                   if (Math.max(d[i], d[i+1], d[i+2]) - Math.min(d[i], d[i+1], d[i+2]) > 60) n++;\
                 return n;",
                vec![],
            )
            .await?;
        if drawn == blank || coloured.as_u64().unwrap_or(0) < 500 {
            problems.push(format!(
                "the overlay chart looks blank ({coloured} coloured pixels)"
            ));
        }
        b.js(
            "scroll to the chart",
            "document.getElementById('cal-status').scrollIntoView(); return true;",
            vec![],
        )
        .await?;
        self.shot("20-calibrate").await;
        // Use this vehicle: the first lane's k_sf follows.
        self.click("cal-use").await?;
        let k_sf = b
            .wait_until(
                "the first lane's k_sf to take the fitted value",
                "const v = Number(document.getElementById('lane0-k_sf').value);\
                 return Math.abs(v / 21000 - 1) < 0.01 ? v : null;",
                vec![],
                MAX_WAIT,
            )
            .await;
        match k_sf {
            Ok(v) => say(&format!("e2e:       lane0-k_sf = {v}")),
            Err(e) => problems.push(e),
        }
        let title = self.text("lane0-title").await?;
        if !title.starts_with("edited") {
            problems.push(format!("lane0-title after use: {title:?}"));
        }
        // A long run is cancelled by an edit of its lane's vehicle.
        self.set_value("cal-generations", "40", &["change"]).await?;
        self.click("cal-run").await?;
        b.wait_until(
            "the long run to start",
            "return /^Running in a worker: generation/\
               .test(document.getElementById('cal-status').textContent);",
            vec![],
            MAX_WAIT,
        )
        .await?;
        self.set_value("lane0-k_sf", "18000", &["change"]).await?;
        match b
            .wait_until(
                "the run to be cancelled by the lane's edit",
                "const s = document.getElementById('cal-status').textContent;\
                 return /^Cancelled: the first vehicle changed at generation [0-9]+ of 40/.test(s)\
                   && document.getElementById('cal-stop').disabled ? s : null;",
                vec![],
                MAX_WAIT,
            )
            .await
        {
            Ok(v) => say(&format!("e2e:       {v}")),
            Err(e) => problems.push(e),
        }
        if let Err(e) = self.inputs_survive_a_reload(&csv).await {
            problems.push(e);
        }
        if std::env::var_os("HUMP_E2E_CAL_BENCH").is_some() {
            self.time_default_calibration(&csv).await?;
        }
        b.js(
            "close the calibrate section",
            "document.getElementById('calibrate').open = false; return true;",
            vec![],
        )
        .await?;
        self.click("reset-all").await?;
        super::join(problems)
    }

    /// What was typed into the readings box and the calibrate section (not part of the design)
    /// comes back after a reload: the record, the seed, the generations, the ticks, the
    /// readings; nothing is fitted or run until asked, and the status lines say so.
    async fn inputs_survive_a_reload(&self, csv: &str) -> Step {
        let b = self.browser;
        let readings = "120\n118\n110\n104\n110\n118\n120";
        self.set_value("gauge-text", readings, &["input"]).await?;
        self.set_value("cal-seed", "7", &["change"]).await?;
        b.js(
            "tick c_sf alone, as a click would",
            "for (const c of document.querySelectorAll('#cal-free input[type=checkbox]')) {\
               c.checked = c.value === 'c_sf';\
               c.dispatchEvent(new Event('change', {bubbles: true}));\
             }\
             return true;",
            vec![],
        )
        .await?;
        b.wait_until(
            "the inputs to be kept",
            "const t = localStorage.getItem('hump-workspace');\
             return t && t.includes('\"cal-seed\":\"7\"') && t.includes('\"c_sf\"') ? t.length : null;",
            vec![],
            MAX_WAIT,
        )
        .await?;
        b.reload().await?;
        self.settle().await?;
        let kept = b
            .js(
                "read the inputs after the reload",
                "const v = id => document.getElementById(id).value;\
                 return { text: v('cal-text'), seed: v('cal-seed'), gens: v('cal-generations'),\
                   ticked: [...document.querySelectorAll('#cal-free input:checked')].map(c => c.value),\
                   gauge: v('gauge-text'),\
                   status: document.getElementById('cal-status').textContent,\
                   report: document.getElementById('gauge-report').textContent };",
                vec![],
            )
            .await?;
        say(&format!(
            "e2e:       after a reload: seed {}, generations {}, ticked {}, record of {} characters; {}",
            kept["seed"],
            kept["gens"],
            kept["ticked"],
            kept["text"].as_str().map_or(0, str::len),
            kept["status"]
        ));
        let mut problems = Vec::new();
        if kept["text"].as_str() != Some(csv) {
            problems.push("the record was not kept".to_string());
        }
        if kept["seed"] != "7" || kept["gens"] != "40" {
            problems.push(format!(
                "seed {} and generations {}",
                kept["seed"], kept["gens"]
            ));
        }
        if kept["ticked"] != serde_json::json!(["c_sf"]) {
            problems.push(format!("ticked {}", kept["ticked"]));
        }
        if kept["gauge"].as_str() != Some(readings) {
            problems.push(format!("the readings read {}", kept["gauge"]));
        }
        if !kept["status"]
            .as_str()
            .is_some_and(|s| s.starts_with("The record and settings of the last visit are back"))
            || !kept["report"]
                .as_str()
                .is_some_and(|s| s.starts_with("The readings of the last visit are back"))
        {
            problems.push(format!("status {} / {}", kept["status"], kept["report"]));
        }
        // Leave nothing behind for the checks after this one.
        b.js(
            "forget the kept inputs",
            "localStorage.removeItem('hump-workspace');\
             document.getElementById('gauge-text').value = '';\
             document.getElementById('gauge-report').textContent = '';\
             document.getElementById('calibrate').open = true; return true;",
            vec![],
        )
        .await?;
        super::join(problems)
    }

    /// A run with the default settings (40 generations of 20, polish 150, seed 1) for k_sf and
    /// c_sf of the synthetic record from the car preset: its wall time.
    async fn time_default_calibration(&self, csv: &str) -> Step {
        let b = self.browser;
        self.click("reset-all").await?;
        self.settle().await?;
        self.set_value("cal-text", csv, &["input"]).await?;
        for (id, v) in [
            ("cal-generations", "40"),
            ("cal-population", "20"),
            ("cal-polish", "150"),
            ("cal-seed", "1"),
        ] {
            self.set_value(id, v, &["change"]).await?;
        }
        b.js(
            "tick k_sf and c_sf",
            "for (const c of document.querySelectorAll('#cal-free input[type=checkbox]'))\
               c.checked = ['k_sf', 'c_sf'].includes(c.value);\
             return true;",
            vec![],
        )
        .await?;
        let t0 = Instant::now();
        self.click("cal-run").await?;
        // Every wait is bounded by MAX_WAIT: wait again while the run goes on (10 min at most).
        let script = "const s = document.getElementById('cal-status').textContent;\
                      return /^Done:/.test(s) ? s : null;";
        let mut done = None;
        for _ in 0..20 {
            match b
                .wait_until("the default calibration", script, vec![], MAX_WAIT)
                .await
            {
                Ok(v) => {
                    done = Some(v);
                    break;
                }
                Err(e) if e.contains("timed out") => {
                    say(&format!("e2e:       {}", self.text("cal-status").await?));
                }
                Err(e) => return Err(e),
            }
        }
        let Some(done) = done else {
            self.click("cal-stop").await?;
            return Err("the default calibration did not end in 10 minutes".into());
        };
        say(&format!(
            "e2e:       BENCH calibration in the page (k_sf, c_sf; 40 x 20, polish 150): {:.1} s wall; {done}",
            t0.elapsed().as_secs_f64()
        ));
        Ok(())
    }
}
