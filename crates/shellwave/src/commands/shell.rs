//! `shellwave shell`: finite-element analysis of one shell (spec section 3).
//!
//! `--kind single` (default: the fabricated shell, R = 25.4, H = 15,
//! T = 2, S = 20 mm, mu = 83 kPa, clamped rim) runs [`shell::analyse_single`]:
//! the inflation/deflation path through snap-through, the stationary states
//! at p = 0 with their stability, bistability, U_b, U_r, the limit
//! pressures, and two landscapes. `--kind sphere` runs the thick sphere
//! under volume control (verification, spec section 7).
//!
//! Files in `--out DIR`: `path.csv` (`dv_m3, p_Pa, u_pole_m, U_J, stable,
//! leg, branch, snap`), `landscape.csv` (the minimum energy path, in the
//! array's CSV schema and sign convention, with the command as metadata),
//! `landscape_loaded.csv` (the study's pressure-loaded path, snap bridged),
//! `stationary.csv`, `analysis.json` and the plots `p_dv`, `u_pole_dv`,
//! `energy_u` (PNG + SVG).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use plot::{render, Figure, Series};
use serde::Serialize;
use shell::analysis::{analyse_double_observed, analyse_tunable, Branch, PathRecord};
use shell::analysis::{LandscapePoint, ShellAnalysis};
use shell::mesh::shell::ShellMeshParams;
use shell::profile::{InnerCurve, MeridianTable, ShellProfile};
use shell::shells::{DoubleShell, DoubleShellParams, TunableShell, TunableShellParams};
use shell::{
    analyse_single_observed, AnalysisObserver, AnalysisParams, RimSupport, SingleShell,
    SingleShellParams,
};
use units::Dimension;

/// Which shell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Kind {
    /// a single shell (spec 1.1)
    Single,
    /// a glued, prestressed double shell (spec 1.2): two single shells of
    /// the given R, H, T, S pressed flat, glued and released
    Double,
    /// a tunable shell (spec 1.3): a double shell of a stiffer rubber
    /// (--mu-double) between two caps (--cap-h, --cap-t, rubber --mu),
    /// with sealed cavities of air and water (--prefill1, --prefill2)
    Tunable,
    /// a thick sphere under internal volume control (verification, spec 7)
    Sphere,
}

/// Rim boundary condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Support {
    /// both rim faces held between rigid plates (default, as in the experiments)
    ClampedRim,
    /// clamped-rim, and the dome kept out of the rigid plates (contact at the clamp corner)
    ClampedPlates,
    /// rim between rigid plates with edges rounded to R/25 (1 mm) (clamped where the flat faces hold it; contact nearer the hole)
    RoundedPlates,
    /// only the outer edge r = R + S clamped
    OuterEdge,
    /// the rim resting on a rigid base (outer edge clamped; the rim may lift off, not sink)
    OnBase,
}

/// Arguments of `shellwave shell`.
#[derive(Debug, Args)]
pub struct ShellArgs {
    /// shell kind
    #[arg(long, value_enum, default_value = "single")]
    pub kind: Kind,
    /// dome height H of the inner meridian
    #[arg(long, default_value = "15mm", allow_hyphen_values = true)]
    pub h: String,
    /// wall thickness T
    #[arg(long, default_value = "2mm", allow_hyphen_values = true)]
    pub t: String,
    /// base radius R of the dome
    #[arg(long, default_value = "25.4mm", allow_hyphen_values = true)]
    pub r: String,
    /// single shells: the dome's inner meridian from a CSV file of points
    /// (columns r_m,z_m or r_mm,z_mm; pole first at r = 0, foot last),
    /// instead of the cubic of --h and --r (R and H are then the curve's)
    #[arg(long, value_name = "FILE", conflicts_with_all = ["h", "r"])]
    pub meridian: Option<PathBuf>,
    /// width S of the flat rim
    #[arg(long, default_value = "20mm", allow_hyphen_values = true)]
    pub s: String,
    /// shear modulus mu of the rubber
    #[arg(long, default_value = "83kPa", allow_hyphen_values = true)]
    pub mu: String,
    /// rim support
    #[arg(long, value_enum, default_value = "clamped-rim")]
    pub support: Support,
    /// elements along the meridian and through the thickness, and optionally
    /// the grading toward pole and foot in [0, 1) (default 0.5), e.g. 32,4 or 64,8,0.8
    #[arg(long)]
    pub mesh: Option<String>,
    /// skip the minimum energy path (faster; no landscape.csv)
    #[arg(long)]
    pub no_mep: bool,
    /// skip the stability classification of every path point
    #[arg(long)]
    pub no_classify: bool,
    /// check stability against the non-axisymmetric harmonics 1..=N at every
    /// path point and stationary state (0: skip; harmonic_mode.csv and
    /// harmonic_mode.png/svg draw the first unstable global mode)
    #[arg(long, default_value_t = 12)]
    pub harmonics: usize,
    /// also trace the deflation by pseudo-arc-length continuation through the
    /// volume limit points and along the unstable branches (arclength.csv)
    #[arg(long)]
    pub arc_length: bool,
    /// sphere: inner radius A
    #[arg(long)]
    pub inner_radius: Option<String>,
    /// sphere: outer radius B
    #[arg(long)]
    pub outer_radius: Option<String>,
    /// sphere: largest volume change of the whole cavity
    #[arg(long)]
    pub dv_max: Option<String>,
    /// mass of the shell for the array model, written into the landscapes'
    /// metadata (`# mass_kg`), e.g. 30g
    #[arg(long, allow_hyphen_values = true)]
    pub mass: Option<String>,
    /// the deepest deflation the branches and the pressure-loaded
    /// landscape (`landscape_loaded.csv`) reach, as the volume expelled
    /// from the natural state, e.g. 80ml (default: 1.25 times the inverted
    /// state's); far enough for an inlet pulse that inflates the shell past
    /// its inverted state
    #[arg(long, allow_hyphen_values = true)]
    pub reach: Option<String>,
    /// double shells: also sample the shell of a tanh drive, its pole cap
    /// (r <= T of the bond surface) held from the up to the down state
    /// while a cavity pressure of 0 to 20 kPa pushes back, and write
    /// `drive.csv` (the chain's `--drive-table`; needs --out)
    #[arg(long)]
    pub drive_table: bool,
    /// output folder
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// double shells: after the analysis, re-solve the up state and the
    /// barrier's saddle on another mesh (N_ALONG,N_THROUGH[,GRADING];
    /// repeatable) and report U_b there (`refinement` in the JSON)
    #[arg(long)]
    pub refine: Vec<String>,
    /// tunable shells: water injected into cavity 1 (below the double
    /// shell, away from its natural state), e.g. 10ml
    #[arg(long, default_value = "0ml")]
    pub prefill1: String,
    /// tunable shells: water injected into cavity 2 (above the double
    /// shell, where its natural state bulges), e.g. 20ml
    #[arg(long, default_value = "0ml")]
    pub prefill2: String,
    /// tunable shells: shear modulus of the double shell's rubber (Elite
    /// Double 32; default estimated from its Shore hardness, see docs/fe.md)
    #[arg(long, default_value = "288kPa")]
    pub mu_double: String,
    /// tunable shells: dome height of the caps
    #[arg(long, default_value = "12mm")]
    pub cap_h: String,
    /// tunable shells: wall thickness of the caps (and of the spacer rings)
    #[arg(long, default_value = "1mm")]
    pub cap_t: String,
    /// print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

fn volume(text: &str, what: &str) -> Result<f64> {
    let v = units::parse(text, Dimension::Volume).with_context(|| format!("--{what}"))?;
    if !(v.is_finite() && v >= 0.0) {
        bail!("--{what} = {text} must be a volume that is not negative");
    }
    Ok(v)
}

fn length(text: &str, what: &str) -> Result<f64> {
    let v = units::parse(text, Dimension::Length).with_context(|| format!("--{what}"))?;
    if !v.is_finite() {
        bail!("--{what} = {text} is not finite");
    }
    Ok(v)
}

fn pressure(text: &str, what: &str) -> Result<f64> {
    let v = units::parse(text, Dimension::Pressure).with_context(|| format!("--{what}"))?;
    if !(v.is_finite() && v > 0.0) {
        bail!("--{what} = {text} must be a positive pressure");
    }
    Ok(v)
}

/// Parses `--mesh N_ALONG,N_THROUGH[,GRADING]` (whole counts between
/// the coarsest meaningful mesh and 2000 x 200; grading toward pole and
/// foot in [0, 1), default 0.5). Used by `shellwave shell` and `map`.
pub fn parse_mesh(text: &str) -> Result<ShellMeshParams> {
    use shell::mesh::shell::{MIN_ALONG, MIN_THROUGH};
    let bad = || {
        anyhow::anyhow!(
            "--mesh '{text}': expected N_ALONG,N_THROUGH[,GRADING] (whole numbers, e.g. 32,4 \
             or 64,8,0.8; at least {MIN_ALONG},{MIN_THROUGH})"
        )
    };
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let (a, t, g) = match parts.as_slice() {
        [a, t] => (a, t, None),
        [a, t, g] => (a, t, Some(g)),
        _ => return Err(bad()),
    };
    let n_along: usize = a.parse().map_err(|_| bad())?;
    let n_through: usize = t.parse().map_err(|_| bad())?;
    if n_along < MIN_ALONG || n_through < MIN_THROUGH {
        bail!(
            "--mesh '{text}': too coarse (at least {MIN_ALONG} elements along and \
             {MIN_THROUGH} through the thickness)"
        );
    }
    if n_along > 2000 || n_through > 200 {
        bail!("--mesh '{text}': too fine (at most 2000 along and 200 through the thickness)");
    }
    let mut mesh = ShellMeshParams {
        n_along,
        n_through,
        ..ShellMeshParams::default()
    };
    if let Some(g) = g {
        mesh.grading = g.parse().map_err(|_| {
            anyhow::anyhow!("--mesh '{text}': GRADING '{g}' is not a number in [0, 1)")
        })?;
        if !(0.0..1.0).contains(&mesh.grading) {
            bail!("--mesh '{text}': grading = {g} must lie in [0, 1)");
        }
    }
    Ok(mesh)
}

/// JSON summary of a single-shell analysis.
#[derive(Debug, Serialize)]
pub struct ShellSummary {
    /// shell kind
    pub kind: &'static str,
    /// rim support used
    pub support: String,
    /// R, H, T, S (m) and mu (Pa)
    pub geometry: ShellProfile,
    /// shear modulus (Pa)
    pub mu_pa: f64,
    /// mesh
    pub mesh: ShellMeshParams,
    /// unknowns
    pub unknowns: usize,
    /// bistable
    pub bistable: bool,
    /// stable states' pole displacements (mm)
    pub stable_states_mm: Vec<f64>,
    /// U_b (J)
    #[serde(rename = "energy_barrier_J")]
    pub energy_barrier_j: Option<f64>,
    /// U_r (J)
    #[serde(rename = "energy_release_J")]
    pub energy_release_j: Option<f64>,
    /// U_b / (mu R H T)
    pub energy_barrier_normalised: Option<f64>,
    /// U_r / (mu R H T)
    pub energy_release_normalised: Option<f64>,
    /// p_i,max (Pa)
    #[serde(rename = "p_max_Pa")]
    pub p_max_pa: Option<f64>,
    /// p_d,min (Pa)
    #[serde(rename = "p_min_Pa")]
    pub p_min_pa: Option<f64>,
    /// stationary states at p = 0
    pub stationary: Vec<shell::analysis::StationaryState>,
    /// barrier of the minimum energy path (max U along it between the two
    /// minima minus U natural, J)
    #[serde(rename = "mep_barrier_J")]
    pub mep_barrier_j: Option<f64>,
    /// the harmonics n >= 1 checked (empty: none)
    pub harmonics_checked: Vec<usize>,
    /// the first point of the volume-controlled path unstable to a global
    /// mode of some n >= 1, or null
    pub first_nonaxisymmetric_instability: Option<shell::analysis::NonAxisymmetricOnset>,
    /// the barrier's saddle is a 3D saddle (stable to every harmonic
    /// checked); false: the 3D barrier is lower; null: not checked
    pub barrier_saddle_3d: Option<bool>,
    /// continuation steps
    pub steps: usize,
    /// Newton iterations (and relaxation solves)
    pub newton_iterations: usize,
    /// wall time (s)
    pub wall_s: f64,
    /// observations of the analysis
    pub notes: Vec<String>,
    /// files written
    pub files: Vec<String>,
    /// double shells: H_d, residual stress, the flat state
    #[serde(skip_serializing_if = "Option::is_none")]
    pub double: Option<DoubleSummary>,
    /// the user's meridian, if the dome follows one
    #[serde(skip_serializing_if = "Option::is_none")]
    pub meridian: Option<MeridianSummary>,
    /// tunable shells: the cavities, the pre-fills, contact
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tunable: Option<TunableSummary>,
}

/// Tunable-shell results beyond those of a single shell.
#[derive(Debug, Clone, Serialize)]
pub struct TunableSummary {
    /// water in cavities 1 and 2 (m^3)
    pub prefill_m3: [f64; 2],
    /// shear modulus of the double shell (Pa)
    pub mu_double_pa: f64,
    /// the caps: R, H, T, S (m)
    pub cap: ShellProfile,
    /// pole height of the double shell above its flat state, natural and inverted (m)
    pub pole_heights_m: [f64; 2],
    /// gauge pressures of cavities 1 and 2, natural state (Pa)
    pub natural_cavity_pressures_pa: [f64; 2],
    /// the same, inverted state (Pa)
    pub inverted_cavity_pressures_pa: [f64; 2],
    /// air each cavity held when sealed (m^3)
    pub sealed_air_m3: [f64; 2],
    /// largest contact pressure between the double shell and a cap at the stationary states (Pa)
    pub max_contact_pressure_pa: f64,
    /// largest overlap the contact penalty allows there (m)
    pub max_penetration_m: f64,
}

/// The dome of a `--meridian` run.
#[derive(Debug, Clone, Serialize)]
pub struct MeridianSummary {
    /// the file read
    pub file: PathBuf,
    /// its points
    pub points: usize,
    /// foot radius R (m)
    #[serde(rename = "R_m")]
    pub r_m: f64,
    /// pole height H (m)
    #[serde(rename = "H_m")]
    pub h_m: f64,
    /// the largest wall thickness it admits: the smallest concave-side radius of curvature (m)
    pub thickness_limit_m: f64,
}

fn landscape_meta(
    args_line: &str,
    a: &ShellAnalysis,
    which: &str,
    mass: Option<f64>,
) -> Vec<(String, String)> {
    let mut meta = vec![
        ("source".into(), format!("shellwave FE, {which}")),
        ("command".into(), args_line.to_string()),
        ("support".into(), a.support.to_string()),
        (
            "convention".into(),
            "u_pole_m = downward pole travel from the natural state; dV_m3 = volume expelled \
             from the cavity; p_Pa = cavity pressure (0 on the minimum energy path)"
                .into(),
        ),
    ];
    if let Some(m) = mass {
        meta.push(("mass_kg".into(), format!("{m}")));
    }
    meta
}

fn reach(args: &ShellArgs) -> Result<Option<f64>> {
    let Some(text) = &args.reach else {
        return Ok(None);
    };
    let v = volume(text, "reach")?;
    if v <= 0.0 {
        bail!("--reach = {text} must be a positive volume");
    }
    Ok(Some(v))
}

fn mass(args: &ShellArgs) -> Result<Option<f64>> {
    let Some(text) = &args.mass else {
        return Ok(None);
    };
    let v = units::parse(text, Dimension::Mass).context("--mass")?;
    if !(v.is_finite() && v > 0.0) {
        bail!("--mass = {text} must be a positive mass");
    }
    Ok(Some(v))
}

fn write_landscape(
    path: &Path,
    a: &ShellAnalysis,
    points: &[LandscapePoint],
    meta: Vec<(String, String)>,
) -> Result<()> {
    // strictly increasing in the array convention (u = -u_pole), points
    // closer than 1e-4 of the travel merged (a descent that settles slowly
    // into a minimum leaves clusters of points there whose differences are
    // noise: a steep spurious dV(u) between them)
    let mut pts: Vec<LandscapePoint> = points.to_vec();
    pts.sort_by(|x, y| y.u_pole_m.total_cmp(&x.u_pole_m));
    let span = pts
        .first()
        .zip(pts.last())
        .map_or(0.0, |(f, l)| (f.u_pole_m - l.u_pole_m).abs());
    let mut kept: Vec<LandscapePoint> = Vec::with_capacity(pts.len());
    for p in pts {
        if kept
            .last()
            .is_none_or(|l| l.u_pole_m - p.u_pole_m > 1e-4 * span)
        {
            kept.push(p);
        }
    }
    let copy = ShellAnalysis {
        landscape: kept,
        ..a.clone()
    };
    std::fs::write(path, copy.landscape_csv(&meta))
        .with_context(|| format!("cannot write {}", path.display()))
}

fn write_path_csv(path: &Path, a: &ShellAnalysis) -> Result<()> {
    write_path_records(path, &a.path)
}

fn write_path_records(path: &Path, records: &[PathRecord]) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    w.write_record([
        "dv_m3", "p_Pa", "u_pole_m", "U_J", "stable", "leg", "branch", "snap",
    ])?;
    for r in records {
        w.write_record([
            format!("{:.9e}", r.dv_m3),
            format!("{:.6e}", r.p_pa),
            format!("{:.9e}", r.u_pole_m),
            format!("{:.9e}", r.energy_j),
            r.stable.map_or(String::new(), |s| s.to_string()),
            r.leg.to_string(),
            format!("{:?}", r.branch).to_lowercase(),
            r.snap.to_string(),
        ])?;
    }
    w.flush()?;
    Ok(())
}

fn write_stationary(path: &Path, a: &ShellAnalysis) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    w.write_record(["u_pole_m", "dv_m3", "U_J", "index", "kind", "source"])?;
    for s in &a.stationary {
        w.write_record([
            format!("{:.9e}", s.u_pole_m),
            format!("{:.9e}", s.dv_m3),
            format!("{:.9e}", s.energy_j),
            s.index.to_string(),
            format!("{:?}", s.kind).to_lowercase(),
            s.source.clone(),
        ])?;
    }
    w.flush()?;
    Ok(())
}

/// The first unstable harmonic mode: per node, its position in the state
/// and the amplitudes of `(u_r cos, u_z cos, u_theta sin)(n theta)`.
fn write_harmonic_mode(
    path: &Path,
    mesh: &shell::Mesh,
    state: &shell::State,
    mode: &shell::harmonics::HarmonicMode,
) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    w.write_record(["node", "r_m", "z_m", "n", "a_r", "b_z", "c_theta"])?;
    for (k, ((x, u), m)) in mesh
        .nodes
        .iter()
        .zip(&state.displacement)
        .zip(&mode.shape)
        .enumerate()
    {
        w.write_record([
            k.to_string(),
            format!("{:.9e}", x[0] + u[0]),
            format!("{:.9e}", x[1] + u[1]),
            mode.n.to_string(),
            format!("{:.6e}", m[0]),
            format!("{:.6e}", m[1]),
            format!("{:.6e}", m[2]),
        ])?;
    }
    w.flush()?;
    Ok(())
}

fn plots(dir: &Path, a: &ShellAnalysis, files: &mut Vec<String>) -> Result<()> {
    let caption = format!("{}", a.support);
    // p-dV and u-dV by leg
    let mut pv = Figure::new("Pressure-volume path", "dV (ml)", "p (Pa)").caption(&caption);
    let mut uv = Figure::new("Pole displacement", "dV (ml)", "u_pole (mm)").caption(&caption);
    let names = ["deflation", "inflation", "back to dV = 0"];
    for (leg, name) in names.iter().enumerate() {
        let rows: Vec<_> = a.path.iter().filter(|r| r.leg == leg).collect();
        if rows.is_empty() {
            continue;
        }
        let dv: Vec<f64> = rows.iter().map(|r| r.dv_m3 * 1e6).collect();
        let p: Vec<f64> = rows.iter().map(|r| r.p_pa).collect();
        let u: Vec<f64> = rows.iter().map(|r| r.u_pole_m * 1e3).collect();
        pv.push(Series::line(*name, dv.clone(), p).color(leg));
        uv.push(Series::line(*name, dv, u).color(leg));
    }
    let pv = pv.hline(0.0, "p = 0");
    let mut eu = Figure::new("Energy landscape", "u_pole (mm)", "U (mJ)").caption(&caption);
    if !a.mep.is_empty() {
        eu.push(Series::line(
            "minimum energy path",
            a.mep.iter().map(|p| p.u_pole_m * 1e3).collect::<Vec<_>>(),
            a.mep.iter().map(|p| p.energy_j * 1e3).collect::<Vec<_>>(),
        ));
    }
    if !a.landscape.is_empty() {
        eu.push(
            Series::line(
                "pressure-loaded path (snap bridged)",
                a.landscape
                    .iter()
                    .map(|p| p.u_pole_m * 1e3)
                    .collect::<Vec<_>>(),
                a.landscape
                    .iter()
                    .map(|p| p.energy_j * 1e3)
                    .collect::<Vec<_>>(),
            )
            .dashed()
            .color(1),
        );
    }
    let st = &a.stationary;
    if !st.is_empty() {
        eu.push(Series::markers(
            "stationary states (p = 0)",
            st.iter().map(|s| s.u_pole_m * 1e3).collect::<Vec<_>>(),
            st.iter().map(|s| s.energy_j * 1e3).collect::<Vec<_>>(),
        ));
    }
    for (fig, stem) in [(pv, "p_dv"), (uv, "u_pole_dv"), (eu, "energy_u")] {
        for f in render(&fig, &dir.join(stem))? {
            files.push(f.display().to_string());
        }
    }
    Ok(())
}

/// Arc-length deflation from the natural state to twice the cavity volume
/// (or until the step collapses), with the controlled index of every point.
fn write_arc_length(
    dir: &Path,
    shell: &SingleShell,
    files: &mut Vec<String>,
    verbose: bool,
) -> Result<()> {
    use shell::continuation::arclength::{trace_arc_length, ArcLengthParams};
    let p = &shell.problem;
    let start = p.reference_state();
    let v0 = p.cavity_volume(&start);
    let path = trace_arc_length(
        p,
        &start,
        -1.0,
        -2.0 * v0,
        0.5 * v0,
        &ArcLengthParams::for_volume(v0),
    )
    .context("arc-length continuation")?;
    let f = dir.join("arclength.csv");
    let mut w =
        csv::Writer::from_path(&f).with_context(|| format!("cannot write {}", f.display()))?;
    w.write_record(["s", "dv_m3", "p_Pa", "U_J", "controlled_index"])?;
    for q in &path.points {
        w.write_record([
            format!("{:.6e}", q.s),
            format!("{:.9e}", q.volume_change),
            format!("{:.6e}", q.pressure),
            format!("{:.9e}", q.energy),
            q.controlled_index.map_or(String::new(), |i| i.to_string()),
        ])?;
    }
    w.flush()?;
    files.push(f.display().to_string());
    if verbose {
        println!(
            "arc length: {} points, controlled index changes at dV = {:?} ml{}",
            path.points.len(),
            path.index_changes
                .iter()
                .map(|&i| (path.points[i].volume_change * 1e7).round() / 10.0)
                .collect::<Vec<_>>(),
            path.stopped
                .as_ref()
                .map_or(String::new(), |s| format!("; ended early: {s}"))
        );
    }
    Ok(())
}

/// Shows the analysis's phases on stderr (unless `--json`) and writes
/// its results as they come, so that a failure or a stopped run keeps
/// them: every traced branch is appended to `DIR/branches.csv`, and the
/// experiment's path goes to `DIR/path.csv` as soon as it is assembled
/// (rewritten with its stability at the end).
struct Streamer {
    dir: Option<PathBuf>,
    show: bool,
    started: Instant,
    branches: std::sync::Mutex<Option<csv::Writer<std::fs::File>>>,
    written: std::sync::Mutex<Vec<String>>,
}

impl Streamer {
    fn new(args: &ShellArgs) -> Result<Self> {
        if let Some(dir) = &args.out {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
        }
        Ok(Self {
            dir: args.out.clone(),
            show: !args.json,
            started: Instant::now(),
            branches: std::sync::Mutex::new(None),
            written: std::sync::Mutex::new(Vec::new()),
        })
    }

    /// `" (what was found so far is kept in FILES)"` for an error
    /// message, or `""` when nothing was written.
    fn kept(&self) -> String {
        let w = self.written.lock().map(|w| w.clone()).unwrap_or_default();
        if w.is_empty() {
            String::new()
        } else {
            format!(" (what was found so far is kept in {})", w.join(" and "))
        }
    }

    fn note_written(&self, file: &Path) {
        if let Ok(mut w) = self.written.lock() {
            let f = file.display().to_string();
            if !w.contains(&f) {
                w.push(f);
            }
        }
    }

    fn append_branch(&self, branch: Branch, points: &[PathRecord]) -> Result<()> {
        let Some(dir) = &self.dir else {
            return Ok(());
        };
        let file = dir.join("branches.csv");
        let mut guard = self
            .branches
            .lock()
            .map_err(|_| anyhow::anyhow!("branch writer poisoned"))?;
        if guard.is_none() {
            let mut w = csv::Writer::from_path(&file)
                .with_context(|| format!("cannot write {}", file.display()))?;
            w.write_record(["branch", "dv_m3", "p_Pa", "u_pole_m", "U_J"])?;
            *guard = Some(w);
        }
        if let Some(w) = guard.as_mut() {
            for r in points {
                w.write_record([
                    format!("{branch:?}").to_lowercase(),
                    format!("{:.9e}", r.dv_m3),
                    format!("{:.6e}", r.p_pa),
                    format!("{:.9e}", r.u_pole_m),
                    format!("{:.9e}", r.energy_j),
                ])?;
            }
            w.flush()?;
        }
        self.note_written(&file);
        Ok(())
    }
}

impl AnalysisObserver for Streamer {
    fn phase(&self, label: &str, seconds: f64) {
        if self.show {
            eprintln!(
                "  {label}: {seconds:.1} s (elapsed {:.1} s)",
                self.started.elapsed().as_secs_f64()
            );
        }
    }

    fn branch(&self, branch: Branch, points: &[PathRecord]) {
        if let Err(e) = self.append_branch(branch, points) {
            eprintln!("warning: cannot record the {branch:?} branch: {e:#}");
        }
    }

    fn path(&self, path: &[PathRecord]) {
        let Some(dir) = &self.dir else {
            return;
        };
        let file = dir.join("path.csv");
        match write_path_records(&file, path) {
            Ok(()) => self.note_written(&file),
            Err(e) => eprintln!("warning: cannot write the path so far: {e:#}"),
        }
    }
}

/// Reads a meridian CSV: a header naming `r` and `z` in metres (`r_m`,
/// `z_m`) or millimetres (`r_mm`, `z_mm`), one point per row, pole first;
/// lines starting with `#` are comments.
pub fn read_meridian(file: &Path) -> Result<MeridianTable> {
    let text = std::fs::read_to_string(file)
        .with_context(|| format!("cannot read the meridian file {}", file.display()))?;
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let headers = rdr
        .headers()
        .with_context(|| format!("{}: no header line", file.display()))?
        .clone();
    let find = |names: &[&str]| headers.iter().position(|h| names.contains(&h));
    let (ir, iz, scale) = match (
        find(&["r_m"]),
        find(&["z_m"]),
        find(&["r_mm"]),
        find(&["z_mm"]),
    ) {
        (Some(r), Some(z), _, _) => (r, z, 1.0),
        (_, _, Some(r), Some(z)) => (r, z, 1e-3),
        _ => bail!(
            "{}: the header must name the columns r_m,z_m or r_mm,z_mm (found: {})",
            file.display(),
            headers.iter().collect::<Vec<_>>().join(",")
        ),
    };
    let mut points = Vec::new();
    for (k, rec) in rdr.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: data row {}", file.display(), k + 1))?;
        let num = |i: usize, what: &str| -> Result<f64> {
            let cell = rec.get(i).unwrap_or("");
            cell.parse::<f64>().map_err(|_| {
                anyhow::anyhow!(
                    "{}: data row {}: {what} = '{cell}' is not a number",
                    file.display(),
                    k + 1
                )
            })
        };
        points.push([num(ir, "r")? * scale, num(iz, "z")? * scale]);
    }
    MeridianTable::new(&points).with_context(|| format!("{}", file.display()))
}

fn write_meridian(path: &Path, t: &MeridianTable) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    w.write_record(["r_m", "z_m"])?;
    for p in t.points() {
        w.write_record([format!("{:.12e}", p[0]), format!("{:.12e}", p[1])])?;
    }
    w.flush()?;
    Ok(())
}

/// The profile (`--r --h --t --s`; with a user's meridian its `R` and `H`
/// instead of `--r --h`), shear modulus and mesh (`--mesh`, else
/// `default_mesh`) of single and double shells.
fn inputs(
    args: &ShellArgs,
    meridian: Option<&MeridianTable>,
    default_mesh: ShellMeshParams,
    what: &'static str,
) -> Result<(ShellProfile, f64, ShellMeshParams)> {
    let (t, s) = (length(&args.t, "t")?, length(&args.s, "s")?);
    let profile = match meridian {
        None => {
            ShellProfile::new(length(&args.r, "r")?, length(&args.h, "h")?, t, s).context(what)?
        }
        Some(m) => {
            let p = ShellProfile {
                radius: m.foot_radius(),
                height: m.pole_height(),
                thickness: t,
                rim: s,
            };
            p.validate_lengths().context(what)?;
            p
        }
    };
    let mu = pressure(&args.mu, "mu")?;
    let mesh = match &args.mesh {
        Some(m) => parse_mesh(m)?,
        None => default_mesh,
    };
    Ok((profile, mu, mesh))
}

fn run_single(args: &ShellArgs) -> Result<()> {
    let table = match &args.meridian {
        Some(file) => Some(std::sync::Arc::new(read_meridian(file)?)),
        None => None,
    };
    let (profile, mu, mesh) = inputs(
        args,
        table.as_deref(),
        ShellMeshParams::default(),
        "invalid shell geometry",
    )?;
    let support = match args.support {
        Support::ClampedRim => RimSupport::ClampedRim,
        Support::ClampedPlates => RimSupport::ClampedRimPlates,
        Support::RoundedPlates => RimSupport::RoundedPlates,
        Support::OuterEdge => RimSupport::OuterEdgeClamped,
        Support::OnBase => RimSupport::RimOnBase,
    };
    let params = SingleShellParams {
        profile,
        shear_modulus: mu,
        mesh,
        support,
    };
    let shell = match &table {
        None => SingleShell::new(params),
        Some(t) => SingleShell::with_meridian(params, t.clone()),
    }
    .context("cannot set up the shell")?;
    let meridian_summary = match (&args.meridian, &table) {
        (Some(file), Some(t)) => {
            if let Some(dir) = &args.out {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("cannot create {}", dir.display()))?;
                write_meridian(&dir.join("meridian.csv"), t)?;
            }
            Some(MeridianSummary {
                file: file.clone(),
                points: t.points().len(),
                r_m: t.foot_radius(),
                h_m: t.pole_height(),
                thickness_limit_m: shell.thickness_limit(),
            })
        }
        _ => None,
    };
    if !args.json {
        eprintln!(
            "single shell R = {:.2} mm, H = {:.2} mm, T = {:.2} mm, S = {:.2} mm, mu = {:.1} kPa; \
             mesh {}x{} ({} unknowns); {}",
            profile.radius * 1e3,
            profile.height * 1e3,
            profile.thickness * 1e3,
            profile.rim * 1e3,
            mu * 1e-3,
            mesh.n_along,
            mesh.n_through,
            shell.problem.unknowns(),
            support
        );
    }
    let t0 = Instant::now();
    let streamer = Streamer::new(args)?;
    let a = analyse_single_observed(
        &shell,
        &AnalysisParams {
            mep: !args.no_mep,
            classify_path: !args.no_classify,
            harmonics: args.harmonics,
            shell_mass_kg: mass(args)?,
            deflation_reach_m3: reach(args)?,
            ..AnalysisParams::default()
        },
        &streamer,
    )
    .with_context(|| format!("the shell analysis failed{}", streamer.kept()))?;
    let wall_s = t0.elapsed().as_secs_f64();
    report(
        args,
        Report {
            kind: "single",
            profile,
            mu,
            mesh,
            analysis: &a,
            wall_s,
            arc_length: Some(&shell),
            fe_mesh: &shell.problem.mesh,
            double: None,
            meridian: meridian_summary,
            tunable: None,
        },
    )
}

/// What [`report`] writes and prints.
struct Report<'a> {
    kind: &'static str,
    profile: ShellProfile,
    mu: f64,
    mesh: ShellMeshParams,
    analysis: &'a ShellAnalysis,
    wall_s: f64,
    /// the single shell, for `--arc-length`
    arc_length: Option<&'a SingleShell>,
    /// the analysed FE mesh (the harmonic mode's drawing)
    fe_mesh: &'a shell::Mesh,
    /// double-shell extras
    double: Option<DoubleSummary>,
    /// the user's meridian
    meridian: Option<MeridianSummary>,
    /// tunable-shell extras
    tunable: Option<TunableSummary>,
}

/// Double-shell results beyond those of a single shell.
#[derive(Debug, Clone, Serialize)]
pub struct DoubleSummary {
    /// total thickness 2 T (m)
    pub total_thickness_m: f64,
    /// H_d: half the pole travel between the stable states (mm)
    pub half_travel_mm: f64,
    /// residual-stress energy of the stable states (J)
    #[serde(rename = "residual_stress_energy_J")]
    pub residual_stress_energy_j: f64,
    /// strain energy of the glued flat state (J)
    #[serde(rename = "flat_energy_J")]
    pub flat_energy_j: f64,
    /// normalised residual of the flat state (an equilibrium by construction)
    pub flat_residual: f64,
    /// negative eigenvalues of the flat state (pressure control)
    pub flat_index: usize,
    /// |U(down) - U(up)| (J)
    #[serde(rename = "stable_energy_asymmetry_J")]
    pub stable_energy_asymmetry_j: f64,
    /// |pole(down) + pole(up)| (m)
    pub pole_asymmetry_m: f64,
    /// flattening load steps and Newton iterations
    pub flattening_steps: usize,
    /// flattening Newton iterations
    pub flattening_newton_iterations: usize,
    /// `--refine`: the barrier re-solved on other meshes
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub refinement: Vec<Refinement>,
}

/// The barrier on one `--refine` mesh.
#[derive(Debug, Clone, Serialize)]
pub struct Refinement {
    /// the mesh as given to `--refine`
    pub requested: String,
    /// what was found there, if Newton converged
    #[serde(flatten)]
    pub barrier: Option<shell::analysis::MeshBarrier>,
    /// U_b there relative to the analysed mesh, minus 1
    pub barrier_change: Option<f64>,
    /// why it failed, if it did
    pub error: Option<String>,
}

fn report(args: &ShellArgs, r: Report<'_>) -> Result<()> {
    let Report {
        kind,
        profile,
        mu,
        mesh,
        analysis: a,
        wall_s,
        arc_length,
        fe_mesh,
        double,
        meridian,
        tunable,
    } = r;
    let natural_u = a.stationary.first().map_or(0.0, |s| s.energy_j);
    let inverted_u = a
        .stationary
        .get(1)
        .map_or(f64::NEG_INFINITY, |s| s.u_pole_m);
    let mep_barrier_j = a
        .mep
        .iter()
        .filter(|p| p.u_pole_m <= 0.0 && p.u_pole_m >= inverted_u)
        .map(|p| p.energy_j)
        .reduce(f64::max)
        .map(|m| m - natural_u);
    let mut files = Vec::new();
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        // the command as a user would type it (the binary's own path dropped)
        let line = std::iter::once("shellwave".to_string())
            .chain(std::env::args().skip(1))
            .collect::<Vec<_>>()
            .join(" ");
        write_path_csv(&dir.join("path.csv"), a)?;
        files.push(dir.join("path.csv").display().to_string());
        if dir.join("branches.csv").exists() {
            files.push(dir.join("branches.csv").display().to_string());
        }
        write_stationary(&dir.join("stationary.csv"), a)?;
        files.push(dir.join("stationary.csv").display().to_string());
        if !a.mep.is_empty() {
            write_landscape(
                &dir.join("landscape.csv"),
                a,
                &a.mep,
                landscape_meta(&line, a, "minimum energy path", mass(args)?),
            )?;
            files.push(dir.join("landscape.csv").display().to_string());
        }
        if !a.landscape.is_empty() {
            write_landscape(
                &dir.join("landscape_loaded.csv"),
                a,
                &a.landscape,
                landscape_meta(
                    &line,
                    a,
                    "pressure-loaded path, snap bridged by a straight line",
                    mass(args)?,
                ),
            )?;
            files.push(dir.join("landscape_loaded.csv").display().to_string());
        }
        if args.arc_length {
            match arc_length {
                Some(shell) => write_arc_length(dir, shell, &mut files, !args.json)?,
                None => eprintln!("--arc-length is only available for single shells; skipped"),
            }
        }
        plots(dir, a, &mut files)?;
        if let (Some((state, mode)), Some(onset)) = (
            &a.first_instability_mode,
            &a.first_nonaxisymmetric_instability,
        ) {
            write_harmonic_mode(&dir.join("harmonic_mode.csv"), fe_mesh, state, mode)?;
            files.push(dir.join("harmonic_mode.csv").display().to_string());
            let title = format!(
                "First non-axisymmetric instability: n = {} at dV = {:.3} ml, p = {:.1} Pa, \
                 u_pole = {:.3} mm (volume control; participation {:.2}; mode exaggerated)",
                mode.n,
                onset.dv_m3 * 1e6,
                onset.p_pa,
                onset.u_pole_m * 1e3,
                mode.participation
            );
            for f in crate::figures::mode::draw_harmonic_mode(
                fe_mesh,
                state,
                mode,
                &title,
                0.15,
                &dir.join("harmonic_mode"),
            )? {
                files.push(f.display().to_string());
            }
        }
        crate::output::write_json(
            &serde_json::json!({
                "analysis": a,
                "double": double,
                "meridian": meridian,
                "tunable": tunable,
            }),
            &dir.join("analysis.json"),
        )?;
        files.push(dir.join("analysis.json").display().to_string());
    }
    let summary = ShellSummary {
        kind,
        support: a.support.to_string(),
        geometry: profile,
        mu_pa: mu,
        mesh,
        unknowns: a.unknowns,
        bistable: a.bistable,
        stable_states_mm: a.stable_states_m.iter().map(|u| u * 1e3).collect(),
        energy_barrier_j: a.energy_barrier_j,
        energy_release_j: a.energy_release_j,
        energy_barrier_normalised: a.barrier_normalised,
        energy_release_normalised: a.release_normalised,
        p_max_pa: a.p_max_pa,
        p_min_pa: a.p_min_pa,
        stationary: a.stationary.clone(),
        mep_barrier_j,
        harmonics_checked: a.harmonics_checked.clone(),
        first_nonaxisymmetric_instability: a.first_nonaxisymmetric_instability,
        barrier_saddle_3d: a.barrier_saddle_3d,
        steps: a.steps,
        newton_iterations: a.newton_iterations,
        wall_s,
        notes: a.notes.clone(),
        files,
        double: double.clone(),
        meridian,
        tunable: tunable.clone(),
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        let mj = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{:.4} mJ", v * 1e3));
        let pa = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.1} Pa"));
        println!("bistable: {}", a.bistable);
        if let Some(d) = &double {
            println!(
                "double shell: H_d = {:.4} mm, residual-stress energy of the stable states {:.4} \
                 mJ (|U_down - U_up| = {:.1e} J), flat state U = {:.4} mJ, residual {:.1e}, \
                 index {}",
                d.half_travel_mm,
                d.residual_stress_energy_j * 1e3,
                d.stable_energy_asymmetry_j,
                d.flat_energy_j * 1e3,
                d.flat_residual,
                d.flat_index
            );
        }
        if let Some(t) = &tunable {
            println!(
                "tunable shell: pre-fills {:.2} / {:.2} ml; double-shell pole {:.4} / {:.4} mm \
                 (natural / inverted); cavity pressures {:.1} / {:.1} Pa (natural), {:.1} / {:.1} \
                 Pa (inverted); contact pressure up to {:.1} Pa, overlap {:.1e} m",
                t.prefill_m3[0] * 1e6,
                t.prefill_m3[1] * 1e6,
                t.pole_heights_m[0] * 1e3,
                t.pole_heights_m[1] * 1e3,
                t.natural_cavity_pressures_pa[0],
                t.natural_cavity_pressures_pa[1],
                t.inverted_cavity_pressures_pa[0],
                t.inverted_cavity_pressures_pa[1],
                t.max_contact_pressure_pa,
                t.max_penetration_m
            );
        }
        println!(
            "stable states (pole, mm): {:?}",
            summary
                .stable_states_mm
                .iter()
                .map(|u| (u * 1000.0).round() / 1000.0)
                .collect::<Vec<_>>()
        );
        for s in &a.stationary {
            println!(
                "  p = 0 state: u_pole = {:8.3} mm, dV = {:8.3} ml, U = {:8.4} mJ, index {}{} ({:?}; {})",
                s.u_pole_m * 1e3,
                s.dv_m3 * 1e6,
                s.energy_j * 1e3,
                s.index,
                s.global_index
                    .map_or(String::new(), |g| format!(" (global {g})")),
                s.kind,
                s.source
            );
            for m in &s.modes {
                println!(
                    "      mode: eigenvalue {:+.3e}, participation ratio {:.3} ({})",
                    m.eigenvalue,
                    m.participation,
                    if m.local { "mesh-scale" } else { "global" }
                );
            }
            if let Some(h) = s.unstable_harmonics.as_ref().filter(|h| !h.is_empty()) {
                println!(
                    "      unstable harmonics: {}{}",
                    h.iter()
                        .map(|x| match x.global {
                            Some(g) => format!("n = {} ({} negative, {g} global)", x.n, x.negative),
                            None => format!("n = {} ({} negative)", x.n, x.negative),
                        })
                        .collect::<Vec<_>>()
                        .join(", "),
                    match s.saddle_3d {
                        Some(false) => "; not a saddle of the 3D shell",
                        _ => "",
                    }
                );
            }
        }
        println!(
            "U_b = {} (U_b/(mu R H T) = {}), U_r = {} (U_r/(mu R H T) = {})",
            mj(a.energy_barrier_j),
            a.barrier_normalised
                .map_or("-".into(), |v| format!("{v:.4}")),
            mj(a.energy_release_j),
            a.release_normalised
                .map_or("-".into(), |v| format!("{v:.4}")),
        );
        println!(
            "limit pressures: p_i,max = {}, p_d,min = {}; MEP barrier {}",
            pa(a.p_max_pa),
            pa(a.p_min_pa),
            mj(mep_barrier_j)
        );
        if !a.harmonics_checked.is_empty() {
            println!("{}", harmonics_line(a));
        }
        println!(
            "{} steps, {} Newton iterations, {:.2} s",
            a.steps, a.newton_iterations, wall_s
        );
        println!(
            "time per phase: {}",
            a.timings
                .iter()
                .map(|(l, t)| format!("{l} {t:.2} s"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        for n in &a.notes {
            println!("note: {n}");
        }
        for f in &summary.files {
            println!("wrote {f}");
        }
    }
    Ok(())
}

/// One line on the harmonics: where the volume path first goes unstable
/// to a global non-axisymmetric mode, and whether the barrier's saddle is a
/// 3D saddle.
fn harmonics_line(a: &ShellAnalysis) -> String {
    let n_max = a.harmonics_checked.last().copied().unwrap_or(0);
    let first = match &a.first_nonaxisymmetric_instability {
        Some(o) => format!(
            "first unstable to n = {} (global, participation {:.2}) at dV = {:.3} ml, p = {:.1} \
             Pa, u_pole = {:.3} mm ({:?} branch)",
            o.n,
            o.participation,
            o.dv_m3 * 1e6,
            o.p_pa,
            o.u_pole_m * 1e3,
            o.branch
        ),
        None => "stable to every global harmonic mode".into(),
    };
    let pressure = a
        .harmonic_onsets
        .iter()
        .find(|o| o.path == shell::analysis::Loading::Pressure)
        .map_or(String::new(), |o| {
            format!(
                "; under pressure control at p = {:.1} Pa (n = {})",
                o.p_pa, o.n
            )
        });
    let saddle = match a.barrier_saddle_3d {
        Some(true) => "; the barrier's saddle is a 3D saddle",
        Some(false) => "; the barrier's saddle is NOT a 3D saddle (the 3D barrier is lower)",
        None => "",
    };
    format!("harmonics 1..={n_max}: volume path {first}{pressure}{saddle}")
}

fn run_double(args: &ShellArgs) -> Result<()> {
    if args.support != Support::ClampedRim {
        bail!("double shells are analysed with the rim clamped (spec 1.2); drop --support");
    }
    let (profile, mu, mesh) = inputs(
        args,
        None,
        DoubleShellParams::default().mesh,
        "invalid geometry of the single shells the double shell is made of",
    )?;
    let mut shell = DoubleShell::new(DoubleShellParams {
        profile,
        shear_modulus: mu,
        mesh,
        ..DoubleShellParams::default()
    })
    .context("cannot set up the double shell (flattening and gluing)")?;
    if !args.json {
        eprintln!(
            "double shell of two R = {:.2} mm, H = {:.2} mm, T = {:.2} mm, S = {:.2} mm halves \
             (T_total = {:.2} mm), mu = {:.1} kPa; mesh {}x{} per half ({} unknowns); rim clamped",
            profile.radius * 1e3,
            profile.height * 1e3,
            profile.thickness * 1e3,
            profile.rim * 1e3,
            2.0 * profile.thickness * 1e3,
            mu * 1e-3,
            mesh.n_along,
            mesh.n_through,
            shell.problem.unknowns(),
        );
    }
    let t0 = Instant::now();
    let streamer = Streamer::new(args)?;
    let d = analyse_double_observed(
        &mut shell,
        &AnalysisParams {
            mep: !args.no_mep,
            classify_path: !args.no_classify,
            harmonics: args.harmonics,
            shell_mass_kg: mass(args)?,
            deflation_reach_m3: reach(args)?,
            ..AnalysisParams::default()
        },
        &streamer,
    )
    .with_context(|| format!("the double-shell analysis failed{}", streamer.kept()))?;
    if args.drive_table {
        write_drive_table(args, &mut shell)?;
    }
    let wall_s = t0.elapsed().as_secs_f64();
    let extra = DoubleSummary {
        total_thickness_m: 2.0 * profile.thickness,
        half_travel_mm: d.half_travel_m * 1e3,
        residual_stress_energy_j: d.stable_energy_j,
        flat_energy_j: d.flat_energy_j,
        flat_residual: d.flat_residual,
        flat_index: d.flat_index,
        stable_energy_asymmetry_j: d.stable_energy_asymmetry_j,
        pole_asymmetry_m: d.pole_asymmetry_m,
        flattening_steps: d.flattening.steps,
        flattening_newton_iterations: d.flattening.newton_iterations,
        refinement: refine_barrier(args, &shell, &d)?,
    };
    report(
        args,
        Report {
            kind: "double",
            profile,
            mu,
            mesh,
            analysis: &d.analysis,
            wall_s,
            arc_length: None,
            fe_mesh: &shell.problem.mesh,
            double: Some(extra),
            meridian: None,
            tunable: None,
        },
    )
}

/// `--drive-table`: the driven shell sampled ([`shell::analysis::driven`])
/// and written to `drive.csv` in `--out`.
fn write_drive_table(args: &ShellArgs, shell: &mut DoubleShell) -> Result<()> {
    use shell::analysis::driven::{sample_driven_shell, DEFAULT_PRESSURES, DEFAULT_STEPS};
    use shell::shells::double::double_names;
    let Some(dir) = &args.out else {
        bail!("--drive-table writes drive.csv: give --out");
    };
    let newton = shell::solver::NewtonParams::default();
    let (up, down, _) = shell
        .stable_states(&newton)
        .context("the driven shell: no stable states")?;
    if !args.json {
        eprintln!(
            "driven shell: pole cap held from the up to the down state under {} cavity pressures",
            DEFAULT_PRESSURES.len()
        );
    }
    let clock = Instant::now();
    let table = sample_driven_shell(
        &shell.problem,
        &up,
        &down,
        (double_names::BOND_CURVE, shell.params.profile.thickness),
        &DEFAULT_PRESSURES,
        DEFAULT_STEPS,
        &newton,
    )
    .context("the driven shell's table")?;
    let line = std::iter::once("shellwave".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let meta = vec![
        (
            "source".to_string(),
            "shellwave FE, the shell of a kinematic drive: pole cap (r <= T of the bond surface) held, dead cavity pressure".to_string(),
        ),
        ("command".to_string(), line),
        (
            "convention".to_string(),
            "s_m = pole travel from the up state toward the down state; p_Pa = gauge pressure of the air the shell compresses (its cavity side); dV_m3 = volume expelled into it; U_J = strain energy; F_N = force on the cap; snapped = reached by a snap at fixed pole".to_string(),
        ),
    ];
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = dir.join("drive.csv");
    std::fs::write(&path, table.csv(&meta))
        .with_context(|| format!("cannot write {}", path.display()))?;
    if !args.json {
        let snaps = table.points.iter().filter(|p| p.snapped).count();
        eprintln!(
            "wrote {} ({} equilibria, {} snaps at fixed pole, {} Newton iterations, {:.1} s)",
            path.display(),
            table.points.len(),
            snaps,
            table.newton_iterations,
            clock.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

fn run_tunable(args: &ShellArgs) -> Result<()> {
    if args.support != Support::ClampedRim {
        bail!("tunable shells are analysed with the rim clamped (spec 1.3); drop --support");
    }
    let defaults = TunableShellParams::default();
    let (profile, mu, mesh) = inputs(
        args,
        None,
        defaults.double.mesh,
        "invalid geometry of the single shells the double shell is made of",
    )?;
    let mu_double = pressure(&args.mu_double, "mu-double")?;
    let cap = ShellProfile::new(
        profile.radius,
        length(&args.cap_h, "cap-h")?,
        length(&args.cap_t, "cap-t")?,
        profile.rim,
    )
    .context("invalid geometry of the caps")?;
    let prefill = [
        volume(&args.prefill1, "prefill1")?,
        volume(&args.prefill2, "prefill2")?,
    ];
    let params = TunableShellParams {
        double: DoubleShellParams {
            profile,
            shear_modulus: mu_double,
            mesh,
            ..defaults.double
        },
        cap,
        cap_shear_modulus: mu,
        prefill,
        ..defaults
    };
    let mut shell =
        TunableShell::new(params).context("cannot set up the tunable shell (flattening, caps)")?;
    if !args.json {
        eprintln!(
            "tunable shell: double shell of two R = {:.2}, H = {:.2}, T = {:.2}, S = {:.2} mm \
             halves, mu = {:.1} kPa, between caps H = {:.2}, T = {:.2} mm, mu = {:.1} kPa; \
             pre-fills {:.2} ml (cavity 1) and {:.2} ml (cavity 2); {} unknowns; rim clamped",
            profile.radius * 1e3,
            profile.height * 1e3,
            profile.thickness * 1e3,
            profile.rim * 1e3,
            mu_double * 1e-3,
            cap.height * 1e3,
            cap.thickness * 1e3,
            mu * 1e-3,
            prefill[0] * 1e6,
            prefill[1] * 1e6,
            shell.problem.unknowns(),
        );
    }
    let t0 = Instant::now();
    let streamer = Streamer::new(args)?;
    let t = analyse_tunable(
        &mut shell,
        &AnalysisParams {
            mep: !args.no_mep,
            classify_path: !args.no_classify,
            harmonics: args.harmonics,
            shell_mass_kg: mass(args)?,
            deflation_reach_m3: reach(args)?,
            ..AnalysisParams::default()
        },
        &streamer,
    )
    .with_context(|| format!("the tunable-shell analysis failed{}", streamer.kept()))?;
    let wall_s = t0.elapsed().as_secs_f64();
    let extra = TunableSummary {
        prefill_m3: t.prefill_m3,
        mu_double_pa: t.double_shear_modulus_pa,
        cap,
        pole_heights_m: t.pole_heights_m,
        natural_cavity_pressures_pa: t.natural_cavity_pressures_pa,
        inverted_cavity_pressures_pa: t.inverted_cavity_pressures_pa,
        sealed_air_m3: t.sealed_air_m3,
        max_contact_pressure_pa: t.max_contact_pressure_pa,
        max_penetration_m: t.max_penetration_m,
    };
    report(
        args,
        Report {
            kind: "tunable",
            profile,
            mu,
            mesh,
            analysis: &t.analysis,
            wall_s,
            arc_length: None,
            fe_mesh: &shell.problem.mesh,
            double: None,
            meridian: None,
            tunable: Some(extra),
        },
    )
}

/// `--refine`: the up state and the barrier's saddle transferred from the
/// analysed mesh to each given mesh (in order of size, each from the last
/// one that converged) and re-solved there by Newton at p = 0.
fn refine_barrier(
    args: &ShellArgs,
    shell: &DoubleShell,
    d: &shell::analysis::DoubleShellAnalysis,
) -> Result<Vec<Refinement>> {
    if args.refine.is_empty() {
        return Ok(Vec::new());
    }
    let mut meshes = Vec::new();
    for text in &args.refine {
        let mut m = parse_mesh(text).with_context(|| "--refine")?;
        if text.split(',').nth(2).is_none_or(|g| g.trim().is_empty()) {
            m.grading = shell.params.mesh.grading;
        }
        meshes.push(m);
    }
    let Some(ub) = d.analysis.energy_barrier_j else {
        bail!("--refine: the analysed mesh found no barrier to refine");
    };
    let results = shell::analysis::barriers_on_meshes(shell, d, &meshes, &Default::default())
        .context("--refine")?;
    let mut out = Vec::new();
    for (text, result) in args.refine.iter().zip(results) {
        let requested = text.clone();
        match result {
            Ok(b) => {
                if !args.json {
                    eprintln!(
                        "refinement {text}: U_b = {:.5} mJ ({:+.3} %), H_d = {:.4} mm, \
                         indices up {} / saddle {} (mesh-scale modes included)",
                        b.energy_barrier_j * 1e3,
                        100.0 * (b.energy_barrier_j / ub - 1.0),
                        b.half_travel_m * 1e3,
                        b.stable_index,
                        b.saddle_index
                    );
                }
                out.push(Refinement {
                    requested,
                    barrier_change: Some(b.energy_barrier_j / ub - 1.0),
                    barrier: Some(b),
                    error: None,
                });
            }
            Err(e) => {
                if !args.json {
                    eprintln!("refinement {text}: failed: {e}");
                }
                out.push(Refinement {
                    requested,
                    barrier: None,
                    barrier_change: None,
                    error: Some(e.to_string()),
                });
            }
        }
    }
    Ok(out)
}

fn run_sphere(args: &ShellArgs) -> Result<()> {
    use shell::verification::{sphere_path, sphere_path_with_mesh};
    let (Some(a), Some(b), Some(dv)) = (&args.inner_radius, &args.outer_radius, &args.dv_max)
    else {
        bail!("--kind sphere needs --inner-radius, --outer-radius and --dv-max");
    };
    let (a, b) = (length(a, "inner-radius")?, length(b, "outer-radius")?);
    if !(a > 0.0 && b > a) {
        bail!("the sphere needs 0 < inner radius < outer radius (got {a} m, {b} m)");
    }
    let dv_max = units::parse(dv, Dimension::Volume).context("--dv-max")?;
    if !(dv_max.is_finite() && dv_max > 0.0) {
        bail!("--dv-max must be a positive volume");
    }
    let mu = pressure(&args.mu, "mu")?;
    let steps = 40;
    let t0 = Instant::now();
    let pts = match &args.mesh {
        Some(m) => {
            let p = parse_mesh(m)?;
            sphere_path_with_mesh(a, b, mu, dv_max, steps, p.n_through, p.n_along)
        }
        None => sphere_path(a, b, mu, dv_max, steps),
    }
    .context("the sphere path failed")?;
    let max_err = pts
        .iter()
        .skip(1)
        .map(|p| ((p.p_pa - p.p_exact_pa) / p.p_exact_pa).abs())
        .fold(0.0_f64, f64::max);
    let mut files = Vec::new();
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir)?;
        let f = dir.join("path.csv");
        let mut w = csv::Writer::from_path(&f)?;
        w.write_record(["dv_m3", "p_Pa", "p_exact_Pa", "u_pole_m", "U_J", "stable"])?;
        for p in &pts {
            w.write_record([
                format!("{:.9e}", p.dv_m3),
                format!("{:.6e}", p.p_pa),
                format!("{:.6e}", p.p_exact_pa),
                format!("{:.9e}", p.u_pole_m),
                format!("{:.9e}", p.u_j),
                p.stable.to_string(),
            ])?;
        }
        w.flush()?;
        files.push(f.display().to_string());
        let dvs: Vec<f64> = pts.iter().map(|p| p.dv_m3).collect();
        let fig = Figure::new("Thick sphere, volume control", "dV (m^3)", "p (Pa)")
            .series(Series::line(
                "FE",
                dvs.clone(),
                pts.iter().map(|p| p.p_pa).collect::<Vec<_>>(),
            ))
            .series(
                Series::line(
                    "closed form",
                    dvs,
                    pts.iter().map(|p| p.p_exact_pa).collect::<Vec<_>>(),
                )
                .dashed()
                .color(1),
            );
        for f in render(&fig, &dir.join("p_dv"))? {
            files.push(f.display().to_string());
        }
    }
    let out = serde_json::json!({
        "kind": "sphere",
        "inner_radius_m": a,
        "outer_radius_m": b,
        "mu_Pa": mu,
        "max_relative_pressure_error": max_err,
        "p_max_Pa": pts.iter().map(|p| p.p_pa).fold(f64::NEG_INFINITY, f64::max),
        "steps": pts.len().saturating_sub(1),
        "newton_iterations": pts.iter().map(|p| p.newton_iterations).sum::<usize>(),
        "wall_s": t0.elapsed().as_secs_f64(),
        "files": files,
    });
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "thick sphere A = {a} m, B = {b} m: {} steps, largest relative pressure error {max_err:.2e}",
            pts.len().saturating_sub(1)
        );
        for f in &files {
            println!("wrote {f}");
        }
    }
    Ok(())
}

/// Runs the command.
pub fn run(args: ShellArgs) -> Result<()> {
    // bad flags fail before any long computation
    mass(&args)?;
    if !args.refine.is_empty() {
        if args.kind != Kind::Double {
            bail!("--refine re-solves a double shell's barrier; use it with --kind double");
        }
        for text in &args.refine {
            parse_mesh(text).with_context(|| "--refine")?;
        }
    }
    if args.meridian.is_some() && args.kind != Kind::Single {
        bail!("--meridian gives a single shell's dome; use it with --kind single");
    }
    match args.kind {
        Kind::Single => run_single(&args),
        Kind::Sphere => run_sphere(&args),
        Kind::Double => run_double(&args),
        Kind::Tunable => run_tunable(&args),
    }
}
