//! Path following. [`volume`]: prescribed cavity volume (passes pressure
//! maxima; jumps at volume limit points, where pole or arc-length control is
//! needed). [`pole`]: prescribed mean displacement of a node set (the pole
//! cap) with adaptive steps. [`snap`]: volume control with adaptive steps
//! along legs, landing the snap at every volume limit point. [`arclength`]:
//! pseudo-arc-length continuation in the volume, through limit points and
//! along the unstable branches.

pub mod arclength;
pub mod pole;
pub mod snap;
pub mod volume;

pub use pole::{
    trace_displacement_controlled, ControlledPath, ControlledPoint, DisplacementControlParams,
};
pub use snap::{trace_volume_legs, Snap, SnapPathParams, VolumePath, VolumePathPoint};
pub use volume::{solve_volume_controlled, PathPoint, VolumeControlParams};
