//! Axisymmetric finite-strain finite elements for incompressible neo-Hookean
//! shells (spec sections 2, 3, 7).
//!
//! Layout: [`material`] (constitutive laws, mixed u/p form), [`element`]
//! (axisymmetric Q9/P1 element), [`mesh`], [`cavity`] (enclosed volume),
//! [`assembly`] (global residual and tangent), [`solver`] (Newton, linear
//! solves via faer), [`continuation`] (volume control), [`mod@reference`]
//! (closed-form solutions for verification), [`profile`] (shell meridians),
//! [`constraints`] (rim supports), [`shells`] (shell set-ups), [`stability`]
//! (inertia of the tangent), [`analysis`] (paths through snap-through,
//! stationary states, bistability, landscapes).

// Index loops mirror the index notation of the tensor formulas.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod assembly;
pub mod cavity;
pub mod constraints;
pub mod contact;

pub mod continuation;
pub mod dynamics;
pub mod element;
pub mod error;
pub mod harmonics;
pub mod material;
pub mod mesh;
pub mod profile;
pub mod reference;
pub mod shells;
pub mod solver;
pub mod stability;
pub mod tensor;
pub mod verification;

pub use analysis::{
    analyse_single, analyse_single_observed, AnalysisObserver, AnalysisParams, NoObserver,
    ShellAnalysis,
};
pub use assembly::{Problem, State, Unknown};
pub use constraints::RimSupport;
pub use continuation::{
    solve_volume_controlled, DisplacementControlParams, PathPoint, VolumeControlParams,
};
pub use error::ShellError;
pub use material::{Material, NeoHookean};

/// A short tag of the discrete formulation (the Q9/P1 element with the
/// dilatation penalty `kappa`, in units of mu): part of every record and
/// cache key, so that results computed with another formulation are not
/// reused ("k10"; the records written before the penalty carry none). Take
/// it from the material actually used: [`NeoHookean::formulation_tag`].
pub fn formulation_tag_for(kappa: f64) -> String {
    format!("k{kappa}")
}
pub use mesh::Mesh;
pub use profile::ShellProfile;
pub use shells::{
    PoleControlPoint, SingleShell, SingleShellParams, SingleShellPath, SingleShellPolePath,
};
