//! One module per subcommand.
pub mod chain;
pub mod chain_fe;
pub mod figure;
pub mod map;
pub mod reproduce;
pub mod shell;
pub mod sweep;
pub mod theory;
pub mod verify;
