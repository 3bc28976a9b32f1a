//! Layout and drawing of a rectangular axes frame: title, tick marks, tick
//! labels, axis labels and grid lines. Shared by every plot kind.

use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBColor};

use crate::canvas::{Ctx, DResult, HAlign, TextSpec, VAlign};
use crate::geom::BBox;
use crate::palette;
use crate::ticks::{self, Ticks};

/// Rectangle in device pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Region {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Region {
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }
}

/// Font sizes and spacings in device pixels for one plot.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Metrics {
    /// One logical pixel, in device pixels, including the size-dependent scale.
    pub u: f64,
    pub title: f64,
    pub label: f64,
    pub tick: f64,
    pub legend: f64,
    pub small: f64,
    pub pad: f64,
    pub tick_len: f64,
}

impl Metrics {
    /// `s` = device pixels per logical pixel; `(w, h)` = logical size of the plot.
    /// Text grows gently for figures larger than 800x560.
    pub fn new(s: f64, w: f64, h: f64) -> Self {
        let f = ((w * h) / (800.0 * 560.0)).sqrt().clamp(0.85, 2.5);
        let u = s * f;
        Metrics {
            u,
            title: 19.0 * u,
            label: 15.5 * u,
            tick: 13.0 * u,
            legend: 13.0 * u,
            small: 12.0 * u,
            pad: 10.0 * u,
            tick_len: 5.0 * u,
        }
    }
}

/// Mapping from axis space (value, or log10 value) to pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    pub left: f64,
    pub right: f64,
    pub top: f64,
    pub bottom: f64,
    pub x: (f64, f64),
    pub y: (f64, f64),
}

impl Frame {
    pub fn mx(&self, v: f64) -> f64 {
        self.left + (v - self.x.0) / (self.x.1 - self.x.0) * (self.right - self.left)
    }
    pub fn my(&self, v: f64) -> f64 {
        self.bottom - (v - self.y.0) / (self.y.1 - self.y.0) * (self.bottom - self.top)
    }
    pub fn map(&self, p: (f64, f64)) -> (f64, f64) {
        (self.mx(p.0), self.my(p.1))
    }
    /// The visible range in axis space.
    pub fn bbox(&self) -> BBox {
        BBox {
            x0: self.x.0,
            x1: self.x.1,
            y0: self.y.0,
            y1: self.y.1,
        }
    }
}

/// What to lay out.
pub(crate) struct AxesSpec<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    /// Axis-space ranges (log10 for a log axis); lo < hi.
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub y_log: bool,
    /// Replaces numeric y ticks (position, label, colour), e.g. waterfall trace names.
    pub y_custom: Option<Vec<(f64, String, RGBColor)>>,
    /// Pixels kept free right of the plot (colour bar, scale bar).
    pub extra_right: f64,
    /// Pixels kept free below the x label (caption, shade legend).
    pub extra_bottom: f64,
    pub grid: bool,
}

/// A laid-out axes frame.
pub(crate) struct Axes<'a> {
    pub spec: AxesSpec<'a>,
    pub region: Region,
    pub m: Metrics,
    pub frame: Frame,
    pub title_size: f64,
    pub title_y: f64,
    x_ticks: Ticks,
    y_ticks: Vec<(f64, String, RGBColor)>,
    y_minor: Vec<f64>,
}

impl<'a> Axes<'a> {
    pub fn layout<DB: DrawingBackend>(
        ctx: &Ctx<'_, DB>,
        m: Metrics,
        region: Region,
        spec: AxesSpec<'a>,
    ) -> DResult<Self> {
        let u = m.u;
        let pad = m.pad;
        let title_y = region.y0 + pad;
        let mut top = title_y;
        let mut title_size = 0.0;
        if !spec.title.is_empty() {
            title_size = ctx.fit_size(spec.title, m.title, region.width() - 2.0 * pad, 0.6)?;
            top += title_size + 8.0 * u;
        }
        top += 0.5 * m.tick; // the top y tick label sticks out above the frame

        let mut bottom = region.y1 - pad - spec.extra_bottom;
        if !spec.x_label.is_empty() {
            bottom -= m.label + 6.0 * u;
        }
        bottom -= m.tick + m.tick_len + 4.0 * u;
        if bottom - top < 20.0 * u {
            bottom = top + 20.0 * u;
        }
        let plot_h = bottom - top;

        let (y_ticks, y_minor) = match &spec.y_custom {
            Some(c) => (c.clone(), Vec::new()),
            None => {
                let target = ((plot_h / (42.0 * u)) as usize).clamp(2, 10);
                let t = if spec.y_log {
                    ticks::log10(spec.y.0, spec.y.1, target)
                } else {
                    ticks::linear(spec.y.0, spec.y.1, target)
                };
                let major = t
                    .major
                    .iter()
                    .zip(t.labels)
                    .map(|(&p, l)| (p, l, palette::TEXT))
                    .collect();
                (major, t.minor)
            }
        };
        let mut y_w: f64 = 0.0;
        for (_, l, _) in &y_ticks {
            y_w = y_w.max(ctx.text_width(l, m.tick)?);
        }

        let mut left = region.x0 + pad;
        if !spec.y_label.is_empty() {
            left += m.label + 8.0 * u;
        }
        left += y_w + m.tick_len + 5.0 * u;
        let mut right = region.x1 - pad - spec.extra_right;
        if right - left < 20.0 * u {
            right = left + 20.0 * u;
        }
        let plot_w = right - left;
        let span = spec.x.1 - spec.x.0;

        let mut target = ((plot_w / (80.0 * u)) as usize).clamp(2, 10);
        let (x_ticks, last_w) = loop {
            let t = ticks::linear(spec.x.0, spec.x.1, target);
            let mut w: f64 = 0.0;
            for l in &t.labels {
                w = w.max(ctx.text_width(l, m.tick)?);
            }
            let step = if t.major.len() >= 2 {
                t.major[1] - t.major[0]
            } else {
                span
            };
            let spacing = step / span * plot_w;
            if spacing >= w + 14.0 * u || target <= 2 {
                let last_w = match t.labels.last() {
                    Some(l) => ctx.text_width(l, m.tick)?,
                    None => 0.0,
                };
                break (t, last_w);
            }
            target -= 1;
        };
        // keep the last x tick label inside the region
        if let Some(&last) = x_ticks.major.last() {
            let px = left + (last - spec.x.0) / span * plot_w;
            let limit = region.x1 - 0.5 * pad - spec.extra_right;
            let over = px + 0.5 * last_w - limit;
            if over > 0.0 {
                right -= over;
            }
        }

        let frame = Frame {
            left,
            right,
            top,
            bottom,
            x: spec.x,
            y: spec.y,
        };
        Ok(Axes {
            spec,
            region,
            m,
            frame,
            title_size,
            title_y,
            x_ticks,
            y_ticks,
            y_minor,
        })
    }

    /// Grid lines (drawn before the data).
    pub fn draw_grid<DB: DrawingBackend>(&self, ctx: &Ctx<'_, DB>) -> DResult {
        if !self.spec.grid {
            return Ok(());
        }
        let f = &self.frame;
        let w = self.m.u;
        for &p in &self.y_minor {
            let y = f.my(p);
            ctx.polyline(
                &[(f.left, y), (f.right, y)],
                palette::GRID_MINOR.to_rgba(),
                w,
            )?;
        }
        for &p in &self.x_ticks.major {
            let x = f.mx(p);
            ctx.polyline(&[(x, f.top), (x, f.bottom)], palette::GRID.to_rgba(), w)?;
        }
        for (p, _, _) in &self.y_ticks {
            let y = f.my(*p);
            ctx.polyline(&[(f.left, y), (f.right, y)], palette::GRID.to_rgba(), w)?;
        }
        Ok(())
    }

    /// Frame, ticks, labels and title (drawn after the data).
    pub fn draw_frame<DB: DrawingBackend>(&self, ctx: &Ctx<'_, DB>) -> DResult {
        let f = &self.frame;
        let m = &self.m;
        let u = m.u;
        let axis = palette::AXIS.to_rgba();
        ctx.stroke_rect(f.left, f.top, f.right, f.bottom, palette::AXIS, u)?;

        let tick = TextSpec::new(m.tick);
        for (&p, l) in self.x_ticks.major.iter().zip(&self.x_ticks.labels) {
            let x = f.mx(p);
            ctx.polyline(&[(x, f.bottom), (x, f.bottom + m.tick_len)], axis, u)?;
            ctx.text(
                l,
                x,
                f.bottom + m.tick_len + 3.0 * u,
                tick.align(HAlign::Center, VAlign::Top),
            )?;
        }
        for &p in &self.y_minor {
            let y = f.my(p);
            ctx.polyline(&[(f.left - 0.6 * m.tick_len, y), (f.left, y)], axis, u)?;
        }
        for (p, l, c) in &self.y_ticks {
            let y = f.my(*p);
            ctx.polyline(&[(f.left - m.tick_len, y), (f.left, y)], axis, u)?;
            ctx.text(
                l,
                f.left - m.tick_len - 4.0 * u,
                y,
                tick.align(HAlign::Right, VAlign::Center).color(*c),
            )?;
        }

        if !self.spec.x_label.is_empty() {
            let size = ctx.fit_size(
                self.spec.x_label,
                m.label,
                self.region.width() - 2.0 * m.pad,
                0.6,
            )?;
            ctx.text(
                self.spec.x_label,
                0.5 * (f.left + f.right),
                f.bottom + m.tick_len + 4.0 * u + m.tick + 6.0 * u,
                TextSpec::new(size).align(HAlign::Center, VAlign::Top),
            )?;
        }
        if !self.spec.y_label.is_empty() {
            let avail = self.region.y1 - self.region.y0 - 2.0 * m.pad;
            let size = ctx.fit_size(self.spec.y_label, m.label, avail, 0.6)?;
            let w = ctx.text_width(self.spec.y_label, size)?;
            // centre on the frame, but stay inside the region
            let half = 0.5 * w;
            let cy = (0.5 * (f.top + f.bottom))
                .min(self.region.y1 - m.pad - half)
                .max(self.region.y0 + m.pad + half);
            ctx.text(
                self.spec.y_label,
                self.region.x0 + m.pad,
                cy,
                TextSpec::new(size)
                    .align(HAlign::Center, VAlign::Top)
                    .vertical(),
            )?;
        }
        if !self.spec.title.is_empty() {
            let w = ctx.text_width(self.spec.title, self.title_size)?;
            let half = 0.5 * w;
            let cx = (0.5 * (f.left + f.right))
                .min(self.region.x1 - m.pad - half)
                .max(self.region.x0 + m.pad + half);
            ctx.text(
                self.spec.title,
                cx,
                self.title_y,
                TextSpec::new(self.title_size).align(HAlign::Center, VAlign::Top),
            )?;
        }
        Ok(())
    }
}
