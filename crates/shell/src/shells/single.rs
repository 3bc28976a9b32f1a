//! The single shell (spec 1.1) under volume control (spec 3): mesh from
//! [`crate::mesh::shell::single_shell`], incompressible neo-Hookean
//! material, rim support from [`RimSupport`].
//!
//! Pole displacement `u_pole` = area mean of the vertical displacement
//! over the [`names::POLE_CAP`] patch of the inner surface (inner nodes with
//! `r <= T`, weights `int N_a dA / A`), the robust choice of spec 3. Under
//! pole control its conjugate force is a uniform traction on that patch.
//! (An equal-weight node mean would put a point force on the axis node:
//! in 3D a point load, which pulls that node out as a spike until the
//! element at the pole inverts.)

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::assembly::{Problem, State};
use crate::constraints::RimSupport;
use crate::continuation::pole::{trace_displacement_controlled, DisplacementControlParams};
use crate::continuation::volume::{solve_volume_controlled_observed, VolumeControlParams};
use crate::error::ShellError;
use crate::material::NeoHookean;
use crate::mesh::shell::{names, single_shell_on, ShellMeshParams};
use crate::profile::{InnerCurve, MeridianTable, ShellProfile};
use crate::stability::{state_stability, Stability};

/// Geometry, material, mesh and support of one single shell (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SingleShellParams {
    /// Meridian profile (m).
    pub profile: ShellProfile,
    /// Shear modulus `mu` (Pa; default 83 kPa, Elite Double 8).
    pub shear_modulus: f64,
    /// Mesh.
    pub mesh: ShellMeshParams,
    /// Rim support (default clamped rim).
    pub support: RimSupport,
}

impl Default for SingleShellParams {
    fn default() -> Self {
        Self {
            profile: ShellProfile::fabricated(),
            shear_modulus: 83e3,
            mesh: ShellMeshParams::default(),
            support: RimSupport::default(),
        }
    }
}

impl SingleShellParams {
    /// The material of the shell (the neo-Hookean law with the default
    /// dilatation penalty).
    pub fn material(&self) -> NeoHookean {
        NeoHookean::new(self.shear_modulus)
    }
}

/// A set-up single shell.
#[derive(Debug, Clone)]
pub struct SingleShell {
    /// What it was built from.
    pub params: SingleShellParams,
    /// The dome's inner meridian when the user gave one
    /// ([`Self::with_meridian`]); `None`: the cubic of `params.profile`.
    pub meridian: Option<Arc<MeridianTable>>,
    /// The volume-controlled problem.
    pub problem: Problem<NeoHookean>,
}

/// One converged point of a single-shell path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SingleShellPoint {
    /// Cavity volume change `dV` (m^3).
    pub volume_change: f64,
    /// Cavity pressure `p` (Pa).
    pub pressure: f64,
    /// Mean vertical displacement of the pole cap (m).
    pub pole_displacement: f64,
    /// Strain energy `U` (J).
    pub energy: f64,
    /// Newton iterations of this point.
    pub newton_iterations: usize,
}

/// A traced path with the boundary condition it used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SingleShellPath {
    /// Rim support used.
    pub support: RimSupport,
    /// Unknowns of the problem.
    pub unknowns: usize,
    /// The points, starting with the undeformed state.
    pub points: Vec<SingleShellPoint>,
}

/// One converged point of a pole-controlled path (no cavity pressure).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoleControlPoint {
    /// Prescribed mean vertical displacement `w` of the pole cap (m).
    pub pole_displacement: f64,
    /// Total vertical force on the pole cap (N, upward positive; the
    /// multiplier of the pole constraint).
    pub pole_force: f64,
    /// Strain energy `U` (J).
    pub energy: f64,
    /// Cavity volume change `dV` (m^3).
    pub volume_change: f64,
    /// Newton iterations of this point.
    pub newton_iterations: usize,
    /// Inertia counts, if requested ([`crate::stability`]): `controlled` =
    /// pole held, `free` = pole force held fixed (dead load).
    pub stability: Option<Stability>,
}

/// A pole-controlled path with the boundary condition it used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SingleShellPolePath {
    /// Rim support used.
    pub support: RimSupport,
    /// Unknowns of the problem.
    pub unknowns: usize,
    /// Nodes of the pole cap.
    pub pole_cap_nodes: usize,
    /// The points, starting with the undeformed state.
    pub points: Vec<PoleControlPoint>,
    /// Why the trace ended early (`None`: reached the requested end).
    pub stopped: Option<String>,
}

impl SingleShell {
    /// The problem under pole-cap displacement control (area mean of
    /// `u_z` over the [`names::POLE_CAP`] patch of the inner surface, no
    /// cavity pressure).
    pub fn pole_problem(&self) -> Result<Problem<NeoHookean>, ShellError> {
        self.problem.clone().with_surface_mean_displacement_control(
            names::POLE_CAP,
            names::CAVITY,
            1,
        )
    }

    /// Pole-controlled path from the undeformed state (`w = 0`) to
    /// `w_end` (m), with the inertia of every point if `with_stability`
    /// (dense eigenvalues: seconds per point on the default mesh).
    pub fn trace_pole(
        &self,
        w_end: f64,
        params: &DisplacementControlParams,
        with_stability: bool,
    ) -> Result<SingleShellPolePath, ShellError> {
        let problem = self.pole_problem()?;
        let start = problem.reference_state();
        let v0 = problem.cavity_volume(&start);
        let path = trace_displacement_controlled(&problem, &start, 0.0, w_end, params)?;
        let mut points = Vec::with_capacity(path.points.len());
        for (pt, st) in path.points.iter().zip(&path.states) {
            let stability = if with_stability {
                Some(state_stability(&problem, st, pt.displacement)?)
            } else {
                None
            };
            points.push(PoleControlPoint {
                pole_displacement: pt.displacement,
                pole_force: pt.force,
                energy: pt.energy,
                volume_change: pt.volume - v0,
                newton_iterations: pt.newton.iterations,
                stability,
            });
        }
        Ok(SingleShellPolePath {
            support: self.params.support,
            unknowns: problem.unknowns(),
            pole_cap_nodes: self.problem.mesh.node_set(names::POLE_CAP).len(),
            points,
            stopped: path.stopped.map(|e| e.to_string()),
        })
    }

    /// The mirrored initial guess of the inverted state (spec 3: a direct
    /// route to the inverted branch): the mid-surface of the band,
    /// `m(r) = (r, h(r)) + T/2 n(r)`, is mirrored about the rim's
    /// mid-plane `z = T/2`, and every node is put back at its distance
    /// through the thickness along the normal of the mirrored mid-surface
    /// on its +z side (the cavity side stays the inner surface, the
    /// thickness is kept, the flat rim does not move). Element pressures
    /// at the reference value.
    pub fn inverted_guess(&self) -> State {
        let mesh = &self.problem.mesh;
        let profile = &self.params.profile;
        let nj = 2 * self.params.mesh.n_through + 1;
        let t_full = profile.thickness;
        let mut state = self.problem.reference_state();
        for (n, x) in mesh.nodes.iter().enumerate() {
            let (i, j) = (n / nj, n % nj);
            let r = mesh.nodes[nj * i][0];
            if r >= profile.radius {
                continue;
            }
            let frac = j as f64 / (nj - 1) as f64;
            let h = self.inner_curve().height(r);
            let d = self.inner_curve().slope(r);
            let s = (1.0 + d * d).sqrt();
            // mid-surface point and its mirror about z = T/2
            let mid = [r - 0.5 * t_full * d / s, h + 0.5 * t_full / s];
            let mirrored = [mid[0], t_full - mid[1]];
            // +z normal of the mirrored mid-surface: (h', 1) / s
            let off = (frac - 0.5) * t_full;
            let target = [mirrored[0] + off * d / s, mirrored[1] + off / s];
            state.displacement[n] = [target[0] - x[0], target[1] - x[1]];
        }
        state
    }

    /// Builds mesh and problem.
    pub fn new(params: SingleShellParams) -> Result<Self, ShellError> {
        Self::build(params, None)
    }

    /// A single shell whose dome follows a user's meridian: `params.profile`'s
    /// `R` and `H` are replaced by the meridian's foot radius and pole
    /// height; its `T` and `S` are kept.
    pub fn with_meridian(
        mut params: SingleShellParams,
        meridian: Arc<MeridianTable>,
    ) -> Result<Self, ShellError> {
        params.profile.radius = meridian.foot_radius();
        params.profile.height = meridian.pole_height();
        Self::build(params, Some(meridian))
    }

    /// The same shell (same dome) with other parameters: `params.profile`'s
    /// `R` and `H` are the meridian's when there is one.
    pub fn rebuilt(&self, params: SingleShellParams) -> Result<Self, ShellError> {
        match &self.meridian {
            Some(m) => Self::with_meridian(params, m.clone()),
            None => Self::new(params),
        }
    }

    fn build(
        params: SingleShellParams,
        meridian: Option<Arc<MeridianTable>>,
    ) -> Result<Self, ShellError> {
        if !(params.shear_modulus.is_finite() && params.shear_modulus > 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "shear modulus mu = {} must be positive",
                params.shear_modulus
            )));
        }
        let mut mesh = single_shell_on(&params.profile, meridian.as_deref(), &params.mesh)?;
        params
            .support
            .add_node_sets(&mut mesh, params.profile.radius, params.profile.rim);
        let mut problem = Problem::new(
            mesh,
            params.material(),
            &params.support.fixed(),
            params.support.cavity_curve(),
        )?;
        if let Some((set, curve)) = params.support.base_contact() {
            problem = problem.with_base_contact(
                set,
                curve,
                RimSupport::base_stiffness(params.shear_modulus, params.profile.thickness),
            )?;
        }
        for (set, curve, plates) in params
            .support
            .plates(params.profile.radius, params.profile.thickness)
        {
            problem = problem.with_plate_contact(
                set,
                curve,
                plates,
                RimSupport::plate_stiffness(params.shear_modulus, params.profile.thickness),
            )?;
        }
        Ok(Self {
            params,
            meridian,
            problem,
        })
    }

    /// The largest wall thickness the dome admits: the smallest radius of
    /// curvature on its concave side (`R^2/(6H)` for the cubic).
    pub fn thickness_limit(&self) -> f64 {
        match &self.meridian {
            Some(m) => m
                .smallest_concave_radius()
                .map_or(self.params.profile.foot_curvature_radius(), |(rho, _)| rho),
            None => self.params.profile.foot_curvature_radius(),
        }
    }

    /// The inner curve of the dome (the user's meridian or the cubic).
    pub fn inner_curve(&self) -> &dyn InnerCurve {
        match &self.meridian {
            Some(m) => m.as_ref(),
            None => &self.params.profile,
        }
    }

    /// Pole displacement: area mean of `u_z` over the pole cap (as
    /// [`Self::pole_problem`] controls it); the node mean if the cap
    /// holds no whole segment of the inner surface.
    pub fn pole_displacement(&self, state: &State) -> f64 {
        match self.pole_problem() {
            Ok(p) => p.controlled_value(state),
            Err(_) => {
                let cap = self.problem.mesh.node_set(names::POLE_CAP);
                cap.iter().map(|&n| state.displacement[n][1]).sum::<f64>() / cap.len().max(1) as f64
            }
        }
    }

    /// How deep `state` lies inside the clamping plates of a clamped rim
    /// (m; 0 if nowhere, or for the other supports): the largest distance
    /// of an inner or outer surface node at `r > R` below `z = 0` or above
    /// `z = T` to the plate's faces. With [`RimSupport::ClampedRim`] nothing
    /// keeps the dome out of them; [`RimSupport::ClampedRimPlates`] does.
    pub fn plate_overlap(&self, state: &State) -> f64 {
        if self.params.support != RimSupport::ClampedRim {
            return 0.0;
        }
        let (big_r, t) = (self.params.profile.radius, self.params.profile.thickness);
        let mesh = &self.problem.mesh;
        let mut deepest: f64 = 0.0;
        for set in [names::INNER, names::OUTER] {
            for &n in mesh.node_set(set) {
                let (r, z) = (
                    mesh.nodes[n][0] + state.displacement[n][0],
                    mesh.nodes[n][1] + state.displacement[n][1],
                );
                let into = if z < 0.0 { -z } else { z - t };
                if r > big_r && into > 0.0 {
                    deepest = deepest.max((r - big_r).min(into));
                }
            }
        }
        deepest
    }

    /// Volume-controlled path through `volume_changes` (m^3) from the
    /// undeformed state; the undeformed state is the first point.
    pub fn trace_volume(
        &self,
        volume_changes: &[f64],
        params: &VolumeControlParams,
    ) -> Result<SingleShellPath, ShellError> {
        let mut points = vec![SingleShellPoint {
            volume_change: 0.0,
            pressure: 0.0,
            pole_displacement: 0.0,
            energy: 0.0,
            newton_iterations: 0,
        }];
        let mut poles = Vec::with_capacity(volume_changes.len());
        let (path, _) =
            solve_volume_controlled_observed(&self.problem, volume_changes, params, |s| {
                poles.push(self.pole_displacement(s))
            })?;
        for (pt, &pole) in path.iter().zip(&poles) {
            points.push(SingleShellPoint {
                volume_change: pt.volume_change,
                pressure: pt.pressure,
                pole_displacement: pole,
                energy: pt.energy,
                newton_iterations: pt.newton.iterations,
            });
        }
        Ok(SingleShellPath {
            support: self.params.support,
            unknowns: self.problem.unknowns(),
            points,
        })
    }
}
