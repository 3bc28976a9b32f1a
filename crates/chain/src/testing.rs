//! Scenario builders shared by tests, benchmarks and examples.

use crate::params::{
    Coupling, Direction, Excitation, Outlet, Scenario, Shell, Solver, Tubes, P_ATM,
};
use landscape::{Landscape, Law, Quartic};
use std::sync::Arc;

/// The analytic stand-in shell: quartic `k_s = 250 N/m`, `H = 15 mm`,
/// `a = 1.1e-3 m^2`.
pub fn standin_quartic() -> Arc<Landscape> {
    let q = Quartic {
        ks: 250.0,
        h: 0.015,
        a: 1.1e-3,
    };
    match Landscape::new(Law::Quartic(q), "quartic:ks=250,h=0.015,a=1.1e-3") {
        Ok(l) => Arc::new(l),
        Err(e) => unreachable!("the stand-in quartic is valid: {e}"),
    }
}

/// The published N-shell array (m = 30 g, beta = 2.5 kg/s, L_t = 28 mm,
/// R = 25.4 mm, tanh drive f = 43.4 1/s, t0 = 0.136 s) on `landscape`.
pub fn published(n: usize, landscape: Arc<Landscape>, direction: Direction) -> Scenario {
    Scenario {
        shells: (0..n)
            .map(|_| Shell {
                landscape: landscape.clone(),
                mass: 0.03,
                damping: 2.5,
            })
            .collect(),
        tubes: Tubes {
            radius: 0.0254,
            length: 0.028,
            p_atm: P_ATM,
            pitch: 0.028,
        },
        coupling: Coupling::Paper,
        outlet: Outlet::Vented,
        direction,
        excitation: Excitation::Tanh { f: 43.4, t0: 0.136 },
        solver: Solver {
            t_end: 1.0,
            ..Solver::default()
        },
        initial: None,
        orientation: Default::default(),
        mass_model: Default::default(),
        drive_table: None,
    }
}
