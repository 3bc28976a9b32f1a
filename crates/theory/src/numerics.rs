//! Small numerical helpers: adaptive Gauss-Kronrod quadrature, composite
//! Simpson weights and Brent's bracketing root finder.
//!
//! Written here so that the theory does not depend on the simulation crates
//! (`ode`, `chain`): it is the independent side of every comparison.

use crate::TheoryError;

/// Abscissae of the 15-point Kronrod rule on `[-1, 1]` (non-negative half,
/// descending; the last is the centre). Nodes 1, 3, 5, 7 (0-based) are the
/// 7-point Gauss-Legendre nodes. Values from QUADPACK `qk15`.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights matching [`XGK`].
const WGK: [f64; 8] = [
    0.022_935_322_010_529_224,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_18,
    0.140_653_259_715_525_92,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_83,
];
/// 7-point Gauss weights for `XGK[1], XGK[3], XGK[5], XGK[7]`.
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// A quadrature result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadrature {
    /// the integral
    pub value: f64,
    /// estimated absolute error (sum of `|K15 - G7|` over the subintervals,
    /// a deliberately pessimistic estimate)
    pub error: f64,
    /// number of integrand evaluations
    pub evaluations: usize,
}

/// One 15-point Gauss-Kronrod panel: `(K15, |K15 - G7|)`.
fn gk15<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> (f64, f64) {
    let centre = 0.5 * (a + b);
    let half = 0.5 * (b - a);
    let fc = f(centre);
    let mut kronrod = WGK[7] * fc;
    let mut gauss = WG[3] * fc;
    for j in 0..7 {
        let dx = half * XGK[j];
        let s = f(centre - dx) + f(centre + dx);
        kronrod += WGK[j] * s;
        if j % 2 == 1 {
            gauss += WG[j / 2] * s;
        }
    }
    (kronrod * half, ((kronrod - gauss) * half).abs())
}

/// Adaptive Gauss-Kronrod (7-15) quadrature of `f` over `[a, b]`.
///
/// Bisects the panel with the largest error estimate until the total
/// estimate is below `max(abs_tol, rel_tol |I|)`. The integrand is never
/// evaluated at `a` or `b`, so integrable endpoint singularities and `0/0`
/// limits at the ends are harmless. Fails with
/// [`TheoryError::NoConvergence`] after `max_panels` panels or on a
/// non-finite integrand.
pub fn integrate<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    rel_tol: f64,
    abs_tol: f64,
    max_panels: usize,
) -> Result<Quadrature, TheoryError> {
    if a == b {
        return Ok(Quadrature {
            value: 0.0,
            error: 0.0,
            evaluations: 0,
        });
    }
    let (v, e) = gk15(&mut f, a, b);
    // panels: (lo, hi, value, error)
    let mut panels = vec![(a, b, v, e)];
    let mut evaluations = 15;
    loop {
        let value: f64 = panels.iter().map(|p| p.2).sum();
        let error: f64 = panels.iter().map(|p| p.3).sum();
        if !value.is_finite() || !error.is_finite() {
            return Err(TheoryError::NoConvergence {
                what: "Gauss-Kronrod quadrature",
                why: format!("non-finite integrand on [{a:e}, {b:e}]"),
            });
        }
        if error <= abs_tol.max(rel_tol * value.abs()) {
            return Ok(Quadrature {
                value,
                error,
                evaluations,
            });
        }
        if panels.len() >= max_panels {
            return Err(TheoryError::NoConvergence {
                what: "Gauss-Kronrod quadrature",
                why: format!(
                    "{max_panels} panels on [{a:e}, {b:e}]: error estimate {error:e} \
                     for integral {value:e}"
                ),
            });
        }
        // bisect the worst panel
        let (worst, _) = panels
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |acc, (i, p)| {
                if p.3 > acc.1 {
                    (i, p.3)
                } else {
                    acc
                }
            });
        let (lo, hi, _, _) = panels.swap_remove(worst);
        let mid = 0.5 * (lo + hi);
        let (v1, e1) = gk15(&mut f, lo, mid);
        let (v2, e2) = gk15(&mut f, mid, hi);
        evaluations += 30;
        panels.push((lo, mid, v1, e1));
        panels.push((mid, hi, v2, e2));
    }
}

/// Composite Simpson weights for `n` equally spaced points on `[a, b]`
/// (`n` odd, `>= 3`; an even `n` is raised by one). Returns `(x, w)` with
/// `sum w_i f(x_i) ~ integral f`, exact for cubics.
pub fn simpson(a: f64, b: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let n = if n < 3 {
        3
    } else if n.is_multiple_of(2) {
        n + 1
    } else {
        n
    };
    let h = (b - a) / (n - 1) as f64;
    let x = (0..n).map(|i| a + h * i as f64).collect();
    let w = (0..n)
        .map(|i| {
            let c = if i == 0 || i == n - 1 {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            c * h / 3.0
        })
        .collect();
    (x, w)
}

/// Brent's bracketing root finder (Brent 1973, `zero`): a root of `f` in
/// `[a, b]` where `f(a)` and `f(b)` differ in sign (or one is zero).
///
/// Combines bisection, secant and inverse quadratic interpolation; the
/// bracket always contains the root. Stops when the bracket is narrower than
/// `2 (4 eps |x| + x_tol)`. Fails with [`TheoryError::NoConvergence`] when the
/// end values do not bracket a root or after 200 iterations.
pub fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    x_tol: f64,
) -> Result<f64, TheoryError> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a), f(b));
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if !(fa.is_finite() && fb.is_finite()) || fa.signum() == fb.signum() {
        return Err(TheoryError::NoConvergence {
            what: "Brent root finder",
            why: format!("f({a:e}) = {fa:e} and f({b:e}) = {fb:e} do not bracket a root"),
        });
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * x_tol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() < tol || fa.abs() <= fb.abs() {
            d = m;
            e = m;
        } else {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                // secant
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                // inverse quadratic interpolation
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(TheoryError::NoConvergence {
                what: "Brent root finder",
                why: format!("f({b:e}) is not finite"),
            });
        }
    }
    Err(TheoryError::NoConvergence {
        what: "Brent root finder",
        why: "200 iterations".into(),
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn kronrod_weights_integrate_polynomials_exactly() {
        // K15 is exact to degree 22, G7 to degree 13
        let (k, err) = gk15(&mut |x: f64| x.powi(12), -1.0, 1.0);
        assert_relative_eq!(k, 2.0 / 13.0, max_relative = 1e-14);
        assert!(err < 1e-14, "{err}");
        let (k, _) = gk15(&mut |x: f64| x.powi(22) + x.powi(7), -1.0, 1.0);
        assert_relative_eq!(k, 2.0 / 23.0, max_relative = 1e-13);
        let (k, _) = gk15(&mut |_| 1.0, 2.0, 5.0);
        assert_relative_eq!(k, 3.0, max_relative = 1e-15);
    }

    #[test]
    fn adaptive_quadrature_handles_peaks_and_endpoint_singularities() {
        let q = integrate(|x: f64| (-x * x).exp(), -10.0, 10.0, 1e-13, 0.0, 500).unwrap();
        assert_relative_eq!(q.value, std::f64::consts::PI.sqrt(), max_relative = 1e-13);
        // 1/sqrt(x) on (0, 1]: integral 2
        let q = integrate(|x: f64| 1.0 / x.sqrt(), 0.0, 1.0, 1e-10, 0.0, 2000).unwrap();
        assert_relative_eq!(q.value, 2.0, max_relative = 1e-9);
        // reversed limits change the sign
        let q = integrate(|x: f64| x, 1.0, 0.0, 1e-12, 0.0, 10).unwrap();
        assert_relative_eq!(q.value, -0.5, max_relative = 1e-14);
        assert!(integrate(|x: f64| 1.0 / x, 0.0, 1.0, 1e-12, 0.0, 50).is_err());
    }

    #[test]
    fn simpson_is_exact_for_cubics() {
        let (x, w) = simpson(0.0, 2.0, 10);
        assert_eq!(x.len(), 11);
        let s: f64 = x.iter().zip(&w).map(|(x, w)| w * x * x * x).sum();
        assert_relative_eq!(s, 4.0, max_relative = 1e-14);
    }

    #[test]
    fn brent_finds_roots() {
        let r = brent(|x: f64| x * x - 2.0, 0.0, 2.0, 0.0).unwrap();
        assert_relative_eq!(r, 2f64.sqrt(), max_relative = 1e-15);
        let r = brent(|x: f64| x.cos() - x, 0.0, 1.0, 0.0).unwrap();
        assert_relative_eq!(r, 0.739_085_133_215_160_6, max_relative = 1e-15);
        // flat, high-order root
        let r = brent(|x: f64| (x - 1.0).powi(3), 0.0, 3.0, 1e-12).unwrap();
        assert!((r - 1.0).abs() < 1e-4);
        assert!(brent(|x: f64| x * x + 1.0, -1.0, 1.0, 0.0).is_err());
    }
}
