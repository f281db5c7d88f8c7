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
    /// Seat acceleration and tire loads only (the optimizer's objective and lift-off).
    SeatAndLoads,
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

    /// Forgets the previous samples (the next parabola starts afresh).
    pub(crate) fn reset(&mut self) {
        self.n = 0;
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

    /// Extremes of a crossing at speed `v` (m/s) of a hump given as harmonics, sampled every
    /// `dt` seconds.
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
        let t_hump = h.length_m / v;
        let tau = self.wheelbase / v;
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
        // Per tire j and harmonic r: modal particular amplitudes E (2n) for the complex input
        // with the tire's delay folded in, and probe coefficients β.
        let probes: Vec<usize> = match want {
            Want::All => (0..probe::COUNT).collect(),
            Want::SeatAndLoads => vec![probe::SEAT_ACC, probe::LOAD_FRONT, probe::LOAD_REAR],
        };
        let np = probes.len();
        let mut e = vec![vec![vec![C64::new(0.0, 0.0); ns]; nr]; 2];
        let mut beta = vec![vec![vec![C64::new(0.0, 0.0); nr]; np]; 2];
        for j in 0..2 {
            let delay = if j == 0 { 0.0 } else { tau };
            for r in 0..nr {
                let io = C64::new(0.0, om[r]);
                let ur = amp[r] * C64::from_polar(1.0, -om[r] * delay);
                for k in 0..ns {
                    e[j][r][k] = self.bt[k][j] * ur / (io - self.lambda[k]);
                }
                for (pi, &p) in probes.iter().enumerate() {
                    let mut b: C64 = (0..ns).map(|k| self.w[p][k] * e[j][r][k]).sum();
                    b += (self.pu[p][j] + io * self.pud[p][j]) * ur;
                    beta[j][pi][r] = b;
                }
            }
        }
        // Modal particular state (real part, upper modes) at time t for the active tires.
        let eta_p = |t: f64, active: [bool; 2], k: usize| -> C64 {
            let kb = self.partner[k];
            let mut s = C64::new(0.0, 0.0);
            for j in 0..2 {
                if !active[j] {
                    continue;
                }
                for r in 0..nr {
                    let ph = C64::from_polar(1.0, om[r] * t);
                    s += 0.5 * (e[j][r][k] * ph + (e[j][r][kb] * ph).conj());
                }
            }
            s
        };
        let mut cuts = [0.0, t_hump, tau, tau + t_hump];
        cuts.sort_by(f64::total_cmp);
        let rear_exit = tau + t_hump;
        let ub = if want == Want::All {
            Some(Underbody::new(&self.ss, profile))
        } else {
            None
        };
        let mut ex = Extremes::new();
        let mut trackers = vec![Tracker::new(); np];
        let load_idx: Vec<Option<usize>> = [probe::LOAD_FRONT, probe::LOAD_REAR]
            .iter()
            .map(|l| probes.iter().position(|p| p == l))
            .collect();
        let zi = probes.iter().position(|&p| p == probe::CHASSIS_Z);
        let ti = probes.iter().position(|&p| p == probe::CHASSIS_THETA);
        let nu = self.upper.len();
        // Free modal state η_h (upper modes) at time t0.
        let mut eta_h = vec![C64::new(0.0, 0.0); nu];
        let mut t0 = 0.0;
        let mut active_prev = [false, false];
        let mut y = vec![0.0; np];
        let mut ph_m = vec![C64::new(0.0, 0.0); nu];
        let mut ph_h = vec![C64::new(0.0, 0.0); nr];
        let mu: Vec<C64> = self
            .upper
            .iter()
            .map(|&(k, _)| (self.lambda[k] * dt).exp())
            .collect();
        let rho: Vec<C64> = om.iter().map(|&o| C64::from_polar(1.0, o * dt)).collect();
        let mut coef_h = vec![vec![C64::new(0.0, 0.0); nr]; np];
        let wup: Vec<Vec<C64>> = probes
            .iter()
            .map(|&p| {
                self.upper
                    .iter()
                    .map(|&(k, wt)| self.w[p][k] * wt)
                    .collect()
            })
            .collect();
        let offsets: Vec<f64> = probes.iter().map(|&p| self.offset[p]).collect();
        // Probe values from the current phasors.
        let eval =
            |ph_m: &[C64], ph_h: &[C64], coef_h: &[Vec<C64>], forced: bool, y: &mut [f64]| {
                for pi in 0..np {
                    let mut s = offsets[pi];
                    let w = &wup[pi];
                    for u in 0..nu {
                        s += w[u].re * ph_m[u].re - w[u].im * ph_m[u].im;
                    }
                    if forced {
                        let c = &coef_h[pi];
                        for r in 0..nr {
                            s += c[r].re * ph_h[r].re - c[r].im * ph_h[r].im;
                        }
                    }
                    y[pi] = s;
                }
            };
        let record = |t: f64, y: &[f64], ex: &mut Extremes, trackers: &mut [Tracker]| {
            for pi in 0..np {
                let p = probes[pi];
                trackers[pi].push(t, y[pi], &mut ex.abs_max[p], &mut ex.min[p], true);
            }
            for (w, li) in load_idx.iter().enumerate() {
                if let Some(li) = *li {
                    if ex.liftoff_s[w].is_none() && y[li] <= 0.0 {
                        ex.liftoff_s[w] = Some(t);
                    }
                }
            }
            if let (Some(ub), Some(zi), Some(ti)) = (&ub, zi, ti) {
                let (g, xi) = ub.min_gap(y[zi], y[ti], v * t);
                if g < ex.min_gap.0 {
                    ex.min_gap = (g, t, xi);
                }
            }
            ex.samples += 1;
        };
        let mut j = 0usize; // next grid index
        for seg in 0..=cuts.len() {
            let ta = if seg == 0 { 0.0 } else { cuts[seg - 1] };
            let tb = if seg < cuts.len() {
                cuts[seg]
            } else {
                f64::INFINITY
            };
            if tb <= ta {
                continue;
            }
            let mid = if tb.is_finite() {
                0.5 * (ta + tb)
            } else {
                ta + 1.0
            };
            let active = [mid < t_hump, mid >= tau && mid < rear_exit];
            let forced = active[0] || active[1];
            // Continuity at ta: total modal state from the previous segment, minus the new
            // particular part.
            for (u, &(k, _)) in self.upper.iter().enumerate() {
                let free = eta_h[u] * (self.lambda[k] * (ta - t0)).exp();
                eta_h[u] = free + eta_p(ta, active_prev, k) - eta_p(ta, active, k);
            }
            t0 = ta;
            active_prev = active;
            for (pi, row) in coef_h.iter_mut().enumerate() {
                for r in 0..nr {
                    row[r] = C64::new(0.0, 0.0);
                    for (jj, act) in active.iter().enumerate() {
                        if *act {
                            row[r] += beta[jj][pi][r];
                        }
                    }
                }
            }
            let set_phasors = |t: f64, ph_m: &mut [C64], ph_h: &mut [C64]| {
                for (u, &(k, _)) in self.upper.iter().enumerate() {
                    ph_m[u] = eta_h[u] * (self.lambda[k] * (t - ta)).exp();
                }
                for r in 0..nr {
                    ph_h[r] = C64::from_polar(1.0, om[r] * t);
                }
            };
            // The input may kink at ta: parabolas start afresh, with an exact sample at ta.
            for tr in trackers.iter_mut() {
                tr.reset();
            }
            set_phasors(ta, &mut ph_m, &mut ph_h);
            eval(&ph_m, &ph_h, &coef_h, forced, &mut y);
            record(ta, &y, &mut ex, &mut trackers);
            while (j as f64) * dt <= ta {
                j += 1;
            }
            let mut tj = j as f64 * dt;
            set_phasors(tj, &mut ph_m, &mut ph_h);
            let mut count = 0usize;
            while tj < tb {
                eval(&ph_m, &ph_h, &coef_h, forced, &mut y);
                record(tj, &y, &mut ex, &mut trackers);
                for u in 0..nu {
                    ph_m[u] *= mu[u];
                }
                if forced {
                    for r in 0..nr {
                        ph_h[r] *= rho[r];
                    }
                }
                j += 1;
                tj = j as f64 * dt;
                count += 1;
                // After the rear exit: stop once a bound on the free response proves that no
                // later sample can reach the extremes found.
                if !tb.is_finite() && count % 16 == 0 {
                    let done = (0..np).all(|pi| {
                        let p = probes[pi];
                        let bound: f64 = (0..nu).map(|u| wup[pi][u].norm() * ph_m[u].norm()).sum();
                        let off = offsets[pi];
                        let hi_ok = off.abs() + bound <= ex.abs_max[p]
                            || bound < 1e-12 * (1.0 + ex.abs_max[p]);
                        let lo_ok = off - bound >= ex.min[p];
                        hi_ok && lo_ok
                    });
                    if done || tj > rear_exit + 120.0 {
                        break;
                    }
                }
            }
            if tb.is_finite() {
                // Left limit at tb (a tire load jumps there when the tire has damping).
                set_phasors(tb, &mut ph_m, &mut ph_h);
                eval(&ph_m, &ph_h, &coef_h, forced, &mut y);
                record(tb, &y, &mut ex, &mut trackers);
            }
        }
        for (w, li) in load_idx.iter().enumerate() {
            if let Some(li) = *li {
                let p = probes[li];
                if ex.liftoff_s[w].is_none() && ex.min[p] <= 0.0 {
                    ex.liftoff_s[w] = Some(trackers[li].t_min);
                }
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
