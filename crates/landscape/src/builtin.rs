//! Built-in landscapes, named `builtin:NAME` on the command line.
//!
//! **FE built-ins** (the defaults): tables computed by the project's own
//! finite elements (`shellwave shell --kind double`), stored under
//! `data/landscapes/` with the exact command in each file's `# command:`
//! line (and in `data/README.md`): the minimum energy path of the double
//! shell between its two stable states, continued past both along the
//! volume-controlled branches. `paper-double` is the study's array shell
//! (R = 25.4, H = 15, T = 2 mm per half, T_total = 4 mm, S = 20 mm,
//! mu = 83 kPa, m = 30 g); `double-h12.5-t3`, `double-h15-t4` (=
//! `paper-double`) and `double-h17.5-t5` are the three geometries of the
//! continuum comparison. The minimum energy path, not the study's
//! pressure-loaded path, because it is continuous and monotone over the
//! whole travel with its maximum at the true saddle (spec 3.3).
//! `paper-double-loaded` is the same shell's pressure-loaded path
//! (`landscape_loaded.csv` of `shellwave shell --reach 80ml`): the
//! equilibria under a cavity pressure, i.e. the volume-controlled
//! branches, the snap at the natural branch's volume limit bridged by a
//! straight line, continued past the inverted state to the branch's end at
//! its pressure maximum (45.8 ml, 24.2 kPa: the largest suction the
//! axisymmetric shell holds; beyond, no equilibrium: it balloons). Every
//! shell of an array that only the air loads follows this path; with the
//! work coupling it is the reduced model of issue 20 (docs/model.md).
//! `tunable-charged` is the FE tunable shell (`shellwave shell --kind
//! tunable --prefill2 20ml`): the array's double shell in the stiffer
//! rubber between two caps, 20 ml of water in cavity 2; its minima differ
//! (the inversion releases energy), and `--tunable POS:POLARITY` mirrors
//! it for the other polarity ([`crate::Landscape::with_polarity`]).
//!
//! **Analytic stand-ins** (used until the FE tables existed, kept by name):
//! the study's array shell as a quartic with
//! `k_s = 250 N/m`, `H = 15 mm`, `a = 1.1e-3 m^2`, `m = 30 g`. Its numbers
//! are plausible for the study's shell (barrier `k_s H^2/4 = 14 mJ`, about
//! `0.1 mu R H T_total`; `a` about half the tube area) but are NOT FE
//! results; every landscape built here carries `stand_in = true` so that
//! outputs can say so. The stand-ins of the three geometries of the
//! continuum comparison scale the barrier like `mu R H T_total`:
//! `k_s = 250 N/m (T_total / 4 mm)(15 mm / H)`.

use crate::{Biased, Interpolation, Landscape, LandscapeError, Law, Polarity, Quartic, TableData};

/// Name of the default landscape of the array model: the study's array
/// shell on its pressure-loaded path, which with the work coupling and the
/// driven shell's FE drive table is the reduced model that matches the FE
/// array on the tanh drive (issue 20, docs/model.md). The minimum energy
/// path, the default before, is `paper-double`.
pub const DEFAULT: &str = "paper-double-loaded";

/// The reduced model a built-in table belongs to, where it has one:
/// `(table, coupling, drive table)`. The chain uses this coupling, and
/// under a tanh drive this drive table, unless told otherwise: the
/// pressure-loaded path gives the statics of a shell loaded by air only
/// with the work coupling (`dV'(u) dp`), and the tanh-driven shell needs
/// its second degree of freedom.
pub const REDUCED_MODELS: &[(&str, &str, &str)] =
    &[("paper-double-loaded", "work", "builtin:paper-double")];

/// The coupling and the drive table of [`REDUCED_MODELS`] for a landscape
/// labelled `label` (`builtin:NAME`), if it has them.
pub fn reduced_model(label: &str) -> Option<(&'static str, &'static str)> {
    let name = label.strip_prefix("builtin:")?;
    REDUCED_MODELS
        .iter()
        .find(|r| r.0 == name)
        .map(|r| (r.1, r.2))
}

/// The FE tables: `(name, CSV text)` (the text of `data/landscapes/*.csv`,
/// each with the command that produced it in its `# command:` line).
pub const FE_TABLES: &[(&str, &str)] = &[
    (
        "paper-double",
        include_str!("../../../data/landscapes/double-h15-t4.csv"),
    ),
    (
        "double-h15-t4",
        include_str!("../../../data/landscapes/double-h15-t4.csv"),
    ),
    (
        "paper-double-loaded",
        include_str!("../../../data/landscapes/double-h15-t4-loaded.csv"),
    ),
    (
        "double-h12.5-t3",
        include_str!("../../../data/landscapes/double-h12.5-t3.csv"),
    ),
    (
        "double-h17.5-t5",
        include_str!("../../../data/landscapes/double-h17.5-t5.csv"),
    ),
    (
        "tunable-charged",
        include_str!("../../../data/landscapes/tunable-charged.csv"),
    ),
];

/// `(name, description)` of every built-in.
pub const NAMES: &[(&str, &str)] = &[
    (
        "paper-double",
        "FE double shell of the study's array (R=25.4, H=15, T=2 mm per half, S=20 mm, mu=83 kPa, m=30 g): minimum energy path",
    ),
    (
        "paper-double-loaded",
        "FE double shell of the study's array: pressure-loaded (volume-controlled) path, snap bridged, continued along the inverted branch to its pressure maximum (45.8 ml, 24.2 kPa); path mass",
    ),
    (
        "double-h12.5-t3",
        "FE double shell H = 12.5 mm, T_total = 3 mm (R=25.4, S=20 mm, mu=83 kPa, m=30 g): minimum energy path",
    ),
    (
        "double-h15-t4",
        "FE double shell H = 15 mm, T_total = 4 mm (= paper-double)",
    ),
    (
        "double-h17.5-t5",
        "FE double shell H = 17.5 mm, T_total = 5 mm (R=25.4, S=20 mm, mu=83 kPa, m=30 g): minimum energy path",
    ),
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
        "tunable-charged",
        "FE tunable shell, charged: the array's double shell (mu=288 kPa) between caps H=12, T=1 mm (mu=83 kPa), 20 ml of water in cavity 2, m=30 g: minimum energy path (forward polarity)",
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
/// array shell, `tunable` the charged tunable shell (FE).
pub const ALIASES: &[(&str, &str)] = &[("default", DEFAULT), ("tunable", "tunable-charged")];

/// Look up a built-in by name (or alias).
pub fn lookup(name: &str, interpolation: Interpolation) -> Result<Landscape, LandscapeError> {
    let name = ALIASES
        .iter()
        .find(|a| a.0 == name)
        .map(|a| a.1)
        .unwrap_or(name);
    let label = format!("builtin:{name}");
    if let Some((_, text)) = FE_TABLES.iter().find(|t| t.0 == name) {
        let data = TableData::from_csv_str(text, &label)?;
        let land = Landscape::from_table(data, interpolation, &label)?;
        return if land.mass.is_some() {
            Ok(land)
        } else {
            land.with_mass(0.03)
        };
    }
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
    fn fe_double_shell_is_bistable_and_symmetric() {
        let l = lookup("paper-double", Interpolation::Spline).unwrap();
        assert!(!l.stand_in);
        // regression pin of the table's analysis (data/fe/double-h15-t4):
        // H_d = 14.6240 mm, U_b = 21.869 mJ on its 32 x 4 mesh; the table's
        // minima, located on its spline, give H_d = 14.6236 mm
        let h = l.half_travel();
        println!("H_d {h:e} m, barrier {:e} J", l.barrier_energy());
        assert!((h - 14.6236e-3).abs() < 0.0001e-3, "H = {h}");
        assert!(
            (l.barrier_energy() / 21.869e-3 - 1.0).abs() < 1e-4,
            "U_b = {}",
            l.barrier_energy()
        );
        // equal minima (mirror images; 8e-8 of U_b where the spline puts them)
        println!("minima differ by {:e} J", l.energy_difference());
        assert!(l.energy_difference().abs() < 1e-6 * l.barrier_energy());
        // the barrier sits between the minima, swept volume grows with u
        let (a, b) = l.stable_states();
        assert!(l.barrier_position() > a && l.barrier_position() < b);
        assert!(l.swept_volume(b) > l.swept_volume(a));
        assert_eq!(
            lookup("default", Interpolation::Spline).unwrap().label,
            "builtin:paper-double-loaded"
        );
    }

    #[test]
    fn the_loaded_path_has_the_shells_states_and_barrier_and_its_reduced_model() {
        let l = lookup("paper-double-loaded", Interpolation::Spline).unwrap();
        let m = lookup("paper-double", Interpolation::Spline).unwrap();
        // the same stable states and barrier (the loaded path passes
        // through the p = 0 saddle) to the tables' resolution
        let ((a, b), (ma, mb)) = (l.stable_states(), m.stable_states());
        assert!(
            (a - ma).abs() < 2e-5 && (b - mb).abs() < 2e-5,
            "{a} {b} vs {ma} {mb}"
        );
        assert!(
            (l.barrier_energy() / m.barrier_energy() - 1.0).abs() < 2e-3,
            "{} vs {}",
            l.barrier_energy(),
            m.barrier_energy()
        );
        // it reaches the inverted branch's pressure maximum, 45.8 ml
        let (_, hi) = l.table_range().unwrap();
        assert!((l.swept_volume(hi) - 45.8e-6).abs() < 0.1e-6);
        assert_eq!(
            reduced_model("builtin:paper-double-loaded"),
            Some(("work", "builtin:paper-double"))
        );
        assert_eq!(reduced_model("builtin:paper-double"), None);
        assert_eq!(
            lookup(DEFAULT, Interpolation::Spline).unwrap().label,
            l.label
        );
    }

    #[test]
    fn every_listed_builtin_loads() {
        for (name, _) in NAMES {
            let l = lookup(name, Interpolation::Spline).unwrap();
            // FE tables are not stand-ins; the analytic ones are
            assert_eq!(
                l.stand_in,
                !FE_TABLES.iter().any(|t| t.0 == *name),
                "{name}"
            );
            assert_eq!(l.mass, Some(0.03), "{name}");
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
