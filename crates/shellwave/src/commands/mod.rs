//! One module per subcommand.
pub mod chain;
pub mod figure;
pub mod sweep;
pub mod theory;
