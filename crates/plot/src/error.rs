//! Error type of the crate.

use std::path::PathBuf;

/// Everything that can go wrong while validating or rendering a figure.
///
/// Validation happens before any file is created, so a figure with bad data
/// never leaves half-written output behind.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The figure (or waterfall/heatmap/grid) has nothing that could be drawn.
    #[error("{what} '{title}' is empty: {reason}")]
    Empty {
        /// Kind of plot ("figure", "waterfall", "heatmap", "grid").
        what: &'static str,
        /// Title of the offending plot.
        title: String,
        /// Why it counts as empty.
        reason: String,
    },

    /// A series (or trace) has x and y vectors of different lengths.
    #[error("series '{series}' of '{title}': x has {x_len} points but y has {y_len}")]
    LengthMismatch {
        /// Title of the figure that holds the series.
        title: String,
        /// Label of the series, or `#index` for unlabelled ones.
        series: String,
        /// Length of the x (or t) vector.
        x_len: usize,
        /// Length of the y vector.
        y_len: usize,
    },

    /// An explicit axis range is unusable (non-finite, empty or, on a log axis, non-positive).
    #[error("invalid {axis} range ({lo}, {hi}) for '{title}': {reason}")]
    InvalidRange {
        /// Title of the figure.
        title: String,
        /// Which axis ("x" or "y").
        axis: &'static str,
        /// Lower bound as given.
        lo: f64,
        /// Upper bound as given.
        hi: f64,
        /// What is wrong with it.
        reason: &'static str,
    },

    /// Data whose shape or values do not fit the plot kind (heatmap grids, offsets, sizes, ...).
    #[error("invalid data for '{title}': {reason}")]
    InvalidData {
        /// Title of the plot.
        title: String,
        /// What is wrong.
        reason: String,
    },

    /// The embedded font could not be registered with plotters.
    #[error("the embedded DejaVu Sans font could not be registered with plotters")]
    Font,

    /// Creating the output folder failed.
    #[error("cannot create folder {path}: {error}")]
    Io {
        /// Folder that could not be created.
        path: PathBuf,
        /// Underlying I/O error (in the message, so not also the source).
        error: std::io::Error,
    },

    /// The plotters backend failed while drawing or writing a file.
    #[error("drawing {path} failed: {message}")]
    Backend {
        /// File that was being produced.
        path: PathBuf,
        /// The backend's error message.
        message: String,
    },
}
