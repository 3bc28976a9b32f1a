//! `shellwave map`: bistability and energy maps of single or double shells
//! over a grid of geometries (spec section 6, items 2, 4 and 6).
//!
//! Each grid point is one finite-element analysis
//! ([`shell::analyse_single`], or [`shell::analysis::analyse_double`] with
//! `--kind double`, whose T axis is the total thickness `T_total = 2 T`),
//! without the minimum energy path and without classifying every path
//! point. The points run in parallel through the
//! resumable sweep runner ([`crate::sweep`]): each finished point is
//! appended to `DIR/map.csv` at once, and a re-run computes only the points
//! not in the file yet. A point whose geometry is impossible (the offset
//! band self-intersects, `T >= R^2/(6H)`) is recorded as
//! `invalid_geometry`; a point whose analysis fails is recorded as `failed`
//! with the error, and so is a point where the search for the inverted
//! state failed (bistability undetermined; `analyse_single` itself calls
//! such a shell "not bistable"). Neither stops the map.
//!
//! At the end: `DIR/map.json` (summary) and the maps
//! ([`crate::figures::shell_maps`]).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::Args;
use serde::{Deserialize, Serialize};
use shell::analysis::analyse_double;
use shell::mesh::shell::ShellMeshParams;
use shell::profile::ShellProfile;
use shell::shells::{DoubleShell, DoubleShellParams};
use shell::{analyse_single, AnalysisParams, RimSupport, SingleShell, SingleShellParams};
use units::Dimension;

use crate::figures::shell_maps::{self, MapAxes};
use crate::sweep::{self, SweepRecord};

/// Largest count of one grid axis.
const MAX_COUNT: usize = 1000;

/// Failed points named on stderr at the end of a run.
const SHOWN_FAILURES: usize = 5;

/// Arguments of `shellwave map`.
#[derive(Debug, Args)]
pub struct MapArgs {
    /// What to map: `single` (single shells) or `double` (glued double
    /// shells; the T axis is then the total thickness 2T)
    #[arg(long, default_value = "single", value_name = "KIND")]
    pub kind: String,
    /// Grid of dome heights as ratios H/R, START:END:COUNT (e.g. 0.39:0.78:10; log:START:END:COUNT spaces them geometrically)
    #[arg(
        long = "h-over-r",
        value_name = "START:END:COUNT",
        allow_hyphen_values = true,
        requires = "t_over_r",
        conflicts_with_all = ["h", "t"]
    )]
    pub h_over_r: Option<String>,
    /// Grid of wall thicknesses as ratios T/R, START:END:COUNT (e.g. 0.04:0.25:10; log:START:END:COUNT spaces them geometrically)
    #[arg(
        long = "t-over-r",
        value_name = "START:END:COUNT",
        allow_hyphen_values = true,
        requires = "h_over_r",
        conflicts_with_all = ["h", "t"]
    )]
    pub t_over_r: Option<String>,
    /// Grid of dome heights H with units, START:END:COUNT [default: 10mm:20mm:10]
    #[arg(long, value_name = "START:END:COUNT", allow_hyphen_values = true)]
    pub h: Option<String>,
    /// Grid of wall thicknesses T with units, START:END:COUNT [default: 2mm:6mm:10]
    #[arg(long, value_name = "START:END:COUNT", allow_hyphen_values = true)]
    pub t: Option<String>,
    /// Dome base radius R
    #[arg(long, default_value = "25.4mm", allow_hyphen_values = true)]
    pub r: String,
    /// Rim width S
    #[arg(long, default_value = "20mm", allow_hyphen_values = true)]
    pub s: String,
    /// Shear modulus mu
    #[arg(long, default_value = "83kPa", allow_hyphen_values = true)]
    pub mu: String,
    /// Mesh: elements along the meridian and through the thickness (of each
    /// half of a double shell), optionally the grading [default: 32,4 for
    /// single shells (grading 0.5), 32,4,0 for double shells]
    #[arg(long, value_name = "N_ALONG,N_THROUGH[,GRADING]")]
    pub mesh: Option<String>,
    /// Rim support of single shells (double shells: the clamped rim only)
    #[arg(long, value_enum, default_value = "clamped-rim")]
    pub support: crate::commands::shell::Support,
    /// Output folder (map.csv, map.json, map_*.png|svg); an existing map.csv is resumed
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Worker threads (default: all cores)
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Recompute the points recorded as `failed` in an existing map.csv
    #[arg(long)]
    pub retry_failed: bool,
    /// Check every point's path against the non-axisymmetric harmonics
    /// 1..=N (0: skip, the default; about doubles the time per point) and
    /// draw map_harmonics: where a non-axisymmetric bifurcation precedes the
    /// axisymmetric snap
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub harmonics: usize,
    /// Print one JSON summary object on stdout
    #[arg(long)]
    pub json: bool,
}

/// Outcome of one grid point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapStatus {
    /// Analysed.
    Ok,
    /// The profile is impossible (self-intersecting offset band); not analysed.
    InvalidGeometry,
    /// The analysis failed (see the message).
    Failed,
}

/// One point of a map (one row of `map.csv`). Empty cells = no value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapRecord {
    /// Identifies the point and every setting that changes its result.
    pub key: String,
    /// Dome height H (m).
    #[serde(rename = "H_m")]
    pub h_m: f64,
    /// Wall thickness T (m; double shells: the total thickness 2T).
    #[serde(rename = "T_m")]
    pub t_m: f64,
    /// Dome base radius R (m).
    #[serde(rename = "R_m")]
    pub r_m: f64,
    /// H/R.
    #[serde(rename = "H_over_R")]
    pub h_over_r: f64,
    /// T/R.
    #[serde(rename = "T_over_R")]
    pub t_over_r: f64,
    /// Outcome.
    pub status: MapStatus,
    /// Bistable (only for `ok`).
    pub bistable: Option<bool>,
    /// Energy barrier U_b (J).
    #[serde(rename = "U_b_J")]
    pub u_b_j: Option<f64>,
    /// Energy release U_r (J).
    #[serde(rename = "U_r_J")]
    pub u_r_j: Option<f64>,
    /// U_b / (mu R H T).
    #[serde(rename = "U_b_norm")]
    pub u_b_norm: Option<f64>,
    /// U_r / (mu R H T).
    #[serde(rename = "U_r_norm")]
    pub u_r_norm: Option<f64>,
    /// Inflation limit pressure p_i,max (Pa).
    #[serde(rename = "p_max_Pa")]
    pub p_max_pa: Option<f64>,
    /// Deflation limit pressure p_d,min (Pa).
    #[serde(rename = "p_min_Pa")]
    pub p_min_pa: Option<f64>,
    /// Pole displacement of the stable inverted state (m, FE sign: negative downward).
    pub inverted_pole_m: Option<f64>,
    /// Converged continuation steps.
    pub steps: usize,
    /// Newton iterations.
    pub newton_iterations: usize,
    /// The harmonic of the first global non-axisymmetric instability on
    /// the volume-controlled path, when checked (`--harmonics`).
    #[serde(default)]
    pub harmonic_n: Option<usize>,
    /// The cavity pressure there (Pa).
    #[serde(default, rename = "harmonic_p_Pa")]
    pub harmonic_p_pa: Option<f64>,
    /// A non-axisymmetric bifurcation precedes the axisymmetric snap (the
    /// first instability lies on the deflated natural branch, before its
    /// volume limit), when checked.
    #[serde(default)]
    pub bifurcation_before_snap: Option<bool>,
    /// The barrier's saddle is a 3D saddle, when checked.
    #[serde(default)]
    pub saddle_3d: Option<bool>,
    /// Wall time of the point (s).
    pub wall_s: f64,
    /// Notes of the analysis, or why the point is invalid or failed.
    pub message: String,
}

impl SweepRecord for MapRecord {
    fn key(&self) -> String {
        self.key.clone()
    }
}

impl MapRecord {
    /// Monostable: analysed, and no stable inverted state.
    pub fn monostable(&self) -> bool {
        self.status == MapStatus::Ok && self.bistable == Some(false)
    }
    /// Bistable: analysed, with a stable inverted state.
    pub fn is_bistable(&self) -> bool {
        self.status == MapStatus::Ok && self.bistable == Some(true)
    }
}

/// Which shells a map is of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapKind {
    /// Single shells; T is the wall thickness.
    Single,
    /// Double shells (spec 1.2); T is the total thickness `2 T`.
    Double,
}

impl MapKind {
    /// Name in keys and summaries.
    pub fn name(self) -> &'static str {
        match self {
            Self::Single => "single",
            Self::Double => "double",
        }
    }
    /// Plot titles.
    pub fn label(self) -> &'static str {
        match self {
            Self::Single => "single shells",
            Self::Double => "double shells, T = total thickness",
        }
    }
    /// Ratio of the map's T to the thickness of one shell body.
    pub fn thickness_factor(self) -> f64 {
        match self {
            Self::Single => 1.0,
            Self::Double => 2.0,
        }
    }
}

/// Settings shared by every point of a map.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct MapSettings {
    /// Single or double shells.
    pub kind: MapKind,
    /// R (m).
    pub radius_m: f64,
    /// S (m).
    pub rim_m: f64,
    /// mu (Pa).
    pub shear_modulus_pa: f64,
    /// Mesh.
    pub mesh: ShellMeshParams,
    /// Rim support.
    pub support: RimSupport,
    /// Harmonics checked at every point (0: none).
    pub harmonics: usize,
}

/// One grid point to analyse.
#[derive(Debug, Clone, Copy)]
pub struct MapPoint {
    /// H (m).
    pub h: f64,
    /// T (m).
    pub t: f64,
}

/// A file-name-safe name of a rim support.
pub fn support_tag(support: RimSupport) -> &'static str {
    match support {
        RimSupport::ClampedRim => "clamped_rim",
        RimSupport::ClampedRimPlates => "clamped_rim_plates",
        RimSupport::RoundedPlates => "rounded_plates",
        RimSupport::OuterEdgeClamped => "outer_edge_clamped",
        RimSupport::RimOnBase => "rim_on_base",
    }
}

/// The key of a point: its geometry and every setting that changes the result.
pub fn point_key(p: &MapPoint, s: &MapSettings) -> String {
    let support = support_tag(s.support);
    let m = &s.mesh;
    // the double map's keys carry the mesh grading too (their text is part
    // of the shipped seeds: keep it)
    let (kind, thickness, mesh) = match s.kind {
        MapKind::Single => ("single", "T", format!("{}x{}", m.n_along, m.n_through)),
        MapKind::Double => (
            "double",
            "T_total",
            format!("{}x{}x{}", m.n_along, m.n_through, m.grading),
        ),
    };
    // the formulation of the material analyse_point builds (it does not
    // depend on the profile)
    let material = match s.kind {
        MapKind::Single => single_params(s, SingleShellParams::default().profile).material(),
        MapKind::Double => double_params(s, DoubleShellParams::default().profile).material(),
    };
    // harmonics only when checked, so that the seeds' keys stay
    let harmonics = if s.harmonics > 0 {
        format!("|harmonics={}", s.harmonics)
    } else {
        String::new()
    };
    format!(
        "{kind}|H={}|{thickness}={}|R={}|S={}|mu={}|mesh={mesh}|{support}|{}{harmonics}",
        p.h,
        p.t,
        s.radius_m,
        s.rim_m,
        s.shear_modulus_pa,
        material.formulation_tag()
    )
}

/// The single shell a map point analyses.
fn single_params(s: &MapSettings, profile: ShellProfile) -> SingleShellParams {
    SingleShellParams {
        profile,
        shear_modulus: s.shear_modulus_pa,
        mesh: s.mesh,
        support: s.support,
    }
}

/// The double shell a map point analyses.
fn double_params(s: &MapSettings, profile: ShellProfile) -> DoubleShellParams {
    DoubleShellParams {
        profile,
        shear_modulus: s.shear_modulus_pa,
        mesh: s.mesh,
        ..DoubleShellParams::default()
    }
}

/// A finite value, or none.
fn finite(x: Option<f64>) -> Option<f64> {
    x.filter(|v| v.is_finite())
}

/// One line of text (CSV cells stay on one line).
fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Analyses one grid point. Never fails: an impossible geometry or a failed
/// analysis (a panic included) is a record with that status.
pub fn analyse_point(p: &MapPoint, s: &MapSettings) -> MapRecord {
    let start = Instant::now();
    let mut rec = MapRecord {
        key: point_key(p, s),
        h_m: p.h,
        t_m: p.t,
        r_m: s.radius_m,
        h_over_r: p.h / s.radius_m,
        t_over_r: p.t / s.radius_m,
        status: MapStatus::Failed,
        bistable: None,
        u_b_j: None,
        u_r_j: None,
        u_b_norm: None,
        u_r_norm: None,
        p_max_pa: None,
        p_min_pa: None,
        inverted_pole_m: None,
        steps: 0,
        newton_iterations: 0,
        harmonic_n: None,
        harmonic_p_pa: None,
        bifurcation_before_snap: None,
        saddle_3d: None,
        wall_s: 0.0,
        message: String::new(),
    };
    let half = p.t / s.kind.thickness_factor();
    let profile = match ShellProfile::new(s.radius_m, p.h, half, s.rim_m) {
        Ok(pr) => pr,
        Err(e) => {
            rec.status = MapStatus::InvalidGeometry;
            rec.message = one_line(&e.to_string());
            rec.wall_s = start.elapsed().as_secs_f64();
            return rec;
        }
    };
    let params = AnalysisParams {
        mep: false,
        classify_path: false,
        harmonics: s.harmonics,
        ..Default::default()
    };
    let run = || -> Result<shell::ShellAnalysis, shell::ShellError> {
        match s.kind {
            MapKind::Single => {
                let shell = SingleShell::new(single_params(s, profile))?;
                analyse_single(&shell, &params)
            }
            MapKind::Double => {
                let mut shell = DoubleShell::new(double_params(s, profile))?;
                analyse_double(&mut shell, &params).map(|d| d.analysis)
            }
        }
    };
    match crate::catch_panic(|| run().map_err(anyhow::Error::from)) {
        Ok(a) => {
            rec.status = MapStatus::Ok;
            rec.bistable = Some(a.bistable);
            rec.u_b_j = finite(a.energy_barrier_j);
            rec.u_r_j = finite(a.energy_release_j);
            rec.u_b_norm = finite(a.barrier_normalised);
            rec.u_r_norm = finite(a.release_normalised);
            rec.p_max_pa = finite(a.p_max_pa);
            rec.p_min_pa = finite(a.p_min_pa);
            rec.inverted_pole_m = if a.bistable {
                finite(a.stable_states_m.iter().copied().reduce(f64::min))
            } else {
                None
            };
            rec.steps = a.steps;
            rec.newton_iterations = a.newton_iterations;
            if !a.harmonics_checked.is_empty() {
                let first = a.first_nonaxisymmetric_instability;
                rec.harmonic_n = first.map(|o| o.n);
                rec.harmonic_p_pa = first.map(|o| o.p_pa);
                rec.bifurcation_before_snap =
                    Some(first.is_some_and(|o| {
                        o.leg == 0 && o.branch == shell::analysis::Branch::Natural
                    }));
                rec.saddle_3d = a.barrier_saddle_3d;
            }
            rec.message = one_line(&a.notes.join("; "));
            // `analyse_single` reports "not bistable" both when the mirrored
            // shape relaxes back to the natural state (a monostable shell)
            // and when that relaxation fails (nothing is known); the second
            // is a solver failure, not a monostable point
            if a.inverted_search == shell::analysis::InvertedSearch::Failed {
                rec.status = MapStatus::Failed;
                rec.bistable = None;
                rec.message = format!(
                    "bistability undetermined (the search for the inverted state failed): {}",
                    rec.message
                );
            }
        }
        Err(e) => rec.message = one_line(&format!("analysis failed: {e}")),
    }
    rec.wall_s = start.elapsed().as_secs_f64();
    rec
}

/// One parsed axis of the grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridAxis {
    /// The text given.
    pub spec: String,
    /// Values (m, or ratios to R).
    pub values: Vec<f64>,
}

/// Parses `START:END:COUNT` (values of dimension `dim`; a pure number
/// for ratios) into `COUNT` evenly spaced positive values; `lin:` before
/// it says the same, `log:` spaces them geometrically.
pub fn parse_range(flag: &str, what: &str, text: &str, dim: Dimension) -> Result<GridAxis> {
    let example = match dim {
        Dimension::Dimensionless => "0.04:0.25:10",
        _ => "2mm:6mm:10",
    };
    // `lin:START:END:COUNT` is the plain form said out loud; `log:` spaces
    // the points geometrically
    let (log, body) = match text.trim().split_once(':') {
        Some(("lin", rest)) => (false, rest),
        Some(("log", rest)) => (true, rest),
        _ => (false, text),
    };
    let parts: Vec<&str> = body.split(':').collect();
    if parts.len() != 3 || parts.iter().any(|p| p.trim().is_empty()) {
        bail!("{flag} '{text}': expected START:END:COUNT (e.g. {example})");
    }
    let value = |s: &str, name: &str| -> Result<f64> {
        units::parse(s, dim).with_context(|| format!("{flag} '{text}': {name} of the {what} range"))
    };
    let (a, b) = (value(parts[0], "START")?, value(parts[1], "END")?);
    let n: usize = parts[2].trim().parse().map_err(|_| {
        anyhow::anyhow!(
            "{flag} '{text}': COUNT '{}' must be a whole number of points (e.g. {example})",
            parts[2].trim()
        )
    })?;
    if n == 0 {
        bail!("{flag} '{text}': COUNT must be at least 1");
    }
    if n > MAX_COUNT {
        bail!("{flag} '{text}': COUNT {n} is more than {MAX_COUNT} points per axis");
    }
    for (name, v) in [("START", a), ("END", b)] {
        if v <= 0.0 {
            bail!(
                "{flag} '{text}': the {what} must be positive, but {name} is {}",
                units::Si(v, dim)
            );
        }
    }
    let values = if n == 1 {
        if a != b {
            bail!("{flag} '{text}': with COUNT 1, START and END must be equal");
        }
        vec![a]
    } else {
        if a >= b {
            bail!("{flag} '{text}': START must be below END");
        }
        (0..n)
            .map(|i| {
                if i + 1 == n {
                    b
                } else if log {
                    a * (b / a).powf(i as f64 / (n - 1) as f64)
                } else {
                    let v = a + (b - a) * i as f64 / (n - 1) as f64;
                    // (b - a) i overflows near f64::MAX: scale the fraction
                    // instead (the same values wherever it does not)
                    if v.is_finite() {
                        v
                    } else {
                        a + (b - a) * (i as f64 / (n - 1) as f64)
                    }
                }
            })
            .collect()
    };
    Ok(GridAxis {
        spec: text.to_string(),
        values,
    })
}

/// Parses `--mesh` (shared with `shellwave shell`).
pub use super::shell::parse_mesh;

fn parse_positive(flag: &str, text: &str, dim: Dimension, zero_ok: bool) -> Result<f64> {
    let v = units::parse(text, dim).with_context(|| format!("{flag} '{text}'"))?;
    if v < 0.0 || (v == 0.0 && !zero_ok) {
        bail!(
            "{flag} '{text}' must be {}",
            if zero_ok { "non-negative" } else { "positive" }
        );
    }
    Ok(v)
}

/// The grid and settings of a map, checked.
#[derive(Debug, Clone)]
pub struct MapPlan {
    /// Axis units of the grid (and of the plots).
    pub axes: MapAxes,
    /// H axis (as given: ratios or metres).
    pub h: GridAxis,
    /// T axis (as given).
    pub t: GridAxis,
    /// Settings.
    pub settings: MapSettings,
    /// Points, T outer, H inner.
    pub points: Vec<MapPoint>,
}

/// Checks the arguments and builds the grid.
pub fn plan(args: &MapArgs) -> Result<MapPlan> {
    let kind = match args.kind.trim().to_ascii_lowercase().as_str() {
        "single" => MapKind::Single,
        "double" => MapKind::Double,
        other => bail!("--kind '{other}' is unknown (expected 'single' or 'double')"),
    };
    let radius_m = parse_positive("--r", &args.r, Dimension::Length, false)?;
    let rim_m = parse_positive("--s", &args.s, Dimension::Length, true)?;
    let shear_modulus_pa = parse_positive("--mu", &args.mu, Dimension::Pressure, false)?;
    let mesh = match (&args.mesh, kind) {
        (Some(m), _) => parse_mesh(m)?,
        (None, MapKind::Single) => ShellMeshParams::default(),
        (None, MapKind::Double) => DoubleShellParams::default().mesh,
    };
    if args.threads == Some(0) {
        bail!("--threads must be at least 1");
    }
    let settings = MapSettings {
        kind,
        radius_m,
        rim_m,
        shear_modulus_pa,
        mesh,
        support: match args.support {
            crate::commands::shell::Support::ClampedRim => RimSupport::ClampedRim,
            _ if kind == MapKind::Double => {
                bail!("double shells are analysed with the rim clamped (spec 1.2); drop --support")
            }
            crate::commands::shell::Support::ClampedPlates => RimSupport::ClampedRimPlates,
            crate::commands::shell::Support::RoundedPlates => RimSupport::RoundedPlates,
            crate::commands::shell::Support::OuterEdge => RimSupport::OuterEdgeClamped,
            crate::commands::shell::Support::OnBase => RimSupport::RimOnBase,
        },
        harmonics: args.harmonics,
    };
    let (axes, h, t) = match (&args.h_over_r, &args.t_over_r) {
        (Some(hr), Some(tr)) => (
            MapAxes::Ratio,
            parse_range(
                "--h-over-r",
                "height ratio H/R",
                hr,
                Dimension::Dimensionless,
            )?,
            parse_range(
                "--t-over-r",
                "thickness ratio T/R",
                tr,
                Dimension::Dimensionless,
            )?,
        ),
        (None, None) => (
            MapAxes::Millimetres,
            parse_range(
                "--h",
                "height H",
                args.h.as_deref().unwrap_or("10mm:20mm:10"),
                Dimension::Length,
            )?,
            parse_range(
                "--t",
                "thickness T",
                args.t.as_deref().unwrap_or("2mm:6mm:10"),
                Dimension::Length,
            )?,
        ),
        _ => bail!("give both --h-over-r and --t-over-r (or --h and --t in lengths)"),
    };
    let scale = match axes {
        MapAxes::Ratio => radius_m,
        MapAxes::Millimetres => 1.0,
    };
    let mut points = Vec::with_capacity(h.values.len() * t.values.len());
    for &tv in &t.values {
        for &hv in &h.values {
            points.push(MapPoint {
                h: hv * scale,
                t: tv * scale,
            });
        }
    }
    Ok(MapPlan {
        axes,
        h,
        t,
        settings,
        points,
    })
}

/// Counts of a map by outcome.
#[derive(Debug, Clone, Default, Serialize)]
pub struct MapCounts {
    /// Points in the grid.
    pub total: usize,
    /// Bistable points.
    pub bistable: usize,
    /// Monostable points.
    pub monostable: usize,
    /// Self-intersecting geometries.
    pub invalid_geometry: usize,
    /// Failed analyses.
    pub failed: usize,
}

/// Counts the records by outcome.
pub fn counts(records: &[MapRecord]) -> MapCounts {
    MapCounts {
        total: records.len(),
        bistable: records.iter().filter(|r| r.is_bistable()).count(),
        monostable: records.iter().filter(|r| r.monostable()).count(),
        invalid_geometry: records
            .iter()
            .filter(|r| r.status == MapStatus::InvalidGeometry)
            .count(),
        failed: records
            .iter()
            .filter(|r| r.status == MapStatus::Failed)
            .count(),
    }
}

/// Drops the `failed` rows of an existing map file (for `--retry-failed`).
fn drop_failed(path: &Path) -> Result<usize> {
    let recs: Vec<MapRecord> = sweep::read_records(path)?;
    let keep: Vec<&MapRecord> = recs
        .iter()
        .filter(|r| r.status != MapStatus::Failed)
        .collect();
    let dropped = recs.len() - keep.len();
    if dropped > 0 {
        let mut w = csv::Writer::from_path(path)
            .with_context(|| format!("cannot rewrite {}", path.display()))?;
        for r in keep {
            w.serialize(r)?;
        }
        w.flush()?;
    }
    Ok(dropped)
}

/// Runs the command.
pub fn run(args: MapArgs) -> Result<()> {
    run_records(args).map(|_| ())
}

/// Runs the command and returns the map's records (in grid order).
pub fn run_records(args: MapArgs) -> Result<Vec<MapRecord>> {
    let plan = plan(&args)?;
    let started = Instant::now();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create output folder {}", args.out.display()))?;
    let csv_path = args.out.join("map.csv");
    if args.retry_failed && csv_path.exists() {
        let n = drop_failed(&csv_path)?;
        if n > 0 && !args.json {
            eprintln!("retrying {n} failed point(s)");
        }
    }
    let settings = plan.settings;
    let sweep_it = || {
        sweep::run(
            &plan.points,
            &csv_path,
            |p| point_key(p, &settings),
            |p| Ok(analyse_point(p, &settings)),
            "map",
        )
    };
    let (records, info) = match args.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("cannot start the worker threads")?
            .install(sweep_it)?,
        None => sweep_it()?,
    };
    for (k, e) in &info.failed {
        eprintln!("warning: map point {k} could not be recorded: {e}");
    }
    let failed: Vec<&MapRecord> = records
        .iter()
        .filter(|r| r.status == MapStatus::Failed)
        .collect();
    for r in failed.iter().take(SHOWN_FAILURES) {
        let short: String = r.message.chars().take(240).collect();
        let more = if short.len() < r.message.len() {
            " ..."
        } else {
            ""
        };
        eprintln!(
            "warning: H = {:.4} mm, T = {:.4} mm failed: {short}{more}",
            r.h_m * 1e3,
            r.t_m * 1e3,
        );
    }
    if failed.len() > SHOWN_FAILURES {
        eprintln!(
            "warning: {} more points failed (messages in map.csv and map.json)",
            failed.len() - SHOWN_FAILURES
        );
    }
    let c = counts(&records);
    let short = |v: f64| (v * 1e4).round() / 1e4;
    let note = format!(
        "R = {} mm, mu = {} kPa, mesh {}x{}",
        short(settings.radius_m * 1e3),
        short(settings.shear_modulus_pa * 1e-3),
        settings.mesh.n_along,
        settings.mesh.n_through
    );
    let files = shell_maps::draw_maps(&records, plan.axes, settings.kind, &note, &args.out)
        .context("cannot draw the maps (map.csv is kept; re-run to draw them)")?;
    let threads = args.threads.unwrap_or_else(rayon::current_num_threads);
    let point_wall: f64 = records.iter().map(|r| r.wall_s).sum();
    let summary = serde_json::json!({
        "kind": settings.kind.name(),
        "thickness_axis": match settings.kind { MapKind::Single => "wall thickness T", MapKind::Double => "total thickness T_total = 2 T" },
        "axes": match plan.axes { MapAxes::Ratio => "ratio", MapAxes::Millimetres => "length" },
        "h": plan.h,
        "t": plan.t,
        "R_m": settings.radius_m,
        "S_m": settings.rim_m,
        "mu_Pa": settings.shear_modulus_pa,
        "mesh": { "n_along": settings.mesh.n_along, "n_through": settings.mesh.n_through,
                  "rim_share": settings.mesh.rim_share, "grading": settings.mesh.grading },
        "support": settings.support,
        "support_text": settings.support.to_string(),
        "analysis": { "mep": false, "classify_path": false },
        "threads": threads,
        "counts": c,
        "points": info.total,
        "reused": info.reused,
        "computed": info.computed,
        "not_recorded": info.failed,
        "failed": records.iter().filter(|r| r.status == MapStatus::Failed)
            .map(|r| serde_json::json!({ "key": r.key, "message": r.message }))
            .collect::<Vec<_>>(),
        "wall_s": started.elapsed().as_secs_f64(),
        "points_wall_s": point_wall,
        "csv": csv_path,
        "files": files,
    });
    let json_path = args.out.join("map.json");
    crate::output::write_json(&summary, &json_path)?;
    if args.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        println!(
            "map of {} ({note}, {})",
            settings.kind.label(),
            plan.settings.support
        );
        println!(
            "  {} points: {} computed, {} reused from {}",
            info.total,
            info.computed,
            info.reused,
            csv_path.display()
        );
        println!(
            "  {} bistable, {} monostable, {} invalid geometry (T >= R^2/(6H)), {} failed",
            c.bistable, c.monostable, c.invalid_geometry, c.failed
        );
        println!(
            "  wall time {:.1} s on {threads} thread(s)",
            started.elapsed().as_secs_f64()
        );
        println!("  wrote {}", json_path.display());
        for f in &files {
            println!("  wrote {}", f.display());
        }
    }
    Ok(records)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_linear_by_default_and_with_lin_and_geometric_with_log() {
        let d = Dimension::Length;
        let plain = parse_range("--t", "thickness", "2mm:6mm:3", d).unwrap();
        let lin = parse_range("--t", "thickness", "lin:2mm:6mm:3", d).unwrap();
        assert_eq!(plain.values, lin.values);
        assert!((plain.values[1] - 4e-3).abs() < 1e-15);
        let log = parse_range("--t", "thickness", "log:1mm:100mm:3", d).unwrap();
        assert!((log.values[1] - 10e-3).abs() < 1e-15, "{:?}", log.values);
        assert_eq!(log.values[2], 0.1);
        assert!(parse_range("--t", "thickness", "log:1mm:100mm", d).is_err());
    }

    /// The keys are part of the shipped map seeds (`data/fe/map-*/map.csv`,
    /// figure records): their text must not change.
    #[test]
    fn point_keys_keep_the_text_of_the_shipped_seeds() {
        let mut s = MapSettings {
            kind: MapKind::Double,
            radius_m: 0.0254,
            rim_m: 0.02,
            shear_modulus_pa: 83000.0,
            mesh: ShellMeshParams {
                n_along: 32,
                n_through: 4,
                grading: 0.0,
                ..ShellMeshParams::default()
            },
            support: RimSupport::ClampedRim,
            harmonics: 0,
        };
        let p = MapPoint { h: 0.01, t: 0.002 };
        assert_eq!(
            point_key(&p, &s),
            "double|H=0.01|T_total=0.002|R=0.0254|S=0.02|mu=83000|mesh=32x4x0|clamped_rim|k10"
        );
        s.kind = MapKind::Single;
        assert_eq!(
            point_key(&p, &s),
            "single|H=0.01|T=0.002|R=0.0254|S=0.02|mu=83000|mesh=32x4|clamped_rim|k10"
        );
    }
}
