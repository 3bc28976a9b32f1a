//! Seventh-order continuous extension of DOP853 (Hairer's `CONTD8`).
//!
//! For a step from `t_old` with size `h`, the three extra stages 14..16 are computed and, with
//! `s = (t - t_old) / h` and `s1 = 1 - s`,
//!
//! ```text
//! r0 = y_old,  r1 = y_new - y_old,  r2 = h k1 - r1,  r3 = r1 - h k13 - r2,
//! r(4+m) = h * Σ_j D[m][j] k_j            (m = 0..3, j over stages 1..16)
//! y(t) = r0 + s (r1 + s1 (r2 + s (r3 + s1 (r4 + s (r5 + s1 (r6 + s r7))))))
//! ```
//!
//! so that `y(t_old) = y_old` exactly and `y(t_old + h) = y_new` up to rounding.
//!
//! The extra stages cost three right-hand-side calls; they are computed lazily, only in steps
//! where an observer or an event location asks for dense output (counted in
//! [`Stats::dense_evaluations`](crate::Stats::dense_evaluations)). The coefficients `r0..r7`
//! are computed for all components only when the full state is needed; a caller that needs a
//! single component (an event declared through
//! [`EventFunctions::component`](crate::EventFunctions::component),
//! [`StepView::component_at`](crate::StepView::component_at)) gets the eight coefficients of
//! that component alone, bit-identical to those of the full computation.

use crate::stepper::combo;
use crate::tableau::{A, C, D};
use crate::{OdeSystem, Stats};

/// Dense output of one accepted step: a polynomial of degree 7 in `t`.
///
/// The coefficients are computed lazily: the three extra stages when the dense output of a step
/// is first needed, the coefficients `r0..r7` of *all* components only when the full state is
/// asked for ([`StepView::dense`](crate::StepView::dense), [`Grid`](crate::Grid), generic event
/// functions), and those of a single component when only that component is needed
/// ([`StepView::component_at`](crate::StepView::component_at), events declared through
/// [`EventFunctions::component`](crate::EventFunctions::component)). Both ways compute the
/// coefficients and the polynomial with the same operations in the same order, so their values
/// are bit-identical.
#[derive(Debug, Clone)]
pub struct DenseOutput {
    n: usize,
    t_old: f64,
    h: f64,
    /// The extra stages 14..16 of the current step are in the workspace.
    stages_ready: bool,
    /// The coefficients of all components are current.
    ready: bool,
    /// Number of the current step (incremented by [`invalidate`](Self::invalidate)).
    stamp: u64,
    /// `built[i] == stamp`: the coefficients of component `i` are current.
    built: Vec<u64>,
    /// `r[m * n + i]`: coefficient `r_m` of component `i`.
    r: Vec<f64>,
}

/// The stage values `k_j[i]` of one component that enter the coefficients, in the order
/// stages 1, 6..16 (0-based 0, 5..15).
type StageValues = [f64; 12];

/// Gathers the [`StageValues`] of component `i`.
#[inline(always)]
fn stage_values(k: &[Vec<f64>; 16], i: usize) -> StageValues {
    [
        k[0][i], k[5][i], k[6][i], k[7][i], k[8][i], k[9][i], k[10][i], k[11][i], k[12][i],
        k[13][i], k[14][i], k[15][i],
    ]
}

/// The coefficients `r0..r7` of one component (`kv` from [`stage_values`]).
///
/// The one place where they are computed: the full and the per-component path both call it,
/// so the two give bit-identical coefficients.
#[inline(always)]
fn coefficients(h: f64, y_old: f64, y_new: f64, kv: &StageValues) -> [f64; 8] {
    let dr = |m: usize| {
        let d = &D[m];
        // Hairer's order: stages 1, 6..12 first, then 13..16, times h.
        let first = d[0] * kv[0]
            + d[5] * kv[1]
            + d[6] * kv[2]
            + d[7] * kv[3]
            + d[8] * kv[4]
            + d[9] * kv[5]
            + d[10] * kv[6]
            + d[11] * kv[7];
        h * (first + d[12] * kv[8] + d[13] * kv[9] + d[14] * kv[10] + d[15] * kv[11])
    };
    let ydiff = y_new - y_old;
    let bspl = h * kv[0] - ydiff;
    [
        y_old,
        ydiff,
        bspl,
        ydiff - h * kv[8] - bspl,
        dr(0),
        dr(1),
        dr(2),
        dr(3),
    ]
}

/// The polynomial `r0 + s (r1 + s1 (r2 + s (r3 + s1 (r4 + s (r5 + s1 (r6 + s r7))))))`.
#[inline(always)]
fn polynomial(r: [f64; 8], s: f64, s1: f64) -> f64 {
    let conf = r[4] + s * (r[5] + s1 * (r[6] + s * r[7]));
    r[0] + s * (r[1] + s1 * (r[2] + s * (r[3] + s1 * conf)))
}

impl DenseOutput {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            t_old: 0.0,
            h: 0.0,
            stages_ready: false,
            ready: false,
            stamp: 1,
            built: vec![0; n],
            r: vec![0.0; 8 * n],
        }
    }

    /// Marks the extra stages and all coefficients as stale for a new step
    /// `[t_old, t_old + h]`.
    pub(crate) fn invalidate(&mut self, t_old: f64, h: f64) {
        self.t_old = t_old;
        self.h = h;
        self.stages_ready = false;
        self.ready = false;
        self.stamp += 1;
    }

    /// Whether the coefficients of the current step have been computed.
    pub fn is_ready(&self) -> bool {
        self.ready
    }

    /// Number of components.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Start of the step.
    pub fn t_old(&self) -> f64 {
        self.t_old
    }

    /// Step size (negative when integrating backward).
    pub fn h(&self) -> f64 {
        self.h
    }

    /// End of the step, `t_old + h`.
    pub fn t_new(&self) -> f64 {
        self.t_old + self.h
    }

    /// Evaluates all components at `t` into `out` (length [`dim`](Self::dim)).
    ///
    /// Meant for `t` within the step; outside it the polynomial is extrapolated.
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        self.eval_theta((t - self.t_old) / self.h, out);
    }

    /// Evaluates all components at `t_old + theta * h` (`theta = 0`: `y_old` exactly,
    /// `theta = 1`: `y_new` up to rounding, free of the rounding of `t_old + h`).
    pub fn eval_theta(&self, theta: f64, out: &mut [f64]) {
        assert_eq!(out.len(), self.n, "dense output: wrong length of `out`");
        let n = self.n;
        let s = theta;
        let s1 = 1.0 - s;
        let (r0, rest) = self.r.split_at(n);
        let (r1, rest) = rest.split_at(n);
        let (r2, rest) = rest.split_at(n);
        let (r3, rest) = rest.split_at(n);
        let (r4, rest) = rest.split_at(n);
        let (r5, rest) = rest.split_at(n);
        let (r6, r7) = rest.split_at(n);
        for i in 0..n {
            let r = [r0[i], r1[i], r2[i], r3[i], r4[i], r5[i], r6[i], r7[i]];
            out[i] = polynomial(r, s, s1);
        }
    }

    /// Evaluates component `i` at `t` (bit-identical to component `i` of [`eval`](Self::eval)).
    pub fn eval_component(&self, i: usize, t: f64) -> f64 {
        let s = (t - self.t_old) / self.h;
        polynomial(self.coefficients_of(i), s, 1.0 - s)
    }

    #[inline(always)]
    fn coefficients_of(&self, i: usize) -> [f64; 8] {
        let n = self.n;
        std::array::from_fn(|m| self.r[m * n + i])
    }

    /// Computes the three extra stages (3 RHS calls) from the stages `k[0..13]` of the accepted
    /// step (`k[12]` = FSAL stage at `y_new`) into `k[13..16]`.
    pub(crate) fn extra_stages(
        &mut self,
        sys: &mut (dyn OdeSystem + '_),
        k: &mut [Vec<f64>; 16],
        ytmp: &mut [f64],
        y_old: &[f64],
    ) {
        let (t, h) = (self.t_old, self.h);
        // stages 14, 15, 16 (Hairer's k10, k2, k3 of CONTD8), listing the
        // non-zero a_sj of the extended tableau
        extra_stage(sys, k, ytmp, y_old, t, h, 13, [0, 6, 7, 8, 9, 10, 11, 12]);
        extra_stage(sys, k, ytmp, y_old, t, h, 14, [0, 5, 6, 7, 10, 11, 12, 13]);
        extra_stage(sys, k, ytmp, y_old, t, h, 15, [0, 5, 6, 7, 8, 12, 13, 14]);
        self.stages_ready = true;
    }

    /// Computes the coefficients `r0..r7` of all components (the extra stages must be there).
    pub(crate) fn build_all(&mut self, k: &[Vec<f64>; 16], y_old: &[f64], y_new: &[f64]) {
        debug_assert!(self.stages_ready);
        let n = self.n;
        let h = self.h;
        let ks: [&[f64]; 16] = std::array::from_fn(|j| &k[j][..n]);
        let (y_old, y_new) = (&y_old[..n], &y_new[..n]);
        let (r0, rest) = self.r.split_at_mut(n);
        let (r1, rest) = rest.split_at_mut(n);
        let (r2, rest) = rest.split_at_mut(n);
        let (r3, rest) = rest.split_at_mut(n);
        let (r4, rest) = rest.split_at_mut(n);
        let (r5, rest) = rest.split_at_mut(n);
        let (r6, r7) = rest.split_at_mut(n);
        let (r1, r2, r3, r4) = (&mut r1[..n], &mut r2[..n], &mut r3[..n], &mut r4[..n]);
        let (r5, r6, r7) = (&mut r5[..n], &mut r6[..n], &mut r7[..n]);
        for i in 0..n {
            let kv = [
                ks[0][i], ks[5][i], ks[6][i], ks[7][i], ks[8][i], ks[9][i], ks[10][i], ks[11][i],
                ks[12][i], ks[13][i], ks[14][i], ks[15][i],
            ];
            let c = coefficients(h, y_old[i], y_new[i], &kv);
            r0[i] = c[0];
            r1[i] = c[1];
            r2[i] = c[2];
            r3[i] = c[3];
            r4[i] = c[4];
            r5[i] = c[5];
            r6[i] = c[6];
            r7[i] = c[7];
        }
        self.ready = true;
    }

    /// Makes the coefficients of component `i` current (the extra stages must be there).
    #[inline]
    pub(crate) fn build_component(
        &mut self,
        k: &[Vec<f64>; 16],
        y_old: &[f64],
        y_new: &[f64],
        i: usize,
    ) {
        debug_assert!(self.stages_ready);
        if self.ready || self.built[i] == self.stamp {
            return;
        }
        let c = coefficients(self.h, y_old[i], y_new[i], &stage_values(k, i));
        let n = self.n;
        for (m, cm) in c.into_iter().enumerate() {
            self.r[m * n + i] = cm;
        }
        self.built[i] = self.stamp;
    }
}

/// Everything needed to compute the dense output of the current step on demand.
pub(crate) struct DenseSource<'a> {
    pub(crate) sys: &'a mut (dyn OdeSystem + 'a),
    pub(crate) k: &'a mut [Vec<f64>; 16],
    pub(crate) ytmp: &'a mut [f64],
    pub(crate) y_old: &'a [f64],
    pub(crate) y_new: &'a [f64],
    pub(crate) dense: &'a mut DenseOutput,
    pub(crate) stats: &'a mut Stats,
}

impl DenseSource<'_> {
    /// Computes the three extra stages on first use in the step (counted in the statistics).
    #[inline]
    fn stages(&mut self) {
        if !self.dense.stages_ready {
            self.dense
                .extra_stages(&mut *self.sys, self.k, self.ytmp, self.y_old);
            self.stats.rhs_evaluations += 3;
            self.stats.dense_evaluations += 1;
        }
    }

    /// The dense output of the current step with the coefficients of all components,
    /// computing the extra stages on first use.
    pub(crate) fn get(&mut self) -> &DenseOutput {
        self.stages();
        if !self.dense.ready {
            self.dense.build_all(self.k, self.y_old, self.y_new);
        }
        &*self.dense
    }

    /// Component `i` of the dense output at `t`, computing the extra stages on first use but
    /// only the coefficients of component `i` (bit-identical to `get().eval_component(i, t)`).
    #[inline]
    pub(crate) fn component(&mut self, i: usize, t: f64) -> f64 {
        self.stages();
        self.dense
            .build_component(self.k, self.y_old, self.y_new, i);
        self.dense.eval_component(i, t)
    }

    /// Whether the extra stages of this step have been computed (asking for the dense output
    /// costs no more right-hand-side calls).
    pub(crate) fn is_ready(&self) -> bool {
        self.dense.stages_ready
    }
}

/// One extra stage: `k[s] = f(t + c_s h, y_old + h sum_j a_sj k[j])` over the
/// listed `js` (all `< s`).
#[allow(clippy::too_many_arguments)]
fn extra_stage(
    sys: &mut (dyn OdeSystem + '_),
    k: &mut [Vec<f64>; 16],
    ytmp: &mut [f64],
    y_old: &[f64],
    t: f64,
    h: f64,
    s: usize,
    js: [usize; 8],
) {
    let (done, rest) = k.split_at_mut(s);
    let a = A[s];
    combo(ytmp, y_old, h, js.map(|j| &done[j][..]), js.map(|j| a[j]));
    sys.rhs(t + C[s] * h, ytmp, &mut rest[0]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FnSystem;

    /// A step's worth of made-up stages of a 3-component system.
    fn setup() -> (Vec<f64>, Vec<f64>, [Vec<f64>; 16], DenseOutput) {
        let n = 3;
        let y_old: Vec<f64> = (0..n).map(|i| 0.3 + i as f64).collect();
        let y_new: Vec<f64> = (0..n).map(|i| 0.7 - 0.2 * i as f64).collect();
        let k: [Vec<f64>; 16] =
            std::array::from_fn(|j| (0..n).map(|i| ((j * n + i) as f64).sin()).collect());
        let mut dense = DenseOutput::new(n);
        dense.invalidate(1.0, 0.25);
        (y_old, y_new, k, dense)
    }

    #[test]
    fn single_components_are_lazy_and_bit_identical() {
        let mut sys = FnSystem::new(3, |t: f64, y: &[f64], dy: &mut [f64]| {
            for (d, y) in dy.iter_mut().zip(y) {
                *d = y.cos() - t;
            }
        });
        let (y_old, y_new, mut k, mut dense) = setup();
        let (y_old2, y_new2, mut k2, mut dense2) = setup();
        let mut ytmp = vec![0.0; 3];
        let mut stats = Stats::default();
        let mut src = DenseSource {
            sys: &mut sys,
            k: &mut k,
            ytmp: &mut ytmp,
            y_old: &y_old,
            y_new: &y_new,
            dense: &mut dense,
            stats: &mut stats,
        };
        let ts = [1.0, 1.05, 1.125, 1.2, 1.25];
        let lazy: Vec<f64> = ts.iter().map(|&t| src.component(1, t)).collect();
        assert!(src.is_ready(), "the extra stages are computed");
        assert!(
            !src.dense.is_ready(),
            "but not the coefficients of all components"
        );
        assert_eq!(src.dense.built, vec![0, src.dense.stamp, 0]);
        let lazy2: Vec<f64> = ts.iter().map(|&t| src.component(2, t)).collect();
        assert_eq!(stats.rhs_evaluations, 3);
        assert_eq!(stats.dense_evaluations, 1);

        let mut sys2 = FnSystem::new(3, |t: f64, y: &[f64], dy: &mut [f64]| {
            for (d, y) in dy.iter_mut().zip(y) {
                *d = y.cos() - t;
            }
        });
        let mut stats2 = Stats::default();
        let mut src2 = DenseSource {
            sys: &mut sys2,
            k: &mut k2,
            ytmp: &mut ytmp,
            y_old: &y_old2,
            y_new: &y_new2,
            dense: &mut dense2,
            stats: &mut stats2,
        };
        let d = src2.get();
        assert!(d.is_ready());
        let mut out = [0.0; 3];
        for (j, &t) in ts.iter().enumerate() {
            d.eval(t, &mut out);
            assert_eq!(lazy[j].to_bits(), out[1].to_bits());
            assert_eq!(lazy2[j].to_bits(), out[2].to_bits());
        }
        assert_eq!(lazy[0], y_old[1], "exact at t_old");
        // the full build after single components gives the same coefficients
        let mut src = DenseSource {
            sys: &mut sys,
            k: &mut k,
            ytmp: &mut ytmp,
            y_old: &y_old,
            y_new: &y_new,
            dense: &mut dense,
            stats: &mut stats,
        };
        let before = src.dense.r.clone();
        assert_eq!(src.get().r, dense2.r);
        for m in 0..8 {
            assert_eq!(before[m * 3 + 1].to_bits(), dense2.r[m * 3 + 1].to_bits());
        }
        assert_eq!(
            stats.rhs_evaluations, 3,
            "no second computation of the stages"
        );
        // a new step forgets everything
        dense.invalidate(1.25, 0.25);
        assert!(!dense.stages_ready && !dense.ready);
        assert!(dense.built.iter().all(|&b| b != dense.stamp));
    }
}
