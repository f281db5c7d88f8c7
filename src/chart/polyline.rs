//! The exact reduction of a polyline on the pixel grid: the points a backend must stroke to
//! draw the same line.
//!
//! plotters hands a backend its series in whole pixels. A time history of a few thousand
//! samples across a panel 500 px wide puts four or more samples in each pixel column, and on
//! the integer grid most of them repeat the point before or continue the segment before in
//! the same direction. Dropping those leaves the very same line (the same segments end to
//! end, so the same stroke), with a fifth of the points: a software canvas scan-converts a
//! wide antialiased stroke in time that grows with its vertices (a 2000-point history took
//! 3.7 ms to raster on the 2-core VM, its 400-point reduction well under half of it), and each
//! vertex the page sends costs a call from wasm into the browser.
//!
//! Nothing is approximated: a point is dropped only when it equals the last point kept, or
//! when it lies on the ray that continues the last kept segment (collinear, exactly, in
//! integers, and not turning back, so a column's line that goes down and up again keeps both
//! of its ends).

/// A point in whole pixels (plotters' `BackendCoord`).
pub type BackendCoord = (i32, i32);

/// Appends `p` to the reduced polyline `out` (see the module docs).
pub fn push_reduced(out: &mut Vec<BackendCoord>, p: BackendCoord) {
    let n = out.len();
    if n > 0 && out[n - 1] == p {
        return;
    }
    if n >= 2 {
        let (a, b) = (out[n - 2], out[n - 1]);
        let (ux, uy) = (i64::from(b.0 - a.0), i64::from(b.1 - a.1));
        let (vx, vy) = (i64::from(p.0 - b.0), i64::from(p.1 - b.1));
        if ux * vy - uy * vx == 0 && ux * vx + uy * vy >= 0 {
            out[n - 1] = p;
            return;
        }
    }
    out.push(p);
}

/// The reduced polyline of `points` (see the module docs).
pub fn reduce(points: impl IntoIterator<Item = BackendCoord>) -> Vec<BackendCoord> {
    let mut out = Vec::new();
    for p in points {
        push_reduced(&mut out, p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Whether `p` lies on the segment from `a` to `b` (integers, exactly).
    fn on_segment(p: BackendCoord, a: BackendCoord, b: BackendCoord) -> bool {
        let cross = i64::from(b.0 - a.0) * i64::from(p.1 - a.1)
            - i64::from(b.1 - a.1) * i64::from(p.0 - a.0);
        cross == 0
            && p.0 >= a.0.min(b.0)
            && p.0 <= a.0.max(b.0)
            && p.1 >= a.1.min(b.1)
            && p.1 <= a.1.max(b.1)
    }

    /// The reduction draws the same line: its first and last points are the original's, each
    /// original point lies, in order, on the reduced segments, and every reduced point is an
    /// original point (so no segment goes anywhere the original did not).
    fn assert_same_line(orig: &[BackendCoord], red: &[BackendCoord]) {
        assert_eq!(red.first(), orig.first());
        assert_eq!(red.last(), orig.last());
        let mut seg = 0;
        for &p in orig {
            while seg + 1 < red.len() && !on_segment(p, red[seg], red[seg + 1]) {
                seg += 1;
            }
            if red.len() == 1 {
                assert_eq!(p, red[0]);
            } else {
                assert!(
                    seg + 1 < red.len(),
                    "{p:?} is not on the reduced line after segment {seg}"
                );
            }
        }
        let mut i = 0;
        for &r in red {
            while orig[i] != r {
                i += 1;
            }
        }
    }

    #[test]
    fn drops_repeats_and_straight_runs_and_keeps_turns() {
        let pts = [
            (0, 0),
            (0, 0),
            (1, 1),
            (2, 2),
            (3, 2),
            (4, 2),
            (4, 5),
            (4, 3),
            (4, 3),
        ];
        let red = reduce(pts);
        assert_eq!(red, vec![(0, 0), (2, 2), (4, 2), (4, 5), (4, 3)]);
        assert_same_line(&pts, &red);
        // A reversal on one line keeps its far end.
        assert_eq!(
            reduce([(0, 0), (5, 0), (2, 0)]),
            vec![(0, 0), (5, 0), (2, 0)]
        );
        assert_eq!(reduce([(7, 7), (7, 7)]), vec![(7, 7)]);
        assert!(reduce(std::iter::empty()).is_empty());
    }

    /// A damped oscillation of 2000 samples across 500 columns, as a time history is drawn:
    /// the same line with at most a quarter of the points.
    #[test]
    fn a_dense_history_keeps_its_line_with_far_fewer_points() {
        let n = 2000;
        let pts: Vec<BackendCoord> = (0..n)
            .map(|i| {
                let s = i as f64 / n as f64;
                (
                    (500.0 * s).round() as i32,
                    (90.0 + 60.0 * (20.0 * s).sin() * (-3.0 * s).exp()).round() as i32,
                )
            })
            .collect();
        let red = reduce(pts.iter().copied());
        assert!(red.len() * 4 <= pts.len(), "{} points kept", red.len());
        assert_same_line(&pts, &red);
    }

    /// Random walks on a small grid (many repeats, reversals and straight runs).
    #[test]
    fn random_walks_keep_their_line() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..500 {
            let len = rng.random_range(1..60);
            let mut p = (rng.random_range(-3..3), rng.random_range(-3..3));
            let mut pts = vec![p];
            for _ in 1..len {
                p = (
                    p.0 + rng.random_range(-1..=1),
                    p.1 + rng.random_range(-1..=1),
                );
                pts.push(p);
            }
            assert_same_line(&pts, &reduce(pts.iter().copied()));
        }
    }
}
