//! Isothermal ideal gas (Boyle's law, spec section 4): the air of the
//! tubes between shells and of the sealed cavities of a tunable shell.
//!
//! Air that held `V0` at the atmospheric pressure `p_atm` obeys
//! `(p_atm + dp) V = p_atm V0`, so at volume `V` its gauge pressure is
//! `dp = p_atm (V0 / V - 1)`, and it stores the work needed to compress it
//! from `V0` to `V`,
//!
//! `E(V) = p_atm [V0 ln(V0 / V) + V - V0]`,   `dE/dV = -dp`,
//!
//! convex, zero at `V = V0`. The mixed form that carries the gauge pressure
//! as an unknown (the FE array's tubes) uses the inverse law
//! `V(dp) = p_atm V0 / (p_atm + dp)` and the complementary energy
//! `Psi(dp) = -V0 [dp - p_atm ln(1 + dp / p_atm)]`, with
//! `dPsi/ddp = V(dp) - V0`: the stationary value of `-dp (V - V0) + Psi(dp)`
//! over `dp` is `E(V)`.

/// One atmosphere, Pa.
pub const P_ATM: f64 = 101_325.0;

/// Gauge pressure of air that held `v0` at `p_atm`, now at volume `v`, Pa.
#[inline]
pub fn gauge_pressure(p_atm: f64, v0: f64, v: f64) -> f64 {
    p_atm * (v0 / v - 1.0)
}

/// Energy stored in that air, J (`dE/dV = -dp`).
#[inline]
pub fn energy(p_atm: f64, v0: f64, v: f64) -> f64 {
    p_atm * (v0 * (v0 / v).ln() + v - v0)
}

/// `d^2E/dV^2 = p_atm V0 / V^2`, Pa/m^3.
#[inline]
pub fn stiffness(p_atm: f64, v0: f64, v: f64) -> f64 {
    p_atm * v0 / (v * v)
}

/// Volume of that air at the gauge pressure `dp` (`dp > -p_atm`), m^3.
#[inline]
pub fn volume_at(p_atm: f64, v0: f64, dp: f64) -> f64 {
    p_atm * v0 / (p_atm + dp)
}

/// The complementary energy `Psi(dp)` and its first two derivatives
/// (`Psi' = V(dp) - V0`, `Psi'' = -p_atm V0 / (p_atm + dp)^2 < 0`); the
/// module doc says how it enters a mixed form. Not finite for `dp <= -p_atm`.
#[inline]
pub fn complementary(p_atm: f64, v0: f64, dp: f64) -> (f64, f64, f64) {
    let s = p_atm + dp;
    (
        -v0 * (dp - p_atm * (dp / p_atm).ln_1p()),
        p_atm * v0 / s - v0,
        -p_atm * v0 / (s * s),
    )
}

/// Linearised air-spring stiffness between two neighbouring shells with
/// swept-area slopes `a_force` (the coupling's force factor, A or dV') and
/// `a_volume` (dV'): `k = a_force a_volume p_atm / V0`.
pub fn linear_stiffness(p_atm: f64, v0: f64, a_force: f64, a_volume: f64) -> f64 {
    a_force * a_volume * p_atm / v0
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn energy_derivative_is_minus_gauge_pressure() {
        let (p, v0) = (P_ATM, 5.7e-5);
        for f in [0.5, 0.9, 1.0, 1.3, 2.0] {
            let v = f * v0;
            let h = 1e-6 * v0;
            let fd = (energy(p, v0, v + h) - energy(p, v0, v - h)) / (2.0 * h);
            assert_relative_eq!(
                fd,
                -gauge_pressure(p, v0, v),
                max_relative = 1e-6,
                epsilon = 1e-6
            );
            let fd2 = (gauge_pressure(p, v0, v + h) - gauge_pressure(p, v0, v - h)) / (2.0 * h);
            assert_relative_eq!(-fd2, stiffness(p, v0, v), max_relative = 1e-6);
        }
        assert_eq!(energy(p, v0, v0), 0.0);
        assert_eq!(gauge_pressure(p, v0, v0), 0.0);
        assert!(energy(p, v0, 0.8 * v0) > 0.0 && energy(p, v0, 1.2 * v0) > 0.0);
    }

    #[test]
    fn the_mixed_form_is_the_legendre_transform_of_the_energy() {
        let (p, v0) = (P_ATM, 5.7e-5);
        for dp in [-5e4, -1e3, 0.0, 2e3, 7e4] {
            let (psi, d1, d2) = complementary(p, v0, dp);
            let h = 1e-5 * (p + dp);
            let (pp, d1p, _) = complementary(p, v0, dp + h);
            let (pm, d1m, _) = complementary(p, v0, dp - h);
            // epsilon: the round-off of the difference, about
            // V0 p_atm eps / h = 6e-16 m^3 at dp = 0
            assert_relative_eq!(
                (pp - pm) / (2.0 * h),
                d1,
                max_relative = 1e-6,
                epsilon = 1e-14
            );
            assert_relative_eq!((d1p - d1m) / (2.0 * h), d2, max_relative = 1e-6);
            // inverse law, and the stationary value is E(V)
            let v = volume_at(p, v0, dp);
            assert_relative_eq!(gauge_pressure(p, v0, v), dp, epsilon = 1e-9);
            assert_relative_eq!(d1, v - v0, max_relative = 1e-12, epsilon = 1e-18);
            assert_relative_eq!(
                -dp * (v - v0) + psi,
                energy(p, v0, v),
                max_relative = 1e-9,
                epsilon = 1e-12
            );
        }
    }
}
