//! The shell of a kinematic drive, with a second degree of freedom.
//!
//! A tanh drive prescribes the pole of one shell. A 1-DOF shell then
//! sweeps its landscape's `dV(u)` into the tube it compresses, whatever
//! the air in that tube does. The FE shell does not: with its pole held,
//! the air pushes its flanks back (the array's double shell sweeps 8.6 of
//! its 16.9 ml, docs/fe-array.md). A [`DriveTable`] carries what the FE
//! shell does instead: the volume `X(s, p)` it expels at pole travel `s`
//! from its start state when the air it compresses stands at gauge
//! pressure `p`, sampled from constrained FE solves (`shellwave shell
//! --kind double --drive-table`: the pole cap held, a dead cavity load).
//! The chain solves `X = X(s(t), p(X))` for the driven shell at every
//! evaluation (`chain::Scenario::drive`).
//!
//! # Schema
//! CSV with a header row, `#` comment lines (`# key: value` kept as
//! metadata), columns in any order:
//!
//! | column  | unit | meaning                                                     |
//! |---------|------|-------------------------------------------------------------|
//! | `s_m`   | m    | pole travel from the start state, from 0 to the other state |
//! | `p_Pa`  | Pa   | gauge pressure of the compressed air                        |
//! | `dV_m3` | m^3  | volume expelled into it                                     |
//!
//! The rows form a grid: every pressure (at least 2, strictly increasing,
//! at most [`MAX_PRESSURES`]) with the same travels (at least
//! [`crate::table::MIN_POINTS`], strictly increasing, the first 0).
//! Other columns (`U_J`, `F_N`, `snapped`) are ignored.
//!
//! # Interpolation, and outside the grid
//! Monotone piecewise cubics (PCHIP, as the mass of [`crate::table`]) in
//! `s` along every pressure, so that `X` does not overshoot where the held
//! shell snaps (the volume jumps by 12 ml within one travel step at
//! `p = 0`); then a cubic Hermite across the pressures at the query's
//! travel, with three-point slopes: linear in the rows' values, so the
//! derivative in `s` is exact (the chain's energy ledger integrates
//! `p dX/dt`). `X` is C1.
//! Travels outside `[0, s_max]` are clamped (the drive never leaves them).
//! Beyond the pressure range `X` continues linearly with its slope at the
//! end: an extrapolation the chain reports (`max_outside_drive_pa`).

use crate::table::{comment_or_blank, pchip};
use crate::LandscapeError;
use std::collections::BTreeMap;
use std::path::Path;

/// Most pressures a table may have.
pub const MAX_PRESSURES: usize = 64;

/// The driven shell's swept volume `X(s, p)`.
#[derive(Debug, Clone)]
pub struct DriveTable {
    travels: Vec<f64>,
    pressures: Vec<f64>,
    /// PCHIP coefficients in `s` of every pressure's row
    rows: Vec<Vec<[f64; 4]>>,
    /// `# key: value` lines
    pub metadata: BTreeMap<String, String>,
    /// where it came from (spec or file)
    pub label: String,
}

/// `X` and its partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveVolume {
    /// swept volume X (m^3)
    pub swept: f64,
    /// dX/ds (m^2)
    pub d_travel: f64,
    /// dX/dp (m^3/Pa)
    pub d_pressure: f64,
}

/// Built-in drive tables: `(name, CSV text)`.
pub const BUILTINS: &[(&str, &str)] = &[(
    "paper-double",
    include_str!("../../../data/landscapes/double-h15-t4-drive.csv"),
)];

impl DriveTable {
    /// `builtin:NAME` or `file:PATH.csv` (relative to `base_dir` if given).
    pub fn from_spec(spec: &str, base_dir: Option<&Path>) -> Result<Self, LandscapeError> {
        let bad = |why: String| LandscapeError::BadSpec {
            spec: spec.to_string(),
            why,
        };
        let (kind, rest) = spec
            .split_once(':')
            .ok_or_else(|| bad("expected 'builtin:NAME' or 'file:PATH.csv'".into()))?;
        match kind.trim() {
            "builtin" => {
                let name = rest.trim();
                let (_, text) = BUILTINS.iter().find(|b| b.0 == name).ok_or_else(|| {
                    LandscapeError::UnknownBuiltin {
                        name: name.to_string(),
                        known: BUILTINS.iter().map(|b| b.0).collect::<Vec<_>>().join(", "),
                    }
                })?;
                Self::from_csv_str(text, &format!("builtin:{name}"))
            }
            "file" => {
                let p = Path::new(rest.trim());
                let path = match base_dir {
                    Some(b) if p.is_relative() => b.join(p),
                    _ => p.to_path_buf(),
                };
                let text = std::fs::read_to_string(&path).map_err(|error| LandscapeError::Io {
                    path: path.clone(),
                    error,
                })?;
                Self::from_csv_str(&text, spec)
            }
            other => Err(bad(format!(
                "unknown drive table kind '{other}' (builtin, file)"
            ))),
        }
    }

    /// Parse CSV text (see the module's schema).
    pub fn from_csv_str(text: &str, origin: &str) -> Result<Self, LandscapeError> {
        let err = |line: usize, why: String| LandscapeError::Table {
            origin: origin.to_string(),
            line,
            why,
        };
        let mut metadata = BTreeMap::new();
        let mut header: Option<(usize, Vec<String>)> = None;
        let mut records: Vec<(usize, f64, f64, f64)> = Vec::new();
        let mut cols = (0, 0, 0);
        for (i, line) in text.lines().enumerate() {
            if comment_or_blank(line, &mut metadata) {
                continue;
            }
            let t = line.trim();
            let fields: Vec<&str> = t.split(',').map(str::trim).collect();
            match &header {
                None => {
                    let names: Vec<String> = fields.iter().map(|s| s.to_string()).collect();
                    let find = |name: &str| {
                        names
                            .iter()
                            .position(|n| n == name)
                            .ok_or_else(|| err(i + 1, format!("missing column '{name}'")))
                    };
                    cols = (find("s_m")?, find("p_Pa")?, find("dV_m3")?);
                    header = Some((i + 1, names));
                }
                Some((_, names)) => {
                    if fields.len() != names.len() {
                        return Err(err(
                            i + 1,
                            format!("{} fields, the header has {}", fields.len(), names.len()),
                        ));
                    }
                    let num = |k: usize| -> Result<f64, LandscapeError> {
                        let v: f64 = fields[k].parse().map_err(|_| {
                            err(
                                i + 1,
                                format!("'{}' in column '{}' is not a number", fields[k], names[k]),
                            )
                        })?;
                        if v.is_finite() {
                            Ok(v)
                        } else {
                            Err(err(i + 1, format!("column '{}' is not finite", names[k])))
                        }
                    };
                    records.push((i + 1, num(cols.0)?, num(cols.1)?, num(cols.2)?));
                }
            }
        }
        if header.is_none() {
            return Err(err(0, "no header row".into()));
        }
        // group by pressure, in file order
        let mut pressures: Vec<f64> = Vec::new();
        let mut groups: Vec<Vec<(usize, f64, f64)>> = Vec::new();
        for &(line, s, p, x) in &records {
            match pressures.iter().position(|&q| q == p) {
                Some(k) => groups[k].push((line, s, x)),
                None => {
                    pressures.push(p);
                    groups.push(vec![(line, s, x)]);
                }
            }
        }
        if pressures.len() < 2 || pressures.len() > MAX_PRESSURES {
            return Err(err(
                0,
                format!(
                    "{} pressures: a drive table needs 2 to {MAX_PRESSURES}",
                    pressures.len()
                ),
            ));
        }
        if pressures.windows(2).any(|w| w[1] <= w[0]) {
            return Err(err(
                0,
                "the pressures must increase from block to block".into(),
            ));
        }
        let travels: Vec<f64> = groups[0].iter().map(|r| r.1).collect();
        if travels.len() < crate::table::MIN_POINTS {
            return Err(err(
                0,
                format!(
                    "{} travels per pressure: at least {} are needed",
                    travels.len(),
                    crate::table::MIN_POINTS
                ),
            ));
        }
        if travels[0] != 0.0 {
            return Err(err(groups[0][0].0, "the first travel must be 0".into()));
        }
        if let Some(w) = groups[0].windows(2).find(|w| w[1].1 <= w[0].1) {
            return Err(err(w[1].0, "the travels must increase".into()));
        }
        let mut rows = Vec::with_capacity(groups.len());
        for (k, g) in groups.iter().enumerate() {
            if g.len() != travels.len() || g.iter().zip(&travels).any(|(r, &s)| r.1 != s) {
                return Err(err(
                    g.first().map_or(0, |r| r.0),
                    format!(
                        "the rows at p = {} Pa do not have the travels of the first pressure",
                        pressures[k]
                    ),
                ));
            }
            let x: Vec<f64> = g.iter().map(|r| r.2).collect();
            rows.push(pchip(&travels, &x));
        }
        Ok(Self {
            travels,
            pressures,
            rows,
            metadata,
            label: origin.to_string(),
        })
    }

    /// The whole travel (m): the other stable state's.
    pub fn travel(&self) -> f64 {
        self.travels[self.travels.len() - 1]
    }

    /// The tabulated pressures' range (Pa).
    pub fn pressure_range(&self) -> (f64, f64) {
        (self.pressures[0], self.pressures[self.pressures.len() - 1])
    }

    /// `X(s, p)` and its partial derivatives (see the module's notes for
    /// outside the grid).
    pub fn swept(&self, s: f64, p: f64) -> DriveVolume {
        let s_max = self.travel();
        let (s, inside) = if s <= 0.0 {
            (0.0, false)
        } else if s >= s_max {
            (s_max, false)
        } else {
            (s, true)
        };
        let i = match self
            .travels
            .binary_search_by(|t| t.partial_cmp(&s).unwrap_or(std::cmp::Ordering::Less))
        {
            Ok(i) => i.min(self.travels.len() - 2),
            Err(i) => i.saturating_sub(1).min(self.travels.len() - 2),
        };
        let ds = s - self.travels[i];
        let k = self.pressures.len();
        let mut f = [0.0; MAX_PRESSURES];
        let mut g = [0.0; MAX_PRESSURES];
        for (j, row) in self.rows.iter().enumerate() {
            let [c0, c1, c2, c3] = row[i];
            f[j] = c0 + ds * (c1 + ds * (c2 + ds * c3));
            g[j] = if inside {
                c1 + ds * (2.0 * c2 + 3.0 * ds * c3)
            } else {
                0.0
            };
        }
        let (x, xp) = hermite_across(&self.pressures, &f[..k], p);
        let (xs, _) = hermite_across(&self.pressures, &g[..k], p);
        DriveVolume {
            swept: x,
            d_travel: xs,
            d_pressure: xp,
        }
    }
}

/// The cubic Hermite interpolant through `(x_j, y_j)` at `at`, value and
/// slope, with three-point slopes (centred at interior nodes, one-sided at
/// the ends); linear with the end slope beyond the ends. It is linear in
/// the `y_j`, so interpolating the rows' `dX/ds` gives the exact `s`
/// derivative of the interpolated `X`, which the chain's energy ledger
/// needs (a limited PCHIP across the pressures would not commute with it).
fn hermite_across(x: &[f64], y: &[f64], at: f64) -> (f64, f64) {
    let n = x.len();
    let h = |j: usize| x[j + 1] - x[j];
    let d = |j: usize| (y[j + 1] - y[j]) / h(j);
    let slope = |j: usize| -> f64 {
        if n == 2 {
            d(0)
        } else if j == 0 {
            ((2.0 * h(0) + h(1)) * d(0) - h(0) * d(1)) / (h(0) + h(1))
        } else if j == n - 1 {
            let (h0, h1) = (h(n - 2), h(n - 3));
            ((2.0 * h0 + h1) * d(n - 2) - h0 * d(n - 3)) / (h0 + h1)
        } else {
            (h(j - 1) * d(j) + h(j) * d(j - 1)) / (h(j - 1) + h(j))
        }
    };
    let eval = |i: usize, t: f64| {
        let (di, dj, hi, del) = (slope(i), slope(i + 1), h(i), d(i));
        let c2 = (3.0 * del - 2.0 * di - dj) / hi;
        let c3 = (di + dj - 2.0 * del) / (hi * hi);
        (
            y[i] + t * (di + t * (c2 + t * c3)),
            di + t * (2.0 * c2 + 3.0 * t * c3),
        )
    };
    if at <= x[0] {
        let (v, sl) = eval(0, 0.0);
        return (v + sl * (at - x[0]), sl);
    }
    if at >= x[n - 1] {
        let (v, sl) = eval(n - 2, x[n - 1] - x[n - 2]);
        return (v + sl * (at - x[n - 1]), sl);
    }
    let i = x
        .partition_point(|&xi| xi <= at)
        .saturating_sub(1)
        .min(n - 2);
    eval(i, at - x[i])
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn grid(f: impl Fn(f64, f64) -> f64) -> String {
        let mut s = String::from("# source: test\ns_m,p_Pa,dV_m3\n");
        for k in 0..6 {
            let p = 1000.0 * k as f64;
            for i in 0..=20 {
                let t = 0.03 * i as f64 / 20.0;
                s.push_str(&format!("{t:e},{p:e},{:e}\n", f(t, p)));
            }
        }
        s
    }

    #[test]
    fn a_smooth_table_interpolates_with_consistent_derivatives() {
        let f = |s: f64, p: f64| 1e-6 * (500.0 * s + 2e5 * s * s) * (1.0 - 3e-5 * p);
        let t = DriveTable::from_csv_str(&grid(f), "test").unwrap();
        assert_eq!(t.travel(), 0.03);
        assert_eq!(t.pressure_range(), (0.0, 5000.0));
        for &(s, p) in &[(0.0071, 1300.0), (0.0213, 3900.0), (0.015, 2500.0)] {
            let x = t.swept(s, p);
            assert!(
                (x.swept - f(s, p)).abs() < 2e-3 * f(s, p),
                "{} {}",
                x.swept,
                f(s, p)
            );
            let h = 1e-7;
            let fd_s = (t.swept(s + h, p).swept - t.swept(s - h, p).swept) / (2.0 * h);
            let fd_p = (t.swept(s, p + 1.0).swept - t.swept(s, p - 1.0).swept) / 2.0;
            assert!(
                (x.d_travel - fd_s).abs() < 1e-6 * fd_s.abs(),
                "{} {fd_s}",
                x.d_travel
            );
            assert!(
                (x.d_pressure - fd_p).abs() < 1e-6 * fd_p.abs(),
                "{} {fd_p}",
                x.d_pressure
            );
        }
        // nodes are reproduced exactly
        let x = t.swept(0.015, 2000.0);
        assert!((x.swept - f(0.015, 2000.0)).abs() < 1e-18);
        // beyond the pressures: linear, with the end slope
        let (a, b) = (t.swept(0.02, 5000.0), t.swept(0.02, 6000.0));
        assert!((b.swept - a.swept - 1000.0 * a.d_pressure).abs() < 1e-15);
        // beyond the travel: clamped
        assert_eq!(t.swept(0.05, 100.0).swept, t.swept(0.03, 100.0).swept);
        assert_eq!(t.swept(0.05, 100.0).d_travel, 0.0);
    }

    #[test]
    fn a_jump_in_the_volume_does_not_overshoot() {
        // a snap at s = 0.02: the volume jumps between two travel nodes
        let f = |s: f64, _p: f64| {
            if s < 0.02 {
                1e-6 * s
            } else {
                1.6e-5 + 1e-6 * s
            }
        };
        let t = DriveTable::from_csv_str(&grid(f), "test").unwrap();
        let (lo, hi) = (f(0.0195, 0.0), f(0.0210, 0.0));
        for i in 0..=100 {
            let s = 0.0195 + 0.0015 * i as f64 / 100.0;
            let x = t.swept(s, 1234.0).swept;
            assert!(
                x >= lo - 1e-15 && x <= hi + 1e-15,
                "{x} outside [{lo}, {hi}]"
            );
        }
    }

    #[test]
    fn malformed_tables_are_refused_with_the_reason() {
        let one = "s_m,p_Pa,dV_m3\n0,0,0\n1,0,1\n";
        let e = DriveTable::from_csv_str(one, "x").unwrap_err().to_string();
        assert!(e.contains("1 pressures"), "{e}");
        let missing = "s_m,dV_m3\n0,0\n";
        let e = DriveTable::from_csv_str(missing, "x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing column 'p_Pa'"), "{e}");
        let mut ragged = grid(|s, _| s);
        ragged.push_str("0.04,5000,1\n");
        let e = DriveTable::from_csv_str(&ragged, "x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("do not have the travels"), "{e}");
        let nan = "s_m,p_Pa,dV_m3\n0,0,nan\n";
        let e = DriveTable::from_csv_str(nan, "x").unwrap_err().to_string();
        assert!(
            e.contains("not finite") || e.contains("not a number"),
            "{e}"
        );
    }

    #[test]
    fn the_builtin_reads() {
        let t = DriveTable::from_spec("builtin:paper-double", None).unwrap();
        assert!(t.travel() > 0.02 && t.travel() < 0.035);
        assert!(DriveTable::from_spec("builtin:nope", None).is_err());
    }
}
