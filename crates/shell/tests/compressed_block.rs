//! The element against the continuum's surface instability: a block with a
//! free top surface, compressed equibiaxially (as the inverted half's pole
//! surface is), is stable in the continuum down to the stretch 0.666 (Biot).
//! The plain Q9/P1 mixed element goes unstable at 0.84 on every mesh (a
//! spurious mode of the dilatation its pressure basis leaves free); with the
//! dilatation penalty (`NeoHookean::new`) it is stable at 0.70 and unstable
//! at 0.60: the penalty removes the spurious modes without stiffening the
//! physical one away.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::mesh::block::{compressed_block, Compression};
use shell::solver::{newton, NewtonParams};
use shell::stability::{
    restricted_eigen, scaled_dense_tangent, state_stability, state_stability_dense,
};
use shell::{NeoHookean, Problem};

/// The block `nx x ny` (aspect `L/D = 2`, as `examples/biot_block.rs`)
/// compressed by `lambda` and solved under pressure control at `P = 0`;
/// `None` where Newton finds no equilibrium (only where the tangent is
/// singular: at a threshold itself).
fn solved_block(
    material: NeoHookean,
    kind: Compression,
    nx: usize,
    ny: usize,
    lambda: f64,
) -> Option<(Problem<NeoHookean>, shell::State)> {
    let (mesh, fixed) = compressed_block(kind, nx, ny, 0.01, 0.005, lambda);
    let problem = Problem::new(mesh, material, &fixed, "top")
        .unwrap()
        .with_pressure_control();
    let (state, _, _) = newton(
        &problem,
        &problem.reference_state(),
        0.0,
        &NewtonParams::default(),
    )
    .ok()?;
    Some((problem, state))
}

/// Smallest eigenvalue of the constrained tangent of a solved block.
fn smallest_of(problem: &Problem<NeoHookean>, state: &shell::State) -> f64 {
    let a = scaled_dense_tangent(problem, state, 0.0).unwrap();
    let m = shell::element::PRESSURE_DOFS * problem.mesh.elements.len() + 1;
    restricted_eigen(&a, m).unwrap().0[0]
}

fn block(material: NeoHookean, lambda: f64) -> (Problem<NeoHookean>, shell::State) {
    let (problem, state) = solved_block(material, Compression::Equibiaxial, 6, 3, lambda).unwrap();
    // the homogeneous state is the equilibrium: the pole surface's stress-free
    // top, p = mu / lambda^4
    let p = state.element_pressure[0][0];
    assert!((p / (83e3 / lambda.powi(4)) - 1.0).abs() < 1e-8, "p = {p}");
    (problem, state)
}

fn smallest_eigenvalue(material: NeoHookean, lambda: f64) -> f64 {
    let (problem, state) = block(material, lambda);
    smallest_of(&problem, &state)
}

#[test]
fn pressure_control_counts_the_pinned_multiplier_as_no_constraint() {
    // under pressure control the last unknown is pinned, not a constraint:
    // sparse and dense agree, and the controlled counts are the free ones
    for (material, lambda, spurious) in [
        (NeoHookean::new(83e3), 0.80, false),
        (NeoHookean::without_penalty(83e3), 0.80, true),
    ] {
        let (problem, state) = block(material, lambda);
        let sparse = state_stability(&problem, &state, 0.0).unwrap();
        let dense = state_stability_dense(&problem, &state, 0.0).unwrap();
        assert_eq!(sparse, dense);
        assert_eq!(sparse.controlled, sparse.free);
        assert_eq!(
            sparse.free.negative > 0,
            spurious,
            "{material:?}: {sparse:?}"
        );
        assert_eq!(sparse.free.zero, 0);
    }
}

#[test]
fn plain_mixed_element_has_spurious_modes_in_compression() {
    assert!(smallest_eigenvalue(NeoHookean::without_penalty(83e3), 0.95) > 0.0);
    assert!(smallest_eigenvalue(NeoHookean::without_penalty(83e3), 0.80) < 0.0);
}

#[test]
fn penalised_element_is_stable_to_the_continuum_threshold() {
    assert!(smallest_eigenvalue(NeoHookean::new(83e3), 0.80) > 0.0);
    assert!(smallest_eigenvalue(NeoHookean::new(83e3), 0.70) > 0.0);
    assert!(smallest_eigenvalue(NeoHookean::new(83e3), 0.60) < 0.0);
}

/// Smallest eigenvalue for either compression on an `nx x ny` mesh;
/// `None` where Newton finds no equilibrium.
fn smallest_eigenvalue_of(
    material: NeoHookean,
    kind: Compression,
    nx: usize,
    ny: usize,
    lambda: f64,
) -> Option<f64> {
    let (problem, state) = solved_block(material, kind, nx, ny, lambda)?;
    Some(smallest_of(&problem, &state))
}

/// The stretch at which the smallest eigenvalue changes sign, bisected in
/// `[0.5, 0.95]` (stable at the top, unstable at the bottom) to 1e-4, or
/// the stretch where Newton meets the singular tangent on the way.
fn threshold(material: NeoHookean, kind: Compression, nx: usize, ny: usize) -> f64 {
    let (mut lo, mut hi) = (0.5, 0.95);
    assert!(smallest_eigenvalue_of(material, kind, nx, ny, hi).unwrap() > 0.0);
    assert!(smallest_eigenvalue_of(material, kind, nx, ny, lo).unwrap() < 0.0);
    while hi - lo > 1e-4 {
        let mid = 0.5 * (lo + hi);
        match smallest_eigenvalue_of(material, kind, nx, ny, mid) {
            Some(e) if e > 0.0 => hi = mid,
            Some(_) => lo = mid,
            None => return mid,
        }
    }
    0.5 * (lo + hi)
}

/// The thresholds of docs/fe.md ("Spurious modes in compression"), as
/// values: the first stretch with a negative eigenvalue for the plain and
/// the penalised element, equibiaxial and plane strain, against the
/// continuum's 0.666 and 0.544 (Biot). The plain element's equibiaxial
/// threshold is the same on every mesh (a mode of the element, not of the
/// solid); the penalised element's lies within 0.03 of the continuum's.
#[test]
fn thresholds_of_the_plain_and_the_penalised_element() {
    let (plain, penalised) = (NeoHookean::without_penalty(83e3), NeoHookean::new(83e3));
    let cases = [
        (
            "plain, equibiaxial 6x3",
            plain,
            Compression::Equibiaxial,
            6,
            3,
            0.8454,
        ),
        (
            "plain, equibiaxial 8x4",
            plain,
            Compression::Equibiaxial,
            8,
            4,
            0.8454,
        ),
        (
            "plain, plane strain 8x4",
            plain,
            Compression::PlaneStrain,
            8,
            4,
            0.7637,
        ),
        (
            "penalised, equibiaxial 8x4",
            penalised,
            Compression::Equibiaxial,
            8,
            4,
            0.6503,
        ),
        (
            "penalised, plane strain 8x4",
            penalised,
            Compression::PlaneStrain,
            8,
            4,
            0.5246,
        ),
    ];
    let mut failed = Vec::new();
    for (name, material, kind, nx, ny, expected) in cases {
        let t = threshold(material, kind, nx, ny);
        println!("{name}: first negative eigenvalue at lambda = {t:.4} (pinned {expected})");
        if (t - expected).abs() > 1e-3 {
            failed.push(format!("{name}: {t:.4}, expected {expected}"));
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}
