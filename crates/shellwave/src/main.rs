//! `shellwave`: bistable elastomer shells and the transition waves that run
//! through arrays of them.

use shellwave::commands;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "shellwave",
    version,
    about = "Bistable shells and transition waves in arrays of them"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a transition wave in an array of shells (default: the published N = 10 case)
    Chain(Box<commands::chain::ChainArgs>),
    /// The continuum kink model: k, k_s, c0, c_s, E_min; c, w and N_stop for an input energy
    Theory(Box<commands::theory::TheoryArgs>),
    /// A resumable parallel grid of array runs over any chain parameter
    Sweep(Box<commands::sweep::SweepArgs>),
    /// Regenerate a figure of the study from simulation records
    Figure(commands::figure::FigureArgs),
    /// Finite-element analysis of one shell: p-dV path through snap-through, stable states, landscape
    Shell(Box<commands::shell::ShellArgs>),
    /// Bistability and energy maps of single or double shells over a grid of geometries (resumable, parallel)
    Map(Box<commands::map::MapArgs>),
    /// Regenerate every figure of the study, with an index page (index.html) and summary.json
    Reproduce(commands::reproduce::ReproduceArgs),
    /// Run the verification cases (closed forms, finite differences, convergence rates)
    Verify(commands::verify::VerifyArgs),
}

/// Writing to a closed stdout (`shellwave chain --list | head -1`) ends the
/// program quietly with exit 0, as a Unix filter does, instead of the
/// standard library's "failed printing to stdout" panic (issue 23).
fn quiet_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let text = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if text.contains("failed printing to stdout") && text.contains("Broken pipe") {
            std::process::exit(0);
        }
        default(info);
    }));
}

fn main() -> ExitCode {
    quiet_on_broken_pipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Chain(a)) => commands::chain::run(*a),
        Some(Command::Figure(a)) => commands::figure::run(a),
        Some(Command::Theory(a)) => commands::theory::run(*a),
        Some(Command::Sweep(a)) => commands::sweep::run(*a),
        Some(Command::Shell(a)) => commands::shell::run(*a),
        Some(Command::Map(a)) => commands::map::run(*a),
        Some(Command::Verify(a)) => commands::verify::run(a),
        Some(Command::Reproduce(a)) => commands::reproduce::run(a),
        None => {
            use clap::CommandFactory;
            let _ = Cli::command().print_help();
            println!();
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
