//! Errors of landscape construction, with the offending field or line named.

use std::path::PathBuf;

/// Why a landscape could not be built.
#[derive(Debug, thiserror::Error)]
pub enum LandscapeError {
    /// A parameter is out of its physical range.
    #[error("invalid landscape parameter '{name}' = {value}: {why}")]
    InvalidParameter {
        /// parameter name as the user writes it
        name: &'static str,
        /// its value (SI)
        value: f64,
        /// what is wrong
        why: &'static str,
    },
    /// The landscape spec string could not be read.
    #[error("cannot read landscape '{spec}': {why}")]
    BadSpec {
        /// the spec as written
        spec: String,
        /// what is wrong
        why: String,
    },
    /// A quantity inside the spec string has a bad unit or number.
    #[error("landscape '{spec}', key '{key}': {error}")]
    BadQuantity {
        /// the spec as written
        spec: String,
        /// the key whose value failed
        key: String,
        /// the unit error (in the message, so not also the error's source)
        error: Box<units::UnitError>,
    },
    /// No built-in landscape of that name.
    #[error("unknown built-in landscape '{name}' (known: {known})")]
    UnknownBuiltin {
        /// the requested name
        name: String,
        /// the names that exist
        known: String,
    },
    /// The table file could not be opened or read.
    #[error("cannot read landscape table {path}: {error}")]
    Io {
        /// the file
        path: PathBuf,
        /// the I/O error (in the message, so not also the error's source:
        /// a report of the chain would say it twice)
        error: std::io::Error,
    },
    /// The CSV is malformed.
    #[error("landscape table {origin}, line {line}: {why}")]
    Table {
        /// file name or "&lt;built-in NAME&gt;"
        origin: String,
        /// 1-based line number in the file (0 when not tied to one line)
        line: usize,
        /// what is wrong
        why: String,
    },
    /// The energy has fewer than two stable states.
    #[error("landscape {origin} is not bistable: {why}")]
    NotBistable {
        /// where the landscape came from
        origin: String,
        /// what was found
        why: String,
    },
}
