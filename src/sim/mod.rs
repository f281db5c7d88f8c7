//! Time simulation of a vehicle crossing a hump (MODEL.md 3).
//!
//! Lifecycle: a [`VehicleModel`] becomes a [`StateSpace`] once; [`simulate`] runs one crossing
//! at one speed and returns a [`Crossing`] of time histories. The system is linear and
//! time-invariant, so each step is an exact discretisation (matrix exponential) with the road
//! input held first-order (linear) between steps: the only approximation is the linear
//! interpolation of the road between samples, which is made fine while a wheel is on the hump.
//! [`closed_form`] is a faster path for humps made of harmonics (Fourier and sinusoidal), where
//! the response is known exactly between samples.
//!
//! ```
//! use hump::{model::Vehicle, profile::preset, sim::{simulate, SimOptions}};
//! let car = Vehicle::preset("car").unwrap().build().unwrap();
//! let run = simulate(&car, &preset("standard").unwrap(), 20.0 / 3.6, &SimOptions::default()).unwrap();
//! assert!(run.t.len() > 100);
//! ```
//!
//! State: x = [q; p] with p = q̇ − M⁻¹C_t u, so that the tire damping's ż_road does not appear
//! as an input: ẋ = A x + B u, u = road heights under the tires.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::model::VehicleModel;
use crate::profile::Profile;

pub mod closed_form;
pub mod piecewise;
pub mod unilateral;

/// Options of a crossing simulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimOptions {
    /// Largest time step, s (default 0.002). Also the step while no wheel is on the hump.
    pub max_step_s: f64,
    /// Steps while one wheel crosses the hump, at least (default 400).
    pub steps_per_hump: usize,
    /// Time simulated after the rear wheel leaves the hump, at least, s (default 1.0).
    pub settle_s: f64,
    /// The run is extended in steps of `settle_s` / 2 until the last stretch's largest seat
    /// acceleration is below this fraction of the peak (default 0.02), up to `max_time_s`.
    pub settle_fraction: f64,
    /// Longest simulated time, s (default 30).
    pub max_time_s: f64,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            max_step_s: 0.002,
            steps_per_hump: 400,
            settle_s: 1.0,
            settle_fraction: 0.02,
            max_time_s: 30.0,
        }
    }
}

impl SimOptions {
    /// Checks the options against their ranges ([`crate::bounds`]).
    pub fn validate(&self) -> Result<()> {
        use crate::bounds::{MAX_STEP_S, SIMULATED_TIME_S, STEPS_PER_HUMP};
        crate::error::positive("max_step_s", self.max_step_s)?;
        crate::error::positive("settle_s", self.settle_s)?;
        crate::error::non_negative("settle_fraction", self.settle_fraction)?;
        crate::error::positive("max_time_s", self.max_time_s)?;
        MAX_STEP_S.check("max_step_s", self.max_step_s)?;
        SIMULATED_TIME_S.check("settle_s", self.settle_s)?;
        SIMULATED_TIME_S.check("max_time_s", self.max_time_s)?;
        STEPS_PER_HUMP.check_count("steps_per_hump", self.steps_per_hump)?;
        Ok(())
    }
}

/// A linear functional of the state, the road inputs and their rates:
/// y = x_row·x + u_row·u + ud_row·u̇ + offset.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// Name ("seat acceleration" …).
    pub name: &'static str,
    /// Coefficients on x (length 2n).
    pub x_row: DVector<f64>,
    /// Coefficients on u (length n_tires).
    pub u_row: DVector<f64>,
    /// Coefficients on u̇ (length n_tires).
    pub ud_row: DVector<f64>,
    /// Constant (the static tire load for a total tire load).
    pub offset: f64,
}

impl Probe {
    fn eval(&self, x: &DVector<f64>, u: &[f64], ud: &[f64]) -> f64 {
        let mut y = self.x_row.dot(x) + self.offset;
        for j in 0..u.len() {
            y += self.u_row[j] * u[j] + self.ud_row[j] * ud[j];
        }
        y
    }
}

/// Indices of the standard probes in [`StateSpace::probes`].
pub mod probe {
    /// Seat vertical acceleration, m/s².
    pub const SEAT_ACC: usize = 0;
    /// Reported body (car body, truck cab) vertical acceleration, m/s².
    pub const BODY_ACC: usize = 1;
    /// Reported body pitch acceleration, rad/s².
    pub const PITCH_ACC: usize = 2;
    /// Front suspension deflection (extension positive), m.
    pub const SWS_FRONT: usize = 3;
    /// Rear suspension deflection, m.
    pub const SWS_REAR: usize = 4;
    /// Front total tire load, N.
    pub const LOAD_FRONT: usize = 5;
    /// Rear total tire load, N.
    pub const LOAD_REAR: usize = 6;
    /// Chassis vertical displacement, m.
    pub const CHASSIS_Z: usize = 7;
    /// Chassis pitch, rad.
    pub const CHASSIS_THETA: usize = 8;
    /// Number of standard probes.
    pub const COUNT: usize = 9;
    /// Centred travel of the seat connection, δ − (rebound − bump)/2 (m): a state space's
    /// extra probe, present only where one was added (`metrics::travel`); it reaches
    /// ±(bump + rebound)/2 at a stop.
    pub const TRAVEL_SEAT: usize = 9;
    /// Centred travel of the front suspension (as [`TRAVEL_SEAT`]).
    pub const TRAVEL_FRONT: usize = 10;
    /// Centred travel of the rear suspension (as [`TRAVEL_SEAT`]).
    pub const TRAVEL_REAR: usize = 11;
    /// Slots of [`super::closed_form::Extremes`]: the standard probes and the travel probes.
    pub const SLOTS: usize = 12;

    /// Probes that stay smooth where a wheel enters or leaves the hump (the seat, the
    /// suspension deflections, the chassis motion); the accelerations of bodies tied to a
    /// wheel and the tire loads kink or jump there.
    pub fn is_smooth(p: usize) -> bool {
        matches!(
            p,
            SEAT_ACC
                | SWS_FRONT
                | SWS_REAR
                | CHASSIS_Z
                | CHASSIS_THETA
                | TRAVEL_SEAT
                | TRAVEL_FRONT
                | TRAVEL_REAR
        )
    }
}

/// First-order form of a vehicle, with the standard probes.
#[derive(Clone, Debug)]
pub struct StateSpace {
    /// DOFs n (the state has 2n entries).
    pub dofs: usize,
    /// A, 2n × 2n.
    pub a: DMatrix<f64>,
    /// B, 2n × n_tires.
    pub b: DMatrix<f64>,
    /// M⁻¹ C_t, n × n_tires (q̇ = p + M⁻¹C_t u).
    pub mct: DMatrix<f64>,
    /// q̈ = acc_x x + acc_u u + M⁻¹C_t u̇: acc_x, n × 2n.
    pub acc_x: DMatrix<f64>,
    /// acc_u, n × n_tires.
    pub acc_u: DMatrix<f64>,
    /// The standard probes, indexed by [`probe`].
    pub probes: Vec<Probe>,
    /// Rear-tire lag (wheelbase), m.
    pub wheelbase: f64,
    /// Static clearance h_gc, CG-to-axle distances b1, b2 of the chassis, m.
    pub underbody: (f64, f64, f64),
}

impl StateSpace {
    /// Builds A, B and the probes from an assembled vehicle.
    pub fn new(model: &VehicleModel) -> Result<StateSpace> {
        let asm = &model.asm;
        let n = asm.dofs();
        let nt = model.layout.tires.len();
        if nt != 2 {
            return Err(Error::invalid(
                "tires",
                nt as f64,
                "the crossing needs exactly a front and a rear tire",
            ));
        }
        let minv = asm.mass.map(|m| 1.0 / m);
        let scale_rows = |m: &DMatrix<f64>| {
            let mut out = m.clone();
            for i in 0..out.nrows() {
                for j in 0..out.ncols() {
                    out[(i, j)] *= minv[i];
                }
            }
            out
        };
        let mk = scale_rows(&asm.stiffness);
        let mc = scale_rows(&asm.damping);
        let mct = scale_rows(&asm.tire_damping);
        let acc_u = scale_rows(&(&asm.tire_stiffness - &asm.damping * &mct));
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let mut b = DMatrix::zeros(2 * n, nt);
        let mut acc_x = DMatrix::zeros(n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -mk[(i, j)];
                a[(n + i, n + j)] = -mc[(i, j)];
                acc_x[(i, j)] = -mk[(i, j)];
                acc_x[(i, n + j)] = -mc[(i, j)];
            }
            for j in 0..nt {
                b[(i, j)] = mct[(i, j)];
                b[(n + i, j)] = acc_u[(i, j)];
            }
        }
        let roles = &model.roles;
        let acc_probe = |name: &'static str, dof: usize| Probe {
            name,
            x_row: acc_x.row(dof).transpose(),
            u_row: acc_u.row(dof).transpose(),
            ud_row: mct.row(dof).transpose(),
            offset: 0.0,
        };
        let pos_probe = |name: &'static str, g: DVector<f64>| {
            let mut x_row = DVector::zeros(2 * n);
            x_row.rows_mut(0, n).copy_from(&g);
            Probe {
                name,
                x_row,
                u_row: DVector::zeros(nt),
                ud_row: DVector::zeros(nt),
                offset: 0.0,
            }
        };
        let body = roles.reported_body;
        let theta = asm.theta_dof[body].ok_or_else(|| {
            Error::invalid(
                "roles.reported_body",
                body as f64,
                "the reported body needs a pitch DOF",
            )
        })?;
        let chassis_theta = asm.theta_dof[roles.chassis].ok_or_else(|| {
            Error::invalid(
                "roles.chassis",
                roles.chassis as f64,
                "the chassis needs a pitch DOF",
            )
        })?;
        let mut probes = vec![
            acc_probe("seat acceleration", asm.z_dof[roles.seat]),
            acc_probe("body acceleration", asm.z_dof[body]),
            acc_probe("pitch acceleration", theta),
        ];
        for &s in &roles.suspensions {
            let c = &model.layout.connections[s];
            probes.push(pos_probe(
                "suspension deflection",
                asm.connection_vector(c.a, c.b),
            ));
        }
        for (i, &ti) in roles.tires.iter().enumerate() {
            let t = &model.layout.tires[ti];
            let w = asm.z_dof[t.wheel];
            // N = W + k_t (u − z_w) + c_t (u̇ − ż_w), ż_w = p_w + (M⁻¹C_t u)_w.
            let mut x_row = DVector::zeros(2 * n);
            x_row[w] = -t.stiffness;
            x_row[n + w] = -t.damping;
            let mut u_row = DVector::zeros(nt);
            u_row[ti] += t.stiffness;
            for j in 0..nt {
                u_row[j] -= t.damping * mct[(w, j)];
            }
            let mut ud_row = DVector::zeros(nt);
            ud_row[ti] = t.damping;
            probes.push(Probe {
                name: if i == 0 {
                    "front tire load"
                } else {
                    "rear tire load"
                },
                x_row,
                u_row,
                ud_row,
                offset: model.static_loads_n[ti],
            });
        }
        let mut gz = DVector::zeros(n);
        gz[asm.z_dof[roles.chassis]] = 1.0;
        probes.push(pos_probe("chassis z", gz));
        let mut gt = DVector::zeros(n);
        gt[chassis_theta] = 1.0;
        probes.push(pos_probe("chassis pitch", gt));
        Ok(StateSpace {
            dofs: n,
            a,
            b,
            mct,
            acc_x,
            acc_u,
            probes,
            wheelbase: model.wheelbase(),
            underbody: (roles.h_gc, roles.b1, roles.b2),
        })
    }

    /// Exact first-order-hold discretisation for step h:
    /// x_{k+1} = Φ x_k + Γ0 u_k + Γ1 u_{k+1}.
    pub fn discretise(&self, h: f64) -> Discrete {
        let ns = self.a.nrows();
        let nt = self.b.ncols();
        let dim = ns + 2 * nt;
        let mut m = DMatrix::zeros(dim, dim);
        m.view_mut((0, 0), (ns, ns)).copy_from(&(&self.a * h));
        m.view_mut((0, ns), (ns, nt)).copy_from(&(&self.b * h));
        for j in 0..nt {
            m[(ns + j, ns + nt + j)] = 1.0;
        }
        let e = m.exp();
        let phi = e.view((0, 0), (ns, ns)).into_owned();
        let g1 = e.view((0, ns), (ns, nt)).into_owned();
        let g2 = e.view((0, ns + nt), (ns, nt)).into_owned();
        Discrete {
            h,
            phi,
            gamma0: &g1 - &g2,
            gamma1: g2,
        }
    }
}

/// One step's exact discretisation.
#[derive(Clone, Debug)]
pub struct Discrete {
    /// Step, s.
    pub h: f64,
    /// Φ = e^{A h}.
    pub phi: DMatrix<f64>,
    /// Weight of u_k.
    pub gamma0: DMatrix<f64>,
    /// Weight of u_{k+1}.
    pub gamma1: DMatrix<f64>,
}

/// Time histories of one crossing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Crossing {
    /// Speed, m/s.
    pub speed_ms: f64,
    /// Time of the front wheel's exit from the hump, s.
    pub front_exit_s: f64,
    /// Time of the rear wheel's arrival at the hump, s.
    pub rear_entry_s: f64,
    /// Time of the rear wheel's exit from the hump, s.
    pub rear_exit_s: f64,
    /// Sample times, s (t = 0: front wheel at the hump's leading edge).
    pub t: Vec<f64>,
    /// Road height under the front and rear tires, m.
    pub road: [Vec<f64>; 2],
    /// Probe values per sample, indexed by [`probe`].
    pub probes: Vec<Vec<f64>>,
    /// DOF displacements from equilibrium per sample (n values per sample), m or rad.
    pub q: Vec<Vec<f64>>,
    /// Smallest underbody gap over the underbody at each sample, m.
    pub gap: Vec<f64>,
    /// Where that smallest gap is: offset ξ from the chassis CG, m (positive forward).
    pub gap_at: Vec<f64>,
    /// Probe values just before each segment end (wheel entries and exits), where a damped
    /// tire's load jumps with the road's slope: (t, values by probe). The samples above hold the
    /// values just after.
    pub edges: Vec<(f64, Vec<f64>)>,
}

impl Crossing {
    /// One probe's history.
    pub fn probe(&self, index: usize) -> &[f64] {
        &self.probes[index]
    }
}

/// Samples the underbody: a fixed grid of road positions over the hump.
pub(crate) struct Underbody {
    h_gc: f64,
    b1: f64,
    b2: f64,
    xs: Vec<f64>,
    hs: Vec<f64>,
}

impl Underbody {
    pub(crate) fn new(ss: &StateSpace, profile: &Profile) -> Underbody {
        let (h_gc, b1, b2) = ss.underbody;
        let l = profile.length();
        let n = 128;
        let xs: Vec<f64> = (0..=n).map(|i| l * i as f64 / n as f64).collect();
        let sampler = profile.sampler();
        let hs = xs.iter().map(|&x| sampler.height(x)).collect();
        Underbody {
            h_gc,
            b1,
            b2,
            xs,
            hs,
        }
    }

    /// Smallest gap and its ξ for chassis z, θ with the front axle at road position `front_x`.
    pub(crate) fn min_gap(&self, z: f64, theta: f64, front_x: f64) -> (f64, f64) {
        // Ends of the underbody over flat road or hump.
        let line = |xi: f64| self.h_gc + z + xi * theta;
        let mut best = (line(self.b1), self.b1);
        let rear = line(-self.b2);
        if rear < best.0 {
            best = (rear, -self.b2);
        }
        // Road x = front_x − (b1 − ξ), ξ ∈ [−b2, b1]  ⇔  x ∈ [front_x − b1 − b2, front_x]:
        // scan only the grid points of the hump under the underbody.
        let lo = front_x - self.b1 - self.b2;
        let n = self.xs.len() - 1;
        let l = self.xs[n];
        if front_x < 0.0 || lo > l || n == 0 {
            return best;
        }
        let dx = l / n as f64;
        let i0 = ((lo / dx).ceil().max(0.0) as usize).min(n);
        let i1 = ((front_x / dx).floor().max(0.0) as usize).min(n);
        for i in i0..=i1 {
            let xi = self.xs[i] - front_x + self.b1;
            let g = line(xi) - self.hs[i];
            if g < best.0 {
                best = (g, xi);
            }
        }
        best
    }
}

/// Runs one crossing at speed `v` (m/s, within [`crate::bounds::SPEED_KMH`]) with the general
/// engine. A crossing that would take more than [`crate::bounds::MAX_SIMULATION_STEPS`]
/// steps is refused before it starts ([`planned_steps`] tells how many it takes).
pub fn simulate(
    model: &VehicleModel,
    profile: &Profile,
    v: f64,
    opts: &SimOptions,
) -> Result<Crossing> {
    let ss = StateSpace::new(model)?;
    simulate_state_space(&ss, profile, v, opts)
}

/// The steps at most that [`simulate`] takes for a vehicle of `wheelbase` (m) crossing a hump
/// `length` (m) long at `v` (m/s) with `opts`.
///
/// ```
/// use hump::sim::{planned_steps, SimOptions};
/// let steps = planned_steps(3.7, 2.7, 30.0 / 3.6, &SimOptions::default());
/// assert!(steps > 800.0 && steps < 20_000.0);
/// ```
pub fn planned_steps(length: f64, wheelbase: f64, v: f64, opts: &SimOptions) -> f64 {
    TimeGrid::new(length, wheelbase, v, opts).planned_steps(opts)
}

/// The time grid of a crossing, shared by the linear and the piecewise engines: fine steps
/// while a wheel is on the hump, coarse ones otherwise, cut at every wheel entry and exit.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct TimeGrid {
    /// Rear-wheel delay (wheelbase / V), s.
    pub tau: f64,
    /// Time the front wheel takes over the hump (L / V), s.
    pub t_hump: f64,
    /// When the rear wheel leaves the hump, s.
    pub rear_exit: f64,
    /// Step while a wheel is on the hump, s.
    pub fine: f64,
    /// Step otherwise, s.
    pub coarse: f64,
    /// 0, the wheel entries and exits, ascending and distinct.
    pub cuts: Vec<f64>,
}

impl TimeGrid {
    /// The grid of a vehicle of `wheelbase` crossing a hump `length` long at `v` (m/s).
    pub fn new(length: f64, wheelbase: f64, v: f64, opts: &SimOptions) -> TimeGrid {
        let tau = wheelbase / v;
        let t_hump = length / v;
        let fine = (t_hump / opts.steps_per_hump as f64).min(opts.max_step_s);
        let coarse = opts.max_step_s;
        let rear_exit = tau + t_hump;
        let mut cuts = vec![0.0, t_hump, tau, rear_exit];
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        TimeGrid {
            tau,
            t_hump,
            rear_exit,
            fine,
            coarse,
            cuts,
        }
    }

    /// Steps a simulation on this grid takes at most: the segments' steps and the settling
    /// stretch up to `opts.max_time_s` (or the settling time, if longer).
    pub fn planned_steps(&self, opts: &SimOptions) -> f64 {
        let mut steps = 0.0;
        let mut t = 0.0;
        for &c in self.cuts.iter().skip(1) {
            let h = if self.on_hump(0.5 * (t + c)) {
                self.fine
            } else {
                self.coarse
            };
            steps += ((c - t) / h).ceil().max(1.0);
            t = c;
        }
        let end = opts.max_time_s.max(self.rear_exit + opts.settle_s);
        steps + ((end - t).max(0.0) / self.coarse).ceil() + 1.0
    }

    /// Refuses, before it starts, a simulation of more than
    /// [`crate::bounds::MAX_SIMULATION_STEPS`] steps.
    pub fn check_steps(&self, v: f64, opts: &SimOptions) -> Result<()> {
        let steps = self.planned_steps(opts);
        let max = crate::bounds::MAX_SIMULATION_STEPS;
        // NaN (a length or speed that is not a number) is refused too.
        if steps.is_nan() || steps > max as f64 {
            return Err(Error::invalid(
                "simulation steps",
                steps,
                format!(
                    "a crossing at {:.3} km/h with a {:.2e} s step would take more than {max} \
                     steps; raise the speed, shorten the hump or coarsen max_step_s",
                    crate::ms_to_kmh(v),
                    self.fine
                ),
            ));
        }
        Ok(())
    }

    /// Whether a wheel is on the hump at `t`.
    pub fn on_hump(&self, t: f64) -> bool {
        (t >= 0.0 && t < self.t_hump) || (t >= self.tau && t < self.rear_exit)
    }

    /// An empty crossing on this grid with `probes` probes.
    pub fn crossing(&self, v: f64, probes: usize) -> Crossing {
        Crossing {
            speed_ms: v,
            front_exit_s: self.t_hump,
            rear_entry_s: self.tau,
            rear_exit_s: self.rear_exit,
            t: Vec::new(),
            road: [Vec::new(), Vec::new()],
            probes: vec![Vec::new(); probes],
            q: Vec::new(),
            gap: Vec::new(),
            gap_at: Vec::new(),
            edges: Vec::new(),
        }
    }
}

/// [`simulate`] on a prepared state space (saves the assembly when many speeds are run).
pub fn simulate_state_space(
    ss: &StateSpace,
    profile: &Profile,
    v: f64,
    opts: &SimOptions,
) -> Result<Crossing> {
    opts.validate()?;
    profile.validate()?;
    crate::bounds::check_speed_ms("speed", v)?;
    let sampler = profile.sampler();
    // Segments: fine while a wheel is on the hump, coarse otherwise.
    let grid = TimeGrid::new(profile.length(), ss.wheelbase, v, opts);
    grid.check_steps(v, opts)?;
    let TimeGrid {
        tau,
        rear_exit,
        fine,
        coarse,
        ..
    } = grid;
    let cuts = grid.cuts.clone();
    let on_hump = |t: f64| grid.on_hump(t);
    let mut discs: Vec<Discrete> = Vec::new();
    let disc_for = |h: f64, discs: &mut Vec<Discrete>| -> usize {
        if let Some(i) = discs.iter().position(|d| (d.h - h).abs() <= 1e-12 * h) {
            return i;
        }
        discs.push(ss.discretise(h));
        discs.len() - 1
    };
    let n = ss.dofs;
    let ub = Underbody::new(ss, profile);
    let mut out = grid.crossing(v, ss.probes.len());
    // Heights and slopes of both wheels' road, each wheel's pair from one evaluation (the
    // profile gives both at once: the same bits as asking twice, at half the trigonometry).
    let road = |t: f64| -> ([f64; 2], [f64; 2]) {
        let (hf, sf) = sampler.height_slope(v * t);
        let (hr, sr) = sampler.height_slope(v * (t - tau));
        ([hf, hr], [v * sf, v * sr])
    };
    // The step's inputs need heights only.
    let heights = |t: f64| -> [f64; 2] { [sampler.height(v * t), sampler.height(v * (t - tau))] };
    let mut x = DVector::zeros(2 * n);
    let record = |t: f64, x: &DVector<f64>, out: &mut Crossing| {
        let (u, ud) = road(t);
        out.t.push(t);
        out.road[0].push(u[0]);
        out.road[1].push(u[1]);
        for (i, p) in ss.probes.iter().enumerate() {
            out.probes[i].push(p.eval(x, &u, &ud));
        }
        out.q.push(x.rows(0, n).iter().copied().collect());
        let z = out.probes[probe::CHASSIS_Z][out.t.len() - 1];
        let th = out.probes[probe::CHASSIS_THETA][out.t.len() - 1];
        let (g, at) = ub.min_gap(z, th, v * t);
        out.gap.push(g);
        out.gap_at.push(at);
    };
    record(0.0, &x, &mut out);
    // The step's products, written in place: the same products as `Φx + Γ0 u_a + Γ1 u_b` in
    // nalgebra's operators (`mul_to` is what they call), summed in the same order, so the
    // same bits without six allocations a step (a fifth of a crossing's time in the page).
    let mut scratch = [
        DVector::zeros(2 * n),
        DVector::zeros(2 * n),
        DVector::zeros(2 * n),
    ];
    let (mut ua_v, mut ub_v) = (DVector::zeros(2), DVector::zeros(2));
    let mut advance = |t0: f64,
                       t1: f64,
                       h_target: f64,
                       x: &mut DVector<f64>,
                       out: &mut Crossing,
                       discs: &mut Vec<Discrete>| {
        let len = t1 - t0;
        if len <= 1e-12 {
            return;
        }
        let steps = (len / h_target).ceil().max(1.0) as usize;
        let h = len / steps as f64;
        let di = disc_for(h, discs);
        for k in 0..steps {
            let ta = t0 + k as f64 * h;
            let tb = if k + 1 == steps { t1 } else { ta + h };
            // Inputs just inside the step, so a kink at a segment end is held exactly.
            let ua = heights(ta + 1e-12 * h);
            let ub_ = heights(tb - 1e-12 * h);
            let d = &discs[di];
            ua_v.copy_from_slice(&ua);
            ub_v.copy_from_slice(&ub_);
            let [phi_x, g0_u, g1_u] = &mut scratch;
            d.phi.mul_to(&*x, phi_x);
            d.gamma0.mul_to(&ua_v, g0_u);
            d.gamma1.mul_to(&ub_v, g1_u);
            for (i, xi) in x.iter_mut().enumerate() {
                *xi = phi_x[i] + g0_u[i] + g1_u[i];
            }
            record(tb, x, out);
        }
        let (u, ud) = road(t1 - 1e-9 * h);
        out.edges
            .push((t1, ss.probes.iter().map(|p| p.eval(x, &u, &ud)).collect()));
    };
    let mut t = 0.0;
    for &c in cuts.iter().skip(1) {
        let h = if on_hump(0.5 * (t + c)) { fine } else { coarse };
        advance(t, c, h, &mut x, &mut out, &mut discs);
        t = c;
    }
    // Settle: at least settle_s, then until the seat acceleration has died down.
    let end = (rear_exit + opts.settle_s).min(opts.max_time_s.max(rear_exit));
    advance(t, end, coarse, &mut x, &mut out, &mut discs);
    t = end;
    let seat = probe::SEAT_ACC;
    let peak = out.probes[seat].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let chunk = 0.5 * opts.settle_s;
    while t + chunk <= opts.max_time_s {
        let from = out.t.len();
        advance(t, t + chunk, coarse, &mut x, &mut out, &mut discs);
        t += chunk;
        let last = out.probes[seat][from..]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        if last <= opts.settle_fraction * peak {
            break;
        }
    }
    Ok(out)
}

impl Crossing {
    /// Extremes of the histories, refined like the closed-form path (parabola through the three
    /// samples around each extreme), and the first lift-off time of each tire.
    pub fn extremes(&self) -> closed_form::Extremes {
        let mut ex = closed_form::Extremes::new();
        // Accelerations of bodies tied to a wheel and the tire loads kink where the road does
        // (ramp joins, hump edges): those are refined only where no wheel is on the hump.
        let smooth = probe::is_smooth;
        let mut trackers = vec![closed_form::Tracker::new(); self.probes.len()];
        for (p, series) in self.probes.iter().enumerate() {
            let tr = &mut trackers[p];
            // A parabola is fitted to the sample and the two before it: all three must lie
            // strictly inside a stretch where no wheel is on the hump.
            let free =
                |t: f64| t > self.rear_exit_s || (t > self.front_exit_s && t < self.rear_entry_s);
            for (i, &y) in series.iter().enumerate() {
                let t = self.t[i];
                let all_free = i >= 2 && free(t) && free(self.t[i - 1]) && free(self.t[i - 2]);
                tr.push(
                    t,
                    y,
                    &mut ex.abs_max[p],
                    &mut ex.min[p],
                    smooth(p) || all_free,
                );
            }
        }
        for (t, values) in &self.edges {
            for (p, &y) in values.iter().enumerate() {
                ex.abs_max[p] = ex.abs_max[p].max(y.abs());
                if y < ex.min[p] {
                    ex.min[p] = y;
                    trackers[p].t_min = *t;
                }
            }
        }
        for (w, p) in [probe::LOAD_FRONT, probe::LOAD_REAR]
            .into_iter()
            .enumerate()
        {
            let s = &self.probes[p];
            ex.liftoff_s[w] = s.iter().position(|&n| n <= 0.0).map(|i| {
                if i == 0 {
                    return self.t[0];
                }
                let (a, b) = (s[i - 1], s[i]);
                self.t[i - 1] + (self.t[i] - self.t[i - 1]) * a / (a - b)
            });
            if ex.liftoff_s[w].is_none() && ex.min[p] <= 0.0 {
                ex.liftoff_s[w] = Some(trackers[p].t_min);
            }
        }
        for (i, &g) in self.gap.iter().enumerate() {
            if g < ex.min_gap.0 {
                ex.min_gap = (g, self.t[i], self.gap_at[i]);
            }
        }
        ex.samples = self.t.len();
        ex
    }
}
