//! The kink at rest in the discrete array: the lattice's least kink energy.
//!
//! The continuum ([`crate::kink`], [`crate::nonlinear`]) replaces the
//! neighbour differences `u_j - u_{j+1}` by a gradient. The array itself is
//! a lattice, and its kink at rest carries slightly less energy than the
//! continuum's: on the stand-in landscapes 0.08-0.11 % less than the
//! exact-gas continuum's `E_min` for kinks `w0 = 5.3-6.4` shells wide.
//! To first order in `1/w0^2` the deficit is `E_min / (30 w0^2)`: on a
//! tanh profile the lattice sum of `k (u_j - u_{j+1})^2 / 2` falls short of
//! the integral `int k u_x^2 / 2` by `(k/24) int u_xx^2 = 2 k H^2 /
//! (45 w^3)`, against `E_min = 4 k H^2 / (3 w)` (the relaxation of the
//! profile is second order). Measured here: `30 w0^2` times the deficit is
//! 0.95 (tested). Near `E_min` that difference decides the speed
//! (docs/model.md), which is why it is computed.
//!
//! # Model
//! `n` free shells between a switched one (`u_b`, on the left) and an
//! unswitched one (`u_a`, on the right), energy
//!
//! ```text
//! E(u) = sum_j [U(u_j) - U_ref,j] + sum_{j=-1}^{n-1} kappa E_gas(V0 + dV(u_{j+1}) - dV(u_j))
//! ```
//!
//! with `U_ref,j = U(u_b)` left of the middle and `U(u_a)` right of it,
//! `E_gas(V) = p_atm [V0 ln(V0/V) + V - V0]`, and `kappa = A / dV'(u_a)`
//! ([`Coupling::Paper`]: the potential of `F = A dp` for a linear `dV`, as
//! the array reports its interaction energy) or `1` ([`Coupling::Work`]).
//! Its minimum from a tanh start, by damped Newton on the tridiagonal
//! Hessian, is the lattice kink at rest; its energy the lattice `E_min`.
//! (The kink's position is almost free, the Peierls-Nabarro barrier being
//! exponentially small in `w0`; the damping keeps it where it starts.)

use crate::error::positive;
use crate::fit::{AirSpring, Coupling};
use crate::TheoryError;
use landscape::Landscape;

/// The lattice kink at rest ([`lattice_rest_kink`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeKink {
    /// its energy above the uniform states (J): the lattice `E_min`
    pub energy: f64,
    /// the free shells' pole displacements (m)
    pub profile: Vec<f64>,
    /// Newton iterations
    pub iterations: usize,
    /// largest residual force at the end (N)
    pub residual: f64,
}

/// The lattice kink at rest of `landscape` in tubes `air` (module docs),
/// on `n` free shells (`n >= 20`; `None`: `16 w0 + 40`, with `w0` the
/// linear width at the stable state).
pub fn lattice_rest_kink(
    landscape: &Landscape,
    air: &AirSpring,
    n: Option<usize>,
) -> Result<LatticeKink, TheoryError> {
    air.validate()?;
    let (u_a, u_b) = landscape.stable_states();
    if !(u_a.is_finite() && u_b.is_finite() && u_b > u_a) {
        return Err(TheoryError::NotBistable {
            label: landscape.label.clone(),
            why: format!("stable states {u_a:e}, {u_b:e} m"),
        });
    }
    crate::nonlinear::check_conservative(landscape, air)?;
    let h = 0.5 * (u_b - u_a);
    let k_lin = air.linear_stiffness(landscape, u_a);
    let curvature = positive("U''(u_a)", landscape.stiffness(u_a))?;
    let w0 = 2.0 * (k_lin / curvature).sqrt();
    let n = n.unwrap_or((16.0 * w0).ceil() as usize + 40).max(20);
    let kappa = match air.coupling {
        Coupling::Paper => air.area / positive("dV'(u_a)", landscape.swept_volume_slope(u_a))?,
        Coupling::Work => 1.0,
    };
    let lattice = Lattice {
        landscape,
        air,
        kappa,
        u_a,
        u_b,
        n,
    };
    // bond-centred tanh start
    let mid = 0.5 * (n as f64 - 1.0);
    let mut u: Vec<f64> = (0..n)
        .map(|j| u_a + h * (1.0 - ((j as f64 - mid) / w0).tanh()))
        .collect();
    let mut e = lattice.energy(&u)?;
    let mut lambda = 0.0;
    let scale = curvature * h; // a force
    let mut residual = f64::INFINITY;
    for it in 0..200 {
        let (g, diag, off) = lattice.derivatives(&u)?;
        residual = g.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if residual < 1e-11 * scale {
            return Ok(LatticeKink {
                energy: e,
                profile: u,
                iterations: it,
                residual,
            });
        }
        // damped Newton: (K + lambda I) d = -g, lambda raised until the
        // factorisation is positive and the energy falls
        let mut accepted = false;
        for _ in 0..40 {
            if let Some(d) = solve_tridiagonal(&diag, &off, lambda, &g) {
                let trial: Vec<f64> = u.iter().zip(&d).map(|(a, b)| a - b).collect();
                if let Ok(et) = lattice.energy(&trial) {
                    // within round-off of the energy (a sum of ~n terms)
                    if et <= e + 1e-13 * e.abs() {
                        u = trial;
                        e = et;
                        accepted = true;
                        lambda *= 0.1;
                        if lambda < 1e-12 * curvature {
                            lambda = 0.0;
                        }
                        break;
                    }
                }
            }
            lambda = if lambda == 0.0 {
                1e-6 * curvature
            } else {
                10.0 * lambda
            };
        }
        if !accepted {
            return Err(TheoryError::NoConvergence {
                what: "lattice kink at rest",
                why: format!("no descent step at iteration {it} (residual {residual:e} N)"),
            });
        }
    }
    Err(TheoryError::NoConvergence {
        what: "lattice kink at rest",
        why: format!("200 Newton iterations (residual {residual:e} N)"),
    })
}

struct Lattice<'a> {
    landscape: &'a Landscape,
    air: &'a AirSpring,
    kappa: f64,
    u_a: f64,
    u_b: f64,
    n: usize,
}

impl Lattice<'_> {
    /// Position of shell `j` (`-1` and `n` are the fixed ends).
    fn at(&self, u: &[f64], j: isize) -> f64 {
        if j < 0 {
            self.u_b
        } else if j as usize >= self.n {
            self.u_a
        } else {
            u[j as usize]
        }
    }

    fn volume(&self, left: f64, right: f64) -> Result<f64, TheoryError> {
        let l = self.landscape;
        let v = self.air.v0 + l.swept_volume(right) - l.swept_volume(left);
        if v.is_nan() || v <= 0.0 {
            return Err(TheoryError::TubeCollapsed {
                delta: left - right,
                volume: v,
            });
        }
        Ok(v)
    }

    fn energy(&self, u: &[f64]) -> Result<f64, TheoryError> {
        let l = self.landscape;
        let (p, v0) = (self.air.p_atm, self.air.v0);
        let (ea, eb) = (l.energy(self.u_a), l.energy(self.u_b));
        let mut e = 0.0;
        for (j, &x) in u.iter().enumerate() {
            e += l.energy(x) - if 2 * j + 1 < self.n { eb } else { ea };
        }
        for j in -1..self.n as isize {
            let v = self.volume(self.at(u, j), self.at(u, j + 1))?;
            e += self.kappa * gas::energy(p, v0, v);
        }
        Ok(e)
    }

    /// Gradient, Hessian diagonal and super-diagonal.
    #[allow(clippy::type_complexity)]
    fn derivatives(&self, u: &[f64]) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>), TheoryError> {
        let l = self.landscape;
        let (p, v0) = (self.air.p_atm, self.air.v0);
        let n = self.n;
        let mut g: Vec<f64> = u.iter().map(|&x| l.force(x)).collect();
        let mut diag: Vec<f64> = u.iter().map(|&x| l.stiffness(x)).collect();
        let mut off = vec![0.0; n.saturating_sub(1)];
        let slope2 = |x: f64| {
            let d = 1e-6 * (self.u_b - self.u_a);
            (l.swept_volume_slope(x + d) - l.swept_volume_slope(x - d)) / (2.0 * d)
        };
        for j in -1..n as isize {
            let (x, y) = (self.at(u, j), self.at(u, j + 1));
            let v = self.volume(x, y)?;
            let dp = gas::gauge_pressure(p, v0, v);
            let stiff = gas::stiffness(p, v0, v);
            let (sx, sy) = (l.swept_volume_slope(x), l.swept_volume_slope(y));
            let k = self.kappa;
            if j >= 0 {
                let i = j as usize;
                g[i] += k * dp * sx;
                diag[i] += k * (stiff * sx * sx + dp * slope2(x));
            }
            if ((j + 1) as usize) < n {
                let i = (j + 1) as usize;
                g[i] -= k * dp * sy;
                diag[i] += k * (stiff * sy * sy - dp * slope2(y));
            }
            if j >= 0 && ((j + 1) as usize) < n {
                off[j as usize] = -k * stiff * sx * sy;
            }
        }
        Ok((g, diag, off))
    }
}

/// Solve `(T + lambda I) d = g` for the symmetric tridiagonal `T` (LDL^T
/// without pivoting); `None` unless every pivot is positive.
fn solve_tridiagonal(diag: &[f64], off: &[f64], lambda: f64, g: &[f64]) -> Option<Vec<f64>> {
    let n = diag.len();
    let mut d = vec![0.0; n];
    let mut l = vec![0.0; n];
    let mut y = vec![0.0; n];
    for i in 0..n {
        let mut di = diag[i] + lambda;
        let mut yi = g[i];
        if i > 0 {
            di -= l[i - 1] * l[i - 1] * d[i - 1];
            yi -= l[i - 1] * y[i - 1];
        }
        if !(di.is_finite() && di > 0.0) {
            return None;
        }
        d[i] = di;
        y[i] = yi;
        if i + 1 < n {
            l[i] = off[i] / di;
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        x[i] = y[i] / d[i] - if i + 1 < n { l[i] * x[i + 1] } else { 0.0 };
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::nonlinear::NonlinearKink;
    use landscape::{Law, Quartic};

    fn quartic(ks: f64, h: f64) -> Landscape {
        Landscape::new(Law::Quartic(Quartic::new(ks, h, 1.1e-3).unwrap()), "q")
            .unwrap()
            .with_mass(0.03)
            .unwrap()
    }

    #[test]
    fn tridiagonal_solve_matches_the_dense_product() {
        let diag = [4.0, 5.0, 6.0, 7.0];
        let off = [1.0, -2.0, 0.5];
        let g = [1.0, 2.0, 3.0, 4.0];
        let x = solve_tridiagonal(&diag, &off, 0.5, &g).unwrap();
        for i in 0..4 {
            let mut r = (diag[i] + 0.5) * x[i];
            if i > 0 {
                r += off[i - 1] * x[i - 1];
            }
            if i < 3 {
                r += off[i] * x[i + 1];
            }
            assert!((r - g[i]).abs() < 1e-12, "{i}");
        }
        assert!(solve_tridiagonal(&[1.0, -3.0], &[0.0], 0.0, &[1.0, 1.0]).is_none());
    }

    /// The lattice kink is an equilibrium (residual at round-off), carries
    /// less energy than the exact-gas continuum by about `1/(30 w0^2)`,
    /// and that deficit falls as the kink widens (longer tubes' softer
    /// springs make narrower kinks: `w0 ~ sqrt(k)`).
    #[test]
    fn lattice_kink_sits_just_below_the_continuum() {
        let l = quartic(250.0, 0.015);
        let mut last: Option<(f64, f64)> = None;
        for length in [0.032, 0.028, 0.022] {
            let air = AirSpring::tube(0.0254, length, 101_325.0, Coupling::Paper).unwrap();
            let k = lattice_rest_kink(&l, &air, None).unwrap();
            let cont = NonlinearKink::new(&l, &air, 0.03).unwrap().e_min().unwrap();
            let deficit = 1.0 - k.energy / cont;
            let w0 = (2.0 * air.linear_stiffness(&l, 0.0) / 250.0).sqrt();
            println!(
                "L_t {length}: w0 {w0:.2}, deficit {deficit:e}, x w0^2 = {}",
                deficit * w0 * w0
            );
            assert!(k.residual < 1e-9, "{}", k.residual);
            // first order in 1/w0^2: the lattice sum of k (du)^2/2 over a
            // tanh profile is short of the integral by k/24 int u''^2 dx,
            // i.e. E_min/(30 w0^2)
            assert!(deficit > 0.0 && (deficit * w0 * w0 * 30.0 - 1.0).abs() < 0.1);
            if let Some((w_prev, d_prev)) = last {
                assert!(w0 > w_prev && deficit < d_prev);
            }
            last = Some((w0, deficit));
            // a longer lattice changes nothing
            let longer = lattice_rest_kink(&l, &air, Some(k.profile.len() + 60)).unwrap();
            assert!((longer.energy / k.energy - 1.0).abs() < 1e-10);
        }
    }

    #[test]
    fn invalid_tube_is_an_error() {
        let l = quartic(250.0, 0.015);
        let air = AirSpring {
            area: 2e-3,
            v0: -1.0,
            p_atm: 101_325.0,
            coupling: Coupling::Paper,
        };
        assert!(lattice_rest_kink(&l, &air, None).is_err());
    }
}
