//! The built `fixray-sim` binary, run as a user would run it.

use std::{
    fs,
    path::PathBuf,
    process::{Command, Output, Stdio},
    thread,
    time::{Duration, Instant},
};

use embedded_graphics::pixelcolor::{BinaryColor, Rgb565, Rgb888};

const BIN: &str = env!("CARGO_BIN_EXE_fixray-sim");

fn sim(args: &[&str]) -> Output {
    // No display for any of these: they must not need one.
    Command::new(BIN)
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("SDL_VIDEODRIVER")
        .output()
        .expect("the fixray-sim binary runs")
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A fresh directory for one test, under cargo's per-target temp dir.
fn temp_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{test}"));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The checksum `fixray-sim` prints, after checking the line's format.
fn checksum(args: &[&str]) -> String {
    let output = sim(args);
    assert_eq!(output.status.code(), Some(0), "stderr: {}", stderr(&output));
    let out = stdout(&output);
    let line = out
        .strip_suffix('\n')
        .expect("one line, newline-terminated");
    assert!(!line.contains('\n'), "more than one line: {out:?}");
    let hex = line.strip_prefix("checksum=").expect("checksum=…");
    assert!(
        hex.len() == 8
            && hex
                .bytes()
                .all(|b| b.is_ascii_digit() || (b'A'..=b'F').contains(&b)),
        "not ^checksum=[0-9A-F]{{8}}$: {line:?}"
    );
    hex.to_owned()
}

#[test]
fn out_writes_a_png_of_the_frame_size() {
    let dir = temp_dir("out");
    let path = dir.join("frame.png");
    let output = sim(&["--size", "64x48", "--out", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0), "stderr: {}", stderr(&output));
    assert!(output.stdout.is_empty() && output.stderr.is_empty());
    let image = image::open(&path).expect("a PNG").to_rgb8();
    assert_eq!(image.dimensions(), (64, 48));
    // Sky at the top, not the display's black start colour.
    assert!(image.get_pixel(0, 0).0[2] > 128);
    assert!(!dir.join("frame.png.tmp").exists());
}

#[test]
fn gray8_out_is_grey() {
    let dir = temp_dir("gray8");
    let path = dir.join("frame.png");
    let output = sim(&[
        "--size",
        "32x32",
        "--color",
        "gray8",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(0), "stderr: {}", stderr(&output));
    let image = image::open(&path).expect("a PNG").to_rgb8();
    assert!(image.pixels().all(|p| p.0[0] == p.0[1] && p.0[1] == p.0[2]));
}

#[test]
fn checksum_is_stable_and_depends_on_the_size() {
    let first = checksum(&["--checksum"]);
    assert_eq!(checksum(&["--checksum"]), first);
    assert_eq!(
        checksum(&["--checksum", "--scene", "table", "--size", "240x240"]),
        first
    );
    assert_ne!(checksum(&["--checksum", "--size", "64x48"]), first);
    // Taken of the Rgb565 frame whatever the display's colour type.
    assert_eq!(checksum(&["--checksum", "--color", "rgb888"]), first);
}

#[test]
fn orbit_steps_name_the_firmwares_frames() {
    let start = checksum(&["--checksum"]);
    assert_eq!(checksum(&["--checksum", "--orbit-step", "0"]), start);
    let mut seen = vec![start];
    for step in ["1", "45", "89"] {
        let moved = checksum(&["--checksum", "--orbit-step", step]);
        assert!(!seen.contains(&moved), "step {step} repeats a frame");
        // The same step, the same frame.
        assert_eq!(checksum(&["--checksum", "--orbit-step", step]), moved);
        seen.push(moved);
    }
}

#[test]
fn checksum_is_that_of_the_rgb565_png() {
    let dir = temp_dir("checksum-png");
    let path = dir.join("frame.png");
    let printed = checksum(&[
        "--size",
        "40x30",
        "--out",
        path.to_str().unwrap(),
        "--checksum",
    ]);
    let image = image::open(&path).expect("a PNG").to_rgb8();
    // The PNG holds Rgb565 widened to 8 bits; narrowing gives it back.
    let pixels = image
        .pixels()
        .map(|p| Rgb565::from(Rgb888::new(p.0[0], p.0[1], p.0[2])));
    assert_eq!(
        printed,
        format!("{:08X}", fixray_sim::checksum_rgb565(pixels))
    );
}

/// The display profiles: name, PNG size, whether the frame is 1-bit.
const PROFILES: [(&str, (u32, u32), bool); 4] = [
    ("st7789-240x240", (240, 240), false),
    ("ili9341-320x240", (320, 240), false),
    ("st7735-160x128", (160, 128), false),
    ("ssd1306-128x64", (128, 64), true),
];

#[test]
fn each_display_profile_saves_a_png_of_its_size_and_prints_its_checksum() {
    let dir = temp_dir("profiles");
    for (profile, (width, height), binary) in PROFILES {
        let path = dir.join(format!("{profile}.png"));
        let printed = checksum(&[
            "--display",
            profile,
            "--out",
            path.to_str().unwrap(),
            "--checksum",
        ]);
        let image = image::open(&path).expect("a PNG").to_rgb8();
        assert_eq!(image.dimensions(), (width, height), "{profile}");
        // The same frame as the flags it stands for.
        let size = format!("{width}x{height}");
        let color = if binary { "binary" } else { "rgb565" };
        assert_eq!(
            checksum(&["--size", &size, "--color", color, "--checksum"]),
            printed,
            "{profile}"
        );
        // And the checksum is that of the PNG's pixels.
        let from_png = if binary {
            // Only pure black and white: no theme, no grey.
            assert!(
                image.pixels().all(|p| p.0 == [0; 3] || p.0 == [255; 3]),
                "{profile}: not black and white"
            );
            let lit = image.pixels().filter(|p| p.0 == [255; 3]).count();
            assert!(
                lit > 0 && lit < image.pixels().len(),
                "{profile}: {lit} lit"
            );
            fixray_sim::checksum_binary(image.pixels().map(|p| BinaryColor::from(p.0 == [255; 3])))
        } else {
            fixray_sim::checksum_rgb565(
                image
                    .pixels()
                    .map(|p| Rgb565::from(Rgb888::new(p.0[0], p.0[1], p.0[2]))),
            )
        };
        assert_eq!(printed, format!("{from_png:08X}"), "{profile}");
    }
}

#[test]
fn the_binary_checksum_is_not_the_rgb565_one() {
    let binary = checksum(&["--display", "ssd1306-128x64", "--checksum"]);
    assert_ne!(checksum(&["--size", "128x64", "--checksum"]), binary);
    // The window scale of a profile does not apply to --out or --checksum.
    assert_eq!(
        checksum(&["--display", "ssd1306-128x64", "--scale", "3", "--checksum"]),
        binary
    );
}

#[test]
fn scale_applies_to_out_when_given() {
    let dir = temp_dir("scale");
    let one = dir.join("x1.png");
    let four = dir.join("x4.png");
    for (path, scale) in [(&one, "1"), (&four, "4")] {
        let output = sim(&[
            "--display",
            "ssd1306-128x64",
            "--scale",
            scale,
            "--out",
            path.to_str().unwrap(),
        ]);
        assert_eq!(output.status.code(), Some(0), "stderr: {}", stderr(&output));
    }
    let one = image::open(&one).expect("a PNG").to_rgb8();
    let four = image::open(&four).expect("a PNG").to_rgb8();
    assert_eq!(four.dimensions(), (512, 256));
    // Each display pixel is a 4×4 block, with no gap between blocks.
    for (x, y, pixel) in four.enumerate_pixels() {
        assert_eq!(pixel, one.get_pixel(x / 4, y / 4), "({x}, {y})");
    }
}

#[test]
fn display_with_size_or_color_exits_2() {
    for extra in [
        &["--size", "240x240"][..],
        &["--color", "rgb565"],
        &["--size", "128x64", "--color", "binary"],
    ] {
        for mode in [&["--checksum"][..], &[]] {
            let args = [&["--display", "st7789-240x240"][..], extra, mode].concat();
            let output = sim(&args);
            assert_eq!(output.status.code(), Some(2), "{args:?}");
            let err = stderr(&output);
            assert!(
                err.contains("'--display <PROFILE>' cannot be used with"),
                "{args:?}: {err}"
            );
            assert!(output.stdout.is_empty());
        }
    }
}

#[test]
fn unknown_display_exits_2_listing_the_profiles() {
    let output = sim(&["--display", "hd44780-16x2", "--checksum"]);
    assert_eq!(output.status.code(), Some(2));
    let err = stderr(&output);
    for (profile, _, _) in PROFILES {
        assert!(err.contains(profile), "{err}");
    }
}

#[test]
fn bad_flags_and_values_exit_2() {
    for args in [
        &["--bogus"][..],
        &["--color", "cmyk"],
        &["--size", "240"],
        &["--size", "ax2"],
        &["--period-s", "0"],
        &["--scale", "0"],
        &["--orbit-step", "90"],
        &["--orbit-step", "-1"],
        &["--frames", "0"],
        &["--frames", "3", "--paused"],
    ] {
        let output = sim(args);
        assert_eq!(
            output.status.code(),
            Some(2),
            "{args:?}: {}",
            stderr(&output)
        );
        assert!(!stderr(&output).is_empty());
    }
}

#[test]
fn list_scenes_names_the_gallery_and_each_renders() {
    let output = sim(&["--list-scenes"]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let out = stdout(&output);
    let names: Vec<&str> = out
        .lines()
        .filter_map(|line| line.split_whitespace().next())
        .collect();
    assert!(names.len() >= 10, "{out}");
    assert_eq!(names[0], "table");
    let mut seen = Vec::new();
    for name in names {
        // Each name is a --scene value with a frame of its own.
        let sum = checksum(&["--scene", name, "--size", "32x24", "--checksum"]);
        assert!(!seen.contains(&sum), "{name} repeats another scene's frame");
        seen.push(sum);
    }
}

#[test]
fn unknown_scene_exits_2_listing_the_scenes() {
    let output = sim(&["--scene", "teapot", "--checksum"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("table"), "{}", stderr(&output));
}

#[test]
fn sizes_the_core_refuses_exit_2_naming_the_side() {
    for (size, side) in [
        ("0x10", "width"),
        ("10x0", "height"),
        ("4097x4096", "width"),
        ("10x170", "height"),
    ] {
        // In window mode too: the size is refused before any display is sought.
        for mode in [&["--checksum"][..], &[]] {
            let output = sim(&[&["--size", size][..], mode].concat());
            assert_eq!(output.status.code(), Some(2), "{size}");
            let err = stderr(&output);
            assert!(
                err.contains(side) && err.lines().count() == 1,
                "{size}: {err}"
            );
        }
    }
}

#[test]
fn unwritable_out_exits_1_in_one_line() {
    let dir = temp_dir("unwritable");
    let path = dir.join("missing").join("frame.png");
    let output = sim(&["--out", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1));
    let err = stderr(&output);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("cannot write"), "{err}");
}

#[test]
fn help_documents_every_flag() {
    let output = sim(&["--help"]);
    assert_eq!(output.status.code(), Some(0));
    let help = stdout(&output);
    for flag in [
        "--scene",
        "--display",
        "--size",
        "--color",
        "--out",
        "--checksum",
        "--period-s",
        "--scale",
        "--orbit-step",
        "--paused",
        "--frames",
        "--help",
        "--version",
    ] {
        assert!(help.contains(flag), "--help lacks {flag}");
    }
    for (profile, _, _) in PROFILES {
        assert!(help.contains(profile), "--help lacks {profile}");
    }
    assert!(help.contains("binary"), "--help lacks --color binary");
}

#[test]
fn window_without_a_display_fails_fast_in_one_line() {
    for args in [&[][..], &["--display", "ssd1306-128x64"]] {
        window_fails_fast(args);
    }
}

fn window_fails_fast(args: &[&str]) {
    let mut child = Command::new(BIN)
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("SDL_VIDEODRIVER")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the fixray-sim binary runs");
    let deadline = Instant::now() + Duration::from_secs(10);
    while child.try_wait().expect("wait").is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("the window mode without a display still runs after 10 s");
        }
        thread::sleep(Duration::from_millis(20));
    }
    let output = child.wait_with_output().expect("output");
    let err = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("no display available"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}
