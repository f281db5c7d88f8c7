//! A sweep thinned while the design is being dragged, and filled in when it rests.
//!
//! The page sweeps both lanes on the settings' grid (116 speeds by default) at every input of
//! a drag. For the heavier vehicles (the published truck, the fire engine: about 5 ms a sweep
//! in wasm on the 2-core VM) the two sweeps alone took most of a 60 Hz frame. While the design
//! moves, the page therefore sweeps every `stride`-th speed of the grid (and always its last),
//! with the stride chosen from the cost of the previous sweeps so that the two lanes stay
//! within a budget ([`stride_for`]); once the design has rested, it sweeps the speeds left out
//! and merges them in ([`merge`]), so the chart, the numbers and the lift-off speeds are those
//! of the whole grid again. Each speed's crossing is independent of the others, so the merged
//! sweep is the whole grid's sweep exactly (tests/thinned.rs).

use super::SpeedSweep;

/// The largest stride a drag uses: at most every 4th speed of the grid, so a curve keeps its
/// shape (the default grid's 1 km/h becomes 4 km/h at most).
pub const MAX_STRIDE: usize = 4;

/// The stride that brings a sweep of `n` speeds, at `ms_per_speed` for all lanes together,
/// within `budget_ms`: the smallest stride whose thinned grid fits, from 1 (every speed) to
/// [`MAX_STRIDE`]. A cost that is not known (NaN, zero, negative) gives 1.
///
/// ```
/// use hump::metrics::thinned::stride_for;
/// assert_eq!(stride_for(116, 0.075, 4.0), 3); // 8.7 ms a sweep: 39 speeds, 2.9 ms
/// assert_eq!(stride_for(116, 0.02, 4.0), 1); // 2.3 ms: every speed
/// assert_eq!(stride_for(116, f64::NAN, 4.0), 1);
/// ```
pub fn stride_for(n: usize, ms_per_speed: f64, budget_ms: f64) -> usize {
    if !(ms_per_speed > 0.0 && ms_per_speed.is_finite()) || n < 2 {
        return 1;
    }
    (1..=MAX_STRIDE)
        .find(|&s| kept(n, s).len() as f64 * ms_per_speed <= budget_ms)
        .unwrap_or(MAX_STRIDE)
}

/// The indices of a grid of `n` speeds that a sweep with `stride` keeps: 0, stride, 2·stride,
/// … and the last, each once, ascending.
pub fn kept(n: usize, stride: usize) -> Vec<usize> {
    let stride = stride.max(1);
    let mut idx: Vec<usize> = (0..n).step_by(stride).collect();
    if n > 0 && idx.last() != Some(&(n - 1)) {
        idx.push(n - 1);
    }
    idx
}

/// Splits `speeds` into the speeds a sweep with `stride` keeps and the ones it leaves out,
/// both ascending as in `speeds`.
///
/// ```
/// use hump::metrics::thinned::split;
/// let (kept, rest) = split(&[5.0, 6.0, 7.0, 8.0, 9.0, 10.0], 2);
/// assert_eq!(kept, [5.0, 7.0, 9.0, 10.0]);
/// assert_eq!(rest, [6.0, 8.0]);
/// ```
pub fn split(speeds: &[f64], stride: usize) -> (Vec<f64>, Vec<f64>) {
    let keep = kept(speeds.len(), stride);
    let mut is_kept = vec![false; speeds.len()];
    keep.iter().for_each(|&i| is_kept[i] = true);
    let kept_speeds = keep.iter().map(|&i| speeds[i]).collect();
    let rest = speeds
        .iter()
        .zip(&is_kept)
        .filter(|(_, &k)| !k)
        .map(|(&s, _)| s)
        .collect();
    (kept_speeds, rest)
}

/// The sweep of both grids' speeds, ascending: `a` and `b` merged report by report (a speed
/// in both is taken once, from `a`).
pub fn merge(a: &SpeedSweep, b: &SpeedSweep) -> SpeedSweep {
    let mut reports = Vec::with_capacity(a.reports.len() + b.reports.len());
    let (mut i, mut j) = (0, 0);
    while i < a.reports.len() || j < b.reports.len() {
        let take_a = match (a.reports.get(i), b.reports.get(j)) {
            (Some(x), Some(y)) => x.speed_kmh <= y.speed_kmh,
            (Some(_), None) => true,
            _ => false,
        };
        if take_a {
            if let Some(y) = b.reports.get(j) {
                if y.speed_kmh == a.reports[i].speed_kmh {
                    j += 1;
                }
            }
            reports.push(a.reports[i].clone());
            i += 1;
        } else {
            reports.push(b.reports[j].clone());
            j += 1;
        }
    }
    SpeedSweep {
        speeds_kmh: reports.iter().map(|r| r.speed_kmh).collect(),
        reports,
    }
}
