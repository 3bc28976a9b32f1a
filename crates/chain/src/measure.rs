//! Measuring a launched pulse in a simulation: the discrete counterparts of
//! the continuum kink's speed `c`, width `w` and energy `E_in`
//! (spec section 5).
//!
//! * speed: least-squares slope of arrival time versus shell index over a
//!   range of shells (the steady part, away from both ends), `c = 1/slope`
//!   in shells/s;
//! * width: least-squares fit of `u_j = u_a + H [1 + s tanh((j - x_c)/w)]`
//!   (`s = -1` for a forward wave, whose inverted shells lie behind the
//!   front at small `j`; `s = +1` backward) to a snapshot, by Gauss-Newton
//!   with step halving, over the shells where the fit is informative;
//! * energy: [`crate::result::Snapshot::pulse_energy`] at an instant after
//!   the pulse has left the driven end.

use crate::params::Direction;

/// Speed from arrival times `t_j` (index = shell, 0-based) over the shells
/// `range` (those that arrived). Returns `(c, rms residual in s)`.
pub fn front_speed(arrivals: &[Option<f64>], range: std::ops::Range<usize>) -> Option<(f64, f64)> {
    let pts: Vec<(f64, f64)> = range
        .filter_map(|j| arrivals.get(j).copied().flatten().map(|t| (j as f64, t)))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let slope = sxy / sxx;
    if !(slope.is_finite() && slope.abs() > 0.0) {
        return None;
    }
    let rms = (pts
        .iter()
        .map(|p| (p.1 - (my + slope * (p.0 - mx))).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    Some((1.0 / slope.abs(), rms))
}

/// A tanh fit of a front.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FrontFit {
    /// centre, in shells (0-based index)
    pub centre: f64,
    /// width w, shells
    pub width: f64,
    /// rms residual relative to H
    pub rms_rel: f64,
    /// shells used
    pub points: usize,
}

/// Fit `u_j = u_a + H [1 + s tanh((j - x_c)/w)]` to the displacements `u`.
pub fn front_width(u: &[f64], u_a: f64, h: f64, direction: Direction) -> Option<FrontFit> {
    let s = match direction {
        Direction::Forward => -1.0,
        Direction::Backward => 1.0,
    };
    // normalised profile z_j = (u_j - u_a)/H - 1 in [-1, 1] away from overshoot
    let z: Vec<f64> = u.iter().map(|&x| (x - u_a) / h - 1.0).collect();
    // initial centre: where z crosses 0 (first crossing from the far side)
    let crossing = (1..z.len()).find(|&j| (z[j - 1] * s < 0.0) != (z[j] * s < 0.0) || z[j] == 0.0);
    let j0 = crossing? as f64 - 0.5;
    let (mut xc, mut w) = (j0, 2.0);
    let model = |j: f64, xc: f64, w: f64| s * ((j - xc) / w).tanh();
    let window = |xc: f64, w: f64| {
        let half = (6.0 * w).clamp(4.0, 200.0);
        let lo = (xc - half).floor().max(0.0) as usize;
        let hi = ((xc + half).ceil() as usize).min(z.len() - 1);
        lo..hi + 1
    };
    let cost = |xc: f64, w: f64| -> f64 {
        window(xc, w)
            .map(|j| (z[j] - model(j as f64, xc, w)).powi(2))
            .sum()
    };
    for _ in 0..100 {
        // Gauss-Newton normal equations in (xc, w)
        let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for j in window(xc, w) {
            let x = (j as f64 - xc) / w;
            let th = x.tanh();
            let sech2 = 1.0 - th * th;
            let r = z[j] - s * th;
            let dxc = -s * sech2 / w;
            let dw = -s * sech2 * x / w;
            a11 += dxc * dxc;
            a12 += dxc * dw;
            a22 += dw * dw;
            b1 += dxc * r;
            b2 += dw * r;
        }
        let det = a11 * a22 - a12 * a12;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let dxc = (a22 * b1 - a12 * b2) / det;
        let dw = (a11 * b2 - a12 * b1) / det;
        let c0 = cost(xc, w);
        let mut lambda = 1.0;
        let mut moved = false;
        for _ in 0..30 {
            let (x1, w1) = (xc + lambda * dxc, (w + lambda * dw).max(0.05));
            if cost(x1, w1) <= c0 {
                xc = x1;
                w = w1;
                moved = true;
                break;
            }
            lambda *= 0.5;
        }
        if !moved || (dxc.abs() < 1e-12 && dw.abs() < 1e-12 * w) {
            break;
        }
    }
    let win = window(xc, w);
    let points = win.len();
    let rms_rel = (cost(xc, w) / points as f64).sqrt();
    (w.is_finite() && w > 0.0).then_some(FrontFit {
        centre: xc,
        width: w,
        rms_rel,
        points,
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn speed_of_a_uniform_front() {
        let arr: Vec<Option<f64>> = (0..50).map(|j| Some(0.1 + j as f64 / 200.0)).collect();
        let (c, rms) = front_speed(&arr, 10..40).unwrap();
        assert!((c - 200.0).abs() < 1e-9, "{c}");
        assert!(rms < 1e-12);
        assert!(front_speed(&[None, None, Some(1.0)], 0..3).is_none());
    }

    #[test]
    fn recovers_a_tanh_profile() {
        let (ua, h) = (0.0, 0.015);
        for (dir, s) in [(Direction::Forward, -1.0), (Direction::Backward, 1.0)] {
            for &(xc, w) in &[(40.3, 5.2), (20.0, 1.3), (70.7, 11.0)] {
                let u: Vec<f64> = (0..120)
                    .map(|j| ua + h * (1.0 + s * ((j as f64 - xc) / w).tanh()))
                    .collect();
                let fit = front_width(&u, ua, h, dir).unwrap();
                assert!((fit.centre - xc).abs() < 1e-6, "{fit:?}");
                assert!((fit.width - w).abs() < 1e-6 * w, "{fit:?}");
                assert!(fit.rms_rel < 1e-8);
            }
        }
    }
}
