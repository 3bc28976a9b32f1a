//! Finite elements.
//!
//! [`q9p1`]: axisymmetric 9-node quadratic displacement with discontinuous
//! linear pressure (inf-sup stable, free of volumetric locking; spec section 2).

pub mod harmonic;
pub mod q9p1;
pub mod quadrature;
pub mod shape;

pub use q9p1::{evaluate, ElementOutput, DISPLACEMENT_DOFS, PRESSURE_DOFS};

/// A distorted, curved Q9 element for the elements' checks; `r0` shifts it
/// radially (0: touching the axis).
pub(crate) fn distorted_element(r0: f64) -> [[f64; 2]; 9] {
    let mut x = [[0.0; 2]; 9];
    for j in 0..3 {
        for i in 0..3 {
            let (s, t) = (i as f64 * 0.5, j as f64 * 0.5);
            let bump = 0.04 * (s * (1.0 - s)) * (1.0 + t);
            x[i + 3 * j] = [
                r0 + s * (1.0 + 0.2 * t) + 0.1 * t * s,
                t * 0.9 + 0.15 * s + bump,
            ];
        }
    }
    x
}

/// Smooth nodal displacements of [`distorted_element`] for the elements'
/// checks (`u_r = 0` on the axis nodes when `on_axis`).
pub(crate) fn distorted_displacements(on_axis: bool) -> [[f64; 2]; 9] {
    let mut u = [[0.0; 2]; 9];
    for (a, ua) in u.iter_mut().enumerate() {
        let s = a as f64;
        *ua = [0.05 * (0.7 * s).sin(), -0.04 * (1.3 * s).cos()];
        if on_axis && a % 3 == 0 {
            ua[0] = 0.0;
        }
    }
    u
}
