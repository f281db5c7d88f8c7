//! Natural cubic spline through measured points (the `Sampled` profile).
//!
//! Construction solves the tridiagonal system for the knot second derivatives once (O(n));
//! evaluation is a binary search plus a cubic (O(log n)). Construction never panics: with fewer
//! than two usable points the spline is zero everywhere, and with x not strictly increasing
//! the values are meaningless (possibly NaN) but no index goes out of bounds. Callers that need
//! meaningful values validate the points first (`Profile::validate`).

/// A natural cubic spline s(x) through (x_i, y_i), zero outside [0, x_last].
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Spline {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives s''(x_i); zero at both ends (natural spline).
    m: Vec<f64>,
}

impl Spline {
    /// Builds the spline through the first min(x.len(), y.len()) points.
    pub(crate) fn new(x: &[f64], y: &[f64]) -> Self {
        let n = x.len().min(y.len());
        let x = x[..n].to_vec();
        let y = y[..n].to_vec();
        let mut m = vec![0.0; n];
        if n >= 3 {
            // Thomas algorithm on rows i = 1..n-2:
            // d_{i-1} m_{i-1} + 2 (d_{i-1} + d_i) m_i + d_i m_{i+1} = 6 (slope_i - slope_{i-1}).
            let interior = n - 2;
            let mut diag = vec![0.0; interior];
            let mut upper = vec![0.0; interior];
            let mut rhs = vec![0.0; interior];
            for k in 0..interior {
                let i = k + 1;
                let d0 = x[i] - x[i - 1];
                let d1 = x[i + 1] - x[i];
                let lower = d0;
                let mut b = 2.0 * (d0 + d1);
                let mut r = 6.0 * ((y[i + 1] - y[i]) / d1 - (y[i] - y[i - 1]) / d0);
                if k > 0 {
                    let w = lower / diag[k - 1];
                    b -= w * upper[k - 1];
                    r -= w * rhs[k - 1];
                }
                diag[k] = b;
                upper[k] = d1;
                rhs[k] = r;
            }
            let mut next = 0.0;
            for k in (0..interior).rev() {
                let value = (rhs[k] - upper[k] * next) / diag[k];
                m[k + 1] = value;
                next = value;
            }
        }
        Spline { x, y, m }
    }

    /// Last knot, the end of the domain.
    pub(crate) fn length(&self) -> f64 {
        self.x.last().copied().unwrap_or(0.0)
    }

    /// Number of knots.
    pub(crate) fn knots(&self) -> usize {
        self.x.len()
    }

    /// Index i of the interval [x_i, x_{i+1}] holding `x` (clamped to the first/last interval).
    /// Requires at least two knots.
    fn interval(&self, x: f64) -> usize {
        let n = self.x.len();
        let after = self.x.partition_point(|&xi| xi <= x);
        after.saturating_sub(1).min(n - 2)
    }

    fn in_domain(&self, x: f64) -> bool {
        self.x.len() >= 2 && (0.0..=self.length()).contains(&x)
    }

    /// s(x); 0 outside [0, x_last].
    pub(crate) fn height(&self, x: f64) -> f64 {
        if !self.in_domain(x) {
            return 0.0;
        }
        let i = self.interval(x);
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let d = x1 - x0;
        let a = x1 - x;
        let b = x - x0;
        m0 * a * a * a / (6.0 * d)
            + m1 * b * b * b / (6.0 * d)
            + (y0 / d - m0 * d / 6.0) * a
            + (y1 / d - m1 * d / 6.0) * b
    }

    /// s'(x); 0 outside [0, x_last].
    pub(crate) fn slope(&self, x: f64) -> f64 {
        if !self.in_domain(x) {
            return 0.0;
        }
        let i = self.interval(x);
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let d = x1 - x0;
        let a = x1 - x;
        let b = x - x0;
        -m0 * a * a / (2.0 * d) + m1 * b * b / (2.0 * d) + (y1 - y0) / d - (m1 - m0) * d / 6.0
    }

    /// ∫ s dx over [x_0, x_last] (exact for the cubic pieces).
    pub(crate) fn integral(&self) -> f64 {
        (0..self.x.len().saturating_sub(1))
            .map(|i| {
                let d = self.x[i + 1] - self.x[i];
                d * (self.y[i] + self.y[i + 1]) / 2.0
                    - d * d * d * (self.m[i] + self.m[i + 1]) / 24.0
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_straight_line_exactly() {
        let x = [0.0, 0.5, 1.3, 2.0];
        let y: Vec<f64> = x.iter().map(|v| 2.0 * v + 1.0).collect();
        let s = Spline::new(&x, &y);
        for &t in &[0.0, 0.2, 0.9, 1.7, 2.0] {
            assert!((s.height(t) - (2.0 * t + 1.0)).abs() < 1e-12);
            assert!((s.slope(t) - 2.0).abs() < 1e-12);
        }
        assert!((s.integral() - (4.0 + 2.0)).abs() < 1e-12);
    }

    #[test]
    fn passes_through_knots_with_zero_end_curvature() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [0.0, 1.0, 0.5, 2.0, 0.0];
        let s = Spline::new(&x, &y);
        for (xi, yi) in x.iter().zip(&y) {
            assert!((s.height(*xi) - yi).abs() < 1e-12);
        }
        assert_eq!(s.m[0], 0.0);
        assert_eq!(s.m[4], 0.0);
        // Continuity of the slope at an interior knot.
        let left = s.slope(2.0 - 1e-9);
        let right = s.slope(2.0 + 1e-9);
        assert!((left - right).abs() < 1e-6);
    }

    #[test]
    fn degenerate_input_does_not_panic() {
        let s = Spline::new(&[0.0], &[1.0]);
        assert_eq!(s.height(0.0), 0.0);
        let s = Spline::new(&[0.0, 1.0, 1.0], &[0.0, 1.0]);
        assert!(s.height(0.5).is_finite());
        let s = Spline::new(&[0.0, 1.0, 0.5, 2.0], &[0.0, 1.0, 2.0, 3.0]);
        let _ = s.height(0.7);
        let _ = s.slope(1.9);
        let s = Spline::new(&[], &[]);
        assert_eq!(s.integral(), 0.0);
    }
}
