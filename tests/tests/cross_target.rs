//! The fixed-point variants draw the same frame on Cortex-M0, Cortex-M4F
//! and the host, bit for bit: the checksum the QEMU firmware prints for
//! each (`cargo qemu-m0`, `cargo qemu-m4f`) equals the host render's. So
//! does the 1-bit frame, `table` at 128×64 through `draw_dithered` (the
//! firmware's `fixray-bench-binary` line; checksum as
//! `fixray_sim::checksum_binary`: on white, off black, as Rgb565), and so
//! does every scene of the gallery (`fixray::scenes::Gallery`) drawn by the
//! default renderer at 240×240 (the `fixray-bench-gallery` lines of the
//! gallery's own build, `cargo qemu-m0-gallery`, `cargo qemu-m4f-gallery`),
//! on whichever path it takes, with the host's `is_fast()` as its `fast=`.
//!
//! Needs `qemu-system-arm` (and the thumb rustup targets). Without it the
//! test says "skipped" and passes, except on CI (`CI` set), where it fails:
//! CI must install QEMU. The `f32` variants' checksums are printed, not
//! asserted: IEEE `f32` is deterministic too, but only the integer formats
//! promise it.
//!
//! The firmware is its own Cargo workspace with its own target directories
//! (`firmware/qemu/target`, and `firmware/qemu/target/gallery` for the
//! gallery), so building it from inside `cargo test` does not wait on the
//! build lock of the `cargo test` that runs this.

use std::io::Write;
use std::sync::OnceLock;
use std::thread;

use embedded_graphics::pixelcolor::BinaryColor;
use embedded_graphics::prelude::*;
use fixray::prelude::*;
use fixray::scenes::Gallery;
use fixray_tests::report::qemu::TargetRun;
use fixray_tests::report::{frame_checksum, gallery, qemu, Target, Variant, FRAME_SIZE};
use fixray_tests::FrameBuffer;

/// The 1-bit frame the firmware renders: an SSD1306's 128×64.
const BINARY_SIZE: (u32, u32) = (128, 64);

/// Writes to stderr past libtest's capture (which takes only `print!` and
/// `eprint!`), so that a plain `cargo test` shows it.
fn say(text: &str) {
    let _ = std::io::stderr().write_all(text.as_bytes());
}

fn on_ci() -> bool {
    std::env::var("CI").is_ok_and(|value| !matches!(value.as_str(), "" | "0" | "false"))
}

/// Both targets' firmware runs, once for all the tests here (they run on
/// libtest's threads; the first to ask runs the firmware, the others wait
/// for it). `None`: QEMU is missing, and this is not CI.
fn firmware_runs() -> Option<&'static [TargetRun; 2]> {
    static RUNS: OnceLock<Result<[TargetRun; 2], String>> = OnceLock::new();
    if qemu::qemu_on_path().is_none() {
        assert!(
            !on_ci(),
            "qemu-system-arm not found on PATH, and CI is set: CI must install \
             qemu-system-arm (Debian: apt-get install -y qemu-system-arm) so that \
             this test runs"
        );
        say("skipped: qemu-system-arm not found on PATH (install it to run this test)\n");
        return None;
    }
    let runs = RUNS.get_or_init(|| {
        // Both firmware runs at once.
        let root = qemu::workspace_root();
        let runs = Target::ALL.map(|target| {
            let root = root.clone();
            thread::spawn(move || qemu::run(&root, target))
        });
        let mut done = Vec::new();
        for handle in runs {
            match handle.join() {
                Ok(Ok(run)) => done.push(run),
                Ok(Err(err)) => return Err(err.to_string()),
                Err(_) => return Err("a firmware thread panicked".to_owned()),
            }
        }
        Ok(done.try_into().expect("one run per target"))
    });
    match runs {
        Ok(runs) => Some(runs),
        Err(err) => panic!("{err}"),
    }
}

#[test]
fn fixed_point_frames_are_bit_identical_on_m0_m4f_and_host() {
    // The host frames first: the firmware may be running meanwhile, for
    // the other test.
    let (width, height) = FRAME_SIZE;
    let host = Variant::ALL.map(|variant| frame_checksum(&variant.render(width, height)));
    let Some(runs) = firmware_runs() else {
        return;
    };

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

/// The host's 1-bit frame: `ExactRenderer::new` (`I32F32`) and `draw_dithered`
/// into a Vec-backed `BinaryColor` target, checksummed with on as white
/// and off as black.
fn host_binary_checksum() -> u32 {
    let (width, height) = BINARY_SIZE;
    let scene = fixray::scenes::table();
    let mut frame = FrameBuffer::new(width, height, BinaryColor::Off);
    fixray::ExactRenderer::new(&scene, Size::new(width, height))
        .expect("table renders at 128x64")
        .draw_dithered(&mut frame)
        .unwrap_or_else(|never| match never {});
    fixray_sim::checksum_binary(frame.pixels().iter().copied())
}

#[test]
fn dithered_128x64_frame_is_bit_identical_on_m0_m4f_and_host() {
    let host = host_binary_checksum();
    let Some(runs) = firmware_runs() else {
        return;
    };
    let (width, height) = BINARY_SIZE;
    let mut report =
        format!("1-bit frame {width}x{height} (CRC-32 of on = white, off = black, as Rgb565):\n");
    let mut failures = Vec::new();
    for run in runs {
        let lines: Vec<_> = run
            .records
            .iter()
            .filter(|record| {
                record.kind == "bench-binary" && record.get("target") == Some(run.target.printed())
            })
            .collect();
        let [line] = lines[..] else {
            failures.push(format!(
                "`{}` printed {} fixray-bench-binary lines, not one",
                run.command,
                lines.len()
            ));
            continue;
        };
        let expect = |key: &str, value: &str| {
            (line.get(key) != Some(value)).then(|| {
                format!(
                    "{}: fixray-bench-binary {key}={:?}, expected {value}",
                    run.target.label(),
                    line.get(key)
                )
            })
        };
        failures.extend(expect("size", &format!("{width}x{height}")));
        failures.extend(expect("color", "binary"));
        failures.extend(expect("variant", "i32f32-dithered"));
        let sum = line
            .get("checksum")
            .and_then(|hex| u32::from_str_radix(hex, 16).ok());
        let shown = sum.map_or_else(|| "(none)".to_owned(), |sum| format!("{sum:08X}"));
        report += &format!("  {:<4} {shown}  host {host:08X}\n", run.target.label());
        if sum != Some(host) {
            failures.push(format!(
                "{}: 1-bit checksum {shown}, host {host:08X}",
                run.target.label()
            ));
        }
    }
    say(&report);
    assert!(
        failures.is_empty(),
        "the dithered frame differs between targets:\n  {}",
        failures.join("\n  ")
    );
}

#[test]
fn every_gallery_frame_is_bit_identical_on_m0_m4f_and_host() {
    // The host frames first (fixray::Renderer at 240×240, the checksum the
    // firmware's CrcDisplay computes): the firmware may be running
    // meanwhile, for the other tests.
    let host = Gallery::ALL.map(|entry| gallery::render(entry, FRAME_SIZE));
    let Some(runs) = firmware_runs() else {
        return;
    };
    let (width, height) = FRAME_SIZE;
    let mut failures = Vec::new();
    let mut report = format!(
        "gallery, fixray::Renderer at {width}x{height} (CRC-32 of the Rgb565 frame; \
         instructions per pixel):\n"
    );
    for frame in &host {
        let name = frame.entry.name();
        let sum = frame.checksum();
        let mut shown = Vec::new();
        for run in runs {
            let label = run.target.label();
            let Some(line) = run.gallery.get(name) else {
                failures.push(format!(
                    "`{}` printed no fixray-bench-gallery line for scene={name}",
                    run.command
                ));
                shown.push(format!("{label} (no line)"));
                continue;
            };
            shown.push(format!(
                "{label} {:08X} {:>7.1}/px",
                line.checksum, line.per_px
            ));
            if line.checksum != sum {
                failures.push(format!(
                    "{name}: {label} checksum {:08X}, host {sum:08X}",
                    line.checksum
                ));
            }
            if line.size != FRAME_SIZE {
                failures.push(format!(
                    "{name}: {label} size={}x{}, expected {width}x{height}",
                    line.size.0, line.size.1
                ));
            }
            if line.fast != frame.fast {
                failures.push(format!(
                    "{name}: {label} fast={}, but the host's is_fast() is {}",
                    line.fast, frame.fast
                ));
            }
        }
        report += &format!(
            "  {name:<11} N={:<2} {:<9} {}  host {sum:08X}\n",
            frame.spheres,
            if frame.fast { "scanline" } else { "per-pixel" },
            shown.join("  "),
        );
    }
    for run in runs {
        for scene in run.gallery.keys() {
            if Gallery::from_name(scene).is_none() {
                failures.push(format!(
                    "`{}` printed a fixray-bench-gallery line for scene={scene}, \
                     which is not in Gallery::ALL",
                    run.command
                ));
            }
        }
    }
    say(&report);
    assert!(
        failures.is_empty(),
        "gallery frames differ between targets or are missing:\n  {}",
        failures.join("\n  ")
    );
}

/// The report's reader of the firmware's lines (`cargo speed-vs-error`)
/// keys `fixray-bench` lines by variant: the 1-bit frame's line, which
/// has a kind of its own, and its `fixray-flash` line must stay out of
/// them. (No QEMU needed.)
#[test]
fn the_binary_line_is_not_read_as_a_variant() {
    let output = "\
fixray-bench target=thumbv6m scene=table size=240x240 variant=i32f32 instructions=862843880 per_px=14979.9 checksum=272C01F9 stack_bytes=3488 flash_bytes=48478
fixray-bench-binary target=thumbv6m scene=table size=128x64 variant=i32f32-dithered color=binary instructions=116598960 per_px=14233.3 checksum=92AD9998 stack_bytes=3488 flash_bytes=41578
fixray-flash target=thumbv6m variant=i32f32 flash_bytes=48478 code_bytes=48478 rodata_bytes=0 exclusive_bytes=8462 shared_bytes=32828
fixray-flash target=thumbv6m variant=i32f32-dithered flash_bytes=41578 code_bytes=41578 rodata_bytes=0 exclusive_bytes=8750 shared_bytes=32828
";
    let records = qemu::parse_records(output);
    let lines = qemu::bench_lines(&records, Target::M0).expect("the lines parse");
    assert_eq!(lines.keys().collect::<Vec<_>>(), ["i32f32"]);
    assert_eq!(lines["i32f32"].flash_bytes, Some(48478));
    let binary = records
        .iter()
        .find(|record| record.kind == "bench-binary")
        .expect("the binary line is a record");
    assert_eq!(binary.get("checksum"), Some("92AD9998"));
}

/// Likewise the gallery's lines: they say `variant=fast` too, but have a
/// kind of their own, and must not replace or lend figures to the `fast`
/// variant's line. (No QEMU needed.)
#[test]
fn the_gallery_lines_are_not_read_as_a_variant() {
    let output = "\
fixray-bench target=thumbv7em scene=table size=240x240 variant=fast instructions=1205160 per_px=20.9 checksum=A5E12403 stack_bytes=10572 flash_bytes=97316
fixray-bench-gallery target=thumbv7em scene=table size=240x240 variant=fast instructions=1205200 per_px=20.9 checksum=A5E12403 stack_bytes=10572 fast=true
fixray-bench-gallery target=thumbv7em scene=beside size=240x240 variant=fast instructions=253950480 per_px=4408.9 checksum=F14D33F1 stack_bytes=9916 fast=false flash_bytes=1
fixray-flash target=thumbv7em variant=fast flash_bytes=97316 code_bytes=82492 rodata_bytes=14824 exclusive_bytes=24286 shared_bytes=73030
";
    let records = qemu::parse_records(output);
    let lines = qemu::bench_lines(&records, Target::M4F).expect("the lines parse");
    assert_eq!(lines.keys().collect::<Vec<_>>(), ["fast"]);
    assert_eq!(lines["fast"].instructions, 1_205_160);
    assert_eq!(lines["fast"].checksum, 0xA5E1_2403);
    assert_eq!(lines["fast"].flash_bytes, Some(97316));
    let gallery = qemu::gallery_lines(&records, Target::M4F).expect("the lines parse");
    assert_eq!(gallery.keys().collect::<Vec<_>>(), ["beside", "table"]);
    assert_eq!(gallery["table"].instructions, 1_205_200);
    assert!(!gallery["beside"].fast);
}

/// The counting itself: on both targets the SysTick factor (40
/// instructions per tick under `-icount shift=0`) measures the firmware's
/// 4-instruction asm loop exactly, within two ticks plus the call, and the
/// counter never runs back across wraps. A wrong factor or a QEMU without
/// `-icount` fails here (the firmware also exits non-zero then).
#[test]
fn instruction_counting_is_calibrated_on_both_targets() {
    let Some(runs) = firmware_runs() else { return };
    for run in runs {
        let calibrations: Vec<_> = run
            .records
            .iter()
            .filter(|r| r.kind == "calibrate")
            .collect();
        assert!(
            !calibrations.is_empty(),
            "{}: no fixray-calibrate line",
            run.command
        );
        for line in calibrations {
            let number = |key: &str| -> i64 {
                line.get(key)
                    .and_then(|v| v.parse().ok())
                    .unwrap_or_else(|| panic!("{}: no {key}", run.command))
            };
            let error = number("measured") - number("overhead") - number("expected");
            say(&format!(
                "{}: calibrate expected {} measured {} (tolerance {})\n",
                run.command,
                number("expected"),
                number("measured"),
                number("tolerance")
            ));
            assert!(
                error.abs() <= number("tolerance"),
                "{}: {line:?}",
                run.command
            );
            assert_eq!(line.get("ok"), Some("true"));
        }
        let selftest = run
            .records
            .iter()
            .find(|r| r.kind == "selftest")
            .expect("a fixray-selftest line");
        assert_eq!(
            selftest.get("ok"),
            Some("true"),
            "{}: {selftest:?}",
            run.command
        );
    }
}
