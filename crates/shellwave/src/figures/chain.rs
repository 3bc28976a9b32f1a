//! Figures of array simulations (spec section 6, items 8, 9 and 14),
//! drawn from [`chain::ChainResult`] records only.

use std::path::Path;

use anyhow::Result;
use chain::{ChainResult, Direction};
use plot::{Figure, Series, Trace, Waterfall};

use super::Made;

/// Shells whose landscape differs from the most common one (e.g. a tunable
/// shell in an array of double shells), 0-based.
pub fn special_shells(r: &ChainResult) -> Vec<usize> {
    let mut count = vec![0usize; r.landscapes.len()];
    for &i in &r.landscape_of_shell {
        count[i] += 1;
    }
    let common = (0..count.len()).max_by_key(|&i| count[i]).unwrap_or(0);
    (0..r.n)
        .filter(|&j| r.landscape_of_shell[j] != common)
        .collect()
}

/// Pole-displacement history of every shell, `u_j(t)/H`, stacked like the
/// published waterfalls. `highlight`: 0-based shells to mark.
pub fn waterfall(r: &ChainResult, title: &str, highlight: &[usize]) -> Option<Waterfall> {
    let s = r.series.as_ref()?;
    let traces = (0..r.n)
        .map(|j| Trace {
            label: format!("{}", j + 1),
            t: s.t.clone(),
            y: s.u[j].iter().map(|u| u / r.half_travel_m[j]).collect(),
            highlight: highlight.contains(&j),
        })
        .collect();
    Some(Waterfall {
        title: title.to_string(),
        x_label: "time (s)".into(),
        y_label: "shell (u/H, offset by shell)".into(),
        traces,
        offset: 2.5,
    })
}

/// Wave velocity between neighbouring shells versus shell index, one series
/// per run. The velocity between shells j and j+1 is plotted at j + 1/2 and
/// the index counts from the launch end.
pub fn velocity(runs: &[(String, &ChainResult)], title: &str) -> Figure {
    let mut fig = Figure::new(
        title,
        "shell index from the launch end",
        "velocity (shells/s)",
    );
    for (i, (label, r)) in runs.iter().enumerate() {
        let n = r.n;
        let mut x = Vec::new();
        let mut y = Vec::new();
        for (k, v) in r.velocity_shells_per_s.iter().enumerate() {
            let from_launch = match r.direction {
                Direction::Forward => k as f64 + 1.5,
                Direction::Backward => (n - 1 - k) as f64 + 0.5,
            };
            x.push(from_launch);
            y.push(v.unwrap_or(f64::NAN));
        }
        let mut pts: Vec<(f64, f64)> = x.into_iter().zip(y).collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        // a run with no measured velocity says so in the legend
        let label = if pts.iter().all(|p| !p.1.is_finite()) {
            format!("{label} (no wave)")
        } else {
            label.clone()
        };
        let (x, y): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
        fig.push(Series::line(label, x, y).with_markers().color(i));
    }
    fig
}

/// Item 14: pole-displacement histories of the 12 + 1 array with a charged
/// tunable shell between shells 6 and 7 (its polarity facing the wave),
/// launched from either end, against the 12-shell array without it; on the
/// default landscape and on the analytic stand-in `builtin:paper-standin`.
/// The tunable shell is marked. The caption and the numbers say how far
/// each wave travels.
pub fn fig14(out: &Path) -> Result<Made> {
    let names = [
        "tunable-12p1-forward",
        "tunable-12p1-backward",
        "n12-forward",
        "n12-backward",
    ];
    let mut made = Made::default();
    let mut travel = Vec::new();
    for (landscape, tag) in [
        (None, "default"),
        (Some("builtin:paper-standin"), "standin"),
    ] {
        let results = super::run_scenarios_on(&names, landscape, out)?;
        for (name, r) in names.iter().zip(&results) {
            let title = format!(
                "{name} on {}: u_j(t)/H{}",
                landscape.unwrap_or("builtin:default"),
                super::stand_in_note(r)
            );
            if let Some(w) = waterfall(r, &title, &special_shells(r)) {
                made.draw_waterfall(&w, &out.join(format!("fig14-{name}-{tag}")))?;
            }
            made.number(
                &format!("{name}@{tag}_reached_in_order"),
                r.arrived_in_order,
            );
            made.number(&format!("{name}@{tag}_switched"), r.switched);
            travel.push(format!(
                "{name} ({tag}): {} of {} reached in order, {} switched",
                r.arrived_in_order, r.n, r.switched
            ));
        }
    }
    made.captions.push(format!(
        "How far each wave travels (tanh drive f = 43.4 1/s, beta = 2.5 kg/s; the tunable \
         shell is the FE builtin:tunable-charged, 20 ml in cavity 2, on both arrays, its \
         polarity facing the wave): {}.",
        travel.join("; ")
    ));
    Ok(made)
}
