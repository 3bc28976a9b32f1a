//! Figures of the continuum comparison (spec section 6, items 10-13). The
//! numbers come from [`crate::studies`] records (stored in
//! `DIR/records/`, resumable); these functions only draw them.

use crate::studies::{DampedRun, KinkPoint};
use plot::{Figure, Series};
use theory::{KFit, KinkModel, KsFit};

/// The kink with the exact air spring ([`theory::NonlinearKink`]) as a
/// curve: `E(c)/E_min` (the linear model's `E_min`, the figure's x axis),
/// `c` and the slope width, for `c` from 0 toward `c_max` until
/// `E/E_min` passes `x_max`. Item 11 draws the speed (the slope width
/// `H / max q` is not the tanh-fit width of the markers).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ExactGasCurve {
    /// `E(c) / E_min` of the linear model
    pub e_ratio: Vec<f64>,
    /// speed, shells/s
    pub c: Vec<f64>,
    /// slope width, shells
    pub w: Vec<f64>,
}

impl ExactGasCurve {
    /// Sample `nl` (80 speeds; points where it fails are left out).
    pub fn sample(nl: &theory::NonlinearKink<'_>, e_min_linear: f64, x_max: f64) -> Self {
        let mut out = Self::default();
        let n = 80;
        for i in 0..n {
            // denser toward c_max, where E(c) turns up
            let t = i as f64 / n as f64;
            let c = nl.c_max() * (1.0 - (1.0 - t) * (1.0 - t)).min(0.999);
            let (Ok(e), Ok(w)) = (nl.energy(c), nl.width(c)) else {
                continue;
            };
            out.e_ratio.push(e / e_min_linear);
            out.c.push(c);
            out.w.push(w);
            if e / e_min_linear > x_max {
                break;
            }
        }
        out
    }
}

/// Item 10, left: the nonlinear interaction force and its linear fit.
pub fn interaction_force(k: &KFit, k_kink: &KFit, title: &str) -> Figure {
    let d: Vec<f64> = k.samples.iter().map(|s| s.delta * 1e3).collect();
    let mut fig = Figure::new(
        title,
        "relative pole displacement u_i - u_(i+1) (mm)",
        "restoring force (N)",
    );
    fig.push(
        Series::line(
            "nonlinear (Boyle), mean",
            d.clone(),
            k.samples.iter().map(|s| s.force).collect::<Vec<_>>(),
        )
        .color(0)
        .width(2),
    );
    fig.push(
        Series::line(
            "range over mean position",
            d.clone(),
            k.samples.iter().map(|s| s.force_min).collect::<Vec<_>>(),
        )
        .color(0)
        .dashed(),
    );
    fig.push(
        Series::line(
            "",
            d.clone(),
            k.samples.iter().map(|s| s.force_max).collect::<Vec<_>>(),
        )
        .color(0)
        .dashed(),
    );
    fig.push(
        Series::line(
            format!("fit over +-H: k = {:.0} N/m", k.k),
            d.clone(),
            k.samples.iter().map(|s| s.linear).collect::<Vec<_>>(),
        )
        .color(1),
    );
    let kink: Vec<f64> = k.samples.iter().map(|s| k_kink.k * s.delta).collect();
    fig.push(
        Series::line(
            format!(
                "kink-consistent fit over 0..{:.1} mm: k = {:.0} N/m",
                k_kink.delta_max * 1e3,
                k_kink.k
            ),
            d,
            kink,
        )
        .color(2)
        .dashed(),
    );
    fig
}

/// Item 10, right: the landscape and its quartic fit.
pub fn quartic_fit(ks: &KsFit, title: &str) -> Figure {
    let u: Vec<f64> = ks.samples.iter().map(|s| s.u * 1e3).collect();
    let mut fig = Figure::new(title, "pole displacement u (mm)", "energy U (mJ)");
    fig.push(
        Series::line(
            "landscape",
            u.clone(),
            ks.samples
                .iter()
                .map(|s| s.energy * 1e3)
                .collect::<Vec<_>>(),
        )
        .color(0)
        .width(2),
    );
    fig.push(
        Series::line(
            format!("quartic fit k_s = {:.1} N/m", ks.ks),
            u,
            ks.samples
                .iter()
                .map(|s| s.quartic * 1e3)
                .collect::<Vec<_>>(),
        )
        .color(1)
        .dashed(),
    );
    fig
}

/// Item 11: speed (or width) versus E_in/E_min, discrete markers against
/// the exact and small-c continuum lines, one colour per group.
pub fn kink_versus_energy(
    groups: &[(String, Vec<KinkPoint>, KinkModel, ExactGasCurve)],
    width: bool,
    title: &str,
) -> Figure {
    let y_label = if width {
        "kink width w (shells)"
    } else {
        "kink speed c (shells/s)"
    };
    let mut fig = Figure::new(title, "E_in / E_min", y_label);
    for (i, (label, pts, model, gas)) in groups.iter().enumerate() {
        let x: Vec<f64> = pts.iter().map(|p| p.E_in_J / p.E_min_J).collect();
        let y: Vec<f64> = pts
            .iter()
            .map(|p| if width { p.w_discrete } else { p.c_discrete }.unwrap_or(f64::NAN))
            .collect();
        // the speed only: its slope width is not the tanh-fit width the
        // markers are
        if !width && !gas.c.is_empty() {
            fig.push(
                Series::line(
                    format!("{label} exact gas"),
                    gas.e_ratio.clone(),
                    gas.c.clone(),
                )
                .color(i)
                .width(3),
            );
        }
        fig.push(Series::markers(format!("{label} discrete"), x.clone(), y).color(i));
        let xmax = x.iter().copied().fold(1.05, f64::max) * 1.02;
        let line_x: Vec<f64> = (0..=200)
            .map(|k| 1.0 + (xmax - 1.0) * k as f64 / 200.0)
            .collect();
        let e_min = model.e_min();
        let exact: Vec<f64> = line_x
            .iter()
            .map(|&r| {
                let c = model.speed(r * e_min).ok();
                if width {
                    c.and_then(|c| model.width(c).ok()).unwrap_or(f64::NAN)
                } else {
                    c.unwrap_or(f64::NAN)
                }
            })
            .collect();
        fig.push(Series::line(format!("{label} continuum"), line_x.clone(), exact).color(i));
        if !width {
            let small: Vec<f64> = line_x
                .iter()
                .map(|&r| model.speed_small_c(r * e_min).unwrap_or(f64::NAN))
                .map(|c| if c < 1.2 * model.c0() { c } else { f64::NAN })
                .collect();
            fig.push(
                Series::line(format!("{label} small-c"), line_x, small)
                    .color(i)
                    .dashed(),
            );
        }
    }
    fig
}

/// Item 13: discrete N_stop (markers) against the continuum N_stop (lines)
/// versus E_in/E_min, one colour per beta.
pub fn n_stop(groups: &[(f64, Vec<KinkPoint>, KinkModel)], title: &str) -> Figure {
    let mut fig = Figure::new(
        title,
        "E_in / E_min",
        "shells switched before the wave stops",
    );
    for (i, (beta, pts, model)) in groups.iter().enumerate() {
        let x: Vec<f64> = pts.iter().map(|p| p.E_in_J / p.E_min_J).collect();
        let y: Vec<f64> = pts
            .iter()
            .map(|p| p.reached as f64 - p.front_at_e_in)
            .collect();
        fig.push(Series::markers(format!("beta = {beta} kg/s discrete"), x.clone(), y).color(i));
        let xmax = x.iter().copied().fold(1.05, f64::max) * 1.02;
        let lx: Vec<f64> = (0..=200)
            .map(|k| 1.0 + (xmax - 1.0) * k as f64 / 200.0)
            .collect();
        let ly: Vec<f64> = lx
            .iter()
            .map(|&r| model.n_stop(r * model.e_min(), *beta).unwrap_or(f64::NAN))
            .collect();
        fig.push(Series::line(format!("beta = {beta} continuum"), lx, ly).color(i));
    }
    fig
}

/// Item 12: velocity versus position in the damped array of 10.
pub fn velocity_versus_position(runs: &[DampedRun], title: &str) -> Figure {
    let mut fig = Figure::new(
        title,
        "position (shells from the launch end)",
        "velocity (shells/s)",
    );
    for (i, r) in runs.iter().enumerate() {
        let label = format!("E_in = {:.2} E_min", r.E_in_J / r.E_min_J);
        let (x, y): (Vec<f64>, Vec<f64>) = r.discrete.iter().copied().unzip();
        fig.push(Series::markers(format!("{label} discrete"), x, y).color(i));
        let (x, y): (Vec<f64>, Vec<f64>) = r.continuum.iter().copied().unzip();
        fig.push(Series::line(format!("{label} continuum"), x, y).color(i));
    }
    fig
}
