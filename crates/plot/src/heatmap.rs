//! Heat maps on a (possibly non-uniform) grid of cell centres, with a colour
//! bar, blank missing cells and hatched "shade" cells.

use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBColor};

use crate::axes::{Axes, AxesSpec, Metrics, Region};
use crate::canvas::{Ctx, DResult, Drawable, HAlign, TextSpec, VAlign};
use crate::figure::Extent;
use crate::geom::{self, BBox};
use crate::palette;
use crate::ticks;
use crate::PlotError;

/// A heat map: `z[iy][ix]` is the value of the cell centred at `(x[ix], y[iy])`.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Cell centres along x, strictly increasing.
    pub x: Vec<f64>,
    /// Cell centres along y, strictly increasing.
    pub y: Vec<f64>,
    /// `z[iy][ix]`; `None` (or a non-finite value) = missing, drawn blank.
    pub z: Vec<Vec<Option<f64>>>,
    /// `shade[iy][ix]`: cells drawn hatched (e.g. a monostable region).
    /// Empty = no shading; otherwise the same shape as `z`.
    pub shade: Vec<Vec<bool>>,
    /// Legend text for the shaded cells.
    pub shade_label: Option<String>,
    pub colorbar_label: String,
}

/// Default heat-map size.
pub const HEATMAP_SIZE: (u32, u32) = (820, 600);

impl Heatmap {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x: impl Into<Vec<f64>>,
        y: impl Into<Vec<f64>>,
        z: Vec<Vec<Option<f64>>>,
    ) -> Self {
        Heatmap {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x: x.into(),
            y: y.into(),
            z,
            shade: Vec::new(),
            shade_label: None,
            colorbar_label: String::new(),
        }
    }

    /// Sets the hatched cells and their legend text (empty = no legend entry).
    pub fn shade(mut self, mask: Vec<Vec<bool>>, label: impl Into<String>) -> Self {
        self.shade = mask;
        let l = label.into();
        self.shade_label = (!l.is_empty()).then_some(l);
        self
    }

    pub fn colorbar_label(mut self, label: impl Into<String>) -> Self {
        self.colorbar_label = label.into();
        self
    }

    fn value(&self, ix: usize, iy: usize) -> Option<f64> {
        self.z[iy][ix].filter(|v| v.is_finite())
    }

    fn shaded(&self, ix: usize, iy: usize) -> bool {
        !self.shade.is_empty() && self.shade[iy][ix]
    }

    pub(crate) fn validate(&self) -> Result<(), PlotError> {
        let bad = |reason: String| PlotError::InvalidData {
            title: self.title.clone(),
            reason,
        };
        if self.x.is_empty() || self.y.is_empty() {
            return Err(PlotError::Empty {
                what: "heatmap",
                title: self.title.clone(),
                reason: format!("it has {} x and {} y cells", self.x.len(), self.y.len()),
            });
        }
        for (name, v) in [("x", &self.x), ("y", &self.y)] {
            if v.iter().any(|c| !c.is_finite()) {
                return Err(bad(format!("{name} cell centres must be finite")));
            }
            if v.windows(2).any(|w| w[1] <= w[0]) {
                return Err(bad(format!(
                    "{name} cell centres must be strictly increasing"
                )));
            }
        }
        if self.z.len() != self.y.len() {
            return Err(bad(format!(
                "z has {} rows but y has {} cells",
                self.z.len(),
                self.y.len()
            )));
        }
        if let Some((iy, row)) = self
            .z
            .iter()
            .enumerate()
            .find(|(_, r)| r.len() != self.x.len())
        {
            return Err(bad(format!(
                "z row {iy} has {} values but x has {} cells",
                row.len(),
                self.x.len()
            )));
        }
        if !self.shade.is_empty() {
            if self.shade.len() != self.y.len() {
                return Err(bad(format!(
                    "shade has {} rows but y has {} cells",
                    self.shade.len(),
                    self.y.len()
                )));
            }
            if let Some((iy, row)) = self
                .shade
                .iter()
                .enumerate()
                .find(|(_, r)| r.len() != self.x.len())
            {
                return Err(bad(format!(
                    "shade row {iy} has {} values but x has {} cells",
                    row.len(),
                    self.x.len()
                )));
            }
        }
        Ok(())
    }

    /// Colour range of the finite values.
    fn z_range(&self) -> (f64, f64) {
        let mut e = Extent::default();
        for row in &self.z {
            for v in row.iter().flatten() {
                e.add(*v);
            }
        }
        match e.range() {
            Some((lo, hi)) if hi > lo => (lo, hi),
            Some(_) => e.padded(0.0),
            None => (0.0, 1.0),
        }
    }

    pub(crate) fn draw_sized<DB: DrawingBackend>(
        &self,
        ctx: &Ctx<'_, DB>,
        size: (u32, u32),
    ) -> DResult {
        self.validate()
            .map_err(|e| crate::canvas::DrawErr(e.to_string()))?;
        let m = Metrics::new(ctx.s, size.0 as f64, size.1 as f64);
        let u = m.u;
        let (w, h) = ctx.size();
        let region = Region {
            x0: 0.0,
            y0: 0.0,
            x1: w,
            y1: h,
        };
        let xe = edges(&self.x);
        let ye = edges(&self.y);
        let zr = self.z_range();
        let zt = ticks::linear(zr.0, zr.1, 6);
        let mut zw: f64 = 0.0;
        for l in &zt.labels {
            zw = zw.max(ctx.text_width(l, m.tick)?);
        }
        let (bar_gap, bar_w) = (16.0 * u, 18.0 * u);
        let mut extra_right = bar_gap + bar_w + m.tick_len + 4.0 * u + zw;
        if !self.colorbar_label.is_empty() {
            extra_right += 8.0 * u + m.label;
        }
        let any_shade = self.shade.iter().flatten().any(|&b| b);
        let shade_legend = any_shade && self.shade_label.is_some();
        let extra_bottom = if shade_legend {
            m.legend * 1.4 + 4.0 * u
        } else {
            0.0
        };
        let spec = AxesSpec {
            title: &self.title,
            x_label: &self.x_label,
            y_label: &self.y_label,
            x: (xe[0], xe[xe.len() - 1]),
            y: (ye[0], ye[ye.len() - 1]),
            y_log: false,
            y_custom: None,
            extra_right,
            extra_bottom,
            grid: false,
        };
        let axes = Axes::layout(ctx, m, region, spec)?;
        let f = axes.frame;
        let px: Vec<f64> = xe.iter().map(|&v| f.mx(v).round()).collect();
        let py: Vec<f64> = ye.iter().map(|&v| f.my(v).round()).collect();
        let hatch = HatchStyle {
            spacing: 7.0 * u,
            width: u,
            color: RGBColor(0x40, 0x40, 0x40),
        };
        // SVG viewers anti-alias each rectangle's edges, which lets the
        // background show through between abutting cells ("conflation"):
        // cells overlap their upper/right neighbour by one output pixel.
        let ov = match ctx.flavor {
            crate::canvas::Flavor::Svg => ctx.s,
            crate::canvas::Flavor::Bitmap => 0.0,
        };
        let (nx, ny) = (self.x.len(), self.y.len());
        for iy in 0..self.y.len() {
            for ix in 0..self.x.len() {
                let (x0, x1) = (px[ix], px[ix + 1]);
                let (y0, y1) = (py[iy + 1], py[iy]);
                let color = self
                    .value(ix, iy)
                    .map(|v| palette::viridis((v - zr.0) / (zr.1 - zr.0)));
                let shaded = self.shaded(ix, iy);
                // shading is blended by hand so the cells stay opaque (no
                // double blending where cells overlap)
                let color = match (color, shaded) {
                    (c, true) => Some(blend(c.unwrap_or(palette::WHITE), SHADE, SHADE_ALPHA)),
                    (c, false) => c,
                };
                if let Some(c) = color {
                    let ox = if ix + 1 < nx { ov } else { 0.0 };
                    let oy = if iy + 1 < ny { ov } else { 0.0 };
                    ctx.fill_rect(x0, y0 - oy, x1 + ox, y1, c.to_rgba())?;
                }
            }
        }
        // hatching of the union of shaded cells, as long continuous lines
        // (per-cell pieces would leave anti-aliasing seams at cell borders)
        let mut cells = Vec::new();
        for iy in 0..self.y.len() {
            for ix in 0..self.x.len() {
                if self.shaded(ix, iy) {
                    cells.push(BBox {
                        x0: px[ix],
                        x1: px[ix + 1],
                        y0: py[iy + 1],
                        y1: py[iy],
                    });
                }
            }
        }
        hatch_cells(ctx, &cells, &hatch)?;
        axes.draw_frame(ctx)?;

        // colour bar
        let bx0 = f.right + bar_gap;
        let bx1 = bx0 + bar_w;
        let step = ctx.s.max(1.0);
        let mut y = f.top;
        while y < f.bottom {
            let t = (f.bottom - (y + 0.5 * step)) / (f.bottom - f.top);
            let y1 = (y + step + ov).min(f.bottom);
            ctx.fill_rect(bx0, y, bx1, y1, palette::viridis(t).to_rgba())?;
            y += step;
        }
        ctx.stroke_rect(bx0, f.top, bx1, f.bottom, palette::AXIS, u)?;
        let tick = TextSpec::new(m.tick).align(HAlign::Left, VAlign::Center);
        for (&z, l) in zt.major.iter().zip(&zt.labels) {
            let y = f.bottom - (z - zr.0) / (zr.1 - zr.0) * (f.bottom - f.top);
            ctx.polyline(
                &[(bx1, y), (bx1 + m.tick_len, y)],
                palette::AXIS.to_rgba(),
                u,
            )?;
            ctx.text(l, bx1 + m.tick_len + 4.0 * u, y, tick)?;
        }
        if !self.colorbar_label.is_empty() {
            let size = ctx.fit_size(&self.colorbar_label, m.label, f.bottom - f.top, 0.6)?;
            ctx.text(
                &self.colorbar_label,
                bx1 + m.tick_len + 4.0 * u + zw + 8.0 * u,
                0.5 * (f.top + f.bottom),
                TextSpec::new(size)
                    .align(HAlign::Center, VAlign::Top)
                    .vertical(),
            )?;
        }

        if shade_legend {
            if let Some(label) = &self.shade_label {
                let sw = m.legend * 1.1;
                let y0 = h - m.pad - sw;
                let x0 = f.left;
                let c = blend(palette::WHITE, SHADE, SHADE_ALPHA);
                ctx.fill_rect(x0, y0, x0 + sw, y0 + sw, c.to_rgba())?;
                hatch_rect(ctx, x0, y0, x0 + sw, y0 + sw, &hatch)?;
                ctx.stroke_rect(x0, y0, x0 + sw, y0 + sw, palette::AXIS, u)?;
                ctx.text(
                    label,
                    x0 + sw + 6.0 * u,
                    y0 + 0.5 * sw,
                    TextSpec::new(m.legend).align(HAlign::Left, VAlign::Center),
                )?;
            }
        }
        Ok(())
    }
}

const SHADE: RGBColor = RGBColor(0x90, 0x90, 0x90);
const SHADE_ALPHA: f64 = 0.45;

/// `a` covered by `b` with opacity `alpha`.
fn blend(a: RGBColor, b: RGBColor, alpha: f64) -> RGBColor {
    let m = |p: u8, q: u8| (p as f64 * (1.0 - alpha) + q as f64 * alpha).round() as u8;
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

struct HatchStyle {
    spacing: f64,
    width: f64,
    color: RGBColor,
}

/// Diagonal hatching (lines x + y = const, aligned across cells) of a rectangle.
fn hatch_rect<DB: DrawingBackend>(
    ctx: &Ctx<'_, DB>,
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    st: &HatchStyle,
) -> DResult {
    hatch_cells(ctx, &[BBox { x0, x1, y0, y1 }], st)
}

/// Diagonal hatching of a union of rectangles; pieces of one hatch line in
/// touching rectangles are joined into one segment.
fn hatch_cells<DB: DrawingBackend>(ctx: &Ctx<'_, DB>, cells: &[BBox], st: &HatchStyle) -> DResult {
    if cells.is_empty() {
        return Ok(());
    }
    let lo = cells
        .iter()
        .map(|b| b.x0 + b.y0)
        .fold(f64::INFINITY, f64::min);
    let hi = cells
        .iter()
        .map(|b| b.x1 + b.y1)
        .fold(f64::NEG_INFINITY, f64::max);
    let (k0, k1) = (
        (lo / st.spacing).floor() as i64,
        (hi / st.spacing).ceil() as i64,
    );
    let mut pieces: Vec<(f64, f64, f64, f64)> = Vec::new();
    for k in k0..=k1 {
        let c = k as f64 * st.spacing;
        pieces.clear();
        for b in cells {
            if c < b.x0 + b.y0 || c > b.x1 + b.y1 {
                continue;
            }
            let p = (b.x0 - 1.0, c - (b.x0 - 1.0));
            let q = (b.x1 + 1.0, c - (b.x1 + 1.0));
            if let Some((a, e, _, _)) = geom::clip_segment(p, q, b) {
                if e.0 - a.0 > 1e-9 {
                    pieces.push((a.0, a.1, e.0, e.1));
                }
            }
        }
        pieces.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut cur: Option<(f64, f64, f64, f64)> = None;
        for &pc in &pieces {
            cur = match cur {
                Some(cu) if pc.0 <= cu.2 + 1e-6 => Some((
                    cu.0,
                    cu.1,
                    pc.2.max(cu.2),
                    if pc.2 > cu.2 { pc.3 } else { cu.3 },
                )),
                Some(cu) => {
                    ctx.polyline(&[(cu.0, cu.1), (cu.2, cu.3)], st.color.to_rgba(), st.width)?;
                    Some(pc)
                }
                None => Some(pc),
            };
        }
        if let Some(cu) = cur {
            ctx.polyline(&[(cu.0, cu.1), (cu.2, cu.3)], st.color.to_rgba(), st.width)?;
        }
    }
    Ok(())
}

/// Cell edges from centres: midpoints, ends extended by half a cell.
pub(crate) fn edges(c: &[f64]) -> Vec<f64> {
    match c.len() {
        0 => vec![0.0, 1.0],
        1 => {
            let d = if c[0] == 0.0 { 0.5 } else { 0.5 * c[0].abs() };
            vec![c[0] - d, c[0] + d]
        }
        n => {
            let mut e = Vec::with_capacity(n + 1);
            e.push(c[0] - 0.5 * (c[1] - c[0]));
            for w in c.windows(2) {
                e.push(0.5 * (w[0] + w[1]));
            }
            e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
            e
        }
    }
}

pub(crate) struct SizedHeatmap<'a>(pub &'a Heatmap, pub (u32, u32));

impl Drawable for SizedHeatmap<'_> {
    fn size(&self) -> (u32, u32) {
        self.1
    }
    fn draw<DB: DrawingBackend>(&self, ctx: &Ctx<'_, DB>) -> DResult {
        self.0.draw_sized(ctx, self.1)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn edges_of_uniform_and_single() {
        assert_eq!(edges(&[0.0, 1.0, 2.0]), vec![-0.5, 0.5, 1.5, 2.5]);
        assert_eq!(edges(&[2.0]), vec![1.0, 3.0]);
        assert_eq!(edges(&[0.0]), vec![-0.5, 0.5]);
    }

    #[test]
    fn shape_errors() {
        let h = Heatmap::new("h", "x", "y", [0.0, 1.0], [0.0], vec![vec![Some(1.0)]]);
        assert!(matches!(h.validate(), Err(PlotError::InvalidData { .. })));
        let h = Heatmap::new("h", "x", "y", [1.0, 0.0], [0.0], vec![vec![None, None]]);
        assert!(matches!(h.validate(), Err(PlotError::InvalidData { .. })));
        let h = Heatmap::new("h", "x", "y", [0.0, 1.0], [0.0], vec![vec![None, None]])
            .shade(vec![vec![true]], "m");
        assert!(matches!(h.validate(), Err(PlotError::InvalidData { .. })));
    }
}
