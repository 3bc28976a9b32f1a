//! Where is the mode that stalls the deflation of the up state?
use shell::continuation::snap::{trace_volume_legs, SnapPathParams};
use shell::element::q9p1::PRESSURE_DOFS;
use shell::shells::{DoubleShell, DoubleShellParams};
use shell::solver::NewtonParams;
use shell::stability::{restricted_eigen, scaled_dense_tangent};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut params = DoubleShellParams::default();
    params.mesh.n_along = std::env::args().nth(1).map_or(Ok(48), |a| a.parse())?;
    params.mesh.n_through = std::env::args().nth(2).map_or(Ok(4), |a| a.parse())?;
    let mut d = DoubleShell::new(params)?;
    let (up, _, _) = d.stable_states(&NewtonParams::default())?;
    let v0 = d.problem.cavity_volume(&up);
    let mut sp = SnapPathParams::for_scales(v0, 0.015);
    sp.land_snaps = false;
    let path = trace_volume_legs(&d.problem, &up, &[-0.6 * v0], &sp, |s| {
        d.pole_displacement(s)
    })?;
    let last = path.states.last().ok_or("no states")?;
    let pt = path.points.last().ok_or("no pts")?;
    println!(
        "stall at dV {:.4} ml p {:.1}",
        pt.volume_change * 1e6,
        pt.pressure
    );
    let p = &d.problem;
    let a = scaled_dense_tangent(p, last, p.cavity_volume(last))?;
    let n = a.nrows();
    let (values, modes) = restricted_eigen(&a, PRESSURE_DOFS * p.mesh.elements.len() + 1)?;
    let _ = n;
    let mut node_of = vec![(0, 0); p.free_displacements()];
    for nd in 0..p.mesh.nodes.len() {
        for k in 0..2 {
            if let Some(e) = p.equation(nd, k) {
                node_of[e] = (nd, k);
            }
        }
    }
    for c in 0..3 {
        let mut best: Vec<(f64, usize)> = (0..p.free_displacements())
            .map(|i| (modes[(i, c)].abs(), i))
            .collect();
        best.sort_by(|x, y| y.0.total_cmp(&x.0));
        print!("mode {c} lambda {:.3e}:", values[c]);
        for &(amp, i) in best.iter().take(5) {
            let (nd, k) = node_of[i];
            let x = p.mesh.nodes[nd];
            let u = last.displacement[nd];
            print!(
                " n{nd} c{k} flat ({:.2},{:.2}) now ({:.2},{:.2}) {:.2};",
                x[0] * 1e3,
                x[1] * 1e3,
                (x[0] + u[0]) * 1e3,
                (x[1] + u[1]) * 1e3,
                amp
            );
        }
        println!();
    }
    Ok(())
}
