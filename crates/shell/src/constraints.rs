//! Boundary conditions of the single shell (spec section 3). Every result
//! that depends on them carries the [`RimSupport`] it used.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::contact::plate::PlateEdge;
use crate::mesh::shell::names;
use crate::mesh::Mesh;

/// How the rim is held. The axis always carries `u_r = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RimSupport {
    /// Default, as in the experiments: both rim faces (`z = 0` and `z = T`,
    /// `r >= R`) held between rigid plates, `u = 0` there; the dome is
    /// effectively clamped at `r = R`. Cavity: under the dome.
    #[default]
    ClampedRim,
    /// [`Self::ClampedRim`], and the dome's surfaces kept out of the two
    /// rigid plates (frictionless contact, [`crate::contact::plate`]): the
    /// clamp corner treated as contact with the plates (spec 3). Opt-in: on
    /// the default meshes it changes no verdict measured, and it makes the
    /// paths of thick monostable shells several times slower (their inner
    /// surface presses on the lower plate's edge).
    ClampedRimPlates,
    /// The rim between rigid plates whose hole edges are rounded to the
    /// radius `rho = `[`Self::ROUNDED_FILLET`]` R`, and which hold the rim
    /// without friction near the hole: `u = 0` on both rim faces only on
    /// the outer half of the rim, `r >= R + S/2` ([`Self::HELD_RIM_SHARE`]);
    /// on `R + rho <= r < R + S/2` the faces slide radially along the
    /// plates' flat faces (`u_z = 0`); nearer the hole the rim faces and the
    /// dome's surfaces are kept out of the rounded edges by frictionless
    /// contact ([`crate::contact::plate`]). This is the clamp corner
    /// treated as smooth contact (spec 3): the bonded clamp of
    /// [`Self::ClampedRim`] ends at a sharp free/clamped corner at
    /// `(R, 0)`, where the inner element of a thick inverted shell
    /// collapses at thinner and thinner shells as the mesh is refined
    /// (docs/fe.md, "The clamp corner"); a rounded obstacle without
    /// friction has no such singularity. Cavity: under the dome and the rim.
    RoundedPlates,
    /// Only the outer edge `r = R + S` clamped (`u = 0`); the rim is free to
    /// bend. Cavity: under the whole shell, closed by the base plane.
    OuterEdgeClamped,
    /// The rim resting on a rigid base: the outer edge clamped as in
    /// [`Self::OuterEdgeClamped`], and the rim's bottom face kept above the
    /// base plane `z = 0` (frictionless, unilateral contact by a penalty,
    /// [`RimSupport::base_stiffness`]): it can lift off under pressure but
    /// not sag through the base under suction. Cavity: under the whole
    /// shell, closed by the base.
    RimOnBase,
}

impl fmt::Display for RimSupport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::ClampedRim => "clamped rim (u = 0 on both rim faces, r >= R)",
            Self::ClampedRimPlates => {
                "clamped rim between rigid plates (u = 0 on both rim faces, r >= R; the dome \
                 kept out of the plates)"
            }
            Self::RoundedPlates => {
                "rim between rigid plates with edges rounded to R/25, held on its outer half (u = 0 \
                 on both rim faces for r >= R + S/2; the faces slide radially on R + R/25 <= r \
                 < R + S/2; nearer the hole the rim and the dome in frictionless contact with the \
                 rounded edges)"
            }
            Self::OuterEdgeClamped => "outer edge clamped (u = 0 on r = R + S only)",
            Self::RimOnBase => {
                "rim on a rigid base (outer edge clamped, rim bottom face in frictionless \
                 contact with z = 0)"
            }
        })
    }
}

impl RimSupport {
    /// `(node set, component)` pairs held at zero displacement, for
    /// [`crate::Problem::new`] on a [`crate::mesh::shell::single_shell`] mesh.
    pub fn fixed(&self) -> Vec<(&'static str, usize)> {
        let mut f = vec![(names::AXIS, 0)];
        match self {
            Self::ClampedRim | Self::ClampedRimPlates => {
                for set in [names::RIM_TOP, names::RIM_BOTTOM] {
                    f.push((set, 0));
                    f.push((set, 1));
                }
            }
            Self::RoundedPlates => {
                for set in [names::RIM_TOP_HELD, names::RIM_BOTTOM_HELD] {
                    f.push((set, 0));
                    f.push((set, 1));
                }
                f.push((names::RIM_TOP_SLIDING, 1));
                f.push((names::RIM_BOTTOM_SLIDING, 1));
            }
            Self::OuterEdgeClamped | Self::RimOnBase => {
                f.push((names::RIM_EDGE, 0));
                f.push((names::RIM_EDGE, 1));
            }
        }
        f
    }

    /// The node set kept above the base and the curve its tributary areas
    /// are measured on, for [`crate::Problem::with_base_contact`]; `None`
    /// without a base.
    pub fn base_contact(&self) -> Option<(&'static str, &'static str)> {
        match self {
            Self::RimOnBase => Some((names::RIM_BOTTOM, names::CAVITY_WITH_RIM)),
            _ => None,
        }
    }

    /// The penalty of the base contact for a wall of shear modulus `mu`
    /// and thickness `t`: `k = 1e5 mu / t` (Pa/m), so that a contact
    /// pressure of `mu` presses the rim `1e-5 T` into the base. Its effect
    /// is measured in `tests/rim_on_base.rs`: ten times stiffer changes the
    /// cavity pressure by about 1e-5 of itself.
    pub fn base_stiffness(mu: f64, t: f64) -> f64 {
        1e5 * mu / t
    }

    /// The rigid plates of [`Self::ClampedRimPlates`], as obstacles for the
    /// dome's surfaces (the clamp corner, spec 3; [`crate::contact::plate`]):
    /// `(node set, curve, plates)` for the inner and the outer surface, each
    /// kept out of both plates, for a rim of thickness `t` at a dome of base
    /// radius `radius`. The plate edges are rounded to
    /// [`Self::PLATE_FILLET`]` t`. Empty for the other supports.
    /// With [`Self::RoundedPlates`] the edges are rounded to
    /// [`Self::ROUNDED_FILLET`]` radius`, and the free parts of the rim faces are
    /// kept out too. Empty for the other supports.
    pub fn plates(&self, radius: f64, t: f64) -> Vec<(&'static str, &'static str, Vec<PlateEdge>)> {
        let plate = |face: f64, side: f64, fillet: f64| PlateEdge {
            edge_radius: radius,
            face,
            side,
            fillet,
        };
        // (fillet, inner surface set and curve, outer surface set and curve)
        let (rho, inner, outer) = match self {
            Self::ClampedRimPlates => (
                Self::PLATE_FILLET * t,
                (names::INNER, names::CAVITY),
                (names::OUTER, names::OUTER_SURFACE),
            ),
            Self::RoundedPlates => (
                Self::ROUNDED_FILLET * radius,
                (names::INNER_FREE, names::CAVITY_WITH_RIM),
                (names::OUTER_FREE, names::OUTER_WITH_RIM),
            ),
            _ => return Vec::new(),
        };
        let both = vec![plate(0.0, -1.0, rho), plate(t, 1.0, rho)];
        vec![(inner.0, inner.1, both.clone()), (outer.0, outer.1, both)]
    }

    /// Fillet radius of the plate edges of [`Self::RoundedPlates`] over the
    /// dome's base radius: 1/25 (1.016 mm at R = 25.4 mm, half the
    /// fabricated shell's wall). It is tied to `R`, not to `T`, so that the
    /// obstacle stays the same along a continuation in the thickness.
    pub const ROUNDED_FILLET: f64 = 0.04;

    /// Share of the rim width `S` nearest the hole that
    /// [`Self::RoundedPlates`] leaves to contact (the rest is held): 1/2.
    /// Held right behind the fillet (`r >= R + R/25`) the rubber that the
    /// plates squeeze there collapses the rim element at that corner on an
    /// 80 x 10 mesh (H = 15 mm, T = 3.45 mm); 10 mm into the clamp the
    /// stresses are small.
    pub const HELD_RIM_SHARE: f64 = 0.5;

    /// Adds the node sets a support needs beyond the mesh's own, for a dome
    /// of base radius `radius` and a rim of width `rim`. For
    /// [`Self::RoundedPlates`]: [`names::RIM_TOP_HELD`] and
    /// [`names::RIM_BOTTOM_HELD`] (rim face nodes at `r >= R + S/2`),
    /// [`names::RIM_TOP_SLIDING`] and [`names::RIM_BOTTOM_SLIDING`] (at
    /// `R + rho <= r < R + S/2`), and [`names::INNER_FREE`] /
    /// [`names::OUTER_FREE`] (every node of a surface segment, dome or rim,
    /// that has a node at `r < R + rho`: the nodes the rounded edges can
    /// touch, with their whole tributary areas).
    pub fn add_node_sets(&self, mesh: &mut Mesh, radius: f64, rim: f64) {
        if *self != Self::RoundedPlates {
            return;
        }
        let tol = 1e-9 * radius;
        let fillet_end = radius * (1.0 + Self::ROUNDED_FILLET) - tol;
        let held_from = (radius + Self::HELD_RIM_SHARE * rim - tol).max(fillet_end);
        for (rim_set, curve, held, sliding, free) in [
            (
                names::RIM_TOP,
                names::OUTER_WITH_RIM,
                names::RIM_TOP_HELD,
                names::RIM_TOP_SLIDING,
                names::OUTER_FREE,
            ),
            (
                names::RIM_BOTTOM,
                names::CAVITY_WITH_RIM,
                names::RIM_BOTTOM_HELD,
                names::RIM_BOTTOM_SLIDING,
                names::INNER_FREE,
            ),
        ] {
            let r = |n: &usize| mesh.nodes[*n][0];
            let face = mesh.node_set(rim_set);
            let held_nodes: Vec<usize> =
                face.iter().copied().filter(|n| r(n) >= held_from).collect();
            let sliding_nodes: Vec<usize> = face
                .iter()
                .copied()
                .filter(|n| r(n) >= fillet_end && r(n) < held_from)
                .collect();
            let mut free_nodes: Vec<usize> = mesh
                .curve(curve)
                .iter()
                .filter(|seg| seg.iter().any(|n| r(n) < fillet_end))
                .flatten()
                .copied()
                .collect();
            free_nodes.sort_unstable();
            free_nodes.dedup();
            mesh.node_sets.insert(held.into(), held_nodes);
            mesh.node_sets.insert(sliding.into(), sliding_nodes);
            mesh.node_sets.insert(free.into(), free_nodes);
        }
    }

    /// Fillet radius of the clamping plates' edges over the rim thickness:
    /// 1/40 (0.05 mm at T = 2 mm), smaller than the elements there, so the
    /// edge acts as sharp; the rounding only keeps the contact normal
    /// continuous around it.
    pub const PLATE_FILLET: f64 = 1.0 / 40.0;

    /// Penalty of the plate contact (Pa/m): `k = 1e3 mu / t`, so that a
    /// contact pressure of `mu` presses a node `1e-3 T` into a plate (the
    /// deepest penetration measured, H = 15 mm, T = 4.2 mm, is 2.5e-6 to
    /// 7e-6 m). A hundred times stiffer, as for the base, Newton stalls at
    /// residuals of 1e-5 while nodes enter and leave the rounded edges
    /// (docs/fe.md, "Clamp corner").
    pub fn plate_stiffness(mu: f64, t: f64) -> f64 {
        1e3 * mu / t
    }

    /// Name of the cavity curve.
    pub fn cavity_curve(&self) -> &'static str {
        match self {
            Self::ClampedRim | Self::ClampedRimPlates => names::CAVITY,
            Self::RoundedPlates | Self::OuterEdgeClamped | Self::RimOnBase => {
                names::CAVITY_WITH_RIM
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn rounded_plates_hold_the_outer_half_of_the_rim() {
        use crate::mesh::shell::{single_shell, ShellMeshParams};
        use crate::profile::ShellProfile;
        let profile = ShellProfile::fabricated();
        let (big_r, s) = (profile.radius, profile.rim);
        let mut mesh = single_shell(&profile, &ShellMeshParams::default()).unwrap();
        let support = RimSupport::RoundedPlates;
        support.add_node_sets(&mut mesh, big_r, s);
        let (fillet_end, held_from) = (big_r * 1.04, big_r + 0.5 * s);
        for (rim, held, sliding, free, dome) in [
            (
                names::RIM_TOP,
                names::RIM_TOP_HELD,
                names::RIM_TOP_SLIDING,
                names::OUTER_FREE,
                names::OUTER,
            ),
            (
                names::RIM_BOTTOM,
                names::RIM_BOTTOM_HELD,
                names::RIM_BOTTOM_SLIDING,
                names::INNER_FREE,
                names::INNER,
            ),
        ] {
            let (held, sliding, free) = (
                mesh.node_set(held),
                mesh.node_set(sliding),
                mesh.node_set(free),
            );
            assert!(!held.is_empty() && !sliding.is_empty() && !free.is_empty());
            for &n in mesh.node_set(rim) {
                let r = mesh.nodes[n][0];
                assert_eq!(
                    held.contains(&n),
                    r >= held_from - 1e-12,
                    "node {n} at r = {r:e}"
                );
                assert_eq!(
                    sliding.contains(&n),
                    r >= fillet_end - 1e-12 && r < held_from - 1e-12,
                    "node {n} at r = {r:e}"
                );
                if r < fillet_end - 1e-12 {
                    assert!(
                        free.contains(&n),
                        "rim node {n} at r = {r:e} under the fillet"
                    );
                }
            }
            // the dome's surface can touch the edge; no held node can
            assert!(mesh.node_set(dome).iter().all(|n| free.contains(n)));
            assert!(!free.iter().any(|n| held.contains(n)));
        }
        let fixed = support.fixed();
        assert!(fixed.contains(&(names::RIM_TOP_HELD, 0)));
        assert!(fixed.contains(&(names::RIM_BOTTOM_SLIDING, 1)));
        assert!(!fixed.contains(&(names::RIM_BOTTOM_SLIDING, 0)));
        assert!(!fixed.iter().any(|(set, _)| *set == names::RIM_TOP));
        assert_eq!(support.cavity_curve(), names::CAVITY_WITH_RIM);
        let plates = support.plates(big_r, profile.thickness);
        assert_eq!(plates.len(), 2);
        for (_, _, p) in &plates {
            assert!(p.iter().all(|e| (e.fillet - big_r / 25.0).abs() < 1e-15));
        }
        // the other supports add nothing
        let before = mesh.node_sets.len();
        RimSupport::ClampedRim.add_node_sets(&mut mesh, big_r, s);
        assert_eq!(mesh.node_sets.len(), before);
    }

    #[test]
    fn display_names_the_condition() {
        assert!(RimSupport::default().to_string().starts_with("clamped rim"));
        assert!(RimSupport::OuterEdgeClamped
            .to_string()
            .contains("outer edge"));
        assert_eq!(RimSupport::ClampedRim.fixed().len(), 5);
    }
}
