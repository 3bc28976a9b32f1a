//! Global residual and tangent of the volume-controlled problem.
//!
//! Unknowns `x = (u_free, p_e, P)`: free nodal displacements, the element
//! pressures (3 per element, [`crate::element::q9p1`]) and the cavity
//! pressure `P`. Lagrangian (spec section 3, follower pressure work `P dV`):
//!
//! `L(u, p, P) = sum_e E_e(u, p_e) - P (V(u) - V*)`,
//!
//! with `V` the volume enclosed by the cavity curve ([`crate::cavity`]) and
//! `V*` the prescribed volume. Residual `G = dL/dx`, tangent `K = d^2L/dx^2`
//! (symmetric, indefinite saddle point):
//!
//! `G = (dE/du - P dV/du, dE/dp, -(V - V*))`,
//! `K = [[K_uu - P d^2V/du^2, K_up, -dV/du], [K_pu, 0, 0], [-dV/du^T, 0, 0]]`.
//!
//! Other controls ([`Control`]): a prescribed weighted mean displacement
//! (multiplier = the force on the node set, no cavity load), or a
//! prescribed cavity pressure (volume free; the multiplier pinned).
//!
//! Bodies of several rubbers scale each element's energy
//! ([`Problem::with_element_scales`]); sealed cavities of trapped air and
//! injected water add the air's energy to `E` ([`SealedCavity`]).

use faer::Mat;

use crate::cavity::segment_volume;
use crate::contact::plate::{PlateContact, PlateEdge};
use crate::contact::SurfaceContact;
use crate::element::q9p1::{self, DISPLACEMENT_DOFS, PRESSURE_DOFS};
use crate::element::quadrature::gauss3;
use crate::element::shape::lagrange2;
use crate::error::ShellError;
use crate::material::Material;
use crate::mesh::Mesh;

/// What the last unknown (the multiplier) of a [`Problem`] controls.
#[derive(Debug, Clone, PartialEq)]
pub enum Control {
    /// Prescribed cavity volume `V(u) = V*`; the multiplier is the cavity
    /// pressure `P` (default).
    Volume,
    /// Prescribed weighted mean displacement component
    /// `C(u) = sum_a c_a u_(a, component) = w` (`sum_a c_a = 1`) with no
    /// cavity load (`P = 0`). Lagrangian `L = E - F (C(u) - w)`: the
    /// multiplier `F` is the total force (full revolution, along
    /// `component`) applied to the node set, node `a` carrying `c_a F`.
    /// Equal weights ([`Problem::with_mean_displacement_control`]) put a
    /// point force on a node on the axis; surface weights
    /// ([`Problem::with_surface_mean_displacement_control`]) make `C` the
    /// area mean of `u` over a surface patch and `F` a uniform traction on it.
    MeanDisplacement {
        /// Node indices.
        nodes: Vec<usize>,
        /// Weights `c_a` of the nodes (summing to one).
        weights: Vec<f64>,
        /// Displacement component (0 = r, 1 = z).
        component: usize,
    },
    /// Prescribed cavity pressure `P = P*` (the `target` of
    /// [`Problem::evaluate`]), a dead follower load with no volume
    /// constraint: the last unknown is pinned to `P*` (residual `P - P*`,
    /// unit diagonal, no coupling), so the system stays symmetric and the
    /// displacement rows see `P*` itself. `P* = 0` is the unloaded shell,
    /// whose equilibria are the stationary points of the strain energy.
    Pressure,
}

/// One unknown of a [`Problem`] ([`Problem::locate`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unknown {
    /// Component (0 = r, 1 = z) of a node's displacement.
    Displacement {
        /// Node index.
        node: usize,
        /// Component.
        component: usize,
    },
    /// A pressure coefficient of an element.
    ElementPressure {
        /// Element index.
        element: usize,
    },
    /// The gauge pressure of [`GasChamber`] `k`.
    Chamber(usize),
    /// The control's multiplier.
    Control,
}

/// Displacements, element pressures and cavity pressure.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Nodal displacements `(u_r, u_z)` of every node (constrained ones included).
    pub displacement: Vec<[f64; 2]>,
    /// Element pressure coefficients `(p_0, p_1, p_2)`.
    pub element_pressure: Vec<[f64; 3]>,
    /// Multiplier of the control constraint ([`Control`]): the cavity
    /// pressure `P` under volume control, the force `F` on the controlled
    /// node set under [`Control::MeanDisplacement`] (the cavity pressure is
    /// then zero).
    pub cavity_pressure: f64,
    /// Gauge pressure of each [`GasChamber`] (empty without chambers).
    pub chamber_pressure: Vec<f64>,
}

/// Global tangent as coordinate triplets `(row, column, value)`, duplicates
/// summed. The assembly emits the same index sequence at every evaluation of
/// a problem (values may be zero), so a sparse pattern and its symbolic
/// factorisation can be reused ([`crate::solver::linear`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Tangent {
    /// Number of rows and columns.
    pub size: usize,
    /// Row indices.
    pub rows: Vec<usize>,
    /// Column indices.
    pub cols: Vec<usize>,
    /// Values.
    pub values: Vec<f64>,
}

impl Tangent {
    fn with_capacity(size: usize, capacity: usize) -> Self {
        Self {
            size,
            rows: Vec::with_capacity(capacity),
            cols: Vec::with_capacity(capacity),
            values: Vec::with_capacity(capacity),
        }
    }

    pub(crate) fn push(&mut self, i: usize, j: usize, v: f64) {
        self.rows.push(i);
        self.cols.push(j);
        self.values.push(v);
    }

    /// Dense copy (duplicates summed).
    pub fn to_dense(&self) -> Mat<f64> {
        let mut k = Mat::<f64>::zeros(self.size, self.size);
        for ((&i, &j), &v) in self.rows.iter().zip(&self.cols).zip(&self.values) {
            k[(i, j)] += v;
        }
        k
    }
}

/// Result of one global evaluation.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Elastic energy `sum_e E_e` (at `J = 1` the strain energy).
    pub energy: f64,
    /// Current enclosed cavity volume `V(u)`.
    pub volume: f64,
    /// `G` in the unknown ordering.
    pub residual: Vec<f64>,
    /// `K`, when requested.
    pub tangent: Option<Tangent>,
}

/// An axisymmetric volume-controlled problem: mesh, material, constraints, cavity.
#[derive(Debug, Clone)]
pub struct Problem<M> {
    /// The mesh.
    pub mesh: Mesh,
    /// The material of every element.
    pub material: M,
    /// Name of the mesh curve bounding the cavity.
    pub cavity_curve: String,
    /// Equation number of each nodal dof (`2 node + component`), `None` if fixed.
    dof_map: Vec<Option<usize>>,
    n_free: usize,
    control: Control,
    base_contact: Option<BaseContact>,
    /// Factor on each element's energy (its shear modulus over the
    /// material's; `None`: all 1).
    element_scale: Option<Vec<f64>>,
    sealed: Vec<SealedCavity>,
    chambers: Vec<GasChamber>,
    contacts: Vec<SurfaceContact>,
    plates: Vec<PlateContact>,
    /// Dead cavity pressure under [`Control::MeanDisplacement`]
    /// ([`Problem::with_cavity_load`]; 0: none).
    cavity_load: f64,
}

/// A closed volume of air bounded by mesh faces, its gauge pressure an
/// unknown (the tubes of the FE array; [`Problem::with_gas_chamber`]).
///
/// Its volume is `V(u) = offset + sum_c sign_c V_c(u)` over mesh curves
/// ([`crate::cavity`]); the air held `V0` at `p_atm` (Boyle, crate
/// `gas`). Mixed form: the Lagrangian gains `-pi (V(u) - V0) + Psi(pi)`
/// with the complementary energy `Psi` of [`gas::complementary`], so
/// `dL/dpi = -(V(u) - V_air(pi))` states Boyle's law, the faces carry the
/// follower load `-pi dV/du`, and the tangent stays sparse: the chamber's
/// row couples only the nodes of its faces (`-dV/du`), and its diagonal is
/// `Psi''(pi) < 0`. Chambers that share a shell couple neighbouring
/// shells through that shell's stiffness.
#[derive(Debug, Clone, PartialEq)]
pub struct GasChamber {
    /// Name in messages.
    pub name: String,
    /// `(curve, sign)` pairs of the boundary.
    pub faces: Vec<(String, f64)>,
    /// Constant part of the volume (m^3).
    pub offset: f64,
    /// Volume `V0` of the air at `p_atm` (m^3, > 0).
    pub air_volume: f64,
    /// Atmospheric pressure `p_atm` (Pa, > 0).
    pub atmospheric_pressure: f64,
}

/// A sealed cavity holding trapped air and injected water (the cavities of
/// a tunable shell, spec 1.3; [`Problem::with_sealed_cavity`]).
///
/// Its volume is `V(u) = offset + sum_c sign_c V_c(u)` over mesh curves
/// ([`crate::cavity`]). The air, `A0` at atmospheric pressure `p_atm` when
/// the cavity was sealed, is compressed isothermally (Boyle) by the water
/// `W` injected afterwards: its volume is `a = V - W`, its gauge pressure
/// `p = p_atm (A0 / a - 1)`, and it stores the energy
/// `E_gas(a) = p_atm ((a - A0) - A0 ln(a / A0))` (`dE_gas/da = -p`,
/// convex, zero at `a = A0`). The water is incompressible. `E_gas` adds
/// to the strain energy, so no unknown is added: residual
/// `dE_gas/da dV/du`, tangent `E_gas'' dV dV^T + E_gas' d^2V` (a dense
/// block over the cavity's boundary nodes).
#[derive(Debug, Clone, PartialEq)]
pub struct SealedCavity {
    /// Name in messages.
    pub name: String,
    /// `(curve, sign)` pairs of the boundary.
    pub curves: Vec<(String, f64)>,
    /// Constant part of the volume (fixed boundary pieces; m^3).
    pub offset: f64,
    /// Air volume `A0` at sealing (m^3, > 0).
    pub air_volume: f64,
    /// Water `W` injected after sealing (m^3, >= 0).
    pub water_volume: f64,
    /// Atmospheric pressure `p_atm` (Pa, > 0).
    pub atmospheric_pressure: f64,
}

impl SealedCavity {
    /// `(E_gas, dE_gas/da, d^2E_gas/da^2)` at the cavity volume `v`;
    /// fails when the air is gone (`a <= 0`).
    pub fn gas_energy(&self, v: f64) -> Result<(f64, f64, f64), ShellError> {
        let a = v - self.water_volume;
        let a0 = self.air_volume;
        let pa = self.atmospheric_pressure;
        if a.is_nan() || a <= 0.0 {
            return Err(ShellError::InvalidInput(format!(
                "sealed cavity {}: volume {:.4e} m^3 leaves no room for its air \
                 ({:.4e} m^3 of water)",
                self.name, v, self.water_volume
            )));
        }
        Ok((
            gas::energy(pa, a0, a),
            -gas::gauge_pressure(pa, a0, a),
            gas::stiffness(pa, a0, a),
        ))
    }

    /// Gauge pressure of the air at the cavity volume `v` (Pa).
    pub fn pressure(&self, v: f64) -> f64 {
        gas::gauge_pressure(
            self.atmospheric_pressure,
            self.air_volume,
            v - self.water_volume,
        )
    }
}

/// Nodes kept above the rigid base `z = 0` by a penalty
/// ([`Problem::with_base_contact`]).
#[derive(Debug, Clone, PartialEq)]
pub struct BaseContact {
    /// The nodes.
    pub nodes: Vec<usize>,
    /// Their tributary areas (m^2).
    pub weights: Vec<f64>,
    /// Penalty `k` (Pa/m): contact pressure per unit penetration.
    pub stiffness: f64,
}

impl<M: Material> Problem<M> {
    /// Sets up the problem. `fixed` lists `(node set, component)` pairs held
    /// at zero displacement (component 0 = r, 1 = z); the axis set must
    /// appear with component 0 (`u_r = 0` on `R = 0`).
    pub fn new(
        mesh: Mesh,
        material: M,
        fixed: &[(&str, usize)],
        cavity_curve: &str,
    ) -> Result<Self, ShellError> {
        let mut is_fixed = vec![false; 2 * mesh.nodes.len()];
        for &(set, comp) in fixed {
            if comp > 1 || !mesh.node_sets.contains_key(set) {
                return Err(ShellError::InvalidInput(format!(
                    "constraint on unknown node set {set:?} or component {comp}"
                )));
            }
            for &n in mesh.node_set(set) {
                is_fixed[2 * n + comp] = true;
            }
        }
        for (n, x) in mesh.nodes.iter().enumerate() {
            if x[0] == 0.0 && !is_fixed[2 * n] {
                return Err(ShellError::InvalidInput(format!(
                    "node {n} lies on the axis but u_r is not fixed there"
                )));
            }
        }
        if mesh.curve(cavity_curve).is_empty() {
            return Err(ShellError::InvalidInput(format!(
                "cavity curve {cavity_curve:?} is missing or empty"
            )));
        }
        let mut n_free = 0;
        let dof_map = is_fixed
            .iter()
            .map(|&f| {
                (!f).then(|| {
                    n_free += 1;
                    n_free - 1
                })
            })
            .collect();
        Ok(Self {
            mesh,
            material,
            cavity_curve: cavity_curve.to_string(),
            dof_map,
            n_free,
            control: Control::Volume,
            base_contact: None,
            element_scale: None,
            sealed: Vec::new(),
            chambers: Vec::new(),
            contacts: Vec::new(),
            plates: Vec::new(),
            cavity_load: 0.0,
        })
    }

    /// The same problem under [`Control::MeanDisplacement`] of `component`
    /// over the node set `set` (no cavity load). Fails if the set is
    /// unknown or has no free dof of that component.
    pub fn with_mean_displacement_control(
        mut self,
        set: &str,
        component: usize,
    ) -> Result<Self, ShellError> {
        if component > 1 || !self.mesh.node_sets.contains_key(set) {
            return Err(ShellError::InvalidInput(format!(
                "displacement control on unknown node set {set:?} or component {component}"
            )));
        }
        let nodes = self.mesh.node_set(set).to_vec();
        if !nodes
            .iter()
            .any(|&n| self.dof_map[2 * n + component].is_some())
        {
            return Err(ShellError::InvalidInput(format!(
                "node set {set:?} has no free dof of component {component} to control"
            )));
        }
        let weights = vec![1.0 / nodes.len() as f64; nodes.len()];
        self.control = Control::MeanDisplacement {
            nodes,
            weights,
            component,
        };
        Ok(self)
    }

    /// The same problem under [`Control::MeanDisplacement`] of `component`
    /// with the consistent surface weights `c_a = int N_a dA / A` of the
    /// reference surface patch formed by the segments of the mesh curve
    /// `curve` whose three nodes all lie in the node set `set`
    /// (`dA = 2 pi r ds`): `C` is the area mean of the displacement over
    /// the patch and the multiplier `F` a uniform traction on it (a node on
    /// the axis has zero tributary area, so no point force acts there).
    /// Nodes of `set` outside those segments get weight zero. Fails if the
    /// set or curve is unknown, no segment lies in the set, or the patch
    /// has no free dof of that component.
    pub fn with_surface_mean_displacement_control(
        mut self,
        set: &str,
        curve: &str,
        component: usize,
    ) -> Result<Self, ShellError> {
        if component > 1 || !self.mesh.node_sets.contains_key(set) {
            return Err(ShellError::InvalidInput(format!(
                "displacement control on unknown node set {set:?} or component {component}"
            )));
        }
        let (nodes, mut weights, area) = self.surface_weights(set, curve)?;
        for c in &mut weights {
            *c /= area;
        }
        if !nodes
            .iter()
            .zip(&weights)
            .any(|(&n, &c)| c != 0.0 && self.dof_map[2 * n + component].is_some())
        {
            return Err(ShellError::InvalidInput(format!(
                "surface patch of {set:?} has no free dof of component {component} to control"
            )));
        }
        self.control = Control::MeanDisplacement {
            nodes,
            weights,
            component,
        };
        Ok(self)
    }

    /// Tributary areas `int N_a dA` (`dA = 2 pi r ds` on the reference) of
    /// the nodes of `set` over the segments of the mesh curve `curve` whose
    /// three nodes all lie in `set`, and the patch area. Fails if the set is
    /// unknown or no segment lies in it.
    fn surface_weights(
        &self,
        set: &str,
        curve: &str,
    ) -> Result<(Vec<usize>, Vec<f64>, f64), ShellError> {
        if !self.mesh.node_sets.contains_key(set) {
            return Err(ShellError::InvalidInput(format!(
                "unknown node set {set:?}"
            )));
        }
        let nodes = self.mesh.node_set(set).to_vec();
        let mut weights = vec![0.0; nodes.len()];
        let mut area = 0.0;
        for seg in self.mesh.curve(curve) {
            let local: Option<Vec<usize>> = seg
                .iter()
                .map(|n| nodes.iter().position(|m| m == n))
                .collect();
            let Some(local) = local else { continue };
            let (nodal, a) = self.segment_areas(seg);
            area += a;
            for k in 0..3 {
                weights[local[k]] += nodal[k];
            }
        }
        if !(area.is_finite() && area > 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "no segment of curve {curve:?} lies in node set {set:?}"
            )));
        }
        Ok((nodes, weights, area))
    }

    /// The same problem under [`Control::MeanDisplacement`] of `component`
    /// with the weights of the exact cap `r <= radius` of the reference
    /// surface along the mesh curve `curve` ([`Self::cap_weights`]): `C` is
    /// the area mean of the displacement over a cap of that radius, and the
    /// multiplier a uniform traction on it, wherever the element boundaries
    /// fall (the node-set patch of
    /// [`Self::with_surface_mean_displacement_control`] ends at the last
    /// element boundary inside the radius, so it changes with the mesh).
    pub fn with_cap_mean_displacement_control(
        mut self,
        curve: &str,
        radius: f64,
        component: usize,
    ) -> Result<Self, ShellError> {
        if component > 1 {
            return Err(ShellError::InvalidInput(format!(
                "displacement control of unknown component {component}"
            )));
        }
        let (nodes, weights) = self.cap_weights(curve, radius)?;
        if !nodes
            .iter()
            .any(|&n| self.dof_map[2 * n + component].is_some())
        {
            return Err(ShellError::InvalidInput(format!(
                "the cap r <= {radius} m of {curve:?} has no free dof of component {component}"
            )));
        }
        self.control = Control::MeanDisplacement {
            nodes,
            weights,
            component,
        };
        Ok(self)
    }

    /// The consistent weights `c_a = int_cap N_a dA / A_cap` of the cap
    /// `r <= radius` (reference coordinates, `dA = 2 pi r ds`) of the mesh
    /// curve `curve`: segments inside the cap count whole, the segment the
    /// cap's edge crosses counts up to the crossing (the root of its
    /// quadratic `r(s) = radius`). The nodes are those with nonzero weight.
    /// Fails if the curve is missing, the radius is not positive or no part
    /// of the curve lies within it.
    pub fn cap_weights(
        &self,
        curve: &str,
        radius: f64,
    ) -> Result<(Vec<usize>, Vec<f64>), ShellError> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "cap radius {radius} m must be positive"
            )));
        }
        let segs = self.mesh.curve(curve);
        if segs.is_empty() {
            return Err(ShellError::InvalidInput(format!(
                "curve {curve:?} is missing or empty"
            )));
        }
        let mut acc: std::collections::BTreeMap<usize, f64> = Default::default();
        let mut area = 0.0;
        for seg in segs {
            let r = seg.map(|n| self.mesh.nodes[n][0]);
            // r(s) = c0 + c1 s + c2 s^2 through (-1, r0), (0, r1), (1, r2)
            let (c0, c1, c2) = (r[1], 0.5 * (r[2] - r[0]), 0.5 * (r[0] + r[2]) - r[1]);
            let mut cuts = vec![-1.0, 1.0];
            let d = c0 - radius;
            if c2.abs() < 1e-14 * (c1.abs() + c0.abs()) {
                if c1 != 0.0 {
                    cuts.push(-d / c1);
                }
            } else {
                let disc = c1 * c1 - 4.0 * c2 * d;
                if disc >= 0.0 {
                    let q = -0.5 * (c1 + c1.signum() * disc.sqrt());
                    cuts.push(q / c2);
                    if q != 0.0 {
                        cuts.push(d / q);
                    }
                }
            }
            cuts.retain(|s| (-1.0..=1.0).contains(s));
            cuts.sort_by(f64::total_cmp);
            for w in cuts.windows(2) {
                let (s0, s1) = (w[0], w[1]);
                let m = 0.5 * (s0 + s1);
                if s1 - s0 < 1e-12 || c0 + c1 * m + c2 * m * m > radius {
                    continue;
                }
                let (nodal, a) = self.segment_areas_on(seg, s0, s1);
                area += a;
                for k in 0..3 {
                    *acc.entry(seg[k]).or_insert(0.0) += nodal[k];
                }
            }
        }
        if !(area.is_finite() && area > 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "no part of curve {curve:?} lies within r <= {radius} m"
            )));
        }
        let (nodes, weights) = acc
            .into_iter()
            .filter(|&(_, w)| w != 0.0)
            .map(|(n, w)| (n, w / area))
            .unzip();
        Ok((nodes, weights))
    }

    /// The same problem with the nodes of `set` kept above the rigid plane
    /// `z = 0` (frictionless, unilateral) by a penalty: the energy
    /// `k/2 sum_a A_a min(z_a, 0)^2` with `A_a` the nodes' tributary areas
    /// over the segments of `curve` in `set` (so `k min(z, 0)` is the contact
    /// pressure, in Pa) and `k = stiffness`.
    pub fn with_base_contact(
        mut self,
        set: &str,
        curve: &str,
        stiffness: f64,
    ) -> Result<Self, ShellError> {
        if !(stiffness.is_finite() && stiffness > 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "base contact stiffness {stiffness} must be positive"
            )));
        }
        let (nodes, weights, _) = self.surface_weights(set, curve)?;
        self.base_contact = Some(BaseContact {
            nodes,
            weights,
            stiffness,
        });
        Ok(self)
    }

    /// The same problem with each element's energy multiplied by its
    /// entry of `scale` (positive): a body of several rubbers, element `e`
    /// having the shear modulus `scale[e] mu` of the material's `mu`. The
    /// element pressures stay in the material's units (the Cauchy pressure
    /// of element `e` is `scale[e] p_e`), so the reference state keeps
    /// `p_e = mu` everywhere.
    pub fn with_element_scales(mut self, scale: Vec<f64>) -> Result<Self, ShellError> {
        if scale.len() != self.mesh.elements.len() {
            return Err(ShellError::InvalidInput(format!(
                "{} element scales for {} elements",
                scale.len(),
                self.mesh.elements.len()
            )));
        }
        if let Some(bad) = scale.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
            return Err(ShellError::InvalidInput(format!(
                "element scale {bad} must be positive"
            )));
        }
        self.element_scale = Some(scale);
        Ok(self)
    }

    /// The factor on element `e`'s energy ([`Self::with_element_scales`]).
    pub fn element_scale(&self, e: usize) -> f64 {
        self.element_scale
            .as_ref()
            .and_then(|s| s.get(e).copied())
            .unwrap_or(1.0)
    }

    /// The same problem with one more [`SealedCavity`]. Fails on an
    /// unknown or empty curve, a non-positive air volume or atmospheric
    /// pressure, or negative water.
    pub fn with_sealed_cavity(mut self, cavity: SealedCavity) -> Result<Self, ShellError> {
        for (c, sign) in &cavity.curves {
            if self.mesh.curve(c).is_empty() || !sign.is_finite() {
                return Err(ShellError::InvalidInput(format!(
                    "sealed cavity {}: curve {c:?} is missing or empty (sign {sign})",
                    cavity.name
                )));
            }
        }
        let ok = cavity.air_volume.is_finite()
            && cavity.air_volume > 0.0
            && cavity.water_volume.is_finite()
            && cavity.water_volume >= 0.0
            && cavity.atmospheric_pressure.is_finite()
            && cavity.atmospheric_pressure > 0.0
            && cavity.offset.is_finite();
        if !ok {
            return Err(ShellError::InvalidInput(format!(
                "sealed cavity {}: air {:e} m^3 and p_atm {:e} Pa must be positive, water {:e} \
                 m^3 not negative",
                cavity.name, cavity.air_volume, cavity.atmospheric_pressure, cavity.water_volume
            )));
        }
        self.sealed.push(cavity);
        Ok(self)
    }

    /// The same problem with one more [`GasChamber`], its pressure the
    /// unknown before the control multiplier. Fails on an unknown or empty
    /// curve or a non-positive air volume or atmospheric pressure.
    pub fn with_gas_chamber(mut self, chamber: GasChamber) -> Result<Self, ShellError> {
        for (c, sign) in &chamber.faces {
            if self.mesh.curve(c).is_empty() || !sign.is_finite() {
                return Err(ShellError::InvalidInput(format!(
                    "gas chamber {}: curve {c:?} is missing or empty (sign {sign})",
                    chamber.name
                )));
            }
        }
        let ok = chamber.air_volume.is_finite()
            && chamber.air_volume > 0.0
            && chamber.atmospheric_pressure.is_finite()
            && chamber.atmospheric_pressure > 0.0
            && chamber.offset.is_finite();
        if !ok {
            return Err(ShellError::InvalidInput(format!(
                "gas chamber {}: air {:e} m^3 and p_atm {:e} Pa must be positive",
                chamber.name, chamber.air_volume, chamber.atmospheric_pressure
            )));
        }
        self.chambers.push(chamber);
        Ok(self)
    }

    /// The gas chambers ([`Self::with_gas_chamber`]).
    pub fn gas_chambers(&self) -> &[GasChamber] {
        &self.chambers
    }

    /// Current volume of the faces of gas chamber `k` (m^3; 0 if there is
    /// none).
    pub fn chamber_volume(&self, k: usize, state: &State) -> f64 {
        self.chambers
            .get(k)
            .map_or(0.0, |c| c.offset + self.curves_volume(&c.faces, state))
    }

    /// `sum_c sign_c V_c(u)` over `(curve, sign)` pairs.
    pub fn curves_volume(&self, curves: &[(String, f64)], state: &State) -> f64 {
        curves
            .iter()
            .map(|(name, sign)| {
                sign * self
                    .mesh
                    .curve(name)
                    .iter()
                    .map(|seg| segment_volume(&self.current(state, seg)).volume)
                    .sum::<f64>()
            })
            .sum()
    }

    /// Equation number of the pressure of gas chamber `k`.
    pub fn chamber_equation(&self, k: usize) -> usize {
        self.n_free + PRESSURE_DOFS * self.mesh.elements.len() + k
    }

    /// The sealed cavities ([`Self::with_sealed_cavity`]).
    pub fn sealed_cavities(&self) -> &[SealedCavity] {
        &self.sealed
    }

    /// Replaces the water of sealed cavity `k` (m^3).
    pub fn set_sealed_water(&mut self, k: usize, water: f64) -> Result<(), ShellError> {
        let n = self.sealed.len();
        let c = self.sealed.get_mut(k).ok_or_else(|| {
            ShellError::InvalidInput(format!("no sealed cavity {k} (there are {n})"))
        })?;
        if !(water.is_finite() && water >= 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "sealed cavity {}: water {water:e} m^3 must not be negative",
                c.name
            )));
        }
        c.water_volume = water;
        Ok(())
    }

    /// Replaces the air (at atmospheric pressure) of sealed cavity `k` (m^3).
    pub fn set_sealed_air(&mut self, k: usize, air: f64) -> Result<(), ShellError> {
        let n = self.sealed.len();
        let c = self.sealed.get_mut(k).ok_or_else(|| {
            ShellError::InvalidInput(format!("no sealed cavity {k} (there are {n})"))
        })?;
        if !(air.is_finite() && air > 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "sealed cavity {}: air {air:e} m^3 must be positive",
                c.name
            )));
        }
        c.air_volume = air;
        Ok(())
    }

    /// Current volume of sealed cavity `k` (m^3; 0 if there is none).
    pub fn sealed_volume(&self, k: usize, state: &State) -> f64 {
        self.sealed
            .get(k)
            .map_or(0.0, |c| c.offset + self.curves_volume(&c.curves, state))
    }

    /// The same problem with the nodes of mesh curve `slave` kept on the
    /// `side` of mesh curve `master` by a frictionless penalty of stiffness
    /// `stiffness` (Pa/m), for penetrations up to `reach` (m), the law
    /// smoothed over a standoff `smoothing` (m; 0 for the plain penalty)
    /// ([`crate::contact`]).
    pub fn with_surface_contact(
        mut self,
        slave: &str,
        master: &str,
        side: f64,
        stiffness: f64,
        reach: f64,
        smoothing: f64,
    ) -> Result<Self, ShellError> {
        if !(stiffness.is_finite() && stiffness > 0.0 && reach.is_finite() && reach > 0.0)
            || side.abs() != 1.0
            || !(smoothing.is_finite() && smoothing >= 0.0)
        {
            return Err(ShellError::InvalidInput(format!(
                "contact of {slave:?} on {master:?}: stiffness {stiffness} and reach {reach} must \
                 be positive, smoothing {smoothing} non-negative and side {side} +-1"
            )));
        }
        let (nodes, weights) = self.curve_weights(slave)?;
        let master_segments = self.mesh.curve(master).to_vec();
        if master_segments.is_empty() {
            return Err(ShellError::InvalidInput(format!(
                "contact master curve {master:?} is missing or empty"
            )));
        }
        self.contacts.push(SurfaceContact {
            nodes,
            weights,
            master: master_segments,
            side,
            stiffness,
            reach,
            smoothing,
        });
        Ok(self)
    }

    /// The same problem without its surface contacts.
    pub fn without_surface_contacts(mut self) -> Self {
        self.contacts.clear();
        self
    }

    /// The surface contacts ([`Self::with_surface_contact`]).
    pub fn surface_contacts(&self) -> &[SurfaceContact] {
        &self.contacts
    }

    /// Tributary areas `int N_a dA` of the three nodes of a reference
    /// segment (`dA = 2 pi r ds`, 3-point Gauss), and its area.
    fn segment_areas(&self, seg: &[usize; 3]) -> ([f64; 3], f64) {
        self.segment_areas_on(seg, -1.0, 1.0)
    }

    /// [`Self::segment_areas`] over the part `s0 <= s <= s1` of the
    /// segment's parent interval.
    fn segment_areas_on(&self, seg: &[usize; 3], s0: f64, s1: f64) -> ([f64; 3], f64) {
        let mut nodal = [0.0; 3];
        let mut area = 0.0;
        let (mid, half) = (0.5 * (s0 + s1), 0.5 * (s1 - s0));
        for (xi, wx) in gauss3() {
            let (s, ws) = (mid + half * xi, half * wx);
            let (n, dn) = lagrange2(s);
            let mut x = [0.0; 2];
            let mut dx = [0.0; 2];
            for a in 0..3 {
                for k in 0..2 {
                    x[k] += n[a] * self.mesh.nodes[seg[a]][k];
                    dx[k] += dn[a] * self.mesh.nodes[seg[a]][k];
                }
            }
            let da = ws * 2.0 * std::f64::consts::PI * x[0] * dx[0].hypot(dx[1]);
            area += da;
            for a in 0..3 {
                nodal[a] += n[a] * da;
            }
        }
        (nodal, area)
    }

    /// Nodes of mesh curve `curve` and their reference tributary areas
    /// `int N_a 2 pi r ds`.
    fn curve_weights(&self, curve: &str) -> Result<(Vec<usize>, Vec<f64>), ShellError> {
        let segs = self.mesh.curve(curve);
        if segs.is_empty() {
            return Err(ShellError::InvalidInput(format!(
                "curve {curve:?} is missing or empty"
            )));
        }
        let mut nodes: Vec<usize> = segs.iter().flatten().copied().collect();
        nodes.sort_unstable();
        nodes.dedup();
        let mut weights = vec![0.0; nodes.len()];
        for seg in segs {
            let (nodal, _) = self.segment_areas(seg);
            for (a, w) in nodal.iter().enumerate() {
                if let Ok(i) = nodes.binary_search(&seg[a]) {
                    weights[i] += w;
                }
            }
        }
        Ok((nodes, weights))
    }

    /// The same problem with the nodes of `set` kept out of the rigid
    /// `plates` (frictionless, [`crate::contact::plate`]) by the penalty
    /// `k/2 sum_a A_a g_a^2`, `A_a` the nodes' tributary areas over the
    /// segments of `curve` in `set`, `k = stiffness` (Pa/m).
    pub fn with_plate_contact(
        mut self,
        set: &str,
        curve: &str,
        plates: Vec<PlateEdge>,
        stiffness: f64,
    ) -> Result<Self, ShellError> {
        if !(stiffness.is_finite() && stiffness > 0.0) {
            return Err(ShellError::InvalidInput(format!(
                "plate contact stiffness {stiffness} must be positive"
            )));
        }
        if let Some(p) = plates
            .iter()
            .find(|p| !(p.fillet.is_finite() && p.fillet > 0.0 && p.side.abs() == 1.0))
        {
            return Err(ShellError::InvalidInput(format!(
                "plate edge {p:?}: the fillet must be positive and the side +1 or -1"
            )));
        }
        let (nodes, weights, _) = self.surface_weights(set, curve)?;
        self.plates.push(PlateContact {
            nodes,
            weights,
            plates,
            stiffness,
        });
        Ok(self)
    }

    /// The plate contacts ([`Self::with_plate_contact`]).
    pub fn plate_contacts(&self) -> &[PlateContact] {
        &self.plates
    }

    /// The deepest penetration of a plate (m; 0 if none or no plates).
    pub fn plate_penetration(&self, state: &State) -> f64 {
        let pos = |n: usize| self.current(state, &[n])[0];
        self.plates
            .iter()
            .map(|c| c.deepest(&pos))
            .fold(0.0, f64::max)
    }

    /// The base contact, if any ([`Self::with_base_contact`]).
    pub fn base_contact(&self) -> Option<&BaseContact> {
        self.base_contact.as_ref()
    }

    /// The largest penetration of the base (m; 0 if none or no contact).
    pub fn base_penetration(&self, state: &State) -> f64 {
        self.base_contact.as_ref().map_or(0.0, |c| {
            c.nodes
                .iter()
                .map(|&n| -(self.mesh.nodes[n][1] + state.displacement[n][1]))
                .fold(0.0, f64::max)
        })
    }

    /// The same problem under volume control.
    pub fn with_volume_control(mut self) -> Self {
        self.control = Control::Volume;
        self
    }

    /// Under [`Control::MeanDisplacement`], a dead cavity pressure `p` (Pa)
    /// besides the prescribed displacement: the cavity curve carries the
    /// follower load `-p dV/du` (residual and tangent as under
    /// [`Control::Pressure`]), the multiplier stays the force on the node
    /// set. A shell whose pole is held while the air on its cavity side
    /// pushes (the tanh-driven shell of an array, issue 20). Ignored under
    /// the other controls, whose last unknown or target is the pressure.
    pub fn with_cavity_load(mut self, pressure: f64) -> Self {
        self.cavity_load = pressure;
        self
    }

    /// The dead cavity pressure of [`Self::with_cavity_load`].
    pub fn cavity_load(&self) -> f64 {
        self.cavity_load
    }

    /// The same problem under [`Control::Pressure`] (prescribed cavity
    /// pressure, volume free).
    pub fn with_pressure_control(mut self) -> Self {
        self.control = Control::Pressure;
        self
    }

    /// The control of the last unknown.
    pub fn control(&self) -> &Control {
        &self.control
    }

    /// Controlled quantity `C(u)` of [`Control::MeanDisplacement`]; under
    /// volume control the cavity volume, under pressure control the
    /// cavity pressure.
    pub fn controlled_value(&self, state: &State) -> f64 {
        match &self.control {
            Control::Volume => self.cavity_volume(state),
            Control::Pressure => state.cavity_pressure,
            Control::MeanDisplacement {
                nodes,
                weights,
                component,
            } => nodes
                .iter()
                .zip(weights)
                .map(|(&n, &c)| c * state.displacement[n][*component])
                .sum::<f64>(),
        }
    }

    /// Equation number of the nodal dof `2 node + component`, `None` if fixed.
    pub fn equation(&self, node: usize, component: usize) -> Option<usize> {
        self.dof_map.get(2 * node + component).copied().flatten()
    }

    /// Number of free displacement dofs.
    pub fn free_displacements(&self) -> usize {
        self.n_free
    }

    /// What unknown `i` is: a nodal displacement, an element pressure, a
    /// chamber's pressure or the control multiplier (`None` past the end).
    pub fn locate(&self, i: usize) -> Option<Unknown> {
        let n_el = PRESSURE_DOFS * self.mesh.elements.len();
        if i < self.n_free {
            let k = self.dof_map.iter().position(|d| *d == Some(i))?;
            Some(Unknown::Displacement {
                node: k / 2,
                component: k % 2,
            })
        } else if i < self.n_free + n_el {
            Some(Unknown::ElementPressure {
                element: (i - self.n_free) / PRESSURE_DOFS,
            })
        } else if i < self.n_free + n_el + self.chambers.len() {
            Some(Unknown::Chamber(i - self.n_free - n_el))
        } else if i + 1 == self.unknowns() {
            Some(Unknown::Control)
        } else {
            None
        }
    }

    /// Total number of unknowns `n_u + 3 n_e + n_chambers + 1`.
    pub fn unknowns(&self) -> usize {
        self.n_free + PRESSURE_DOFS * self.mesh.elements.len() + self.chambers.len() + 1
    }

    /// The undeformed, stress-free state (`p_e = p_0` of the material, `P = 0`).
    pub fn reference_state(&self) -> State {
        State {
            displacement: vec![[0.0; 2]; self.mesh.nodes.len()],
            element_pressure: vec![
                [self.material.reference_pressure(), 0.0, 0.0];
                self.mesh.elements.len()
            ],
            cavity_pressure: 0.0,
            chamber_pressure: vec![0.0; self.chambers.len()],
        }
    }

    /// Free displacements of `state` in the unknown ordering (length
    /// [`Self::free_displacements`]).
    pub fn free_displacement_vector(&self, state: &State) -> Vec<f64> {
        let mut x = vec![0.0; self.n_free];
        for (d, eq) in self.dof_map.iter().enumerate() {
            if let Some(eq) = eq {
                x[*eq] = state.displacement[d / 2][d % 2];
            }
        }
        x
    }

    /// Lumped volume metric of the free displacements: each dof gets its
    /// node's [`Mesh::lumped_volumes`] entry, floored at 1e-3 of the mean
    /// (nodes on the axis carry no volume) so the metric stays definite.
    /// The metric of the gradient flow ([`crate::solver::relax()`]) and of
    /// inverse iteration for modes.
    pub fn lumped_metric(&self) -> Vec<f64> {
        let lumped = self.mesh.lumped_volumes();
        let mut metric = vec![0.0; self.n_free];
        for (d, eq) in self.dof_map.iter().enumerate() {
            if let Some(eq) = eq {
                metric[*eq] = lumped[d / 2];
            }
        }
        let mean = metric.iter().sum::<f64>() / self.n_free.max(1) as f64;
        metric.iter_mut().for_each(|m| *m = m.max(1e-3 * mean));
        metric
    }

    /// Adds `dx` (unknown ordering) times `alpha` to `state`.
    pub fn update(&self, state: &State, dx: &[f64], alpha: f64) -> State {
        let mut s = state.clone();
        for (d, eq) in self.dof_map.iter().enumerate() {
            if let Some(eq) = eq {
                s.displacement[d / 2][d % 2] += alpha * dx[*eq];
            }
        }
        for (e, pe) in s.element_pressure.iter_mut().enumerate() {
            for (q, v) in pe.iter_mut().enumerate() {
                *v += alpha * dx[self.n_free + PRESSURE_DOFS * e + q];
            }
        }
        for (k, p) in s.chamber_pressure.iter_mut().enumerate() {
            *p += alpha * dx[self.chamber_equation(k)];
        }
        s.cavity_pressure += alpha * dx[self.unknowns() - 1];
        s
    }

    /// Current cavity volume `V(u)`.
    pub fn cavity_volume(&self, state: &State) -> f64 {
        self.mesh
            .curve(&self.cavity_curve)
            .iter()
            .map(|seg| segment_volume(&self.current(state, seg)).volume)
            .sum()
    }

    fn current<const N: usize>(&self, state: &State, nodes: &[usize; N]) -> [[f64; 2]; N] {
        let mut x = [[0.0; 2]; N];
        for (xa, &n) in x.iter_mut().zip(nodes) {
            for k in 0..2 {
                xa[k] = self.mesh.nodes[n][k] + state.displacement[n][k];
            }
        }
        x
    }

    /// Normalised residual norm: force entries scaled by `p_0 L^2`, the
    /// element (incompressibility) entries by `L^3`, the control entry by
    /// its own scale (`L^3` for a volume, `L` for a displacement, `p_0` for
    /// a pressure); `L` the mesh length scale, `p_0` the material's
    /// reference pressure.
    pub fn residual_norm(&self, g: &[f64]) -> f64 {
        let l = self.mesh.length_scale();
        let fs = self
            .material
            .reference_pressure()
            .abs()
            .max(f64::MIN_POSITIVE)
            * l
            * l;
        let vs = match self.control {
            Control::Volume => l * l * l,
            Control::MeanDisplacement { .. } => l,
            Control::Pressure => fs / (l * l),
        };
        let last = g.len().saturating_sub(1);
        g.iter()
            .enumerate()
            .map(|(i, v)| {
                let s = if i < self.n_free {
                    fs
                } else if i < last {
                    l * l * l
                } else {
                    vs
                };
                (v / s) * (v / s)
            })
            .sum::<f64>()
            .sqrt()
    }

    /// Residual (and tangent) at `state` for the prescribed volume `target`
    /// (under [`Control::MeanDisplacement`]: the prescribed mean displacement).
    pub fn evaluate(
        &self,
        state: &State,
        target: f64,
        with_tangent: bool,
    ) -> Result<Evaluation, ShellError> {
        self.evaluate_reserving(state, target, with_tangent, 0)
    }

    /// [`Self::evaluate`] with room in the tangent for `extra` more
    /// triplets (the time step's mass and damping), so that adding them
    /// does not reallocate and copy it.
    pub(crate) fn evaluate_reserving(
        &self,
        state: &State,
        target: f64,
        with_tangent: bool,
        extra: usize,
    ) -> Result<Evaluation, ShellError> {
        let n = self.unknowns();
        let mut g = vec![0.0; n];
        let per_element = DISPLACEMENT_DOFS * (DISPLACEMENT_DOFS + 2 * PRESSURE_DOFS);
        let chamber_faces: usize = self
            .chambers
            .iter()
            .map(|c| {
                c.faces
                    .iter()
                    .map(|(f, _)| self.mesh.curve(f).len())
                    .sum::<usize>()
            })
            .sum();
        let capacity = per_element * self.mesh.elements.len()
            + 38 * (self.mesh.curve(&self.cavity_curve).len() + chamber_faces)
            + extra;
        let mut k = with_tangent.then(|| Tangent::with_capacity(n, capacity));
        let mut energy = 0.0;
        let pressure_control = self.control == Control::Pressure;
        let big_p = if pressure_control {
            target
        } else {
            state.cavity_pressure
        };
        let ip = n - 1;
        for (e, conn) in self.mesh.elements.iter().enumerate() {
            // element displacement from its own stress-free reference:
            // current position (node + nodal displacement) minus reference
            let xr = self.mesh.reference_coordinates(e);
            let mut u = [[0.0; 2]; 9];
            for (a, &node) in conn.iter().enumerate() {
                u[a] = state.displacement[node];
                if self.mesh.element_reference.is_some() {
                    for k in 0..2 {
                        u[a][k] += self.mesh.nodes[node][k] - xr[a][k];
                    }
                }
            }
            let out = q9p1::evaluate(
                &self.material,
                &xr,
                &u,
                &state.element_pressure[e],
                e,
                with_tangent,
            )?;
            let sc = self.element_scale(e);
            energy += sc * out.energy;
            let eqs: [Option<usize>; DISPLACEMENT_DOFS] =
                std::array::from_fn(|d| self.dof_map[2 * conn[d / 2] + d % 2]);
            let peq = |q: usize| self.n_free + PRESSURE_DOFS * e + q;
            for (d, eq) in eqs.iter().enumerate() {
                if let Some(i) = eq {
                    g[*i] += sc * out.residual_u[d];
                }
            }
            for q in 0..PRESSURE_DOFS {
                g[peq(q)] += sc * out.residual_p[q];
            }
            if let Some(k) = k.as_mut() {
                for (d1, eq1) in eqs.iter().enumerate() {
                    let Some(i) = eq1 else { continue };
                    for (d2, eq2) in eqs.iter().enumerate() {
                        if let Some(j) = eq2 {
                            k.push(*i, *j, sc * out.k_uu[d1][d2]);
                        }
                    }
                    for q in 0..PRESSURE_DOFS {
                        k.push(*i, peq(q), sc * out.k_up[d1][q]);
                        k.push(peq(q), *i, sc * out.k_up[d1][q]);
                    }
                }
            }
        }
        if let Some(c) = &self.base_contact {
            for (&node, &w) in c.nodes.iter().zip(&c.weights) {
                let z = self.mesh.nodes[node][1] + state.displacement[node][1];
                // a node on the base (z = 0) counts as in contact in the
                // tangent (the one-sided derivative from below): Newton
                // from a state resting on the base then keeps it there
                // unless the load lifts it
                if z > 0.0 {
                    continue;
                }
                energy += 0.5 * c.stiffness * w * z * z;
                if let Some(i) = self.dof_map[2 * node + 1] {
                    g[i] += c.stiffness * w * z;
                    if let Some(k) = k.as_mut() {
                        k.push(i, i, c.stiffness * w);
                    }
                }
            }
        }
        for c in &self.plates {
            for (&node, &w) in c.nodes.iter().zip(&c.weights) {
                let (e, grad, hess) = c.node_terms(self.current(state, &[node])[0], w);
                if e == 0.0 {
                    continue;
                }
                energy += e;
                let eqs = [self.dof_map[2 * node], self.dof_map[2 * node + 1]];
                scatter(&mut g, k.as_mut(), &eqs, &grad, &hess);
            }
        }
        for c in &self.contacts {
            let pos = |n: usize| self.current(state, &[n])[0];
            for pt in c.active(&pos) {
                let slave = pt.nodes[0];
                let Ok(i) = c.nodes.binary_search(&slave) else {
                    continue;
                };
                let w = c.weights[i];
                let mut coords = [0.0; 8];
                for (a, &n) in pt.nodes.iter().enumerate() {
                    let x = pos(n);
                    coords[2 * a] = x[0];
                    coords[2 * a + 1] = x[1];
                }
                let (e, grad, hess) = c.point_terms(&coords, w);
                energy += e;
                let eqs: [Option<usize>; 8] =
                    std::array::from_fn(|d| self.dof_map[2 * pt.nodes[d / 2] + d % 2]);
                scatter(&mut g, k.as_mut(), &eqs, &grad, &hess);
            }
        }
        for c in &self.sealed {
            // dV/du over the free dofs of the boundary, and E_gas' d^2V
            let mut dv: std::collections::BTreeMap<usize, f64> = Default::default();
            let mut v = c.offset;
            let mut segs = Vec::new();
            for (name, sign) in &c.curves {
                for seg in self.mesh.curve(name) {
                    let sv = segment_volume(&self.current(state, seg));
                    v += sign * sv.volume;
                    segs.push((*seg, *sign, sv));
                }
            }
            let (e_gas, de, d2e) = c.gas_energy(v)?;
            energy += e_gas;
            for (seg, sign, sv) in &segs {
                let eqs: [Option<usize>; 6] =
                    std::array::from_fn(|d| self.dof_map[2 * seg[d / 2] + d % 2]);
                for (d1, eq1) in eqs.iter().enumerate() {
                    let Some(i) = eq1 else { continue };
                    *dv.entry(*i).or_insert(0.0) += sign * sv.gradient[d1];
                    if let Some(k) = k.as_mut() {
                        for (d2, eq2) in eqs.iter().enumerate() {
                            if let Some(j) = eq2 {
                                k.push(*i, *j, de * sign * sv.hessian[d1][d2]);
                            }
                        }
                    }
                }
            }
            for (&i, &gi) in &dv {
                g[i] += de * gi;
                if let Some(k) = k.as_mut() {
                    for (&j, &gj) in &dv {
                        k.push(i, j, d2e * gi * gj);
                    }
                }
            }
        }
        for (kc, c) in self.chambers.iter().enumerate() {
            let ic = self.chamber_equation(kc);
            let pi = state.chamber_pressure.get(kc).copied().unwrap_or(0.0);
            let (pa, v0) = (c.atmospheric_pressure, c.air_volume);
            if !(pi.is_finite() && pi > -pa) {
                return Err(ShellError::InvalidInput(format!(
                    "gas chamber {}: gauge pressure {pi:e} Pa is below vacuum",
                    c.name
                )));
            }
            let (_, dpsi, d2psi) = gas::complementary(pa, v0, pi);
            let mut v = c.offset;
            for (name, sign) in &c.faces {
                for seg in self.mesh.curve(name) {
                    let sv = segment_volume(&self.current(state, seg));
                    v += sign * sv.volume;
                    let eqs: [Option<usize>; 6] =
                        std::array::from_fn(|d| self.dof_map[2 * seg[d / 2] + d % 2]);
                    for (d1, eq1) in eqs.iter().enumerate() {
                        let Some(i) = eq1 else { continue };
                        g[*i] -= pi * sign * sv.gradient[d1];
                        if let Some(k) = k.as_mut() {
                            k.push(*i, ic, -sign * sv.gradient[d1]);
                            k.push(ic, *i, -sign * sv.gradient[d1]);
                            for (d2, eq2) in eqs.iter().enumerate() {
                                if let Some(j) = eq2 {
                                    k.push(*i, *j, -pi * sign * sv.hessian[d1][d2]);
                                }
                            }
                        }
                    }
                }
            }
            if !(v.is_finite() && v > 0.0) {
                return Err(ShellError::InvalidInput(format!(
                    "gas chamber {}: volume {v:.4e} m^3 leaves no room for its air",
                    c.name
                )));
            }
            // Boyle's law in the mixed form; the energy reported is the
            // gas energy at the faces' volume (equal to the Lagrangian's
            // chamber terms at convergence)
            g[ic] = -(v - v0) + dpsi;
            energy += gas::energy(pa, v0, v);
            if let Some(k) = k.as_mut() {
                k.push(ic, ic, d2psi);
            }
        }
        let mut volume = 0.0;
        let volume_control = self.control == Control::Volume;
        let displacement_control = matches!(self.control, Control::MeanDisplacement { .. });
        // the cavity's pressure: the unknown, the prescribed one, or the
        // dead load beside a displacement control
        let (cavity_load, p_cav) = if displacement_control {
            (self.cavity_load != 0.0, self.cavity_load)
        } else {
            (volume_control || pressure_control, big_p)
        };
        for seg in self.mesh.curve(&self.cavity_curve) {
            let sv = segment_volume(&self.current(state, seg));
            volume += sv.volume;
            if !cavity_load {
                continue;
            }
            let eqs: [Option<usize>; 6] =
                std::array::from_fn(|d| self.dof_map[2 * seg[d / 2] + d % 2]);
            for (d1, eq1) in eqs.iter().enumerate() {
                let Some(i) = eq1 else { continue };
                g[*i] -= p_cav * sv.gradient[d1];
                if let Some(k) = k.as_mut() {
                    let coupling = if volume_control {
                        -sv.gradient[d1]
                    } else {
                        0.0
                    };
                    k.push(*i, ip, coupling);
                    k.push(ip, *i, coupling);
                    for (d2, eq2) in eqs.iter().enumerate() {
                        if let Some(j) = eq2 {
                            k.push(*i, *j, -p_cav * sv.hessian[d1][d2]);
                        }
                    }
                }
            }
        }
        match &self.control {
            Control::Volume => g[ip] = -(volume - target),
            Control::Pressure => {
                g[ip] = state.cavity_pressure - target;
                if let Some(k) = k.as_mut() {
                    k.push(ip, ip, 1.0);
                }
            }
            Control::MeanDisplacement {
                nodes,
                weights,
                component,
            } => {
                let mut c = 0.0;
                for (&node, &w) in nodes.iter().zip(weights) {
                    c += w * state.displacement[node][*component];
                    if let Some(i) = self.dof_map[2 * node + component] {
                        g[i] -= big_p * w;
                        if let Some(k) = k.as_mut() {
                            k.push(i, ip, -w);
                            k.push(ip, i, -w);
                        }
                    }
                }
                g[ip] = -(c - target);
            }
        }
        Ok(Evaluation {
            energy,
            volume,
            residual: g,
            tangent: k,
        })
    }
}

/// Adds a local gradient and Hessian over the equations `eqs` (`None`: a
/// fixed dof) to the residual `g` and, if given, the tangent `k`.
fn scatter<const N: usize>(
    g: &mut [f64],
    mut k: Option<&mut Tangent>,
    eqs: &[Option<usize>; N],
    grad: &[f64; N],
    hess: &[[f64; N]; N],
) {
    for (d1, eq1) in eqs.iter().enumerate() {
        let Some(i) = eq1 else { continue };
        g[*i] += grad[d1];
        if let Some(k) = k.as_mut() {
            for (d2, eq2) in eqs.iter().enumerate() {
                if let Some(j) = eq2 {
                    k.push(*i, *j, hess[d1][d2]);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::material::NeoHookean;
    use crate::mesh::sphere::spherical_shell_quarter;

    /// Checks `K` against central differences of `G`, and `G` against
    /// central differences of `L = E - multiplier (constraint(s) - target)`.
    fn check_derivatives(p: &Problem<NeoHookean>, target: f64, constraint: impl Fn(&State) -> f64) {
        check_derivatives_of(p, target, |s, ev| {
            ev.energy - s.cavity_pressure * (constraint(s) - target)
        });
    }

    /// The tangent against finite differences of the residual, and the
    /// residual against finite differences of `lagrangian(state, evaluation)`.
    fn check_derivatives_of(
        p: &Problem<NeoHookean>,
        target: f64,
        lagrangian: impl Fn(&State, &Evaluation) -> f64,
    ) {
        let n = p.unknowns();
        let dx: Vec<f64> = (0..n).map(|i| 0.03 * ((i as f64) * 0.77).sin()).collect();
        let s = p.update(&p.reference_state(), &dx, 1.0);
        let ev = p.evaluate(&s, target, true).unwrap();
        let k = ev.tangent.unwrap().to_dense();
        let h = 1e-6;
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let gp = p
                .evaluate(&p.update(&s, &e, h), target, false)
                .unwrap()
                .residual;
            let gm = p
                .evaluate(&p.update(&s, &e, -h), target, false)
                .unwrap()
                .residual;
            for i in 0..n {
                let fd = (gp[i] - gm[i]) / (2.0 * h);
                assert!(
                    (fd - k[(i, j)]).abs() < 1e-6,
                    "K({i},{j}) = {} vs fd {fd}",
                    k[(i, j)]
                );
            }
        }
        let lag = |s: &State| {
            let ev = p.evaluate(s, target, false).unwrap();
            lagrangian(s, &ev)
        };
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let fd = (lag(&p.update(&s, &e, h)) - lag(&p.update(&s, &e, -h))) / (2.0 * h);
            assert!((fd - ev.residual[j]).abs() < 1e-7, "G({j})");
        }
    }

    fn quarter_sphere() -> Problem<NeoHookean> {
        let mesh = spherical_shell_quarter(1.0, 1.5, 2, 2).unwrap();
        Problem::new(
            mesh,
            NeoHookean::new(1.0),
            &[("axis", 0), ("symmetry", 1)],
            "inner",
        )
        .unwrap()
    }

    #[test]
    fn global_tangent_matches_finite_differences_of_residual() {
        let p = quarter_sphere();
        check_derivatives(&p, 2.0, |s| p.cavity_volume(s));
    }

    #[test]
    fn element_references_residual_and_tangent_match_finite_differences() {
        // a prestressed body: every element stress-free at coordinates
        // that differ from the nodes (scaled and sheared per element)
        let mut p = quarter_sphere();
        let refs: Vec<[[f64; 2]; 9]> = (0..p.mesh.elements.len())
            .map(|e| {
                let s = 1.0 + 0.03 * (e as f64 + 1.0);
                std::array::from_fn(|a| {
                    let x = p.mesh.nodes[p.mesh.elements[e][a]];
                    [s * x[0], s * x[1] + 0.02 * x[0]]
                })
            })
            .collect();
        p.mesh.element_reference = Some(refs);
        check_derivatives(&p, 2.0, |s| p.cavity_volume(s));
        // the undisplaced state is no longer stress-free: out of equilibrium
        let s0 = p.reference_state();
        let ev = p.evaluate(&s0, p.cavity_volume(&s0), false).unwrap();
        assert!(p.residual_norm(&ev.residual) > 1e-3);
    }

    #[test]
    fn element_scales_and_sealed_cavities_match_finite_differences() {
        let mut p = quarter_sphere();
        let outer = p.mesh.node_set("outer").to_vec();
        let segs = (0..outer.len() / 2)
            .map(|k| [outer[2 * k], outer[2 * k + 1], outer[2 * k + 2]])
            .collect();
        p.mesh.curves.insert("outer".into(), segs);
        let n_e = p.mesh.elements.len();
        let v0 = p.cavity_volume(&p.reference_state());
        let p = p
            .with_element_scales((0..n_e).map(|e| 1.0 + 0.5 * e as f64).collect())
            .unwrap()
            .with_sealed_cavity(SealedCavity {
                name: "test".into(),
                curves: vec![("inner".into(), 1.0), ("outer".into(), -0.5)],
                offset: 3.0,
                air_volume: 2.0,
                water_volume: 0.4,
                atmospheric_pressure: 0.3,
            })
            .unwrap();
        check_derivatives(&p, 1.1 * v0, |s| p.cavity_volume(s));
        // every element's energy scaled: a uniform scale doubles E
        let q = quarter_sphere();
        let dx: Vec<f64> = (0..q.unknowns()).map(|i| 0.02 * (i as f64).cos()).collect();
        let s = q.update(&q.reference_state(), &dx, 1.0);
        let e1 = q.evaluate(&s, v0, false).unwrap().energy;
        let q2 = quarter_sphere()
            .with_element_scales(vec![2.0; n_e])
            .unwrap();
        let e2 = q2.evaluate(&s, v0, false).unwrap().energy;
        assert!((e2 - 2.0 * e1).abs() < 1e-12 * e1.abs().max(1.0));
        assert!(quarter_sphere().with_element_scales(vec![1.0; 1]).is_err());
        assert!(quarter_sphere()
            .with_element_scales(vec![-1.0; n_e])
            .is_err());
    }

    #[test]
    fn gas_chambers_match_finite_differences_and_state_boyle() {
        let mut p = quarter_sphere();
        let outer = p.mesh.node_set("outer").to_vec();
        let segs = (0..outer.len() / 2)
            .map(|k| [outer[2 * k], outer[2 * k + 1], outer[2 * k + 2]])
            .collect();
        p.mesh.curves.insert("outer".into(), segs);
        let v0 = p.cavity_volume(&p.reference_state());
        let p = p
            .with_gas_chamber(GasChamber {
                name: "a".into(),
                faces: vec![("inner".into(), -1.0), ("outer".into(), 0.5)],
                offset: 9.0,
                air_volume: 8.0,
                atmospheric_pressure: 0.7,
            })
            .unwrap()
            .with_gas_chamber(GasChamber {
                name: "b".into(),
                faces: vec![("outer".into(), -1.0)],
                offset: 10.0,
                air_volume: 3.5,
                atmospheric_pressure: 0.7,
            })
            .unwrap();
        assert_eq!(p.unknowns(), p.chamber_equation(1) + 2);
        // K against differences of G (the Lagrangian check below uses the
        // mixed chamber terms, not the reported gas energy)
        let n = p.unknowns();
        let dx: Vec<f64> = (0..n).map(|i| 0.03 * ((i as f64) * 0.77).sin()).collect();
        let s = p.update(&p.reference_state(), &dx, 1.0);
        let target = 1.1 * v0;
        let ev = p.evaluate(&s, target, true).unwrap();
        let k = ev.tangent.unwrap().to_dense();
        let h = 1e-6;
        let lag = |s: &State| {
            let ev = p.evaluate(s, target, false).unwrap();
            let mut l = ev.energy - s.cavity_pressure * (p.cavity_volume(s) - target);
            for (kc, c) in p.gas_chambers().iter().enumerate() {
                let (pa, a0) = (c.atmospheric_pressure, c.air_volume);
                let v = p.chamber_volume(kc, s);
                let pi = s.chamber_pressure[kc];
                l += -gas::energy(pa, a0, v) - pi * (v - a0) + gas::complementary(pa, a0, pi).0;
            }
            l
        };
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let (sp, sm) = (p.update(&s, &e, h), p.update(&s, &e, -h));
            let gp = p.evaluate(&sp, target, false).unwrap().residual;
            let gm = p.evaluate(&sm, target, false).unwrap().residual;
            for i in 0..n {
                let fd = (gp[i] - gm[i]) / (2.0 * h);
                assert!(
                    (fd - k[(i, j)]).abs() < 1e-6,
                    "K({i},{j}) = {} vs {fd}",
                    k[(i, j)]
                );
            }
            let fd = (lag(&sp) - lag(&sm)) / (2.0 * h);
            assert!((fd - ev.residual[j]).abs() < 1e-7, "G({j})");
        }
        // a chamber row vanishes exactly when Boyle's law holds
        let mut s2 = s.clone();
        for (kc, c) in p.gas_chambers().iter().enumerate() {
            let v = p.chamber_volume(kc, &s2);
            s2.chamber_pressure[kc] = gas::gauge_pressure(c.atmospheric_pressure, c.air_volume, v);
        }
        let ev2 = p.evaluate(&s2, target, false).unwrap();
        for kc in 0..2 {
            let g = ev2.residual[p.chamber_equation(kc)];
            assert!(g.abs() < 1e-13, "chamber {kc} residual {g:e}");
        }
        // below vacuum, or no room for the air: an error, not a NaN
        let mut s3 = s.clone();
        s3.chamber_pressure[0] = -0.8;
        assert!(p.evaluate(&s3, target, false).is_err());
        assert!(quarter_sphere()
            .with_gas_chamber(GasChamber {
                name: "bad".into(),
                faces: vec![("nope".into(), 1.0)],
                offset: 0.0,
                air_volume: 1.0,
                atmospheric_pressure: 1.0,
            })
            .is_err());
    }

    /// Two concentric quarter spheres, radii 1 - 1.5 (2 elements around)
    /// and 1.6 - 2 (3 around, so that the first's surface nodes project
    /// inside the second's segments, where the gap is smooth), with the
    /// curves "outer1" (outer surface of the first) and "inner2" (inner
    /// surface of the second).
    fn two_spheres() -> Problem<NeoHookean> {
        let a = spherical_shell_quarter(1.0, 1.5, 2, 2).unwrap();
        let b = spherical_shell_quarter(1.6, 2.0, 2, 3).unwrap();
        let off = a.nodes.len();
        let mut m = a.clone();
        m.nodes.extend(b.nodes.iter().copied());
        m.elements
            .extend(b.elements.iter().map(|e| e.map(|n| n + off)));
        let curve = |set: &[usize]| -> Vec<[usize; 3]> {
            (0..set.len() / 2)
                .map(|k| [set[2 * k], set[2 * k + 1], set[2 * k + 2]])
                .collect()
        };
        m.curves.insert("outer1".into(), curve(a.node_set("outer")));
        let inner2: Vec<usize> = b.node_set("inner").iter().map(|n| n + off).collect();
        m.curves.insert("inner2".into(), curve(&inner2));
        for name in ["axis", "symmetry"] {
            let mut v = a.node_set(name).to_vec();
            v.extend(b.node_set(name).iter().map(|n| n + off));
            m.node_sets.insert(name.into(), v);
        }
        Problem::new(
            m,
            NeoHookean::new(1.0),
            &[("axis", 0), ("symmetry", 1)],
            "inner",
        )
        .unwrap()
    }

    /// Checks, in the displacement rows at `s` under volume control at its
    /// own volume, `G` against central differences of the Lagrangian and
    /// `K` against central differences of `G` (relative tolerance
    /// `k_tol`).
    fn check_displacement_derivatives(p: &Problem<NeoHookean>, s: &State, k_tol: f64) {
        let n = p.unknowns();
        let target = p.cavity_volume(s);
        let ev = p.evaluate(s, target, true).unwrap();
        let k = ev.tangent.unwrap().to_dense();
        let h = 1e-6;
        let lag = |st: &State| {
            let ev = p.evaluate(st, target, false).unwrap();
            ev.energy - st.cavity_pressure * (ev.volume - target)
        };
        for j in 0..p.free_displacements() {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let (sp, sm) = (p.update(s, &e, h), p.update(s, &e, -h));
            let fd = (lag(&sp) - lag(&sm)) / (2.0 * h);
            assert!(
                (fd - ev.residual[j]).abs() < 1e-6 * ev.residual[j].abs().max(1.0),
                "G({j}): {fd} vs {}",
                ev.residual[j]
            );
            let gp = p.evaluate(&sp, target, false).unwrap().residual;
            let gm = p.evaluate(&sm, target, false).unwrap().residual;
            for i in 0..p.free_displacements() {
                let fd = (gp[i] - gm[i]) / (2.0 * h);
                assert!(
                    (fd - k[(i, j)]).abs() < k_tol * k[(i, j)].abs().max(1.0),
                    "K({i},{j}) = {} vs fd {fd}",
                    k[(i, j)]
                );
            }
        }
    }

    #[test]
    fn surface_contact_residual_and_tangent_match_finite_differences() {
        // the first sphere's outer surface kept inside the second's inner
        // surface: both directions of the side tried, the right one is
        // inactive in the reference
        let p = [1.0, -1.0]
            .into_iter()
            .map(|side| {
                two_spheres()
                    .with_surface_contact("outer1", "inner2", side, 50.0, 0.3, 0.0)
                    .unwrap()
            })
            .find(|p| {
                let pos = |n: usize| p.mesh.nodes[n];
                p.surface_contacts()[0].active(&pos).is_empty()
            })
            .unwrap();
        let n_first = spherical_shell_quarter(1.0, 1.5, 2, 2).unwrap().nodes.len();
        // the first sphere moved out by 0.15: its outer surface passes the
        // second's inner one by 0.05
        let mut s = p.reference_state();
        for (n, u) in s.displacement.iter_mut().enumerate().take(n_first) {
            let x = p.mesh.nodes[n];
            let r = x[0].hypot(x[1]);
            u[0] = 0.15 * x[0] / r;
            u[1] = 0.15 * x[1] / r;
        }
        let pos = |n: usize| {
            let x = p.mesh.nodes[n];
            [x[0] + s.displacement[n][0], x[1] + s.displacement[n][1]]
        };
        let active = p.surface_contacts()[0].active(&pos);
        assert!(active.len() >= 4, "{} active", active.len());
        for pt in &active {
            assert!((pt.gap + 0.05).abs() < 5e-3, "gap {}", pt.gap);
        }
        let n = p.unknowns();
        let dx: Vec<f64> = (0..n).map(|i| 0.002 * ((i as f64) * 0.77).sin()).collect();
        let s = p.update(&s, &dx, 1.0);
        check_displacement_derivatives(&p, &s, 1e-4);
    }

    #[test]
    fn plate_contact_residual_and_tangent_match_finite_differences() {
        // the sphere's inner surface pressed into two rounded plate edges:
        // one node on a face, one at a fillet, one deep inside
        let plates = vec![
            PlateEdge {
                edge_radius: 0.62,
                face: 0.58,
                side: 1.0,
                fillet: 0.1,
            },
            PlateEdge {
                edge_radius: 0.85,
                face: 0.45,
                side: -1.0,
                fillet: 0.1,
            },
        ];
        let p = quarter_sphere()
            .with_plate_contact("inner", "inner", plates, 50.0)
            .unwrap();
        assert!(quarter_sphere()
            .with_plate_contact("inner", "inner", Vec::new(), -1.0)
            .is_err());
        let n = p.unknowns();
        let dx: Vec<f64> = (0..n).map(|i| 0.004 * ((i as f64) * 0.77).sin()).collect();
        let s = p.update(&p.reference_state(), &dx, 1.0);
        let c = &p.plate_contacts()[0];
        let touching = c
            .nodes
            .iter()
            .filter(|&&nd| {
                let x = p.current(&s, &[nd])[0];
                c.plates.iter().any(|pl| pl.penetration(x).is_some())
            })
            .count();
        assert_eq!(touching, 3);
        assert!((p.plate_penetration(&s) - 0.15).abs() < 0.01);
        check_displacement_derivatives(&p, &s, 1e-5);
    }

    #[test]
    fn sealed_air_obeys_boyle_and_its_energy_is_the_pressure_work() {
        let c = SealedCavity {
            name: "air".into(),
            curves: vec![],
            offset: 0.0,
            air_volume: 2e-6,
            water_volume: 5e-7,
            atmospheric_pressure: 101_325.0,
        };
        // absolute pressure times air volume is p_atm A0 (Boyle)
        for v in [1.0e-6, 2.5e-6, 4e-6] {
            let a = v - c.water_volume;
            let pabs = c.pressure(v) + c.atmospheric_pressure;
            assert!((pabs * a - c.atmospheric_pressure * c.air_volume).abs() < 1e-12);
            // dE/da = -p and d2E/da2 by central differences
            let (_, de, d2e) = c.gas_energy(v).unwrap();
            let h = 1e-10;
            let ep = c.gas_energy(v + h).unwrap().0;
            let em = c.gas_energy(v - h).unwrap().0;
            assert!((de + c.pressure(v)).abs() < 1e-9 * c.atmospheric_pressure);
            assert!(((ep - em) / (2.0 * h) - de).abs() < 1e-5 * c.atmospheric_pressure);
            let (_, dep, _) = c.gas_energy(v + h).unwrap();
            let (_, dem, _) = c.gas_energy(v - h).unwrap();
            assert!(((dep - dem) / (2.0 * h) - d2e).abs() < 1e-6 * d2e);
        }
        // zero energy and pressure at the sealed state; trapezoid quadrature
        // of -p da from A0 gives E
        let v_seal = c.air_volume + c.water_volume;
        let (e0, _, _) = c.gas_energy(v_seal).unwrap();
        assert!(e0.abs() < 1e-18 && c.pressure(v_seal).abs() < 1e-9);
        let v1 = 0.6 * c.air_volume + c.water_volume;
        let n = 20_000;
        let mut w = 0.0;
        for i in 0..n {
            let (va, vb) = (
                v_seal + (v1 - v_seal) * i as f64 / n as f64,
                v_seal + (v1 - v_seal) * (i + 1) as f64 / n as f64,
            );
            w -= 0.5 * (c.pressure(va) + c.pressure(vb)) * (vb - va);
        }
        let e1 = c.gas_energy(v1).unwrap().0;
        assert!((w - e1).abs() < 1e-6 * e1, "{w} vs {e1}");
        // no air left: an error, not a NaN
        assert!(c.gas_energy(c.water_volume).is_err());
    }

    #[test]
    fn pressure_control_matches_finite_differences() {
        let p = quarter_sphere().with_pressure_control();
        let target = 0.7;
        let n = p.unknowns();
        let dx: Vec<f64> = (0..n).map(|i| 0.03 * ((i as f64) * 0.77).sin()).collect();
        let s = p.update(&p.reference_state(), &dx, 1.0);
        let ev = p.evaluate(&s, target, true).unwrap();
        let k = ev.tangent.unwrap().to_dense();
        let h = 1e-6;
        // potential of the dead follower pressure: E - P* V
        let pot = |s: &State| {
            let e = p.evaluate(s, target, false).unwrap();
            e.energy - target * e.volume
        };
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let gp = p.evaluate(&p.update(&s, &e, h), target, false).unwrap();
            let gm = p.evaluate(&p.update(&s, &e, -h), target, false).unwrap();
            for i in 0..n {
                let fd = (gp.residual[i] - gm.residual[i]) / (2.0 * h);
                assert!((fd - k[(i, j)]).abs() < 1e-6, "K({i},{j})");
            }
            if j < n - 1 {
                let fd = (pot(&p.update(&s, &e, h)) - pot(&p.update(&s, &e, -h))) / (2.0 * h);
                assert!((fd - ev.residual[j]).abs() < 1e-7, "G({j})");
            }
        }
        // the last row pins P to P*; symmetric tangent
        assert!((ev.residual[n - 1] - (s.cavity_pressure - target)).abs() < 1e-15);
        for i in 0..n {
            for j in 0..n {
                assert!((k[(i, j)] - k[(j, i)]).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn mean_displacement_control_matches_finite_differences() {
        let p = quarter_sphere()
            .with_mean_displacement_control("axis", 1)
            .unwrap();
        assert!(matches!(p.control(), Control::MeanDisplacement { .. }));
        check_derivatives(&p, 0.05, |s| p.controlled_value(s));
        // the reference state satisfies C = 0 with F = 0: zero residual at w = 0
        let ev = p.evaluate(&p.reference_state(), 0.0, false).unwrap();
        assert!(p.residual_norm(&ev.residual) < 1e-14);
        assert!(quarter_sphere()
            .with_mean_displacement_control("nowhere", 1)
            .is_err());
    }

    #[test]
    fn a_cavity_load_beside_displacement_control_matches_finite_differences() {
        let p_load = 0.07;
        let p = quarter_sphere()
            .with_mean_displacement_control("axis", 1)
            .unwrap()
            .with_cavity_load(p_load);
        // the tangent against finite differences of the residual
        check_derivatives_of(&p, 0.05, |s, ev| {
            ev.energy - p_load * ev.volume - s.cavity_pressure * (p.controlled_value(s) - 0.05)
        });
        // the unloaded control has no cavity term: the load changes the
        // residual by exactly -p dV/du
        let q = quarter_sphere()
            .with_mean_displacement_control("axis", 1)
            .unwrap();
        let s = q.reference_state();
        let (a, b) = (
            p.evaluate(&s, 0.0, false).unwrap().residual,
            q.evaluate(&s, 0.0, false).unwrap().residual,
        );
        assert!(a.iter().zip(&b).any(|(x, y)| (x - y).abs() > 1e-6));
        // an equilibrium under the prescribed pressure is one under the
        // displacement control at its own displacement with that load, at
        // zero force on the node set
        let pc = quarter_sphere().with_pressure_control();
        let (eq, _, _) = crate::solver::newton(
            &pc,
            &pc.reference_state(),
            p_load,
            &crate::solver::NewtonParams::default(),
        )
        .unwrap();
        let w = p.controlled_value(&eq);
        let mut start = eq.clone();
        start.cavity_pressure = 0.0;
        let ev = p.evaluate(&start, w, false).unwrap();
        assert!(
            p.residual_norm(&ev.residual) < 1e-9,
            "{}",
            p.residual_norm(&ev.residual)
        );
    }

    #[test]
    fn surface_mean_displacement_control_weights_and_derivatives() {
        // the whole inner surface: weights are int N_a dA / A, the axis node's is ~0
        let p = quarter_sphere()
            .with_surface_mean_displacement_control("inner", "inner", 1)
            .unwrap();
        let Control::MeanDisplacement { nodes, weights, .. } = p.control() else {
            panic!("not displacement control");
        };
        assert_eq!(nodes.len(), weights.len());
        assert!((weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        for (&n, &c) in nodes.iter().zip(weights) {
            if p.mesh.nodes[n][0] < 1e-12 {
                assert!(c.abs() < 1e-2, "axis node weight {c}");
            } else {
                assert!(c > 0.0, "node {n} weight {c}");
            }
        }
        // a rigid vertical translation moves the mean by the same amount
        let mut s = p.reference_state();
        for u in &mut s.displacement {
            u[1] = 0.3;
        }
        assert!((p.controlled_value(&s) - 0.3).abs() < 1e-12);
        check_derivatives(&p, 0.05, |s| p.controlled_value(s));
        assert!(quarter_sphere()
            .with_surface_mean_displacement_control("inner", "nowhere", 1)
            .is_err());
    }

    #[test]
    fn cap_weights_give_the_area_mean_over_the_exact_cap_on_every_mesh() {
        // on a sphere of radius A the mean of z over the cap r <= a is
        // (A + z1) / 2, z1 = sqrt(A^2 - a^2); a = 0.37 lies on no element
        // boundary of these meshes
        let a = 0.37_f64;
        let exact = 0.5 * (1.0 + (1.0 - a * a).sqrt());
        let mut errors = Vec::new();
        for n in [4, 8, 16] {
            let mesh = spherical_shell_quarter(1.0, 1.5, 1, n).unwrap();
            let p = Problem::new(
                mesh,
                NeoHookean::new(1.0),
                &[("axis", 0), ("symmetry", 1)],
                "inner",
            )
            .unwrap()
            .with_cap_mean_displacement_control("inner", a, 1)
            .unwrap();
            let Control::MeanDisplacement { nodes, weights, .. } = p.control() else {
                panic!("not displacement control");
            };
            assert!((weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            for &nd in nodes {
                // only the segments the cap reaches carry weight
                assert!(p.mesh.nodes[nd][0] < a + std::f64::consts::FRAC_PI_2 / n as f64);
            }
            let mut s = p.reference_state();
            for (u, x) in s.displacement.iter_mut().zip(&p.mesh.nodes) {
                u[1] = x[1];
            }
            errors.push((p.controlled_value(&s) - exact).abs() / exact);
            check_derivatives(&p, 0.05, |s| p.controlled_value(s));
        }
        // the quadratic arcs' geometric error, falling with the mesh
        assert!(errors[2] < 2e-5 && errors[2] < errors[0], "{errors:?}");
        let p = quarter_sphere();
        assert!(p.clone().cap_weights("inner", 0.0).is_err());
        assert!(p.clone().cap_weights("nowhere", 0.3).is_err());
    }
}
