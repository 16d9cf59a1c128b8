//! Running the QEMU firmware (`cargo qemu-m0`, `cargo qemu-m4f`, and the
//! gallery's own build, `cargo qemu-m0-gallery`, `cargo qemu-m4f-gallery`)
//! and reading what it prints.
//!
//! The firmware prints `fixray-<kind> key=value …` lines; this module keeps
//! every such line as a [`Record`], reads the `fixray-bench` ones (one per
//! variant) into [`BenchLine`]s, and the `fixray-bench-gallery` ones (one
//! per scene of `fixray::scenes::Gallery`, drawn by the default renderer)
//! into [`GalleryLine`]s. Flash sizes are taken from a `flash_bytes` key
//! wherever it appears: on the bench line itself, or on a `fixray-flash
//! target=… variant=… flash_bytes=…` line.

use std::collections::BTreeMap;
use std::env;
use std::fmt;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A Cortex-M target the firmware runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Target {
    /// `thumbv6m-none-eabi` (Cortex-M0) on QEMU's mps2-an385.
    M0,
    /// `thumbv7em-none-eabihf` (Cortex-M4F) on QEMU's mps2-an386.
    M4F,
}

impl Target {
    /// Both targets.
    pub const ALL: [Target; 2] = [Target::M0, Target::M4F];

    /// The cargo alias that builds and runs the firmware for it (the
    /// variants: `fixray-bench` lines and the rest).
    pub fn alias(self) -> &'static str {
        match self {
            Target::M0 => "qemu-m0",
            Target::M4F => "qemu-m4f",
        }
    }

    /// The cargo alias that builds and runs the gallery's own firmware for
    /// it (`fixray-bench-gallery` lines): an ELF apart from the variants',
    /// so that their counts do not depend on the gallery.
    pub fn gallery_alias(self) -> &'static str {
        match self {
            Target::M0 => "qemu-m0-gallery",
            Target::M4F => "qemu-m4f-gallery",
        }
    }

    /// What the firmware prints as `target=`.
    pub fn printed(self) -> &'static str {
        match self {
            Target::M0 => "thumbv6m",
            Target::M4F => "thumbv7em",
        }
    }

    /// A short label: `M0`, `M4F`.
    pub fn label(self) -> &'static str {
        match self {
            Target::M0 => "M0",
            Target::M4F => "M4F",
        }
    }
}

/// One `fixray-<kind> key=value …` line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Record {
    /// What follows `fixray-`: `bench`, `flash`, `calibrate`, …
    pub kind: String,
    /// The `key=value` pairs, in any order.
    pub fields: BTreeMap<String, String>,
}

impl Record {
    /// The value of `key`, if present.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.fields.get(key).map(String::as_str)
    }
}

/// Every `fixray-…` line of `output`; other lines (cargo's, QEMU's) are
/// skipped, and so are words without `=` on a record line.
pub fn parse_records(output: &str) -> Vec<Record> {
    output
        .lines()
        .filter_map(|line| {
            let mut words = line.split_whitespace();
            let kind = words.next()?.strip_prefix("fixray-")?.to_owned();
            let fields = words
                .filter_map(|word| word.split_once('='))
                .map(|(key, value)| (key.to_owned(), value.to_owned()))
                .collect();
            Some(Record { kind, fields })
        })
        .collect()
}

/// One variant's measurement on one target.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchLine {
    /// `variant=`.
    pub variant: String,
    /// `instructions=`: the frame, the display's own work left out.
    pub instructions: u64,
    /// `per_px=`: that over the frame's pixels.
    pub per_px: f64,
    /// `checksum=`: CRC-32 of the Rgb565 frame.
    pub checksum: u32,
    /// `stack_bytes=`: the stack high-water mark.
    pub stack_bytes: Option<u64>,
    /// `flash_bytes=`, from the bench line or a `fixray-flash` line.
    pub flash_bytes: Option<u64>,
}

/// One gallery scene's measurement on one target: a
/// `fixray-bench-gallery` line (the default renderer, `fixray::Renderer`).
#[derive(Clone, Debug, PartialEq)]
pub struct GalleryLine {
    /// `scene=`: the scene's `Gallery::name`.
    pub scene: String,
    /// `size=`: width and height.
    pub size: (u32, u32),
    /// `instructions=`: the frame, the display's own work left out.
    pub instructions: u64,
    /// `per_px=`: that over the frame's pixels.
    pub per_px: f64,
    /// `checksum=`: CRC-32 of the Rgb565 frame.
    pub checksum: u32,
    /// `stack_bytes=`: the stack high-water mark.
    pub stack_bytes: Option<u64>,
    /// `fast=`: `Renderer::is_fast()`, false when the whole frame was
    /// traced per pixel.
    pub fast: bool,
}

/// A line the firmware printed that this module cannot read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError(pub String);

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ParseError {}

fn field<T, E>(
    record: &Record,
    key: &str,
    parse: impl Fn(&str) -> Result<T, E>,
) -> Result<T, ParseError> {
    let value = record
        .get(key)
        .ok_or_else(|| ParseError(format!("fixray-{} line without {key}=", record.kind)))?;
    parse(value).map_err(|_| {
        ParseError(format!(
            "fixray-{} line: cannot read {key}={value}",
            record.kind
        ))
    })
}

fn optional_u64(record: &Record, key: &str) -> Result<Option<u64>, ParseError> {
    record
        .get(key)
        .map(|_| field(record, key, str::parse::<u64>))
        .transpose()
}

/// The `fixray-bench` lines of `target` in `records`, by variant name, with
/// any `fixray-flash` line's `flash_bytes` for the same target and variant
/// merged in. Lines of another target are ignored.
pub fn bench_lines(
    records: &[Record],
    target: Target,
) -> Result<BTreeMap<String, BenchLine>, ParseError> {
    let mine = |record: &&Record| record.get("target") == Some(target.printed());
    let mut lines = BTreeMap::new();
    for record in records.iter().filter(mine).filter(|r| r.kind == "bench") {
        let variant = field(record, "variant", str::parse::<String>)?;
        let line = BenchLine {
            variant: variant.clone(),
            instructions: field(record, "instructions", str::parse::<u64>)?,
            per_px: field(record, "per_px", str::parse::<f64>)?,
            checksum: field(record, "checksum", |v| u32::from_str_radix(v, 16))?,
            stack_bytes: optional_u64(record, "stack_bytes")?,
            flash_bytes: optional_u64(record, "flash_bytes")?,
        };
        if lines.insert(variant.clone(), line).is_some() {
            return Err(ParseError(format!(
                "two fixray-bench lines for target={} variant={variant}",
                target.printed()
            )));
        }
    }
    // Only `fixray-flash` lines: a `fixray-bench-gallery` line also says
    // `variant=fast`, and must not lend that variant a figure.
    for record in records.iter().filter(mine).filter(|r| r.kind == "flash") {
        let (Some(variant), Some(_)) = (record.get("variant"), record.get("flash_bytes")) else {
            continue;
        };
        let flash = optional_u64(record, "flash_bytes")?;
        if let Some(line) = lines.get_mut(variant) {
            line.flash_bytes = line.flash_bytes.or(flash);
        }
    }
    Ok(lines)
}

/// `WxH` as numbers.
fn parse_size(value: &str) -> Result<(u32, u32), ()> {
    let (width, height) = value.split_once('x').ok_or(())?;
    Ok((
        width.parse().map_err(|_| ())?,
        height.parse().map_err(|_| ())?,
    ))
}

/// The `fixray-bench-gallery` lines of `target` in `records`, by scene
/// name. Lines of another target are ignored; two lines for one scene are
/// an error.
pub fn gallery_lines(
    records: &[Record],
    target: Target,
) -> Result<BTreeMap<String, GalleryLine>, ParseError> {
    let mut lines = BTreeMap::new();
    let mine = records
        .iter()
        .filter(|record| record.kind == "bench-gallery")
        .filter(|record| record.get("target") == Some(target.printed()));
    for record in mine {
        let scene = field(record, "scene", str::parse::<String>)?;
        let line = GalleryLine {
            scene: scene.clone(),
            size: field(record, "size", parse_size)?,
            instructions: field(record, "instructions", str::parse::<u64>)?,
            per_px: field(record, "per_px", str::parse::<f64>)?,
            checksum: field(record, "checksum", |v| u32::from_str_radix(v, 16))?,
            stack_bytes: optional_u64(record, "stack_bytes")?,
            fast: field(record, "fast", str::parse::<bool>)?,
        };
        if lines.insert(scene.clone(), line).is_some() {
            return Err(ParseError(format!(
                "two fixray-bench-gallery lines for target={} scene={scene}",
                target.printed()
            )));
        }
    }
    Ok(lines)
}

/// The workspace root: the parent of this crate's manifest directory.
pub fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).to_path_buf()
}

/// `qemu-system-arm` on `PATH`, if it is there.
pub fn qemu_on_path() -> Option<PathBuf> {
    let path = env::var_os("PATH")?;
    env::split_paths(&path)
        .map(|dir| dir.join("qemu-system-arm"))
        .find(|candidate| candidate.is_file())
}

/// The cargo that runs us (`$CARGO`, which cargo sets for `cargo run` and
/// `cargo test`), else `cargo` from `PATH`.
pub fn cargo() -> PathBuf {
    env::var_os("CARGO").map_or_else(|| PathBuf::from("cargo"), PathBuf::from)
}

/// Why a firmware run gave no figures.
#[derive(Debug)]
pub enum RunError {
    /// `qemu-system-arm` is not on `PATH`.
    NoQemu,
    /// cargo could not be started.
    Spawn(std::io::Error),
    /// `cargo qemu-…` exited with a failure.
    Failed {
        /// The command.
        command: String,
        /// Its exit status.
        status: std::process::ExitStatus,
        /// Its stdout and the end of its stderr.
        output: String,
    },
    /// It printed something this module cannot read.
    Parse(ParseError),
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::NoQemu => write!(
                f,
                "qemu-system-arm not found on PATH; install it (Debian: apt-get install -y qemu-system-arm)"
            ),
            RunError::Spawn(err) => write!(f, "cannot start {}: {err}", cargo().display()),
            RunError::Failed {
                command,
                status,
                output,
            } => write!(f, "`{command}` failed ({status}):\n{output}"),
            RunError::Parse(err) => write!(f, "cannot read the firmware's output: {err}"),
        }
    }
}

impl std::error::Error for RunError {}

/// What a target's two firmware runs (`cargo qemu-…`, then `cargo
/// qemu-…-gallery`) printed.
#[derive(Clone, Debug)]
pub struct TargetRun {
    /// The target.
    pub target: Target,
    /// The commands, as a person would type them.
    pub command: String,
    /// Every `fixray-…` line, the variants' run's first.
    pub records: Vec<Record>,
    /// The `fixray-bench` lines of the variants' run, by variant name.
    pub bench: BTreeMap<String, BenchLine>,
    /// The `fixray-bench-gallery` lines of the gallery's run, by scene
    /// name.
    pub gallery: BTreeMap<String, GalleryLine>,
}

/// The last `lines` lines of `text`.
fn tail(text: &str, lines: usize) -> String {
    let all: Vec<&str> = text.lines().collect();
    all[all.len().saturating_sub(lines)..].join("\n")
}

/// Runs `cargo <alias>` in `root` and returns the `fixray-…` lines it
/// printed.
fn run_alias(root: &Path, alias: &str) -> Result<Vec<Record>, RunError> {
    let output = Command::new(cargo())
        .arg(alias)
        .current_dir(root)
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("CARGO_BUILD_TARGET_DIR")
        .output()
        .map_err(RunError::Spawn)?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    if !output.status.success() {
        return Err(RunError::Failed {
            command: format!("cargo {alias}"),
            status: output.status,
            output: format!("{stdout}{}", tail(&stderr, 30)),
        });
    }
    // Semihosting output goes to QEMU's stdout; read both streams anyway.
    Ok(parse_records(&format!("{stdout}\n{stderr}")))
}

/// Builds and runs the firmware for `target` from `root`, the variants'
/// (`cargo qemu-m0` or `cargo qemu-m4f`) and then the gallery's (`cargo
/// qemu-m0-gallery` or `cargo qemu-m4f-gallery`), and reads their output:
/// the bench lines from the first, the gallery lines from the second.
///
/// The firmware is its own workspace with its own target directories
/// (`firmware/qemu/target`, and `firmware/qemu/target/gallery` for the
/// gallery), so this does not wait for the build lock of a `cargo test` or
/// `cargo run` that called it; `CARGO_TARGET_DIR` is removed from the
/// children's environment so that it stays so.
pub fn run(root: &Path, target: Target) -> Result<TargetRun, RunError> {
    if qemu_on_path().is_none() {
        return Err(RunError::NoQemu);
    }
    let command = format!(
        "cargo {} && cargo {}",
        target.alias(),
        target.gallery_alias()
    );
    let mut records = run_alias(root, target.alias())?;
    let gallery_records = run_alias(root, target.gallery_alias())?;
    let bench = bench_lines(&records, target).map_err(RunError::Parse)?;
    let gallery = gallery_lines(&gallery_records, target).map_err(RunError::Parse)?;
    records.extend(gallery_records);
    Ok(TargetRun {
        target,
        command,
        records,
        bench,
        gallery,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const OUTPUT: &str = "\
   Compiling fixray v0.1.0
     Running `qemu-system-arm …`
fixray-calibrate target=thumbv6m iterations=1000000 ok=true
fixray-bench target=thumbv6m scene=table size=240x240 variant=i32f32 instructions=812264160 per_px=14101.8 checksum=272C01F9 stack_bytes=4392
fixray-bench target=thumbv6m scene=table size=240x240 variant=i16f16-sat instructions=380495360 per_px=6605.8 checksum=6776133A stack_bytes=3336 flash_bytes=9000
fixray-flash target=thumbv6m variant=i32f32 flash_bytes=12345
fixray-flash target=thumbv7em variant=i32f32 flash_bytes=999
";

    #[test]
    fn reads_bench_lines_and_merges_flash_lines() {
        let records = parse_records(OUTPUT);
        assert_eq!(records.len(), 5);
        assert_eq!(records[0].kind, "calibrate");
        let lines = bench_lines(&records, Target::M0).unwrap();
        assert_eq!(lines.len(), 2);
        let default = &lines["i32f32"];
        assert_eq!(default.instructions, 812_264_160);
        assert_eq!(default.per_px, 14101.8);
        assert_eq!(default.checksum, 0x272C_01F9);
        assert_eq!(default.stack_bytes, Some(4392));
        assert_eq!(default.flash_bytes, Some(12345));
        assert_eq!(lines["i16f16-sat"].flash_bytes, Some(9000));
        // The M4F flash line has no bench line to go with.
        assert!(bench_lines(&records, Target::M4F).unwrap().is_empty());
    }

    #[test]
    fn reads_gallery_lines_by_scene_and_keeps_them_out_of_the_variants() {
        let records = parse_records(
            "\
fixray-bench target=thumbv6m scene=table size=240x240 variant=fast instructions=1717440 per_px=29.8 checksum=A5E12403 stack_bytes=13620 flash_bytes=107122
fixray-bench-gallery target=thumbv6m scene=table size=240x240 variant=fast instructions=1717440 per_px=29.8 checksum=A5E12403 stack_bytes=13620 fast=true
fixray-bench-gallery target=thumbv6m scene=snowman size=240x240 variant=fast instructions=678183200 per_px=11774.0 checksum=AF34F9C5 stack_bytes=15544 fast=false
fixray-bench-gallery target=thumbv7em scene=snowman size=240x240 variant=fast instructions=259705960 per_px=4508.8 checksum=AF34F9C5 stack_bytes=11748 fast=false
",
        );
        let bench = bench_lines(&records, Target::M0).unwrap();
        assert_eq!(bench.keys().collect::<Vec<_>>(), ["fast"]);
        assert_eq!(bench["fast"].instructions, 1_717_440);
        let gallery = gallery_lines(&records, Target::M0).unwrap();
        assert_eq!(gallery.keys().collect::<Vec<_>>(), ["snowman", "table"]);
        let snowman = &gallery["snowman"];
        assert_eq!(snowman.size, (240, 240));
        assert_eq!(snowman.instructions, 678_183_200);
        assert_eq!(snowman.per_px, 11774.0);
        assert_eq!(snowman.checksum, 0xAF34_F9C5);
        assert_eq!(snowman.stack_bytes, Some(15544));
        assert!(!snowman.fast);
        assert!(gallery["table"].fast);
        assert_eq!(gallery_lines(&records, Target::M4F).unwrap().len(), 1);
    }

    #[test]
    fn a_bad_or_repeated_gallery_line_is_an_error() {
        let line = "fixray-bench-gallery target=thumbv6m scene=sunk size=240x240 variant=fast \
                    instructions=1 per_px=1.0 checksum=0000000A stack_bytes=1 fast=";
        let err = gallery_lines(&parse_records(&format!("{line}maybe")), Target::M0).unwrap_err();
        assert!(err.0.contains("fast=maybe"), "{err}");
        let twice = format!("{line}true\n{line}false\n");
        let err = gallery_lines(&parse_records(&twice), Target::M0).unwrap_err();
        assert!(err.0.contains("two fixray-bench-gallery lines"), "{err}");
        let err = gallery_lines(
            &parse_records(&line.replace("240x240", "240").replace("fast=", "fast=true")),
            Target::M0,
        )
        .unwrap_err();
        assert!(err.0.contains("size=240"), "{err}");
    }

    #[test]
    fn a_bad_value_is_an_error_that_names_it() {
        let records = parse_records(
            "fixray-bench target=thumbv7em variant=x instructions=1 per_px=1 checksum=XYZ",
        );
        let err = bench_lines(&records, Target::M4F).unwrap_err();
        assert!(err.0.contains("checksum=XYZ"), "{err}");
    }
}
