//! `shellwave figure NAME --out DIR`.

use crate::figures::{self, FIGURES};
use anyhow::Result;
use std::path::PathBuf;

/// Arguments of `shellwave figure`.
#[derive(Debug, clap::Args)]
pub struct FigureArgs {
    /// figure name (see --list), or "all"
    pub name: Option<String>,
    /// output folder
    #[arg(long, default_value = "out/figures")]
    pub out: PathBuf,
    /// list the figures
    #[arg(long)]
    pub list: bool,
    /// a coarse version (coarser FE meshes, smaller maps, shorter kink runs)
    #[arg(long)]
    pub quick: bool,
}

/// Run the command.
pub fn run(args: FigureArgs) -> Result<()> {
    if args.list || args.name.is_none() {
        for (name, what) in FIGURES {
            println!("{name:8} {what}");
        }
        return Ok(());
    }
    let name = args.name.unwrap_or_default();
    let names: Vec<&str> = if name == "all" {
        FIGURES.iter().map(|f| f.0).collect()
    } else {
        vec![name.as_str()]
    };
    let detail = figures::Detail::from_quick(args.quick);
    for n in names {
        if name == "all" && figures::UNAVAILABLE.iter().any(|u| u.0 == n) {
            eprintln!("{n}: skipped, cannot be drawn yet");
            continue;
        }
        let made = figures::make(n, &args.out, detail)?;
        for f in made.files {
            println!("{}", f.display());
        }
    }
    Ok(())
}
