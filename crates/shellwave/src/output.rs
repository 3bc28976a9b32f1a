//! Writing result records to files (CSV, JSON). Nothing here computes
//! physics.

use anyhow::{Context, Result};
use chain::ChainResult;
use std::path::Path;

fn opt(x: Option<f64>) -> String {
    x.map(|v| format!("{v:.12e}")).unwrap_or_default()
}

/// `arrivals.csv`: one row per shell.
pub fn write_arrivals(r: &ChainResult, path: &Path) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    w.write_record([
        "shell",
        "arrival_time_s",
        "velocity_to_next_shells_per_s",
        "velocity_to_next_m_per_s",
        "switched",
        "final_u_m",
        "half_travel_m",
    ])?;
    for j in 0..r.n {
        w.write_record([
            (j + 1).to_string(),
            opt(r.arrival_times_s[j]),
            opt(r.velocity_shells_per_s.get(j).copied().flatten()),
            opt(r.velocity_m_per_s.get(j).copied().flatten()),
            r.switched_flags[j].to_string(),
            format!("{:.12e}", r.final_u_m[j]),
            format!("{:.12e}", r.half_travel_m[j]),
        ])?;
    }
    w.flush()?;
    Ok(())
}

/// `energy.csv`: the energy budget over time.
pub fn write_energy(r: &ChainResult, path: &Path) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    for rec in &r.energy_history {
        w.serialize(rec)?;
    }
    w.flush()?;
    Ok(())
}

/// `series.csv`: `t_s, u_1_m, ..., u_N_m` on the output grid.
pub fn write_series(r: &ChainResult, path: &Path) -> Result<()> {
    let Some(s) = &r.series else { return Ok(()) };
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut header = vec!["t_s".to_string()];
    header.extend((1..=r.n).map(|j| format!("u_{j}_m")));
    w.write_record(&header)?;
    for (k, t) in s.t.iter().enumerate() {
        let mut row = vec![format!("{t:.9e}")];
        row.extend(s.u.iter().map(|u| format!("{:.9e}", u[k])));
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}

/// Write a serialisable value as pretty JSON.
pub fn write_json<T: serde::Serialize>(value: &T, path: &Path) -> Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}
