//! Frictionless contact between two deforming surfaces of a meridional
//! section, by a node-to-segment penalty.
//!
//! A pair ([`SurfaceContact`]) keeps the nodes of a *slave* curve on one
//! side of a *master* curve (both mesh curves of quadratic 3-node
//! segments). For a slave node at `x_s`, the closest point of the master
//! curve, `x(xi*)` on one segment with `(x_s - x(xi*)) . x'(xi*) = 0` and
//! `xi* in [-1, 1]`, defines the gap
//!
//! `g = n . (x_s - x(xi*))`,  `n = side (x'_z, -x'_r) / |x'|`,
//!
//! positive on the allowed side (`side = +1`: the left of the curve's
//! direction of travel turned clockwise, i.e. `+z` for a curve running
//! toward `-r`). A node with `-reach < g < delta` stores the penalty
//! energy `A_s psi(g)`, with `A_s` its tributary area on the reference
//! slave surface (`2 pi r ds`), so that `-psi'(g)` is the contact pressure
//! (Pa). The law is smoothed over a standoff `delta >= 0`
//! ([`SurfaceContact::smoothing`]):
//!
//! * `psi = 0` for `g >= delta`;
//! * `psi = k (delta - g)^3 / (6 delta)` for `0 <= g < delta`;
//! * `psi = k/2 (g - delta/2)^2 + k delta^2 / 24` for `g < 0`,
//!
//! so that `psi'' = k (delta - g)/delta` ramps continuously from 0 at the
//! standoff to the penalty `k` at touch-down: the energy is C2, and Newton
//! does not chatter on nodes that enter and leave the contact (the plain
//! law, `delta = 0`, `psi = k/2 g^2` for `g < 0`, has a stiffness that
//! jumps from 0 to `k` there). A contact pressure below `k delta / 2` is
//! carried at a positive gap, so the surfaces never overlap at such
//! pressures.
//! Its gradient is exact: `dg/dx_s = n`, `dg/dx_a = -N_a(xi*) n` where
//! `xi*` is an interior closest point (the tangential term vanishes
//! there), plus the rotation of `n` with the segment where `xi*` is held
//! at an end of the master curve; the second derivative
//! of `g` (the rotation of `n` and the slip of `xi*`) is taken by central
//! differences of that gradient, so the tangent is consistent to
//! round-off times the step, not exactly.
//!
//! One pass treats the slave nodes only; a two-pass pair (each curve
//! slave to the other) keeps both surfaces' nodes out.

pub mod harmonic;
pub mod plate;

use crate::element::shape::lagrange2;

/// A slave curve kept on one side of a master curve (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceContact {
    /// Slave nodes.
    pub nodes: Vec<usize>,
    /// Their reference tributary areas (m^2).
    pub weights: Vec<f64>,
    /// The master curve's segments (mesh node indices).
    pub master: Vec<[usize; 3]>,
    /// `+1` or `-1`: which side of the master is allowed (module doc).
    pub side: f64,
    /// Penalty `k` (Pa/m).
    pub stiffness: f64,
    /// Deepest penetration counted (m): a slave node farther behind the
    /// master than this is taken to face another part of it.
    pub reach: f64,
    /// Standoff `delta` (m) over which the law is smoothed (module doc);
    /// 0 gives the plain penalty.
    pub smoothing: f64,
}

/// One active slave node: its gap and the 8 coordinates it depends on.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactPoint {
    /// Slave node, then the master segment's three nodes.
    pub nodes: [usize; 4],
    /// Gap `g < 0` (m).
    pub gap: f64,
    /// Closest point parameter on the segment.
    pub xi: f64,
}

/// Closest point of the quadratic segment `x` to `p`: `(xi, distance^2)`
/// with `xi` in `[-1, 1]` (the interior stationary point nearest `p`, or
/// an end).
pub(crate) fn closest(x: &[[f64; 2]; 3], p: [f64; 2]) -> (f64, f64) {
    let at = |xi: f64| {
        let (n, dn) = lagrange2(xi);
        let mut c = [0.0; 2];
        let mut d = [0.0; 2];
        for a in 0..3 {
            for k in 0..2 {
                c[k] += n[a] * x[a][k];
                d[k] += dn[a] * x[a][k];
            }
        }
        (c, d)
    };
    let dist2 = |xi: f64| {
        let (c, _) = at(xi);
        (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)
    };
    let mut best = (-1.0, dist2(-1.0));
    for start in [-0.5, 0.0, 0.5] {
        let mut xi: f64 = start;
        for _ in 0..30 {
            let (c, d) = at(xi);
            // second derivative of the position: constant for a quadratic
            let dd = [
                x[0][0] - 2.0 * x[1][0] + x[2][0],
                x[0][1] - 2.0 * x[1][1] + x[2][1],
            ];
            let e = [p[0] - c[0], p[1] - c[1]];
            let f = e[0] * d[0] + e[1] * d[1];
            let df = -(d[0] * d[0] + d[1] * d[1]) + e[0] * dd[0] + e[1] * dd[1];
            if df.abs() < f64::MIN_POSITIVE {
                break;
            }
            let step = f / df;
            xi = (xi - step).clamp(-1.0, 1.0);
            if step.abs() < 1e-14 {
                break;
            }
        }
        let d2 = dist2(xi);
        if d2 < best.1 {
            best = (xi, d2);
        }
    }
    let d2 = dist2(1.0);
    if d2 < best.1 {
        best = (1.0, d2);
    }
    best
}

/// Gap of `p` against the segment `x` at its closest point `xi`, and the
/// unit normal there.
fn gap_at(x: &[[f64; 2]; 3], p: [f64; 2], xi: f64, side: f64) -> (f64, [f64; 2]) {
    let (n, dn) = lagrange2(xi);
    let mut c = [0.0; 2];
    let mut t = [0.0; 2];
    for a in 0..3 {
        for k in 0..2 {
            c[k] += n[a] * x[a][k];
            t[k] += dn[a] * x[a][k];
        }
    }
    let len = t[0].hypot(t[1]).max(f64::MIN_POSITIVE);
    let nn = [side * t[1] / len, -side * t[0] / len];
    (nn[0] * (p[0] - c[0]) + nn[1] * (p[1] - c[1]), nn)
}

impl SurfaceContact {
    /// The master segment and closest point of slave point `p` among
    /// `segments` (current coordinates), if its projection falls inside a
    /// segment (ends included); `(segment, xi, gap)`.
    fn project(&self, segments: &[[[f64; 2]; 3]], p: [f64; 2]) -> Option<(usize, f64, f64)> {
        let mut best: Option<(usize, f64, f64, f64)> = None;
        for (k, x) in segments.iter().enumerate() {
            let (xi, d2) = closest(x, p);
            if best.as_ref().is_none_or(|b| d2 < b.3) {
                let (g, _) = gap_at(x, p, xi, self.side);
                best = Some((k, xi, g, d2));
            }
        }
        best.map(|(k, xi, g, _)| (k, xi, g))
    }

    /// The penalty energy per unit reference area at gap `g` (J/m^2;
    /// module doc).
    pub fn energy_density(&self, g: f64) -> f64 {
        let (k, d) = (self.stiffness, self.smoothing);
        if g >= d {
            0.0
        } else if g >= 0.0 {
            k * (d - g).powi(3) / (6.0 * d)
        } else {
            0.5 * k * (g - 0.5 * d).powi(2) + k * d * d / 24.0
        }
    }

    /// `psi'(g)` (Pa; negative where the surfaces push each other apart).
    pub fn force_density(&self, g: f64) -> f64 {
        let (k, d) = (self.stiffness, self.smoothing);
        if g >= d {
            0.0
        } else if g >= 0.0 {
            -k * (d - g).powi(2) / (2.0 * d)
        } else {
            k * (g - 0.5 * d)
        }
    }

    /// `psi''(g)` (Pa/m): the penalty `k` behind the master, ramping to 0
    /// over the standoff.
    pub fn stiffness_density(&self, g: f64) -> f64 {
        let (k, d) = (self.stiffness, self.smoothing);
        if g >= d {
            0.0
        } else if g >= 0.0 {
            k * (d - g) / d
        } else {
            k
        }
    }

    /// The contact pressure at gap `g`, `-psi'(g)` (Pa).
    pub fn pressure(&self, g: f64) -> f64 {
        -self.force_density(g)
    }

    /// The active slave nodes at current positions `pos(node)`: those
    /// within `-reach < g < delta`.
    pub fn active(&self, pos: &dyn Fn(usize) -> [f64; 2]) -> Vec<ContactPoint> {
        let segments: Vec<[[f64; 2]; 3]> = self.master.iter().map(|s| s.map(pos)).collect();
        let mut out = Vec::new();
        for &s in &self.nodes {
            if self.master.iter().any(|seg| seg.contains(&s)) {
                continue;
            }
            let p = pos(s);
            if let Some((k, xi, g)) = self.project(&segments, p) {
                if g < self.smoothing && g > -self.reach {
                    let m = self.master[k];
                    out.push(ContactPoint {
                        nodes: [s, m[0], m[1], m[2]],
                        gap: g,
                        xi,
                    });
                }
            }
        }
        out
    }

    /// Gap and its gradient with respect to the 8 coordinates
    /// `(x_s, x_0, x_1, x_2)` (r, z each) of one slave point against one
    /// master segment, the closest point found afresh.
    pub fn gap_gradient(&self, coords: &[f64; 8]) -> (f64, [f64; 8]) {
        let p = [coords[0], coords[1]];
        let x = [
            [coords[2], coords[3]],
            [coords[4], coords[5]],
            [coords[6], coords[7]],
        ];
        let (xi, _) = closest(&x, p);
        let (g, n) = gap_at(&x, p, xi, self.side);
        let (l, dl) = lagrange2(xi);
        let mut c = [0.0; 2];
        let mut t = [0.0; 2];
        for a in 0..3 {
            for k in 0..2 {
                c[k] += l[a] * x[a][k];
                t[k] += dl[a] * x[a][k];
            }
        }
        let len = t[0].hypot(t[1]).max(f64::MIN_POSITIVE);
        let th = [t[0] / len, t[1] / len];
        let e = [p[0] - c[0], p[1] - c[1]];
        // dg/dt at fixed xi: (side R^T e - t_hat g) / |t|, R^T e = (-e_z, e_r);
        // zero where xi is an interior closest point (e parallel to n),
        // the rotation of n where xi is held at an end of the segment
        let dgdt = [
            (-self.side * e[1] - th[0] * g) / len,
            (self.side * e[0] - th[1] * g) / len,
        ];
        let mut dg = [0.0; 8];
        dg[0] = n[0];
        dg[1] = n[1];
        for a in 0..3 {
            dg[2 + 2 * a] = -l[a] * n[0] + dl[a] * dgdt[0];
            dg[3 + 2 * a] = -l[a] * n[1] + dl[a] * dgdt[1];
        }
        (g, dg)
    }

    /// Penalty energy, gradient `A psi'(g) dg` and Hessian (central
    /// differences of the gradient, symmetrised) of one active point of
    /// weight `a` (module doc).
    pub fn point_terms(&self, coords: &[f64; 8], a: f64) -> (f64, [f64; 8], [[f64; 8]; 8]) {
        let force = |c: &[f64; 8]| {
            let (g, dg) = self.gap_gradient(c);
            let f = self.force_density(g);
            dg.map(|d| a * f * d)
        };
        let (g, _) = self.gap_gradient(coords);
        let energy = a * self.energy_density(g);
        let grad = force(coords);
        let scale = coords
            .iter()
            .map(|c| c.abs())
            .fold(0.0_f64, f64::max)
            .max(f64::MIN_POSITIVE);
        let h = 1e-7 * scale;
        let mut hess = [[0.0; 8]; 8];
        for j in 0..8 {
            let mut cp = *coords;
            let mut cm = *coords;
            cp[j] += h;
            cm[j] -= h;
            let (fp, fm) = (force(&cp), force(&cm));
            for i in 0..8 {
                hess[i][j] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        for i in 0..8 {
            for j in 0..i {
                let m = 0.5 * (hess[i][j] + hess[j][i]);
                hess[i][j] = m;
                hess[j][i] = m;
            }
        }
        (energy, grad, hess)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    /// A curved master segment running toward -r, and a slave point below
    /// it ([`harmonic::test_pair`]).
    fn pair() -> SurfaceContact {
        harmonic::test_pair().0
    }

    fn coords() -> [f64; 8] {
        harmonic::test_pair().1
    }

    #[test]
    fn gap_is_the_signed_distance_to_the_curve() {
        let c = pair();
        let k = coords();
        let (g, _) = c.gap_gradient(&k);
        // brute force: the distance to densely sampled points of the curve
        let x = [[k[2], k[3]], [k[4], k[5]], [k[6], k[7]]];
        let mut d = f64::MAX;
        for i in 0..=200_000 {
            let xi = -1.0 + 2.0 * i as f64 / 200_000.0;
            let (n, _) = lagrange2(xi);
            let px = n[0] * x[0][0] + n[1] * x[1][0] + n[2] * x[2][0];
            let pz = n[0] * x[0][1] + n[1] * x[1][1] + n[2] * x[2][1];
            d = d.min((k[0] - px).hypot(k[1] - pz));
        }
        assert!((g.abs() - d).abs() < 1e-9, "{g} vs {d}");
        // the curve runs toward -r, side +1 allows +z: the point below penetrates
        assert!(g < 0.0);
        let mut above = k;
        above[1] = 0.5;
        assert!(c.gap_gradient(&above).0 > 0.0);
    }

    #[test]
    fn smoothed_law_is_c2_and_its_derivatives_match_finite_differences() {
        let mut c = pair();
        c.smoothing = 0.02;
        let d = c.smoothing;
        // C2 at the joints 0 and delta: the central differences across each
        // joint agree with psi' and psi'' there to the third-derivative
        // remainder (|psi'''| <= k / delta), which a jump in psi, psi' or
        // psi'' would exceed by orders of magnitude
        let k3 = c.stiffness / d;
        for (g0, psi2) in [(0.0, c.stiffness), (d, 0.0)] {
            for e in [1e-5, 1e-4] {
                let (m, p) = (g0 - e, g0 + e);
                let de = c.energy_density(p) - c.energy_density(m) - 2.0 * e * c.force_density(g0);
                assert!(de.abs() <= k3 * e.powi(3), "psi at {g0}: {de}");
                let df = c.force_density(p) - c.force_density(m) - 2.0 * e * psi2;
                assert!(df.abs() <= k3 * e * e, "psi' at {g0}: {df}");
            }
        }
        let h = 1e-7;
        for g in [-0.03, -0.001, 0.001, 0.01, 0.019, 0.03] {
            let fd = (c.energy_density(g + h) - c.energy_density(g - h)) / (2.0 * h);
            assert!(
                (fd - c.force_density(g)).abs() < 1e-6 * c.stiffness * d,
                "psi' at {g}"
            );
            let fd2 = (c.force_density(g + h) - c.force_density(g - h)) / (2.0 * h);
            let exact = if g >= d {
                0.0
            } else if g >= 0.0 {
                c.stiffness * (d - g) / d
            } else {
                c.stiffness
            };
            assert!(
                (fd2 - exact).abs() < 1e-6 * c.stiffness,
                "psi'' at {g}: {fd2} vs {exact}"
            );
        }
        // no force beyond the standoff; the plain law's pressure is k (-g)
        assert_eq!(c.pressure(d), 0.0);
        c.smoothing = 0.0;
        assert!((c.pressure(-0.01) - 10.0).abs() < 1e-12);
        assert_eq!(c.pressure(1e-12), 0.0);
    }

    #[test]
    fn smoothed_point_terms_match_finite_differences() {
        let mut c = pair();
        let mut k = coords();
        let (g, _) = c.gap_gradient(&k);
        // the point behind the master (g < 0) and, raised, within the standoff
        c.smoothing = 4.0 * g.abs();
        check_point_terms(&c, k);
        k[1] += 2.0 * g.abs();
        let (g2, _) = c.gap_gradient(&k);
        assert!(g2 > 0.0 && g2 < c.smoothing, "{g2}");
        check_point_terms(&c, k);
    }

    fn check_point_terms(c: &SurfaceContact, k: [f64; 8]) {
        let a = 0.7;
        let (_, grad, hess) = c.point_terms(&k, a);
        assert!(grad.iter().any(|g| g.abs() > 0.0));
        let h = 1e-6;
        for j in 0..8 {
            let mut kp = k;
            let mut km = k;
            kp[j] += h;
            km[j] -= h;
            let (ep, gp, _) = c.point_terms(&kp, a);
            let (em, gm, _) = c.point_terms(&km, a);
            let fd = (ep - em) / (2.0 * h);
            assert!(
                (fd - grad[j]).abs() < 1e-6 * grad[j].abs().max(1e-3),
                "grad {j}: {fd} vs {}",
                grad[j]
            );
            for i in 0..8 {
                let fd = (gp[i] - gm[i]) / (2.0 * h);
                assert!(
                    (fd - hess[i][j]).abs() < 1e-4 * hess[i][j].abs().max(1.0),
                    "hess {i},{j}: {fd} vs {}",
                    hess[i][j]
                );
            }
        }
    }

    #[test]
    fn gradient_and_hessian_match_finite_differences() {
        // the plain law (no standoff), the point behind the master
        check_point_terms(&pair(), coords());
    }

    #[test]
    fn only_nodes_behind_the_master_within_reach_are_active() {
        let mut c = pair();
        let k = coords();
        let pos = |n: usize| [k[2 * n], k[2 * n + 1]];
        assert_eq!(c.active(&pos).len(), 1);
        c.reach = 1e-3;
        assert!(c.active(&pos).is_empty());
        c.reach = 1.0;
        c.side = -1.0;
        assert!(c.active(&pos).is_empty());
    }
}
