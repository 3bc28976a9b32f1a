//! The 1-DOF shell law of an array model (spec section 3.3).
//!
//! A shell reduced to its pole displacement `u` is described by its elastic
//! energy `U(u)`, the force `U'(u)`, the volume it sweeps `dV(u)` and
//! `dV'(u)`, the two stable states `u_a < u_b` (half the travel
//! `H = (u_b - u_a)/2`) and optionally its mass. Sources:
//! * [`Quartic`] — `U = k_s/4 u^2 (u/H - 2)^2`, `dV = a u`;
//! * [`Biased`] — the quartic with a smooth energy step (tunable shells);
//! * [`Table`] — a CSV table (FE results, experiments), interpolated so that
//!   the force is C1 (see [`table`] for the schema and policy outside it).
//!
//! On the command line a landscape is named by a spec string, see
//! [`Landscape::from_spec`]: `builtin:NAME`, `file:PATH.csv`,
//! `quartic:ks=250N/m,h=15mm,a=1.1e-3m2[,m=30g]` or
//! `biased:ks=..,h=..,a=..,release=5mJ,polarity=forward[,m=..]`.

pub mod analytic;
pub mod builtin;
pub mod drive;
mod error;
pub mod spline;
pub mod table;

pub use analytic::{Biased, Polarity, Quartic};
pub use drive::{DriveTable, DriveVolume};
pub use error::LandscapeError;
pub use table::{Interpolation, Table, TableData};

use std::path::Path;
use units::Dimension;

/// The law itself.
#[derive(Debug, Clone)]
pub enum Law {
    /// symmetric quartic
    Quartic(Quartic),
    /// biased quartic
    Biased(Biased),
    /// interpolated table
    Table(Box<Table>),
}

/// A shell landscape with its stable states and provenance.
#[derive(Debug, Clone)]
pub struct Landscape {
    law: Law,
    stable: (f64, f64),
    barrier_u: f64,
    /// mass of the shell, kg, if the source gives one
    pub mass: Option<f64>,
    /// how it was named (spec string)
    pub label: String,
    /// true for analytic stand-ins of FE landscapes: outputs must say so
    pub stand_in: bool,
}

/// `(U', dV, dV')` at one `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceVolume {
    /// U'(u), N
    pub force: f64,
    /// dV(u), m^3
    pub dv: f64,
    /// dV'(u), m^2
    pub dv_slope: f64,
}

impl Landscape {
    /// Wrap a law, finding its stable states. `label` names it in outputs.
    pub fn new(law: Law, label: impl Into<String>) -> Result<Self, LandscapeError> {
        let label = label.into();
        let (stable, barrier_u) = match &law {
            Law::Quartic(q) => ((0.0, 2.0 * q.h), q.h),
            Law::Biased(b) => {
                let h = b.base.h;
                // U' > 0 just above 0, < 0 just below 2H: bisect its root
                let (mut lo, mut hi) = (1e-9 * h, 2.0 * h * (1.0 - 1e-9));
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if b.force(mid) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                ((0.0, 2.0 * h), 0.5 * (lo + hi))
            }
            Law::Table(t) => {
                let cp = t.energy_spline().critical_points();
                let minima: Vec<f64> = cp.iter().filter(|c| c.1 > 0.0).map(|c| c.0).collect();
                if minima.len() < 2 {
                    return Err(LandscapeError::NotBistable {
                        origin: label,
                        why: format!(
                            "U(u) has {} local minimum/minima in the table range (need 2)",
                            minima.len()
                        ),
                    });
                }
                let (ua, ub) = (minima[0], minima[minima.len() - 1]);
                let spline = t.energy_spline();
                let barrier = cp
                    .iter()
                    .filter(|c| c.1 < 0.0 && c.0 > ua && c.0 < ub)
                    .map(|c| (c.0, spline.eval2(c.0).0))
                    .max_by(|a, b| a.1.total_cmp(&b.1));
                match barrier {
                    Some((u, _)) => ((ua, ub), u),
                    None => {
                        return Err(LandscapeError::NotBistable {
                            origin: label,
                            why: "no energy maximum between the two minima".into(),
                        })
                    }
                }
            }
        };
        Ok(Landscape {
            law,
            stable,
            barrier_u,
            mass: None,
            label,
            stand_in: false,
        })
    }

    /// Attach a mass (kg).
    pub fn with_mass(mut self, mass: f64) -> Result<Self, LandscapeError> {
        self.mass = Some(analytic::positive("m", mass)?);
        Ok(self)
    }

    /// The law.
    pub fn law(&self) -> &Law {
        &self.law
    }

    /// The two stable states `(u_a, u_b)`, m.
    pub fn stable_states(&self) -> (f64, f64) {
        self.stable
    }

    /// Half the pole travel between the stable states, `H`, m.
    pub fn half_travel(&self) -> f64 {
        0.5 * (self.stable.1 - self.stable.0)
    }

    /// `(u_a + u_b)/2`: the arrival threshold of a wave.
    pub fn midpoint(&self) -> f64 {
        0.5 * (self.stable.0 + self.stable.1)
    }

    /// Position of the energy barrier between the stable states, m.
    pub fn barrier_position(&self) -> f64 {
        self.barrier_u
    }

    /// `U(barrier) - U(u_a)`, J.
    pub fn barrier_energy(&self) -> f64 {
        self.energy(self.barrier_u) - self.energy(self.stable.0)
    }

    /// `U(u_b) - U(u_a)` (negative when the forward transition releases
    /// energy), J.
    pub fn energy_difference(&self) -> f64 {
        self.energy(self.stable.1) - self.energy(self.stable.0)
    }

    /// Range of validity of a table (None for analytic laws).
    pub fn table_range(&self) -> Option<(f64, f64)> {
        match &self.law {
            Law::Table(t) => Some(t.range()),
            _ => None,
        }
    }

    /// U(u), J.
    #[inline]
    pub fn energy(&self, u: f64) -> f64 {
        match &self.law {
            Law::Quartic(q) => q.energy(u),
            Law::Biased(b) => b.energy(u),
            Law::Table(t) => t.energy3(u).0,
        }
    }

    /// U'(u), N.
    #[inline]
    pub fn force(&self, u: f64) -> f64 {
        match &self.law {
            Law::Quartic(q) => q.force(u),
            Law::Biased(b) => b.force(u),
            Law::Table(t) => t.energy3(u).1,
        }
    }

    /// U''(u), N/m.
    #[inline]
    pub fn stiffness(&self, u: f64) -> f64 {
        match &self.law {
            Law::Quartic(q) => q.stiffness(u),
            Law::Biased(b) => b.stiffness(u),
            Law::Table(t) => t.energy3(u).2,
        }
    }

    /// dV(u), m^3.
    #[inline]
    pub fn swept_volume(&self, u: f64) -> f64 {
        match &self.law {
            Law::Quartic(q) => q.a * u,
            Law::Biased(b) => b.base.a * u,
            Law::Table(t) => t.dv2(u).0,
        }
    }

    /// dV'(u), m^2.
    #[inline]
    pub fn swept_volume_slope(&self, u: f64) -> f64 {
        match &self.law {
            Law::Quartic(q) => q.a,
            Law::Biased(b) => b.base.a,
            Law::Table(t) => t.dv2(u).1,
        }
    }

    /// `U'`, `dV`, `dV'` together (one table look-up): the array's hot path.
    #[inline]
    pub fn force_volume(&self, u: f64) -> ForceVolume {
        match &self.law {
            Law::Quartic(q) => ForceVolume {
                force: q.force(u),
                dv: q.a * u,
                dv_slope: q.a,
            },
            Law::Biased(b) => ForceVolume {
                force: b.force(u),
                dv: b.base.a * u,
                dv_slope: b.base.a,
            },
            Law::Table(t) => {
                let (force, dv, dv_slope) = t.force_and_volume(u);
                ForceVolume {
                    force,
                    dv,
                    dv_slope,
                }
            }
        }
    }

    /// `(M, M')`: the path-consistent mass of a table that carries one
    /// (`M_kg`), else `None` (the shell's constant mass applies).
    #[inline]
    pub fn path_mass(&self, u: f64) -> Option<(f64, f64)> {
        match &self.law {
            Law::Table(t) => t.mass2(u),
            _ => None,
        }
    }

    /// Whether the landscape carries a path-consistent mass.
    pub fn has_path_mass(&self) -> bool {
        matches!(&self.law, Law::Table(t) if t.has_mass())
    }

    /// Sample the landscape into a table (for export or plotting).
    pub fn sample(&self, u_lo: f64, u_hi: f64, n: usize) -> TableData {
        let n = n.max(2);
        let u: Vec<f64> = (0..n)
            .map(|i| u_lo + (u_hi - u_lo) * i as f64 / (n - 1) as f64)
            .collect();
        let mut metadata = std::collections::BTreeMap::new();
        metadata.insert("source".to_string(), self.label.clone());
        if let Some(m) = self.mass {
            metadata.insert("mass_kg".to_string(), m.to_string());
        }
        TableData {
            energy: u.iter().map(|&u| self.energy(u)).collect(),
            dv: u.iter().map(|&u| self.swept_volume(u)).collect(),
            pressure: None,
            mass: match &self.law {
                Law::Table(t) if t.has_mass() => Some(
                    u.iter()
                        .map(|&u| t.mass2(u).map_or(f64::NAN, |m| m.0))
                        .collect(),
                ),
                _ => None,
            },
            metadata,
            u,
        }
    }

    /// Build a landscape from a table.
    pub fn from_table(
        data: TableData,
        interpolation: Interpolation,
        label: &str,
    ) -> Result<Self, LandscapeError> {
        let mass = match data.metadata.get("mass_kg") {
            Some(s) => match s.parse::<f64>() {
                Ok(m) if m.is_finite() && m > 0.0 => Some(m),
                _ => {
                    return Err(LandscapeError::Table {
                        origin: label.to_string(),
                        line: 0,
                        why: format!("metadata 'mass_kg: {s}' is not a positive number"),
                    })
                }
            },
            None => None,
        };
        let table = Table::new(data, interpolation, label)?;
        let land = Landscape::new(Law::Table(Box::new(table)), label)?;
        match mass {
            Some(m) => land.with_mass(m),
            None => Ok(land),
        }
    }

    /// Parse a landscape spec string (see the crate docs). Relative file
    /// paths are resolved against `base_dir` when given.
    pub fn from_spec(
        spec: &str,
        base_dir: Option<&Path>,
        interpolation: Interpolation,
    ) -> Result<Self, LandscapeError> {
        let bad = |why: String| LandscapeError::BadSpec {
            spec: spec.to_string(),
            why,
        };
        let (kind, rest) = spec.split_once(':').ok_or_else(|| {
            bad(
                "expected 'builtin:NAME', 'file:PATH.csv', 'quartic:ks=..,h=..,a=..' \
                 or 'biased:ks=..,h=..,a=..,release=..,polarity=forward|backward'"
                    .into(),
            )
        })?;
        let kind = kind.trim();
        match kind {
            "builtin" => builtin::lookup(rest.trim(), interpolation),
            "file" => {
                let p = Path::new(rest.trim());
                let path = match base_dir {
                    Some(b) if p.is_relative() => b.join(p),
                    _ => p.to_path_buf(),
                };
                let data = TableData::from_path(&path)?;
                Landscape::from_table(data, interpolation, spec)
            }
            "quartic" | "biased" => {
                let mut kv = std::collections::BTreeMap::new();
                for item in rest.split(',').filter(|s| !s.trim().is_empty()) {
                    let (k, v) = item
                        .split_once('=')
                        .ok_or_else(|| bad(format!("'{item}' is not key=value")))?;
                    kv.insert(k.trim().to_ascii_lowercase(), v.trim().to_string());
                }
                let get = |key: &str, dim: Dimension| -> Result<Option<f64>, LandscapeError> {
                    kv.get(key)
                        .map(|v| {
                            units::parse(v, dim).map_err(|error| LandscapeError::BadQuantity {
                                spec: spec.to_string(),
                                key: key.to_string(),
                                error: Box::new(error),
                            })
                        })
                        .transpose()
                };
                let need = |key: &str, dim: Dimension| {
                    get(key, dim)?.ok_or_else(|| bad(format!("missing key '{key}'")))
                };
                let allowed: &[&str] = if kind == "quartic" {
                    &["ks", "h", "a", "m"]
                } else {
                    &["ks", "h", "a", "m", "release", "polarity"]
                };
                if let Some(k) = kv.keys().find(|k| !allowed.contains(&k.as_str())) {
                    return Err(bad(format!(
                        "unknown key '{k}' (allowed: {})",
                        allowed.join(", ")
                    )));
                }
                let q = Quartic::new(
                    need("ks", Dimension::Stiffness)?,
                    need("h", Dimension::Length)?,
                    need("a", Dimension::Area)?,
                )?;
                let law = if kind == "quartic" {
                    Law::Quartic(q)
                } else {
                    let pol = kv.get("polarity").map(String::as_str).unwrap_or("forward");
                    let polarity = Polarity::parse(pol)
                        .ok_or_else(|| bad(format!("polarity '{pol}' is not forward|backward")))?;
                    Law::Biased(Biased::new(
                        q,
                        need("release", Dimension::Energy)?,
                        polarity,
                    )?)
                };
                let land = Landscape::new(law, spec)?;
                match get("m", Dimension::Mass)? {
                    Some(m) => land.with_mass(m),
                    None => Ok(land),
                }
            }
            other => Err(bad(format!(
                "unknown landscape kind '{other}' (builtin, file, quartic, biased)"
            ))),
        }
    }

    /// The mirror image of the landscape about the midpoint of its stable
    /// states `u_a`, `u_b`: `U_m(u) = U(u_a + u_b - u)`,
    /// `dV_m(u) = dV(u_a) + dV(u_b) - dV(u_a + u_b - u)` (so `dV_m' > 0`
    /// where `dV' > 0`), pressures negated. The same shell seen from its
    /// other stable state: a double shell whose table crosses the saddle
    /// nearer to `u_a` crosses, started at `u_b`, the mirror saddle nearer
    /// to `u_b` ([`Self::needs_orientation`]). Tables are re-tabulated on
    /// the mirrored nodes (the interpolant is rebuilt); the quartic is its
    /// own mirror image; a biased law swaps its polarity.
    pub fn mirrored(&self) -> Result<Self, LandscapeError> {
        let (ua, ub) = self.stable;
        let law = match &self.law {
            Law::Quartic(_) => return Ok(self.clone()),
            Law::Biased(b) => {
                let polarity = match b.polarity {
                    Polarity::Forward => Polarity::Backward,
                    Polarity::Backward => Polarity::Forward,
                };
                return self.with_polarity(polarity);
            }
            Law::Table(t) => {
                let d = t.data();
                let (dva, dvb) = (self.swept_volume(ua), self.swept_volume(ub));
                let mut metadata = d.metadata.clone();
                metadata.insert(
                    "mirrored".into(),
                    format!("about u = {:.6e} m", 0.5 * (ua + ub)),
                );
                let data = TableData {
                    u: d.u.iter().rev().map(|&u| ua + ub - u).collect(),
                    energy: d.energy.iter().rev().copied().collect(),
                    dv: d.dv.iter().rev().map(|&v| dva + dvb - v).collect(),
                    pressure: d
                        .pressure
                        .as_ref()
                        .map(|p| p.iter().rev().map(|x| -x).collect()),
                    mass: d.mass.as_ref().map(|m| m.iter().rev().copied().collect()),
                    metadata,
                };
                Law::Table(Box::new(Table::new(data, t.interpolation(), &self.label)?))
            }
        };
        let mut out = Landscape::new(law, format!("{} (mirrored)", self.label))?;
        out.mass = self.mass;
        out.stand_in = self.stand_in;
        Ok(out)
    }

    /// Whether a shell that starts in its second stable state should use
    /// [`Self::mirrored`]: equal minima (within 1e-4 of the barrier, a
    /// double shell) and a barrier off the midpoint (by more than 1e-3 of
    /// `H`), so that the table is not its own mirror image.
    pub fn needs_orientation(&self) -> bool {
        let h = self.half_travel();
        self.energy_difference().abs() <= 1e-4 * self.barrier_energy().abs()
            && (self.barrier_position() - self.midpoint()).abs() > 1e-3 * h
    }

    /// The same landscape mirrored for the opposite polarity, where that
    /// makes sense: biased laws, and tables with unequal minima (an FE
    /// tunable shell, [`Self::mirrored`] when its own polarity is the other
    /// one); others are returned unchanged.
    pub fn with_polarity(&self, polarity: Polarity) -> Result<Self, LandscapeError> {
        match &self.law {
            Law::Table(_) => {
                let d = self.energy_difference();
                if d.abs() <= 1e-4 * self.barrier_energy().abs() {
                    return Ok(self.clone());
                }
                let own = if d < 0.0 {
                    Polarity::Forward
                } else {
                    Polarity::Backward
                };
                if own == polarity {
                    Ok(self.clone())
                } else {
                    self.mirrored()
                }
            }
            Law::Biased(b) => {
                let mut out = self.clone();
                out.law = Law::Biased(Biased::new(b.base, b.release, polarity)?);
                let fresh = Landscape::new(out.law.clone(), out.label.clone())?;
                out.stable = fresh.stable;
                out.barrier_u = fresh.barrier_u;
                Ok(out)
            }
            _ => Ok(self.clone()),
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_biased_table_takes_either_polarity_by_mirroring() {
        // a table of a biased quartic: release 3 mJ forward
        let q = Biased::new(
            Quartic::new(250.0, 0.015, 1.1e-3).unwrap(),
            0.003,
            Polarity::Forward,
        )
        .unwrap();
        let n = 201;
        let (lo, hi) = (-0.003, 0.033);
        let u: Vec<f64> = (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect();
        let data = TableData {
            energy: u.iter().map(|&x| q.energy(x)).collect(),
            dv: u.iter().map(|&x| 1.1e-3 * x).collect(),
            u,
            pressure: None,
            mass: None,
            metadata: Default::default(),
        };
        let l = Landscape::from_table(data, Interpolation::Spline, "biased table").unwrap();
        assert!(l.energy_difference() < 0.0);
        let same = l.with_polarity(Polarity::Forward).unwrap();
        assert_eq!(same.energy_difference(), l.energy_difference());
        let back = l.with_polarity(Polarity::Backward).unwrap();
        assert_relative_eq!(
            back.energy_difference(),
            -l.energy_difference(),
            max_relative = 1e-6
        );
        assert_relative_eq!(
            back.barrier_energy() - back.energy_difference(),
            l.barrier_energy(),
            max_relative = 1e-6
        );
    }

    #[test]
    fn a_mirrored_table_is_the_mirror_image() {
        let l = Landscape::from_spec("builtin:paper-double", None, Interpolation::Spline).unwrap();
        assert!(
            l.needs_orientation(),
            "the FE table's barrier is off-centre"
        );
        let m = l.mirrored().unwrap();
        let (ua, ub) = l.stable_states();
        let (ma, mb) = m.stable_states();
        assert_relative_eq!(ma, ua, epsilon = 1e-9 * ub);
        assert_relative_eq!(mb, ub, epsilon = 1e-9 * ub);
        assert_relative_eq!(
            m.barrier_position(),
            ua + ub - l.barrier_position(),
            epsilon = 1e-6 * ub
        );
        // the top of the barrier (the two minima differ by 9e-6 U_b)
        assert_relative_eq!(
            m.energy(m.barrier_position()),
            l.energy(l.barrier_position()),
            max_relative = 1e-9
        );
        let (dva, dvb) = (l.swept_volume(ua), l.swept_volume(ub));
        for k in 0..=50 {
            let u = ua + (ub - ua) * k as f64 / 50.0;
            let w = ua + ub - u;
            let scale = l.barrier_energy();
            assert!((m.energy(u) - l.energy(w)).abs() < 1e-9 * scale, "U at {u}");
            assert!(
                (m.force(u) + l.force(w)).abs() < 1e-6 * scale / ub,
                "U' at {u}"
            );
            assert!(
                (m.swept_volume(u) - (dva + dvb - l.swept_volume(w))).abs() < 1e-9 * dvb.abs(),
                "dV at {u}"
            );
            assert!(
                (m.swept_volume_slope(u) - l.swept_volume_slope(w)).abs() < 1e-6 * dvb.abs() / ub
            );
        }
        assert_eq!(m.mass, l.mass);
        assert!(m.label.ends_with("(mirrored)"));
        // a symmetric law needs no orientation and is its own mirror image
        let q = Landscape::from_spec(
            "quartic:ks=250,h=15mm,a=1.1e-3",
            None,
            Interpolation::Spline,
        )
        .unwrap();
        assert!(!q.needs_orientation());
        assert_relative_eq!(q.mirrored().unwrap().energy(0.004), q.energy(0.004));
        // a biased law swaps its polarity
        let b = Landscape::from_spec(
            "biased:ks=250,h=15mm,a=1.1e-3,release=2mJ,polarity=forward",
            None,
            Interpolation::Spline,
        )
        .unwrap();
        let bm = b.mirrored().unwrap();
        assert_relative_eq!(
            bm.energy_difference(),
            -b.energy_difference(),
            max_relative = 1e-9
        );
        assert!(
            !b.needs_orientation(),
            "unequal minima: its polarity orients it"
        );
    }

    #[test]
    fn quartic_spec_with_units() {
        let l = Landscape::from_spec(
            "quartic:ks=250N/m,h=15mm,a=1.1e-3m2,m=30g",
            None,
            Interpolation::Spline,
        )
        .unwrap();
        assert_relative_eq!(l.half_travel(), 0.015);
        assert_eq!(l.stable_states(), (0.0, 0.03));
        assert_relative_eq!(l.mass.unwrap(), 0.03);
        assert_relative_eq!(
            l.barrier_energy(),
            250.0 * 0.015 * 0.015 / 4.0,
            max_relative = 1e-12
        );
        assert_relative_eq!(l.swept_volume_slope(0.01), 1.1e-3);
    }

    #[test]
    fn bad_specs_name_the_problem() {
        let cases = [
            ("quartic:ks=250,h=15mm", "missing key 'a'"),
            ("quartic:ks=250,h=15parsecs,a=1e-3", "parsecs"),
            ("quartic:ks=-250,h=15mm,a=1e-3", "'ks'"),
            ("quartic:ks=250,h=15mm,a=1e-3,zz=1", "unknown key 'zz'"),
            ("builtin:nope", "unknown built-in landscape 'nope'"),
            ("file:/definitely/not/here.csv", "/definitely/not/here.csv"),
            ("cubic:ks=1", "unknown landscape kind"),
            ("nonsense", "expected"),
            (
                "biased:ks=250,h=15mm,a=1e-3,release=1mJ,polarity=up",
                "polarity 'up'",
            ),
        ];
        for (spec, needle) in cases {
            let e = Landscape::from_spec(spec, None, Interpolation::Spline).unwrap_err();
            assert!(e.to_string().contains(needle), "{spec}: {e}");
        }
    }

    #[test]
    fn table_stable_states_and_barrier() {
        let q = Landscape::from_spec(
            "quartic:ks=250,h=0.015,a=1.1e-3",
            None,
            Interpolation::Spline,
        )
        .unwrap();
        let t = Landscape::from_table(q.sample(-0.0075, 0.0375, 91), Interpolation::Spline, "t")
            .unwrap();
        let (a, b) = t.stable_states();
        assert_relative_eq!(a, 0.0, epsilon = 1e-7);
        assert_relative_eq!(b, 0.03, epsilon = 1e-7);
        assert_relative_eq!(t.barrier_position(), 0.015, epsilon = 1e-7);
        assert_relative_eq!(t.barrier_energy(), q.barrier_energy(), max_relative = 1e-6);
        let fv = t.force_volume(0.01);
        assert_relative_eq!(fv.force, t.force(0.01));
        assert_relative_eq!(fv.dv, t.swept_volume(0.01));
        assert_relative_eq!(fv.dv_slope, t.swept_volume_slope(0.01));
    }

    #[test]
    fn monostable_table_is_refused() {
        let mut s = String::from("u_pole_m,U_J,dV_m3\n");
        for i in 0..20 {
            let u = i as f64 * 0.001;
            s.push_str(&format!("{u},{},{}\n", u * u, u));
        }
        let d = TableData::from_csv_str(&s, "mono").unwrap();
        let e = Landscape::from_table(d, Interpolation::Spline, "mono").unwrap_err();
        assert!(e.to_string().contains("not bistable"), "{e}");
    }

    #[test]
    fn biased_barrier_moves_toward_the_high_state() {
        let l = Landscape::from_spec(
            "biased:ks=250,h=15mm,a=1.1e-3,release=5mJ,polarity=forward",
            None,
            Interpolation::Spline,
        )
        .unwrap();
        assert!(l.barrier_position() < 0.015);
        assert_relative_eq!(l.force(l.barrier_position()), 0.0, epsilon = 1e-9);
        assert_relative_eq!(l.energy_difference(), -0.005, max_relative = 1e-12);
        let r = l.with_polarity(Polarity::Backward).unwrap();
        assert!(r.barrier_position() > 0.015);
        assert_relative_eq!(r.energy_difference(), 0.005, max_relative = 1e-12);
    }
}
