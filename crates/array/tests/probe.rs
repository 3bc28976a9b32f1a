#![allow(clippy::unwrap_used)]
use array::{simulate, ArrayParams, FeArray, Observer, Record, RunParams};
use shell::mesh::shell::ShellMeshParams;
use shell::State;

struct Print(usize, Option<State>);
impl Observer for Print {
    fn record(&mut self, r: &Record, _s: &State, sw: usize) -> Result<(), String> {
        self.0 += 1;
        self.1 = Some(_s.clone());
        if self.0 % 50 == 1 {
            eprintln!(
                "t {:.5} h {:.2e} u {:?} p {:?} sw {sw} res {:.3e} W {:.3e}",
                r.t,
                r.h,
                r.u.iter().map(|x| (x * 1e4).round() / 10.0).collect::<Vec<_>>(),
                r.pressure.iter().map(|x| x.round()).collect::<Vec<_>>(),
                r.ledger.residual(),
                r.ledger.input
            );
        }
        Ok(())
    }
}

#[test]
#[ignore]
fn probe_array() {
    let n: usize = std::env::var("N").ok().and_then(|s| s.parse().ok()).unwrap_or(2);
    let t_end: f64 = std::env::var("T").ok().and_then(|s| s.parse().ok()).unwrap_or(0.02);
    let mut params = ArrayParams {
        n,
        ..ArrayParams::default()
    };
    let na: usize = std::env::var("NA").ok().and_then(|s| s.parse().ok()).unwrap_or(16);
    let nt: usize = std::env::var("NT").ok().and_then(|s| s.parse().ok()).unwrap_or(2);
    params.shell.mesh = ShellMeshParams {
        n_along: na,
        n_through: nt,
        ..params.shell.mesh
    };
    if std::env::var("TANH").is_ok() {
        params.excitation = chain::Excitation::Tanh { f: 43.4, t0: 0.136 };
    }
    let t = std::time::Instant::now();
    let a = FeArray::build(params, &Default::default()).unwrap();
    eprintln!("built in {:?}: {} dofs, H_d {:.4} mm, rho {:.1}, omega {:.1}", t.elapsed(), a.problem.unknowns(), a.half_travel * 1e3, a.density, a.shell_omega);
    let mut run = RunParams::study(&a, t_end);
    if let Some(tol) = std::env::var("TOL").ok().and_then(|s| s.parse().ok()) {
        run.dynamics.tolerance = tol;
    }
    if let Some(r) = std::env::var("RHO").ok().and_then(|s| s.parse().ok()) {
        run.dynamics.rho_inf = r;
    }
    let mut pr = Print(0, None);
    let out = simulate(&a, &run, &mut pr).unwrap();
    let st = pr.1.unwrap();
    let mut f = String::new();
    for j in 0..a.params.n {
        for (name, curve) in [("lower", &a.shells[j].lower_face), ("upper", &a.shells[j].upper_face), ("bond", &format!("s{j}/bond"))] {
            for seg in a.problem.mesh.curve(curve) {
                for &nd in seg {
                    let x = a.problem.mesh.nodes[nd];
                    let u = st.displacement[nd];
                    f += &format!("{j},{name},{},{}\n", x[0] + u[0], x[1] + u[1]);
                }
            }
        }
    }
    std::fs::write("/tmp/faces.csv", f).unwrap();
    eprintln!("{}", serde_json_like(&out));
}

fn serde_json_like(o: &array::Outcome) -> String {
    format!("{o:#?}")
}
