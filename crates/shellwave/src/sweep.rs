//! A resumable parallel sweep: evaluate a grid of points with rayon, append
//! each finished point to a CSV file at once (flushed), and on a re-run
//! compute only the points whose key is not in the file yet. A killed sweep
//! loses at most the points that were running.

use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::{de::DeserializeOwned, Serialize};
use std::collections::HashSet;
use std::fs::OpenOptions;
use std::path::Path;
use std::sync::Mutex;

/// A record of a sweep: serialisable as one CSV row, identified by a key
/// (its first column, `key`).
pub trait SweepRecord: Serialize + DeserializeOwned + Send {
    /// unique key of the point this record belongs to
    fn key(&self) -> String;
}

/// What a sweep did.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepInfo {
    /// points in the grid
    pub total: usize,
    /// points found in the file already
    pub reused: usize,
    /// points computed now
    pub computed: usize,
    /// points that failed (with their errors, also in the file's log)
    pub failed: Vec<(String, String)>,
}

/// Read the records already in `path` (missing file: none). A truncated
/// last line (a crash while writing) is dropped, with everything before it.
pub fn read_records<R: SweepRecord>(path: &Path) -> Result<Vec<R>> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(false)
        .from_path(path)
        .with_context(|| format!("cannot read sweep file {}", path.display()))?;
    let mut out = Vec::new();
    for (i, rec) in rdr.deserialize::<R>().enumerate() {
        match rec {
            Ok(r) => out.push(r),
            // a partial final row from a killed run: ignore it (it is
            // recomputed); anything else is an error
            Err(e) => {
                let is_last = {
                    let text = std::fs::read_to_string(path)?;
                    i + 2 >= text.lines().count()
                };
                if !is_last {
                    bail!("sweep file {}, record {}: {e}", path.display(), i + 1);
                }
            }
        }
    }
    Ok(out)
}

/// Run `f` on every point whose key is not yet in `path`, in parallel,
/// appending each result as soon as it is ready.
pub fn run<P, R, K, F>(
    points: &[P],
    path: &Path,
    key: K,
    f: F,
    label: &str,
) -> Result<(Vec<R>, SweepInfo)>
where
    P: Sync,
    R: SweepRecord,
    K: Fn(&P) -> String + Sync,
    F: Fn(&P) -> Result<R> + Sync,
{
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
        }
    }
    let existing: Vec<R> = read_records(path)?;
    let done: HashSet<String> = existing.iter().map(|r| r.key()).collect();
    // each missing key once (a grid may list a point twice)
    let mut seen = HashSet::new();
    let todo: Vec<&P> = points
        .iter()
        .filter(|p| !done.contains(&key(p)) && seen.insert(key(p)))
        .collect();
    // rewrite the file if its last line was partial, so appends stay valid
    let needs_rewrite = path.exists() && {
        let text = std::fs::read_to_string(path)?;
        !text.is_empty() && !text.ends_with('\n')
    };
    if needs_rewrite {
        let mut w = csv::Writer::from_path(path)?;
        for r in &existing {
            w.serialize(r)?;
        }
        w.flush()?;
    }
    let fresh = !path.exists() || std::fs::metadata(path)?.len() == 0;
    let file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .with_context(|| format!("cannot open sweep file {}", path.display()))?;
    let writer = Mutex::new(
        csv::WriterBuilder::new()
            .has_headers(fresh)
            .from_writer(file),
    );
    let bar = ProgressBar::new(todo.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_prefix(label.to_string());
    let failed = Mutex::new(Vec::new());
    let new: Vec<R> = todo
        .par_iter()
        .filter_map(|p| {
            let r = f(p);
            bar.inc(1);
            match r {
                Ok(rec) => {
                    let mut w = match writer.lock() {
                        Ok(w) => w,
                        Err(poisoned) => poisoned.into_inner(),
                    };
                    let ok = w
                        .serialize(&rec)
                        .and_then(|_| w.flush().map_err(csv::Error::from));
                    if let Err(e) = ok {
                        if let Ok(mut fl) = failed.lock() {
                            fl.push((key(p), format!("cannot write: {e}")));
                        }
                    }
                    Some(rec)
                }
                Err(e) => {
                    if let Ok(mut fl) = failed.lock() {
                        fl.push((key(p), format!("{e:#}")));
                    }
                    None
                }
            }
        })
        .collect();
    bar.finish_and_clear();
    let unique: HashSet<String> = points.iter().map(&key).collect();
    let info = SweepInfo {
        total: unique.len(),
        reused: unique.len() - todo.len(),
        computed: new.len(),
        failed: failed.into_inner().unwrap_or_default(),
    };
    let mut all = existing;
    all.extend(new);
    // grid order
    let order: std::collections::HashMap<String, usize> = points
        .iter()
        .enumerate()
        .map(|(i, p)| (key(p), i))
        .collect();
    all.retain(|r| order.contains_key(&r.key()));
    all.sort_by_key(|r| order.get(&r.key()).copied().unwrap_or(usize::MAX));
    Ok((all, info))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
    struct Rec {
        key: String,
        x: f64,
        y: f64,
    }
    impl SweepRecord for Rec {
        fn key(&self) -> String {
            self.key.clone()
        }
    }

    fn tmp(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("shellwave-sweep-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d.join("sweep.csv")
    }

    #[test]
    fn rerun_computes_only_missing_points() {
        let path = tmp("resume");
        let points: Vec<f64> = (0..12).map(|i| i as f64).collect();
        let key = |x: &f64| format!("x={x}");
        let calls = AtomicUsize::new(0);
        let f = |x: &f64| {
            calls.fetch_add(1, Ordering::SeqCst);
            if *x >= 5.0 && calls.load(Ordering::SeqCst) < 100 {
                // the first run "dies" after 5 points: fail the rest
                bail!("killed");
            }
            Ok(Rec {
                key: format!("x={x}"),
                x: *x,
                y: x * x,
            })
        };
        let (_, info) = run(&points, &path, key, f, "t").unwrap();
        assert_eq!(info.computed, 5);
        assert_eq!(info.failed.len(), 7);
        // simulate a crash mid-write: a partial last line
        let mut text = std::fs::read_to_string(&path).unwrap();
        text.push_str("x=99,1.");
        std::fs::write(&path, text).unwrap();
        calls.store(1000, Ordering::SeqCst);
        let before = calls.load(Ordering::SeqCst);
        let (all, info) = run(&points, &path, key, f, "t").unwrap();
        assert_eq!(info.reused, 5);
        assert_eq!(info.computed, 7);
        assert_eq!(
            calls.load(Ordering::SeqCst) - before,
            7,
            "only the missing points run"
        );
        assert_eq!(all.len(), 12);
        assert!(all
            .iter()
            .enumerate()
            .all(|(i, r)| r.x == i as f64 && r.y == r.x * r.x));
        // a third run computes nothing
        let before = calls.load(Ordering::SeqCst);
        let (_, info) = run(&points, &path, key, f, "t").unwrap();
        assert_eq!(info.computed, 0);
        assert_eq!(calls.load(Ordering::SeqCst), before);
        // the file is valid CSV with one header
        let back: Vec<Rec> = read_records(&path).unwrap();
        assert_eq!(back.len(), 12);
    }
}
