//! Drawing a harmonic mode (issue 19): an axisymmetric state with a
//! non-axisymmetric mode `(a cos, b cos, c sin)(n theta)` added, as the
//! meridian section through theta = 0 and pi, a 3D wireframe of the shell,
//! and the mode's amplitudes along the meridian's boundary.

use anyhow::Result;
use plot::{render_grid, Figure, Legend, Series};
use shell::harmonics::HarmonicMode;
use shell::{Mesh, State};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The boundary of the meridian section as closed node loops (each edge of
/// a Q9 element that no other element shares, three nodes per edge).
pub fn boundary_loops(mesh: &Mesh) -> Vec<Vec<usize>> {
    const EDGES: [[usize; 3]; 4] = [[0, 1, 2], [2, 5, 8], [8, 7, 6], [6, 3, 0]];
    let mut count: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    let mut edges: Vec<[usize; 3]> = Vec::new();
    for conn in &mesh.elements {
        for e in EDGES {
            let g = [conn[e[0]], conn[e[1]], conn[e[2]]];
            let key = (g[0].min(g[2]), g[0].max(g[2]));
            *count.entry(key).or_default() += 1;
            edges.push(g);
        }
    }
    let mut free: Vec<[usize; 3]> = edges
        .into_iter()
        .filter(|g| count.get(&(g[0].min(g[2]), g[0].max(g[2]))) == Some(&1))
        .collect();
    let mut loops = Vec::new();
    while let Some(first) = free.pop() {
        let mut lp = vec![first[0], first[1], first[2]];
        loop {
            let end = lp[lp.len() - 1];
            if end == lp[0] {
                break;
            }
            let Some(k) = free.iter().position(|g| g[0] == end || g[2] == end) else {
                break;
            };
            let g = free.swap_remove(k);
            if g[0] == end {
                lp.extend([g[1], g[2]]);
            } else {
                lp.extend([g[1], g[0]]);
            }
        }
        loops.push(lp);
    }
    loops
}

/// Writes `stem.png|svg`: the mode `mode` on `state` over `mesh`, drawn
/// with its largest displacement `scale` times the largest radius.
pub fn draw_harmonic_mode(
    mesh: &Mesh,
    state: &State,
    mode: &HarmonicMode,
    title: &str,
    scale: f64,
    stem: &Path,
) -> Result<Vec<PathBuf>> {
    let n = mode.n as f64;
    let pos: Vec<[f64; 2]> = mesh
        .nodes
        .iter()
        .zip(&state.displacement)
        .map(|(x, u)| [x[0] + u[0], x[1] + u[1]])
        .collect();
    let r_max = pos.iter().map(|p| p[0]).fold(0.0_f64, f64::max);
    let eps = scale * r_max;
    let loops = boundary_loops(mesh);
    let mm = 1e3;
    // (1) the meridian section: theta = 0 (x > 0) and theta = pi (x < 0)
    let mut section =
        Figure::new("Meridian section (theta = 0 and pi)", "x (mm)", "z (mm)").legend(Legend::Best);
    let sign_pi = if mode.n.is_multiple_of(2) { 1.0 } else { -1.0 };
    let with_breaks = |f: &dyn Fn(usize) -> (f64, f64)| -> (Vec<f64>, Vec<f64>) {
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for lp in &loops {
            for &node in lp {
                let (x, y) = f(node);
                xs.push(x);
                ys.push(y);
            }
            xs.push(f64::NAN);
            ys.push(f64::NAN);
        }
        (xs, ys)
    };
    for (label, amp, color) in [("axisymmetric state", 0.0, 6), ("with the mode", eps, 1)] {
        let (mut x0, mut y0) = with_breaks(&|k| {
            let s = &mode.shape[k];
            ((pos[k][0] + amp * s[0]) * mm, (pos[k][1] + amp * s[1]) * mm)
        });
        let (x1, y1) = with_breaks(&|k| {
            let s = &mode.shape[k];
            (
                -(pos[k][0] + amp * sign_pi * s[0]) * mm,
                (pos[k][1] + amp * sign_pi * s[1]) * mm,
            )
        });
        x0.extend(x1);
        y0.extend(y1);
        let series = Series::line(label, x0, y0).color(color);
        section.push(if amp == 0.0 { series.dashed() } else { series });
    }
    // (2) a 3D wireframe: 16 meridians and parallels revolved
    let (az, el) = (35f64.to_radians(), 25f64.to_radians());
    let project = |r: f64, z: f64, th: f64, s: &[f64; 3]| -> (f64, f64) {
        let (c, sn) = ((n * th).cos(), (n * th).sin());
        let rr = r + eps * s[0] * c;
        let ut = eps * s[2] * sn;
        let x = rr * th.cos() - ut * th.sin();
        let y = rr * th.sin() + ut * th.cos();
        let z = z + eps * s[1] * c;
        let u = x * az.cos() + y * az.sin();
        let v = -x * az.sin() + y * az.cos();
        (v * mm, (z * el.cos() + u * el.sin()) * mm)
    };
    let mut wire = Figure::new("3D view (mode exaggerated)", "", "").legend(Legend::None);
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for k in 0..16 {
        let th = 2.0 * std::f64::consts::PI * k as f64 / 16.0;
        for lp in &loops {
            for &node in lp {
                let (x, y) = project(pos[node][0], pos[node][1], th, &mode.shape[node]);
                xs.push(x);
                ys.push(y);
            }
            xs.push(f64::NAN);
            ys.push(f64::NAN);
        }
    }
    wire.push(Series::line("meridians", xs, ys).color(0));
    // parallels through every eighth boundary node
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for lp in &loops {
        for &node in lp.iter().step_by(8) {
            for k in 0..=72 {
                let th = 2.0 * std::f64::consts::PI * k as f64 / 72.0;
                let (x, y) = project(pos[node][0], pos[node][1], th, &mode.shape[node]);
                xs.push(x);
                ys.push(y);
            }
            xs.push(f64::NAN);
            ys.push(f64::NAN);
        }
    }
    wire.push(Series::line("parallels", xs, ys).color(5));
    // (3) the amplitudes along the longest boundary loop
    let longest = loops
        .iter()
        .max_by_key(|l| l.len())
        .cloned()
        .unwrap_or_default();
    let mut s_along = Vec::with_capacity(longest.len());
    let mut acc = 0.0;
    for (i, &node) in longest.iter().enumerate() {
        if i > 0 {
            let p = pos[longest[i - 1]];
            acc += ((pos[node][0] - p[0]).powi(2) + (pos[node][1] - p[1]).powi(2)).sqrt();
        }
        s_along.push(acc * mm);
    }
    // the mode as stored is unit in the solver's scaled norm: draw it
    // with its largest displacement component 1, as the axis says
    let peak = mode
        .shape
        .iter()
        .flatten()
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let mut amps = Figure::new(
        "Mode amplitudes along the boundary",
        "arc length along the section's boundary (mm)",
        "amplitude (largest = 1)",
    );
    for (c, label) in [
        "a: u_r cos n theta",
        "b: u_z cos n theta",
        "c: u_theta sin n theta",
    ]
    .iter()
    .enumerate()
    {
        amps.push(
            Series::line(
                *label,
                s_along.clone(),
                longest
                    .iter()
                    .map(|&k| mode.shape[k][c] / peak)
                    .collect::<Vec<_>>(),
            )
            .color(c),
        );
    }
    Ok(render_grid(&[section, wire, amps], 3, Some(title), stem)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_block_of_elements_has_one_boundary_loop() {
        // 2 x 1 Q9 elements on a 5 x 3 node grid
        let nodes: Vec<[f64; 2]> = (0..3)
            .flat_map(|j| (0..5).map(move |i| [i as f64, j as f64]))
            .collect();
        let el = |i0: usize| -> [usize; 9] { std::array::from_fn(|a| (a / 3) * 5 + i0 + a % 3) };
        let mesh = Mesh {
            nodes,
            elements: vec![el(0), el(2)],
            node_sets: Default::default(),
            curves: Default::default(),
            element_reference: None,
        };
        let loops = boundary_loops(&mesh);
        assert_eq!(loops.len(), 1);
        // 12 boundary nodes, the loop closed on its first
        assert_eq!(loops[0].len(), 13);
        assert_eq!(loops[0][0], loops[0][12]);
    }
}
