//! `shellwave verify`: the verification cases of spec section 7 (thick
//! sphere against its closed form through the pressure maximum, observed
//! mesh-convergence rates, finite-difference checks of material, element
//! and assembly, patch test, quadratic Newton convergence), printed as a
//! table; fails when any case exceeds its tolerance.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use shell::verification::{run_report, VerificationCase, VerificationReport};

use crate::output::write_json;

/// Arguments of `shellwave verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// coarser meshes (a few seconds)
    #[arg(long)]
    pub quick: bool,
    /// print one JSON object (table and details) on stdout instead of the table
    #[arg(long)]
    pub json: bool,
    /// also write verify.json and verify.csv into this directory (created if missing)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

fn fmt_value(v: f64) -> String {
    if v.is_nan() {
        "-".into()
    } else if v != 0.0 && (v.abs() < 1e-2 || v.abs() >= 1e4) {
        format!("{v:.2e}")
    } else {
        format!("{v:.3}")
    }
}

fn fmt_tolerance(c: &VerificationCase) -> String {
    format!("{} {}", c.bound.symbol(), fmt_value(c.tolerance))
}

fn fmt_rate(c: &VerificationCase) -> String {
    c.rate.map_or_else(String::new, |r| format!("{r:.2}"))
}

fn fmt_result(c: &VerificationCase) -> &'static str {
    if c.passed {
        "pass"
    } else {
        "FAIL"
    }
}

/// The aligned table of `cases`.
pub fn table(cases: &[VerificationCase]) -> String {
    let header = ["case", "quantity", "value", "tolerance", "rate", "result"];
    let rows: Vec<[String; 6]> = cases
        .iter()
        .map(|c| {
            [
                c.name.clone(),
                c.quantity.clone(),
                fmt_value(c.value),
                fmt_tolerance(c),
                fmt_rate(c),
                fmt_result(c).into(),
            ]
        })
        .collect();
    let mut width = header.map(str::len);
    for r in &rows {
        for (w, s) in width.iter_mut().zip(r) {
            *w = (*w).max(s.chars().count());
        }
    }
    let line = |cells: [&str; 6]| {
        let mut s = String::new();
        for (i, (cell, w)) in cells.iter().zip(width).enumerate() {
            // text left, numbers right
            if (2..5).contains(&i) {
                s.push_str(&format!("{cell:>w$}"));
            } else {
                s.push_str(&format!("{cell:<w$}"));
            }
            if i + 1 < cells.len() {
                s.push_str("  ");
            }
        }
        s.trim_end().to_string()
    };
    let mut out = line(header);
    out.push('\n');
    out.push_str(&"-".repeat(width.iter().sum::<usize>() + 2 * (width.len() - 1)));
    out.push('\n');
    for r in &rows {
        out.push_str(&line([&r[0], &r[1], &r[2], &r[3], &r[4], &r[5]]));
        out.push('\n');
    }
    out
}

fn write_csv(cases: &[VerificationCase], path: &std::path::Path) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    w.write_record([
        "case",
        "quantity",
        "value",
        "bound",
        "tolerance",
        "rate",
        "passed",
        "detail",
    ])?;
    for c in cases {
        w.write_record([
            c.name.clone(),
            c.quantity.clone(),
            format!("{:e}", c.value),
            c.bound.symbol().to_string(),
            format!("{:e}", c.tolerance),
            c.rate.map_or_else(String::new, |r| format!("{r:.4}")),
            c.passed.to_string(),
            c.detail.clone(),
        ])?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

fn write_outputs(report: &VerificationReport, dir: &std::path::Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    write_json(report, &dir.join("verify.json"))?;
    write_csv(&report.cases, &dir.join("verify.csv"))
}

/// Runs the command.
pub fn run(args: VerifyArgs) -> Result<()> {
    let report = run_report(args.quick);
    if let Some(dir) = &args.out {
        write_outputs(&report, dir)?;
    }
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        print!("{}", table(&report.cases));
        let failed = report.cases.iter().filter(|c| !c.passed).count();
        println!(
            "{} cases, {} passed, {} failed ({} meshes) in {:.2} s",
            report.cases.len(),
            report.cases.len() - failed,
            failed,
            if args.quick { "quick" } else { "full" },
            report.wall_s
        );
        for c in report.cases.iter().filter(|c| !c.passed) {
            println!("FAIL {} / {}: {}", c.name, c.quantity, c.detail);
        }
    }
    if !report.passed {
        let names: Vec<String> = report
            .cases
            .iter()
            .filter(|c| !c.passed)
            .map(|c| format!("{} ({})", c.name, c.quantity))
            .collect();
        bail!(
            "{} verification case(s) failed: {}",
            names.len(),
            names.join(", ")
        );
    }
    Ok(())
}
