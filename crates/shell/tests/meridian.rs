//! Single shells on a user's meridian ([`shell::profile::MeridianTable`],
//! [`shell::SingleShell::with_meridian`]): the sampled cubic gives the
//! built-in mesh node for node, and the analysis on it the built-in
//! numbers; another dome's mesh lies on its curve and encloses its volume.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::Arc;

use approx::assert_relative_eq;
use shell::mesh::shell::{names, ShellMeshParams};
use shell::profile::{CosineDome, InnerCurve, MeridianTable};
use shell::{analyse_single, AnalysisParams, SingleShell, SingleShellParams};

fn params(n_along: usize, n_through: usize) -> SingleShellParams {
    SingleShellParams {
        mesh: ShellMeshParams {
            n_along,
            n_through,
            ..ShellMeshParams::default()
        },
        ..SingleShellParams::default()
    }
}

#[test]
fn the_sampled_cubic_gives_the_built_in_mesh() {
    let p = params(16, 2);
    let table = Arc::new(MeridianTable::sampled(&p.profile, 9).unwrap());
    let a = SingleShell::new(p).unwrap();
    let b = SingleShell::with_meridian(p, table).unwrap();
    assert_eq!(a.problem.mesh.nodes.len(), b.problem.mesh.nodes.len());
    for (x, y) in a.problem.mesh.nodes.iter().zip(&b.problem.mesh.nodes) {
        assert!(
            (x[0] - y[0]).abs() < 1e-14 && (x[1] - y[1]).abs() < 1e-14,
            "{x:?} vs {y:?}"
        );
    }
    assert_relative_eq!(
        b.thickness_limit(),
        a.thickness_limit(),
        max_relative = 1e-12
    );
}

#[test]
fn a_cosine_dome_is_meshed_on_its_curve_and_encloses_its_volume() {
    let p = params(24, 2);
    let cosine = CosineDome {
        radius: p.profile.radius,
        height: p.profile.height,
    };
    let errors: Vec<f64> = [12, 24]
        .into_iter()
        .map(|n| {
            let table = Arc::new(MeridianTable::sampled(&cosine, n).unwrap());
            let s = SingleShell::with_meridian(p, table).unwrap();
            let mesh = &s.problem.mesh;
            mesh.node_set(names::INNER)
                .iter()
                .map(|&k| {
                    let [r, z] = mesh.nodes[k];
                    (z - cosine.height(r)).abs()
                })
                .fold(0.0, f64::max)
        })
        .collect();
    // the spline error falls at fourth order in the point spacing
    assert!(
        errors[1] < 2e-8,
        "inner nodes off the curve by {errors:?} m"
    );
    assert!(errors[0] / errors[1] > 10.0, "{errors:?}");
    // the enclosed volume: int_0^R 2 pi r h dr = pi H R^2 (1/2 - 2/pi^2)
    let table = Arc::new(MeridianTable::sampled(&cosine, 24).unwrap());
    let s = SingleShell::with_meridian(p, table).unwrap();
    let v = s.problem.cavity_volume(&s.problem.reference_state());
    let (r, h) = (p.profile.radius, p.profile.height);
    let exact = std::f64::consts::PI * h * r * r * (0.5 - 2.0 / std::f64::consts::PI.powi(2));
    assert_relative_eq!(v, exact, max_relative = 2e-4);
    // too thick for the cosine's foot curvature 2 R^2 / (pi^2 H)
    let limit = 2.0 * r * r / (std::f64::consts::PI.powi(2) * h);
    let mut thick = p;
    thick.profile.thickness = 1.02 * limit;
    let table = Arc::new(MeridianTable::sampled(&cosine, 24).unwrap());
    let e = SingleShell::with_meridian(thick, table).unwrap_err();
    assert!(e.to_string().contains("self-intersects"), "{e}");
}

/// The analysis on the sampled cubic is the built-in analysis.
#[test]
fn the_analysis_on_the_sampled_cubic_reproduces_the_built_in_shell() {
    let p = params(12, 2);
    let quick = AnalysisParams {
        mep: false,
        classify_path: false,
        ..AnalysisParams::default()
    };
    let a = analyse_single(&SingleShell::new(p).unwrap(), &quick).unwrap();
    let table = Arc::new(MeridianTable::sampled(&p.profile, 6).unwrap());
    let b = analyse_single(&SingleShell::with_meridian(p, table).unwrap(), &quick).unwrap();
    assert_eq!(a.bistable, b.bistable);
    let (ua, ub) = (a.energy_release_j.unwrap(), b.energy_release_j.unwrap());
    assert_relative_eq!(ua, ub, max_relative = 1e-9);
    assert_relative_eq!(
        a.p_min_pa.unwrap(),
        b.p_min_pa.unwrap(),
        max_relative = 1e-9
    );
}
