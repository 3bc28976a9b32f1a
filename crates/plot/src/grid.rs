//! Multi-panel figures.

use plotters::prelude::DrawingBackend;

use crate::axes::{Metrics, Region};
use crate::canvas::{Ctx, DResult, Drawable, HAlign, TextSpec, VAlign};
use crate::figure::Figure;
use crate::PlotError;

pub(crate) struct Grid<'a> {
    figs: &'a [Figure],
    cols: usize,
    rows: usize,
    title: Option<&'a str>,
    panel: (u32, u32),
    title_h: u32,
}

impl<'a> Grid<'a> {
    pub fn new(figs: &'a [Figure], cols: usize, title: Option<&'a str>) -> Result<Self, PlotError> {
        let name = title.unwrap_or("").to_string();
        if figs.is_empty() {
            return Err(PlotError::Empty {
                what: "grid",
                title: name,
                reason: "it has no panels".into(),
            });
        }
        if cols == 0 {
            return Err(PlotError::InvalidData {
                title: name,
                reason: "a grid needs at least one column".into(),
            });
        }
        for f in figs {
            f.validate()?;
        }
        let cols = cols.min(figs.len());
        let rows = figs.len().div_ceil(cols);
        let pw = figs.iter().map(|f| f.size.0).max().unwrap_or(800);
        let ph = figs.iter().map(|f| f.size.1).max().unwrap_or(560);
        let title = title.filter(|t| !t.is_empty());
        let title_h = match title {
            Some(_) => (Metrics::new(1.0, pw as f64, ph as f64).u * 44.0).round() as u32,
            None => 0,
        };
        let total = (
            pw as u64 * cols as u64,
            ph as u64 * rows as u64 + title_h as u64,
        );
        if total.0 > 40_000 || total.1 > 40_000 {
            return Err(PlotError::InvalidData {
                title: name,
                reason: format!("grid of {}x{} pixels is too large", total.0, total.1),
            });
        }
        Ok(Grid {
            figs,
            cols,
            rows,
            title,
            panel: (pw, ph),
            title_h,
        })
    }
}

impl Drawable for Grid<'_> {
    fn size(&self) -> (u32, u32) {
        (
            self.panel.0 * self.cols as u32,
            self.panel.1 * self.rows as u32 + self.title_h,
        )
    }

    fn draw<DB: DrawingBackend>(&self, ctx: &Ctx<'_, DB>) -> DResult {
        let s = ctx.s;
        let (pw, ph) = (self.panel.0 as f64 * s, self.panel.1 as f64 * s);
        let th = self.title_h as f64 * s;
        if let Some(t) = self.title {
            let m = Metrics::new(s, self.panel.0 as f64, self.panel.1 as f64);
            let (w, _) = ctx.size();
            let size = ctx.fit_size(t, m.title * 1.15, w - 2.0 * m.pad, 0.5)?;
            ctx.text(
                t,
                0.5 * w,
                0.5 * th,
                TextSpec::new(size).align(HAlign::Center, VAlign::Center),
            )?;
        }
        for (k, fig) in self.figs.iter().enumerate() {
            let (r, c) = (k / self.cols, k % self.cols);
            let region = Region {
                x0: c as f64 * pw,
                y0: th + r as f64 * ph,
                x1: (c + 1) as f64 * pw,
                y1: th + (r + 1) as f64 * ph,
            };
            fig.draw_in(ctx, region)?;
        }
        Ok(())
    }
}
