//! Isothermal ideal gas in a closed tube (Boyle's law, spec section 4).
//!
//! `p V = p_atm V0`, so the gauge pressure is `dp = p_atm (V0/V - 1)` and
//! the stored energy (work needed to compress from `V0` to `V`) is
//! `E = p_atm [V0 ln(V0/V) + V - V0]`, with `dE/dV = -dp`.

/// Gauge pressure of a tube at volume `v` (reference volume `v0`), Pa.
#[inline]
pub fn gauge_pressure(p_atm: f64, v0: f64, v: f64) -> f64 {
    p_atm * (v0 / v - 1.0)
}

/// Energy stored in the gas, J.
#[inline]
pub fn energy(p_atm: f64, v0: f64, v: f64) -> f64 {
    p_atm * (v0 * (v0 / v).ln() + v - v0)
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
        let (p, v0) = (101_325.0, 5.7e-5);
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
        }
        assert_eq!(energy(p, v0, v0), 0.0);
        assert_eq!(gauge_pressure(p, v0, v0), 0.0);
        // energy is positive away from V0 (convex)
        assert!(energy(p, v0, 0.8 * v0) > 0.0 && energy(p, v0, 1.2 * v0) > 0.0);
    }
}
