//! The tanh-driven shell with a second degree of freedom (issue 20): its
//! swept volume `X(s, p)` from a drive table, solved with the pressure of
//! the tube it compresses.
#![allow(clippy::unwrap_used)]

use chain::testing::{published, standin_quartic};
use chain::{simulate, Coupling, Direction};
use landscape::DriveTable;
use std::sync::Arc;

/// A drive table on the stand-in's travel `2 H` with `X = a s - c p s / (2 H)`
/// (`c = 0`: the 1-DOF shell's `dV = a u`), at pressures -4 to 12 kPa.
fn table(c: f64) -> Arc<DriveTable> {
    table_over(c, 4000.0)
}

/// The same at the pressures `-dp, 0, dp, 2 dp, 3 dp`.
fn table_over(c: f64, dp: f64) -> Arc<DriveTable> {
    let (a, h) = (1.1e-3, 0.015);
    let mut text = String::from("s_m,p_Pa,dV_m3\n");
    for k in 0..5 {
        let p = dp * k as f64 - dp;
        for i in 0..=40 {
            let s = 2.0 * h * i as f64 / 40.0;
            text.push_str(&format!(
                "{s:e},{p:e},{:e}\n",
                a * s - c * p * s / (2.0 * h)
            ));
        }
    }
    Arc::new(DriveTable::from_csv_str(&text, "test drive").unwrap())
}

/// A drive table that ignores the pressure and repeats the landscape's
/// `dV(u)` gives the 1-DOF run, forward and backward.
#[test]
fn a_pressure_blind_drive_table_is_the_one_dof_shell() {
    for direction in [Direction::Forward, Direction::Backward] {
        let mut sc = published(4, standin_quartic(), direction);
        sc.coupling = Coupling::Work;
        sc.solver.t_end = 0.3;
        let plain = simulate(&sc).unwrap();
        sc.drive_table = Some(table(0.0));
        let driven = simulate(&sc).unwrap();
        for (a, b) in plain.final_u_m.iter().zip(&driven.final_u_m) {
            assert!((a - b).abs() < 1e-9, "{direction:?}: {a} vs {b}");
        }
        assert_eq!(plain.switched, driven.switched);
        assert_eq!(driven.drive_table.as_deref(), Some("test drive"));
    }
}

/// A compliant driven shell sweeps less into the tube it compresses, so
/// its neighbour arrives later; the energy ledger (drive work `p dX/dt`)
/// closes, and closer at a tighter tolerance.
#[test]
fn a_compliant_driven_shell_pushes_less_and_the_ledger_closes() {
    let mut sc = published(4, standin_quartic(), Direction::Forward);
    sc.coupling = Coupling::Work;
    sc.solver.t_end = 0.3;
    sc.drive_table = Some(table(0.0));
    let stiff = simulate(&sc).unwrap();
    // 2 ml less at 4 kPa at the end of the travel
    sc.drive_table = Some(table(5e-10));
    let soft = simulate(&sc).unwrap();
    // the stand-in carries the wave either way: the neighbour arrives later
    let (t_stiff, t_soft) = (
        stiff.arrival_times_s[1].unwrap(),
        soft.arrival_times_s[1].unwrap(),
    );
    assert!(t_soft > t_stiff + 1e-4, "{t_soft} vs {t_stiff}");
    let mut errors = Vec::new();
    for rtol in [1e-8, 1e-11] {
        sc.solver.rtol = rtol;
        let r = simulate(&sc).unwrap();
        errors.push(r.energy.balance_error.abs());
    }
    assert!(errors[0] < 1e-5, "{errors:?}");
    assert!(errors[1] < errors[0], "{errors:?}");
}

/// A drive table needs the tanh drive.
#[test]
fn a_drive_table_without_the_tanh_drive_is_refused() {
    let mut sc = published(4, standin_quartic(), Direction::Forward);
    sc.excitation = chain::Excitation::Pressure {
        dp: 1e4,
        start: 0.0,
        duration: 0.1,
    };
    sc.drive_table = Some(table(0.0));
    let e = simulate(&sc).unwrap_err().to_string();
    assert!(e.contains("drive table"), "{e}");
}

/// A tube pressure beyond the table's pressures is reported (the table is
/// extrapolated there), and one inside is not.
#[test]
fn a_pressure_beyond_the_drive_table_is_reported() {
    let mut sc = published(4, standin_quartic(), Direction::Forward);
    sc.coupling = Coupling::Work;
    sc.solver.t_end = 0.3;
    sc.drive_table = Some(table_over(0.0, 1e5));
    let inside = simulate(&sc).unwrap();
    assert_eq!(inside.max_outside_drive_pa, 0.0);
    assert!(!inside.warnings.iter().any(|w| w.contains("drive table")));
    sc.drive_table = Some(table_over(0.0, 100.0));
    let outside = simulate(&sc).unwrap();
    assert!(outside.max_outside_drive_pa > 0.0);
    assert!(
        outside
            .warnings
            .iter()
            .any(|w| w.contains("left its drive table's range")),
        "{:?}",
        outside.warnings
    );
    // a pressure-blind table extrapolates exactly: the motion is the same
    for (a, b) in inside.final_u_m.iter().zip(&outside.final_u_m) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
}
