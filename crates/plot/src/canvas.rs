//! Drawing context shared by all plot kinds, embedded font, and the
//! PNG/SVG output pipeline.
//!
//! Everything is drawn in pixel coordinates of the target (f64, rounded at
//! the last moment). PNGs are rendered at [`SUPERSAMPLE`]x resolution and
//! box-filtered down, which gives anti-aliased lines (plotters' bitmap
//! backend only anti-aliases text).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, GlyphId, PxScale, ScaleFont};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, FontTransform, RGBAColor};

use crate::PlotError;

/// The DejaVu Sans font shipped in `assets/fonts/` (see LICENSE-DejaVu.txt there).
pub static FONT_BYTES: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Family name under which the font is registered and which all text uses.
pub const FONT_FAMILY: &str = "sans-serif";

/// Ascent of DejaVu Sans as a fraction of the ab_glyph pixel scale
/// (hhea ascent 1901 / (ascent + |descent|) 2384).
const ASCENT: f64 = 1901.0 / 2384.0;

/// SVG font-size factor that makes 1 em equal the PNG's em
/// (plotters writes size/1.24; ab_glyph's em is 2048/2384 of its pixel scale).
const SVG_SIZE: f64 = 1.24 * 2048.0 / 2384.0;

/// SVG coordinate oversampling (see `write_svg`).
const SVG_OVERSAMPLE: u32 = 4;

/// PNG supersampling factor.
const SUPERSAMPLE: u32 = 2;

/// The embedded font parsed for our own rasteriser.
fn glyph_font() -> DResult<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_BYTES).ok())
        .as_ref()
        .ok_or_else(|| DrawErr("the embedded font cannot be parsed".into()))
}

/// Registers the embedded font with plotters (once per process).
pub fn ensure_font() -> Result<(), PlotError> {
    static OK: OnceLock<bool> = OnceLock::new();
    let ok = *OK.get_or_init(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

/// Which backend a context draws to (text placement differs slightly).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Flavor {
    Bitmap,
    Svg,
}

/// Error raised while drawing; turned into [`PlotError::Backend`] with the file name.
#[derive(Debug)]
pub(crate) struct DrawErr(pub String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawErr {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        DrawErr(e.to_string())
    }
}

pub(crate) type DResult<T = ()> = Result<T, DrawErr>;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum HAlign {
    Left,
    Center,
    Right,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum VAlign {
    Top,
    Center,
    Bottom,
}

/// A text request. `vertical` text reads bottom to top; then `v` aligns along x
/// (Top = left edge) and `h` along y (Center = centred).
#[derive(Debug, Clone, Copy)]
pub(crate) struct TextSpec {
    pub size: f64,
    pub h: HAlign,
    pub v: VAlign,
    pub color: RGBColor,
    pub vertical: bool,
}

impl TextSpec {
    pub fn new(size: f64) -> Self {
        TextSpec {
            size,
            h: HAlign::Left,
            v: VAlign::Top,
            color: crate::palette::TEXT,
            vertical: false,
        }
    }
    pub fn align(mut self, h: HAlign, v: VAlign) -> Self {
        self.h = h;
        self.v = v;
        self
    }
    pub fn color(mut self, c: RGBColor) -> Self {
        self.color = c;
        self
    }
    pub fn vertical(mut self) -> Self {
        self.vertical = true;
        self
    }
}

fn ri(v: f64) -> i32 {
    if v.is_nan() {
        0
    } else {
        v.round().clamp(-1e6, 1e6) as i32
    }
}

/// Drawing context: an area, its flavour and the size of one logical pixel.
pub(crate) struct Ctx<'a, DB: DrawingBackend> {
    area: &'a DrawingArea<DB, Shift>,
    pub flavor: Flavor,
    /// Device pixels per logical pixel (the supersampling factor for PNGs).
    pub s: f64,
}

impl<'a, DB: DrawingBackend> Ctx<'a, DB> {
    pub fn new(area: &'a DrawingArea<DB, Shift>, flavor: Flavor, s: f64) -> Self {
        Ctx { area, flavor, s }
    }

    /// Size of the whole area in device pixels.
    pub fn size(&self) -> (f64, f64) {
        let (w, h) = self.area.dim_in_pixel();
        (w as f64, h as f64)
    }

    fn stroke(&self, width: f64) -> u32 {
        width.round().max(1.0) as u32
    }

    pub fn fill_rect(&self, x0: f64, y0: f64, x1: f64, y1: f64, c: RGBAColor) -> DResult {
        self.area.draw(&Rectangle::new(
            [(ri(x0), ri(y0)), (ri(x1), ri(y1))],
            c.filled(),
        ))?;
        Ok(())
    }

    pub fn stroke_rect(&self, x0: f64, y0: f64, x1: f64, y1: f64, c: RGBColor, w: f64) -> DResult {
        let pts = [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)];
        self.polyline(&pts, c.to_rgba(), w)
    }

    pub fn polyline(&self, pts: &[(f64, f64)], c: RGBAColor, width: f64) -> DResult {
        if pts.len() < 2 {
            return Ok(());
        }
        if self.flavor == Flavor::Bitmap {
            return self.raster_polyline(pts, c, width);
        }
        let pts: Vec<(i32, i32)> = pts.iter().map(|&(x, y)| (ri(x), ri(y))).collect();
        self.area.draw(&PathElement::new(
            pts,
            ShapeStyle::from(c).stroke_width(self.stroke(width)),
        ))?;
        Ok(())
    }

    /// Anti-aliased thick polyline with round joins and caps, rasterised by
    /// hand: coverage of each pixel is taken from its distance to the nearest
    /// segment, and the maximum over all segments is blended once. (plotters
    /// turns a thick path into one polygon, which shows holes and spikes where
    /// dense data turns sharply, and per-segment polygons leave seams.)
    fn raster_polyline(&self, pts: &[(f64, f64)], c: RGBAColor, width: f64) -> DResult {
        let r = 0.5 * width.max(1.0);
        let (w, h) = self.area.dim_in_pixel();
        let (w, h) = (w as i64, h as i64);
        let finite = pts.iter().all(|p| p.0.is_finite() && p.1.is_finite());
        if !finite || w == 0 || h == 0 {
            return Ok(());
        }
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for p in pts {
            x0 = x0.min(p.0);
            y0 = y0.min(p.1);
            x1 = x1.max(p.0);
            y1 = y1.max(p.1);
        }
        let clampi = |v: f64, hi: i64| (v as i64).clamp(0, hi - 1);
        let (bx0, bx1) = (
            clampi((x0 - r - 1.0).floor(), w),
            clampi((x1 + r + 1.0).ceil(), w),
        );
        let (by0, by1) = (
            clampi((y0 - r - 1.0).floor(), h),
            clampi((y1 + r + 1.0).ceil(), h),
        );
        let bw = (bx1 - bx0 + 1) as usize;
        let bh = (by1 - by0 + 1) as usize;
        let mut cov = vec![0f32; bw * bh];
        let reach = r + 1.0;
        for seg in pts.windows(2) {
            let (a, b) = (seg[0], seg[1]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let ll = dx * dx + dy * dy;
            let len = ll.sqrt();
            let sy0 = ((a.1.min(b.1) - reach).floor() as i64).max(by0);
            let sy1 = ((a.1.max(b.1) + reach).ceil() as i64).min(by1);
            let sx_lo = ((a.0.min(b.0) - reach).floor() as i64).max(bx0);
            let sx_hi = ((a.0.max(b.0) + reach).ceil() as i64).min(bx1);
            for py in sy0..=sy1 {
                let cy = py as f64 + 0.5;
                // x-range of this row within `reach` of the segment's line
                let (mut xa, mut xb) = (sx_lo, sx_hi);
                if dy.abs() > 1e-9 && len > 0.0 {
                    let xl = a.0 + (cy - a.1) * dx / dy;
                    let half = reach * len / dy.abs();
                    xa = xa.max((xl - half).floor() as i64);
                    xb = xb.min((xl + half).ceil() as i64);
                }
                for px in xa..=xb {
                    let cx = px as f64 + 0.5;
                    let t = if ll > 0.0 {
                        (((cx - a.0) * dx + (cy - a.1) * dy) / ll).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    let (ex, ey) = (cx - a.0 - t * dx, cy - a.1 - t * dy);
                    let v = (r + 0.5 - (ex * ex + ey * ey).sqrt()).clamp(0.0, 1.0) as f32;
                    if v > 0.0 {
                        let i = (py - by0) as usize * bw + (px - bx0) as usize;
                        if v > cov[i] {
                            cov[i] = v;
                        }
                    }
                }
            }
        }
        for (i, &v) in cov.iter().enumerate() {
            if v > 0.0 {
                let p = (bx0 as i32 + (i % bw) as i32, by0 as i32 + (i / bw) as i32);
                self.area.draw_pixel(p, &c.mix(v as f64))?;
            }
        }
        Ok(())
    }

    pub fn polygon(&self, pts: &[(f64, f64)], c: RGBAColor) -> DResult {
        let pts: Vec<(i32, i32)> = pts.iter().map(|&(x, y)| (ri(x), ri(y))).collect();
        self.area.draw(&Polygon::new(pts, c.filled()))?;
        Ok(())
    }

    pub fn circle(&self, x: f64, y: f64, r: f64, c: RGBAColor) -> DResult {
        self.area.draw(&Circle::new(
            (ri(x), ri(y)),
            r.round().max(1.0) as u32,
            c.filled(),
        ))?;
        Ok(())
    }

    /// Width of `text` at font size `size` (device pixels).
    pub fn text_width(&self, text: &str, size: f64) -> DResult<f64> {
        if text.is_empty() {
            return Ok(0.0);
        }
        let font = glyph_font()?;
        let scaled = font.as_scaled(PxScale::from(size.max(1.0) as f32));
        let mut pen = 0.0f32;
        let mut prev: Option<GlyphId> = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = prev {
                pen += scaled.kern(p, id);
            }
            pen += scaled.h_advance(id);
            prev = Some(id);
        }
        Ok(pen as f64)
    }

    /// Draws one line of text. The text box is `size` high (ascent + descent
    /// of the font at ab_glyph pixel scale `size`); `(x, y)` is the anchor as
    /// selected by `spec.h` / `spec.v`.
    pub fn text(&self, text: &str, x: f64, y: f64, spec: TextSpec) -> DResult {
        if text.is_empty() {
            return Ok(());
        }
        let size = spec.size.max(1.0);
        // offset of the box top from the anchor, along the text's own y axis
        let top = match spec.v {
            VAlign::Top => 0.0,
            VAlign::Center => -0.5 * size,
            VAlign::Bottom => -size,
        };
        let width = self.text_width(text, size)?;
        let left = match spec.h {
            HAlign::Left => 0.0,
            HAlign::Center => -0.5 * width,
            HAlign::Right => -width,
        };
        match self.flavor {
            Flavor::Bitmap => self.raster_text(text, x, y, left, top + ASCENT * size, size, spec),
            Flavor::Svg => {
                // The SVG backend writes font-size = size / 1.24 and, for
                // VPos::Top, dy = 0.76em; scale so that 1 em matches the PNG.
                let svg_size = size * SVG_SIZE;
                let baseline = 0.76 * svg_size / 1.24;
                let shift = top + ASCENT * size - baseline;
                let (px, py) = if spec.vertical {
                    (x + shift, y)
                } else {
                    (x, y + shift)
                };
                let hpos = match spec.h {
                    HAlign::Left => HPos::Left,
                    HAlign::Center => HPos::Center,
                    HAlign::Right => HPos::Right,
                };
                let mut font =
                    FontDesc::new(FontFamily::Name(FONT_FAMILY), svg_size, FontStyle::Normal);
                if spec.vertical {
                    font = font.transform(FontTransform::Rotate270);
                }
                let style = TextStyle::from(font)
                    .color(&spec.color)
                    .pos(Pos::new(hpos, VPos::Top));
                self.area.draw_text(text, &style, (ri(px), ri(py)))?;
                Ok(())
            }
        }
    }

    /// Rasterises text with ab_glyph (plotters' own ab_glyph renderer drops
    /// each glyph's left side bearing, which makes letter spacing uneven).
    /// `dx` is the pen start and `baseline` the baseline, both relative to the
    /// anchor along the text direction / across it.
    #[allow(clippy::too_many_arguments)]
    fn raster_text(
        &self,
        text: &str,
        x: f64,
        y: f64,
        dx: f64,
        baseline: f64,
        size: f64,
        spec: TextSpec,
    ) -> DResult {
        let font = glyph_font()?;
        let scale = PxScale::from(size as f32);
        let scaled = font.as_scaled(scale);
        let mut pen = dx as f32;
        let mut prev: Option<GlyphId> = None;
        let mut pixels: Vec<(i32, i32, f32)> = Vec::new();
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = prev {
                pen += scaled.kern(p, id);
            }
            let glyph = id.with_scale_and_position(scale, ab_glyph::point(pen, baseline as f32));
            if let Some(outline) = font.outline_glyph(glyph) {
                let b = outline.px_bounds();
                let (bx, by) = (b.min.x as i32, b.min.y as i32);
                outline.draw(|gx, gy, cov| {
                    if cov > 0.0 {
                        pixels.push((bx + gx as i32, by + gy as i32, cov));
                    }
                });
            }
            pen += scaled.h_advance(id);
            prev = Some(id);
        }
        let (ax, ay) = (ri(x), ri(y));
        for (lx, ly, cov) in pixels {
            let p = if spec.vertical {
                (ax + ly, ay - lx)
            } else {
                (ax + lx, ay + ly)
            };
            let c = spec.color.mix(cov.min(1.0) as f64);
            self.area.draw_pixel(p, &c)?;
        }
        Ok(())
    }

    /// Like [`Ctx::text`] (horizontal only) on a filled background box, for
    /// labels that sit on top of data.
    pub fn text_on(&self, text: &str, x: f64, y: f64, spec: TextSpec, bg: RGBAColor) -> DResult {
        if text.is_empty() {
            return Ok(());
        }
        let size = spec.size.max(1.0);
        let w = self.text_width(text, size)?;
        let x0 = match spec.h {
            HAlign::Left => x,
            HAlign::Center => x - 0.5 * w,
            HAlign::Right => x - w,
        };
        let y0 = match spec.v {
            VAlign::Top => y,
            VAlign::Center => y - 0.5 * size,
            VAlign::Bottom => y - size,
        };
        let p = 0.15 * size;
        self.fill_rect(x0 - p, y0, x0 + w + p, y0 + size, bg)?;
        self.text(text, x, y, spec)
    }

    /// Greedy word wrap of `text` (which may contain '\n') to `width` pixels.
    pub fn wrap(&self, text: &str, size: f64, width: f64) -> DResult<Vec<String>> {
        let mut lines = Vec::new();
        for para in text.split('\n') {
            let mut line = String::new();
            for word in para.split_whitespace() {
                let candidate = if line.is_empty() {
                    word.to_string()
                } else {
                    format!("{line} {word}")
                };
                if !line.is_empty() && self.text_width(&candidate, size)? > width {
                    lines.push(std::mem::take(&mut line));
                    line = word.to_string();
                } else {
                    line = candidate;
                }
            }
            lines.push(line);
        }
        Ok(lines)
    }

    /// Largest font size <= `size` (down to `min_frac * size`) at which `text` fits `width`.
    pub fn fit_size(&self, text: &str, size: f64, width: f64, min_frac: f64) -> DResult<f64> {
        let mut s = size;
        while s > size * min_frac && self.text_width(text, s)? > width {
            s *= 0.94;
        }
        Ok(s)
    }
}

/// Something that can draw itself on a context.
pub(crate) trait Drawable {
    /// Output size in logical pixels.
    fn size(&self) -> (u32, u32);
    /// Draws onto a white canvas of `ctx.size()` pixels.
    fn draw<DB: DrawingBackend>(&self, ctx: &Ctx<'_, DB>) -> DResult;
}

fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Writes `stem.png` and `stem.svg` for `item`, creating parent folders.
pub(crate) fn write_outputs<D: Drawable>(item: &D, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    if let Some(parent) = stem.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent).map_err(|error| PlotError::Io {
                path: parent.to_path_buf(),
                error,
            })?;
        }
    }
    let png = with_suffix(stem, "png");
    let svg = with_suffix(stem, "svg");
    write_png(item, &png)?;
    write_svg(item, &svg)?;
    Ok(vec![png, svg])
}

fn backend_err(path: &Path) -> impl Fn(DrawErr) -> PlotError + '_ {
    move |e| PlotError::Backend {
        path: path.to_path_buf(),
        message: e.0,
    }
}

fn write_svg<D: Drawable>(item: &D, path: &Path) -> Result<(), PlotError> {
    let (w, h) = item.size();
    let err = backend_err(path);
    // plotters' SVG coordinates are integers: draw at SVG_OVERSAMPLE x and
    // scale back with the viewBox, for quarter-pixel precision.
    let f = SVG_OVERSAMPLE;
    let mut content = String::new();
    {
        let root = SVGBackend::with_string(&mut content, (w * f, h * f)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.into()))?;
        item.draw(&Ctx::new(&root, Flavor::Svg, f as f64))
            .map_err(&err)?;
        root.present().map_err(|e| err(e.into()))?;
    }
    let big = format!("<svg width=\"{}\" height=\"{}\"", w * f, h * f);
    let small = format!("<svg width=\"{w}\" height=\"{h}\"");
    let content = content.replacen(&big, &small, 1);
    std::fs::write(path, content).map_err(|e| PlotError::Backend {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

fn write_png<D: Drawable>(item: &D, path: &Path) -> Result<(), PlotError> {
    let (w, h) = item.size();
    let err = backend_err(path);
    // keep the supersampled buffer below ~200 MB
    let ss = if (w as u64) * (h as u64) <= 16_000_000 {
        SUPERSAMPLE
    } else {
        1
    };
    let (bw, bh) = (w * ss, h * ss);
    let mut buf = vec![255u8; bw as usize * bh as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (bw, bh)).into_drawing_area();
        item.draw(&Ctx::new(&root, Flavor::Bitmap, ss as f64))
            .map_err(&err)?;
        root.present().map_err(|e| err(e.into()))?;
    }
    let small = downsample(&buf, bw as usize, bh as usize, ss as usize);
    let mut backend = BitMapBackend::new(path, (w, h));
    backend
        .blit_bitmap((0, 0), (w, h), &small)
        .map_err(|e| err(DrawErr(e.to_string())))?;
    backend.present().map_err(|e| err(DrawErr(e.to_string())))?;
    Ok(())
}

/// Box filter: averages `f x f` blocks of an RGB buffer.
fn downsample(buf: &[u8], w: usize, h: usize, f: usize) -> Vec<u8> {
    if f <= 1 {
        return buf.to_vec();
    }
    let (sw, sh) = (w / f, h / f);
    let mut out = vec![0u8; sw * sh * 3];
    let n = (f * f) as u32;
    for y in 0..sh {
        for x in 0..sw {
            let mut acc = [0u32; 3];
            for dy in 0..f {
                let row = (y * f + dy) * w;
                for dx in 0..f {
                    let i = (row + x * f + dx) * 3;
                    acc[0] += buf[i] as u32;
                    acc[1] += buf[i + 1] as u32;
                    acc[2] += buf[i + 2] as u32;
                }
            }
            let o = (y * sw + x) * 3;
            for c in 0..3 {
                out[o + c] = ((acc[c] + n / 2) / n) as u8;
            }
        }
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn suffix_keeps_dots_in_stem() {
        assert_eq!(
            with_suffix(Path::new("out/fig.v2"), "png"),
            PathBuf::from("out/fig.v2.png")
        );
    }

    #[test]
    fn downsample_averages() {
        let buf = vec![0, 0, 0, 255, 255, 255, 0, 0, 0, 255, 255, 255];
        assert_eq!(downsample(&buf, 2, 2, 2), vec![128, 128, 128]);
    }

    #[test]
    fn font_registers() {
        assert!(ensure_font().is_ok());
        assert!(ensure_font().is_ok());
    }
}
