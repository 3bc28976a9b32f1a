//! Scenario files (TOML) and command-line overrides, filling the typed
//! [`chain::Scenario`].
//!
//! Quantities are written as numbers (SI) or strings with units
//! (`lt = "28 mm"`, `dp = "10 psi"`). The file format:
//!
//! ```toml
//! description = "..."
//! [array]   # n, mass, beta, lt, r, pitch, p_atm, landscape, interp, coupling, outlet,
//!           # orientation = "initial-state"|"as-tabulated", mass_model = "constant"|"path"
//! [drive]   # excite = "tanh"|"pressure"|"none", f, t0, dp, pulse_start, pulse, from,
//!           # table = "none"|"builtin:paper-double"|"file:PATH.csv" (the tanh-driven shell)
//! [solver]  # t_end, rtol, atol, dt_out, max_steps
//! [[shell]] # position (1-based), landscape, mass, beta, polarity = "face"|"forward"|"backward"
//! ```
//! Built-in scenarios (the `scenarios/` folder, embedded in the binary) are
//! named by file stem; `n10-forward` is the default.

use anyhow::{anyhow, bail, Context, Result};
use chain::{Coupling, Direction, Excitation, Outlet, Scenario, Shell, Solver, Tubes};
use landscape::{Interpolation, Landscape, Polarity};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use units::Dimension;

/// The scenario files shipped with shellwave: (stem, contents).
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "n10-forward",
        include_str!("../../../scenarios/n10-forward.toml"),
    ),
    (
        "n10-backward",
        include_str!("../../../scenarios/n10-backward.toml"),
    ),
    (
        "n12-forward",
        include_str!("../../../scenarios/n12-forward.toml"),
    ),
    (
        "n12-backward",
        include_str!("../../../scenarios/n12-backward.toml"),
    ),
    ("n10-lt22", include_str!("../../../scenarios/n10-lt22.toml")),
    (
        "n10-172kpa",
        include_str!("../../../scenarios/n10-172kpa.toml"),
    ),
    (
        "p10psi-forward",
        include_str!("../../../scenarios/p10psi-forward.toml"),
    ),
    (
        "p10psi-backward",
        include_str!("../../../scenarios/p10psi-backward.toml"),
    ),
    (
        "p15psi-forward",
        include_str!("../../../scenarios/p15psi-forward.toml"),
    ),
    (
        "p15psi-backward",
        include_str!("../../../scenarios/p15psi-backward.toml"),
    ),
    (
        "p20psi-forward",
        include_str!("../../../scenarios/p20psi-forward.toml"),
    ),
    (
        "p20psi-backward",
        include_str!("../../../scenarios/p20psi-backward.toml"),
    ),
    (
        "p25psi-forward",
        include_str!("../../../scenarios/p25psi-forward.toml"),
    ),
    (
        "p25psi-backward",
        include_str!("../../../scenarios/p25psi-backward.toml"),
    ),
    (
        "tunable-12p1-forward",
        include_str!("../../../scenarios/tunable-12p1-forward.toml"),
    ),
    (
        "tunable-12p1-backward",
        include_str!("../../../scenarios/tunable-12p1-backward.toml"),
    ),
];

/// The scenario `shellwave chain` runs with no arguments.
pub const DEFAULT: &str = "n10-forward";

/// A number (SI) or a string with a unit.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum Quantity {
    /// SI value
    Number(f64),
    /// text with unit
    Text(String),
}

impl Quantity {
    fn si(&self, field: &str, dim: Dimension) -> Result<f64> {
        match self {
            Quantity::Number(x) if x.is_finite() => Ok(*x),
            Quantity::Number(x) => bail!("{field}: {x} is not a finite number"),
            Quantity::Text(s) => units::parse(s, dim).with_context(|| field.to_string()),
        }
    }
}

/// `[array]`
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArraySection {
    pub n: Option<usize>,
    pub mass: Option<Quantity>,
    pub beta: Option<Quantity>,
    pub lt: Option<Quantity>,
    pub r: Option<Quantity>,
    pub pitch: Option<Quantity>,
    pub p_atm: Option<Quantity>,
    pub landscape: Option<String>,
    pub interp: Option<String>,
    pub coupling: Option<String>,
    pub outlet: Option<String>,
    pub orientation: Option<String>,
    pub mass_model: Option<String>,
}

/// `[drive]`
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSection {
    pub excite: Option<String>,
    pub f: Option<Quantity>,
    pub t0: Option<Quantity>,
    pub dp: Option<Quantity>,
    pub pulse_start: Option<Quantity>,
    pub pulse: Option<Quantity>,
    pub from: Option<String>,
    /// the tanh-driven shell's drive table (`builtin:NAME`, `file:PATH`,
    /// or `none`: the 1-DOF shell)
    pub table: Option<String>,
}

/// `[solver]`
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSection {
    pub t_end: Option<Quantity>,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    pub dt_out: Option<Quantity>,
    pub max_steps: Option<usize>,
}

/// `[[shell]]`: a shell that differs from the rest.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShellSection {
    pub position: usize,
    pub landscape: Option<String>,
    pub mass: Option<Quantity>,
    pub beta: Option<Quantity>,
    pub polarity: Option<String>,
}

/// A whole scenario file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    pub description: Option<String>,
    #[serde(default)]
    pub array: ArraySection,
    #[serde(default)]
    pub drive: DriveSection,
    #[serde(default)]
    pub solver: SolverSection,
    #[serde(default)]
    pub shell: Vec<ShellSection>,
    /// where relative landscape paths are resolved (not in the file)
    #[serde(skip)]
    pub base_dir: Option<PathBuf>,
    /// a drive table named on the command line resolves from the cwd
    #[serde(skip)]
    pub drive_base_dir_cwd: bool,
    /// the file or built-in it came from (not in the file)
    #[serde(skip)]
    pub origin: String,
}

impl ScenarioFile {
    /// Parse TOML text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        let mut f: ScenarioFile = toml::from_str(text).map_err(|e| {
            let msg = e.to_string();
            let hint = unknown_key_hint(&msg).unwrap_or_default();
            anyhow!("scenario {origin}: {}{hint}", msg.trim_end())
        })?;
        f.origin = origin.to_string();
        Ok(f)
    }

    /// A path to a file, or the stem of a built-in scenario.
    pub fn load(name_or_path: &str) -> Result<Self> {
        let p = Path::new(name_or_path);
        // a folder of that name (an --out of an earlier run) does not
        // hide the built-in scenario
        if p.is_file() {
            let text = std::fs::read_to_string(p)
                .with_context(|| format!("cannot read scenario file {}", p.display()))?;
            let mut f = Self::parse(&text, &p.display().to_string())?;
            f.base_dir = p.parent().map(Path::to_path_buf);
            return Ok(f);
        }
        let stem = name_or_path.trim_end_matches(".toml");
        let stem = stem.rsplit('/').next().unwrap_or(stem);
        match BUILTIN.iter().find(|b| b.0 == stem) {
            Some((s, text)) => Self::parse(text, &format!("built-in scenario '{s}'")),
            None => bail!(
                "no scenario file '{name_or_path}' and no built-in scenario of that name (built-ins: {})",
                BUILTIN.iter().map(|b| b.0).collect::<Vec<_>>().join(", ")
            ),
        }
    }
}

/// Command-line overrides (strings as typed; parsed with units here).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct Overrides {
    /// number of shells N
    #[arg(long)]
    pub n: Option<usize>,
    /// shell mass, e.g. 30g
    #[arg(long, allow_hyphen_values = true)]
    pub m: Option<String>,
    /// damping beta, e.g. 2.5kg/s
    #[arg(long, allow_hyphen_values = true)]
    pub beta: Option<String>,
    /// tube segment length L_t, e.g. 28mm
    #[arg(long, allow_hyphen_values = true)]
    pub lt: Option<String>,
    /// tube radius R, e.g. 25.4mm
    #[arg(long, allow_hyphen_values = true)]
    pub r: Option<String>,
    /// shell-to-shell pitch for m/s (default: L_t)
    #[arg(long, allow_hyphen_values = true)]
    pub pitch: Option<String>,
    /// landscape: builtin:NAME | file:PATH.csv | quartic:ks=..,h=..,a=.. | biased:...
    #[arg(long)]
    pub landscape: Option<String>,
    /// table interpolation: spline | linear-force (the published model)
    #[arg(long)]
    pub interp: Option<String>,
    /// drive: tanh | pressure | none
    #[arg(long)]
    pub excite: Option<String>,
    /// tanh steepness f, e.g. 43.4 (1/s)
    #[arg(long)]
    pub f: Option<String>,
    /// tanh centre time t0, e.g. 0.136s
    #[arg(long)]
    pub t0: Option<String>,
    /// pressure pulse amplitude, e.g. 10psi or 69kPa
    #[arg(long)]
    pub dp: Option<String>,
    /// pressure pulse duration, e.g. 100ms
    #[arg(long)]
    pub pulse: Option<String>,
    /// pressure pulse start, e.g. 0s
    #[arg(long)]
    pub pulse_start: Option<String>,
    /// launch end: left | right
    #[arg(long)]
    pub from: Option<String>,
    /// coupling: paper | work
    #[arg(long)]
    pub coupling: Option<String>,
    /// mass of each shell: constant (m at the pole, the published model) |
    /// path (the landscape table's path-consistent M(u), column M_kg)
    #[arg(long)]
    pub mass_model: Option<String>,
    /// the tanh-driven shell's second degree of freedom: none (it sweeps
    /// its landscape's dV(u), the 1-DOF shell) | builtin:paper-double (the
    /// FE shell's swept volume with its pole held, under the pressure of
    /// the tube it compresses) | file:PATH.csv
    #[arg(long)]
    pub drive_table: Option<String>,
    /// far end: vented | sealed
    #[arg(long)]
    pub outlet: Option<String>,
    /// how a double shell's table (equal minima, barrier off the middle) is
    /// read by shells that start in its second state: initial-state
    /// (mirrored, the default: a backward wave mirrors the forward one) |
    /// as-tabulated
    #[arg(long)]
    pub orientation: Option<String>,
    /// end time, e.g. 1s
    #[arg(long)]
    pub t_end: Option<String>,
    /// relative tolerance
    #[arg(long)]
    pub rtol: Option<f64>,
    /// absolute tolerance
    #[arg(long)]
    pub atol: Option<f64>,
    /// time-series spacing, e.g. 0.5ms
    #[arg(long)]
    pub dt_out: Option<String>,
    /// place a (charged) tunable shell: POSITION, POSITION:POLARITY or POSITION:POLARITY:LANDSCAPE (polarity face, forward or backward)
    #[arg(long = "tunable")]
    pub tunable: Vec<String>,
}

fn text(q: &Option<String>) -> Option<Quantity> {
    q.as_ref().map(|s| Quantity::Text(s.clone()))
}

impl ScenarioFile {
    /// Apply command-line overrides.
    pub fn apply(&mut self, o: &Overrides) -> Result<()> {
        let a = &mut self.array;
        if o.n.is_some() {
            a.n = o.n;
        }
        macro_rules! set {
            ($dst:expr, $src:expr) => {
                if let Some(v) = text(&$src) {
                    $dst = Some(v);
                }
            };
        }
        set!(a.mass, o.m);
        set!(a.beta, o.beta);
        set!(a.lt, o.lt);
        set!(a.r, o.r);
        set!(a.pitch, o.pitch);
        if o.landscape.is_some() {
            a.landscape = o.landscape.clone();
            // a user landscape on the command line resolves from the cwd
            self.base_dir = None;
        }
        if o.interp.is_some() {
            a.interp = o.interp.clone();
        }
        if o.coupling.is_some() {
            a.coupling = o.coupling.clone();
        }
        if o.mass_model.is_some() {
            a.mass_model = o.mass_model.clone();
        }
        if o.outlet.is_some() {
            a.outlet = o.outlet.clone();
        }
        if o.orientation.is_some() {
            a.orientation = o.orientation.clone();
        }
        let d = &mut self.drive;
        if o.excite.is_some() {
            d.excite = o.excite.clone();
        }
        set!(d.f, o.f);
        set!(d.t0, o.t0);
        set!(d.dp, o.dp);
        set!(d.pulse, o.pulse);
        set!(d.pulse_start, o.pulse_start);
        if o.from.is_some() {
            d.from = o.from.clone();
        }
        if o.drive_table.is_some() {
            d.table = o.drive_table.clone();
            // a user table on the command line resolves from the cwd
            if o.drive_table
                .as_deref()
                .is_some_and(|t| t.starts_with("file:"))
            {
                self.drive_base_dir_cwd = true;
            }
        }
        let s = &mut self.solver;
        set!(s.t_end, o.t_end);
        set!(s.dt_out, o.dt_out);
        if o.rtol.is_some() {
            s.rtol = o.rtol;
        }
        if o.atol.is_some() {
            s.atol = o.atol;
        }
        for t in &o.tunable {
            let mut parts = t.splitn(3, ':');
            let pos: usize = parts.next().unwrap_or("").trim().parse().map_err(|_| {
                anyhow!("--tunable '{t}': expected POSITION[:POLARITY][:LANDSCAPE]")
            })?;
            let polarity = parts.next().map(str::to_string);
            let landscape = Some(
                parts
                    .next()
                    .map(str::to_string)
                    .unwrap_or_else(|| "builtin:tunable".to_string()),
            );
            self.shell.push(ShellSection {
                position: pos,
                landscape,
                mass: None,
                beta: None,
                polarity: polarity.or(Some("face".into())),
            });
        }
        Ok(())
    }

    /// Build the typed scenario (every default documented here).
    pub fn build(&self) -> Result<Scenario> {
        let a = &self.array;
        let at = |field: &str| format!("{} [array] {field}", self.origin);
        let q = |v: &Option<Quantity>, field: String, dim, default: f64| -> Result<f64> {
            match v {
                Some(v) => v.si(&field, dim),
                None => Ok(default),
            }
        };
        let n = a.n.unwrap_or(10);
        if n == 0 {
            bail!("{}: n = 0: the array needs at least one shell", at("n"));
        }
        if n > MAX_SHELLS {
            bail!("{}: n = {n}: at most {MAX_SHELLS} shells", at("n"));
        }
        let interp = match a.interp.as_deref() {
            None | Some("spline") => Interpolation::Spline,
            Some("linear-force") | Some("linear") => Interpolation::LinearForce,
            Some(other) => bail!("{}: '{other}' is not spline | linear-force", at("interp")),
        };
        let spec = a.landscape.as_deref().unwrap_or("builtin:default");
        let base = self.base_dir.as_deref();
        let land =
            Arc::new(Landscape::from_spec(spec, base, interp).with_context(|| at("landscape"))?);
        let mass = match &a.mass {
            Some(v) => v.si(&at("mass"), Dimension::Mass)?,
            None => land.mass.unwrap_or(0.03),
        };
        let beta = q(&a.beta, at("beta"), Dimension::Damping, 2.5)?;
        let lt = q(&a.lt, at("lt"), Dimension::Length, 0.028)?;
        let r = q(&a.r, at("r"), Dimension::Length, 0.0254)?;
        let pitch = q(&a.pitch, at("pitch"), Dimension::Length, lt)?;
        let p_atm = q(&a.p_atm, at("p_atm"), Dimension::Pressure, chain::P_ATM)?;
        // a bare number is SI: one far outside what the quantity can be is
        // most likely a forgotten unit (issue 23)
        for (given, field, what, value, range, hint, si) in [
            (
                &a.mass,
                "mass",
                "shell mass",
                mass,
                PLAUSIBLE_MASS,
                ("g", 1e-3),
                "kg",
            ),
            (
                &a.lt,
                "lt",
                "tube length",
                lt,
                PLAUSIBLE_LENGTH,
                ("mm", 1e-3),
                "m",
            ),
            (
                &a.r,
                "r",
                "tube radius",
                r,
                PLAUSIBLE_LENGTH,
                ("mm", 1e-3),
                "m",
            ),
            (
                &a.pitch,
                "pitch",
                "pitch",
                pitch,
                PLAUSIBLE_LENGTH,
                ("mm", 1e-3),
                "m",
            ),
            (
                &a.p_atm,
                "p_atm",
                "atmospheric pressure",
                p_atm,
                PLAUSIBLE_P_ATM,
                ("kPa", 1e3),
                "Pa",
            ),
        ] {
            if given.is_some() {
                plausible(&at(field), what, value, range, hint, si)?;
            }
        }
        // unless told, the landscape's own reduced model (its coupling and,
        // under a tanh drive, its drive table), else the published paper
        // coupling and the 1-DOF driven shell
        let preferred = landscape::builtin::reduced_model(&land.label);
        let coupling = match a.coupling.as_deref() {
            None => match preferred.map(|p| p.0) {
                Some("work") => Coupling::Work,
                _ => Coupling::Paper,
            },
            Some("paper") => Coupling::Paper,
            Some("work") => Coupling::Work,
            Some(o) => bail!("{}: '{o}' is not paper | work", at("coupling")),
        };
        let mass_model = match a.mass_model.as_deref() {
            None | Some("constant") => chain::MassModel::Constant,
            Some("path") => chain::MassModel::Path,
            Some(o) => bail!("{}: '{o}' is not constant | path", at("mass_model")),
        };
        let outlet = match a.outlet.as_deref() {
            None | Some("vented") => Outlet::Vented,
            Some("sealed") => Outlet::Sealed,
            Some(o) => bail!("{}: '{o}' is not vented | sealed", at("outlet")),
        };
        let orientation = match a.orientation.as_deref() {
            None | Some("initial-state") => chain::Orientation::InitialState,
            Some("as-tabulated") => chain::Orientation::AsTabulated,
            Some(o) => bail!(
                "{}: '{o}' is not initial-state | as-tabulated",
                at("orientation")
            ),
        };
        let d = &self.drive;
        let dt = |field: &str| format!("{} [drive] {field}", self.origin);
        let direction = match d.from.as_deref() {
            None | Some("left") | Some("forward") => Direction::Forward,
            Some("right") | Some("backward") => Direction::Backward,
            Some(o) => bail!("{}: '{o}' is not left | right", dt("from")),
        };
        // every drive value is parsed whatever the drive (an invalid one is
        // an error naming it), and one the drive does not use is a warning
        let drive_values = [
            ("f", &d.f, Dimension::Frequency),
            ("t0", &d.t0, Dimension::Time),
            ("dp", &d.dp, Dimension::Pressure),
            ("pulse_start", &d.pulse_start, Dimension::Time),
            ("pulse", &d.pulse, Dimension::Time),
        ];
        for (name, value, dim) in &drive_values {
            if let Some(v) = value {
                v.si(&dt(name), *dim)?;
            }
        }
        let (kind, used): (&str, &[&str]) = match d.excite.as_deref() {
            None | Some("tanh") => ("tanh", &["f", "t0"]),
            Some("pressure") => ("pressure", &["dp", "pulse_start", "pulse"]),
            _ => ("none", &[]),
        };
        for (name, value, _) in &drive_values {
            if value.is_some() && !used.contains(name) {
                eprintln!(
                    "warning: {} is ignored: the {kind} drive does not use it",
                    dt(name)
                );
            }
        }
        let excitation = match d.excite.as_deref() {
            None | Some("tanh") => Excitation::Tanh {
                f: q(&d.f, dt("f"), Dimension::Frequency, 43.4)?,
                t0: q(&d.t0, dt("t0"), Dimension::Time, 0.136)?,
            },
            Some("pressure") => Excitation::Pressure {
                dp: q(
                    &d.dp,
                    dt("dp"),
                    Dimension::Pressure,
                    units::parse("10 psi", Dimension::Pressure)?,
                )?,
                start: q(&d.pulse_start, dt("pulse_start"), Dimension::Time, 0.0)?,
                duration: q(&d.pulse, dt("pulse"), Dimension::Time, 0.1)?,
            },
            Some("none") => Excitation::None,
            Some(o) => bail!("{}: '{o}' is not tanh | pressure | none", dt("excite")),
        };
        let tanh = matches!(excitation, Excitation::Tanh { .. });
        let table_spec = match d.table.as_deref().map(str::trim) {
            None if tanh => preferred.map(|p| p.1),
            None => None,
            Some(t) => Some(t),
        };
        let drive_table = match table_spec {
            None | Some("none") => None,
            Some(spec) => {
                let base = if self.drive_base_dir_cwd {
                    None
                } else {
                    self.base_dir.as_deref()
                };
                Some(Arc::new(
                    landscape::DriveTable::from_spec(spec, base).with_context(|| dt("table"))?,
                ))
            }
        };
        let s = &self.solver;
        let st = |field: &str| format!("{} [solver] {field}", self.origin);
        let solver = Solver {
            t_end: q(&s.t_end, st("t_end"), Dimension::Time, 0.6)?,
            rtol: s.rtol.unwrap_or(1e-9),
            atol: s.atol.unwrap_or(1e-12),
            dt_out: match &s.dt_out {
                Some(v) => Some(v.si(&st("dt_out"), Dimension::Time)?),
                None => None,
            },
            energy: true,
            snapshots: Vec::new(),
            max_steps: s.max_steps.unwrap_or(50_000_000),
        };
        let mut shells: Vec<Shell> = (0..n)
            .map(|_| Shell {
                landscape: land.clone(),
                mass,
                damping: beta,
            })
            .collect();
        for (i, sh) in self.shell.iter().enumerate() {
            let field = |f: &str| format!("{} [[shell]] #{} {f}", self.origin, i + 1);
            if sh.position == 0 || sh.position > n {
                bail!(
                    "{}: position {} is outside the array 1..={n}",
                    field("position"),
                    sh.position
                );
            }
            let slot = &mut shells[sh.position - 1];
            // read whether or not the shell has a landscape of its own
            let pol = match sh.polarity.as_deref() {
                None => None,
                Some("face") => Some(match direction {
                    Direction::Forward => Polarity::Forward,
                    Direction::Backward => Polarity::Backward,
                }),
                Some(p) => Some(Polarity::parse(p).ok_or_else(|| {
                    anyhow!(
                        "{}: '{p}' is not face | forward | backward",
                        field("polarity")
                    )
                })?),
            };
            if let Some(spec) = &sh.landscape {
                let l =
                    Landscape::from_spec(spec, base, interp).with_context(|| field("landscape"))?;
                let l = match pol {
                    Some(p) => l.with_polarity(p).with_context(|| field("polarity"))?,
                    None => l,
                };
                if sh.mass.is_none() {
                    if let Some(m) = l.mass {
                        slot.mass = m;
                    }
                }
                slot.landscape = Arc::new(l);
            } else if let Some(p) = pol {
                // the array's landscape, for this shell's polarity
                let l = slot
                    .landscape
                    .with_polarity(p)
                    .with_context(|| field("polarity"))?;
                slot.landscape = Arc::new(l);
            }
            // checked here: a later [[shell]] at the same position would
            // hide the value from the model's validation
            if let Some(m) = &sh.mass {
                slot.mass = m.si(&field("mass"), Dimension::Mass)?;
                if !(slot.mass.is_finite() && slot.mass > 0.0) {
                    bail!(
                        "{}: {} kg must be a positive mass",
                        field("mass"),
                        slot.mass
                    );
                }
            }
            if let Some(b) = &sh.beta {
                slot.damping = b.si(&field("beta"), Dimension::Damping)?;
                if !(slot.damping.is_finite() && slot.damping >= 0.0) {
                    bail!(
                        "{}: {} kg/s must be a damping >= 0",
                        field("beta"),
                        slot.damping
                    );
                }
            }
        }
        // an array value every [[shell]] replaces is not seen by the
        // model's validation: check it here
        if a.mass.is_some() && mass <= 0.0 && shells.iter().all(|s| s.mass != mass) {
            bail!("{}: {mass} kg must be a positive mass", at("mass"));
        }
        if a.beta.is_some() && beta < 0.0 && shells.iter().all(|s| s.damping != beta) {
            bail!("{}: {beta} kg/s must be a damping >= 0", at("beta"));
        }
        let sc = Scenario {
            shells,
            tubes: Tubes {
                radius: r,
                length: lt,
                p_atm,
                pitch,
            },
            coupling,
            outlet,
            direction,
            excitation,
            solver,
            initial: None,
            orientation,
            mass_model,
            drive_table,
        };
        chain::validate(&sc).with_context(|| format!("scenario {}", self.origin))?;
        Ok(sc)
    }
}

/// Most shells in an array (a larger `n` is refused before any memory for
/// it is taken).
pub const MAX_SHELLS: usize = 1_000_000;

/// Plausible shell masses (kg): 0.1 g to 10 kg.
pub const PLAUSIBLE_MASS: (f64, f64) = (1e-4, 10.0);
/// Plausible tube lengths, radii and pitches (m): 0.5 mm to 2 m.
pub const PLAUSIBLE_LENGTH: (f64, f64) = (5e-4, 2.0);
/// Plausible atmospheric pressures (Pa): 1 kPa to 10 MPa.
pub const PLAUSIBLE_P_ATM: (f64, f64) = (1e3, 1e7);

/// `value` (SI) of `what` inside `range`, else an error naming `field`,
/// with the unit `hint.0` (`hint.1` of SI) suggested where the same number
/// in it would be plausible. Non-positive values are left to the model's
/// validation, whose message says why.
fn plausible(
    field: &str,
    what: &str,
    value: f64,
    range: (f64, f64),
    hint: (&str, f64),
    si: &str,
) -> Result<()> {
    if value.is_nan() || value <= 0.0 || (range.0..=range.1).contains(&value) {
        return Ok(());
    }
    let (unit, scale) = hint;
    let suggestion = if (range.0..=range.1).contains(&(value * scale)) {
        format!("; did you mean {value}{unit}?")
    } else {
        String::new()
    };
    bail!(
        "{field}: {value} {si} is not a plausible {what} (expected {} to {} {si}){suggestion}",
        range.0,
        range.1
    )
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn every_builtin_scenario_builds() {
        for (name, _) in BUILTIN {
            let f = ScenarioFile::load(name).unwrap();
            let sc = f.build().unwrap();
            assert!(!sc.shells.is_empty(), "{name}");
        }
    }

    #[test]
    fn overrides_win_and_units_are_read() {
        let mut f = ScenarioFile::load(DEFAULT).unwrap();
        f.apply(&Overrides {
            n: Some(7),
            lt: Some("22 mm".into()),
            dp: Some("10psi".into()),
            excite: Some("pressure".into()),
            ..Default::default()
        })
        .unwrap();
        let sc = f.build().unwrap();
        assert_eq!(sc.shells.len(), 7);
        assert!((sc.tubes.length - 0.022).abs() < 1e-15);
        match sc.excitation {
            Excitation::Pressure { dp, .. } => assert!((dp - 68_947.57).abs() < 0.01),
            _ => panic!("expected pressure"),
        }
    }

    #[test]
    fn bad_input_names_the_field() {
        let cases = [
            (
                Overrides {
                    n: Some(0),
                    ..Default::default()
                },
                "n = 0",
            ),
            (
                Overrides {
                    lt: Some("-3 mm".into()),
                    ..Default::default()
                },
                "'lt'",
            ),
            (
                Overrides {
                    m: Some("30 furlongs".into()),
                    ..Default::default()
                },
                "furlongs",
            ),
            (
                Overrides {
                    beta: Some("NaN".into()),
                    ..Default::default()
                },
                "beta",
            ),
            (
                Overrides {
                    landscape: Some("builtin:nope".into()),
                    ..Default::default()
                },
                "nope",
            ),
            (
                Overrides {
                    landscape: Some("file:/no/such.csv".into()),
                    ..Default::default()
                },
                "/no/such.csv",
            ),
            (
                Overrides {
                    from: Some("up".into()),
                    ..Default::default()
                },
                "from",
            ),
            (
                Overrides {
                    tunable: vec!["99".into()],
                    ..Default::default()
                },
                "position 99",
            ),
        ];
        for (o, needle) in cases {
            let mut f = ScenarioFile::load(DEFAULT).unwrap();
            let r = f.apply(&o).and_then(|_| f.build());
            let e = format!("{:#}", r.unwrap_err());
            assert!(e.contains(needle), "expected '{needle}' in: {e}");
        }
        let e = ScenarioFile::parse("[array]\nnn = 3\n", "t.toml").unwrap_err();
        assert!(format!("{e:#}").contains("nn"), "{e:#}");
    }
}

/// For TOML's "unknown field `X`, expected one of `a`, `b`, ..." the
/// nearest known key, as "\n(did you mean `b`?)", when one is close (at
/// most a third of its letters edited).
fn unknown_key_hint(msg: &str) -> Option<String> {
    let rest = msg.split("unknown field `").nth(1)?;
    let (key, rest) = rest.split_once('`')?;
    let known = rest.split("expected one of ").nth(1)?;
    let names: Vec<&str> = known
        .split(',')
        .filter_map(|n| n.trim().trim_matches('`').split('`').next())
        .filter(|n| !n.is_empty())
        .collect();
    let (best, d) = names
        .iter()
        .map(|n| (*n, edit_distance(key, n)))
        .min_by_key(|(_, d)| *d)?;
    (d <= best.len().max(key.len()).div_ceil(3)).then(|| format!("\n(did you mean `{best}`?)"))
}

/// Levenshtein distance between two short strings.
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut prev = row[0];
        row[0] = i;
        for j in 1..=b.len() {
            let cur = row[j];
            row[j] = if a[i - 1] == b[j - 1] {
                prev
            } else {
                1 + prev.min(row[j]).min(row[j - 1])
            };
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod key_hint_tests {
    use super::*;

    #[test]
    fn an_unknown_key_gets_the_nearest_known_one() {
        let e = ScenarioFile::parse("[array]\ncouplng = \"work\"\n", "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("did you mean `coupling`?"), "{e}");
        let e = ScenarioFile::parse("[drive]\ntabel = \"none\"\n", "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("did you mean `table`?"), "{e}");
        // nothing near: no guess
        let e = ScenarioFile::parse("[array]\nzzzzzzzzzz = 1\n", "t")
            .unwrap_err()
            .to_string();
        assert!(!e.contains("did you mean"), "{e}");
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
