//! Continuum theory of transition waves in arrays of bistable shells coupled
//! by air tubes: the phi^4 kink of spec section 5.
//!
//! * [`fit`] — the nonlinear air-spring force between neighbours (spec
//!   section 4), its least-squares linear stiffness `k`, and the quartic
//!   shell stiffness `k_s` fitted to a landscape (spec section 3.3);
//! * [`kink`] — [`KinkModel`]: `c0`, `c_s`, the kink width `w(c)`, its
//!   energy `E(c)`, `E_min`, and the speed `c(E_in)` (exact and small-c);
//! * [`nonlinear`] — [`NonlinearKink`]: the same kink with the exact
//!   (isothermal) air spring and the landscape itself, no fitted `k` or
//!   `k_s`: `E(c)`, `E_min`, `c(E_in)`, by quadrature;
//! * [`lattice`] — the kink at rest in the discrete array
//!   ([`lattice_rest_kink`]): the lattice's least kink energy, slightly
//!   below the continuum's;
//! * [`dissipation`] — the energy a shell dissipates as the kink passes
//!   (derived here: `(4/3) beta c H^2 / w`, a third of the published
//!   `4 beta c H^2 / w`), the energy recursion along a damped array, its
//!   continuum limit, the velocity decay and `N_stop`;
//! * [`summary()`] — all of it from a landscape and a tube, as one
//!   serialisable [`TheorySummary`];
//! * [`numerics`] — the quadrature and root finder used (no dependency on
//!   the simulation crates, so the theory is an independent check).
//!
//! # Units and conventions
//! Positions in shells (`x~ = x / L_t`), speeds `c`, `c0`, `c_s` in
//! shells/s, widths in shells; energies J, stiffnesses `k`, `k_s` N/m,
//! mass kg, `H` m, `beta` kg/s. Speeds are magnitudes (`0 <= c < c0`): a
//! backward kink `u = H [1 - tanh((x~ + c t)/w)]` has the same energy,
//! width and dissipation.

pub mod dissipation;
mod error;
pub mod fit;
pub mod kink;
pub mod lattice;
pub mod nonlinear;
pub mod numerics;
mod summary;

pub use dissipation::{ContinuumPoint, ShellState};
pub use error::TheoryError;
pub use fit::{
    fit_k, fit_k_kink, fit_ks, AirSpring, Coupling, EnergySample, FitRange, ForceSample, KFit,
    KsFit, P_ATM,
};
pub use kink::KinkModel;
pub use lattice::{lattice_rest_kink, LatticeKink};
pub use nonlinear::NonlinearKink;
pub use summary::{summary, TheorySummary, SYMMETRY_TOLERANCE};
