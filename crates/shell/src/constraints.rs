//! Boundary conditions of the single shell (spec section 3). Every result
//! that depends on them carries the [`RimSupport`] it used.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::contact::plate::PlateEdge;
use crate::mesh::shell::names;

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
    pub fn plates(&self, radius: f64, t: f64) -> Vec<(&'static str, &'static str, Vec<PlateEdge>)> {
        if *self != Self::ClampedRimPlates {
            return Vec::new();
        }
        let plate = |face: f64, side: f64| PlateEdge {
            edge_radius: radius,
            face,
            side,
            fillet: Self::PLATE_FILLET * t,
        };
        let both = vec![plate(0.0, -1.0), plate(t, 1.0)];
        vec![
            (names::INNER, names::CAVITY, both.clone()),
            (names::OUTER, names::OUTER_SURFACE, both),
        ]
    }

    /// Fillet radius of the clamping plates' edges over the rim thickness:
    /// 1/40 (0.05 mm at T = 2 mm), smaller than the elements there, so the
    /// edge acts as sharp; the rounding only keeps the contact normal
    /// continuous around it.
    pub const PLATE_FILLET: f64 = 1.0 / 40.0;

    /// Penalty of the plate contact (Pa/m), as for the base:
    /// [`Self::base_stiffness`].
    pub fn plate_stiffness(mu: f64, t: f64) -> f64 {
        Self::base_stiffness(mu, t)
    }

    /// Name of the cavity curve.
    pub fn cavity_curve(&self) -> &'static str {
        match self {
            Self::ClampedRim | Self::ClampedRimPlates => names::CAVITY,
            Self::OuterEdgeClamped | Self::RimOnBase => names::CAVITY_WITH_RIM,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_the_condition() {
        assert!(RimSupport::default().to_string().starts_with("clamped rim"));
        assert!(RimSupport::OuterEdgeClamped
            .to_string()
            .contains("outer edge"));
        assert_eq!(RimSupport::ClampedRim.fixed().len(), 5);
    }
}
