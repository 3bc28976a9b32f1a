//! Figures of double shells (spec section 6, items 3, 4, 5 and 6 for
//! double shells): energy landscapes and the pressure-volume path from the
//! FE analysis of glued, prestressed double shells, and their energy /
//! bistability maps.
//!
//! Geometry: two halves of R = 25.4 mm, S = 20 mm, mu = 83 kPa, the
//! default double-shell mesh (32 x 4 per half, uniform). The study's
//! thicknesses `T_total/R = 0.078, 0.118, 0.158, 0.197, 0.236` at
//! `H/R = 0.59` are the rounded ratios of `H = 15 mm`, `T_total = 2, 3, 4,
//! 5, 6 mm`; those are the values analysed, so that fig5's shell (H = 15,
//! T_half = 2 mm) is fig3's `T_total/R = 0.158` curve.
//!
//! Records: `DIR/records/double_H<H in um>um_Thalf<T in um>um_mesh<..>.json`
//! (one [`DoubleShellAnalysis`] each, shared by fig3 and fig5 and reused
//! when present; a failed analysis is not recorded), `DIR/records/fig4/`
//! and `DIR/records/fig6-double/` (resumable `shellwave map --kind double`
//! folders).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plot::{Figure, Series};
use rayon::prelude::*;
use shell::analysis::{analyse_double, AnalysisParams, DoubleShellAnalysis, LandscapePoint};
use shell::profile::ShellProfile;
use shell::shells::{DoubleShell, DoubleShellParams};

use crate::figures::shell::{map_figure, MapGrid};
use crate::figures::{Detail, Made};
use shell::mesh::shell::ShellMeshParams;

/// `R` of the study's shells (m).
const R: f64 = 0.0254;
/// Rim width `S` (m).
const S: f64 = 0.02;
/// Shear modulus (Pa).
const MU: f64 = 83e3;
/// Dome height of fig3 and fig5 (m): H/R = 0.591.
const H: f64 = 0.015;
/// fig3's thicknesses: (nominal `T_total/R` of the spec, `T_half` in m).
const FIG3_THICKNESSES: [(f64, f64); 5] = [
    (0.078, 1.0e-3),
    (0.118, 1.5e-3),
    (0.158, 2.0e-3),
    (0.197, 2.5e-3),
    (0.236, 3.0e-3),
];
/// fig5's half thickness (m): T_total/R = 0.158.
const FIG5_T_HALF: f64 = 2.0e-3;

fn shell_params(h: f64, t_half: f64, mesh: ShellMeshParams) -> Result<DoubleShellParams> {
    let profile = ShellProfile::new(R, h, t_half, S).with_context(|| {
        format!(
            "double-shell geometry H = {:.2} mm, T_half = {:.2} mm",
            h * 1e3,
            t_half * 1e3
        )
    })?;
    Ok(DoubleShellParams {
        profile,
        shear_modulus: MU,
        mesh,
        ..DoubleShellParams::default()
    })
}

/// The record file of one analysis: keyed on H, T_half (um) and the mesh
/// (R, S and mu are this module's constants).
fn cache_file(records: &Path, p: &DoubleShellParams, along_path: bool) -> PathBuf {
    records.join(format!(
        "double_H{:.0}um_Thalf{:.0}um_mesh{}_{}_h{HARMONICS}{}.json",
        p.profile.height * 1e6,
        p.profile.thickness * 1e6,
        p.mesh.tag(),
        p.material().formulation_tag(),
        if along_path { "p" } else { "s" }
    ))
}

/// The harmonics checked (at the stationary states; along the path too
/// for figure 5).
pub const HARMONICS: usize = 12;

/// A caption clause on the harmonics of the barrier's saddle.
pub fn saddle_text(a: &shell::ShellAnalysis) -> &'static str {
    match a.barrier_saddle_3d {
        Some(true) => ", its saddle a 3D saddle (n <= 12 stable)",
        Some(false) => ", its saddle unstable to n = 1 (not a 3D saddle: the 3D barrier is lower)",
        None => "",
    }
}

/// The analysis of the double shell of half thickness `t_half` and height
/// `h`, from its record when present; otherwise computed (about 45 s) and
/// recorded. Panics of the FE are turned into errors.
fn analysis_for(
    h: f64,
    t_half: f64,
    records: &Path,
    mesh: ShellMeshParams,
    who: &str,
    along_path: bool,
) -> Result<DoubleShellAnalysis> {
    let params = shell_params(h, t_half, mesh)?;
    let file = cache_file(records, &params, along_path);
    crate::figures::recorded(&file, || {
        eprintln!(
            "{who}: FE analysis of the double shell H = {:.1} mm, T_half = {:.2} mm (T_total/R = {:.4})",
            h * 1e3,
            t_half * 1e3,
            2.0 * t_half / R
        );
        crate::catch_panic(|| {
            let mut shell = DoubleShell::new(params)
                .context("cannot set up the double shell (flattening and gluing)")?;
            analyse_double(
                &mut shell,
                &AnalysisParams {
                    classify_path: along_path,
                    harmonics: HARMONICS,
                    harmonics_along_path: along_path,
                    ..AnalysisParams::default()
                },
            )
            .context("the double-shell analysis failed")
        })
    })
}

/// An error for a caption: one line, whitespace runs collapsed, at most
/// about 400 characters.
fn short_error(e: &anyhow::Error) -> String {
    let s = format!("{e:#}")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    if s.chars().count() > 400 {
        format!("{}...", s.chars().take(400).collect::<String>())
    } else {
        s
    }
}

fn mj(x: Option<f64>) -> String {
    match x {
        Some(v) => format!("{:.3} mJ", v * 1e3),
        None => "n/a".into(),
    }
}

/// Item 3: `U(u_pole)` of double shells, H/R = 0.59, five `T_total/R`: the
/// minimum energy path of each (the pressure-loaded path where there is no
/// MEP), energy relative to the stable states against the pole height
/// above the flat configuration.
pub fn fig3(out: &Path, detail: Detail) -> Result<Made> {
    let records = out.join("records");
    let mesh = detail.double_mesh();
    let mut made = Made::default();
    let results: Vec<Result<DoubleShellAnalysis>> = FIG3_THICKNESSES
        .par_iter()
        .map(|&(_, t)| analysis_for(H, t, &records, mesh, "fig3", false))
        .collect();
    let mut fig = Figure::new(
        "Double shells, H/R = 0.59: energy landscapes",
        "pole height above the flat state u_pole + H_d (mm)",
        "U - U_stable (mJ)",
    );
    let mut caption = Vec::new();
    for (i, (&(ratio, t), res)) in FIG3_THICKNESSES.iter().zip(&results).enumerate() {
        let label = format!("T_total/R = {ratio} ({:.0} mm)", 2.0 * t * 1e3);
        let d = match res {
            Ok(d) => d,
            Err(e) => {
                caption.push(format!(
                    "{label}: no curve, the analysis failed ({})",
                    short_error(e)
                ));
                continue;
            }
        };
        let a = &d.analysis;
        let (pts, what): (&[LandscapePoint], &str) = if !a.mep.is_empty() {
            (&a.mep, "MEP")
        } else if !a.landscape.is_empty() {
            (&a.landscape, "pressure-loaded path (no MEP)")
        } else {
            (&[], "no curve: neither an MEP nor a pressure-loaded path")
        };
        if !pts.is_empty() {
            let s = Series::line(
                format!("{label}: {what}"),
                pts.iter()
                    .map(|p| (p.u_pole_m + d.half_travel_m) * 1e3)
                    .collect::<Vec<_>>(),
                pts.iter()
                    .map(|p| (p.energy_j - d.stable_energy_j) * 1e3)
                    .collect::<Vec<_>>(),
            )
            .color(i);
            fig.push(if a.mep.is_empty() { s.dashed() } else { s });
        }
        made.number(
            &format!("T_total={:.0}mm_U_b_J", 2.0 * t * 1e3),
            a.energy_barrier_j,
        );
        made.number(
            &format!("T_total={:.0}mm_H_d_m", 2.0 * t * 1e3),
            d.half_travel_m,
        );
        caption.push(format!(
            "{label}: H_d = {:.2} mm, U_b = {}{}, U_r = {}, U_stable = {:.2} mJ{}{}",
            d.half_travel_m * 1e3,
            mj(a.energy_barrier_j),
            saddle_text(a),
            mj(a.energy_release_j),
            d.stable_energy_j * 1e3,
            if a.bistable { "" } else { ", not bistable" },
            if a.mep.is_empty() {
                format!(" ({what})")
            } else {
                String::new()
            }
        ));
    }
    if fig.series.is_empty() {
        fig = fig.x_range(-20.0, 20.0).y_range(0.0, 1.0);
    }
    let support = results
        .iter()
        .find_map(|r| r.as_ref().ok())
        .map(|d| format!("{}, ", d.analysis.support))
        .unwrap_or_default();
    let fig = fig.caption(format!(
        "FE, {support}R = 25.4 mm, H = 15 mm (H/R = 0.591), S = 20 mm, mu = 83 kPa, T_total = 2-6 mm \
         (two halves of T_total/2), mesh {} per half (uniform); energies relative to the stable \
         states (U_stable: their residual-stress energy). {}.",
        Detail::mesh_text(&mesh),
        caption.join("; ")
    ));
    made.draw(&fig, &out.join("fig3-double-landscapes"))?;
    Ok(made)
}

/// Item 5: `p(dV)` and `u_pole(dV)` of the double shell T_total/R = 0.158
/// (H = 15 mm, T_half = 2 mm) along the path of the experiment, one line
/// per leg, snaps (jumps at fixed volume) dashed.
pub fn fig5(out: &Path, detail: Detail) -> Result<Made> {
    let records = out.join("records");
    let mesh = detail.double_mesh();
    let res = analysis_for(H, FIG5_T_HALF, &records, mesh, "fig5", true);
    let mut made = Made::default();
    if let Ok(d) = &res {
        made.number("H_d_m", d.half_travel_m);
        made.number("p_max_Pa", d.analysis.p_max_pa);
        made.number("p_min_Pa", d.analysis.p_min_pa);
        made.number("U_b_J", d.analysis.energy_barrier_j);
        made.number("U_r_J", d.analysis.energy_release_j);
    }
    let mut pv = Figure::new("Pressure-volume path", "dV (ml)", "p (Pa)");
    let mut uv = Figure::new(
        "Pole height",
        "dV (ml)",
        "pole height above the flat state u_pole + H_d (mm)",
    );
    let caption = match &res {
        Err(e) => {
            pv = pv.x_range(-1.0, 1.0).y_range(-1.0, 1.0);
            uv = uv.x_range(-1.0, 1.0).y_range(-1.0, 1.0);
            format!("No path: the analysis failed ({}).", short_error(e))
        }
        Ok(d) => {
            let a = &d.analysis;
            let h_d = d.half_travel_m;
            let names = [
                "leg 0: deflation",
                "leg 1: inflation",
                "leg 2: back to dV = 0",
            ];
            let nan = f64::NAN;
            for (leg, name) in names.iter().enumerate() {
                let (mut x, mut p, mut u) = (Vec::new(), Vec::new(), Vec::new());
                let mut prev_leg = None;
                for r in a.path.iter() {
                    if r.leg == leg {
                        if r.snap && prev_leg == Some(leg) {
                            // a jump at fixed volume: break the line here
                            x.push(nan);
                            p.push(nan);
                            u.push(nan);
                        }
                        x.push(r.dv_m3 * 1e6);
                        p.push(r.p_pa);
                        u.push((r.u_pole_m + h_d) * 1e3);
                    }
                    prev_leg = Some(r.leg);
                }
                if x.is_empty() {
                    continue;
                }
                pv.push(Series::line(*name, x.clone(), p).color(leg));
                uv.push(Series::line(*name, x, u).color(leg));
            }
            // the snaps: dashed segments from the point before to the point after
            let (mut sx, mut sp, mut su) = (Vec::new(), Vec::new(), Vec::new());
            let mut snaps = Vec::new();
            for w in a.path.windows(2) {
                let (b, c) = (&w[0], &w[1]);
                if !c.snap {
                    continue;
                }
                for r in [b, c] {
                    sx.push(r.dv_m3 * 1e6);
                    sp.push(r.p_pa);
                    su.push((r.u_pole_m + h_d) * 1e3);
                }
                sx.push(nan);
                sp.push(nan);
                su.push(nan);
                snaps.push(format!(
                    "leg {}: dV = {:.2} ml, p {:.0} -> {:.0} Pa, pole {:.2} -> {:.2} mm",
                    c.leg,
                    c.dv_m3 * 1e6,
                    b.p_pa,
                    c.p_pa,
                    (b.u_pole_m + h_d) * 1e3,
                    (c.u_pole_m + h_d) * 1e3
                ));
            }
            if !snaps.is_empty() {
                pv.push(Series::line("snap", sx.clone(), sp).dashed().color(6));
                uv.push(Series::line("snap", sx, su).dashed().color(6));
            }
            // where the path first goes unstable to a global harmonic n >= 1
            let onset = a.first_nonaxisymmetric_instability.map(|o| {
                pv.push(
                    Series::markers(
                        format!("unstable to n = {} from here (3D)", o.n),
                        vec![o.dv_m3 * 1e6],
                        vec![o.p_pa],
                    )
                    .color(3),
                );
                uv.push(
                    Series::markers(
                        format!("unstable to n = {} from here (3D)", o.n),
                        vec![o.dv_m3 * 1e6],
                        vec![(o.u_pole_m + h_d) * 1e3],
                    )
                    .color(3),
                );
                format!(
                    " Harmonics n <= {HARMONICS}: the path goes unstable to the global n = {} mode \
                     (an off-centre dimple) at dV = {:.2} ml, p = {:.0} Pa, on leg {}{}",
                    o.n,
                    o.dv_m3 * 1e6,
                    o.p_pa,
                    o.leg,
                    saddle_text(a)
                        .replace(", its saddle", "; the barrier's saddle")
                )
            });
            pv = pv.hline(0.0, "p = 0");
            uv = uv.hline(0.0, "flat");
            if a.path.is_empty() {
                pv = pv.x_range(-1.0, 1.0).y_range(-1.0, 1.0);
                uv = uv.x_range(-1.0, 1.0).y_range(-1.0, 1.0);
            }
            format!(
                "FE, {}, mesh {} per half (uniform), mu = 83 kPa; volume control, dV = cavity \
                 volume change from the up state. H_d = {:.2} mm, p_max = {}, p_min = {}, U_b = {}, \
                 U_r = {}. {} path points; {}.{}",
                a.support,
                Detail::mesh_text(&mesh),
                h_d * 1e3,
                a.p_max_pa
                    .map(|p| format!("{p:.0} Pa"))
                    .unwrap_or_else(|| "n/a".into()),
                a.p_min_pa
                    .map(|p| format!("{p:.0} Pa"))
                    .unwrap_or_else(|| "n/a".into()),
                mj(a.energy_barrier_j),
                mj(a.energy_release_j),
                a.path.len(),
                if snaps.is_empty() {
                    "no snap".to_string()
                } else {
                    format!("snaps: {}", snaps.join("; "))
                },
                onset.map_or_else(
                    || format!(" Harmonics n <= {HARMONICS}: no global instability on the path."),
                    |t| format!("{t}.")
                )
            )
        }
    };
    let figs = [pv.caption(caption), uv];
    made.draw_grid(
        &figs,
        2,
        Some(
            "p(dV) and u_pole(dV), double shell T_total/R = 0.158 \
             (R = 25.4 mm, H = 15 mm, T_half = 2 mm)",
        ),
        &out.join("fig5-double-p-dv"),
    )?;
    Ok(made)
}

/// Item 4: U_r and the bistable region of double shells over H/R x
/// T_total/R (6 x 6; quick: 2 x 2).
pub fn fig4(out: &Path, detail: Detail) -> Result<Made> {
    map_figure(
        out,
        &format!("fig4{}", detail.suffix()),
        "double",
        MapGrid::Ratio(
            detail.pick("0.39:0.78:6", "0.47:0.7:2"),
            detail.pick("0.078:0.236:6", "0.1:0.2:2"),
        ),
        detail.double_mesh(),
        &["map_release", "map_bistability"],
    )
}

/// Item 6 for double shells: U_b, U_r and bistability over H in [10, 20] mm
/// x T_total in [2, 6] mm (6 x 6; quick: 2 x 2).
pub fn fig6_double(out: &Path, detail: Detail) -> Result<Made> {
    map_figure(
        out,
        &format!("fig6-double{}", detail.suffix()),
        "double",
        MapGrid::Length(
            detail.pick("10mm:20mm:6", "12mm:18mm:2"),
            detail.pick("2mm:6mm:6", "3mm:5mm:2"),
        ),
        detail.double_mesh(),
        &["map_barrier", "map_release", "map_bistability"],
    )
}
