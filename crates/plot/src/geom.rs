//! Small geometry helpers: clipping polylines to a box, splitting at gaps,
//! dashing, point-in-rectangle tests.

pub(crate) type Pt = (f64, f64);

/// Axis-aligned box `[x0, x1] x [y0, y1]` (x0 <= x1, y0 <= y1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BBox {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

impl BBox {
    pub fn contains(&self, p: Pt) -> bool {
        p.0 >= self.x0 && p.0 <= self.x1 && p.1 >= self.y0 && p.1 <= self.y1
    }
}

/// Liang–Barsky clipping of segment p→q to `b`.
/// Returns the clipped segment and whether each end was moved.
pub(crate) fn clip_segment(p: Pt, q: Pt, b: &BBox) -> Option<(Pt, Pt, bool, bool)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for (pk, qk) in [
        (-dx, p.0 - b.x0),
        (dx, b.x1 - p.0),
        (-dy, p.1 - b.y0),
        (dy, b.y1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                if r > t1 {
                    return None;
                }
                t0 = t0.max(r);
            } else {
                if r < t0 {
                    return None;
                }
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let a = if t0 > 0.0 {
        (p.0 + t0 * dx, p.1 + t0 * dy)
    } else {
        p
    };
    let c = if t1 < 1.0 {
        (p.0 + t1 * dx, p.1 + t1 * dy)
    } else {
        q
    };
    Some((a, c, t0 > 0.0, t1 < 1.0))
}

/// Turns a sequence of points (None = gap) into polylines clipped to `b`.
/// A gap or a trip outside the box ends the current polyline.
pub(crate) fn clipped_polylines<I>(points: I, b: &BBox) -> Vec<Vec<Pt>>
where
    I: IntoIterator<Item = Option<Pt>>,
{
    let mut out: Vec<Vec<Pt>> = Vec::new();
    let mut cur: Vec<Pt> = Vec::new();
    let mut prev: Option<Pt> = None;
    let flush = |cur: &mut Vec<Pt>, out: &mut Vec<Vec<Pt>>| {
        if cur.len() >= 2 {
            out.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    for p in points {
        match (prev, p) {
            (Some(a), Some(q)) => match clip_segment(a, q, b) {
                None => flush(&mut cur, &mut out),
                Some((s, e, s_moved, e_moved)) => {
                    if cur.is_empty() || s_moved {
                        flush(&mut cur, &mut out);
                        cur.push(s);
                    }
                    cur.push(e);
                    if e_moved {
                        flush(&mut cur, &mut out);
                    }
                }
            },
            (_, None) => flush(&mut cur, &mut out),
            (None, Some(_)) => {}
        }
        prev = p;
    }
    flush(&mut cur, &mut out);
    out
}

/// Removes consecutive points that round to the same pixel.
pub(crate) fn dedup_pixels(pts: &mut Vec<Pt>) {
    pts.dedup_by(|a, b| a.0.round() == b.0.round() && a.1.round() == b.1.round());
}

/// Keeps at most four points (first, lowest, highest, last) of every run of
/// consecutive points within one pixel column: the drawn envelope stays the
/// same at pixel resolution, but dense data (10^5..10^6 samples) no longer
/// produces huge SVGs or slow rasterisation.
pub(crate) fn decimate_columns(pts: &[Pt]) -> Vec<Pt> {
    if pts.len() < 8 {
        return pts.to_vec();
    }
    let mut out = Vec::with_capacity(pts.len().min(4096));
    let mut i = 0;
    while i < pts.len() {
        let col = pts[i].0.floor();
        let (mut j, mut lo, mut hi) = (i, i, i);
        while j + 1 < pts.len() && pts[j + 1].0.floor() == col {
            j += 1;
            if pts[j].1 < pts[lo].1 {
                lo = j;
            }
            if pts[j].1 > pts[hi].1 {
                hi = j;
            }
        }
        let mut idx = [i, lo, hi, j];
        idx.sort_unstable();
        let mut last = usize::MAX;
        for k in idx {
            if k != last {
                out.push(pts[k]);
                last = k;
            }
        }
        i = j + 1;
    }
    out
}

/// Cuts a polyline (pixel space) into dashes of length `on` separated by `off`.
pub(crate) fn dashes(pts: &[Pt], on: f64, off: f64) -> Vec<Vec<Pt>> {
    let mut out = Vec::new();
    if pts.len() < 2 || on <= 0.0 {
        return out;
    }
    let off = off.max(0.0);
    let mut drawing = true;
    let mut left = on; // length left in current dash / gap
    let mut cur: Vec<Pt> = vec![pts[0]];
    for w in pts.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        let mut len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        while len > 0.0 {
            if len <= left {
                left -= len;
                if drawing {
                    cur.push(b);
                }
                len = 0.0;
            } else {
                let f = left / len;
                let m = (a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f);
                if drawing {
                    cur.push(m);
                    out.push(std::mem::take(&mut cur));
                    left = off;
                } else {
                    cur = vec![m];
                    left = on;
                }
                drawing = !drawing;
                len -= len * f;
                a = m;
            }
        }
    }
    if drawing && cur.len() >= 2 {
        out.push(cur);
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    const B: BBox = BBox {
        x0: 0.0,
        x1: 1.0,
        y0: 0.0,
        y1: 1.0,
    };

    #[test]
    fn clip_inside_and_outside() {
        assert_eq!(
            clip_segment((0.2, 0.2), (0.8, 0.8), &B),
            Some(((0.2, 0.2), (0.8, 0.8), false, false))
        );
        assert_eq!(clip_segment((2.0, 2.0), (3.0, 3.0), &B), None);
        let (a, c, ma, mc) = clip_segment((-1.0, 0.5), (2.0, 0.5), &B).unwrap();
        assert_eq!((a, c, ma, mc), ((0.0, 0.5), (1.0, 0.5), true, true));
    }

    #[test]
    fn gaps_split_lines() {
        let pts = vec![
            Some((0.1, 0.1)),
            Some((0.2, 0.2)),
            None,
            Some((0.3, 0.3)),
            Some((0.4, 0.4)),
            Some((0.5, 0.5)),
            None,
            Some((0.9, 0.9)),
        ];
        let lines = clipped_polylines(pts, &B);
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[1].len(), 3);
    }

    #[test]
    fn excursions_outside_split_lines() {
        let pts = vec![Some((0.1, 0.5)), Some((0.5, 3.0)), Some((0.9, 0.5))];
        let lines = clipped_polylines(pts, &B);
        assert_eq!(lines.len(), 2);
        assert!(lines.iter().flatten().all(|p| B.contains(*p)));
    }

    #[test]
    fn decimation_keeps_envelope() {
        let pts: Vec<Pt> = (0..1000)
            .map(|i| {
                (
                    i as f64 * 0.01,
                    if i % 2 == 0 {
                        0.0
                    } else {
                        10.0 + i as f64 * 0.001
                    },
                )
            })
            .collect();
        let d = decimate_columns(&pts);
        assert!(d.len() <= 40, "{}", d.len());
        assert_eq!(d.first(), pts.first());
        assert_eq!(d.last(), pts.last());
        let max = |v: &[Pt]| v.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        assert_eq!(max(&d), max(&pts));
        // monotone sparse data is untouched
        let sparse: Vec<Pt> = (0..20).map(|i| (i as f64 * 3.0, i as f64)).collect();
        assert_eq!(decimate_columns(&sparse), sparse);
    }

    #[test]
    fn dashes_have_expected_count() {
        let d = dashes(&[(0.0, 0.0), (10.0, 0.0), (20.0, 0.0)], 3.0, 2.0);
        // 0-3, 5-8, 10-13, 15-18 -> 4 dashes
        assert_eq!(d.len(), 4);
        assert!((d[2][0].0 - 10.0).abs() < 1e-9);
    }
}
