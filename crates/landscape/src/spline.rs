//! Piecewise cubic interpolation on a strictly increasing grid.
//!
//! [`PiecewiseCubic`] stores, on each interval `[x_i, x_{i+1}]`, the
//! coefficients of `p(x) = c0 + c1 t + c2 t^2 + c3 t^3` with `t = x - x_i`.
//! Two constructors:
//! * [`PiecewiseCubic::not_a_knot`] — the C2 cubic spline with not-a-knot end
//!   conditions (identical to scipy's default `CubicSpline`): slopes `s_i`
//!   solve the tridiagonal system
//!   `dx_i s_{i-1} + 2 (dx_{i-1} + dx_i) s_i + dx_{i-1} s_{i+1}
//!    = 3 (dx_i m_{i-1} + dx_{i-1} m_i)`, `m_i = (y_{i+1} - y_i)/dx_i`,
//!   with the two end rows making the third derivative continuous at
//!   `x_1` and `x_{n-2}`.
//! * [`PiecewiseCubic::integral_of_linear`] — the exact integral of the
//!   piecewise-linear interpolant of nodal derivatives (a C1 quadratic
//!   spline), used for the published model's linear force interpolation.
//!
//! Interval look-up is O(1) on uniform grids and a binary search otherwise.

/// A piecewise cubic polynomial on a strictly increasing grid.
#[derive(Debug, Clone)]
pub struct PiecewiseCubic {
    x: Vec<f64>,
    /// `[c0, c1, c2, c3]` per interval (n - 1 entries).
    coef: Vec<[f64; 4]>,
    /// `Some(1/dx)` when the grid is uniform to 1e-12 relative.
    inv_uniform_dx: Option<f64>,
}

/// Solve a tridiagonal system with partial pivoting (LAPACK `dgtsv`).
/// `dl`: sub-diagonal (n-1), `d`: diagonal (n), `du`: super-diagonal (n-1).
/// Returns `None` if the matrix is singular.
fn solve_tridiagonal(
    mut dl: Vec<f64>,
    mut d: Vec<f64>,
    mut du: Vec<f64>,
    mut b: Vec<f64>,
) -> Option<Vec<f64>> {
    let n = d.len();
    if n == 0 {
        return Some(b);
    }
    // second super-diagonal created by pivoting
    let mut du2 = vec![0.0; n.saturating_sub(2)];
    for i in 0..n - 1 {
        if d[i].abs() >= dl[i].abs() {
            if d[i] == 0.0 {
                return None;
            }
            let f = dl[i] / d[i];
            d[i + 1] -= f * du[i];
            b[i + 1] -= f * b[i];
            dl[i] = 0.0;
        } else {
            // swap rows i and i+1
            let f = d[i] / dl[i];
            d[i] = dl[i];
            let tmp = d[i + 1];
            d[i + 1] = du[i] - f * tmp;
            du[i] = tmp;
            if i + 1 < n - 1 {
                du2[i] = du[i + 1];
                du[i + 1] = -f * du2[i];
            }
            let tb = b[i];
            b[i] = b[i + 1];
            b[i + 1] = tb - f * b[i + 1];
        }
    }
    if d[n - 1] == 0.0 {
        return None;
    }
    // back substitution
    b[n - 1] /= d[n - 1];
    if n > 1 {
        b[n - 2] = (b[n - 2] - du[n - 2] * b[n - 1]) / d[n - 2];
    }
    for i in (0..n.saturating_sub(2)).rev() {
        b[i] = (b[i] - du[i] * b[i + 1] - du2[i] * b[i + 2]) / d[i];
    }
    Some(b)
}

impl PiecewiseCubic {
    fn from_parts(x: Vec<f64>, coef: Vec<[f64; 4]>) -> Self {
        let n = x.len();
        let dx0 = (x[n - 1] - x[0]) / (n - 1) as f64;
        let uniform = x
            .iter()
            .enumerate()
            .all(|(i, xi)| (xi - (x[0] + i as f64 * dx0)).abs() <= 1e-12 * (x[n - 1] - x[0]));
        PiecewiseCubic {
            inv_uniform_dx: if uniform { Some(1.0 / dx0) } else { None },
            x,
            coef,
        }
    }

    /// Cubic Hermite pieces from nodal values and slopes.
    fn hermite(x: Vec<f64>, y: &[f64], s: &[f64]) -> Self {
        let coef = (0..x.len() - 1)
            .map(|i| {
                let dx = x[i + 1] - x[i];
                let m = (y[i + 1] - y[i]) / dx;
                [
                    y[i],
                    s[i],
                    (3.0 * m - 2.0 * s[i] - s[i + 1]) / dx,
                    (s[i] + s[i + 1] - 2.0 * m) / (dx * dx),
                ]
            })
            .collect();
        Self::from_parts(x, coef)
    }

    /// The not-a-knot cubic spline through `(x_i, y_i)`; needs at least 4
    /// strictly increasing points (checked by the caller). Returns `None`
    /// if the linear system is singular.
    pub fn not_a_knot(x: &[f64], y: &[f64]) -> Option<Self> {
        let n = x.len();
        if n < 4 || y.len() != n {
            return None;
        }
        let dx: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let m: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / dx[i]).collect();
        let mut d = vec![0.0; n];
        let mut dl = vec![0.0; n - 1];
        let mut du = vec![0.0; n - 1];
        let mut b = vec![0.0; n];
        for i in 1..n - 1 {
            dl[i - 1] = dx[i];
            d[i] = 2.0 * (dx[i - 1] + dx[i]);
            du[i] = dx[i - 1];
            b[i] = 3.0 * (dx[i] * m[i - 1] + dx[i - 1] * m[i]);
        }
        let w = x[2] - x[0];
        d[0] = dx[1];
        du[0] = w;
        b[0] = ((dx[0] + 2.0 * w) * dx[1] * m[0] + dx[0] * dx[0] * m[1]) / w;
        let w = x[n - 1] - x[n - 3];
        d[n - 1] = dx[n - 3];
        dl[n - 2] = w;
        b[n - 1] =
            (dx[n - 2] * dx[n - 2] * m[n - 3] + (2.0 * w + dx[n - 2]) * dx[n - 3] * m[n - 2]) / w;
        let s = solve_tridiagonal(dl, d, du, b)?;
        Some(Self::hermite(x.to_vec(), y, &s))
    }

    /// Exact integral of the piecewise-linear interpolant of `g_i` at `x_i`,
    /// with value `y0` at `x_0`: a C1 piecewise quadratic.
    pub fn integral_of_linear(x: &[f64], g: &[f64], y0: f64) -> Self {
        let mut coef = Vec::with_capacity(x.len() - 1);
        let mut y = y0;
        for i in 0..x.len() - 1 {
            let dx = x[i + 1] - x[i];
            let c2 = (g[i + 1] - g[i]) / (2.0 * dx);
            coef.push([y, g[i], c2, 0.0]);
            y += g[i] * dx + c2 * dx * dx;
        }
        Self::from_parts(x.to_vec(), coef)
    }

    /// Piecewise-linear interpolant of `(x_i, y_i)`.
    pub fn linear(x: &[f64], y: &[f64]) -> Self {
        let coef = (0..x.len() - 1)
            .map(|i| [y[i], (y[i + 1] - y[i]) / (x[i + 1] - x[i]), 0.0, 0.0])
            .collect();
        Self::from_parts(x.to_vec(), coef)
    }

    /// Grid nodes.
    pub fn nodes(&self) -> &[f64] {
        &self.x
    }

    /// Coefficients `[c0, c1, c2, c3]` of interval `i`.
    pub fn coefficients(&self, i: usize) -> [f64; 4] {
        self.coef[i]
    }

    /// Index of the interval holding `x` (clamped to the first/last one).
    #[inline]
    pub fn interval(&self, x: f64) -> usize {
        let last = self.coef.len() - 1;
        if let Some(inv) = self.inv_uniform_dx {
            let k = ((x - self.x[0]) * inv).floor();
            if k <= 0.0 {
                0
            } else if k >= last as f64 {
                last
            } else {
                // rounding can put x just outside [x_k, x_{k+1}); the
                // polynomial is still evaluated to high accuracy there
                k as usize
            }
        } else {
            // partition_point: first node > x
            let p = self.x.partition_point(|&xi| xi <= x);
            p.saturating_sub(1).min(last)
        }
    }

    /// Value, first and second derivative at `x` (extrapolating the end
    /// polynomials outside the grid; callers handle the outside).
    #[inline]
    pub fn eval3(&self, x: f64) -> (f64, f64, f64) {
        let i = self.interval(x);
        let [c0, c1, c2, c3] = self.coef[i];
        let t = x - self.x[i];
        (
            c0 + t * (c1 + t * (c2 + t * c3)),
            c1 + t * (2.0 * c2 + t * 3.0 * c3),
            2.0 * c2 + 6.0 * c3 * t,
        )
    }

    /// Value and first derivative at `x`.
    #[inline]
    pub fn eval2(&self, x: f64) -> (f64, f64) {
        let i = self.interval(x);
        let [c0, c1, c2, c3] = self.coef[i];
        let t = x - self.x[i];
        (
            c0 + t * (c1 + t * (c2 + t * c3)),
            c1 + t * (2.0 * c2 + t * 3.0 * c3),
        )
    }

    /// First and second derivative at `x`.
    #[inline]
    pub fn deriv12(&self, x: f64) -> (f64, f64) {
        let i = self.interval(x);
        let [_, c1, c2, c3] = self.coef[i];
        let t = x - self.x[i];
        (c1 + t * (2.0 * c2 + t * 3.0 * c3), 2.0 * c2 + 6.0 * c3 * t)
    }

    /// Real roots of the derivative `p'(x) = 0` in every interval, with the
    /// sign of `p''` there: `(x, p''(x))`, sorted by `x`.
    pub fn critical_points(&self) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for (i, &[_, c1, c2, c3]) in self.coef.iter().enumerate() {
            let len = self.x[i + 1] - self.x[i];
            // p'(t) = c1 + 2 c2 t + 3 c3 t^2 on [0, len)
            let (a, b, c) = (3.0 * c3, 2.0 * c2, c1);
            let mut roots = [f64::NAN; 2];
            if a.abs() * len <= 1e-12 * (b.abs() + c.abs() / len.max(f64::MIN_POSITIVE)) {
                if b != 0.0 {
                    roots[0] = -c / b;
                }
            } else {
                let disc = b * b - 4.0 * a * c;
                if disc >= 0.0 {
                    let q = -0.5 * (b + b.signum() * disc.sqrt());
                    roots[0] = q / a;
                    if q != 0.0 {
                        roots[1] = c / q;
                    }
                }
            }
            let mut found: Vec<f64> = roots
                .iter()
                .copied()
                .filter(|t| t.is_finite() && *t >= 0.0 && *t < len)
                .collect();
            found.sort_by(f64::total_cmp);
            for t in found {
                out.push((self.x[i] + t, b + 2.0 * a * t));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use approx::assert_relative_eq;

    fn grid(n: usize, a: f64, b: f64, warp: f64) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let s = i as f64 / (n - 1) as f64;
                a + (b - a) * (s + warp * s * (1.0 - s))
            })
            .collect()
    }

    #[test]
    fn reproduces_cubics_exactly() {
        // not-a-knot reproduces any cubic (on uniform and graded grids)
        for warp in [0.0, 0.4] {
            let x = grid(9, -1.0, 2.0, warp);
            let f = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x + 0.3 * x * x * x;
            let y: Vec<f64> = x.iter().map(|&x| f(x)).collect();
            let s = PiecewiseCubic::not_a_knot(&x, &y).unwrap();
            for k in 0..100 {
                let xi = -1.0 + 3.0 * k as f64 / 99.0;
                let (v, d1, d2) = s.eval3(xi);
                assert_relative_eq!(v, f(xi), epsilon = 1e-12);
                assert_relative_eq!(d1, -2.0 + xi + 0.9 * xi * xi, epsilon = 1e-11);
                assert_relative_eq!(d2, 1.0 + 1.8 * xi, epsilon = 1e-10);
            }
        }
    }

    #[test]
    fn spline_is_c2_at_knots() {
        let x = grid(12, 0.0, 3.0, 0.3);
        let y: Vec<f64> = x.iter().map(|x| (2.0 * x).sin()).collect();
        let s = PiecewiseCubic::not_a_knot(&x, &y).unwrap();
        for i in 1..x.len() - 1 {
            let [c0, c1, c2, c3] = s.coefficients(i - 1);
            let h = x[i] - x[i - 1];
            let left = (
                c0 + h * (c1 + h * (c2 + h * c3)),
                c1 + 2.0 * c2 * h + 3.0 * c3 * h * h,
                2.0 * c2 + 6.0 * c3 * h,
            );
            let [d0, d1, d2, _] = s.coefficients(i);
            assert_relative_eq!(left.0, d0, epsilon = 1e-12);
            assert_relative_eq!(left.1, d1, epsilon = 1e-11);
            assert_relative_eq!(left.2, 2.0 * d2, epsilon = 1e-9);
        }
    }

    #[test]
    fn converges_at_fourth_order() {
        let f = |x: f64| (3.0 * x).sin() + x * x;
        let mut errs = Vec::new();
        for n in [21, 41, 81] {
            let x = grid(n, 0.0, 2.0, 0.0);
            let y: Vec<f64> = x.iter().map(|&x| f(x)).collect();
            let s = PiecewiseCubic::not_a_knot(&x, &y).unwrap();
            let e = (0..1000)
                .map(|k| {
                    let xi = 2.0 * k as f64 / 999.0;
                    (s.eval2(xi).0 - f(xi)).abs()
                })
                .fold(0.0, f64::max);
            errs.push(e);
        }
        let rate1 = (errs[0] / errs[1]).log2();
        let rate2 = (errs[1] / errs[2]).log2();
        assert!(rate1 > 3.7 && rate2 > 3.7, "rates {rate1} {rate2}");
    }

    #[test]
    fn integral_of_linear_is_consistent() {
        let x = grid(7, 0.0, 1.0, 0.2);
        let g: Vec<f64> = x.iter().map(|x| x * x).collect();
        let p = PiecewiseCubic::integral_of_linear(&x, &g, 2.0);
        for i in 0..x.len() {
            assert_relative_eq!(p.deriv12(x[i]).0, g[i], epsilon = 1e-13);
        }
        // value continuity at knots
        for i in 1..x.len() - 1 {
            let [c0, c1, c2, _] = p.coefficients(i - 1);
            let h = x[i] - x[i - 1];
            assert_relative_eq!(
                c0 + c1 * h + c2 * h * h,
                p.coefficients(i)[0],
                epsilon = 1e-14
            );
        }
        // trapezoid rule is exact for the integral of a linear interpolant
        let trap: f64 = (0..x.len() - 1)
            .map(|i| 0.5 * (g[i] + g[i + 1]) * (x[i + 1] - x[i]))
            .sum();
        assert_relative_eq!(p.eval2(1.0).0, 2.0 + trap, epsilon = 1e-14);
    }

    #[test]
    fn interval_lookup_agrees_on_uniform_and_general_grids() {
        let x = grid(50, -0.3, 1.7, 0.0);
        let y: Vec<f64> = x.iter().map(|x| x.exp()).collect();
        let s = PiecewiseCubic::not_a_knot(&x, &y).unwrap();
        assert!(s.inv_uniform_dx.is_some());
        let mut g = s.clone();
        g.inv_uniform_dx = None;
        for k in 0..997 {
            let xi = -0.5 + 2.4 * k as f64 / 996.0;
            assert_relative_eq!(s.eval2(xi).0, g.eval2(xi).0, max_relative = 1e-13);
        }
    }

    #[test]
    fn critical_points_of_a_quartic() {
        // U = u^2 (u - 2)^2 has minima at 0 and 2, maximum at 1
        let x = grid(41, -0.5, 2.5, 0.0);
        let y: Vec<f64> = x.iter().map(|u| u * u * (u - 2.0) * (u - 2.0)).collect();
        let s = PiecewiseCubic::not_a_knot(&x, &y).unwrap();
        let cp = s.critical_points();
        assert_eq!(cp.len(), 3, "{cp:?}");
        assert_relative_eq!(cp[0].0, 0.0, epsilon = 1e-3);
        assert!(cp[0].1 > 0.0);
        assert_relative_eq!(cp[1].0, 1.0, epsilon = 1e-3);
        assert!(cp[1].1 < 0.0);
        assert_relative_eq!(cp[2].0, 2.0, epsilon = 1e-3);
    }
}
