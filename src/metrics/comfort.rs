//! ISO 2631-1 ride comfort of a crossing: frequency-weighted seat acceleration and the figures
//! computed from it (REFERENCE_DATA.md 4, docs/beyond.md).
//!
//! The weighting is the analog band-limited filter of ISO 2631-1 (Annex A),
//! H(s) = H_h · H_l · H_t · H_s: a high-pass at f1, a low-pass at f2, the acceleration–velocity
//! transition (f3, f4, Q4) and, for Wk, the upward step (f5, Q5, f6, Q6). It is discretised as
//! four cascaded biquads, each by the bilinear transform with every corner frequency pre-warped
//! (ω' = 2 f_s tan(ω / 2 f_s)), on a signal resampled uniformly at
//! [`ComfortOptions::rate_hz`] (default 4 kHz) by linear interpolation, because the crossing's
//! own steps are not uniform. At 4 kHz the digital magnitude stays within 0.1 % of the analog
//! one from 0.5 to 80 Hz (tested).
//!
//! ```
//! use hump::metrics::comfort::{comfort, Weighting};
//! use hump::{model::Vehicle, profile::preset, sim::{simulate, SimOptions}};
//! assert!((Weighting::Wk.magnitude(4.0) - 0.967).abs() < 0.002);
//! let car = Vehicle::preset("car").unwrap().build().unwrap();
//! let run = simulate(&car, &preset("standard").unwrap(), 20.0 / 3.6, &SimOptions::default()).unwrap();
//! let r = comfort(&run);
//! assert!(r.vdv_ms175 > 0.0 && r.mtvv_ms2 >= r.a_w_ms2);
//! ```

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::sim::{probe, Crossing};

use std::f64::consts::{PI, SQRT_2};

/// Crest factors above this value mean the RMS method underestimates the severity
/// (ISO 2631-1 6.2.1): use MTVV and VDV.
pub const CREST_FACTOR_LIMIT: f64 = 9.0;

/// An ISO 2631-1 frequency weighting.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Weighting {
    /// Wk: vertical (z) acceleration on the seat (the default for the hump's seat figure).
    Wk,
    /// Wd: horizontal (x, y) acceleration on the seat.
    Wd,
}

/// Parameters of a weighting (Hz; Q dimensionless), as tabulated in REFERENCE_DATA.md 4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightingParameters {
    /// High-pass corner f1, Hz.
    pub f1: f64,
    /// Low-pass corner f2, Hz.
    pub f2: f64,
    /// Transition numerator corner f3, Hz.
    pub f3: f64,
    /// Transition denominator corner f4, Hz.
    pub f4: f64,
    /// Transition quality factor Q4.
    pub q4: f64,
    /// Upward step (f5, Q5, f6, Q6), Hz and dimensionless; `None` for Wd.
    pub step: Option<(f64, f64, f64, f64)>,
}

impl Weighting {
    /// The tabulated parameters.
    pub fn parameters(self) -> WeightingParameters {
        match self {
            Weighting::Wk => WeightingParameters {
                f1: 0.4,
                f2: 100.0,
                f3: 12.5,
                f4: 12.5,
                q4: 0.63,
                step: Some((2.37, 0.91, 3.35, 0.91)),
            },
            Weighting::Wd => WeightingParameters {
                f1: 0.4,
                f2: 100.0,
                f3: 2.0,
                f4: 2.0,
                q4: 0.63,
                step: None,
            },
        }
    }

    /// The analog sections as (numerator, denominator) coefficients in ascending powers of s.
    fn sections(self, warp: impl Fn(f64) -> f64) -> Vec<([f64; 3], [f64; 3])> {
        let p = self.parameters();
        let w = |f: f64| warp(2.0 * PI * f);
        let (w1, w2, w3, w4) = (w(p.f1), w(p.f2), w(p.f3), w(p.f4));
        let mut out = vec![
            // High-pass: s² / (s² + √2 ω1 s + ω1²).
            ([0.0, 0.0, 1.0], [w1 * w1, SQRT_2 * w1, 1.0]),
            // Low-pass: 1 / (1 + √2 s/ω2 + s²/ω2²).
            ([1.0, 0.0, 0.0], [1.0, SQRT_2 / w2, 1.0 / (w2 * w2)]),
            // Transition: (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²).
            (
                [1.0, 1.0 / w3, 0.0],
                [1.0, 1.0 / (p.q4 * w4), 1.0 / (w4 * w4)],
            ),
        ];
        if let Some((f5, q5, f6, q6)) = p.step {
            let (w5, w6) = (w(f5), w(f6));
            let g = (w5 / w6) * (w5 / w6);
            out.push((
                [g, g / (q5 * w5), g / (w5 * w5)],
                [1.0, 1.0 / (q6 * w6), 1.0 / (w6 * w6)],
            ));
        }
        out
    }

    /// The analog weighting H(j 2π f) (complex, dimensionless).
    pub fn response(self, f_hz: f64) -> Complex64 {
        let s = Complex64::new(0.0, 2.0 * PI * f_hz);
        self.sections(|w| w)
            .iter()
            .map(|(b, a)| (b[0] + s * (b[1] + s * b[2])) / (a[0] + s * (a[1] + s * a[2])))
            .product()
    }

    /// |H(j 2π f)| of the analog weighting.
    pub fn magnitude(self, f_hz: f64) -> f64 {
        self.response(f_hz).norm()
    }
}

/// One second-order section y = (b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²) x, run in
/// transposed direct form II.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Biquad {
    /// Numerator b0, b1, b2.
    pub b: [f64; 3],
    /// Denominator a1, a2 (a0 = 1).
    pub a: [f64; 2],
}

impl Biquad {
    /// Bilinear transform s = K (1 − z⁻¹)/(1 + z⁻¹) of (n0 + n1 s + n2 s²)/(d0 + d1 s + d2 s²).
    fn bilinear(num: [f64; 3], den: [f64; 3], k: f64) -> Biquad {
        let map = |c: [f64; 3]| {
            [
                c[0] + c[1] * k + c[2] * k * k,
                2.0 * c[0] - 2.0 * c[2] * k * k,
                c[0] - c[1] * k + c[2] * k * k,
            ]
        };
        let n = map(num);
        let d = map(den);
        Biquad {
            b: [n[0] / d[0], n[1] / d[0], n[2] / d[0]],
            a: [d[1] / d[0], d[2] / d[0]],
        }
    }

    /// The section's response at z = e^{jθ}.
    fn response(&self, theta: f64) -> Complex64 {
        let zi = Complex64::from_polar(1.0, -theta);
        (self.b[0] + zi * (self.b[1] + zi * self.b[2])) / (1.0 + zi * (self.a[0] + zi * self.a[1]))
    }
}

/// A weighting discretised at one sample rate: cascaded bilinear biquads with pre-warped
/// corner frequencies.
#[derive(Clone, Debug, PartialEq)]
pub struct DigitalWeighting {
    /// The weighting.
    pub weighting: Weighting,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// The sections, applied in order.
    pub sections: Vec<Biquad>,
}

impl DigitalWeighting {
    /// Designs the filter. `rate_hz` must be finite and above 2 f2 = 200 Hz (the low-pass
    /// corner must lie below the Nyquist frequency); 1 kHz or more is advised.
    pub fn new(weighting: Weighting, rate_hz: f64) -> Result<DigitalWeighting> {
        crate::error::positive("rate_hz", rate_hz)?;
        let nyquist_min = 2.0 * weighting.parameters().f2;
        if rate_hz <= nyquist_min {
            return Err(Error::invalid(
                "rate_hz",
                rate_hz,
                format!("must be > {nyquist_min} Hz (twice the low-pass corner)"),
            ));
        }
        let k = 2.0 * rate_hz;
        let warp = |w: f64| k * (w / k).tan();
        let sections = weighting
            .sections(warp)
            .into_iter()
            .map(|(n, d)| Biquad::bilinear(n, d, k))
            .collect();
        Ok(DigitalWeighting {
            weighting,
            rate_hz,
            sections,
        })
    }

    /// |H(e^{j 2π f / f_s})| of the digital filter.
    pub fn magnitude(&self, f_hz: f64) -> f64 {
        let theta = 2.0 * PI * f_hz / self.rate_hz;
        self.sections
            .iter()
            .map(|s| s.response(theta))
            .product::<Complex64>()
            .norm()
    }

    /// Filters a uniformly sampled signal (zero initial state).
    ///
    /// Every section in one pass over the samples, each with its own state: the arithmetic
    /// of a pass per section in the same order (so the same bits), but the processor overlaps
    /// one section's recurrence with the next one's instead of running them one after the
    /// other (the page filters a crossing's seat acceleration every frame of a drag).
    pub fn filter(&self, x: &[f64]) -> Vec<f64> {
        let mut z = vec![(0.0f64, 0.0f64); self.sections.len()];
        x.iter()
            .map(|&v| {
                let mut input = v;
                for (s, (z1, z2)) in self.sections.iter().zip(z.iter_mut()) {
                    let out = s.b[0] * input + *z1;
                    *z1 = s.b[1] * input - s.a[0] * out + *z2;
                    *z2 = s.b[2] * input - s.a[1] * out;
                    input = out;
                }
                input
            })
            .collect()
    }
}

/// Subjective reaction bands of ISO 2631-1 Annex C (public transport). They overlap, so a
/// value can fall into two bands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ComfortReaction {
    /// Below 0.315 m/s².
    NotUncomfortable,
    /// 0.315 to 0.63 m/s².
    ALittleUncomfortable,
    /// 0.5 to 1 m/s².
    FairlyUncomfortable,
    /// 0.8 to 1.6 m/s².
    Uncomfortable,
    /// 1.25 to 2.5 m/s².
    VeryUncomfortable,
    /// Above 2 m/s².
    ExtremelyUncomfortable,
}

impl ComfortReaction {
    /// The reaction in words, as ISO 2631-1 Annex C names it ("fairly uncomfortable").
    pub fn label(self) -> &'static str {
        match self {
            ComfortReaction::NotUncomfortable => "not uncomfortable",
            ComfortReaction::ALittleUncomfortable => "a little uncomfortable",
            ComfortReaction::FairlyUncomfortable => "fairly uncomfortable",
            ComfortReaction::Uncomfortable => "uncomfortable",
            ComfortReaction::VeryUncomfortable => "very uncomfortable",
            ComfortReaction::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }

    /// The band's position, mildest first (0–5).
    pub fn index(self) -> usize {
        ComfortReaction::ALL
            .iter()
            .position(|x| *x == self)
            .unwrap_or(0)
    }

    /// The band's range [low, high) in m/s² (high = ∞ for the last band).
    pub fn range_ms2(self) -> (f64, f64) {
        match self {
            ComfortReaction::NotUncomfortable => (0.0, 0.315),
            ComfortReaction::ALittleUncomfortable => (0.315, 0.63),
            ComfortReaction::FairlyUncomfortable => (0.5, 1.0),
            ComfortReaction::Uncomfortable => (0.8, 1.6),
            ComfortReaction::VeryUncomfortable => (1.25, 2.5),
            ComfortReaction::ExtremelyUncomfortable => (2.0, f64::INFINITY),
        }
    }

    /// All bands, mildest first.
    pub const ALL: [ComfortReaction; 6] = [
        ComfortReaction::NotUncomfortable,
        ComfortReaction::ALittleUncomfortable,
        ComfortReaction::FairlyUncomfortable,
        ComfortReaction::Uncomfortable,
        ComfortReaction::VeryUncomfortable,
        ComfortReaction::ExtremelyUncomfortable,
    ];
}

/// The Annex C bands that contain a weighted acceleration `a_ms2` (m/s²), mildest first; each
/// band includes its lower limit and excludes its upper one. Overlapping bands give two
/// entries (0.7 m/s² is "fairly uncomfortable" only, 0.9 m/s² both "fairly" and
/// "uncomfortable"). A negative or non-finite value gives an empty list.
///
/// ```
/// use hump::metrics::comfort::{reactions, ComfortReaction::*};
/// assert_eq!(reactions(0.55), vec![ALittleUncomfortable, FairlyUncomfortable]);
/// assert_eq!(reactions(3.0), vec![ExtremelyUncomfortable]);
/// ```
pub fn reactions(a_ms2: f64) -> Vec<ComfortReaction> {
    if !(a_ms2.is_finite() && a_ms2 >= 0.0) {
        return Vec::new();
    }
    ComfortReaction::ALL
        .into_iter()
        .filter(|r| {
            let (lo, hi) = r.range_ms2();
            a_ms2 >= lo && a_ms2 < hi
        })
        .collect()
}

/// Settings of the comfort analysis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ComfortOptions {
    /// The weighting (default Wk: vertical seat acceleration).
    pub weighting: Weighting,
    /// Uniform resampling rate, Hz (> 200; default 4000).
    pub rate_hz: f64,
    /// Zero signal appended after the crossing, s (≥ 0; default 1.0): the vehicle is at rest
    /// after the crossing, and the tail lets the filter ring out so that MTVV and VDV see
    /// the whole weighted response. It counts in the duration of a_w.
    pub tail_s: f64,
    /// Running-RMS integration time τ, s (> 0; default 1.0, ISO 2631-1 6.3.1).
    pub tau_s: f64,
}

impl Default for ComfortOptions {
    fn default() -> Self {
        ComfortOptions {
            weighting: Weighting::Wk,
            rate_hz: 4000.0,
            tail_s: 1.0,
            tau_s: 1.0,
        }
    }
}

impl ComfortOptions {
    /// Checks every setting.
    pub fn validate(&self) -> Result<()> {
        DigitalWeighting::new(self.weighting, self.rate_hz)?;
        crate::error::non_negative("tail_s", self.tail_s)?;
        crate::error::positive("tau_s", self.tau_s)?;
        Ok(())
    }
}

/// ISO 2631-1 figures of one weighted acceleration history.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComfortReport {
    /// The weighting used.
    pub weighting: Weighting,
    /// Resampling rate, Hz.
    pub rate_hz: f64,
    /// Analysed duration T (crossing plus tail), s.
    pub duration_s: f64,
    /// RMS of the unweighted acceleration over T, m/s².
    pub unweighted_rms_ms2: f64,
    /// Weighted RMS a_w over T, m/s².
    pub a_w_ms2: f64,
    /// Peak |a_w(t)|, m/s².
    pub peak_ms2: f64,
    /// Crest factor peak / a_w (0 when a_w = 0).
    pub crest_factor: f64,
    /// The crest factor exceeds 9: the RMS method is not adequate, use MTVV and VDV.
    pub crest_warning: bool,
    /// Maximum transient vibration value: the largest running RMS (τ, linear integration), m/s².
    pub mtvv_ms2: f64,
    /// When the running RMS peaks (end of its window), s.
    pub mtvv_at_s: f64,
    /// Vibration dose value (∫ a_w⁴ dt)^¼, m/s^1.75.
    pub vdv_ms175: f64,
    /// Annex C bands that contain a_w.
    pub reactions: Vec<ComfortReaction>,
    /// Annex C bands that contain MTVV (the figure a single crossing is better judged by).
    pub reactions_mtvv: Vec<ComfortReaction>,
}

/// Resamples (t_i, y_i) by linear interpolation at `rate_hz` from t_0 to t_last (uniform grid
/// t_0 + k / rate). Samples whose time does not increase are skipped.
pub fn resample(t: &[f64], y: &[f64], rate_hz: f64) -> Vec<f64> {
    let n = t.len().min(y.len());
    if n == 0 || !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Vec::new();
    }
    let t0 = t[0];
    let span = t[n - 1] - t0;
    if !(span.is_finite() && span > 0.0) {
        return vec![y[0]];
    }
    let count = (span * rate_hz).floor() as usize + 1;
    let mut out = Vec::with_capacity(count);
    let mut i = 0;
    for k in 0..count {
        let tk = t0 + k as f64 / rate_hz;
        while i + 2 < n && t[i + 1] <= tk {
            i += 1;
        }
        let (ta, tb) = (t[i], t[i + 1]);
        let v = if tb > ta {
            let s = ((tk - ta) / (tb - ta)).clamp(0.0, 1.0);
            y[i] + s * (y[i + 1] - y[i])
        } else {
            y[i + 1]
        };
        out.push(v);
    }
    out
}

/// Running RMS with linear integration over τ (ISO 2631-1 6.3.1, eq. 2) of a uniformly
/// sampled signal: r_k = √( (1/τ) Σ_{j=k−N+1..k} a_j² Δt ), N = round(τ f_s), the signal
/// taken as zero before its start. Returns one value per sample.
pub fn running_rms(a: &[f64], rate_hz: f64, tau_s: f64) -> Vec<f64> {
    let dt = 1.0 / rate_hz;
    let window = ((tau_s * rate_hz).round() as usize).max(1);
    let mut out = Vec::with_capacity(a.len());
    // Prefix sums of a² (compensated, so a long tail of zeros does not leave drift).
    let mut prefix = Vec::with_capacity(a.len() + 1);
    let (mut sum, mut comp) = (0.0f64, 0.0f64);
    prefix.push(0.0);
    for v in a {
        let yk = v * v - comp;
        let tk = sum + yk;
        comp = (tk - sum) - yk;
        sum = tk;
        prefix.push(sum);
    }
    for k in 0..a.len() {
        let lo = (k + 1).saturating_sub(window);
        let e = (prefix[k + 1] - prefix[lo]).max(0.0);
        out.push((e * dt / tau_s).sqrt());
    }
    out
}

/// The largest value of [`running_rms`] and the first sample where it is reached (0 and 0
/// for a signal of zeros), without the per-sample square roots: the root is monotonic, so the
/// largest window energy gives the largest running RMS.
fn running_rms_max(a: &[f64], rate_hz: f64, tau_s: f64) -> (usize, f64) {
    let dt = 1.0 / rate_hz;
    let window = ((tau_s * rate_hz).round() as usize).max(1);
    let mut prefix = Vec::with_capacity(a.len() + 1);
    let (mut sum, mut comp) = (0.0f64, 0.0f64);
    prefix.push(0.0);
    let (mut k_max, mut e_max) = (0, 0.0f64);
    for (k, v) in a.iter().enumerate() {
        let yk = v * v - comp;
        let tk = sum + yk;
        comp = (tk - sum) - yk;
        sum = tk;
        prefix.push(sum);
        let lo = (k + 1).saturating_sub(window);
        let e = (sum - prefix[lo]).max(0.0);
        if e > e_max {
            (k_max, e_max) = (k, e);
        }
    }
    (k_max, (e_max * dt / tau_s).sqrt())
}

/// Figures of a uniformly sampled weighted acceleration `a_w` (m/s²) at `rate_hz`.
fn figures(unweighted: &[f64], aw: &[f64], opts: &ComfortOptions) -> ComfortReport {
    let n = aw.len();
    let dt = 1.0 / opts.rate_hz;
    let mean_sq = |s: &[f64]| {
        if s.is_empty() {
            0.0
        } else {
            s.iter().map(|v| v * v).sum::<f64>() / s.len() as f64
        }
    };
    let a_w = mean_sq(aw).sqrt();
    let peak = aw.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let crest = if a_w > 0.0 { peak / a_w } else { 0.0 };
    let (k_max, mtvv) = running_rms_max(aw, opts.rate_hz, opts.tau_s);
    let vdv = (aw.iter().map(|v| v.powi(4)).sum::<f64>() * dt).powf(0.25);
    ComfortReport {
        weighting: opts.weighting,
        rate_hz: opts.rate_hz,
        duration_s: n as f64 * dt,
        unweighted_rms_ms2: mean_sq(unweighted).sqrt(),
        a_w_ms2: a_w,
        peak_ms2: peak,
        crest_factor: crest,
        crest_warning: crest > CREST_FACTOR_LIMIT,
        mtvv_ms2: mtvv,
        mtvv_at_s: k_max as f64 * dt,
        vdv_ms175: vdv,
        reactions: reactions(a_w),
        reactions_mtvv: reactions(mtvv),
    }
}

/// Figures of an already weighted, uniformly sampled acceleration `a_w` (m/s², at
/// `opts.rate_hz`; `opts.weighting` is only recorded and `opts.tail_s` is not applied). The
/// unweighted RMS is reported as that of `a_w`.
pub fn report_of_weighted(a_w: &[f64], opts: &ComfortOptions) -> Result<ComfortReport> {
    opts.validate()?;
    if let Some(bad) = a_w.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid("a_w", *bad, "samples must be finite"));
    }
    Ok(figures(a_w, a_w, opts))
}

/// ISO 2631-1 figures of an acceleration history (t_i s, a_i m/s², t increasing, any steps):
/// resampled at `opts.rate_hz`, a tail of zeros appended, weighted, then a_w, crest factor,
/// MTVV and VDV. Times are reported from t_0.
pub fn comfort_of(t: &[f64], a: &[f64], opts: &ComfortOptions) -> Result<ComfortReport> {
    opts.validate()?;
    if t.len() != a.len() {
        return Err(Error::invalid(
            "acceleration",
            a.len() as f64,
            format!("needs as many samples as times ({})", t.len()),
        ));
    }
    if let Some(bad) = t.iter().chain(a).find(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "acceleration",
            *bad,
            "times and samples must be finite",
        ));
    }
    Ok(analyse(t, a, opts))
}

/// The analysis for valid options (never fails; empty input gives zeros).
fn analyse(t: &[f64], a: &[f64], opts: &ComfortOptions) -> ComfortReport {
    let mut x = resample(t, a, opts.rate_hz);
    let tail = (opts.tail_s * opts.rate_hz).round() as usize;
    x.extend(std::iter::repeat_n(0.0, tail));
    let aw = match DigitalWeighting::new(opts.weighting, opts.rate_hz) {
        Ok(f) => f.filter(&x),
        Err(_) => vec![0.0; x.len()],
    };
    figures(&x, &aw, opts)
}

/// Wk comfort figures of the seat acceleration of a crossing, with the default options
/// (4 kHz, 1 s tail, τ = 1 s).
pub fn comfort(crossing: &Crossing) -> ComfortReport {
    comfort_with(crossing, &ComfortOptions::default())
        .unwrap_or_else(|_| figures(&[], &[], &ComfortOptions::default()))
}

/// Comfort figures of the seat acceleration of a crossing with the given options.
pub fn comfort_with(crossing: &Crossing, opts: &ComfortOptions) -> Result<ComfortReport> {
    let seat = crossing
        .probes
        .get(probe::SEAT_ACC)
        .map(Vec::as_slice)
        .unwrap_or(&[]);
    comfort_of(&crossing.t, seat, opts)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ISO 2631-1 Table 3 values of |Wk| (REFERENCE_DATA.md 4), to three digits.
    const WK_CHECK: [(f64, f64); 6] = [
        (0.5, 0.418),
        (1.0, 0.482),
        (2.0, 0.531),
        (4.0, 0.967),
        (8.0, 1.036),
        (16.0, 0.769),
    ];

    #[test]
    fn analog_wk_matches_the_table() {
        for (f, want) in WK_CHECK {
            let got = Weighting::Wk.magnitude(f);
            // Table values are rounded to 3 digits: allow half a unit of the last digit + 0.1 %.
            assert!(
                (got - want).abs() <= 0.0005 + 1e-3 * want,
                "{f} Hz: {got} vs {want}"
            );
        }
    }

    #[test]
    fn digital_follows_analog_from_half_to_80_hz() {
        for w in [Weighting::Wk, Weighting::Wd] {
            let d = DigitalWeighting::new(w, 4000.0).unwrap();
            let mut worst = 0.0f64;
            let mut f = 0.5;
            while f <= 80.0 {
                let rel = (d.magnitude(f) / w.magnitude(f) - 1.0).abs();
                worst = worst.max(rel);
                f *= 1.05;
            }
            assert!(worst < 1e-3, "{w:?}: worst relative error {worst}");
        }
    }

    #[test]
    fn bands_overlap_as_annex_c() {
        use ComfortReaction::*;
        assert_eq!(reactions(0.1), vec![NotUncomfortable]);
        assert_eq!(reactions(0.315), vec![ALittleUncomfortable]);
        assert_eq!(reactions(0.9), vec![FairlyUncomfortable, Uncomfortable]);
        assert_eq!(reactions(1.3), vec![Uncomfortable, VeryUncomfortable]);
        assert_eq!(
            reactions(2.2),
            vec![VeryUncomfortable, ExtremelyUncomfortable]
        );
        assert!(reactions(f64::NAN).is_empty());
    }

    #[test]
    fn running_rms_of_a_constant_builds_up_over_tau() {
        let r = running_rms(&[2.0; 3000], 1000.0, 1.0);
        assert!((r[499] - 2.0 * 0.5f64.sqrt()).abs() < 1e-12);
        assert!((r[2999] - 2.0).abs() < 1e-12);
    }

    /// The one-pass filter gives the bits of a pass per section, and the running maximum the
    /// maximum of the running RMS, on a crossing-like signal with a long tail of zeros.
    #[test]
    fn one_pass_filter_and_running_maximum_match_the_plain_computations() {
        let rate = 4000.0;
        let f = DigitalWeighting::new(Weighting::Wk, rate).unwrap();
        let x: Vec<f64> = (0..20_000)
            .map(|i| {
                let t = i as f64 / rate;
                if t < 3.0 {
                    3.0 * (9.0 * t).sin() * (-1.5 * t).exp() + 0.4 * (61.0 * t).cos()
                } else {
                    0.0
                }
            })
            .collect();
        let mut plain = x.clone();
        for s in &f.sections {
            let (mut z1, mut z2) = (0.0, 0.0);
            for v in plain.iter_mut() {
                let input = *v;
                let out = s.b[0] * input + z1;
                z1 = s.b[1] * input - s.a[0] * out + z2;
                z2 = s.b[2] * input - s.a[1] * out;
                *v = out;
            }
        }
        let aw = f.filter(&x);
        assert_eq!(aw, plain);
        let run = running_rms(&aw, rate, 1.0);
        let (k, m) = running_rms_max(&aw, rate, 1.0);
        let best = run.iter().copied().fold(0.0f64, f64::max);
        assert_eq!(m, best);
        assert_eq!(run[k], best);
        assert_eq!(running_rms_max(&[0.0; 10], rate, 1.0), (0, 0.0));
    }

    #[test]
    fn resample_is_linear_interpolation() {
        let y = resample(&[0.0, 1.0, 3.0], &[0.0, 1.0, 5.0], 2.0);
        assert_eq!(y, vec![0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0]);
    }

    #[test]
    fn options_are_checked() {
        let mut o = ComfortOptions::default();
        assert!(o.validate().is_ok());
        o.rate_hz = 150.0;
        assert!(o.validate().is_err());
        assert!(comfort_of(&[0.0, 1.0], &[0.0], &ComfortOptions::default()).is_err());
    }
}
