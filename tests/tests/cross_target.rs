//! The fixed-point variants draw the same frame on Cortex-M0, Cortex-M4F
//! and the host, bit for bit: the checksum the QEMU firmware prints for
//! each (`cargo qemu-m0`, `cargo qemu-m4f`) equals the host render's.
//!
//! Needs `qemu-system-arm` (and the thumb rustup targets). Without it the
//! test says "skipped" and passes, except on CI (`CI` set), where it fails:
//! CI must install QEMU. The `f32` variants' checksums are printed, not
//! asserted: IEEE `f32` is deterministic too, but only the integer formats
//! promise it.
//!
//! The firmware is its own Cargo workspace with its own target directory
//! (`firmware/qemu/target`), so building it from inside `cargo test` does
//! not wait on the build lock of the `cargo test` that runs this.

use std::io::Write;
use std::thread;

use fixray_tests::report::{frame_checksum, qemu, Target, Variant, FRAME_SIZE};

/// Writes to stderr past libtest's capture (which takes only `print!` and
/// `eprint!`), so that a plain `cargo test` shows it.
fn say(text: &str) {
    let _ = std::io::stderr().write_all(text.as_bytes());
}

fn on_ci() -> bool {
    std::env::var("CI").is_ok_and(|value| !matches!(value.as_str(), "" | "0" | "false"))
}

#[test]
fn fixed_point_frames_are_bit_identical_on_m0_m4f_and_host() {
    if qemu::qemu_on_path().is_none() {
        assert!(
            !on_ci(),
            "qemu-system-arm not found on PATH, and CI is set: CI must install \
             qemu-system-arm (Debian: apt-get install -y qemu-system-arm) so that \
             this test runs"
        );
        say("skipped: qemu-system-arm not found on PATH (install it to run this test)\n");
        return;
    }

    // Both firmware runs at once; the host frames meanwhile.
    let root = qemu::workspace_root();
    let runs = Target::ALL.map(|target| {
        let root = root.clone();
        thread::spawn(move || qemu::run(&root, target))
    });
    let (width, height) = FRAME_SIZE;
    let host = Variant::ALL.map(|variant| frame_checksum(&variant.render(width, height)));
    let runs = runs.map(|handle| {
        handle
            .join()
            .expect("a firmware thread panicked")
            .unwrap_or_else(|err| panic!("{err}"))
    });

    let mut failures = Vec::new();
    let mut report = String::from("checksums (CRC-32 of the Rgb565 frame):\n");
    for (variant, host) in Variant::ALL.into_iter().zip(host) {
        let sums = runs
            .each_ref()
            .map(|run| run.bench.get(variant.name()).map(|line| line.checksum));
        let show =
            |sum: Option<u32>| sum.map_or_else(|| "(no line)".to_owned(), |s| format!("{s:08X}"));
        let equal = sums.iter().all(|&sum| sum == Some(host));
        let verdict = match (variant.is_fixed_point(), equal) {
            (_, true) => "equal",
            (true, false) => "NOT EQUAL",
            (false, false) => "not equal (f32: reported, not required)",
        };
        report += &format!(
            "  {:<14} M0 {}  M4F {}  host {host:08X}  {verdict}\n",
            variant.name(),
            show(sums[0]),
            show(sums[1]),
        );
        if variant.is_fixed_point() && !equal {
            for (run, sum) in runs.iter().zip(sums) {
                match sum {
                    None => failures.push(format!(
                        "`{}` printed no fixray-bench line for variant={}",
                        run.command,
                        variant.name()
                    )),
                    Some(sum) if sum != host => failures.push(format!(
                        "{}: {} checksum {sum:08X}, host {host:08X}",
                        variant.name(),
                        run.target.label()
                    )),
                    Some(_) => {}
                }
            }
        }
    }
    say(&report);
    assert!(
        failures.is_empty(),
        "fixed-point frames differ between targets:\n  {}",
        failures.join("\n  ")
    );
}
