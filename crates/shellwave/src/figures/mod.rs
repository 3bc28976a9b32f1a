//! The figure framework: each figure is a function that runs (or reads)
//! result records and draws them; plotting code never computes physics.
//!
//! `shellwave figure NAME --out DIR` writes `DIR/NAME*.png|svg` plus the
//! records behind them (`DIR/records/*.json`).

pub mod chain;

use crate::scenario::ScenarioFile;
use ::chain::ChainResult;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Names and one-line descriptions of the figures.
pub const FIGURES: &[(&str, &str)] = &[
    (
        "fig8",
        "u_pole,j(t) of every shell: N = 10 forward and backward, N = 12 forward; 10-25 psi pulses forward and backward",
    ),
    (
        "fig9",
        "wave velocity versus shell index: N = 10 (left and right launch), N = 12, 172 kPa, L_t = 22 mm",
    ),
];

/// Run built-in scenarios in parallel (with a progress bar) with a time
/// series on a fine grid; records are written to `out/records/`.
pub fn run_scenarios(names: &[&str], out: &Path) -> Result<Vec<ChainResult>> {
    let rec_dir = out.join("records");
    std::fs::create_dir_all(&rec_dir)
        .with_context(|| format!("cannot create {}", rec_dir.display()))?;
    let bar = ProgressBar::new(names.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_prefix("scenarios");
    let results: Vec<Result<ChainResult>> = names
        .par_iter()
        .map(|name| {
            let file = ScenarioFile::load(name)?;
            let mut sc = file.build()?;
            if sc.solver.dt_out.is_none() {
                sc.solver.dt_out = Some(sc.solver.t_end / 1500.0);
            }
            let r = ::chain::simulate(&sc).with_context(|| format!("scenario {name}"))?;
            crate::output::write_json(&r, &rec_dir.join(format!("{name}.json")))?;
            bar.inc(1);
            bar.set_message(name.to_string());
            Ok(r)
        })
        .collect();
    bar.finish_and_clear();
    results.into_iter().collect()
}

fn rendered(paths: Vec<PathBuf>, all: &mut Vec<PathBuf>) {
    all.extend(paths);
}

/// Draw one figure by name; returns the files written.
pub fn make(name: &str, out: &Path) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    match name {
        "fig8" => {
            let names = [
                "n10-forward",
                "n10-backward",
                "n12-forward",
                "p10psi-forward",
                "p10psi-backward",
                "p15psi-forward",
                "p15psi-backward",
                "p20psi-forward",
                "p20psi-backward",
                "p25psi-forward",
                "p25psi-backward",
            ];
            let results = run_scenarios(&names, out)?;
            for (name, r) in names.iter().zip(&results) {
                let title = format!("{name}: pole displacement u_j(t)/H{}", stand_in_note(r));
                if let Some(w) = chain::waterfall(r, &title, &chain::special_shells(r)) {
                    rendered(
                        plot::render_waterfall(&w, &out.join(format!("fig8-{name}")))?,
                        &mut files,
                    );
                }
            }
        }
        "fig9" => {
            let names = [
                "n10-forward",
                "n10-backward",
                "n12-forward",
                "n10-172kpa",
                "n10-lt22",
            ];
            let results = run_scenarios(&names, out)?;
            let runs: Vec<(String, &ChainResult)> = names
                .iter()
                .map(|s| s.to_string())
                .zip(results.iter())
                .collect();
            let note = results.first().map(stand_in_note).unwrap_or_default();
            let fig = chain::velocity(&runs, &format!("Wave velocity along the array{note}"));
            rendered(plot::render(&fig, &out.join("fig9-velocity"))?, &mut files);
        }
        other => bail!(
            "unknown figure '{other}' (known: {})",
            FIGURES.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
        ),
    }
    Ok(files)
}

/// " (analytic stand-in landscape)" when the run used one.
pub fn stand_in_note(r: &ChainResult) -> String {
    if r.stand_in {
        " (analytic stand-in landscape)".into()
    } else {
        String::new()
    }
}
