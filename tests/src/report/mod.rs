//! The speed-vs-error report (`cargo speed-vs-error`, which runs
//! `tests/src/bin/report.rs`):
//! every variant's instruction counts on Cortex-M0/M4F under QEMU, its
//! error against the f64 reference, and its host time, in one table
//! (`docs/speed-vs-error.md`) and one plot (`docs/speed-vs-error.svg`).
//!
//! * [`variant`]: the number formats by name, and drawing in each;
//! * [`host`]: a variant against the reference (pixels, `t`, checksum);
//! * [`gallery`]: the gallery scenes, drawn by the default renderer, on
//!   the host (checksum, path, against the reference) and on target;
//! * [`qemu`]: running `cargo qemu-m0` / `cargo qemu-m4f` (and the
//!   gallery's `cargo qemu-m0-gallery` / `cargo qemu-m4f-gallery`) and
//!   reading them;
//! * [`estimates`]: Criterion's host times;
//! * [`markdown`] and [`plot`]: the two outputs.
//!
//! `tests/tests/cross_target.rs` uses [`qemu`], [`variant`] and
//! [`gallery`] too.

pub mod estimates;
pub mod gallery;
pub mod host;
pub mod markdown;
pub mod plot;
pub mod qemu;
pub mod variant;

pub use host::HostFigures;
pub use qemu::{BenchLine, Target};
pub use variant::{frame_checksum, Variant};

use estimates::Estimate;

/// The frame every figure is of: `table` at 240×240, as the firmware draws.
pub const FRAME_SIZE: (u32, u32) = (240, 240);

/// The Criterion group of `tests/benches/render.rs`; its benchmark IDs are
/// [`Variant::name`]s.
pub const BENCH_GROUP: &str = "table-240x240";

/// Everything known about one variant.
#[derive(Clone, Debug)]
pub struct Row {
    /// The host comparison and checksum.
    pub host: HostFigures,
    /// Its `fixray-bench` line on M0, if the firmware printed one.
    pub m0: Option<BenchLine>,
    /// Its `fixray-bench` line on M4F, if the firmware printed one.
    pub m4f: Option<BenchLine>,
    /// The host time per frame, if the benchmark has been run.
    pub host_time: Option<Estimate>,
}

/// Whether a variant's frame is the same on M0, M4F and the host.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ChecksumCheck {
    /// All three checksums are this one.
    Equal(u32),
    /// They are not all equal: M0, M4F, host.
    Differ {
        /// On M0, if printed.
        m0: Option<u32>,
        /// On M4F, if printed.
        m4f: Option<u32>,
        /// On the host.
        host: u32,
    },
    /// A target printed no line for the variant; those that did agree.
    Incomplete {
        /// On M0, if printed.
        m0: Option<u32>,
        /// On M4F, if printed.
        m4f: Option<u32>,
        /// On the host.
        host: u32,
    },
}

impl ChecksumCheck {
    /// Compares the checksums of `m0`, `m4f` (when printed) and `host`.
    pub fn of(m0: Option<u32>, m4f: Option<u32>, host: u32) -> Self {
        let printed = [m0, m4f];
        if printed.iter().flatten().any(|&sum| sum != host) {
            ChecksumCheck::Differ { m0, m4f, host }
        } else if printed.iter().any(Option::is_none) {
            ChecksumCheck::Incomplete { m0, m4f, host }
        } else {
            ChecksumCheck::Equal(host)
        }
    }

    /// True when every checksum printed equals the host's.
    pub fn no_mismatch(&self) -> bool {
        !matches!(self, ChecksumCheck::Differ { .. })
    }
}

impl Row {
    /// The variant.
    pub fn variant(&self) -> Variant {
        self.host.variant
    }

    /// The target's bench line.
    pub fn on(&self, target: Target) -> Option<&BenchLine> {
        match target {
            Target::M0 => self.m0.as_ref(),
            Target::M4F => self.m4f.as_ref(),
        }
    }

    /// The cross-target checksum comparison.
    pub fn checksum_check(&self) -> ChecksumCheck {
        ChecksumCheck::of(
            self.m0.as_ref().map(|line| line.checksum),
            self.m4f.as_ref().map(|line| line.checksum),
            self.host.checksum,
        )
    }
}

/// Indices of the points not dominated by another: none has both at most
/// the cost (`x`, lower is better) and at least the quality (`y`, higher is
/// better), with one of the two strictly. Sorted by `x`.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let dominates = |a: (f64, f64), b: (f64, f64)| a.0 <= b.0 && a.1 >= b.1 && a != b;
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| !points.iter().any(|&other| dominates(other, points[i])))
        .collect();
    front.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
    front
}

/// The UTC calendar date (`YYYY-MM-DD`) of `time`.
pub fn utc_date(time: std::time::SystemTime) -> String {
    let secs = time
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |elapsed| elapsed.as_secs());
    // Days since 1970-01-01 to a civil date (Howard Hinnant's algorithm).
    let z = (secs / 86_400) as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, UNIX_EPOCH};

    #[test]
    fn front_keeps_the_non_dominated_points_by_cost() {
        let points = [(100.0, 99.0), (50.0, 90.0), (200.0, 99.5), (120.0, 95.0)];
        assert_eq!(pareto_front(&points), vec![1, 0, 2]);
        assert_eq!(pareto_front(&[(1.0, 1.0)]), vec![0]);
        // Two equal points dominate neither.
        assert_eq!(pareto_front(&[(1.0, 1.0), (1.0, 1.0)]), vec![0, 1]);
    }

    #[test]
    fn checksum_check_names_what_is_missing_or_different() {
        assert_eq!(
            ChecksumCheck::of(Some(7), Some(7), 7),
            ChecksumCheck::Equal(7)
        );
        assert!(matches!(
            ChecksumCheck::of(None, Some(7), 7),
            ChecksumCheck::Incomplete { .. }
        ));
        let differ = ChecksumCheck::of(None, Some(8), 7);
        assert!(matches!(differ, ChecksumCheck::Differ { .. }));
        assert!(!differ.no_mismatch());
    }

    #[test]
    fn dates() {
        assert_eq!(utc_date(UNIX_EPOCH), "1970-01-01");
        let leap_day = UNIX_EPOCH + Duration::from_secs(951_782_400);
        assert_eq!(utc_date(leap_day), "2000-02-29");
        let day = UNIX_EPOCH + Duration::from_secs(1_767_225_599);
        assert_eq!(utc_date(day), "2025-12-31");
    }
}
