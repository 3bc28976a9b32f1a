//! Built-in landscapes, named `builtin:NAME` on the command line.
//!
//! Until the FE crate produces the double-shell tables, the study's array
//! shell is represented by an **analytic stand-in**: a quartic with
//! `k_s = 250 N/m`, `H = 15 mm`, `a = 1.1e-3 m^2`, `m = 30 g`. Its numbers
//! are plausible for the study's shell (barrier `k_s H^2/4 = 14 mJ`, about
//! `0.1 mu R H T_total`; `a` about half the tube area) but are NOT FE
//! results; every landscape built here carries `stand_in = true` so that
//! outputs can say so. The stand-ins of the three geometries of the
//! continuum comparison scale the barrier like `mu R H T_total`:
//! `k_s = 250 N/m (T_total / 4 mm)(15 mm / H)`.

use crate::{Biased, Interpolation, Landscape, LandscapeError, Law, Polarity, Quartic};

/// Name of the default landscape of the array model.
pub const DEFAULT: &str = "paper-standin";

/// `(name, description)` of every built-in.
pub const NAMES: &[(&str, &str)] = &[
    (
        "paper-standin",
        "analytic stand-in for the study's double shell: quartic ks=250 N/m, H=15 mm, a=1.1e-3 m2, m=30 g",
    ),
    (
        "standin-h12.5-t3",
        "analytic stand-in for the double shell H = 12.5 mm, T_total = 3 mm: quartic ks=225 N/m, H=12.5 mm, a=1.1e-3 m2, m=30 g",
    ),
    (
        "standin-h15-t4",
        "analytic stand-in for the double shell H = 15 mm, T_total = 4 mm (= paper-standin)",
    ),
    (
        "standin-h17.5-t5",
        "analytic stand-in for the double shell H = 17.5 mm, T_total = 5 mm: quartic ks=267.86 N/m, H=17.5 mm, a=1.1e-3 m2, m=30 g",
    ),
    (
        "tunable-standin",
        "analytic stand-in for a charged tunable shell: the paper stand-in biased by a 5 mJ release (forward polarity)",
    ),
];

fn paper_quartic() -> Result<Quartic, LandscapeError> {
    Quartic::new(250.0, 0.015, 1.1e-3)
}

/// Aliases that follow the project's current defaults: `default` is the
/// array shell, `tunable` the charged tunable shell.
pub const ALIASES: &[(&str, &str)] = &[("default", DEFAULT), ("tunable", "tunable-standin")];

/// Look up a built-in by name (or alias).
pub fn lookup(name: &str, _interpolation: Interpolation) -> Result<Landscape, LandscapeError> {
    let name = ALIASES
        .iter()
        .find(|a| a.0 == name)
        .map(|a| a.1)
        .unwrap_or(name);
    let label = format!("builtin:{name}");
    let land = match name {
        "paper-standin" | "standin-h15-t4" => {
            Landscape::new(Law::Quartic(paper_quartic()?), label)?
        }
        // barrier scaled like mu R H T_total from the paper stand-in:
        // k_s = 250 N/m (T/4 mm)(15 mm/H)
        "standin-h12.5-t3" => {
            Landscape::new(Law::Quartic(Quartic::new(225.0, 0.0125, 1.1e-3)?), label)?
        }
        "standin-h17.5-t5" => Landscape::new(
            Law::Quartic(Quartic::new(250.0 * 1.25 * 15.0 / 17.5, 0.0175, 1.1e-3)?),
            label,
        )?,
        "tunable-standin" => Landscape::new(
            Law::Biased(Biased::new(paper_quartic()?, 0.005, Polarity::Forward)?),
            label,
        )?,
        _ => {
            return Err(LandscapeError::UnknownBuiltin {
                name: name.to_string(),
                known: NAMES
                    .iter()
                    .map(|n| n.0)
                    .chain(ALIASES.iter().map(|a| a.0))
                    .collect::<Vec<_>>()
                    .join(", "),
            })
        }
    };
    let mut land = land.with_mass(0.03)?;
    land.stand_in = true;
    Ok(land)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn every_listed_builtin_loads() {
        for (name, _) in NAMES {
            let l = lookup(name, Interpolation::Spline).unwrap();
            assert!(l.stand_in);
            assert_eq!(l.mass, Some(0.03));
        }
        assert!(lookup(DEFAULT, Interpolation::Spline).is_ok());
        for (alias, target) in ALIASES {
            assert_eq!(
                lookup(alias, Interpolation::Spline).unwrap().label,
                format!("builtin:{target}")
            );
        }
    }
}
