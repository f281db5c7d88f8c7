//! Computing results: the sweeps (at once, or progressively over frames), the lift-off and
//! bottoming speeds, and the watched crossings.

use super::*;

/// A sweep that computes only what `want` asks for (figures not computed are NaN).
pub(super) fn sweep_with(
    ev: &Evaluator,
    profile: &Profile,
    speeds: &[f64],
    want: Want,
) -> Result<SpeedSweep, String> {
    ev.sweep_with(profile, speeds, want)
        .map_err(|e| e.to_string())
}

/// Evaluation time a frame gives a sweep in progress, ms, from the start of the frame's
/// evaluation (an enveloped road's filter counts): with the rest of the frame's work (the
/// numbers, the redrawn charts, the browser's commit, about 6 ms) it stays within a 60 Hz
/// frame.
pub(super) const PROGRESS_BUDGET_MS: f64 = 7.0;

/// What the two lanes' point-contact sweeps may cost in a frame of a drag, ms: the grid is
/// thinned to every 2nd to 4th speed when the whole grid would cost more (the published truck
/// and the fire engine, about 5 ms a sweep each in wasm on the 2-core VM), and filled in once
/// the design rests ([`crate::metrics::thinned`]). With the rest of a drag frame (drawing
/// the profile and the sweep chart, the numbers, the browser's commit) it keeps the frame
/// within 60 Hz.
pub(super) const DRAG_SWEEP_BUDGET_MS: f64 = 4.0;

impl Page {
    // ---------- evaluation and drawing ----------

    pub(super) fn compute_and_draw(&mut self) {
        let t0 = dom::now_ms();
        self.work_t0 = t0;
        self.sched.computed();
        if let Err(e) = self.compute() {
            message(&format!("Evaluation failed: {e}"));
        }
        self.draw_all();
        self.compute_ms.push(dom::now_ms() - t0);
        if self.compute_ms.len() > 500 {
            self.compute_ms.remove(0);
        }
    }

    pub(super) fn speeds(&self) -> Result<Vec<f64>, String> {
        let s = &self.design.settings;
        speed_grid(s.speed_from_kmh, s.speed_to_kmh, s.speed_step_kmh).map_err(|e| e.to_string())
    }

    /// The road vehicle `k` sees: the enveloped one when a filter is chosen.
    pub(super) fn road(&self, k: usize) -> &Profile {
        self.roads[k]
            .as_ref()
            .map_or(&self.design.profile, |(p, _)| p)
    }

    pub(super) fn compute(&mut self) -> Result<(), String> {
        let s = self.design.settings.clone();
        let p = self.design.profile.clone();
        let figure = self.figure();
        let t0 = dom::now_ms();
        for k in 0..2 {
            self.roads[k] = match s.enveloping.for_vehicle(self.vehicle(k)) {
                None => None,
                Some(env) => {
                    Some(envelope_with_step(&p, &env, ENVELOPE_STEP_M).map_err(|e| e.to_string())?)
                }
            };
        }
        if s.enveloping != TireFilter::None {
            self.record("envelope", dom::now_ms() - t0);
        }
        // Options that need a simulated crossing per speed get a coarser grid.
        let enveloped = s.enveloping != TireFilter::None;
        let mtvv = figure == Figure::Mtvv;
        let want = figure.want();
        self.bottoming = [None, None];
        self.verdict_changed();
        if mtvv || enveloped || s.travel_limits {
            // A simulated crossing per speed (1-2 ms each in wasm): the sweep is filled in
            // over frames, coarse to fine, within a budget per frame (see `ProgressiveSweep`).
            let step = if mtvv {
                COARSE_MTVV_KMH
            } else {
                COARSE_ENVELOPED_KMH
            }
            .max(s.speed_step_kmh);
            let speeds =
                speed_grid(s.speed_from_kmh, s.speed_to_kmh, step).map_err(|e| e.to_string())?;
            let travel = s
                .travel_limits
                .then(|| [0, 1].map(|k| PiecewiseOptions::with_travel_limits(self.vehicle(k))));
            if travel.is_none() {
                self.ensure_travel()?;
            }
            self.fill = None;
            self.progress = Some(ProgressiveSweep::new(speeds, step, mtvv, travel));
            self.advance_progress()?;
        } else {
            self.progress = None;
            let all = self.speeds()?;
            // While the design moves, a thinned grid if the whole one would not fit the
            // frame; the rest once it rests.
            let stride = if self.sched.live() {
                thinned::stride_for(all.len(), self.sweep_ms_per_speed, DRAG_SWEEP_BUDGET_MS)
            } else {
                1
            };
            let (speeds, rest) = thinned::split(&all, stride);
            self.fill = (!rest.is_empty()).then_some(rest);
            self.grid_note = if stride > 1 {
                format!(
                    "every {} km/h while the design moves",
                    stride as f64 * s.speed_step_kmh
                )
            } else {
                String::new()
            };
            let sweeps = self.sweep_lanes(&speeds, want, ["sweep car", "sweep truck"])?;
            self.set_sweeps(sweeps)?;
            self.mtvv = None;
        }
        let ref_want = if mtvv { Want::SeatAndLoads } else { want };
        if self.refs_stale || ref_want.rank() > self.ref_want.rank() {
            let t0 = dom::now_ms();
            let speeds = self.speeds()?;
            self.refs_stale = false;
            self.ref_want = ref_want;
            self.ref_sweeps.clear();
            let mut refs: Vec<(String, Profile)> = Vec::new();
            if let Some(std) = &self.standard {
                refs.push(("standard hump".into(), std.clone()));
            }
            for (i, pin) in self.design.pinned.iter().enumerate() {
                refs.push((format!("pin {}", i + 1), pin.clone()));
            }
            for (label, prof) in refs {
                let a = sweep_with(&self.ev[0], &prof, &speeds, ref_want)?;
                let b = sweep_with(&self.ev[1], &prof, &speeds, ref_want)?;
                self.ref_sweeps.push((label, [a, b]));
            }
            self.record("reference sweeps", dom::now_ms() - t0);
        }
        if self.crossing_views_near() || self.bench_all_views {
            self.crossings_stale = false;
            self.compute_crossings()
        } else {
            self.crossings_stale = true;
            self.crossings_skipped += 1;
            Ok(())
        }
    }

    /// Both lanes' point-contact sweeps of `speeds`, each timed under its name; what they cost
    /// per speed is kept for the drag's stride.
    fn sweep_lanes(
        &mut self,
        speeds: &[f64],
        want: Want,
        names: [&'static str; 2],
    ) -> Result<[SpeedSweep; 2], String> {
        let t0 = dom::now_ms();
        let mut sweeps = Vec::with_capacity(2);
        for (k, name) in names.into_iter().enumerate() {
            let road = self.road(k).clone();
            sweeps.push(self.timed(name, |app| sweep_with(&app.ev[k], &road, speeds, want))?);
        }
        if !speeds.is_empty() {
            self.sweep_ms_per_speed = (dom::now_ms() - t0) / speeds.len() as f64;
        }
        sweeps
            .try_into()
            .map_err(|_| "two sweeps expected".to_string())
    }

    /// Publishes the sweeps with their lift-off speeds (refined from the sweeps' grid).
    fn set_sweeps(&mut self, sweeps: [SpeedSweep; 2]) -> Result<(), String> {
        for (k, sweep) in sweeps.iter().enumerate() {
            let name = ["lift-off car", "lift-off truck"][k];
            let road = self.road(k).clone();
            self.liftoff[k] = self
                .timed(name, |app| {
                    app.ev[k].liftoff_speed_from_sweep(&road, sweep, 0.05)
                })
                .map_err(|e| e.to_string())?;
        }
        self.sweeps = Some(sweeps);
        Ok(())
    }

    /// Sweeps the speeds a drag's thinned sweep left out and merges them in: the sweeps, the
    /// lift-off speeds and the chart are the whole grid's again.
    pub(super) fn fill_sweeps(&mut self) -> Result<(), String> {
        let Some(rest) = self.fill.take() else {
            return Ok(());
        };
        if self.sweeps.is_none() {
            return Ok(());
        }
        let want = self.figure().want();
        // On an error the thinned sweeps stay shown (the message says what failed).
        let more = self.sweep_lanes(&rest, want, ["fill car", "fill truck"])?;
        let Some(thin) = &self.sweeps else {
            return Ok(());
        };
        let merged = [0, 1].map(|k| thinned::merge(&thin[k], &more[k]));
        self.grid_note = String::new();
        self.set_sweeps(merged)
    }

    /// Runs the sweep in progress (see [`ProgressiveSweep`]) until [`PROGRESS_BUDGET_MS`]
    /// after the frame's evaluation began: a unit of work (one vehicle's crossing, or one
    /// bisection step) is started only if, at the cost of the last one, it ends within the
    /// budget (the first one always; an enveloped road's filter may have used some of it).
    /// Publishes what is done as the sweeps, the MTVV values and the lift-off and bottoming
    /// speeds (from the speeds done so far until the bisections have run).
    pub(super) fn advance_progress(&mut self) -> Result<(), String> {
        let Some(mut p) = self.progress.take() else {
            return Ok(());
        };
        let t0 = dom::now_ms();
        let refining = p.stage() == Stage::Refining;
        let work_t0 = self.work_t0;
        let roads = [self.road(0), self.road(1)];
        let lanes: [Lane<'_>; 2] = std::array::from_fn(|k| Lane {
            ev: &self.ev[k],
            road: roads[k],
            travel: self.travel[k].as_ref(),
        });
        let mut last_start = t0;
        let mut more = || {
            let now = dom::now_ms();
            let last = now - last_start;
            last_start = now;
            now - work_t0 + last <= PROGRESS_BUDGET_MS
        };
        let r = p.advance(&lanes, &mut more);
        let name = if refining {
            "lift-off and bottoming bisection"
        } else {
            "sweep speeds"
        };
        self.record(name, dom::now_ms() - t0);
        r.map_err(|e| e.to_string())?;
        for k in 0..2 {
            self.liftoff[k] = p.liftoff_kmh(k);
            self.bottoming[k] = Some(p.bottoming_kmh(k));
        }
        self.sweeps = Some([p.sweep(0), p.sweep(1)]);
        self.mtvv = p.has_mtvv().then(|| [p.mtvv_ms2(0), p.mtvv_ms2(1)]);
        let step = p.step_kmh();
        self.grid_note = match p.stage() {
            Stage::Complete => format!("every {step} km/h"),
            Stage::Speeds { done, all } => {
                format!("every {step} km/h, {done} of {all} speeds so far")
            }
            Stage::Refining => {
                format!("every {step} km/h, refining the lift-off and bottoming speeds")
            }
        };
        self.progress = Some(p);
        Ok(())
    }

    /// Builds each lane's linear travel against its limits if it is not there.
    pub(super) fn ensure_travel(&mut self) -> Result<(), String> {
        for k in 0..2 {
            if self.travel[k].is_none() {
                let limits = self.vehicle(k).travel_limits();
                self.travel[k] =
                    Some(LinearTravel::new(&self.ev[k], &limits).map_err(|e| e.to_string())?);
            }
        }
        Ok(())
    }

    /// The bottoming speeds where the linear model's travel reaches the stops, on the sweep's
    /// grid (a frame of its own when nothing else is to do: about as much work as the sweep).
    pub(super) fn compute_bottoming(&mut self) -> Result<(), String> {
        let t0 = dom::now_ms();
        self.ensure_travel()?;
        let speeds = self.speeds()?;
        for k in 0..2 {
            if let Some(t) = &self.travel[k] {
                let road = self.road(k);
                self.bottoming[k] = Some(
                    t.bottoming_speed(road, &speeds, SPEED_TOL_KMH)
                        .map_err(|e| e.to_string())?,
                );
            }
        }
        self.record("bottoming (linear travel)", dom::now_ms() - t0);
        Ok(())
    }

    /// One of the views of the watched crossings is near the viewport.
    pub(super) fn crossing_views_near(&self) -> bool {
        self.comfort_near
            || self.near[View::Animation as usize]
            || self.near[View::Histories as usize]
    }

    /// Simulates the watched crossings if they are stale and shows them (their views came
    /// near, or an export needs them).
    pub(super) fn refresh_crossings(&mut self) {
        if !self.crossings_stale {
            return;
        }
        self.crossings_stale = false;
        if let Err(e) = self.compute_crossings() {
            message(&format!("Evaluation failed: {e}"));
        }
        for v in [View::Animation, View::Histories] {
            self.stale[v as usize] = true;
        }
        self.draw_near();
        self.draw_comfort();
    }

    /// The watched crossings at the chosen speed, with the chosen contact and road, their
    /// comfort figures and (unilateral) flights. Times are on the point-contact axis (t = 0:
    /// the front wheel at the hump's leading edge), also for an enveloped road.
    pub(super) fn compute_crossings(&mut self) -> Result<(), String> {
        let v = self.design.settings.crossing_kmh;
        let v_ms = crate::kmh_to_ms(v);
        let contact = self.design.settings.contact;
        let travel = self.design.settings.travel_limits;
        let mut crossings = Vec::with_capacity(2);
        let mut flights = Vec::with_capacity(2);
        let mut comforts = Vec::with_capacity(2);
        for k in 0..2 {
            let name = ["crossing car", "crossing truck"][k];
            let road = self.road(k).clone();
            let lead = self.roads[k].as_ref().map_or(0.0, |(_, l)| *l);
            let (mut c, f) =
                self.timed(name, |app| -> Result<(Crossing, Option<Flights>), String> {
                    if contact == Contact::Linear && !travel {
                        return Ok((
                            app.ev[k].crossing(&road, v).map_err(|e| e.to_string())?,
                            None,
                        ));
                    }
                    // Unilateral tires, stops, or both: the piecewise engine.
                    let opts = PiecewiseOptions {
                        contact,
                        travel_limits: travel.then(|| app.vehicle(k).travel_limits()),
                        ..PiecewiseOptions::default()
                    };
                    let run = simulate_piecewise(
                        app.ev[k].model(),
                        &road,
                        v_ms,
                        &app.ev[k].options().sim,
                        &opts,
                    )
                    .map_err(|e| e.to_string())?;
                    Ok((
                        run.crossing,
                        Some(Flights {
                            airborne: run.airborne,
                            tires: run.tires,
                            unilateral: contact == Contact::Unilateral,
                            stops: run.stops,
                        }),
                    ))
                })?;
            if lead > 0.0 {
                let shift = crate::profile::envelope::lead_time_s(lead, v_ms);
                c.t.iter_mut().for_each(|t| *t -= shift);
            }
            let cf = self.timed(["comfort car", "comfort truck"][k], |_| comfort(&c));
            comforts.push(cf);
            crossings.push(c);
            flights.push(f);
        }
        let [a, b]: [Crossing; 2] = crossings
            .try_into()
            .map_err(|_| "two crossings expected".to_string())?;
        self.crossings = Some([a, b]);
        self.side_extents.set(None);
        let [a, b]: [ComfortReport; 2] = comforts
            .try_into()
            .map_err(|_| "two comfort reports expected".to_string())?;
        self.comforts = Some([a, b]);
        self.flights = match (flights.pop().flatten(), flights.pop().flatten()) {
            (Some(truck), Some(car)) => Some([car, truck]),
            _ => None,
        };
        let end = self.crossing_end();
        if self.anim_t > end {
            self.anim_t = 0.0;
        }
        Ok(())
    }
}
