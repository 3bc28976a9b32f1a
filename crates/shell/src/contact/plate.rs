//! Frictionless contact of surface nodes with the rigid clamping plates.
//!
//! A clamped rim (spec 3, [`crate::RimSupport::ClampedRim`]) is held
//! between two rigid plates with a hole of radius `R`. The plates are
//! obstacles: the lower one fills `r >= R, z <= 0`, the upper one
//! `r >= R, z >= T`. Near the clamp the compressed rubber of a thick
//! inverted shell is squeezed toward the plate edge, and without the plates
//! it flows into them (on a 64 x 8 mesh of H = 15 mm, T = 3.7 mm an inner
//! node ends 0.027 mm inside the lower plate, docs/fe.md).
//!
//! One plate ([`PlateEdge`]) in local coordinates `a = r - (R + rho)`,
//! `b = s (z - z_face) - rho` (`s = +1` for a plate above its face, `-1`
//! below; `rho` the edge fillet) is the quadrant `Q' = {a >= 0, b >= 0}`
//! grown by a disc of radius `rho`: a plate with its edge rounded to the
//! radius `rho`. A point at distance `d < rho` from `Q'` penetrates it by
//! `g = rho - d`, with `dg/dx = -n`, `n = (x - P x) / d` (`P` the
//! projection onto `Q'`), and `d2g/dx2 = -(I - n n^T) / d` where `P x` is
//! the corner of `Q'` (zero on the flat faces). A point inside `Q'` (a
//! deep Newton iterate) penetrates by `rho + min(a, b)`. The node stores
//! `k/2 A g^2` with `A` its reference tributary area, so `k g` is the
//! contact pressure (Pa).

/// One rigid plate with a rounded edge (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateEdge {
    /// Radius of the plate's hole `R` (m): the plate fills `r >= R`.
    pub edge_radius: f64,
    /// Height of the plate's face `z_face` (m).
    pub face: f64,
    /// `+1`: the plate fills `z >= z_face`; `-1`: `z <= z_face`.
    pub side: f64,
    /// Fillet radius of the edge `rho` (m, positive).
    pub fillet: f64,
}

/// Penetration `g > 0` of a point into a plate, with its gradient and
/// Hessian in `(r, z)`.
pub type Penetration = (f64, [f64; 2], [[f64; 2]; 2]);

impl PlateEdge {
    /// The penetration of `x = (r, z)`, `None` if it does not touch.
    pub fn penetration(&self, x: [f64; 2]) -> Option<Penetration> {
        let rho = self.fillet;
        let s = self.side;
        let a = x[0] - (self.edge_radius + rho);
        let b = s * (x[1] - self.face) - rho;
        // (g, dg/da, dg/db, d2g/da2, d2g/dadb, d2g/db2)
        let (g, ga, gb, haa, hab, hbb) = if a >= 0.0 && b >= 0.0 {
            if a < b {
                (rho + a, 1.0, 0.0, 0.0, 0.0, 0.0)
            } else {
                (rho + b, 0.0, 1.0, 0.0, 0.0, 0.0)
            }
        } else {
            let (da, db) = (a.min(0.0), b.min(0.0));
            let d = da.hypot(db);
            if d >= rho {
                return None;
            }
            let (na, nb) = (da / d, db / d);
            let (haa, hab, hbb) = if a < 0.0 && b < 0.0 {
                (-(1.0 - na * na) / d, na * nb / d, -(1.0 - nb * nb) / d)
            } else {
                (0.0, 0.0, 0.0)
            };
            (rho - d, -na, -nb, haa, hab, hbb)
        };
        // back to (r, z): db/dz = s
        Some((g, [ga, s * gb], [[haa, s * hab], [s * hab, hbb]]))
    }
}

/// Surface nodes kept out of rigid plates by a penalty
/// ([`crate::Problem::with_plate_contact`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PlateContact {
    /// The nodes.
    pub nodes: Vec<usize>,
    /// Their reference tributary areas (m^2).
    pub weights: Vec<f64>,
    /// The plates every node is kept out of.
    pub plates: Vec<PlateEdge>,
    /// Penalty `k` (Pa/m).
    pub stiffness: f64,
}

impl PlateContact {
    /// Energy, gradient and Hessian of one node at `x` with tributary area
    /// `area`, summed over the plates (zero if it touches none).
    pub fn node_terms(&self, x: [f64; 2], area: f64) -> (f64, [f64; 2], [[f64; 2]; 2]) {
        let mut e = 0.0;
        let mut grad = [0.0; 2];
        let mut hess = [[0.0; 2]; 2];
        let k = self.stiffness * area;
        for plate in &self.plates {
            let Some((g, dg, d2g)) = plate.penetration(x) else {
                continue;
            };
            e += 0.5 * k * g * g;
            for i in 0..2 {
                grad[i] += k * g * dg[i];
                for j in 0..2 {
                    hess[i][j] += k * (dg[i] * dg[j] + g * d2g[i][j]);
                }
            }
        }
        (e, grad, hess)
    }

    /// The deepest penetration of any plate at the positions `pos` (m; 0
    /// if none).
    pub fn deepest(&self, pos: &dyn Fn(usize) -> [f64; 2]) -> f64 {
        self.nodes
            .iter()
            .flat_map(|&n| {
                let x = pos(n);
                self.plates
                    .iter()
                    .filter_map(move |p| p.penetration(x).map(|t| t.0))
            })
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn plates() -> PlateContact {
        PlateContact {
            nodes: vec![0],
            weights: vec![1.0],
            plates: vec![
                PlateEdge {
                    edge_radius: 1.0,
                    face: 0.0,
                    side: -1.0,
                    fillet: 0.1,
                },
                PlateEdge {
                    edge_radius: 1.0,
                    face: 0.3,
                    side: 1.0,
                    fillet: 0.1,
                },
            ],
            stiffness: 7.0,
        }
    }

    #[test]
    fn penetration_is_the_distance_into_the_rounded_plate() {
        let p = plates().plates[0];
        // free: in the hole, above the face, the notch at the rounded edge
        assert!(p.penetration([0.9, -0.5]).is_none());
        assert!(p.penetration([1.5, 0.01]).is_none());
        assert!(p.penetration([1.01, -0.01]).is_none());
        // the flat face from above: 0.02 below z = 0
        let (g, dg, _) = p.penetration([1.5, -0.02]).unwrap();
        assert!((g - 0.02).abs() < 1e-15 && dg == [0.0, -1.0], "{g} {dg:?}");
        // the hole's wall: 0.03 beyond r = R
        let (g, dg, _) = p.penetration([1.03, -0.5]).unwrap();
        assert!((g - 0.03).abs() < 1e-15 && dg == [1.0, 0.0], "{g} {dg:?}");
        // the fillet: centre (1.1, -0.1), 0.06 from it along the diagonal
        let q = 0.06 / 2f64.sqrt();
        let (g, _, _) = p.penetration([1.1 - q, -0.1 + q]).unwrap();
        assert!((g - 0.04).abs() < 1e-14, "{g}");
        // deep: inside the grown quadrant
        let (g, dg, _) = p.penetration([1.3, -0.5]).unwrap();
        assert!((g - 0.3).abs() < 1e-14 && dg == [1.0, 0.0], "{g} {dg:?}");
    }

    #[test]
    fn node_terms_match_finite_differences() {
        let c = plates();
        let h = 1e-7;
        // the fillets of both plates, their faces and walls
        for x in [
            [1.07, -0.08],
            [1.05, 0.36],
            [1.4, -0.03],
            [1.02, 0.6],
            [1.06, -0.7],
        ] {
            let (e, g, k) = c.node_terms(x, 1.3);
            assert!(e > 0.0, "{x:?} touches");
            for i in 0..2 {
                let mut xp = x;
                let mut xm = x;
                xp[i] += h;
                xm[i] -= h;
                let (ep, gp, _) = c.node_terms(xp, 1.3);
                let (em, gm, _) = c.node_terms(xm, 1.3);
                let fd = (ep - em) / (2.0 * h);
                assert!(
                    (fd - g[i]).abs() < 1e-7 * (1.0 + g[i].abs()),
                    "{x:?} {i}: {fd} {}",
                    g[i]
                );
                for j in 0..2 {
                    let fd = (gp[j] - gm[j]) / (2.0 * h);
                    assert!(
                        (fd - k[j][i]).abs() < 1e-6 * (1.0 + k[j][i].abs()),
                        "{x:?} {i}{j}: {fd} {}",
                        k[j][i]
                    );
                }
            }
        }
    }

    #[test]
    fn deepest_penetration_over_nodes() {
        let c = plates();
        assert_eq!(c.deepest(&|_| [0.5, 0.0]), 0.0);
        let d = c.deepest(&|_| [1.5, 0.35]);
        assert!((d - 0.05).abs() < 1e-14, "{d}");
    }
}
