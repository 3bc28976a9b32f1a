//! Figures of single shells (spec section 6, items 1, 2 and 6): energy
//! landscapes from the FE analysis, and bistability / energy maps.
//!
//! Records: `DIR/records/fig1_T<T in um>.json` (one [`ShellAnalysis`]
//! each, reused when present), `DIR/records/fig2/` and `DIR/records/fig6/`
//! (resumable `shellwave map` folders).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plot::{render, Figure, Series};
use shell::analysis::ShellAnalysis;
use shell::profile::ShellProfile;
use shell::{analyse_single, AnalysisParams, SingleShell, SingleShellParams};

use crate::commands::map::{self, MapArgs};

/// `R` of the study's shells (m).
const R: f64 = 0.0254;

fn analysis_for(t: f64, records: &Path) -> Result<ShellAnalysis> {
    let file = records.join(format!("fig1_T{:.0}um.json", t * 1e6));
    if let Ok(text) = std::fs::read_to_string(&file) {
        if let Ok(a) = serde_json::from_str::<ShellAnalysis>(&text) {
            return Ok(a);
        }
    }
    let profile = ShellProfile::new(R, 0.59 * R, t, 0.02).context("fig1 geometry")?;
    let shell = SingleShell::new(SingleShellParams {
        profile,
        ..SingleShellParams::default()
    })?;
    eprintln!("fig1: FE analysis of H/R = 0.59, T/R = {:.4}", t / R);
    let a = analyse_single(
        &shell,
        &AnalysisParams {
            classify_path: false,
            ..AnalysisParams::default()
        },
    )?;
    std::fs::create_dir_all(records)?;
    crate::output::write_json(&a, &file)?;
    Ok(a)
}

/// Item 1: `U(u_pole)` of single shells, H/R = 0.59, T/R = 0.0787 and 0.1653.
pub fn fig1(out: &Path) -> Result<Vec<PathBuf>> {
    let records = out.join("records");
    let mut fig = Figure::new(
        "Single shells, H/R = 0.59: energy landscapes",
        "pole displacement u_pole (mm)",
        "U (mJ)",
    );
    let mut caption = Vec::new();
    for (i, t_over_r) in [0.0787, 0.1653].into_iter().enumerate() {
        let a = analysis_for(t_over_r * R, &records)?;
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
        caption.push(format!(
            "T/R = {t_over_r}: {} (inverted-state search: {:?}){}",
            if a.bistable {
                "bistable"
            } else {
                "not bistable"
            },
            a.inverted_search,
            match (a.energy_barrier_j, a.energy_release_j) {
                (Some(b), Some(r)) => format!(", U_b = {:.3} mJ, U_r = {:.3} mJ", b * 1e3, r * 1e3),
                _ => String::new(),
            }
        ));
    }
    let fig = fig.caption(format!(
        "FE, clamped rim, mesh 32x4. {}",
        caption.join("; ")
    ));
    Ok(render(&fig, &out.join("fig1-landscapes"))?)
}

/// The grid of a map figure: `(H, T)` ranges as ratios to R or in lengths.
pub(crate) enum MapGrid {
    /// `--h-over-r`, `--t-over-r`.
    Ratio(&'static str, &'static str),
    /// `--h`, `--t`.
    Length(&'static str, &'static str),
}

/// Runs the map of `kind` over `grid` into `DIR/records/NAME` (resumable)
/// and copies its `stems` to `DIR/NAME-STEM.png|svg`.
pub(crate) fn map_figure(
    out: &Path,
    name: &str,
    kind: &str,
    grid: MapGrid,
    stems: &[&str],
) -> Result<Vec<PathBuf>> {
    let dir = out.join("records").join(name);
    let (ratio, length) = match grid {
        MapGrid::Ratio(h, t) => (Some((h, t)), None),
        MapGrid::Length(h, t) => (None, Some((h, t))),
    };
    map::run(MapArgs {
        kind: kind.into(),
        h_over_r: ratio.map(|g| g.0.into()),
        t_over_r: ratio.map(|g| g.1.into()),
        h: length.map(|g| g.0.into()),
        t: length.map(|g| g.1.into()),
        r: "25.4mm".into(),
        s: "20mm".into(),
        mu: "83kPa".into(),
        mesh: None,
        out: dir.clone(),
        threads: None,
        retry_failed: false,
        json: false,
    })?;
    copy_maps(&dir, out, name, stems)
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

/// Item 2: U_r and the monostable/bistable regions over H/R x T/R (8 x 8).
pub fn fig2(out: &Path) -> Result<Vec<PathBuf>> {
    map_figure(
        out,
        "fig2",
        "single",
        MapGrid::Ratio("0.39:0.78:8", "0.04:0.24:8"),
        &["map_release", "map_bistability"],
    )
}

/// Item 6: U_b/(mu R H T) and U_r/(mu R H T) over H in [10, 20] mm x T in
/// [2, 6] mm (10 x 10).
pub fn fig6(out: &Path) -> Result<Vec<PathBuf>> {
    map_figure(
        out,
        "fig6",
        "single",
        MapGrid::Length("10mm:20mm:10", "2mm:6mm:10"),
        &["map_barrier", "map_release", "map_bistability"],
    )
}
