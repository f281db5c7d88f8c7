//! Closed-form crossings for humps made of harmonics (Fourier and sinusoidal profiles).
//!
//! Between the instants where a wheel enters or leaves the hump, the road input is a constant
//! plus sinusoids, so the state is exactly a particular (harmonic) part plus a free part in the
//! vehicle's modes: x(t) = Re Σ_r X_r e^{iω_r t} + V e^{Λ(t − t_a)} η_h(t_a). The probes are
//! sampled on a uniform grid by rotating phasors (a complex multiply per mode and harmonic per
//! sample) and each extreme is refined by a parabola through the three samples around it. After
//! the rear wheel leaves, sampling stops as soon as a bound on the free response proves that
//! no later sample can exceed the extremes found.
//!
//! Lifecycle: [`Modal::new`] once per vehicle (an eigen-decomposition), then [`Modal::extremes`]
//! per speed.

#![allow(clippy::needless_range_loop)] // index loops over modes and harmonics read like the maths

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;

use super::{probe, StateSpace, Underbody};
use crate::error::{Error, Result};
use crate::profile::{Harmonics, Profile};

/// A vehicle in modal form, ready for closed-form crossings.
#[derive(Clone, Debug)]
pub struct Modal {
    /// Eigenvalues λ_k of A, all 2n (conjugates included).
    lambda: Vec<C64>,
    /// Index of the conjugate partner of each mode (itself for a real eigenvalue).
    partner: Vec<usize>,
    /// Modes used for the free response: Im λ ≥ 0, with weight 2 (complex) or 1 (real).
    upper: Vec<(usize, f64)>,
    /// V⁻¹ B (2n × n_tires).
    bt: Vec<[C64; 2]>,
    /// P_x V for every probe (probes × 2n).
    w: Vec<Vec<C64>>,
    /// Probe input rows (u and u̇ coefficients) and offsets.
    pu: Vec<[f64; 2]>,
    pud: Vec<[f64; 2]>,
    offset: Vec<f64>,
    wheelbase: f64,
    ss: StateSpace,
}

/// What a closed-form crossing computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Want {
    /// Seat acceleration only (the optimizer's objective).
    Seat,
    /// Seat acceleration and tire loads (the optimizer with lift-off constraints).
    SeatAndLoads,
    /// Every probe but no underbody gap (cheaper when clearance is not shown).
    NoGap,
    /// Every probe and the underbody gap.
    All,
}

/// Extremes of one crossing.
#[derive(Clone, Debug, PartialEq)]
pub struct Extremes {
    /// Largest |probe| per probe index (see [`probe`]); NaN for probes not computed.
    pub abs_max: [f64; probe::COUNT],
    /// Smallest value per probe.
    pub min: [f64; probe::COUNT],
    /// First time each tire's total load reaches 0, s (None: never).
    pub liftoff_s: [Option<f64>; 2],
    /// Smallest underbody gap, m, with its time (s) and ξ (m); NaN when not computed.
    pub min_gap: (f64, f64, f64),
    /// Samples taken.
    pub samples: usize,
}

impl Extremes {
    pub(crate) fn new() -> Extremes {
        Extremes {
            abs_max: [0.0; probe::COUNT],
            min: [f64::INFINITY; probe::COUNT],
            liftoff_s: [None, None],
            min_gap: (f64::INFINITY, f64::NAN, f64::NAN),
            samples: 0,
        }
    }
}

/// Running extreme of one probe, refined by the parabola through the three samples around each
/// local extreme (samples may be unevenly spaced). [`Tracker::reset`] at an input kink keeps
/// parabolas from straddling it.
#[derive(Clone, Copy)]
pub(crate) struct Tracker {
    t: [f64; 2],
    y: [f64; 2],
    n: u32,
    /// Time of the smallest value so far.
    pub(crate) t_min: f64,
}

/// Value at the vertex of the parabola through three points, when the middle one is extreme
/// and the vertex lies between the outer two; None otherwise.
#[inline]
fn vertex(t0: f64, y0: f64, t1: f64, y1: f64, t2: f64, y2: f64) -> Option<(f64, f64)> {
    let (h0, h1) = (t1 - t0, t2 - t1);
    if h0 <= 0.0 || h1 <= 0.0 {
        return None;
    }
    let d0 = (y1 - y0) / h0;
    let d1 = (y2 - y1) / h1;
    let a = (d1 - d0) / (h0 + h1);
    if a == 0.0 {
        return None;
    }
    // y = y1 + b (t − t1) + a (t − t1)², b = d0 + a h0.
    let b = d0 + a * h0;
    let s = -b / (2.0 * a);
    if s < -h0 || s > h1 {
        return None;
    }
    Some((t1 + s, y1 + b * s + a * s * s))
}

impl Tracker {
    pub(crate) fn new() -> Tracker {
        Tracker {
            t: [0.0; 2],
            y: [0.0; 2],
            n: 0,
            t_min: f64::NAN,
        }
    }

    /// Feeds one sample; updates the largest |y| and the smallest y (refined when `refine`).
    #[inline]
    pub(crate) fn push(&mut self, t: f64, y: f64, abs_max: &mut f64, min: &mut f64, refine: bool) {
        if y.abs() > *abs_max {
            *abs_max = y.abs();
        }
        if y < *min {
            *min = y;
            self.t_min = t;
        }
        if refine && self.n >= 2 {
            let ([t0, t1], [y0, y1]) = (self.t, self.y);
            let a1 = y1.abs();
            if a1 >= y0.abs() && a1 >= y.abs() && a1 > 0.9 * *abs_max {
                if let Some((_, v)) = vertex(t0, y0.abs(), t1, a1, t, y.abs()) {
                    if v > *abs_max {
                        *abs_max = v;
                    }
                }
            }
            if y1 <= y0 && y1 <= y && y1 <= *min {
                if let Some((tv, v)) = vertex(t0, y0, t1, y1, t, y) {
                    if v < *min {
                        *min = v;
                        self.t_min = tv;
                    }
                }
            }
        }
        self.t = [self.t[1], t];
        self.y = [self.y[1], y];
        self.n += 1;
    }
}

impl Modal {
    /// Eigen-decomposes A. Fails (so callers use the general engine) when A is defective or
    /// badly conditioned, or when a mode is undamped.
    pub fn new(ss: &StateSpace) -> Result<Modal> {
        let n = ss.dofs;
        let ns = 2 * n;
        let fail = |reason: String| Error::Numerical {
            what: "modal decomposition".into(),
            reason,
        };
        let eig = ss.a.clone().complex_eigenvalues();
        let lambda: Vec<C64> = eig.iter().map(|c| C64::new(c.re, c.im)).collect();
        if lambda.iter().any(|l| l.re >= 0.0 || !l.re.is_finite()) {
            return Err(fail("a mode is undamped or unstable".into()));
        }
        // Eigenvectors from the second-order form: (λ² I + λ M⁻¹C + M⁻¹K) φ = 0, x = [φ; λφ].
        let mk = -ss.a.view((n, 0), (n, n)).into_owned();
        let mc = -ss.a.view((n, n), (n, n)).into_owned();
        let mut v = DMatrix::<C64>::zeros(ns, ns);
        for (k, &l) in lambda.iter().enumerate() {
            let q = DMatrix::<C64>::from_fn(n, n, |i, j| {
                let id = if i == j { l * l } else { C64::new(0.0, 0.0) };
                id + l * mc[(i, j)] + C64::new(mk[(i, j)], 0.0)
            });
            let svd = q.svd(false, true);
            let vt = svd.v_t.ok_or_else(|| fail("SVD gave no vectors".into()))?;
            let (imin, _) = svd.singular_values.iter().enumerate().fold(
                (0, f64::INFINITY),
                |(bi, bv), (i, &s)| if s < bv { (i, s) } else { (bi, bv) },
            );
            for i in 0..n {
                let phi = vt[(imin, i)].conj();
                v[(i, k)] = phi;
                v[(n + i, k)] = l * phi;
            }
        }
        let lu = v.clone().lu();
        let vinv = lu
            .try_inverse()
            .ok_or_else(|| fail("the eigenvectors are not independent".into()))?;
        // Check A V = V Λ.
        let a_c = ss.a.map(|x| C64::new(x, 0.0));
        let resid = &a_c * &v - &v * DMatrix::from_diagonal(&DVector::from_vec(lambda.clone()));
        let scale = ss.a.norm() * v.norm();
        if resid.norm() > 1e-9 * scale
            || (&vinv * &v - DMatrix::identity(ns, ns)).norm() > 1e-8 * ns as f64
        {
            return Err(fail("the eigenvectors are badly conditioned".into()));
        }
        let mut partner = vec![0; ns];
        let mut upper = Vec::new();
        for (k, l) in lambda.iter().enumerate() {
            let (p, _) = lambda
                .iter()
                .enumerate()
                .fold((k, f64::INFINITY), |(bi, bd), (j, m)| {
                    let d = (m - l.conj()).norm();
                    if d < bd {
                        (j, d)
                    } else {
                        (bi, bd)
                    }
                });
            partner[k] = p;
            if l.im > 0.0 {
                upper.push((k, 2.0));
            } else if l.im == 0.0 || p == k {
                upper.push((k, 1.0));
            }
        }
        if upper.iter().map(|&(_, w)| w as usize).sum::<usize>() != ns {
            return Err(fail("eigenvalues do not pair into conjugates".into()));
        }
        let b_c = ss.b.map(|x| C64::new(x, 0.0));
        let btm = &vinv * b_c;
        let bt = (0..ns).map(|k| [btm[(k, 0)], btm[(k, 1)]]).collect();
        let w = ss
            .probes
            .iter()
            .map(|p| {
                (0..ns)
                    .map(|k| (0..ns).map(|i| v[(i, k)] * p.x_row[i]).sum())
                    .collect()
            })
            .collect();
        Ok(Modal {
            lambda,
            partner,
            upper,
            bt,
            w,
            pu: ss.probes.iter().map(|p| [p.u_row[0], p.u_row[1]]).collect(),
            pud: ss
                .probes
                .iter()
                .map(|p| [p.ud_row[0], p.ud_row[1]])
                .collect(),
            offset: ss.probes.iter().map(|p| p.offset).collect(),
            wheelbase: ss.wheelbase,
            ss: ss.clone(),
        })
    }

    /// The state space this was built from.
    pub fn state_space(&self) -> &StateSpace {
        &self.ss
    }

    /// Extremes of a crossing at speed `v` (m/s) of a hump given as harmonics. Samples are
    /// taken every `dt` seconds at most (less when the vehicle's or the road's highest frequency
    /// needs it: at least 8 samples per period); every local extreme within 15 % of the largest
    /// sampled one is then refined by Newton's method on the exact closed form.
    pub fn extremes(
        &self,
        h: &Harmonics,
        profile: &Profile,
        v: f64,
        dt: f64,
        want: Want,
    ) -> Result<Extremes> {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::invalid(
                "speed",
                v * 3.6,
                "must be a finite speed > 0 km/h",
            ));
        }
        crate::error::positive("dt", dt)?;
        let ns = self.lambda.len();
        let nu = self.upper.len();
        let t_hump = h.length_m / v;
        let tau = self.wheelbase / v;
        let rear_exit = tau + t_hump;
        // Harmonics r: ω_r and complex amplitude a_r (input = Re(a_r e^{iω_r s}), s from entry).
        let mut om = Vec::with_capacity(h.terms.len() + 1);
        let mut amp = Vec::with_capacity(h.terms.len() + 1);
        if h.constant_m != 0.0 {
            om.push(0.0);
            amp.push(C64::new(h.constant_m, 0.0));
        }
        for &(k, s, c) in &h.terms {
            om.push(k * v);
            amp.push(C64::new(c, -s));
        }
        let nr = om.len();
        let probes: &[usize] = match want {
            Want::All | Want::NoGap => &[0, 1, 2, 3, 4, 5, 6, 7, 8],
            Want::SeatAndLoads => &[probe::SEAT_ACC, probe::LOAD_FRONT, probe::LOAD_REAR],
            Want::Seat => &[probe::SEAT_ACC],
        };
        let np = probes.len();
        let is_load = |p: usize| p == probe::LOAD_FRONT || p == probe::LOAD_REAR;
        // Step: at least 8 samples per period of the fastest mode or harmonic.
        let f_max = self
            .upper
            .iter()
            .map(|&(k, _)| self.lambda[k].norm())
            .chain(om.iter().copied())
            .fold(0.0f64, f64::max)
            / (2.0 * std::f64::consts::PI);
        let dt = dt.min(1.0 / (8.0 * f_max.max(1e-9)));
        // Modal particular amplitudes E[j][r][k] for tire j's complex input (delay folded in),
        // and probe coefficients β[j][pi][r].
        let c0 = C64::new(0.0, 0.0);
        let mut e = vec![c0; 2 * nr * ns];
        let mut beta = vec![c0; 2 * np * nr];
        for j in 0..2 {
            let delay = if j == 0 { 0.0 } else { tau };
            for r in 0..nr {
                let io = C64::new(0.0, om[r]);
                let ur = amp[r] * C64::from_polar(1.0, -om[r] * delay);
                let er = &mut e[(j * nr + r) * ns..(j * nr + r + 1) * ns];
                for k in 0..ns {
                    er[k] = self.bt[k][j] * ur / (io - self.lambda[k]);
                }
                for (pi, &p) in probes.iter().enumerate() {
                    let mut b = (self.pu[p][j] + io * self.pud[p][j]) * ur;
                    for k in 0..ns {
                        b += self.w[p][k] * er[k];
                    }
                    beta[(j * np + pi) * nr + r] = b;
                }
            }
        }
        // Segments between wheel entries and exits, each with its free modal state at its start
        // (continuity of the state) and its harmonic coefficients.
        let mut cuts = [0.0, t_hump, tau, rear_exit, f64::INFINITY];
        cuts.sort_by(f64::total_cmp);
        let wup: Vec<C64> = probes
            .iter()
            .flat_map(|&p| self.upper.iter().map(move |&(k, wt)| self.w[p][k] * wt))
            .collect();
        let offsets: Vec<f64> = probes.iter().map(|&p| self.offset[p]).collect();
        let mut segs: Vec<Segment> = Vec::with_capacity(5);
        let mut eta = vec![c0; nu];
        let mut t0 = 0.0;
        let mut active_prev = [false, false];
        let mut ph = vec![c0; nr];
        for w in cuts.windows(2) {
            let (ta, tb) = (w[0], w[1]);
            if tb <= ta {
                continue;
            }
            let mid = if tb.is_finite() {
                0.5 * (ta + tb)
            } else {
                ta + 1.0
            };
            let active = [mid < t_hump, mid >= tau && mid < rear_exit];
            for r in 0..nr {
                ph[r] = C64::from_polar(1.0, om[r] * ta);
            }
            for (u, &(k, _)) in self.upper.iter().enumerate() {
                let kb = self.partner[k];
                let mut jump = c0;
                for j in 0..2 {
                    let sign = match (active_prev[j], active[j]) {
                        (true, false) => 1.0,
                        (false, true) => -1.0,
                        _ => continue,
                    };
                    for r in 0..nr {
                        let ek = e[(j * nr + r) * ns + k] * ph[r];
                        let ekb = e[(j * nr + r) * ns + kb] * ph[r];
                        jump += sign * 0.5 * (ek + ekb.conj());
                    }
                }
                eta[u] = eta[u] * (self.lambda[k] * (ta - t0)).exp() + jump;
            }
            t0 = ta;
            active_prev = active;
            let mut coef = vec![c0; np * nr];
            for (j, act) in active.iter().enumerate() {
                if *act {
                    for i in 0..np * nr {
                        coef[i] += beta[j * np * nr + i];
                    }
                }
            }
            segs.push(Segment {
                ta,
                tb,
                forced: active[0] || active[1],
                eta: eta.clone(),
                coef,
            });
        }
        let ub = if want == Want::All {
            Some(Underbody::new(&self.ss, profile))
        } else {
            None
        };
        let zi = probes.iter().position(|&p| p == probe::CHASSIS_Z);
        let ti = probes.iter().position(|&p| p == probe::CHASSIS_THETA);
        // Phasors: per probe, the modes (weight and free state folded in) then the harmonics
        // (coefficient folded in); y = offset + Σ Re(phasor), and every phasor turns by its
        // multiplier each step. Real and imaginary parts apart, so the loops vectorise.
        let nph = nu + nr;
        let mut mul_re = vec![0.0; nph];
        let mut mul_im = vec![0.0; nph];
        for (u, &(k, _)) in self.upper.iter().enumerate() {
            let m = (self.lambda[k] * dt).exp();
            mul_re[u] = m.re;
            mul_im[u] = m.im;
        }
        for r in 0..nr {
            let m = C64::from_polar(1.0, om[r] * dt);
            mul_re[nu + r] = m.re;
            mul_im[nu + r] = m.im;
        }
        let mut pre = vec![0.0; np * nph];
        let mut pim = vec![0.0; np * nph];
        let mut ex = Extremes::new();
        // Per probe: the last two samples, and candidates (segment, t, value) for refinement.
        let mut last = vec![(f64::NAN, f64::NAN); np];
        let mut cands: Vec<(usize, usize, f64, bool, f64)> = Vec::new(); // (probe, segment, t, is_min, sampled value)
        let mut y = vec![0.0; np];
        let load_pos: [Option<usize>; 2] = [
            probes.iter().position(|&q| q == probe::LOAD_FRONT),
            probes.iter().position(|&q| q == probe::LOAD_REAR),
        ];
        let mut j = 0usize;
        // The seat acceleration is smooth across wheel entries and exits, so the seat-only
        // path samples the grid alone; tire loads (and the accelerations of bodies tied to a
        // wheel) kink or jump there, so the other paths also sample both sides of each edge.
        let exact_edges = want != Want::Seat;
        let smooth = |p: usize| {
            matches!(
                p,
                probe::SEAT_ACC
                    | probe::SWS_FRONT
                    | probe::SWS_REAR
                    | probe::CHASSIS_Z
                    | probe::CHASSIS_THETA
            )
        };
        let mut prev_t = [f64::NAN; 2];
        for (si, seg) in segs.iter().enumerate() {
            if exact_edges {
                // Probes that kink at an edge start afresh; smooth ones carry on.
                for (pi, l) in last.iter_mut().enumerate() {
                    if !smooth(probes[pi]) {
                        *l = (f64::NAN, f64::NAN);
                    }
                }
            }
            let set = |t: f64, pre: &mut [f64], pim: &mut [f64]| {
                for (u, &(k, _)) in self.upper.iter().enumerate() {
                    let z = seg.eta[u] * (self.lambda[k] * (t - seg.ta)).exp();
                    for pi in 0..np {
                        let c = wup[pi * nu + u] * z;
                        pre[pi * nph + u] = c.re;
                        pim[pi * nph + u] = c.im;
                    }
                }
                for r in 0..nr {
                    let z = C64::from_polar(1.0, om[r] * t);
                    for pi in 0..np {
                        let c = if seg.forced {
                            seg.coef[pi * nr + r] * z
                        } else {
                            c0
                        };
                        pre[pi * nph + nu + r] = c.re;
                        pim[pi * nph + nu + r] = c.im;
                    }
                }
            };
            while (j as f64) * dt <= seg.ta {
                j += 1;
            }
            let mut tj = if exact_edges { seg.ta } else { j as f64 * dt };
            if tj >= seg.tb {
                continue;
            }
            set(tj, &mut pre, &mut pim);
            let mut count = 0usize;
            let mut first = exact_edges;
            loop {
                for pi in 0..np {
                    let sum = offsets[pi] + pre[pi * nph..(pi + 1) * nph].iter().sum::<f64>();
                    y[pi] = sum;
                    let p = probes[pi];
                    let (y2, y1) = last[pi];
                    if sum.abs() > ex.abs_max[p] {
                        ex.abs_max[p] = sum.abs();
                    }
                    if sum < ex.min[p] {
                        ex.min[p] = sum;
                    }
                    // A local extreme at the previous sample becomes a candidate.
                    if y1.abs() >= y2.abs()
                        && y1.abs() >= sum.abs()
                        && y1.abs() >= 0.85 * ex.abs_max[p]
                    {
                        cands.push((pi, si, prev_t[1], false, y1));
                    }
                    if is_load(p)
                        && y1 <= y2
                        && y1 <= sum
                        && y1 <= ex.min[p] + 0.15 * (offsets[pi] - ex.min[p]).abs() + 1e-9
                    {
                        cands.push((pi, si, prev_t[1], true, y1));
                    }
                    last[pi] = (y1, sum);
                }
                if let (Some(ub), Some(zi), Some(ti)) = (&ub, zi, ti) {
                    let (g, xi) = ub.min_gap(y[zi], y[ti], v * tj);
                    if g < ex.min_gap.0 {
                        ex.min_gap = (g, tj, xi);
                    }
                }
                for w in 0..2 {
                    if let Some(li) = load_pos[w] {
                        if ex.liftoff_s[w].is_none() && y[li] <= 0.0 {
                            ex.liftoff_s[w] = Some(tj);
                        }
                    }
                }
                ex.samples += 1;
                prev_t = [prev_t[1], tj];
                if tj >= seg.tb {
                    break;
                }
                // Next sample: the grid, then the segment's end (its left limit) exactly.
                if first {
                    first = false;
                    tj = j as f64 * dt;
                    set(tj, &mut pre, &mut pim);
                } else {
                    for pi in 0..np {
                        let (re, im) = (
                            &mut pre[pi * nph..(pi + 1) * nph],
                            &mut pim[pi * nph..(pi + 1) * nph],
                        );
                        for i in 0..nph {
                            let (a, b) = (re[i], im[i]);
                            re[i] = a * mul_re[i] - b * mul_im[i];
                            im[i] = a * mul_im[i] + b * mul_re[i];
                        }
                    }
                    j += 1;
                    tj = j as f64 * dt;
                }
                if tj >= seg.tb {
                    if !exact_edges {
                        break;
                    }
                    tj = seg.tb;
                    set(tj, &mut pre, &mut pim);
                }
                count += 1;
                // After the rear exit: stop once a bound on the free response proves that no
                // later sample can reach the extremes found.
                if !seg.tb.is_finite() && count % 8 == 0 {
                    let done = (0..np).all(|pi| {
                        let p = probes[pi];
                        let bound: f64 = (0..nu)
                            .map(|u| pre[pi * nph + u].hypot(pim[pi * nph + u]))
                            .sum();
                        let off = offsets[pi];
                        let tiny = bound < 1e-12 * (1.0 + ex.abs_max[p]);
                        tiny || (off.abs() + bound <= ex.abs_max[p] && off - bound >= ex.min[p])
                    });
                    if done || tj > rear_exit + 120.0 {
                        break;
                    }
                }
            }
        }
        // Refine the candidates on the exact closed form.
        for &(pi, si, tc, is_min, ys) in &cands {
            let p = probes[pi];
            let cut = if is_min {
                ex.min[p] + 0.15 * (offsets[pi] - ex.min[p]).abs() + 1e-9
            } else {
                0.85 * ex.abs_max[p]
            };
            if (is_min && ys > cut) || (!is_min && ys.abs() < cut) {
                continue;
            }
            // Without edge samples (seat only) the peak may sit across an edge: evaluate in the
            // segment that holds t.
            let across = !exact_edges || smooth(p);
            let seg_at = |t: f64| -> &Segment {
                if !across {
                    &segs[si]
                } else {
                    segs.iter().rev().find(|g| g.ta <= t).unwrap_or(&segs[si])
                }
            };
            let exact = |t: f64| -> (f64, f64, f64) {
                let seg = seg_at(t);
                let (mut y0, mut y1, mut y2) = (offsets[pi], 0.0, 0.0);
                let w = &wup[pi * nu..(pi + 1) * nu];
                for (u, &(k, _)) in self.upper.iter().enumerate() {
                    let l = self.lambda[k];
                    let z = w[u] * seg.eta[u] * (l * (t - seg.ta)).exp();
                    y0 += z.re;
                    y1 += (z * l).re;
                    y2 += (z * l * l).re;
                }
                if seg.forced {
                    let c = &seg.coef[pi * nr..(pi + 1) * nr];
                    for r in 0..nr {
                        let z = c[r] * C64::from_polar(1.0, om[r] * t);
                        y0 += z.re;
                        y1 += (z * C64::new(0.0, om[r])).re;
                        y2 -= z.re * om[r] * om[r];
                    }
                }
                (y0, y1, y2)
            };
            let (lo, hi) = if !across {
                ((tc - dt).max(segs[si].ta), (tc + dt).min(segs[si].tb))
            } else {
                (tc - dt, tc + dt)
            };
            // Newton on y' = 0 from the sample, kept inside the sample's neighbourhood; once the
            // step is small, the Taylor value at the vertex ends it (error of the order of the
            // third derivative times step³).
            let mut t = tc;
            let mut best = ys;
            for _ in 0..6 {
                let (y0, d1, d2) = exact(t);
                if (is_min && y0 < best) || (!is_min && y0.abs() > best.abs()) {
                    best = y0;
                }
                // An extremum of the right kind: a maximum of |y| (y'' against y) or a minimum.
                let right_kind = if is_min { d2 > 0.0 } else { d2 * y0 < 0.0 };
                if !right_kind {
                    break;
                }
                let step = -d1 / d2;
                if step.abs() < 0.02 * dt && t + step >= lo && t + step <= hi {
                    let yv = y0 + 0.5 * d1 * step;
                    if (is_min && yv < best) || (!is_min && yv.abs() > best.abs()) {
                        best = yv;
                    }
                    break;
                }
                t = (t + step).clamp(lo, hi);
            }
            if is_min {
                if best < ex.min[p] {
                    ex.min[p] = best;
                }
            } else if best.abs() > ex.abs_max[p] {
                ex.abs_max[p] = best.abs();
            }
        }
        for (w, p) in [probe::LOAD_FRONT, probe::LOAD_REAR]
            .into_iter()
            .enumerate()
        {
            if probes.contains(&p) && ex.liftoff_s[w].is_none() && ex.min[p] <= 0.0 {
                // Refined below zero between samples: take the nearest candidate's time.
                ex.liftoff_s[w] = cands.iter().find(|c| c.3 && probes[c.0] == p).map(|c| c.2);
            }
        }
        for p in 0..probe::COUNT {
            if !probes.contains(&p) {
                ex.abs_max[p] = f64::NAN;
                ex.min[p] = f64::NAN;
            }
        }
        if ub.is_none() {
            ex.min_gap = (f64::NAN, f64::NAN, f64::NAN);
        }
        Ok(ex)
    }
}

/// One stretch between wheel entries and exits.
struct Segment {
    ta: f64,
    tb: f64,
    forced: bool,
    /// Free modal state (upper modes) at ta.
    eta: Vec<C64>,
    /// Harmonic coefficients per probe and harmonic (np × nr).
    coef: Vec<C64>,
}
