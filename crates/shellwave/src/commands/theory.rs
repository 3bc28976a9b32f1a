//! `shellwave theory`: the continuum kink model (spec section 5) for a
//! landscape and an array, from the same flags as `shellwave chain`.

use crate::scenario::{Overrides, ScenarioFile, DEFAULT};
use anyhow::{Context, Result};
use chain::Scenario;
use theory::{AirSpring, FitRange, TheorySummary};
use units::Dimension;

/// Arguments of `shellwave theory`.
#[derive(Debug, clap::Args)]
pub struct TheoryArgs {
    /// scenario file or built-in scenario whose array is used (default: n10-forward)
    #[arg(long, short = 's')]
    pub scenario: Option<String>,
    #[command(flatten)]
    pub overrides: Overrides,
    /// input energy of the kink, e.g. 300mJ (enables c, w and, with --beta, N_stop)
    #[arg(long)]
    pub e_in: Option<String>,
    /// half-width d of a symmetric k fit over relative pole displacement [-d, d], e.g. 15mm
    /// (default: the kink-consistent fit over the compression range a kink front meets)
    #[arg(long)]
    pub fit_range: Option<String>,
    /// accept a biased (asymmetric) landscape; the theory assumes symmetric shells
    #[arg(long)]
    pub allow_asymmetric: bool,
    /// print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// Theory of the first shell of a scenario's array.
pub fn summary_for(
    sc: &Scenario,
    e_in: Option<f64>,
    beta: Option<f64>,
    fit_range: FitRange,
    allow_asymmetric: bool,
) -> Result<TheorySummary> {
    let shell = &sc.shells[0];
    let coupling = match sc.coupling {
        chain::Coupling::Paper => theory::Coupling::Paper,
        chain::Coupling::Work => theory::Coupling::Work,
    };
    let air = AirSpring::tube(sc.tubes.radius, sc.tubes.length, sc.tubes.p_atm, coupling)?;
    Ok(theory::summary(
        &shell.landscape,
        &air,
        shell.mass,
        fit_range,
        e_in,
        beta,
        allow_asymmetric,
    )?)
}

/// Run the command.
pub fn run(args: TheoryArgs) -> Result<()> {
    let name = args.scenario.as_deref().unwrap_or(DEFAULT);
    let mut file = ScenarioFile::load(name)?;
    file.apply(&args.overrides)?;
    let sc = file.build()?;
    let e_in = args
        .e_in
        .as_deref()
        .map(|s| units::parse(s, Dimension::Energy).context("--e-in"))
        .transpose()?;
    let mut range = FitRange::default();
    if let Some(r) = args.fit_range.as_deref() {
        range =
            FitRange::with_delta_max(units::parse(r, Dimension::Length).context("--fit-range")?);
    }
    // beta only matters with an input energy; take it from the flag if given
    let beta = args
        .overrides
        .beta
        .as_ref()
        .map(|_| sc.shells[0].damping)
        .filter(|_| e_in.is_some());
    let s = summary_for(&sc, e_in, beta, range, args.allow_asymmetric)?;
    if args.json {
        println!("{}", serde_json::to_string(&s)?);
        return Ok(());
    }
    println!(
        "shellwave theory — landscape {}{}",
        s.landscape,
        if s.stand_in {
            " (analytic stand-in)"
        } else {
            ""
        }
    );
    println!(
        "  H = {:.3} mm, m = {:.1} g, coupling {:?}",
        s.H_m * 1e3,
        s.m_kg * 1e3,
        s.coupling
    );
    println!(
        "  k   = {:.1} N/m (fit up to du = {:.2} mm, rms {:.1e}; linearised {:.1} N/m)",
        s.k_N_per_m,
        s.fit_delta_max_m * 1e3,
        s.k_fit_rms_relative,
        s.k_lin_N_per_m
    );
    println!(
        "  k_s = {:.2} N/m (quartic fit, rms {:.1e})",
        s.ks_N_per_m, s.ks_fit_rms_relative
    );
    println!(
        "  c0 = {:.2} shells/s, c_s = {:.2} shells/s, w0 = {:.3} shells, E_min = {:.4} mJ",
        s.c0_shells_per_s,
        s.cs_shells_per_s,
        s.w0_shells,
        s.E_min_J * 1e3
    );
    let f = |x: Option<f64>, scale: f64| {
        x.map(|v| format!("{:.4}", v * scale))
            .unwrap_or_else(|| "-".into())
    };
    println!(
        "  exact air spring (no fit): E_min = {} mJ, c_max = {} shells/s; lattice kink at rest: {} mJ",
        f(s.E_min_nonlinear_J, 1e3),
        f(s.c_max_nonlinear_shells_per_s, 1.0),
        f(s.E_min_lattice_J, 1e3)
    );
    if let Some(e) = s.E_in_J {
        println!(
            "  E_in = {:.4} mJ: c = {} shells/s (small-c {}), w = {} shells",
            e * 1e3,
            f(s.c_shells_per_s, 1.0),
            f(s.c_small_c_shells_per_s, 1.0),
            f(s.w_shells, 1.0)
        );
        println!(
            "    exact air spring: c = {} shells/s, w = {} shells; with the lattice's rest energy c = {} shells/s",
            f(s.c_nonlinear_shells_per_s, 1.0),
            f(s.w_nonlinear_shells, 1.0),
            f(s.c_lattice_shells_per_s, 1.0)
        );
        if let Some(b) = s.beta_kg_per_s {
            println!(
                "  beta = {b} kg/s: E_damped = {} mJ per shell, N_stop = {} (small-c {})",
                f(s.E_damped_J, 1e3),
                f(s.N_stop, 1.0),
                f(s.N_stop_small_c, 1.0)
            );
            println!(
                "    exact air spring: N_stop = {}; with the lattice's rest energy {}",
                f(s.N_stop_nonlinear, 1.0),
                f(s.N_stop_lattice, 1.0)
            );
        }
    }
    if let Some(m) = &s.message {
        println!("  note: {m}");
    }
    Ok(())
}
