//! Cubic interpolation of sampled path coordinates (not-a-knot end
//! conditions, the same as `scipy.interpolate.CubicSpline`, which toppra's
//! `SplineInterpolator` uses).

/// A C² cubic spline through `(knots[i], values[i])`.
#[derive(Clone, Debug)]
pub(crate) struct Spline {
    knots: Vec<f64>,
    values: Vec<f64>,
    /// Second derivatives at the knots.
    second: Vec<f64>,
}

impl Spline {
    /// Interpolates; `knots` strictly increasing, at least two, same length as `values`.
    pub(crate) fn new(knots: &[f64], values: &[f64]) -> Spline {
        let n = knots.len();
        debug_assert!(n >= 2 && values.len() == n);
        let second = match n {
            2 => vec![0.0; 2],
            3 => {
                // The not-a-knot spline through three points is the parabola.
                let (h0, h1) = (knots[1] - knots[0], knots[2] - knots[1]);
                let d0 = (values[1] - values[0]) / h0;
                let d1 = (values[2] - values[1]) / h1;
                let c = 2.0 * (d1 - d0) / (h0 + h1);
                vec![c; 3]
            }
            _ => not_a_knot(knots, values),
        };
        Spline {
            knots: knots.to_vec(),
            values: values.to_vec(),
            second,
        }
    }

    /// Index of the interval holding `s` (clamped to the first/last one).
    fn interval(&self, s: f64) -> usize {
        let n = self.knots.len();
        let i = self.knots.partition_point(|&k| k <= s);
        i.saturating_sub(1).min(n - 2)
    }

    /// Value, first and second derivative at `s` (extrapolated cubically outside).
    pub(crate) fn eval(&self, s: f64) -> (f64, f64, f64) {
        let i = self.interval(s);
        let h = self.knots[i + 1] - self.knots[i];
        let (m0, m1) = (self.second[i], self.second[i + 1]);
        let (y0, y1) = (self.values[i], self.values[i + 1]);
        let a = (self.knots[i + 1] - s) / h;
        let b = (s - self.knots[i]) / h;
        let y = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let d1 =
            (y1 - y0) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0 + (3.0 * b * b - 1.0) / 6.0 * h * m1;
        let d2 = a * m0 + b * m1;
        (y, d1, d2)
    }
}

/// Second derivatives of the not-a-knot spline (n ≥ 4): the tridiagonal
/// system of the interior knots, with the first and last unknowns eliminated
/// through the not-a-knot conditions.
fn not_a_knot(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = (0..n - 1).map(|i| x[i + 1] - x[i]).collect();
    let d: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    // Unknowns M1..M(n-2): m = n - 2 rows.
    let m = n - 2;
    let mut sub = vec![0.0; m];
    let mut diag = vec![0.0; m];
    let mut sup = vec![0.0; m];
    let mut rhs = vec![0.0; m];
    for r in 0..m {
        let i = r + 1;
        sub[r] = h[i - 1];
        diag[r] = 2.0 * (h[i - 1] + h[i]);
        sup[r] = h[i];
        rhs[r] = 6.0 * (d[i] - d[i - 1]);
    }
    // M0 = ((h0 + h1) M1 - h0 M2) / h1, substituted into row 0.
    let (h0, h1) = (h[0], h[1]);
    diag[0] += sub[0] * (h0 + h1) / h1;
    sup[0] -= sub[0] * h0 / h1;
    sub[0] = 0.0;
    // M(n-1) = ((hl + hp) M(n-2) - hl M(n-3)) / hp with hl = h[n-2], hp = h[n-3].
    let (hl, hp) = (h[n - 2], h[n - 3]);
    let last = m - 1;
    let c = sup[last];
    diag[last] += c * (hl + hp) / hp;
    // n >= 4, so m >= 2 and the last row is not the first.
    sub[last] -= c * hl / hp;
    sup[last] = 0.0;
    // Thomas algorithm.
    for r in 1..m {
        let w = sub[r] / diag[r - 1];
        diag[r] -= w * sup[r - 1];
        rhs[r] -= w * rhs[r - 1];
    }
    let mut inner = vec![0.0; m];
    inner[m - 1] = rhs[m - 1] / diag[m - 1];
    for r in (0..m - 1).rev() {
        inner[r] = (rhs[r] - sup[r] * inner[r + 1]) / diag[r];
    }
    let mut out = vec![0.0; n];
    out[1..n - 1].copy_from_slice(&inner);
    out[0] = ((h0 + h1) * out[1] - h0 * out[2]) / h1;
    out[n - 1] = ((hl + hp) * out[n - 2] - hl * out[n - 3]) / hp;
    out
}

#[cfg(test)]
mod tests {
    use super::Spline;

    #[test]
    fn reproduces_cubics_exactly() {
        let f = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x + 3.0 * x * x * x;
        let knots = [0.0, 0.1, 0.35, 0.5, 0.8, 1.0];
        let values: Vec<f64> = knots.iter().map(|&x| f(x)).collect();
        let s = Spline::new(&knots, &values);
        for k in 0..=50 {
            let x = k as f64 / 50.0;
            let (y, d1, d2) = s.eval(x);
            assert!((y - f(x)).abs() < 1e-12, "{x}: {y}");
            assert!((d1 - (-2.0 + x + 9.0 * x * x)).abs() < 1e-10);
            assert!((d2 - (1.0 + 18.0 * x)).abs() < 1e-9);
        }
    }

    #[test]
    fn small_cases() {
        let s = Spline::new(&[0.0, 1.0], &[1.0, 3.0]);
        assert_eq!(s.eval(0.5), (2.0, 2.0, 0.0));
        let s = Spline::new(&[0.0, 0.5, 1.0], &[0.0, 0.25, 1.0]);
        let (y, d1, d2) = s.eval(0.25);
        assert!((y - 0.0625).abs() < 1e-12 && (d1 - 0.5).abs() < 1e-12 && (d2 - 2.0).abs() < 1e-12);
        let s = Spline::new(&[0.0, 0.3, 0.6, 1.0], &[0.0, 0.027, 0.216, 1.0]);
        let (y, _, _) = s.eval(0.8);
        assert!((y - 0.512).abs() < 1e-12);
    }
}
