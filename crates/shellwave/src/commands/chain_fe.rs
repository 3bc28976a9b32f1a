//! `shellwave chain --model fe`: the array resolved by finite elements
//! (crate `array`). The CLI parses, calls and prints; the model, the drive
//! and the ledger live in the library.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use array::{simulate, ArrayParams, ArrayShell, FeArray, Observer, Outcome, Record, RunParams};
use indicatif::{ProgressBar, ProgressStyle};
use shell::shells::DoubleShellParams;
use shell::{SingleShellParams, State};
use units::Dimension;

use crate::scenario::{Overrides, ScenarioFile};

/// The flags of the FE array (`--model fe`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct FeArgs {
    /// array model: reduced (the chain of reduced shells, default) | fe (every shell a
    /// full FE shell, integrated in time)
    #[arg(long, default_value = "reduced")]
    pub model: String,
    /// fe: shell kind: double (default) | single
    #[arg(long)]
    pub kind: Option<String>,
    /// fe: dome height H of each half's inner meridian, e.g. 15mm
    #[arg(long, allow_hyphen_values = true)]
    pub h: Option<String>,
    /// fe: wall thickness T of each half, e.g. 2mm
    #[arg(long, allow_hyphen_values = true)]
    pub t: Option<String>,
    /// fe: mesh of each half, N_ALONG,N_THROUGH[,GRADING] (default 32,4)
    #[arg(long)]
    pub mesh: Option<String>,
    /// fe: density, kg/m3 or g/cm3 (default: one whole shell weighs --m)
    #[arg(long, allow_hyphen_values = true)]
    pub density: Option<String>,
    /// fe: mass-proportional damping alpha, 1/s (default beta/m)
    #[arg(long, allow_hyphen_values = true)]
    pub alpha: Option<f64>,
    /// fe: stiffness-proportional damping beta_K, s (default 0)
    #[arg(long, allow_hyphen_values = true)]
    pub beta_k: Option<f64>,
    /// fe: spectral radius rho_inf of the generalized-alpha method, in [0, 1] (default 0.9)
    #[arg(long, allow_hyphen_values = true)]
    pub rho_inf: Option<f64>,
    /// fe: longest time step, e.g. 1ms
    #[arg(long, allow_hyphen_values = true)]
    pub dt_max: Option<String>,
    /// fe: local error tolerance of the displacements, times the mesh size (default 1e-5)
    #[arg(long, allow_hyphen_values = true)]
    pub tol: Option<f64>,
    /// fe: axial distance between neighbouring shells' clamp planes, for
    /// the check that shells do not touch (default: no check)
    #[arg(long, allow_hyphen_values = true)]
    pub spacing: Option<String>,
}

/// The JSON of `--model fe --json`.
#[derive(serde::Serialize)]
struct FeJson<'a> {
    scenario: &'a str,
    #[serde(flatten)]
    outcome: &'a Outcome,
}

fn quantity(text: &str, dim: Dimension, flag: &str) -> Result<f64> {
    let v = units::parse(text, dim).with_context(|| format!("--{flag}"))?;
    if !(v.is_finite() && v > 0.0) {
        bail!("--{flag} = {text} must be positive");
    }
    Ok(v)
}

fn density(text: &str) -> Result<f64> {
    let t = text.trim();
    let (num, scale) = if let Some(n) = t.strip_suffix("g/cm3") {
        (n, 1000.0)
    } else if let Some(n) = t.strip_suffix("kg/m3") {
        (n, 1.0)
    } else {
        (t, 1.0)
    };
    let v: f64 = num
        .trim()
        .parse()
        .map_err(|_| anyhow::anyhow!("--density '{text}': expected a number in kg/m3 or g/cm3"))?;
    if !(v.is_finite() && v > 0.0) {
        bail!("--density = {text} must be positive");
    }
    Ok(v * scale)
}

/// The 1-DOF chain's flags that mean nothing to the FE array.
fn reject_reduced_flags(o: &Overrides) -> Result<()> {
    let given = [
        ("landscape", o.landscape.is_some()),
        ("coupling", o.coupling.is_some()),
        ("interp", o.interp.is_some()),
        ("orientation", o.orientation.is_some()),
        ("rtol", o.rtol.is_some()),
        ("atol", o.atol.is_some()),
        ("dt-out", o.dt_out.is_some()),
        ("pitch", o.pitch.is_some()),
        ("tunable", !o.tunable.is_empty()),
    ];
    for (flag, on) in given {
        if on {
            bail!(
                "--{flag} does not apply to the FE array (--model fe): it belongs to the 1-DOF \
                 chain"
            );
        }
    }
    Ok(())
}

/// The FE flags given without `--model fe`.
pub fn reject_fe_flags(a: &FeArgs) -> Result<()> {
    let given = [
        ("kind", a.kind.is_some()),
        ("h", a.h.is_some()),
        ("t", a.t.is_some()),
        ("mesh", a.mesh.is_some()),
        ("density", a.density.is_some()),
        ("alpha", a.alpha.is_some()),
        ("beta-k", a.beta_k.is_some()),
        ("rho-inf", a.rho_inf.is_some()),
        ("dt-max", a.dt_max.is_some()),
        ("tol", a.tol.is_some()),
        ("spacing", a.spacing.is_some()),
    ];
    for (flag, on) in given {
        if on {
            bail!("--{flag} applies to the FE array only: add --model fe");
        }
    }
    Ok(())
}

/// Writes the run as it goes: `series.csv` (every step), `shapes.csv`
/// (every shell's faces at chosen times), with a progress bar.
struct Writer {
    series: Option<BufWriter<File>>,
    shapes: Option<BufWriter<File>>,
    shape_times: Vec<f64>,
    next_shape: usize,
    bar: Option<ProgressBar>,
    t_end: f64,
    records: Vec<Record>,
    faces: Vec<(usize, String)>,
    nodes: Vec<[f64; 2]>,
    curves: Vec<Vec<usize>>,
}

impl Writer {
    fn new(array: &FeArray, t_end: f64, out: Option<&Path>, progress: bool) -> Result<Self> {
        let mut faces = Vec::new();
        let mut curves = Vec::new();
        for (j, s) in array.shells.iter().enumerate() {
            for f in [&s.lower_face, &s.upper_face] {
                faces.push((j, f.rsplit('/').next().unwrap_or(f).to_string()));
                let mut nodes: Vec<usize> = Vec::new();
                for seg in array.problem.mesh.curve(f) {
                    for &a in seg {
                        if nodes.last() != Some(&a) {
                            nodes.push(a);
                        }
                    }
                }
                curves.push(nodes);
            }
        }
        let (series, shapes) = match out {
            Some(dir) => {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("cannot create {}", dir.display()))?;
                let mut s = BufWriter::new(File::create(dir.join("series.csv"))?);
                let n = array.params.n;
                let mut head = vec!["t_s".to_string(), "h_s".into()];
                head.extend((1..=n).map(|j| format!("u{j}_m")));
                head.extend((0..=n).map(|j| format!("p{j}_Pa")));
                head.extend(
                    ["kinetic_J", "potential_J", "dissipated_J", "input_J"].map(String::from),
                );
                writeln!(s, "{}", head.join(","))?;
                let mut sh = BufWriter::new(File::create(dir.join("shapes.csv"))?);
                writeln!(sh, "t_s,shell,face,r_m,z_m")?;
                (Some(s), Some(sh))
            }
            None => (None, None),
        };
        let bar = progress.then(|| {
            let b = ProgressBar::new(1000);
            b.set_style(
                ProgressStyle::with_template("{bar:30} t = {msg} [{elapsed_precise}, eta {eta}]")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            b
        });
        Ok(Self {
            series,
            shapes,
            shape_times: (0..=8).map(|k| t_end * k as f64 / 8.0).collect(),
            next_shape: 0,
            bar,
            t_end,
            records: Vec::new(),
            faces,
            nodes: array.problem.mesh.nodes.clone(),
            curves,
        })
    }

    fn write_shape(&mut self, t: f64, state: &State) -> std::io::Result<()> {
        let Some(sh) = self.shapes.as_mut() else {
            return Ok(());
        };
        for ((j, face), nodes) in self.faces.iter().zip(&self.curves) {
            for &a in nodes {
                let x = self.nodes[a];
                let u = state.displacement[a];
                writeln!(
                    sh,
                    "{t:.9e},{},{face},{:.9e},{:.9e}",
                    j + 1,
                    x[0] + u[0],
                    x[1] + u[1]
                )?;
            }
        }
        sh.flush()
    }
}

impl Observer for Writer {
    fn record(&mut self, r: &Record, state: &State, switched: usize) -> Result<(), String> {
        let io = |e: std::io::Error| e.to_string();
        if let Some(s) = self.series.as_mut() {
            let mut row = vec![format!("{:.9e}", r.t), format!("{:.3e}", r.h)];
            row.extend(r.u.iter().map(|v| format!("{v:.9e}")));
            row.extend(r.pressure.iter().map(|v| format!("{v:.6e}")));
            let l = r.ledger;
            row.extend([l.kinetic, l.potential, l.dissipated, l.input].map(|v| format!("{v:.9e}")));
            writeln!(s, "{}", row.join(",")).map_err(io)?;
            s.flush().map_err(io)?;
        }
        while self.next_shape < self.shape_times.len()
            && r.t >= self.shape_times[self.next_shape] * (1.0 - 1e-9)
        {
            self.write_shape(r.t, state).map_err(io)?;
            self.next_shape += 1;
        }
        if let Some(b) = &self.bar {
            b.set_position((1000.0 * r.t / self.t_end) as u64);
            b.set_message(format!("{:.4} s, {switched} switched", r.t));
        }
        self.records.push(r.clone());
        Ok(())
    }
}

/// Runs the FE array for the scenario `file` with the chain's `overrides`
/// and the FE flags.
pub fn run(
    file: &ScenarioFile,
    overrides: &Overrides,
    fe: &FeArgs,
    json: bool,
    out: Option<&PathBuf>,
    modified: bool,
) -> Result<()> {
    reject_reduced_flags(overrides)?;
    let (array, run) = build(file, fe, !json)?;
    let mut writer = Writer::new(
        &array,
        run.t_end,
        out.map(|p| p.as_path()),
        !json && std::io::IsTerminal::is_terminal(&std::io::stderr()),
    )?;
    let outcome = simulate(&array, &run, &mut writer)?;
    if let Some(b) = &writer.bar {
        b.finish_and_clear();
    }
    if let Some(dir) = out {
        write_plots(&array, &writer.records, dir)?;
        std::fs::write(
            dir.join("result.json"),
            serde_json::to_string_pretty(&outcome)?,
        )?;
    }
    if json {
        println!(
            "{}",
            serde_json::to_string(&FeJson {
                scenario: &file.origin,
                outcome: &outcome,
            })?
        );
    } else {
        print_summary(file, &outcome, modified);
        if let Some(dir) = out {
            println!("results written to {}", dir.display());
        }
    }
    if let Some(why) = &outcome.stopped {
        bail!(
            "the FE array stopped early at t = {:.6} s: {why}",
            outcome.t_reached
        );
    }
    Ok(())
}

/// The FE array and its run for the scenario `file` and the FE flags (the
/// chain's flags already applied to `file`); `verbose` says what it builds.
pub fn build(file: &ScenarioFile, fe: &FeArgs, verbose: bool) -> Result<(FeArray, RunParams)> {
    let sc = file.build()?;
    let first = sc
        .shells
        .first()
        .ok_or_else(|| anyhow::anyhow!("the scenario has no shells"))?;
    let profile_and_mesh = |profile: &mut shell::ShellProfile,
                            mesh: &mut shell::mesh::shell::ShellMeshParams|
     -> Result<()> {
        if let Some(h) = &fe.h {
            profile.height = quantity(h, Dimension::Length, "h")?;
        }
        if let Some(t) = &fe.t {
            profile.thickness = quantity(t, Dimension::Length, "t")?;
        }
        if let Some(m) = &fe.mesh {
            let g = mesh.grading;
            *mesh = crate::commands::shell::parse_mesh(m)?;
            if m.split(',').count() < 3 {
                mesh.grading = g;
            }
        }
        Ok(())
    };
    let shell = match fe.kind.as_deref().unwrap_or("double") {
        "double" => {
            let mut p = DoubleShellParams::default();
            profile_and_mesh(&mut p.profile, &mut p.mesh)?;
            ArrayShell::Double(p)
        }
        "single" => {
            let mut p = SingleShellParams::default();
            profile_and_mesh(&mut p.profile, &mut p.mesh)?;
            ArrayShell::Single(p)
        }
        k => bail!("--kind {k}: expected double or single"),
    };
    let params = ArrayParams {
        n: sc.shells.len(),
        shell,
        tube_length: sc.tubes.length,
        tube_radius: sc.tubes.radius,
        p_atm: sc.tubes.p_atm,
        density: fe.density.as_deref().map(density).transpose()?,
        shell_mass: first.mass,
        outlet: sc.outlet,
        direction: sc.direction,
        excitation: sc.excitation,
        spacing: fe
            .spacing
            .as_deref()
            .map(|s| quantity(s, Dimension::Length, "spacing"))
            .transpose()?,
    };
    params.validate()?;
    let newton = shell::solver::NewtonParams::default();
    if verbose {
        eprintln!("building {} {} shells ...", params.n, params.shell.kind());
    }
    let array = FeArray::build(params, &newton)?;
    let mut run = RunParams::study(&array, sc.solver.t_end);
    run.damping.mass = fe.alpha.unwrap_or(first.damping / array.shell_mass);
    if let Some(b) = fe.beta_k {
        run.damping.stiffness = b;
    }
    run.dynamics.rho_inf = fe.rho_inf.unwrap_or(0.9);
    run.dynamics.tolerance = fe.tol.unwrap_or(1e-5);
    if let Some(d) = &fe.dt_max {
        run.dynamics.dt_max = quantity(d, Dimension::Time, "dt-max")?;
    }
    run.dynamics.validate()?;
    if run.damping.mass < 0.0 || !run.damping.mass.is_finite() {
        bail!("--alpha = {} must not be negative", run.damping.mass);
    }
    if run.damping.stiffness < 0.0 || !run.damping.stiffness.is_finite() {
        bail!("--beta-k = {} must not be negative", run.damping.stiffness);
    }
    Ok((array, run))
}

fn write_plots(array: &FeArray, records: &[Record], dir: &Path) -> Result<()> {
    use plot::{Figure, Series};
    if records.len() < 2 {
        return Ok(());
    }
    let h = array.half_travel;
    let t: Vec<f64> = records.iter().map(|r| r.t * 1e3).collect();
    let mut poles = Figure::new(
        "FE array: pole of every shell (offset by its index)",
        "t (ms)",
        "j + u_j / (2 H_d)",
    );
    for j in 0..array.params.n {
        let y: Vec<f64> = records
            .iter()
            .map(|r| j as f64 + r.u[j] / (2.0 * h))
            .collect();
        poles.push(Series::line(format!("shell {}", j + 1), t.clone(), y).color(j));
    }
    plot::render(&poles, &dir.join("poles"))?;
    let mut pressures = Figure::new("FE array: tube pressures", "t (ms)", "gauge pressure (kPa)");
    for k in 0..=array.params.n {
        let y: Vec<f64> = records.iter().map(|r| r.pressure[k] * 1e-3).collect();
        pressures.push(Series::line(format!("tube {k}"), t.clone(), y).color(k));
    }
    plot::render(&pressures, &dir.join("pressures"))?;
    Ok(())
}

/// What the study saw for its published array cases (spec 4; issue 18):
/// shells switched of N. The 10 psi (69 kPa) pulse is the experiment that
/// carried the N = 10 wave through; the counts of the 15-25 psi pulses are
/// not stated.
pub(crate) fn published(origin: &str) -> Option<(usize, usize)> {
    let stem = origin
        .strip_prefix("built-in scenario '")?
        .strip_suffix('\'')?;
    published_case(stem)
}

/// The study's outcomes of its published cases: built-in scenario,
/// shells switched, of how many.
pub(crate) const PUBLISHED: &[(&str, usize, usize)] = &[
    ("n10-forward", 10, 10),
    ("n10-backward", 10, 10),
    ("p10psi-forward", 10, 10),
    ("p10psi-backward", 10, 10),
    ("n12-forward", 6, 12),
];

/// `(switched, of)` the study reports for the built-in scenario `stem`.
pub(crate) fn published_case(stem: &str) -> Option<(usize, usize)> {
    PUBLISHED
        .iter()
        .find(|p| p.0 == stem)
        .map(|&(_, s, n)| (s, n))
}

fn print_summary(file: &ScenarioFile, o: &Outcome, modified: bool) {
    println!(
        "shellwave chain --model fe — {}{}",
        file.description.as_deref().unwrap_or(&file.origin),
        if modified {
            " (modified by the command-line flags)"
        } else {
            ""
        }
    );
    println!(
        "  {} {} shells as full FE shells ({} unknowns), rho {:.1} kg/m3 (shell {:.1} g, \
         {:.1} g moving), H_d {:.3} mm",
        o.n,
        o.kind,
        o.dofs,
        o.density_kg_m3,
        o.shell_mass_kg * 1e3,
        o.moving_mass_kg * 1e3,
        o.half_travel_m * 1e3
    );
    println!(
        "  lowest shell mode {:.1} Hz, damping ratio {:.3}",
        o.shell_omega_rad_s / (2.0 * std::f64::consts::PI),
        o.shell_damping_ratio
    );
    println!("  switched: {} of {}", o.switched, o.n);
    if let (Some((seen, n)), false) = (published(&file.origin), modified) {
        if seen != o.switched {
            println!(
                "  the study: {seen} of {n} switched (experiment and its 1-DOF model); the FE \
                 array disagrees (docs/fe-array.md)"
            );
        }
    }
    println!("  shell   arrival (ms)   final u (mm)   largest swept volume (ml)");
    for j in 0..o.n {
        println!(
            "  {:5}   {:>12}   {:>12.3}   {:>25.3}",
            j + 1,
            o.arrival_times_s[j].map_or("-".into(), |t| format!("{:.3}", t * 1e3)),
            o.shells[j].final_u_m * 1e3,
            o.shells[j].max_swept_volume_m3 * 1e6
        );
    }
    let e = &o.energy;
    println!(
        "  energy: input {:.4} mJ, dissipated {:.4} mJ, final {:.4} mJ, balance error {:.2e}",
        e.input_j * 1e3,
        e.dissipated_j * 1e3,
        e.final_j * 1e3,
        e.balance_error
    );
    println!(
        "  {} time steps ({} rejected), {} Newton iterations, {:.1} s",
        o.time_steps, o.rejected_steps, o.newton_iterations, o.wall_s
    );
}

#[cfg(test)]
mod tests {
    use super::published;

    #[test]
    fn the_published_cases_carry_the_studys_outcome() {
        assert_eq!(published("built-in scenario 'n10-forward'"), Some((10, 10)));
        assert_eq!(
            published("built-in scenario 'n10-backward'"),
            Some((10, 10))
        );
        assert_eq!(published("built-in scenario 'n12-forward'"), Some((6, 12)));
        assert_eq!(
            published("built-in scenario 'p10psi-forward'"),
            Some((10, 10))
        );
        assert_eq!(published("built-in scenario 'p15psi-forward'"), None);
        assert_eq!(published("my.toml"), None);
    }
}
