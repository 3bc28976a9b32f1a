//! Tick placement and tick-label formatting (linear and log10 axes).
//!
//! All positions are in *axis space*: the value itself on a linear axis,
//! `log10(value)` on a log axis.

/// Tick positions with their labels, plus unlabelled minor positions.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Ticks {
    pub major: Vec<f64>,
    pub labels: Vec<String>,
    pub minor: Vec<f64>,
}

/// A "nice" step (1, 2 or 5 times a power of ten) whose number of intervals
/// over `span` is closest to `target`.
pub(crate) fn nice_step(span: f64, target: usize) -> f64 {
    let span = if span.is_finite() && span > 0.0 {
        span
    } else {
        1.0
    };
    let target = target.max(1) as f64;
    let raw = span / target;
    let mag = 10f64.powf(raw.log10().floor());
    let mut best = mag;
    let mut best_err = f64::INFINITY;
    for m in [1.0, 2.0, 5.0, 10.0] {
        let step = m * mag;
        let err = (span / step - target).abs();
        if err < best_err - 1e-9 {
            best = step;
            best_err = err;
        }
    }
    best
}

/// Ticks on a linear axis covering [lo, hi], about `target` intervals.
pub(crate) fn linear(lo: f64, hi: f64, target: usize) -> Ticks {
    let step = nice_step(hi - lo, target);
    let major = multiples(lo, hi, step);
    let labels = format_linear(&major, step);
    Ticks {
        major,
        labels,
        minor: Vec::new(),
    }
}

fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let eps = step * 1e-9;
    let first = (lo / step - 1e-9).ceil();
    let mut out = Vec::new();
    let mut k = first;
    loop {
        let v = k * step;
        if v > hi + eps || out.len() > 1000 {
            break;
        }
        out.push(if v.abs() < eps { 0.0 } else { v });
        k += 1.0;
    }
    out
}

/// Labels for ticks spaced by `step`, with a common number format.
pub(crate) fn format_linear(values: &[f64], step: f64) -> Vec<String> {
    let maxabs = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let k = (step.abs().log10() + 1e-9).floor() as i32;
    if maxabs >= 1e5 || (maxabs > 0.0 && maxabs < 1e-3) {
        let e = (maxabs.log10() + 1e-9).floor() as i32;
        let p = (e - k).max(0) as usize;
        values
            .iter()
            .map(|&v| {
                if v == 0.0 {
                    "0".to_string()
                } else {
                    format!("{v:.p$e}")
                }
            })
            .collect()
    } else {
        let d = (-k).max(0) as usize;
        values
            .iter()
            .map(|&v| {
                let s = format!("{v:.d$}");
                // avoid "-0.0"
                if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
                    s[1..].to_string()
                } else {
                    s
                }
            })
            .collect()
    }
}

/// Compact general-purpose number format ("0.002", "150", "2e-6").
pub(crate) fn format_general(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        // round to 6 significant digits, then shortest representation
        let e = a.log10().floor() as i32;
        let scale = 10f64.powi(5 - e);
        let r = (v * scale).round() / scale;
        format!("{r}")
    } else {
        let s = format!("{v:.5e}");
        // trim trailing zeros of the mantissa: 2.50000e-6 -> 2.5e-6
        match s.split_once('e') {
            Some((m, e)) => {
                let m = if m.contains('.') {
                    m.trim_end_matches('0').trim_end_matches('.')
                } else {
                    m
                };
                format!("{m}e{e}")
            }
            None => s,
        }
    }
}

/// "10⁻³" style label for a decade.
pub(crate) fn decade_label(d: i32) -> String {
    let sup: String = d
        .to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect();
    format!("10{sup}")
}

/// Ticks on a log10 axis; `lo`, `hi` are log10 of the range ends.
pub(crate) fn log10(lo: f64, hi: f64, max_major: usize) -> Ticks {
    let max_major = max_major.max(2);
    let d0 = (lo - 1e-9).ceil() as i32;
    let d1 = (hi + 1e-9).floor() as i32;
    let inside = |p: f64| p >= lo - 1e-9 && p <= hi + 1e-9;
    let n = d1 - d0 + 1;
    if n >= 2 {
        let stride = ((n as usize).div_ceil(max_major)).max(1) as i32;
        let mut major = Vec::new();
        let mut labels = Vec::new();
        let mut minor = Vec::new();
        for d in d0..=d1 {
            if d.rem_euclid(stride) == 0 {
                major.push(d as f64);
                labels.push(decade_label(d));
            } else {
                minor.push(d as f64);
            }
        }
        if stride == 1 {
            for d in (d0 - 1)..=d1 {
                for m in 2..=9 {
                    let p = d as f64 + (m as f64).log10();
                    if inside(p) {
                        minor.push(p);
                    }
                }
            }
        }
        return Ticks {
            major,
            labels,
            minor,
        };
    }
    // Less than two decades: try 1-2-5 steps.
    let mut major = Vec::new();
    for d in (lo.floor() as i32)..=(hi.ceil() as i32) {
        for m in [1.0f64, 2.0, 5.0] {
            let p = d as f64 + m.log10();
            if inside(p) {
                major.push(p);
            }
        }
    }
    let mut minor = Vec::new();
    for d in (lo.floor() as i32)..=(hi.ceil() as i32) {
        for m in [3.0f64, 4.0, 6.0, 7.0, 8.0, 9.0] {
            let p = d as f64 + m.log10();
            if inside(p) {
                minor.push(p);
            }
        }
    }
    if major.len() >= 3 && major.len() <= max_major + 1 {
        let labels = major
            .iter()
            .map(|&p| format_general(10f64.powf(p)))
            .collect();
        return Ticks {
            major,
            labels,
            minor,
        };
    }
    // Very narrow range: linear ticks in value space.
    let (vlo, vhi) = (10f64.powf(lo), 10f64.powf(hi));
    let step = nice_step(vhi - vlo, max_major.min(6));
    let vals: Vec<f64> = multiples(vlo, vhi, step)
        .into_iter()
        .filter(|v| *v > 0.0)
        .collect();
    let labels = format_linear(&vals, step);
    Ticks {
        major: vals.iter().map(|v| v.log10()).collect(),
        labels,
        minor: Vec::new(),
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(10.0, 5), 2.0);
        assert_eq!(nice_step(1.0, 10), 0.1);
        assert_eq!(nice_step(7.0, 3), 2.0);
        assert_eq!(nice_step(6.2, 6), 1.0);
        assert!((nice_step(0.003, 6) - 0.0005).abs() < 1e-15);
    }

    #[test]
    fn linear_ticks_cover_range() {
        let t = linear(-0.13, 1.07, 6);
        assert_eq!(t.major.first().copied(), Some(0.0));
        assert_eq!(t.labels.first().map(String::as_str), Some("0.0"));
        assert!(t.major.iter().all(|&v| (-0.13..=1.07).contains(&v)));
        assert_eq!(t.labels.last().map(String::as_str), Some("1.0"));
    }

    #[test]
    fn integers_have_no_decimals() {
        let t = linear(0.0, 100.0, 5);
        assert_eq!(t.labels, vec!["0", "20", "40", "60", "80", "100"]);
    }

    #[test]
    fn no_negative_zero() {
        let t = linear(-1.0, 1.0, 4);
        assert!(
            t.labels.iter().all(|l| l != "-0.0" && l != "-0"),
            "{:?}",
            t.labels
        );
    }

    #[test]
    fn scientific_for_tiny_and_huge() {
        let t = linear(0.0, 4e-6, 4);
        assert_eq!(t.labels[0], "0");
        assert_eq!(t.labels[1], "1e-6");
        let t = linear(0.0, 3e6, 3);
        assert_eq!(t.labels[1], "1e6");
    }

    #[test]
    fn general_format() {
        assert_eq!(format_general(0.002), "0.002");
        assert_eq!(format_general(150.0), "150");
        assert_eq!(format_general(2.5e-6), "2.5e-6");
        assert_eq!(format_general(0.1 + 0.2), "0.3");
    }

    #[test]
    fn log_ticks_decades() {
        let t = log10(-3.2, 2.5, 10);
        assert_eq!(t.major, vec![-3.0, -2.0, -1.0, 0.0, 1.0, 2.0]);
        assert_eq!(t.labels[0], "10⁻³");
        assert_eq!(t.labels[3], "10⁰");
        assert!(!t.minor.is_empty());
    }

    #[test]
    fn log_ticks_many_decades_are_thinned() {
        let t = log10(-20.0, 5.0, 6);
        assert!(t.major.len() <= 7, "{:?}", t.major);
    }

    #[test]
    fn log_ticks_narrow() {
        let t = log10(0.0, 0.9, 8); // 1 .. ~7.9
        assert_eq!(t.labels, vec!["1", "2", "5"]);
        let t = log10(0.301, 0.4, 8); // 2 .. 2.5
        assert!(t.major.len() >= 2, "{t:?}");
    }
}
