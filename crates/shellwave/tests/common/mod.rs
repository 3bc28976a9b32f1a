//! What the CLI test files share: running the binary and a fresh
//! temporary folder per test.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `shellwave` binary with `args`.
pub fn shellwave(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shellwave"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// `$TMP/shellwave-GROUP-PID-NAME`, removed if it exists (not created).
pub fn tmp(group: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shellwave-{group}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}
