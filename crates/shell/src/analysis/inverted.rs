//! The search for a single shell's inverted state (step 1 of the
//! [module procedure](super)): relaxation from the mirrored shape, else
//! continuation in the thickness, and the verdict where that branch ends.

use serde::{Deserialize, Serialize};

use super::*;
use crate::assembly::State;
use crate::error::ShellError;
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
