//! Shell set-ups: geometry + mesh + material + boundary conditions ->
//! problem. [`single`]: the single shell of spec 1.1 / 3; [`double`]: the
//! glued prestressed double shell of spec 1.2.

pub mod double;
pub mod single;

pub use double::{DoubleShell, DoubleShellParams, Flattening};
pub use single::{
    PoleControlPoint, SingleShell, SingleShellParams, SingleShellPath, SingleShellPoint,
    SingleShellPolePath,
};
