//! The DOP853 integrator: workspace, the twelve stages, the driver loop with step-size
//! control, event location and observers.
//!
//! One step from `(t, y)` with size `h` (stage `k_1 = f(t, y)` is reused from the previous step,
//! "first same as last"):
//!
//! ```text
//! k_i   = f(t + c_i h, y + h Σ_{j<i} a_ij k_j),    i = 2..12      (11 RHS calls)
//! y_new = y + h Σ_i b_i k_i
//! err   = Hairer's combined 5th/3rd-order estimate (controller.rs)
//! accepted: k_13 = f(t + h, y_new)                                 (1 RHS call, = next k_1)
//! ```
//!
//! so an accepted step costs 12 RHS calls and a rejected one 11; the start of every
//! `integrate` call costs 1 (+1 for HINIT), and each dense output 3.
//!
//! **Direction.** Integration backward in time (`t_end < t0`) is supported, as in Hairer's code
//! (all step sizes carry the sign of `t_end - t0`).

use crate::controller::{self, Atol, Controller, Decision};
use crate::dense::{DenseOutput, DenseSource};
use crate::events::{locate_root, root_tolerance, sign_of};
use crate::observer::{Control, EventState, Observer, StateAt, StepView};
use crate::tableau::{A, B, BHH, C, E5};
use crate::{EventFunctions, EventHit, OdeError, OdeSystem, Options};

/// Marker in [`Workspace::comp`] of an event without a component declaration.
const GENERIC: usize = usize::MAX;

/// Consecutive trial steps with non-finite values after which
/// [`OdeError::NonFinite`] is returned (each retry shrinks `h` by `fac_min`).
const MAX_NONFINITE_RETRIES: u32 = 8;

/// Counters of work done.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Calls of [`OdeSystem::rhs`] (all of them: stages, FSAL, HINIT, dense output).
    pub rhs_evaluations: usize,
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected steps (including those before the first accepted step, which Hairer's
    /// `NREJCT` does not count, and those rejected for non-finite values).
    pub rejected_steps: usize,
    /// Steps in which the three extra dense-output stages were computed.
    pub dense_evaluations: usize,
}

impl Stats {
    /// Attempted steps (accepted + rejected).
    pub fn steps(&self) -> usize {
        self.accepted_steps + self.rejected_steps
    }
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.rhs_evaluations += o.rhs_evaluations;
        self.accepted_steps += o.accepted_steps;
        self.rejected_steps += o.rejected_steps;
        self.dense_evaluations += o.dense_evaluations;
    }
}

impl std::ops::Add for Stats {
    type Output = Stats;
    fn add(mut self, o: Stats) -> Stats {
        self += o;
        self
    }
}

/// How an integration ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// `t_end` was reached.
    Finished,
    /// The terminal event with this index occurred.
    TerminalEvent(usize),
    /// An observer returned [`Control::Stop`].
    StoppedByObserver,
}

/// Result of [`Dop853::integrate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Time reached; the state vector holds the solution there.
    pub t: f64,
    /// Why the integration ended.
    pub status: Status,
    /// Reported events in time order (up to and including the one that stopped the run).
    pub events: Vec<EventHit>,
    /// Work done in this call.
    pub stats: Stats,
}

/// Reusable vectors of the integrator, allocated once.
#[derive(Debug, Clone)]
pub(crate) struct Workspace {
    /// Stages `k_1..k_16` (0-based); `k[12]` is the FSAL stage, `k[13..16]` the dense ones.
    k: [Vec<f64>; 16],
    /// Argument of the current stage.
    ytmp: Vec<f64>,
    /// Solution at the end of the current step.
    y_new: Vec<f64>,
    /// State at an event.
    y_event: Vec<f64>,
    /// Dense-output evaluations inside the root finder.
    scratch: Vec<f64>,
    /// Per event: `(i, level)` when declared as `y[i] - level`
    /// ([`EventFunctions::component`]), `(GENERIC, _)` otherwise.
    comp: Vec<(usize, f64)>,
    /// Event values at the start / end of the current step, and last non-zero signs.
    g_old: Vec<f64>,
    g_new: Vec<f64>,
    sigma: Vec<i8>,
    /// Crossings found in the current step.
    hits: Vec<EventHit>,
}

impl Workspace {
    fn new(n: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; n]),
            ytmp: vec![0.0; n],
            y_new: vec![0.0; n],
            y_event: vec![0.0; n],
            scratch: vec![0.0; n],
            comp: Vec::new(),
            g_old: Vec::new(),
            g_new: Vec::new(),
            sigma: Vec::new(),
            hits: Vec::new(),
        }
    }

    /// Stages 2..12 (11 RHS calls), given `k[0] = f(t, y)`.
    fn stages<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, y: &[f64], h: f64) {
        let Self { k, ytmp, .. } = self;
        let n = y.len();
        // stage 2 (Hairer: Y + H*A21*K1)
        {
            let (k0, a) = (&k[0][..n], A[1][0]);
            for ((yt, &yi), &k0) in ytmp.iter_mut().zip(y).zip(k0) {
                *yt = yi + h * a * k0;
            }
        }
        sys.rhs(t + C[1] * h, ytmp, &mut k[1]);
        // stage!(s, [j, ..]): k[s] = f(t + c[s] h, y + h Σ_j A[s][j] k[j]) with 0-based
        // indices, listing exactly the non-zero a_sj of the tableau, in Hairer's order
        macro_rules! stage {
            ($s:expr, [$($j:expr),+]) => {{
                combo(ytmp, y, h, [$(&k[$j][..]),+], [$(A[$s][$j]),+]);
                sys.rhs(t + C[$s] * h, ytmp, &mut k[$s]);
            }};
        }
        stage!(2, [0, 1]);
        stage!(3, [0, 2]);
        stage!(4, [0, 2, 3]);
        stage!(5, [0, 3, 4]);
        stage!(6, [0, 3, 4, 5]);
        stage!(7, [0, 3, 4, 5, 6]);
        stage!(8, [0, 3, 4, 5, 6, 7]);
        stage!(9, [0, 3, 4, 5, 6, 7, 8]);
        stage!(10, [0, 3, 4, 5, 6, 7, 8, 9]);
        // stage 12 at t + h (c12 = 1)
        combo(
            ytmp,
            y,
            h,
            [
                &k[0][..],
                &k[3],
                &k[4],
                &k[5],
                &k[6],
                &k[7],
                &k[8],
                &k[9],
                &k[10],
            ],
            [
                A[11][0], A[11][3], A[11][4], A[11][5], A[11][6], A[11][7], A[11][8], A[11][9],
                A[11][10],
            ],
        );
        sys.rhs(t + h, ytmp, &mut k[11]);
    }

    /// `y_new = y + h Σ b_i k_i` and Hairer's error measure over the first `nc` components,
    /// and whether every component of `y_new` is finite (checked in the same pass).
    fn solution_and_error(
        &mut self,
        y: &[f64],
        h: f64,
        rtol: f64,
        atol: Atol<'_>,
        nc: usize,
    ) -> (f64, bool) {
        match atol {
            Atol::Scalar(a) => self.solution_and_error_with::<false>(y, h, rtol, a, &[], nc),
            Atol::Vector(v) => self.solution_and_error_with::<true>(y, h, rtol, 0.0, v, nc),
        }
    }

    /// [`solution_and_error`](Self::solution_and_error) with the absolute tolerance
    /// `atol_v[i]` (`VECTOR`) or `atol_s`.
    ///
    /// The components are processed in blocks: first `y_new` and the squared scaled
    /// estimators of a block, element-wise (so that the compiler can vectorise the divisions),
    /// then the two sums over the block in component order — the same operations in the same
    /// order as one loop over the components, hence the same rounding.
    #[inline(always)]
    fn solution_and_error_with<const VECTOR: bool>(
        &mut self,
        y: &[f64],
        h: f64,
        rtol: f64,
        atol_s: f64,
        atol_v: &[f64],
        nc: usize,
    ) -> (f64, bool) {
        const BLOCK: usize = 16;
        let n = y.len();
        let k = &self.k;
        let (k0, k5, k6, k7) = (&k[0][..n], &k[5][..n], &k[6][..n], &k[7][..n]);
        let (k8, k9, k10, k11) = (&k[8][..n], &k[9][..n], &k[10][..n], &k[11][..n]);
        let y_new = &mut self.y_new[..n];
        let atol_v = if VECTOR { &atol_v[..nc] } else { atol_v };
        let mut err5 = 0.0;
        let mut err3 = 0.0;
        let mut sq3 = [0.0; BLOCK];
        let mut sq5 = [0.0; BLOCK];
        // `y_new * 0` is ±0 for a finite value and NaN otherwise (see `all_finite`): summed
        // per block slot, they are finite exactly when every `y_new` is
        let mut fin = [0.0; BLOCK];
        let mut start = 0;
        while start < nc {
            let len = BLOCK.min(nc - start);
            let r = start..start + len;
            let (y, yn) = (&y[r.clone()], &mut y_new[r.clone()]);
            let (k0, k5, k6, k7) = (
                &k0[r.clone()],
                &k5[r.clone()],
                &k6[r.clone()],
                &k7[r.clone()],
            );
            let (k8, k9) = (&k8[r.clone()], &k9[r.clone()]);
            let (k10, k11) = (&k10[r.clone()], &k11[r.clone()]);
            let av = if VECTOR { &atol_v[r] } else { atol_v };
            let (sq3, sq5) = (&mut sq3[..len], &mut sq5[..len]);
            let fin = &mut fin[..len];
            for j in 0..len {
                let b = B[0] * k0[j]
                    + B[5] * k5[j]
                    + B[6] * k6[j]
                    + B[7] * k7[j]
                    + B[8] * k8[j]
                    + B[9] * k9[j]
                    + B[10] * k10[j]
                    + B[11] * k11[j];
                let ynj = y[j] + h * b;
                yn[j] = ynj;
                fin[j] += ynj * 0.0;
                let a = if VECTOR { av[j] } else { atol_s };
                let sk = a + rtol * y[j].abs().max(ynj.abs());
                let e3 = b - BHH[0] * k0[j] - BHH[1] * k8[j] - BHH[2] * k11[j];
                let q = e3 / sk;
                sq3[j] = q * q;
                let e5 = E5[0] * k0[j]
                    + E5[5] * k5[j]
                    + E5[6] * k6[j]
                    + E5[7] * k7[j]
                    + E5[8] * k8[j]
                    + E5[9] * k9[j]
                    + E5[10] * k10[j]
                    + E5[11] * k11[j];
                let q = e5 / sk;
                sq5[j] = q * q;
            }
            for (&s3, &s5) in sq3.iter().zip(sq5.iter()) {
                err3 += s3;
                err5 += s5;
            }
            start += len;
        }
        let r = nc..n;
        let (y, yn) = (&y[r.clone()], &mut y_new[r.clone()]);
        let (k0, k5, k6, k7) = (
            &k0[r.clone()],
            &k5[r.clone()],
            &k6[r.clone()],
            &k7[r.clone()],
        );
        let (k8, k9, k10, k11) = (&k8[r.clone()], &k9[r.clone()], &k10[r.clone()], &k11[r]);
        for j in 0..yn.len() {
            let b = B[0] * k0[j]
                + B[5] * k5[j]
                + B[6] * k6[j]
                + B[7] * k7[j]
                + B[8] * k8[j]
                + B[9] * k9[j]
                + B[10] * k10[j]
                + B[11] * k11[j];
            yn[j] = y[j] + h * b;
        }
        let finite = fin.iter().all(|f| f.is_finite()) && all_finite(yn);
        (controller::combine_error(h, err5, err3, nc), finite)
    }
}

/// `out = y + h * Σ_m a[m] ks[m]` component-wise, summing in the order given (as Hairer).
#[inline(always)]
pub(crate) fn combo<const M: usize>(
    out: &mut [f64],
    y: &[f64],
    h: f64,
    ks: [&[f64]; M],
    a: [f64; M],
) {
    let n = out.len();
    let y = &y[..n];
    let ks = ks.map(|k| &k[..n]);
    for i in 0..n {
        let mut acc = a[0] * ks[0][i];
        for m in 1..M {
            acc += a[m] * ks[m][i];
        }
        out[i] = y[i] + h * acc;
    }
}

/// Whether every value is finite.
///
/// `x * 0` is `±0` for finite `x` and NaN for an infinity or NaN, and a NaN stays in a sum:
/// eight independent sums of `x * 0` (which vectorise) are finite exactly when every `x` is.
fn all_finite(v: &[f64]) -> bool {
    let mut acc = [0.0f64; 8];
    let mut chunks = v.chunks_exact(8);
    for c in &mut chunks {
        for (a, x) in acc.iter_mut().zip(c) {
            *a += x * 0.0;
        }
    }
    acc.iter().all(|a| a.is_finite()) && chunks.remainder().iter().all(|x| x.is_finite())
}

enum StepEnd {
    Continue,
    Stop { t: f64, status: Status, at: StateAt },
}

/// Hairer & Wanner's DOP853 with dense output, event location and observers.
///
/// The workspace (all stage vectors) is allocated in [`new`](Self::new); stepping is
/// allocation-free (only the list of reported events grows).
#[derive(Debug, Clone)]
pub struct Dop853 {
    dim: usize,
    options: Options,
    ws: Workspace,
    dense: DenseOutput,
    total: Stats,
}

impl Dop853 {
    /// An integrator for systems of dimension `dim`; validates `options`.
    pub fn new(dim: usize, options: Options) -> Result<Self, OdeError> {
        options.validate_for_dim(dim)?;
        Ok(Self {
            dim,
            options,
            ws: Workspace::new(dim),
            dense: DenseOutput::new(dim),
            total: Stats::default(),
        })
    }

    /// Dimension of the systems this integrator handles.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Current options.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// Replaces the options (validated; statistics are kept).
    pub fn set_options(&mut self, options: Options) -> Result<(), OdeError> {
        options.validate_for_dim(self.dim)?;
        self.options = options;
        Ok(())
    }

    /// Work done since construction or the last [`reset_stats`](Self::reset_stats).
    pub fn stats(&self) -> Stats {
        self.total
    }

    /// Resets the accumulated statistics.
    pub fn reset_stats(&mut self) {
        self.total = Stats::default();
    }

    /// Integrates `y' = f(t, y)` from `(t0, y)` to `t_end`, overwriting `y` with the solution
    /// at the returned time.
    ///
    /// Every call is a fresh start: `f(t0, y)` is evaluated and the initial step chosen by HINIT
    /// (unless `h0` is set), and the controller forgets its history — use a new call after a
    /// jump in the right-hand side. On error `y` holds the last accepted state.
    pub fn integrate<S, E, O>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y: &mut [f64],
        t_end: f64,
        events: &mut E,
        observer: &mut O,
    ) -> Result<Outcome, OdeError>
    where
        S: OdeSystem,
        E: EventFunctions + ?Sized,
        O: Observer + ?Sized,
    {
        let mut call = Stats::default();
        let result = self.run(sys, t0, y, t_end, events, observer, &mut call);
        self.total += call;
        result.map(|mut outcome| {
            outcome.stats = call;
            outcome
        })
    }

    /// Integrates with `n_steps` constant steps and no error control (for convergence
    /// studies). Costs exactly 12 RHS calls per step.
    pub fn integrate_fixed<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y: &mut [f64],
        t_end: f64,
        n_steps: usize,
    ) -> Result<Stats, OdeError> {
        let mut call = Stats::default();
        let result = self.run_fixed(sys, t0, y, t_end, n_steps, &mut call);
        self.total += call;
        result.map(|()| call)
    }

    fn check_dims<S: OdeSystem>(&self, sys: &S, y: &[f64]) -> Result<(), OdeError> {
        if y.len() != self.dim {
            return Err(OdeError::DimensionMismatch {
                expected: self.dim,
                got: y.len(),
            });
        }
        if sys.dim() != self.dim {
            return Err(OdeError::DimensionMismatch {
                expected: self.dim,
                got: sys.dim(),
            });
        }
        Ok(())
    }

    fn run_fixed<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y: &mut [f64],
        t_end: f64,
        n_steps: usize,
        st: &mut Stats,
    ) -> Result<(), OdeError> {
        self.check_dims(sys, y)?;
        if n_steps == 0 {
            return Err(OdeError::InvalidOptions(
                "n_steps must be at least 1".into(),
            ));
        }
        if !(t0.is_finite() && t_end.is_finite()) {
            return Err(OdeError::InvalidOptions(
                "t0 and t_end must be finite".into(),
            ));
        }
        let ws = &mut self.ws;
        let h = (t_end - t0) / n_steps as f64;
        sys.rhs(t0, y, &mut ws.k[0]);
        st.rhs_evaluations += 1;
        let atol = Atol::Scalar(1.0);
        for step in 0..n_steps {
            let t = t0 + step as f64 * h;
            ws.stages(sys, t, y, h);
            st.rhs_evaluations += 11;
            // nc = 0: only the solution (and its finiteness), no error measure
            let (_, finite) = ws.solution_and_error(y, h, 0.0, atol, 0);
            if !finite {
                return Err(OdeError::NonFinite { t });
            }
            y.copy_from_slice(&ws.y_new);
            st.accepted_steps += 1;
            if step + 1 < n_steps {
                let t_next = t0 + (step + 1) as f64 * h;
                sys.rhs(t_next, y, &mut ws.k[0]);
                st.rhs_evaluations += 1;
            }
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn run<S, E, O>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y: &mut [f64],
        t_end: f64,
        events: &mut E,
        observer: &mut O,
        st: &mut Stats,
    ) -> Result<Outcome, OdeError>
    where
        S: OdeSystem,
        E: EventFunctions + ?Sized,
        O: Observer + ?Sized,
    {
        self.check_dims(sys, y)?;
        if !(t0.is_finite() && t_end.is_finite()) {
            return Err(OdeError::InvalidOptions(
                "t0 and t_end must be finite".into(),
            ));
        }
        let mut found = Vec::new();
        let outcome = |t, status, events| Outcome {
            t,
            status,
            events,
            stats: Stats::default(),
        };
        if t_end == t0 {
            return Ok(outcome(t0, Status::Finished, found));
        }
        if !all_finite(y) {
            return Err(OdeError::NonFinite { t: t0 });
        }
        let Self {
            options: opts,
            ws,
            dense,
            dim,
            ..
        } = self;
        let n = *dim;
        let posneg = if t_end > t0 { 1.0 } else { -1.0 };
        let nc = opts.controlled_dim.unwrap_or(n);
        let atol = Atol::from_options(opts);
        let h_max = opts.h_max.unwrap_or((t_end - t0).abs());

        sys.rhs(t0, y, &mut ws.k[0]);
        st.rhs_evaluations += 1;
        if !all_finite(&ws.k[0]) {
            return Err(OdeError::NonFinite { t: t0 });
        }
        let mut h = match opts.h0 {
            Some(h0) => posneg * h0.min(h_max),
            None => {
                let (k0, rest) = ws.k.split_at_mut(1);
                st.rhs_evaluations += 1;
                controller::hinit(
                    sys,
                    t0,
                    y,
                    &k0[0],
                    &mut rest[0],
                    &mut ws.ytmp,
                    posneg,
                    h_max,
                    opts.rtol,
                    atol,
                    nc,
                )
            }
        };

        // event declarations and values at t0
        let ne = events.count();
        ws.comp.clear();
        ws.g_old.clear();
        ws.g_new.clear();
        ws.sigma.clear();
        ws.g_new.resize(ne, 0.0);
        for idx in 0..ne {
            let comp = match events.component(idx) {
                Some((i, level)) if i < n => (i, level),
                Some((i, _)) => {
                    return Err(OdeError::InvalidOptions(format!(
                        "event {idx} is declared on component {i}, but the system has {n} \
                         components"
                    )))
                }
                None => (GENERIC, 0.0),
            };
            ws.comp.push(comp);
            let g = match comp {
                (GENERIC, _) => events.eval(idx, t0, y),
                (i, level) => y[i] - level,
            };
            ws.g_old.push(g);
            ws.sigma.push(sign_of(g));
        }

        let mut ctrl = Controller::new(opts);
        let mut t = t0;
        let mut attempted = 0usize;
        let mut last = false;
        let mut nonfinite = 0u32;
        loop {
            if attempted >= opts.max_steps {
                return Err(OdeError::MaxStepsExceeded {
                    t,
                    steps: attempted,
                });
            }
            let remaining = t_end - t;
            if controller::step_too_small(t, remaining) {
                // the rest of the interval is below the resolution of t: finish with it
                h = remaining;
                last = true;
            } else if controller::step_too_small(t, h) {
                return Err(if nonfinite > 0 {
                    OdeError::NonFinite { t }
                } else {
                    OdeError::StepSizeTooSmall { t, h }
                });
            }
            if (t + 1.01 * h - t_end) * posneg > 0.0 {
                h = t_end - t;
                last = true;
            }
            attempted += 1;
            ws.stages(sys, t, y, h);
            st.rhs_evaluations += 11;
            let (err, y_finite) = ws.solution_and_error(y, h, opts.rtol, atol, nc);
            let mut finite = err.is_finite() && y_finite;
            let mut decision = Decision::Reject { h_new: h };
            if finite {
                decision = ctrl.decide(err, h);
                if let Decision::Accept { .. } = decision {
                    // FSAL stage k13 = f(t + h, y_new)
                    sys.rhs(t + h, &ws.y_new, &mut ws.k[12]);
                    st.rhs_evaluations += 1;
                    finite = all_finite(&ws.k[12]);
                }
            }
            if !finite {
                // NaN/inf somewhere in the trial step: retry with a smaller step
                nonfinite += 1;
                if nonfinite >= MAX_NONFINITE_RETRIES {
                    return Err(OdeError::NonFinite { t });
                }
                ctrl.rejected();
                st.rejected_steps += 1;
                last = false;
                h *= opts.fac_min;
                continue;
            }
            nonfinite = 0;
            match decision {
                Decision::Reject { h_new } => {
                    ctrl.rejected();
                    st.rejected_steps += 1;
                    last = false;
                    h = h_new;
                }
                Decision::Accept { h_new } => {
                    st.accepted_steps += 1;
                    let h_next = ctrl.accepted(err, h, h_new, h_max, posneg);
                    let t_new = if last { t_end } else { t + h };
                    dense.invalidate(t, h);
                    let end = finish_step(
                        sys,
                        ws,
                        dense,
                        st,
                        events,
                        observer,
                        &mut found,
                        y,
                        StepTimes {
                            t_old: t,
                            t_new,
                            h,
                            last,
                            posneg,
                        },
                    );
                    match end {
                        StepEnd::Continue => {
                            y.copy_from_slice(&ws.y_new);
                            ws.k.swap(0, 12);
                            std::mem::swap(&mut ws.g_old, &mut ws.g_new);
                            t = t_new;
                            if last {
                                return Ok(outcome(t, Status::Finished, found));
                            }
                            h = h_next;
                        }
                        StepEnd::Stop {
                            t: t_stop,
                            status,
                            at,
                        } => {
                            match at {
                                StateAt::Old => {}
                                StateAt::New => y.copy_from_slice(&ws.y_new),
                                StateAt::Event => y.copy_from_slice(&ws.y_event),
                            }
                            return Ok(outcome(t_stop, status, found));
                        }
                    }
                }
            }
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct StepTimes {
    t_old: f64,
    t_new: f64,
    h: f64,
    last: bool,
    posneg: f64,
}

/// Event detection and location, then the observer callbacks, for one accepted step.
#[allow(clippy::too_many_arguments)]
fn finish_step<E, O>(
    sys: &mut dyn OdeSystem,
    ws: &mut Workspace,
    dense: &mut DenseOutput,
    st: &mut Stats,
    events: &mut E,
    observer: &mut O,
    found: &mut Vec<EventHit>,
    y_old: &[f64],
    times: StepTimes,
) -> StepEnd
where
    E: EventFunctions + ?Sized,
    O: Observer + ?Sized,
{
    let StepTimes {
        t_old,
        t_new,
        h,
        last,
        posneg,
    } = times;
    let Workspace {
        k,
        ytmp,
        y_new,
        y_event,
        scratch,
        comp,
        g_old,
        g_new,
        sigma,
        hits,
    } = ws;
    let y_new: &[f64] = y_new;
    let mut src = DenseSource {
        sys,
        k,
        ytmp,
        y_old,
        y_new,
        dense,
        stats: st,
    };

    // 1. detection (one evaluation per event function) and location
    hits.clear();
    let tol = root_tolerance(t_old, t_new, h);
    // plain slices of equal length: no reloads of the vectors' headers inside the loop
    let ne = g_old.len();
    let (comp, g_old) = (&comp[..ne], &g_old[..ne]);
    let (g_new, sigma) = (&mut g_new[..ne], &mut sigma[..ne]);
    for idx in 0..ne {
        let (ci, level) = comp[idx];
        let g1 = if ci == GENERIC {
            events.eval(idx, t_new, y_new)
        } else {
            y_new[ci] - level
        };
        g_new[idx] = g1;
        let s1 = sign_of(g1);
        let s_ref = sigma[idx];
        if s_ref != 0 && s1 == -s_ref {
            let rising = s_ref < 0;
            if events.direction(idx).allows(rising) {
                let t_hit = if g_old[idx] == 0.0 {
                    t_old // crossed through an exact zero at the end of the previous step
                } else if ci != GENERIC {
                    // y[ci] - level on component ci of the dense output alone (the same
                    // values as the generic path below, bit for bit)
                    locate_root(
                        |tau| src.component(ci, tau) - level,
                        t_old,
                        g_old[idx],
                        t_new,
                        g1,
                        tol,
                    )
                } else {
                    let d = src.get();
                    locate_root(
                        |tau| {
                            d.eval(tau, scratch);
                            events.eval(idx, tau, scratch)
                        },
                        t_old,
                        g_old[idx],
                        t_new,
                        g1,
                        tol,
                    )
                };
                hits.push(EventHit {
                    index: idx,
                    t: t_hit,
                    rising,
                });
            }
        } else if last && s1 == 0 && s_ref != 0 {
            let rising = s_ref < 0;
            if events.direction(idx).allows(rising) {
                hits.push(EventHit {
                    index: idx,
                    t: t_new,
                    rising,
                });
            }
        }
        if s1 != 0 {
            sigma[idx] = s1;
        }
    }
    hits.sort_by(|a, b| {
        (a.t * posneg)
            .total_cmp(&(b.t * posneg))
            .then(a.index.cmp(&b.index))
    });

    // 2. report in time order; stop at the first terminal event
    let mut stop: Option<(f64, Status, StateAt)> = None;
    let mut y_event: &mut [f64] = y_event;
    for hit in hits.iter() {
        let at = if hit.t == t_new {
            StateAt::New
        } else if hit.t == t_old {
            StateAt::Old
        } else {
            StateAt::Event
        };
        found.push(*hit);
        // the state at the event is computed only if the observer asks for it (or we stop)
        let mut state = EventState {
            t: hit.t,
            at,
            y_old,
            y_new,
            y_event,
            computed: false,
            src,
        };
        let control = observer.on_event_state(hit, &mut state);
        let terminal = events.terminal(hit.index);
        if terminal || control == Control::Stop {
            state.compute();
        }
        EventState { y_event, src, .. } = state;
        if terminal {
            stop = Some((hit.t, Status::TerminalEvent(hit.index), at));
            break;
        }
        if control == Control::Stop {
            stop = Some((hit.t, Status::StoppedByObserver, at));
            break;
        }
    }

    // 3. the step itself (truncated at a stop)
    let (t_view, y_view): (f64, &[f64]) = match stop {
        None => (t_new, y_new),
        Some((ts, _, StateAt::Old)) => (ts, y_old),
        Some((ts, _, StateAt::New)) => (ts, y_new),
        Some((ts, _, StateAt::Event)) => (ts, y_event),
    };
    if t_view != t_old {
        let mut view = StepView {
            t_old,
            t: t_view,
            h,
            y_old,
            y: y_view,
            src,
        };
        if observer.on_step(&mut view) == Control::Stop && stop.is_none() {
            stop = Some((t_new, Status::StoppedByObserver, StateAt::New));
        }
    }
    match stop {
        None => StepEnd::Continue,
        Some((t, status, at)) => StepEnd::Stop { t, status, at },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_finite_finds_every_non_finite_value() {
        for n in [0, 1, 7, 8, 9, 16, 23, 64, 65] {
            let v: Vec<f64> = (0..n).map(|i| (i as f64 - 3.0) * 1e300).collect();
            assert!(all_finite(&v), "n = {n}");
            let extremes = [f64::MAX, -f64::MAX, f64::MIN_POSITIVE, -0.0, 5e-324];
            let w: Vec<f64> = (0..n).map(|i| extremes[i % extremes.len()]).collect();
            assert!(all_finite(&w), "n = {n}");
            for pos in 0..n {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut u = v.clone();
                    u[pos] = bad;
                    assert!(!all_finite(&u), "n = {n}, pos = {pos}, {bad}");
                }
            }
        }
    }
}
