//! Tunable shells (spec 1.3): the path analysis of the outer cavity with
//! the double shell's pole as the coordinate.

use serde::{Deserialize, Serialize};

use super::*;
use crate::assembly::State;
use crate::error::ShellError;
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
