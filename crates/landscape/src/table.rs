//! Tabulated landscapes read from CSV.
//!
//! # Schema
//! A header row naming the columns, in any order:
//!
//! | column     | unit | meaning                                            |
//! |------------|------|----------------------------------------------------|
//! | `u_pole_m` | m    | pole displacement, strictly increasing             |
//! | `U_J`      | J    | elastic (strain) energy                            |
//! | `dV_m3`    | m^3  | volume swept by the shell (positive toward +x)     |
//! | `p_Pa`     | Pa   | optional: cavity pressure along the FE path        |
//! | `M_kg`     | kg   | optional: path-consistent mass `M(u)`, positive    |
//!
//! Extra columns are ignored. Lines starting with `#` are comments; a
//! comment of the form `# key: value` is kept as metadata (e.g.
//! `# mass_kg: 0.03`, `# command: shellwave shell ...`). At least
//! [`MIN_POINTS`] rows, all finite.
//!
//! # Interpolation
//! * [`Interpolation::Spline`] (default): not-a-knot cubic splines of `U` and
//!   of `dV`. The force `U'` is the exact derivative of the `U` spline, so
//!   `U` and `U'` are consistent; `U'`, `dV` and `dV'` are C1.
//! * [`Interpolation::LinearForce`] (the published model): nodal forces are
//!   the spline slopes at the nodes, `U'` is interpolated linearly between
//!   them and `U` is its exact integral; `dV` is interpolated linearly.
//!   The force is only C0: adaptive integrators take many more steps.
//!
//! # Outside the table
//! The mass `M(u)` (when given) is a monotone piecewise cubic (PCHIP,
//! Fritsch and Carlson 1980: C1, and between two nodes it stays between
//! their values, so it stays positive where the mass jumps, as it does
//! where the minimum energy path meets the volume-controlled branches);
//! beyond the ends it keeps its end value (`M' = 0`).
//!
//! Below `u_0` (distance `d = u_0 - u`) the energy continues as
//! `U = U_0 - U'_0 d + U''_0 d^2/2 + kappa d^3/3`, i.e. the force keeps its
//! value and slope at the end and stiffens quadratically; likewise above the
//! last node. `kappa = 50 max|U''| / span` doubles the stiffness about 1 %
//! of the span beyond the end. The swept volume continues with its
//! second-order Taylor polynomial. The force stays C1 across the ends. The
//! shell is physical (restored toward the table) but this is an
//! extrapolation: callers should report excursions outside
//! [`Table::range`].

use crate::spline::PiecewiseCubic;
use crate::LandscapeError;
use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

/// Fewest rows a table may have.
pub const MIN_POINTS: usize = 8;

/// How a table is interpolated between its nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Interpolation {
    /// cubic splines of U and dV (force C1)
    #[default]
    Spline,
    /// linear interpolation of U' and dV, as in the published model (force C0)
    LinearForce,
}

/// The raw columns of a landscape table.
#[derive(Debug, Clone, Default)]
pub struct TableData {
    /// pole displacement, m
    pub u: Vec<f64>,
    /// energy, J
    pub energy: Vec<f64>,
    /// swept volume, m^3
    pub dv: Vec<f64>,
    /// cavity pressure, Pa (if given)
    pub pressure: Option<Vec<f64>>,
    /// path-consistent mass, kg (if given)
    pub mass: Option<Vec<f64>>,
    /// `# key: value` comments
    pub metadata: BTreeMap<String, String>,
}

impl TableData {
    /// Read and validate a CSV table. `origin` names it in errors.
    pub fn from_csv_reader<R: Read>(reader: R, origin: &str) -> Result<Self, LandscapeError> {
        let mut text = String::new();
        let mut reader = reader;
        reader
            .read_to_string(&mut text)
            .map_err(|e| LandscapeError::Table {
                origin: origin.to_string(),
                line: 0,
                why: format!("not readable as UTF-8 text: {e}"),
            })?;
        Self::from_csv_str(&text, origin)
    }

    /// Read a table file.
    pub fn from_path(path: &Path) -> Result<Self, LandscapeError> {
        let text = std::fs::read_to_string(path).map_err(|error| LandscapeError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        Self::from_csv_str(&text, &path.display().to_string())
    }

    /// Parse CSV text.
    pub fn from_csv_str(text: &str, origin: &str) -> Result<Self, LandscapeError> {
        let err = |line: usize, why: String| LandscapeError::Table {
            origin: origin.to_string(),
            line,
            why,
        };
        let mut metadata = BTreeMap::new();
        // keep original line numbers: strip comments ourselves
        let mut body = String::new();
        let mut line_of_record = Vec::new();
        for (i, line) in text.lines().enumerate() {
            if comment_or_blank(line, &mut metadata) {
                continue;
            }
            body.push_str(line);
            body.push('\n');
            line_of_record.push(i + 1);
        }
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .from_reader(body.as_bytes());
        let headers = rdr
            .headers()
            .map_err(|e| err(1, format!("bad header row: {e}")))?
            .clone();
        let header_line = line_of_record.first().copied().unwrap_or(1);
        let col = |name: &str| headers.iter().position(|h| h == name);
        let missing = |name: &str| {
            err(
                header_line,
                format!(
                    "missing column '{name}' (header has: {}; schema: u_pole_m, U_J, dV_m3, optional p_Pa, M_kg)",
                    headers.iter().collect::<Vec<_>>().join(", ")
                ),
            )
        };
        let cu = col("u_pole_m").ok_or_else(|| missing("u_pole_m"))?;
        let ce = col("U_J").ok_or_else(|| missing("U_J"))?;
        let cv = col("dV_m3").ok_or_else(|| missing("dV_m3"))?;
        let cp = col("p_Pa");
        let cm = col("M_kg");
        let mut data = TableData {
            pressure: cp.map(|_| Vec::new()),
            mass: cm.map(|_| Vec::new()),
            metadata,
            ..Default::default()
        };
        for (k, rec) in rdr.records().enumerate() {
            let line = line_of_record.get(k + 1).copied().unwrap_or(0);
            // the csv reader counts lines without the comments: say the
            // problem without its line number
            let rec = rec.map_err(|e| {
                let why = match e.kind() {
                    csv::ErrorKind::UnequalLengths {
                        expected_len, len, ..
                    } => format!("malformed row: {len} fields, but the header has {expected_len}"),
                    _ => format!("malformed row: {e}"),
                };
                err(line, why)
            })?;
            let field = |c: usize, name: &str| -> Result<f64, LandscapeError> {
                let s = rec
                    .get(c)
                    .ok_or_else(|| err(line, format!("missing value for '{name}'")))?;
                let v: f64 = s
                    .parse()
                    .map_err(|_| err(line, format!("'{s}' in column '{name}' is not a number")))?;
                if !v.is_finite() {
                    return Err(err(line, format!("'{s}' in column '{name}' is not finite")));
                }
                Ok(v)
            };
            let u = field(cu, "u_pole_m")?;
            if let Some(&prev) = data.u.last() {
                if u <= prev {
                    return Err(err(
                        line,
                        format!("u_pole_m must be strictly increasing ({u} follows {prev})"),
                    ));
                }
            }
            data.u.push(u);
            data.energy.push(field(ce, "U_J")?);
            data.dv.push(field(cv, "dV_m3")?);
            if let (Some(c), Some(p)) = (cp, data.pressure.as_mut()) {
                p.push(field(c, "p_Pa")?);
            }
            if let (Some(c), Some(m)) = (cm, data.mass.as_mut()) {
                let v = field(c, "M_kg")?;
                if v <= 0.0 {
                    return Err(err(line, format!("M_kg must be positive ({v})")));
                }
                m.push(v);
            }
        }
        if data.u.len() < MIN_POINTS {
            return Err(err(
                0,
                format!(
                    "{} data rows; at least {MIN_POINTS} are needed to interpolate",
                    data.u.len()
                ),
            ));
        }
        Ok(data)
    }

    /// Write the table as CSV in the schema above (with its metadata).
    pub fn to_csv_string(&self) -> String {
        let mut s = String::new();
        for (k, v) in &self.metadata {
            s.push_str(&format!("# {k}: {v}\n"));
        }
        s.push_str("u_pole_m,U_J,dV_m3");
        if self.pressure.is_some() {
            s.push_str(",p_Pa");
        }
        if self.mass.is_some() {
            s.push_str(",M_kg");
        }
        s.push('\n');
        for i in 0..self.u.len() {
            s.push_str(&format!(
                "{:e},{:e},{:e}",
                self.u[i], self.energy[i], self.dv[i]
            ));
            if let Some(p) = &self.pressure {
                s.push_str(&format!(",{:e}", p[i]));
            }
            if let Some(m) = &self.mass {
                s.push_str(&format!(",{:e}", m[i]));
            }
            s.push('\n');
        }
        s
    }
}

/// Whether `line` is a comment or blank (a CSV of this crate skips it); a
/// comment `# key: value` goes into `metadata`.
pub(crate) fn comment_or_blank(line: &str, metadata: &mut BTreeMap<String, String>) -> bool {
    let t = line.trim();
    if let Some(c) = t.strip_prefix('#') {
        if let Some((k, v)) = c.split_once(':') {
            metadata.insert(k.trim().to_string(), v.trim().to_string());
        }
        return true;
    }
    t.is_empty()
}

/// Monotone piecewise cubic Hermite coefficients `[c0, c1, c2, c3]` in
/// `u - x_i` per interval (Fritsch and Carlson 1980; the three-point end
/// slopes of Moler's `pchip`).
pub(crate) fn pchip(x: &[f64], y: &[f64]) -> Vec<[f64; 4]> {
    let n = x.len();
    let h: Vec<f64> = (0..n - 1).map(|i| x[i + 1] - x[i]).collect();
    let delta: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    let mut d = vec![0.0; n];
    for i in 1..n - 1 {
        if delta[i - 1] * delta[i] > 0.0 {
            // weighted harmonic mean
            let (w1, w2) = (2.0 * h[i] + h[i - 1], h[i] + 2.0 * h[i - 1]);
            d[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
        }
    }
    let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
        let s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if s * d0 <= 0.0 {
            0.0
        } else if d0 * d1 <= 0.0 && s.abs() > 3.0 * d0.abs() {
            3.0 * d0
        } else {
            s
        }
    };
    if n == 2 {
        d[0] = delta[0];
        d[1] = delta[0];
    } else {
        d[0] = end(h[0], h[1], delta[0], delta[1]);
        d[n - 1] = end(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
    }
    (0..n - 1)
        .map(|i| {
            let c2 = (3.0 * delta[i] - 2.0 * d[i] - d[i + 1]) / h[i];
            let c3 = (d[i] + d[i + 1] - 2.0 * delta[i]) / (h[i] * h[i]);
            [y[i], d[i], c2, c3]
        })
        .collect()
}

/// One end of the table and its continuation.
#[derive(Debug, Clone, Copy)]
struct End {
    u: f64,
    energy: f64,
    force: f64,
    stiffness: f64,
    dv: f64,
    dv1: f64,
    dv2: f64,
}

/// An interpolated landscape table.
#[derive(Debug, Clone)]
pub struct Table {
    /// per interval `[x_i, U'_1, U'_2, U'_3, dV_0, dV_1, dV_2, dV_3]`: the
    /// force and volume polynomials packed in one cache line (hot path)
    packed: Vec<[f64; 8]>,
    /// `Some(1/dx)` on a uniform grid (O(1) interval look-up)
    inv_dx: Option<f64>,
    energy: PiecewiseCubic,
    dv: PiecewiseCubic,
    /// per interval the mass cubic `[M_0, M_1, M_2, M_3]` in `u - x_i`,
    /// and its end values, when the table has a mass
    mass: Option<(Vec<[f64; 4]>, f64, f64)>,
    lo: End,
    hi: End,
    kappa: f64,
    interpolation: Interpolation,
    data: TableData,
}

impl Table {
    /// Build the interpolants of a validated table.
    pub fn new(
        data: TableData,
        interpolation: Interpolation,
        origin: &str,
    ) -> Result<Self, LandscapeError> {
        let singular = || LandscapeError::Table {
            origin: origin.to_string(),
            line: 0,
            why: "the spline system is singular (nodes too close together?)".into(),
        };
        let spline_u = PiecewiseCubic::not_a_knot(&data.u, &data.energy).ok_or_else(singular)?;
        let (energy, dv) = match interpolation {
            Interpolation::Spline => (
                spline_u,
                PiecewiseCubic::not_a_knot(&data.u, &data.dv).ok_or_else(singular)?,
            ),
            Interpolation::LinearForce => {
                let g: Vec<f64> = data.u.iter().map(|&u| spline_u.deriv12(u).0).collect();
                (
                    PiecewiseCubic::integral_of_linear(&data.u, &g, data.energy[0]),
                    PiecewiseCubic::linear(&data.u, &data.dv),
                )
            }
        };
        let end = |u: f64| {
            let (e, f, s) = energy.eval3(u);
            let (v, v1, v2) = dv.eval3(u);
            End {
                u,
                energy: e,
                force: f,
                stiffness: s,
                dv: v,
                dv1: v1,
                dv2: v2,
            }
        };
        let n = data.u.len();
        let lo = end(data.u[0]);
        let hi = end(data.u[n - 1]);
        let span = data.u[n - 1] - data.u[0];
        let s_max = data
            .u
            .iter()
            .map(|&u| energy.deriv12(u).1.abs())
            .fold(0.0, f64::max);
        let kappa = 50.0 * s_max.max(f64::MIN_POSITIVE) / span;
        // values near the largest f64 overflow in the interpolants: refuse
        // the table here rather than fail (or run on infinities) later
        let finite = |c: &[f64]| c.iter().all(|x| x.is_finite());
        for (name, ok) in [
            ("u_pole_m", span.is_finite() && span > 0.0),
            (
                "U_J",
                kappa.is_finite()
                    && (0..n - 1).all(|i| finite(&energy.coefficients(i)))
                    && [lo, hi]
                        .iter()
                        .all(|e| finite(&[e.energy, e.force, e.stiffness])),
            ),
            (
                "dV_m3",
                (0..n - 1).all(|i| finite(&dv.coefficients(i)))
                    && [lo, hi].iter().all(|e| finite(&[e.dv, e.dv1, e.dv2])),
            ),
        ] {
            if !ok {
                return Err(LandscapeError::Table {
                    origin: origin.to_string(),
                    line: 0,
                    why: format!(
                        "the interpolant of {name} is not finite (values or their differences \
                         beyond the range of a floating-point number)"
                    ),
                });
            }
        }
        let packed = (0..n - 1)
            .map(|i| {
                let [_, c1, c2, c3] = energy.coefficients(i);
                let [d0, d1, d2, d3] = dv.coefficients(i);
                [data.u[i], c1, 2.0 * c2, 3.0 * c3, d0, d1, d2, d3]
            })
            .collect();
        let mass = match &data.mass {
            None => None,
            Some(m) => {
                let coeffs = pchip(&data.u, m);
                // positive between the nodes too (a spline can overshoot)
                for (i, c) in coeffs.iter().enumerate() {
                    let h = data.u[i + 1] - data.u[i];
                    for k in 0..=16 {
                        let t = h * k as f64 / 16.0;
                        let v = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
                        if v.is_nan() || v <= 0.0 {
                            return Err(LandscapeError::Table {
                                origin: origin.to_string(),
                                line: 0,
                                why: format!(
                                    "the spline of M_kg is not positive between u = {:e} and \
                                     {:e} m: add rows where the mass varies fast",
                                    data.u[i],
                                    data.u[i + 1]
                                ),
                            });
                        }
                    }
                }
                Some((coeffs, m[0], m[n - 1]))
            }
        };
        let dx0 = span / (n - 1) as f64;
        let uniform = data
            .u
            .iter()
            .enumerate()
            .all(|(i, &x)| (x - (data.u[0] + i as f64 * dx0)).abs() <= 1e-12 * span);
        Ok(Table {
            packed,
            inv_dx: uniform.then(|| 1.0 / dx0),
            energy,
            dv,
            mass,
            lo,
            hi,
            kappa,
            interpolation,
            data,
        })
    }

    /// The raw data.
    pub fn data(&self) -> &TableData {
        &self.data
    }

    /// Interpolation in use.
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }

    /// `(u_first, u_last)` of the table.
    pub fn range(&self) -> (f64, f64) {
        (self.lo.u, self.hi.u)
    }

    /// The energy interpolant (inside the range).
    pub(crate) fn energy_spline(&self) -> &PiecewiseCubic {
        &self.energy
    }

    /// `(U, U', U'')` with the stiff continuation outside the range.
    #[inline]
    pub fn energy3(&self, u: f64) -> (f64, f64, f64) {
        if u < self.lo.u {
            let e = &self.lo;
            let d = e.u - u;
            (
                e.energy - e.force * d + 0.5 * e.stiffness * d * d + self.kappa * d * d * d / 3.0,
                e.force - e.stiffness * d - self.kappa * d * d,
                e.stiffness + 2.0 * self.kappa * d,
            )
        } else if u > self.hi.u {
            let e = &self.hi;
            let d = u - e.u;
            (
                e.energy + e.force * d + 0.5 * e.stiffness * d * d + self.kappa * d * d * d / 3.0,
                e.force + e.stiffness * d + self.kappa * d * d,
                e.stiffness + 2.0 * self.kappa * d,
            )
        } else {
            self.energy.eval3(u)
        }
    }

    /// `(dV, dV')` with the Taylor continuation outside the range.
    #[inline]
    pub fn dv2(&self, u: f64) -> (f64, f64) {
        let taylor = |e: &End| {
            let d = u - e.u;
            (e.dv + d * (e.dv1 + 0.5 * d * e.dv2), e.dv1 + d * e.dv2)
        };
        if u < self.lo.u {
            taylor(&self.lo)
        } else if u > self.hi.u {
            taylor(&self.hi)
        } else {
            self.dv.eval2(u)
        }
    }

    /// The interval holding `u` (inside the range): O(1) on a uniform grid.
    #[inline(always)]
    fn interval(&self, u: f64) -> usize {
        let last = self.packed.len() - 1;
        match self.inv_dx {
            // u >= x_0 here, so the cast is of a non-negative number
            Some(inv) => (((u - self.lo.u) * inv) as usize).min(last),
            None => self.energy.interval(u),
        }
    }

    /// Whether the table carries a path-consistent mass.
    pub fn has_mass(&self) -> bool {
        self.mass.is_some()
    }

    /// `(M, M')` of the path-consistent mass (end values beyond the
    /// range), if the table has one.
    #[inline]
    pub fn mass2(&self, u: f64) -> Option<(f64, f64)> {
        let (coeffs, m_lo, m_hi) = self.mass.as_ref()?;
        if u < self.lo.u {
            return Some((*m_lo, 0.0));
        }
        if u > self.hi.u {
            return Some((*m_hi, 0.0));
        }
        let i = self.interval(u);
        let [c0, c1, c2, c3] = coeffs[i];
        let t = u - self.packed[i][0];
        Some((
            c0 + t * (c1 + t * (c2 + t * c3)),
            c1 + t * (2.0 * c2 + t * 3.0 * c3),
        ))
    }

    /// `[U', dV, dV', M, M']` with one interval look-up (the array's hot
    /// path with the path mass); `M = NaN` without a mass column.
    #[inline]
    pub fn force_volume_mass(&self, u: f64) -> [f64; 5] {
        let Some((coeffs, m_lo, m_hi)) = self.mass.as_ref() else {
            let (f, v, v1) = self.force_and_volume(u);
            return [f, v, v1, f64::NAN, 0.0];
        };
        if u < self.lo.u || u > self.hi.u {
            let (f, v, v1) = self.force_and_volume(u);
            let m = if u < self.lo.u { *m_lo } else { *m_hi };
            return [f, v, v1, m, 0.0];
        }
        let i = self.interval(u);
        let [x, f1, f2, f3, d0, d1, d2, d3] = self.packed[i];
        let [c0, c1, c2, c3] = coeffs[i];
        let t = u - x;
        [
            f1 + t * (f2 + t * f3),
            d0 + t * (d1 + t * (d2 + t * d3)),
            d1 + t * (2.0 * d2 + t * 3.0 * d3),
            c0 + t * (c1 + t * (c2 + t * c3)),
            c1 + t * (2.0 * c2 + t * 3.0 * c3),
        ]
    }

    /// `(U', dV, dV')` — the hot path of the array right-hand side.
    #[inline]
    pub fn force_and_volume(&self, u: f64) -> (f64, f64, f64) {
        if u < self.lo.u || u > self.hi.u {
            let (_, f, _) = self.energy3(u);
            let (v, v1) = self.dv2(u);
            return (f, v, v1);
        }
        let i = self.interval(u);
        let [x, f1, f2, f3, d0, d1, d2, d3] = self.packed[i];
        let t = u - x;
        (
            f1 + t * (f2 + t * f3),
            d0 + t * (d1 + t * (d2 + t * d3)),
            d1 + t * (2.0 * d2 + t * 3.0 * d3),
        )
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use approx::assert_relative_eq;

    fn quartic_csv(n: usize) -> String {
        let (ks, h, a) = (250.0, 0.015, 1.1e-3);
        let mut s = String::from("# mass_kg: 0.03\nu_pole_m,U_J,dV_m3\n");
        for i in 0..n {
            let u = -0.5 * h + 3.0 * h * i as f64 / (n - 1) as f64;
            let e = 0.25 * ks * u * u * (u / h - 2.0) * (u / h - 2.0);
            s.push_str(&format!("{u},{e},{}\n", a * u));
        }
        s
    }

    #[test]
    fn the_mass_column_interpolates_monotonely_and_stays_positive() {
        // a mass that jumps by a factor of 40 between two rows (where a
        // minimum energy path meets a volume-controlled branch)
        let n = 41;
        let mut s = String::from("u_pole_m,U_J,dV_m3,M_kg\n");
        let mass = |i: usize| if i < 30 { 5e-4 } else { 2e-2 };
        for i in 0..n {
            let u = -0.01 + 0.04 * i as f64 / (n - 1) as f64;
            let e = 250.0 / 4.0 * u * u * (u - 0.03) * (u - 0.03) / (0.015 * 0.015);
            s.push_str(&format!("{u},{e},{},{}\n", 1.1e-3 * u, mass(i)));
        }
        let d = TableData::from_csv_str(&s, "test").unwrap();
        let t = Table::new(d.clone(), Interpolation::Spline, "test").unwrap();
        assert!(t.has_mass());
        // the nodes are reproduced, and between them the mass stays within
        // the neighbouring values
        for i in 0..n {
            let (m, _) = t.mass2(d.u[i]).unwrap();
            assert_relative_eq!(m, mass(i), max_relative = 1e-12);
        }
        for k in 0..4000 {
            let u = -0.01 + 0.04 * k as f64 / 3999.0;
            let (m, dm) = t.mass2(u).unwrap();
            assert!((5e-4..=2e-2).contains(&m), "M({u}) = {m}");
            // M' matches a difference of M
            let h = 1e-9;
            let (mp, _) = t.mass2(u + h).unwrap();
            let (mm, _) = t.mass2(u - h).unwrap();
            if u - h > -0.01 && u + h < 0.03 {
                assert!((dm - (mp - mm) / (2.0 * h)).abs() < 1e-3 * (dm.abs() + 1e-3));
            }
            // one look-up: the same values as the separate calls
            let [f, v, v1, m5, dm5] = t.force_volume_mass(u);
            let (f2, v2, v12) = t.force_and_volume(u);
            assert_eq!((f, v, v1, m5, dm5), (f2, v2, v12, m, dm));
        }
        // constant beyond the ends
        assert_eq!(t.mass2(-0.5).unwrap(), (5e-4, 0.0));
        assert_eq!(t.mass2(0.5).unwrap(), (2e-2, 0.0));
        // a non-positive mass is refused by row
        let bad = s.replacen(&format!(",{}\n", 5e-4), ",-1\n", 1);
        let e = TableData::from_csv_str(&bad, "test")
            .unwrap_err()
            .to_string();
        assert!(e.contains("M_kg must be positive"), "{e}");
    }

    #[test]
    fn reads_schema_and_metadata() {
        let d = TableData::from_csv_str(&quartic_csv(31), "test").unwrap();
        assert_eq!(d.u.len(), 31);
        assert_eq!(d.metadata.get("mass_kg").map(String::as_str), Some("0.03"));
        assert!(d.pressure.is_none());
        // round trip
        let again = TableData::from_csv_str(&d.to_csv_string(), "again").unwrap();
        assert_eq!(again.u, d.u);
        assert_eq!(again.energy, d.energy);
    }

    #[test]
    fn errors_name_the_line() {
        let s = quartic_csv(12);
        // non-increasing u at the 5th data row (file line 7)
        let mut lines: Vec<String> = s.lines().map(String::from).collect();
        lines[6] = lines[5].clone();
        let e = TableData::from_csv_str(&lines.join("\n"), "t.csv").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("line 7") && msg.contains("strictly increasing"),
            "{msg}"
        );

        let mut lines: Vec<String> = quartic_csv(12).lines().map(String::from).collect();
        lines[4] = "0.001,NaN,0.0".into();
        let msg = TableData::from_csv_str(&lines.join("\n"), "t.csv")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("line 5") && msg.contains("U_J"), "{msg}");

        let mut lines: Vec<String> = quartic_csv(12).lines().map(String::from).collect();
        lines[3] = "0.001,abc,0.0".into();
        let msg = TableData::from_csv_str(&lines.join("\n"), "t.csv")
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("line 4") && msg.contains("not a number"),
            "{msg}"
        );

        let msg = TableData::from_csv_str("u_pole_m,U_J\n0,0\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("missing column 'dV_m3'"), "{msg}");

        let msg = TableData::from_csv_str(&quartic_csv(5), "t.csv")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("at least"), "{msg}");

        let msg = TableData::from_csv_str("u_pole_m,U_J,dV_m3\n0,1\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("line 2"), "{msg}");
    }

    #[test]
    fn spline_table_matches_the_quartic_and_is_consistent() {
        let d = TableData::from_csv_str(&quartic_csv(61), "q").unwrap();
        let t = Table::new(d, Interpolation::Spline, "q").unwrap();
        let (ks, h) = (250.0, 0.015);
        for k in 0..200 {
            let u = -0.4 * h + 2.8 * h * k as f64 / 199.0;
            let exact_f = ks * u * (u / h - 1.0) * (u / h - 2.0);
            let (_, f, _) = t.energy3(u);
            // quartic on 61 nodes: a cubic spline is accurate, not exact
            assert_relative_eq!(f, exact_f, epsilon = 2e-3 * ks * h);
            let (f2, v, v1) = t.force_and_volume(u);
            assert_relative_eq!(f, f2, max_relative = 1e-13, epsilon = 1e-15);
            assert_relative_eq!(v, 1.1e-3 * u, epsilon = 1e-15);
            assert_relative_eq!(v1, 1.1e-3, epsilon = 1e-12);
        }
    }

    #[test]
    fn continuation_outside_is_c1_and_restoring() {
        let d = TableData::from_csv_str(&quartic_csv(41), "q").unwrap();
        for interp in [Interpolation::Spline, Interpolation::LinearForce] {
            let t = Table::new(d.clone(), interp, "q").unwrap();
            let (lo, hi) = t.range();
            for &u0 in &[lo, hi] {
                let eps = 1e-11;
                let a = t.energy3(u0 - eps);
                let b = t.energy3(u0 + eps);
                assert_relative_eq!(a.0, b.0, epsilon = 1e-9);
                assert_relative_eq!(a.1, b.1, epsilon = 1e-6);
                assert_relative_eq!(a.2, b.2, max_relative = 1e-4, epsilon = 1e-3);
                let va = t.dv2(u0 - eps);
                let vb = t.dv2(u0 + eps);
                assert_relative_eq!(va.0, vb.0, epsilon = 1e-13);
                assert_relative_eq!(va.1, vb.1, epsilon = 1e-9);
            }
            // far outside the force pushes back toward the table
            assert!(t.energy3(lo - 0.01).1 < 0.0);
            assert!(t.energy3(hi + 0.01).1 > 0.0);
            // U' is the derivative of U, also outside
            for &u in &[lo - 3e-3, hi + 3e-3, 0.5 * (lo + hi)] {
                let h = 1e-7;
                let fd = (t.energy3(u + h).0 - t.energy3(u - h).0) / (2.0 * h);
                assert_relative_eq!(t.energy3(u).1, fd, max_relative = 1e-6, epsilon = 1e-6);
            }
        }
    }

    #[test]
    fn packed_fast_path_agrees_with_the_splines() {
        for warp in [false, true] {
            let mut text = quartic_csv(61);
            if warp {
                // a non-uniform grid: perturb one node
                let mut lines: Vec<String> = text.lines().map(String::from).collect();
                let cols: Vec<f64> = lines[20].split(',').map(|x| x.parse().unwrap()).collect();
                lines[20] = format!("{},{},{}", cols[0] + 1e-5, cols[1], cols[2]);
                text = lines.join("\n");
            }
            let d = TableData::from_csv_str(&text, "q").unwrap();
            let t = Table::new(d, Interpolation::Spline, "q").unwrap();
            assert_eq!(t.inv_dx.is_some(), !warp);
            let (lo, hi) = t.range();
            for k in 0..=1000 {
                let u = lo + (hi - lo) * k as f64 / 1000.0;
                let (f, v, v1) = t.force_and_volume(u);
                let (_, f_ref, _) = t.energy.eval3(u);
                let (v_ref, v1_ref) = t.dv.eval2(u);
                let scale = 1e-12 * (1.0 + f_ref.abs());
                assert!((f - f_ref).abs() <= scale, "u={u}: {f} vs {f_ref}");
                assert!((v - v_ref).abs() <= 1e-12 * (1e-6 + v_ref.abs()));
                assert!((v1 - v1_ref).abs() <= 1e-12 * (1e-3 + v1_ref.abs()));
            }
        }
    }

    #[test]
    fn linear_force_is_linear_between_nodes() {
        let d = TableData::from_csv_str(&quartic_csv(21), "q").unwrap();
        let t = Table::new(d.clone(), Interpolation::LinearForce, "q").unwrap();
        let (u0, u1) = (d.u[7], d.u[8]);
        let f0 = t.energy3(u0).1;
        let f1 = t.energy3(u1).1;
        let fm = t.energy3(0.5 * (u0 + u1)).1;
        assert_relative_eq!(fm, 0.5 * (f0 + f1), max_relative = 1e-12);
    }
}
