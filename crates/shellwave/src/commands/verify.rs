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
    /// also regenerate every FE built-in landscape from the command recorded
    /// in it and compare with the stored table (about a minute each),
    /// re-solve the array double shell's barrier on finer meshes, and check
    /// the empty tunable stack's mirror symmetry
    #[arg(long)]
    pub builtins: bool,
}

/// Relative tolerance of a regenerated built-in landscape: largest
/// difference of `U` over the barrier, and of `dV` over its range, on 400
/// samples of the common `u` range.
pub const BUILTIN_TOLERANCE: f64 = 1e-6;

/// Regenerates the FE built-in `name` (CSV text `stored`) by running the
/// `# command:` recorded in it (this executable, `--out` replaced by a
/// scratch folder) and compares the two tables.
fn regenerate_builtin(name: &str, stored: &str) -> Result<(f64, f64, String, Option<f64>)> {
    use landscape::{Interpolation, Landscape, TableData};
    let data = TableData::from_csv_str(stored, name)?;
    let command = data
        .metadata
        .get("command")
        .with_context(|| format!("built-in {name} records no '# command:'"))?;
    let mut words: Vec<String> = command.split_whitespace().map(String::from).collect();
    if words.first().map(String::as_str) != Some("shellwave") || words.len() < 2 {
        bail!("built-in {name}: the recorded command '{command}' is not a shellwave command");
    }
    words.remove(0);
    let scratch =
        std::env::temp_dir().join(format!("shellwave-verify-{}-{}", name, std::process::id()));
    match words.iter().position(|w| w == "--out") {
        Some(i) if i + 1 < words.len() => words[i + 1] = scratch.display().to_string(),
        _ => {
            words.push("--out".into());
            words.push(scratch.display().to_string());
        }
    }
    // the table does not depend on the harmonic checks: skip them
    if words.first().map(String::as_str) == Some("shell")
        && !words.iter().any(|w| w == "--harmonics")
    {
        words.push("--harmonics".into());
        words.push("0".into());
    }
    let exe = std::env::current_exe().context("cannot find the shellwave executable")?;
    let status = std::process::Command::new(exe)
        .args(&words)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .with_context(|| format!("cannot run 'shellwave {}'", words.join(" ")))?;
    if !status.success() {
        bail!("'shellwave {}' failed ({status})", words.join(" "));
    }
    // the pressure-loaded path is written beside the minimum energy path
    let file = if data
        .metadata
        .get("source")
        .is_some_and(|s| s.contains("pressure-loaded"))
    {
        "landscape_loaded.csv"
    } else {
        "landscape.csv"
    };
    let fresh = TableData::from_path(&scratch.join(file))?;
    // a drive table the same command wrote, against the built-in one that
    // records this command
    let drive = match landscape::drive::BUILTINS.iter().find(|(_, text)| {
        text.lines()
            .find_map(|l| l.strip_prefix("# command:"))
            .is_some_and(|c| c.trim() == command.trim())
    }) {
        Some((_, text)) if scratch.join("drive.csv").exists() => {
            let fresh = std::fs::read_to_string(scratch.join("drive.csv"))?;
            Some(drive_difference(text, &fresh)?)
        }
        _ => None,
    };
    let _ = std::fs::remove_dir_all(&scratch);
    let a = Landscape::from_table(data, Interpolation::Spline, name)?;
    let b = Landscape::from_table(fresh, Interpolation::Spline, name)?;
    let (Some((a0, a1)), Some((b0, b1))) = (a.table_range(), b.table_range()) else {
        bail!("built-in {name} is not a table");
    };
    let (lo, hi) = (a0.max(b0), a1.min(b1));
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        bail!("built-in {name}: the regenerated table covers no common range");
    }
    let barrier = a.barrier_energy().abs().max(f64::MIN_POSITIVE);
    let (mut du, mut dv, mut v_range) = (0.0_f64, 0.0_f64, 0.0_f64);
    for i in 0..400 {
        let u = lo + (hi - lo) * i as f64 / 399.0;
        du = du.max((a.energy(u) - b.energy(u)).abs());
        dv = dv.max((a.swept_volume(u) - b.swept_volume(u)).abs());
        v_range = v_range.max(a.swept_volume(u).abs());
    }
    Ok((
        du / barrier,
        dv / v_range.max(f64::MIN_POSITIVE),
        format!("shellwave {}", words.join(" ")),
        drive,
    ))
}

/// Largest `|X_stored - X_fresh|` over the stored drive table's grid,
/// relative to the largest `|X|`.
fn drive_difference(stored: &str, fresh: &str) -> Result<f64> {
    use landscape::DriveTable;
    let a = DriveTable::from_csv_str(stored, "stored drive table")?;
    let b = DriveTable::from_csv_str(fresh, "regenerated drive table")?;
    let (p0, p1) = a.pressure_range();
    let (mut dx, mut range) = (0.0_f64, 0.0_f64);
    for i in 0..=200 {
        let s = a.travel() * i as f64 / 200.0;
        for k in 0..=20 {
            let p = p0 + (p1 - p0) * k as f64 / 20.0;
            let (x, y) = (a.swept(s, p).swept, b.swept(s, p).swept);
            dx = dx.max((x - y).abs());
            range = range.max(x.abs());
        }
    }
    Ok(dx / range.max(f64::MIN_POSITIVE))
}

/// The cases of `--builtins`, computed in parallel.
fn builtin_cases() -> Vec<VerificationCase> {
    use rayon::prelude::*;
    use shell::verification::Bound;
    // one regeneration per stored table (aliases share one)
    let mut tables: Vec<(String, &str)> = Vec::new();
    for (name, text) in landscape::builtin::FE_TABLES {
        match tables.iter_mut().find(|(_, t)| t == text) {
            Some((n, _)) => *n = format!("{n} (= {name})"),
            None => tables.push((name.to_string(), text)),
        }
    }
    tables
        .par_iter()
        .flat_map(|(name, text)| {
            let case = |quantity: &str, value: f64, detail: String| VerificationCase {
                name: format!("builtin:{name}"),
                quantity: quantity.into(),
                value,
                tolerance: BUILTIN_TOLERANCE,
                bound: Bound::AtMost,
                passed: value <= BUILTIN_TOLERANCE,
                rate: None,
                detail,
            };
            let short = name.split(' ').next().unwrap_or(name);
            match regenerate_builtin(short, text) {
                Ok((u, v, cmd, drive)) => {
                    let mut cases = vec![
                        case("max |dU| / U_b (regenerated)", u, cmd.clone()),
                        case("max |d dV| / max |dV| (regenerated)", v, cmd.clone()),
                    ];
                    if let Some(x) = drive {
                        cases.push(case(
                            "drive table: max |d X| / max |X| (regenerated)",
                            x,
                            cmd,
                        ));
                    }
                    cases
                }
                Err(e) => vec![case("regeneration", f64::NAN, format!("{e:#}"))],
            }
        })
        .collect()
}

/// Largest change of the array double shell's `U_b` between the default
/// mesh and the finer meshes of [`refinement_cases`] (issue 5).
pub const REFINEMENT_TOLERANCE: f64 = 0.01;

/// The array double shell's barrier re-solved on meshes 1.5 and 2 times
/// finer in each direction (`shellwave shell --kind double --refine 48,6
/// --refine 64,8`): the up state and the saddle of the default mesh are
/// carried over and polished by Newton there.
fn refinement_cases() -> Vec<VerificationCase> {
    use shell::analysis::{analyse_double, barriers_on_meshes, AnalysisParams};
    use shell::shells::{DoubleShell, DoubleShellParams};
    use shell::verification::Bound;
    let case = |quantity: String, value: f64, detail: String| VerificationCase {
        name: "double shell U_b, finer meshes".into(),
        quantity,
        value,
        tolerance: REFINEMENT_TOLERANCE,
        bound: Bound::AtMost,
        passed: value.abs() <= REFINEMENT_TOLERANCE,
        rate: None,
        detail,
    };
    let run = || -> Result<Vec<VerificationCase>> {
        let params = DoubleShellParams::default();
        let mut coarse = DoubleShell::new(params)?;
        let a = analyse_double(
            &mut coarse,
            &AnalysisParams {
                mep: false,
                classify_path: false,
                ..AnalysisParams::default()
            },
        )?;
        let Some(ub) = a.analysis.energy_barrier_j else {
            bail!("no barrier on the default mesh");
        };
        let meshes = [(48, 6), (64, 8)];
        let grids: Vec<_> = meshes
            .iter()
            .map(
                |&(n_along, n_through)| shell::mesh::shell::ShellMeshParams {
                    n_along,
                    n_through,
                    ..params.mesh
                },
            )
            .collect();
        let mut out = Vec::new();
        for ((na, nt), b) in meshes.into_iter().zip(barriers_on_meshes(
            &coarse,
            &a,
            &grids,
            &Default::default(),
        )?) {
            let b = b?;
            out.push(case(
                format!("|U_b({na}x{nt}) / U_b(32x4) - 1|"),
                (b.energy_barrier_j / ub - 1.0).abs(),
                format!(
                    "U_b = {:.5} mJ on 32x4, {:.5} mJ on {na}x{nt} (saddle index {})",
                    ub * 1e3,
                    b.energy_barrier_j * 1e3,
                    b.saddle_index
                ),
            ));
        }
        Ok(out)
    };
    run().unwrap_or_else(|e| vec![case("re-solve".into(), f64::NAN, format!("{e:#}"))])
}

/// Largest asymmetry of the empty tunable stack, relative to its barrier:
/// its two minima, and its two lowest saddles (issue 6).
pub const TUNABLE_SYMMETRY_TOLERANCE: f64 = 1e-6;

/// The empty tunable stack (no water; mirror-symmetric) on coarse meshes
/// (16 x 2 per half of the double shell, 16 x 2 caps), analysed with its
/// minimum energy path: the minima and the saddles come in mirror pairs of
/// equal energy, and the path reaches both minima (both halves of it).
pub fn tunable_symmetry_cases() -> Vec<VerificationCase> {
    use shell::analysis::{analyse_tunable, AnalysisParams, StationaryKind};
    use shell::shells::{TunableShell, TunableShellParams};
    use shell::verification::Bound;
    let name = "empty tunable stack (16x2, caps 16x2)";
    let case = |quantity: &str, value: f64, tolerance: f64, detail: String| VerificationCase {
        name: name.into(),
        quantity: quantity.into(),
        value,
        tolerance,
        bound: Bound::AtMost,
        passed: value.abs() <= tolerance,
        rate: None,
        detail,
    };
    let run = || -> Result<Vec<VerificationCase>> {
        let mut p = TunableShellParams::default();
        p.double.mesh.n_along = 16;
        p.double.mesh.n_through = 2;
        p.cap_mesh.n_along = 16;
        let mut t = TunableShell::new(p)?;
        let a = analyse_tunable(
            &mut t,
            &AnalysisParams {
                classify_path: false,
                ..AnalysisParams::default()
            },
            &shell::NoObserver,
        )?
        .analysis;
        let Some(ub) = a.energy_barrier_j else {
            bail!("no barrier found");
        };
        let energies = |kind: StationaryKind| -> Vec<(f64, f64)> {
            let mut v: Vec<(f64, f64)> = a
                .stationary
                .iter()
                .filter(|s| s.kind == kind)
                .map(|s| (s.energy_j, s.u_pole_m))
                .collect();
            v.sort_by(|x, y| x.0.total_cmp(&y.0));
            v
        };
        let minima = energies(StationaryKind::Minimum);
        let saddles = energies(StationaryKind::Saddle);
        let (Some(m), Some(s)) = (minima.get(..2), saddles.get(..2)) else {
            bail!(
                "expected two minima and two saddles, found {} and {}",
                minima.len(),
                saddles.len()
            );
        };
        // the inverted state's pole travel; the path must cover [0, u_inv]
        let u_inv = m[0].1.abs().max(m[1].1.abs());
        let (lo, hi) = a
            .mep
            .iter()
            .map(|r| r.u_pole_m.abs())
            .fold((f64::INFINITY, 0.0_f64), |(l, h), u| (l.min(u), h.max(u)));
        let gap = if a.mep.is_empty() {
            1.0
        } else {
            (lo.max(u_inv - hi)).max(0.0) / u_inv
        };
        Ok(vec![
            case(
                "|U(min 1) - U(min 2)| / U_b",
                (m[0].0 - m[1].0).abs() / ub,
                TUNABLE_SYMMETRY_TOLERANCE,
                format!(
                    "minima {:.6} and {:.6} mJ at poles {:.4} and {:.4} mm",
                    m[0].0 * 1e3,
                    m[1].0 * 1e3,
                    m[0].1 * 1e3,
                    m[1].1 * 1e3
                ),
            ),
            case(
                "|U(saddle 1) - U(saddle 2)| / U_b",
                (s[0].0 - s[1].0).abs() / ub,
                TUNABLE_SYMMETRY_TOLERANCE,
                format!(
                    "saddles {:.6} and {:.6} mJ at poles {:.4} and {:.4} mm (sum {:.4} mm, \
                     mirror images when it is the inverted pole {:.4} mm); U_b {:.4} mJ",
                    s[0].0 * 1e3,
                    s[1].0 * 1e3,
                    s[0].1 * 1e3,
                    s[1].1 * 1e3,
                    (s[0].1 + s[1].1) * 1e3,
                    -u_inv * 1e3,
                    ub * 1e3
                ),
            ),
            case(
                "minimum energy path: travel missing / u_inv",
                gap,
                0.01,
                format!(
                    "{} points, |u_pole| from {:.4} to {:.4} mm of {:.4} mm",
                    a.mep.len(),
                    lo * 1e3,
                    hi * 1e3,
                    u_inv * 1e3
                ),
            ),
        ])
    };
    run().unwrap_or_else(|e| vec![case("analysis", f64::NAN, 0.0, format!("{e:#}"))])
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
    let mut report = run_report(args.quick);
    if args.builtins {
        let t0 = std::time::Instant::now();
        let (mut cases, (refined, tunable)) = rayon::join(builtin_cases, || {
            rayon::join(refinement_cases, tunable_symmetry_cases)
        });
        cases.extend(refined);
        cases.extend(tunable);
        report.wall_s += t0.elapsed().as_secs_f64();
        report.passed &= cases.iter().all(|c| c.passed);
        report.cases.extend(cases);
    }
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
