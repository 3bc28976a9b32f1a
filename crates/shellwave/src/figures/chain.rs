//! Figures of array simulations (spec section 6, items 8 and 9), drawn
//! from [`chain::ChainResult`] records only.

use chain::{ChainResult, Direction};
use plot::{Figure, Series, Trace, Waterfall};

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
        let (x, y): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
        fig.push(Series::line(label.clone(), x, y).with_markers().color(i));
    }
    fig
}
