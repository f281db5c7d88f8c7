//! Issue 10, travel limits: the piecewise engine's stops and rider separations against an
//! independent computation, as tests/beyond.rs checks the unilateral tires.
//! Run with `--nocapture` to see the figures quoted in docs/beyond.md.

use hump::metrics::travel::{bottoming_from_grid, bottoming_speed, hits_at, LinearTravel};
use hump::metrics::Evaluator;
use hump::model::{TravelLimits, Vehicle, VehicleModel};
use hump::profile::{preset, Profile};
use hump::sim::piecewise::{
    simulate_piecewise, validate_limits, PiecewiseCrossing, PiecewiseOptions, StopAt, StopSide,
};
use hump::sim::unilateral::Contact;
use hump::sim::{probe, simulate, SimOptions};

fn vehicle(name: &str) -> Vehicle {
    Vehicle::preset(name).unwrap()
}

fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn grid() -> Vec<f64> {
    (1..=24).map(|i| 5.0 * f64::from(i)).collect()
}

// ---------------------------------------------------------------- the independent reference

/// A one-sided element of the reference, written from the physics rather than from the
/// engine's element list: which force law and where it acts.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// Unilateral tire i: N = W + k (u − z_w) + c (u̇ − ż_w), acts up on the wheel.
    Tire(usize),
    /// The rider on the seat cushion: N = W_s − k_d δ − c_d δ̇, pushes the seat up (Q = N g).
    Rider,
    /// Bump stop of connection j: F = k (−δ − bump) + c (−δ̇), pushes apart (Q = F g).
    Bump(usize),
    /// Rebound stop of connection j: F = k (δ − rebound) + c δ̇, pulls together (Q = −F g).
    Rebound(usize),
}

/// Fixed-step RK4 on M q̈ = −K_s q − C_s q̇ + (element forces, static loads removed) in the
/// original coordinates [q, q̇], with the exact road h(V t), steps aligned with the hump's
/// edges and each switch located by bisection on an RK4 partial step to 1e-12 s. K_s and C_s
/// are the bonded model's K and C without the tires (their forces are added explicitly,
/// bonded or not) and without the seat connection when the rider can leave it.
struct Rk {
    n: usize,
    m: Vec<f64>,
    ks: Vec<Vec<f64>>,
    cs: Vec<Vec<f64>>,
    /// (wheel dof, k, c, W, lag time, unilateral?)
    tires: Vec<(usize, f64, f64, f64, f64, bool)>,
    /// Connection vectors of the seat, front and rear connections.
    g: [Vec<f64>; 3],
    limits: TravelLimits,
    /// Seat connection (k_d, c_d, static load W_s), present when the rider can leave it.
    rider: Option<(f64, f64, f64)>,
    kinds: Vec<Kind>,
    seat: usize,
}

struct Hit {
    kind: Kind,
    start: f64,
    end: Option<f64>,
    peak: f64,
}

struct RkRun {
    hits: Vec<Hit>,
    peak_seat: f64,
}

impl Rk {
    fn new(model: &VehicleModel, limits: &TravelLimits, opts: &PiecewiseOptions, v: f64) -> Rk {
        let a = &model.asm;
        let n = a.dofs();
        let mut ks: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| a.stiffness[(i, j)]).collect())
            .collect();
        let mut cs: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| a.damping[(i, j)]).collect())
            .collect();
        let unilateral = opts.contact == Contact::Unilateral;
        let mut tires = Vec::new();
        for (i, t) in model.layout.tires.iter().enumerate() {
            let w = a.z_dof[t.wheel];
            ks[w][w] -= t.stiffness;
            cs[w][w] -= t.damping;
            tires.push((
                w,
                t.stiffness,
                t.damping,
                model.static_loads_n[i],
                t.lag / v,
                unilateral,
            ));
        }
        let g = limits.stops.map(|s| {
            let c = &model.layout.connections[s.connection];
            a.connection_vector(c.a, c.b)
                .iter()
                .copied()
                .collect::<Vec<f64>>()
        });
        let mut rider = None;
        if opts.rider_separation {
            let c = &model.layout.connections[limits.stops[0].connection];
            let gs = &g[0];
            for i in 0..n {
                for j in 0..n {
                    ks[i][j] -= c.stiffness * gs[i] * gs[j];
                    cs[i][j] -= c.damping * gs[i] * gs[j];
                }
            }
            let delta0: f64 = (0..n).map(|i| gs[i] * model.static_q[i]).sum();
            rider = Some((c.stiffness, c.damping, -c.stiffness * delta0));
        }
        let mut kinds: Vec<Kind> = Vec::new();
        if unilateral {
            kinds.extend([Kind::Tire(0), Kind::Tire(1)]);
        }
        if rider.is_some() {
            kinds.push(Kind::Rider);
        }
        for j in 0..3 {
            kinds.extend([Kind::Bump(j), Kind::Rebound(j)]);
        }
        Rk {
            n,
            m: a.mass.iter().copied().collect(),
            ks,
            cs,
            tires,
            g,
            limits: *limits,
            rider,
            kinds,
            seat: a.z_dof[model.roles.seat],
        }
    }

    fn delta(&self, j: usize, y: &[f64]) -> (f64, f64) {
        let n = self.n;
        let g = &self.g[j];
        (
            (0..n).map(|i| g[i] * y[i]).sum(),
            (0..n).map(|i| g[i] * y[n + i]).sum(),
        )
    }

    /// (spring part, whole force) of an element, compression positive.
    fn force(&self, kind: Kind, road: &dyn Fn(f64) -> (f64, f64), t: f64, y: &[f64]) -> (f64, f64) {
        match kind {
            Kind::Tire(i) => {
                let (w, k, c, wl, lag, _) = self.tires[i];
                let (u, ud) = road(t - lag);
                let g = wl + k * (u - y[w]);
                (g, g + c * (ud - y[self.n + w]))
            }
            Kind::Rider => {
                let (k, c, ws) = self.rider.unwrap_or((0.0, 0.0, 0.0));
                let (d, dd) = self.delta(0, y);
                let g = ws - k * d;
                (g, g - c * dd)
            }
            Kind::Bump(j) => {
                let s = &self.limits.stops[j];
                let (d, dd) = self.delta(j, y);
                let g = s.stiffness * (-d - s.bump_m);
                (g, g - s.damping * dd)
            }
            Kind::Rebound(j) => {
                let s = &self.limits.stops[j];
                let (d, dd) = self.delta(j, y);
                let g = s.stiffness * (d - s.rebound_m);
                (g, g + s.damping * dd)
            }
        }
    }

    fn acc(&self, road: &dyn Fn(f64) -> (f64, f64), t: f64, y: &[f64], on: &[bool]) -> Vec<f64> {
        let n = self.n;
        let mut f: Vec<f64> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| -self.ks[i][j] * y[j] - self.cs[i][j] * y[n + j])
                    .sum()
            })
            .collect();
        // Bonded tires: always on.
        for (i, &(w, k, c, _, lag, uni)) in self.tires.iter().enumerate() {
            if !uni {
                let (u, ud) = road(t - lag);
                f[w] += k * (u - y[w]) + c * (ud - y[n + w]);
            } else {
                let e = self
                    .kinds
                    .iter()
                    .position(|&x| x == Kind::Tire(i))
                    .unwrap_or(0);
                let wl = self.tires[i].3;
                f[w] += if on[e] {
                    self.force(Kind::Tire(i), road, t, y).1 - wl
                } else {
                    -wl
                };
            }
        }
        for (e, &kind) in self.kinds.iter().enumerate() {
            let (gvec, sign, static_load) = match kind {
                Kind::Tire(_) => continue,
                Kind::Rider => (&self.g[0], 1.0, self.rider.map_or(0.0, |r| r.2)),
                Kind::Bump(j) => (&self.g[j], 1.0, 0.0),
                Kind::Rebound(j) => (&self.g[j], -1.0, 0.0),
            };
            let total = if on[e] {
                self.force(kind, road, t, y).1
            } else {
                0.0
            };
            // Relative to the static equilibrium the static load is already balanced.
            let q = sign * (total - static_load);
            for i in 0..n {
                f[i] += q * gvec[i];
            }
        }
        (0..n).map(|i| f[i] / self.m[i]).collect()
    }

    fn rk4(
        &self,
        road: &dyn Fn(f64) -> (f64, f64),
        t: f64,
        y: &[f64],
        h: f64,
        on: &[bool],
    ) -> Vec<f64> {
        let n = self.n;
        let f = |t: f64, y: &[f64]| -> Vec<f64> {
            let mut d = y[n..].to_vec();
            d.extend(self.acc(road, t, y, on));
            d
        };
        let add = |y: &[f64], k: &[f64], s: f64| -> Vec<f64> {
            y.iter().zip(k).map(|(a, b)| a + s * b).collect()
        };
        let k1 = f(t, y);
        let k2 = f(t + 0.5 * h, &add(y, &k1, 0.5 * h));
        let k3 = f(t + 0.5 * h, &add(y, &k2, 0.5 * h));
        let k4 = f(t + h, &add(y, &k3, h));
        (0..2 * n)
            .map(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
            .collect()
    }

    fn flips(&self, road: &dyn Fn(f64) -> (f64, f64), t: f64, y: &[f64], on: &[bool]) -> Vec<bool> {
        self.kinds
            .iter()
            .enumerate()
            .map(|(e, &k)| {
                let (g, f) = self.force(k, road, t, y);
                if on[e] {
                    f < 0.0
                } else {
                    g >= 0.0 && f >= 0.0
                }
            })
            .collect()
    }

    fn run(&self, profile: &Profile, v: f64, t_end: f64, h: f64) -> RkRun {
        let s = profile.sampler();
        let road = move |t: f64| (s.height(v * t), v * s.slope(v * t));
        let road: &dyn Fn(f64) -> (f64, f64) = &road;
        let lh = profile.length() / v;
        let mut cuts: Vec<f64> = self.tires.iter().flat_map(|t| [t.4, t.4 + lh]).collect();
        cuts.push(t_end);
        cuts.retain(|&c| c > 0.0 && c <= t_end);
        cuts.sort_by(f64::total_cmp);
        let ne = self.kinds.len();
        let mut y = vec![0.0; 2 * self.n];
        let mut on: Vec<bool> = self
            .kinds
            .iter()
            .map(|k| matches!(k, Kind::Tire(_) | Kind::Rider))
            .collect();
        let mut open: Vec<Option<usize>> = vec![None; ne];
        let mut out = RkRun {
            hits: Vec::new(),
            peak_seat: 0.0,
        };
        let mut t = 0.0;
        for c in cuts {
            let steps = ((c - t) / h).ceil().max(1.0) as usize;
            let hs = (c - t) / steps as f64;
            for k in 0..steps {
                let ta = t + k as f64 * hs;
                let mut tc = ta;
                let te = ta + hs;
                loop {
                    let yn = self.rk4(road, tc + 1e-13, &y, te - tc, &on);
                    if !self.flips(road, te - 1e-13, &yn, &on).contains(&true) {
                        y = yn;
                        break;
                    }
                    let (mut lo, mut hi) = (0.0, te - tc);
                    while hi - lo > 1e-12 {
                        let mid = 0.5 * (lo + hi);
                        let ym = self.rk4(road, tc + 1e-13, &y, mid, &on);
                        if self.flips(road, tc + mid, &ym, &on).contains(&true) {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    y = self.rk4(road, tc + 1e-13, &y, hi, &on);
                    let fl = self.flips(road, tc + hi, &y, &on);
                    tc += hi;
                    for e in 0..ne {
                        if !fl[e] {
                            continue;
                        }
                        // A hit (or a separation) is the element's state that differs from rest.
                        let rest = matches!(self.kinds[e], Kind::Tire(_) | Kind::Rider);
                        if on[e] == rest {
                            open[e] = Some(out.hits.len());
                            let f0 = if rest {
                                0.0
                            } else {
                                self.force(self.kinds[e], road, tc, &y).1
                            };
                            out.hits.push(Hit {
                                kind: self.kinds[e],
                                start: tc,
                                end: None,
                                peak: f0,
                            });
                        } else if let Some(i) = open[e].take() {
                            out.hits[i].end = Some(tc);
                        }
                        on[e] = !on[e];
                    }
                    if te - tc < 1e-12 {
                        break;
                    }
                }
                let a = self.acc(road, te - 1e-13, &y, &on)[self.seat];
                out.peak_seat = out.peak_seat.max(a.abs());
                for e in 0..ne {
                    if let (Some(i), true) = (open[e], on[e]) {
                        let f = self.force(self.kinds[e], road, te - 1e-13, &y).1;
                        out.hits[i].peak = out.hits[i].peak.max(f);
                    }
                }
            }
            t = c;
        }
        out
    }
}

/// The engine's and the reference's hits and separations of one element kind, in order.
fn ours(run: &PiecewiseCrossing, kind: Kind) -> Vec<(f64, Option<f64>, f64)> {
    let st = run.stops.as_ref().unwrap();
    match kind {
        Kind::Rider => st
            .separations
            .flights
            .iter()
            .map(|f| (f.start_s, f.end_s, 0.0))
            .collect(),
        Kind::Tire(i) => run.tires[i]
            .flights
            .iter()
            .map(|f| (f.start_s, f.end_s, 0.0))
            .collect(),
        Kind::Bump(j) | Kind::Rebound(j) => {
            let side = if matches!(kind, Kind::Bump(_)) {
                StopSide::Bump
            } else {
                StopSide::Rebound
            };
            st.hits
                .iter()
                .filter(|h| h.at == StopAt::ALL[j] && h.side == side)
                .map(|h| (h.start_s, h.end_s, h.peak_force_n))
                .collect()
        }
    }
}

/// Runs the engine (2000 steps per hump, 0.5 ms off it) and the reference (5 µs) and
/// compares every switch time (1e-5 s), every hit's peak stop force (0.3 %) and the peak seat
/// acceleration (0.3 %).
fn compare_with_rk(
    name: &str,
    profile: &str,
    kmh: f64,
    opts: &PiecewiseOptions,
) -> PiecewiseCrossing {
    let veh = vehicle(name);
    let model = veh.build().unwrap();
    let p = preset(profile).unwrap();
    let v = kmh / 3.6;
    let sim = SimOptions {
        steps_per_hump: 2000,
        max_step_s: 5e-4,
        ..Default::default()
    };
    let run = simulate_piecewise(&model, &p, v, &sim, opts).unwrap();
    let limits = opts.travel_limits.unwrap();
    let rk = Rk::new(&model, &limits, opts, v);
    let rr = rk.run(&p, v, *run.crossing.t.last().unwrap(), 5e-6);
    println!("{name} {profile} {kmh} km/h:");
    let mut stop_hits = 0;
    for &kind in &rk.kinds {
        let a = ours(&run, kind);
        let b: Vec<&Hit> = rr.hits.iter().filter(|h| h.kind == kind).collect();
        if a.is_empty() && b.is_empty() {
            continue;
        }
        println!(
            "   {kind:?}: engine {:?}",
            a.iter()
                .map(|h| format!("{:.7}-{:.7} {:.1} N", h.0, h.1.unwrap_or(f64::NAN), h.2))
                .collect::<Vec<_>>()
        );
        println!(
            "   {kind:?}: RK4    {:?}",
            b.iter()
                .map(|h| format!(
                    "{:.7}-{:.7} {:.1} N",
                    h.start,
                    h.end.unwrap_or(f64::NAN),
                    h.peak
                ))
                .collect::<Vec<_>>()
        );
        assert_eq!(a.len(), b.len(), "{kind:?}: number of hits");
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x.0 - y.start).abs() < 1e-5,
                "{kind:?} start {} vs {}",
                x.0,
                y.start
            );
            match (x.1, y.end) {
                (Some(e1), Some(e2)) => {
                    assert!((e1 - e2).abs() < 1e-5, "{kind:?} end {e1} vs {e2}")
                }
                (None, None) => {}
                other => panic!("{kind:?}: ends {other:?}"),
            }
            if matches!(kind, Kind::Bump(_) | Kind::Rebound(_)) {
                stop_hits += 1;
                assert!(
                    (x.2 / y.peak - 1.0).abs() < 3e-3,
                    "{kind:?} peak force {} vs {}",
                    x.2,
                    y.peak
                );
            }
        }
    }
    let ps = peak(run.crossing.probe(probe::SEAT_ACC));
    println!("   peak seat {ps:.5} m/s² (RK4 {:.5})", rr.peak_seat);
    assert!(
        (ps / rr.peak_seat - 1.0).abs() < 3e-3,
        "peak seat {ps} vs {}",
        rr.peak_seat
    );
    assert!(stop_hits > 0, "no stop was hit: pick a harder case");
    run
}

#[test]
fn truck_on_the_standard_hump_matches_rk4_with_events() {
    let mut opts = PiecewiseOptions::with_travel_limits(&vehicle("truck"));
    // With 60 mm of bump travel at the rear (the preset has 80 mm) the air seat meets both of
    // its stops and the laden rear axle its bump stop.
    if let Some(l) = &mut opts.travel_limits {
        l.stops[StopAt::Rear.index()].bump_m = 0.06;
    }
    let run = compare_with_rk("truck", "standard", 20.0, &opts);
    let st = run.stops.as_ref().unwrap();
    assert!(st.hit(StopAt::Seat) && st.hit(StopAt::Rear) && !st.hit(StopAt::Front));
    // The flags and the forces agree: a stop force only where a stop is engaged.
    for at in StopAt::ALL {
        let j = at.index();
        for (k, &f) in st.stop_force_n[j].iter().enumerate() {
            let e = &st.engaged[j];
            assert!(
                f == 0.0 || e[0][k] || e[1][k],
                "{at:?} force {f} off the stops"
            );
            assert!(!e[0][k] || f >= -1e-6, "{at:?} bump stop pulls: {f}");
            assert!(!e[1][k] || f <= 1e-6, "{at:?} rebound stop pushes: {f}");
        }
    }
    for h in &st.hits {
        let j = h.at.index();
        let sampled = st.stop_force_n[j]
            .iter()
            .zip(&run.crossing.t)
            .filter(|(_, &t)| t >= h.start_s && t <= h.end_s.unwrap_or(f64::INFINITY))
            .fold(0.0f64, |m, (f, _)| m.max(f.abs()));
        assert!(h.peak_force_n >= sampled - 1e-9, "{h:?}: sampled {sampled}");
    }
    compare_with_rk("truck", "standard", 60.0, &opts);
}

#[test]
fn truck_over_the_short_bump_matches_rk4_with_events() {
    let opts = PiecewiseOptions::with_travel_limits(&vehicle("truck"));
    compare_with_rk("truck", "short-bump", 20.0, &opts);
    // With tires that cannot pull as well: flights, landings and stops in one run.
    let both = PiecewiseOptions {
        contact: Contact::Unilateral,
        ..opts
    };
    let run = compare_with_rk("truck", "short-bump", 20.0, &both);
    assert!(run.any_flight());
}

#[test]
fn car_over_the_short_bump_matches_rk4_with_events() {
    let opts = PiecewiseOptions::with_travel_limits(&vehicle("car"));
    let run = compare_with_rk("car", "short-bump", 20.0, &opts);
    assert!(run.stops.unwrap().hit(StopAt::Front));
    compare_with_rk("car", "short-bump", 15.0, &opts);
}

#[test]
fn rider_leaving_the_seat_matches_rk4_with_events() {
    // The ambulance's patient on the mattress (5 Hz, 10 mm static deflection) over a round-top
    // hump: thrown off the mattress and caught by the straps (rebound stop at 50 mm).
    let veh = vehicle("ambulance");
    let opts = PiecewiseOptions::with_travel_limits(&veh);
    let run = compare_with_rk("ambulance", "round-top", 70.0, &opts);
    let st = run.stops.as_ref().unwrap();
    assert!(!st.separations.flights.is_empty() && st.hit(StopAt::Seat));
    // Off the seat the cushion carries nothing, and the flag says so.
    for (k, &off) in st.off_seat.iter().enumerate() {
        assert!(!off || st.seat_force_n[k] == 0.0);
        assert!(
            off || st.seat_force_n[k] >= -1e-6,
            "cushion pulls: {}",
            st.seat_force_n[k]
        );
    }
    let landing = st.separations.max_landing_load_n.unwrap();
    println!(
        "   landing load on the mattress {landing:.0} N (static {:.0} N)",
        st.seat_force_n[0]
    );
    assert!(landing > st.seat_force_n[0]);
}

// ---------------------------------------------------------------- limits out of reach

fn far(limits: &TravelLimits) -> TravelLimits {
    let mut l = *limits;
    for s in &mut l.stops {
        s.bump_m = 10.0;
        s.rebound_m = 10.0;
    }
    l
}

#[test]
fn limits_out_of_reach_give_the_linear_engine_exactly() {
    let opts = SimOptions::default();
    for (name, profile, kmh) in [
        ("car", "standard", 30.0),
        ("car", "short-bump", 3.0),
        ("truck", "standard", 30.0),
        ("truck", "case1", 50.0),
        ("ambulance", "round-top", 20.0),
    ] {
        let veh = vehicle(name);
        let model = veh.build().unwrap();
        let p = preset(profile).unwrap();
        let lin = simulate(&model, &p, kmh / 3.6, &opts).unwrap();
        for contact in [Contact::Linear, Contact::Unilateral] {
            let popts = PiecewiseOptions {
                contact,
                travel_limits: Some(far(&veh.travel_limits())),
                ..Default::default()
            };
            let run = simulate_piecewise(&model, &p, kmh / 3.6, &opts, &popts).unwrap();
            let st = run.stops.as_ref().unwrap();
            println!(
                "{name} {profile} {kmh} km/h {contact:?}: {} samples, peak seat {:.12} (linear {:.12})",
                run.crossing.t.len(),
                peak(run.crossing.probe(probe::SEAT_ACC)),
                peak(lin.probe(probe::SEAT_ACC))
            );
            assert!(st.hits.is_empty() && st.separations.flights.is_empty() && !run.any_flight());
            // The same samples and, bit for bit, the same values of every probe.
            // The same samples and, to rounding, the same values of every probe (a step's
            // length is taken as tb − ta, which may differ from the linear engine's h in the
            // last bit; the unilateral engine has always done so).
            assert_eq!(run.crossing.t, lin.t);
            for (a, b) in run.crossing.probes.iter().zip(&lin.probes) {
                let scale = peak(b).max(1e-30);
                let d = a
                    .iter()
                    .zip(b)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                assert!(d <= 1e-12 * scale, "{name} {profile}: {d} of {scale}");
            }
            // The travel is the suspension deflection probes' (front, rear).
            for (j, p) in [(1, probe::SWS_FRONT), (2, probe::SWS_REAR)] {
                let d = st.travel_m[j]
                    .iter()
                    .zip(lin.probe(p))
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                assert!(d <= 1e-12 * peak(lin.probe(p)), "{j}: {d}");
                assert!(st.engaged[j].iter().all(|e| e.iter().all(|&x| !x)));
            }
        }
    }
}

// ---------------------------------------------------------------- the bottoming speed

/// Limits with only travel `j` within reach.
fn only(limits: &TravelLimits, j: usize) -> TravelLimits {
    let mut l = far(limits);
    l.stops[j] = limits.stops[j];
    l
}

#[test]
fn bottoming_speed_is_where_the_linear_travel_reaches_the_limit() {
    // With bonded tires and one travel's stops within reach (the rider held on the seat), the
    // first event of the piecewise run is that travel's first hit, and until then the run is
    // the linear model's: its bottoming speed is where the linear model's travel (closed
    // form, or the general engine for the round-top arc) first reaches the limit.
    let grid = grid();
    let tol = 0.05;
    let mut compared = 0;
    for name in ["car", "truck", "bus", "van", "fire-engine"] {
        let veh = vehicle(name);
        let ev = Evaluator::new(&veh).unwrap();
        let limits = veh.travel_limits();
        let lin = LinearTravel::new(&ev, &limits).unwrap();
        for profile in ["standard", "short-bump", "round-top"] {
            let p = preset(profile).unwrap();
            let want = lin.bottoming_speed(&p, &grid, tol).unwrap();
            for at in StopAt::ALL {
                let j = at.index();
                let opts = PiecewiseOptions {
                    travel_limits: Some(only(&limits, j)),
                    rider_separation: false,
                    ..Default::default()
                };
                let got = bottoming_speed(&ev, &p, &grid, tol, &opts).unwrap()[j];
                println!(
                    "{name} {profile} {}: engine {got:?}, linear travel {:?}",
                    at.name(),
                    want[j]
                );
                match (got, want[j]) {
                    (Some(a), Some(b)) => {
                        assert!((a - b).abs() <= 1e-9, "{name} {profile} {at:?}: {a} vs {b}");
                        compared += 1;
                        // Just below it the linear travel stays inside the limits.
                        if a > grid[0] {
                            let r = lin.reach(&p, a - tol).unwrap()[j];
                            assert!(r < 1.0, "{name} {profile} {at:?}: reach {r} below");
                            assert!(lin.reach(&p, a).unwrap()[j] >= 1.0);
                        }
                    }
                    (None, None) => {}
                    other => panic!("{name} {profile} {at:?}: {other:?}"),
                }
            }
        }
    }
    assert!(compared >= 10, "only {compared} bottoming speeds compared");
}

#[test]
fn preset_bottoming_speeds_on_the_standard_hump() {
    // The figures of docs/beyond.md: every preset with its own stops, the rider free to leave
    // the seat (engine), beside where the linear model's travel reaches them.
    let grid = grid();
    let p = preset("standard").unwrap();
    for name in hump::model::preset_names() {
        let veh = vehicle(name);
        let ev = Evaluator::new(&veh).unwrap();
        let lin = LinearTravel::new(&ev, &veh.travel_limits())
            .unwrap()
            .bottoming_speed(&p, &grid, 0.05)
            .unwrap();
        let eng = bottoming_speed(
            &ev,
            &p,
            &grid,
            0.05,
            &PiecewiseOptions::with_travel_limits(&veh),
        )
        .unwrap();
        let show = |b: [Option<f64>; 3]| {
            b.map(|v| v.map_or("none".to_string(), |v| format!("{v:.2}")))
                .join(" / ")
        };
        println!(
            "{name}: engine {} km/h, linear travel {} km/h (seat / front / rear)",
            show(eng),
            show(lin)
        );
        // The lowest of the three is the first event in both (nothing switches before it on
        // these presets), so it agrees. Except on `paper-car` (calibrated to lift-off speeds,
        // docs/paper-vehicles.md): its rider leaves the seat (1.15 g at 43 km/h) before its rear
        // axle meets the rebound stop, and the engine's rider flight moves that by 0.08 km/h.
        let low = |b: [Option<f64>; 3]| b.iter().flatten().copied().fold(f64::INFINITY, f64::min);
        let tol = if name == "paper-car" { 0.1 } else { 0.0 };
        assert!(
            low(eng) == low(lin) || (low(eng) - low(lin)).abs() <= tol,
            "{name}: {} against {}",
            low(eng),
            low(lin)
        );
    }
}

#[test]
fn bottoming_from_grid_bisects_against_the_speed_below() {
    let grid = [10.0, 20.0, 30.0];
    let hits = [
        [false, false, false],
        [false, true, false],
        [true, true, false],
    ];
    let edge = [25.0, 13.0];
    let b = bottoming_from_grid(&grid, &hits, 0.05, |s| {
        Ok([s >= edge[0], s >= edge[1], false])
    })
    .unwrap();
    assert!(b[0].is_some_and(|v| v >= 25.0 && v - 25.0 <= 0.05), "{b:?}");
    assert!(b[1].is_some_and(|v| v >= 13.0 && v - 13.0 <= 0.05), "{b:?}");
    assert_eq!(b[2], None);
    // A hit at the lowest speed is reported as that speed.
    let b = bottoming_from_grid(&grid, &[[true; 3]; 3], 0.05, |_| Ok([true; 3])).unwrap();
    assert_eq!(b, [Some(10.0); 3]);
}

// ---------------------------------------------------------------- energy

/// E = ½ q̇ᵀ M q̇ + ½ qᵀ K q + Σ_engaged ½ k (d − gap)²: the bonded model's energy about the
/// static equilibrium (gravity balanced by the static loads, which K's springs carry) plus
/// the engaged stops' springs. On flat road, with the rider held on the seat, nothing else
/// stores or supplies energy.
fn energy(model: &VehicleModel, limits: &TravelLimits, run: &PiecewiseCrossing, k: usize) -> f64 {
    let a = &model.asm;
    let n = a.dofs();
    let (q, qd) = (&run.crossing.q[k], &run.qd[k]);
    let mut e = 0.0;
    for r in 0..n {
        e += 0.5 * a.mass[r] * qd[r] * qd[r];
        for s in 0..n {
            e += 0.5 * q[r] * a.stiffness[(r, s)] * q[s];
        }
    }
    let st = run.stops.as_ref().unwrap();
    for j in 0..3 {
        let d = st.travel_m[j][k];
        let s = &limits.stops[j];
        if st.engaged[j][0][k] {
            e += 0.5 * s.stiffness * (d + s.bump_m).powi(2);
        }
        if st.engaged[j][1][k] {
            e += 0.5 * s.stiffness * (d - s.rebound_m).powi(2);
        }
    }
    e
}

#[test]
fn energy_does_not_grow_on_undamped_stops() {
    // The car with tight undamped stops on both axles (±15 mm; the seat's undamped too) rattles
    // on them long after the crossing. Once the rear wheel has left the hump no power enters, so E must never
    // grow, and with every damper removed it must stay constant through every hit: a switch
    // located late would add ½ k ε² at each contact.
    let sim = SimOptions {
        max_step_s: 2e-4,
        settle_s: 1.5,
        max_time_s: 3.0,
        ..Default::default()
    };
    let p = preset("standard").unwrap();
    for undamped in [false, true] {
        let mut veh = vehicle("car");
        for (k, v) in [
            ("front_bump", 0.015),
            ("front_rebound", 0.015),
            ("rear_bump", 0.015),
            ("rear_rebound", 0.015),
            ("c_stop_seat", 0.0),
            ("c_stop_front", 0.0),
            ("c_stop_rear", 0.0),
        ] {
            veh = veh.with(k, v).unwrap();
        }
        if undamped {
            for k in ["c_sf", "c_sr", "c_d"] {
                veh = veh.with(k, 0.0).unwrap();
            }
        }
        let model = veh.build().unwrap();
        let limits = veh.travel_limits();
        let opts = PiecewiseOptions {
            travel_limits: Some(limits),
            rider_separation: false,
            ..Default::default()
        };
        let run = simulate_piecewise(&model, &p, 40.0 / 3.6, &sim, &opts).unwrap();
        let c = &run.crossing;
        let st = run.stops.as_ref().unwrap();
        let after: Vec<usize> = (0..c.t.len()).filter(|&k| c.t[k] > c.rear_exit_s).collect();
        let late_hits = st.hits.iter().filter(|h| h.start_s > c.rear_exit_s).count();
        let e0 = energy(&model, &limits, &run, after[0]);
        let mut worst_rise = 0.0f64;
        let mut worst_drift = 0.0f64;
        for w in after.windows(2) {
            let (a, b) = (
                energy(&model, &limits, &run, w[0]),
                energy(&model, &limits, &run, w[1]),
            );
            worst_rise = worst_rise.max(b - a);
            worst_drift = worst_drift.max((b - e0).abs());
        }
        let e1 = energy(&model, &limits, &run, *after.last().unwrap());
        println!(
            "car, ±15 mm undamped stops, {}: {late_hits} hits after the crossing, E {e0:.6} → {e1:.6} J, \
             largest rise between samples {worst_rise:.2e} J, largest drift {worst_drift:.2e} J",
            if undamped { "no dampers" } else { "suspension dampers" }
        );
        assert!(late_hits >= 4, "only {late_hits} hits after the crossing");
        assert!(worst_rise <= 1e-9 * e0, "energy grew by {worst_rise} J");
        if undamped {
            assert!(
                worst_drift <= 1e-8 * e0,
                "energy drifted by {worst_drift} J"
            );
        } else {
            assert!(e1 < 0.5 * e0, "{e1} vs {e0}");
        }
    }
}

// ---------------------------------------------------------------- bad options

/// A change that makes travel limits invalid.
type Spoil = fn(&mut TravelLimits);

#[test]
fn bad_travel_limits_are_refused_naming_the_field() {
    let veh = vehicle("truck");
    let model = veh.build().unwrap();
    let p = preset("standard").unwrap();
    let good = veh.travel_limits();
    let cases: [(Spoil, &str); 7] = [
        (|l| l.stops[1].bump_m = -0.01, "front_bump"),
        (|l| l.stops[0].rebound_m = 0.0, "seat_rebound"),
        (|l| l.stops[2].stiffness = 0.0, "k_stop_rear"),
        (|l| l.stops[0].damping = f64::NAN, "c_stop_seat"),
        (|l| l.stops[2].damping = -1.0, "c_stop_rear"),
        (
            |l| l.stops[1].connection = 99,
            "travel_limits.front.connection",
        ),
        (
            |l| l.stops[2].connection = l.stops[1].connection,
            "travel_limits.connection",
        ),
    ];
    let ev = Evaluator::new(&veh).unwrap();
    for (spoil, field) in &cases {
        let mut l = good;
        spoil(&mut l);
        let opts = PiecewiseOptions {
            travel_limits: Some(l),
            ..Default::default()
        };
        let e1 = simulate_piecewise(&model, &p, 5.0, &SimOptions::default(), &opts)
            .unwrap_err()
            .to_string();
        let e2 = LinearTravel::new(&ev, &l).unwrap_err().to_string();
        let e3 = validate_limits(&model, &l).unwrap_err().to_string();
        println!("{field}: {e1}");
        for e in [&e1, &e2, &e3] {
            assert!(e.contains(&format!("`{field}`")), "{field}: {e}");
        }
    }
    let mut events = PiecewiseOptions::with_travel_limits(&veh);
    events.events.event_tol_s = 0.0;
    let e = simulate_piecewise(&model, &p, 5.0, &SimOptions::default(), &events).unwrap_err();
    assert!(e.to_string().contains("event_tol_s"), "{e}");
    let e = bottoming_speed(
        &ev,
        &p,
        &grid(),
        0.0,
        &PiecewiseOptions::with_travel_limits(&veh),
    )
    .unwrap_err();
    assert!(e.to_string().contains("tolerance"), "{e}");
    let e = hits_at(&ev, &p, -5.0, &PiecewiseOptions::with_travel_limits(&veh)).unwrap_err();
    assert!(e.to_string().contains("speed"), "{e}");
    assert!(PiecewiseOptions::default().validate(&model).is_ok());
    assert!(validate_limits(&model, &good).is_ok());
}
