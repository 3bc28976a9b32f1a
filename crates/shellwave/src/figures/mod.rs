//! The figure framework: each figure is a function that runs (or reads)
//! result records and draws them; plotting code never computes physics.
//!
//! `shellwave figure NAME --out DIR` writes `DIR/NAME*.png|svg` plus the
//! records behind them (`DIR/records/*.json`).

pub mod chain;
pub mod detail;
pub mod double;
pub mod fe_array;
pub mod mode;
pub mod shell;
pub mod shell_maps;
pub mod theory;
pub mod tunable;

pub use detail::{Detail, Made};

use crate::scenario::ScenarioFile;
use ::chain::ChainResult;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::Path;

/// Names and one-line descriptions of the figures.
pub const FIGURES: &[(&str, &str)] = &[
    (
        "fig1",
        "U(u_pole) of single shells, H/R = 0.59, T/R = 0.0787 and 0.1653 (FE: minimum energy path)",
    ),
    (
        "fig2",
        "single shells: U_r and the monostable/bistable regions over H/R x T/R (FE map, 8 x 8)",
    ),
    (
        "fig3",
        "U(u_pole) of double shells, H/R = 0.59, T_total/R = 0.078 to 0.236 (FE: minimum energy path)",
    ),
    (
        "fig4",
        "double shells: U_r and the monostable/bistable regions over H/R x T_total/R (FE map, 6 x 6)",
    ),
    (
        "fig5",
        "double shell T_total/R = 0.158 (H = 15, T_half = 2 mm): p(dV) and u_pole(dV) along the path (FE)",
    ),
    (
        "fig6",
        "single shells: U_b/(mu R H T) and U_r/(mu R H T) over H in [10, 20] mm x T in [2, 6] mm (FE map, 10 x 10)",
    ),
    (
        "fig6-double",
        "double shells: U_b, U_r and bistability over H in [10, 20] mm x T_total in [2, 6] mm (FE map, 6 x 6)",
    ),
    (
        "fig7",
        "tunable shell: p(dV) at pre-fills 0, 10, 20 ml",
    ),
    (
        "fig8",
        "u_pole,j(t) of every shell: N = 10 forward and backward, N = 12 forward; 10-25 psi pulses forward and backward",
    ),
    (
        "fig9",
        "wave velocity versus shell index: N = 10 (left and right launch), N = 12, 172 kPa, L_t = 22 mm",
    ),
    (
        "fig10",
        "nonlinear interaction force with its linear fit; quartic fit to the landscape",
    ),
    (
        "fig11",
        "kink speed and width versus E_in: discrete (N = 500, beta = 0) against the continuum, three geometries and three tube lengths (analytic stand-ins), and the three FE tables",
    ),
    (
        "fig12",
        "velocity versus position in the damped array of 10 (beta = 2.5 kg/s): discrete against continuum with dissipation",
    ),
    (
        "fig13",
        "N_stop versus E_in, N = 500, five small beta: discrete against theory",
    ),
    (
        "fig14",
        "u_pole,j(t) of the 12 + 1 array with a charged tunable shell between 6 and 7, launched from either end, against the 12-shell array",
    ),
    (
        "fe-array",
        "the array resolved by finite elements against the reduced chain: N = 10 tanh drive and 10 psi pulse, pole histories side by side, switched counts and arrivals",
    ),
];

/// Figures of [`FIGURES`] that cannot be drawn yet, and why.
pub const UNAVAILABLE: &[(&str, &str)] = &[];

/// What the FE tables give in the kink studies (measured with
/// `RATES=8,135,400,3200 cargo run --release -p shellwave --example
/// kink_compare -- 0 builtin:paper-double`, and the other two tables; drawn
/// in fig11's FE panel), said in the captions of fig11 and fig13, which
/// therefore test the theory on the analytic stand-ins.
const FE_KINKS: &str = "The FE tables lie outside the continuum's regime (fig11's FE panel): \
    their kinks are at most 5 shells wide at rest; the drive of this sweep (f = 8 to 135 1/s) \
    carries only E_in = 0.56 to 0.89 E_min on them and reaches 1 to 2 shells, and drives of 400 \
    to 3200 1/s launch pulses of up to 2.6 E_min that the lattice stops within 6 shells even at \
    beta = 0.";

/// Drive rates of the kink sweeps (they set E_in), 1/s.
pub const KINK_RATES: [f64; 8] = [8.0, 12.0, 18.0, 27.0, 40.0, 60.0, 90.0, 135.0];
/// Drive rates of figure 11's FE panel, 1/s.
pub const FE_KINK_RATES: [f64; 5] = [400.0, 800.0, 1600.0, 2400.0, 3200.0];
/// Drive rates of the N_stop sweep, 1/s.
pub const NSTOP_RATES: [f64; 12] = [
    14.0, 18.0, 22.0, 27.0, 33.0, 40.0, 50.0, 60.0, 75.0, 90.0, 110.0, 135.0,
];
/// Damping values of the N_stop sweep, kg/s.
pub const NSTOP_BETAS: [f64; 5] = [0.05, 0.08, 0.12, 0.2, 0.3];

/// One point of a kink sweep.
#[derive(Debug, Clone)]
pub struct KinkSpec {
    /// landscape spec
    pub landscape: String,
    /// tube length, m
    pub lt: f64,
    /// tanh rate, 1/s
    pub f: f64,
    /// damping, kg/s
    pub beta: f64,
    /// shells
    pub n: usize,
}

impl KinkSpec {
    /// The sweep key (matches [`crate::studies::KinkPoint::key`]).
    pub fn key(&self) -> String {
        format!(
            "{}|lt={}|f={}|beta={}|n={}",
            self.landscape, self.lt, self.f, self.beta, self.n
        )
    }
}

/// The FE record at `file` when it holds a `T`; otherwise `compute()`,
/// written there (its folder created) before it is returned. A record
/// that does not parse (a run killed while writing it) is recomputed.
pub(crate) fn recorded<T: serde::Serialize + serde::de::DeserializeOwned>(
    file: &Path,
    compute: impl FnOnce() -> Result<T>,
) -> Result<T> {
    if let Ok(text) = std::fs::read_to_string(file) {
        if let Ok(a) = serde_json::from_str::<T>(&text) {
            return Ok(a);
        }
    }
    let a = compute()?;
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir)?;
    }
    crate::output::write_json(&a, file)?;
    Ok(a)
}

/// Run (or resume) a kink sweep stored in `file`.
pub fn kink_sweep(
    points: &[KinkSpec],
    file: &Path,
    label: &str,
) -> Result<Vec<crate::studies::KinkPoint>> {
    let (recs, info) = crate::sweep::run(
        points,
        file,
        KinkSpec::key,
        |p| crate::studies::kink_point(&p.landscape, p.lt, p.f, p.beta, p.n),
        label,
    )?;
    for (k, e) in &info.failed {
        eprintln!("warning: sweep point {k} failed: {e}");
    }
    let summary = file.with_extension("summary.json");
    crate::output::write_json(
        &serde_json::json!({ "file": file, "sweep": info, "points": recs.len() }),
        &summary,
    )?;
    Ok(recs)
}

fn model_for(spec: &str, lt: f64) -> Result<::theory::KinkModel> {
    let land = landscape::Landscape::from_spec(spec, None, landscape::Interpolation::Spline)?;
    crate::studies::kink_model(&land, lt)
}

/// Run built-in scenarios in parallel (with a progress bar) with a time
/// series on a fine grid; records are written to `out/records/`.
pub fn run_scenarios(names: &[&str], out: &Path) -> Result<Vec<ChainResult>> {
    run_scenarios_on(names, None, out)
}

/// [`run_scenarios`] with the array's landscape replaced by `landscape`
/// (the scenarios' own special shells keep theirs); records are
/// `out/records/NAME@LANDSCAPE.json`.
pub fn run_scenarios_on(
    names: &[&str],
    landscape: Option<&str>,
    out: &Path,
) -> Result<Vec<ChainResult>> {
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
            let mut file = ScenarioFile::load(name)?;
            if let Some(l) = landscape {
                file.array.landscape = Some(l.to_string());
            }
            let mut sc = file.build()?;
            if sc.solver.dt_out.is_none() {
                sc.solver.dt_out = Some(sc.solver.t_end / 1500.0);
            }
            let r = ::chain::simulate(&sc).with_context(|| format!("scenario {name}"))?;
            let stem = match landscape {
                Some(l) => format!("{name}@{}", l.replace([':', '/'], "_")),
                None => name.to_string(),
            };
            crate::output::write_json(&r, &rec_dir.join(format!("{stem}.json")))?;
            bar.inc(1);
            bar.set_message(name.to_string());
            Ok(r)
        })
        .collect();
    bar.finish_and_clear();
    results.into_iter().collect()
}

/// Draw one figure by name at `detail`; returns what it wrote.
pub fn make(name: &str, out: &Path, detail: Detail) -> Result<Made> {
    let mut made = Made::default();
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
                let title = format!(
                    "{name}: pole displacement u_j(t)/H, {}{}",
                    r.landscapes.join(" + "),
                    stand_in_note(r)
                );
                if let Some(w) = chain::waterfall(r, &title, &chain::special_shells(r)) {
                    made.draw_waterfall(&w, &out.join(format!("fig8-{name}")))?;
                }
                made.number(&format!("{name}_reached_in_order"), r.arrived_in_order);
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
            let on = results
                .first()
                .map(|r| format!(" ({})", r.landscapes.join(", ")))
                .unwrap_or_default();
            let fig = chain::velocity(&runs, &format!("Wave velocity along the array{on}{note}"));
            made.draw(&fig, &out.join("fig9-velocity"))?;
        }
        "fig10" => {
            let land = landscape::Landscape::from_spec(
                "builtin:default",
                None,
                landscape::Interpolation::Spline,
            )?;
            let air = ::theory::AirSpring::tube(
                0.0254,
                0.028,
                ::chain::P_ATM,
                ::theory::Coupling::Paper,
            )?;
            let ks = ::theory::fit_ks(&land)?;
            let k = ::theory::fit_k(&land, &air, ::theory::FitRange::default())?;
            let k_kink = ::theory::fit_k_kink(&land, &air, ks.ks)?;
            let rec_dir = out.join("records");
            std::fs::create_dir_all(&rec_dir)?;
            crate::output::write_json(&(&k, &k_kink, &ks), &rec_dir.join("fig10.json"))?;
            let note = if land.stand_in { " (stand-in)" } else { "" };
            let figs = [
                theory::interaction_force(
                    &k,
                    &k_kink,
                    &format!("Air-spring force, L_t = 28 mm{note}"),
                ),
                theory::quartic_fit(&ks, &format!("Quartic fit of {}{note}", land.label)),
            ];
            made.number("k_N_per_m", k.k);
            made.number("ks_N_per_m", ks.ks);
            made.draw_grid(&figs, 2, None, &out.join("fig10-fits"))?;
        }
        "fig11" => {
            let rec = out.join("records");
            let geoms = [
                ("builtin:standin-h12.5-t3", 0.028, "H,T = 12.5, 3 mm"),
                ("builtin:standin-h15-t4", 0.028, "H,T = 15, 4 mm"),
                ("builtin:standin-h17.5-t5", 0.028, "H,T = 17.5, 5 mm"),
            ];
            let tubes = [
                ("builtin:standin-h15-t4", 0.022, "L_t = 22 mm"),
                ("builtin:standin-h15-t4", 0.028, "L_t = 28 mm"),
                ("builtin:standin-h15-t4", 0.032, "L_t = 32 mm"),
            ];
            let mut points = Vec::new();
            for (spec, lt, _) in geoms.iter().chain(tubes.iter()) {
                for f in detail.kink_rates() {
                    points.push(KinkSpec {
                        landscape: spec.to_string(),
                        lt: *lt,
                        f,
                        beta: 0.0,
                        n: detail.kink_shells(),
                    });
                }
            }
            let recs = kink_sweep(&points, &rec.join("fig11.csv"), "fig11 kinks")?;
            for (set, name) in [(&geoms, "geometries"), (&tubes, "tubes")] {
                let mut groups = Vec::new();
                for (spec, lt, label) in set.iter() {
                    let pts: Vec<_> = recs
                        .iter()
                        .filter(|r| r.landscape == *spec && r.lt_m == *lt)
                        .cloned()
                        .collect();
                    let model = model_for(spec, *lt)?;
                    let land = landscape::Landscape::from_spec(
                        spec,
                        None,
                        landscape::Interpolation::Spline,
                    )?;
                    let x_max = pts
                        .iter()
                        .map(|r| r.E_in_J / r.E_min_J)
                        .fold(1.05, f64::max)
                        * 1.02;
                    let gas = theory::ExactGasCurve::sample(
                        &crate::studies::nonlinear_kink(&land, *lt)?,
                        model.e_min(),
                        x_max,
                    );
                    groups.push((label.to_string(), pts, model, gas));
                }
                let pts: Vec<&crate::studies::KinkPoint> =
                    groups.iter().flat_map(|g| g.1.iter()).collect();
                let dev = |lo: f64, hi: f64, width: bool| {
                    pts.iter()
                        .filter(|r| (lo..hi).contains(&(r.E_in_J / r.E_min_J)))
                        .filter_map(|r| match width {
                            false => r.c_discrete.zip(r.c_theory),
                            true => r.w_discrete.zip(r.w_theory),
                        })
                        .map(|(d, t)| (d / t - 1.0).abs())
                        .fold(0.0, f64::max)
                };
                // the exact-gas kink, over the points whose measured width
                // is at least `w_min` shells and whose E_in lies in [lo, hi)
                let dev_model = |lo: f64, hi: f64, w_min: f64, lattice: bool| {
                    pts.iter()
                        .filter(|r| (lo..hi).contains(&(r.E_in_J / r.E_min_J)))
                        .filter(|r| r.w_discrete.is_some_and(|w| w >= w_min))
                        .filter_map(|r| {
                            r.c_discrete
                                .zip(if lattice { r.c_lattice } else { r.c_nonlinear })
                        })
                        .map(|(d, t)| (d / t - 1.0).abs())
                        .fold(0.0, f64::max)
                };
                let dev_gas = |lo: f64, hi: f64, w_min: f64| dev_model(lo, hi, w_min, false);
                let figs = [
                    theory::kink_versus_energy(
                        &groups,
                        false,
                        &format!(
                            "Kink speed (N = {}, beta = 0; analytic stand-in landscapes)",
                            detail.kink_shells()
                        ),
                    )
                    .caption(format!(
                        "Largest |c_discrete/c_continuum - 1|: {:.1} % for E_in/E_min >= 1.3, {:.0} % for \
                         1 < E_in/E_min < 1.3 (near E_min, where w >= 5 shells, the array launches faster \
                         kinks than the continuum predicts). With the exact air spring (thick lines, no \
                         fitted k or k_s) and w >= 5 shells: {:.1} % for E_in/E_min >= 1.02, {:.1} % \
                         below; for all widths {:.1} % above 1.02. With the lattice's rest energy (the \
                         exact-gas E(c) scaled to the discrete kink at rest, 0.1 % lower): {:.1} % for w >= 5 \
                         shells at every E_in, {:.1} % for all. {FE_KINKS}",
                        100.0 * dev(1.3, 10.0, false),
                        100.0 * dev(1.0, 1.3, false),
                        100.0 * dev_gas(1.02, 10.0, 5.0),
                        100.0 * dev_gas(0.0, 1.02, 5.0),
                        100.0 * dev_gas(1.02, 10.0, 0.0),
                        100.0 * dev_model(0.0, 10.0, 5.0, true),
                        100.0 * dev_model(0.0, 10.0, 0.0, true)
                    )),
                    theory::kink_versus_energy(&groups, true, "Kink width").caption(format!(
                        "Largest |w_discrete/w_continuum - 1|: {:.1} % for E_in/E_min >= 1.3, {:.1} % below.",
                        100.0 * dev(1.3, 10.0, true),
                        100.0 * dev(1.0, 1.3, true)
                    )),
                ];
                made.number(
                    &format!("{name}_max_speed_deviation_above_1.3_E_min"),
                    dev(1.3, 10.0, false),
                );
                made.number(
                    &format!("{name}_max_exact_gas_speed_deviation_above_1.02_E_min_w_ge_5"),
                    dev_gas(1.02, 10.0, 5.0),
                );
                made.draw_grid(&figs, 2, None, &out.join(format!("fig11-{name}")))?;
            }
            fe_kinks(&mut made, out, detail)?;
        }
        "fig12" => {
            let recs = crate::studies::damped_short_array(&[20.0, 43.4, 80.0, 150.0])?;
            let rec_dir = out.join("records");
            std::fs::create_dir_all(&rec_dir)?;
            crate::output::write_json(&recs, &rec_dir.join("fig12.json"))?;
            let fig = theory::velocity_versus_position(
                &recs,
                "Velocity along the damped array (N = 10, beta = 2.5 kg/s; analytic stand-in builtin:paper-standin)",
            )
            .y_range(0.0, 1000.0)
            .caption(
                "The last pairs accelerate at the vented end (up to 4400 shells/s, above the axis; \
                 all values in records/fig12.json). The continuum model, started from the pulse \
                 energy at shell 2, predicts the kink to stop within a few shells: in the driven \
                 10-shell array the drive, not the kink energy, carries the wave. On the FE table \
                 builtin:paper-double the same drive switches only the driven shell.",
            );
            made.draw(&fig, &out.join("fig12-velocity-position"))?;
        }
        "fig1" => made.extend(shell::fig1(out, detail)?),
        "fig2" => made.extend(shell::fig2(out, detail)?),
        "fig6" => made.extend(shell::fig6(out, detail)?),
        "fig3" => made.extend(double::fig3(out, detail)?),
        "fig4" => made.extend(double::fig4(out, detail)?),
        "fig5" => made.extend(double::fig5(out, detail)?),
        "fig7" => made.extend(tunable::fig7(out, detail)?),
        "fig6-double" => made.extend(double::fig6_double(out, detail)?),
        "fig14" => made.extend(chain::fig14(out)?),
        "fe-array" => made.extend(fe_array::fe_array(out, detail)?),
        "fig13" => {
            let rec = out.join("records");
            let spec = "builtin:paper-standin";
            let mut points = Vec::new();
            for beta in detail.nstop_betas() {
                for f in detail.nstop_rates() {
                    points.push(KinkSpec {
                        landscape: spec.into(),
                        lt: 0.028,
                        f,
                        beta,
                        n: detail.kink_shells(),
                    });
                }
            }
            let recs = kink_sweep(&points, &rec.join("fig13.csv"), "fig13 N_stop")?;
            let model = model_for(spec, 0.028)?;
            let groups: Vec<_> = detail
                .nstop_betas()
                .iter()
                .map(|&b| {
                    (
                        b,
                        recs.iter()
                            .filter(|r| r.beta_kg_per_s == b)
                            .cloned()
                            .collect(),
                        model,
                    )
                })
                .collect();
            let dev = |lo: f64, hi: f64| {
                recs.iter()
                    .filter(|r| (lo..hi).contains(&(r.E_in_J / r.E_min_J)))
                    .filter_map(|r| {
                        r.n_stop_theory
                            .map(|t| (r.reached as f64 - r.front_at_e_in) / t - 1.0)
                    })
                    .map(f64::abs)
                    .fold(0.0, f64::max)
            };
            // the exact-gas continuum (lattice: with the lattice's rest
            // energy), over the points in [lo, hi) whose kink travels at
            // least 5 shells (about a width: below that the pulse dies
            // where it is launched)
            let dev_model = |lo: f64, hi: f64, lattice: bool| {
                recs.iter()
                    .filter(|r| (lo..hi).contains(&(r.E_in_J / r.E_min_J)))
                    .filter_map(|r| {
                        let t = if lattice {
                            r.n_stop_lattice
                        } else {
                            r.n_stop_nonlinear
                        };
                        t.filter(|&t| t >= 5.0)
                            .map(|t| (r.reached as f64 - r.front_at_e_in) / t - 1.0)
                    })
                    .map(f64::abs)
                    .fold(0.0, f64::max)
            };
            let fig = theory::n_stop(
                &groups,
                &format!(
                    "N_stop versus input energy (N = {}; analytic stand-in builtin:paper-standin)",
                    detail.kink_shells()
                ),
            )
            .caption(format!(
                "Discrete N_stop counted from where E_in is measured. Largest |discrete/continuum - 1|: \
                 {:.0} % for 1.15 <= E_in/E_min < 1.6, {:.0} % for 1 < E_in/E_min < 1.15 (the array \
                 carries kinks below the continuum E_min). With the exact air spring: {:.0} % for \
                 1.02 <= E_in/E_min < 1.6, {:.0} % below 1.02; with the lattice's rest energy too: \
                 {:.0} % for E_in/E_min < 1.6 (kinks that travel at least 5 shells). Above 1.6 the \
                 kinks are narrower than 4 shells and the array stops them sooner (up to {:.0} %). \
                 {FE_KINKS}",
                100.0 * dev(1.15, 1.6),
                100.0 * dev(1.0, 1.15),
                100.0 * dev_model(1.02, 1.6, false),
                100.0 * dev_model(0.0, 1.02, false),
                100.0 * dev_model(0.0, 1.6, true),
                100.0 * dev_model(1.6, 10.0, true)
            ));
            made.number("max_n_stop_deviation_1.15_to_1.6_E_min", dev(1.15, 1.6));
            made.number(
                "max_n_stop_deviation_lattice_below_1.6_E_min",
                dev_model(0.0, 1.6, true),
            );
            made.draw(&fig, &out.join("fig13-nstop"))?;
        }
        other => {
            if let Some((_, why)) = UNAVAILABLE.iter().find(|u| u.0 == other) {
                bail!("figure {other} cannot be drawn yet: {why}");
            }
            bail!(
                "unknown figure '{other}' (known: {})",
                FIGURES.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
            )
        }
    }
    Ok(made)
}

/// Figure 11's third panel: the same kink study on the three FE tables
/// (L_t = 28 mm, beta = 0), driven hard enough to launch pulses
/// ([`Detail::fe_kink_rates`]); the caption states how far they travel
/// and how far their speed lies from the continuum's.
fn fe_kinks(made: &mut Made, out: &Path, detail: Detail) -> Result<()> {
    let tables = [
        ("builtin:double-h12.5-t3", "FE H,T = 12.5, 3 mm"),
        ("builtin:double-h15-t4", "FE H,T = 15, 4 mm"),
        ("builtin:double-h17.5-t5", "FE H,T = 17.5, 5 mm"),
    ];
    let lt = 0.028;
    let points: Vec<KinkSpec> = tables
        .iter()
        .flat_map(|(spec, _)| {
            detail.fe_kink_rates().into_iter().map(move |f| KinkSpec {
                landscape: spec.to_string(),
                lt,
                f,
                beta: 0.0,
                n: detail.kink_shells(),
            })
        })
        .collect();
    let recs = kink_sweep(
        &points,
        &out.join("records").join("fig11-fe.csv"),
        "fig11 FE kinks",
    )?;
    let mut groups = Vec::new();
    let mut notes = Vec::new();
    for (spec, label) in tables {
        let pts: Vec<_> = recs
            .iter()
            .filter(|r| r.landscape == spec)
            .cloned()
            .collect();
        let model = model_for(spec, lt)?;
        // the exact-gas kink needs a linear dV for the paper coupling: the
        // FE tables have none, so only the fitted continuum is drawn
        let gas = theory::ExactGasCurve::default();
        let above: Vec<_> = pts.iter().filter(|r| r.E_in_J > r.E_min_J).collect();
        let launched: Vec<_> = above.iter().filter(|r| r.c_discrete.is_some()).collect();
        let reached = pts.iter().map(|r| r.reached).max().unwrap_or(0);
        let e_max = pts.iter().map(|r| r.E_in_J / r.E_min_J).fold(0.0, f64::max);
        let devs: Vec<f64> = launched
            .iter()
            .filter_map(|r| r.c_discrete.zip(r.c_theory))
            .map(|(d, t)| 100.0 * (d / t - 1.0))
            .collect();
        let w_th: Vec<f64> = launched.iter().filter_map(|r| r.w_theory).collect();
        let span = |v: &[f64], digits: usize| {
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if v.is_empty() {
                "-".to_string()
            } else if (hi - lo).abs() < 1e-12 {
                format!("{lo:.digits$}")
            } else {
                format!("{lo:.digits$} to {hi:.digits$}")
            }
        };
        let speeds = if devs.is_empty() {
            "no speed to compare".to_string()
        } else {
            format!(
                "speed {} % from the continuum (its width {} shells)",
                span(&devs, 0),
                span(&w_th, 1)
            )
        };
        notes.push(format!(
            "{spec}: w0 = {:.1} shells, E_in up to {e_max:.2} E_min, {} of {} drives launch a pulse \
             above E_min ({} travel far enough for a speed), every pulse stops within {reached} \
             shells; {speeds}",
            model.width_at_rest(),
            above.len(),
            pts.len(),
            launched.len(),
        ));
        made.number(
            &format!("fe_{}_reached_max", spec.trim_start_matches("builtin:")),
            reached as f64,
        );
        groups.push((label.to_string(), pts, model, gas));
    }
    let fig = theory::kink_versus_energy(
        &groups,
        false,
        &format!(
            "Kink speed on the FE tables (N = {}, beta = 0, L_t = 28 mm, f = {} 1/s)",
            detail.kink_shells(),
            detail
                .fe_kink_rates()
                .iter()
                .map(|f| format!("{f:.0}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    )
    // room above the curves for the legend (the markers lie low)
    .y_range(0.0, 500.0)
    .legend(plot::Legend::UpperLeft)
    .caption(format!(
        "Outside the continuum's regime: with the paper coupling the FE landscapes give kinks at \
         most 5 shells wide at rest (w0 below) and narrower in motion, and the lattice pins them. \
         The tanh drive of the other panels (f <= 135 1/s) launches no pulse above E_min on them; \
         these drives are 3 to 25 times faster. {}.",
        notes.join("; ")
    ));
    made.draw(&fig, &out.join("fig11-fe"))?;
    Ok(())
}

/// " (analytic stand-in landscape)" when the run used one.
pub fn stand_in_note(r: &ChainResult) -> String {
    if r.stand_in {
        " (analytic stand-in landscape)".into()
    } else {
        String::new()
    }
}
