//! The board firmware end to end: `firmware/pico-st7789`, built with
//! `--features emulator`, runs in the RP2040 emulator harness
//! (`tests/emulator`, rp2040js under node), which decodes the panel's
//! ST7789 command stream into frames. Frame k's CRC must equal the host's
//! frame for orbit step k (`fixray-sim --checksum --orbit-step K`), and
//! frame 0 the host's plain `--checksum`. The renderer alone
//! (`--features bench-renderer`) is measured too, and the harness's
//! failures (a panic, a call into the boot ROM, a sleep with nothing to
//! wake it, a hang, a budget too small) are checked to be one clear line
//! and a non-zero exit. The panel firmware streams its rows by DMA, so
//! each frame must take at most 1.3 times the renderer's own cycles, and
//! no write may find the SPI's transmit FIFO full.
//!
//! Needs `node` on `PATH` and `npm ci` run in `tests/emulator` (rp2040js
//! in its `node_modules`), and the `thumbv6m-none-eabi` rustup target.
//! Without node or rp2040js the tests say "skipped" and pass, except on
//! CI (`CI` set), where they fail: CI must install them. Speed figures
//! are printed; the one bound asserted is that ratio (the emulator's
//! cycle counts are the same on every run of the same build).
//!
//! The firmware is its own Cargo workspace with its own target directory,
//! so building it from inside `cargo test` does not wait on the build lock
//! of the `cargo test` that runs this.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};
use std::{env, fs, thread};

use embedded_graphics::pixelcolor::Rgb565;
use embedded_graphics::prelude::*;
use fixray::prelude::*;
use fixray_tests::report::frame_checksum;
use fixray_tests::report::qemu::{cargo, workspace_root};
use fixray_tests::FrameBuffer;

/// The firmware's panel.
const SIZE: (u32, u32) = (240, 240);
/// Frames run on the panel: frame 0 and two orbit steps after it.
const FRAMES: u32 = 3;
/// Generous wall-clock limits: the harness has its own cycle budget, so
/// these only guard against something outside it (a cargo lock held
/// elsewhere, a stuck node).
const BUILD_TIMEOUT: Duration = Duration::from_secs(30 * 60);
const RUN_TIMEOUT: Duration = Duration::from_secs(5 * 60);

/// Writes to stderr past libtest's capture, so that a plain `cargo test`
/// shows it.
fn say(text: &str) {
    let _ = std::io::stderr().write_all(text.as_bytes());
}

fn on_ci() -> bool {
    env::var("CI").is_ok_and(|value| !matches!(value.as_str(), "" | "0" | "false"))
}

fn harness_dir() -> PathBuf {
    workspace_root().join("tests/emulator")
}

/// `node` on `PATH` with rp2040js installed beside the harness, or `None`
/// (with a message; on CI a failure).
fn node() -> Option<PathBuf> {
    let node = env::var_os("PATH").and_then(|path| {
        env::split_paths(&path)
            .map(|dir| dir.join("node"))
            .find(|candidate| candidate.is_file())
    });
    let rp2040js = harness_dir().join("node_modules/rp2040js/package.json");
    let missing = match &node {
        None => Some("node not found on PATH".to_owned()),
        Some(_) if !rp2040js.is_file() => Some(format!(
            "{} not found (run `npm ci` in tests/emulator)",
            rp2040js.display()
        )),
        Some(_) => None,
    };
    if let Some(missing) = missing {
        assert!(
            !on_ci(),
            "{missing}, and CI is set: CI must install node and run `npm ci` in \
             tests/emulator so that the emulator tests run"
        );
        say(&format!("skipped: {missing}\n"));
        return None;
    }
    node
}

/// What a child process did within its time limit.
struct Finished {
    status: ExitStatus,
    stdout: String,
    stderr: String,
}

/// Runs `command` to its end, or kills it after `limit`.
fn run_with_timeout(mut command: Command, limit: Duration) -> Result<Finished, String> {
    let shown = format!("{command:?}");
    let mut child = command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|err| format!("cannot start {shown}: {err}"))?;
    let drain = |mut pipe: Box<dyn Read + Send>| {
        thread::spawn(move || {
            let mut text = Vec::new();
            let _ = pipe.read_to_end(&mut text);
            String::from_utf8_lossy(&text).into_owned()
        })
    };
    let stdout = drain(Box::new(child.stdout.take().expect("piped stdout")));
    let stderr = drain(Box::new(child.stderr.take().expect("piped stderr")));
    let deadline = Instant::now() + limit;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if Instant::now() < deadline => thread::sleep(Duration::from_millis(50)),
            Ok(None) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!("{shown} did not finish in {limit:?}; killed"));
            }
            Err(err) => return Err(format!("waiting for {shown}: {err}")),
        }
    };
    Ok(Finished {
        status,
        stdout: stdout.join().unwrap_or_default(),
        stderr: stderr.join().unwrap_or_default(),
    })
}

/// The two firmware builds, once for all the tests here: the panel
/// firmware (`emulator`) and the renderer alone (`bench-renderer`), each
/// copied out of the shared target directory (both builds write the same
/// ELF path).
struct Builds {
    emulator: PathBuf,
    bench_renderer: PathBuf,
    /// `--features emulator,chrome`: the gallery's `chrome`.
    chrome: PathBuf,
}

fn builds() -> &'static Builds {
    static BUILDS: OnceLock<Result<Builds, String>> = OnceLock::new();
    let built = BUILDS.get_or_init(|| {
        let firmware = workspace_root().join("firmware/pico-st7789");
        let out = firmware.join("target/fixray-tests");
        fs::create_dir_all(&out).map_err(|err| format!("{}: {err}", out.display()))?;
        let build = |feature: &str| -> Result<PathBuf, String> {
            let started = Instant::now();
            let mut command = Command::new(cargo());
            command
                .args(["build", "--release", "--features", feature])
                .current_dir(&firmware)
                .env_remove("CARGO_TARGET_DIR")
                .env_remove("CARGO_BUILD_TARGET_DIR");
            let done = run_with_timeout(command, BUILD_TIMEOUT)?;
            if !done.status.success() {
                return Err(format!(
                    "`cargo build --release --features {feature}` in firmware/pico-st7789 \
                     failed ({}):\n{}",
                    done.status,
                    tail(&done.stderr, 30)
                ));
            }
            let elf = firmware.join("target/thumbv6m-none-eabi/release/pico-st7789");
            let copy = out.join(format!("pico-st7789-{}", feature.replace(',', "-")));
            fs::copy(&elf, &copy).map_err(|err| format!("{}: {err}", elf.display()))?;
            say(&format!(
                "built pico-st7789 --features {feature} in {:.1} s\n",
                started.elapsed().as_secs_f64()
            ));
            Ok(copy)
        };
        // `emulator` last, so that the release ELF left in the firmware's
        // target directory is the one `node tests/emulator/run.mjs` runs
        // by default.
        let bench_renderer = build("bench-renderer")?;
        let chrome = build("emulator,chrome")?;
        Ok(Builds {
            emulator: build("emulator")?,
            bench_renderer,
            chrome,
        })
    });
    match built {
        Ok(builds) => builds,
        Err(err) => panic!("{err}"),
    }
}

fn tail(text: &str, lines: usize) -> String {
    let all: Vec<&str> = text.lines().collect();
    all[all.len().saturating_sub(lines)..].join("\n")
}

/// Runs the harness with `args`; prints how long it took.
fn harness(node: &Path, args: &[&str]) -> Finished {
    let mut command = Command::new(node);
    command
        .arg(harness_dir().join("run.mjs"))
        .args(args)
        .current_dir(harness_dir());
    // The harness reads its options from FIXRAY_EMU_* too: none from here.
    for (key, _) in env::vars_os() {
        if key.to_string_lossy().starts_with("FIXRAY_EMU_") {
            command.env_remove(key);
        }
    }
    let started = Instant::now();
    let done = run_with_timeout(command, RUN_TIMEOUT).unwrap_or_else(|err| panic!("{err}"));
    say(&format!(
        "harness {} ({:.1} s wall):\n{}{}",
        args.join(" "),
        started.elapsed().as_secs_f64(),
        done.stdout,
        done.stderr
    ));
    done
}

/// A `fixray-board` line's `key=value` fields, and its bare words.
struct Line {
    fields: Vec<(String, String)>,
    words: Vec<String>,
}

impl Line {
    fn parse(line: &str) -> Option<Line> {
        let rest = line.strip_prefix("fixray-board ")?;
        let mut fields = Vec::new();
        let mut words = Vec::new();
        let mut chars = rest.chars().peekable();
        loop {
            while chars.next_if(|c| c.is_whitespace()).is_some() {}
            let Some(&first) = chars.peek() else { break };
            let mut token = String::new();
            if first == '"' {
                return None;
            }
            while let Some(c) = chars.next_if(|c| !c.is_whitespace() && *c != '=') {
                token.push(c);
            }
            if chars.next_if_eq(&'=').is_none() {
                words.push(token);
                continue;
            }
            let mut value = String::new();
            if chars.next_if_eq(&'"').is_some() {
                // A JSON string: `\"` and `\\` inside it.
                while let Some(c) = chars.next() {
                    match c {
                        '"' => break,
                        '\\' => value.extend(chars.next()),
                        c => value.push(c),
                    }
                }
            } else {
                while let Some(c) = chars.next_if(|c| !c.is_whitespace()) {
                    value.push(c);
                }
            }
            fields.push((token, value));
        }
        Some(Line { fields, words })
    }

    fn get(&self, key: &str) -> Option<&str> {
        self.fields
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn number(&self, key: &str) -> f64 {
        self.get(key)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("no number {key}= in the line"))
    }
}

fn lines(text: &str) -> Vec<Line> {
    text.lines().filter_map(Line::parse).collect()
}

/// The host's frame for orbit step `step` of `table`, as the firmware
/// renders it (`fixray_demo::renderer_at_step`) and `fixray-sim
/// --checksum --orbit-step K` checksums it. (`fixray::orbit` is there
/// because fixray-sim, a dependency of this crate, turns on `orbit`.)
fn host_checksum_at_step(step: u32) -> u32 {
    let scene = fixray::scenes::table();
    let orbit = fixray_sim::Orbit::new(*scene.camera());
    let camera = orbit
        .camera_at_step(step, fixray::orbit::STEPS_PER_TURN)
        .expect("every orbit step has a valid camera");
    let scene = scene.with_camera(camera).expect("the camera is valid");
    host_checksum(&scene)
}

fn host_checksum<const N: usize>(scene: &fixray::Scene<N>) -> u32 {
    let (width, height) = SIZE;
    let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
    fixray::Renderer::new(scene, Size::new(width, height))
        .expect("table renders at 240x240")
        .draw(&mut frame)
        .unwrap_or_else(|never| match never {});
    frame_checksum(&frame)
}

#[test]
fn the_firmware_draws_the_hosts_frames_in_the_emulator() {
    let Some(node) = node() else { return };
    let builds = builds();
    let elf = builds.emulator.to_string_lossy().into_owned();
    let frames = FRAMES.to_string();
    let done = harness(
        &node,
        &["--elf", &elf, "--board", "pico-st7789", "--frames", &frames],
    );
    assert!(
        done.status.success(),
        "the harness failed ({}):\n{}",
        done.status,
        done.stderr
    );
    let frames: Vec<Line> = lines(&done.stdout)
        .into_iter()
        .filter(|line| line.get("frame").is_some())
        .collect();
    assert_eq!(
        frames.len(),
        FRAMES as usize,
        "expected {FRAMES} frame lines:\n{}",
        done.stdout
    );

    // Frame 0 is the host's plain `--checksum` frame (the scene's own
    // camera), and frame k orbit step k.
    let plain = host_checksum(&fixray::scenes::table());
    let mut report = String::from("frame CRCs, emulator vs host:\n");
    let mut failures = Vec::new();
    for (k, line) in frames.iter().enumerate() {
        let k = k as u32;
        assert_eq!(line.get("board"), Some("pico-st7789"));
        assert_eq!(line.get("frame"), Some(k.to_string().as_str()));
        assert!(line.number("cycles") > 0.0);
        let host = host_checksum_at_step(k);
        let crc = line.get("crc").unwrap_or("(none)");
        let verdict = if crc == format!("{host:08X}") {
            "equal"
        } else {
            "NOT EQUAL"
        };
        report +=
            &format!("  frame {k}: emulator {crc}  host (orbit step {k}) {host:08X}  {verdict}\n");
        if verdict != "equal" {
            failures.push(format!("frame {k}: emulator {crc}, host {host:08X}"));
        }
    }
    say(&report);
    assert_eq!(
        frames[0].get("crc"),
        Some(format!("{plain:08X}").as_str()),
        "frame 0 is not the host's --checksum frame"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `chrome` (feature `chrome`: mirror balls, one with a highlight, each
/// mirror pixel with its bounce) draws the host's frame too: one frame,
/// some 30 million cycles.
#[test]
fn the_firmware_draws_chrome_as_the_host_does() {
    let Some(node) = node() else { return };
    let elf = builds().chrome.to_string_lossy().into_owned();
    let done = harness(
        &node,
        &[
            "--elf",
            &elf,
            "--board",
            "pico-st7789",
            "--frames",
            "1",
            "--budget",
            "2G",
        ],
    );
    assert!(
        done.status.success(),
        "the harness failed ({}):\n{}",
        done.status,
        done.stderr
    );
    let frames: Vec<Line> = lines(&done.stdout)
        .into_iter()
        .filter(|line| line.get("frame").is_some())
        .collect();
    assert_eq!(frames.len(), 1, "expected 1 frame line:\n{}", done.stdout);
    let host = host_checksum(&fixray::scenes::CHROME);
    say(&format!(
        "chrome in the emulator: {} cycles, {} fps at 125 MHz, crc {} (host {host:08X})\n",
        frames[0].get("cycles").unwrap_or("?"),
        frames[0].get("fps").unwrap_or("?"),
        frames[0].get("crc").unwrap_or("?"),
    ));
    assert_eq!(frames[0].get("crc"), Some(format!("{host:08X}").as_str()));
}

#[test]
fn the_renderer_alone_is_measured_in_the_emulator() {
    let Some(node) = node() else { return };
    let builds = builds();
    let elf = builds.bench_renderer.to_string_lossy().into_owned();
    let done = harness(
        &node,
        &[
            "--elf",
            &elf,
            "--board",
            "pico-st7789",
            "--renderer-only",
            "--frames",
            "2",
        ],
    );
    assert!(
        done.status.success(),
        "the harness failed ({}):\n{}",
        done.status,
        done.stderr
    );
    let frames = lines(&done.stdout);
    assert_eq!(frames.len(), 2, "expected 2 renderer-only lines");
    let pixels = f64::from(SIZE.0 * SIZE.1);
    for (k, line) in frames.iter().enumerate() {
        assert!(line.words.iter().any(|word| word == "renderer-only"));
        assert_eq!(line.get("frame"), Some(k.to_string().as_str()));
        let cycles = line.number("cycles");
        let per_pixel = line.number("cycles_per_pixel");
        // A frame that drew nothing takes a few thousand cycles; the
        // renderer's is millions. The figure itself is printed, not judged.
        assert!(
            cycles > pixels,
            "frame {k}: {cycles} cycles, under one a pixel"
        );
        assert!((per_pixel - cycles / pixels).abs() < 0.06);
    }
}

/// The `fixray-board-summary` line's `key=value` fields.
fn summary(stderr: &str) -> Line {
    let line = stderr
        .lines()
        .find_map(|line| line.strip_prefix("fixray-board-summary "))
        .unwrap_or_else(|| panic!("no fixray-board-summary line:\n{stderr}"));
    Line::parse(&format!("fixray-board {line}")).expect("a summary line")
}

/// Most cycles a panel frame may take for each of the renderer's own
/// (issue G's target): the rows go out by DMA while the next ones render,
/// so the panel adds the copy into the line buffers and little else.
const MOST_CYCLES_PER_RENDERER_CYCLE: f64 = 1.3;

#[test]
fn the_panel_keeps_up_with_the_renderer_and_the_dma_keeps_to_the_spi() {
    let Some(node) = node() else { return };
    let builds = builds();
    let frames = FRAMES.to_string();
    let panel = harness(
        &node,
        &[
            "--elf",
            &builds.emulator.to_string_lossy(),
            "--board",
            "pico-st7789",
            "--frames",
            &frames,
        ],
    );
    let alone = harness(
        &node,
        &[
            "--elf",
            &builds.bench_renderer.to_string_lossy(),
            "--board",
            "pico-st7789",
            "--renderer-only",
            "--frames",
            &frames,
        ],
    );
    assert!(
        panel.status.success(),
        "the harness failed:\n{}",
        panel.stderr
    );
    assert!(
        alone.status.success(),
        "the harness failed:\n{}",
        alone.stderr
    );

    // The DMA is paced by the SPI's TX DREQ: no write to the data register
    // finds the transmit FIFO full (the chip would drop it, and the CRCs
    // above would not match).
    let totals = summary(&panel.stderr);
    assert_eq!(
        totals.get("spi_dropped"),
        Some("0"),
        "writes to SPI1's data register were dropped:\n{}",
        panel.stderr
    );

    let panel = lines(&panel.stdout);
    let alone = lines(&alone.stdout);
    assert_eq!(
        panel.len(),
        FRAMES as usize,
        "expected {FRAMES} frame lines"
    );
    assert_eq!(
        alone.len(),
        FRAMES as usize,
        "expected {FRAMES} renderer-only lines"
    );
    let mut report = String::from("frame cycles, panel vs the renderer alone:\n");
    let mut over = Vec::new();
    for (k, (frame, rendered)) in panel.iter().zip(&alone).enumerate() {
        let (cycles, own) = (frame.number("cycles"), rendered.number("cycles"));
        let ratio = cycles / own;
        let busy = frame.get("spi_busy").unwrap_or("?");
        report += &format!(
            "  frame {k}: {cycles} cycles ({:.2} fps), renderer {own}: {ratio:.3}x; SPI busy {busy}\n",
            125e6 / cycles
        );
        if ratio > MOST_CYCLES_PER_RENDERER_CYCLE {
            over.push(format!("frame {k}: {ratio:.3}x the renderer's cycles"));
        }
    }
    say(&report);
    assert!(
        over.is_empty(),
        "over {MOST_CYCLES_PER_RENDERER_CYCLE}x the renderer alone:\n{}",
        over.join("\n")
    );
}

/// The failure line: the last line on stderr, `failed=KIND cycles=N`.
fn failure_line(done: &Finished) -> Line {
    assert_eq!(
        done.status.code(),
        Some(1),
        "expected exit status 1, got {}",
        done.status
    );
    let last = done.stderr.lines().last().unwrap_or("");
    let line = Line::parse(last).unwrap_or_else(|| panic!("no failure line: {last:?}"));
    assert!(line.get("failed").is_some(), "no failed= in {last:?}");
    assert!(line.get("detail").is_some(), "no detail= in {last:?}");
    line
}

#[test]
fn a_budget_too_small_is_one_line_with_the_cycle_count() {
    let Some(node) = node() else { return };
    let builds = builds();
    let elf = builds.emulator.to_string_lossy().into_owned();
    // The panel's init alone takes longer than this (its delays are ~0.3 s).
    let done = harness(
        &node,
        &["--elf", &elf, "--board", "pico-st7789", "--budget", "2M"],
    );
    let line = failure_line(&done);
    assert_eq!(line.get("failed"), Some("no-frame"));
    assert_eq!(line.get("frames"), Some("0"));
    let cycles = line.number("cycles");
    assert!(
        (2e6..2e6 + 100.0).contains(&cycles),
        "stopped at cycle {cycles}, not at the budget of 2M"
    );
    assert!(done.stdout.trim().is_empty(), "no frame lines expected");
}

/// A minimal firmware ELF: the vector table at 0x10000100 (initial SP,
/// reset vector) and `code` (Thumb halfwords) right after it, as one
/// loadable segment.
fn tiny_elf(code: &[u16]) -> Vec<u8> {
    const BASE: u32 = 0x1000_0100;
    let reset = (BASE + 8) | 1;
    let mut image = Vec::new();
    image.extend(0x2000_1000u32.to_le_bytes());
    image.extend(reset.to_le_bytes());
    for halfword in code {
        image.extend(halfword.to_le_bytes());
    }
    let mut elf = Vec::new();
    elf.extend(b"\x7fELF\x01\x01\x01\0\0\0\0\0\0\0\0\0");
    elf.extend(2u16.to_le_bytes()); // ET_EXEC
    elf.extend(40u16.to_le_bytes()); // EM_ARM
    elf.extend(1u32.to_le_bytes());
    elf.extend(reset.to_le_bytes()); // entry
    elf.extend(52u32.to_le_bytes()); // program headers right after this header
    elf.extend(0u32.to_le_bytes()); // no section headers
    elf.extend(0x0500_0200u32.to_le_bytes()); // EABI5, soft float
    elf.extend(52u16.to_le_bytes());
    elf.extend(32u16.to_le_bytes());
    elf.extend(1u16.to_le_bytes());
    elf.extend(40u16.to_le_bytes());
    elf.extend(0u16.to_le_bytes());
    elf.extend(0u16.to_le_bytes());
    let length = image.len() as u32;
    for word in [1, 52 + 32, BASE, BASE, length, length, 5, 4] {
        elf.extend(u32::to_le_bytes(word));
    }
    elf.extend(image);
    elf
}

/// Runs the harness on `tiny_elf(code)` and returns its failure line.
fn tiny_failure(node: &Path, name: &str, code: &[u16], budget: &str) -> Line {
    let dir = env::temp_dir().join(format!("fixray-emulator-test-{}", std::process::id()));
    fs::create_dir_all(&dir).expect("a temporary directory");
    let elf = dir.join(name);
    fs::write(&elf, tiny_elf(code)).expect("write the ELF");
    let done = harness(
        node,
        &[
            "--elf",
            &elf.to_string_lossy(),
            "--budget",
            budget,
            "--frames",
            "1",
        ],
    );
    let _ = fs::remove_file(&elf);
    let _ = fs::remove_dir(&dir);
    let line = failure_line(&done);
    assert_eq!(line.get("board"), Some(name));
    line
}

#[test]
fn a_firmware_that_panics_faults_sleeps_or_hangs_fails_in_one_line() {
    let Some(node) = node() else { return };
    // `b .`: panic-halt's loop.
    let line = tiny_failure(&node, "panics", &[0xe7fe], "1M");
    assert_eq!(line.get("failed"), Some("panic"));
    assert!(line.number("cycles") < 10.0);
    assert_eq!(line.get("pc"), Some("0x10000108"));

    // `movs r0, #0x18; ldrh r0, [r0]; blx r0`: rp2040-hal's ROM lookup.
    let line = tiny_failure(&node, "calls-the-rom", &[0x2018, 0x8800, 0x4780], "1M");
    assert_eq!(line.get("failed"), Some("boot-rom"));
    assert!(line.number("cycles") < 20.0);
    assert!(line
        .get("detail")
        .is_some_and(|d| d.contains("--features emulator")));

    // `udf #1`: a HardFault on the chip.
    let line = tiny_failure(&node, "faults", &[0xde01], "1M");
    assert_eq!(line.get("failed"), Some("fault"));

    // `1: wfi; b 1b`, nothing armed to wake it.
    let line = tiny_failure(&node, "sleeps", &[0xbf30, 0xe7fd], "1M");
    assert_eq!(line.get("failed"), Some("asleep"));

    // `1: nop; b 1b`: runs forever, draws nothing; stopped by the budget.
    let line = tiny_failure(&node, "hangs", &[0xbf00, 0xe7fd], "3M");
    assert_eq!(line.get("failed"), Some("no-frame"));
    assert!(line
        .get("detail")
        .is_some_and(|d| d.contains("drew nothing")));
    let cycles = line.number("cycles");
    assert!(
        (3e6..3e6 + 10.0).contains(&cycles),
        "stopped at cycle {cycles}, not at the budget"
    );
}
