//! Path following. [`volume`]: prescribed cavity volume (passes pressure
//! maxima; jumps at volume limit points, where pole or arc-length control is needed).

pub mod volume;

pub use volume::{solve_volume_controlled, PathPoint, VolumeControlParams};
