//! The piecewise-linear engine: one-sided elements switched by located events (docs/beyond.md,
//! sections 2 and 4).
//!
//! The linear model ([`super::simulate`]) keeps every element bonded. Here some elements are
//! one-sided: each has a deflection d = a·q (+ u_j for a tire), compression positive, a
//! stiffness k, a damping c and a force F = F₀ + k d + c ḋ, where F₀ is the force at the static
//! position (a tire's or the seat's static load W; −k·gap for a stop, which meets its
//! connection `gap` metres from the static position). An element is *engaged* or not:
//!
//! - engaged, it releases when F < 0 (it would pull);
//! - released, it engages when F₀ + k d ≥ 0 (the gap has closed) **and** F ≥ 0 (a damped
//!   element does not engage while its damper would pull).
//!
//! The elements, in this order:
//!
//! - the two tires (with [`Contact::Unilateral`]): d = u − z_w, F₀ = W, engaged at rest;
//! - with travel limits, the rider on the seat (unless [`PiecewiseOptions::rider_separation`]
//!   is off): d = −δ_seat (δ the connection's elongation, MODEL.md 2.1), F₀ the seat's static
//!   load, k and c the seat's k_d, c_d: the rider cannot be pulled into the seat, so when the
//!   cushion would pull the rider leaves it and flies (the seat's spring and damper drop out),
//!   landing again like a tire;
//! - with travel limits, a bump stop (d = −δ, gap `bump_m`) and a rebound stop (d = δ, gap
//!   `rebound_m`) on each of the seat, the front and the rear suspension, with the stops' k and
//!   c, released at rest.
//!
//! Each configuration (a bit mask of the engaged elements) is its own linear system
//! ẋ = A_c x + B_c u + d_c: K and C gain k aaᵀ, c aaᵀ for each engaged element that is not
//! part of the bonded model and lose them for each released one that is (a released tire also
//! loses its road input), and the constant d_c carries what that leaves of the static forces
//! (+F₀ a for a released bonded element, −F₀ a for an engaged stop), displacements staying
//! measured from the bonded vehicle's static equilibrium. A configuration is built the first
//! time the run reaches it, so elements cost nothing until they switch. Every configuration is
//! stepped exactly (matrix exponential of [A_c, B_c, d_c], road held first-order) on the linear
//! engine's time grid; after each step (and at its middle, so that a switch and its reversal
//! inside one step are not missed) the switching rules are checked, and a switch inside the
//! step is located by bisection on the exact partial-step propagator to
//! [`UnilateralOptions::event_tol_s`]. At a switch q and q̇ are continuous; the internal
//! coordinate p = q̇ − M⁻¹C_t u is re-mapped when C_t changes (a tire). In the bonded
//! configuration the step is the linear engine's own, so until the first switch the run is the
//! linear engine's, step for step.
//!
//! While a stop is engaged, every interior maximum of its force is located on the exact
//! propagator too (bisection on dF/dt = k ḋ + c d̈ over each stretch between samples), so a
//! hit's peak force (the impact load) does not depend on the sampling.
//!
//! ```
//! use hump::{model::Vehicle, profile::preset, sim::SimOptions};
//! use hump::sim::piecewise::{simulate_piecewise, PiecewiseOptions, StopAt};
//! let truck = Vehicle::preset("truck").unwrap();
//! let opts = PiecewiseOptions::with_travel_limits(&truck);
//! let model = truck.build().unwrap();
//! let run = simulate_piecewise(&model, &preset("short-bump").unwrap(), 20.0 / 3.6,
//!                              &SimOptions::default(), &opts).unwrap();
//! let stops = run.stops.unwrap();
//! assert!(stops.hit(StopAt::Rear)); // the laden rear axle bottoms on its bump stop
//! ```

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::unilateral::{Contact, Flight, TireFlights, UnilateralOptions};
use super::{probe, Crossing, SimOptions, StateSpace, TimeGrid, Underbody};
use crate::error::{Error, Result};
use crate::model::{TravelLimits, Vehicle, VehicleModel, STOP_NAMES};
use crate::profile::{Profile, ProfileSampler};

/// What the piecewise engine switches.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PiecewiseOptions {
    /// Tire contact: bonded ([`Contact::Linear`], the default) or push-only.
    pub contact: Contact,
    /// Stops at the ends of the seat's stroke and of each axle's suspension travel (None, the
    /// default: no stops, as in the paper).
    pub travel_limits: Option<TravelLimits>,
    /// With travel limits: the rider rests on the seat and cannot be pulled into it, so they
    /// leave the cushion when it would pull (default true). Without travel limits this is
    /// ignored.
    pub rider_separation: bool,
    /// Event location and chattering limits.
    pub events: UnilateralOptions,
}

impl Default for PiecewiseOptions {
    fn default() -> Self {
        PiecewiseOptions {
            contact: Contact::Linear,
            travel_limits: None,
            rider_separation: true,
            events: UnilateralOptions::default(),
        }
    }
}

impl PiecewiseOptions {
    /// Bonded tires and the travel limits of `vehicle` (its seat, front and rear stops).
    pub fn with_travel_limits(vehicle: &Vehicle) -> PiecewiseOptions {
        PiecewiseOptions {
            travel_limits: Some(vehicle.travel_limits()),
            ..Default::default()
        }
    }

    /// Checks the options against the vehicle they will run on; errors name the vehicle key
    /// (`front_bump`, `k_stop_seat` …) or the option.
    pub fn validate(&self, model: &VehicleModel) -> Result<()> {
        self.events.validate()?;
        let Some(limits) = &self.travel_limits else {
            return Ok(());
        };
        validate_limits(model, limits)?;
        let s = &limits.stops;
        if self.rider_separation && seat_preload(model, s[0].connection) <= 0.0 {
            return Err(Error::invalid(
                "rider_separation",
                seat_preload(model, s[0].connection),
                "the seat connection carries no static load (N), so no rider rests on it; \
                 switch rider separation off",
            ));
        }
        Ok(())
    }
}

/// Checks travel limits against the vehicle they belong to; errors name the vehicle key
/// (`front_bump`, `k_stop_seat` …) or the connection.
pub fn validate_limits(model: &VehicleModel, limits: &TravelLimits) -> Result<()> {
    let nc = model.layout.connections.len();
    for (stop, name) in limits.stops.iter().zip(STOP_NAMES) {
        if stop.connection >= nc {
            return Err(Error::invalid(
                format!("travel_limits.{name}.connection"),
                stop.connection as f64,
                format!("no such connection (the vehicle has {nc})"),
            ));
        }
        crate::error::positive(&format!("{name}_bump"), stop.bump_m)?;
        crate::error::positive(&format!("{name}_rebound"), stop.rebound_m)?;
        crate::error::positive(&format!("k_stop_{name}"), stop.stiffness)?;
        crate::error::non_negative(&format!("c_stop_{name}"), stop.damping)?;
    }
    let s = &limits.stops;
    if s[0].connection == s[1].connection
        || s[0].connection == s[2].connection
        || s[1].connection == s[2].connection
    {
        return Err(Error::invalid(
            "travel_limits.connection",
            s[0].connection as f64,
            "the seat, front and rear stops must be on three different connections",
        ));
    }
    Ok(())
}

/// Which travel limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopAt {
    /// The seat's stroke (the seat or cushion against its frame, the rider against the belt).
    Seat,
    /// The front suspension's travel.
    Front,
    /// The rear suspension's travel.
    Rear,
}

impl StopAt {
    /// Seat, front, rear: the order of [`TravelLimits::stops`] and [`STOP_NAMES`].
    pub const ALL: [StopAt; 3] = [StopAt::Seat, StopAt::Front, StopAt::Rear];

    /// Index into [`TravelLimits::stops`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// `"seat"`, `"front"` or `"rear"`.
    pub fn name(self) -> &'static str {
        STOP_NAMES[self.index()]
    }
}

/// Which end of the travel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopSide {
    /// Compression (the bump stop, jounce bumper, seat bottoming).
    Bump,
    /// Extension (the rebound stop, top-out, lap belt).
    Rebound,
}

impl StopSide {
    /// Bump, rebound.
    pub const ALL: [StopSide; 2] = [StopSide::Bump, StopSide::Rebound];

    /// `"bump"` or `"rebound"`.
    pub fn name(self) -> &'static str {
        match self {
            StopSide::Bump => "bump",
            StopSide::Rebound => "rebound",
        }
    }
}

/// One contact with a stop.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StopHit {
    /// Which travel.
    pub at: StopAt,
    /// Which end.
    pub side: StopSide,
    /// When the stop is met, s.
    pub start_s: f64,
    /// When it is left, s (None: still on the stop when the run ended).
    pub end_s: Option<f64>,
    /// Time on the stop, s (to the end of the run if it was not left).
    pub duration_s: f64,
    /// Peak stop force (the impact load), N (positive: the stop pushes, or for a rebound stop
    /// pulls, against the travel).
    pub peak_force_n: f64,
    /// When that peak occurs, s.
    pub peak_at_s: f64,
    /// Rate at which the travel closes on the stop at contact, m/s.
    pub approach_speed_ms: f64,
}

/// What the travel limits did in one crossing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StopReport {
    /// The limits that were simulated.
    pub limits: TravelLimits,
    /// Per sample, the elongation δ of the seat, front and rear connections (extension
    /// positive, from the static position), m.
    pub travel_m: [Vec<f64>; 3],
    /// Per sample, the stop force of each connection, N (compression positive: a bump stop's
    /// push is positive, a rebound stop's pull negative; 0 off the stops).
    pub stop_force_n: [Vec<f64>; 3],
    /// Per sample, whether each stop is engaged: `engaged[at][side]`, side 0 bump, 1 rebound.
    pub engaged: [[Vec<bool>; 2]; 3],
    /// Every contact with a stop, in order of its start.
    pub hits: Vec<StopHit>,
    /// Whether the rider could leave the seat ([`PiecewiseOptions::rider_separation`]).
    pub rider_separation: bool,
    /// Per sample, the rider's load on the seat cushion (the seat connection's force, static
    /// load included), N; 0 while off the seat. Empty without rider separation.
    pub seat_force_n: Vec<f64>,
    /// Per sample, whether the rider is off the seat. Empty without rider separation.
    pub off_seat: Vec<bool>,
    /// The rider's flights off the seat, in the form of a tire's: lift-off, landing, time off
    /// the seat and the landing load (the peak cushion force within the impact window).
    pub separations: TireFlights,
}

impl StopReport {
    /// Whether either stop of `at` was met.
    pub fn hit(&self, at: StopAt) -> bool {
        self.hits.iter().any(|h| h.at == at)
    }

    /// The largest stop force of `at` over its hits, N.
    pub fn peak_force_n(&self, at: StopAt) -> Option<f64> {
        self.hits
            .iter()
            .filter(|h| h.at == at)
            .map(|h| h.peak_force_n)
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))))
    }

    /// Total time on the stops of `at`, s.
    pub fn time_on_stop_s(&self, at: StopAt) -> f64 {
        self.hits
            .iter()
            .filter(|h| h.at == at)
            .map(|h| h.duration_s)
            .sum::<f64>()
            + 0.0
    }

    /// The first hit of `at`, if any.
    pub fn first_hit(&self, at: StopAt) -> Option<&StopHit> {
        self.hits.iter().find(|h| h.at == at)
    }
}

/// A crossing of the piecewise engine.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PiecewiseCrossing {
    /// The time histories (samples are added at every switch; an airborne tire's load is 0;
    /// the accelerations include the stop and seat forces).
    pub crossing: Crossing,
    /// DOF velocities q̇ per sample, m/s or rad/s.
    pub qd: Vec<Vec<f64>>,
    /// Per sample, whether the front / rear wheel is airborne (never with bonded tires).
    pub airborne: [Vec<bool>; 2],
    /// Front and rear tire flights (none with bonded tires).
    pub tires: [TireFlights; 2],
    /// The travel limits' report (None without travel limits).
    pub stops: Option<StopReport>,
}

impl PiecewiseCrossing {
    /// Whether any wheel left the road.
    pub fn any_flight(&self) -> bool {
        self.tires.iter().any(|t| !t.flights.is_empty())
    }

    /// Whether any stop was met.
    pub fn any_hit(&self) -> bool {
        self.stops.as_ref().is_some_and(|s| !s.hits.is_empty())
    }
}

/// Static load of the seat connection (compression positive), N.
fn seat_preload(model: &VehicleModel, connection: usize) -> f64 {
    let c = &model.layout.connections[connection];
    let g = model.asm.connection_vector(c.a, c.b);
    -c.stiffness * g.dot(&model.static_q)
}

/// What an element is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// Tire 0 (front) or 1 (rear).
    Tire(usize),
    /// The rider on the seat cushion.
    Rider,
    /// A stop.
    Stop(StopAt, StopSide),
}

/// A one-sided element: d = u[input] + Σ a_i q_i, F = f0 + k d + c ḋ.
struct Element {
    role: Role,
    input: Option<usize>,
    a: Vec<(usize, f64)>,
    dense: DVector<f64>,
    f0: f64,
    k: f64,
    c: f64,
    /// Engaged in the bonded model (and at rest).
    base: bool,
}

impl Element {
    /// d and ḋ from q (the first n entries of `x`), q̇, u and u̇.
    #[inline]
    fn deflection(
        &self,
        x: &DVector<f64>,
        qd: &DVector<f64>,
        u: &DVector<f64>,
        ud: &DVector<f64>,
    ) -> (f64, f64) {
        let (mut d, mut dd) = match self.input {
            Some(j) => (u[j], ud[j]),
            None => (0.0, 0.0),
        };
        for &(i, ai) in &self.a {
            d += ai * x[i];
            dd += ai * qd[i];
        }
        (d, dd)
    }

    /// (F₀ + k d, F): the spring part (≥ 0 once the gap has closed) and the whole force.
    #[inline]
    fn forces(&self, d: f64, dd: f64) -> (f64, f64) {
        let g = self.f0 + self.k * d;
        (g, g + self.c * dd)
    }
}

fn sparse(v: &DVector<f64>) -> Vec<(usize, f64)> {
    v.iter()
        .enumerate()
        .filter(|(_, &x)| x != 0.0)
        .map(|(i, &x)| (i, x))
        .collect()
}

/// The elements for `opts` (tires first, then the rider, then the stops).
fn elements(model: &VehicleModel, opts: &PiecewiseOptions) -> Vec<Element> {
    let asm = &model.asm;
    let n = asm.dofs();
    let mut out = Vec::new();
    if opts.contact == Contact::Unilateral {
        for i in 0..2 {
            let ti = model.roles.tires[i];
            let t = &model.layout.tires[ti];
            let w = asm.z_dof[t.wheel];
            let mut dense = DVector::zeros(n);
            dense[w] = -1.0;
            out.push(Element {
                role: Role::Tire(i),
                input: Some(ti),
                a: vec![(w, -1.0)],
                dense,
                f0: model.static_loads_n[ti],
                k: t.stiffness,
                c: t.damping,
                base: true,
            });
        }
    }
    let Some(limits) = &opts.travel_limits else {
        return out;
    };
    let g_of = |conn: usize| {
        let c = &model.layout.connections[conn];
        asm.connection_vector(c.a, c.b)
    };
    if opts.rider_separation {
        let conn = limits.stops[0].connection;
        let c = &model.layout.connections[conn];
        let dense = -g_of(conn);
        out.push(Element {
            role: Role::Rider,
            input: None,
            a: sparse(&dense),
            dense,
            f0: seat_preload(model, conn),
            k: c.stiffness,
            c: c.damping,
            base: true,
        });
    }
    for at in StopAt::ALL {
        let stop = &limits.stops[at.index()];
        let g = g_of(stop.connection);
        for side in StopSide::ALL {
            let (dense, gap) = match side {
                StopSide::Bump => (-&g, stop.bump_m),
                StopSide::Rebound => (g.clone(), stop.rebound_m),
            };
            out.push(Element {
                role: Role::Stop(at, side),
                input: None,
                a: sparse(&dense),
                dense,
                f0: -stop.stiffness * gap,
                k: stop.stiffness,
                c: stop.damping,
                base: false,
            });
        }
    }
    out
}

/// One configuration: the engaged elements' bits set.
struct Config {
    ss: StateSpace,
    /// Constant term d_c of ẋ, or None when zero (the bonded configuration).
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
    fn new(
        model: &VehicleModel,
        bonded: &StateSpace,
        elems: &[Element],
        base_mask: usize,
        mask: usize,
    ) -> Result<Config> {
        if mask == base_mask {
            return Ok(Config {
                ss: bonded.clone(),
                force: None,
                cache: Vec::new(),
            });
        }
        let mut m = model.clone();
        let n = m.asm.dofs();
        let mut f = DVector::zeros(n);
        let mut airborne = [false; 2];
        for (e, el) in elems.iter().enumerate() {
            let on = mask & (1 << e) != 0;
            if on == el.base {
                continue;
            }
            match el.role {
                Role::Tire(i) => {
                    // Released tire: its spring, damper and road input drop out, and the
                    // wheel no longer carries its static load.
                    let ti = model.roles.tires[i];
                    let tire = &model.layout.tires[ti];
                    let w = m.asm.z_dof[tire.wheel];
                    m.asm.stiffness[(w, w)] -= tire.stiffness;
                    m.asm.damping[(w, w)] -= tire.damping;
                    m.asm.tire_stiffness[(w, ti)] = 0.0;
                    m.asm.tire_damping[(w, ti)] = 0.0;
                    f[w] -= model.static_loads_n[ti];
                    airborne[i] = true;
                }
                _ => {
                    // Engaged stop: + k aaᵀ, + c aaᵀ and the constant −F₀ a; released rider:
                    // − k aaᵀ, − c aaᵀ and + F₀ a (the static load no longer carried).
                    let sign = if on { 1.0 } else { -1.0 };
                    let aat = &el.dense * el.dense.transpose();
                    m.asm.stiffness += &aat * (sign * el.k);
                    m.asm.damping += &aat * (sign * el.c);
                    f.axpy(-sign * el.f0, &el.dense, 1.0);
                }
            }
        }
        let mut ss = StateSpace::new(&m)?;
        let acc = f.component_div(&m.asm.mass);
        let mut force = DVector::zeros(2 * n);
        force.rows_mut(n, n).copy_from(&acc);
        // Accelerations gain the constant M⁻¹f.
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
            if airborne[i] {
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

    /// ẋ = A x + B u + d_c.
    fn rate(&self, x: &DVector<f64>, u: &DVector<f64>) -> DVector<f64> {
        let y = &self.ss.a * x + &self.ss.b * u;
        match &self.force {
            Some(f) => y + f,
            None => y,
        }
    }
}

/// The elements and their configurations, built when first reached.
struct Configs<'a> {
    model: &'a VehicleModel,
    bonded: &'a StateSpace,
    elems: Vec<Element>,
    base_mask: usize,
    list: Vec<Option<Box<Config>>>,
}

impl Configs<'_> {
    /// Configuration `mask`, built if needed.
    fn get(&mut self, mask: usize) -> Result<&mut Config> {
        let slot = self.list.get_mut(mask).ok_or_else(|| Error::Numerical {
            what: "piecewise contact".into(),
            reason: format!("configuration {mask} out of range"),
        })?;
        if slot.is_none() {
            *slot = Some(Box::new(Config::new(
                self.model,
                self.bonded,
                &self.elems,
                self.base_mask,
                mask,
            )?));
        }
        slot.as_deref_mut().ok_or_else(|| Error::Numerical {
            what: "piecewise contact".into(),
            reason: format!("configuration {mask} could not be built"),
        })
    }

    /// Configuration `mask`, which must have been built.
    fn at(&self, mask: usize) -> Result<&Config> {
        self.list
            .get(mask)
            .and_then(|c| c.as_deref())
            .ok_or_else(|| Error::Numerical {
                what: "piecewise contact".into(),
                reason: format!("configuration {mask} used before it was built"),
            })
    }
}

/// One switch: when, which element, whether it was engaged before, and its force and ḋ there.
struct Switch {
    t: f64,
    elem: usize,
    was_on: bool,
    force: f64,
    rate: f64,
}

/// A stretch of a step without a switch: from `t0` for `len` seconds, from state `x0` to `x1`,
/// the road u0 + slope·s.
struct Piece<'p> {
    t0: f64,
    len: f64,
    x0: &'p DVector<f64>,
    x1: &'p DVector<f64>,
    u0: &'p DVector<f64>,
    slope: &'p DVector<f64>,
}

/// The engine's running state.
struct Engine<'a> {
    configs: Configs<'a>,
    n: usize,
    mask: usize,
    /// Bits of the stops.
    stop_bits: usize,
    x: DVector<f64>,
    opts: &'a UnilateralOptions,
    events: usize,
    log: Vec<Switch>,
    /// Interior maxima of engaged stops' forces: (element, t, F).
    peaks: Vec<(usize, f64, f64)>,
}

impl Engine<'_> {
    /// q̇ from the internal state of configuration `mask`.
    fn velocities(&self, mask: usize, x: &DVector<f64>, u: &DVector<f64>) -> Result<DVector<f64>> {
        Ok(x.rows(self.n, self.n).into_owned() + &self.configs.at(mask)?.ss.mct * u)
    }

    /// Bit mask of the elements that want to switch at (x, u, u̇) in configuration `mask`.
    fn switching(
        &self,
        mask: usize,
        x: &DVector<f64>,
        u: &DVector<f64>,
        ud: &DVector<f64>,
    ) -> Result<usize> {
        let qd = self.velocities(mask, x, u)?;
        let mut out = 0;
        for (e, el) in self.configs.elems.iter().enumerate() {
            let (d, dd) = el.deflection(x, &qd, u, ud);
            let (g, load) = el.forces(d, dd);
            let on = mask & (1 << e) != 0;
            let flips = if on {
                load < 0.0
            } else {
                g >= 0.0 && load >= 0.0
            };
            if flips {
                out |= 1 << e;
            }
        }
        Ok(out)
    }

    /// (F, dF/dt) of element `e` in configuration `mask` at (x, u), the road rising at `ud`
    /// (held first-order, so ü = 0).
    fn force_rate(
        &self,
        mask: usize,
        e: usize,
        x: &DVector<f64>,
        u: &DVector<f64>,
        ud: &DVector<f64>,
    ) -> Result<(f64, f64)> {
        let cfg = self.configs.at(mask)?;
        let n = self.n;
        let qd = self.velocities(mask, x, u)?;
        let xdot = cfg.rate(x, u);
        let qdd = xdot.rows(n, n) + &cfg.ss.mct * ud;
        let el = &self.configs.elems[e];
        let (d, dd) = el.deflection(x, &qd, u, ud);
        let ddd: f64 = el.a.iter().map(|&(i, ai)| ai * qdd[i]).sum();
        Ok((el.forces(d, dd).1, el.k * dd + el.c * ddd))
    }

    /// Locates the interior force maxima of the engaged stops over a stretch without a switch
    /// in configuration `mask`.
    fn stop_peaks(&mut self, mask: usize, piece: Piece<'_>) -> Result<()> {
        let Piece {
            t0,
            len,
            x0,
            x1,
            u0,
            slope,
        } = piece;
        if len <= 0.0 {
            return Ok(());
        }
        let engaged = mask & self.stop_bits;
        let u1 = u0 + slope * len;
        for e in 0..self.configs.elems.len() {
            if engaged & (1 << e) == 0 {
                continue;
            }
            let (_, r0) = self.force_rate(mask, e, x0, u0, slope)?;
            let (_, r1) = self.force_rate(mask, e, x1, &u1, slope)?;
            if !(r0 > 0.0 && r1 < 0.0) {
                continue;
            }
            let cfg = self.configs.at(mask)?;
            let at = |s: f64| {
                let us = u0 + slope * s;
                (cfg.discretise(s).apply(x0, u0, &us), us)
            };
            let (mut lo, mut hi) = (0.0, len);
            while hi - lo > self.opts.event_tol_s {
                let mid = 0.5 * (lo + hi);
                let (xm, um) = at(mid);
                if self.force_rate(mask, e, &xm, &um, slope)?.1 > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let s = 0.5 * (lo + hi);
            let (xs, us) = at(s);
            let (f, _) = self.force_rate(mask, e, &xs, &us, slope)?;
            self.peaks.push((e, t0 + s, f));
        }
        Ok(())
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
                let cfg = self.configs.get(mask)?;
                let i = cfg.cached(h);
                cfg.cache[i].apply(&self.x, &u0, ub)
            } else {
                self.configs
                    .get(mask)?
                    .discretise(rem)
                    .apply(&self.x, &u0, ub)
            };
            let mut hi = None;
            if self.switching(mask, &x_end, ub, &slope)? != 0 {
                hi = Some(rem);
            } else if full {
                // A flight shorter than a step could start and end inside it: look at the middle.
                let cfg = self.configs.get(mask)?;
                let i = cfg.cached(0.5 * h);
                let um = &u0 + &slope * (0.5 * h);
                let xm = cfg.cache[i].apply(&self.x, &u0, &um);
                if self.switching(mask, &xm, &um, &slope)? != 0 {
                    hi = Some(0.5 * h);
                }
            }
            let Some(mut hi) = hi else {
                if mask & self.stop_bits != 0 {
                    let x0 = self.x.clone();
                    let piece = Piece {
                        t0: t,
                        len: rem,
                        x0: &x0,
                        x1: &x_end,
                        u0: &u0,
                        slope: &slope,
                    };
                    self.stop_peaks(mask, piece)?;
                }
                self.x = x_end;
                rec.record(tb, &self.x, self.mask, self)?;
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
                let (xm, um) = propagate(mid, self.configs.at(mask)?, &self.x);
                if self.switching(mask, &xm, &um, &slope)? != 0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let (mut xe, ue) = propagate(hi, self.configs.at(mask)?, &self.x);
            let flipped = self.switching(mask, &xe, &ue, &slope)?;
            if mask & self.stop_bits != 0 {
                let x0 = self.x.clone();
                let piece = Piece {
                    t0: t,
                    len: hi,
                    x0: &x0,
                    x1: &xe,
                    u0: &u0,
                    slope: &slope,
                };
                self.stop_peaks(mask, piece)?;
            }
            let new_mask = mask ^ flipped;
            self.configs.get(new_mask)?;
            // q̇ is continuous: p_new = p_old + (M⁻¹C_t,old − M⁻¹C_t,new) u.
            let dp = (&self.configs.at(mask)?.ss.mct - &self.configs.at(new_mask)?.ss.mct) * &ue;
            let mut p = xe.rows_mut(self.n, self.n);
            p += dp;
            let te = t + hi;
            if flipped != 0 {
                let qd = self.velocities(new_mask, &xe, &ue)?;
                for (e, el) in self.configs.elems.iter().enumerate() {
                    if flipped & (1 << e) != 0 {
                        let (d, dd) = el.deflection(&xe, &qd, &ue, &slope);
                        self.log.push(Switch {
                            t: te,
                            elem: e,
                            was_on: mask & (1 << e) != 0,
                            force: el.forces(d, dd).1,
                            rate: dd,
                        });
                    }
                }
            }
            self.events += 1;
            if self.events > self.opts.max_events {
                return Err(Error::Numerical {
                    what: "one-sided contact (tires, rider, travel stops)".into(),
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
                    self.x = self
                        .configs
                        .get(new_mask)?
                        .discretise(tb - t)
                        .apply(&self.x, &u0, ub);
                }
                rec.record(tb, &self.x, self.mask, self)?;
                return Ok(());
            }
            if t - ta > 1e-3 * h {
                rec.record(t, &self.x, self.mask, self)?;
            }
        }
    }
}

/// Runs one crossing at speed `v` (m/s) with the one-sided elements of `popts`, on the linear
/// engine's time grid (same [`SimOptions`]).
pub fn simulate_piecewise(
    model: &VehicleModel,
    profile: &Profile,
    v: f64,
    opts: &SimOptions,
    popts: &PiecewiseOptions,
) -> Result<PiecewiseCrossing> {
    opts.validate()?;
    popts.validate(model)?;
    profile.validate()?;
    crate::bounds::check_speed_ms("speed", v)?;
    let bonded = StateSpace::new(model)?;
    let elems = elements(model, popts);
    let base_mask = elems
        .iter()
        .enumerate()
        .filter(|(_, e)| e.base)
        .fold(0, |m, (i, _)| m | (1 << i));
    let stop_bits = elems
        .iter()
        .enumerate()
        .filter(|(_, e)| matches!(e.role, Role::Stop(..)))
        .fold(0, |m, (i, _)| m | (1 << i));
    let role_bit = |r: Role| elems.iter().position(|e| e.role == r).map(|i| 1usize << i);
    let tire_bits = [role_bit(Role::Tire(0)), role_bit(Role::Tire(1))];
    let n = bonded.dofs;
    let n_configs = 1usize << elems.len();
    let uopts = &popts.events;
    let mut eng = Engine {
        configs: Configs {
            model,
            bonded: &bonded,
            elems,
            base_mask,
            list: (0..n_configs).map(|_| None).collect(),
        },
        n,
        mask: base_mask,
        stop_bits,
        x: DVector::zeros(2 * n),
        opts: uopts,
        events: 0,
        log: Vec::new(),
        peaks: Vec::new(),
    };
    eng.configs.get(base_mask)?;

    // The time grid of the linear engine (super::simulate_state_space).
    let grid = TimeGrid::new(profile.length(), bonded.wheelbase, v, opts);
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
    let sampler = profile.sampler();
    let road = |t: f64| -> [f64; 2] { [sampler.height(v * t), sampler.height(v * (t - tau))] };
    let travel = popts.travel_limits.is_some();
    let mut rec = Recorder {
        out: grid.crossing(v, bonded.probes.len()),
        airborne: [Vec::new(), Vec::new()],
        tire_bits,
        qd: Vec::new(),
        masks: Vec::new(),
        travel,
        travel_m: Default::default(),
        stop_force_n: Default::default(),
        seat_force_n: Vec::new(),
        sampler: profile.sampler(),
        underbody: Underbody::new(&bonded, profile),
        v,
        tau,
    };
    let x0 = eng.x.clone();
    rec.record(0.0, &x0, base_mask, &eng)?;
    let advance = |t0: f64, t1: f64, h_target: f64, eng: &mut Engine<'_>, rec: &mut Recorder| {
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
        if last <= opts.settle_fraction * peak && eng.mask == base_mask {
            break;
        }
    }
    let window = uopts.impact_window_s;
    let switches_of = |e: Option<usize>| -> Vec<(f64, bool)> {
        eng.log
            .iter()
            .filter(|s| Some(s.elem) == e)
            .map(|s| (s.t, s.was_on))
            .collect()
    };
    let elem_of = |r: Role| eng.configs.elems.iter().position(|e| e.role == r);
    let tires = [0, 1].map(|i| {
        let load = rec.out.probe([probe::LOAD_FRONT, probe::LOAD_REAR][i]);
        flights_of(
            &rec.out.t,
            load,
            &switches_of(elem_of(Role::Tire(i))),
            t,
            window,
        )
    });
    let stops = popts
        .travel_limits
        .as_ref()
        .map(|limits| stop_report(&eng, &rec, limits, t, window));
    let Recorder {
        out, airborne, qd, ..
    } = rec;
    Ok(PiecewiseCrossing {
        crossing: out,
        qd,
        airborne,
        tires,
        stops,
    })
}

/// The stop hits and the rider's separations from the switch log and the recorded histories.
fn stop_report(
    eng: &Engine<'_>,
    rec: &Recorder,
    limits: &TravelLimits,
    t_end: f64,
    window: f64,
) -> StopReport {
    let elems = &eng.configs.elems;
    let t = &rec.out.t;
    let bit_of = |r: Role| elems.iter().position(|e| e.role == r);
    let engaged = StopAt::ALL.map(|at| {
        StopSide::ALL.map(|side| match bit_of(Role::Stop(at, side)) {
            Some(e) => rec.masks.iter().map(|m| m & (1 << e) != 0).collect(),
            None => vec![false; t.len()],
        })
    });
    let mut hits = Vec::new();
    for at in StopAt::ALL {
        for side in StopSide::ALL {
            let Some(e) = bit_of(Role::Stop(at, side)) else {
                continue;
            };
            let sign = match side {
                StopSide::Bump => 1.0,
                StopSide::Rebound => -1.0,
            };
            let series = &rec.stop_force_n[at.index()];
            let flags = &engaged[at.index()][side as usize];
            let mut open: Option<&Switch> = None;
            let mut close = |on: &Switch, end: Option<f64>| {
                let until = end.unwrap_or(t_end);
                let mut best = (on.t, on.force);
                for (k, &tk) in t.iter().enumerate() {
                    if tk + 1e-12 >= on.t && tk <= until && flags[k] && sign * series[k] > best.1 {
                        best = (tk, sign * series[k]);
                    }
                }
                for &(pe, pt, pf) in &eng.peaks {
                    if pe == e && pt >= on.t && pt <= until && pf > best.1 {
                        best = (pt, pf);
                    }
                }
                hits.push(StopHit {
                    at,
                    side,
                    start_s: on.t,
                    end_s: end,
                    duration_s: until - on.t,
                    peak_force_n: best.1,
                    peak_at_s: best.0,
                    approach_speed_ms: on.rate,
                });
            };
            for s in eng.log.iter().filter(|s| s.elem == e) {
                if !s.was_on {
                    open = Some(s);
                } else if let Some(on) = open.take() {
                    close(on, Some(s.t));
                }
            }
            if let Some(on) = open {
                close(on, None);
            }
        }
    }
    hits.sort_by(|a, b| a.start_s.total_cmp(&b.start_s));
    let rider = bit_of(Role::Rider);
    let (off_seat, separations) = match rider {
        Some(e) => {
            let sw: Vec<(f64, bool)> = eng
                .log
                .iter()
                .filter(|s| s.elem == e)
                .map(|s| (s.t, s.was_on))
                .collect();
            (
                rec.masks.iter().map(|m| m & (1 << e) == 0).collect(),
                flights_of(t, &rec.seat_force_n, &sw, t_end, window),
            )
        }
        None => (Vec::new(), TireFlights::default()),
    };
    StopReport {
        limits: *limits,
        travel_m: rec.travel_m.clone(),
        stop_force_n: rec.stop_force_n.clone(),
        engaged,
        hits,
        rider_separation: rider.is_some(),
        seat_force_n: if rider.is_some() {
            rec.seat_force_n.clone()
        } else {
            Vec::new()
        },
        off_seat,
        separations,
    }
}

/// Collects the histories.
struct Recorder {
    out: Crossing,
    airborne: [Vec<bool>; 2],
    /// Bit of each tire's element (None with bonded tires).
    tire_bits: [Option<usize>; 2],
    qd: Vec<Vec<f64>>,
    /// Configuration per sample.
    masks: Vec<usize>,
    /// Travel limits on: record travel and stop forces.
    travel: bool,
    travel_m: [Vec<f64>; 3],
    stop_force_n: [Vec<f64>; 3],
    seat_force_n: Vec<f64>,
    sampler: ProfileSampler,
    underbody: Underbody,
    v: f64,
    tau: f64,
}

impl Recorder {
    fn record(&mut self, t: f64, x: &DVector<f64>, mask: usize, eng: &Engine<'_>) -> Result<()> {
        let (v, n) = (self.v, eng.n);
        let (xf, xr) = (v * t, v * (t - self.tau));
        let ((hf, sf), (hr, sr)) = (self.sampler.height_slope(xf), self.sampler.height_slope(xr));
        let (u, ud) = ([hf, hr], [v * sf, v * sr]);
        let out = &mut self.out;
        out.t.push(t);
        out.road[0].push(u[0]);
        out.road[1].push(u[1]);
        for (i, p) in eng.configs.at(mask)?.ss.probes.iter().enumerate() {
            out.probes[i].push(p.eval(x, &u, &ud));
        }
        out.q.push(x.rows(0, n).iter().copied().collect());
        let uv = DVector::from_row_slice(&u);
        let qd = eng.velocities(mask, x, &uv)?;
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
            a.push(self.tire_bits[i].is_some_and(|b| mask & b == 0));
        }
        self.masks.push(mask);
        if self.travel {
            let udv = DVector::from_row_slice(&ud);
            let mut force = [0.0; 3];
            let mut seat = 0.0;
            let mut travel = [0.0; 3];
            for (e, el) in eng.configs.elems.iter().enumerate() {
                let on = mask & (1 << e) != 0;
                match el.role {
                    Role::Stop(at, side) => {
                        let (d, dd) = el.deflection(x, &qd, &uv, &udv);
                        if side == StopSide::Bump {
                            travel[at.index()] = 0.0 - d;
                        }
                        if on {
                            let f = el.forces(d, dd).1;
                            force[at.index()] += if side == StopSide::Bump { f } else { -f };
                        }
                    }
                    Role::Rider if on => {
                        let (d, dd) = el.deflection(x, &qd, &uv, &udv);
                        seat = el.forces(d, dd).1;
                    }
                    _ => {}
                }
            }
            for j in 0..3 {
                self.travel_m[j].push(travel[j]);
                self.stop_force_n[j].push(force[j]);
            }
            self.seat_force_n.push(seat);
        }
        Ok(())
    }
}

/// Flights of one element from its switches (time, released?), with landing impact loads from
/// its recorded load (the peak within `window` after each landing, refined by a parabola
/// through the samples around it).
pub(crate) fn flights_of(
    t: &[f64],
    load: &[f64],
    switches: &[(f64, bool)],
    t_end: f64,
    window: f64,
) -> TireFlights {
    let mut tf = TireFlights::default();
    let mut open: Option<f64> = None;
    for (k, &(ts, lifted)) in switches.iter().enumerate() {
        if lifted {
            open = Some(ts);
            continue;
        }
        let Some(start) = open.take() else { continue };
        let next_lift = switches.get(k + 1).map_or(f64::INFINITY, |e| e.0);
        let until = (ts + window).min(next_lift);
        let mut best: Option<(usize, f64)> = None;
        for (j, &tj) in t.iter().enumerate() {
            if tj + 1e-12 < ts || tj > until {
                continue;
            }
            if best.is_none_or(|(_, b)| load[j] > b) {
                best = Some((j, load[j]));
            }
        }
        let peak = best.map(|(j, y)| {
            if j > 0 && j + 1 < t.len() && t[j - 1] + 1e-12 >= ts && t[j + 1] <= until {
                parabola_peak([t[j - 1], t[j], t[j + 1]], [load[j - 1], y, load[j + 1]])
            } else {
                (t[j], y)
            }
        });
        tf.flights.push(Flight {
            start_s: start,
            end_s: Some(ts),
            duration_s: ts - start,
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
    tf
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
    fn stop_names_follow_the_travel_limits() {
        for (i, at) in StopAt::ALL.into_iter().enumerate() {
            assert_eq!(at.index(), i);
            assert_eq!(at.name(), STOP_NAMES[i]);
        }
    }
}
