//! Maps of single shells over a grid of geometries (spec section 6, items 2
//! and 6), drawn from [`MapRecord`]s only (`shellwave map` writes them to
//! `map.csv`; a figure command can read them back with
//! [`crate::sweep::read_records`]).
//!
//! * `map_release`: `U_r/(mu R H T)` of the bistable shells;
//! * `map_barrier`: `U_b/(mu R H T)` of the bistable shells;
//! * `map_bistability`: bistable / monostable / invalid geometry / failed,
//!   with the self-intersection limit `T = R^2/(6H)`.
//!
//! In the heat maps monostable cells are hatched grey (the plot crate's
//! shaded cells) and cells without a value (self-intersecting geometry,
//! failed analysis) are blank; the bistability map tells these apart.

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use plot::{Figure, Heatmap, Legend, Series};
use serde::{Deserialize, Serialize};

use crate::commands::map::{MapKind, MapRecord, MapStatus};

/// Units of the map axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapAxes {
    /// H/R and T/R.
    Ratio,
    /// H and T in mm.
    Millimetres,
}

impl MapAxes {
    fn x(self, r: &MapRecord) -> f64 {
        match self {
            Self::Ratio => r.h_over_r,
            Self::Millimetres => r.h_m * 1e3,
        }
    }
    fn y(self, r: &MapRecord) -> f64 {
        match self {
            Self::Ratio => r.t_over_r,
            Self::Millimetres => r.t_m * 1e3,
        }
    }
    fn labels(self, kind: MapKind) -> (&'static str, &'static str) {
        match (self, kind) {
            (Self::Ratio, MapKind::Single) => ("dome height H/R", "wall thickness T/R"),
            (Self::Ratio, MapKind::Double) => ("dome height H/R", "total thickness T_total/R"),
            (Self::Millimetres, MapKind::Single) => ("dome height H (mm)", "wall thickness T (mm)"),
            (Self::Millimetres, MapKind::Double) => {
                ("dome height H (mm)", "total thickness T_total (mm)")
            }
        }
    }
    /// The self-intersection limit `T = R^2/(6H)` at `x`, in axis units.
    fn limit(self, x: f64, r_m: f64) -> f64 {
        match self {
            Self::Ratio => 1.0 / (6.0 * x),
            Self::Millimetres => (r_m * 1e3).powi(2) / (6.0 * x),
        }
    }
}

/// Sorted distinct values (equal within a relative 1e-9).
fn distinct(mut v: Vec<f64>) -> Vec<f64> {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    let mut out: Vec<f64> = Vec::with_capacity(v.len());
    for x in v {
        match out.last() {
            Some(&l) if same(l, x) => {}
            _ => out.push(x),
        }
    }
    out
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-300)
}

/// The records on their grid: `cells[iy][ix]`.
struct Grid<'a> {
    x: Vec<f64>,
    y: Vec<f64>,
    cells: Vec<Vec<Option<&'a MapRecord>>>,
}

impl<'a> Grid<'a> {
    fn new(records: &'a [MapRecord], axes: MapAxes) -> Result<Self> {
        if records.is_empty() {
            bail!("no map records to draw");
        }
        let x = distinct(records.iter().map(|r| axes.x(r)).collect());
        let y = distinct(records.iter().map(|r| axes.y(r)).collect());
        if x.is_empty() || y.is_empty() {
            bail!("the map records have no finite coordinates");
        }
        let mut cells = vec![vec![None; x.len()]; y.len()];
        for r in records {
            let ix = x.iter().position(|&v| same(v, axes.x(r)));
            let iy = y.iter().position(|&v| same(v, axes.y(r)));
            if let (Some(ix), Some(iy)) = (ix, iy) {
                cells[iy][ix] = Some(r);
            }
        }
        Ok(Self { x, y, cells })
    }

    fn z(&self, f: impl Fn(&MapRecord) -> Option<f64>) -> Vec<Vec<Option<f64>>> {
        self.cells
            .iter()
            .map(|row| {
                row.iter()
                    .map(|c| c.and_then(|r| f(r).filter(|v| v.is_finite())))
                    .collect()
            })
            .collect()
    }

    fn monostable(&self) -> Vec<Vec<bool>> {
        self.cells
            .iter()
            .map(|row| {
                row.iter()
                    .map(|c| c.is_some_and(|r| r.monostable()))
                    .collect()
            })
            .collect()
    }

    /// Cell edges at the ends of an axis (half a cell beyond the centres).
    fn span(c: &[f64]) -> (f64, f64) {
        match c {
            [] => (0.0, 1.0),
            [v] => {
                let d = if *v == 0.0 { 0.5 } else { 0.5 * v.abs() };
                (v - d, v + d)
            }
            [a, b, ..] => {
                let n = c.len();
                (a - 0.5 * (b - a), c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]))
            }
        }
    }
}

const SHADE_LABEL: &str = "hatched: monostable; blank: self-intersecting geometry (T >= R^2/(6H)) \
     or failed; axisymmetric paths (shellwave map --harmonics 12 checks them)";

/// Draws `map_release`, `map_barrier` and `map_bistability` (PNG + SVG)
/// into `out`; `note` (settings) is added to the titles. Returns the files.
pub fn draw_maps(
    records: &[MapRecord],
    axes: MapAxes,
    kind: MapKind,
    note: &str,
    out: &Path,
) -> Result<Vec<PathBuf>> {
    let what = kind.label();
    let grid = Grid::new(records, axes)?;
    let (xl, yl) = axes.labels(kind);
    let mut files = Vec::new();
    let release = Heatmap::new(
        format!("Energy release U_r/(mu R H T), {what} ({note})"),
        xl,
        yl,
        grid.x.clone(),
        grid.y.clone(),
        grid.z(|r| r.u_r_norm),
    )
    .shade(grid.monostable(), SHADE_LABEL)
    .colorbar_label("U_r / (mu R H T)");
    files.extend(plot::render_heatmap(&release, &out.join("map_release"))?);
    let barrier = Heatmap::new(
        format!("Energy barrier U_b/(mu R H T), {what} ({note})"),
        xl,
        yl,
        grid.x.clone(),
        grid.y.clone(),
        grid.z(|r| r.u_b_norm),
    )
    .shade(grid.monostable(), SHADE_LABEL)
    .colorbar_label("U_b / (mu R H T)");
    files.extend(plot::render_heatmap(&barrier, &out.join("map_barrier"))?);
    files.extend(plot::render(
        &bistability(records, axes, kind, &grid, note),
        &out.join("map_bistability"),
    )?);
    if records.iter().any(|r| r.bifurcation_before_snap.is_some()) {
        // where a non-axisymmetric bifurcation precedes the axisymmetric
        // snap: its pressure against the deflation limit's (1: at the limit)
        let before: Vec<Vec<bool>> = grid
            .cells
            .iter()
            .map(|row| {
                row.iter()
                    .map(|c| c.is_some_and(|r| r.bifurcation_before_snap == Some(true)))
                    .collect()
            })
            .collect();
        let harmonics = Heatmap::new(
            format!(
                "Non-axisymmetric bifurcation on the volume path: p at its onset / p_d,min, \
                 {what} ({note})"
            ),
            xl,
            yl,
            grid.x.clone(),
            grid.y.clone(),
            grid.z(|r| match (r.harmonic_p_pa, r.p_min_pa) {
                (Some(p), Some(pm)) if pm != 0.0 => Some(p / pm),
                _ => None,
            }),
        )
        .shade(
            before,
            "hatched: a non-axisymmetric bifurcation precedes the axisymmetric snap; blank: \
             none found, not checked or failed",
        )
        .colorbar_label("p_onset / p_d,min");
        files.extend(plot::render_heatmap(
            &harmonics,
            &out.join("map_harmonics"),
        )?);
    }
    Ok(files)
}

/// Selects the records of one category.
type Pick = fn(&MapRecord) -> bool;

/// The categorical map: one marker colour per outcome, and the
/// self-intersection limit.
fn bistability(
    records: &[MapRecord],
    axes: MapAxes,
    kind: MapKind,
    grid: &Grid<'_>,
    note: &str,
) -> Figure {
    let (xl, yl) = axes.labels(kind);
    let (x0, x1) = Grid::span(&grid.x);
    let (y0, y1) = Grid::span(&grid.y);
    // room above the grid for the legend
    let y_top = y1 + 0.4 * (y1 - y0);
    let mut fig = Figure::new(format!("Bistability of {} ({note})", kind.label()), xl, yl)
        .x_range(x0, x1)
        .y_range(y0, y_top)
        .legend(Legend::UpperLeft);
    let cats: [(&str, usize, Pick); 4] = [
        ("bistable", 0, MapRecord::is_bistable),
        ("monostable", 1, MapRecord::monostable),
        ("self-intersecting geometry", 6, |r| {
            r.status == MapStatus::InvalidGeometry
        }),
        ("failed", 4, |r| r.status == MapStatus::Failed),
    ];
    let mut counts = Vec::new();
    for (label, colour, pick) in cats {
        let sel: Vec<&MapRecord> = records.iter().filter(|r| pick(r)).collect();
        counts.push(format!("{} {label}", sel.len()));
        if sel.is_empty() {
            continue;
        }
        fig.push(
            Series::markers(
                label,
                sel.iter().map(|r| axes.x(r)).collect::<Vec<_>>(),
                sel.iter().map(|r| axes.y(r)).collect::<Vec<_>>(),
            )
            .color(colour)
            .width(4),
        );
    }
    // T = R^2/(6H): the offset band self-intersects above this curve
    if let Some(r_m) = records.first().map(|r| r.r_m) {
        let n = 200;
        let xs: Vec<f64> = (0..=n)
            .map(|i| x0 + (x1 - x0) * i as f64 / n as f64)
            .filter(|&x| x > 0.0)
            .collect();
        let f = kind.thickness_factor();
        let ys: Vec<f64> = xs.iter().map(|&x| f * axes.limit(x, r_m)).collect();
        let label = match kind {
            MapKind::Single => "T = R^2/(6H) (self-intersection)",
            MapKind::Double => "T_total = 2 R^2/(6H) (self-intersection)",
        };
        fig.push(Series::line(label, xs, ys).color(6).dashed());
    }
    fig.caption(format!(
        "{} of {} points.",
        counts.join(", "),
        records.len()
    ))
}
