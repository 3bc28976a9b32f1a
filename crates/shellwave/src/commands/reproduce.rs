//! `shellwave reproduce --out DIR [--quick]`: every figure of the study
//! (spec section 6) with one command.
//!
//! * Each figure is drawn by [`crate::figures::make`] into `DIR`; the
//!   FE analyses, maps, sweeps and array runs behind it are records under
//!   `DIR/records/`, keyed by their inputs (mesh, grid, drive), so a re-run
//!   draws from them and computes only what is missing, and a killed run
//!   loses only the point in progress.
//! * Before the full double-shell maps and the tunable shells of fig7 run,
//!   their records are seeded from those shipped in `data/fe/` (made by
//!   the same code, with the command in `data/README.md`) where there are
//!   none yet; `--no-seed` computes them from scratch (about 40 minutes
//!   per map and 13 minutes for fig7 on two cores).
//! * After each figure, `DIR/summary.json` and `DIR/index.html` are
//!   rewritten: the page shows every figure with its captions and key
//!   numbers, and says which could not be drawn and why. Figures of an
//!   earlier run in `DIR` at the same detail stay on the page when `--only`
//!   redraws a few.
//! * `--quick` draws a coarse version of everything ([`Detail::Quick`]).
//!
//! A figure that fails does not stop the others; the command exits
//! non-zero at the end if any failed. Figures that cannot be drawn yet
//! ([`figures::UNAVAILABLE`]) are listed with the reason and do not count
//! as failures.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use crate::figures::{self, Detail, FIGURES};

/// Arguments of `shellwave reproduce`.
#[derive(Debug, clap::Args)]
pub struct ReproduceArgs {
    /// output folder (figures, records/, index.html, summary.json)
    #[arg(long, default_value = "out/reproduce")]
    pub out: PathBuf,
    /// a coarse version of everything (coarser FE meshes, small maps, short kink runs)
    #[arg(long)]
    pub quick: bool,
    /// only these figures (comma-separated names, see `shellwave figure --list`)
    #[arg(long, value_delimiter = ',', value_name = "NAMES")]
    pub only: Vec<String>,
    /// do not seed the records of the double-shell maps and the tunable
    /// shells from those shipped in data/fe
    #[arg(long)]
    pub no_seed: bool,
}

/// Records shipped in `data/fe/` that seed a full run's: (figure, file
/// under `records/`, its text, where it came from). The double-shell maps
/// of fig4 and fig6-double, and fig7's three tunable-shell analyses.
const SEEDS: &[(&str, &str, &str, &str)] = &[
    (
        "fig4",
        "fig4/map.csv",
        include_str!("../../../../data/fe/map-double-ratio/map.csv"),
        "data/fe/map-double-ratio/map.csv",
    ),
    (
        "fig6-double",
        "fig6-double/map.csv",
        include_str!("../../../../data/fe/map-double-mm/map.csv"),
        "data/fe/map-double-mm/map.csv",
    ),
    (
        "fig7",
        "tunable_fill0ul_mesh32x4g0r0.2_cap32x2g0r0.2_k10_c0.0001.json",
        include_str!(
            "../../../../data/fe/tunable/tunable_fill0ul_mesh32x4g0r0.2_cap32x2g0r0.2_k10_c0.0001.json"
        ),
        "data/fe/tunable/tunable_fill0ul_mesh32x4g0r0.2_cap32x2g0r0.2_k10_c0.0001.json",
    ),
    (
        "fig7",
        "tunable_fill10000ul_mesh32x4g0r0.2_cap32x2g0r0.2_k10_c0.0001.json",
        include_str!(
            "../../../../data/fe/tunable/tunable_fill10000ul_mesh32x4g0r0.2_cap32x2g0r0.2_k10_c0.0001.json"
        ),
        "data/fe/tunable/tunable_fill10000ul_mesh32x4g0r0.2_cap32x2g0r0.2_k10_c0.0001.json",
    ),
    (
        "fig7",
        "tunable_fill20000ul_mesh32x4g0r0.2_cap32x2g0r0.2_k10_c0.0001.json",
        include_str!(
            "../../../../data/fe/tunable/tunable_fill20000ul_mesh32x4g0r0.2_cap32x2g0r0.2_k10_c0.0001.json"
        ),
        "data/fe/tunable/tunable_fill20000ul_mesh32x4g0r0.2_cap32x2g0r0.2_k10_c0.0001.json",
    ),
];

/// What happened to one figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Drawn.
    Ok,
    /// Its computation or drawing failed (the error is recorded).
    Failed,
    /// It cannot be drawn yet (the reason is recorded).
    Unavailable,
}

/// One figure in `summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Entry {
    /// figure name (`fig1` ...)
    pub name: String,
    /// what it shows
    pub description: String,
    /// outcome
    pub status: Status,
    /// why it failed or cannot be drawn
    pub error: Option<String>,
    /// wall time of this figure in the run that drew it, s
    pub wall_s: f64,
    /// image files, relative to the output folder
    pub files: Vec<String>,
    /// captions and titles of its images
    pub captions: Vec<String>,
    /// key numbers behind it
    pub numbers: serde_json::Map<String, serde_json::Value>,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Summary {
    /// shellwave version
    pub version: String,
    /// full or quick
    pub detail: Detail,
    /// wall time of the last run, s
    pub wall_s: f64,
    /// record folders seeded from data/fe in the last run
    pub seeded: Vec<String>,
    /// one entry per figure, in the order of the study
    pub figures: Vec<Entry>,
    /// the headline results against the study ([`crate::verdicts`]),
    /// from the figures' records
    #[serde(default)]
    pub verdicts: Vec<crate::verdicts::Verdict>,
}

/// Runs the command.
pub fn run(args: ReproduceArgs) -> Result<()> {
    let detail = Detail::from_quick(args.quick);
    for n in &args.only {
        if !FIGURES.iter().any(|f| f.0 == n) {
            bail!(
                "--only: unknown figure '{n}' (known: {})",
                FIGURES.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
            );
        }
    }
    let selected: Vec<(&str, &str)> = FIGURES
        .iter()
        .filter(|f| args.only.is_empty() || args.only.iter().any(|n| n == f.0))
        .copied()
        .collect();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create output folder {}", args.out.display()))?;
    let started = Instant::now();
    let mut summary = Summary {
        version: env!("CARGO_PKG_VERSION").to_string(),
        detail,
        wall_s: 0.0,
        seeded: Vec::new(),
        figures: previous_entries(&args.out, detail),
        verdicts: Vec::new(),
    };
    if detail == Detail::Full && !args.no_seed {
        summary.seeded = seed(&args.out, &selected)?;
    }
    let total = selected.len();
    for (i, (name, description)) in selected.iter().enumerate() {
        eprintln!("[{}/{total}] {name}: {description}", i + 1);
        let entry = draw(name, description, &args.out, detail);
        match entry.status {
            Status::Ok => eprintln!(
                "[{}/{total}] {name}: done in {:.1} s ({} files)",
                i + 1,
                entry.wall_s,
                entry.files.len()
            ),
            Status::Failed => eprintln!(
                "[{}/{total}] {name}: FAILED after {:.1} s: {}",
                i + 1,
                entry.wall_s,
                entry.error.as_deref().unwrap_or("")
            ),
            Status::Unavailable => eprintln!(
                "[{}/{total}] {name}: not drawn: {}",
                i + 1,
                entry.error.as_deref().unwrap_or("")
            ),
        }
        summary.figures.retain(|e| e.name != *name);
        summary.figures.push(entry);
        sort_entries(&mut summary.figures);
        summary.wall_s = started.elapsed().as_secs_f64();
        write_outputs(&summary, &args.out)?;
    }
    summary.wall_s = started.elapsed().as_secs_f64();
    write_outputs(&summary, &args.out)?;
    let failed: Vec<&str> = summary
        .figures
        .iter()
        .filter(|e| e.status == Status::Failed && selected.iter().any(|s| s.0 == e.name))
        .map(|e| e.name.as_str())
        .collect();
    println!(
        "reproduce ({}): {} figures in {:.1} s; {} drawn, {} failed, {} not available",
        match detail {
            Detail::Full => "full",
            Detail::Quick => "quick",
        },
        total,
        summary.wall_s,
        summary
            .figures
            .iter()
            .filter(|e| e.status == Status::Ok)
            .count(),
        failed.len(),
        summary
            .figures
            .iter()
            .filter(|e| e.status == Status::Unavailable)
            .count(),
    );
    println!("  {}", args.out.join("index.html").display());
    println!("  {}", args.out.join("summary.json").display());
    if !failed.is_empty() {
        bail!(
            "{} figure(s) failed: {} (errors in summary.json and index.html; a re-run \
             reuses every record already computed)",
            failed.len(),
            failed.join(", ")
        );
    }
    Ok(())
}

/// Draws one figure; failures (errors and panics) become the entry's error.
fn draw(name: &str, description: &str, out: &Path, detail: Detail) -> Entry {
    let mut entry = Entry {
        name: name.to_string(),
        description: description.to_string(),
        status: Status::Ok,
        error: None,
        wall_s: 0.0,
        files: Vec::new(),
        captions: Vec::new(),
        numbers: serde_json::Map::new(),
    };
    if let Some((_, why)) = figures::UNAVAILABLE.iter().find(|u| u.0 == name) {
        entry.status = Status::Unavailable;
        entry.error = Some(why.to_string());
        return entry;
    }
    let t0 = Instant::now();
    let result = crate::catch_panic(|| figures::make(name, out, detail));
    entry.wall_s = t0.elapsed().as_secs_f64();
    match result {
        Ok(made) => {
            entry.files = made
                .files
                .iter()
                .map(|f| relative(f, out))
                .collect::<Vec<_>>();
            entry.captions = made.captions;
            entry.numbers = made.numbers;
        }
        Err(e) => {
            entry.status = Status::Failed;
            entry.error = Some(format!("{e:#}"));
        }
    }
    entry
}

/// `path` relative to `base` (as written in the page), `/`-separated.
fn relative(path: &Path, base: &Path) -> String {
    match path.strip_prefix(base) {
        Ok(rel) => rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join("/"),
        Err(_) => path.to_string_lossy().into_owned(),
    }
}

/// Entries of an earlier run in `out` at the same detail whose files still exist.
fn previous_entries(out: &Path, detail: Detail) -> Vec<Entry> {
    let Ok(text) = std::fs::read_to_string(out.join("summary.json")) else {
        return Vec::new();
    };
    let Ok(old) = serde_json::from_str::<Summary>(&text) else {
        return Vec::new();
    };
    if old.detail != detail {
        return Vec::new();
    }
    old.figures
        .into_iter()
        .filter(|e| FIGURES.iter().any(|f| f.0 == e.name))
        .filter(|e| e.files.iter().all(|f| out.join(f).exists()))
        .collect()
}

fn sort_entries(v: &mut [Entry]) {
    v.sort_by_key(|e| {
        FIGURES
            .iter()
            .position(|f| f.0 == e.name)
            .unwrap_or(usize::MAX)
    });
}

/// Writes the shipped records of the selected figures into
/// `out/records/` where there are none yet; returns the files seeded.
fn seed(out: &Path, selected: &[(&str, &str)]) -> Result<Vec<String>> {
    let mut seeded = Vec::new();
    for (fig, rel, text, from) in SEEDS {
        if !selected.iter().any(|s| s.0 == *fig) {
            continue;
        }
        let file = out.join("records").join(rel);
        if file.exists() {
            continue;
        }
        if let Some(dir) = file.parent() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
        }
        std::fs::write(&file, text).with_context(|| format!("cannot write {}", file.display()))?;
        eprintln!("records/{rel} seeded from {from} (--no-seed recomputes it)");
        seeded.push(rel.to_string());
    }
    Ok(seeded)
}

fn write_outputs(summary: &Summary, out: &Path) -> Result<()> {
    let summary = &Summary {
        verdicts: crate::verdicts::verdicts(&summary.figures),
        ..summary.clone()
    };
    crate::output::write_json(summary, &out.join("summary.json"))?;
    let page = index_html(summary);
    let file = out.join("index.html");
    std::fs::write(&file, page).with_context(|| format!("cannot write {}", file.display()))
}

/// Text made safe for HTML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The index page: every figure with its images, captions and key numbers.
/// A small script marks, once the page has loaded, how many images loaded
/// (`data-images-loaded` / `data-images-total` on `<body>`), which the
/// headless-browser test reads.
pub fn index_html(s: &Summary) -> String {
    let mut h = String::new();
    h.push_str(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>shellwave: the figures of the study</title>\n<style>\n\
         body{font-family:DejaVu Sans,Arial,sans-serif;max-width:1200px;margin:2em auto;\
         padding:0 1em;color:#222}\n\
         section{border-top:1px solid #ccc;padding:1em 0}\n\
         img{max-width:100%;border:1px solid #eee;margin:0.5em 0}\n\
         .status-failed{color:#b00}.status-unavailable{color:#a60}\n\
         .verdict-agrees{color:#070}.verdict-disagrees{color:#b00;font-weight:bold}\n\
         .verdict-unavailable{color:#a60}\n\
         table{border-collapse:collapse;font-size:90%}\n\
         td,th{border:1px solid #ddd;padding:2px 8px;text-align:left}\n\
         p.caption{font-size:92%;line-height:1.35}\n</style>\n</head>\n<body>\n",
    );
    let ok = s.figures.iter().filter(|e| e.status == Status::Ok).count();
    h.push_str(&format!(
        "<h1>shellwave {}: the figures of the study</h1>\n<p>Detail: <b>{}</b>. {} of {} \
         figures drawn; last run {:.1} s. Numbers behind each figure: <a href=\"summary.json\">\
         summary.json</a>; records: <code>records/</code>.{}</p>\n<ul>\n",
        esc(&s.version),
        match s.detail {
            Detail::Full => "full",
            Detail::Quick => "quick (coarse meshes, small maps, short kink runs)",
        },
        ok,
        s.figures.len(),
        s.wall_s,
        if s.seeded.is_empty() {
            String::new()
        } else {
            format!(
                " Records seeded from data/fe: {}.",
                esc(&s.seeded.join(", "))
            )
        }
    ));
    for e in &s.figures {
        h.push_str(&format!(
            "<li><a href=\"#{0}\">{0}</a>: {1} <span class=\"status-{2}\">({3})</span></li>\n",
            esc(&e.name),
            esc(&e.description),
            status_text(e.status),
            status_label(e.status)
        ));
    }
    h.push_str("</ul>\n");
    if !s.verdicts.is_empty() {
        h.push_str(
            "<h2 id=\"verdicts\">The results against the study</h2>\n<p>\"Drawn\" above means a \
             figure was made; here each headline number is set against the study's.</p>\n\
             <table><tr><th>result</th><th>figure</th><th>the study</th><th>shellwave</th>\
             <th>verdict</th><th>detail</th><th>why</th></tr>\n",
        );
        for v in &s.verdicts {
            let (class, word) = match v.outcome {
                crate::verdicts::Outcome::Agrees => ("agrees", "agrees"),
                crate::verdicts::Outcome::Disagrees => ("disagrees", "disagrees"),
                crate::verdicts::Outcome::NotComparable => ("unavailable", "not comparable"),
            };
            let why = v
                .docs
                .as_ref()
                .map_or(String::new(), |d| format!("<code>{}</code>", esc(d)));
            h.push_str(&format!(
                "<tr><td>{result}</td><td><a href=\"#{fig}\">{fig}</a></td><td>{study}</td>\
                 <td>{ours}</td><td class=\"verdict-{class}\">{word}</td><td>{detail}</td>\
                 <td>{why}</td></tr>\n",
                result = esc(&v.result),
                fig = esc(&v.figure),
                study = esc(&v.study),
                ours = esc(v.ours.as_deref().unwrap_or("-")),
                detail = esc(&v.detail),
            ));
        }
        h.push_str("</table>\n");
    }
    for e in &s.figures {
        h.push_str(&format!(
            "<section id=\"{0}\">\n<h2>{0}</h2>\n<p>{1}</p>\n",
            esc(&e.name),
            esc(&e.description)
        ));
        match e.status {
            Status::Ok => {}
            _ => h.push_str(&format!(
                "<p class=\"status-{}\"><b>{}:</b> {}</p>\n",
                status_text(e.status),
                match e.status {
                    Status::Failed => "Failed",
                    _ => "Not drawn",
                },
                esc(e.error.as_deref().unwrap_or(""))
            )),
        }
        for f in e.files.iter().filter(|f| f.ends_with(".png")) {
            let svg = format!("{}.svg", f.trim_end_matches(".png"));
            let svg_link = if e.files.contains(&svg) {
                format!(" (<a href=\"{}\">svg</a>)", esc(&svg))
            } else {
                String::new()
            };
            h.push_str(&format!(
                "<figure><img src=\"{0}\" alt=\"{0}\"><figcaption><code>{0}</code>{1}\
                 </figcaption></figure>\n",
                esc(f),
                svg_link
            ));
        }
        for c in &e.captions {
            h.push_str(&format!("<p class=\"caption\">{}</p>\n", esc(c)));
        }
        if !e.numbers.is_empty() {
            h.push_str("<table><tr><th>key number</th><th>value</th></tr>\n");
            for (k, v) in &e.numbers {
                h.push_str(&format!(
                    "<tr><td>{}</td><td>{}</td></tr>\n",
                    esc(k),
                    esc(&number_text(v))
                ));
            }
            h.push_str("</table>\n");
        }
        if e.status == Status::Ok {
            h.push_str(&format!("<p><small>{:.1} s</small></p>\n", e.wall_s));
        }
        h.push_str("</section>\n");
    }
    h.push_str(
        "<script>\nwindow.addEventListener('load', function () {\n\
         var imgs = document.images, n = 0;\n\
         for (var i = 0; i < imgs.length; i++) {\n\
         if (imgs[i].complete && imgs[i].naturalWidth > 0) { n++; }\n\
         else { imgs[i].setAttribute('data-broken', 'true'); }\n}\n\
         document.body.setAttribute('data-images-loaded', String(n));\n\
         document.body.setAttribute('data-images-total', String(imgs.length));\n});\n\
         </script>\n</body>\n</html>\n",
    );
    h
}

/// The status as the page says it: a figure is "drawn", not "ok".
fn status_label(s: Status) -> &'static str {
    match s {
        Status::Ok => "drawn",
        Status::Failed => "failed",
        Status::Unavailable => "not drawn yet",
    }
}

fn status_text(s: Status) -> &'static str {
    match s {
        Status::Ok => "ok",
        Status::Failed => "failed",
        Status::Unavailable => "unavailable",
    }
}

fn number_text(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => format!("{x:.6e}"),
            _ => n.to_string(),
        },
        serde_json::Value::Null => "n/a".into(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_escapes_text_and_lists_every_figure() {
        let s = Summary {
            version: "0".into(),
            detail: Detail::Quick,
            wall_s: 1.0,
            seeded: vec![],
            figures: vec![
                Entry {
                    name: "fig1".into(),
                    description: "a <b> & c".into(),
                    status: Status::Ok,
                    error: None,
                    wall_s: 0.5,
                    files: vec!["fig1-landscapes.png".into(), "fig1-landscapes.svg".into()],
                    captions: vec!["U_b < 1 mJ".into()],
                    numbers: serde_json::Map::from_iter([(
                        "U_b_J".to_string(),
                        serde_json::json!(0.0217),
                    )]),
                },
                Entry {
                    name: "fig7".into(),
                    description: "tunable".into(),
                    status: Status::Unavailable,
                    error: Some("not built".into()),
                    wall_s: 0.0,
                    files: vec![],
                    captions: vec![],
                    numbers: serde_json::Map::new(),
                },
            ],
            verdicts: Vec::new(),
        };
        let s = Summary {
            verdicts: crate::verdicts::verdicts(&s.figures),
            ..s
        };
        let h = index_html(&s);
        // a figure is drawn; a result agrees or not
        assert!(h.contains("(drawn)"), "{h}");
        assert!(h.contains("The results against the study"));
        assert!(h.contains("not comparable"));
        assert!(h.contains("a &lt;b&gt; &amp; c"));
        assert!(h.contains("U_b &lt; 1 mJ"));
        assert!(h.contains("<img src=\"fig1-landscapes.png\""));
        assert!(h.contains("href=\"fig1-landscapes.svg\""));
        assert!(h.contains("2.170000e-2"));
        assert!(h.contains("Not drawn:</b> not built"));
        assert_eq!(h.matches("<section").count(), 2);
    }

    /// The shipped fig7 records are the ones figure 7 looks for: a name
    /// out of step (a new element or contact tag) would make `reproduce`
    /// recompute them (13 minutes) instead of reading them.
    #[test]
    fn the_fig7_seeds_carry_the_record_names_figure_7_reads() {
        use crate::figures::tunable::{fig7_params, record_file, FIG7_PREFILLS};
        let seeds: Vec<&str> = SEEDS
            .iter()
            .filter(|s| s.0 == "fig7")
            .map(|s| s.1)
            .collect();
        assert_eq!(seeds.len(), FIG7_PREFILLS.len());
        for w in FIG7_PREFILLS {
            let file = record_file(Path::new(""), &fig7_params(Detail::Full, w));
            let name = file.to_string_lossy().to_string();
            assert!(
                seeds.contains(&name.as_str()),
                "{name} is not seeded: {seeds:?}"
            );
        }
    }

    #[test]
    fn relative_paths_are_slash_separated() {
        let base = Path::new("/a/b");
        assert_eq!(relative(Path::new("/a/b/c/d.png"), base), "c/d.png");
        assert_eq!(relative(Path::new("/x/y.png"), base), "/x/y.png");
    }
}
