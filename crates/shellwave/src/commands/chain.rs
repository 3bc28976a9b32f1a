//! `shellwave chain`: simulate one array scenario.

use crate::figures;
use crate::output;
use crate::scenario::{Overrides, ScenarioFile, DEFAULT};
use anyhow::{Context, Result};
use chain::{ChainResult, Direction, Excitation};
use std::path::PathBuf;

/// Arguments of `shellwave chain`.
#[derive(Debug, clap::Args)]
pub struct ChainArgs {
    /// scenario file, or the name of a built-in scenario (default: n10-forward)
    #[arg(long, short = 's')]
    pub scenario: Option<String>,
    #[command(flatten)]
    pub overrides: Overrides,
    /// print one JSON object on stdout instead of the summary
    #[arg(long)]
    pub json: bool,
    /// write CSVs (arrivals, energy, time series) and plots into this folder
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// do not track the energy budget (slightly faster)
    #[arg(long)]
    pub no_energy: bool,
    /// list the built-in scenarios and exit
    #[arg(long)]
    pub list: bool,
    #[command(flatten)]
    pub fe: crate::commands::chain_fe::FeArgs,
}

/// The JSON printed by `--json`: the result without its long histories.
#[derive(serde::Serialize)]
struct JsonOut<'a> {
    scenario: &'a str,
    description: Option<&'a str>,
    switched: usize,
    arrived_in_order: usize,
    stopped_after: Option<usize>,
    arrival_times_s: &'a [Option<f64>],
    velocity_shells_per_s: &'a [Option<f64>],
    velocity_m_per_s: &'a [Option<f64>],
    final_u_m: &'a [f64],
    rhs_evaluations: usize,
    accepted_steps: usize,
    rejected_steps: usize,
    wall_s: f64,
    energy: &'a chain::result::EnergySummary,
    landscapes: &'a [String],
    stand_in: bool,
    direction: Direction,
    coupling: chain::Coupling,
    mass_model: chain::MassModel,
    drive_table: Option<&'a str>,
    excitation: Excitation,
    max_outside_table_m: f64,
    max_outside_drive_pa: f64,
    warnings: &'a [String],
    /// the study's outcome for a published case run as published
    study: Option<StudyOutcome>,
}

/// The study's outcome of a published case.
#[derive(serde::Serialize)]
struct StudyOutcome {
    switched: usize,
    n: usize,
}

/// Run the command.
pub fn run(args: ChainArgs) -> Result<()> {
    if args.list {
        for (name, text) in crate::scenario::BUILTIN {
            let f = ScenarioFile::parse(text, name)?;
            println!("{name:24} {}", f.description.unwrap_or_default());
        }
        return Ok(());
    }
    let name = args.scenario.as_deref().unwrap_or(DEFAULT);
    let mut file = ScenarioFile::load(name)?;
    let before = format!("{file:?}");
    file.apply(&args.overrides)?;
    // the description is the file's: say when the flags changed the case
    let modified = format!("{file:?}") != before;
    match args.fe.model.as_str() {
        "reduced" => crate::commands::chain_fe::reject_fe_flags(&args.fe)?,
        "fe" => {
            return crate::commands::chain_fe::run(
                &file,
                &args.overrides,
                &args.fe,
                args.json,
                args.out.as_ref(),
                modified,
            )
        }
        other => anyhow::bail!("--model {other}: expected reduced or fe"),
    }
    let mut sc = file.build()?;
    sc.solver.energy = !args.no_energy;
    if args.out.is_some() && sc.solver.dt_out.is_none() {
        sc.solver.dt_out = Some(sc.solver.t_end / 2000.0);
    }
    let r = chain::simulate(&sc).with_context(|| {
        // a landscape that fails the integration is named with the scenario
        let mut labels: Vec<&str> = sc
            .shells
            .iter()
            .map(|s| s.landscape.label.as_str())
            .collect();
        labels.dedup();
        format!("scenario {}, landscape {}", file.origin, labels.join(", "))
    })?;

    if let Some(dir) = &args.out {
        write_out(&r, dir, name)?;
    }
    if args.json {
        let j = JsonOut {
            scenario: &file.origin,
            description: file.description.as_deref(),
            switched: r.switched,
            arrived_in_order: r.arrived_in_order,
            stopped_after: r.stopped_after,
            arrival_times_s: &r.arrival_times_s,
            velocity_shells_per_s: &r.velocity_shells_per_s,
            velocity_m_per_s: &r.velocity_m_per_s,
            final_u_m: &r.final_u_m,
            rhs_evaluations: r.stats.rhs_evaluations,
            accepted_steps: r.stats.accepted_steps,
            rejected_steps: r.stats.rejected_steps,
            wall_s: r.stats.wall_s,
            energy: &r.energy,
            landscapes: &r.landscapes,
            stand_in: r.stand_in,
            direction: r.direction,
            coupling: r.coupling,
            mass_model: r.mass_model,
            drive_table: r.drive_table.as_deref(),
            excitation: r.excitation,
            max_outside_table_m: r.max_outside_table_m,
            max_outside_drive_pa: r.max_outside_drive_pa,
            warnings: &r.warnings,
            study: study_outcome(&file, modified).map(|(switched, n)| StudyOutcome { switched, n }),
        };
        println!("{}", serde_json::to_string(&j)?);
    } else {
        print_summary(&file, &r, modified);
        if let Some(dir) = &args.out {
            println!("results written to {}", dir.display());
        }
    }
    Ok(())
}

fn write_out(r: &ChainResult, dir: &std::path::Path, name: &str) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    output::write_arrivals(r, &dir.join("arrivals.csv"))?;
    output::write_energy(r, &dir.join("energy.csv"))?;
    output::write_series(r, &dir.join("series.csv"))?;
    output::write_json(r, &dir.join("result.json"))?;
    let note = figures::stand_in_note(r);
    if let Some(w) = figures::chain::waterfall(
        r,
        &format!("{name}: u_j(t)/H, {}{note}", r.landscapes.join(" + ")),
        &figures::chain::special_shells(r),
    ) {
        plot::render_waterfall(&w, &dir.join("waterfall"))?;
    }
    // A wave that reaches fewer than two shells has no velocity to draw:
    // say so instead of failing after the CSVs were written.
    if r.velocity_shells_per_s.iter().any(|v| v.is_some()) {
        let fig = figures::chain::velocity(
            &[(name.to_string(), r)],
            &format!("{name}: wave velocity{note}"),
        );
        plot::render(&fig, &dir.join("velocity"))?;
    } else {
        eprintln!(
            "note: no velocity plot: fewer than two shells were reached in order, so no velocity was measured"
        );
    }
    Ok(())
}

fn fmt_opt(x: Option<f64>, scale: f64, prec: usize) -> String {
    x.map(|v| format!("{:.*}", prec, v * scale))
        .unwrap_or_else(|| "-".into())
}

/// The study's outcome `(switched, of)` for one of its published cases, run
/// as published (a built-in scenario the flags did not modify).
fn study_outcome(file: &ScenarioFile, modified: bool) -> Option<(usize, usize)> {
    if modified {
        return None;
    }
    crate::commands::chain_fe::published(&file.origin)
}

fn print_summary(file: &ScenarioFile, r: &ChainResult, modified: bool) {
    println!(
        "shellwave chain — {}{}",
        file.description.as_deref().unwrap_or(&file.origin),
        if modified {
            " (modified by the command-line flags)"
        } else {
            ""
        }
    );
    println!(
        "  {} shells, {:?} wave, {:?} coupling, {} mass, landscape {}",
        r.n,
        r.direction,
        r.coupling,
        r.mass_model.name(),
        r.landscapes.join(", ")
    );
    if let Some(t) = &r.drive_table {
        println!("  driven shell: pole prescribed, swept volume from the drive table {t}");
    }
    for w in &r.warnings {
        println!("  note: {w}");
    }
    println!(
        "  switched: {} of {}   reached in order: {}",
        r.switched, r.n, r.arrived_in_order
    );
    println!(
        "  (switched: past the landscape's barrier at the end; reached in order: consecutive \
         shells from the launch end past their midpoint)"
    );
    if let Some((s, n)) = study_outcome(file, modified) {
        if s == r.switched {
            println!("  the study: {s} of {n} switched, as here");
        } else {
            println!(
                "  the study: {s} of {n} switched; here {} of {}: a known disagreement, \
                 docs/status.md#the-arrays-on-the-fe-landscape",
                r.switched, r.n
            );
        }
    }
    println!("  shell   arrival (ms)   velocity to next (shells/s)   (m/s)");
    for j in 0..r.n {
        println!(
            "  {:5}   {:>12}   {:>27}   {:>6}",
            j + 1,
            fmt_opt(r.arrival_times_s[j], 1e3, 3),
            fmt_opt(r.velocity_shells_per_s.get(j).copied().flatten(), 1.0, 2),
            fmt_opt(r.velocity_m_per_s.get(j).copied().flatten(), 1.0, 3),
        );
    }
    let e = &r.energy;
    if e.tracked {
        println!(
            "  energy: input {:.4} mJ, dissipated {:.4} mJ, coupling non-conservative {:.4} mJ, final {:.4} mJ, balance error {:.2e}",
            e.input_j * 1e3,
            e.dissipated_j * 1e3,
            e.nonconservative_j * 1e3,
            e.final_j * 1e3,
            e.balance_error
        );
    }
    println!(
        "  DOP853: {} RHS calls, {} accepted and {} rejected steps, {:.3} ms",
        r.stats.rhs_evaluations,
        r.stats.accepted_steps,
        r.stats.rejected_steps,
        r.stats.wall_s * 1e3
    );
}
