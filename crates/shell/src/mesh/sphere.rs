//! Structured mesh of a thick spherical shell: the meridional quarter annulus
//! `A <= rho <= B`, `0 <= theta <= pi/2` with `(R, Z) = rho (cos theta, sin theta)`
//! (theta = 0 is the equatorial symmetry plane `Z = 0`, theta = pi/2 the axis).
//! Nodes are placed exactly on the circles (isoparametric Q9 geometry).

use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_2;

use super::Mesh;
use crate::error::ShellError;

/// Quarter-annulus mesh with `n_radial` x `n_angular` Q9 elements.
///
/// Node sets: `"axis"` (R = 0), `"symmetry"` (Z = 0), `"inner"`, `"outer"`.
/// Curves `"inner"` and `"outer"`: the two surfaces from the equator to the
/// pole (a pressure on `"outer"` acts on the outer surface).
pub fn spherical_shell_quarter(
    inner: f64,
    outer: f64,
    n_radial: usize,
    n_angular: usize,
) -> Result<Mesh, ShellError> {
    if !(inner > 0.0 && outer > inner) || n_radial == 0 || n_angular == 0 {
        return Err(ShellError::InvalidInput(format!(
            "spherical shell needs 0 < inner < outer and at least one element each way \
             (inner {inner}, outer {outer}, {n_radial} x {n_angular})"
        )));
    }
    let (ni, nj) = (2 * n_radial + 1, 2 * n_angular + 1);
    let id = |i: usize, j: usize| i + ni * j;
    let mut nodes = Vec::with_capacity(ni * nj);
    for j in 0..nj {
        let theta = FRAC_PI_2 * j as f64 / (nj - 1) as f64;
        for i in 0..ni {
            let rho = inner + (outer - inner) * i as f64 / (ni - 1) as f64;
            let (r, z) = if j == nj - 1 {
                (0.0, rho)
            } else if j == 0 {
                (rho, 0.0)
            } else {
                (rho * theta.cos(), rho * theta.sin())
            };
            nodes.push([r, z]);
        }
    }
    let mut elements = Vec::with_capacity(n_radial * n_angular);
    for ej in 0..n_angular {
        for ei in 0..n_radial {
            let mut c = [0; 9];
            for lj in 0..3 {
                for li in 0..3 {
                    c[li + 3 * lj] = id(2 * ei + li, 2 * ej + lj);
                }
            }
            elements.push(c);
        }
    }
    let mut node_sets = BTreeMap::new();
    node_sets.insert("axis".into(), (0..ni).map(|i| id(i, nj - 1)).collect());
    node_sets.insert("symmetry".into(), (0..ni).map(|i| id(i, 0)).collect());
    node_sets.insert("inner".into(), (0..nj).map(|j| id(0, j)).collect());
    node_sets.insert("outer".into(), (0..nj).map(|j| id(ni - 1, j)).collect());
    let mut curves = BTreeMap::new();
    curves.insert(
        "inner".into(),
        (0..n_angular)
            .map(|k| [id(0, 2 * k), id(0, 2 * k + 1), id(0, 2 * k + 2)])
            .collect(),
    );
    curves.insert(
        "outer".into(),
        (0..n_angular)
            .map(|k| {
                [
                    id(ni - 1, 2 * k),
                    id(ni - 1, 2 * k + 1),
                    id(ni - 1, 2 * k + 2),
                ]
            })
            .collect(),
    );
    Ok(Mesh {
        nodes,
        elements,
        node_sets,
        curves,
        element_reference: None,
    })
}
