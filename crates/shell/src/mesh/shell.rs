//! Structured Q9 mesh of the single-shell section (spec 1.1, [`ShellProfile`]).
//!
//! Parent direction `xi` runs along the meridian from the pole to the rim
//! edge, `eta` through the thickness from the inner to the outer surface, so
//! `d(R, Z)/d(xi, eta) > 0`. Node `(i, j)`, `0 <= i <= 2 n_along`,
//! `0 <= j <= 2 n_through`, sits at `band_point(r_i, j / (2 n_through))` on
//! the dome (exact offset curves, mid-side nodes included) and at
//! `(r_i, T j / (2 n_through))` on the rim. Dome abscissae follow the inner
//! arc length `s = L_dome (z - g sin(2 pi z) / (2 pi))`, `z in [0, 1]`
//! (elements `(1 - g) / (1 + g)` times smaller at the pole and at the foot
//! than mid-dome); rim abscissae grow geometrically from the foot, the first
//! rim element as long as the last dome element.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::Mesh;
use crate::error::ShellError;
use crate::profile::{InnerCurve, MeridianTable, ShellProfile};

/// Mesh resolution and grading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShellMeshParams {
    /// Elements along the meridian, dome and rim together (default 32, at least 8).
    pub n_along: usize,
    /// Elements through the thickness (default 4, at least 2).
    pub n_through: usize,
    /// Share of `n_along` given to the rim (default 0.2; at least one rim
    /// element when `S > 0`).
    pub rim_share: f64,
    /// Dome grading `g in [0, 1)` toward the pole and the foot (default 0.5; 0 = uniform in arc length).
    pub grading: f64,
}

impl ShellMeshParams {
    /// Every parameter in a file-name-safe tag, e.g. `32x4g0.5r0.2` (the
    /// key of cached results).
    pub fn tag(&self) -> String {
        format!(
            "{}x{}g{}r{}",
            self.n_along, self.n_through, self.grading, self.rim_share
        )
    }
}

impl Default for ShellMeshParams {
    fn default() -> Self {
        Self {
            n_along: 32,
            n_through: 4,
            rim_share: 0.2,
            grading: 0.5,
        }
    }
}

/// Node-set and curve names of [`single_shell`].
pub mod names {
    /// Cavity side of the dome, pole to `r = R`.
    pub const INNER: &str = "inner";
    /// Outer (convex) side of the dome, pole to `r = R`.
    pub const OUTER: &str = "outer";
    /// Nodes on `r = 0`.
    pub const AXIS: &str = "axis";
    /// Rim face `z = T`, `r >= R`.
    pub const RIM_TOP: &str = "rim_top";
    /// Rim face `z = 0`, `r >= R`.
    pub const RIM_BOTTOM: &str = "rim_bottom";
    /// Outer rim edge `r = R + S`.
    pub const RIM_EDGE: &str = "rim_edge";
    /// Inner nodes with `r <= T`, at least those of the first inner segment
    /// (pole cap for pole control).
    pub const POLE_CAP: &str = "pole_cap";
    /// Curve: inner dome surface from the foot `(R, 0)` to the pole (cavity
    /// under the dome closed by the base plane `z = 0`).
    pub const CAVITY: &str = "inner";
    /// Curve: outer dome surface from `(R, T)` to the pole.
    pub const OUTER_SURFACE: &str = "outer";
    /// Curve: rim bottom from the rim edge to the foot, then the inner dome
    /// to the pole (cavity closed by the base plane under the whole shell).
    pub const CAVITY_WITH_RIM: &str = "cavity_with_rim";
    /// Curve: rim top from the rim edge to `(R, T)`, then the outer dome
    /// to the pole.
    pub const OUTER_WITH_RIM: &str = "outer_with_rim";
    /// Rim top nodes held by the flat faces of rounded plates
    /// ([`crate::RimSupport::RoundedPlates`], which adds this set).
    pub const RIM_TOP_HELD: &str = "rim_top_held";
    /// Rim bottom nodes held by the flat faces of rounded plates.
    pub const RIM_BOTTOM_HELD: &str = "rim_bottom_held";
    /// Rim top nodes that slide radially on the flat face of a rounded
    /// plate (`u_z = 0`).
    pub const RIM_TOP_SLIDING: &str = "rim_top_sliding";
    /// Rim bottom nodes that slide radially on the flat face of a rounded plate.
    pub const RIM_BOTTOM_SLIDING: &str = "rim_bottom_sliding";
    /// Inner dome nodes and the rim bottom nodes the rounded edge can touch
    /// (rounded plates).
    pub const INNER_FREE: &str = "inner_free";
    /// Outer dome nodes and the rim top nodes the rounded edge can touch
    /// (rounded plates).
    pub const OUTER_FREE: &str = "outer_free";
}

/// Smallest sensible `n_along`.
pub const MIN_ALONG: usize = 8;
/// Smallest sensible `n_through`.
pub const MIN_THROUGH: usize = 2;

fn invalid(msg: String) -> ShellError {
    ShellError::InvalidInput(msg)
}

/// Geometric ratio `q` with `h (q^n - 1) / (q - 1) = s` (bisection, clamped to `[1/4, 4]`).
fn geometric_ratio(h: f64, n: usize, s: f64) -> f64 {
    let total = |q: f64| {
        if (q - 1.0).abs() < 1e-12 {
            h * n as f64
        } else {
            h * (q.powi(n as i32) - 1.0) / (q - 1.0)
        }
    };
    let (mut lo, mut hi) = (0.25_f64, 4.0_f64);
    if total(lo) >= s {
        return lo;
    }
    if total(hi) <= s {
        return hi;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if total(mid) < s {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The dome's arc-length fraction at parameter `z in [0, 1]` for grading
/// `g`: `z - g sin(2 pi z) / (2 pi)` (module doc).
pub fn dome_map(grading: f64, z: f64) -> f64 {
    z - grading * (2.0 * PI * z).sin() / (2.0 * PI)
}

/// Elements of the flat rim along the meridian (the rest of `n_along`
/// is the dome): `round(n_along rim_share)`, at least one when `S > 0`.
pub fn rim_elements(profile: &ShellProfile, params: &ShellMeshParams) -> usize {
    if profile.rim > 0.0 {
        ((params.n_along as f64 * params.rim_share).round() as usize).max(1)
    } else {
        0
    }
}

/// Builds the single-shell mesh. Node sets: see [`names`]. Curves:
/// [`names::CAVITY`] and [`names::CAVITY_WITH_RIM`], ordered from `z = 0`
/// toward the pole (positive volume in [`crate::cavity`]).
pub fn single_shell(profile: &ShellProfile, params: &ShellMeshParams) -> Result<Mesh, ShellError> {
    single_shell_on(profile, None, params)
}

/// [`single_shell`] on the dome `dome` when given (a user's meridian whose
/// foot radius and pole height are `profile`'s `R` and `H`; `profile`
/// gives `T` and `S`), on `profile`'s cubic otherwise.
pub fn single_shell_on(
    profile: &ShellProfile,
    dome: Option<&MeridianTable>,
    params: &ShellMeshParams,
) -> Result<Mesh, ShellError> {
    let curve: &dyn InnerCurve = match dome {
        None => {
            profile.validate().map_err(|e| invalid(e.to_string()))?;
            profile
        }
        Some(t) => {
            profile
                .validate_lengths()
                .map_err(|e| invalid(e.to_string()))?;
            let (r, h) = (t.foot_radius(), t.pole_height());
            if (r - profile.radius).abs() > 1e-12 * r || (h - profile.height).abs() > 1e-12 * h {
                return Err(invalid(format!(
                    "meridian (R = {r}, H = {h}) and profile (R = {}, H = {}) disagree",
                    profile.radius, profile.height
                )));
            }
            t.check_thickness(profile.thickness)
                .map_err(|e| invalid(e.to_string()))?;
            t
        }
    };
    let ShellMeshParams {
        n_along,
        n_through,
        rim_share,
        grading,
    } = *params;
    if n_along < MIN_ALONG || n_through < MIN_THROUGH {
        return Err(invalid(format!(
            "single-shell mesh too coarse: n_along = {n_along} (at least {MIN_ALONG}), \
             n_through = {n_through} (at least {MIN_THROUGH})"
        )));
    }
    if !(0.0..1.0).contains(&grading) || !(0.0..=0.5).contains(&rim_share) {
        return Err(invalid(format!(
            "single-shell mesh: grading = {grading} must lie in [0, 1), \
             rim_share = {rim_share} in [0, 0.5]"
        )));
    }
    let n_rim = rim_elements(profile, params);
    let n_dome = n_along - n_rim;
    let (big_r, t) = (profile.radius, profile.thickness);
    let dome_length = curve.arc_length(big_r);
    let dome_map = |z: f64| dome_map(grading, z);
    // abscissae of the node columns
    let mut abscissa = Vec::with_capacity(2 * n_along + 1);
    for i in 0..=2 * n_dome {
        let z = i as f64 / (2 * n_dome) as f64;
        let r = if i == 0 {
            0.0
        } else if i == 2 * n_dome {
            big_r
        } else {
            curve.abscissa_at_arc_length(dome_length * dome_map(z))
        };
        abscissa.push(r);
    }
    if n_rim > 0 {
        let last = dome_length * (1.0 - dome_map(1.0 - 1.0 / n_dome as f64));
        let q = geometric_ratio(last, n_rim, profile.rim);
        for i in 1..=2 * n_rim {
            let z = i as f64 / (2 * n_rim) as f64;
            let f = if (q - 1.0).abs() < 1e-12 {
                z
            } else {
                (q.powf(z * n_rim as f64) - 1.0) / (q.powi(n_rim as i32) - 1.0)
            };
            abscissa.push(if i == 2 * n_rim {
                big_r + profile.rim
            } else {
                big_r + profile.rim * f
            });
        }
    }
    let (ni, nj) = (2 * n_along + 1, 2 * n_through + 1);
    let id = |i: usize, j: usize| j + nj * i;
    let mut nodes = Vec::with_capacity(ni * nj);
    for (i, &r) in abscissa.iter().enumerate() {
        for j in 0..nj {
            let frac = j as f64 / (nj - 1) as f64;
            nodes.push(if i <= 2 * n_dome {
                curve.band_point(r, frac, t)
            } else {
                [r, t * frac]
            });
        }
    }
    let mut elements = Vec::with_capacity(n_along * n_through);
    for ei in 0..n_along {
        for ej in 0..n_through {
            let mut c = [0; 9];
            for lj in 0..3 {
                for li in 0..3 {
                    c[li + 3 * lj] = id(2 * ei + li, 2 * ej + lj);
                }
            }
            elements.push(c);
        }
    }
    let dome_end = 2 * n_dome;
    let mut sets = BTreeMap::new();
    sets.insert(
        names::INNER.into(),
        (0..=dome_end).map(|i| id(i, 0)).collect(),
    );
    sets.insert(
        names::OUTER.into(),
        (0..=dome_end).map(|i| id(i, nj - 1)).collect(),
    );
    sets.insert(names::AXIS.into(), (0..nj).map(|j| id(0, j)).collect());
    sets.insert(
        names::RIM_TOP.into(),
        (dome_end..ni).map(|i| id(i, nj - 1)).collect(),
    );
    sets.insert(
        names::RIM_BOTTOM.into(),
        (dome_end..ni).map(|i| id(i, 0)).collect(),
    );
    sets.insert(
        names::RIM_EDGE.into(),
        (0..nj).map(|j| id(ni - 1, j)).collect(),
    );
    // at least the first inner segment, so the cap is a surface patch
    let cap_radius = (t * (1.0 + 1e-12)).max(abscissa[2]);
    sets.insert(
        names::POLE_CAP.into(),
        (0..=dome_end)
            .filter(|&i| abscissa[i] <= cap_radius)
            .map(|i| id(i, 0))
            .collect(),
    );
    // the segments of layer j (0: inner, nj - 1: outer) over elements
    // `range` along the meridian, from the outer end toward the pole
    let segments = |range: std::ops::Range<usize>, j: usize| -> Vec<[usize; 3]> {
        range
            .rev()
            .map(|e| [id(2 * e + 2, j), id(2 * e + 1, j), id(2 * e, j)])
            .collect()
    };
    let dome_segments = segments(0..n_dome, 0);
    let mut with_rim = segments(n_dome..n_along, 0);
    with_rim.extend_from_slice(&dome_segments);
    let outer_segments = segments(0..n_dome, nj - 1);
    let mut outer_with_rim = segments(n_dome..n_along, nj - 1);
    outer_with_rim.extend_from_slice(&outer_segments);
    let mut curves = BTreeMap::new();
    curves.insert(names::OUTER_WITH_RIM.into(), outer_with_rim);
    curves.insert(names::OUTER_SURFACE.into(), outer_segments);
    curves.insert(names::CAVITY.into(), dome_segments);
    curves.insert(names::CAVITY_WITH_RIM.into(), with_rim);
    Ok(Mesh {
        nodes,
        elements,
        node_sets: sets,
        curves,
        element_reference: None,
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::cavity::segment_volume;
    use crate::element::quadrature::gauss3;
    use crate::element::shape::q9;

    fn fabricated_mm() -> ShellProfile {
        ShellProfile::new(25.4, 15.0, 2.0, 20.0).unwrap()
    }

    /// `[det J, 2 pi R det J]` summed with 3x3 Gauss, and the smallest `det J`
    /// over the Gauss points and the nine nodal parent points.
    fn element_measures(mesh: &Mesh, e: usize) -> (f64, f64) {
        let x: Vec<[f64; 2]> = mesh.elements[e].iter().map(|&n| mesh.nodes[n]).collect();
        let jac = |xi: f64, eta: f64| {
            let (n, dn) = q9(xi, eta);
            let mut j = [[0.0; 2]; 2];
            let mut r = 0.0;
            for a in 0..9 {
                r += n[a] * x[a][0];
                for k in 0..2 {
                    for l in 0..2 {
                        j[k][l] += x[a][k] * dn[a][l];
                    }
                }
            }
            (j[0][0] * j[1][1] - j[0][1] * j[1][0], r)
        };
        let mut volume = 0.0;
        let mut min_det = f64::INFINITY;
        for (xi, wx) in gauss3() {
            for (eta, wy) in gauss3() {
                let (d, r) = jac(xi, eta);
                volume += wx * wy * 2.0 * PI * r * d;
                min_det = min_det.min(d);
            }
        }
        for a in 0..9 {
            min_det = min_det.min(jac((a % 3) as f64 - 1.0, (a / 3) as f64 - 1.0).0);
        }
        (volume, min_det)
    }

    /// Solid volume by quadrature of the band map `(r, t) -> (r, h) + t T n`,
    /// area element `T s (1 - t T kappa)`, `s = sqrt(1 + h'^2)`, `kappa = h''/s^3`.
    fn band_volume(p: &ShellProfile) -> f64 {
        let (rr, hh, t) = (p.radius, p.height, p.thickness);
        let panels = 400;
        let w = rr / panels as f64;
        let g2 = [
            (0.5 - 0.5 / 3f64.sqrt(), 0.5),
            (0.5 + 0.5 / 3f64.sqrt(), 0.5),
        ];
        let mut v = 0.0;
        for k in 0..panels {
            for (x, gx) in gauss3() {
                let r = (k as f64 + 0.5 * (x + 1.0)) * w;
                let d = p.inner_slope(r);
                let s = (1.0 + d * d).sqrt();
                let kappa = 6.0 * hh * (2.0 * r / rr - 1.0) / (rr * rr) / s.powi(3);
                for (tt, gt) in g2 {
                    let xr = r - tt * t * d / s;
                    v += 0.5 * w * gx * gt * 2.0 * PI * xr * t * s * (1.0 - tt * t * kappa);
                }
            }
        }
        v + PI * ((rr + p.rim).powi(2) - rr * rr) * t
    }

    /// Inner abscissa whose outer point has radius `x[0]` (bisection; the
    /// outer radius grows monotonically with the inner one).
    fn find_foot(p: &ShellProfile, x: [f64; 2]) -> f64 {
        let (mut lo, mut hi) = (0.0, p.radius);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if p.outer_point(mid)[0] < x[0] {
                lo = mid
            } else {
                hi = mid
            }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn node_sets_lie_where_they_claim() {
        let p = fabricated_mm();
        let m = single_shell(&p, &ShellMeshParams::default()).unwrap();
        let tol = 1e-12 * 50.0;
        for &n in m.node_set(names::INNER) {
            let [r, z] = m.nodes[n];
            assert!(r <= p.radius + tol && (z - p.inner_height(r)).abs() < tol);
        }
        for &n in m.node_set(names::OUTER) {
            let [r, z] = m.nodes[n];
            assert!(z >= p.thickness - tol && r <= p.radius + tol);
            // on the offset curve: some inner point lies at distance T along its normal
            let r0 = find_foot(&p, [r, z]);
            let o = p.outer_point(r0);
            assert!((o[0] - r).hypot(o[1] - z) < 1e-9, "outer node {n}");
        }
        for &n in m.node_set(names::AXIS) {
            assert_eq!(m.nodes[n][0], 0.0);
        }
        assert_eq!(m.node_set(names::AXIS).len(), 9);
        let axis_nodes: Vec<usize> = (0..m.nodes.len())
            .filter(|&n| m.nodes[n][0] == 0.0)
            .collect();
        assert_eq!(axis_nodes, m.node_set(names::AXIS));
        for &n in m.node_set(names::RIM_TOP) {
            assert!((m.nodes[n][1] - p.thickness).abs() < tol && m.nodes[n][0] >= p.radius - tol);
        }
        for &n in m.node_set(names::RIM_BOTTOM) {
            assert!(m.nodes[n][1].abs() < tol && m.nodes[n][0] >= p.radius - tol);
        }
        // every node on the rim faces is in the rim sets
        let on =
            |n: usize, z: f64| m.nodes[n][0] >= p.radius - tol && (m.nodes[n][1] - z).abs() < tol;
        assert_eq!(
            (0..m.nodes.len()).filter(|&n| on(n, 0.0)).count(),
            m.node_set(names::RIM_BOTTOM).len()
        );
        assert_eq!(
            (0..m.nodes.len()).filter(|&n| on(n, p.thickness)).count(),
            m.node_set(names::RIM_TOP).len()
        );
        for &n in m.node_set(names::RIM_EDGE) {
            assert!((m.nodes[n][0] - p.radius - p.rim).abs() < tol);
        }
        let cap = m.node_set(names::POLE_CAP);
        assert!(cap.len() >= 3, "pole cap has {} nodes", cap.len());
        for &n in cap {
            assert!(m.nodes[n][0] <= p.thickness + tol && m.node_set(names::INNER).contains(&n));
        }
        // the curve runs from the foot (R, 0) to the pole (0, H)
        let c = m.curve(names::CAVITY);
        assert_eq!(m.nodes[c[0][0]], [p.radius, 0.0]);
        assert_eq!(m.nodes[c[c.len() - 1][2]], [0.0, p.height]);
        for w in c.windows(2) {
            assert_eq!(w[0][2], w[1][0]);
        }
        let cr = m.curve(names::CAVITY_WITH_RIM);
        assert_eq!(m.nodes[cr[0][0]], [p.radius + p.rim, 0.0]);
    }

    #[test]
    fn jacobians_positive_and_volume_matches_band_quadrature() {
        // (profile, mesh, tolerance: geometric error of the quadratic curves)
        for (p, params, tol) in [
            (fabricated_mm(), ShellMeshParams::default(), 1e-6),
            (
                ShellProfile::new(25.4, 20.0, 5.0, 20.0).unwrap(),
                ShellMeshParams {
                    n_along: 48,
                    n_through: 6,
                    ..Default::default()
                },
                1e-6,
            ),
            (
                ShellProfile::new(25.4, 10.0, 2.0, 0.0).unwrap(),
                ShellMeshParams {
                    n_along: 8,
                    n_through: 2,
                    grading: 0.0,
                    ..Default::default()
                },
                1e-4,
            ),
        ] {
            let m = single_shell(&p, &params).unwrap();
            let mut volume = 0.0;
            for e in 0..m.elements.len() {
                let (v, d) = element_measures(&m, e);
                assert!(d > 0.0, "element {e}: det J = {d}");
                volume += v;
            }
            let exact = band_volume(&p);
            let rel = (volume - exact).abs() / exact;
            println!("{p:?}: mesh volume {volume}, band {exact}, rel. error {rel:e}");
            assert!(rel < tol, "volume error {rel:e}");
        }
    }

    #[test]
    fn undeformed_cavity_volume_matches_profile() {
        let p = fabricated_mm();
        let mut last = f64::INFINITY;
        for n in [16, 32, 64] {
            let m = single_shell(
                &p,
                &ShellMeshParams {
                    n_along: n,
                    ..Default::default()
                },
            )
            .unwrap();
            let v: f64 = m
                .curve(names::CAVITY)
                .iter()
                .map(|s| segment_volume(&[m.nodes[s[0]], m.nodes[s[1]], m.nodes[s[2]]]).volume)
                .sum();
            let vr: f64 = m
                .curve(names::CAVITY_WITH_RIM)
                .iter()
                .map(|s| segment_volume(&[m.nodes[s[0]], m.nodes[s[1]], m.nodes[s[2]]]).volume)
                .sum();
            let rel = (v - p.cavity_volume()).abs() / p.cavity_volume();
            println!(
                "n_along {n}: cavity {v} vs 0.3 pi H R^2 = {}, rel. error {rel:e}",
                p.cavity_volume()
            );
            assert!(rel < 1e-5 && rel < last);
            assert!((vr - v).abs() < 1e-12 * v);
            last = rel;
        }
    }

    #[test]
    fn refuses_coarse_meshes_and_bad_profiles() {
        let p = fabricated_mm();
        for (a, t) in [(7, 4), (32, 1)] {
            let e = single_shell(
                &p,
                &ShellMeshParams {
                    n_along: a,
                    n_through: t,
                    ..Default::default()
                },
            )
            .unwrap_err();
            assert!(e.to_string().contains("too coarse"), "{e}");
        }
        let bad = ShellProfile {
            thickness: 8.0,
            ..p
        };
        let e = single_shell(&bad, &ShellMeshParams::default()).unwrap_err();
        assert!(e.to_string().contains("T = 8"), "{e}");
    }
}
