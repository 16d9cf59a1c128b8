//! The window, for real: `fixray-sim` on an Xvfb server of its own, and
//! screenshots of its window by `xwd`, held to the headless PNG of the
//! same frame pixel for pixel.
//!
//! Where Xvfb or xwd is missing these tests say "skipped" and pass, except
//! on CI (`CI` set), where they fail: CI must install them (`xvfb`,
//! `x11-apps`). They test the default window (minifb); with the `sdl`
//! feature the window is SDL's, which names no window id.
#![cfg(not(feature = "sdl"))]

use std::{
    env, fs,
    io::{BufRead, BufReader, Read},
    path::PathBuf,
    process::{Child, ChildStdout, Command, Output, Stdio},
    sync::mpsc,
    thread,
    time::{Duration, Instant},
};

const BIN: &str = env!("CARGO_BIN_EXE_fixray-sim");

/// How long a window may take to show its first frame, or a run of
/// `--frames` to end: generous for a loaded CI machine.
const PATIENCE: Duration = Duration::from_secs(30);

fn on_ci() -> bool {
    env::var("CI").is_ok_and(|value| !matches!(value.as_str(), "" | "0" | "false"))
}

/// Whether `tool` is on PATH.
fn found(tool: &str) -> bool {
    env::var_os("PATH")
        .is_some_and(|path| env::split_paths(&path).any(|dir| dir.join(tool).is_file()))
}

/// An Xvfb server on a display number it picked itself, stopped on drop.
struct Xvfb {
    server: Child,
    display: String,
}

impl Xvfb {
    /// The server, or `None` (after saying "skipped") where Xvfb or xwd is
    /// missing and this is not CI.
    fn start(test: &str) -> Option<Self> {
        let missing: Vec<&str> = ["Xvfb", "xwd"]
            .into_iter()
            .filter(|tool| !found(tool))
            .collect();
        if !missing.is_empty() {
            assert!(
                !on_ci(),
                "{} not found on PATH, and CI is set: CI must install xvfb and x11-apps",
                missing.join(" and ")
            );
            eprintln!(
                "{test}: skipped: {} not found on PATH",
                missing.join(" and ")
            );
            return None;
        }
        // -displayfd: Xvfb picks a free display and writes its number on
        // that descriptor once it accepts clients.
        let mut server = Command::new("Xvfb")
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                "1280x1024x24",
                "-nolisten",
                "tcp",
            ])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("Xvfb starts");
        let stdout = server.stdout.take().expect("piped");
        let number = first_line(stdout, PATIENCE).unwrap_or_else(|| {
            let _ = server.kill();
            panic!("Xvfb printed no display number in {PATIENCE:?}")
        });
        Some(Self {
            server,
            display: format!(":{}", number.trim()),
        })
    }

    fn sim(&self, args: &[&str]) -> Command {
        let mut command = Command::new(BIN);
        command
            .args(args)
            .env("DISPLAY", &self.display)
            .env_remove("WAYLAND_DISPLAY")
            .stdin(Stdio::null());
        command
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.server.kill();
        let _ = self.server.wait();
    }
}

/// The first line `out` prints within `patience`, if any.
fn first_line(out: impl Read + Send + 'static, patience: Duration) -> Option<String> {
    let (send, receive) = mpsc::channel();
    thread::spawn(move || {
        let mut line = String::new();
        if BufReader::new(out)
            .read_line(&mut line)
            .is_ok_and(|n| n > 0)
        {
            let _ = send.send(line);
        }
    });
    receive.recv_timeout(patience).ok()
}

/// Waits for `child` to exit within `patience`, killing it if it does not.
fn wait_within(mut child: Child, patience: Duration, what: &str) -> Output {
    let deadline = Instant::now() + patience;
    while child.try_wait().expect("wait").is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("{what} still runs after {patience:?}");
        }
        thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

/// A fresh directory for one test, under cargo's per-target temp dir.
fn temp_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("window-{test}"));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn frames_draws_that_many_frames_and_exits_0() {
    let Some(x) = Xvfb::start("frames_draws_that_many_frames_and_exits_0") else {
        return;
    };
    let child = x
        .sim(&["--frames", "3", "--orbit-step", "88"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("fixray-sim runs");
    let output = wait_within(child, PATIENCE, "fixray-sim --frames 3");
    let (out, err) = (
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr),
    );
    assert_eq!(output.status.code(), Some(0), "stderr: {err}");
    assert!(err.is_empty(), "stderr: {err}");
    let frames: Vec<&str> = out
        .lines()
        .filter(|line| line.contains(" frame="))
        .collect();
    assert_eq!(frames.len(), 3, "{out}");
    // One orbit step a frame, wrapping at the end of the turn.
    for (k, (line, step)) in frames.iter().zip([88, 89, 0]).enumerate() {
        assert!(
            line.starts_with(&format!(
                "fixray-sim: frame={k} scene=table step={step} render_ms="
            )),
            "{line}"
        );
        assert!(line.contains(" window=0x"), "{line}");
    }
}

#[test]
fn the_window_shows_the_headless_frame_pixel_for_pixel() {
    let Some(x) = Xvfb::start("the_window_shows_the_headless_frame_pixel_for_pixel") else {
        return;
    };
    let dir = temp_dir("screenshot");
    for (args, scale) in [
        (&["--orbit-step", "7", "--scale", "2"][..], 0),
        (
            &["--display", "st7735-160x128", "--orbit-step", "30"][..],
            3,
        ),
        (&["--size", "97x41", "--color", "rgb888"][..], 1),
    ] {
        let png = dir.join("headless.png");
        // The PNG at the window's scale (0: the args name it already).
        let scale_arg = scale.to_string();
        let at_scale: &[&str] = if scale == 0 {
            &[]
        } else {
            &["--scale", &scale_arg]
        };
        let headless = x
            .sim(&[args, at_scale, &["--out", png.to_str().unwrap()]].concat())
            .output()
            .expect("fixray-sim runs");
        assert_eq!(headless.status.code(), Some(0), "{args:?}: {headless:?}");
        let want = image::open(&png).expect("a PNG").to_rgb8();

        let mut window = x
            .sim(&[args, &["--paused"]].concat())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("fixray-sim runs");
        let id = window_id(window.stdout.take().expect("piped"));
        let Some(id) = id else {
            let _ = window.kill();
            panic!(
                "{args:?}: no frame line in {PATIENCE:?}: {:?}",
                window.wait_with_output()
            );
        };
        // The first frame line comes once the frame went to the server;
        // xwd may still win the race by a request or two, so look again
        // for a moment before calling it a mismatch.
        let deadline = Instant::now() + Duration::from_secs(5);
        let mut shot = screenshot(&x, &id);
        while shot.as_ref() != Ok(&want) && Instant::now() < deadline {
            thread::sleep(Duration::from_millis(100));
            shot = screenshot(&x, &id);
        }
        let _ = window.kill();
        let _ = window.wait();
        let shot = shot.unwrap_or_else(|err| panic!("{args:?}: {err}"));
        assert_eq!(shot.dimensions(), want.dimensions(), "{args:?}");
        let differ = shot
            .pixels()
            .zip(want.pixels())
            .filter(|(a, b)| a != b)
            .count();
        if differ > 0 {
            let _ = shot.save(dir.join("window.png"));
            panic!(
                "{args:?}: {differ} pixels of the window differ from the headless PNG \
                 (both saved in {})",
                dir.display()
            );
        }
    }
}

/// The window id from the first frame line of a window run, if one comes
/// in time (the start-up line comes first).
fn window_id(stdout: ChildStdout) -> Option<String> {
    let (send, receive) = mpsc::channel();
    thread::spawn(move || {
        for line in BufReader::new(stdout).lines() {
            let Ok(line) = line else { return };
            if let Some((_, id)) = line.split_once(" window=") {
                let _ = send.send(id.trim().to_owned());
                return;
            }
        }
    });
    receive.recv_timeout(PATIENCE).ok()
}

/// The window's contents, by `xwd -id`.
fn screenshot(x: &Xvfb, id: &str) -> Result<image::RgbImage, String> {
    let output = Command::new("xwd")
        .args(["-silent", "-id", id])
        .env("DISPLAY", &x.display)
        .output()
        .map_err(|err| format!("xwd: {err}"))?;
    if !output.status.success() {
        return Err(format!("xwd: {}", String::from_utf8_lossy(&output.stderr)));
    }
    decode_xwd(&output.stdout)
}

/// Decodes an XWD dump of a TrueColor window (the header's fields are
/// big-endian CARD32s; the pixels are in the byte order it names).
fn decode_xwd(data: &[u8]) -> Result<image::RgbImage, String> {
    let field = |k: usize| -> Result<u32, String> {
        data.get(4 * k..4 * k + 4)
            .map(|b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
            .ok_or_else(|| "XWD header cut short".to_owned())
    };
    let (header_size, version) = (field(0)? as usize, field(1)?);
    let (width, height) = (field(4)?, field(5)?);
    let (byte_order, bits_per_pixel, bytes_per_line) = (field(7)?, field(11)?, field(12)? as usize);
    let masks = [field(14)?, field(15)?, field(16)?];
    let ncolors = field(19)? as usize;
    if version != 7 || bits_per_pixel != 32 {
        return Err(format!(
            "XWD version {version}, {bits_per_pixel} bits a pixel: not handled"
        ));
    }
    let pixels = data
        .get(header_size + 12 * ncolors..)
        .ok_or_else(|| "XWD cut short".to_owned())?;
    if pixels.len() < bytes_per_line * height as usize {
        return Err("XWD pixels cut short".to_owned());
    }
    let channel = |pixel: u32, mask: u32| ((pixel & mask) >> mask.trailing_zeros()) as u8;
    Ok(image::RgbImage::from_fn(width, height, |x, y| {
        let at = y as usize * bytes_per_line + 4 * x as usize;
        let b = [pixels[at], pixels[at + 1], pixels[at + 2], pixels[at + 3]];
        let pixel = if byte_order == 0 {
            u32::from_le_bytes(b)
        } else {
            u32::from_be_bytes(b)
        };
        image::Rgb(masks.map(|mask| channel(pixel, mask)))
    }))
}

#[test]
fn a_display_that_does_not_answer_fails_in_one_line() {
    // No server listens on this display number: Xlib cannot connect. No
    // Xvfb needed.
    let child = Command::new(BIN)
        .env("DISPLAY", ":4093")
        .env_remove("WAYLAND_DISPLAY")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("fixray-sim runs");
    let output = wait_within(child, PATIENCE, "fixray-sim on a dead display");
    let err = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("no display available"), "{err}");
    assert!(err.contains("DISPLAY=:4093"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_window_too_big_for_x11_is_refused_before_it_opens() {
    // 4096 × 8 = 32768 screen pixels a side: more than X11 takes. Refused
    // before any display is sought, so no Xvfb is needed.
    let output = Command::new(BIN)
        .args(["--size", "4096x256", "--scale", "8"])
        .env_remove("DISPLAY")
        .stdin(Stdio::null())
        .output()
        .expect("fixray-sim runs");
    let err = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("32768x2048") && err.contains("--scale"),
        "{err}"
    );
}

#[test]
fn the_binary_links_no_sdl() {
    // The default build's window is minifb, which loads libX11 at run time:
    // the binary itself needs no SDL (nor any X library) to start.
    let Ok(output) = Command::new("ldd").arg(BIN).output() else {
        eprintln!("the_binary_links_no_sdl: skipped: no ldd here");
        return;
    };
    let libraries = String::from_utf8_lossy(&output.stdout).to_lowercase();
    assert!(output.status.success(), "ldd {BIN}: {output:?}");
    assert!(!libraries.contains("sdl"), "{libraries}");
    assert!(!libraries.contains("libx11"), "{libraries}");
}
