//! The search for the inverted state of a single shell
//! ([`shell::analysis::find_inverted_state`], step 1 of
//! [`shell::analyse_single`]): a definite verdict for thin and thick
//! shells, and the thickness continuation that handles thick shells
//! reproduces the direct relaxation where both work. Coarse meshes
//! (16 x 2); the default-mesh cases are `#[ignore]`d (release: seconds).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use shell::analysis::{
    find_inverted_state, inverted_state_by_thickness, InvertedSearch, InvertedStateSearch,
};
use shell::mesh::shell::ShellMeshParams;
use shell::profile::ShellProfile;
use shell::{AnalysisParams, RimSupport, SingleShell, SingleShellParams};

fn shell(h_mm: f64, t_mm: f64, n_along: usize, n_through: usize) -> SingleShell {
    SingleShell::new(SingleShellParams {
        profile: ShellProfile::new(25.4e-3, h_mm * 1e-3, t_mm * 1e-3, 20e-3).unwrap(),
        mesh: ShellMeshParams {
            n_along,
            n_through,
            ..ShellMeshParams::default()
        },
        ..SingleShellParams::default()
    })
    .unwrap()
}

fn with_support(
    h_mm: f64,
    t_mm: f64,
    n_along: usize,
    n_through: usize,
    support: RimSupport,
) -> SingleShell {
    let s = shell(h_mm, t_mm, n_along, n_through);
    s.rebuilt(SingleShellParams {
        support,
        ..s.params
    })
    .unwrap()
}

#[test]
fn thin_shell_relaxes_directly_from_the_mirrored_shape() {
    let s = shell(15.0, 2.0, 16, 2);
    let r = find_inverted_state(&s, &AnalysisParams::default());
    assert_eq!(r.verdict, InvertedSearch::Found, "{:?}", r.notes);
    assert!(r.thickness_continuation.is_none());
    let w = s.pole_displacement(r.state.as_ref().unwrap());
    assert!(w < -1.8 * 15e-3, "pole {w:e}");
}

#[test]
fn thickness_continuation_reproduces_the_direct_relaxation() {
    let s = shell(15.0, 2.6, 16, 2);
    let p = AnalysisParams::default();
    let direct = find_inverted_state(&s, &p);
    assert_eq!(direct.verdict, InvertedSearch::Found, "{:?}", direct.notes);
    assert!(direct.thickness_continuation.is_none());
    let cont = inverted_state_by_thickness(&s, &p);
    assert_eq!(cont.verdict, InvertedSearch::Found, "{:?}", cont.notes);
    let (t0, t_end) = cont.thickness_continuation.unwrap();
    assert!(
        t0 < 0.7 * 2.6e-3 && (t_end - 2.6e-3).abs() < 1e-12,
        "{t0:e} {t_end:e}"
    );
    let (a, b) = (direct.state.unwrap(), cont.state.unwrap());
    let (wa, wb) = (s.pole_displacement(&a), s.pole_displacement(&b));
    let v = |st: &shell::State| s.problem.cavity_volume(st);
    let e = |st: &shell::State| s.problem.evaluate(st, v(st), false).unwrap().energy;
    println!("pole {wa:e} vs {wb:e}, U {:e} vs {:e}", e(&a), e(&b));
    assert!((wa - wb).abs() < 1e-6, "pole {wa:e} vs {wb:e}");
    assert!((e(&a) - e(&b)).abs() < 1e-6 * e(&a));
}

#[test]
fn thick_shell_ends_at_a_fold_in_the_thickness() {
    // H = 20 mm, T = 5 mm: the mirrored shape does not relax (an element
    // at the clamp corner inverts); the inverted state of thinner shells
    // folds before T
    let s = shell(20.0, 5.0, 16, 2);
    let r = find_inverted_state(&s, &AnalysisParams::default());
    assert_eq!(r.verdict, InvertedSearch::BranchFolds, "{:?}", r.notes);
    assert!(r.state.is_none());
    let (t0, t_end) = r.thickness_continuation.unwrap();
    assert!(t0 < t_end && t_end < 5e-3, "{t0:e} {t_end:e}");
    assert!(
        r.notes.iter().any(|n| n.contains("ends at T")),
        "{:?}",
        r.notes
    );
}

#[test]
fn shallow_thick_shell_returns_to_the_natural_state() {
    let s = shell(10.0, 6.0, 16, 2);
    let r = find_inverted_state(&s, &AnalysisParams::default());
    assert_eq!(
        r.verdict,
        InvertedSearch::ReturnedToNatural,
        "{:?}",
        r.notes
    );
    assert!(r.state.is_none());
}

/// The clamp-corner verdicts of docs/fe.md ("The clamp corner", with the
/// dilatation penalty) for the bonded clamp, H = 15 mm, T = 4.2 mm
/// (T/R = 0.1653), on the meshes the docs cite: a regression pin of the
/// verdict and the fold thickness (their printed digits), and two
/// properties: a fold is not a collapsed element (the notes say where the
/// branch ends and that it lies at the clamp corner), and the fold rises
/// under refinement (it sits just below 4.2 mm on every mesh up to 80 x 10).
fn bonded_corner(n_along: usize, n_through: usize) -> InvertedStateSearch {
    let s = shell(15.0, 4.2, n_along, n_through);
    let r = find_inverted_state(&s, &AnalysisParams::default());
    println!(
        "{n_along}x{n_through}: {:?} {:?} {:?}",
        r.verdict, r.thickness_continuation, r.notes
    );
    r
}

/// 32 x 4 (the default mesh): monostable, the mirrored shape relaxes back
/// to the natural state.
#[test]
#[ignore = "release, 10 s: default mesh"]
fn bonded_clamp_thick_shell_is_monostable_on_the_default_mesh() {
    let r = bonded_corner(32, 4);
    assert_eq!(
        r.verdict,
        InvertedSearch::ReturnedToNatural,
        "{:?}",
        r.notes
    );
    assert!(r.state.is_none());
}

/// 64 x 8: the inverted branch folds at T = 4.165 mm, no element collapsed.
#[test]
#[ignore = "release, 40 s: 48 x 6 and 64 x 8 meshes"]
fn bonded_clamp_thick_shell_folds_just_below_4_2_mm_rising_under_refinement() {
    let mut folds = Vec::new();
    for ((na, nt), expected) in [((48, 6), 4.143e-3), ((64, 8), 4.165e-3)] {
        let r = bonded_corner(na, nt);
        assert_eq!(
            r.verdict,
            InvertedSearch::BranchFolds,
            "{na}x{nt}: {:?}",
            r.notes
        );
        assert!(r.state.is_none());
        let t_end = r.thickness_continuation.unwrap().1;
        assert!((t_end - expected).abs() < 0.001e-3, "{na}x{nt}: {t_end:e}");
        assert!(
            !r.notes.iter().any(|n| n.contains("collapses"))
                && r.notes.iter().any(|n| n.contains("at a fold")),
            "{na}x{nt}: {:?}",
            r.notes
        );
        folds.push(t_end);
    }
    assert!(folds[1] > folds[0], "{folds:?}");
}

/// The clamp corner as smooth contact (`RimSupport::RoundedPlates`): the
/// inverted state of H = 15 mm, T = 4.2 mm (T/R = 0.165) exists on every
/// mesh from 24 x 3 to 112 x 14 (docs/fe.md, "The clamp corner"); here
/// 32 x 4, 48 x 6 and 64 x 8, its pole converging (-28.714, -28.568,
/// -28.486 mm: the differences fall from 0.146 to 0.082 mm), and the
/// rounded edges penetrated by at most 1e-5 m.
#[test]
#[ignore = "three meshes up to 64 x 8, about 20 s in release"]
fn rounded_plates_keep_the_thick_shell_bistable_under_refinement() {
    let p = AnalysisParams::default();
    let mut poles = Vec::new();
    for (na, nt) in [(32, 4), (48, 6), (64, 8)] {
        let s = with_support(15.0, 4.2, na, nt, RimSupport::RoundedPlates);
        let r = find_inverted_state(&s, &p);
        assert_eq!(r.verdict, InvertedSearch::Found, "{na}x{nt}: {:?}", r.notes);
        let st = r.state.as_ref().unwrap();
        let pen = s.problem.plate_penetration(st);
        assert!(pen < 1e-5, "{na}x{nt}: {pen:e}");
        poles.push(s.pole_displacement(st));
    }
    println!("poles {poles:?}");
    let (d1, d2) = ((poles[1] - poles[0]).abs(), (poles[2] - poles[1]).abs());
    assert!(d2 < 0.7 * d1 && d1 < 2e-4, "{poles:?}");
}

#[test]
fn rounded_plates_find_the_inverted_state_of_a_thin_shell() {
    let s = with_support(15.0, 2.0, 16, 2, RimSupport::RoundedPlates);
    let r = find_inverted_state(&s, &AnalysisParams::default());
    assert_eq!(r.verdict, InvertedSearch::Found, "{:?}", r.notes);
    let st = r.state.as_ref().unwrap();
    assert!(s.pole_displacement(st) < -1.8 * 15e-3);
    assert!(s.problem.plate_penetration(st) < 1e-5);
}
