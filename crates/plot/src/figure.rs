//! Line/marker figures: [`Series`], [`Figure`] and their drawing.

use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBColor};

use crate::axes::{Axes, AxesSpec, Frame, Metrics, Region};
use crate::canvas::{Ctx, DResult, Drawable, HAlign, TextSpec, VAlign};
use crate::geom::{self, BBox, Pt};
use crate::palette;
use crate::PlotError;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    /// Solid line.
    #[default]
    Line,
    /// Dashed line.
    Dashed,
    /// Markers only.
    Markers,
    /// Solid line with markers.
    LineMarkers,
}

/// One data series of a [`Figure`].
///
/// Non-finite points (NaN, ±inf; on a log axis also y <= 0) are gaps: they
/// break the line instead of failing.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry; `None` keeps the series out of the legend.
    pub label: Option<String>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub style: Style,
    /// Index into the fixed colour-blind-safe [`PALETTE`](crate::PALETTE);
    /// `None` = the series' position in the figure.
    pub color: Option<usize>,
    /// Line width in logical pixels (markers grow with it).
    pub width: u32,
}

fn label_opt(label: impl Into<String>) -> Option<String> {
    let l = label.into();
    if l.is_empty() {
        None
    } else {
        Some(l)
    }
}

impl Series {
    /// A solid line. An empty label means "not in the legend".
    pub fn line(label: impl Into<String>, x: impl Into<Vec<f64>>, y: impl Into<Vec<f64>>) -> Self {
        Series {
            label: label_opt(label),
            x: x.into(),
            y: y.into(),
            style: Style::Line,
            color: None,
            width: 2,
        }
    }

    /// Markers only. An empty label means "not in the legend".
    pub fn markers(
        label: impl Into<String>,
        x: impl Into<Vec<f64>>,
        y: impl Into<Vec<f64>>,
    ) -> Self {
        Series {
            style: Style::Markers,
            ..Series::line(label, x, y)
        }
    }

    /// Draw dashed.
    pub fn dashed(mut self) -> Self {
        self.style = Style::Dashed;
        self
    }

    /// Draw as line with markers.
    pub fn with_markers(mut self) -> Self {
        self.style = Style::LineMarkers;
        self
    }

    /// Set the drawing style.
    pub fn style(mut self, style: Style) -> Self {
        self.style = style;
        self
    }

    /// Use palette colour `i`.
    pub fn color(mut self, i: usize) -> Self {
        self.color = Some(i);
        self
    }

    /// Line width in logical pixels (at least 1).
    pub fn width(mut self, w: u32) -> Self {
        self.width = w.max(1);
        self
    }

    /// Name used in error messages.
    fn name(&self, index: usize) -> String {
        match &self.label {
            Some(l) => l.clone(),
            None => format!("#{index}"),
        }
    }
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Legend {
    /// No legend.
    None,
    UpperRight,
    LowerRight,
    UpperLeft,
    LowerLeft,
    /// The inside corner covering the least data (default).
    #[default]
    Best,
}

/// A 2-D line/marker figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Fixed x range; `None` = automatic (data range plus a small margin).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None` = automatic (from the data inside the x range).
    pub y_range: Option<(f64, f64)>,
    /// Logarithmic y axis (base 10).
    pub log_y: bool,
    /// Size in pixels (PNG) / user units (SVG).
    pub size: (u32, u32),
    pub legend: Legend,
    /// Horizontal reference lines at y, with optional label.
    pub hlines: Vec<(f64, Option<String>)>,
    /// Vertical reference lines at x, with optional label.
    pub vlines: Vec<(f64, Option<String>)>,
    /// Text under the plot (wrapped; may contain '\n').
    pub caption: Option<String>,
}

/// Axis-space (x, y) ranges of a plot.
pub(crate) type Ranges = ((f64, f64), (f64, f64));

/// Default figure size.
pub const DEFAULT_SIZE: (u32, u32) = (800, 560);

impl Figure {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Figure {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_range: None,
            y_range: None,
            log_y: false,
            size: DEFAULT_SIZE,
            legend: Legend::default(),
            hlines: Vec::new(),
            vlines: Vec::new(),
            caption: None,
        }
    }

    /// Adds a series.
    pub fn series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Adds a series (by `&mut`, for loops).
    pub fn push(&mut self, s: Series) -> &mut Self {
        self.series.push(s);
        self
    }

    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    pub fn log_y(mut self) -> Self {
        self.log_y = true;
        self
    }

    pub fn size(mut self, w: u32, h: u32) -> Self {
        self.size = (w, h);
        self
    }

    pub fn legend(mut self, l: Legend) -> Self {
        self.legend = l;
        self
    }

    /// Horizontal reference line; an empty label means none.
    pub fn hline(mut self, y: f64, label: impl Into<String>) -> Self {
        self.hlines.push((y, label_opt(label)));
        self
    }

    /// Vertical reference line; an empty label means none.
    pub fn vline(mut self, x: f64, label: impl Into<String>) -> Self {
        self.vlines.push((x, label_opt(label)));
        self
    }

    pub fn caption(mut self, text: impl Into<String>) -> Self {
        self.caption = label_opt(text);
        self
    }

    fn ty(&self, y: f64) -> Option<f64> {
        if !y.is_finite() {
            None
        } else if self.log_y {
            (y > 0.0).then(|| y.log10())
        } else {
            Some(y)
        }
    }

    /// Points of series `s` in axis space (None = gap).
    fn axis_points<'s>(&'s self, s: &'s Series) -> impl Iterator<Item = Option<Pt>> + 's {
        s.x.iter().zip(&s.y).map(move |(&x, &y)| {
            if x.is_finite() {
                self.ty(y).map(|y| (x, y))
            } else {
                None
            }
        })
    }

    /// Checks the figure and computes its axis-space ranges.
    pub(crate) fn validate(&self) -> Result<Ranges, PlotError> {
        check_size(&self.title, self.size)?;
        for (i, s) in self.series.iter().enumerate() {
            if s.x.len() != s.y.len() {
                return Err(PlotError::LengthMismatch {
                    title: self.title.clone(),
                    series: s.name(i),
                    x_len: s.x.len(),
                    y_len: s.y.len(),
                });
            }
        }
        let bad = |axis: &'static str, (lo, hi): (f64, f64), reason: &'static str| {
            PlotError::InvalidRange {
                title: self.title.clone(),
                axis,
                lo,
                hi,
                reason,
            }
        };
        if let Some(r) = self.x_range {
            if !(r.0.is_finite() && r.1.is_finite()) {
                return Err(bad("x", r, "bounds must be finite"));
            }
            if r.0 >= r.1 {
                return Err(bad("x", r, "lower bound must be below upper bound"));
            }
        }
        if let Some(r) = self.y_range {
            if !(r.0.is_finite() && r.1.is_finite()) {
                return Err(bad("y", r, "bounds must be finite"));
            }
            if r.0 >= r.1 {
                return Err(bad("y", r, "lower bound must be below upper bound"));
            }
            if self.log_y && r.0 <= 0.0 {
                return Err(bad("y", r, "a log axis needs positive bounds"));
            }
        }

        let mut xs = Extent::default();
        for s in &self.series {
            for (x, _) in self.axis_points(s).flatten() {
                xs.add(x);
            }
        }
        let have_data = !xs.is_empty();
        let frame_only = self.x_range.is_some() && self.y_range.is_some();
        if !have_data && !frame_only {
            let reason = if self.series.is_empty() {
                "it has no series"
            } else {
                "no series has a finite point"
            };
            return Err(PlotError::Empty {
                what: "figure",
                title: self.title.clone(),
                reason: reason.into(),
            });
        }
        for (x, _) in &self.vlines {
            if x.is_finite() {
                xs.add(*x);
            }
        }
        let xr = match self.x_range {
            Some(r) => r,
            None => xs.padded(0.02),
        };
        let mut ys = Extent::default();
        for s in &self.series {
            for (x, y) in self.axis_points(s).flatten() {
                if x >= xr.0 && x <= xr.1 {
                    ys.add(y);
                }
            }
        }
        for (y, _) in &self.hlines {
            if let Some(y) = self.ty(*y) {
                ys.add(y);
            }
        }
        let yr = match self.y_range {
            Some((lo, hi)) if self.log_y => (lo.log10(), hi.log10()),
            Some(r) => r,
            None if ys.is_empty() => (0.0, 1.0),
            None if self.log_y => ys.padded_log(0.05),
            None => ys.padded(0.05),
        };
        Ok((xr, yr))
    }

    /// Draws the figure into `region` of `ctx`.
    pub(crate) fn draw_in<DB: DrawingBackend>(&self, ctx: &Ctx<'_, DB>, region: Region) -> DResult {
        let (xr, yr) = match self.validate() {
            Ok(r) => r,
            Err(e) => return Err(crate::canvas::DrawErr(e.to_string())),
        };
        let m = Metrics::new(ctx.s, self.size.0 as f64, self.size.1 as f64);
        let u = m.u;

        // caption lines
        let mut caption_lines = Vec::new();
        let mut extra_bottom = 0.0;
        if let Some(c) = &self.caption {
            caption_lines = ctx.wrap(c, m.small, region.width() - 2.0 * m.pad)?;
            extra_bottom = caption_lines.len() as f64 * m.small * 1.2 + 8.0 * u;
        }

        let spec = AxesSpec {
            title: &self.title,
            x_label: &self.x_label,
            y_label: &self.y_label,
            x: xr,
            y: yr,
            y_log: self.log_y,
            y_custom: None,
            extra_right: 0.0,
            extra_bottom,
            grid: true,
        };
        let axes = Axes::layout(ctx, m, region, spec)?;
        let f = axes.frame;
        axes.draw_grid(ctx)?;
        self.draw_reflines(ctx, &f, &m, false)?;

        let mut drawn: Vec<Vec<Pt>> = Vec::new(); // pixel polylines, for legend placement
        let mut marks: Vec<Pt> = Vec::new();
        for (i, s) in self.series.iter().enumerate() {
            let ci = s.color.unwrap_or(i);
            let color = palette::palette(ci);
            let width = s.width.max(1) as f64 * u;
            if matches!(s.style, Style::Line | Style::Dashed | Style::LineMarkers) {
                for line in geom::clipped_polylines(self.axis_points(s), &f.bbox()) {
                    let full: Vec<Pt> = line.iter().map(|&p| f.map(p)).collect();
                    let mut px = full.clone();
                    geom::dedup_pixels(&mut px);
                    let px = geom::decimate_columns(&px);
                    if s.style == Style::Dashed {
                        let (on, off) = dash_pattern(s.width, u);
                        for d in geom::dashes(&px, on, off) {
                            ctx.polyline(&d, color.to_rgba(), width)?;
                        }
                    } else {
                        ctx.polyline(&px, color.to_rgba(), width)?;
                    }
                    // legend placement uses the full-resolution line, so PNG
                    // and SVG pick the same corner
                    drawn.push(full);
                }
            }
            if matches!(s.style, Style::Markers | Style::LineMarkers) {
                let r = marker_radius(s.width, u);
                let bb = f.bbox();
                for p in self.axis_points(s).flatten() {
                    if bb.contains(p) {
                        let (x, y) = f.map(p);
                        marker(ctx, ci, x, y, r, color)?;
                        marks.push((x, y));
                    }
                }
            }
        }

        // reference-line labels go above the data
        self.draw_reflines(ctx, &f, &m, true)?;
        axes.draw_frame(ctx)?;
        self.draw_legend(ctx, &f, &m, &drawn, &marks)?;

        let mut y = region.y1 - m.pad - caption_lines.len() as f64 * m.small * 1.2;
        for line in &caption_lines {
            ctx.text(
                line,
                region.x0 + m.pad,
                y,
                TextSpec::new(m.small).color(palette::REFLINE),
            )?;
            y += m.small * 1.2;
        }
        Ok(())
    }

    fn draw_reflines<DB: DrawingBackend>(
        &self,
        ctx: &Ctx<'_, DB>,
        f: &Frame,
        m: &Metrics,
        labels: bool,
    ) -> DResult {
        let u = m.u;
        let c = palette::REFLINE;
        let spec = TextSpec::new(m.small).color(c);
        let bg = palette::WHITE.mix(0.75);
        for (y, label) in &self.hlines {
            let Some(ay) = self.ty(*y) else { continue };
            if ay < f.y.0 || ay > f.y.1 {
                continue;
            }
            let py = f.my(ay);
            if !labels {
                for d in geom::dashes(&[(f.left, py), (f.right, py)], 6.0 * u, 4.0 * u) {
                    ctx.polyline(&d, c.to_rgba(), 1.2 * u)?;
                }
            } else if let Some(l) = label {
                // above the line, or below it when it hugs the top of the frame
                let (ty, v) = if py - f.top > m.small + 4.0 * u {
                    (py - 2.0 * u, VAlign::Bottom)
                } else {
                    (py + 2.0 * u, VAlign::Top)
                };
                ctx.text_on(l, f.right - 4.0 * u, ty, spec.align(HAlign::Right, v), bg)?;
            }
        }
        for (x, label) in &self.vlines {
            if !x.is_finite() || *x < f.x.0 || *x > f.x.1 {
                continue;
            }
            let px = f.mx(*x);
            if !labels {
                for d in geom::dashes(&[(px, f.top), (px, f.bottom)], 6.0 * u, 4.0 * u) {
                    ctx.polyline(&d, c.to_rgba(), 1.2 * u)?;
                }
            } else if let Some(l) = label {
                let w = ctx.text_width(l, m.small)?;
                // right of the line, or left of it near the right edge
                let (tx, h) = if px + 4.0 * u + w < f.right - 2.0 * u {
                    (px + 4.0 * u, HAlign::Left)
                } else {
                    (px - 4.0 * u, HAlign::Right)
                };
                ctx.text_on(l, tx, f.top + 4.0 * u, spec.align(h, VAlign::Top), bg)?;
            }
        }
        Ok(())
    }

    fn draw_legend<DB: DrawingBackend>(
        &self,
        ctx: &Ctx<'_, DB>,
        f: &Frame,
        m: &Metrics,
        drawn: &[Vec<Pt>],
        marks: &[Pt],
    ) -> DResult {
        if self.legend == Legend::None {
            return Ok(());
        }
        let entries: Vec<(usize, &Series, &str)> = self
            .series
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.label.as_deref().map(|l| (i, s, l)))
            .filter(|(_, _, l)| !l.is_empty())
            .collect();
        if entries.is_empty() {
            return Ok(());
        }
        let u = m.u;
        let row = m.legend * 1.35;
        let sample = 30.0 * u;
        let inner = 7.0 * u;
        let mut tw: f64 = 0.0;
        for (_, _, l) in &entries {
            tw = tw.max(ctx.text_width(l, m.legend)?);
        }
        let w = inner * 2.0 + sample + 6.0 * u + tw;
        let h = inner * 2.0 + row * entries.len() as f64 - (row - m.legend);
        let inset = 8.0 * u;
        let corner = |l: Legend| -> BBox {
            let (x0, y0) = match l {
                Legend::UpperLeft => (f.left + inset, f.top + inset),
                Legend::LowerLeft => (f.left + inset, f.bottom - inset - h),
                Legend::LowerRight => (f.right - inset - w, f.bottom - inset - h),
                _ => (f.right - inset - w, f.top + inset),
            };
            BBox {
                x0,
                x1: x0 + w,
                y0,
                y1: y0 + h,
            }
        };
        let pos = if self.legend == Legend::Best {
            best_corner(&corner, drawn, marks, 4.0 * u)
        } else {
            self.legend
        };
        let b = corner(pos);
        ctx.fill_rect(b.x0, b.y0, b.x1, b.y1, palette::WHITE.mix(0.88))?;
        ctx.stroke_rect(b.x0, b.y0, b.x1, b.y1, RGBColor(0xaa, 0xaa, 0xaa), u)?;
        for (k, (i, s, l)) in entries.iter().enumerate() {
            let cy = b.y0 + inner + row * k as f64 + 0.5 * m.legend;
            let ci = s.color.unwrap_or(*i);
            let color = palette::palette(ci);
            let (sx0, sx1) = (b.x0 + inner, b.x0 + inner + sample);
            let width = s.width.max(1) as f64 * u;
            match s.style {
                Style::Line | Style::LineMarkers => {
                    ctx.polyline(&[(sx0, cy), (sx1, cy)], color.to_rgba(), width)?;
                }
                Style::Dashed => {
                    let (on, off) = dash_pattern(s.width, u);
                    let (on, off) = (on.min(sample * 0.4), off.min(sample * 0.2));
                    for d in geom::dashes(&[(sx0, cy), (sx1, cy)], on, off) {
                        ctx.polyline(&d, color.to_rgba(), width)?;
                    }
                }
                Style::Markers => {}
            }
            if matches!(s.style, Style::Markers | Style::LineMarkers) {
                marker(
                    ctx,
                    ci,
                    0.5 * (sx0 + sx1),
                    cy,
                    marker_radius(s.width, u),
                    color,
                )?;
            }
            ctx.text(
                l,
                sx1 + 6.0 * u,
                cy,
                TextSpec::new(m.legend).align(HAlign::Left, VAlign::Center),
            )?;
        }
        Ok(())
    }
}

impl Drawable for Figure {
    fn size(&self) -> (u32, u32) {
        self.size
    }
    fn draw<DB: DrawingBackend>(&self, ctx: &Ctx<'_, DB>) -> DResult {
        let (w, h) = ctx.size();
        self.draw_in(
            ctx,
            Region {
                x0: 0.0,
                y0: 0.0,
                x1: w,
                y1: h,
            },
        )
    }
}

/// Picks the corner whose legend box covers the fewest drawn pixels.
fn best_corner(
    corner: &dyn Fn(Legend) -> BBox,
    drawn: &[Vec<Pt>],
    marks: &[Pt],
    step: f64,
) -> Legend {
    let order = [
        Legend::UpperRight,
        Legend::UpperLeft,
        Legend::LowerRight,
        Legend::LowerLeft,
    ];
    let boxes: Vec<BBox> = order.iter().map(|&l| corner(l)).collect();
    let mut counts = [0usize; 4];
    let mut count = |p: Pt| {
        for (c, b) in counts.iter_mut().zip(&boxes) {
            if b.contains(p) {
                *c += 1;
            }
        }
    };
    for line in drawn {
        for w in line.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
            let n = (len / step).ceil().clamp(1.0, 10_000.0) as usize;
            for k in 0..n {
                let t = k as f64 / n as f64;
                count((a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t));
            }
        }
        if let Some(&p) = line.last() {
            count(p);
        }
    }
    for &p in marks {
        // markers weigh more than a few line samples
        for _ in 0..3 {
            count(p);
        }
    }
    let mut best = 0;
    for k in 1..4 {
        if counts[k] < counts[best] {
            best = k;
        }
    }
    order[best]
}

fn dash_pattern(width: u32, u: f64) -> (f64, f64) {
    let w = width.max(1) as f64;
    ((4.0 + 2.0 * w) * u, (2.0 + 1.5 * w) * u)
}

fn marker_radius(width: u32, u: f64) -> f64 {
    (2.0 + width.max(1) as f64) * u
}

/// Marker shape by palette index: circle, square, triangle up, diamond, triangle down.
pub(crate) fn marker<DB: DrawingBackend>(
    ctx: &Ctx<'_, DB>,
    ci: usize,
    x: f64,
    y: f64,
    r: f64,
    color: RGBColor,
) -> DResult {
    let c = color.to_rgba();
    match ci % 5 {
        0 => ctx.circle(x, y, r, c),
        1 => {
            let a = r * 0.9;
            ctx.polygon(
                &[
                    (x - a, y - a),
                    (x + a, y - a),
                    (x + a, y + a),
                    (x - a, y + a),
                ],
                c,
            )
        }
        2 => ctx.polygon(
            &[
                (x, y - 1.2 * r),
                (x + 1.05 * r, y + 0.7 * r),
                (x - 1.05 * r, y + 0.7 * r),
            ],
            c,
        ),
        3 => {
            let a = r * 1.25;
            ctx.polygon(&[(x, y - a), (x + a, y), (x, y + a), (x - a, y)], c)
        }
        _ => ctx.polygon(
            &[
                (x, y + 1.2 * r),
                (x + 1.05 * r, y - 0.7 * r),
                (x - 1.05 * r, y - 0.7 * r),
            ],
            c,
        ),
    }
}

pub(crate) fn check_size(title: &str, size: (u32, u32)) -> Result<(), PlotError> {
    if size.0 < 50 || size.1 < 50 || size.0 > 20_000 || size.1 > 20_000 {
        return Err(PlotError::InvalidData {
            title: title.to_string(),
            reason: format!(
                "size {}x{} is outside 50..=20000 pixels per side",
                size.0, size.1
            ),
        });
    }
    Ok(())
}

/// Running min/max.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Extent {
    lo: f64,
    hi: f64,
}

impl Default for Extent {
    fn default() -> Self {
        Extent {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
}

impl Extent {
    pub fn add(&mut self, v: f64) {
        if v.is_finite() {
            self.lo = self.lo.min(v);
            self.hi = self.hi.max(v);
        }
    }
    pub fn is_empty(&self) -> bool {
        self.lo > self.hi
    }
    /// Range with a relative margin; a single value gets a sensible width.
    pub fn padded(&self, frac: f64) -> (f64, f64) {
        if self.is_empty() {
            return (0.0, 1.0);
        }
        let span = self.hi - self.lo;
        if span <= 0.0 || span < 1e-12 * self.lo.abs().max(self.hi.abs()) {
            let d = if self.lo == 0.0 {
                1.0
            } else {
                0.1 * self.lo.abs()
            };
            return (self.lo - d, self.hi + d);
        }
        let span = if span.is_finite() { span } else { f64::MAX };
        let lo = self.lo - frac * span;
        let hi = self.hi + frac * span;
        if lo.is_finite() && hi.is_finite() {
            (lo, hi)
        } else {
            (self.lo, self.hi)
        }
    }
    /// Like `padded` for log10 values: a single value gets ±0.5 decade.
    pub fn padded_log(&self, frac: f64) -> (f64, f64) {
        if self.is_empty() {
            return (0.0, 1.0);
        }
        if self.hi - self.lo < 1e-9 {
            return (self.lo - 0.5, self.hi + 0.5);
        }
        self.padded(frac)
    }
    pub fn range(&self) -> Option<(f64, f64)> {
        (!self.is_empty()).then_some((self.lo, self.hi))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn auto_range_ignores_non_finite() {
        let f = Figure::new("t", "x", "y").series(Series::line(
            "a",
            vec![0.0, 1.0, f64::NAN, 2.0],
            vec![1.0, f64::INFINITY, 5.0, 3.0],
        ));
        let (xr, yr) = f.validate().unwrap();
        assert!(xr.0 < 0.0 && xr.1 > 2.0 && xr.1 < 2.1);
        assert!(yr.0 < 1.0 && yr.1 > 3.0 && yr.1 < 3.2, "{yr:?}");
    }

    #[test]
    fn constant_series_gets_a_range() {
        let f = Figure::new("t", "x", "y").series(Series::line("a", [1.0, 2.0], [4.0, 4.0]));
        let (_, yr) = f.validate().unwrap();
        assert!(yr.0 < 4.0 && yr.1 > 4.0);
        let f = Figure::new("t", "x", "y").series(Series::line("a", [1.0, 1.0], [0.0, 0.0]));
        let (xr, yr) = f.validate().unwrap();
        assert!(xr.0 < 1.0 && xr.1 > 1.0 && yr.0 < 0.0 && yr.1 > 0.0);
    }

    #[test]
    fn y_auto_range_respects_x_range() {
        let f = Figure::new("t", "x", "y")
            .series(Series::line("a", [0.0, 1.0, 2.0], [0.0, 1.0, 100.0]))
            .x_range(0.0, 1.5);
        let (_, yr) = f.validate().unwrap();
        assert!(yr.1 < 2.0, "{yr:?}");
    }

    #[test]
    fn log_range_skips_non_positive() {
        let f = Figure::new("t", "x", "y")
            .series(Series::line("a", [0.0, 1.0, 2.0], [0.0, 1e-3, 10.0]))
            .log_y();
        let (_, yr) = f.validate().unwrap();
        assert!(yr.0 < -3.0 && yr.0 > -3.5 && yr.1 > 1.0, "{yr:?}");
    }

    #[test]
    fn bad_ranges_are_rejected() {
        let base = Figure::new("t", "x", "y").series(Series::line("a", [0.0, 1.0], [1.0, 2.0]));
        assert!(matches!(
            base.clone().x_range(1.0, 1.0).validate(),
            Err(PlotError::InvalidRange { axis: "x", .. })
        ));
        assert!(matches!(
            base.clone().y_range(0.0, f64::NAN).validate(),
            Err(PlotError::InvalidRange { axis: "y", .. })
        ));
        assert!(matches!(
            base.log_y().y_range(-1.0, 1.0).validate(),
            Err(PlotError::InvalidRange { axis: "y", .. })
        ));
    }

    #[test]
    fn unlabelled_series_named_by_index() {
        let f = Figure::new("t", "x", "y")
            .series(Series::line("ok", [0.0], [0.0]))
            .series(Series::line("", [0.0, 1.0], [0.0]));
        match f.validate() {
            Err(PlotError::LengthMismatch { series, .. }) => assert_eq!(series, "#1"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn legend_avoids_data() {
        let bx = |x0: f64, y0: f64| BBox {
            x0,
            x1: x0 + 10.0,
            y0,
            y1: y0 + 10.0,
        };
        let corner = |l: Legend| match l {
            Legend::UpperRight => bx(90.0, 0.0),
            Legend::UpperLeft => bx(0.0, 0.0),
            Legend::LowerRight => bx(90.0, 90.0),
            _ => bx(0.0, 90.0),
        };
        // a line along the top edge: a lower corner must be chosen
        let drawn = vec![vec![(0.0, 5.0), (100.0, 5.0)]];
        let l = best_corner(&corner, &drawn, &[], 2.0);
        assert!(matches!(l, Legend::LowerRight | Legend::LowerLeft));
        // and a rising diagonal from lower left to upper right
        let drawn = vec![vec![(0.0, 100.0), (100.0, 0.0)]];
        let l = best_corner(&corner, &drawn, &[], 2.0);
        assert!(matches!(l, Legend::UpperLeft | Legend::LowerRight));
    }
}
