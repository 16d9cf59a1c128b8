//! `docs/speed-vs-error.md`: the table and how each number was obtained.

use std::fmt::Write;

use crate::compare::ErrorUnit;
use crate::report::{gallery, ChecksumCheck, Row, Target, FRAME_SIZE};

/// What the document says about where and when the numbers were taken.
#[derive(Clone, Debug, Default)]
pub struct Context {
    /// The command that wrote the document (`cargo speed-vs-error --bench`).
    pub command: String,
    /// The UTC date of the run.
    pub date: String,
    /// `rustc -V`.
    pub rustc: String,
    /// The first line of `qemu-system-arm --version`.
    pub qemu: String,
    /// The host CPU, for the host times.
    pub host_cpu: String,
    /// The UTC date of the Criterion results, if any.
    pub bench_date: Option<String>,
    /// The flash-size note from the firmware's README, if sizes were given.
    pub flash_note: Option<String>,
}

/// A thousands-separated integer: `812,264,160`.
pub fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, digit) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(digit);
    }
    out
}

/// What the table shows for a missing figure.
pub const MISSING: &str = "—";

fn pair(m0: Option<u64>, m4f: Option<u64>) -> String {
    let show = |v: Option<u64>| v.map_or_else(|| MISSING.to_owned(), thousands);
    if m0.is_none() && m4f.is_none() {
        MISSING.to_owned()
    } else {
        format!("{} / {}", show(m0), show(m4f))
    }
}

/// The checksum cell.
pub fn checksum_cell(check: &ChecksumCheck) -> String {
    let show = |sum: Option<u32>| sum.map_or_else(|| MISSING.to_owned(), |s| format!("{s:08X}"));
    match check {
        ChecksumCheck::Equal(sum) => format!("yes (`{sum:08X}`)"),
        ChecksumCheck::Differ { m0, m4f, host } => format!(
            "**no**: M0 `{}`, M4F `{}`, host `{host:08X}`",
            show(*m0),
            show(*m4f)
        ),
        ChecksumCheck::Incomplete { m0, m4f, host } => {
            let missing: Vec<&str> = [(m0, "M0"), (m4f, "M4F")]
                .iter()
                .filter(|(sum, _)| sum.is_none())
                .map(|(_, label)| *label)
                .collect();
            format!(
                "{MISSING} (no {} line; host `{host:08X}`)",
                missing.join(", ")
            )
        }
    }
}

/// One table row's cells.
pub fn cells(row: &Row) -> Vec<String> {
    let host = &row.host;
    let per_px = |target| {
        row.on(target)
            .map_or_else(|| MISSING.to_owned(), |line| format!("{:.1}", line.per_px))
    };
    let of = |f: fn(&crate::report::BenchLine) -> Option<u64>| {
        pair(row.m0.as_ref().and_then(f), row.m4f.as_ref().and_then(f))
    };
    let unit = match host.comparison.error_unit {
        ErrorUnit::Rgb565Raw => "step",
        ErrorUnit::Rgb888 => "Rgb888 unit",
    };
    let max_error = host.comparison.max_channel_error;
    let t = &host.t_error;
    vec![
        format!("`{}`", row.variant().name()),
        per_px(Target::M0),
        per_px(Target::M4F),
        of(|line| line.flash_bytes),
        of(|line| line.stack_bytes),
        format!("{:.3}", host.comparison.exact_percent()),
        thousands(host.comparison.off_by_more_than_one_step as u64),
        thousands(host.comparison.off_away_from_boundary as u64),
        format!(
            "{max_error} {unit}{}",
            if max_error == 1 { "" } else { "s" }
        ),
        if t.compared == 0 {
            MISSING.to_owned()
        } else {
            format!("{:.1e}", t.max_relative)
        },
        row.host_time
            .map_or_else(|| "not run".to_owned(), |e| format!("{:.2}", e.mean_ms)),
        checksum_cell(&row.checksum_check()),
    ]
}

/// The table's column headers.
pub const HEADERS: [&str; 12] = [
    "variant",
    "M0 instr/px",
    "M4F instr/px",
    "flash bytes M0 / M4F",
    "stack bytes M0 / M4F",
    "exact % (Rgb565)",
    "> 1 step",
    "of those, away from edges",
    "max channel error",
    "max rel. error of t",
    "host ms/frame (host only)",
    "checksum M0 = M4F = host?",
];

/// The markdown table of `rows`.
pub fn table(rows: &[Row]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "| {} |", HEADERS.join(" | "));
    let _ = writeln!(out, "|{}", "---|".repeat(HEADERS.len()));
    for row in rows {
        let _ = writeln!(out, "| {} |", cells(row).join(" | "));
    }
    out
}

/// The gallery table's column headers.
pub const GALLERY_HEADERS: [&str; 11] = [
    "scene",
    "spheres",
    "M0 instr/px",
    "M4F instr/px",
    "stack bytes M0 / M4F",
    "exact % (Rgb565)",
    "> 1 step",
    "of those, away from edges",
    "path",
    "pixels traced per pixel",
    "checksum M0 = M4F = host?",
];

/// One gallery row's cells.
pub fn gallery_cells(row: &gallery::Row) -> Vec<String> {
    let host = &row.host;
    let per_px = |target| {
        row.on(target)
            .map_or_else(|| MISSING.to_owned(), |line| format!("{:.1}", line.per_px))
    };
    let traced = if host.fast {
        thousands(host.traced_per_pixel)
    } else {
        format!("{} (all)", thousands(host.traced_per_pixel))
    };
    vec![
        format!("`{}`", host.entry.name()),
        host.spheres.to_string(),
        per_px(Target::M0),
        per_px(Target::M4F),
        pair(
            row.m0.as_ref().and_then(|line| line.stack_bytes),
            row.m4f.as_ref().and_then(|line| line.stack_bytes),
        ),
        format!("{:.3}", host.comparison.exact_percent()),
        thousands(host.comparison.off_by_more_than_one_step as u64),
        thousands(host.comparison.off_away_from_boundary as u64),
        if host.fast {
            "scanline".to_owned()
        } else {
            "per-pixel frame".to_owned()
        },
        traced,
        checksum_cell(&row.checksum_check()),
    ]
}

/// The markdown table of the gallery's `rows`.
pub fn gallery_table(rows: &[gallery::Row]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "| {} |", GALLERY_HEADERS.join(" | "));
    let _ = writeln!(out, "|{}", "---|".repeat(GALLERY_HEADERS.len()));
    for row in rows {
        let _ = writeln!(out, "| {} |", gallery_cells(row).join(" | "));
    }
    out
}

/// The `t` comparison's figures, per variant.
fn t_table(rows: &[Row]) -> String {
    let mut out = String::from(
        "| variant | pixels compared | left out: other surface | left out: hit vs sky \
         | max rel. error of t | at (col, row) | away from edges \
         | vs spec scene: max | vs spec scene: away from edges |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for row in rows {
        let (t, spec) = (&row.host.t_error, &row.host.t_error_spec);
        if t.compared == 0 {
            let _ = writeln!(
                out,
                "| `{}` | not measured: it computes no `t` | | | | | | | |",
                row.variant().name()
            );
            continue;
        }
        let worst = t
            .worst
            .map_or_else(|| MISSING.to_owned(), |(c, r)| format!("({c}, {r})"));
        let _ = writeln!(
            out,
            "| `{}` | {} | {} | {} | {:.1e} | {worst} | {:.1e} | {:.1e} | {:.1e} |",
            row.variant().name(),
            thousands(t.compared as u64),
            thousands(t.other_surface as u64),
            thousands(t.hit_vs_sky as u64),
            t.max_relative,
            t.max_relative_away,
            spec.max_relative,
            spec.max_relative_away,
        );
    }
    out
}

/// The gallery's section: its table and how each number was obtained.
fn gallery_section(rows: &[gallery::Row], context: &Context) -> String {
    let (width, height) = FRAME_SIZE;
    let pixels = thousands(u64::from(width * height));
    let mut doc = format!(
        "\n## The gallery\n\n\
         Every scene of `fixray::scenes::Gallery` (`cargo sim -- --list-scenes`), \
         drawn by the default renderer, `fixray::Renderer`, at {width}×{height}:\n\n"
    );
    doc.push_str(&gallery_table(rows));
    let _ = write!(
        doc,
        "\n- **M0 / M4F instr/px** and **stack bytes** are the firmware's \
         `fixray-bench-gallery` lines (`cargo qemu-m0-gallery`, `cargo \
         qemu-m4f-gallery`, {qemu}), counted as for `fast` above: \
         `Renderer::new` plus `draw`, the display's own work left out, over \
         {pixels} pixels. The gallery is a firmware build of its own, apart \
         from the variants': with fat LTO, a second caller of a function can \
         change how LLVM inlines it, and `Renderer<N>` for more sphere counts \
         moved the variants' counts (`firmware/qemu/README.md`, \"The \
         gallery\"). Each sphere count (2, 3, 4, 5, 12) has its own \
         out-of-line copy of `fast`'s measured function \
         (`render_fast_n<N>`), so `table`'s row is `fast`'s frame, counted \
         in that build.\n\
         - **exact %, > 1 step, of those away from edges** compare the host's \
         frame (`Renderer::new` and `draw` into a `FrameBuffer<Rgb565>`) with \
         the f64 reference of the same scene as the core holds it \
         (`fixray_tests::ref_scene`: every input as its `I16F16` value), as \
         `cargo test -p fixray-tests --test gallery` does; the measures are \
         those of the first table. (`table` is compared with the spec's \
         decimals there and with its `I16F16` values here, hence figures \
         that can differ slightly.)\n\
         - **path** is `Renderer::is_fast()` (the firmware prints it as \
         `fast=`, and `cargo test -p fixray-tests --test cross_target` checks \
         it against the host's): \"scanline\" where the frame takes the \
         scanline path, \"per-pixel frame\" where it falls back and every \
         pixel is traced by the exact path.\n\
         - **pixels traced per pixel** is `Renderer::traced_pixels()`: all \
         {pixels} for a per-pixel frame; on the scanline path, the pixels \
         its stepped forms cannot decide (a sphere that meets or is shaded \
         by another, or crosses the table, and its shadow then; a row it \
         gives up on; a run with a value outside its formats).\n\
         - **checksum** compares the firmware's CRC-32 of each frame on M0 \
         and M4F with the host's, as for the variants.\n",
        qemu = context.qemu,
    );
    doc
}

/// The whole document.
pub fn document(rows: &[Row], gallery_rows: &[gallery::Row], context: &Context) -> String {
    let (width, height) = FRAME_SIZE;
    let pixels = thousands(u64::from(width * height));
    let mut doc = String::new();
    let _ = write!(
        doc,
        "# Speed vs error of fixray's number formats\n\n\
         *Written by `{command}` on {date} ({rustc}; {qemu}). \
         Do not edit by hand: run it again.*\n\n\
         Every figure is of the standard scene `table` at {width}×{height} \
         ({pixels} pixels), except in the last section, [the gallery](#the-gallery) \
         of scenes drawn by the default renderer. Instructions are counted \
         by QEMU, not cycles (see below).\n\n",
        command = context.command,
        date = context.date,
        rustc = context.rustc,
        qemu = context.qemu,
    );
    doc.push_str(&table(rows));
    doc.push_str(
        "\n![Instructions per pixel on Cortex-M0 against the share of pixels that are not \
         exactly the reference's, one point per variant, with the Pareto \
         front](speed-vs-error.svg)\n\n",
    );
    doc.push_str("## The variants\n\n");
    for row in rows {
        let variant = row.variant();
        let _ = writeln!(
            doc,
            "- `{}`: `{}`{}",
            variant.name(),
            variant.type_path(),
            if variant.is_fixed_point() {
                ""
            } else {
                " (IEEE `f32`, for comparison only)"
            }
        );
    }
    doc.push_str(
        "\nSee `fixray::variants` (`cargo doc -p fixray --open`) for what each one does.\n",
    );
    let _ = write!(
        doc,
        "\n## How each number was obtained\n\n\
         - **M0 / M4F instr/px** come from `cargo qemu-m0` and `cargo qemu-m4f` \
         (the firmware in `firmware/qemu`, release build, run under {qemu} with \
         `-icount shift=0`): the instructions of the set-up (`Renderer::new` for \
         `fast`, `ScanF32Renderer::with_sqrt` for `fast-f32`, \
         `ExactRenderer::in_format` for the number formats) plus \
         `draw` for the frame, with the display's own work (the CRC of \
         each row) left out, divided by {pixels}. **These are instructions, not \
         cycles**: on a real Cortex-M0 or M4F a multiply, a load, a taken branch \
         or a floating-point operation costs different numbers of cycles, so the \
         ratio between two variants in cycles can differ from the one shown. The \
         thumbv6m (M0) binary runs on QEMU's mps2-an385, whose CPU is a \
         Cortex-M3; it executes the same ARMv6-M instructions one for one, so the \
         count is that of the M0 code. The M4F binary (thumbv7em-none-eabihf) \
         runs on mps2-an386 and uses its FPU for the `f32` variants \
         (`fast-f32` also `vsqrt.f32`, which the firmware supplies; the other \
         `f32` variants use libm's software `sqrtf` there). \
         See `firmware/qemu/README.md`.\n\
         - **flash bytes** {flash}\n\
         - **stack bytes**: the stack high-water mark of the measured block, \
         found by painting the stack before the render and scanning it after \
         (the `stack_bytes` of the firmware's line).\n\
         - **exact %, > 1 step, of those away from edges, max channel error** \
         are measured on the host, as `cargo test -p fixray-tests --test \
         accuracy` does for the default: the variant's Rgb565 frame \
         (`Renderer::new`, `ScanF32Renderer::new`, or \
         `ExactRenderer::<3, T>::in_format`, drawn into a \
         `FrameBuffer<Rgb565>`) \
         against the f64 reference tracer of `tests/src/reference.rs` \
         (`render_reference`, `compare_rgb565`), pixel by pixel. \"> 1 step\" \
         counts pixels more than one raw Rgb565 step off in any channel; \"away \
         from edges\" are those of them with no reference boundary (a change of \
         object, checker parity or shadow) in their 3×3 neighbourhood; the \
         maximum channel error is in raw Rgb565 steps. The firmware's \
         frames are the same pixels wherever the checksums agree.\n\
         - **max rel. error of t**: `max |t_core − t_ref| / t_ref`, with \
         `t_core` from `ExactRenderer::hit_t(col, row)` (the scanline \
         renderers, `fast` and `fast-f32`, compute no `t`: not measured) and `t_ref` the reference's \
         `t` of the same pixel (the ray is `eye + t·D` with the spec's \
         unnormalised `D` in both). The reference here traces the scene as \
         the core holds it: the spec's decimals rounded to `I16F16` (2.2 is \
         2.199997 there), so that the figure is the error of the tracing \
         arithmetic alone. Against the spec's exact decimals (last two \
         columns below) every variant shows at least the error of that \
         rounding, a few 10⁻⁶ relative, and more at silhouettes, where `t` is \
         ill-conditioned (a tiny change of the ray moves the root a lot). \
         **Only pixels where both hit the same surface count**: where one shows \
         sky and the other does not, or where the core's `t` belongs to \
         another surface (at a silhouette, the core's ray may catch the \
         surface behind), the pixel is left out. The core does not say what \
         it hit, so its surface is taken to be the one whose reference root \
         along the same ray is nearest its `t` (the table's two checker \
         parities count as one surface). \"Away from edges\" takes only the \
         pixels with no reference boundary in their 3×3 neighbourhood:\n\n",
        qemu = context.qemu,
        pixels = pixels,
        flash = context
            .flash_note
            .as_deref()
            .unwrap_or("are not printed by this firmware yet, hence the dashes."),
    );
    doc.push_str(&indent(&t_table(rows), "  "));
    let bench = match &context.bench_date {
        Some(date) => format!(
            "the results of the last run, written on {date}, on {cpu}",
            cpu = context.host_cpu
        ),
        None => "no results yet, hence \"not run\"".to_owned(),
    };
    let _ = write!(
        doc,
        "\n- **host ms/frame** is Criterion's mean time of the same work (prepare and \
         draw one frame into a `FrameBuffer<Rgb565>`) on the host, from \
         `cargo bench -p fixray-tests --bench render` ({bench}; 20 samples, \
         confidence intervals in `target/criterion/`). It is a \
         host figure only: it says nothing about the microcontrollers, \
         where the instruction counts are what to compare.\n\
         - **checksum M0 = M4F = host?** compares the `checksum` of the \
         firmware's line on each target with that of the host frame: the \
         CRC-32 (zlib) of the frame's raw Rgb565 values, big-endian, row-major \
         (`fixray_sim::checksum_rgb565`, which `fixray-sim --checksum` prints \
         too). The fixed-point variants must give the same frame on every \
         target; `cargo test -p fixray-tests --test cross_target` checks it. \
         For the `f32` variants it is shown, not required. \"{MISSING}\" means \
         the firmware printed no line for that variant.\n\n\
         `cargo speed-vs-error` (an alias of `cargo run --release -p \
         fixray-tests --bin report --`) runs `cargo qemu-m0` and `cargo \
         qemu-m4f` (and the gallery's `cargo qemu-m0-gallery` and `cargo \
         qemu-m4f-gallery`) itself, measures the host figures, and reads the Criterion \
         results if present; `cargo speed-vs-error --bench` runs the \
         benchmark first. The plot `speed-vs-error.svg` has one point per \
         variant that has an M0 count: x is M0 instructions per pixel, y the \
         share of pixels that are not exactly equal to the reference's, both \
         on log scales, so lower left is better; the line joins the variants \
         that no other beats on both (fewer instructions and more \
         exact pixels).\n",
    );
    if !gallery_rows.is_empty() {
        doc.push_str(&gallery_section(gallery_rows, context));
    }
    doc
}

fn indent(text: &str, prefix: &str) -> String {
    text.lines()
        .map(|line| format!("{prefix}{line}\n"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thousands_separates() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(1000), "1,000");
        assert_eq!(thousands(812_264_160), "812,264,160");
    }

    #[test]
    fn a_variant_the_firmware_did_not_print_shows_dashes() {
        use crate::report::host::{measure, References};
        use crate::report::{BenchLine, Variant};
        let host = measure(Variant::Sat16F16, &References::new(24, 18));
        let m4f = BenchLine {
            variant: "i16f16-sat".into(),
            instructions: 1000,
            per_px: 2.3,
            checksum: host.checksum,
            stack_bytes: Some(2000),
            flash_bytes: None,
        };
        let row = Row {
            host,
            m0: None,
            m4f: Some(m4f),
            host_time: None,
        };
        let cells = cells(&row);
        assert_eq!(cells.len(), HEADERS.len());
        assert_eq!(&cells[..5], ["`i16f16-sat`", "—", "2.3", "—", "— / 2,000"]);
        assert_eq!(cells[10], "not run");
        assert!(cells[11].starts_with("— (no M0 line"), "{}", cells[11]);
        let table = table(&[row]);
        assert_eq!(table.lines().count(), 3);
    }

    #[test]
    fn a_gallery_scene_shows_its_path_and_the_pixels_traced() {
        use crate::report::gallery::{measure, Row};
        use crate::report::qemu::GalleryLine;
        use fixray::scenes::Gallery;
        let host = measure(Gallery::Snowman, (48, 36));
        let fast = host.fast;
        let m0 = GalleryLine {
            scene: "snowman".into(),
            size: (48, 36),
            instructions: 1000,
            per_px: 2.3,
            checksum: host.checksum,
            stack_bytes: Some(2000),
            fast,
        };
        let mut row = Row {
            host,
            m0: Some(m0),
            m4f: None,
        };
        let cells = gallery_cells(&row);
        assert_eq!(cells.len(), GALLERY_HEADERS.len());
        assert_eq!(&cells[..5], ["`snowman`", "4", "2.3", "—", "2,000 / —"]);
        // `snowman`'s pixels are all decided by the stepped tests.
        assert!(fast);
        assert_eq!(cells[8], "scanline");
        assert_eq!(cells[9], "0");
        // A frame traced whole says so.
        (row.host.fast, row.host.traced_per_pixel) = (false, 48 * 36);
        let cells = gallery_cells(&row);
        assert_eq!(cells[8], "per-pixel frame");
        assert_eq!(cells[9], "1,728 (all)");
        assert!(cells[10].starts_with("— (no M4F line"), "{}", cells[10]);
        assert_eq!(gallery_table(&[row]).lines().count(), 3);
    }

    #[test]
    fn checksum_cells() {
        assert_eq!(
            checksum_cell(&ChecksumCheck::Equal(0x272C_01F9)),
            "yes (`272C01F9`)"
        );
        let cell = checksum_cell(&ChecksumCheck::of(None, Some(1), 1));
        assert_eq!(cell, "— (no M0 line; host `00000001`)");
    }
}
