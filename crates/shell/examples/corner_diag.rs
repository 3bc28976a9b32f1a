//! Diagnostic: the inverted state of a single shell near its clamp corner
//! (docs/fe.md, "Known gaps"). Searches it (`find_inverted_state`, with
//! the thickness continuation for thick shells), prints the verdict and
//! notes, the deformed inner and outer surface nodes of the outer fifth of
//! the dome (`ALL=1`: every node), and the deepest penetration of the
//! clamping plates (the contact's rounded plates, and the sharp plates
//! `r > R, z < 0` or `z > T`).
//!
//! `[PLATES=1] cargo run --release -p shell --example corner_diag -- H_mm T_mm N_ALONG N_THROUGH`
//! (`PLATES=1`: `RimSupport::ClampedRimPlates`; `ROUNDED=1`: `RimSupport::RoundedPlates`).
#![allow(clippy::unwrap_used, clippy::expect_used)]
use shell::analysis::find_inverted_state;
use shell::mesh::shell::{names, ShellMeshParams};
use shell::profile::ShellProfile;
use shell::{AnalysisParams, SingleShell, SingleShellParams};

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (h, t) = (a[0] * 1e-3, a[1] * 1e-3);
    let s = SingleShell::new(SingleShellParams {
        profile: ShellProfile::new(25.4e-3, h, t, 20e-3).unwrap(),
        mesh: ShellMeshParams {
            n_along: a[2] as usize,
            n_through: a[3] as usize,
            ..ShellMeshParams::default()
        },
        support: if std::env::var("ROUNDED").is_ok() {
            shell::RimSupport::RoundedPlates
        } else if std::env::var("PLATES").is_ok() {
            shell::RimSupport::ClampedRimPlates
        } else {
            shell::RimSupport::ClampedRim
        },
        ..SingleShellParams::default()
    })
    .unwrap();
    let r = find_inverted_state(&s, &AnalysisParams::default());
    println!(
        "{:?} {:?} {:?}",
        r.verdict, r.thickness_continuation, r.notes
    );
    let Some(st) = r.state else { return };
    let mesh = &s.problem.mesh;
    let big_r = 25.4e-3;
    for set in [names::INNER, names::OUTER] {
        let mut worst = (0.0f64, 0usize);
        for &n in mesh.node_set(set) {
            let x = mesh.nodes[n];
            let u = st.displacement[n];
            let (rr, zz) = (x[0] + u[0], x[1] + u[1]);
            if std::env::var("ALL").is_ok() || (x[0] > 0.8 * big_r && x[0] <= big_r + 1e-12) {
                println!(
                    "{set} node {n} X=({:.3},{:.3}) x=({:.4},{:.4}) mm",
                    x[0] * 1e3,
                    x[1] * 1e3,
                    rr * 1e3,
                    zz * 1e3
                );
            }
            if rr > big_r && (zz < 0.0 || zz > t) {
                let pen = (rr - big_r).min(if zz < 0.0 { -zz } else { zz - t });
                if pen > worst.0 {
                    worst = (pen, n);
                }
            }
        }
        println!("plates: {:.3e}", s.problem.plate_penetration(&st));
        println!(
            "{set}: worst plate penetration {:.4e} m at node {}",
            worst.0, worst.1
        );
    }
}
