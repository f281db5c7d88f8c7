//! Unilateral tire contact: a tire can push on the road but not pull (docs/beyond.md).
//!
//! The paper's model (and [`super::simulate`]) keeps every tire bonded to the road, so above the
//! lift-off speed the total tire load N_i goes negative. Here a wheel whose load would go below
//! zero leaves the road: its tire spring and damper drop out of K, C and the road input, and
//! the wheel flies under its suspension force and its share of gravity until it lands again.
//!
//! The system is piecewise linear. Each contact configuration (front on/off × rear on/off) is
//! its own linear system ẋ = A_c x + B_c u + d_c, where d_c carries the static load W_i that an
//! airborne tire no longer supplies (displacements stay measured from the static equilibrium of
//! the bonded vehicle). Each configuration is stepped exactly (matrix exponential, road held
//! first-order, as in [`super::simulate`]) on the same time grid as the linear engine; a
//! switching event inside a step is located by bisection on the exact partial-step propagator
//! e^{A_c s} (discretised afresh for each trial s) to [`UnilateralOptions::event_tol_s`]:
//!
//! - in contact, tire i lifts off when N_i = W_i + k_i (u_i − z_wi) + c_i (u̇_i − ż_wi) < 0;
//! - airborne, it lands when both the tire deflection term g_i = W_i + k_i (u_i − z_wi) ≥ 0
//!   (the wheel is down to its loaded-tire height over the road) and the load it would carry,
//!   N_i ≥ 0 (so a damped tire does not land while the damper would still pull).
//!
//! At a switch q and q̇ are continuous; the internal coordinate p = q̇ − M⁻¹C_t u is re-mapped
//! because C_t changes. Until the first lift-off the run is the linear engine's, step for step.
//!
//! ```
//! use hump::{model::Vehicle, profile::preset, sim::{unilateral::simulate_unilateral, SimOptions}};
//! let car = Vehicle::preset("car").unwrap().build().unwrap();
//! let bump = preset("short-bump").unwrap();
//! let run = simulate_unilateral(&car, &bump, 40.0 / 3.6, &SimOptions::default()).unwrap();
//! assert!(run.tires[0].airborne_s > 0.0); // the front wheel is thrown off the road
//! ```

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::{probe, Crossing, SimOptions, StateSpace, Underbody};
use crate::error::{Error, Result};
use crate::model::VehicleModel;
use crate::profile::{Profile, ProfileSampler};

/// How tires meet the road.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Contact {
    /// The paper's model: tires bonded to the road (loads may go negative). The default.
    #[default]
    Linear,
    /// Tires push but cannot pull: wheels leave the road and land again.
    Unilateral,
}

/// Settings of the unilateral engine.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct UnilateralOptions {
    /// Time tolerance of a located lift-off or landing, s (> 0; default 1e-9).
    pub event_tol_s: f64,
    /// Window after a touchdown in which the landing impact load is the peak N, s
    /// (> 0; default 0.1, about one wheel-hop period).
    pub impact_window_s: f64,
    /// Most contact switches in one run (default 10 000); more is an error (chattering).
    pub max_events: usize,
}

impl Default for UnilateralOptions {
    fn default() -> Self {
        UnilateralOptions {
            event_tol_s: 1e-9,
            impact_window_s: 0.1,
            max_events: 10_000,
        }
    }
}

impl UnilateralOptions {
    /// Checks the settings.
    pub fn validate(&self) -> Result<()> {
        crate::error::positive("event_tol_s", self.event_tol_s)?;
        crate::error::positive("impact_window_s", self.impact_window_s)?;
        Ok(())
    }
}

/// One flight of one wheel.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Flight {
    /// Lift-off time, s.
    pub start_s: f64,
    /// Touchdown time, s (None: still airborne when the run ended).
    pub end_s: Option<f64>,
    /// Airborne time, s (to the end of the run if it did not land).
    pub duration_s: f64,
    /// Peak total tire load within the impact window after touchdown, N.
    pub landing_load_n: Option<f64>,
    /// When that peak occurs, s.
    pub landing_load_at_s: Option<f64>,
}

/// Flights of one tire.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TireFlights {
    /// Every flight, in order.
    pub flights: Vec<Flight>,
    /// Total airborne time, s.
    pub airborne_s: f64,
    /// Largest landing impact load over the flights, N.
    pub max_landing_load_n: Option<f64>,
}

/// A crossing with unilateral tires.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UnilateralCrossing {
    /// The time histories (tire loads are 0 while airborne; samples are added at every
    /// lift-off and landing).
    pub crossing: Crossing,
    /// Per sample, whether the front / rear wheel is airborne.
    pub airborne: [Vec<bool>; 2],
    /// DOF velocities q̇ per sample, m/s or rad/s.
    pub qd: Vec<Vec<f64>>,
    /// Front and rear tire flights.
    pub tires: [TireFlights; 2],
}

impl UnilateralCrossing {
    /// Whether any wheel left the road.
    pub fn any_flight(&self) -> bool {
        self.tires.iter().any(|t| !t.flights.is_empty())
    }
}

/// Both tires on the road.
const BOTH: usize = 0b11;

/// One contact configuration: bit i set = tire i (0 front, 1 rear) on the road.
struct Config {
    ss: StateSpace,
    /// Constant term d_c of ẋ (the static loads of airborne tires), or None when zero.
    force: Option<DVector<f64>>,
    cache: Vec<Step>,
}

/// x⁺ = Φ x + Γ0 u0 + Γ1 u1 + γ.
struct Step {
    h: f64,
    phi: DMatrix<f64>,
    g0: DMatrix<f64>,
    g1: DMatrix<f64>,
    gc: Option<DVector<f64>>,
}

impl Step {
    fn apply(&self, x: &DVector<f64>, u0: &DVector<f64>, u1: &DVector<f64>) -> DVector<f64> {
        // Same expression as the linear engine so the bonded configuration matches it exactly.
        let y = &self.phi * x + &self.g0 * u0 + &self.g1 * u1;
        match &self.gc {
            Some(c) => y + c,
            None => y,
        }
    }
}

impl Config {
    fn new(model: &VehicleModel, bonded: &StateSpace, mask: usize) -> Result<Config> {
        if mask == BOTH {
            return Ok(Config {
                ss: bonded.clone(),
                force: None,
                cache: Vec::new(),
            });
        }
        let mut m = model.clone();
        let n = m.asm.dofs();
        let mut f = DVector::zeros(n);
        for (i, &ti) in model.roles.tires.iter().enumerate() {
            if mask & (1 << i) != 0 {
                continue;
            }
            let tire = &model.layout.tires[ti];
            let w = m.asm.z_dof[tire.wheel];
            m.asm.stiffness[(w, w)] -= tire.stiffness;
            m.asm.damping[(w, w)] -= tire.damping;
            m.asm.tire_stiffness[(w, ti)] = 0.0;
            m.asm.tire_damping[(w, ti)] = 0.0;
            f[w] -= model.static_loads_n[ti];
        }
        let mut ss = StateSpace::new(&m)?;
        let acc = f.component_div(&m.asm.mass);
        let mut force = DVector::zeros(2 * n);
        force.rows_mut(n, n).copy_from(&acc);
        // Accelerations gain the constant M⁻¹f (zero away from the wheels, kept for clarity).
        let roles = &model.roles;
        let asm = &model.asm;
        let acc_dofs = [
            (probe::SEAT_ACC, Some(asm.z_dof[roles.seat])),
            (probe::BODY_ACC, Some(asm.z_dof[roles.reported_body])),
            (probe::PITCH_ACC, asm.theta_dof[roles.reported_body]),
        ];
        for (p, dof) in acc_dofs {
            if let Some(d) = dof {
                ss.probes[p].offset += acc[d];
            }
        }
        for (i, p) in [probe::LOAD_FRONT, probe::LOAD_REAR]
            .into_iter()
            .enumerate()
        {
            if mask & (1 << i) == 0 {
                let pr = &mut ss.probes[p];
                pr.x_row.fill(0.0);
                pr.u_row.fill(0.0);
                pr.ud_row.fill(0.0);
                pr.offset = 0.0;
            }
        }
        Ok(Config {
            ss,
            force: Some(force),
            cache: Vec::new(),
        })
    }

    /// Exact step of length h (first-order hold on u, the constant term held).
    fn discretise(&self, h: f64) -> Step {
        match &self.force {
            None => {
                let d = self.ss.discretise(h);
                Step {
                    h,
                    phi: d.phi,
                    g0: d.gamma0,
                    g1: d.gamma1,
                    gc: None,
                }
            }
            Some(force) => {
                let mut aug = self.ss.clone();
                let (ns, nt) = (self.ss.b.nrows(), self.ss.b.ncols());
                let mut b = DMatrix::zeros(ns, nt + 1);
                b.columns_mut(0, nt).copy_from(&self.ss.b);
                b.column_mut(nt).copy_from(force);
                aug.b = b;
                let d = aug.discretise(h);
                let gc = d.gamma0.column(nt) + d.gamma1.column(nt);
                Step {
                    h,
                    phi: d.phi,
                    g0: d.gamma0.columns(0, nt).into_owned(),
                    g1: d.gamma1.columns(0, nt).into_owned(),
                    gc: Some(gc),
                }
            }
        }
    }

    /// Index of the cached step of length h.
    fn cached(&mut self, h: f64) -> usize {
        if let Some(i) = self.cache.iter().position(|d| (d.h - h).abs() <= 1e-12 * h) {
            return i;
        }
        let s = self.discretise(h);
        self.cache.push(s);
        self.cache.len() - 1
    }
}

/// Per-tire data the event functions need.
struct TireData {
    /// Layout index of the tire (its road input column).
    input: usize,
    /// Wheel DOF.
    dof: usize,
    k: f64,
    c: f64,
    w: f64,
}

/// The engine's running state.
struct Engine<'a> {
    configs: Vec<Config>,
    tires: [TireData; 2],
    n: usize,
    mask: usize,
    x: DVector<f64>,
    opts: &'a UnilateralOptions,
    events: usize,
    /// (time, tire, lifted off?) of every switch.
    log: Vec<(f64, usize, bool)>,
}

impl Engine<'_> {
    /// q̇ from the internal state of configuration `mask`.
    fn velocities(&self, mask: usize, x: &DVector<f64>, u: &DVector<f64>) -> DVector<f64> {
        x.rows(self.n, self.n).into_owned() + &self.configs[mask].ss.mct * u
    }

    /// Bit mask of the tires that want to switch at (x, u, u̇) in configuration `mask`.
    fn switching(
        &self,
        mask: usize,
        x: &DVector<f64>,
        u: &DVector<f64>,
        ud: &DVector<f64>,
    ) -> usize {
        let qd = self.velocities(mask, x, u);
        let mut out = 0;
        for (i, t) in self.tires.iter().enumerate() {
            let g = t.w + t.k * (u[t.input] - x[t.dof]);
            let load = g + t.c * (ud[t.input] - qd[t.dof]);
            let on = mask & (1 << i) != 0;
            let flips = if on {
                load < 0.0
            } else {
                g >= 0.0 && load >= 0.0
            };
            if flips {
                out |= 1 << i;
            }
        }
        out
    }

    /// Advances over one grid step [ta, tb] (length h, inputs ua → ub), locating switches.
    /// Records at every switch strictly inside the step and at tb.
    fn step(
        &mut self,
        ta: f64,
        tb: f64,
        ua: &DVector<f64>,
        ub: &DVector<f64>,
        rec: &mut Recorder,
    ) -> Result<()> {
        let h = tb - ta;
        let slope = (ub - ua) / h;
        let mut t = ta;
        let mut u0 = ua.clone();
        loop {
            let rem = tb - t;
            let full = t == ta;
            let mask = self.mask;
            let x_end = if full {
                let i = self.configs[mask].cached(h);
                self.configs[mask].cache[i].apply(&self.x, &u0, ub)
            } else {
                self.configs[mask].discretise(rem).apply(&self.x, &u0, ub)
            };
            let mut hi = None;
            if self.switching(mask, &x_end, ub, &slope) != 0 {
                hi = Some(rem);
            } else if full {
                // A flight shorter than a step could start and end inside it: look at the middle.
                let i = self.configs[mask].cached(0.5 * h);
                let um = &u0 + &slope * (0.5 * h);
                let xm = self.configs[mask].cache[i].apply(&self.x, &u0, &um);
                if self.switching(mask, &xm, &um, &slope) != 0 {
                    hi = Some(0.5 * h);
                }
            }
            let Some(mut hi) = hi else {
                self.x = x_end;
                rec.record(tb, &self.x, self.mask, self);
                return Ok(());
            };
            // Bisection on the exact partial-step propagator: no switch at lo, a switch at hi.
            let mut lo = 0.0;
            let propagate = |s: f64, cfg: &Config, x: &DVector<f64>| {
                let us = &u0 + &slope * s;
                let xs = cfg.discretise(s).apply(x, &u0, &us);
                (xs, us)
            };
            while hi - lo > self.opts.event_tol_s {
                let mid = 0.5 * (lo + hi);
                let (xm, um) = propagate(mid, &self.configs[mask], &self.x);
                if self.switching(mask, &xm, &um, &slope) != 0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let (mut xe, ue) = propagate(hi, &self.configs[mask], &self.x);
            let flipped = self.switching(mask, &xe, &ue, &slope);
            let new_mask = mask ^ flipped;
            // q̇ is continuous: p_new = p_old + (M⁻¹C_t,old − M⁻¹C_t,new) u.
            let dp = (&self.configs[mask].ss.mct - &self.configs[new_mask].ss.mct) * &ue;
            let mut p = xe.rows_mut(self.n, self.n);
            p += dp;
            let te = t + hi;
            for i in 0..2 {
                if flipped & (1 << i) != 0 {
                    self.log.push((te, i, mask & (1 << i) != 0));
                }
            }
            self.events += 1;
            if self.events > self.opts.max_events {
                return Err(Error::Numerical {
                    what: "unilateral tire contact".into(),
                    reason: format!(
                        "more than {} contact switches (chattering contact near t = {te} s)",
                        self.opts.max_events
                    ),
                });
            }
            self.x = xe;
            self.mask = new_mask;
            t = te;
            u0 = ue;
            if tb - t <= 1e-3 * h {
                // The switch is at the step's end: finish the sliver without an extra sample.
                if tb > t {
                    self.x = self.configs[new_mask]
                        .discretise(tb - t)
                        .apply(&self.x, &u0, ub);
                }
                rec.record(tb, &self.x, self.mask, self);
                return Ok(());
            }
            if t - ta > 1e-3 * h {
                rec.record(t, &self.x, self.mask, self);
            }
        }
    }
}

/// Runs one crossing at speed `v` (m/s) with unilateral tires, on the linear engine's time grid
/// (same [`SimOptions`]) and default [`UnilateralOptions`].
pub fn simulate_unilateral(
    model: &VehicleModel,
    profile: &Profile,
    v: f64,
    opts: &SimOptions,
) -> Result<UnilateralCrossing> {
    simulate_unilateral_with(model, profile, v, opts, &UnilateralOptions::default())
}

/// [`simulate_unilateral`] with explicit [`UnilateralOptions`].
pub fn simulate_unilateral_with(
    model: &VehicleModel,
    profile: &Profile,
    v: f64,
    opts: &SimOptions,
    uopts: &UnilateralOptions,
) -> Result<UnilateralCrossing> {
    opts.validate()?;
    uopts.validate()?;
    profile.validate()?;
    if !(v.is_finite() && v > 0.0) {
        return Err(Error::invalid(
            "speed",
            v * 3.6,
            "must be a finite speed > 0 km/h",
        ));
    }
    let bonded = StateSpace::new(model)?;
    let configs = (0..4)
        .map(|mask| Config::new(model, &bonded, mask))
        .collect::<Result<Vec<_>>>()?;
    let n = bonded.dofs;
    let tire = |i: usize| {
        let ti = model.roles.tires[i];
        let t = &model.layout.tires[ti];
        TireData {
            input: ti,
            dof: model.asm.z_dof[t.wheel],
            k: t.stiffness,
            c: t.damping,
            w: model.static_loads_n[ti],
        }
    };
    let mut eng = Engine {
        configs,
        tires: [tire(0), tire(1)],
        n,
        mask: BOTH,
        x: DVector::zeros(2 * n),
        opts: uopts,
        events: 0,
        log: Vec::new(),
    };

    // The time grid of the linear engine (super::simulate_state_space).
    let l = profile.length();
    let tau = bonded.wheelbase / v;
    let t_hump = l / v;
    let fine = (t_hump / opts.steps_per_hump as f64).min(opts.max_step_s);
    let coarse = opts.max_step_s;
    let rear_exit = tau + t_hump;
    let mut cuts = vec![0.0, t_hump, tau, rear_exit];
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let on_hump = |t: f64| (t >= 0.0 && t < t_hump) || (t >= tau && t < rear_exit);
    let sampler = profile.sampler();
    let road = |t: f64| -> [f64; 2] { [sampler.height(v * t), sampler.height(v * (t - tau))] };
    let mut rec = Recorder {
        out: Crossing {
            speed_ms: v,
            front_exit_s: t_hump,
            rear_entry_s: tau,
            rear_exit_s: rear_exit,
            t: Vec::new(),
            road: [Vec::new(), Vec::new()],
            probes: vec![Vec::new(); bonded.probes.len()],
            q: Vec::new(),
            gap: Vec::new(),
            gap_at: Vec::new(),
            edges: Vec::new(),
        },
        airborne: [Vec::new(), Vec::new()],
        qd: Vec::new(),
        sampler: profile.sampler(),
        underbody: Underbody::new(&bonded, profile),
        v,
        tau,
    };
    let x0 = eng.x.clone();
    rec.record(0.0, &x0, BOTH, &eng);
    let advance = |t0: f64, t1: f64, h_target: f64, eng: &mut Engine, rec: &mut Recorder| {
        let len = t1 - t0;
        if len <= 1e-12 {
            return Ok(());
        }
        let steps = (len / h_target).ceil().max(1.0) as usize;
        let h = len / steps as f64;
        for k in 0..steps {
            let ta = t0 + k as f64 * h;
            let tb = if k + 1 == steps { t1 } else { ta + h };
            // Inputs just inside the step, as the linear engine takes them.
            let ua = DVector::from_row_slice(&road(ta + 1e-12 * h));
            let ubv = DVector::from_row_slice(&road(tb - 1e-12 * h));
            eng.step(ta, tb, &ua, &ubv, rec)?;
        }
        Ok::<(), Error>(())
    };
    let mut t = 0.0;
    for &c in cuts.iter().skip(1) {
        let h = if on_hump(0.5 * (t + c)) { fine } else { coarse };
        advance(t, c, h, &mut eng, &mut rec)?;
        t = c;
    }
    let end = (rear_exit + opts.settle_s).min(opts.max_time_s.max(rear_exit));
    advance(t, end, coarse, &mut eng, &mut rec)?;
    t = end;
    let seat = probe::SEAT_ACC;
    let peak = rec.out.probes[seat]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let chunk = 0.5 * opts.settle_s;
    while t + chunk <= opts.max_time_s {
        let from = rec.out.t.len();
        advance(t, t + chunk, coarse, &mut eng, &mut rec)?;
        t += chunk;
        let last = rec.out.probes[seat][from..]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        if last <= opts.settle_fraction * peak && eng.mask == BOTH {
            break;
        }
    }
    let Recorder {
        out, airborne, qd, ..
    } = rec;
    let tires = flights(&out, &eng.log, t, uopts.impact_window_s);
    Ok(UnilateralCrossing {
        crossing: out,
        airborne,
        qd,
        tires,
    })
}

/// Collects the histories.
struct Recorder {
    out: Crossing,
    airborne: [Vec<bool>; 2],
    qd: Vec<Vec<f64>>,
    sampler: ProfileSampler,
    underbody: Underbody,
    v: f64,
    tau: f64,
}

impl Recorder {
    fn record(&mut self, t: f64, x: &DVector<f64>, mask: usize, eng: &Engine) {
        let (v, n) = (self.v, eng.n);
        let (xf, xr) = (v * t, v * (t - self.tau));
        let u = [self.sampler.height(xf), self.sampler.height(xr)];
        let ud = [v * self.sampler.slope(xf), v * self.sampler.slope(xr)];
        let out = &mut self.out;
        out.t.push(t);
        out.road[0].push(u[0]);
        out.road[1].push(u[1]);
        for (i, p) in eng.configs[mask].ss.probes.iter().enumerate() {
            out.probes[i].push(p.eval(x, &u, &ud));
        }
        out.q.push(x.rows(0, n).iter().copied().collect());
        let qd = eng.velocities(mask, x, &DVector::from_row_slice(&u));
        self.qd.push(qd.iter().copied().collect());
        let k = out.t.len() - 1;
        let (g, at) = self.underbody.min_gap(
            out.probes[probe::CHASSIS_Z][k],
            out.probes[probe::CHASSIS_THETA][k],
            xf,
        );
        out.gap.push(g);
        out.gap_at.push(at);
        for (i, a) in self.airborne.iter_mut().enumerate() {
            a.push(mask & (1 << i) == 0);
        }
    }
}

/// Flights from the switch log, with landing impact loads from the recorded loads (the peak
/// refined by a parabola through the samples around it).
fn flights(
    out: &Crossing,
    log: &[(f64, usize, bool)],
    t_end: f64,
    window: f64,
) -> [TireFlights; 2] {
    let mut res: [TireFlights; 2] = Default::default();
    for (i, tf) in res.iter_mut().enumerate() {
        let mut open: Option<f64> = None;
        let switches: Vec<(f64, bool)> = log
            .iter()
            .filter(|e| e.1 == i)
            .map(|e| (e.0, e.2))
            .collect();
        for (k, &(t, lifted)) in switches.iter().enumerate() {
            if lifted {
                open = Some(t);
                continue;
            }
            let Some(start) = open.take() else { continue };
            let next_lift = switches.get(k + 1).map_or(f64::INFINITY, |e| e.0);
            let until = (t + window).min(next_lift);
            let load = out.probe([probe::LOAD_FRONT, probe::LOAD_REAR][i]);
            let mut best: Option<(usize, f64)> = None;
            for (j, &tj) in out.t.iter().enumerate() {
                if tj + 1e-12 < t || tj > until {
                    continue;
                }
                if best.is_none_or(|(_, b)| load[j] > b) {
                    best = Some((j, load[j]));
                }
            }
            let peak = best.map(|(j, y)| {
                if j > 0
                    && j + 1 < out.t.len()
                    && out.t[j - 1] + 1e-12 >= t
                    && out.t[j + 1] <= until
                {
                    parabola_peak(
                        [out.t[j - 1], out.t[j], out.t[j + 1]],
                        [load[j - 1], y, load[j + 1]],
                    )
                } else {
                    (out.t[j], y)
                }
            });
            tf.flights.push(Flight {
                start_s: start,
                end_s: Some(t),
                duration_s: t - start,
                landing_load_n: peak.map(|p| p.1),
                landing_load_at_s: peak.map(|p| p.0),
            });
        }
        if let Some(start) = open {
            tf.flights.push(Flight {
                start_s: start,
                end_s: None,
                duration_s: t_end - start,
                landing_load_n: None,
                landing_load_at_s: None,
            });
        }
        tf.airborne_s = tf.flights.iter().map(|f| f.duration_s).sum();
        tf.max_landing_load_n = tf
            .flights
            .iter()
            .filter_map(|f| f.landing_load_n)
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
    }
    res
}

/// Vertex of the parabola through three points (t, y) with t strictly increasing; the middle
/// point if the three are degenerate or the vertex falls outside them.
fn parabola_peak(t: [f64; 3], y: [f64; 3]) -> (f64, f64) {
    let (d1, d2) = (t[1] - t[0], t[2] - t[1]);
    let s1 = (y[1] - y[0]) / d1;
    let s2 = (y[2] - y[1]) / d2;
    let curv = (s2 - s1) / (0.5 * (d1 + d2));
    if !curv.is_finite() || curv >= 0.0 {
        return (t[1], y[1]);
    }
    // Slope at the middle point from the two secants (exact for a parabola).
    let slope_mid = (s1 * d2 + s2 * d1) / (d1 + d2);
    let dt = -slope_mid / curv;
    if dt.abs() > d1.max(d2) {
        return (t[1], y[1]);
    }
    (t[1] + dt, y[1] + slope_mid * dt + 0.5 * curv * dt * dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabola_vertex_is_exact_for_a_parabola() {
        let f = |t: f64| 3.0 - 2.0 * (t - 0.37).powi(2);
        let (t, y) = parabola_peak([0.2, 0.3, 0.5], [f(0.2), f(0.3), f(0.5)]);
        assert!((t - 0.37).abs() < 1e-12 && (y - 3.0).abs() < 1e-12);
    }

    #[test]
    fn options_are_checked() {
        let o = UnilateralOptions {
            event_tol_s: 0.0,
            ..Default::default()
        };
        assert!(o.validate().is_err());
        assert!(UnilateralOptions::default().validate().is_ok());
    }
}
