//! Stability of a converged state from the inertia of the tangent.
//!
//! The tangent is a KKT matrix `A = [[K, B^T], [B, 0]]` (displacements first,
//! then the `m` multipliers: element pressures and, where counted, the
//! control multiplier). For `B` of full row rank `m`, Sylvester's law of
//! inertia with a null-space basis `Z` of `B` gives
//!
//! `inertia(A) = inertia(Z^T K Z) + (m, m, 0)`  (positive, negative, zero),
//!
//! so the number of negative eigenvalues of `K` restricted to `null(B)` is
//! `n_neg(A) - m`. [`kkt_inertia`] counts the eigenvalues of `A` (dense
//! symmetric eigenvalue decomposition, faer); [`restricted_eigen`] computes
//! `Z^T K Z` explicitly (full QR of `B^T`) for eigenvalues and modes.
//!
//! For the states of a [`Problem`] the inertia of `A` comes from a sparse
//! Bunch-Kaufman `L B L^T` factorisation ([`crate::solver::ldlt`],
//! [`StabilityAnalyser`], [`state_stability_sparse`]; milliseconds on the
//! default single-shell mesh) or, for verification, from the dense
//! eigenvalues ([`state_stability_dense`]); both factorise the same
//! symmetrically scaled tangent ([`tangent_scaling`]).
//!
//! [`state_stability`] applies both counts to a [`Problem`]:
//! * *controlled*: all constraints, the control one included (stability
//!   under the prescribed volume / pole displacement);
//! * *free*: the control row and column dropped (stability under the
//!   conjugate load held fixed: pressure control, or a dead pole force;
//!   at `P = 0` / `F = 0` this is stability of the unloaded shell).

use faer::{Mat, Side};
use serde::{Deserialize, Serialize};

use crate::assembly::{Problem, State, Tangent};
use crate::element::q9p1::PRESSURE_DOFS;
use crate::error::ShellError;
use crate::material::Material;
use crate::solver::ldlt::SparseLblt;

/// Eigenvalue counts of a symmetric matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Inertia {
    /// Eigenvalues `> tol`.
    pub positive: usize,
    /// Eigenvalues `< -tol`.
    pub negative: usize,
    /// Eigenvalues with `|lambda| <= tol`.
    pub zero: usize,
}

fn lin_err(reason: String) -> ShellError {
    ShellError::LinearSolve { reason }
}

/// Sorted eigenvalues of the symmetric matrix `a` (lower triangle read).
pub fn symmetric_eigenvalues(a: &Mat<f64>) -> Result<Vec<f64>, ShellError> {
    if a.nrows() != a.ncols() {
        return Err(lin_err(format!(
            "{}x{} is not square",
            a.nrows(),
            a.ncols()
        )));
    }
    let ev = a
        .self_adjoint_eigenvalues(Side::Lower)
        .map_err(|e| lin_err(format!("eigenvalues: {e:?}")))?;
    if ev.iter().all(|v| v.is_finite()) {
        Ok(ev)
    } else {
        Err(lin_err("non-finite eigenvalues".into()))
    }
}

/// Inertia of the symmetric `a`; eigenvalues with `|lambda| <= rel_tol max|lambda|` count as zero.
pub fn inertia(a: &Mat<f64>, rel_tol: f64) -> Result<Inertia, ShellError> {
    let ev = symmetric_eigenvalues(a)?;
    let tol = rel_tol * ev.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    Ok(Inertia {
        positive: ev.iter().filter(|&&v| v > tol).count(),
        negative: ev.iter().filter(|&&v| v < -tol).count(),
        zero: ev.iter().filter(|&&v| v.abs() <= tol).count(),
    })
}

/// Inertia of `K` restricted to `null(B)` from the inertia of the KKT
/// matrix `a` whose last `m` rows/columns are the constraints (`B` assumed
/// of full rank; fails if the counts contradict that).
pub fn kkt_inertia(a: &Mat<f64>, m: usize, rel_tol: f64) -> Result<Inertia, ShellError> {
    restrict_kkt(inertia(a, rel_tol)?, m)
}

/// Eigenvalues (ascending) and modes of `Z^T K Z`, `Z` an orthonormal basis of
/// `null(B)` (from the full QR of `B^T`), for the KKT matrix `a` with `m`
/// trailing constraint rows. Modes are returned in the displacement space
/// (`Z y`, unit norm), one column per eigenvalue.
pub fn restricted_eigen(a: &Mat<f64>, m: usize) -> Result<(Vec<f64>, Mat<f64>), ShellError> {
    let n = a.nrows();
    if a.ncols() != n || m > n {
        return Err(lin_err(format!(
            "bad KKT shape {n}x{} with m = {m}",
            a.ncols()
        )));
    }
    let nu = n - m;
    let k = a.submatrix(0, 0, nu, nu).to_owned();
    let bt = a.submatrix(0, nu, nu, m).to_owned();
    let q = bt.qr().compute_Q();
    let z = q.submatrix(0, m, nu, nu - m).to_owned();
    let kz = &k * &z;
    let zkz = z.transpose() * &kz;
    let sym = Mat::<f64>::from_fn(nu - m, nu - m, |i, j| 0.5 * (zkz[(i, j)] + zkz[(j, i)]));
    let evd = sym
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| lin_err(format!("restricted eigen: {e:?}")))?;
    let s = evd.S().column_vector();
    let values: Vec<f64> = (0..nu - m).map(|i| s[i]).collect();
    let modes = &z * evd.U();
    Ok((values, modes))
}

/// Participation ratio `(sum v_i^2)^2 / (N sum v_i^4)` of a mode over its
/// `N` entries: about 1/N for a mode on one dof, O(1) for a global one.
pub fn participation_ratio(v: &[f64]) -> f64 {
    let s2: f64 = v.iter().map(|x| x * x).sum();
    let s4: f64 = v.iter().map(|x| x.powi(4)).sum();
    if s4 > 0.0 {
        s2 * s2 / (v.len() as f64 * s4)
    } else {
        0.0
    }
}

/// Stability counts of a converged state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stability {
    /// Inertia of `K` on the null space of all constraints (control included).
    pub controlled: Inertia,
    /// Inertia with the control constraint dropped (conjugate load fixed).
    pub free: Inertia,
}

impl Stability {
    /// Stable under the prescribed control (no negative or zero eigenvalue).
    pub fn stable_controlled(&self) -> bool {
        self.controlled.negative == 0 && self.controlled.zero == 0
    }

    /// Stable with the conjugate load held fixed.
    pub fn stable_free(&self) -> bool {
        self.free.negative == 0 && self.free.zero == 0
    }
}

/// Relative zero tolerance of [`state_stability`].
pub const ZERO_TOLERANCE: f64 = 1e-11;

/// Diagonal scaling `(d, s)` of the tangent of `problem`: [`scaled_dense_tangent`]
/// and the sparse path factorise `s D A D` with `D = diag(d)`.
///
/// Displacements `d = L` (the mesh length scale), element pressures
/// `d = p_0`, the control multiplier `d = p_0 L^3 / c` with `c` its residual
/// scale in [`Problem::residual_norm`] (`L^3` for a volume, `L` for a
/// displacement), and `s = 1 / (p_0 L^3)`, so that every block is O(1).
pub fn tangent_scaling<M: Material>(problem: &Problem<M>) -> (Vec<f64>, f64) {
    let n = problem.unknowns();
    let nu = problem.free_displacements();
    let (l, p0, p_scale) = block_scales(problem);
    let mut unit = vec![0.0; n];
    unit[n - 1] = 1.0;
    let control_scale = 1.0 / problem.residual_norm(&unit);
    let d: Vec<f64> = (0..n)
        .map(|i| {
            if i < nu {
                l
            } else if i < n - 1 {
                p_scale
            } else {
                p0 * l * l * l / control_scale
            }
        })
        .collect();
    (d, 1.0 / (p0 * l * l * l))
}

/// The scales of [`tangent_scaling`]: the mesh length `L`, the material's
/// reference pressure `p_0` and the element pressures' scale.
pub(crate) fn block_scales<M: Material>(problem: &Problem<M>) -> (f64, f64, f64) {
    let l = problem.mesh.length_scale();
    let p0 = problem
        .material
        .reference_pressure()
        .abs()
        .max(f64::MIN_POSITIVE);
    // the pressure block's pivots are about -B K^-1 B^T: a dilatation
    // penalty kappa stiffens K along B, so the pressures are scaled up by
    // sqrt(1 + kappa / p0) to keep those pivots O(1) (otherwise thin
    // shells' fall under the relative zero tolerance)
    let p_scale = p0 * (1.0 + problem.material.dilatation_penalty().max(0.0) / p0).sqrt();
    (l, p0, p_scale)
}

/// [`tangent_scaling`] adjusted to the tangent `k` where a penalty makes a
/// row stiff: the `z` dofs of nodes kept on a base
/// ([`Problem::with_base_contact`]) and the dofs of the nodes of surface
/// contacts ([`Problem::with_surface_contact`]) and plate contacts
/// ([`Problem::with_plate_contact`]) get `d_i = min(L, 1/sqrt(s K_ii))`, so
/// that their scaled diagonal is at most 1 and the relative zero tolerance
/// is not measured against the penalty (any diagonal `D` keeps the
/// inertia, Sylvester). Without a base it is [`tangent_scaling`].
pub fn tangent_scaling_for<M: Material>(problem: &Problem<M>, k: &Tangent) -> (Vec<f64>, f64) {
    let (mut d, s) = tangent_scaling(problem);
    // penalty nodes: a base and both sides of every surface contact
    let mut nodes: Vec<(usize, usize)> = Vec::new();
    if let Some(contact) = problem.base_contact() {
        nodes.extend(contact.nodes.iter().map(|&n| (n, 1)));
    }
    for c in problem.surface_contacts() {
        for &n in c.nodes.iter().chain(c.master.iter().flatten()) {
            nodes.push((n, 0));
            nodes.push((n, 1));
        }
    }
    for c in problem.plate_contacts() {
        for &n in &c.nodes {
            nodes.push((n, 0));
            nodes.push((n, 1));
        }
    }
    if nodes.is_empty() {
        return (d, s);
    }
    // the diagonal of the contact rows (duplicate triplets summed)
    let mut diag: Vec<Option<f64>> = vec![None; d.len()];
    for (n, comp) in nodes {
        if let Some(i) = problem.equation(n, comp).filter(|&i| i < d.len()) {
            diag[i] = Some(0.0);
        }
    }
    for ((&i, &j), &v) in k.rows.iter().zip(&k.cols).zip(&k.values) {
        if i == j {
            if let Some(Some(kii)) = diag.get_mut(i) {
                *kii += v;
            }
        }
    }
    for (di, kii) in d.iter_mut().zip(&diag) {
        if let Some(kii) = kii.filter(|&kii| kii > 0.0) {
            *di = di.min(1.0 / (s * kii).sqrt());
        }
    }
    (d, s)
}

/// Symmetrically scaled dense tangent `s D A D` at `state` ([`tangent_scaling_for`]);
/// the scaling changes no inertia (Sylvester).
pub fn scaled_dense_tangent<M: Material>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
) -> Result<Mat<f64>, ShellError> {
    let ev = problem.evaluate(state, target, true)?;
    let k = ev
        .tangent
        .ok_or_else(|| lin_err("tangent missing".into()))?;
    scale_dense(problem, &k)
}

fn scale_dense<M: Material>(problem: &Problem<M>, k: &Tangent) -> Result<Mat<f64>, ShellError> {
    let (d, s) = tangent_scaling_for(problem, k);
    let k = k.to_dense();
    let n = k.nrows();
    if d.len() != n {
        return Err(lin_err(format!("tangent {n}x{n} vs {} unknowns", d.len())));
    }
    Ok(Mat::from_fn(n, n, |i, j| k[(i, j)] * d[i] * d[j] * s))
}

fn dense_stability<M: Material>(
    problem: &Problem<M>,
    k: &Tangent,
) -> Result<Stability, ShellError> {
    let a = scale_dense(problem, k)?;
    let n = a.nrows();
    let m_p = PRESSURE_DOFS * problem.mesh.elements.len();
    let free = kkt_inertia(
        &a.submatrix(0, 0, n - 1, n - 1).to_owned(),
        m_p,
        ZERO_TOLERANCE,
    )?;
    // pressure control pins the last unknown: no constraint, the free counts
    let controlled = if matches!(problem.control(), crate::assembly::Control::Pressure) {
        free
    } else {
        kkt_inertia(&a, m_p + 1, ZERO_TOLERANCE)?
    };
    Ok(Stability { controlled, free })
}

/// [`Stability`] of `state` (converged for `target`): [`state_stability_sparse`]
/// (falling back to [`state_stability_dense`] should the sparse LBLT break down).
pub fn state_stability<M: Material>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
) -> Result<Stability, ShellError> {
    StabilityAnalyser::default().classify(problem, state, target)
}

/// [`Stability`] of `state` from the dense symmetric eigenvalues of the
/// scaled KKT tangent ([`scaled_dense_tangent`], `O(n^3)`: seconds on the
/// default single-shell mesh); the reference for [`state_stability_sparse`].
pub fn state_stability_dense<M: Material>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
) -> Result<Stability, ShellError> {
    let k = problem
        .evaluate(state, target, true)?
        .tangent
        .ok_or_else(|| lin_err("tangent missing".into()))?;
    dense_stability(problem, &k)
}

/// [`Stability`] of `state` from sparse LBLT factorisations
/// ([`crate::solver::ldlt::SparseLblt`]) of the same scaled tangent as
/// [`state_stability_dense`], without dense fallback. For many states of one
/// problem use a [`StabilityAnalyser`] (symbolic analyses reused).
pub fn state_stability_sparse<M: Material>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
) -> Result<Stability, ShellError> {
    let mut analyser = StabilityAnalyser {
        dense_fallback: false,
        ..Default::default()
    };
    analyser.classify(problem, state, target)
}

/// Inertia of `K` on `null(B)` from the full KKT inertia `full` with `m`
/// full-rank constraints; fails if the counts contradict that.
fn restrict_kkt(full: Inertia, m: usize) -> Result<Inertia, ShellError> {
    if full.negative < m || full.positive < m {
        return Err(lin_err(format!(
            "KKT inertia {full:?} inconsistent with {m} full-rank constraints"
        )));
    }
    Ok(Inertia {
        positive: full.positive - m,
        negative: full.negative - m,
        zero: full.zero,
    })
}

/// Reusable sparse stability classification of the states of one problem
/// (e.g. every step of a continuation).
///
/// Holds two [`SparseLblt`] factorisations with their symbolic analyses:
/// one of the full scaled KKT tangent `s D A D` ([`tangent_scaling`];
/// *controlled*: inertia minus `m_p + 1` constraints), and one of the
/// tangent with the control row and column dropped (*free*: minus `m_p`),
/// whose triplets are the full ones filtered, hence also a fixed pattern.
/// The counts equal those of [`state_stability_dense`] (same scaling, same
/// relative zero tolerance [`ZERO_TOLERANCE`], applied to the LBLT pivots
/// instead of the eigenvalues).
///
/// ```no_run
/// # use shell::stability::StabilityAnalyser;
/// # fn demo(problem: &shell::Problem<shell::NeoHookean>, states: &[(shell::State, f64)]) -> Result<(), shell::ShellError> {
/// let mut analyser = StabilityAnalyser::default();
/// for (state, target) in states {
///     let s = analyser.classify(problem, state, *target)?;
///     println!("{} negative (control held)", s.controlled.negative);
/// }
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct StabilityAnalyser {
    /// Full KKT tangent (control constraint included).
    pub controlled: SparseLblt,
    /// Tangent without the control row and column.
    pub free: SparseLblt,
    /// On an LBLT breakdown (a zero pivot the intranode pivoting could not
    /// avoid), classify with the dense eigenvalues instead of failing (default true).
    pub dense_fallback: bool,
    /// Classifications that fell back to the dense eigenvalues.
    pub dense_fallbacks: usize,
    free_tangent: Tangent,
}

impl Default for StabilityAnalyser {
    fn default() -> Self {
        Self {
            controlled: SparseLblt::new(ZERO_TOLERANCE),
            free: SparseLblt::new(ZERO_TOLERANCE),
            dense_fallback: true,
            dense_fallbacks: 0,
            free_tangent: Tangent {
                size: 0,
                rows: Vec::new(),
                cols: Vec::new(),
                values: Vec::new(),
            },
        }
    }
}

impl StabilityAnalyser {
    /// Symbolic analyses done so far by both factorisations (2 for one problem).
    pub fn symbolic_factorisations(&self) -> usize {
        self.controlled.symbolic_factorisations + self.free.symbolic_factorisations
    }

    /// [`Stability`] of `state` (converged for `target`): evaluates the tangent
    /// and calls [`Self::classify_tangent`].
    pub fn classify<M: Material>(
        &mut self,
        problem: &Problem<M>,
        state: &State,
        target: f64,
    ) -> Result<Stability, ShellError> {
        let k = problem
            .evaluate(state, target, true)?
            .tangent
            .ok_or_else(|| lin_err("tangent missing".into()))?;
        self.classify_tangent(problem, &k)
    }

    /// [`Stability`] from the (unscaled) tangent `k` of `problem`, as
    /// returned by [`Problem::evaluate`].
    pub fn classify_tangent<M: Material>(
        &mut self,
        problem: &Problem<M>,
        k: &Tangent,
    ) -> Result<Stability, ShellError> {
        match self.classify_sparse(problem, k) {
            Err(ShellError::LinearSolve { .. }) if self.dense_fallback => {
                self.dense_fallbacks += 1;
                dense_stability(problem, k)
            }
            r => r,
        }
    }

    fn classify_sparse<M: Material>(
        &mut self,
        problem: &Problem<M>,
        k: &Tangent,
    ) -> Result<Stability, ShellError> {
        let n = k.size;
        let (d, s) = tangent_scaling_for(problem, k);
        if d.len() != n || n < 2 {
            return Err(ShellError::InvalidInput(format!(
                "tangent {n}x{n} vs {} unknowns",
                d.len()
            )));
        }
        let m_p = PRESSURE_DOFS * problem.mesh.elements.len();
        // under pressure control the last unknown is pinned (unit diagonal,
        // no coupling), not a constraint: both counts are the free ones
        let pinned = matches!(problem.control(), crate::assembly::Control::Pressure);
        let controlled = if pinned {
            None
        } else {
            Some(restrict_kkt(
                self.controlled.factorize_scaled(k, &d, s)?,
                m_p + 1,
            )?)
        };
        let last = n - 1;
        let f = &mut self.free_tangent;
        f.size = last;
        f.rows.clear();
        f.cols.clear();
        f.values.clear();
        for ((&i, &j), &v) in k.rows.iter().zip(&k.cols).zip(&k.values) {
            if i != last && j != last {
                f.rows.push(i);
                f.cols.push(j);
                f.values.push(v);
            }
        }
        let free = restrict_kkt(self.free.factorize_scaled(f, &d[..last], s)?, m_p)?;
        Ok(Stability {
            controlled: controlled.unwrap_or(free),
            free,
        })
    }
}

/// Seeded random matrices shared by the tests of this module and of
/// [`crate::solver::ldlt`].
#[cfg(test)]
pub(crate) mod test_matrices {
    use faer::Mat;

    /// Seeded uniform numbers in `[-0.5, 0.5)`.
    pub(crate) fn rng(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        }
    }

    /// Random symmetric indefinite `K` (shifted) and random full-rank `B`.
    pub(crate) fn kkt(n: usize, m: usize, shift: f64, seed: u64) -> Mat<f64> {
        let mut r = rng(seed);
        let g = Mat::<f64>::from_fn(n, n, |_, _| r());
        let b = Mat::<f64>::from_fn(m, n, |_, _| r());
        Mat::from_fn(n + m, n + m, |i, j| match (i < n, j < n) {
            (true, true) => 0.5 * (g[(i, j)] + g[(j, i)]) + if i == j { shift } else { 0.0 },
            (true, false) => b[(j - n, i)],
            (false, true) => b[(i - n, j)],
            (false, false) => 0.0,
        })
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::test_matrices::kkt;
    use super::*;

    #[test]
    fn kkt_inertia_rule_matches_explicit_null_space() {
        let mut seen_negative = false;
        for (case, &(n, m, shift)) in [
            (12, 3, 0.0),
            (20, 7, 0.6),
            (30, 10, -0.4),
            (25, 1, 1.2),
            (40, 15, 0.2),
        ]
        .iter()
        .enumerate()
        {
            let a = kkt(n, m, shift, 11 + case as u64);
            let rule = kkt_inertia(&a, m, 1e-12).unwrap();
            let (vals, modes) = restricted_eigen(&a, m).unwrap();
            assert_eq!(vals.len(), n - m);
            let neg = vals.iter().filter(|&&v| v < 0.0).count();
            assert_eq!(rule.negative, neg, "case {case}");
            assert_eq!(rule.positive, n - m - neg, "case {case}");
            assert_eq!(rule.zero, 0);
            seen_negative |= neg > 0 && neg < n - m;
            // modes lie in null(B) and are eigenvectors of K
            for c in 0..n - m {
                for q in 0..m {
                    let bv: f64 = (0..n).map(|i| a[(n + q, i)] * modes[(i, c)]).sum();
                    assert!(bv.abs() < 1e-10, "B v = {bv:e}");
                }
            }
        }
        assert!(seen_negative);
    }

    #[test]
    fn participation_ratio_limits() {
        let mut v = vec![0.0; 100];
        v[3] = 1.0;
        assert!((participation_ratio(&v) - 0.01).abs() < 1e-15);
        assert!((participation_ratio(&[0.5; 100]) - 1.0).abs() < 1e-12);
    }
}

/// A non-positive mode of the tangent under pressure control.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Eigenvalue of the scaled `Z^T K Z` ([`scaled_dense_tangent`] units).
    pub eigenvalue: f64,
    /// Participation ratio over the displacement dofs ([`participation_ratio`]).
    pub participation: f64,
    /// Classified as mesh-scale (localised on a few surface nodes, the
    /// crease-like or spurious modes of spec section 3) rather than global.
    pub local: bool,
}

/// Participation ratio below which a mode counts as mesh-scale: a mode on
/// about 2 % of the displacement dofs or fewer. Global modes of the shells
/// studied here have ratios of 0.1 and more.
pub const LOCAL_MODE_PARTICIPATION: f64 = 0.02;

/// The negative (and zero) modes of `state` with the control constraint
/// dropped (the conjugate load held fixed: pressure control for a volume
/// problem), from the dense restricted eigenproblem ([`restricted_eigen`]),
/// each with its participation ratio and classification. Dense: about a
/// second on the default single-shell mesh, meant for the few stationary
/// states of an analysis.
pub fn free_modes<M: Material>(
    problem: &Problem<M>,
    state: &State,
    target: f64,
) -> Result<Vec<Mode>, ShellError> {
    let a = scaled_dense_tangent(problem, state, target)?;
    let n = a.nrows();
    let m_p = PRESSURE_DOFS * problem.mesh.elements.len();
    let free = a.submatrix(0, 0, n - 1, n - 1).to_owned();
    let (values, modes) = restricted_eigen(&free, m_p)?;
    let scale = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let tol = ZERO_TOLERANCE * scale;
    let mut out = Vec::new();
    for (c, &lambda) in values.iter().enumerate() {
        if lambda > tol {
            break;
        }
        let v: Vec<f64> = (0..modes.nrows()).map(|i| modes[(i, c)]).collect();
        let participation = participation_ratio(&v);
        out.push(Mode {
            eigenvalue: lambda,
            participation,
            local: participation < LOCAL_MODE_PARTICIPATION,
        });
    }
    Ok(out)
}
