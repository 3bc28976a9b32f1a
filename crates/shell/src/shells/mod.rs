//! Shell set-ups: geometry + mesh + material + boundary conditions ->
//! problem. [`single`]: the single shell of spec 1.1 / 3.

pub mod single;

pub use single::{
    PoleControlPoint, SingleShell, SingleShellParams, SingleShellPath, SingleShellPoint,
    SingleShellPolePath,
};
