//! `shellwave reproduce`: the index page and summary of a small run
//! (two cheap figures), their images,
//! keeping earlier entries on a partial re-run, bad input, and the page
//! rendered by headless Chromium (skipped, with the reason, where no
//! Chromium is installed).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::shellwave;

use std::path::{Path, PathBuf};
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    common::tmp("reproduce", name)
}

fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("summary.json parses")
}

fn status_of<'a>(s: &'a serde_json::Value, name: &str) -> Option<&'a str> {
    s["figures"]
        .as_array()?
        .iter()
        .find(|e| e["name"] == name)?["status"]
        .as_str()
}

/// The `src` of every `<img>` of the page.
fn image_sources(html: &str) -> Vec<String> {
    html.split("<img src=\"")
        .skip(1)
        .filter_map(|rest| rest.split('"').next())
        .map(|s| s.replace("&amp;", "&"))
        .collect()
}

/// Width and height of a PNG file (from its IHDR chunk).
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(bytes.len() > 24, "{} is too short", path.display());
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is a PNG",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

fn small_run(dir: &Path) {
    let out = shellwave(&[
        "reproduce",
        "--quick",
        "--only",
        "fig9,fig10",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "reproduce failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_small_run_writes_a_page_whose_images_all_exist() {
    let dir = tmp("small");
    small_run(&dir);
    let s = summary(&dir);
    assert_eq!(s["detail"], "quick");
    assert_eq!(s["figures"].as_array().unwrap().len(), 2);
    assert_eq!(status_of(&s, "fig9"), Some("ok"));
    assert_eq!(status_of(&s, "fig10"), Some("ok"));
    let fig10 = s["figures"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["name"] == "fig10")
        .unwrap();
    assert!(fig10["numbers"]["k_N_per_m"].as_f64().unwrap() > 0.0);
    assert!(!fig10["captions"].as_array().unwrap().is_empty());

    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(html.contains("id=\"fig9\"") && html.contains("id=\"fig10\""));
    let srcs = image_sources(&html);
    assert!(srcs.len() >= 2, "images on the page: {srcs:?}");
    for src in &srcs {
        let (w, h) = png_size(&dir.join(src));
        assert!(w >= 200 && h >= 200, "{src}: {w} x {h}");
    }

    // a partial re-run keeps the other figures on the page
    let out = shellwave(&[
        "reproduce",
        "--quick",
        "--only",
        "fig10",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let s = summary(&dir);
    assert_eq!(s["figures"].as_array().unwrap().len(), 2);
    assert_eq!(status_of(&s, "fig9"), Some("ok"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_unknown_figure_is_refused_before_anything_runs() {
    let dir = tmp("unknown");
    let out = shellwave(&[
        "reproduce",
        "--only",
        "fig99",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unknown figure 'fig99'"), "{err}");
    assert!(!dir.join("summary.json").exists());
}

/// A Chromium or Chrome binary: `$SHELLWAVE_CHROMIUM`, or one of the usual
/// names on the PATH.
fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("SHELLWAVE_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let names = [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
        "chrome",
        "chrome-headless-shell",
        "headless_shell",
    ];
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| names.iter().map(move |n| d.join(n)))
        .find(|p| p.is_file())
}

/// Needs Chromium: `#[ignore]`d so that `cargo test` runs without it, run
/// by `.ci/run` (which installs it and fails if it cannot) with
/// `--ignored`, and failing, not skipping, when no browser is found.
#[test]
#[ignore = "needs Chromium (apt-get install chromium, or SHELLWAVE_CHROMIUM); CI runs it"]
fn the_page_renders_in_headless_chromium() {
    let Some(browser) = chromium() else {
        panic!("no Chromium found: set SHELLWAVE_CHROMIUM or put chromium on the PATH");
    };
    let dir = tmp("chromium");
    small_run(&dir);
    let index = dir.join("index.html").canonicalize().unwrap();
    let url = format!("file://{}", index.display());
    let common = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--allow-file-access-from-files",
        "--virtual-time-budget=10000",
    ];
    // the DOM after the load event: the page's script has counted the images
    let out = Command::new(&browser)
        .args(common)
        .arg("--dump-dom")
        .arg(&url)
        .output()
        .expect("chromium runs");
    let dom = String::from_utf8_lossy(&out.stdout);
    let attr = |name: &str| -> Option<usize> {
        let at = dom.find(&format!("{name}=\""))? + name.len() + 2;
        dom[at..].split('"').next()?.parse().ok()
    };
    let (loaded, total) = (attr("data-images-loaded"), attr("data-images-total"));
    assert!(
        total.is_some_and(|t| t >= 2) && loaded == total,
        "images loaded {loaded:?} of {total:?}; stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    // and a screenshot of the page
    let shot = dir.join("screenshot.png");
    let out = Command::new(&browser)
        .args(common)
        .arg(format!("--screenshot={}", shot.display()))
        .arg("--window-size=1280,2400")
        .arg(&url)
        .output()
        .expect("chromium runs");
    assert!(
        shot.exists(),
        "no screenshot; stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (w, h) = png_size(&shot);
    assert!(w >= 1000 && h >= 1000, "screenshot {w} x {h}");
    let _ = std::fs::remove_dir_all(&dir);
}
