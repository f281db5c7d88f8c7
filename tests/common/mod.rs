//! Shared test helpers: a high-accuracy reference integrator written independently of the
//! crate's engines (adaptive Dormand–Prince 5(4) on M q̈ + C q̇ + K q = K_t u + C_t u̇ in the
//! original coordinates, integrated piecewise between the input's kinks).
#![allow(dead_code, clippy::needless_range_loop)]

use hump::model::VehicleModel;
use hump::profile::Profile;

/// Result of a reference run.
pub struct Reference {
    pub t: Vec<f64>,
    pub seat_acc: Vec<f64>,
    pub loads: [Vec<f64>; 2],
    pub peak_seat_acc: f64,
    pub min_load: [f64; 2],
}

fn mat_vec(m: &[Vec<f64>], v: &[f64]) -> Vec<f64> {
    m.iter()
        .map(|r| r.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

/// Integrates a crossing at speed v (m/s) to `t_end` with relative/absolute tolerance `tol`,
/// recording on a grid of spacing `out_dt`.
pub fn reference(
    model: &VehicleModel,
    profile: &Profile,
    v: f64,
    t_end: f64,
    tol: f64,
    out_dt: f64,
) -> Reference {
    let a = &model.asm;
    let n = a.dofs();
    let k: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| a.stiffness[(i, j)]).collect())
        .collect();
    let c: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| a.damping[(i, j)]).collect())
        .collect();
    let m: Vec<f64> = a.mass.iter().copied().collect();
    let tires: Vec<(usize, f64, f64, f64)> = model
        .layout
        .tires
        .iter()
        .map(|t| (a.z_dof[t.wheel], t.stiffness, t.damping, t.lag / v))
        .collect();
    let sampler = profile.sampler();
    let road = |t: f64, lag: f64| {
        let x = v * (t - lag);
        (sampler.height(x), v * sampler.slope(x))
    };
    let acc = |t: f64, y: &[f64]| -> Vec<f64> {
        let (q, qd) = y.split_at(n);
        let kq = mat_vec(&k, q);
        let cq = mat_vec(&c, qd);
        let mut f = vec![0.0; n];
        for &(w, kt, ct, lag) in &tires {
            let (u, ud) = road(t, lag);
            f[w] += kt * u + ct * ud;
        }
        (0..n).map(|i| (f[i] - kq[i] - cq[i]) / m[i]).collect()
    };
    let rhs = |t: f64, y: &[f64]| -> Vec<f64> {
        let mut d = y[n..].to_vec();
        d.extend(acc(t, y));
        d
    };
    let loads = |t: f64, y: &[f64]| -> [f64; 2] {
        let mut out = [0.0; 2];
        for (i, &(w, kt, ct, lag)) in tires.iter().enumerate() {
            let (u, ud) = road(t, lag);
            out[i] = model.static_loads_n[i] + kt * (u - y[w]) + ct * (ud - y[n + w]);
        }
        out
    };
    // Breakpoints: wheel entries and exits.
    let l = profile.length();
    let mut cuts: Vec<f64> = tires
        .iter()
        .flat_map(|&(_, _, _, lag)| [lag, lag + l / v])
        .collect();
    cuts.push(t_end);
    cuts.retain(|&c| c > 0.0 && c <= t_end);
    cuts.sort_by(f64::total_cmp);
    let mut y = vec![0.0; 2 * n];
    let mut t = 0.0;
    let mut out = Reference {
        t: vec![],
        seat_acc: vec![],
        loads: [vec![], vec![]],
        peak_seat_acc: 0.0,
        min_load: [f64::INFINITY; 2],
    };
    let seat = a.z_dof[model.roles.seat];
    // `side` = +1 records the value just after t, −1 just before (a damped tire's load jumps
    // where the road's slope does).
    let record_side = |t: f64, y: &[f64], out: &mut Reference, side: f64| {
        let s = acc(t + side * 1e-13, y)[seat];
        out.t.push(t);
        out.seat_acc.push(s);
        let ld = loads(t + side * 1e-13, y);
        for i in 0..2 {
            out.loads[i].push(ld[i]);
        }
    };
    let record = |t: f64, y: &[f64], out: &mut Reference| record_side(t, y, out, 1.0);
    record(0.0, &y, &mut out);
    let mut next_out: f64 = out_dt;
    let mut h: f64 = 1e-4;
    for &cut in &cuts {
        while t < cut - 1e-14 {
            let target = next_out.min(cut);
            // Adaptive steps from t to target.
            while t < target - 1e-14 {
                let hh = h.min(target - t);
                let (ynew, err) = dopri_step(&rhs, t, &y, hh, n);
                let sc: f64 = (0..2 * n)
                    .map(|i| {
                        let s = tol * (1.0 + y[i].abs().max(ynew[i].abs()) * 1e3);
                        (err[i] / s).powi(2)
                    })
                    .sum::<f64>()
                    / (2 * n) as f64;
                let e = sc.sqrt();
                // A kink inside a step (a flat-top ramp joining its plateau, with tire damping,
                // puts a jump in the acceleration) is stepped over at the smallest step.
                if e <= 1.0 || hh <= 1e-9 {
                    t += hh;
                    y = ynew;
                }
                let fac = if e == 0.0 {
                    5.0
                } else {
                    (0.9 * e.powf(-0.2)).clamp(0.2, 5.0)
                };
                h = (hh * fac).max(1e-9);
            }
            if (t - next_out).abs() < 1e-12 {
                record(t, &y, &mut out);
                next_out += out_dt;
            }
        }
        // The input kinks here: record the exact values on both sides of the cut too.
        if out.t.last().is_some_and(|&l| (l - t).abs() > 1e-12) {
            record(t, &y, &mut out);
        }
        record_side(t, &y, &mut out, -1.0);
    }
    out.peak_seat_acc = out.seat_acc.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // Parabolic refinement around the discrete peak.
    if let Some(i) = out
        .seat_acc
        .iter()
        .position(|v| v.abs() == out.peak_seat_acc)
    {
        if i > 0 && i + 1 < out.seat_acc.len() {
            let (y0, y1, y2) = (
                out.seat_acc[i - 1].abs(),
                out.seat_acc[i].abs(),
                out.seat_acc[i + 1].abs(),
            );
            let den = y0 - 2.0 * y1 + y2;
            if den != 0.0 {
                let s = 0.5 * (y0 - y2) / den;
                if s.abs() <= 1.0 {
                    out.peak_seat_acc = out.peak_seat_acc.max(y1 - 0.25 * (y0 - y2) * s);
                }
            }
        }
    }
    for i in 0..2 {
        out.min_load[i] = out.loads[i].iter().fold(f64::INFINITY, |m, &v| m.min(v));
    }
    out
}

fn dopri_step(
    f: &dyn Fn(f64, &[f64]) -> Vec<f64>,
    t: f64,
    y: &[f64],
    h: f64,
    n: usize,
) -> (Vec<f64>, Vec<f64>) {
    const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
    const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ];
    const B5: [f64; 7] = [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ];
    const B4: [f64; 7] = [
        5179.0 / 57600.0,
        0.0,
        7571.0 / 16695.0,
        393.0 / 640.0,
        -92097.0 / 339200.0,
        187.0 / 2100.0,
        1.0 / 40.0,
    ];
    let dim = 2 * n;
    let mut ks: Vec<Vec<f64>> = Vec::with_capacity(7);
    for s in 0..7 {
        let mut ys = y.to_vec();
        for (j, kj) in ks.iter().enumerate() {
            for i in 0..dim {
                ys[i] += h * A[s][j] * kj[i];
            }
        }
        ks.push(f(t + C[s] * h, &ys));
    }
    let mut y5 = y.to_vec();
    let mut err = vec![0.0; dim];
    for i in 0..dim {
        let mut d5 = 0.0;
        let mut d4 = 0.0;
        for s in 0..7 {
            d5 += B5[s] * ks[s][i];
            d4 += B4[s] * ks[s][i];
        }
        y5[i] += h * d5;
        err[i] = h * (d5 - d4);
    }
    (y5, err)
}
