//! Sparse symmetric indefinite factorisation `P A P^T = L B L^T` (faer's
//! supernodal Bunch-Kaufman, pivoting within supernodes) of the KKT tangent,
//! for its inertia (stability, [`crate::stability`]) and for solves.
//!
//! * **Pattern and symbolic analysis** are computed once per triplet index
//!   sequence (the lower triangle of the triplets plus an explicit diagonal,
//!   compressed with an argsort as in [`crate::solver::linear`]) and reused
//!   while the sequence is unchanged ([`SparseLblt::symbolic_factorisations`]
//!   counts them).
//! * **Ordering** ([`kkt_ordering`]): AMD, then every zero-diagonal index (the
//!   multipliers) moved to just after the last of its nonzero-diagonal
//!   neighbours. faer pivots only *inside* a supernode, so a multiplier
//!   eliminated before its couplings (plain AMD does that for low-degree
//!   multipliers) is an exact zero 1x1 pivot and the factor breaks down.
//! * **Supernodal path forced** (`SupernodalThreshold::FORCE_SUPERNODAL`):
//!   for the simplicial structure faer's `factorize_numeric_intranode_lblt`
//!   silently runs an unpivoted `L D L^T`.
//! * **Inertia** (Sylvester: `A` and `B` have the same inertia) from the
//!   eigenvalues of the 1x1 and 2x2 diagonal blocks of `B`: a 1x1 block counts
//!   by its sign; a 2x2 block with negative determinant counts one negative
//!   and one positive, one with positive determinant twice the sign of its
//!   trace. A block eigenvalue `lambda` counts as zero if
//!   `|lambda| <= zero_tolerance * max |lambda|` (max over all blocks). Block
//!   eigenvalues are pivots, not eigenvalues of `A`: the zero count flags a
//!   (numerically) singular pivot, which at a simple singular point is the one
//!   that changes sign; the sign counts are exact for a nonsingular `A`.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::lblt::factor::LbltParams;
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::supernodal::SupernodalIntranodeLbltRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, IntranodeLbltRef, SymbolicCholesky,
    SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::{amd, SupernodalThreshold};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side, Spec};

use crate::assembly::Tangent;
use crate::error::ShellError;
use crate::stability::Inertia;

fn lin_err(reason: String) -> ShellError {
    ShellError::LinearSolve { reason }
}

/// Fill-reducing elimination order `(forward, inverse)` (`forward[k]` = the
/// index eliminated `k`-th) for the intranode-pivoted LBLT of a KKT matrix.
///
/// AMD ([`amd::order_maybe_unsorted`]) on the pattern; then every index with
/// a zero diagonal (no diagonal triplet, or diagonal triplets summing to
/// zero in `values`: the multipliers) moves to just after the last of its
/// nonzero-diagonal neighbours (or stays where it is if AMD put it later);
/// the order is otherwise kept. When a multiplier is eliminated, its whole
/// coupling row is then in the eliminated leading block, so its pivot is
/// (generically) nonzero; eliminated before its couplings, its 1x1 pivot
/// would be an exact zero that pivoting within a supernode cannot avoid.
pub fn kkt_ordering(
    n: usize,
    rows: &[usize],
    cols: &[usize],
    values: &[f64],
    lower: SymbolicSparseColMatRef<'_, usize>,
) -> Result<(Vec<usize>, Vec<usize>), ShellError> {
    let mut fwd = vec![0usize; n];
    let mut inv = vec![0usize; n];
    let req = amd::order_maybe_unsorted_scratch::<usize>(n, lower.compute_nnz());
    let mut mem = MemBuffer::try_new(req).map_err(|_| lin_err("AMD workspace".into()))?;
    amd::order_maybe_unsorted(
        &mut fwd,
        &mut inv,
        lower,
        amd::Control::default(),
        MemStack::new(&mut mem),
    )
    .map_err(|e| lin_err(format!("AMD ordering: {e:?}")))?;
    let mut has_diag = vec![false; n];
    let mut diag = vec![0.0; n];
    for ((&i, &j), &v) in rows.iter().zip(cols).zip(values) {
        if i == j {
            has_diag[i] = true;
            diag[i] += v;
        }
    }
    let zero_diag: Vec<bool> = (0..n).map(|i| !has_diag[i] || diag[i] == 0.0).collect();
    // sort key (position, after that position)
    let mut key: Vec<(usize, bool)> = (0..n).map(|i| (inv[i], false)).collect();
    for (&i, &j) in rows.iter().zip(cols) {
        if i != j && zero_diag[i] && !zero_diag[j] && inv[j] >= key[i].0 {
            key[i] = (inv[j], true);
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| (key[i], inv[i]));
    for (pos, &i) in order.iter().enumerate() {
        inv[i] = pos;
    }
    Ok((order, inv))
}

/// Cached structure of one triplet index sequence.
#[derive(Debug)]
struct Pattern {
    n: usize,
    rows: Vec<usize>,
    cols: Vec<usize>,
    /// Triplet index of every lower-triangle entry (then `n` diagonal zeros follow).
    keep: Vec<usize>,
    lower: SymbolicSparseColMat<usize>,
    argsort: Argsort<usize>,
    symbolic: SymbolicCholesky<usize>,
}

/// Numeric factor of the last factorisation.
#[derive(Debug)]
struct Factor {
    values: Vec<f64>,
    subdiag: Vec<f64>,
    perm_fwd: Vec<usize>,
    perm_inv: Vec<usize>,
    /// `(d, s)` when `s D A D` was factorised.
    scale: Option<(Vec<f64>, f64)>,
    inertia: Inertia,
    stats: LbltStats,
}

/// Figures of the last factorisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LbltStats {
    /// Order of the matrix.
    pub size: usize,
    /// Supernodes.
    pub supernodes: usize,
    /// Largest supernode (columns).
    pub largest_supernode: usize,
    /// Stored entries of `L` (supernode blocks).
    pub factor_entries: usize,
    /// 2x2 blocks of `B`.
    pub two_by_two_blocks: usize,
    /// Smallest `|lambda|` over the eigenvalues of the diagonal blocks of `B`.
    pub min_pivot: f64,
    /// Largest `|lambda|` over the eigenvalues of the diagonal blocks of `B`.
    pub max_pivot: f64,
}

/// Sparse Bunch-Kaufman `L B L^T` of a symmetric (indefinite) matrix given as
/// triplets (duplicates summed, both triangles present; only `row >= col`
/// entries are read). See the [module docs](self).
///
/// ```no_run
/// # use shell::solver::ldlt::SparseLblt;
/// # fn demo(k: &shell::assembly::Tangent, b: &[f64]) -> Result<(), shell::ShellError> {
/// let mut lblt = SparseLblt::new(1e-11);
/// let inertia = lblt.factorize(k)?; // symbolic analysis on the first call only
/// let x = lblt.solve(b)?; // K x = b with the same factor
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct SparseLblt {
    /// Relative zero tolerance of the inertia (see the [module docs](self)).
    pub zero_tolerance: f64,
    /// Symbolic analyses (ordering + supernodal structure) computed so far.
    pub symbolic_factorisations: usize,
    pattern: Option<Pattern>,
    factor: Option<Factor>,
    lower_values: Vec<f64>,
}

impl Default for SparseLblt {
    /// Zero tolerance [`crate::stability::ZERO_TOLERANCE`].
    fn default() -> Self {
        Self::new(crate::stability::ZERO_TOLERANCE)
    }
}

impl SparseLblt {
    /// An empty factorisation with the relative zero tolerance `zero_tolerance`.
    pub fn new(zero_tolerance: f64) -> Self {
        Self {
            zero_tolerance,
            symbolic_factorisations: 0,
            pattern: None,
            factor: None,
            lower_values: Vec::new(),
        }
    }

    /// Factorises `a` and returns its inertia.
    pub fn factorize(&mut self, a: &Tangent) -> Result<Inertia, ShellError> {
        self.factorize_impl(a, None)
    }

    /// Factorises the symmetrically scaled `s D A D` (`D = diag(d)`; the
    /// same inertia as `A`, but the zero tolerance applies to the scaled
    /// pivots) and returns its inertia. [`Self::solve`] still solves `A x = b`.
    pub fn factorize_scaled(
        &mut self,
        a: &Tangent,
        d: &[f64],
        s: f64,
    ) -> Result<Inertia, ShellError> {
        self.factorize_impl(a, Some((d, s)))
    }

    /// Inertia of the last successful factorisation.
    pub fn inertia(&self) -> Option<Inertia> {
        self.factor.as_ref().map(|f| f.inertia)
    }

    /// Figures of the last successful factorisation.
    pub fn stats(&self) -> Option<LbltStats> {
        self.factor.as_ref().map(|f| f.stats)
    }

    /// Solves `A x = b` with the last factorisation (of `A`, or of its
    /// scaled copy); fails without one, or on a non-finite solution
    /// (singular `A`).
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, ShellError> {
        let (p, f) = match (&self.pattern, &self.factor) {
            (Some(p), Some(f)) => (p, f),
            _ => return Err(lin_err("no LBLT factorisation".into())),
        };
        let n = p.n;
        if b.len() != n {
            return Err(lin_err(format!(
                "matrix {n}x{n} vs right-hand side {}",
                b.len()
            )));
        }
        // (s D A D) y = s D b, x = D y
        let mut x: Vec<f64> = match &f.scale {
            Some((d, s)) => b.iter().zip(d).map(|(v, di)| v * di * s).collect(),
            None => b.to_vec(),
        };
        let lblt = IntranodeLbltRef::new(
            &p.symbolic,
            &f.values,
            &f.subdiag,
            PermRef::new_checked(&f.perm_fwd, &f.perm_inv, n),
        );
        let par = Par::Seq;
        let req = p.symbolic.solve_in_place_scratch::<f64>(1, par);
        let mut mem = MemBuffer::try_new(req).map_err(|_| lin_err("solve workspace".into()))?;
        lblt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut x, n, 1),
            par,
            MemStack::new(&mut mem),
        );
        if let Some((d, _)) = &f.scale {
            for (v, di) in x.iter_mut().zip(d) {
                *v *= di;
            }
        }
        if x.iter().all(|v| v.is_finite()) {
            Ok(x)
        } else {
            Err(lin_err("singular matrix (non-finite LBLT solution)".into()))
        }
    }

    /// Builds the pattern and the symbolic analysis unless the triplet
    /// index sequence is the cached one.
    fn analyse(
        &mut self,
        n: usize,
        rows: &[usize],
        cols: &[usize],
        values: &[f64],
    ) -> Result<(), ShellError> {
        let reusable = self
            .pattern
            .as_ref()
            .is_some_and(|p| p.n == n && p.rows == rows && p.cols == cols);
        if reusable {
            return Ok(());
        }
        self.pattern = None;
        if n == 0 {
            return Err(lin_err("empty matrix".into()));
        }
        let mut keep = Vec::with_capacity(rows.len() / 2 + n);
        let mut pairs = Vec::with_capacity(rows.len() / 2 + n);
        for (k, (&row, &col)) in rows.iter().zip(cols).enumerate() {
            if row >= n || col >= n {
                return Err(lin_err(format!("entry ({row}, {col}) outside {n}x{n}")));
            }
            if row >= col {
                keep.push(k);
                pairs.push(Pair { row, col });
            }
        }
        // explicit diagonal: the multiplier block has none
        pairs.extend((0..n).map(|i| Pair { row: i, col: i }));
        let (lower, argsort) = SymbolicSparseColMat::try_new_from_indices(n, n, &pairs)
            .map_err(|e| lin_err(format!("sparse pattern: {e:?}")))?;
        let (fwd, inv) = kkt_ordering(n, rows, cols, values, lower.as_ref())?;
        let params = CholeskySymbolicParams {
            // the simplicial path would not pivot
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_cholesky(
            lower.as_ref(),
            Side::Lower,
            SymmetricOrdering::Custom(PermRef::new_checked(&fwd, &inv, n)),
            params,
        )
        .map_err(|e| lin_err(format!("symbolic LBLT: {e:?}")))?;
        if !matches!(symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_)) {
            return Err(lin_err("symbolic LBLT is not supernodal".into()));
        }
        self.symbolic_factorisations += 1;
        self.pattern = Some(Pattern {
            n,
            rows: rows.to_vec(),
            cols: cols.to_vec(),
            keep,
            lower,
            argsort,
            symbolic,
        });
        Ok(())
    }

    fn factorize_impl(
        &mut self,
        a: &Tangent,
        scale: Option<(&[f64], f64)>,
    ) -> Result<Inertia, ShellError> {
        self.factor = None;
        let n = a.size;
        if a.rows.len() != a.values.len() || a.cols.len() != a.values.len() {
            return Err(lin_err("triplet arrays of different lengths".into()));
        }
        if let Some((d, _)) = scale {
            if d.len() != n {
                return Err(lin_err(format!("{} scale factors for size {n}", d.len())));
            }
        }
        self.analyse(n, &a.rows, &a.cols, &a.values)?;
        let p = self
            .pattern
            .as_ref()
            .ok_or_else(|| lin_err("sparse pattern missing".into()))?;
        self.lower_values.clear();
        self.lower_values.extend(p.keep.iter().map(|&k| {
            let v = a.values[k];
            match scale {
                Some((d, s)) => v * d[a.rows[k]] * d[a.cols[k]] * s,
                None => v,
            }
        }));
        self.lower_values.extend(std::iter::repeat_n(0.0, n));
        let mat = SparseColMat::new_from_argsort(p.lower.clone(), &p.argsort, &self.lower_values)
            .map_err(|e| lin_err(format!("sparse values: {e:?}")))?;
        let sym = &p.symbolic;
        let SymbolicCholeskyRaw::Supernodal(sn) = sym.raw() else {
            return Err(lin_err("symbolic LBLT is not supernodal".into()));
        };
        let par = Par::Seq;
        let params: Spec<LbltParams, f64> = Default::default();
        let req = sym.factorize_numeric_intranode_lblt_scratch::<f64>(par, params);
        let mut mem = MemBuffer::try_new(req).map_err(|_| lin_err("LBLT workspace".into()))?;
        let mut values = vec![0.0; sym.len_val()];
        let mut subdiag = vec![0.0; n];
        let mut perm_fwd = vec![0usize; n];
        let mut perm_inv = vec![0usize; n];
        sym.factorize_numeric_intranode_lblt(
            &mut values,
            &mut subdiag,
            &mut perm_fwd,
            &mut perm_inv,
            mat.as_ref(),
            Side::Lower,
            par,
            MemStack::new(&mut mem),
            params,
        );
        if !values.iter().chain(&subdiag).all(|v| v.is_finite()) {
            return Err(lin_err(
                "LBLT breakdown (non-finite factor: zero pivot)".into(),
            ));
        }
        let lblt = SupernodalIntranodeLbltRef::new(
            sn,
            &values,
            &subdiag,
            PermRef::new_checked(&perm_fwd, &perm_inv, n),
        );
        // eigenvalues of the diagonal blocks of B
        let mut eig = Vec::with_capacity(n);
        let mut two_by_two = 0;
        let mut largest = 0;
        for s in 0..sn.n_supernodes() {
            let node = lblt.supernode(s);
            let b = node.val();
            let start = node.start();
            let size = b.ncols();
            largest = largest.max(size);
            let mut j = 0;
            while j < size {
                let e = subdiag[start + j];
                if e == 0.0 || j + 1 == size {
                    eig.push(b[(j, j)]);
                    j += 1;
                } else {
                    let (a11, a22) = (b[(j, j)], b[(j + 1, j + 1)]);
                    let mean = 0.5 * (a11 + a22);
                    let rad = (0.5 * (a11 - a22)).hypot(e);
                    eig.push(mean + rad);
                    eig.push(mean - rad);
                    two_by_two += 1;
                    j += 2;
                }
            }
        }
        let max_pivot = eig.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let min_pivot = eig.iter().fold(f64::INFINITY, |m, v| m.min(v.abs()));
        let tol = self.zero_tolerance * max_pivot;
        let inertia = Inertia {
            positive: eig.iter().filter(|&&v| v > tol).count(),
            negative: eig.iter().filter(|&&v| v < -tol).count(),
            zero: eig.iter().filter(|&&v| v.abs() <= tol).count(),
        };
        let stats = LbltStats {
            size: n,
            supernodes: sn.n_supernodes(),
            largest_supernode: largest,
            factor_entries: values.len(),
            two_by_two_blocks: two_by_two,
            min_pivot,
            max_pivot,
        };
        self.factor = Some(Factor {
            values,
            subdiag,
            perm_fwd,
            perm_inv,
            scale: scale.map(|(d, s)| (d.to_vec(), s)),
            inertia,
            stats,
        });
        Ok(inertia)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::stability::inertia as dense_inertia;
    use faer::Mat;

    use crate::stability::test_matrices::{kkt, rng};

    /// Triplets of the nonzero entries of `a` (column by column).
    fn triplets(a: &Mat<f64>) -> Tangent {
        let mut t = Tangent {
            size: a.nrows(),
            rows: vec![],
            cols: vec![],
            values: vec![],
        };
        for j in 0..a.ncols() {
            for i in 0..a.nrows() {
                if a[(i, j)] != 0.0 {
                    t.rows.push(i);
                    t.cols.push(j);
                    t.values.push(a[(i, j)]);
                }
            }
        }
        t
    }

    /// Sparse KKT triplets (both triangles, diagonal duplicated): banded `K`
    /// (half bandwidth `bw`, diagonal `shift + U(-1/2, 1/2)`) and `m`
    /// multipliers coupled to `c` dofs each: low-degree multipliers, which
    /// plain AMD eliminates first.
    fn sparse_kkt(n: usize, m: usize, bw: usize, c: usize, shift: f64, seed: u64) -> Tangent {
        let mut r = rng(seed);
        let mut t = Tangent {
            size: n + m,
            rows: vec![],
            cols: vec![],
            values: vec![],
        };
        let mut push = |i: usize, j: usize, v: f64| {
            t.rows.push(i);
            t.cols.push(j);
            t.values.push(v);
            if i != j {
                t.rows.push(j);
                t.cols.push(i);
                t.values.push(v);
            }
        };
        for i in 0..n {
            let v = shift + r();
            push(i, i, 0.5 * v);
            push(i, i, 0.5 * v); // duplicate, summed
            for j in i + 1..(i + bw + 1).min(n) {
                push(j, i, r());
            }
        }
        for q in 0..m {
            for k in 0..c {
                push(n + q, (q * 7 + k * 13 + 3) % n, 1.0 + r());
            }
        }
        t
    }

    fn residual(t: &Tangent, x: &[f64], b: &[f64]) -> f64 {
        let mut r = b.to_vec();
        for ((&i, &j), &v) in t.rows.iter().zip(&t.cols).zip(&t.values) {
            r[i] -= v * x[j];
        }
        r.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    /// `||A||_inf` of triplets.
    fn a_norm(t: &Tangent) -> f64 {
        let mut rows = vec![0.0; t.size];
        for (&i, &v) in t.rows.iter().zip(&t.values) {
            rows[i] += v.abs();
        }
        rows.iter().fold(0.0_f64, |m, v| m.max(*v))
    }

    #[test]
    fn inertia_matches_dense_eigenvalues_on_random_kkt() {
        let mut seen_negative_k = false;
        for (case, &(n, m, shift)) in [
            (12, 3, 0.0),
            (20, 7, 0.6),
            (30, 10, -0.4),
            (25, 1, 1.2),
            (80, 30, 0.2),
            (200, 60, -0.1),
            (300, 100, 0.3),
        ]
        .iter()
        .enumerate()
        {
            let a = kkt(n, m, shift, 11 + case as u64);
            let dense = dense_inertia(&a, 1e-11).unwrap();
            let mut lblt = SparseLblt::default();
            let sparse = lblt.factorize(&triplets(&a)).unwrap();
            assert_eq!(sparse, dense, "case {case}: n = {n}, m = {m}");
            assert_eq!(dense.zero, 0);
            seen_negative_k |= dense.negative > m;
        }
        assert!(seen_negative_k);
    }

    #[test]
    fn inertia_matches_dense_on_sparse_kkt_with_low_degree_multipliers() {
        let mut two_by_two = 0;
        for (case, &(n, m, bw, c, shift)) in [
            (60, 20, 6, 2, 0.0),
            (300, 100, 8, 2, 0.3),
            (300, 140, 3, 1, -0.2),
            (400, 150, 10, 3, 0.1),
            (500, 120, 4, 4, 2.0),
        ]
        .iter()
        .enumerate()
        {
            let t = sparse_kkt(n, m, bw, c, shift, 5 + case as u64);
            let dense = dense_inertia(&t.to_dense(), 1e-11).unwrap();
            let mut lblt = SparseLblt::default();
            let sparse = lblt.factorize(&t).unwrap();
            assert_eq!(sparse, dense, "case {case}");
            let stats = lblt.stats().unwrap();
            assert!(
                n + m < 300 || stats.factor_entries < (n + m) * (n + m) / 4,
                "{stats:?}"
            );
            two_by_two += stats.two_by_two_blocks;
        }
        assert!(two_by_two > 0);
    }

    /// Why [`kkt_ordering`]: with plain AMD faer eliminates the low-degree
    /// multipliers first, as exact zero 1x1 pivots (non-finite factor).
    #[test]
    fn plain_amd_ordering_breaks_down_on_low_degree_multipliers() {
        let t = sparse_kkt(60, 20, 6, 2, 0.0, 5);
        let n = t.size;
        let mut pairs = vec![];
        let mut vals = vec![];
        for ((&row, &col), &v) in t.rows.iter().zip(&t.cols).zip(&t.values) {
            if row >= col {
                pairs.push(Pair { row, col });
                vals.push(v);
            }
        }
        let (lower, argsort) = SymbolicSparseColMat::try_new_from_indices(n, n, &pairs).unwrap();
        let mat = SparseColMat::new_from_argsort(lower.clone(), &argsort, &vals).unwrap();
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let sym = factorize_symbolic_cholesky(
            lower.as_ref(),
            Side::Lower,
            SymmetricOrdering::Amd,
            params,
        )
        .unwrap();
        let p: Spec<LbltParams, f64> = Default::default();
        let mut mem =
            MemBuffer::new(sym.factorize_numeric_intranode_lblt_scratch::<f64>(Par::Seq, p));
        let mut values = vec![0.0; sym.len_val()];
        let (mut sub, mut fwd, mut inv) = (vec![0.0; n], vec![0usize; n], vec![0usize; n]);
        sym.factorize_numeric_intranode_lblt(
            &mut values,
            &mut sub,
            &mut fwd,
            &mut inv,
            mat.as_ref(),
            Side::Lower,
            Par::Seq,
            MemStack::new(&mut mem),
            p,
        );
        assert!(values.iter().any(|v| !v.is_finite()));
        // the KKT ordering of SparseLblt factorises it
        assert!(SparseLblt::default().factorize(&t).is_ok());
    }

    #[test]
    fn zero_diagonal_needs_two_by_two_pivots() {
        // [[0, 1], [1, 0]] (+-1) and [[0, 3], [3, 0]] (+-3) blocks coupled
        // to nothing, a 2x2 with positive determinant ([[-2, 1], [1, -3]]:
        // both negative) and 1x1 blocks 5, -7
        let mut t = Tangent {
            size: 8,
            rows: vec![],
            cols: vec![],
            values: vec![],
        };
        let entries = [
            (1, 0, 1.0),
            (3, 2, 3.0),
            (4, 4, -2.0),
            (5, 5, -3.0),
            (5, 4, 1.0),
            (6, 6, 5.0),
            (7, 7, -7.0),
        ];
        for &(i, j, v) in &entries {
            t.rows.push(i);
            t.cols.push(j);
            t.values.push(v);
            if i != j {
                t.rows.push(j);
                t.cols.push(i);
                t.values.push(v);
            }
        }
        let mut lblt = SparseLblt::default();
        let inertia = lblt.factorize(&t).unwrap();
        assert_eq!(
            inertia,
            Inertia {
                positive: 3,
                negative: 5,
                zero: 0
            }
        );
        assert!(lblt.stats().unwrap().two_by_two_blocks >= 2);
        let b: Vec<f64> = (0..8).map(|i| 1.0 + i as f64).collect();
        let x = lblt.solve(&b).unwrap();
        assert!(residual(&t, &x, &b) < 1e-13);
    }

    #[test]
    fn singular_pivot_counts_as_zero() {
        // [[1, 1], [1, 1]] + [-2]: eigenvalues 2, 0, -2
        let t = Tangent {
            size: 3,
            rows: vec![0, 1, 0, 1, 2],
            cols: vec![0, 0, 1, 1, 2],
            values: vec![1.0, 1.0, 1.0, 1.0, -2.0],
        };
        let mut lblt = SparseLblt::default();
        let inertia = lblt.factorize(&t).unwrap();
        assert_eq!(
            inertia,
            Inertia {
                positive: 1,
                negative: 1,
                zero: 1
            }
        );
    }

    #[test]
    fn symbolic_analysis_is_reused_and_solves_match() {
        let mut t = sparse_kkt(300, 100, 8, 2, 0.3, 9);
        let n = t.size;
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let d: Vec<f64> = (0..n).map(|i| 1.0 + (i % 5) as f64).collect();
        let mut lblt = SparseLblt::default();
        let first = lblt.factorize(&t).unwrap();
        for round in 0..3 {
            // same inertia under a symmetric scaling
            assert_eq!(lblt.factorize_scaled(&t, &d, 0.1).unwrap(), first);
            let x = lblt.solve(&b).unwrap();
            let scale = x.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
            assert!(residual(&t, &x, &b) < 1e-10 * scale, "round {round}");
            let xu = {
                lblt.factorize(&t).unwrap();
                lblt.solve(&b).unwrap()
            };
            assert!(residual(&t, &xu, &b) < 1e-10 * scale, "round {round}");
            for v in t.values.iter_mut() {
                *v *= 1.5; // same pattern, new values
            }
        }
        assert_eq!(lblt.symbolic_factorisations, 1);
        // a new pattern is analysed again
        lblt.factorize(&sparse_kkt(40, 10, 3, 2, 0.5, 1)).unwrap();
        assert_eq!(lblt.symbolic_factorisations, 2);
        assert!(lblt.solve(&b).is_err()); // wrong length
    }

    #[test]
    fn real_shell_tangent_stability_matches_dense() {
        use crate::continuation::volume::solve_volume_controlled_observed;
        use crate::continuation::VolumeControlParams;
        use crate::mesh::shell::ShellMeshParams;
        use crate::shells::single::{SingleShell, SingleShellParams};
        use crate::stability::{
            state_stability, state_stability_dense, state_stability_sparse, StabilityAnalyser,
        };
        let shell = SingleShell::new(SingleShellParams {
            mesh: ShellMeshParams {
                n_along: 12,
                n_through: 2,
                ..Default::default()
            },
            ..Default::default()
        })
        .unwrap();
        let problem = &shell.problem;
        let start = problem.reference_state();
        let v0 = problem.cavity_volume(&start);
        let dvs = [0.5e-6, 2e-6];
        let mut states = vec![(start, v0)];
        solve_volume_controlled_observed(problem, &dvs, &VolumeControlParams::default(), |s| {
            states.push((s.clone(), problem.cavity_volume(s)))
        })
        .unwrap();
        assert_eq!(states.len(), 3);
        let mut analyser = StabilityAnalyser::default();
        for (state, target) in &states {
            let dense = state_stability_dense(problem, state, *target).unwrap();
            assert_eq!(
                state_stability_sparse(problem, state, *target).unwrap(),
                dense
            );
            assert_eq!(state_stability(problem, state, *target).unwrap(), dense);
            assert_eq!(analyser.classify(problem, state, *target).unwrap(), dense);
            // the full scaled KKT matrix too
            let a = crate::stability::scaled_dense_tangent(problem, state, *target).unwrap();
            let t = problem
                .evaluate(state, *target, true)
                .unwrap()
                .tangent
                .unwrap();
            let (d, s) = crate::stability::tangent_scaling(problem);
            let mut lblt = SparseLblt::default();
            assert_eq!(
                lblt.factorize_scaled(&t, &d, s).unwrap(),
                dense_inertia(&a, crate::stability::ZERO_TOLERANCE).unwrap()
            );
            // solves with the (scaled) factor: normwise backward error at
            // the level of the sparse LU's
            let b: Vec<f64> = (0..t.size).map(|i| d[i] * (i as f64).cos()).collect();
            let x = lblt.solve(&b).unwrap();
            let xs = crate::solver::LinearSystemSolver::new(crate::solver::LinearSolver::SparseLu)
                .solve(&t, &b)
                .unwrap();
            let backward = |x: &[f64]| {
                let norm_a = a_norm(&t);
                let xmax = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                let bmax = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                residual(&t, x, &b) / (norm_a * xmax + bmax)
            };
            assert!(backward(&x) < 1e-14, "{:e}", backward(&x));
            assert!(backward(&x) < 10.0 * backward(&xs) + 1e-16);
        }
        assert_eq!(analyser.symbolic_factorisations(), 2);
        assert_eq!(analyser.dense_fallbacks, 0);
    }

    /// Pole push of the small shell through the force peak: the free count
    /// (force held) turns from 0 to 1 negative, sparse and dense agree at
    /// every point, and one analyser serves the whole path.
    #[test]
    fn pole_path_stability_matches_dense_through_the_force_peak() {
        use crate::continuation::pole::trace_displacement_controlled;
        use crate::continuation::DisplacementControlParams;
        use crate::mesh::shell::ShellMeshParams;
        use crate::shells::single::{SingleShell, SingleShellParams};
        use crate::stability::{state_stability_dense, StabilityAnalyser};
        let shell = SingleShell::new(SingleShellParams {
            mesh: ShellMeshParams {
                n_along: 12,
                n_through: 2,
                ..Default::default()
            },
            ..Default::default()
        })
        .unwrap();
        let h = shell.params.profile.height;
        let problem = shell.pole_problem().unwrap();
        let start = problem.reference_state();
        let params = DisplacementControlParams::for_span(h);
        let path = trace_displacement_controlled(&problem, &start, 0.0, -0.4 * h, &params).unwrap();
        assert!(path.stopped.is_none());
        let mut analyser = StabilityAnalyser::default();
        let mut free_negative = vec![];
        for (pt, st) in path.points.iter().zip(&path.states) {
            let dense = state_stability_dense(&problem, st, pt.displacement).unwrap();
            let sparse = analyser.classify(&problem, st, pt.displacement).unwrap();
            assert_eq!(sparse, dense, "w = {}", pt.displacement);
            free_negative.push(sparse.free.negative);
        }
        assert_eq!(free_negative.first(), Some(&0));
        assert_eq!(free_negative.last(), Some(&1), "{free_negative:?}");
        assert_eq!(analyser.symbolic_factorisations(), 2);
        assert_eq!(analyser.dense_fallbacks, 0);
    }
}
