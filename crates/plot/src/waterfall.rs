//! Stacked time histories ("waterfall" plots), as used for pole-displacement
//! histories of shell arrays: trace k is drawn shifted up by k * offset.

use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBColor};

use crate::axes::{Axes, AxesSpec, Metrics, Region};
use crate::canvas::{Ctx, DResult, Drawable, HAlign, TextSpec, VAlign};
use crate::figure::{Extent, Ranges};
use crate::geom::{self, Pt};
use crate::palette;
use crate::ticks;
use crate::PlotError;

/// One history of a [`Waterfall`].
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Shown at the trace's baseline, left of the axis.
    pub label: String,
    pub t: Vec<f64>,
    pub y: Vec<f64>,
    /// Drawn thicker and in a distinct colour (e.g. a special shell).
    pub highlight: bool,
}

impl Trace {
    pub fn new(label: impl Into<String>, t: impl Into<Vec<f64>>, y: impl Into<Vec<f64>>) -> Self {
        Trace {
            label: label.into(),
            t: t.into(),
            y: y.into(),
            highlight: false,
        }
    }

    /// Marks the trace as highlighted.
    pub fn highlight(mut self) -> Self {
        self.highlight = true;
        self
    }
}

/// Stacked histories: trace k is drawn at vertical offset `k * offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct Waterfall {
    pub title: String,
    pub x_label: String,
    pub traces: Vec<Trace>,
    /// Vertical shift between consecutive traces, in data units of y.
    pub offset: f64,
    /// Label of the y quantity (e.g. "pole displacement (mm)"); a scale bar of
    /// length `offset` is drawn right of the plot.
    pub y_label: String,
}

impl Waterfall {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        offset: f64,
    ) -> Self {
        Waterfall {
            title: title.into(),
            x_label: x_label.into(),
            traces: Vec::new(),
            offset,
            y_label: y_label.into(),
        }
    }

    /// Adds a trace on top of the others.
    pub fn trace(mut self, t: Trace) -> Self {
        self.traces.push(t);
        self
    }

    /// Adds a trace (by `&mut`, for loops).
    pub fn push(&mut self, t: Trace) -> &mut Self {
        self.traces.push(t);
        self
    }

    /// Automatic output size: taller with more traces.
    pub fn auto_size(&self) -> (u32, u32) {
        let n = self.traces.len() as u32;
        (800, (220 + 24 * n).clamp(480, 1600))
    }

    fn points(&self, k: usize) -> impl Iterator<Item = Option<Pt>> + '_ {
        let tr = &self.traces[k];
        let shift = k as f64 * self.offset;
        tr.t.iter().zip(&tr.y).map(move |(&t, &y)| {
            let v = y + shift;
            (t.is_finite() && v.is_finite()).then_some((t, v))
        })
    }

    /// Checks the data and returns the (x, y) axis ranges.
    pub(crate) fn validate(&self) -> Result<Ranges, PlotError> {
        let empty = |reason: &str| PlotError::Empty {
            what: "waterfall",
            title: self.title.clone(),
            reason: reason.into(),
        };
        if self.traces.is_empty() {
            return Err(empty("it has no traces"));
        }
        if !self.offset.is_finite() {
            return Err(PlotError::InvalidData {
                title: self.title.clone(),
                reason: format!("offset {} is not finite", self.offset),
            });
        }
        for (k, tr) in self.traces.iter().enumerate() {
            if tr.t.len() != tr.y.len() {
                return Err(PlotError::LengthMismatch {
                    title: self.title.clone(),
                    series: if tr.label.is_empty() {
                        format!("#{k}")
                    } else {
                        tr.label.clone()
                    },
                    x_len: tr.t.len(),
                    y_len: tr.y.len(),
                });
            }
        }
        let (mut xs, mut ys) = (Extent::default(), Extent::default());
        for k in 0..self.traces.len() {
            for (t, v) in self.points(k).flatten() {
                xs.add(t);
                ys.add(v);
            }
        }
        if xs.is_empty() {
            return Err(empty("no trace has a finite point"));
        }
        for k in 0..self.traces.len() {
            ys.add(k as f64 * self.offset);
        }
        let xr = match xs.range() {
            Some((lo, hi)) if hi > lo => (lo, hi),
            _ => xs.padded(0.0),
        };
        Ok((xr, ys.padded(0.04)))
    }

    pub(crate) fn draw_sized<DB: DrawingBackend>(
        &self,
        ctx: &Ctx<'_, DB>,
        size: (u32, u32),
    ) -> DResult {
        let (xr, yr) = self
            .validate()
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

        // approximate plot height, to thin out labels that would collide
        let approx_h = h
            - 2.0 * m.pad
            - m.title
            - 8.0 * u
            - 0.5 * m.tick
            - m.label
            - 6.0 * u
            - m.tick
            - m.tick_len
            - 4.0 * u;
        let spacing = self.offset.abs() * approx_h.max(1.0) / (yr.1 - yr.0);
        let need = m.tick * 1.15;
        let stride = if spacing > 0.0 {
            ((need / spacing).ceil() as usize).max(1)
        } else {
            usize::MAX
        };
        let n = self.traces.len();
        let hi_idx: Vec<usize> = (0..n).filter(|&k| self.traces[k].highlight).collect();
        let mut labels = Vec::new();
        for (k, tr) in self.traces.iter().enumerate() {
            let show = if tr.highlight {
                true
            } else {
                k % stride == 0
                    && hi_idx
                        .iter()
                        .all(|&j| (j.abs_diff(k) as f64) * spacing >= need)
            };
            if show && !tr.label.is_empty() {
                let c = if tr.highlight {
                    palette::HIGHLIGHT
                } else {
                    palette::TEXT
                };
                labels.push((k as f64 * self.offset, tr.label.clone(), c));
            }
        }

        let bar_text = ticks::format_general(self.offset.abs());
        let bar = self.offset != 0.0;
        let extra_right = if bar {
            14.0 * u + ctx.text_width(&bar_text, m.small)?
        } else {
            0.0
        };

        let spec = AxesSpec {
            title: &self.title,
            x_label: &self.x_label,
            y_label: &self.y_label,
            x: xr,
            y: yr,
            y_log: false,
            y_custom: Some(labels),
            extra_right,
            extra_bottom: 0.0,
            grid: true,
        };
        let axes = Axes::layout(ctx, m, region, spec)?;
        let f = axes.frame;
        axes.draw_grid(ctx)?;

        let order: Vec<usize> = (0..n)
            .filter(|&k| !self.traces[k].highlight)
            .chain(hi_idx.iter().copied())
            .collect();
        for k in order {
            let (color, width) = if self.traces[k].highlight {
                (palette::HIGHLIGHT, 2.6 * u)
            } else {
                (palette::TRACE, 1.3 * u)
            };
            for line in geom::clipped_polylines(self.points(k), &f.bbox()) {
                let mut px: Vec<Pt> = line.iter().map(|&p| f.map(p)).collect();
                geom::dedup_pixels(&mut px);
                let px = geom::decimate_columns(&px);
                ctx.polyline(&px, color.to_rgba(), width)?;
            }
        }
        axes.draw_frame(ctx)?;

        let len = self.offset.abs() / (f.y.1 - f.y.0) * (f.bottom - f.top);
        if bar && len >= 8.0 * u && len <= f.bottom - f.top - 8.0 * u {
            // vertical scale bar of length |offset| at the lower right
            let x = f.right + 8.0 * u;
            let y0 = f.bottom - 4.0 * u;
            let y1 = y0 - len;
            let c = RGBColor(0x22, 0x22, 0x22).to_rgba();
            ctx.polyline(&[(x, y0), (x, y1)], c, 1.5 * u)?;
            ctx.polyline(&[(x - 3.0 * u, y0), (x + 3.0 * u, y0)], c, 1.5 * u)?;
            ctx.polyline(&[(x - 3.0 * u, y1), (x + 3.0 * u, y1)], c, 1.5 * u)?;
            ctx.text(
                &bar_text,
                x + 5.0 * u,
                0.5 * (y0 + y1),
                TextSpec::new(m.small).align(HAlign::Left, VAlign::Center),
            )?;
        }
        Ok(())
    }
}

pub(crate) struct SizedWaterfall<'a>(pub &'a Waterfall, pub (u32, u32));

impl Drawable for SizedWaterfall<'_> {
    fn size(&self) -> (u32, u32) {
        self.1
    }
    fn draw<DB: DrawingBackend>(&self, ctx: &Ctx<'_, DB>) -> DResult {
        self.0.draw_sized(ctx, self.1)
    }
}
