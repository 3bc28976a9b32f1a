//! Stability of axisymmetric states against non-axisymmetric modes
//! (issue 19): the harmonic-`n` tangent `K_n` of a [`Problem`] at an
//! axisymmetric state, and its inertia.
//!
//! Harmonic `n >= 1` perturbs every node by `(a cos, b cos, c sin)(n theta)`
//! on `(e_r, e_z, e_theta)` and every element pressure by `q cos(n theta)`
//! ([`crate::element::harmonic`]). `K_n` holds
//! * the elements' mixed tangent (dilatation penalty included);
//! * the follower pressure of the cavity (`-P d^2V`, `P` the prescribed or
//!   the multiplier pressure), of every sealed cavity and of every gas
//!   chamber (their pressures at the state: for `n >= 1` the first
//!   variation of a volume vanishes, so Boyle's stiffness and the volume
//!   constraint act at `n = 0` only, and so does the pole-cap control);
//! * a base contact's penalty on `b` where the node is in contact;
//! * the plate and surface contacts' penalties, with the contact
//!   pressure's terms from the rings' hoop geometry
//!   ([`crate::contact::harmonic`]).
//!
//! Supports: a dof held in the axisymmetric problem is held here (`a` with
//! `u_r`, `b` with `u_z`), and `c` with `u_r` (a clamp holds the hoop
//! direction too). On the axis a harmonic field is regular only if `n = 1`
//! with `b = 0` and `c = -a` (a lateral translation of the axis point), and
//! for `n >= 2` if it vanishes there.
//!
//! The unknowns are the free harmonic dofs and the element pressures; the
//! pressures are `3 n_e` Lagrange multipliers of the element
//! incompressibility, so the displacement-space inertia is the KKT
//! inertia less `3 n_e` on each side (Sylvester; sparse LBLT). `n = 0` is
//! the axisymmetric tangent of [`Problem::evaluate`] and its classification
//! in [`crate::stability`].
//!
//! `n = 0` is accepted as a check ([`harmonic_tangent`]): its inertia is
//! the pressure-held axisymmetric one (the torsion is stable), which
//! `shellwave verify` compares along the single shell's path.

use crate::assembly::{Control, Problem, State, Tangent};
use crate::cavity::segment_volume_harmonic;
use crate::contact::harmonic::{plate_node_harmonic, surface_point_harmonic};
use crate::element::harmonic::{harmonic_points, theta_weight, HarmonicParts, HARMONIC_DOFS};
use crate::element::q9p1::PRESSURE_DOFS;
use crate::error::ShellError;
use crate::material::Material;
use crate::solver::ldlt::SparseLblt;
use crate::stability::Inertia;

/// Where a harmonic dof goes: an equation and a coefficient.
type Slot = Option<(usize, f64)>;

/// The harmonic-`n` dof map of `problem`: `slots[3 node + k]`, and the
/// number of free harmonic dofs.
fn dof_map<M: Material>(problem: &Problem<M>, n: usize) -> (Vec<Slot>, usize) {
    let nodes = problem.mesh.nodes.len();
    let mut slots = vec![None; 3 * nodes];
    let mut next = 0;
    for node in 0..nodes {
        let on_axis = problem.mesh.nodes[node][0] == 0.0;
        let r_held = problem.equation(node, 0).is_none();
        let z_held = problem.equation(node, 1).is_none();
        if on_axis {
            if n == 0 && !z_held {
                // the axis point moves along the axis only
                slots[3 * node + 1] = Some((next, 1.0));
                next += 1;
            }
            if n == 1 {
                // a lateral translation of the axis point: c = -a, b = 0
                slots[3 * node] = Some((next, 1.0));
                slots[3 * node + 2] = Some((next, -1.0));
                next += 1;
            }
            continue;
        }
        if !r_held {
            slots[3 * node] = Some((next, 1.0));
            next += 1;
        }
        if !z_held {
            slots[3 * node + 1] = Some((next, 1.0));
            next += 1;
        }
        if !r_held {
            slots[3 * node + 2] = Some((next, 1.0));
            next += 1;
        }
    }
    (slots, next)
}

/// The harmonic-`n` tangent of `problem` at the axisymmetric `state`
/// (converged for `target`): the triplets over the free harmonic dofs
/// followed by `3 n_e` element pressures, and the number of free harmonic
/// dofs. `n = 0` is the axisymmetric tangent with every load held (the
/// pressure-controlled one of [`crate::stability`]) plus the decoupled
/// torsion `c`, for problems without sealed cavities or chambers (their
/// volume stiffness acts at `n = 0` and is not here).
pub fn harmonic_tangent<M: Material>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
    n: usize,
) -> Result<(Tangent, usize), ShellError> {
    let points = state_points(problem, state)?;
    tangent_from_points(problem, state, target, n, &points)
}

/// Every element's harmonic tangents at `state` ([`HarmonicParts`]).
fn state_points<M: Material>(
    problem: &Problem<M>,
    state: &State,
) -> Result<Vec<HarmonicParts>, ShellError> {
    let mesh = &problem.mesh;
    mesh.elements
        .iter()
        .enumerate()
        .map(|(e, conn)| {
            let xr = mesh.reference_coordinates(e);
            let mut u = [[0.0; 2]; 9];
            for (a, &node) in conn.iter().enumerate() {
                u[a] = state.displacement[node];
                if mesh.element_reference.is_some() {
                    for c in 0..2 {
                        u[a][c] += mesh.nodes[node][c] - xr[a][c];
                    }
                }
            }
            let points =
                harmonic_points(&problem.material, &xr, &u, &state.element_pressure[e], e)?;
            Ok(HarmonicParts::new(&points))
        })
        .collect()
}

/// [`harmonic_tangent`] from the elements' [`state_points`].
fn tangent_from_points<M: Material>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
    n: usize,
    points: &[HarmonicParts],
) -> Result<(Tangent, usize), ShellError> {
    if n == 0 && (!problem.sealed_cavities().is_empty() || !problem.gas_chambers().is_empty()) {
        return Err(ShellError::InvalidInput(
            "harmonic 0 lacks the sealed cavities' and chambers' volume stiffness: use the \
             axisymmetric tangent (Problem::evaluate)"
                .into(),
        ));
    }
    let (slots, n_free) = dof_map(problem, n);
    let mesh = &problem.mesh;
    let n_e = mesh.elements.len();
    let size = n_free + PRESSURE_DOFS * n_e;
    let mut k = Tangent {
        size,
        rows: Vec::new(),
        cols: Vec::new(),
        values: Vec::new(),
    };
    let push = |k: &mut Tangent, i: usize, j: usize, v: f64| {
        k.rows.push(i);
        k.cols.push(j);
        k.values.push(v);
    };
    // every element's 27 x 27 block and its pressure coupling, at most
    let per_element = HARMONIC_DOFS * HARMONIC_DOFS + 2 * HARMONIC_DOFS * PRESSURE_DOFS;
    k.rows.reserve(per_element * n_e);
    k.cols.reserve(per_element * n_e);
    k.values.reserve(per_element * n_e);
    for (e, conn) in mesh.elements.iter().enumerate() {
        let out = points[e].tangent(n);
        let sc = problem.element_scale(e);
        let dofs: [Slot; HARMONIC_DOFS] = std::array::from_fn(|d| slots[3 * conn[d / 3] + d % 3]);
        for (d1, s1) in dofs.iter().enumerate() {
            let Some((i, ci)) = *s1 else { continue };
            for (d2, s2) in dofs.iter().enumerate() {
                if let Some((j, cj)) = *s2 {
                    push(&mut k, i, j, sc * ci * cj * out.k_uu[d1][d2]);
                }
            }
            for q in 0..PRESSURE_DOFS {
                let pq = n_free + PRESSURE_DOFS * e + q;
                let v = sc * ci * out.k_up[d1][q];
                push(&mut k, i, pq, v);
                push(&mut k, pq, i, v);
            }
        }
    }
    // follower pressures: -p d^2V over each loaded curve
    let current = |seg: &[usize; 3]| -> [[f64; 2]; 3] {
        std::array::from_fn(|a| {
            let node = seg[a];
            [
                mesh.nodes[node][0] + state.displacement[node][0],
                mesh.nodes[node][1] + state.displacement[node][1],
            ]
        })
    };
    let mut loads: Vec<(&str, f64)> = Vec::new();
    match problem.control() {
        Control::Volume => loads.push((&problem.cavity_curve, state.cavity_pressure)),
        Control::Pressure => loads.push((&problem.cavity_curve, target)),
        Control::MeanDisplacement { .. } => {
            if problem.cavity_load() != 0.0 {
                loads.push((&problem.cavity_curve, problem.cavity_load()));
            }
        }
    }
    let mut owned: Vec<(String, f64)> = Vec::new();
    for c in problem.sealed_cavities() {
        let mut v = c.offset;
        for (name, sign) in &c.curves {
            for seg in mesh.curve(name) {
                v += sign * crate::cavity::segment_volume(&current(seg)).volume;
            }
        }
        // dE_gas/dV = -(gauge pressure)
        let (_, de, _) = c.gas_energy(v)?;
        for (name, sign) in &c.curves {
            owned.push((name.clone(), -de * sign));
        }
    }
    for (kc, c) in problem.gas_chambers().iter().enumerate() {
        let pi = state.chamber_pressure.get(kc).copied().unwrap_or(0.0);
        for (name, sign) in &c.faces {
            owned.push((name.clone(), pi * sign));
        }
    }
    loads.extend(owned.iter().map(|(s, p)| (s.as_str(), *p)));
    for (curve, p) in loads {
        if p == 0.0 {
            continue;
        }
        for seg in mesh.curve(curve) {
            let h = segment_volume_harmonic(&current(seg), n);
            let dofs: [Slot; 9] = std::array::from_fn(|d| slots[3 * seg[d / 3] + d % 3]);
            for (d1, s1) in dofs.iter().enumerate() {
                let Some((i, ci)) = *s1 else { continue };
                for (d2, s2) in dofs.iter().enumerate() {
                    if let Some((j, cj)) = *s2 {
                        push(&mut k, i, j, -p * ci * cj * h[d1][d2]);
                    }
                }
            }
        }
    }
    if let Some(c) = problem.base_contact() {
        let ratio = theta_weight(n) / theta_weight(0);
        for (&node, &w) in c.nodes.iter().zip(&c.weights) {
            let z = mesh.nodes[node][1] + state.displacement[node][1];
            if z > 0.0 {
                continue;
            }
            if let Some((i, ci)) = slots[3 * node + 1] {
                push(&mut k, i, i, ratio * c.stiffness * w * ci * ci);
            }
        }
    }
    // contact penalties (crate::contact::harmonic)
    let pos = |node: usize| -> [f64; 2] {
        [
            mesh.nodes[node][0] + state.displacement[node][0],
            mesh.nodes[node][1] + state.displacement[node][1],
        ]
    };
    for c in problem.plate_contacts() {
        for (&node, &w) in c.nodes.iter().zip(&c.weights) {
            let block = plate_node_harmonic(c, pos(node), w, n);
            for d1 in 0..3 {
                let Some((i, ci)) = slots[3 * node + d1] else {
                    continue;
                };
                for d2 in 0..3 {
                    if let Some((j, cj)) = slots[3 * node + d2] {
                        if block[d1][d2] != 0.0 {
                            push(&mut k, i, j, ci * cj * block[d1][d2]);
                        }
                    }
                }
            }
        }
    }
    for c in problem.surface_contacts() {
        for pt in c.active(&pos) {
            let Ok(slave) = c.nodes.binary_search(&pt.nodes[0]) else {
                continue;
            };
            let mut coords = [0.0; 8];
            for (a, &node) in pt.nodes.iter().enumerate() {
                let x = pos(node);
                coords[2 * a] = x[0];
                coords[2 * a + 1] = x[1];
            }
            let block = surface_point_harmonic(c, &coords, pt.xi, c.weights[slave], n);
            let dofs: [Slot; 12] = std::array::from_fn(|d| slots[3 * pt.nodes[d / 3] + d % 3]);
            for (d1, s1) in dofs.iter().enumerate() {
                let Some((i, ci)) = *s1 else { continue };
                for (d2, s2) in dofs.iter().enumerate() {
                    if let Some((j, cj)) = *s2 {
                        push(&mut k, i, j, ci * cj * block[d1][d2]);
                    }
                }
            }
        }
    }
    Ok((k, n_free))
}

/// Inertia of `K_n` on the displacements (the element pressures'
/// constraints removed): `negative` counts the unstable harmonic-`n` modes.
pub fn harmonic_inertia<M: Material>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
    n: usize,
    lblt: &mut SparseLblt,
) -> Result<Inertia, ShellError> {
    let points = state_points(problem, state)?;
    inertia_from_points(problem, state, target, n, lblt, &points)
}

fn inertia_from_points<M: Material>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
    n: usize,
    lblt: &mut SparseLblt,
    points: &[HarmonicParts],
) -> Result<Inertia, ShellError> {
    let (k, n_free) = tangent_from_points(problem, state, target, n, points)?;
    // the scaling of the axisymmetric classification (stability.rs)
    let (l, p0, p_scale) = crate::stability::block_scales(problem);
    let d: Vec<f64> = (0..k.size)
        .map(|i| if i < n_free { l } else { p_scale })
        .collect();
    let full = lblt.factorize_scaled(&k, &d, 1.0 / (p0 * l * l * l))?;
    let m = k.size - n_free;
    if full.negative < m || full.positive < m {
        return Err(ShellError::LinearSolve {
            reason: format!(
                "harmonic {n}: KKT inertia {full:?} inconsistent with {m} pressure constraints"
            ),
        });
    }
    Ok(Inertia {
        positive: full.positive - m,
        negative: full.negative - m,
        zero: full.zero,
    })
}

/// The harmonics `1..=n_max` at `state`: `(n, inertia)` each.
pub fn harmonic_scan<M: Material + Sync>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
    n_max: usize,
) -> Result<Vec<(usize, Inertia)>, ShellError> {
    HarmonicScanner::default().scan(problem, state, target, n_max)
}

/// [`harmonic_scan`] along a path: one sparse LBLT per harmonic, so that
/// each keeps its symbolic analysis from state to state, and the harmonics
/// of a state factorised in parallel (rayon).
#[derive(Debug, Default)]
pub struct HarmonicScanner {
    lblt: Vec<SparseLblt>,
}

impl HarmonicScanner {
    /// The harmonics `1..=n_max` at `state`: `(n, inertia)` each.
    pub fn scan<M: Material + Sync>(
        &mut self,
        problem: &Problem<M>,
        state: &State,
        target: f64,
        n_max: usize,
    ) -> Result<Vec<(usize, Inertia)>, ShellError> {
        use rayon::prelude::*;
        let points = state_points(problem, state)?;
        if self.lblt.len() < n_max {
            self.lblt.resize_with(n_max, SparseLblt::default);
        }
        self.lblt[..n_max]
            .par_iter_mut()
            .enumerate()
            .map(|(k, lblt)| {
                let n = k + 1;
                Ok((
                    n,
                    inertia_from_points(problem, state, target, n, lblt, &points)?,
                ))
            })
            .collect()
    }

    /// Symbolic analyses computed so far (one per harmonic along a path).
    pub fn symbolic_factorisations(&self) -> usize {
        self.lblt.iter().map(|l| l.symbolic_factorisations).sum()
    }
}

/// A non-positive mode of `K_n` (pressure control: the volume constraint
/// does not act for `n >= 1`).
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicMode {
    /// The harmonic.
    pub n: usize,
    /// Rayleigh quotient `x^T K_n x / x^T x` of the unit mode (N/m per unit
    /// harmonic amplitude: the theta integral's weight included).
    pub eigenvalue: f64,
    /// Participation ratio over the free harmonic dofs
    /// ([`crate::stability::participation_ratio`]), the measure of
    /// [`crate::stability::free_modes`].
    pub participation: f64,
    /// Mesh-scale ([`crate::stability::LOCAL_MODE_PARTICIPATION`]).
    pub local: bool,
    /// Residual `|(lambda - sigma) T x - x|` of the unit mode, `T` the
    /// inverse of the shifted `K_n - sigma I` on the element constraints
    /// (convergence of the iteration).
    pub residual: f64,
    /// Per node, the amplitudes `(a, b, c)` of `(u_r cos, u_z cos,
    /// u_theta sin)(n theta)`, scaled to a largest entry of 1.
    pub shape: Vec<[f64; 3]>,
}

/// The negative modes of `K_n` at `state` (at most `count`, lowest
/// first), by subspace iteration on the inverse of the shifted KKT matrix
/// (the sparse LBLT factor of `K_n - sigma I`, `sigma` just below the
/// lowest eigenvalue, found from the inertia; each iterate satisfies the
/// element constraints) and a Rayleigh-Ritz step on `K_n`. Pass the
/// count of [`harmonic_inertia`].
pub fn harmonic_modes<M: Material>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
    n: usize,
    count: usize,
) -> Result<Vec<HarmonicMode>, ShellError> {
    let (k, n_free) = harmonic_tangent(problem, state, target, n)?;
    let (slots, _) = dof_map(problem, n);
    let mut lblt = SparseLblt::default();
    let (l, p0, p_scale) = crate::stability::block_scales(problem);
    let d: Vec<f64> = (0..k.size)
        .map(|i| if i < n_free { l } else { p_scale })
        .collect();
    let m = k.size - n_free;
    // a shift just below the lowest eigenvalue (Sylvester: the inertia of
    // K - sigma I counts the eigenvalues below sigma), so that the
    // iteration on (K - sigma I)^-1 finds the lowest modes first, however
    // far below zero the mesh-scale ones lie
    let diag_scale = k
        .rows
        .iter()
        .zip(&k.cols)
        .zip(&k.values)
        .filter(|((i, j), _)| i == j && **i < n_free)
        .fold(0.0_f64, |a, (_, v)| a.max(v.abs()));
    let mut shifted = k.clone();
    let mut factor_at = |sigma: f64, lblt: &mut SparseLblt| -> Result<usize, ShellError> {
        shifted.values.truncate(k.values.len());
        shifted.rows.truncate(k.rows.len());
        shifted.cols.truncate(k.cols.len());
        for i in 0..n_free {
            shifted.rows.push(i);
            shifted.cols.push(i);
            shifted.values.push(-sigma);
        }
        let inertia = lblt.factorize_scaled(&shifted, &d, 1.0 / (p0 * l * l * l))?;
        Ok(inertia.negative.saturating_sub(m))
    };
    let mut below = 0.0;
    let mut sigma = -1e-6 * diag_scale;
    for _ in 0..60 {
        if factor_at(sigma, &mut lblt)? == 0 {
            break;
        }
        below = sigma;
        sigma *= 2.0;
    }
    // bisect towards the lowest eigenvalue: sigma has none below it, `below`
    // has some
    for _ in 0..4 {
        let mid = 0.5 * (sigma + below);
        if factor_at(mid, &mut lblt)? == 0 {
            sigma = mid;
        } else {
            below = mid;
        }
    }
    // slightly under the lowest eigenvalue, not on it
    let sigma = sigma - 0.01 * (below - sigma).abs();
    factor_at(sigma, &mut lblt)?;
    let width = (count + 4).min(n_free);
    if width == 0 {
        return Ok(Vec::new());
    }
    let k_uu = |x: &[f64]| -> Vec<f64> {
        let mut y = vec![0.0; n_free];
        for ((&i, &j), &v) in k.rows.iter().zip(&k.cols).zip(&k.values) {
            if i < n_free && j < n_free {
                y[i] += v * x[j];
            }
        }
        y
    };
    // seeded start vectors, smooth in the dof index
    let start: Vec<Vec<f64>> = (0..width)
        .map(|c| {
            (0..n_free)
                .map(|i| ((i as f64 + 1.0) * (c as f64 + 1.0) * 0.618_033_988_749_895).sin())
                .collect()
        })
        .collect();
    let orthonormalise = |vs: &mut Vec<Vec<f64>>| {
        for c in 0..vs.len() {
            for prev in 0..c {
                let dot: f64 = vs[c].iter().zip(&vs[prev]).map(|(a, b)| a * b).sum();
                let (head, tail) = vs.split_at_mut(c);
                for (x, y) in tail[0].iter_mut().zip(&head[prev]) {
                    *x -= dot * y;
                }
            }
            let norm = vs[c].iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm > 0.0 {
                vs[c].iter_mut().for_each(|x| *x /= norm);
            }
        }
    };
    let apply = |x: &[f64]| -> Result<Vec<f64>, ShellError> {
        let mut rhs = vec![0.0; k.size];
        rhs[..n_free].copy_from_slice(x);
        let mut y = lblt.solve(&rhs)?;
        y.truncate(n_free);
        Ok(y)
    };
    let apply_all = |b: &[Vec<f64>]| -> Result<Vec<Vec<f64>>, ShellError> {
        b.iter().map(|x| apply(x)).collect()
    };
    let mut basis = apply_all(&start)?;
    orthonormalise(&mut basis);
    let mut ritz: Vec<(f64, Vec<f64>)> = Vec::new();
    // residuals of the Ritz pairs, from the same solves that start the
    // next iteration (the basis is the Ritz vectors)
    let residuals_of = |ritz: &[(f64, Vec<f64>)], tb: &[Vec<f64>]| -> Vec<f64> {
        ritz.iter()
            .zip(tb)
            .map(|((lam, v), tv)| ritz_residual(tv, lam - sigma, v))
            .collect()
    };
    let mut residuals: Option<Vec<f64>> = None;
    for _ in 0..60 {
        let tb = apply_all(&basis)?;
        if !ritz.is_empty() {
            let r = residuals_of(&ritz, &tb);
            let converged = r.iter().take(count).all(|x| *x < 1e-7);
            residuals = Some(r);
            if converged {
                break;
            }
        }
        let mut next = tb;
        orthonormalise(&mut next);
        basis = next;
        // Rayleigh-Ritz on the span
        let kb: Vec<Vec<f64>> = basis.iter().map(|x| k_uu(x)).collect();
        let h = faer::Mat::<f64>::from_fn(width, width, |i, j| {
            0.5 * (dot(&basis[i], &kb[j]) + dot(&basis[j], &kb[i]))
        });
        let evd = h
            .self_adjoint_eigen(faer::Side::Lower)
            .map_err(|e| ShellError::LinearSolve {
                reason: format!("harmonic {n} Ritz step: {e:?}"),
            })?;
        let s = evd.S().column_vector();
        let u = evd.U();
        ritz = (0..width)
            .map(|c| {
                let v: Vec<f64> = (0..n_free)
                    .map(|i| (0..width).map(|r| basis[r][i] * u[(r, c)]).sum())
                    .collect();
                (s[c], v)
            })
            .collect();
        basis = ritz.iter().map(|(_, v)| v.clone()).collect();
        residuals = None;
    }
    let residuals = match residuals {
        Some(r) => r,
        // the iterations ran out after a Ritz step: its residuals
        None => residuals_of(&ritz, &apply_all(&basis)?),
    };
    let mut out = Vec::new();
    for ((lambda, v), residual) in ritz
        .into_iter()
        .zip(residuals)
        .filter(|((lam, _), _)| *lam < 0.0)
        .take(count)
    {
        let participation = crate::stability::participation_ratio(&v);
        let mut shape: Vec<[f64; 3]> = (0..problem.mesh.nodes.len())
            .map(|node| {
                std::array::from_fn(|c| slots[3 * node + c].map_or(0.0, |(i, ci)| ci * v[i]))
            })
            .collect();
        let big = shape
            .iter()
            .flatten()
            .fold(0.0_f64, |m, x| if x.abs() > m.abs() { *x } else { m });
        if big != 0.0 {
            shape.iter_mut().flatten().for_each(|x| *x /= big);
        }
        out.push(HarmonicMode {
            n,
            eigenvalue: lambda,
            participation,
            local: participation < crate::stability::LOCAL_MODE_PARTICIPATION,
            residual,
            shape,
        });
    }
    Ok(out)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `|lambda T v - v|` for the unit Ritz vector `v` and `tv = T v`, `T`
/// the inverse of `K_n - sigma I` on the constraint null space and
/// `lambda` the shifted eigenvalue: zero for an eigenpair, and it needs no
/// projection onto that space.
fn ritz_residual(tv: &[f64], lambda: f64, v: &[f64]) -> f64 {
    tv.iter()
        .zip(v)
        .map(|(t, x)| (lambda * t - x).powi(2))
        .sum::<f64>()
        .sqrt()
}
