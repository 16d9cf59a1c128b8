//! Criterion's results of `cargo bench -p fixray-tests --bench render`.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use crate::report::variant::Variant;
use crate::report::BENCH_GROUP;

/// A host time per frame from Criterion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Mean time per frame, in milliseconds.
    pub mean_ms: f64,
    /// Criterion's confidence interval of the mean, in milliseconds.
    pub interval_ms: (f64, f64),
    /// When the estimate was written.
    pub written: Option<SystemTime>,
}

/// The cargo target directory of the workspace at `root`:
/// `$CARGO_TARGET_DIR` (relative to `root` if relative) or `root/target`.
pub fn target_dir(root: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => root.join(dir),
        None => root.join("target"),
    }
}

/// Where Criterion keeps `variant`'s latest estimates.
pub fn estimates_path(target_dir: &Path, variant: Variant) -> PathBuf {
    target_dir
        .join("criterion")
        .join(BENCH_GROUP)
        .join(variant.name())
        .join("new")
        .join("estimates.json")
}

/// The mean of Criterion's `estimates.json` text, in ms (it is in ns).
pub fn parse_estimates(json: &str) -> Option<Estimate> {
    let value: serde_json::Value = serde_json::from_str(json).ok()?;
    let mean = value.get("mean")?;
    let ns = |v: &serde_json::Value| v.as_f64();
    let interval = mean.get("confidence_interval")?;
    Some(Estimate {
        mean_ms: ns(mean.get("point_estimate")?)? / 1e6,
        interval_ms: (
            ns(interval.get("lower_bound")?)? / 1e6,
            ns(interval.get("upper_bound")?)? / 1e6,
        ),
        written: None,
    })
}

/// `variant`'s estimate from the last benchmark run, if there was one.
pub fn read(target_dir: &Path, variant: Variant) -> Option<Estimate> {
    let path = estimates_path(target_dir, variant);
    let estimate = parse_estimates(&std::fs::read_to_string(&path).ok()?)?;
    let written = std::fs::metadata(&path).and_then(|m| m.modified()).ok();
    Some(Estimate {
        written,
        ..estimate
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_mean_in_milliseconds() {
        let json = r#"{"mean":{"confidence_interval":{"confidence_level":0.95,
            "lower_bound":4900000.0,"upper_bound":5100000.0},
            "point_estimate":5000000.0,"standard_error":1000.0},
            "median":{"point_estimate":1.0}}"#;
        let estimate = parse_estimates(json).unwrap();
        assert_eq!(estimate.mean_ms, 5.0);
        assert_eq!(estimate.interval_ms, (4.9, 5.1));
        assert_eq!(parse_estimates("{}"), None);
    }
}
