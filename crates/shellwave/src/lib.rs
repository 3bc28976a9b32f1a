//! The `shellwave` command-line tool as a library: subcommands, scenario
//! files, figures (drawn from result records only), output writers and the
//! resumable sweep runner.

pub mod commands;
pub mod figures;
pub mod output;
pub mod scenario;
pub mod studies;
pub mod sweep;
