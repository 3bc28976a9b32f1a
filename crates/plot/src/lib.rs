//! Plotting primitives for shellwave figures.
//!
//! Figures are built from plain data (plots never compute physics) and every
//! figure is written twice, as `stem.png` and `stem.svg`.
//!
//! Text uses DejaVu Sans, embedded in the binary (`assets/fonts/`), so PNGs
//! render identically on machines without any system fonts. The font is
//! registered once with plotters' `ab_glyph` support under the family
//! `sans-serif` ([`ensure_font`]); PNG text is rasterised from the same bytes
//! with `ab_glyph` directly, because plotters 0.3.7's own ab_glyph renderer
//! drops each glyph's left side bearing (uneven letter spacing). The SVG names
//! the `sans-serif` family and lets the viewer pick its font.
//!
//! PNGs are drawn at 2x and box-filtered down (anti-aliased lines), with
//! lines rasterised by hand (round joins, no holes on dense data); SVG
//! coordinates are written at 4x under a viewBox for sub-pixel precision.
//!
//! * [`Figure`] + [`Series`]: lines, dashed lines, markers; reference lines,
//!   log y axis, legend, caption — [`render`], [`render_grid`].
//! * [`Waterfall`] + [`Trace`]: stacked histories — [`render_waterfall`].
//! * [`Heatmap`]: cell maps with colour bar and hatched regions — [`render_heatmap`].
//!
//! ```no_run
//! use plot::{Figure, Series, render};
//! let t: Vec<f64> = (0..100).map(|i| i as f64 * 0.1).collect();
//! let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
//! let fig = Figure::new("Pole displacement", "time t (ms)", "w (mm)")
//!     .series(Series::line("shell 3", t.clone(), y))
//!     .hline(0.0, "rest");
//! let files = render(&fig, std::path::Path::new("out/pole"))?;
//! assert_eq!(files.len(), 2);
//! # Ok::<(), plot::PlotError>(())
//! ```

mod axes;
mod canvas;
mod error;
mod figure;
mod geom;
mod grid;
mod heatmap;
mod palette;
mod ticks;
mod waterfall;

use std::path::{Path, PathBuf};

pub use canvas::{ensure_font, FONT_BYTES, FONT_FAMILY};
pub use error::PlotError;
pub use figure::{Figure, Legend, Series, Style, DEFAULT_SIZE};
pub use heatmap::{Heatmap, HEATMAP_SIZE};
pub use palette::{palette, viridis, PALETTE};
pub use waterfall::{Trace, Waterfall};

/// Writes `fig` to `stem.png` and `stem.svg` (parent folders are created)
/// and returns both paths, PNG first.
///
/// The stem's own extension is kept: `out/fig.v2` gives `out/fig.v2.png`.
pub fn render(fig: &Figure, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    fig.validate()?;
    canvas::write_outputs(fig, stem)
}

/// Writes several figures as panels of one image, `cols` per row, with an
/// optional overall title. Each panel is as large as the largest figure size.
pub fn render_grid(
    figs: &[Figure],
    cols: usize,
    title: Option<&str>,
    stem: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let grid = grid::Grid::new(figs, cols, title)?;
    canvas::write_outputs(&grid, stem)
}

/// Writes a waterfall plot at its automatic size ([`Waterfall::auto_size`]).
pub fn render_waterfall(wf: &Waterfall, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    render_waterfall_sized(wf, wf.auto_size(), stem)
}

/// Writes a waterfall plot at a given size in pixels.
pub fn render_waterfall_sized(
    wf: &Waterfall,
    size: (u32, u32),
    stem: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    figure::check_size(&wf.title, size)?;
    wf.validate()?;
    canvas::write_outputs(&waterfall::SizedWaterfall(wf, size), stem)
}

/// Writes a heat map at the default size [`HEATMAP_SIZE`].
pub fn render_heatmap(hm: &Heatmap, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    render_heatmap_sized(hm, HEATMAP_SIZE, stem)
}

/// Writes a heat map at a given size in pixels.
pub fn render_heatmap_sized(
    hm: &Heatmap,
    size: (u32, u32),
    stem: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    figure::check_size(&hm.title, size)?;
    hm.validate()?;
    canvas::write_outputs(&heatmap::SizedHeatmap(hm, size), stem)
}
