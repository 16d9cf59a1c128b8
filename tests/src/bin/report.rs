//! `cargo speed-vs-error [--bench]` (an alias of `cargo run --release -p
//! fixray-tests --bin report --`; `cargo report` is a built-in cargo
//! command, so the alias cannot have that name): regenerates `docs/speed-vs-error.md` and
//! `docs/speed-vs-error.svg`, and prints the table.
//!
//! It runs `cargo qemu-m0` and `cargo qemu-m4f` (instruction counts, stack
//! and checksums on Cortex-M under QEMU; then the gallery's own build,
//! `cargo qemu-m0-gallery` and `cargo qemu-m4f-gallery`), compares every variant's host
//! frame with the f64 reference, reads Criterion's host times if present
//! (`--bench` runs `cargo bench -p fixray-tests --bench render` first), and
//! checks that each fixed-point variant's frame has the same checksum on
//! M0, M4F and the host. The same for every gallery scene
//! (`fixray::scenes::Gallery`, drawn by the default renderer): its own
//! table, from the firmware's `fixray-bench-gallery` lines. Exit status: 0 when all is written and checks out,
//! 1 on a failure (a message says which), 2 on a usage error.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, ExitCode};
use std::time::{Instant, SystemTime};
use std::{fs, thread};

use fixray::scenes::Gallery;
use fixray_tests::report::markdown::{self, Context};
use fixray_tests::report::qemu::{self, RunError, TargetRun};
use fixray_tests::report::{
    estimates, gallery, host, plot, utc_date, ChecksumCheck, Row, Target, Variant, FRAME_SIZE,
};

const USAGE: &str = "\
usage: cargo speed-vs-error [--bench]
       (cargo run --release -p fixray-tests --bin report -- [--bench])

Regenerates docs/speed-vs-error.md and docs/speed-vs-error.svg.
  --bench   run `cargo bench -p fixray-tests --bench render` first
            (otherwise the last results are used, or \"not run\")";

fn main() -> ExitCode {
    let mut bench = false;
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--bench" => bench = true,
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            other => {
                eprintln!("report: unknown argument `{other}`\n{USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    match run(bench) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(message) => {
            eprintln!("report: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Does everything; `Ok(false)` when the documents were written but a
/// fixed-point checksum differs between targets.
fn run(bench: bool) -> Result<bool, String> {
    let started = Instant::now();
    let root = qemu::workspace_root();
    if qemu::qemu_on_path().is_none() {
        return Err(RunError::NoQemu.to_string());
    }
    if bench {
        run_bench(&root)?;
    }

    // Both firmware runs in parallel (QEMU is single-threaded and its counts
    // do not depend on timing), the host comparison meanwhile.
    eprintln!(
        "report: running `cargo qemu-m0 && cargo qemu-m0-gallery` and \
         `cargo qemu-m4f && cargo qemu-m4f-gallery` …"
    );
    let runs = Target::ALL.map(|target| {
        let root = root.clone();
        thread::spawn(move || qemu::run(&root, target))
    });
    let (width, height) = FRAME_SIZE;
    let references = host::References::new(width, height);
    let figures: Vec<_> = Variant::ALL
        .iter()
        .map(|&variant| host::measure(variant, &references))
        .collect();
    let gallery_figures: Vec<_> = Gallery::ALL
        .into_iter()
        .map(|entry| gallery::measure(entry, FRAME_SIZE))
        .collect();
    let mut by_target = BTreeMap::new();
    let mut errors = Vec::new();
    for (target, handle) in Target::ALL.into_iter().zip(runs) {
        let run = handle
            .join()
            .map_err(|_| format!("the thread running `cargo {}` panicked", target.alias()))
            .and_then(|run| run.map_err(|err| err.to_string()))
            .and_then(|run| check_complete(&run).map(|()| run));
        match run {
            Ok(run) => {
                by_target.insert(target, run);
            }
            Err(err) => errors.push(err),
        }
    }
    if !errors.is_empty() {
        return Err(errors.join("\nreport: "));
    }

    let target_dir = estimates::target_dir(&root);
    let mut rows: Vec<Row> = figures
        .into_iter()
        .map(|host| {
            let name = host.variant.name();
            let line = |target| by_target[&target].bench.get(name).cloned();
            Row {
                m0: line(Target::M0),
                m4f: line(Target::M4F),
                host_time: estimates::read(&target_dir, host.variant),
                host,
            }
        })
        .collect();
    rows.sort_by_key(Row::variant);
    let gallery_rows: Vec<gallery::Row> = gallery_figures
        .into_iter()
        .map(|host| {
            let line = |target| by_target[&target].gallery.get(host.entry.name()).cloned();
            gallery::Row {
                m0: line(Target::M0),
                m4f: line(Target::M4F),
                host,
            }
        })
        .collect();

    let mut context = context(&rows);
    context.command = format!(
        "cargo speed-vs-error{}",
        if bench { " --bench" } else { "" }
    );
    let ok = print_checks(&rows) & print_gallery_checks(&gallery_rows);
    let docs = root.join("docs");
    fs::create_dir_all(&docs).map_err(|err| format!("{}: {err}", docs.display()))?;
    let md = docs.join("speed-vs-error.md");
    fs::write(&md, markdown::document(&rows, &gallery_rows, &context))
        .map_err(|err| format!("{}: {err}", md.display()))?;
    let svg = docs.join("speed-vs-error.svg");
    plot::draw(&plot_points(&rows), &subtitle(&context), &svg)?;

    println!("\n{}", markdown::table(&rows));
    println!("{}", markdown::gallery_table(&gallery_rows));
    println!("wrote {} and {}", md.display(), svg.display());
    eprintln!(
        "report: done in {:.0} s",
        started.elapsed().as_secs_f64().round()
    );
    if !ok {
        eprintln!(
            "report: a fixed-point variant's or gallery scene's checksum (or path) \
             differs between targets (see above)"
        );
    }
    Ok(ok)
}

/// `cargo bench -p fixray-tests --bench render`, its output shown as it runs.
fn run_bench(root: &Path) -> Result<(), String> {
    let args = ["bench", "-p", "fixray-tests", "--bench", "render"];
    eprintln!("report: running `cargo {}` …", args.join(" "));
    let status = Command::new(qemu::cargo())
        .args(args)
        .current_dir(root)
        .status()
        .map_err(|err| format!("cannot start cargo: {err}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`cargo {}` failed ({status})", args.join(" ")))
    }
}

/// Fails when a target printed no line for the default variant; other
/// variants missing are shown as "—" and named here.
fn check_complete(run: &TargetRun) -> Result<(), String> {
    let default = Variant::I32F32.name();
    if !run.bench.contains_key(default) {
        return Err(format!(
            "`{}` printed no `fixray-bench target={} … variant={default}` line",
            run.command,
            run.target.printed()
        ));
    }
    for variant in Variant::ALL {
        if !run.bench.contains_key(variant.name()) {
            eprintln!(
                "report: warning: `{}` printed no line for variant={} (shown as \"{}\")",
                run.command,
                variant.name(),
                markdown::MISSING
            );
        }
    }
    for name in run.bench.keys() {
        if Variant::from_name(name).is_none() {
            eprintln!(
                "report: warning: `{}` printed an unknown variant={name} (left out)",
                run.command
            );
        }
    }
    for entry in Gallery::ALL {
        if !run.gallery.contains_key(entry.name()) {
            eprintln!(
                "report: warning: `{}` printed no fixray-bench-gallery line for scene={} \
                 (shown as \"{}\")",
                run.command,
                entry.name(),
                markdown::MISSING
            );
        }
    }
    for name in run.gallery.keys() {
        if Gallery::from_name(name).is_none() {
            eprintln!(
                "report: warning: `{}` printed an unknown gallery scene={name} (left out)",
                run.command
            );
        }
    }
    Ok(())
}

/// Prints each gallery scene's checksums and path; false when a target's
/// checksum or path differs from the host's (the default renderer is fixed
/// point: they must agree).
fn print_gallery_checks(rows: &[gallery::Row]) -> bool {
    let mut ok = true;
    println!("gallery checksums (fixray::Renderer) and paths on M0, M4F and the host:");
    for row in rows {
        let show = |target| {
            row.on(target).map_or_else(
                || markdown::MISSING.to_owned(),
                |l| format!("{:08X}", l.checksum),
            )
        };
        let check = row.checksum_check();
        let paths = row.path_mismatches();
        let verdict = match (&check, paths.is_empty()) {
            (ChecksumCheck::Equal(_), true) => "equal".to_owned(),
            (ChecksumCheck::Incomplete { .. }, true) => {
                "incomplete (a target printed no line)".to_owned()
            }
            (ChecksumCheck::Differ { .. }, _) => "DIFFERENT (must be equal)".to_owned(),
            (_, false) => format!(
                "PATH DIFFERS on {} (is_fast() is {} on the host)",
                paths
                    .iter()
                    .map(|t| t.label())
                    .collect::<Vec<_>>()
                    .join(", "),
                row.host.fast
            ),
        };
        ok &= check.no_mismatch() && paths.is_empty();
        println!(
            "  {:<14} M0 {}  M4F {}  host {:08X}  {verdict}",
            row.host.entry.name(),
            show(Target::M0),
            show(Target::M4F),
            row.host.checksum
        );
    }
    ok
}

/// Prints each variant's checksums; false when a fixed-point one differs.
fn print_checks(rows: &[Row]) -> bool {
    let mut ok = true;
    println!("checksums (CRC-32 of the Rgb565 frame) on M0, M4F and the host:");
    for row in rows {
        let variant = row.variant();
        let show = |target| {
            row.on(target).map_or_else(
                || markdown::MISSING.to_owned(),
                |l| format!("{:08X}", l.checksum),
            )
        };
        let check = row.checksum_check();
        let verdict = match (&check, variant.is_fixed_point()) {
            (ChecksumCheck::Equal(_), _) => "equal",
            (ChecksumCheck::Incomplete { .. }, _) => "incomplete (a target printed no line)",
            (ChecksumCheck::Differ { .. }, true) => "DIFFERENT (fixed point: must be equal)",
            (ChecksumCheck::Differ { .. }, false) => "different (f32: allowed)",
        };
        ok &= check.no_mismatch() || !variant.is_fixed_point();
        println!(
            "  {:<14} M0 {}  M4F {}  host {:08X}  {verdict}",
            variant.name(),
            show(Target::M0),
            show(Target::M4F),
            row.host.checksum
        );
    }
    ok
}

fn plot_points(rows: &[Row]) -> Vec<plot::Point> {
    rows.iter()
        .filter_map(|row| {
            Some(plot::Point {
                label: row.variant().name().to_owned(),
                instructions_per_px: row.m0.as_ref()?.per_px,
                exact_percent: row.host.comparison.exact_percent(),
            })
        })
        .collect()
}

fn subtitle(context: &Context) -> String {
    let (width, height) = FRAME_SIZE;
    format!(
        "scene table, {width}×{height}; instructions counted by QEMU (not cycles); \
         exact pixels vs the f64 reference; {}, {}",
        context.rustc, context.date
    )
}

/// The first line of `program args`' stdout, or `unknown`.
fn first_line(program: &str, args: &[&str]) -> String {
    Command::new(program)
        .args(args)
        .output()
        .ok()
        .and_then(|out| {
            String::from_utf8_lossy(&out.stdout)
                .lines()
                .next()
                .map(str::to_owned)
        })
        .unwrap_or_else(|| format!("{program}: unknown version"))
}

fn context(rows: &[Row]) -> Context {
    let qemu = first_line("qemu-system-arm", &["--version"]);
    // "QEMU emulator version 7.2.x (Debian …)" → "QEMU 7.2.x".
    let qemu = qemu
        .strip_prefix("QEMU emulator version ")
        .and_then(|rest| rest.split_whitespace().next())
        .map_or(qemu.clone(), |version| format!("QEMU {version}"));
    let host_cpu = fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find(|line| line.starts_with("model name"))
                .and_then(|line| line.split_once(':'))
                .map(|(_, name)| name.trim().to_owned())
        })
        .unwrap_or_else(|| "this host".to_owned());
    let bench_date = rows
        .iter()
        .filter_map(|row| row.host_time?.written)
        .min()
        .map(utc_date);
    let any_flash = rows
        .iter()
        .flat_map(|row| [&row.m0, &row.m4f])
        .any(|line| line.as_ref().is_some_and(|l| l.flash_bytes.is_some()));
    Context {
        command: "cargo speed-vs-error".to_owned(),
        date: utc_date(SystemTime::now()),
        rustc: first_line("rustc", &["-V"]),
        qemu,
        host_cpu,
        bench_date,
        flash_note: any_flash.then(|| {
            "are the `flash_bytes` of each variant's line: bytes of the code \
             and named read-only data that `fixray_qemu::render_<variant>` \
             reaches through calls and address references in the ELF that \
             ran, read by `firmware/qemu/flash-sizes.sh` from its symbols and \
             relocations. Compiler support code (soft float, 64-bit multiply \
             and divide, `memcpy`) counts for every variant that calls it; the \
             harness's own code (panic handling, the CRC display) does not. \
             Code shared between variants (the `I32F32` camera set-up, for \
             one) counts in full for each, so the figures do not add up to \
             the ELF's size (`firmware/qemu/README.md`, \"Flash per \
             variant\")."
                .to_owned()
        }),
    }
}
