//! Path analysis of a single shell (spec sections 3 and 3.1): branches,
//! snaps, stationary states, bistability, and the energy landscape.
//!
//! Procedure ([`analyse_single`]):
//! 1. **Inverted state** ([`find_inverted_state`]): relaxation at zero
//!    cavity pressure ([`crate::solver::relax()`]) from the mirrored initial
//!    guess ([`SingleShell::inverted_guess`]). If it comes back to the
//!    natural state (pole within `H/10` of 0), the shell has no inverted
//!    state at `p = 0`: monostable. If it fails (for thick shells the
//!    mirrored shape is badly distorted and the flow slides into crease
//!    modes at the clamp corner), continuation in the thickness: the
//!    inverted state of a thin shell of the same `H`, then Newton at
//!    `p = 0` on shells of growing `T` up to the target; where that branch
//!    ends (a fold in `T`, or a corner element collapsing, said in the
//!    note) the shell is monostable at the target.
//! 2. **Branches** by volume control with adaptive steps, each traced to
//!    its volume limit point ([`trace_volume_legs`] without landing):
//!    the natural branch deflated (N-) and inflated (N+), the inverted
//!    branch inflated (I+) and deflated (I-).
//! 3. **Snaps**: at the limit point of N- the shell jumps, at fixed
//!    volume, to the inverted branch (the reference-model finding of spec
//!    section 3); the landing is Newton at the volume just past the limit
//!    from the I-branch state nearest in volume; if the other branch does
//!    not reach that volume, the snap is landed by relaxation at fixed
//!    volume from the limit state. Likewise from the limit of I+ back to N.
//! 4. **Stationary states** at `p = 0`: the natural and inverted states,
//!    and every sign change of `p` along the branches, refined by Newton
//!    under zero prescribed pressure; each classified by its index (the
//!    number of negative eigenvalues of the tangent under pressure
//!    control, [`crate::stability`]): 0 = stable, 1 = saddle.
//! 5. **Landscape** (`landscape`): the natural branch from the natural
//!    state up to its `p = 0` saddle (volume-controlled equilibria: the
//!    study's pressure-loaded path), then the pole-controlled path at zero
//!    pressure from that saddle down to the inverted state (constrained
//!    minima of `U` at fixed pole displacement; [`SingleShell::pole_problem`]).
//!    Both pass through the same saddle, so `U(u)` and `dV(u)` are
//!    continuous and monotone in `u` over the whole travel, with the barrier
//!    at a genuine stationary point. This is NOT the minimum energy path
//!    through the lowest saddle (the reference model found that one about
//!    20 % lower, off the pressure-loaded path); `saddles` lists every
//!    saddle found.
//!
//! Signs: `u_pole` is the FE pole displacement (negative downward) and `dV`
//! the cavity volume change (negative on deflation) in [`PathRecord`] and
//! [`LandscapePoint`]; [`ShellAnalysis::landscape_csv`] converts to the
//! array convention (pole travel toward the inverted state and the volume
//! the shell expels, both positive).

use serde::{Deserialize, Serialize};

pub mod harmonic;

pub use harmonic::{HarmonicInstability, Loading, NonAxisymmetricOnset};

use crate::assembly::{Problem, State};
use crate::constraints::RimSupport;
use crate::continuation::snap::{trace_volume_legs, SnapPathParams, VolumePath};
use crate::continuation::volume::extrapolate;
use crate::error::ShellError;
use crate::material::NeoHookean;
use crate::shells::SingleShell;
use crate::solver::{newton, relax, NewtonParams, RelaxParams};
use crate::stability::{free_modes, state_stability, StabilityAnalyser};

/// Which equilibrium branch a point lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Branch {
    /// Connected to the as-fabricated state.
    Natural,
    /// Connected to the inverted state.
    Inverted,
}

/// Saddles whose energies differ by less than this fraction of the barrier
/// are the same barrier (a double shell's two mirror-image saddles agree to
/// 1e-16): the minimum energy path then runs through the one nearest the
/// natural state, so that the choice does not hang on round-off.
pub const SADDLE_TIE_TOLERANCE: f64 = 1e-9;

/// One point of the published-style inflation/deflation path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PathRecord {
    /// Order along the experiment: 0 deflation from the natural state, 1
    /// inflation back, 2 deflation to zero volume change.
    pub leg: usize,
    /// Branch.
    pub branch: Branch,
    /// Cavity volume change from the as-fabricated cavity (m^3).
    pub dv_m3: f64,
    /// Cavity pressure (Pa).
    pub p_pa: f64,
    /// Pole displacement (m, FE sign: negative downward).
    pub u_pole_m: f64,
    /// Strain energy (J).
    pub energy_j: f64,
    /// Stable under volume control (the experiment's loading), when classified.
    pub stable: Option<bool>,
    /// The shell arrives here by a snap from the previous point.
    pub snap: bool,
    /// The lowest harmonic `n >= 1` with a negative mode here (mesh-scale
    /// modes included; [`harmonic`]), when checked; `None` also where all
    /// are stable.
    #[serde(default)]
    pub unstable_harmonic: Option<usize>,
}

/// Kind of a stationary state at `p = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StationaryKind {
    /// Index 0: a stable state.
    Minimum,
    /// Index 1: a transition state.
    Saddle,
    /// Index 2 or more.
    HigherSaddle,
}

/// A stationary state of the unloaded shell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StationaryState {
    /// Pole displacement (m).
    pub u_pole_m: f64,
    /// Cavity volume change (m^3).
    pub dv_m3: f64,
    /// Strain energy (J).
    pub energy_j: f64,
    /// Negative eigenvalues of the tangent under pressure control.
    pub index: usize,
    /// Zero eigenvalues (within the tolerance of [`crate::stability`]).
    pub zero: usize,
    /// Classification from the global index (negative modes that are not
    /// mesh-scale; [`crate::stability::free_modes`]), when the modes were
    /// computed; otherwise from `index`.
    pub kind: StationaryKind,
    /// Negative modes that are global (participation ratio >=
    /// [`crate::stability::LOCAL_MODE_PARTICIPATION`]), when computed.
    pub global_index: Option<usize>,
    /// The negative and zero modes (eigenvalue, participation ratio,
    /// mesh-scale or not), when computed.
    pub modes: Vec<crate::stability::Mode>,
    /// Where it was found.
    pub source: String,
    /// The unstable harmonics `n >= 1` ([`harmonic`]), when checked (empty:
    /// stable to every harmonic checked).
    #[serde(default)]
    pub unstable_harmonics: Option<Vec<HarmonicInstability>>,
    /// For a saddle, when its harmonics were checked and classified: it is
    /// a saddle of the 3D problem (no global mode of any `n >= 1` is
    /// unstable). `false`: the 3D barrier is lower.
    #[serde(default)]
    pub saddle_3d: Option<bool>,
}

/// One point of an energy landscape (FE signs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LandscapePoint {
    /// Pole displacement (m).
    pub u_pole_m: f64,
    /// Strain energy (J).
    pub energy_j: f64,
    /// Cavity volume change (m^3).
    pub dv_m3: f64,
    /// Cavity pressure (Pa; zero on the pole-controlled part).
    pub p_pa: f64,
    /// Path-consistent mass `M_u = dx^T M dx / du_pole^2` here (kg), when
    /// computed ([`AnalysisParams::shell_mass_kg`]).
    #[serde(default)]
    pub mass_kg: Option<f64>,
}

/// Settings of [`analyse_single`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AnalysisParams {
    /// Deepest deflation, as a multiple of the inverted state's volume
    /// change (default 1.25; for a monostable shell, of `-2 V_cavity`).
    pub deflation_factor: f64,
    /// Largest inflation, as a multiple of the cavity volume (default 0.3).
    pub inflation_factor: f64,
    /// Classify the stability of every path point (default true).
    pub classify_path: bool,
    /// Compute the minimum energy path by relaxation from the lowest saddle.
    pub mep: bool,
    /// Compute the negative modes of the stationary states and classify
    /// them as global or mesh-scale (default true; dense, about a second
    /// per state with a negative eigenvalue).
    pub modes: bool,
    /// Check the harmonics `1..=harmonics` at every path point and
    /// stationary state ([`harmonic`]; 0, the default: not checked;
    /// `shellwave shell` checks 12). About the path's own time again on
    /// two cores.
    #[serde(default = "default_harmonics")]
    pub harmonics: usize,
    /// With [`Self::harmonics`]: check every path point too (default
    /// true); `false`: the stationary states only (a few seconds).
    #[serde(default = "default_true")]
    pub harmonics_along_path: bool,
    /// The whole shell's mass (kg): when given, the minimum energy path
    /// carries its path-consistent mass `M_u` ([`LandscapePoint::mass_kg`]),
    /// the density making the whole mesh weigh this.
    #[serde(default)]
    pub shell_mass_kg: Option<f64>,
    /// Newton settings.
    pub newton: NewtonParams,
}

fn default_harmonics() -> usize {
    0
}

fn default_true() -> bool {
    true
}

impl Default for AnalysisParams {
    fn default() -> Self {
        Self {
            deflation_factor: 1.25,
            inflation_factor: 0.3,
            classify_path: true,
            mep: true,
            modes: true,
            harmonics: default_harmonics(),
            harmonics_along_path: true,
            shell_mass_kg: None,
            newton: NewtonParams::default(),
        }
    }
}

/// Everything [`analyse_single`] finds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShellAnalysis {
    /// Rim support used.
    pub support: RimSupport,
    /// Unknowns of the problem.
    pub unknowns: usize,
    /// Elements.
    pub elements: usize,
    /// The inflation/deflation path in the order of the experiment.
    pub path: Vec<PathRecord>,
    /// Stationary states at `p = 0` (natural first).
    pub stationary: Vec<StationaryState>,
    /// Bistable: a stable inverted state exists besides the natural one.
    pub bistable: bool,
    /// How the search for the inverted state ended (`failed`: the
    /// classification is undetermined, `bistable` is then false).
    pub inverted_search: InvertedSearch,
    /// Stable states' pole displacements (m).
    pub stable_states_m: Vec<f64>,
    /// Energy barrier `U_b` (J): lowest saddle found between the states
    /// minus the natural state's energy; `None` if monostable or no saddle.
    pub energy_barrier_j: Option<f64>,
    /// Energy release `U_r = U(inverted) - U(natural)` (J).
    pub energy_release_j: Option<f64>,
    /// Inflation limit pressure `p_i,max` (Pa): maximum along the inflated
    /// inverted branch before it snaps back (natural branch if monostable).
    pub p_max_pa: Option<f64>,
    /// Deflation limit pressure `p_d,min` (Pa): minimum along the deflated
    /// natural branch before it snaps.
    pub p_min_pa: Option<f64>,
    /// `U_b / (mu R H T)`.
    pub barrier_normalised: Option<f64>,
    /// `U_r / (mu R H T)`.
    pub release_normalised: Option<f64>,
    /// The landscape from the natural to the inverted state (module doc).
    pub landscape: Vec<LandscapePoint>,
    /// The minimum energy path through the lowest saddle, if computed.
    pub mep: Vec<LandscapePoint>,
    /// Converged continuation steps.
    pub steps: usize,
    /// Newton iterations (relaxation steps included).
    pub newton_iterations: usize,
    /// Observations (a branch that ended early, a fallback used, ...).
    pub notes: Vec<String>,
    /// Wall time of each phase (label, s).
    pub timings: Vec<(String, f64)>,
    /// The harmonics checked at every path point and stationary state
    /// (empty: none; [`AnalysisParams::harmonics`]).
    #[serde(default)]
    pub harmonics_checked: Vec<usize>,
    /// The first point of the experiment's (volume-controlled) path where a
    /// global mode of some `n >= 1` is unstable ([`harmonic`]), if any.
    #[serde(default)]
    pub first_nonaxisymmetric_instability: Option<NonAxisymmetricOnset>,
    /// Every onset found: the first global one under volume and under
    /// pressure control, the first point unstable to mesh-scale modes only.
    #[serde(default)]
    pub harmonic_onsets: Vec<NonAxisymmetricOnset>,
    /// The barrier's saddle is a saddle of the 3D problem (stable to every
    /// harmonic checked), when checked; `false`: the 3D barrier is lower
    /// than `energy_barrier_j`.
    #[serde(default)]
    pub barrier_saddle_3d: Option<bool>,
    /// The mode of [`Self::first_nonaxisymmetric_instability`] and the state
    /// it is a mode of (for drawing); not serialised.
    #[serde(skip)]
    pub first_instability_mode: Option<(State, crate::harmonics::HarmonicMode)>,
    /// The lowest saddle's state (the barrier's), for restarts on other
    /// meshes ([`crate::shells::DoubleShell::transfer`]); not serialised.
    #[serde(skip)]
    pub saddle_state: Option<State>,
}

impl ShellAnalysis {
    /// The landscape as CSV in the schema the array model reads
    /// (`u_pole_m, U_J, dV_m3, p_Pa`; [`landscape`'s table format]), in the
    /// array convention: `u_pole_m` = downward pole travel from the
    /// natural state, `dV_m3` = volume expelled from the cavity, `p_Pa` =
    /// cavity pressure. `meta` lines are written as `# key: value`.
    ///
    /// [`landscape`'s table format]: https://docs.rs/landscape
    pub fn landscape_csv(&self, meta: &[(String, String)]) -> String {
        let mut s = String::new();
        for (k, v) in meta {
            s.push_str(&format!("# {k}: {v}\n"));
        }
        // the path mass only where every point has one
        let with_mass =
            !self.landscape.is_empty() && self.landscape.iter().all(|p| p.mass_kg.is_some());
        s.push_str(if with_mass {
            "u_pole_m,U_J,dV_m3,p_Pa,M_kg\n"
        } else {
            "u_pole_m,U_J,dV_m3,p_Pa\n"
        });
        for p in &self.landscape {
            s.push_str(&format!(
                "{:.12e},{:.12e},{:.12e},{:.6e}",
                -p.u_pole_m, p.energy_j, -p.dv_m3, p.p_pa
            ));
            if let (true, Some(m)) = (with_mass, p.mass_kg) {
                s.push_str(&format!(",{m:.6e}"));
            }
            s.push('\n');
        }
        s
    }
}

fn kind_of(index: usize) -> StationaryKind {
    match index {
        0 => StationaryKind::Minimum,
        1 => StationaryKind::Saddle,
        _ => StationaryKind::HigherSaddle,
    }
}

/// Linear interpolation of two states.
fn lerp(a: &State, b: &State, t: f64) -> State {
    extrapolate(b, a, -t)
}

/// The unstable mode of a saddle `state` of `problem` (pressure control),
/// by inverse iteration `K y = M x` on the constraint null space (KKT
/// solves; `M` the lumped volume metric) from the displacement difference
/// `b - a`, as a nodal displacement field with unit largest pole-cap
/// component change measured by `pole`; `None` unless the Rayleigh
/// quotient comes out negative.
fn unstable_mode<M: crate::material::Material>(
    problem: &crate::assembly::Problem<M>,
    state: &State,
    a: &State,
    b: &State,
    pole: impl Fn(&State) -> f64,
) -> Option<Vec<[f64; 2]>> {
    let n = problem.unknowns();
    let n_free = problem.free_displacements();
    let nodes = problem.mesh.nodes.len();
    let metric = problem.lumped_metric();
    let (xa, xb) = (
        problem.free_displacement_vector(a),
        problem.free_displacement_vector(b),
    );
    let mut x: Vec<f64> = xb.iter().zip(&xa).map(|(p, q)| p - q).collect();
    let ev = problem.evaluate(state, 0.0, true).ok()?;
    let k = ev.tangent?;
    let mut solver = crate::solver::LinearSystemSolver::new(Default::default());
    let mut rayleigh = 0.0;
    for _ in 0..8 {
        let mut rhs = vec![0.0; n];
        for i in 0..n_free {
            rhs[i] = metric[i] * x[i];
        }
        let y = solver.solve(&k, &rhs).ok()?;
        let ymy: f64 = (0..n_free).map(|i| metric[i] * y[i] * y[i]).sum();
        let ymx: f64 = (0..n_free).map(|i| metric[i] * y[i] * x[i]).sum();
        if ymy.is_nan() || ymy <= 0.0 {
            return None;
        }
        rayleigh = ymx / ymy;
        let norm = ymy.sqrt();
        x = y[..n_free].iter().map(|v| v / norm).collect();
    }
    if rayleigh.is_nan() || rayleigh >= 0.0 {
        return None;
    }
    let mut mode = vec![[0.0; 2]; nodes];
    for (node, m) in mode.iter_mut().enumerate() {
        for c in 0..2 {
            if let Some(eq) = problem.equation(node, c) {
                m[c] = x[eq];
            }
        }
    }
    // pole change per unit of the mode (the monitor may carry an offset)
    let mut probe = state.clone();
    for (p, m) in probe.displacement.iter_mut().zip(&mode) {
        p[0] += m[0];
        p[1] += m[1];
    }
    let dw = pole(&probe) - pole(state);
    if dw.abs() < f64::MIN_POSITIVE {
        return None;
    }
    mode.iter_mut().for_each(|m| {
        m[0] /= dw;
        m[1] /= dw;
    });
    Some(mode)
}

/// Outcome of the search for the inverted state.
enum BranchSearch {
    /// An equilibrium at `p = 0` on the inverted branch.
    Found(State),
    /// The branch reaches a volume limit point before `p = 0`.
    Folds { dv: f64, p: f64 },
    /// The branch ends at the natural state.
    BackToNatural,
    /// The inverted state, continued in the thickness from a thinner
    /// shell, ends below the shell's thickness (a fold, or an element
    /// collapsing).
    FoldsInThickness {
        /// Thickness of the last equilibrium found (m).
        thickness: f64,
        /// Its pole displacement (m).
        pole: f64,
        /// Its smallest Gauss-point `J = det F` of the displacement
        /// field, the element, and the element's reference centroid (m).
        min_jacobian: (f64, usize, [f64; 2]),
    },
}

/// What [`find_inverted_state`] found.
#[derive(Debug, Clone)]
pub struct InvertedStateSearch {
    /// How the search ended.
    pub verdict: InvertedSearch,
    /// The inverted equilibrium at `p = 0` (verdict [`InvertedSearch::Found`]).
    pub state: Option<State>,
    /// What was tried and how it ended.
    pub notes: Vec<String>,
    /// Linear solves (relaxation steps and Newton iterations).
    pub solves: usize,
    /// Where the thickness continuation ran: `(T_0, T_end)`, the thin
    /// shell it started from and the last thickness with an inverted
    /// equilibrium (`T_end < T`: a fold in the thickness), if it ran.
    pub thickness_continuation: Option<(f64, f64)>,
}

/// Thin start of the thickness continuation, as a fraction of the foot's
/// radius of curvature `R^2/(6H)` (at most [`THIN_START_MAX`] of `T`).
const THIN_START: f64 = 0.25;
/// Largest thin start as a fraction of `T`.
const THIN_START_MAX: f64 = 0.6;
/// Largest thickness step, as a fraction of `R^2/(6H)`.
const THICKNESS_STEP: f64 = 0.05;
/// Smallest thickness step (fold detection), as a fraction of `T`.
const THICKNESS_MIN_STEP: f64 = 2e-3;

/// Step 1 of [`analyse_single`] (module doc): the inverted state of `shell`
/// at zero cavity pressure, or why there is none.
///
/// 1. Relaxation at `p = 0` from the mirrored shape
///    ([`SingleShell::inverted_guess`]); if it returns to the natural
///    state (pole within `H/10` of 0) there is no inverted state.
/// 2. If that relaxation fails, the inverted state is continued in the
///    thickness from a thinner shell ([`inverted_by_thickness`]). This is
///    the thick-shell case (`T` above about half the foot's radius of
///    curvature `R^2/(6H)`): mirroring the mid-surface compresses the inner
///    surface at the clamp corner (meridional stretch about
///    `1 - T / (R^2/(6H))`, 0.41 for H = 15, T = 4.2 mm) and the pole's
///    outer surface past the surface (crease) instability of the
///    neo-Hookean solid; the gradient flow then descends along those
///    mesh-scale modes until an element at the corner inverts, at any time
///    step. Newton, which needs no descent path, follows the equilibrium
///    from a thin shell instead; where it ends below the shell's
///    thickness (at a fold in `T`, where a global mode of the tangent
///    goes to zero, or where the element at the clamp corner collapses,
///    `J -> 0` at a Gauss point, which comes earlier on finer meshes),
///    there is no inverted state on this mesh.
/// 3. Last resort: the inverted branch from the mirrored shape at fixed
///    volume ([`inverted_by_branch`]); if that fails too the verdict is
///    [`InvertedSearch::Failed`].
///
/// The state found is an equilibrium, not necessarily a minimum:
/// [`analyse_single`] classifies it. Continued states of thick shells
/// typically carry a few negative mesh-scale modes at the clamp corner
/// (the crease modes above), which that classification sets apart.
pub fn find_inverted_state(shell: &SingleShell, params: &AnalysisParams) -> InvertedStateSearch {
    let monitor = |s: &State| shell.pole_displacement(s);
    let h = shell.params.profile.height;
    let relax_params = RelaxParams {
        newton: params.newton,
        ..RelaxParams::default()
    };
    let pressure_problem = shell.problem.clone().with_pressure_control();
    let guess = shell.inverted_guess();
    let mut out = InvertedStateSearch::new();
    let first = match relax(
        &pressure_problem,
        &guess,
        0.0,
        &relax_params,
        monitor,
        false,
    ) {
        Ok(r) => {
            out.solves += r.solves;
            let w = monitor(&r.state);
            if w.abs() < 0.1 * h {
                out.notes.push(format!(
                    "relaxing the mirrored shape at p = 0 returned to the natural state (pole \
                     {:.3} mm): no inverted state at p = 0",
                    w * 1e3
                ));
                out.verdict = InvertedSearch::ReturnedToNatural;
            } else {
                out.verdict = InvertedSearch::Found;
                out.state = Some(r.state);
            }
            return out;
        }
        Err(e) => e,
    };
    out.notes.push(format!(
        "relaxing the mirrored shape at p = 0 failed ({first}); continuing the inverted state \
         in the thickness from a thinner shell instead"
    ));
    match thickness_verdict(shell, &relax_params, params, &mut out) {
        Ok(()) => return out,
        Err(e) => out.notes.push(format!(
            "the thickness continuation failed ({e}); following the inverted branch from the \
             mirrored shape at fixed volume instead"
        )),
    }
    let mut solves = 0;
    let last = inverted_by_branch(shell, &guess, &relax_params, params, &mut solves);
    out.solves += solves;
    match last {
        Ok(BranchSearch::Found(s)) => {
            out.verdict = InvertedSearch::Found;
            out.state = Some(s);
        }
        Ok(BranchSearch::Folds { dv, p }) => {
            out.notes.push(format!(
                "the inverted branch folds at dV = {:.4} ml (p = {:.1} Pa) before it reaches \
                 p = 0: no inverted state at p = 0",
                dv * 1e6,
                p
            ));
            out.verdict = InvertedSearch::BranchFolds;
        }
        Ok(BranchSearch::BackToNatural) => {
            out.notes.push(
                "the inverted branch leads back to the natural state: no inverted state at p = 0"
                    .into(),
            );
            out.verdict = InvertedSearch::ReturnedToNatural;
        }
        Ok(BranchSearch::FoldsInThickness { .. }) => {
            out.notes
                .push("no inverted state found: the branch search gave no verdict".into());
        }
        Err(e) => out.notes.push(format!("no inverted state found: {e}")),
    }
    out
}

/// Step 2 of [`find_inverted_state`] on its own: the inverted state of
/// `shell` continued in the thickness from a thinner shell
/// ([`inverted_by_thickness`]), whether or not the mirrored shape of
/// `shell` relaxes directly (where it does, both give the same state).
/// Verdict [`InvertedSearch::Failed`] if the continuation cannot start.
pub fn inverted_state_by_thickness(
    shell: &SingleShell,
    params: &AnalysisParams,
) -> InvertedStateSearch {
    let relax_params = RelaxParams {
        newton: params.newton,
        ..RelaxParams::default()
    };
    let mut out = InvertedStateSearch::new();
    if let Err(e) = thickness_verdict(shell, &relax_params, params, &mut out) {
        out.notes
            .push(format!("the thickness continuation failed: {e}"));
    }
    out
}

impl InvertedStateSearch {
    fn new() -> Self {
        Self {
            verdict: InvertedSearch::Failed,
            state: None,
            notes: Vec::new(),
            solves: 0,
            thickness_continuation: None,
        }
    }
}

/// Runs [`inverted_by_thickness`] and records its verdict in `out`.
fn thickness_verdict(
    shell: &SingleShell,
    relax_params: &RelaxParams,
    params: &AnalysisParams,
    out: &mut InvertedStateSearch,
) -> Result<(), ShellError> {
    match inverted_by_thickness(shell, relax_params, params, out)? {
        BranchSearch::Found(s) => {
            out.verdict = InvertedSearch::Found;
            out.state = Some(s);
        }
        BranchSearch::FoldsInThickness {
            thickness,
            pole,
            min_jacobian: (j, element, [r, z]),
        } => {
            // the displacement J of the incompressible element is 1 only
            // in the mean: J -> 0 at a Gauss point is an element (at the
            // clamp corner: the corner singularity of spec 3) collapsing,
            // not the shell snapping back
            let cause = if j < COLLAPSED_JACOBIAN {
                format!(
                    "where element {element} (centroid r = {:.2} mm, z = {:.2} mm) collapses \
                     (J = {j:.3} at a Gauss point): the mesh cannot carry the inverted state \
                     further",
                    r * 1e3,
                    z * 1e3
                )
            } else {
                format!("at a fold (smallest Gauss-point J {j:.3}, element {element})")
            };
            out.notes.push(format!(
                "the inverted state, continued in the thickness, ends at T = {:.3} mm (pole \
                 {:.3} mm) {cause}, below T = {:.3} mm: no inverted state at p = 0",
                thickness * 1e3,
                pole * 1e3,
                shell.params.profile.thickness * 1e3
            ));
            let big_r = shell.params.profile.radius;
            let bonded = matches!(
                shell.params.support,
                RimSupport::ClampedRim | RimSupport::ClampedRimPlates
            );
            if bonded
                && j < CORNER_WARNING_JACOBIAN
                && (r - big_r).abs() < 0.05 * big_r
                && z < thickness
            {
                out.notes.push(format!(
                    "element {element}, where the continuation ended, lies at the clamp corner: \
                     with the bonded clamp that corner collapses at thinner shells the finer the \
                     mesh (docs/fe.md, \"The clamp corner\"), so this end may be the mesh's, \
                     not the shell's; --support rounded-plates has no corner singularity"
                ));
            }
            out.verdict = InvertedSearch::BranchFolds;
        }
        BranchSearch::BackToNatural => out.verdict = InvertedSearch::ReturnedToNatural,
        BranchSearch::Folds { .. } => {
            return Err(ShellError::InvalidInput(
                "thickness continuation: unexpected volume fold".into(),
            ))
        }
    }
    Ok(())
}

/// Smallest Gauss-point `J` below which [`find_inverted_state`] calls the
/// end of the thickness continuation an element collapse, not a fold.
const COLLAPSED_JACOBIAN: f64 = 0.05;

/// Smallest Gauss-point `J` at the clamp corner below which the end of the
/// thickness continuation is flagged as possibly set by the corner
/// singularity of the bonded clamp (the fine meshes of docs/fe.md, "The
/// clamp corner", end with J 0.000 to 0.17 there).
const CORNER_WARNING_JACOBIAN: f64 = 0.25;

/// Smallest `J = det F` of the displacement field of `state` over the 3x3
/// Gauss points of every element, its element, and that element's
/// reference centroid.
fn min_gauss_jacobian(shell: &SingleShell, state: &State) -> (f64, usize, [f64; 2]) {
    let mesh = &shell.problem.mesh;
    let rule = crate::element::quadrature::gauss3();
    let mut worst = (f64::INFINITY, 0, [0.0; 2]);
    for (e, conn) in mesh.elements.iter().enumerate() {
        for &(eta, _) in &rule {
            for &(xi, _) in &rule {
                let (n, dn) = crate::element::shape::q9(xi, eta);
                let (mut jr, mut jc) = ([[0.0; 2]; 2], [[0.0; 2]; 2]);
                let (mut r_ref, mut r_cur) = (0.0, 0.0);
                for (a, &node) in conn.iter().enumerate() {
                    let x = mesh.nodes[node];
                    let u = state.displacement[node];
                    r_ref += n[a] * x[0];
                    r_cur += n[a] * (x[0] + u[0]);
                    for i in 0..2 {
                        for k in 0..2 {
                            jr[i][k] += x[i] * dn[a][k];
                            jc[i][k] += (x[i] + u[i]) * dn[a][k];
                        }
                    }
                }
                let det = |m: [[f64; 2]; 2]| m[0][0] * m[1][1] - m[0][1] * m[1][0];
                let j = det(jc) / det(jr) * r_cur / r_ref;
                if j < worst.0 {
                    let c = conn.iter().fold([0.0; 2], |c, &node| {
                        [
                            c[0] + mesh.nodes[node][0] / 9.0,
                            c[1] + mesh.nodes[node][1] / 9.0,
                        ]
                    });
                    worst = (j, e, c);
                }
            }
        }
    }
    worst
}

/// `shell` with the wall thickness `thickness` (same mesh layout).
fn with_thickness(shell: &SingleShell, thickness: f64) -> Result<SingleShell, ShellError> {
    let mut p = shell.params;
    p.profile.thickness = thickness;
    shell.rebuilt(p)
}

/// `state` of `from` carried over to `to`, the same shell with another
/// thickness (same node layout `(i, j)`, `j` through the thickness): in
/// every node column the mid node keeps its current position, raised by
/// half the thickness change (as the rim's mid-plane), and the other nodes
/// keep their offsets from it scaled by the thickness ratio, so a clamped
/// rim node stays where it is held. Element pressures are kept.
fn rescaled_state(from: &SingleShell, state: &State, to: &SingleShell) -> State {
    let (t0, t1) = (from.params.profile.thickness, to.params.profile.thickness);
    let k = t1 / t0;
    let nj = 2 * from.params.mesh.n_through + 1;
    let (x0, x1) = (&from.problem.mesh.nodes, &to.problem.mesh.nodes);
    let mut out = to.problem.reference_state();
    let current = |n: usize| {
        [
            x0[n][0] + state.displacement[n][0],
            x0[n][1] + state.displacement[n][1],
        ]
    };
    for n in 0..x1.len().min(x0.len()) {
        let mid = current(nj * (n / nj) + nj / 2);
        let x = current(n);
        let target = [
            mid[0] + k * (x[0] - mid[0]),
            mid[1] + 0.5 * (t1 - t0) + k * (x[1] - mid[1]),
        ];
        for c in 0..2 {
            if to.problem.equation(n, c).is_some() {
                out.displacement[n][c] = target[c] - x1[n][c];
            }
        }
    }
    if out.element_pressure.len() == state.element_pressure.len() {
        out.element_pressure.clone_from(&state.element_pressure);
    }
    out
}

/// The inverted state by continuation in the wall thickness: relax the
/// mirrored shape of a thinner shell (`T_0 = min(0.25 R^2/(6H), 0.6 T)`,
/// reduced by 0.6 up to three times while that relaxation fails), then
/// solve `p = 0` by Newton on shells of growing thickness up to `T`, each
/// from the last equilibrium carried over by [`rescaled_state`] (steps up to
/// `0.05 R^2/(6H)`, halved on failure, grown by 1.5 on success; a step is
/// also refused when the pole moves by more than `H/10` or comes within
/// `H/10` of the natural state). Steps below `0.002 T` end it: the
/// inverted state has no equilibrium beyond (a fold in `T`, or an element
/// collapsing), reported with the smallest Gauss-point `J` of the last one
/// ([`min_gauss_jacobian`]).
fn inverted_by_thickness(
    shell: &SingleShell,
    relax_params: &RelaxParams,
    params: &AnalysisParams,
    out: &mut InvertedStateSearch,
) -> Result<BranchSearch, ShellError> {
    let profile = shell.params.profile;
    let (h, t) = (profile.height, profile.thickness);
    let rho = shell.thickness_limit();
    let mut t0 = (THIN_START * rho).min(THIN_START_MAX * t);
    let mut start = None;
    let mut last_error = None;
    for _ in 0..4 {
        let thin = with_thickness(shell, t0)?;
        let pp = thin.problem.clone().with_pressure_control();
        let guess = thin.inverted_guess();
        match relax(
            &pp,
            &guess,
            0.0,
            relax_params,
            |s| thin.pole_displacement(s),
            false,
        ) {
            Ok(r) => {
                out.solves += r.solves;
                let w = thin.pole_displacement(&r.state);
                if w.abs() < 0.1 * h {
                    out.notes.push(format!(
                        "the mirrored shape of the thinner shell T = {:.3} mm relaxes back to \
                         the natural state (pole {:.3} mm): no inverted state at p = 0",
                        t0 * 1e3,
                        w * 1e3
                    ));
                    out.thickness_continuation = Some((t0, t0));
                    return Ok(BranchSearch::BackToNatural);
                }
                start = Some((thin, r.state));
                break;
            }
            Err(e) => {
                last_error = Some(e);
                t0 *= 0.6;
            }
        }
    }
    let Some((mut current, mut state)) = start else {
        return Err(last_error.unwrap_or_else(|| {
            ShellError::InvalidInput("no thin shell to start the thickness continuation".into())
        }));
    };
    let t_start = current.params.profile.thickness;
    let mut tau = t_start;
    let max_step = THICKNESS_STEP * rho;
    let min_step = THICKNESS_MIN_STEP * t;
    let mut step = max_step.min(0.5 * (t - tau));
    let mut np = params.newton;
    np.max_iterations = np.max_iterations.min(20);
    let mut steps = 0;
    while tau < t {
        let next = if t - tau <= 1.01 * step {
            t
        } else {
            tau + step
        };
        let shell_next = with_thickness(shell, next)?;
        let guess = rescaled_state(&current, &state, &shell_next);
        let pp = shell_next.problem.clone().with_pressure_control();
        let w0 = current.pole_displacement(&state);
        let outcome = match newton(&pp, &guess, 0.0, &np) {
            Ok((s, _, info)) => {
                out.solves += info.iterations;
                let w = shell_next.pole_displacement(&s);
                if (w - w0).abs() <= 0.1 * h && w.abs() >= 0.1 * h {
                    Ok(s)
                } else {
                    Err(format!(
                        "Newton jumped to pole {:.3} mm from {:.3} mm",
                        w * 1e3,
                        w0 * 1e3
                    ))
                }
            }
            Err(e) => Err(e.to_string()),
        };
        match outcome {
            Ok(s) => {
                current = shell_next;
                state = s;
                tau = next;
                steps += 1;
                step = (1.5 * step).min(max_step);
            }
            Err(e) => {
                step *= 0.5;
                if step < min_step {
                    out.thickness_continuation = Some((t_start, tau));
                    out.notes.push(format!(
                        "thickness continuation from T = {:.3} mm: {steps} steps up to T = \
                         {:.3} mm, none beyond ({e})",
                        t_start * 1e3,
                        tau * 1e3
                    ));
                    return Ok(BranchSearch::FoldsInThickness {
                        thickness: tau,
                        pole: current.pole_displacement(&state),
                        min_jacobian: min_gauss_jacobian(&current, &state),
                    });
                }
            }
        }
    }
    out.thickness_continuation = Some((t_start, t));
    out.notes.push(format!(
        "inverted state continued in the thickness from T = {:.3} mm in {steps} steps",
        t_start * 1e3
    ));
    Ok(BranchSearch::Found(state))
}

/// The inverted state from the mirrored shape by way of its branch: relax
/// at the mirrored shape's volume (volume control), then follow the branch
/// by volume control toward `p = 0` (inflate under suction, deflate under
/// overpressure) and refine the sign change of `p` by Newton at zero
/// pressure.
fn inverted_by_branch(
    shell: &SingleShell,
    guess: &State,
    relax_params: &RelaxParams,
    params: &AnalysisParams,
    newton_iterations: &mut usize,
) -> Result<BranchSearch, ShellError> {
    let problem = &shell.problem;
    let monitor = |s: &State| shell.pole_displacement(s);
    let h = shell.params.profile.height;
    let v_ref = problem.cavity_volume(&problem.reference_state());
    let v_guess = problem.cavity_volume(guess);
    // Newton at zero pressure straight from the mirrored shape (it does not
    // need a descent path), then relaxation at the mirrored volume
    let pp = problem.clone().with_pressure_control();
    let mut np = params.newton;
    np.max_iterations = 40;
    np.stagnation_check = false;
    if let Ok((s, _, info)) = newton(&pp, guess, 0.0, &np) {
        *newton_iterations += info.iterations;
        if monitor(&s).abs() >= 0.1 * h {
            return Ok(BranchSearch::Found(s));
        }
    }
    let start = relax(problem, guess, v_guess, relax_params, monitor, false)?;
    *newton_iterations += start.solves;
    if monitor(&start.state).abs() < 0.1 * h {
        return Ok(BranchSearch::BackToNatural);
    }
    let p0 = start.state.cavity_pressure;
    // p rises with the volume on a branch stable under pressure control
    let toward = if p0 < 0.0 {
        v_ref - v_guess
    } else {
        -2.0 * v_ref
    };
    let mut sp = SnapPathParams::for_scales(v_ref, h);
    sp.newton = params.newton;
    sp.newton.max_iterations = sp.newton.max_iterations.min(12);
    sp.land_snaps = false;
    let path = trace_volume_legs(problem, &start.state, &[toward], &sp, monitor)?;
    *newton_iterations += path.points.iter().map(|p| p.iterations).sum::<usize>();
    for i in 1..path.points.len() {
        let (a, b) = (path.points[i - 1].pressure, path.points[i].pressure);
        if a * b <= 0.0 && a != b {
            let t = a / (a - b);
            let g = lerp(&path.states[i - 1], &path.states[i], t);
            let pp = problem.clone().with_pressure_control();
            let (s, _, info) = newton(&pp, &g, 0.0, &params.newton)?;
            *newton_iterations += info.iterations;
            if monitor(&s).abs() < 0.1 * h {
                return Ok(BranchSearch::BackToNatural);
            }
            return Ok(BranchSearch::Found(s));
        }
        if monitor(&path.states[i]).abs() < 0.1 * h {
            return Ok(BranchSearch::BackToNatural);
        }
    }
    let last = path.points.len() - 1;
    Ok(BranchSearch::Folds {
        dv: problem.cavity_volume(&path.states[last]) - v_ref,
        p: path.points[last].pressure,
    })
}

/// How the inverted state was looked for, and what came of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InvertedSearch {
    /// Not attempted.
    NotTried,
    /// Found (relaxation at p = 0, continuation in the thickness, or along
    /// the inverted branch).
    Found,
    /// The mirrored shape relaxed back to the natural state.
    ReturnedToNatural,
    /// The inverted branch folds before reaching p = 0, or the inverted
    /// state disappears (a fold in the thickness) below the target `T`.
    BranchFolds,
    /// The search failed: bistability undetermined.
    Failed,
}

/// A traced branch in absolute volume changes.
struct TracedBranch {
    branch: Branch,
    path: VolumePath,
    /// Volume change of the branch's start from the as-fabricated cavity.
    offset: f64,
}

impl TracedBranch {
    fn dv(&self, i: usize) -> f64 {
        self.offset + self.path.points[i].volume_change
    }
    /// Index range up to (and including) the limit point or the end.
    fn len(&self) -> usize {
        self.path
            .limit_point
            .map_or(self.path.points.len(), |i| i + 1)
    }
}

/// Receives results while an analysis runs, so that a caller can show
/// progress and write each result at once: what was found survives a
/// later failure or a stopped run. Every method has an empty default.
pub trait AnalysisObserver: Sync {
    /// A phase ended (labels as in [`ShellAnalysis::timings`]), after
    /// `seconds`.
    fn phase(&self, _label: &str, _seconds: f64) {}
    /// A branch was traced from its start state: its points as path
    /// records (`leg` 0, `snap` false, `stable` unknown).
    fn branch(&self, _branch: Branch, _points: &[PathRecord]) {}
    /// The experiment's path is assembled (its stability not yet
    /// classified).
    fn path(&self, _path: &[PathRecord]) {}
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl AnalysisObserver for NoObserver {}

/// Analyses a single shell (module doc). Fails on an invalid set-up or
/// when the natural branch cannot be started; later failures are noted
/// and the analysis keeps what it has.
pub fn analyse_single(
    shell: &SingleShell,
    params: &AnalysisParams,
) -> Result<ShellAnalysis, ShellError> {
    analyse_single_observed(shell, params, &NoObserver)
}

/// [`analyse_single`], reporting to `observer` as it goes.
pub fn analyse_single_observed(
    shell: &SingleShell,
    params: &AnalysisParams,
    observer: &dyn AnalysisObserver,
) -> Result<ShellAnalysis, ShellError> {
    let profile = shell.params.profile;
    let clock = std::time::Instant::now();
    let mut search = find_inverted_state(shell, params);
    if let Some(st) = &search.state {
        let overlap = shell.plate_overlap(st);
        if overlap > 0.0 {
            search.notes.push(format!(
                "the inverted state lies {:.4} mm inside a clamping plate at the clamp corner \
                 (nothing keeps the dome out of the plates with this support; \
                 --support clamped-plates does)",
                overlap * 1e3
            ));
        }
    }
    let w_inverted = search.state.as_ref().map(|s| shell.pole_displacement(s));
    let saddle_fallback = || saddle_by_pole_control(shell, w_inverted, &params.newton);
    let case = Case {
        problem: &shell.problem,
        natural: shell.problem.reference_state(),
        monitor: &|s: &State| shell.pole_displacement(s),
        height: profile.height,
        volume_scale: None,
        mu_rht: shell.params.shear_modulus * profile.radius * profile.height * profile.thickness,
        support: shell.params.support,
        wide_jumps: false,
        natural_source: "as fabricated",
        inverted_source: "inverted state (from the mirrored shape)",
        saddle_fallback: Some(&saddle_fallback),
        observer,
    };
    let timings = vec![("inverted state".to_string(), clock.elapsed().as_secs_f64())];
    observer.phase("inverted state", clock.elapsed().as_secs_f64());
    analyse_case(&case, search, params, timings)
}

/// The saddle of a single shell whose branches give none (for example
/// with the rim free to move, where the saddles lie off the
/// volume-controlled branches): the pole-controlled path at zero cavity
/// pressure ([`SingleShell::pole_problem`]) from the natural state toward
/// the inverted one (`w_inverted`, stopped 2 % short of it) follows the
/// constrained minima `E(w) = min { U : u_pole = w }`, whose slope is the
/// pole force; where the force changes sign at the highest `E`, the
/// constrained minimum is a stationary point of `U` (the path's mountain
/// pass). That state is the guess, polished by Newton at `p = 0`.
fn saddle_by_pole_control(
    shell: &SingleShell,
    w_inverted: Option<f64>,
    newton_params: &NewtonParams,
) -> Result<(State, String), ShellError> {
    let Some(w_inv) = w_inverted else {
        return Err(ShellError::InvalidInput(
            "no inverted state to trace the pole toward".into(),
        ));
    };
    let pp = shell.pole_problem()?;
    let mut dp = crate::continuation::pole::DisplacementControlParams::for_span(w_inv);
    dp.newton = *newton_params;
    let path = crate::continuation::pole::trace_displacement_controlled(
        &pp,
        &pp.reference_state(),
        0.0,
        0.98 * w_inv,
        &dp,
    )?;
    let pts = &path.points;
    let mut best: Option<(usize, f64)> = None;
    for i in 2..pts.len() {
        let (a, b) = (pts[i - 1].force, pts[i].force);
        if a != 0.0 && b != 0.0 && a.signum() != b.signum() {
            // the state of the pair nearer to the zero of the force
            let k = if a.abs() < b.abs() { i - 1 } else { i };
            let e = pts[k].energy;
            if best.is_none_or(|(_, be)| e > be) {
                best = Some((k, e));
            }
        }
    }
    let Some((k, _)) = best else {
        return Err(ShellError::NoConvergence {
            step: pts.len(),
            target: w_inv,
            reason: format!(
                "the pole force does not change sign on the pole-controlled path to {:.3} mm{}",
                pts.last().map_or(0.0, |p| p.displacement) * 1e3,
                path.stopped
                    .as_ref()
                    .map_or(String::new(), |e| format!(" (it stopped: {e})"))
            ),
        });
    };
    let mut guess = path.states[k].clone();
    guess.cavity_pressure = 0.0;
    Ok((
        guess,
        format!(
            "the zero of the pole force on the pole-controlled path (u_pole = {:.3} mm)",
            pts[k].displacement * 1e3
        ),
    ))
}

/// What [`analyse_case`] needs to know about a shell.
pub(crate) struct Case<'a> {
    /// The volume-controlled problem.
    pub problem: &'a Problem<NeoHookean>,
    /// The natural stable state at `p = 0` (the path starts there; `dV`
    /// and, through `monitor`, `u_pole` are measured from it).
    pub natural: State,
    /// Pole displacement (zero at `natural`).
    pub monitor: &'a dyn Fn(&State) -> f64,
    /// Height scale `H` (tolerances, steps).
    pub height: f64,
    /// Volume scale of the steps and extents of the branches (`None`: the
    /// natural state's cavity volume; a tunable shell's outer cavity is
    /// nearly empty there).
    pub volume_scale: Option<f64>,
    /// `mu R H T` (normalisation).
    pub mu_rht: f64,
    /// Support (reported).
    pub support: RimSupport,
    /// [`SnapPathParams::wide_jumps`] for the branches and the path:
    /// `true` for double and tunable shells, whose branches cross wide
    /// stretches of crease modes.
    pub wide_jumps: bool,
    /// Labels of the two states in [`StationaryState::source`].
    pub natural_source: &'static str,
    pub inverted_source: &'static str,
    /// Called when the branches give no saddle between the two stable
    /// states: a guess of the saddle (Newton at `p = 0` polishes it), and
    /// how it was found.
    pub saddle_fallback: Option<SaddleFallback<'a>>,
    /// Told of each result as it is found.
    pub observer: &'a dyn AnalysisObserver,
}

/// See [`Case::saddle_fallback`].
pub(crate) type SaddleFallback<'a> = &'a dyn Fn() -> Result<(State, String), ShellError>;

/// Steps 2 to 7 of the module doc from the natural state and the outcome
/// of the search for the inverted one.
pub(crate) fn analyse_case(
    case: &Case<'_>,
    search: InvertedStateSearch,
    params: &AnalysisParams,
    mut timings: Vec<(String, f64)>,
) -> Result<ShellAnalysis, ShellError> {
    let problem = case.problem;
    let monitor = case.monitor;
    let reference = case.natural.clone();
    let v_ref = problem.cavity_volume(&reference);
    // steps and extents: the case's own scale, else the natural cavity's
    let v_scale = case.volume_scale.unwrap_or(v_ref);
    let h = case.height;
    let mut notes = Vec::new();
    let mut newton_iterations = 0;
    let pressure_problem = problem.clone().with_pressure_control();
    let relax_params = RelaxParams {
        newton: params.newton,
        ..RelaxParams::default()
    };

    let observer = case.observer;
    let mut clock = std::time::Instant::now();
    let mut lap = |label: &str, timings: &mut Vec<(String, f64)>| {
        let dt = clock.elapsed().as_secs_f64();
        timings.push((label.to_string(), dt));
        observer.phase(label, dt);
        clock = std::time::Instant::now();
    };
    newton_iterations += search.solves;
    notes.extend(search.notes);
    let inverted_verdict = search.verdict;
    let inverted = search.state;
    let dv_inverted = inverted.as_ref().map(|s| problem.cavity_volume(s) - v_ref);

    // 2. branches
    let mut snap = SnapPathParams::for_scales(v_scale, h);
    snap.newton = params.newton;
    snap.wide_jumps = case.wide_jumps;
    // a step that needs more is better halved
    snap.newton.max_iterations = snap.newton.max_iterations.min(12);
    snap.land_snaps = false;
    let dv_min = match dv_inverted {
        Some(dv) => params.deflation_factor * dv,
        None => -2.0 * params.deflation_factor * v_scale,
    };
    let dv_max = params.inflation_factor * v_scale;
    let trace = |start: &State, offset: f64, end: f64, branch: Branch, land: bool| {
        let mut sp = snap;
        sp.land_snaps = land;
        trace_volume_legs(problem, start, &[end - offset], &sp, monitor).map(|path| {
            let b = TracedBranch {
                branch,
                path,
                offset,
            };
            let records: Vec<PathRecord> = (0..b.path.points.len())
                .map(|i| {
                    let p = b.path.points[i];
                    PathRecord {
                        leg: 0,
                        branch,
                        dv_m3: b.dv(i),
                        p_pa: p.pressure,
                        u_pole_m: p.monitor,
                        energy_j: p.energy,
                        stable: None,
                        snap: false,
                        unstable_harmonic: None,
                    }
                })
                .collect();
            observer.branch(branch, &records);
            b
        })
    };
    let n_minus = trace(&reference, 0.0, dv_min, Branch::Natural, inverted.is_none())?;
    let n_plus = trace(&reference, 0.0, dv_max, Branch::Natural, false)?;
    let (i_plus, i_minus) = match (&inverted, dv_inverted) {
        (Some(s), Some(dv)) => (
            Some(trace(s, dv, dv_max, Branch::Inverted, false)?),
            Some(trace(s, dv, dv_min, Branch::Inverted, false)?),
        ),
        _ => (None, None),
    };
    for b in [
        Some(&n_minus),
        Some(&n_plus),
        i_plus.as_ref(),
        i_minus.as_ref(),
    ]
    .into_iter()
    .flatten()
    {
        newton_iterations += b.path.points.iter().map(|p| p.iterations).sum::<usize>();
        if let Some(e) = &b.path.stopped {
            notes.push(format!("{:?} branch ended early: {e}", b.branch));
        }
        if b.path.jumps > 0 {
            notes.push(format!(
                "{:?} branch: stepped over {} singular point(s) where p(dV) goes on smoothly \
                 (bifurcations, not volume limits)",
                b.branch, b.path.jumps
            ));
        }
    }

    lap("branches", &mut timings);
    // 3. the experiment's path with snaps landed
    let mut path = Vec::new();
    let mut path_states: Vec<State> = Vec::new();
    let push = |path: &mut Vec<PathRecord>,
                states: &mut Vec<State>,
                b: &TracedBranch,
                i: usize,
                leg: usize,
                snap: bool| {
        let p = b.path.points[i];
        path.push(PathRecord {
            leg,
            branch: b.branch,
            dv_m3: b.dv(i),
            p_pa: p.pressure,
            u_pole_m: p.monitor,
            energy_j: p.energy,
            stable: None,
            snap,
            unstable_harmonic: None,
        });
        states.push(b.path.states[i].clone());
    };
    // land at volume dv (absolute) on a branch (states of both of its
    // halves), Newton from the nearest state in volume: the snap's record
    let land = |candidates: &[&TracedBranch],
                dv: f64,
                leg: usize,
                branch: Branch|
     -> Option<(PathRecord, State)> {
        let mut best: Option<(&State, f64)> = None;
        for b in candidates {
            for i in 0..b.len() {
                let d = (b.dv(i) - dv).abs();
                if best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((&b.path.states[i], d));
                }
            }
        }
        let (start, dist) = best?;
        if dist > 0.05 * v_scale {
            return None;
        }
        let (s, ev, _) = newton(problem, start, v_ref + dv, &params.newton).ok()?;
        let record = PathRecord {
            leg,
            branch,
            dv_m3: ev.volume - v_ref,
            p_pa: s.cavity_pressure,
            u_pole_m: monitor(&s),
            energy_j: ev.energy,
            stable: None,
            snap: true,
            unstable_harmonic: None,
        };
        Some((record, s))
    };
    for i in 0..n_minus.len() {
        push(&mut path, &mut path_states, &n_minus, i, 0, false);
    }
    let inverted_halves: Vec<&TracedBranch> = [i_plus.as_ref(), i_minus.as_ref()]
        .into_iter()
        .flatten()
        .collect();
    let natural_halves = [&n_minus, &n_plus];
    if let (Some(lim), Some(ip), Some(im)) = (n_minus.path.limit_point, &i_plus, &i_minus) {
        let dv_land = n_minus.dv(lim) - snap.overshoot;
        match land(&inverted_halves, dv_land, 0, Branch::Inverted) {
            Some((r, s)) => {
                path.push(r);
                path_states.push(s);
            }
            None => notes.push(format!(
                "the inverted branch does not reach the snap volume {:.4} ml",
                dv_land * 1e6
            )),
        }
        // down the inverted branch: I+ points below the landing, then I-
        let mut down: Vec<usize> = (0..ip.len()).filter(|&i| ip.dv(i) < dv_land).collect();
        down.reverse();
        for i in down {
            push(&mut path, &mut path_states, ip, i, 0, false);
        }
        for i in 1..im.len() {
            push(&mut path, &mut path_states, im, i, 0, false);
        }
        // inflate back: I- reversed, I+ to its limit, snap to N
        for i in (1..im.len()).rev() {
            push(&mut path, &mut path_states, im, i, 1, false);
        }
        for i in 0..ip.len() {
            push(&mut path, &mut path_states, ip, i, 1, false);
        }
        if let Some(lim_i) = ip.path.limit_point {
            let dv_back = ip.dv(lim_i) + snap.overshoot;
            match land(&natural_halves, dv_back, 1, Branch::Natural) {
                Some((r, s)) => {
                    path.push(r);
                    path_states.push(s);
                    let mut up: Vec<usize> = (0..n_minus.len())
                        .filter(|&i| n_minus.dv(i) > dv_back)
                        .collect();
                    up.reverse();
                    for i in up {
                        push(&mut path, &mut path_states, &n_minus, i, 1, false);
                    }
                }
                None => notes.push(format!(
                    "the natural branch does not reach the snap-back volume {:.4} ml",
                    dv_back * 1e6
                )),
            }
        }
    } else if n_minus.path.limit_point.is_some() {
        notes.push("the natural branch has a volume limit point but no inverted branch".into());
    }
    if path.last().is_some_and(|r| r.leg >= 1) || inverted.is_none() {
        for i in 1..n_plus.len() {
            push(&mut path, &mut path_states, &n_plus, i, 1, false);
        }
        for i in (0..n_plus.len().saturating_sub(1)).rev() {
            push(&mut path, &mut path_states, &n_plus, i, 2, false);
        }
    }

    observer.path(&path);
    lap("snaps", &mut timings);
    // 4. stationary states
    let n_harmonics = match harmonic::supported(problem) {
        Ok(()) => params.harmonics,
        Err(why) => {
            if params.harmonics > 0 {
                notes.push(format!("harmonics not checked: {why}"));
            }
            0
        }
    };
    let mut stationary = Vec::new();
    let classify = |s: &State, source: String| -> Result<StationaryState, ShellError> {
        let v = problem.cavity_volume(s);
        let st = state_stability(problem, s, v)?;
        let ev = problem.evaluate(s, v, false)?;
        // modes only where something is negative (a second per state)
        let (modes, global_index) = if params.modes && st.free.negative + st.free.zero > 0 {
            let modes = free_modes(problem, s, v)?;
            let global = modes
                .iter()
                .filter(|m| !m.local && m.eigenvalue < 0.0)
                .count();
            (modes, Some(global))
        } else if params.modes {
            (Vec::new(), Some(0))
        } else {
            (Vec::new(), None)
        };
        let kind = kind_of(global_index.unwrap_or(st.free.negative));
        let unstable_harmonics = if n_harmonics > 0 {
            let mut scanner = crate::harmonics::HarmonicScanner::default();
            let (h, _) =
                harmonic::state_harmonics(problem, s, v, n_harmonics, params.modes, &mut scanner)?;
            Some(h)
        } else {
            None
        };
        let saddle_3d = match (&unstable_harmonics, kind) {
            (Some(h), StationaryKind::Saddle) if params.modes => {
                Some(h.iter().all(|x| x.global == Some(0)))
            }
            _ => None,
        };
        Ok(StationaryState {
            u_pole_m: monitor(s),
            dv_m3: v - v_ref,
            energy_j: ev.energy,
            index: st.free.negative,
            zero: st.free.zero,
            kind,
            global_index,
            modes,
            source,
            unstable_harmonics,
            saddle_3d,
        })
    };
    stationary.push(classify(&reference, case.natural_source.into())?);
    if let Some(s) = &inverted {
        stationary.push(classify(s, case.inverted_source.into())?);
    }
    // (refined state, its index in `stationary`, the bracketing states)
    let mut saddle_states: Vec<(State, usize, State, State)> = Vec::new();
    for b in [
        Some(&n_minus),
        i_plus.as_ref(),
        i_minus.as_ref(),
        Some(&n_plus),
    ]
    .into_iter()
    .flatten()
    {
        // sign changes of p, and a crossing just past the branch's end (a
        // trace that stalled a few steps before p = 0: the last two points
        // heading for zero within two of their steps)
        let mut crossings: Vec<(usize, usize, f64)> = Vec::new();
        let n_b = b.len();
        for i in 1..n_b {
            let (p0, p1) = (b.path.points[i - 1].pressure, b.path.points[i].pressure);
            if (p0 * p1).is_nan() || p0 * p1 >= 0.0 {
                continue;
            }
            crossings.push((i - 1, i, p0 / (p0 - p1)));
        }
        if n_b >= 5 && b.path.limit_point.is_some() {
            // the secant over the last regular steps (the stall's own
            // steps are tiny): from up to three points back
            let last = n_b - 1;
            let first = (last - 3..last)
                .max_by(|&x, &y| {
                    let d = |k: usize| (b.dv(k) - b.dv(last)).abs();
                    d(x).total_cmp(&d(y))
                })
                .unwrap_or(last - 1);
            let (p0, p1) = (b.path.points[first].pressure, b.path.points[last].pressure);
            let peak = b.path.points[..n_b]
                .iter()
                .map(|q| q.pressure.abs())
                .fold(0.0_f64, f64::max);
            if p0 * p1 > 0.0 && p1.abs() < p0.abs() && p1.abs() < 0.1 * peak {
                let t = p0 / (p0 - p1);
                if t <= 3.0 {
                    crossings.push((first, last, t));
                }
            }
        }
        for (i0, i, t) in crossings {
            let guess = lerp(&b.path.states[i0], &b.path.states[i], t);
            // from the interpolated state, else from the nearer end
            let near = if t < 0.5 { i0 } else { i };
            let mut lm = params.newton;
            lm.levenberg_marquardt = true;
            let refined = newton(&pressure_problem, &guess, 0.0, &params.newton)
                .or_else(|_| newton(&pressure_problem, &guess, 0.0, &lm))
                .or_else(|_| newton(&pressure_problem, &b.path.states[near], 0.0, &lm));
            match refined {
                Ok((s, _, info)) => {
                    newton_iterations += info.iterations;
                    let w = monitor(&s);
                    let dup = stationary
                        .iter()
                        .any(|q: &StationaryState| (q.u_pole_m - w).abs() < 1e-3 * h);
                    if !dup {
                        let st = classify(&s, format!("p = 0 on the {:?} branch", b.branch))?;
                        stationary.push(st);
                        saddle_states.push((
                            s,
                            stationary.len() - 1,
                            b.path.states[i0].clone(),
                            b.path.states[i].clone(),
                        ));
                    }
                }
                Err(e) => notes.push(format!(
                    "refining a p = 0 crossing on the {:?} branch failed: {e}",
                    b.branch
                )),
            }
        }
    }

    // 4b. no saddle between the stable states on any branch: the case's
    // fallback guess (double shells: continuation in the thickness)
    if let (Some(inv), Some(fallback)) = (&inverted, case.saddle_fallback) {
        let ui = monitor(inv);
        let found = stationary
            .iter()
            .skip(2)
            .any(|q| q.kind == StationaryKind::Saddle && q.u_pole_m < 0.0 && q.u_pole_m > ui);
        if !found {
            let mut lm = params.newton;
            lm.levenberg_marquardt = true;
            lm.stagnation_check = false;
            lm.max_iterations = lm.max_iterations.max(60);
            let mut plain = lm;
            plain.levenberg_marquardt = false;
            let polished = fallback().and_then(|(guess, how)| {
                newton(&pressure_problem, &guess, 0.0, &plain)
                    .or_else(|_| newton(&pressure_problem, &guess, 0.0, &lm))
                    .map(|(s, _, info)| (s, how, info))
            });
            match polished {
                Ok((sd, how, info)) => {
                    newton_iterations += info.iterations;
                    let w = monitor(&sd);
                    if w < 0.0
                        && w > ui
                        && !stationary.iter().any(|q| (q.u_pole_m - w).abs() < 1e-3 * h)
                    {
                        let st = classify(&sd, format!("p = 0, {how}"))?;
                        notes.push(format!(
                            "no saddle on the branches: {how} gives a stationary state at \
                             u_pole = {:.3} mm of index {} ({:?})",
                            w * 1e3,
                            st.index,
                            st.kind
                        ));
                        stationary.push(st);
                        saddle_states.push((
                            sd,
                            stationary.len() - 1,
                            reference.clone(),
                            inv.clone(),
                        ));
                    } else {
                        notes.push(format!(
                            "no saddle on the branches; {how} gives a state at u_pole = {:.3} mm, \
                             not between the stable states",
                            w * 1e3
                        ));
                    }
                }
                Err(e) => notes.push(format!(
                    "no saddle on the branches; the fallback failed: {e}"
                )),
            }
        }
    }

    lap("stationary states", &mut timings);
    // 5. bistability, barrier, release
    let natural = stationary[0].clone();
    let inverted_state = stationary
        .get(1)
        .filter(|s| inverted.is_some() && s.kind == StationaryKind::Minimum)
        .cloned();
    let bistable = natural.kind == StationaryKind::Minimum && inverted_state.is_some();
    if inverted.is_some() && inverted_state.is_none() {
        notes.push(format!(
            "the relaxed inverted state has index {} (not a minimum)",
            stationary.get(1).map_or(0, |s| s.index)
        ));
    }
    let saddle = inverted_state.as_ref().and_then(|inv| {
        let between: Vec<(usize, &StationaryState)> = stationary
            .iter()
            .enumerate()
            .filter(|(_, s)| {
                s.kind == StationaryKind::Saddle
                    && s.u_pole_m < natural.u_pole_m
                    && s.u_pole_m > inv.u_pole_m
            })
            .collect();
        let lowest = between
            .iter()
            .map(|(_, s)| s.energy_j)
            .fold(f64::INFINITY, f64::min);
        // saddles of equal energy (a double shell's mirror pair): the one
        // nearest the natural state, whatever the round-off
        let tie = SADDLE_TIE_TOLERANCE * (lowest - natural.energy_j).abs();
        between
            .into_iter()
            .filter(|(_, s)| s.energy_j <= lowest + tie)
            .max_by(|a, b| a.1.u_pole_m.total_cmp(&b.1.u_pole_m))
            .map(|(i, s)| (i, s.clone()))
    });
    let mu_rht = case.mu_rht;
    let energy_barrier_j = saddle.as_ref().map(|(_, s)| s.energy_j - natural.energy_j);
    let energy_release_j = inverted_state
        .as_ref()
        .map(|s| s.energy_j - natural.energy_j);

    // limit pressures
    let p_min_pa = n_minus.path.points[..n_minus.len()]
        .iter()
        .map(|p| p.pressure)
        .reduce(f64::min);
    let p_max_pa = match &i_plus {
        Some(ip) => ip.path.points[..ip.len()]
            .iter()
            .map(|p| p.pressure)
            .reduce(f64::max),
        None => n_plus.path.points[..n_plus.len()]
            .iter()
            .map(|p| p.pressure)
            .reduce(f64::max),
    };

    // 6. the study's landscape: the deflation leg (natural branch to its
    // volume limit, the snap bridged by a straight line in (u, U, dV), the
    // inverted branch down to the inverted state)
    let mut landscape = Vec::new();
    if let Some(inv) = &inverted_state {
        for r in path.iter().take_while(|r| r.leg == 0) {
            if r.u_pole_m < inv.u_pole_m {
                break;
            }
            if landscape
                .last()
                .is_some_and(|l: &LandscapePoint| r.u_pole_m >= l.u_pole_m)
            {
                continue;
            }
            landscape.push(LandscapePoint {
                u_pole_m: r.u_pole_m,
                energy_j: r.energy_j,
                dv_m3: r.dv_m3,
                p_pa: r.p_pa,
                mass_kg: None,
            });
        }
        if landscape
            .last()
            .is_some_and(|l| l.u_pole_m > inv.u_pole_m + 1e-9 * h)
        {
            landscape.push(LandscapePoint {
                u_pole_m: inv.u_pole_m,
                energy_j: inv.energy_j,
                dv_m3: inv.dv_m3,
                p_pa: 0.0,
                mass_kg: None,
            });
        }
    }

    lap("landscape", &mut timings);
    // 7. minimum energy path: relaxation at p = 0 from the lowest saddle
    // nudged both ways along the branch it was found on
    let mut mep = Vec::new();
    // the states the two halves of the minimum energy path end at
    // (natural side, inverted side)
    let mut mep_ends: (Option<State>, Option<State>) = (None, None);
    // the states of the minimum energy path's points, for its path mass
    let want_mass = params.mep && params.shell_mass_kg.is_some();
    let mut mep_pool: Vec<(f64, State)> = Vec::new();
    if params.mep {
        if let Some((si, _)) = &saddle {
            if let Some((ss, _, a, b)) = saddle_states.iter().find(|(_, k, _, _)| k == si) {
                let mode = unstable_mode(&pressure_problem, ss, a, b, monitor);
                if mode.is_none() {
                    notes.push(
                        "inverse iteration found no unstable mode at the saddle: nudged along \
                         the branch instead"
                            .into(),
                    );
                }
                let (wa, wb) = (monitor(a), monitor(b));
                let along: Vec<[f64; 2]> = a
                    .displacement
                    .iter()
                    .zip(&b.displacement)
                    .map(|(ya, yb)| {
                        let d = wb - wa;
                        if d.abs() > 0.0 {
                            [(yb[0] - ya[0]) / d, (yb[1] - ya[1]) / d]
                        } else {
                            [0.0; 2]
                        }
                    })
                    .collect();
                let direction = mode.unwrap_or(along);
                let mut rp = relax_params;
                rp.max_monitor_step = Some(h / 50.0);
                let mut halves = Vec::new();
                for sign in [1.0, -1.0] {
                    // nudge the pole by 1 % of H along the mode; should the
                    // descent's step collapse, once more from 3 % with
                    // steps ten times shorter
                    let mut outcome = Err(ShellError::InvalidInput("not tried".into()));
                    for (nudge, dt) in [(0.01, 1.0), (0.03, 0.1)] {
                        let mut start = ss.clone();
                        for (x, d) in start.displacement.iter_mut().zip(&direction) {
                            for k in 0..2 {
                                x[k] += sign * nudge * h * d[k];
                            }
                        }
                        start.cavity_pressure = 0.0;
                        let mut rpt = rp;
                        rpt.initial_dt *= dt;
                        rpt.max_monitor_step = rp.max_monitor_step.map(|m| m * dt.max(0.3));
                        outcome = relax(&pressure_problem, &start, 0.0, &rpt, monitor, want_mass);
                        match &outcome {
                            Ok(_) => break,
                            Err(e) => notes.push(format!(
                                "MEP half ({sign}) from a nudge of {:.0} % of H: {e}",
                                100.0 * nudge
                            )),
                        }
                    }
                    match outcome {
                        Ok(r) => {
                            newton_iterations += r.solves;
                            notes.push(format!(
                                "MEP half ({sign}): {} steps, {} rejected, ends at pole {:.3} mm",
                                r.points.len(),
                                r.rejections,
                                monitor(&r.state) * 1e3
                            ));
                            halves.push((r.points, r.state, r.states));
                        }
                        Err(e) => notes.push(format!("MEP descent failed: {e}")),
                    }
                }
                if let Some((_, sst)) = &saddle {
                    if want_mass {
                        mep_pool.push((sst.u_pole_m, ss.clone()));
                    }
                    mep.push(LandscapePoint {
                        u_pole_m: sst.u_pole_m,
                        energy_j: sst.energy_j,
                        dv_m3: sst.dv_m3,
                        p_pa: 0.0,
                        mass_kg: None,
                    });
                    for (half, end, states) in halves {
                        // keep the points that move the pole monotonically
                        // away from the saddle (the descent may wander back
                        // and forth along soft modes near the minimum), up
                        // to the pole of the state the descent ends at,
                        // then that state (an overshoot past it is dropped:
                        // the continuation beyond starts from that state)
                        let Some(last) = half.last().copied() else {
                            continue;
                        };
                        let dir = (last.monitor - sst.u_pole_m).signum();
                        let mut reached = sst.u_pole_m;
                        let point = |p: &crate::solver::RelaxPoint| LandscapePoint {
                            u_pole_m: p.monitor,
                            energy_j: p.energy,
                            dv_m3: p.volume - v_ref,
                            p_pa: 0.0,
                            mass_kg: None,
                        };
                        for (k, p) in half.iter().enumerate() {
                            let ahead = (p.monitor - reached) * dir > 1e-9 * h;
                            let before_end = (last.monitor - p.monitor) * dir > 1e-9 * h;
                            if ahead && before_end {
                                reached = p.monitor;
                                mep.push(point(p));
                                if let Some(st) = states.get(k) {
                                    mep_pool.push((p.monitor, st.clone()));
                                }
                            }
                        }
                        mep.push(point(&last));
                        if let Some(st) = states.last() {
                            mep_pool.push((last.monitor, st.clone()));
                        }
                        if dir > 0.0 {
                            mep_ends.0 = Some(end);
                        } else {
                            mep_ends.1 = Some(end);
                        }
                    }
                }
                mep.sort_by(|x, y| y.u_pole_m.total_cmp(&x.u_pole_m));
            }
        }
    }

    lap("minimum energy path", &mut timings);
    // both landscapes continue past the two minima along the volume-
    // controlled branches (inflated natural branch above the natural state,
    // deflated inverted branch below the inverted state), so that each
    // minimum is interior to the table the array model reads
    let beyond_natural: Vec<LandscapePoint> = (1..n_plus.len())
        .rev()
        .map(|i| {
            let p = n_plus.path.points[i];
            LandscapePoint {
                u_pole_m: p.monitor,
                energy_j: p.energy,
                dv_m3: n_plus.dv(i),
                p_pa: p.pressure,
                mass_kg: None,
            }
        })
        .collect();
    let beyond_inverted: Vec<LandscapePoint> = i_minus
        .as_ref()
        .map(|im| {
            (1..im.len())
                .map(|i| {
                    let p = im.path.points[i];
                    LandscapePoint {
                        u_pole_m: p.monitor,
                        energy_j: p.energy,
                        dv_m3: im.dv(i),
                        p_pa: p.pressure,
                        mass_kg: None,
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    if !landscape.is_empty() {
        let mut ext = beyond_natural.clone();
        ext.append(&mut landscape);
        ext.extend(beyond_inverted.iter().copied());
        landscape = ext;
    }
    // the minimum energy path continues from the states its halves end at
    // (where the descent settles: the stationary minima, or, when those
    // carry a mesh-scale negative mode, a nearby lower equilibrium; the
    // branches of the stationary states would then not join the path
    // continuously), by a short volume-controlled trace beyond each
    if !mep.is_empty() {
        let mut sp = snap;
        sp.land_snaps = false;
        // far enough for the shells of an array to overshoot their stable
        // states without leaving the table: up to half the cavity volume,
        // kept up to a pole travel of H/4 beyond the end state
        let reach = 0.5 * v_scale.abs();
        let beyond = |end: &Option<State>, dir: f64| -> (Vec<LandscapePoint>, Vec<(f64, State)>) {
            let Some(end) = end else {
                return (Vec::new(), Vec::new());
            };
            let offset = problem.cavity_volume(end) - v_ref;
            match trace_volume_legs(problem, end, &[dir * reach], &sp, monitor) {
                Ok(path) => {
                    let n = path.limit_point.map_or(path.points.len(), |i| i + 1);
                    let start = path.points.first().map_or(0.0, |p| p.monitor);
                    let kept: Vec<usize> = (1..n)
                        .take_while(|&i| (path.points[i - 1].monitor - start).abs() < 0.25 * h)
                        .collect();
                    let points = kept
                        .iter()
                        .map(|&i| {
                            let p = path.points[i];
                            LandscapePoint {
                                u_pole_m: p.monitor,
                                energy_j: p.energy,
                                dv_m3: offset + p.volume_change,
                                p_pa: p.pressure,
                                mass_kg: None,
                            }
                        })
                        .collect();
                    let states = if want_mass {
                        kept.iter()
                            .filter_map(|&i| {
                                path.states
                                    .get(i)
                                    .map(|st| (path.points[i].monitor, st.clone()))
                            })
                            .collect()
                    } else {
                        Vec::new()
                    };
                    (points, states)
                }
                Err(_) => (Vec::new(), Vec::new()),
            }
        };
        let (mut ext, pool_above) = beyond(&mep_ends.0, 1.0);
        mep_pool.extend(pool_above);
        if ext.is_empty() {
            ext = beyond_natural.clone();
            if want_mass {
                mep_pool.extend(
                    (1..n_plus.len())
                        .map(|i| (n_plus.path.points[i].monitor, n_plus.path.states[i].clone())),
                );
            }
        }
        ext.reverse();
        ext.sort_by(|x, y| y.u_pole_m.total_cmp(&x.u_pole_m));
        let top = mep.first().map_or(f64::INFINITY, |p| p.u_pole_m);
        ext.retain(|p| p.u_pole_m > top);
        let (mut below, pool_below) = beyond(&mep_ends.1, -1.0);
        mep_pool.extend(pool_below);
        if below.is_empty() {
            below = beyond_inverted.clone();
            if let (true, Some(im)) = (want_mass, i_minus.as_ref()) {
                mep_pool.extend(
                    (1..im.len()).map(|i| (im.path.points[i].monitor, im.path.states[i].clone())),
                );
            }
        }
        let bottom = mep.last().map_or(f64::NEG_INFINITY, |p| p.u_pole_m);
        below.retain(|p| p.u_pole_m < bottom);
        below.sort_by(|x, y| y.u_pole_m.total_cmp(&x.u_pole_m));
        ext.append(&mut mep);
        ext.extend(below);
        mep = ext;
    }

    if want_mass {
        if let Some(m) = params.shell_mass_kg {
            match path_mass(problem, &mut mep, &mep_pool, m, h) {
                Ok(found) => notes.push(format!(
                    "path mass of the minimum energy path at {found} of {} points",
                    mep.len()
                )),
                Err(e) => notes.push(format!("path mass not computed: {e}")),
            }
        }
    }
    lap("extension", &mut timings);
    // stability of the path points under volume control
    let mut pressure_stable: Vec<Option<bool>> = Vec::new();
    if params.classify_path {
        // one analyser: the symbolic factorisation is shared by all points
        let mut analyser = StabilityAnalyser::default();
        for (r, s) in path.iter_mut().zip(&path_states) {
            let v = v_ref + r.dv_m3;
            let st = analyser.classify(problem, s, v).ok();
            r.stable = st.map(|st| st.stable_controlled());
            pressure_stable.push(st.map(|st| st.stable_free()));
        }
    }

    lap("path stability", &mut timings);
    // stability of the path points against the harmonics n >= 1
    let mut harmonic_onsets = Vec::new();
    let mut first_instability_mode = None;
    if n_harmonics > 0 && params.harmonics_along_path {
        let found = harmonic::path_harmonics(
            problem,
            &path,
            &path_states,
            v_ref,
            &pressure_stable,
            n_harmonics,
        )?;
        for (r, lowest) in path.iter_mut().zip(&found.lowest) {
            r.unstable_harmonic = *lowest;
        }
        if found.failures > 0 {
            notes.push(format!(
                "harmonics: {} path point(s) could not be factorised and were skipped",
                found.failures
            ));
        }
        harmonic_onsets = found.onsets;
        first_instability_mode = found.first_mode;
        lap("harmonics", &mut timings);
    }
    if n_harmonics > 0 && !params.harmonics_along_path {
        notes.push("harmonics checked at the stationary states only, not along the path".into());
    }
    let first_nonaxisymmetric_instability = harmonic_onsets
        .iter()
        .find(|o| o.path == Loading::Volume && !o.mesh_scale)
        .copied();
    let barrier_saddle_3d = saddle.as_ref().and_then(|(_, s)| s.saddle_3d);
    let steps = [
        Some(&n_minus),
        Some(&n_plus),
        i_plus.as_ref(),
        i_minus.as_ref(),
    ]
    .into_iter()
    .flatten()
    .map(|b| b.path.points.len())
    .sum();
    let stable_states_m = stationary
        .iter()
        .filter(|s| s.kind == StationaryKind::Minimum)
        .map(|s| s.u_pole_m)
        .collect();
    let saddle_state = saddle.as_ref().and_then(|(si, _)| {
        saddle_states
            .iter()
            .find(|(_, k, _, _)| k == si)
            .map(|(s, ..)| s.clone())
    });
    Ok(ShellAnalysis {
        support: case.support,
        unknowns: problem.unknowns(),
        elements: problem.mesh.elements.len(),
        path,
        stationary,
        bistable,
        inverted_search: inverted_verdict,
        stable_states_m,
        energy_barrier_j,
        energy_release_j,
        p_max_pa,
        p_min_pa,
        barrier_normalised: energy_barrier_j.map(|u| u / mu_rht),
        release_normalised: energy_release_j.map(|u| u / mu_rht),
        landscape,
        mep,
        steps,
        newton_iterations,
        notes,
        timings,
        saddle_state,
        harmonics_checked: (1..=n_harmonics).collect(),
        first_nonaxisymmetric_instability,
        harmonic_onsets,
        barrier_saddle_3d,
        first_instability_mode,
    })
}

/// Sets `mass_kg` of the `points` (sorted along the pole) whose state is in
/// `pool` (by exact pole value): `M_u = dx^T M dx / du^2` by the difference
/// between the nearest pooled neighbours at least `h/200` apart, `M` the
/// consistent mass at the density that makes the mesh weigh `shell_mass`.
/// Returns how many points got a mass.
fn path_mass(
    problem: &Problem<NeoHookean>,
    points: &mut [LandscapePoint],
    pool: &[(f64, State)],
    shell_mass: f64,
    h: f64,
) -> Result<usize, ShellError> {
    use crate::dynamics::mass::{reference_volume, MassMatrix};
    let density = shell_mass / reference_volume(&problem.mesh)?;
    let m = MassMatrix::consistent(problem, density)?;
    let state_of = |u: f64| pool.iter().find(|(w, _)| w.to_bits() == u.to_bits());
    let with_state: Vec<usize> = (0..points.len())
        .filter(|&k| state_of(points[k].u_pole_m).is_some())
        .collect();
    let dofs = |s: &State| -> Vec<f64> {
        let mut x = vec![0.0; m.size()];
        for node in 0..problem.mesh.nodes.len() {
            for c in 0..2 {
                if let Some(i) = problem.equation(node, c) {
                    x[i] = s.displacement[node][c];
                }
            }
        }
        x
    };
    let gap = h / 200.0;
    let mut found = 0;
    for (j, &k) in with_state.iter().enumerate() {
        let u = points[k].u_pole_m;
        // neighbours among the pooled points, far enough apart
        let before = with_state[..j]
            .iter()
            .rev()
            .find(|&&i| (points[i].u_pole_m - u).abs() >= gap);
        let after = with_state[j + 1..]
            .iter()
            .find(|&&i| (points[i].u_pole_m - u).abs() >= gap);
        let (a, b) = match (before, after) {
            (Some(&a), Some(&b)) => (a, b),
            (Some(&a), None) => (a, k),
            (None, Some(&b)) => (k, b),
            (None, None) => continue,
        };
        let (Some((ua, sa)), Some((ub, sb))) =
            (state_of(points[a].u_pole_m), state_of(points[b].u_pole_m))
        else {
            continue;
        };
        let (xa, xb) = (dofs(sa), dofs(sb));
        let dx: Vec<f64> = xb.iter().zip(&xa).map(|(p, q)| p - q).collect();
        let du = ub - ua;
        points[k].mass_kg = Some(m.inner(&dx, &dx) / (du * du));
        found += 1;
    }
    Ok(found)
}

/// Everything [`analyse_double`] finds: the path analysis of
/// [`analyse_case`] from the up state (pole displacement measured from
/// it, so the down state sits at `-2 H_d`), and the fabrication.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DoubleShellAnalysis {
    /// Path, stationary states, barrier, release, landscapes.
    pub analysis: ShellAnalysis,
    /// `H_d`: pole height of the up state above the flat configuration
    /// (half the pole travel between the stable states, m).
    pub half_travel_m: f64,
    /// How the flattening of one half went.
    pub flattening: crate::shells::Flattening,
    /// Strain energy of the glued flat state (J).
    pub flat_energy_j: f64,
    /// Normalised residual of the flat state at zero pressure (an
    /// equilibrium by construction).
    pub flat_residual: f64,
    /// Negative eigenvalues of the flat state under pressure control.
    pub flat_index: usize,
    /// Residual-stress energy of the stable states (J): the strain energy
    /// of the up state (equal to the down state's).
    pub stable_energy_j: f64,
    /// `|U(down) - U(up)|` (J) before any symmetrisation.
    pub stable_energy_asymmetry_j: f64,
    /// `|H_d(down) + H_d(up)|` (m): the down state's pole height against
    /// minus the up state's.
    pub pole_asymmetry_m: f64,
    /// The up state (for restarts on other meshes, [`barrier_on_mesh`]);
    /// not serialised.
    #[serde(skip)]
    pub up_state: Option<State>,
}

/// Analyses a double shell (spec 1.2): the stable states
/// ([`DoubleShell::stable_states`]: the up state from bent guesses, the
/// down state its mirror image) and then the path analysis of a single
/// shell, from the up state, with the down state as the inverted one.
/// `U_b` and `U_r` are normalised by `mu R H T_total` (H of one half,
/// `T_total = 2 T`).
pub fn analyse_double(
    shell: &mut crate::shells::DoubleShell,
    params: &AnalysisParams,
) -> Result<DoubleShellAnalysis, ShellError> {
    analyse_double_with(shell, params, true, &NoObserver)
}

/// [`analyse_double`], reporting to `observer` as it goes.
pub fn analyse_double_observed(
    shell: &mut crate::shells::DoubleShell,
    params: &AnalysisParams,
    observer: &dyn AnalysisObserver,
) -> Result<DoubleShellAnalysis, ShellError> {
    analyse_double_with(shell, params, true, observer)
}

/// The saddle of a double shell whose branches give none: the same shell
/// at half its thickness analysed (path and saddle, no landscape), its
/// saddle continued in the thickness to this shell's
/// ([`crate::shells::DoubleShell::continue_in_thickness`]).
fn saddle_by_thickness(
    shell: &crate::shells::DoubleShell,
    params: &AnalysisParams,
) -> Result<(State, String), ShellError> {
    let mut p = shell.params;
    p.profile.thickness *= 0.5;
    let mut thin = crate::shells::DoubleShell::with_newton(p, &params.newton)?;
    let thin_params = AnalysisParams {
        mep: false,
        classify_path: false,
        ..*params
    };
    let a = analyse_double_with(&mut thin, &thin_params, false, &NoObserver)?;
    let Some(saddle) = a.analysis.saddle_state else {
        return Err(ShellError::NoConvergence {
            step: 0,
            target: p.profile.thickness,
            reason: format!(
                "the same shell at T = {:.3} mm has no saddle on its branches either",
                p.profile.thickness * 1e3
            ),
        });
    };
    let (target, mut states) =
        thin.continue_in_thickness(vec![saddle], shell.params.profile.thickness, &params.newton)?;
    let guess = shell.transfer(&target, &states.remove(0))?;
    Ok((
        guess,
        format!(
            "the saddle of T = {:.3} mm continued in the thickness",
            p.profile.thickness * 1e3
        ),
    ))
}

fn analyse_double_with(
    shell: &mut crate::shells::DoubleShell,
    params: &AnalysisParams,
    fallback: bool,
    observer: &dyn AnalysisObserver,
) -> Result<DoubleShellAnalysis, ShellError> {
    let clock = std::time::Instant::now();
    let pressure = shell.problem.clone().with_pressure_control();
    let flat = pressure.evaluate(&shell.flat_state, 0.0, false)?;
    let flat_residual = pressure.residual_norm(&flat.residual);
    let flat_index = state_stability(&pressure, &shell.flat_state, 0.0)?
        .free
        .negative;
    let mut stable_notes = Vec::new();
    let (up, down, solves) = match shell.stable_states(&params.newton) {
        Ok(x) => x,
        Err(e) => {
            stable_notes.push(format!(
                "no up state from bent guesses ({e}); found by continuation in the thickness \
                 from T/2"
            ));
            shell.stable_states_by_thickness(&params.newton)?
        }
    };
    let up_state = Some(up.clone());
    let e_up = pressure.evaluate(&up, 0.0, false)?.energy;
    let e_down = pressure.evaluate(&down, 0.0, false)?.energy;
    let h_d = shell.half_travel();
    let pole_asymmetry_m = (shell.pole_height(&down) + h_d).abs();
    let profile = shell.params.profile;
    let search = InvertedStateSearch {
        verdict: InvertedSearch::Found,
        state: Some(down),
        notes: std::iter::once(format!(
            "double shell: flat state residual {flat_residual:.2e}, index {flat_index}; up \
             state at H_d = {:.4} mm from {}, down state its mirror image \
             (|dU| = {:.2e} J, |dH| = {:.2e} m)",
            h_d * 1e3,
            if stable_notes.is_empty() {
                "bent guesses"
            } else {
                "continuation in the thickness"
            },
            (e_down - e_up).abs(),
            pole_asymmetry_m
        ))
        .chain(stable_notes)
        .collect(),
        solves,
        thickness_continuation: None,
    };
    let shell_ref: &crate::shells::DoubleShell = shell;
    let monitor = |s: &State| shell_ref.pole_displacement(s);
    let saddle_fallback = || saddle_by_thickness(shell_ref, params);
    let case = Case {
        problem: &shell_ref.problem,
        natural: up,
        monitor: &monitor,
        height: profile.height,
        volume_scale: None,
        mu_rht: shell_ref.params.shear_modulus
            * profile.radius
            * profile.height
            * 2.0
            * profile.thickness,
        support: RimSupport::ClampedRim,
        wide_jumps: true,
        natural_source: "up state (released from the flat state)",
        inverted_source: "down state (mirror image of the up state)",
        saddle_fallback: if fallback {
            Some(&saddle_fallback)
        } else {
            None
        },
        observer,
    };
    let timings = vec![("stable states".to_string(), clock.elapsed().as_secs_f64())];
    observer.phase("stable states", clock.elapsed().as_secs_f64());
    let analysis = analyse_case(&case, search, params, timings)?;
    Ok(DoubleShellAnalysis {
        analysis,
        half_travel_m: h_d,
        flattening: shell_ref.flattening,
        flat_energy_j: flat.energy,
        flat_residual,
        flat_index,
        stable_energy_j: e_up,
        stable_energy_asymmetry_j: (e_down - e_up).abs(),
        pole_asymmetry_m,
        up_state,
    })
}

/// The barrier of a double shell re-solved on another mesh
/// ([`barrier_on_mesh`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshBarrier {
    /// Elements along the meridian and through the thickness of one half.
    pub mesh: [usize; 2],
    /// Meridional grading of the mesh.
    pub grading: f64,
    /// Unknowns of the problem.
    pub unknowns: usize,
    /// `H_d` on this mesh (m).
    pub half_travel_m: f64,
    /// Strain energy of the up state (J).
    pub stable_energy_j: f64,
    /// Strain energy of the saddle (J).
    pub saddle_energy_j: f64,
    /// `U_b` = saddle - up state (J).
    pub energy_barrier_j: f64,
    /// Pole displacement of the saddle from the up state (m).
    pub saddle_u_pole_m: f64,
    /// Negative eigenvalues (pressure control) of the up state and of the
    /// saddle on this mesh (all modes, mesh-scale ones included).
    pub stable_index: usize,
    /// See `stable_index`.
    pub saddle_index: usize,
    /// Newton iterations of both solves.
    pub newton_iterations: usize,
}

/// Re-solves the up state and the barrier's saddle of a double shell on
/// another mesh: both states of `source` (the shell they were found on)
/// are transferred to `target`'s mesh ([`crate::shells::DoubleShell::transfer`])
/// and polished by Newton at zero cavity pressure (Levenberg-Marquardt
/// fallback). This measures the mesh dependence of `U_b` on meshes where
/// the path itself is not traced again (with the plain element the
/// inverted half's compressed pole surface carried spurious mesh-scale
/// modes that stalled volume control before the saddle on fine meshes;
/// Newton on the stationary state does not care). Sets `target`'s `H_d`; returns the record and the two
/// states on `target`'s mesh.
pub fn barrier_on_mesh(
    target: &mut crate::shells::DoubleShell,
    source: &crate::shells::DoubleShell,
    up: &State,
    saddle: &State,
    newton_params: &NewtonParams,
) -> Result<(MeshBarrier, State, State), ShellError> {
    let pressure = target.problem.clone().with_pressure_control();
    let mut params = *newton_params;
    params.max_iterations = params.max_iterations.max(60);
    params.stagnation_check = false;
    let mut lm = params;
    lm.levenberg_marquardt = true;
    let solve = |guess: &State, what: &str| {
        newton(&pressure, guess, 0.0, &params)
            .or_else(|_| newton(&pressure, guess, 0.0, &lm))
            .map_err(|e| ShellError::NoConvergence {
                step: 0,
                target: 0.0,
                reason: format!("the {what} transferred to the target mesh: {e}"),
            })
    };
    let (up_t, up_ev, up_info) = solve(&target.transfer(source, up)?, "up state")?;
    let (sd_t, sd_ev, sd_info) = solve(&target.transfer(source, saddle)?, "saddle")?;
    target.set_half_travel(target.pole_height(&up_t));
    let index = |s: &State| -> Result<usize, ShellError> {
        Ok(state_stability(&pressure, s, 0.0)?.free.negative)
    };
    let m = target.params.mesh;
    let record = MeshBarrier {
        mesh: [m.n_along, m.n_through],
        grading: m.grading,
        unknowns: target.problem.unknowns(),
        half_travel_m: target.half_travel(),
        stable_energy_j: up_ev.energy,
        saddle_energy_j: sd_ev.energy,
        energy_barrier_j: sd_ev.energy - up_ev.energy,
        saddle_u_pole_m: target.pole_displacement(&sd_t),
        stable_index: index(&up_t)?,
        saddle_index: index(&sd_t)?,
        newton_iterations: up_info.iterations + sd_info.iterations,
    };
    Ok((record, up_t, sd_t))
}

/// [`barrier_on_mesh`] on each of `meshes` (same geometry and material as
/// `shell`, the double shell `analysis` was made on): in order of size,
/// each mesh started from the last one that converged (the analysed mesh
/// first). Results come back in the order of `meshes`; an error for the
/// whole call only when `analysis` found no barrier.
pub fn barriers_on_meshes(
    shell: &crate::shells::DoubleShell,
    analysis: &DoubleShellAnalysis,
    meshes: &[crate::mesh::shell::ShellMeshParams],
    newton_params: &NewtonParams,
) -> Result<Vec<Result<MeshBarrier, ShellError>>, ShellError> {
    let (Some(up), Some(saddle)) = (&analysis.up_state, &analysis.analysis.saddle_state) else {
        return Err(ShellError::InvalidInput(
            "the analysed double shell has no barrier (no saddle) to re-solve".into(),
        ));
    };
    let mut order: Vec<usize> = (0..meshes.len()).collect();
    order.sort_by_key(|&i| meshes[i].n_along * meshes[i].n_through);
    let mut out = Vec::with_capacity(meshes.len());
    let mut source = (shell.clone(), up.clone(), saddle.clone());
    for i in order {
        let result = crate::shells::DoubleShell::with_newton(
            crate::shells::DoubleShellParams {
                mesh: meshes[i],
                ..shell.params
            },
            newton_params,
        )
        .and_then(|mut target| {
            let (b, up_t, sd_t) =
                barrier_on_mesh(&mut target, &source.0, &source.1, &source.2, newton_params)?;
            source = (target, up_t, sd_t);
            Ok(b)
        });
        out.push((i, result));
    }
    out.sort_by_key(|(i, _)| *i);
    Ok(out.into_iter().map(|(_, r)| r).collect())
}

/// A tunable shell analysed ([`analyse_tunable`]): the path of the outer
/// cavity, with the double shell's pole as the landscape coordinate
/// (measured from the natural state), and the cavities' state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TunableShellAnalysis {
    /// Path, stationary states, barrier, release, landscapes.
    pub analysis: ShellAnalysis,
    /// Water in cavities 1 and 2 (m^3).
    pub prefill_m3: [f64; 2],
    /// Shear modulus of the double shell (Pa).
    pub double_shear_modulus_pa: f64,
    /// Pole height of the double shell above its flat configuration in
    /// the natural and the inverted state (m).
    pub pole_heights_m: [f64; 2],
    /// Gauge pressures of cavities 1 and 2 in the natural state (Pa).
    pub natural_cavity_pressures_pa: [f64; 2],
    /// The same in the inverted state (Pa).
    pub inverted_cavity_pressures_pa: [f64; 2],
    /// Air each cavity held when sealed (m^3).
    pub sealed_air_m3: [f64; 2],
    /// Largest contact pressure between the double shell and a cap over
    /// the stationary states (Pa; 0: they do not touch).
    pub max_contact_pressure_pa: f64,
    /// Largest overlap of the surfaces the contact penalty allows there (m).
    pub max_penetration_m: f64,
}

/// Analyses a tunable shell (spec 1.3, [`crate::shells::tunable`]): its
/// stable states ([`crate::shells::TunableShell::stable_states`]), then
/// the path analysis of the outer cavity from the natural state, with the
/// inverted state as the other. `U_b` and `U_r` are normalised by
/// `mu_d R H T_total` of the double shell.
pub fn analyse_tunable(
    shell: &mut crate::shells::TunableShell,
    params: &AnalysisParams,
    observer: &dyn AnalysisObserver,
) -> Result<TunableShellAnalysis, ShellError> {
    let clock = std::time::Instant::now();
    let (natural, inverted, solves) = shell.stable_states(&params.newton)?;
    let h_nat = shell.pole_height(&natural);
    let h_inv = shell.pole_height(&inverted);
    let e_nat = shell.energy(&natural)?;
    let e_inv = shell.energy(&inverted)?;
    let search = InvertedStateSearch {
        verdict: InvertedSearch::Found,
        state: Some(inverted.clone()),
        notes: vec![format!(
            "tunable shell: natural state with the double shell's pole at {:.4} mm, inverted at \
             {:.4} mm (the mirror image of the natural state without water, the pre-fills \
             injected); U = {:.4} and {:.4} mJ",
            h_nat * 1e3,
            h_inv * 1e3,
            e_nat * 1e3,
            e_inv * 1e3
        )],
        solves,
        thickness_continuation: None,
    };
    let shell_ref: &crate::shells::TunableShell = shell;
    let monitor = |s: &State| shell_ref.pole_height(s) - h_nat;
    let d = shell_ref.params.double;
    let case = Case {
        problem: &shell_ref.problem,
        natural: natural.clone(),
        monitor: &monitor,
        height: d.profile.height,
        // the double shell's: the volume under one undeformed half
        volume_scale: Some(d.profile.cavity_volume()),
        mu_rht: d.shear_modulus * d.profile.radius * d.profile.height * 2.0 * d.profile.thickness,
        support: RimSupport::ClampedRim,
        wide_jumps: true,
        natural_source: "natural state (the double shell up, pre-fills injected)",
        inverted_source: "inverted state (the mirrored stack, pre-fills injected)",
        saddle_fallback: None,
        observer,
    };
    let timings = vec![("stable states".to_string(), clock.elapsed().as_secs_f64())];
    observer.phase("stable states", clock.elapsed().as_secs_f64());
    let analysis = analyse_case(&case, search, params, timings)?;
    let mut states = vec![natural.clone(), inverted.clone()];
    states.extend(analysis.saddle_state.clone());
    let (mut contact, mut overlap) = (0.0_f64, 0.0_f64);
    for s in &states {
        contact = contact.max(shell_ref.contact_pressure(s));
        overlap = overlap.max(shell_ref.penetration(s, 0.0).map_or(0.0, |p| p.depth_m));
    }
    let sealed = shell_ref.problem.sealed_cavities();
    Ok(TunableShellAnalysis {
        analysis,
        prefill_m3: shell_ref.params.prefill,
        double_shear_modulus_pa: d.shear_modulus,
        pole_heights_m: [h_nat, h_inv],
        natural_cavity_pressures_pa: shell_ref.cavity_pressures(&natural),
        inverted_cavity_pressures_pa: shell_ref.cavity_pressures(&inverted),
        sealed_air_m3: std::array::from_fn(|k| sealed.get(k).map_or(0.0, |c| c.air_volume)),
        max_contact_pressure_pa: contact,
        max_penetration_m: overlap,
    })
}
