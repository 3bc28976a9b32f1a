//! The continuum limit of the array with the exact air spring: the kink
//! without the fitted `k` and `k_s`.
//!
//! [`crate::kink`] linearises the gas (`k`, a least-squares fit) and
//! replaces the landscape by a quartic (`k_s`). Both fits cost accuracy in
//! `E_min`: on the stand-in landscapes the discrete array's kinks carry
//! 0.5-0.8 % less energy at rest than the linear `E_min` (measured,
//! docs/model.md). Near `E_min` that is decisive, because `c(E_in)` is
//! infinitely steep there. This module keeps the gas isothermal (Boyle) and
//! the landscape as it is.
//!
//! # Model
//! Positions in shells, `q = -u_x~ >= 0` the neighbour difference (a kink
//! compresses every tube it crosses, in either direction of travel). The
//! tube between neighbours at `u` holds `V = V0 - s q`, `s = dV'(u)`, and
//! stores the interaction energy
//!
//! ```text
//! Phi(u, q) = (c_f / s) E_gas(V),  E_gas(V) = p_atm [V0 ln(V0/V) + V - V0]   [J]
//! ```
//!
//! whose `q`-derivative is the restoring force `c_f dp`, `dp = p_atm (V0/V -
//! 1)`, with `c_f = A` ([`Coupling::Paper`]) or `s` ([`Coupling::Work`]).
//! For a linear `dV = a u` (the stand-ins) this is the exact potential of
//! the array's force; for tables with [`Coupling::Paper`] the array's force
//! has no potential and `Phi` is its local one (an approximation).
//!
//! # Travelling kink
//! With `xi = x~ - c t`, the Lagrangian `m c^2 q^2/2 - Phi(u, q) - U(u)`
//! does not depend on `xi`, so its first integral, zero far from the
//! kink, gives `q(u)`:
//!
//! ```text
//! q Phi_q - Phi - m c^2 q^2 / 2 = U(u) - U_ref(u)
//! ```
//!
//! `U_ref` is the chord through the two stable states (zero for symmetric
//! shells; it absorbs the solver's tiny release of FE tables). With `x = s
//! q / V0` this reads `P g2(x) - Q x^2 = U - U_ref`, `P = c_f p_atm V0 /
//! s`, `Q = m c^2 V0^2 / (2 s^2)`, `g2(x) = x^2/(1-x) + ln(1-x) + x =
//! sum_{n>=2} (n-1)/n x^n`, increasing in `x` on `(0, 1)` when `c` is below
//! the local sound speed `sqrt(k_lin(u)/m)`, `k_lin = c_f s p_atm / V0`.
//! So kinks exist for `0 <= c < c_max = min_u sqrt(k_lin(u)/m)`.
//!
//! # Energy
//! Kinetic + interaction + shell energy, `integral (m c^2 q^2/2 + Phi + U -
//! U_ref) dxi`, becomes with `dxi = du / q` and the first integral
//!
//! ```text
//! E(c) = integral_{u_a}^{u_b} Phi_q(u, q(u)) du = integral c_f dp du   [J]
//! ```
//!
//! the restoring force integrated over the travel. With a linear spring
//! (`Phi = k q^2/2`) it is `integral sqrt(2 k U / (1 - c^2/c0^2)) du`, and
//! for the quartic the closed form `E_min / sqrt(1 - c^2/c0^2)` of
//! [`crate::kink`] (tested). `E_min = E(0)`; `c(E_in)` is the root of
//! `E(c) = E_in` (Brent). The width reported is the slope width
//! `H / max_u q(u)` (the `w` of a tanh kink).

use crate::error::positive;
use crate::fit::{AirSpring, Coupling};
use crate::numerics::{brent, integrate};
use crate::TheoryError;
use landscape::Landscape;

/// Relative tolerance of the energy quadrature.
const REL_TOL: f64 = 1e-10;

/// `-ln(1 - x) - x` (the gas energy over `p_atm V0`), by its series for
/// small `x` (no cancellation).
fn g1(x: f64) -> f64 {
    if x.abs() < 1e-2 {
        // sum_{n>=2} x^n / n, to x^12 (relative error below 1e-20)
        let mut term = x * x;
        let mut sum = 0.0;
        for n in 2..=12 {
            sum += term / n as f64;
            term *= x;
        }
        sum
    } else {
        -(-x).ln_1p() - x
    }
}

/// `x^2/(1-x) - g1(x) = sum_{n>=2} (n-1)/n x^n`.
fn g2(x: f64) -> f64 {
    x * x / (1.0 - x) - g1(x)
}

/// Whether the array's force on `landscape` in `air` has a potential that
/// [`NonlinearKink`] and [`crate::lattice`] can use: the swept volume must
/// grow between the stable states (`dV' > 0`: every kink compresses its
/// tubes), and with [`Coupling::Paper`] it must be linear (`F = A dp` is
/// the gradient of `(A/a) E_gas` only for `dV = a u`; on FE tables the
/// paper coupling does work beyond any potential, docs/model.md).
pub fn check_conservative(landscape: &Landscape, air: &AirSpring) -> Result<(), TheoryError> {
    let (u_a, u_b) = landscape.stable_states();
    let n = 400;
    let s0 = landscape.swept_volume_slope(u_a);
    let fail = |why: String| TheoryError::NoPotential {
        label: landscape.label.clone(),
        why,
    };
    let (mut lo, mut hi) = (s0, s0);
    for i in 0..=n {
        let u = u_a + (u_b - u_a) * i as f64 / n as f64;
        let s = landscape.swept_volume_slope(u);
        if !(s.is_finite() && s > 0.0) {
            return Err(fail(format!(
                "the swept volume must grow between the stable states, dV'({u:e} m) = {s:e} m^2"
            )));
        }
        lo = lo.min(s);
        hi = hi.max(s);
    }
    if air.coupling == Coupling::Paper && (hi / lo - 1.0) > 1e-9 {
        return Err(fail(format!(
            "the paper coupling F = A dp has a potential only for a linear dV(u), and \
             dV' ranges over [{lo:e}, {hi:e}] m^2 between the stable states (use the work \
             coupling)"
        )));
    }
    Ok(())
}

/// The kink of the array's continuum limit with the exact air spring and
/// the landscape itself (module docs). Construct with [`NonlinearKink::new`].
#[derive(Debug, Clone)]
pub struct NonlinearKink<'a> {
    landscape: &'a Landscape,
    air: AirSpring,
    m: f64,
    u_a: f64,
    u_b: f64,
    c_max: f64,
    /// `E(0)`, computed once
    e_min: f64,
}

impl<'a> NonlinearKink<'a> {
    /// The kink of `landscape` in tubes `air` for shells of mass `m` (kg).
    /// Fails if the landscape's swept volume does not grow between the
    /// stable states (the tube would not be compressed) or `m <= 0`.
    pub fn new(landscape: &'a Landscape, air: &AirSpring, m: f64) -> Result<Self, TheoryError> {
        air.validate()?;
        let m = positive("m", m)?;
        let (u_a, u_b) = landscape.stable_states();
        if !(u_a.is_finite() && u_b.is_finite() && u_b > u_a) {
            return Err(TheoryError::NotBistable {
                label: landscape.label.clone(),
                why: format!("stable states {u_a:e}, {u_b:e} m"),
            });
        }
        check_conservative(landscape, air)?;
        // the smallest local sound speed over the travel
        let n = 400;
        let mut k_min = f64::INFINITY;
        for i in 0..=n {
            let u = u_a + (u_b - u_a) * i as f64 / n as f64;
            k_min = k_min.min(air.linear_stiffness(landscape, u));
        }
        let mut kink = Self {
            landscape,
            air: *air,
            m,
            u_a,
            u_b,
            c_max: (k_min / m).sqrt(),
            e_min: f64::NAN,
        };
        kink.e_min = kink.energy(0.0)?;
        Ok(kink)
    }

    /// The fastest kink, `c_max = min_u sqrt(k_lin(u)/m)` (shells/s).
    pub fn c_max(&self) -> f64 {
        self.c_max
    }

    /// `U(u) - U_ref(u)`: the energy above the chord through the stable
    /// states (J; clipped at 0).
    fn excess(&self, u: f64) -> f64 {
        let l = self.landscape;
        let (ea, eb) = (l.energy(self.u_a), l.energy(self.u_b));
        let chord = ea + (eb - ea) * (u - self.u_a) / (self.u_b - self.u_a);
        (l.energy(u) - chord).max(0.0)
    }

    fn force_factor(&self, u: f64) -> f64 {
        match self.air.coupling {
            Coupling::Paper => self.air.area,
            Coupling::Work => self.landscape.swept_volume_slope(u),
        }
    }

    /// The tube compression `x = s q / V0` at `u` in a kink of speed `c`.
    fn compression(&self, u: f64, c: f64) -> Result<f64, TheoryError> {
        let excess = self.excess(u);
        if excess == 0.0 {
            return Ok(0.0);
        }
        let s = self.landscape.swept_volume_slope(u);
        let v0 = self.air.v0;
        let p = self.force_factor(u) * self.air.p_atm * v0 / s;
        let q = 0.5 * self.m * c * c * v0 * v0 / (s * s);
        let f = |x: f64| p * g2(x) - q * x * x - excess;
        // bracket from the small-x estimate, then toward x = 1
        let mut hi = (2.0 * excess / (p - 2.0 * q).max(f64::MIN_POSITIVE))
            .sqrt()
            .min(0.5);
        while f(hi) < 0.0 {
            hi = 0.5 * (1.0 + hi);
            if hi >= 1.0 - 1e-15 {
                return Err(TheoryError::NoConvergence {
                    what: "nonlinear kink",
                    why: format!(
                        "no tube compression balances U at u = {u:e} m (c = {c} shells/s)"
                    ),
                });
            }
        }
        brent(f, 0.0, hi, 0.0)
    }

    fn check_speed(&self, c: f64) -> Result<f64, TheoryError> {
        if c.is_finite() && (0.0..self.c_max).contains(&c) {
            Ok(c)
        } else {
            Err(TheoryError::SpeedOutOfRange { c, c0: self.c_max })
        }
    }

    /// Energy of the kink of speed `c`, `integral c_f dp du` (J).
    pub fn energy(&self, c: f64) -> Result<f64, TheoryError> {
        let c = self.check_speed(c)?;
        let p_atm = self.air.p_atm;
        let integrand = |u: f64| match self.compression(u, c) {
            Ok(x) => self.force_factor(u) * p_atm * x / (1.0 - x),
            Err(_) => f64::NAN,
        };
        Ok(integrate(integrand, self.u_a, self.u_b, REL_TOL, 0.0, 4000)?.value)
    }

    /// Least kink energy `E(0)` (J; computed by [`Self::new`]).
    pub fn e_min(&self) -> Result<f64, TheoryError> {
        Ok(self.e_min)
    }

    /// Slope width `H / max_u q(u)` (shells) of the kink of speed `c`.
    pub fn width(&self, c: f64) -> Result<f64, TheoryError> {
        let c = self.check_speed(c)?;
        let n = 200;
        let mut q_max: f64 = 0.0;
        for i in 1..n {
            let u = self.u_a + (self.u_b - self.u_a) * i as f64 / n as f64;
            let x = self.compression(u, c)?;
            q_max = q_max.max(x * self.air.v0 / self.landscape.swept_volume_slope(u));
        }
        Ok(0.5 * (self.u_b - self.u_a) / q_max)
    }

    /// `dx/dc` at `u` for the compression `x` there (implicit
    /// differentiation of the first integral; zero where `x = 0`).
    fn compression_rate(&self, u: f64, c: f64, x: f64) -> f64 {
        if x == 0.0 {
            return 0.0;
        }
        let s = self.landscape.swept_volume_slope(u);
        let v0 = self.air.v0;
        let p = self.force_factor(u) * self.air.p_atm * v0 / s;
        let q = 0.5 * self.m * c * c * v0 * v0 / (s * s);
        // g2'(x) = x / (1 - x)^2
        self.m * c * v0 * v0 * x / (s * s * (p / ((1.0 - x) * (1.0 - x)) - 2.0 * q))
    }

    /// `dE/dc` (J s/shell): `integral c_f p_atm / (1 - x)^2 dx/dc du`.
    pub fn energy_slope(&self, c: f64) -> Result<f64, TheoryError> {
        let c = self.check_speed(c)?;
        let p_atm = self.air.p_atm;
        let integrand = |u: f64| match self.compression(u, c) {
            Ok(x) => {
                self.force_factor(u) * p_atm / ((1.0 - x) * (1.0 - x))
                    * self.compression_rate(u, c, x)
            }
            Err(_) => f64::NAN,
        };
        Ok(integrate(integrand, self.u_a, self.u_b, REL_TOL, 0.0, 4000)?.value)
    }

    /// `integral q du` (m^2 per shell) over the kink of speed `c`: a shell
    /// passed by it dissipates `beta c integral q du` (J), since it moves
    /// at `c q` where its neighbour difference is `q`.
    pub fn slope_integral(&self, c: f64) -> Result<f64, TheoryError> {
        let c = self.check_speed(c)?;
        let v0 = self.air.v0;
        let integrand = |u: f64| match self.compression(u, c) {
            Ok(x) => x * v0 / self.landscape.swept_volume_slope(u),
            Err(_) => f64::NAN,
        };
        Ok(integrate(integrand, self.u_a, self.u_b, REL_TOL, 0.0, 4000)?.value)
    }

    /// Shells a kink launched with `e_in` switches before damping `beta`
    /// stops it: along the array `dE/dn = -beta c integral q du`, so
    /// `N_stop = integral_0^{c_in} scale E'(c) / (beta c integral q du) dc`
    /// with `scale E(c_in) = E_in`. `scale = 1` is this continuum;
    /// `E_min_lattice / E_min` gives the kink the lattice's rest energy
    /// (see [`crate::lattice`]). `beta = 0`: infinite.
    pub fn n_stop(&self, e_in: f64, beta: f64, scale: f64) -> Result<f64, TheoryError> {
        let beta = crate::error::non_negative("beta", beta)?;
        let scale = positive("scale", scale)?;
        let c_in = self.speed(e_in / scale)?;
        if beta == 0.0 {
            return Ok(f64::INFINITY);
        }
        if c_in == 0.0 {
            return Ok(0.0);
        }
        let integrand = |c: f64| {
            let slope = self.energy_slope(c);
            let q = self.slope_integral(c);
            match (slope, q) {
                (Ok(e), Ok(q)) if q > 0.0 => scale * e / (beta * c * q),
                _ => f64::NAN,
            }
        };
        Ok(integrate(integrand, 0.0, c_in, 1e-7, 0.0, 400)?.value)
    }

    /// Speed of the kink that carries `e_in` (J): the root of `E(c) =
    /// E_in` on `[0, c_max)`. [`TheoryError::BelowEmin`] below `E(0)`,
    /// [`TheoryError::EnergyTooLarge`] above the energy of the fastest
    /// kink this model resolves (`c = c_max (1 - 1e-9)`).
    pub fn speed(&self, e_in: f64) -> Result<f64, TheoryError> {
        let e_in = positive("e_in", e_in)?;
        let e_min = self.e_min;
        if e_in < e_min {
            return Err(TheoryError::BelowEmin { e_in, e_min });
        }
        let hi = self.c_max * (1.0 - 1e-9);
        if self.energy(hi)? < e_in {
            return Err(TheoryError::EnergyTooLarge {
                e_in,
                ratio: e_in / e_min,
            });
        }
        let f = |c: f64| match self.energy(c) {
            Ok(e) => e - e_in,
            Err(_) => f64::NAN,
        };
        brent(f, 0.0, hi, 1e-9 * self.c_max)
    }
}

/// What [`NonlinearKink`] and [`lattice_rest_kink`] predict for a kink
/// launched with `E_in` ([`predict`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// `E(0)` (J)
    pub e_min: f64,
    /// the fastest kink (shells/s)
    pub c_max: f64,
    /// `(c, w)` at `E_in`, if a kink carries it
    pub at: Option<(f64, f64)>,
    /// the lattice kink at rest's energy (J)
    pub e_lattice: Option<f64>,
    /// the speed at `E_in` with the lattice's rest energy (`E(c)` scaled
    /// by `e_lattice / e_min`), shells/s
    pub c_lattice: Option<f64>,
    /// `N_stop` at `E_in` and `beta`
    pub n_stop: Option<f64>,
    /// the same with the lattice's rest energy
    pub n_stop_lattice: Option<f64>,
    /// why a value is missing
    pub notes: Vec<String>,
}

/// The exact-gas kink and the lattice kink at rest of `landscape` in
/// `air` for shells of mass `m`, evaluated at `e_in` (and `beta`) when
/// given. Fails only when [`NonlinearKink::new`] does; the quantities
/// that fail later are `None` with a note.
pub fn predict(
    landscape: &Landscape,
    air: &AirSpring,
    m: f64,
    e_in: Option<f64>,
    beta: Option<f64>,
) -> Result<Prediction, TheoryError> {
    let nl = NonlinearKink::new(landscape, air, m)?;
    let e_min = nl.e_min;
    let mut notes = Vec::new();
    let at = match e_in {
        Some(e) if e >= e_min => match nl.speed(e).and_then(|c| Ok((c, nl.width(c)?))) {
            Ok(at) => Some(at),
            Err(err) => {
                notes.push(format!("speed with the exact air spring: {err}"));
                None
            }
        },
        _ => None,
    };
    let e_lattice = match crate::lattice::lattice_rest_kink(landscape, air, None) {
        Ok(k) => Some(k.energy),
        Err(e) => {
            notes.push(format!("the lattice kink at rest failed: {e}"));
            None
        }
    };
    let c_lattice = match (e_in, e_lattice) {
        (Some(e), Some(el)) if e >= el => nl.speed(e * e_min / el).ok(),
        _ => None,
    };
    let (mut n_stop, mut n_stop_lattice) = (None, None);
    if let (Some(e), Some(b)) = (e_in, beta) {
        let mut n_stop_at = |scale: f64| match nl.n_stop(e, b, scale) {
            Ok(n) => Some(n),
            Err(err) => {
                notes.push(format!("N_stop with the exact air spring: {err}"));
                None
            }
        };
        if e >= e_min {
            n_stop = n_stop_at(1.0);
        }
        if let Some(el) = e_lattice.filter(|&el| e >= el) {
            n_stop_lattice = n_stop_at(el / e_min);
        }
    }
    Ok(Prediction {
        e_min,
        c_max: nl.c_max(),
        at,
        e_lattice,
        c_lattice,
        n_stop,
        n_stop_lattice,
        notes,
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::kink::KinkModel;
    use crate::numerics::integrate;
    use landscape::{Law, Quartic};

    fn quartic(ks: f64, h: f64, a: f64) -> Landscape {
        Landscape::new(Law::Quartic(Quartic::new(ks, h, a).unwrap()), "q")
            .unwrap()
            .with_mass(0.03)
            .unwrap()
    }

    #[test]
    fn gas_series_match_the_closed_forms() {
        for x in [1e-6f64, 1e-3, 9e-3, 1.1e-2, 0.1, 0.5] {
            let closed = -(-x).ln_1p() - x;
            assert!((g1(x) - closed).abs() <= 1e-9 * closed, "{x}");
            let s: f64 = (2..200)
                .map(|n| (n as f64 - 1.0) / n as f64 * x.powi(n))
                .sum();
            assert!((g2(x) - s).abs() <= 1e-9 * s, "{x}: {} {s}", g2(x));
        }
    }

    /// A long tube: the gas is nearly linear and the quartic is exact, so
    /// the kink tends to the closed form of `KinkModel` with `k = k_lin`;
    /// at every speed the deviation shrinks like the tube compression
    /// `a q / V0`, `~ L_t^(-1/2)` (`V0 ~ L_t`, and the kink widens like
    /// `sqrt(k) ~ L_t^(-1/2)`, so `q ~ L_t^(1/2)`). (On short tubes it changes sign with the speed: the
    /// stiffening gas adds energy to slow kinks, and `E(c)` stays finite up
    /// to `c_max` where the linear one diverges: at `c = 0.95 c0` the
    /// deviation is -27 % on 28 mm tubes and -15 % on 280 mm.)
    #[test]
    fn long_tubes_tend_to_the_linear_closed_form() {
        let l = quartic(250.0, 0.015, 1.1e-3);
        for frac in [0.0, 0.3, 0.7] {
            let mut last = f64::INFINITY;
            for length in [0.028, 0.28, 2.8] {
                let air = AirSpring::tube(0.0254, length, 101_325.0, Coupling::Paper).unwrap();
                let nl = NonlinearKink::new(&l, &air, 0.03).unwrap();
                let lin =
                    KinkModel::new(air.linear_stiffness(&l, 0.0), 250.0, 0.03, 0.015).unwrap();
                assert!((nl.c_max() - lin.c0()).abs() < 1e-9 * lin.c0());
                let c = frac * lin.c0();
                let dev = nl.energy(c).unwrap() / lin.energy(c).unwrap() - 1.0;
                println!("L_t {length}: c/c0 {frac}: {dev:e}");
                assert!(
                    dev.abs() < 0.4 * last,
                    "{length} {frac}: {dev} after {last}"
                );
                if frac == 0.0 && last.is_finite() {
                    // the rate: 10^(-1/2) per decade
                    let rate = dev.abs() / last;
                    assert!((rate - 0.316).abs() < 0.03, "{length}: rate {rate}");
                }
                last = dev.abs();
            }
            assert!(last < 3e-3, "{frac}: {last}");
        }
    }

    /// `E(0)` against the direct quadrature of the static kink in `xi`:
    /// `integral (Phi + U) dxi`, with the profile `u(xi)` integrated from
    /// `du/dxi = -q(u)` (a different integral of the same solution).
    #[test]
    fn static_energy_matches_the_profile_quadrature() {
        let l = quartic(225.0, 0.0125, 1.1e-3);
        let air = AirSpring::tube(0.0254, 0.028, 101_325.0, Coupling::Paper).unwrap();
        let nl = NonlinearKink::new(&l, &air, 0.03).unwrap();
        let (p_atm, v0, a) = (air.p_atm, air.v0, 1.1e-3);
        // u(xi) by RK4 from the barrier (u = H) in both directions; the
        // energy density Phi + U integrated along
        let q_of = |u: f64| nl.compression(u, 0.0).unwrap() * v0 / a;
        let density = |u: f64| {
            let x = nl.compression(u, 0.0).unwrap();
            air.area / a * p_atm * v0 * g1(x) + l.energy(u)
        };
        let mut total = 0.0;
        for dir in [-1.0, 1.0] {
            let (mut u, h) = (0.0125, 5e-3);
            let mut e = 0.0;
            for _ in 0..100_000 {
                let f = |u: f64| dir * q_of(u.clamp(1e-12, 0.025 - 1e-12));
                let k1 = f(u);
                let k2 = f(u + 0.5 * h * k1);
                let k3 = f(u + 0.5 * h * k2);
                let k4 = f(u + h * k3);
                let un = u + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                e += 0.5 * h * (density(u) + density(un));
                u = un;
                if density(u) < 1e-16 {
                    break;
                }
            }
            total += e;
        }
        let e0 = nl.e_min().unwrap();
        assert!((total / e0 - 1.0).abs() < 1e-5, "{total} vs {e0}");
        // and the slope width near the linear w0 = sqrt(2 k / k_s)
        let w = nl.width(0.0).unwrap();
        let w0 = (2.0 * air.linear_stiffness(&l, 0.0) / 225.0).sqrt();
        assert!((w / w0 - 1.0).abs() < 0.05, "{w} vs {w0}");
    }

    /// `dE/dc` against central differences of `E`; `N_stop` against the
    /// linear closed form on a long tube (nearly linear gas), and against
    /// its own definition as the integral of `dn = -dE / (beta c Q)` in
    /// energy.
    #[test]
    fn energy_slope_and_n_stop() {
        let l = quartic(250.0, 0.015, 1.1e-3);
        let air = AirSpring::tube(0.0254, 0.028, 101_325.0, Coupling::Paper).unwrap();
        let nl = NonlinearKink::new(&l, &air, 0.03).unwrap();
        for frac in [0.1, 0.5, 0.9] {
            let c = frac * nl.c_max();
            let h = 1e-4 * nl.c_max();
            let fd = (nl.energy(c + h).unwrap() - nl.energy(c - h).unwrap()) / (2.0 * h);
            let an = nl.energy_slope(c).unwrap();
            assert!((fd / an - 1.0).abs() < 1e-5, "{frac}: {fd} vs {an}");
        }
        // in energy: N = integral_{E_min}^{E_in} dE / (beta c(E) Q(c(E)))
        let (beta, e_min) = (0.1, nl.e_min().unwrap());
        let e_in = 1.3 * e_min;
        let n = nl.n_stop(e_in, beta, 1.0).unwrap();
        let in_energy = integrate(
            |e| {
                let c = nl.speed(e).unwrap();
                1.0 / (beta * c * nl.slope_integral(c).unwrap())
            },
            e_min,
            e_in,
            1e-6,
            0.0,
            400,
        )
        .unwrap()
        .value;
        assert!((n / in_energy - 1.0).abs() < 1e-4, "{n} vs {in_energy}");
        assert_eq!(nl.n_stop(e_in, 0.0, 1.0).unwrap(), f64::INFINITY);
        // long tube: the linear theory's m c0 / beta atanh(c_in / c0)
        let air = AirSpring::tube(0.0254, 28.0, 101_325.0, Coupling::Paper).unwrap();
        let nl = NonlinearKink::new(&l, &air, 0.03).unwrap();
        let lin = KinkModel::new(air.linear_stiffness(&l, 0.0), 250.0, 0.03, 0.015).unwrap();
        let e_in = 1.3 * lin.e_min();
        let (a, b) = (
            nl.n_stop(e_in, 0.01, 1.0).unwrap(),
            lin.n_stop(e_in, 0.01).unwrap(),
        );
        assert!((a / b - 1.0).abs() < 2e-3, "{a} vs {b}");
    }

    #[test]
    fn speed_inverts_the_energy_and_is_monotone() {
        let l = quartic(250.0, 0.015, 1.1e-3);
        let air = AirSpring::tube(0.0254, 0.028, 101_325.0, Coupling::Paper).unwrap();
        let nl = NonlinearKink::new(&l, &air, 0.03).unwrap();
        let mut last = 0.0;
        for frac in [0.0, 0.1, 0.4, 0.8, 0.99] {
            let c = frac * nl.c_max();
            let e = nl.energy(c).unwrap();
            assert!(e > last, "{frac}");
            last = e;
            if frac > 0.0 {
                let back = nl.speed(e).unwrap();
                assert!(
                    (back - c).abs() < 1e-6 * nl.c_max(),
                    "{frac}: {back} vs {c}"
                );
            }
        }
        let e_min = nl.e_min().unwrap();
        assert!(matches!(
            nl.speed(0.99 * e_min),
            Err(TheoryError::BelowEmin { .. })
        ));
        assert!(matches!(
            nl.speed(1e3 * e_min),
            Err(TheoryError::EnergyTooLarge { .. })
        ));
    }
}
