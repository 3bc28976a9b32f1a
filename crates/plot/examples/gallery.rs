//! Writes one figure of each kind into the folder given as first argument
//! (default `out/gallery`):
//!
//! ```text
//! cargo run -p plot --example gallery -- /tmp/gallery
//! ```

use std::f64::consts::PI;
use std::path::PathBuf;

use plot::{
    render, render_grid, render_heatmap, render_waterfall, Figure, Heatmap, Legend, Series, Trace,
    Waterfall,
};

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "out/gallery".to_string()),
    );

    // 1. lines, dashed, markers, gaps, reference lines, caption
    let x = linspace(0.0, 10.0, 400);
    let y1: Vec<f64> = x
        .iter()
        .map(|&t| (t * 1.3).sin() * (-0.1 * t).exp())
        .collect();
    let y2: Vec<f64> = x
        .iter()
        .map(|&t| {
            if (4.0..4.6).contains(&t) {
                f64::NAN
            } else {
                0.6 * (t * 0.7).cos()
            }
        })
        .collect();
    let xm = linspace(0.5, 9.5, 12);
    let ym: Vec<f64> = xm.iter().map(|&t| 0.8 - 0.12 * t).collect();
    let fig = Figure::new(
        "Transition front: pole displacement of shell 7",
        "time t (ms)",
        "pole displacement w (mm)",
    )
    .series(Series::line("simulation, v = 1.2 m/s", x.clone(), y1))
    .series(Series::line("reduced model (gap at t = 4.3)", x.clone(), y2).dashed())
    .series(Series::markers("experiment", xm.clone(), ym).with_markers().width(1))
    .hline(0.0, "rest position")
    .vline(2.5, "impact ends")
    .caption("Parameters: h = 0.3 mm, R = 12 mm, k = 40 N/m, damping c = 0.02. Dashed line breaks where the data contain NaN.");
    render(&fig, &dir.join("lines"))?;

    // 2. log axis
    let n: Vec<f64> = (1..=40).map(|i| i as f64).collect();
    let e1: Vec<f64> = n.iter().map(|&k| 0.5 * (-0.35 * k).exp()).collect();
    let e2: Vec<f64> = n.iter().map(|&k| 2.0 / (k * k)).collect();
    let log_fig = Figure::new("Energy per shell", "shell index k", "energy E (mJ)")
        .series(Series::line("exponential decay", n.clone(), e1).with_markers())
        .series(Series::line("power law 2/k²", n.clone(), e2))
        .hline(1e-4, "threshold")
        .log_y()
        .legend(Legend::UpperRight);
    render(&log_fig, &dir.join("log"))?;

    // 3. grid
    let v: Vec<f64> = linspace(0.0, 2.0, 50);
    let panels = vec![
        Figure::new("(a) front speed", "drive amplitude (mm)", "speed (m/s)").series(Series::line(
            "",
            v.clone(),
            v.iter().map(|a| 1.0 + a.sqrt()).collect::<Vec<_>>(),
        )),
        Figure::new("(b) front width", "drive amplitude (mm)", "width (cells)").series(
            Series::markers(
                "",
                v.clone(),
                v.iter().map(|a| 3.0 + a * a).collect::<Vec<_>>(),
            )
            .color(1),
        ),
        Figure::new("(c) energy", "drive amplitude (mm)", "E (J)")
            .series(
                Series::line(
                    "",
                    v.clone(),
                    v.iter()
                        .map(|a| 1e-3 * (1.0 + 50.0 * a * a))
                        .collect::<Vec<_>>(),
                )
                .color(2),
            )
            .log_y(),
        Figure::new("(d) delay", "drive amplitude (mm)", "delay (ms)")
            .series(
                Series::line(
                    "model",
                    v.clone(),
                    v.iter().map(|a| 5.0 / (1.0 + a)).collect::<Vec<_>>(),
                )
                .color(3),
            )
            .series(
                Series::line(
                    "fit",
                    v.clone(),
                    v.iter().map(|a| 5.0 - 1.5 * a).collect::<Vec<_>>(),
                )
                .color(4)
                .dashed(),
            ),
    ];
    render_grid(
        &panels,
        2,
        Some("Parameter sweep over drive amplitude"),
        &dir.join("grid"),
    )?;

    // 4. waterfall
    let t = linspace(0.0, 20.0, 600);
    let mut wf = Waterfall::new(
        "Pole displacement histories",
        "time t (ms)",
        "pole displacement (mm)",
        1.5,
    );
    for k in 0..16 {
        let t0 = 1.0 + k as f64 * 1.1;
        let y: Vec<f64> = t
            .iter()
            .map(|&tt| {
                let s = 1.0 / (1.0 + (-(tt - t0) * 3.0).exp());
                -1.2 * s + 0.15 * (3.0 * (tt - t0)).sin() * (-(tt - t0).abs()).exp()
            })
            .collect();
        let mut tr = Trace::new(format!("shell {}", k + 1), t.clone(), y);
        if k == 9 {
            tr = tr.highlight();
        }
        wf.push(tr);
    }
    render_waterfall(&wf, &dir.join("waterfall"))?;

    // 5. heatmap
    let xs = linspace(0.1, 2.0, 40);
    let ys = linspace(0.0, 1.0, 30);
    let mut z = Vec::new();
    let mut shade = Vec::new();
    for &yy in &ys {
        let mut row = Vec::new();
        let mut srow = Vec::new();
        for &xx in &xs {
            let mono = xx < 0.5 + 0.4 * yy;
            let v = (2.0 * PI * yy).sin() * xx + xx * xx;
            row.push(if (1.2..1.4).contains(&xx) && (0.4..0.6).contains(&yy) {
                None
            } else {
                Some(v)
            });
            srow.push(mono);
        }
        z.push(row);
        shade.push(srow);
    }
    let hm = Heatmap::new(
        "Front speed over the (h/R, damping) plane",
        "shell thickness h/R (%)",
        "damping ratio ζ",
        xs,
        ys,
        z,
    )
    .shade(shade, "monostable: no transition wave")
    .colorbar_label("front speed (m/s)");
    render_heatmap(&hm, &dir.join("heatmap"))?;

    println!("wrote gallery to {}", dir.display());
    Ok(())
}
