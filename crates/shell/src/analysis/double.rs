//! Double shells (spec 1.2): the stable states, the path analysis of
//! [`analyse_case`] from the up state, and the barrier on other meshes.

use serde::{Deserialize, Serialize};

use super::*;
use crate::assembly::State;
use crate::error::ShellError;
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
        return Err(ShellError::NotFound {
            what: "a saddle".into(),
            reason: format!(
                "the same shell at T = {:.3} mm has none on its branches either",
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
