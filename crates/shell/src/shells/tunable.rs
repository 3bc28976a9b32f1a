//! The tunable shell of spec 1.3: a double shell of a stiffer rubber
//! between two single "cap" shells, bonded to it along the rim through
//! spacer rings, forming two sealed cavities that hold air and injected
//! water.
//!
//! The model, and the choices it makes where the spec is silent:
//! * **Bodies.** The double shell `D` ([`DoubleShell`]: halves
//!   R = 25.4, H = 15, T = 2, S = 20 mm by default) of shear modulus
//!   `mu_d` ([`DEFAULT_DOUBLE_SHEAR_MODULUS`]), and two caps of the
//!   softer rubber (R = 25.4, H = 12, T = 1, S = 20 mm, mu = 83 kPa), the
//!   upper cap's rim on a spacer ring of thickness `T_s = T_cap` on `D`'s
//!   upper rim face (`z = T`), the lower cap the mirror image. One mesh;
//!   each element keeps its own stress-free reference
//!   ([`crate::Mesh::element_reference`]) and its own modulus
//!   ([`Problem::with_element_scales`]).
//! * **Supports.** The rim of the stack is clamped as for every shell:
//!   `D`'s rim as in [`DoubleShell`], and both rim faces of each cap. The
//!   spacer rings then do not move, and are not meshed: each closes its
//!   cavity by a fixed cylinder `r = R` of height `T_s`.
//! * **Cavities.** Cavity 1 lies below `D` (between `D`'s lower surface
//!   and the lower cap), cavity 2 above it (between `D`'s upper surface
//!   and the upper cap). `D`'s natural (up) state bulges into cavity 2.
//!   Both are sealed with air at atmospheric pressure while `D` is flat
//!   (the flat configuration, mirror-symmetric), so that with no water the
//!   whole stack is mirror-symmetric; water `dV_p1`, `dV_p2` is then
//!   injected (incompressible), compressing the air (Boyle;
//!   [`crate::assembly::SealedCavity`]). Pre-filling cavity 2 therefore
//!   pushes against the up state.
//! * **Outer cavity.** The cavity connected to the array's tube lies
//!   under the lower cap, closed by the lower plate at
//!   `z = -(T + T_s + T_cap)` (as a double shell's lies under its lower
//!   half): its volume is controlled in the p-dV path, and its pressure
//!   is the load.
//! * **Pole displacement** is `D`'s ([`DoubleShell::pole_height`]), from
//!   the natural state.
//! * **Contact.** The surfaces facing each other across a cavity (the
//!   double shell's and the cap's) may touch: frictionless contact by a
//!   node-to-segment penalty ([`crate::contact`], both surfaces' nodes
//!   kept out of the other, stiffness [`CONTACT_STIFFNESS`], the law
//!   smoothed over a standoff [`CONTACT_SMOOTHING`] so that Newton does
//!   not chatter at touch-down). The overlap the penalty allows is
//!   reported ([`TunableShell::penetration`]).
//! * **Element.** The double shell and the caps carry the dilatation
//!   penalty of [`DoubleShellParams::dilatation_penalty`] (default
//!   `kappa = 10 mu`, docs/fe.md "Spurious modes in compression"); with the
//!   plain element the empty stack's inverted half stalled on the spurious
//!   modes of the double shell's compressed pole.

use serde::{Deserialize, Serialize};

use crate::assembly::{Problem, SealedCavity, State};
use crate::error::ShellError;
use crate::material::NeoHookean;
use crate::mesh::shell::{names, single_shell, ShellMeshParams};
use crate::mesh::Mesh;
use crate::profile::ShellProfile;
use crate::shells::double::double_names;
use crate::shells::{DoubleShell, DoubleShellParams};
use crate::solver::{newton, NewtonParams};

/// Default shear modulus of the double shell's rubber (Elite Double 32):
/// 288 kPa. Source: Gent's relation between Shore A hardness and Young's
/// modulus, `E = 0.0981 (56 + 7.62336 S) / (0.137505 (254 - 2.54 S))` MPa,
/// gives `E/3 = 413 kPa` at Shore 32 and 119 kPa at Shore 8; scaled by
/// the ratio measured for Elite Double 8 (83 kPa against 119 kPa, spec
/// section 2) it is 288 kPa. An estimate: give the measured value with
/// `--mu-double` when it is known.
pub const DEFAULT_DOUBLE_SHEAR_MODULUS: f64 = 288e3;

/// Penalty of the contact between the double shell and a cap, in units
/// of `mu_cap / T_cap`: a contact pressure of 1 kPa lets the surfaces
/// overlap by 1.2e-8 m on the default stack.
pub const CONTACT_STIFFNESS: f64 = 1e3;

/// Standoff over which the contact law is smoothed
/// ([`crate::contact::SurfaceContact::smoothing`]), in units of `T_cap`:
/// 0.1 um on the default stack, where contact pressures up to
/// `k delta / 2 = 4.2 kPa` are carried at a positive gap. With the plain
/// law (`delta = 0`) and the double shell's dilatation penalty, Newton
/// chattered on the nodes entering and leaving the contact and the water
/// injection stalled at 4.5 ml (`tunable_inject` example, 473 s); with
/// `1e-4` or `1e-3` it reaches 20 ml in 40 / 36 s, the energies of the two
/// agreeing to 8e-5 mJ of 147 mJ.
pub const CONTACT_SMOOTHING: f64 = 1e-4;

fn contact_smoothing(t_cap: f64) -> f64 {
    CONTACT_SMOOTHING * t_cap
}

/// The surfaces facing each other across each cavity: `(double shell's
/// surface, cap's inner surface, side of the cap's curve that the double
/// shell must keep to)`; cavity 2's pair first. Both cap curves run from
/// the foot toward the axis, so `+1` is `+z`.
const CONTACT_PAIRS: [(&str, &str, f64); 2] = [
    (double_names::UPPER, tunable_names::UPPER_CAP_INNER, -1.0),
    (double_names::CAVITY, tunable_names::LOWER_CAP_INNER, 1.0),
];

/// Largest volume of water injected in one step, as a fraction of the
/// cavity's sealed air (0.27 ml on the default stack). The injection is
/// quasi-static: near the natural state lie other equilibria (other
/// contact and crease patterns a fraction of a millijoule apart), and a
/// step of 5 ml lands on one of them (20 ml from the dry state in 5 ml
/// steps ends with the pole 0.10 mm higher), or on none, depending on the
/// last bit of the assembly. Steps of this size converge in 4 Newton
/// iterations each along the whole 20 ml (`cargo run --release -p shell
/// --example tunable_inject -- 20 0.25`).
pub const MAX_INJECTION_STEP: f64 = 1.0 / 32.0;

/// Atmospheric pressure of the sealed air (Pa).
pub const ATMOSPHERIC_PRESSURE: f64 = 101_325.0;

/// Node-set and curve names of the tunable mesh (besides the double
/// shell's, [`double_names`], which keep their meaning).
pub mod tunable_names {
    /// Curve: the upper cap's inner surface, foot to pole.
    pub const UPPER_CAP_INNER: &str = "upper_cap_inner";
    /// Curve: the lower cap's inner surface, foot to pole.
    pub const LOWER_CAP_INNER: &str = "lower_cap_inner";
    /// Curve: the lower cap's outer surface, foot to pole (the outer
    /// cavity).
    pub const OUTER_CAVITY: &str = "outer_cavity";
    /// Nodes held fixed: the caps' rim faces.
    pub const CAP_CLAMPS: &str = "cap_clamps";
    /// Nodes on the axis (all bodies).
    pub const AXIS: &str = "tunable_axis";
}

/// Geometry, rubbers and pre-fills of a tunable shell (lengths in m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TunableShellParams {
    /// The double shell; its `shear_modulus` is the stiffer rubber's
    /// (default [`DEFAULT_DOUBLE_SHEAR_MODULUS`]).
    pub double: DoubleShellParams,
    /// The caps (default R = 25.4, H = 12, T = 1, S = 20 mm).
    pub cap: ShellProfile,
    /// Shear modulus of the caps (default 83 kPa, Elite Double 8).
    pub cap_shear_modulus: f64,
    /// Mesh of each cap (default 32 x 2, uniform along the meridian).
    pub cap_mesh: ShellMeshParams,
    /// Water injected into cavity 1 (below the double shell) and cavity 2
    /// (above it, where its natural state bulges), m^3.
    pub prefill: [f64; 2],
    /// Atmospheric pressure of the sealed air (Pa).
    pub atmospheric_pressure: f64,
}

impl Default for TunableShellParams {
    fn default() -> Self {
        Self {
            // the double shell with its dilatation penalty (kappa = 10 mu)
            double: DoubleShellParams {
                shear_modulus: DEFAULT_DOUBLE_SHEAR_MODULUS,
                ..DoubleShellParams::default()
            },
            cap: ShellProfile {
                radius: 25.4e-3,
                height: 12e-3,
                thickness: 1e-3,
                rim: 20e-3,
            },
            cap_shear_modulus: 83e3,
            cap_mesh: ShellMeshParams {
                n_along: 32,
                n_through: 2,
                grading: 0.0,
                ..ShellMeshParams::default()
            },
            prefill: [0.0; 2],
            atmospheric_pressure: ATMOSPHERIC_PRESSURE,
        }
    }
}

/// Which surfaces cross, where, and by how much
/// ([`TunableShell::penetration`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Penetration {
    /// `"upper"` (the double shell and the upper cap) or `"lower"`.
    pub cavity: String,
    /// Radius of the deepest crossing (m).
    pub radius_m: f64,
    /// Its depth (m).
    pub depth_m: f64,
}

/// `problem` with frictionless contact of penalty `k` across each cavity,
/// both surfaces' nodes kept out of the other (two passes), for overlaps
/// up to `reach`, the law smoothed over the standoff `delta`.
fn with_contacts(
    mut problem: Problem<NeoHookean>,
    k: f64,
    reach: f64,
    delta: f64,
) -> Result<Problem<NeoHookean>, ShellError> {
    for (body, cap, side) in CONTACT_PAIRS {
        problem = problem
            .with_surface_contact(body, cap, side, k, reach, delta)?
            .with_surface_contact(cap, body, -side, k, reach, delta)?;
    }
    Ok(problem)
}

/// Load steps of [`ramp`].
#[derive(Debug, Clone, Copy)]
struct Steps {
    /// First step of the parameter.
    first: f64,
    /// Largest step.
    largest: f64,
    /// A failed step is halved; below this the ramp fails.
    smallest: f64,
    /// Grow the step by 1.5 after every converged step (`false`: only
    /// after one of at most 6 Newton iterations).
    grow_after_slow: bool,
}

/// Steps a parameter `lambda` from 0 to 1, Newton at zero outer pressure
/// on `at(lambda)` from the last converged state; a failed step is halved
/// (below `steps.smallest` the ramp fails, naming `what` and how far it
/// got).
fn ramp(
    start: &State,
    params: &NewtonParams,
    iterations: &mut usize,
    steps: Steps,
    what: &str,
    at: impl Fn(f64) -> Result<Problem<NeoHookean>, ShellError>,
) -> Result<State, ShellError> {
    let mut state = start.clone();
    let mut lambda = 0.0_f64;
    let mut dl = steps.first;
    while lambda < 1.0 {
        let next = (lambda + dl).min(1.0);
        match newton(&at(next)?, &state, 0.0, params) {
            Ok((s, _, info)) => {
                *iterations += info.iterations;
                state = s;
                lambda = next;
                if steps.grow_after_slow || info.iterations <= 6 {
                    dl = (1.5 * dl).min(steps.largest);
                }
            }
            Err(e) => {
                dl *= 0.5;
                if dl < steps.smallest {
                    return Err(ShellError::Stalled {
                        what: what.to_string(),
                        reason: format!("at {:.1} % of the way: {e}", 100.0 * lambda),
                    });
                }
            }
        }
    }
    Ok(state)
}

/// A set-up tunable shell.
#[derive(Debug, Clone)]
pub struct TunableShell {
    /// What it was built from.
    pub params: TunableShellParams,
    /// The double shell alone (its states are the guesses).
    pub double: DoubleShell,
    /// The stack under volume control of the outer cavity, with the two
    /// sealed cavities (index 0: cavity 1, 1: cavity 2).
    pub problem: Problem<NeoHookean>,
    /// `D` flat, caps undeformed: the sealing state.
    pub flat_state: State,
    mirror_node: Vec<usize>,
    mirror_element: Vec<usize>,
    /// Nodes of `D` (the first ones), then of each cap.
    n_double_nodes: usize,
    n_cap_nodes: usize,
}

impl TunableShell {
    /// Builds the stack (module doc): flattens and glues `D`, places the
    /// caps, seals both cavities at the flat state with no water (set the
    /// pre-fills with [`Self::fill`]).
    pub fn new(params: TunableShellParams) -> Result<Self, ShellError> {
        for (what, v) in [
            ("double-shell shear modulus", params.double.shear_modulus),
            ("cap shear modulus", params.cap_shear_modulus),
            ("atmospheric pressure", params.atmospheric_pressure),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ShellError::InvalidInput(format!(
                    "{what} {v} must be positive"
                )));
            }
        }
        for (k, w) in params.prefill.iter().enumerate() {
            if !(w.is_finite() && *w >= 0.0) {
                return Err(ShellError::InvalidInput(format!(
                    "pre-fill of cavity {} ({w:e} m^3) must not be negative",
                    k + 1
                )));
            }
        }
        params
            .cap
            .validate()
            .map_err(|e| ShellError::InvalidInput(format!("cap: {e}")))?;
        if (params.cap.radius - params.double.profile.radius).abs() > 1e-9 * params.cap.radius
            || (params.cap.rim - params.double.profile.rim).abs() > 1e-9 * params.cap.radius
        {
            return Err(ShellError::InvalidInput(format!(
                "the caps (R = {} m, S = {} m) must have the double shell's R = {} m and S = {} m",
                params.cap.radius,
                params.cap.rim,
                params.double.profile.radius,
                params.double.profile.rim
            )));
        }
        // D's displacements at p = 0 do not depend on its modulus: build it
        // in the caps' rubber, scale its elements below
        let mut dp = params.double;
        dp.shear_modulus = params.cap_shear_modulus;
        let double = DoubleShell::new(dp)?;
        let cap = single_shell(&params.cap, &params.cap_mesh)?;
        let t_d = params.double.profile.thickness;
        let t_s = params.cap.thickness;
        let z0 = t_d + t_s;
        let dm = &double.problem.mesh;
        let n_d = dm.nodes.len();
        let n_c = cap.nodes.len();
        let mut nodes = dm.nodes.clone();
        nodes.extend(cap.nodes.iter().map(|x| [x[0], x[1] + z0]));
        nodes.extend(cap.nodes.iter().map(|x| [x[0], -(x[1] + z0)]));
        let upper = |n: usize| n_d + n;
        let lower = |n: usize| n_d + n_c + n;
        let mut elements = dm.elements.clone();
        let mut reference: Vec<[[f64; 2]; 9]> = (0..dm.elements.len())
            .map(|e| dm.reference_coordinates(e))
            .collect();
        for conn in &cap.elements {
            elements.push(std::array::from_fn(|a| upper(conn[a])));
            reference.push(std::array::from_fn(|a| {
                let x = cap.nodes[conn[a]];
                [x[0], x[1] + z0]
            }));
        }
        // mirrored: the through-thickness parent direction reversed
        let flip = |a: usize| (a % 3) + 3 * (2 - a / 3);
        for conn in &cap.elements {
            elements.push(std::array::from_fn(|a| lower(conn[flip(a)])));
            reference.push(std::array::from_fn(|a| {
                let x = cap.nodes[conn[flip(a)]];
                [x[0], -(x[1] + z0)]
            }));
        }
        let n_de = dm.elements.len();
        let n_ce = cap.elements.len();
        let (dmn, dme) = double.mirror_maps();
        let mut mirror_node = dmn.to_vec();
        mirror_node.extend((0..n_c).map(lower));
        mirror_node.extend((0..n_c).map(upper));
        let mut mirror_element = dme.to_vec();
        mirror_element.extend((0..n_ce).map(|e| n_de + n_ce + e));
        mirror_element.extend((0..n_ce).map(|e| n_de + e));
        let mut node_sets = dm.node_sets.clone();
        let mut axis = dm.node_set(double_names::AXIS).to_vec();
        axis.extend(cap.node_set(names::AXIS).iter().map(|&n| upper(n)));
        axis.extend(cap.node_set(names::AXIS).iter().map(|&n| lower(n)));
        node_sets.insert(tunable_names::AXIS.to_string(), axis);
        let mut clamps: Vec<usize> = Vec::new();
        for set in [names::RIM_TOP, names::RIM_BOTTOM] {
            clamps.extend(cap.node_set(set).iter().map(|&n| upper(n)));
            clamps.extend(cap.node_set(set).iter().map(|&n| lower(n)));
        }
        node_sets.insert(tunable_names::CAP_CLAMPS.to_string(), clamps);
        let nj = 2 * params.cap_mesh.n_through + 1;
        let inner = cap.curve(names::CAVITY).to_vec();
        let mut curves = dm.curves.clone();
        curves.insert(
            tunable_names::UPPER_CAP_INNER.to_string(),
            inner.iter().map(|s| s.map(upper)).collect(),
        );
        curves.insert(
            tunable_names::LOWER_CAP_INNER.to_string(),
            inner.iter().map(|s| s.map(lower)).collect(),
        );
        curves.insert(
            tunable_names::OUTER_CAVITY.to_string(),
            inner.iter().map(|s| s.map(|n| lower(n + nj - 1))).collect(),
        );
        let mesh = Mesh {
            nodes,
            elements,
            node_sets,
            curves,
            element_reference: Some(reference),
        };
        let fixed = [
            (tunable_names::AXIS, 0),
            (double_names::CLAMP_TOP, 0),
            (double_names::CLAMP_TOP, 1),
            (double_names::CLAMP_BOTTOM, 0),
            (double_names::CLAMP_BOTTOM, 1),
            (double_names::CLAMP_BOND, 0),
            (double_names::CLAMP_BOND, 1),
            (tunable_names::CAP_CLAMPS, 0),
            (tunable_names::CAP_CLAMPS, 1),
        ];
        let s_d = params.double.shear_modulus / params.cap_shear_modulus;
        let scales = (0..n_de + 2 * n_ce)
            .map(|e| if e < n_de { s_d } else { 1.0 })
            .collect();
        let problem = Problem::new(
            mesh,
            NeoHookean {
                shear_modulus: params.cap_shear_modulus,
                dilatation_penalty: params.double.dilatation_penalty,
            },
            &fixed,
            tunable_names::OUTER_CAVITY,
        )?
        .with_element_scales(scales)?;
        let mut flat_state = problem.reference_state();
        flat_state.element_pressure[..n_de].copy_from_slice(&double.flat_state.element_pressure);
        // the spacer's fixed cylinder closes each cavity
        let ring = std::f64::consts::PI * params.cap.radius.powi(2) * t_s;
        let cavity = |name: &str, curves: Vec<(String, f64)>| SealedCavity {
            name: name.to_string(),
            curves,
            offset: ring,
            air_volume: 1.0,
            water_volume: 0.0,
            atmospheric_pressure: params.atmospheric_pressure,
        };
        let mut c1 = cavity(
            "cavity 1 (below the double shell)",
            vec![
                (tunable_names::LOWER_CAP_INNER.to_string(), -1.0),
                (double_names::CAVITY.to_string(), 1.0),
            ],
        );
        let mut c2 = cavity(
            "cavity 2 (above the double shell)",
            vec![
                (tunable_names::UPPER_CAP_INNER.to_string(), 1.0),
                (double_names::UPPER.to_string(), -1.0),
            ],
        );
        // sealed at the flat state: the air there is what each cavity holds
        let probe = problem
            .clone()
            .with_sealed_cavity(c1.clone())?
            .with_sealed_cavity(c2.clone())?;
        c1.air_volume = probe.sealed_volume(0, &flat_state);
        c2.air_volume = probe.sealed_volume(1, &flat_state);
        let problem = with_contacts(
            problem.with_sealed_cavity(c1)?.with_sealed_cavity(c2)?,
            CONTACT_STIFFNESS * params.cap_shear_modulus / t_s,
            t_s,
            contact_smoothing(t_s),
        )?;
        Ok(Self {
            params,
            double,
            problem,
            flat_state,
            mirror_node,
            mirror_element,
            n_double_nodes: n_d,
            n_cap_nodes: n_c,
        })
    }

    /// Pole height of the double shell above the flat configuration.
    pub fn pole_height(&self, state: &State) -> f64 {
        self.double.pole_height(state)
    }

    /// The mirror image `z -> -z` of `state` (the halves of `D` swap, and
    /// so do the caps).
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

    /// A state of the stack with `D` in the state `d` of
    /// [`Self::double`] and the caps as in `caps_from` (or undeformed).
    pub fn with_double_state(&self, d: &State, caps_from: Option<&State>) -> State {
        let mut s = caps_from
            .cloned()
            .unwrap_or_else(|| self.flat_state.clone());
        s.displacement[..self.n_double_nodes].copy_from_slice(&d.displacement);
        let n_de = d.element_pressure.len();
        s.element_pressure[..n_de].copy_from_slice(&d.element_pressure);
        s
    }

    /// Nodes of `D` and of each cap.
    pub fn node_counts(&self) -> (usize, usize) {
        (self.n_double_nodes, self.n_cap_nodes)
    }

    /// Sets the water of both cavities (m^3).
    pub fn fill(&mut self, prefill: [f64; 2]) -> Result<(), ShellError> {
        self.problem.set_sealed_water(0, prefill[0])?;
        self.problem.set_sealed_water(1, prefill[1])?;
        self.params.prefill = prefill;
        Ok(())
    }

    /// Gauge pressures of the two sealed cavities at `state` (Pa).
    pub fn cavity_pressures(&self, state: &State) -> [f64; 2] {
        let c = self.problem.sealed_cavities();
        std::array::from_fn(|k| {
            c.get(k)
                .map_or(0.0, |c| c.pressure(self.problem.sealed_volume(k, state)))
        })
    }

    /// Where the double shell and a cap overlap at `state` (the deepest
    /// point), if by more than `tolerance` (m): every node of either
    /// surface against the other's quadratic segments
    /// ([`crate::contact::SurfaceContact::active`], any depth up to the
    /// cap's thickness).
    pub fn penetration(&self, state: &State, tolerance: f64) -> Option<Penetration> {
        let pos = |n: usize| self.current(state, n);
        let mut worst: Option<Penetration> = None;
        for (k, c) in self.problem.surface_contacts().iter().enumerate() {
            for pt in c.active(&pos) {
                let depth = -pt.gap;
                if depth > tolerance && worst.as_ref().is_none_or(|w| depth > w.depth_m) {
                    worst = Some(Penetration {
                        cavity: if k < 2 { "upper" } else { "lower" }.to_string(),
                        radius_m: pos(pt.nodes[0])[0],
                        depth_m: depth,
                    });
                }
            }
        }
        worst
    }

    /// The largest contact pressure at `state` (Pa; 0 where the surfaces
    /// do not touch): penalty times overlap.
    pub fn contact_pressure(&self, state: &State) -> f64 {
        let pos = |n: usize| self.current(state, n);
        self.problem
            .surface_contacts()
            .iter()
            .flat_map(|c| c.active(&pos).into_iter().map(move |pt| c.pressure(pt.gap)))
            .fold(0.0, f64::max)
    }

    fn current(&self, state: &State, n: usize) -> [f64; 2] {
        let x = self.problem.mesh.nodes[n];
        let u = state.displacement[n];
        [x[0] + u[0], x[1] + u[1]]
    }

    /// Energy of `state` at zero outer-cavity pressure (strain energy of
    /// every body plus the sealed air's).
    pub fn energy(&self, state: &State) -> Result<f64, ShellError> {
        let p = self.problem.clone().with_pressure_control();
        Ok(p.evaluate(state, 0.0, false)?.energy)
    }

    /// The natural state at zero outer-cavity pressure, and the Newton
    /// iterations it took. A homotopy in the sealed air: with the air of
    /// each cavity set to its volume when `D` is in its up state
    /// ([`DoubleShell::stable_states`]) and the caps undeformed, that
    /// configuration is an equilibrium at zero pressures; the air is then
    /// brought in steps to what the cavities hold when sealed at the flat
    /// state (Newton at each), and the pre-fills are injected the same way.
    pub fn natural_state(
        &mut self,
        newton_params: &NewtonParams,
    ) -> Result<(State, usize), ShellError> {
        let prefill = self.params.prefill;
        let sealed: Vec<f64> = self
            .problem
            .sealed_cavities()
            .iter()
            .map(|c| c.air_volume)
            .collect();
        let mut params = *newton_params;
        params.max_iterations = params.max_iterations.max(60);
        params.stagnation_check = false;
        params.levenberg_marquardt = true;
        let (up, _, mut iterations) = match self.double.stable_states(&params) {
            Ok(x) => x,
            Err(_) => self.double.stable_states_by_thickness(&params)?,
        };
        self.fill([0.0; 2])?;
        let mut state = self.with_double_state(&up, None);
        let start: Vec<f64> = (0..2)
            .map(|k| self.problem.sealed_volume(k, &state))
            .collect();
        if start.iter().any(|&v| v.is_nan() || v <= 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "the double shell's up state leaves the cavities {:.3} and {:.3} ml with the caps \
                 undeformed: no room for the homotopy in the sealed air",
                start[0] * 1e6,
                start[1] * 1e6
            )));
        }
        // without contact first: the start overlaps the upper cap
        let free = self
            .problem
            .clone()
            .with_pressure_control()
            .without_surface_contacts();
        state = ramp(
            &state,
            &params,
            &mut iterations,
            Steps {
                first: 0.1,
                largest: 0.25,
                smallest: 1e-3,
                grow_after_slow: false,
            },
            "bringing the sealed air from the up state's cavities to the flat state's",
            |lambda| {
                let mut p = free.clone();
                for k in 0..2 {
                    p.set_sealed_air(k, start[k] + lambda * (sealed[k] - start[k]))?;
                }
                Ok(p)
            },
        )?;
        // then with contact, from the contact-free state, the penalty raised
        // in steps to its value (an overlap left by the contact-free state
        // would otherwise start Newton far from the solution)
        let t_s = self.params.cap.thickness;
        let k = CONTACT_STIFFNESS * self.params.cap_shear_modulus / t_s;
        for factor in [1e-4, 1e-3, 1e-2, 1e-1, 1.0] {
            let p = with_contacts(free.clone(), factor * k, t_s, contact_smoothing(t_s))?;
            let (s, _, info) =
                newton(&p, &state, 0.0, &params).map_err(|e| ShellError::NoConvergence {
                    step: 0,
                    target: 0.0,
                    reason: format!(
                        "the natural state with contact between the double shell and the caps \
                         (penalty {factor} of its value): {e}"
                    ),
                })?;
            iterations += info.iterations;
            state = s;
        }
        self.fill(prefill)?;
        let state = self.inject(&state, &params, &mut iterations)?;
        Ok((state, iterations))
    }

    /// The natural state ([`Self::natural_state`]) and the inverted one:
    /// the mirror image of the natural state without water (an
    /// equilibrium by symmetry), with the pre-fills injected in steps. The
    /// Newton iterations of both.
    pub fn stable_states(
        &mut self,
        newton_params: &NewtonParams,
    ) -> Result<(State, State, usize), ShellError> {
        let prefill = self.params.prefill;
        self.params.prefill = [0.0; 2];
        let dry = self.natural_state(newton_params);
        self.params.prefill = prefill;
        let (dry, mut iterations) = dry?;
        self.fill(prefill)?;
        let mut params = *newton_params;
        params.max_iterations = params.max_iterations.max(60);
        params.stagnation_check = false;
        params.levenberg_marquardt = true;
        let natural = self.inject(&dry, &params, &mut iterations)?;
        let inverted = self.inject(&self.mirror(&dry), &params, &mut iterations)?;
        Ok((natural, inverted, iterations))
    }

    /// `state` (an equilibrium without water) with the pre-fills injected
    /// in steps of at most [`MAX_INJECTION_STEP`] of the sealed air,
    /// Newton at zero outer pressure at each.
    fn inject(
        &self,
        state: &State,
        params: &NewtonParams,
        iterations: &mut usize,
    ) -> Result<State, ShellError> {
        let prefill = self.params.prefill;
        let pressure = self.problem.clone().with_pressure_control();
        if prefill.iter().all(|&w| w <= 0.0) {
            return Ok(state.clone());
        }
        // the step in lambda that injects MAX_INJECTION_STEP of a
        // cavity's sealed air into the cavity that gets the most of it
        let cavities = self.problem.sealed_cavities();
        let largest = (0..2)
            .filter(|&k| prefill[k] > 0.0)
            .filter_map(|k| {
                let air = cavities.get(k)?.air_volume;
                Some(MAX_INJECTION_STEP * air / prefill[k])
            })
            .fold(1.0_f64, f64::min);
        ramp(
            state,
            params,
            iterations,
            Steps {
                first: largest,
                largest,
                smallest: largest / 64.0,
                grow_after_slow: true,
            },
            "injecting the pre-fill",
            |lambda| {
                let mut p = pressure.clone();
                p.set_sealed_water(0, lambda * prefill[0])?;
                p.set_sealed_water(1, lambda * prefill[1])?;
                Ok(p)
            },
        )
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    fn coarse() -> TunableShellParams {
        let mut p = TunableShellParams::default();
        p.double.mesh.n_along = 16;
        p.double.mesh.n_through = 2;
        p.cap_mesh.n_along = 16;
        p
    }

    #[test]
    fn the_flat_stack_is_sealed_at_zero_pressure_and_mirror_symmetric() {
        let t = TunableShell::new(coarse()).unwrap();
        let s = &t.flat_state;
        let p = t.cavity_pressures(s);
        assert!(p[0].abs() < 1e-9 && p[1].abs() < 1e-9, "{p:?}");
        let v1 = t.problem.sealed_volume(0, s);
        let v2 = t.problem.sealed_volume(1, s);
        assert!((v1 - v2).abs() < 1e-12 * v1, "{v1} vs {v2}");
        // cap dome volume + spacer cylinder, less the volume of D's upper
        // surface above z = T (flattening thickens D a little)
        let cap = t.params.cap;
        let expect =
            cap.cavity_volume() + std::f64::consts::PI * cap.radius.powi(2) * cap.thickness;
        let d_upper: f64 = t
            .problem
            .mesh
            .curve(double_names::UPPER)
            .iter()
            .map(|seg| {
                let x = seg.map(|n| t.problem.mesh.nodes[n]);
                crate::cavity::segment_volume(&x).volume
            })
            .sum();
        assert!(d_upper > 0.0 && d_upper < 0.1 * expect, "{d_upper}");
        assert!(
            (v1 - (expect - d_upper)).abs() < 1e-3 * expect,
            "{v1} vs {expect}"
        );
        // the flat state is an equilibrium, and the mirror of a state has
        // the same energy
        let pr = t.problem.clone().with_pressure_control();
        let ev = pr.evaluate(s, 0.0, false).unwrap();
        assert!(pr.residual_norm(&ev.residual) < 1e-9);
        let b = t.double.bent_guess(0.5);
        let st = t.with_double_state(&b, None);
        let e1 = pr.evaluate(&st, 0.0, false).unwrap().energy;
        let e2 = pr.evaluate(&t.mirror(&st), 0.0, false).unwrap().energy;
        assert!((e1 - e2).abs() < 1e-9 * e1.abs(), "{e1} vs {e2}");
        assert!(t.penetration(s, 0.0).is_none());
    }

    #[test]
    fn bad_input_is_refused() {
        let mut p = coarse();
        p.prefill[1] = -1e-6;
        assert!(TunableShell::new(p).is_err());
        let mut p = coarse();
        p.cap_shear_modulus = 0.0;
        assert!(TunableShell::new(p).is_err());
        let mut p = coarse();
        p.cap.radius = 20e-3;
        assert!(TunableShell::new(p).is_err());
    }
}
