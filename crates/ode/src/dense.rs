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
//! [`Stats::dense_evaluations`](crate::Stats::dense_evaluations)).

use crate::stepper::combo;
use crate::tableau::{A, C, D};
use crate::{OdeSystem, Stats};

/// Dense output of one accepted step: a polynomial of degree 7 in `t`.
#[derive(Debug, Clone)]
pub struct DenseOutput {
    n: usize,
    t_old: f64,
    h: f64,
    ready: bool,
    /// `r[m * n + i]`: coefficient `r_m` of component `i`.
    r: Vec<f64>,
}

impl DenseOutput {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            t_old: 0.0,
            h: 0.0,
            ready: false,
            r: vec![0.0; 8 * n],
        }
    }

    /// Marks the coefficients as stale for a new step `[t_old, t_old + h]`.
    pub(crate) fn invalidate(&mut self, t_old: f64, h: f64) {
        self.t_old = t_old;
        self.h = h;
        self.ready = false;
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
            let conf = r4[i] + s * (r5[i] + s1 * (r6[i] + s * r7[i]));
            out[i] = r0[i] + s * (r1[i] + s1 * (r2[i] + s * (r3[i] + s1 * conf)));
        }
    }

    /// Evaluates component `i` at `t`.
    pub fn eval_component(&self, i: usize, t: f64) -> f64 {
        let n = self.n;
        let r = |m: usize| self.r[m * n + i];
        let s = (t - self.t_old) / self.h;
        let s1 = 1.0 - s;
        let conf = r(4) + s * (r(5) + s1 * (r(6) + s * r(7)));
        r(0) + s * (r(1) + s1 * (r(2) + s * (r(3) + s1 * conf)))
    }

    /// Computes the three extra stages (3 RHS calls) and the coefficients `r0..r7` from the
    /// stages `k[0..13]` of the accepted step (`k[12]` = FSAL stage at `y_new`).
    pub(crate) fn build(
        &mut self,
        sys: &mut (dyn OdeSystem + '_),
        k: &mut [Vec<f64>; 16],
        ytmp: &mut [f64],
        y_old: &[f64],
        y_new: &[f64],
    ) {
        let n = self.n;
        let (t, h) = (self.t_old, self.h);
        // stage 14
        {
            let ks = [&k[0], &k[6], &k[7], &k[8], &k[9], &k[10], &k[11], &k[12]];
            let a = A[13];
            combo(
                ytmp,
                y_old,
                h,
                ks.map(|v| &v[..]),
                [a[0], a[6], a[7], a[8], a[9], a[10], a[11], a[12]],
            );
        }
        sys.rhs(t + C[13] * h, ytmp, &mut k[13]);
        // stage 15
        {
            let ks = [&k[0], &k[5], &k[6], &k[7], &k[10], &k[11], &k[12], &k[13]];
            let a = A[14];
            combo(
                ytmp,
                y_old,
                h,
                ks.map(|v| &v[..]),
                [a[0], a[5], a[6], a[7], a[10], a[11], a[12], a[13]],
            );
        }
        sys.rhs(t + C[14] * h, ytmp, &mut k[14]);
        // stage 16
        {
            let ks = [&k[0], &k[5], &k[6], &k[7], &k[8], &k[12], &k[13], &k[14]];
            let a = A[15];
            combo(
                ytmp,
                y_old,
                h,
                ks.map(|v| &v[..]),
                [a[0], a[5], a[6], a[7], a[8], a[12], a[13], a[14]],
            );
        }
        sys.rhs(t + C[15] * h, ytmp, &mut k[15]);

        let k = &*k;
        let (r0, rest) = self.r.split_at_mut(n);
        let (r1, rest) = rest.split_at_mut(n);
        let (r2, rest) = rest.split_at_mut(n);
        let (r3, rest) = rest.split_at_mut(n);
        let (r4, rest) = rest.split_at_mut(n);
        let (r5, rest) = rest.split_at_mut(n);
        let (r6, r7) = rest.split_at_mut(n);
        let dr = |m: usize, i: usize| {
            let d = &D[m];
            // Hairer's order: stages 1, 6..12 first, then 13..16, times h.
            let first = d[0] * k[0][i]
                + d[5] * k[5][i]
                + d[6] * k[6][i]
                + d[7] * k[7][i]
                + d[8] * k[8][i]
                + d[9] * k[9][i]
                + d[10] * k[10][i]
                + d[11] * k[11][i];
            h * (first + d[12] * k[12][i] + d[13] * k[13][i] + d[14] * k[14][i] + d[15] * k[15][i])
        };
        for i in 0..n {
            let ydiff = y_new[i] - y_old[i];
            let bspl = h * k[0][i] - ydiff;
            r0[i] = y_old[i];
            r1[i] = ydiff;
            r2[i] = bspl;
            r3[i] = ydiff - h * k[12][i] - bspl;
            r4[i] = dr(0, i);
            r5[i] = dr(1, i);
            r6[i] = dr(2, i);
            r7[i] = dr(3, i);
        }
        self.ready = true;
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
    /// The dense output of the current step, computing the extra stages on first use.
    pub(crate) fn get(&mut self) -> &DenseOutput {
        if !self.dense.ready {
            self.dense
                .build(&mut *self.sys, self.k, self.ytmp, self.y_old, self.y_new);
            self.stats.rhs_evaluations += 3;
            self.stats.dense_evaluations += 1;
        }
        &*self.dense
    }

    pub(crate) fn is_ready(&self) -> bool {
        self.dense.ready
    }
}
