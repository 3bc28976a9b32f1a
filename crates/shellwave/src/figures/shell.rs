//! Figures of single shells (spec section 6, items 1, 2 and 6): energy
//! landscapes from the FE analysis, and bistability / energy maps.
//!
//! Records: `DIR/records/fig1_T<T in um>.json` (one [`ShellAnalysis`]
//! each, reused when present), `DIR/records/fig2/` and `DIR/records/fig6/`
//! (resumable `shellwave map` folders).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plot::{Figure, Series};
use rayon::prelude::*;
use shell::analysis::ShellAnalysis;
use shell::profile::ShellProfile;
use shell::{analyse_single, AnalysisParams, RimSupport, SingleShell, SingleShellParams};

use crate::commands::map::{self, MapArgs, MapRecord};
use crate::figures::{Detail, Made};
use shell::mesh::shell::ShellMeshParams;

/// `R` of the study's shells (m).
const R: f64 = 0.0254;

fn analysis_for(
    t: f64,
    records: &Path,
    mesh: ShellMeshParams,
    support: RimSupport,
) -> Result<ShellAnalysis> {
    // the default support keeps its old record name (seeded records)
    let tag = match support {
        RimSupport::ClampedRim => String::new(),
        _ => format!("_{}", crate::commands::map::support_tag(support)),
    };
    let params = SingleShellParams {
        profile: ShellProfile::new(R, 0.59 * R, t, 0.02).context("fig1 geometry")?,
        mesh,
        support,
        ..SingleShellParams::default()
    };
    let file = records.join(format!(
        "fig1_T{:.0}um_mesh{}_{}{tag}_h{}s.json",
        t * 1e6,
        mesh.tag(),
        params.material().formulation_tag(),
        crate::figures::double::HARMONICS
    ));
    crate::figures::recorded(&file, || {
        let shell = SingleShell::new(params)?;
        eprintln!(
            "fig1: FE analysis of H/R = 0.59, T/R = {:.4} ({})",
            t / R,
            crate::commands::map::support_tag(support)
        );
        Ok(analyse_single(
            &shell,
            &AnalysisParams {
                classify_path: false,
                harmonics: crate::figures::double::HARMONICS,
                harmonics_along_path: false,
                ..AnalysisParams::default()
            },
        )?)
    })
}

/// One caption clause of figure 1.
fn verdict_text(a: &ShellAnalysis) -> String {
    format!(
        "{} (inverted-state search: {:?}){}",
        if a.bistable {
            "bistable"
        } else {
            "not bistable"
        },
        a.inverted_search,
        match (a.energy_barrier_j, a.energy_release_j) {
            (Some(b), Some(r)) => format!(
                ", U_b = {:.3} mJ{}, U_r = {:.3} mJ",
                b * 1e3,
                crate::figures::double::saddle_text(a),
                r * 1e3
            ),
            (None, Some(r)) => format!(", U_b not found, U_r = {:.3} mJ", r * 1e3),
            _ => String::new(),
        }
    )
}

/// Item 1: `U(u_pole)` of single shells, H/R = 0.59, T/R = 0.0787 and 0.1653.
pub fn fig1(out: &Path, detail: Detail) -> Result<Made> {
    let records = out.join("records");
    let mesh = detail.single_mesh();
    let mut made = Made::default();
    let mut fig = Figure::new(
        "Single shells, H/R = 0.59: energy landscapes",
        "pole displacement u_pole (mm)",
        "U (mJ)",
    );
    let mut caption = Vec::new();
    // the four FE analyses are independent: run them on all cores
    let cases: Vec<(f64, RimSupport)> = [0.0787, 0.1653]
        .into_iter()
        .flat_map(|t| [(t, RimSupport::ClampedRim), (t, RimSupport::RoundedPlates)])
        .collect();
    let mut analyses = cases
        .par_iter()
        .map(|&(t_over_r, support)| analysis_for(t_over_r * R, &records, mesh, support))
        .collect::<Result<Vec<_>>>()?
        .into_iter();
    for (i, t_over_r) in [0.0787, 0.1653].into_iter().enumerate() {
        let (Some(a), Some(b)) = (analyses.next(), analyses.next()) else {
            anyhow::bail!("fig1: an analysis is missing");
        };
        made.number(&format!("T/R={t_over_r}_bistable"), a.bistable);
        made.number(&format!("T/R={t_over_r}_U_b_J"), a.energy_barrier_j);
        made.number(&format!("T/R={t_over_r}_U_r_J"), a.energy_release_j);
        let label = format!("T/R = {t_over_r}");
        let (path, what) = if a.mep.is_empty() {
            (&a.landscape, "pressure-loaded path")
        } else {
            (&a.mep, "minimum energy path")
        };
        if !path.is_empty() {
            fig.push(
                Series::line(
                    format!("{label}: {what}"),
                    path.iter().map(|p| p.u_pole_m * 1e3).collect::<Vec<_>>(),
                    path.iter().map(|p| p.energy_j * 1e3).collect::<Vec<_>>(),
                )
                .color(i),
            );
        } else {
            // no landscape between two minima: the deflated natural branch
            let nat: Vec<_> = a.path.iter().filter(|r| r.leg == 0).collect();
            let why = if a.inverted_search == shell::analysis::InvertedSearch::Failed {
                "inverted state undetermined"
            } else {
                "no inverted state"
            };
            fig.push(
                Series::line(
                    format!("{label}: deflation path ({why})"),
                    nat.iter().map(|r| r.u_pole_m * 1e3).collect::<Vec<_>>(),
                    nat.iter().map(|r| r.energy_j * 1e3).collect::<Vec<_>>(),
                )
                .color(i)
                .dashed(),
            );
        }
        // the clamp corner as smooth contact (docs/fe.md, "The clamp
        // corner"): the verdict that survives refinement
        made.number(
            &format!("T/R={t_over_r}_rounded_plates_bistable"),
            b.bistable,
        );
        made.number(
            &format!("T/R={t_over_r}_rounded_plates_U_b_J"),
            b.energy_barrier_j,
        );
        made.number(
            &format!("T/R={t_over_r}_rounded_plates_U_r_J"),
            b.energy_release_j,
        );
        if !b.mep.is_empty() {
            fig.push(
                Series::line(
                    format!("{label}, rounded plates: minimum energy path"),
                    b.mep.iter().map(|p| p.u_pole_m * 1e3).collect::<Vec<_>>(),
                    b.mep.iter().map(|p| p.energy_j * 1e3).collect::<Vec<_>>(),
                )
                .color(i)
                .dashed(),
            );
        }
        caption.push(format!(
            "T/R = {t_over_r}: {}; with rounded plates (dashed) {}",
            verdict_text(&a),
            verdict_text(&b)
        ));
    }
    let fig = fig.caption(format!(
        "FE, mesh {}; solid: clamped rim (bonded, the default); dashed: rim between plates with \
         rounded edges, frictionless near the hole (--support rounded-plates; with the bonded \
         clamp the T/R = 0.1653 verdict changes with the mesh from 64 x 8 up, with the rounded \
         plates it is bistable on every mesh from 24 x 3 to 112 x 14, docs/fe.md). {}",
        Detail::mesh_text(&mesh),
        caption.join("; ")
    ));
    made.draw(&fig, &out.join("fig1-landscapes"))?;
    Ok(made)
}

/// The grid of a map figure: `(H, T)` ranges as ratios to R or in lengths.
pub(crate) enum MapGrid {
    /// `--h-over-r`, `--t-over-r`.
    Ratio(&'static str, &'static str),
    /// `--h`, `--t`.
    Length(&'static str, &'static str),
}

/// Runs the map of `kind` over `grid` on `mesh` into
/// `DIR/records/NAME` (resumable) and copies its `stems` to
/// `DIR/NAME-STEM.png|svg`; the caption counts the outcomes.
pub(crate) fn map_figure(
    out: &Path,
    name: &str,
    kind: &str,
    grid: MapGrid,
    mesh: ShellMeshParams,
    stems: &[&str],
) -> Result<Made> {
    let dir = out.join("records").join(name);
    let (ratio, length) = match grid {
        MapGrid::Ratio(h, t) => (Some((h, t)), None),
        MapGrid::Length(h, t) => (None, Some((h, t))),
    };
    let records = map::run_records(MapArgs {
        kind: kind.into(),
        h_over_r: ratio.map(|g| g.0.into()),
        t_over_r: ratio.map(|g| g.1.into()),
        h: length.map(|g| g.0.into()),
        t: length.map(|g| g.1.into()),
        r: "25.4mm".into(),
        s: "20mm".into(),
        mu: "83kPa".into(),
        mesh: Some(format!(
            "{},{},{}",
            mesh.n_along, mesh.n_through, mesh.grading
        )),
        support: crate::commands::shell::Support::ClampedRim,
        out: dir.clone(),
        threads: None,
        retry_failed: false,
        harmonics: 0,
        json: false,
    })?;
    let mut made = Made {
        files: copy_maps(&dir, out, name, stems)?,
        ..Made::default()
    };
    let c = map::counts(&records);
    let finite = |f: fn(&MapRecord) -> Option<f64>| -> Vec<f64> {
        records
            .iter()
            .filter_map(f)
            .filter(|v| v.is_finite())
            .collect()
    };
    let range = |v: &[f64]| match (
        v.iter().copied().reduce(f64::min),
        v.iter().copied().reduce(f64::max),
    ) {
        (Some(a), Some(b)) => format!("{a:.3e} to {b:.3e}"),
        _ => "none".into(),
    };
    let ub = finite(|r| r.u_b_norm);
    let ur = finite(|r| r.u_r_norm);
    made.captions.push(format!(
        "{kind} shells, {} points on mesh {} per {}: {} bistable, {} monostable, {} invalid \
         geometry (T >= R^2/(6H)), {} failed; U_b/(mu R H T) {}, U_r/(mu R H T) {} \
         (records/{name}/map.csv).",
        c.total,
        Detail::mesh_text(&mesh),
        if kind == "double" { "half" } else { "shell" },
        c.bistable,
        c.monostable,
        c.invalid_geometry,
        c.failed,
        range(&ub),
        range(&ur),
    ));
    made.number("points", c.total);
    made.number("bistable", c.bistable);
    made.number("monostable", c.monostable);
    made.number("failed", c.failed);
    Ok(made)
}

/// Copies `DIR/STEM.png|svg` of a map run to `OUT/PREFIX-STEM.png|svg`.
fn copy_maps(from: &Path, out: &Path, prefix: &str, stems: &[&str]) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for stem in stems {
        for ext in ["png", "svg"] {
            let src = from.join(format!("{stem}.{ext}"));
            let dst = out.join(format!("{prefix}-{stem}.{ext}"));
            std::fs::copy(&src, &dst)
                .with_context(|| format!("cannot copy {} to {}", src.display(), dst.display()))?;
            files.push(dst);
        }
    }
    Ok(files)
}

/// Item 2: U_r and the monostable/bistable regions over H/R x T/R (8 x 8;
/// quick: 3 x 3).
pub fn fig2(out: &Path, detail: Detail) -> Result<Made> {
    map_figure(
        out,
        &format!("fig2{}", detail.suffix()),
        "single",
        MapGrid::Ratio(
            detail.pick("0.39:0.78:8", "0.39:0.78:3"),
            detail.pick("0.04:0.24:8", "0.04:0.24:3"),
        ),
        detail.single_mesh(),
        &["map_release", "map_bistability"],
    )
}

/// Item 6: U_b/(mu R H T) and U_r/(mu R H T) over H in [10, 20] mm x T in
/// [2, 6] mm (10 x 10; quick: 3 x 3).
pub fn fig6(out: &Path, detail: Detail) -> Result<Made> {
    map_figure(
        out,
        &format!("fig6{}", detail.suffix()),
        "single",
        MapGrid::Length(
            detail.pick("10mm:20mm:10", "10mm:20mm:3"),
            detail.pick("2mm:6mm:10", "2mm:6mm:3"),
        ),
        detail.single_mesh(),
        &["map_barrier", "map_release", "map_bistability"],
    )
}
