//! End-to-end rendering tests: every plot kind is written to a temporary
//! folder, both files are checked, and the PNG is decoded to prove that text
//! (drawn with the embedded font, no system fonts involved) is really there.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use plot::{
    render, render_grid, render_heatmap, render_waterfall, render_waterfall_sized, Figure, Heatmap,
    Legend, PlotError, Series, Trace, Waterfall,
};

/// A fresh folder under the system temp dir, unique per test and process.
/// Removed again when the test passes, unless PLOT_KEEP_TEST_OUTPUT is set
/// (then its path is printed; run with --nocapture to see it).
struct TempDir(PathBuf);

impl TempDir {
    fn join(&self, p: &str) -> PathBuf {
        self.0.join(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if std::env::var_os("PLOT_KEEP_TEST_OUTPUT").is_some() || std::thread::panicking() {
            println!("test output kept in {}", self.0.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn temp_dir(name: &str) -> TempDir {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "plot-test-{}-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst),
        name
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    TempDir(dir)
}

fn sine(n: usize) -> (Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..n).map(|i| i as f64 * 0.05).collect();
    let y = x.iter().map(|t| t.sin()).collect();
    (x, y)
}

/// Both files exist, are non-trivial, the PNG has the expected size and the
/// SVG mentions `title`. Returns the decoded PNG.
fn check_outputs(paths: &[PathBuf], size: (u32, u32), title: &str) -> image::RgbImage {
    assert_eq!(paths.len(), 2, "{paths:?}");
    let (png, svg) = (&paths[0], &paths[1]);
    assert_eq!(png.extension().unwrap(), "png");
    assert_eq!(svg.extension().unwrap(), "svg");
    let png_len = std::fs::metadata(png).unwrap().len();
    let svg_len = std::fs::metadata(svg).unwrap().len();
    assert!(png_len > 2_000, "png too small: {png_len} bytes");
    assert!(svg_len > 2_000, "svg too small: {svg_len} bytes");

    let bytes = std::fs::read(png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    let img = image::open(png).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), size);

    let svg_text = std::fs::read_to_string(svg).unwrap();
    assert!(svg_text.starts_with("<svg"), "not an svg");
    assert!(
        svg_text.contains(&format!("width=\"{}\" height=\"{}\"", size.0, size.1)),
        "svg header has the wrong size"
    );
    assert!(svg_text.contains(title), "svg lacks the title {title:?}");
    assert!(svg_text.contains("font-family=\"sans-serif\""));
    img
}

/// Number of dark pixels in a rectangle.
fn dark_pixels(img: &image::RgbImage, x0: u32, y0: u32, x1: u32, y1: u32) -> usize {
    let mut n = 0;
    for y in y0..y1.min(img.height()) {
        for x in x0..x1.min(img.width()) {
            let p = img.get_pixel(x, y);
            let lum = 0.299 * p[0] as f64 + 0.587 * p[1] as f64 + 0.114 * p[2] as f64;
            if lum < 110.0 {
                n += 1;
            }
        }
    }
    n
}

/// The title band (top ~40 px, middle half of the width) holds rendered text.
fn assert_title_text(img: &image::RgbImage) {
    let w = img.width();
    let n = dark_pixels(img, w / 4, 0, 3 * w / 4, 40);
    assert!(
        n > 150,
        "only {n} dark pixels in the title area: text not rendered?"
    );
}

#[test]
fn line_figure_png_and_svg() {
    let dir = temp_dir("line");
    let (x, y) = sine(200);
    let fig = Figure::new("Pole displacement of shell 3", "time t (ms)", "w (mm)")
        .series(Series::line("simulation", x.clone(), y.clone()))
        .series(
            Series::line(
                "model",
                x.clone(),
                y.iter().map(|v| 0.8 * v).collect::<Vec<_>>(),
            )
            .dashed(),
        )
        .series(Series::markers("experiment", [1.0, 2.0, 3.0], [0.5, 0.9, 0.1]).color(2))
        .hline(0.0, "rest")
        .vline(5.0, "impact")
        .caption("h = 0.3 mm, R = 12 mm");
    let paths = render(&fig, &dir.join("line")).unwrap();
    let img = check_outputs(&paths, fig.size, "Pole displacement of shell 3");
    assert_title_text(&img);
    // the area left of the frame holds the rotated y label and tick labels
    assert!(dark_pixels(&img, 0, 100, 60, 460) > 200);
    // the area under the frame holds the x label and tick labels
    assert!(dark_pixels(&img, 200, 480, 600, 530) > 200);
    let svg = std::fs::read_to_string(&paths[1]).unwrap();
    for s in [
        "time t (ms)",
        "w (mm)",
        "simulation",
        "model",
        "rest",
        "impact",
    ] {
        assert!(svg.contains(s), "svg lacks {s:?}");
    }
}

#[test]
fn stem_extension_is_kept_and_folders_are_created() {
    let dir = temp_dir("nested");
    let stem = dir.join("a/b/fig.v2");
    let fig = Figure::new("Nested", "x", "y").series(Series::line("", [0.0, 1.0], [0.0, 1.0]));
    let paths = render(&fig, &stem).unwrap();
    assert_eq!(paths[0], dir.join("a/b/fig.v2.png"));
    assert_eq!(paths[1], dir.join("a/b/fig.v2.svg"));
    assert!(paths.iter().all(|p| p.exists()));
}

#[test]
fn non_finite_points_do_not_crash() {
    let dir = temp_dir("nan");
    let x = vec![0.0, 1.0, 2.0, f64::NAN, 4.0, 5.0, 6.0, f64::INFINITY];
    let y = vec![0.0, 1.0, f64::NAN, 3.0, f64::NEG_INFINITY, 5.0, 4.0, 1.0];
    let fig = Figure::new("NaN gaps", "x", "y")
        .series(Series::line("gappy", x.clone(), y.clone()).with_markers())
        .series(Series::line(
            "all nan",
            vec![f64::NAN; 3],
            vec![f64::NAN; 3],
        ))
        .series(Series::line("", x, y).dashed())
        .hline(f64::NAN, "ignored");
    let paths = render(&fig, &dir.join("nan")).unwrap();
    let img = check_outputs(&paths, fig.size, "NaN gaps");
    assert_title_text(&img);
}

#[test]
fn log_axis_skips_non_positive_values() {
    let dir = temp_dir("log");
    let x: Vec<f64> = (0..50).map(|i| i as f64).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|&k| if k < 3.0 { -k } else { (-0.3 * k).exp() })
        .collect();
    let fig = Figure::new("Energy decay", "shell", "E (J)")
        .series(Series::line("E", x, y))
        .log_y();
    let paths = render(&fig, &dir.join("log")).unwrap();
    let img = check_outputs(&paths, fig.size, "Energy decay");
    assert_title_text(&img);
    // decade labels use superscripts
    let svg = std::fs::read_to_string(&paths[1]).unwrap();
    assert!(svg.contains("10⁻"), "no decade labels in svg");
}

#[test]
fn points_outside_fixed_ranges_are_clipped() {
    let dir = temp_dir("clip");
    let fig = Figure::new("Clipped", "x", "y")
        .series(Series::line(
            "wild",
            [-10.0, 0.0, 0.5, 10.0],
            [1e9, 0.5, -1e9, 0.5],
        ))
        .series(Series::markers("out", [100.0], [100.0]))
        .x_range(0.0, 1.0)
        .y_range(0.0, 1.0)
        .legend(Legend::LowerLeft);
    let paths = render(&fig, &dir.join("clip")).unwrap();
    let img = check_outputs(&paths, fig.size, "Clipped");
    // nothing coloured may leak into the right margin (x > frame right edge)
    let w = img.width();
    for y in 60..img.height() - 80 {
        for x in w - 6..w {
            let p = img.get_pixel(x, y);
            assert!(
                p[0] > 200 && p[1] > 200 && p[2] > 200,
                "leak at ({x}, {y}): {p:?}"
            );
        }
    }
}

#[test]
fn mismatched_lengths_name_the_series() {
    let dir = temp_dir("mismatch");
    let fig = Figure::new("Bad", "x", "y")
        .series(Series::line("fine", [0.0, 1.0], [0.0, 1.0]))
        .series(Series::line("broken series", [0.0, 1.0, 2.0], [0.0, 1.0]));
    let err = render(&fig, &dir.join("bad")).unwrap_err();
    match &err {
        PlotError::LengthMismatch {
            series,
            x_len,
            y_len,
            ..
        } => {
            assert_eq!(series, "broken series");
            assert_eq!((*x_len, *y_len), (3, 2));
        }
        other => panic!("unexpected error {other:?}"),
    }
    assert!(err.to_string().contains("broken series"));
    // validation happens before any file is written
    assert!(!dir.join("bad.png").exists());
    assert!(!dir.join("bad.svg").exists());
}

#[test]
fn empty_figures_are_errors() {
    let dir = temp_dir("empty");
    let err = render(&Figure::new("Nothing", "x", "y"), &dir.join("e")).unwrap_err();
    assert!(matches!(err, PlotError::Empty { .. }), "{err:?}");
    let fig = Figure::new("All NaN", "x", "y").series(Series::line("n", [f64::NAN], [1.0]));
    assert!(matches!(
        render(&fig, &dir.join("e")),
        Err(PlotError::Empty { .. })
    ));
    // with explicit ranges an empty frame is allowed
    let fig = Figure::new("Frame only", "x", "y")
        .x_range(0.0, 1.0)
        .y_range(0.0, 1.0)
        .hline(0.5, "level");
    render(&fig, &dir.join("frame")).unwrap();
}

#[test]
fn unwritable_output_is_an_io_error() {
    let dir = temp_dir("io");
    let blocker = dir.join("file");
    std::fs::write(&blocker, b"x").unwrap();
    let fig = Figure::new("T", "x", "y").series(Series::line("", [0.0, 1.0], [0.0, 1.0]));
    let err = render(&fig, &blocker.join("sub/fig")).unwrap_err();
    assert!(matches!(err, PlotError::Io { .. }), "{err:?}");
}

#[test]
fn grid_of_panels() {
    let dir = temp_dir("grid");
    let (x, y) = sine(100);
    let figs: Vec<Figure> = (0..3)
        .map(|k| {
            Figure::new(format!("panel {k}"), "t", "y")
                .series(Series::line("s", x.clone(), y.clone()).color(k))
                .size(400, 300)
        })
        .collect();
    let paths = render_grid(&figs, 2, Some("Grid title"), &dir.join("grid")).unwrap();
    let img = image::open(&paths[0]).unwrap().to_rgb8();
    // 2 columns x 2 rows of 400x300 plus a title band
    assert_eq!(img.width(), 800);
    assert!(img.height() > 600 && img.height() < 700, "{}", img.height());
    check_outputs(&paths, img.dimensions(), "Grid title");
    assert_title_text(&img);
    let svg = std::fs::read_to_string(&paths[1]).unwrap();
    for k in 0..3 {
        assert!(svg.contains(&format!("panel {k}")));
    }
    assert!(matches!(
        render_grid(&figs, 0, None, &dir.join("g0")),
        Err(PlotError::InvalidData { .. })
    ));
    assert!(matches!(
        render_grid(&[], 2, None, &dir.join("g1")),
        Err(PlotError::Empty { .. })
    ));
    let bad = vec![Figure::new("bad", "x", "y").series(Series::line("b", [0.0], [0.0, 1.0]))];
    assert!(matches!(
        render_grid(&bad, 1, None, &dir.join("g2")),
        Err(PlotError::LengthMismatch { .. })
    ));
}

#[test]
fn waterfall_with_highlight() {
    let dir = temp_dir("waterfall");
    let t: Vec<f64> = (0..300).map(|i| i as f64 * 0.1).collect();
    let mut wf = Waterfall::new("Histories", "t (ms)", "w (mm)", 1.0);
    for k in 0..12 {
        let y: Vec<f64> = t
            .iter()
            .map(|&s| -1.0 / (1.0 + (-(s - 2.0 * k as f64)).exp()))
            .collect();
        let mut tr = Trace::new(format!("shell {k}"), t.clone(), y);
        if k == 5 {
            tr = tr.highlight();
        }
        wf.push(tr);
    }
    let paths = render_waterfall(&wf, &dir.join("wf")).unwrap();
    let img = check_outputs(&paths, wf.auto_size(), "Histories");
    assert_title_text(&img);
    let svg = std::fs::read_to_string(&paths[1]).unwrap();
    assert!(svg.contains("shell 0") && svg.contains("shell 5"));
    // the highlighted trace has its own colour (vermillion) in the PNG
    let orange = img
        .pixels()
        .filter(|p| p[0] > 180 && p[1] > 60 && p[1] < 130 && p[2] < 60)
        .count();
    assert!(orange > 300, "highlight colour missing ({orange} px)");

    // many traces: labels are thinned but rendering works
    let mut many = Waterfall::new("Many", "t", "w", 0.2);
    for k in 0..150 {
        many.push(Trace::new(format!("{k}"), t.clone(), vec![0.0; t.len()]));
    }
    render_waterfall_sized(&many, (700, 500), &dir.join("many")).unwrap();

    let bad = Waterfall::new("Bad", "t", "w", 1.0).trace(Trace::new("odd", [0.0, 1.0], [0.0]));
    match render_waterfall(&bad, &dir.join("bad")) {
        Err(PlotError::LengthMismatch { series, .. }) => assert_eq!(series, "odd"),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        render_waterfall(&Waterfall::new("None", "t", "w", 1.0), &dir.join("none")),
        Err(PlotError::Empty { .. })
    ));
}

#[test]
fn heatmap_with_missing_and_shaded_cells() {
    let dir = temp_dir("heatmap");
    let x: Vec<f64> = (0..20).map(|i| i as f64 * 0.1).collect();
    let y: Vec<f64> = (0..15).map(|i| 1.0 + i as f64 * 0.5).collect();
    let z: Vec<Vec<Option<f64>>> = y
        .iter()
        .enumerate()
        .map(|(iy, &yy)| {
            x.iter()
                .enumerate()
                .map(|(ix, &xx)| {
                    if (ix + iy) % 7 == 0 {
                        None
                    } else {
                        Some(xx * yy)
                    }
                })
                .collect()
        })
        .collect();
    let shade: Vec<Vec<bool>> = y
        .iter()
        .map(|&yy| x.iter().map(|&xx| xx < 0.3 * yy - 0.2).collect())
        .collect();
    let hm = Heatmap::new("Front speed map", "h/R", "damping", x.clone(), y.clone(), z)
        .shade(shade, "monostable")
        .colorbar_label("speed (m/s)");
    let paths = render_heatmap(&hm, &dir.join("hm")).unwrap();
    let img = check_outputs(&paths, plot::HEATMAP_SIZE, "Front speed map");
    assert_title_text(&img);
    let svg = std::fs::read_to_string(&paths[1]).unwrap();
    assert!(svg.contains("monostable") && svg.contains("speed (m/s)"));
    // viridis extremes appear: dark purple and yellow
    let purple = img.pixels().any(|p| p[0] < 80 && p[1] < 20 && p[2] > 70);
    let yellow = img.pixels().any(|p| p[0] > 230 && p[1] > 210 && p[2] < 60);
    assert!(purple && yellow);

    // all missing still renders (blank map)
    let blank = Heatmap::new("Blank", "x", "y", [0.0, 1.0], [0.0], vec![vec![None, None]]);
    render_heatmap(&blank, &dir.join("blank")).unwrap();

    // shape errors
    let bad = Heatmap::new("Bad", "x", "y", x, y, vec![vec![Some(1.0)]]);
    match render_heatmap(&bad, &dir.join("bad")) {
        Err(PlotError::InvalidData { reason, .. }) => assert!(reason.contains("rows"), "{reason}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn many_series_and_large_sizes() {
    let dir = temp_dir("many");
    let (x, _) = sine(50);
    let mut fig = Figure::new("Twelve series", "x", "y").size(1600, 1000);
    for k in 0..12 {
        let y: Vec<f64> = x.iter().map(|v| v * k as f64).collect();
        fig.push(Series::line(format!("k = {k}"), x.clone(), y).with_markers());
    }
    let paths = render(&fig, &dir.join("big")).unwrap();
    let img = check_outputs(&paths, (1600, 1000), "Twelve series");
    assert_title_text(&img);
}

#[test]
fn tiny_and_huge_values() {
    let dir = temp_dir("scales");
    for (name, scale) in [("tiny", 1e-9), ("huge", 1e12), ("const", 0.0)] {
        let (x, y) = sine(40);
        let y: Vec<f64> = y.iter().map(|v| 3.0 + v * scale).collect();
        let title = format!("A sine of amplitude {scale:e} about 3 ({name})");
        let fig = Figure::new(&title, "x", "y").series(Series::line(name, x, y));
        let paths = render(&fig, &dir.join(name)).unwrap();
        let img = check_outputs(&paths, fig.size, &title);
        assert_title_text(&img);
        // the series is drawn: dark pixels inside the plotting area
        assert!(
            dark_pixels(&img, 100, 100, 700, 450) > 50,
            "{name}: nothing drawn"
        );
    }
    let title = "A single point at (2, 3) with automatic ranges";
    let fig = Figure::new(title, "x", "y").series(Series::markers("p", [2.0], [3.0]));
    let paths = render(&fig, &dir.join("single")).unwrap();
    let img = check_outputs(&paths, fig.size, title);
    assert_title_text(&img);
}

#[test]
fn renders_from_several_threads_and_large_series() {
    let dir = temp_dir("threads");
    let n = 200_000;
    let x: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|t| (t * 3.0).sin() + 0.1 * (t * 97.0).sin())
        .collect();
    let start = std::time::Instant::now();
    std::thread::scope(|s| {
        for k in 0..3 {
            let (x, y, dir) = (&x, &y, &dir);
            s.spawn(move || {
                let fig = Figure::new(format!("thread {k}"), "t", "y")
                    .series(Series::line("signal", x.clone(), y.clone()).color(k));
                let paths = render(&fig, &dir.join(&format!("t{k}"))).unwrap();
                let img = check_outputs(&paths, fig.size, &format!("thread {k}"));
                assert_title_text(&img);
            });
        }
    });
    println!("3 figures of {n} points in {:?}", start.elapsed());
}
