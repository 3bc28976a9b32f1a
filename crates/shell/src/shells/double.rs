//! The double ("universally bistable") shell of spec 1.2: two identical
//! single shells, A and its mirror image B, pressed flat, glued along their
//! inner surfaces in the flattened state, and released.
//!
//! Fabrication, modelled as it is done:
//! 1. **Flattening** ([`flatten`]): shell A (the mesh of
//!    [`crate::mesh::shell::single_shell`]) with its rim clamped as in every
//!    analysis and its inner surface pushed onto `z = 0` (prescribed
//!    `u_z = -z` on the inner surface, radial motion free), in load steps
//!    `lambda in (0, 1]` with Newton at each; the free nodes are guessed by
//!    straightening every through-thickness line onto the vertical.
//! 2. **Gluing**: one mesh whose nodes sit at the flattened positions of A
//!    and of B (the mirror image, `z -> -z`); the inner-surface nodes of A
//!    and B (same parameter along the meridian, hence the same flattened
//!    point) are one node (the tie). Every element keeps its own stress-free
//!    reference coordinates ([`crate::Mesh::element_reference`]): A's
//!    elements the dome of spec 1.1, B's its mirror image (with the
//!    through-thickness parent direction reversed, so Jacobians stay
//!    positive). Displacements are measured from the flat configuration.
//! 3. **Release**: the flat state (zero displacement, element pressures
//!    of the flattening) is an equilibrium by construction: at a bonded
//!    node A's flattening reaction and B's mirrored one cancel. It is not
//!    stable; Newton at zero cavity pressure from a bent guess finds the
//!    up state (pole at `+H_d`, [`DoubleShell::stable_states`]), and its
//!    mirror image is the down state ([`DoubleShell::mirror`]).
//!
//! Supports: the rim is clamped, `u = 0` on A's rim face `z = +T`, on B's
//! rim face `z = -T` (the plates) and on the bonded rim interface between
//! them (each half's rim is clamped while it is flattened, so the glued
//! rim is too; otherwise the flattening's radial rim reactions would add
//! up instead of cancelling). Cavity: under B's outer (lower) dome surface, closed by the plane
//! `z = -T` of the lower plate; inflation pushes the pole up.
//!
//! Pole displacement: area mean of `u_z` over the pole cap (radius `T`) of
//! the **bond surface** (the mid-plane of the glued body), measured from
//! the flat configuration ([`DoubleShell::pole_height`]), so the two
//! stable states sit at exactly `+H_d` and `-H_d`;
//! [`DoubleShell::pole_displacement`] measures it from the up state (the
//! convention of [`crate::analysis`]: natural state at 0, inverted at
//! `-2 H_d`).

use serde::{Deserialize, Serialize};

use crate::assembly::{Problem, State};
use crate::constraints::RimSupport;
use crate::continuation::volume::extrapolate;
use crate::error::ShellError;
use crate::material::neo_hookean::DILATATION_PENALTY;
use crate::material::{Material, NeoHookean};
use crate::mesh::shell::{names, single_shell, ShellMeshParams};
use crate::mesh::Mesh;
use crate::profile::ShellProfile;
use crate::solver::{newton, NewtonParams};

/// Amplitudes (times `H`) of the bent guesses of [`DoubleShell::stable_states`].
pub const BENT_AMPLITUDES: [f64; 8] = [0.7, 0.6, 0.8, 0.5, 0.9, 0.4, 1.0, 0.3];

/// Node-set and curve names of the glued mesh.
pub mod double_names {
    /// Nodes on `r = 0` (both halves).
    pub const AXIS: &str = "axis";
    /// A's rim face `z = +T` (upper plate).
    pub const CLAMP_TOP: &str = "clamp_top";
    /// B's rim face `z = -T` (lower plate).
    pub const CLAMP_BOTTOM: &str = "clamp_bottom";
    /// The bonded rim interface `z = 0`, `r >= R` (held like the plates:
    /// both halves' rims are clamped while flattened and glued).
    pub const CLAMP_BOND: &str = "clamp_bond";
    /// The bonded inner surfaces (dome and rim), one node per pair.
    pub const BOND: &str = "bond";
    /// Bond-surface nodes with `r <= T` in the single shell's reference
    /// (the pole cap).
    pub const POLE_CAP: &str = "pole_cap";
    /// Curve: the bond surface of the dome, foot to pole (pole-cap weights).
    pub const BOND_CURVE: &str = "bond";
    /// Curve: B's outer dome surface, foot `(R, -T)` to pole (the cavity).
    pub const CAVITY: &str = "cavity";
    /// Curve: A's outer dome surface, foot `(R, +T)` to pole.
    pub const UPPER: &str = "upper";
    /// The supports as `(node set, component)` pairs: `u_r = 0` on the
    /// axis, the rim clamped (both plates and the bonded rim interface).
    pub const FIXED: [(&str, usize); 7] = [
        (AXIS, 0),
        (CLAMP_TOP, 0),
        (CLAMP_TOP, 1),
        (CLAMP_BOTTOM, 0),
        (CLAMP_BOTTOM, 1),
        (CLAMP_BOND, 0),
        (CLAMP_BOND, 1),
    ];
}

/// Geometry, material and mesh of a double shell (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DoubleShellParams {
    /// The single shell each half is made of (its `H`, `T`; total
    /// thickness `2 T`).
    pub profile: ShellProfile,
    /// Shear modulus `mu` (Pa; default 83 kPa, Elite Double 8).
    pub shear_modulus: f64,
    /// Mesh of each half.
    pub mesh: ShellMeshParams,
    /// Dilatation penalty of the material, in units of `mu`
    /// ([`crate::material::Material::dilatation_penalty`]; default
    /// [`DILATATION_PENALTY`], 0 in records written before it existed).
    #[serde(default)]
    pub dilatation_penalty: f64,
}

impl DoubleShellParams {
    /// The material of both halves.
    pub fn material(&self) -> NeoHookean {
        NeoHookean {
            shear_modulus: self.shear_modulus,
            dilatation_penalty: self.dilatation_penalty,
        }
    }
}

impl Default for DoubleShellParams {
    /// The array's double shell: two fabricated single shells (R = 25.4,
    /// H = 15, T = 2, S = 20 mm), mu = 83 kPa, 32 x 4 elements per half,
    /// **uniform** along the meridian (grading 0; see [`DOUBLE_GRADING`]).
    fn default() -> Self {
        Self {
            profile: ShellProfile::fabricated(),
            shear_modulus: 83e3,
            mesh: ShellMeshParams {
                grading: DOUBLE_GRADING,
                ..ShellMeshParams::default()
            },
            dilatation_penalty: DILATATION_PENALTY,
        }
    }
}

/// Default meridional grading of double-shell meshes: 0 (uniform). In the
/// stable states the inverted half's outer pole surface is compressed to
/// a stretch of about 0.77 in both directions, where the plain Q9/P1
/// element has spurious negative modes (docs/fe.md, "Spurious modes in
/// compression"; removed by the dilatation penalty, measured before it);
/// the single-shell grading (0.5,
/// elements three times smaller at the pole) resolves it as a mesh-scale
/// negative mode whose eigenvalue crosses zero along the path, and volume
/// control stalls there. Uniform meshes show the mode too (classified
/// mesh-scale) but trace the path through both snaps.
pub const DOUBLE_GRADING: f64 = 0.0;

/// What the flattening of one half took.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Flattening {
    /// Accepted load steps.
    pub steps: usize,
    /// Newton iterations over all steps.
    pub newton_iterations: usize,
    /// Strain energy of one flattened half (J).
    pub energy_j: f64,
}

/// A set-up double shell.
#[derive(Debug, Clone)]
pub struct DoubleShell {
    /// What it was built from.
    pub params: DoubleShellParams,
    /// The glued body under volume control (cavity under B).
    pub problem: Problem<NeoHookean>,
    /// The flat configuration with the flattening's element pressures (an
    /// equilibrium at zero cavity pressure).
    pub flat_state: State,
    /// How the flattening went.
    pub flattening: Flattening,
    /// Mirror partner of every node (bond nodes are their own).
    mirror_node: Vec<usize>,
    /// Mirror partner of every element.
    mirror_element: Vec<usize>,
    /// Pole-cap weights on the bond surface.
    pole_nodes: Vec<usize>,
    pole_weights: Vec<f64>,
    /// Pole height of the up state (`H_d`), once found.
    up_height: f64,
    /// Nodes of half A (the first ones of the glued mesh).
    n_half_nodes: usize,
    /// Stress-free coordinates of A's nodes (the dome of spec 1.1).
    half_reference: Vec<[f64; 2]>,
}

/// Flattens one single shell (module doc, step 1): the mesh, the flattened
/// state (displacements from the dome, element pressures) and the record.
pub fn flatten(
    profile: &ShellProfile,
    material: NeoHookean,
    mesh_params: &ShellMeshParams,
    newton_params: &NewtonParams,
) -> Result<(Mesh, State, Flattening), ShellError> {
    let mesh = single_shell(profile, mesh_params)?;
    let mut fixed = RimSupport::ClampedRim.fixed();
    fixed.push((names::INNER, 1));
    let problem =
        Problem::new(mesh.clone(), material, &fixed, names::CAVITY)?.with_pressure_control();
    let nj = 2 * mesh_params.n_through + 1;
    // straightened guess of every node: its inner node's radius, its
    // distance from the inner node as height
    let delta: Vec<[f64; 2]> = mesh
        .nodes
        .iter()
        .enumerate()
        .map(|(n, x)| {
            let inner = mesh.nodes[nj * (n / nj)];
            let d = (x[0] - inner[0]).hypot(x[1] - inner[1]);
            [inner[0] - x[0], d - x[1]]
        })
        .collect();
    let with_inner = |s: &mut State, lambda: f64| {
        for &n in mesh.node_set(names::INNER) {
            s.displacement[n][1] = -lambda * mesh.nodes[n][1];
        }
    };
    let mut record = Flattening {
        steps: 0,
        newton_iterations: 0,
        energy_j: 0.0,
    };
    let mut params = *newton_params;
    params.max_iterations = params.max_iterations.min(25);
    params.levenberg_marquardt = true;
    let (mut lambda, mut dl) = (0.0_f64, 0.2_f64);
    let mut state = problem.reference_state();
    let mut previous: Option<(State, f64)> = None;
    while lambda < 1.0 {
        let next = (lambda + dl).min(1.0);
        let mut guess = match &previous {
            Some((prev, lp)) => extrapolate(prev, &state, (next - lambda) / (lambda - lp)),
            None => {
                let mut g = state.clone();
                for (u, d) in g.displacement.iter_mut().zip(&delta) {
                    for k in 0..2 {
                        u[k] += (next - lambda) * d[k];
                    }
                }
                g
            }
        };
        // keep the fixed dofs exact: the axis and the rim
        for (n, u) in guess.displacement.iter_mut().enumerate() {
            for (k, uk) in u.iter_mut().enumerate() {
                if problem.equation(n, k).is_none() {
                    *uk = 0.0;
                }
            }
        }
        with_inner(&mut guess, next);
        match newton(&problem, &guess, 0.0, &params) {
            Ok((s, ev, info)) => {
                record.steps += 1;
                record.newton_iterations += info.iterations;
                record.energy_j = ev.energy;
                previous = Some((std::mem::replace(&mut state, s), lambda));
                lambda = next;
                if info.iterations <= 6 {
                    dl = (1.5 * dl).min(0.25);
                }
            }
            Err(e) => {
                dl *= 0.5;
                if dl < 1e-3 {
                    return Err(ShellError::Stalled {
                        what: "flattening the single shell".into(),
                        reason: format!(
                            "at {:.1} % of the pole height (step {}): {e}",
                            100.0 * lambda,
                            record.steps
                        ),
                    });
                }
            }
        }
    }
    Ok((mesh, state, record))
}

impl DoubleShell {
    /// Flattens, glues and sets up the double shell (module doc). The up
    /// and down states are found by [`Self::stable_states`].
    pub fn new(params: DoubleShellParams) -> Result<Self, ShellError> {
        Self::with_newton(params, &NewtonParams::default())
    }

    /// [`Self::new`] with the flattening's Newton settings.
    pub fn with_newton(
        params: DoubleShellParams,
        newton_params: &NewtonParams,
    ) -> Result<Self, ShellError> {
        if !(params.shear_modulus.is_finite() && params.shear_modulus > 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "shear modulus mu = {} must be positive",
                params.shear_modulus
            )));
        }
        let (half, flat_a, flattening) = flatten(
            &params.profile,
            params.material(),
            &params.mesh,
            newton_params,
        )?;
        let nj = 2 * params.mesh.n_through + 1;
        let n_a = half.nodes.len();
        // B's node for each A node: bond nodes shared
        let mut b_of = vec![0; n_a];
        let mut next = n_a;
        for (n, b) in b_of.iter_mut().enumerate() {
            if n % nj == 0 {
                *b = n;
            } else {
                *b = next;
                next += 1;
            }
        }
        let n_total = next;
        let mut nodes = vec![[0.0; 2]; n_total];
        let mut mirror_node = vec![0; n_total];
        for n in 0..n_a {
            let x = [
                half.nodes[n][0] + flat_a.displacement[n][0],
                half.nodes[n][1] + flat_a.displacement[n][1],
            ];
            nodes[n] = x;
            mirror_node[n] = b_of[n];
            mirror_node[b_of[n]] = n;
            if b_of[n] != n {
                nodes[b_of[n]] = [x[0], -x[1]];
            } else {
                // on the bond: exactly on the plane
                nodes[n][1] = 0.0;
            }
        }
        let n_e = half.elements.len();
        let mut elements = Vec::with_capacity(2 * n_e);
        let mut reference = Vec::with_capacity(2 * n_e);
        for conn in &half.elements {
            elements.push(*conn);
            reference.push(std::array::from_fn(|a| half.nodes[conn[a]]));
        }
        // B: local (i, j) <- A's local (i, 2 - j), mirrored
        let flip = |a: usize| (a % 3) + 3 * (2 - a / 3);
        for conn in &half.elements {
            elements.push(std::array::from_fn(|a| b_of[conn[flip(a)]]));
            reference.push(std::array::from_fn(|a| {
                let x = half.nodes[conn[flip(a)]];
                [x[0], -x[1]]
            }));
        }
        let mirror_element = (0..2 * n_e).map(|e| (e + n_e) % (2 * n_e)).collect();
        let set = |name: &str| half.node_set(name).to_vec();
        let mapped = |v: &[usize]| v.iter().map(|&n| b_of[n]).collect::<Vec<_>>();
        let mut node_sets = std::collections::BTreeMap::new();
        let mut axis = set(names::AXIS);
        axis.extend(mapped(half.node_set(names::AXIS)));
        axis.sort_unstable();
        axis.dedup();
        node_sets.insert(double_names::AXIS.to_string(), axis);
        node_sets.insert(double_names::CLAMP_TOP.to_string(), set(names::RIM_TOP));
        node_sets.insert(
            double_names::CLAMP_BOTTOM.to_string(),
            mapped(half.node_set(names::RIM_TOP)),
        );
        node_sets.insert(double_names::CLAMP_BOND.to_string(), set(names::RIM_BOTTOM));
        let mut bond = set(names::INNER);
        bond.extend(set(names::RIM_BOTTOM));
        bond.sort_unstable();
        bond.dedup();
        node_sets.insert(double_names::BOND.to_string(), bond);
        node_sets.insert(double_names::POLE_CAP.to_string(), set(names::POLE_CAP));
        let bond_curve = half.curve(names::CAVITY).to_vec();
        let outer = |seg: &[usize; 3]| -> [usize; 3] { std::array::from_fn(|a| seg[a] + nj - 1) };
        let upper: Vec<[usize; 3]> = bond_curve.iter().map(outer).collect();
        let cavity: Vec<[usize; 3]> = upper
            .iter()
            .map(|seg| std::array::from_fn(|a| b_of[seg[a]]))
            .collect();
        let mut curves = std::collections::BTreeMap::new();
        curves.insert(double_names::BOND_CURVE.to_string(), bond_curve);
        curves.insert(double_names::UPPER.to_string(), upper);
        curves.insert(double_names::CAVITY.to_string(), cavity);
        let mesh = Mesh {
            nodes,
            elements,
            node_sets,
            curves,
            element_reference: Some(reference),
        };
        let problem = Problem::new(
            mesh,
            params.material(),
            &double_names::FIXED,
            double_names::CAVITY,
        )?;
        let mut flat_state = problem.reference_state();
        for e in 0..n_e {
            let p = flat_a.element_pressure[e];
            flat_state.element_pressure[e] = p;
            flat_state.element_pressure[e + n_e] = [p[0], p[1], -p[2]];
        }
        let pole = problem.clone().with_surface_mean_displacement_control(
            double_names::POLE_CAP,
            double_names::BOND_CURVE,
            1,
        )?;
        let crate::assembly::Control::MeanDisplacement { nodes, weights, .. } = pole.control()
        else {
            return Err(ShellError::InvalidInput(
                "double shell: no pole cap on the bond surface".into(),
            ));
        };
        Ok(Self {
            params,
            flat_state,
            flattening,
            mirror_node,
            mirror_element,
            pole_nodes: nodes.clone(),
            pole_weights: weights.clone(),
            problem,
            up_height: 0.0,
            n_half_nodes: n_a,
            half_reference: half.nodes.clone(),
        })
    }

    /// The pole cap's nodes and weights (summing to one): the pole height
    /// is `sum_a w_a u_z,a` ([`Self::pole_height`]).
    pub fn pole_cap(&self) -> (&[usize], &[f64]) {
        (&self.pole_nodes, &self.pole_weights)
    }

    /// Pole height above the flat configuration: area mean of `u_z` over
    /// the bond surface's pole cap.
    pub fn pole_height(&self, state: &State) -> f64 {
        self.pole_nodes
            .iter()
            .zip(&self.pole_weights)
            .map(|(&n, &c)| c * state.displacement[n][1])
            .sum()
    }

    /// Pole displacement from the up state (`pole_height - H_d`; the
    /// convention of [`crate::analysis`]). Zero offset until
    /// [`Self::stable_states`] has run.
    pub fn pole_displacement(&self, state: &State) -> f64 {
        self.pole_height(state) - self.up_height
    }

    /// `H_d`: the pole height of the up state (zero before
    /// [`Self::stable_states`]).
    pub fn half_travel(&self) -> f64 {
        self.up_height
    }

    /// Sets `H_d` (the up state's pole height) when the up state was found
    /// otherwise than by [`Self::stable_states`].
    pub fn set_half_travel(&mut self, h_d: f64) {
        self.up_height = h_d;
    }

    /// Mirror partners of every node and every element (A and B swap,
    /// bond nodes are their own).
    pub fn mirror_maps(&self) -> (&[usize], &[usize]) {
        (&self.mirror_node, &self.mirror_element)
    }

    /// The mirror image `z -> -z` of `state` (A and B swap; the cavity
    /// pressure is kept, which is right for the stationary states at
    /// `p = 0` it is used on).
    pub fn mirror(&self, state: &State) -> State {
        let mut m = state.clone();
        for (n, u) in state.displacement.iter().enumerate() {
            m.displacement[self.mirror_node[n]] = [u[0], -u[1]];
        }
        for (e, p) in state.element_pressure.iter().enumerate() {
            m.element_pressure[self.mirror_element[e]] = [p[0], p[1], -p[2]];
        }
        m
    }

    /// A bent guess of the glued body: the bond surface on
    /// `z = a h(r)`, every node at its flat height `zeta` along that
    /// surface's normal (`a = 1`: the bond surface on A's inner dome).
    pub fn bent_guess(&self, amplitude: f64) -> State {
        let prof = self.params.profile;
        let mut g = self.flat_state.clone();
        for (n, u) in g.displacement.iter_mut().enumerate() {
            let x = self.problem.mesh.nodes[n];
            let (r, zeta) = (x[0], x[1]);
            if r >= prof.radius {
                continue;
            }
            let w = amplitude * prof.inner_height(r);
            let dw = amplitude * prof.inner_slope(r);
            let s = (1.0 + dw * dw).sqrt();
            let target = [r - zeta * dw / s, w + zeta / s];
            for k in 0..2 {
                if self.problem.equation(n, k).is_some() {
                    u[k] = target[k] - x[k];
                }
            }
        }
        g
    }

    /// The guess of the up state closest to the fabrication: A back in its
    /// stress-free dome, B folded under it (every node of B at its
    /// reference distance from the bond surface, along the inward normal
    /// of A's inner dome: B inverted about the bond surface).
    pub fn up_guess(&self) -> State {
        let prof = self.params.profile;
        let nj = 2 * self.params.mesh.n_through + 1;
        let mesh = &self.problem.mesh;
        let mut g = self.flat_state.clone();
        for (n, u) in g.displacement.iter_mut().enumerate() {
            // the A node this one is (or mirrors)
            let a = if n < self.n_half_nodes {
                n
            } else {
                self.mirror_node[n]
            };
            let xa = self.half_reference[a];
            let target = if n < self.n_half_nodes {
                xa
            } else {
                let inner = self.half_reference[nj * (a / nj)];
                let depth = (xa[0] - inner[0]).hypot(xa[1] - inner[1]);
                if inner[0] >= prof.radius {
                    [inner[0], inner[1] - depth]
                } else {
                    let d = prof.inner_slope(inner[0]);
                    let s = (1.0 + d * d).sqrt();
                    [inner[0] + depth * d / s, inner[1] - depth / s]
                }
            };
            for k in 0..2 {
                if self.problem.equation(n, k).is_some() {
                    u[k] = target[k] - mesh.nodes[n][k];
                }
            }
        }
        g
    }

    /// Finds the two stable states at zero cavity pressure. Newton at
    /// `p = 0` from [`Self::up_guess`], then from bent guesses
    /// ([`Self::bent_guess`]) of amplitudes [`BENT_AMPLITUDES`]; of the
    /// first two converged states with the pole up, the
    /// lowest in energy is the up state; the down state is its mirror
    /// image, polished by Newton. (Relaxation from the nudged flat state
    /// does not get there: the flat state has several negative modes, and
    /// the gradient flow slides into the mesh-scale crease modes of the
    /// compressed pole surface until its time step collapses. A guess
    /// whose through-thickness lines stay straight and vertical is no good
    /// either: for a vertical displacement field `u_z(r)` the neo-Hookean
    /// energy is exactly quadratic (`J` does not change), so Newton returns
    /// to the flat state in one step.) Sets `H_d`. Returns `(up, down,
    /// Newton iterations)`.
    pub fn stable_states(
        &mut self,
        newton_params: &NewtonParams,
    ) -> Result<(State, State, usize), ShellError> {
        let pressure = self.problem.clone().with_pressure_control();
        let h = self.params.profile.height;
        let mut params = *newton_params;
        // far from the solution the damped iterations make slow progress
        // before they converge: no stagnation cut-off here
        params.max_iterations = params.max_iterations.max(60);
        params.stagnation_check = false;
        params.levenberg_marquardt = true;
        let mut iterations = 0;
        let mut best: Option<(State, f64)> = None;
        let mut converged = 0;
        let mut last_error = None;
        let guesses = std::iter::once(self.up_guess())
            .chain(BENT_AMPLITUDES.iter().map(|&a| self.bent_guess(a)));
        for guess in guesses {
            match newton(&pressure, &guess, 0.0, &params) {
                Ok((s, ev, info)) => {
                    iterations += info.iterations;
                    if self.pole_height(&s) < 0.2 * h {
                        continue;
                    }
                    converged += 1;
                    if best.as_ref().is_none_or(|(_, e)| ev.energy < *e) {
                        best = Some((s, ev.energy));
                    }
                    if converged >= 2 {
                        break;
                    }
                }
                Err(e) => last_error = Some(e),
            }
        }
        let Some((up, _)) = best else {
            return Err(ShellError::NotFound {
                what: "a stable state of the released double shell".into(),
                reason: format!(
                    "from bent guesses of amplitude {BENT_AMPLITUDES:?} H (last: {})",
                    last_error.map_or("pole not up".to_string(), |e| e.to_string())
                ),
            });
        };
        let (down, more) = self.with_mirror(&up, &params)?;
        Ok((up, down, iterations + more))
    }

    /// The down state from the up state: its mirror image polished by
    /// Newton at `p = 0`; sets `H_d`.
    fn with_mirror(
        &mut self,
        up: &State,
        params: &NewtonParams,
    ) -> Result<(State, usize), ShellError> {
        let pressure = self.problem.clone().with_pressure_control();
        let (down, _, info) = newton(&pressure, &self.mirror(up), 0.0, params)?;
        self.up_height = self.pole_height(up);
        Ok((down, info.iterations))
    }

    /// [`Self::stable_states`] by continuation in the thickness, for thick
    /// shells whose bent guesses all fail: the up state of the same shell
    /// at half its thickness (from bent guesses), continued to this
    /// shell's thickness ([`Self::continue_in_thickness`]).
    pub fn stable_states_by_thickness(
        &mut self,
        newton_params: &NewtonParams,
    ) -> Result<(State, State, usize), ShellError> {
        let mut p = self.params;
        p.profile.thickness *= 0.5;
        let mut thin = DoubleShell::with_newton(p, newton_params)?;
        let (up, _, iterations) = thin.stable_states(newton_params)?;
        let (last, states) =
            thin.continue_in_thickness(vec![up], self.params.profile.thickness, newton_params)?;
        let up = self.transfer(&last, &states[0])?;
        let mut params = *newton_params;
        params.levenberg_marquardt = true;
        params.stagnation_check = false;
        params.max_iterations = params.max_iterations.max(60);
        let pressure = self.problem.clone().with_pressure_control();
        let (up, _, info) = newton(&pressure, &up, 0.0, &params)?;
        let (down, more) = self.with_mirror(&up, &params)?;
        Ok((up, down, iterations + info.iterations + more))
    }

    /// Continues stationary states at `p = 0` of this shell (e.g. its up
    /// state, a saddle) in the half thickness `T` up or down to `target`:
    /// at each step the shell is rebuilt (flattened and glued) at the next
    /// thickness, every state carried over ([`Self::transfer`]) and
    /// polished by Newton at zero cavity pressure (Levenberg-Marquardt).
    /// Steps start at a quarter of the way, grow after easy steps and
    /// halve on failure (down to 1/64 of the first). Returns the shell at
    /// `target` and the states on it.
    pub fn continue_in_thickness(
        &self,
        states: Vec<State>,
        target: f64,
        newton_params: &NewtonParams,
    ) -> Result<(DoubleShell, Vec<State>), ShellError> {
        let mut params = *newton_params;
        params.max_iterations = params.max_iterations.max(60);
        params.stagnation_check = false;
        let mut plain = params;
        plain.levenberg_marquardt = false;
        params.levenberg_marquardt = true;
        let start = self.params.profile.thickness;
        if !(target.is_finite() && target > 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "thickness continuation to T = {target} m"
            )));
        }
        let mut current = self.clone();
        let mut states = states;
        let (mut t, first) = (start, 0.25 * (target - start));
        let mut dt = first;
        // every state carried to thickness `tn` and polished there
        let step = |current: &DoubleShell,
                    states: &[State],
                    tn: f64|
         -> Result<(DoubleShell, Vec<State>, bool), ShellError> {
            let mut p = self.params;
            p.profile.thickness = tn;
            let next = DoubleShell::with_newton(p, newton_params)?;
            let pressure = next.problem.clone().with_pressure_control();
            let h = next.params.profile.height;
            let mut solved = Vec::with_capacity(states.len());
            let mut slow = false;
            for s in states {
                let guess = next.transfer(current, s)?;
                let pole = current.pole_height(s);
                // plain Newton first: damped (LM) iterations drift toward
                // minima, and a saddle must stay a saddle
                let (x, _, info) = newton(&pressure, &guess, 0.0, &plain)
                    .or_else(|_| newton(&pressure, &guess, 0.0, &params))?;
                // the same state: its pole moves little per step
                if (next.pole_height(&x) - pole).abs() > 0.1 * h {
                    return Err(ShellError::Stalled {
                        what: "continuation in the thickness".into(),
                        reason: format!(
                            "at T = {:.4} mm: the state jumped (pole {:.3} -> {:.3} mm)",
                            tn * 1e3,
                            pole * 1e3,
                            next.pole_height(&x) * 1e3
                        ),
                    });
                }
                slow |= info.iterations > 8;
                solved.push(x);
            }
            Ok((next, solved, slow))
        };
        let toward = |t: f64, d: f64| {
            if (target - (t + d)) * first.signum() <= 0.0 {
                target
            } else {
                t + d
            }
        };
        while (target - t) * first.signum() > 0.0 {
            let tn = toward(t, dt);
            match step(&current, &states, tn) {
                Ok((next, solved, slow)) => {
                    states = solved;
                    current = next;
                    t = tn;
                    if !slow {
                        dt *= 1.5;
                    }
                }
                Err(e) => {
                    dt *= 0.5;
                    if dt.abs() >= first.abs() / 64.0 {
                        continue;
                    }
                    // a stretch where mesh-scale modes of the compressed
                    // surface cross zero: step over it
                    let jumped = [0.125, 0.25, 0.5, 1.0].into_iter().find_map(|f| {
                        let tj = toward(t, f * first);
                        step(&current, &states, tj).ok().map(|r| (r, tj))
                    });
                    match jumped {
                        Some(((next, solved, _), tj)) => {
                            states = solved;
                            current = next;
                            t = tj;
                            dt = 0.125 * first;
                        }
                        None => {
                            return Err(ShellError::Stalled {
                                what: "continuation in the thickness".into(),
                                reason: format!(
                                    "at T = {:.4} mm \
                                     (from {:.4} to {:.4} mm): {e}",
                                    t * 1e3,
                                    start * 1e3,
                                    target * 1e3
                                ),
                            });
                        }
                    }
                }
            }
        }
        Ok((current, states))
    }

    /// Transfers `state` of `other` (the same double shell on another
    /// mesh, any element counts, or a nearby geometry) onto this shell's
    /// mesh: a starting guess for Newton, so that a state found on one mesh
    /// can be polished on a finer one without tracing the path again, or
    /// carried along a continuation in the geometry
    /// ([`Self::continue_in_thickness`]; the current shape is carried
    /// over, the stress-free references are this shell's).
    ///
    /// Both meshes are structured (node `(i, j)`: `i` along the meridian,
    /// `j` through one half's thickness). A node of this mesh is located in
    /// `other`'s node-index space (through the dome's arc-length map, so
    /// different gradings work; linearly over the rim and through the
    /// thickness), and its current position is `other`'s Q9 interpolation
    /// there; element pressures are `other`'s linear fields re-expanded
    /// about this element's centre. Constrained components stay zero.
    pub fn transfer(&self, other: &DoubleShell, state: &State) -> Result<State, ShellError> {
        if state.displacement.len() != other.problem.mesh.nodes.len()
            || state.element_pressure.len() != other.problem.mesh.elements.len()
        {
            return Err(ShellError::InvalidInput(
                "transfer: the state does not belong to the source mesh".into(),
            ));
        }
        let fine = Layout::of(self);
        let coarse = Layout::of(other);
        // this mesh's node-index coordinates (s, t) in the other's
        let along = |i: usize| coarse.along_from_arc(fine.arc_of(i as f64));
        let through = |j: f64| j * coarse.n_through as f64 / fine.n_through as f64;
        let position = |n: usize| {
            let x = other.problem.mesh.nodes[n];
            let u = state.displacement[n];
            [x[0] + u[0], x[1] + u[1]]
        };
        // other's glued node (i, j) of half A (b = false) or B
        let glued = |b: bool, i: usize, j: usize| {
            let a = i * coarse.nj + j;
            if b && j > 0 {
                other.mirror_node[a]
            } else {
                a
            }
        };
        let element_at = |s: f64, n: usize| {
            let e = ((s / 2.0).floor().max(0.0) as usize).min(n - 1);
            (e, s - 2.0 * e as f64 - 1.0)
        };
        let mut out = self.flat_state.clone();
        out.cavity_pressure = state.cavity_pressure;
        for (n, u) in out.displacement.iter_mut().enumerate() {
            let (b, a) = if n < self.n_half_nodes {
                (false, n)
            } else {
                (true, self.mirror_node[n])
            };
            let (i, j) = (a / fine.nj, a % fine.nj);
            let (ea, xi) = element_at(along(i), coarse.n_along);
            let (eb, eta) = element_at(through(j as f64), coarse.n_through);
            let (lx, _) = crate::element::shape::lagrange2(xi);
            let (ly, _) = crate::element::shape::lagrange2(eta);
            let mut x = [0.0; 2];
            for (lj, wy) in ly.iter().enumerate() {
                for (li, wx) in lx.iter().enumerate() {
                    let y = position(glued(b, 2 * ea + li, 2 * eb + lj));
                    for k in 0..2 {
                        x[k] += wx * wy * y[k];
                    }
                }
            }
            let node = self.problem.mesh.nodes[n];
            for k in 0..2 {
                u[k] = if self.problem.equation(n, k).is_some() {
                    x[k] - node[k]
                } else {
                    0.0
                };
            }
        }
        let n_e = self.problem.mesh.elements.len() / 2;
        let n_e_other = other.problem.mesh.elements.len() / 2;
        for e in 0..n_e {
            let (ei, ej) = (e / fine.n_through, e % fine.n_through);
            let (s_lo, s_hi) = (along(2 * ei), along(2 * ei + 2));
            let (t_lo, t_hi) = (through(2.0 * ej as f64), through(2.0 * ej as f64 + 2.0));
            let (ea, xi) = element_at(0.5 * (s_lo + s_hi), coarse.n_along);
            let (eb, eta) = element_at(0.5 * (t_lo + t_hi), coarse.n_through);
            let ec = ea * coarse.n_through + eb;
            let (ds, dt) = (0.5 * (s_hi - s_lo), 0.5 * (t_hi - t_lo));
            let p = state.element_pressure[ec];
            out.element_pressure[e] = [p[0] + p[1] * xi + p[2] * eta, p[1] * ds, p[2] * dt];
            // B's parent eta runs the other way
            let q = state.element_pressure[ec + n_e_other];
            out.element_pressure[e + n_e] = [q[0] + q[1] * xi - q[2] * eta, q[1] * ds, q[2] * dt];
        }
        Ok(out)
    }

    /// Strain energy of a state (J).
    pub fn energy(&self, state: &State) -> Result<f64, ShellError> {
        let v = self.problem.cavity_volume(state);
        Ok(self.problem.evaluate(state, v, false)?.energy)
    }

    /// The material's reference pressure (for the flat state's residual).
    pub fn reference_pressure(&self) -> f64 {
        self.problem.material.reference_pressure()
    }
}

/// Structured layout of one half's mesh (for [`DoubleShell::transfer`]).
struct Layout {
    nj: usize,
    n_along: usize,
    n_through: usize,
    n_dome: usize,
    n_rim: usize,
    grading: f64,
}

impl Layout {
    fn of(shell: &DoubleShell) -> Self {
        let m = shell.params.mesh;
        let n_rim = crate::mesh::shell::rim_elements(&shell.params.profile, &m);
        Self {
            nj: 2 * m.n_through + 1,
            n_along: m.n_along,
            n_through: m.n_through,
            n_dome: m.n_along - n_rim,
            n_rim,
            grading: m.grading,
        }
    }

    fn dome_map(&self, z: f64) -> f64 {
        crate::mesh::shell::dome_map(self.grading, z)
    }

    /// Node index along the meridian -> "arc" coordinate: the dome's arc
    /// fraction in `[0, 1]`, then `1 + ` the rim's index fraction.
    fn arc_of(&self, i: f64) -> f64 {
        let d = 2.0 * self.n_dome as f64;
        if i <= d || self.n_rim == 0 {
            self.dome_map((i / d).min(1.0))
        } else {
            1.0 + (i - d) / (2.0 * self.n_rim as f64)
        }
    }

    /// The inverse of [`Self::arc_of`] (bisection on the monotone map).
    fn along_from_arc(&self, a: f64) -> f64 {
        let d = 2.0 * self.n_dome as f64;
        if a > 1.0 {
            return d + (a - 1.0) * 2.0 * self.n_rim as f64;
        }
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.dome_map(mid) < a {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi) * d
    }
}
