//! Physical quantities written with units, parsed into SI values.
//!
//! Every quantity a user types (`"28 mm"`, `"10psi"`, `"30 g"`, `"100 ms"`,
//! `"1.1e-3 m2"`, `"250 N/m"`) is read with [`parse`] against the
//! [`Dimension`] the field expects. A bare number is taken to be in SI
//! units already. A unit of the wrong dimension, an unknown unit or a
//! non-finite number is an error that names the offending text.
//!
//! ```
//! use units::{parse, Dimension};
//! assert!((parse("10 psi", Dimension::Pressure).unwrap() - 68_947.57).abs() < 0.01);
//! assert_eq!(parse("28mm", Dimension::Length).unwrap(), 0.028);
//! assert!(parse("28 kg", Dimension::Length).is_err());
//! ```

use std::fmt;

/// Physical dimension of a quantity, used to check the unit a user wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// Pure number (no unit allowed except none).
    Dimensionless,
    /// metre
    Length,
    /// m^2
    Area,
    /// m^3
    Volume,
    /// kilogram
    Mass,
    /// second
    Time,
    /// 1/s
    Frequency,
    /// pascal
    Pressure,
    /// N/m
    Stiffness,
    /// kg/s (viscous damping coefficient)
    Damping,
    /// joule
    Energy,
    /// newton
    Force,
    /// m/s
    Velocity,
}

impl Dimension {
    /// The SI unit symbol of this dimension.
    pub fn si_symbol(self) -> &'static str {
        match self {
            Dimension::Dimensionless => "",
            Dimension::Length => "m",
            Dimension::Area => "m2",
            Dimension::Volume => "m3",
            Dimension::Mass => "kg",
            Dimension::Time => "s",
            Dimension::Frequency => "1/s",
            Dimension::Pressure => "Pa",
            Dimension::Stiffness => "N/m",
            Dimension::Damping => "kg/s",
            Dimension::Energy => "J",
            Dimension::Force => "N",
            Dimension::Velocity => "m/s",
        }
    }

    fn name(self) -> &'static str {
        match self {
            Dimension::Dimensionless => "a pure number",
            Dimension::Length => "a length",
            Dimension::Area => "an area",
            Dimension::Volume => "a volume",
            Dimension::Mass => "a mass",
            Dimension::Time => "a time",
            Dimension::Frequency => "a frequency",
            Dimension::Pressure => "a pressure",
            Dimension::Stiffness => "a stiffness",
            Dimension::Damping => "a damping coefficient",
            Dimension::Energy => "an energy",
            Dimension::Force => "a force",
            Dimension::Velocity => "a velocity",
        }
    }
}

/// Why a quantity could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// The text has no leading number.
    #[error("'{text}' is not a number with a unit (expected e.g. '28 mm')")]
    NotANumber {
        /// the text as written
        text: String,
    },
    /// The number is NaN or infinite.
    #[error("'{text}' is not a finite number")]
    NonFinite {
        /// the text as written
        text: String,
    },
    /// The unit is not in the table.
    #[error("unknown unit '{unit}' in '{text}' (expected {expected}, e.g. {examples})")]
    UnknownUnit {
        /// the unit as written
        unit: String,
        /// the text as written
        text: String,
        /// the expected dimension, in words
        expected: &'static str,
        /// examples of accepted units
        examples: String,
    },
    /// The unit is known but measures something else.
    #[error("unit '{unit}' in '{text}' is {found}, but {expected} is expected")]
    WrongDimension {
        /// the unit as written
        unit: String,
        /// the text as written
        text: String,
        /// what the unit measures
        found: &'static str,
        /// what the field expects
        expected: &'static str,
    },
}

/// (symbol, dimension, factor to SI). Symbols are matched exactly, after
/// removing spaces, `^` and `*` ("m^2" = "m2", "N*s/m" = "Ns/m").
const UNITS: &[(&str, Dimension, f64)] = &[
    // length
    ("m", Dimension::Length, 1.0),
    ("cm", Dimension::Length, 1e-2),
    ("mm", Dimension::Length, 1e-3),
    ("um", Dimension::Length, 1e-6),
    ("µm", Dimension::Length, 1e-6),
    ("in", Dimension::Length, 0.0254),
    // area
    ("m2", Dimension::Area, 1.0),
    ("cm2", Dimension::Area, 1e-4),
    ("mm2", Dimension::Area, 1e-6),
    // volume
    ("m3", Dimension::Volume, 1.0),
    ("cm3", Dimension::Volume, 1e-6),
    ("mm3", Dimension::Volume, 1e-9),
    ("l", Dimension::Volume, 1e-3),
    ("L", Dimension::Volume, 1e-3),
    ("ml", Dimension::Volume, 1e-6),
    ("mL", Dimension::Volume, 1e-6),
    ("cc", Dimension::Volume, 1e-6),
    // mass
    ("kg", Dimension::Mass, 1.0),
    ("g", Dimension::Mass, 1e-3),
    ("mg", Dimension::Mass, 1e-6),
    // time
    ("s", Dimension::Time, 1.0),
    ("ms", Dimension::Time, 1e-3),
    ("us", Dimension::Time, 1e-6),
    ("µs", Dimension::Time, 1e-6),
    ("min", Dimension::Time, 60.0),
    // frequency
    ("1/s", Dimension::Frequency, 1.0),
    ("Hz", Dimension::Frequency, 1.0),
    ("kHz", Dimension::Frequency, 1e3),
    ("1/ms", Dimension::Frequency, 1e3),
    // pressure
    ("Pa", Dimension::Pressure, 1.0),
    ("kPa", Dimension::Pressure, 1e3),
    ("MPa", Dimension::Pressure, 1e6),
    ("GPa", Dimension::Pressure, 1e9),
    ("bar", Dimension::Pressure, 1e5),
    ("mbar", Dimension::Pressure, 1e2),
    ("psi", Dimension::Pressure, 6_894.757_293_168_361),
    ("atm", Dimension::Pressure, 101_325.0),
    ("N/m2", Dimension::Pressure, 1.0),
    // stiffness
    ("N/m", Dimension::Stiffness, 1.0),
    ("N/mm", Dimension::Stiffness, 1e3),
    ("kN/m", Dimension::Stiffness, 1e3),
    // damping
    ("kg/s", Dimension::Damping, 1.0),
    ("g/s", Dimension::Damping, 1e-3),
    ("Ns/m", Dimension::Damping, 1.0),
    // energy
    ("J", Dimension::Energy, 1.0),
    ("mJ", Dimension::Energy, 1e-3),
    ("uJ", Dimension::Energy, 1e-6),
    ("µJ", Dimension::Energy, 1e-6),
    ("Nm", Dimension::Energy, 1.0),
    // force
    ("N", Dimension::Force, 1.0),
    ("mN", Dimension::Force, 1e-3),
    ("kN", Dimension::Force, 1e3),
    // velocity
    ("m/s", Dimension::Velocity, 1.0),
    ("mm/s", Dimension::Velocity, 1e-3),
    ("cm/s", Dimension::Velocity, 1e-2),
];

fn examples(dim: Dimension) -> String {
    let list: Vec<&str> = UNITS
        .iter()
        .filter(|(_, d, _)| *d == dim)
        .map(|(s, _, _)| *s)
        .take(5)
        .collect();
    if list.is_empty() {
        "a bare number".to_string()
    } else {
        list.join(", ")
    }
}

/// Split "12.5e-3 mm" into ("12.5e-3", "mm").
fn split_number(text: &str) -> (&str, &str) {
    let bytes = text.as_bytes();
    let mut end = 0;
    let mut seen_digit = false;
    let mut seen_e = false;
    while end < bytes.len() {
        let c = bytes[end] as char;
        let ok = match c {
            '0'..='9' => {
                seen_digit = true;
                true
            }
            '+' | '-' => end == 0 || matches!(bytes[end - 1] as char, 'e' | 'E'),
            '.' => !seen_e,
            'e' | 'E' => {
                // an exponent only if a digit (optionally signed) follows
                let next = bytes.get(end + 1).map(|b| *b as char);
                let next2 = bytes.get(end + 2).map(|b| *b as char);
                let is_exp = seen_digit
                    && !seen_e
                    && (matches!(next, Some('0'..='9'))
                        || (matches!(next, Some('+' | '-')) && matches!(next2, Some('0'..='9'))));
                if is_exp {
                    seen_e = true;
                }
                is_exp
            }
            _ => false,
        };
        if !ok {
            break;
        }
        end += 1;
    }
    (&text[..end], &text[end..])
}

/// Parse a quantity of the given dimension into its SI value.
///
/// Accepts `"<number>[ ]<unit>"`; a bare number is SI. `inf`/`nan` and
/// other non-finite values are refused.
pub fn parse(text: &str, dim: Dimension) -> Result<f64, UnitError> {
    let trimmed = text.trim();
    let lower = trimmed.to_ascii_lowercase();
    if matches!(
        lower.as_str(),
        "nan" | "inf" | "-inf" | "+inf" | "infinity" | "-infinity"
    ) {
        return Err(UnitError::NonFinite {
            text: text.to_string(),
        });
    }
    let (num, unit) = split_number(trimmed);
    let value: f64 = num.parse().map_err(|_| UnitError::NotANumber {
        text: text.to_string(),
    })?;
    if !value.is_finite() {
        return Err(UnitError::NonFinite {
            text: text.to_string(),
        });
    }
    let unit: String = unit
        .chars()
        .filter(|c| !c.is_whitespace() && *c != '^' && *c != '*' && *c != '·')
        .collect();
    if unit.is_empty() {
        return Ok(value);
    }
    match UNITS.iter().find(|(s, _, _)| *s == unit) {
        // a finite number can still overflow in SI ("1e300 GPa")
        Some((_, d, f)) if *d == dim => match value * f {
            si if si.is_finite() => Ok(si),
            _ => Err(UnitError::NonFinite {
                text: text.to_string(),
            }),
        },
        Some((_, d, _)) => Err(UnitError::WrongDimension {
            unit,
            text: text.to_string(),
            found: d.name(),
            expected: dim.name(),
        }),
        None => Err(UnitError::UnknownUnit {
            unit,
            text: text.to_string(),
            expected: dim.name(),
            examples: examples(dim),
        }),
    }
}

/// A value in SI units printed with its SI symbol, e.g. `0.028 m`.
#[derive(Debug, Clone, Copy)]
pub struct Si(pub f64, pub Dimension);

impl fmt::Display for Si {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sym = self.1.si_symbol();
        if sym.is_empty() {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{} {}", self.0, sym)
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_studys_quantities() {
        assert_relative_eq!(parse("69 kPa", Dimension::Pressure).unwrap(), 69e3);
        assert_relative_eq!(
            parse("10psi", Dimension::Pressure).unwrap(),
            68_947.572_931_683_6,
            max_relative = 1e-12
        );
        assert_relative_eq!(parse("28 mm", Dimension::Length).unwrap(), 0.028);
        assert_relative_eq!(parse("100 ms", Dimension::Time).unwrap(), 0.1);
        assert_relative_eq!(parse("30 g", Dimension::Mass).unwrap(), 0.03);
        assert_relative_eq!(parse("2.5 kg/s", Dimension::Damping).unwrap(), 2.5);
        assert_relative_eq!(parse("43.4 1/s", Dimension::Frequency).unwrap(), 43.4);
        assert_relative_eq!(parse("1.1e-3m2", Dimension::Area).unwrap(), 1.1e-3);
        assert_relative_eq!(parse("1.1e-3 m^2", Dimension::Area).unwrap(), 1.1e-3);
        assert_relative_eq!(parse("20 ml", Dimension::Volume).unwrap(), 20e-6);
        assert_relative_eq!(parse("250N/m", Dimension::Stiffness).unwrap(), 250.0);
        assert_relative_eq!(parse("-3e2", Dimension::Length).unwrap(), -300.0);
        assert_relative_eq!(parse(".5 s", Dimension::Time).unwrap(), 0.5);
    }

    #[test]
    fn bad_input_is_named() {
        let e = parse("28 furlongs", Dimension::Length).unwrap_err();
        assert!(e.to_string().contains("furlongs"), "{e}");
        let e = parse("28 kg", Dimension::Length).unwrap_err();
        assert!(matches!(e, UnitError::WrongDimension { .. }), "{e}");
        assert!(e.to_string().contains("a mass"));
        assert!(matches!(
            parse("NaN", Dimension::Length),
            Err(UnitError::NonFinite { .. })
        ));
        assert!(matches!(
            parse("1e999 m", Dimension::Length),
            Err(UnitError::NonFinite { .. })
        ));
        assert!(matches!(
            parse("mm", Dimension::Length),
            Err(UnitError::NotANumber { .. })
        ));
        assert!(matches!(
            parse("", Dimension::Length),
            Err(UnitError::NotANumber { .. })
        ));
    }

    #[test]
    fn exponent_versus_unit_letter() {
        // "2e" is not an exponent: nothing follows, so 'e' starts a unit
        assert!(parse("2e", Dimension::Length).is_err());
        assert_relative_eq!(parse("2e-3m", Dimension::Length).unwrap(), 2e-3);
        assert_relative_eq!(parse("2E+1 mm", Dimension::Length).unwrap(), 0.02);
    }

    proptest::proptest! {
        #[test]
        fn round_trip_millimetres(x in -1e6f64..1e6) {
            let text = format!("{x} mm");
            let v = parse(&text, Dimension::Length).unwrap();
            proptest::prop_assert!((v - x * 1e-3).abs() <= 1e-15 * x.abs().max(1.0));
        }

        #[test]
        fn never_panics(s in ".{0,12}") {
            let _ = parse(&s, Dimension::Pressure);
        }
    }
}
