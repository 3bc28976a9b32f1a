//! The consistent axisymmetric mass matrix (spec 3.6):
//!
//! `M_ab = int_V0 rho N_a N_b dV0`, `dV0 = 2 pi R dA`,
//!
//! over every element's stress-free reference (mass is conserved, so the
//! kinetic energy `T = v^T M v / 2` is integrated where the material was
//! made: for the glued double shell the dome, not the flattened mesh),
//! 3x3 Gauss, the same block for `u_r` and `u_z`. Kept over the free
//! displacements only, as triplets (added to the Newton tangent) and in
//! compressed rows (for products).

use std::f64::consts::PI;

use crate::assembly::{Problem, Tangent};
use crate::element::quadrature::gauss3;
use crate::element::shape::q9;
use crate::error::ShellError;
use crate::mesh::Mesh;

/// A square sparse matrix kept twice: as the triplets it was built from
/// (added to a Newton tangent as they are) and in compressed rows, with
/// duplicates summed (for products).
#[derive(Debug, Clone, PartialEq)]
pub struct SparseRows {
    /// Rows and columns.
    pub size: usize,
    /// Triplets `(row, column, value)`, duplicates summed.
    pub triplets: Tangent,
    row_start: Vec<usize>,
    col: Vec<usize>,
    val: Vec<f64>,
}

impl SparseRows {
    /// From triplets (indices below `t.size`).
    pub fn from_triplets(t: Tangent) -> Self {
        let n = t.size;
        let mut entries: Vec<(usize, usize, f64)> = t
            .rows
            .iter()
            .zip(&t.cols)
            .zip(&t.values)
            .map(|((&i, &j), &v)| (i, j, v))
            .collect();
        entries.sort_unstable_by_key(|&(i, j, _)| (i, j));
        let mut row_start = vec![0; n + 1];
        let mut col = Vec::new();
        let mut val: Vec<f64> = Vec::new();
        let mut last = None;
        for (i, j, v) in entries {
            if last == Some((i, j)) {
                if let Some(x) = val.last_mut() {
                    *x += v;
                }
            } else {
                col.push(j);
                val.push(v);
                row_start[i + 1] += 1;
                last = Some((i, j));
            }
        }
        for i in 0..n {
            row_start[i + 1] += row_start[i];
        }
        Self {
            size: n,
            triplets: t,
            row_start,
            col,
            val,
        }
    }

    /// `A x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        (0..self.size)
            .map(|i| {
                (self.row_start[i]..self.row_start[i + 1])
                    .map(|k| self.val[k] * x[self.col[k]])
                    .sum()
            })
            .collect()
    }

    /// `x^T A y`.
    pub fn inner(&self, x: &[f64], y: &[f64]) -> f64 {
        self.apply(y).iter().zip(x).map(|(a, b)| a * b).sum()
    }

    /// The block of a tangent's rows and columns below `size` (the
    /// displacement block `K_uu`).
    pub fn leading_block(k: &Tangent, size: usize) -> Self {
        let mut t = Tangent {
            size,
            rows: vec![],
            cols: vec![],
            values: vec![],
        };
        for ((&i, &j), &v) in k.rows.iter().zip(&k.cols).zip(&k.values) {
            if i < size && j < size {
                t.push(i, j, v);
            }
        }
        Self::from_triplets(t)
    }
}

/// `M` over the free displacement dofs of a [`Problem`].
#[derive(Debug, Clone, PartialEq)]
pub struct MassMatrix {
    /// Density (kg/m^3).
    pub density: f64,
    /// The matrix.
    pub matrix: SparseRows,
}

/// `int_V0 N_a N_b 2 pi R dA` of element `e` (unit density).
fn element_mass(mesh: &Mesh, e: usize) -> Result<[[f64; 9]; 9], ShellError> {
    let x = mesh.reference_coordinates(e);
    let mut m = [[0.0; 9]; 9];
    for (xi, wx) in gauss3() {
        for (eta, wy) in gauss3() {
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
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if !(det > 0.0 && r >= 0.0) {
                return Err(ShellError::InvalidElement {
                    element: e,
                    reason: format!("mass matrix: J = {det:e}, R = {r:e} at a Gauss point"),
                });
            }
            let dv = wx * wy * 2.0 * PI * r * det;
            for a in 0..9 {
                for b in 0..9 {
                    m[a][b] += n[a] * n[b] * dv;
                }
            }
        }
    }
    Ok(m)
}

/// Reference volume `int_V0 dV0` of the whole mesh (every element, fixed
/// nodes included: the clamped flange weighs too), m^3.
pub fn reference_volume(mesh: &Mesh) -> Result<f64, ShellError> {
    let mut v = 0.0;
    for e in 0..mesh.elements.len() {
        let m = element_mass(mesh, e)?;
        v += m.iter().flatten().sum::<f64>();
    }
    Ok(v)
}

impl MassMatrix {
    /// The consistent mass of `problem`'s free displacements at `density`.
    pub fn consistent<M>(problem: &Problem<M>, density: f64) -> Result<Self, ShellError>
    where
        M: crate::material::Material,
    {
        if !(density.is_finite() && density > 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "density {density} kg/m^3 must be positive"
            )));
        }
        let n = problem.free_displacements();
        let mesh = &problem.mesh;
        let mut t = Tangent {
            size: n,
            rows: Vec::with_capacity(mesh.elements.len() * 2 * 81),
            cols: Vec::with_capacity(mesh.elements.len() * 2 * 81),
            values: Vec::with_capacity(mesh.elements.len() * 2 * 81),
        };
        for (e, conn) in mesh.elements.iter().enumerate() {
            let m = element_mass(mesh, e)?;
            for comp in 0..2 {
                for a in 0..9 {
                    let Some(i) = problem.equation(conn[a], comp) else {
                        continue;
                    };
                    for b in 0..9 {
                        if let Some(j) = problem.equation(conn[b], comp) {
                            t.push(i, j, density * m[a][b]);
                        }
                    }
                }
            }
        }
        Ok(Self {
            density,
            matrix: SparseRows::from_triplets(t),
        })
    }

    /// Number of free displacement dofs.
    pub fn size(&self) -> usize {
        self.matrix.size
    }

    /// `M x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        self.matrix.apply(x)
    }

    /// `x^T M y`.
    pub fn inner(&self, x: &[f64], y: &[f64]) -> f64 {
        self.matrix.inner(x, y)
    }

    /// Mass that moves with a rigid axial translation of the free nodes
    /// (`1^T M_zz 1`): the free part of the body, kg.
    pub fn axial_mass<M>(&self, problem: &Problem<M>) -> f64
    where
        M: crate::material::Material,
    {
        let mut e = vec![0.0; self.size()];
        for node in 0..problem.mesh.nodes.len() {
            if let Some(i) = problem.equation(node, 1) {
                e[i] = 1.0;
            }
        }
        self.inner(&e, &e)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::material::NeoHookean;
    use crate::mesh::sphere::spherical_shell_quarter;

    #[test]
    fn the_mass_of_a_thick_sphere_is_its_volume_times_density() {
        // quarter meridian of a sphere A = 1, B = 1.5 (half of the solid
        // of revolution above z = 0): nothing fixed in z, so a rigid
        // z-translation carries the whole mass
        let mesh = spherical_shell_quarter(1.0, 1.5, 4, 6).unwrap();
        let exact = 2.0 / 3.0 * PI * (1.5_f64.powi(3) - 1.0);
        let v = reference_volume(&mesh).unwrap();
        assert!((v - exact).abs() < 1e-4 * exact, "{v} vs {exact}");
        let p = Problem::new(mesh, NeoHookean::new(1.0), &[("axis", 0)], "inner").unwrap();
        let m = MassMatrix::consistent(&p, 1200.0).unwrap();
        let axial = m.axial_mass(&p);
        assert!((axial - 1200.0 * v).abs() < 1e-10 * axial);
        // symmetric and positive on random vectors
        let x: Vec<f64> = (0..m.size()).map(|i| (i as f64 * 0.37).sin()).collect();
        let y: Vec<f64> = (0..m.size()).map(|i| (i as f64 * 1.91).cos()).collect();
        assert!((m.inner(&x, &y) - m.inner(&y, &x)).abs() < 1e-12 * m.inner(&x, &x));
        assert!(m.inner(&x, &x) > 0.0);
        assert!(MassMatrix::consistent(&p, -1.0).is_err());
    }
}
