//! The `shellwave` command-line tool as a library: subcommands, scenario
//! files, figures (drawn from result records only), output writers and the
//! resumable sweep runner.

pub mod commands;
pub mod figures;
pub mod output;
pub mod scenario;
pub mod studies;
pub mod sweep;
pub mod verdicts;

/// Runs `f`, turning a panic into the error "panicked: MESSAGE", so that one
/// failed computation (a map point, a figure, an FE analysis) does not take
/// the others with it.
pub fn catch_panic<T>(f: impl FnOnce() -> anyhow::Result<T>) -> anyhow::Result<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|p| {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        Err(anyhow::anyhow!("panicked: {msg}"))
    })
}
