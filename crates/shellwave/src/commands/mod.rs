//! One module per subcommand.
pub mod chain;
pub mod figure;
pub mod theory;
