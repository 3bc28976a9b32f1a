//! Figure of the tunable shell (spec section 6, item 7): the p-dV path of
//! its outer cavity at pre-fills of cavity 2 of 0, 10 and 20 ml, and the
//! landscapes they bias.
//!
//! The stack is [`TunableShellParams::default`] (the array's double shell
//! in the stiffer rubber between two caps, docs/fe.md "Tunable shells");
//! quick detail is a smoke run: the three pre-fills on 16 x 2 per half for
//! `D` and 16 x 2 caps (the filled stacks take 28 and 33 s there; before
//! the contact law was smoothed at touch-down their water injection
//! stalled on these meshes), and no minimum energy path (the landscape
//! panel then shows the pressure-loaded path).
//!
//! Records: `DIR/records/tunable_fill<ul>ul_mesh<..>_cap<..>_k<kappa>_c<delta>.json` (one
//! [`TunableShellAnalysis`] each, reused when present; `shellwave
//! reproduce` seeds the full ones from `data/fe/tunable/`).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plot::{Figure, Series};
use rayon::prelude::*;
use shell::analysis::{analyse_tunable, AnalysisParams, TunableShellAnalysis};
use shell::shells::{TunableShell, TunableShellParams};
use shell::NoObserver;

use crate::figures::{Detail, Made};

/// Pre-fills of cavity 2 (m^3).
pub const FIG7_PREFILLS: [f64; 3] = [0.0, 10e-6, 20e-6];

/// The stack of fig7 at `detail` with `prefill2` in cavity 2.
pub fn fig7_params(detail: Detail, prefill2: f64) -> TunableShellParams {
    let mut p = TunableShellParams::default();
    p.double.mesh = detail.double_mesh();
    if detail == Detail::Quick {
        // the double-shell quick mesh (12 x 2) gives the empty stack a path
        // at zero pressure over the whole travel: 16 x 2 here
        p.double.mesh.n_along = 16;
        p.cap_mesh.n_along = 16;
    }
    p.prefill = [0.0, prefill2];
    p
}

/// The record file of one analysis (keyed on the pre-fill and both meshes).
pub fn record_file(records: &Path, p: &TunableShellParams) -> PathBuf {
    // the element and the contact law are part of the name (the records
    // of the plain element and the unsmoothed contact carried neither)
    records.join(format!(
        "tunable_fill{:.0}ul_mesh{}_cap{}_{}_c{}.json",
        p.prefill[1] * 1e9,
        p.double.mesh.tag(),
        p.cap_mesh.tag(),
        shell::formulation_tag_for(p.double.dilatation_penalty),
        shell::shells::tunable::CONTACT_SMOOTHING
    ))
}

/// The analysis of `params`, from its record when present; otherwise
/// computed (about 6 minutes on the full meshes) and recorded.
pub fn analysis_for(
    records: &Path,
    params: TunableShellParams,
    detail: Detail,
) -> Result<TunableShellAnalysis> {
    let file = record_file(records, &params);
    crate::figures::recorded(&file, || {
        eprintln!(
            "fig7: FE analysis of the tunable shell with {:.0} ml in cavity 2",
            params.prefill[1] * 1e6
        );
        crate::catch_panic(|| {
            let mut shell = TunableShell::new(params).context("cannot set up the tunable shell")?;
            analyse_tunable(
                &mut shell,
                &AnalysisParams {
                    classify_path: false,
                    mep: detail == Detail::Full,
                    ..AnalysisParams::default()
                },
                &NoObserver,
            )
            .context("the tunable-shell analysis failed")
        })
    })
}

fn pa(x: Option<f64>) -> String {
    x.map_or("n/a".into(), |v| format!("{v:.0} Pa"))
}

fn mj(x: Option<f64>) -> String {
    x.map_or("n/a".into(), |v| format!("{:.1} mJ", v * 1e3))
}

/// Item 7 (module doc).
pub fn fig7(out: &Path, detail: Detail) -> Result<Made> {
    let records = out.join("records");
    let results: Vec<(f64, Result<TunableShellAnalysis>)> = FIG7_PREFILLS
        .par_iter()
        .map(|&w| (w, analysis_for(&records, fig7_params(detail, w), detail)))
        .collect();
    let mut made = Made::default();
    let mut pv = Figure::new(
        "Tunable shell: pressure-volume path of the outer cavity",
        "dV (ml)",
        "p (Pa)",
    );
    let mut land = Figure::new(
        match detail {
            Detail::Full => "Energy landscape (minimum energy path)",
            Detail::Quick => "Energy landscape (pressure-loaded path, snaps bridged)",
        },
        "double shell's pole displacement u (mm)",
        "U - U(natural) (mJ)",
    );
    let mut lines = Vec::new();
    let mut bridged = Vec::new();
    let mut any = false;
    let mut any_land = false;
    for (k, (w, res)) in results.iter().enumerate() {
        let ml = w * 1e6;
        match res {
            Err(e) => lines.push(format!("{ml:.0} ml: no result ({e:#})")),
            Ok(t) => {
                let a = &t.analysis;
                any |= !a.path.is_empty();
                let (x, p): (Vec<f64>, Vec<f64>) =
                    a.path.iter().map(|r| (r.dv_m3 * 1e6, r.p_pa)).unzip();
                if x.iter().any(|v| v.is_finite()) {
                    pv.push(Series::line(format!("{ml:.0} ml in cavity 2"), x, p).color(k));
                }
                let e0 = a.stationary.first().map_or(0.0, |s| s.energy_j);
                let curve = if a.mep.is_empty() {
                    &a.landscape
                } else {
                    &a.mep
                };
                let (u, e): (Vec<f64>, Vec<f64>) = curve
                    .iter()
                    .map(|q| (q.u_pole_m * 1e3, (q.energy_j - e0) * 1e3))
                    .unzip();
                if u.iter().any(|x| x.is_finite()) {
                    land.push(Series::line(format!("{ml:.0} ml"), u, e).color(k));
                    any_land = true;
                }
                if a.notes.iter().any(|n| n.starts_with("MEP descent failed")) {
                    bridged.push(format!("{ml:.0} ml"));
                }
                let key = format!("{ml:.0}ml");
                made.number(&format!("p_max_Pa_{key}"), a.p_max_pa);
                made.number(&format!("p_min_Pa_{key}"), a.p_min_pa);
                made.number(&format!("U_b_J_{key}"), a.energy_barrier_j);
                made.number(&format!("U_r_J_{key}"), a.energy_release_j);
                made.number(&format!("contact_Pa_{key}"), t.max_contact_pressure_pa);
                lines.push(format!(
                    "{ml:.0} ml: p_i,max = {}, p_d,min = {}, U_b = {}, U_r = {}, cavity 2 at {:.0} \
                     Pa in the natural state{}",
                    pa(a.p_max_pa),
                    pa(a.p_min_pa),
                    mj(a.energy_barrier_j),
                    mj(a.energy_release_j),
                    t.natural_cavity_pressures_pa[1],
                    if t.max_contact_pressure_pa > 0.0 {
                        format!(
                            ", double shell and a cap in contact (up to {:.0} Pa)",
                            t.max_contact_pressure_pa
                        )
                    } else {
                        String::new()
                    }
                ));
            }
        }
    }
    if !any {
        pv = pv.x_range(-1.0, 1.0).y_range(-1.0, 1.0);
    }
    if !any_land {
        land = land.x_range(-1.0, 1.0).y_range(-1.0, 1.0);
    }
    let p0 = TunableShellParams::default();
    pv = pv.hline(0.0, "p = 0").caption(format!(
        "FE, double shell (2 x R 25.4, H 15, T 2, S 20 mm, mu {:.0} kPa, mesh {} per half) \
         between caps (H {:.0}, T {:.0} mm, mu {:.0} kPa); cavities sealed with air at the flat \
         state, water injected into cavity 2 (on the side of the natural state). dV: the outer \
         cavity (under the lower cap), from the natural state; the inverted state is reached by \
         deflation. Axisymmetric only: the harmonic stability checks do not include the \
         surface contacts yet. {}.",
        p0.double.shear_modulus * 1e-3,
        Detail::mesh_text(&fig7_params(detail, 0.0).double.mesh),
        p0.cap.height * 1e3,
        p0.cap.thickness * 1e3,
        p0.cap_shear_modulus * 1e-3,
        lines.join("; ")
    ));
    land = land.hline(0.0, "natural state").caption(format!(
        "U(inverted) < U(natural) with water in cavity 2: the inversion releases energy (the \
         water pushes against the natural state). {}",
        if detail == Detail::Quick {
            "Quick: no minimum energy path is computed.".to_string()
        } else if bridged.is_empty() {
            "Every minimum energy path descended from its saddle to both minima.".to_string()
        } else {
            format!(
                "At {}: one half of the minimum energy path did not descend from the saddle \
                 (the relaxation's step collapsed); that half is drawn as a straight line.",
                bridged.join(", ")
            )
        }
    ));
    made.draw_grid(
        &[pv, land],
        2,
        Some(match detail {
            Detail::Full => "Tunable shell at pre-fills of 0, 10 and 20 ml",
            Detail::Quick => "Tunable shell at pre-fills of 0, 10 and 20 ml (quick)",
        }),
        &out.join("fig7-tunable"),
    )?;
    Ok(made)
}
