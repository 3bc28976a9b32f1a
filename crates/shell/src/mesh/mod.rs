//! Meshes of the meridional (R, Z) half-plane, `R >= 0`, made of Q9 elements.
//!
//! Element connectivity follows [`crate::element::shape`]: local node
//! `i + 3 j` at parent `(i - 1, j - 1)`; the parent orientation must give a
//! positive Jacobian `d(R, Z)/d(xi, eta)`.

pub mod shell;
pub mod sphere;

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Nodes, Q9 connectivity, named node sets and named boundary curves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mesh {
    /// Reference coordinates `(R, Z)` of the nodes.
    pub nodes: Vec<[f64; 2]>,
    /// Q9 connectivity.
    pub elements: Vec<[usize; 9]>,
    /// Named node sets (e.g. `"axis"`, `"symmetry"`, `"inner"`).
    pub node_sets: BTreeMap<String, Vec<usize>>,
    /// Named boundary curves as ordered 3-node (quadratic) segments.
    pub curves: BTreeMap<String, Vec<[usize; 3]>>,
}

impl Mesh {
    /// Node set by name (empty if absent).
    pub fn node_set(&self, name: &str) -> &[usize] {
        self.node_sets.get(name).map_or(&[], |v| v.as_slice())
    }

    /// Boundary curve by name (empty if absent).
    pub fn curve(&self, name: &str) -> &[[usize; 3]] {
        self.curves.get(name).map_or(&[], |v| v.as_slice())
    }

    /// Largest coordinate extent, a length scale for tolerances.
    pub fn length_scale(&self) -> f64 {
        self.nodes
            .iter()
            .flat_map(|x| x.iter())
            .fold(0.0_f64, |m, v| m.max(v.abs()))
            .max(f64::MIN_POSITIVE)
    }
}
