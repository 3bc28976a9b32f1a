//! `shellwave sweep`: a grid of array runs over any of the chain flags, in
//! parallel, resumable (each finished point is appended to
//! `DIR/sweep.csv` at once; a re-run computes only the missing points).
//!
//! ```text
//! shellwave sweep --set f=10,20,40 --set beta=0:0.2:5 --n 100 --out out/sweep
//! ```
//! `--set NAME=V1,V2,...` (values with units) or `NAME=LO:HI:COUNT` (a
//! linear range, numbers in SI or with one unit on both ends).

use crate::scenario::{Overrides, ScenarioFile, DEFAULT};
use crate::sweep::{self, SweepRecord};
use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Arguments of `shellwave sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// scenario file or built-in scenario (default: n10-forward)
    #[arg(long, short = 's')]
    pub scenario: Option<String>,
    #[command(flatten)]
    pub overrides: Overrides,
    /// a swept parameter: NAME=V1,V2,... or NAME=LO:HI:COUNT (COUNT evenly
    /// spaced points from LO to HI, not a step: f=10:40:4 is 10, 20, 30,
    /// 40; also lin:LO:HI:COUNT, and log:LO:HI:COUNT for geometric
    /// spacing) (repeatable)
    #[arg(long = "set", required = true)]
    pub set: Vec<String>,
    /// output folder (sweep.csv, sweep.summary.json)
    #[arg(long)]
    pub out: PathBuf,
}

/// One point of a user sweep.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// `NAME=VALUE;...`
    pub key: String,
    /// shells that ended switched
    pub switched: usize,
    /// shells reached in order from the launch end
    pub arrived_in_order: usize,
    /// arrival of the first integrated shell, s
    pub first_arrival_s: Option<f64>,
    /// last arrival, s
    pub last_arrival_s: Option<f64>,
    /// mean speed over the shells reached, shells/s
    pub mean_velocity_shells_per_s: Option<f64>,
    /// drive work, J
    pub input_J: f64,
    /// dissipated, J
    pub dissipated_J: f64,
    /// RHS calls
    pub rhs_evaluations: usize,
    /// integration time, s
    pub wall_s: f64,
}

impl SweepRecord for SweepPoint {
    fn key(&self) -> String {
        self.key.clone()
    }
}

/// Most points of a sweep grid (all axes together).
const MAX_POINTS: usize = 100_000;

const NAMES: &[&str] = &[
    "n",
    "m",
    "beta",
    "lt",
    "r",
    "pitch",
    "f",
    "t0",
    "dp",
    "pulse",
    "pulse_start",
    "t_end",
];

fn values(spec: &str) -> Result<(String, Vec<String>)> {
    let (name, vals) = spec
        .split_once('=')
        .with_context(|| format!("--set '{spec}': expected NAME=V1,V2 or NAME=LO:HI:COUNT"))?;
    let name = name.trim().replace('-', "_");
    if !NAMES.contains(&name.as_str()) {
        bail!(
            "--set '{spec}': cannot sweep '{name}' (one of: {})",
            NAMES.join(", ")
        );
    }
    // `lin:LO:HI:COUNT` is the plain form said out loud; `log:` spaces the
    // points geometrically (LO and HI of one sign)
    let (log, vals) = match vals.trim().split_once(':') {
        Some(("lin", rest)) => (false, rest),
        Some(("log", rest)) => (true, rest),
        _ => (false, vals),
    };
    let parts: Vec<&str> = vals.split(':').collect();
    if log && parts.len() != 3 {
        bail!("--set '{spec}': log: needs LO:HI:COUNT (e.g. beta=log:0.1kg/s:10kg/s:5)");
    }
    let list: Vec<String> = if parts.len() == 3 {
        let split = |s: &str| -> (f64, String) {
            let t = s.trim();
            let end = t
                .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E')))
                .unwrap_or(t.len());
            (t[..end].parse().unwrap_or(f64::NAN), t[end..].to_string())
        };
        let (lo, unit) = split(parts[0]);
        let (hi, unit_hi) = split(parts[1]);
        let count: usize = parts[2]
            .trim()
            .parse()
            .with_context(|| format!("--set '{spec}': COUNT must be a whole number"))?;
        if !(lo.is_finite() && hi.is_finite()) || count < 1 {
            bail!("--set '{spec}': LO:HI:COUNT needs two numbers and COUNT >= 1");
        }
        if count > MAX_POINTS {
            bail!("--set '{spec}': COUNT {count} is more than {MAX_POINTS} points");
        }
        if !unit.trim().is_empty() && !unit_hi.trim().is_empty() && unit.trim() != unit_hi.trim() {
            bail!(
                "--set '{spec}': LO and HI are in different units ('{}', '{}'): use one",
                unit.trim(),
                unit_hi.trim()
            );
        }
        let unit = if unit.is_empty() { unit_hi } else { unit };
        if log && (lo * hi <= 0.0 || (lo * hi).is_nan()) {
            bail!("--set '{spec}': log: needs LO and HI of one sign, neither zero");
        }
        (0..count)
            .map(|i| {
                let x = if count == 1 {
                    lo
                } else if log {
                    lo * (hi / lo).powf(i as f64 / (count - 1) as f64)
                } else {
                    lo + (hi - lo) * i as f64 / (count - 1) as f64
                };
                format!("{x}{unit}")
            })
            .collect()
    } else {
        vals.split(',')
            .map(|v| v.trim().to_string())
            .filter(|v| !v.is_empty())
            .collect()
    };
    if list.is_empty() {
        bail!("--set '{spec}': no values");
    }
    Ok((name, list))
}

fn apply(o: &mut Overrides, name: &str, v: &str) -> Result<()> {
    let s = Some(v.to_string());
    match name {
        "n" => {
            o.n = Some(
                v.parse()
                    .with_context(|| format!("n = '{v}' is not a whole number"))?,
            )
        }
        "m" => o.m = s,
        "beta" => o.beta = s,
        "lt" => o.lt = s,
        "r" => o.r = s,
        "pitch" => o.pitch = s,
        "f" => o.f = s,
        "t0" => o.t0 = s,
        "dp" => o.dp = s,
        "pulse" => o.pulse = s,
        "pulse_start" => o.pulse_start = s,
        "t_end" => o.t_end = s,
        other => bail!("cannot sweep '{other}'"),
    }
    Ok(())
}

/// Run the command.
pub fn run(args: SweepArgs) -> Result<()> {
    let axes: Vec<(String, Vec<String>)> =
        args.set.iter().map(|s| values(s)).collect::<Result<_>>()?;
    // refuse a grid too large to hold before building it
    let size = axes
        .iter()
        .try_fold(1usize, |acc, (_, v)| acc.checked_mul(v.len()))
        .filter(|&p| p <= MAX_POINTS);
    if size.is_none() {
        bail!(
            "--set: the grid of {} axes ({}) has more than {MAX_POINTS} points",
            axes.len(),
            axes.iter()
                .map(|(n, v)| format!("{n}: {}", v.len()))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    // the full grid, as lists of (name, value)
    let mut grid: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for (name, vals) in &axes {
        grid = grid
            .into_iter()
            .flat_map(|p| {
                vals.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push((name.clone(), v.clone()));
                    q
                })
            })
            .collect();
    }
    let name = args.scenario.clone().unwrap_or_else(|| DEFAULT.to_string());
    let base = ScenarioFile::load(&name)?;
    // check every point builds before running any
    let mut scenarios = Vec::with_capacity(grid.len());
    for p in &grid {
        let mut o = args.overrides.clone();
        for (n, v) in p {
            apply(&mut o, n, v)?;
        }
        let mut f = base.clone();
        f.apply(&o)?;
        let key = p
            .iter()
            .map(|(n, v)| format!("{n}={v}"))
            .collect::<Vec<_>>()
            .join(";");
        let mut sc = f.build().with_context(|| format!("sweep point {key}"))?;
        sc.solver.energy = true;
        scenarios.push((key, sc));
    }
    let file = args.out.join("sweep.csv");
    let (recs, info) = sweep::run(
        &scenarios,
        &file,
        |(k, _)| k.clone(),
        |(key, sc)| {
            let r = chain::simulate(sc).with_context(|| format!("sweep point {key}"))?;
            let arrivals: Vec<f64> = r.arrival_times_s.iter().flatten().copied().collect();
            let first = arrivals.iter().copied().reduce(f64::min);
            let last = arrivals.iter().copied().reduce(f64::max);
            let mean_v = match (first, last) {
                (Some(a), Some(b)) if b > a && r.arrived_in_order > 1 => {
                    Some((r.arrived_in_order - 1) as f64 / (b - a))
                }
                _ => None,
            };
            Ok(SweepPoint {
                key: key.clone(),
                switched: r.switched,
                arrived_in_order: r.arrived_in_order,
                first_arrival_s: first,
                last_arrival_s: last,
                mean_velocity_shells_per_s: mean_v,
                input_J: r.energy.input_j,
                dissipated_J: r.energy.dissipated_j,
                rhs_evaluations: r.stats.rhs_evaluations,
                wall_s: r.stats.wall_s,
            })
        },
        "sweep",
    )?;
    crate::output::write_json(
        &serde_json::json!({ "scenario": name, "axes": axes, "sweep": info, "points": recs }),
        &args.out.join("sweep.summary.json"),
    )?;
    println!(
        "{} points: {} computed, {} reused, {} failed -> {}",
        info.total,
        info.computed,
        info.reused,
        info.failed.len(),
        file.display()
    );
    for (k, e) in &info.failed {
        eprintln!("failed: {k}: {e}");
    }
    if !info.failed.is_empty() {
        bail!(
            "{} sweep points failed (the others are saved)",
            info.failed.len()
        );
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_count_points_and_log_is_geometric() {
        let (name, v) = values("f=10:40:4").unwrap();
        assert_eq!(name, "f");
        assert_eq!(v, ["10", "20", "30", "40"]);
        assert_eq!(values("f=lin:10:40:4").unwrap().1, v);
        let (_, g) = values("beta=log:0.1kg/s:10kg/s:3").unwrap();
        assert_eq!(g, ["0.1kg/s", "1kg/s", "10kg/s"]);
        let e = values("beta=log:0:1:3").unwrap_err().to_string();
        assert!(e.contains("one sign"), "{e}");
        assert!(values("beta=log:1,2").is_err());
    }
}
