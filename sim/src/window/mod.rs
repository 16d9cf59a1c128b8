//! The window: the scene with the camera orbiting its target.
//!
//! This module owns the loop (the orbit clock, the keys, the title); a
//! [`Screen`] shows the frames. The default screen is minifb's X11 window
//! ([`x11`]), which loads libX11 at run time; with the `sdl` feature it is
//! embedded-graphics-simulator's SDL window ([`sdl`]).

#[cfg(not(feature = "sdl"))]
mod x11;
#[cfg(not(feature = "sdl"))]
use x11::Screen as Backend;

#[cfg(feature = "sdl")]
mod sdl;
#[cfg(feature = "sdl")]
use sdl::Screen as Backend;

use std::{
    io::{self, Write},
    time::{Duration, Instant},
};

use embedded_graphics::pixelcolor::{BinaryColor, Gray8, Rgb565, Rgb888};
use embedded_graphics_simulator::{
    BinaryColorTheme, OutputSettings, OutputSettingsBuilder, SimulatorDisplay,
};
use fixray::{orbit::STEPS_PER_TURN, scenes::Visit, Scene};
use fixray_sim::Orbit;

use crate::{
    cli::{Cli, ColorKind, SceneName},
    failure::Failure,
    frame::{self, Paint},
};

/// The keys, for the title bar and the start-up line.
const KEYS: &str = "Space pause/resume, S or Right step (paused), N next scene, Q or Esc quit";

/// The longest real time one running frame may advance the orbit, so that
/// a stall (a window drag, a slow frame) does not jump the camera.
const MAX_FRAME_S: f32 = 0.25;

/// How often the title's figures change: often enough to follow, seldom
/// enough to read.
const TITLE_EVERY: Duration = Duration::from_millis(250);

/// The widest and tallest window, in screen pixels: X11 takes sides up to
/// 32767, and a side of 16384 is already a frame buffer of up to 1 GiB.
const MAX_WINDOW_SIDE: u32 = 16384;

/// What a window shows frames on, and the keys it reports.
pub trait Screen: Sized {
    /// Opens a window titled `title` that fits `display` at `settings`.
    fn open<C: Paint>(
        title: &str,
        display: &SimulatorDisplay<C>,
        settings: &OutputSettings,
    ) -> Result<Self, Failure>;

    /// Shows `display` and collects the keys pressed since the last call.
    /// Paces the loop: returns at most 60 times a second.
    fn show<C: Paint>(
        &mut self,
        display: &SimulatorDisplay<C>,
        settings: &OutputSettings,
    ) -> Result<Vec<Command>, Failure>;

    /// Sets the title, where the window can change it.
    fn set_title(&mut self, title: &str);

    /// The window's id on its display (an X11 window id), if it has one a
    /// screenshot tool can name.
    fn id(&self) -> Option<u64>;
}

/// What a key press asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Command {
    /// Q, Escape, or the window closed.
    Quit,
    /// Space.
    TogglePause,
    /// S or Right (held: repeated).
    Step,
    /// N: the next gallery scene.
    NextScene,
}

/// Opens the window and animates until the user quits, or for
/// `--frames N` frames; N moves on to the next gallery scene.
pub fn run(cli: &Cli) -> Result<(), Failure> {
    let settings = output_settings(cli.color_kind(), cli.window_scale());
    match cli.color_kind() {
        ColorKind::Rgb565 => show::<Backend, Rgb565>(cli, &settings),
        ColorKind::Rgb888 => show::<Backend, Rgb888>(cli, &settings),
        ColorKind::Gray8 => show::<Backend, Gray8>(cli, &settings),
        ColorKind::Binary => show::<Backend, BinaryColor>(cli, &settings),
    }
}

/// How the window shows the display: `scale` screen pixels per display
/// pixel; a 1-bit display in the simulator's blue OLED colours, with a
/// one-pixel gap between its pixels once they are big enough (scale ≥ 3)
/// for the gap to read as a pixel grid rather than as stripes.
pub fn output_settings(color: ColorKind, scale: u32) -> OutputSettings {
    let builder = OutputSettingsBuilder::new().scale(scale);
    match color {
        ColorKind::Binary => builder
            .theme(BinaryColorTheme::OledBlue)
            .pixel_spacing(u32::from(scale >= 3))
            .build(),
        ColorKind::Rgb565 | ColorKind::Rgb888 | ColorKind::Gray8 => builder.build(),
    }
}

/// Where the camera is on its orbit.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Pose {
    /// Exactly on step `k` of [`STEPS_PER_TURN`], as a board firmware
    /// draws it (`Orbit::camera_at_step`): the same frame, bit for bit.
    Step(u32),
    /// `time_s` seconds into a turn of the running orbit.
    Time(f32),
}

/// The orbit clock: where the camera is, and whether it moves.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Clock {
    pose: Pose,
    period_s: f32,
    paused: bool,
}

impl Clock {
    /// Runs on by `dt_s` of real time, kept within one period so that
    /// `f32` keeps its precision however long the window stays open.
    fn advance(&mut self, dt_s: f32) {
        let time_s = match self.pose {
            Pose::Step(step) => step as f32 * self.period_s / STEPS_PER_TURN as f32,
            Pose::Time(time_s) => time_s,
        };
        self.pose = Pose::Time((time_s + dt_s).rem_euclid(self.period_s));
    }

    /// Moves to the next orbit step: from a step, the one after it; from
    /// between steps, the first step past the camera.
    fn step(&mut self) {
        let next = match self.pose {
            Pose::Step(step) => step + 1,
            Pose::Time(time_s) => {
                // time_s < period_s, so the floor is below STEPS_PER_TURN.
                (time_s / self.period_s * STEPS_PER_TURN as f32) as u32 + 1
            }
        };
        self.pose = Pose::Step(next % STEPS_PER_TURN);
    }

    fn camera(&self, orbit: &Orbit) -> Result<fixray::Camera, fixray::SceneError> {
        match self.pose {
            Pose::Step(step) => orbit.camera_at_step(step, STEPS_PER_TURN),
            Pose::Time(time_s) => orbit.camera_at(Orbit::angle_at(time_s, self.period_s)),
        }
    }

    /// `running`, or `paused` with the step it is on, for the title.
    fn state(&self) -> String {
        match (self.paused, self.pose) {
            (false, _) => "running".to_owned(),
            (true, Pose::Step(step)) => format!("paused at step {step}/{STEPS_PER_TURN}"),
            (true, Pose::Time(_)) => "paused".to_owned(),
        }
    }
}

/// The frame rate shown: frames counted over the last [`TITLE_EVERY`] or
/// more, and the render time of the last frame.
#[derive(Debug)]
struct Meter {
    since: Instant,
    frames: u32,
    fps: f32,
    render_ms: f32,
}

impl Meter {
    fn new(now: Instant) -> Self {
        Self {
            since: now,
            frames: 0,
            fps: 0.0,
            render_ms: 0.0,
        }
    }

    /// Counts a frame shown at `now`; true when the figures changed.
    fn frame_shown(&mut self, now: Instant) -> bool {
        self.frames += 1;
        let span = now - self.since;
        if span < TITLE_EVERY {
            return false;
        }
        self.fps = self.frames as f32 / span.as_secs_f32();
        self.frames = 0;
        self.since = now;
        true
    }
}

fn title(what: &str, meter: &Meter, clock: &Clock) -> String {
    format!(
        "fixray-sim: {what} | {:.2} ms a frame, {:.0} fps | {} | {KEYS}",
        meter.render_ms,
        meter.fps,
        clock.state()
    )
}

/// How one scene's part of the run ended.
enum Outcome {
    /// Q, Escape, the window closed, or --frames reached.
    Stop,
    /// N: show the next gallery scene.
    NextScene,
}

/// The window and what lasts across scenes: the orbit clock, the meter,
/// the frames shown.
struct Session<'a, S, C> {
    cli: &'a Cli,
    settings: &'a OutputSettings,
    screen: S,
    display: SimulatorDisplay<C>,
    clock: Clock,
    meter: Meter,
    shown: u32,
}

fn show<S: Screen, C: Paint>(cli: &Cli, settings: &OutputSettings) -> Result<(), Failure> {
    let display = SimulatorDisplay::<C>::new(cli.frame_size().0);
    let window = display.output_size(settings);
    if window.width.max(window.height) > MAX_WINDOW_SIDE {
        return Err(Failure::usage(format!(
            "the window would be {}x{} screen pixels, more than {MAX_WINDOW_SIDE} a side: \
             use a smaller --scale",
            window.width, window.height
        )));
    }
    let clock = Clock {
        pose: Pose::Step(cli.orbit_step),
        period_s: cli.period_s,
        paused: cli.paused,
    };
    let meter = Meter::new(Instant::now());
    let mut scene = cli.scene;
    let screen = S::open(
        &title(&cli.describe(scene), &meter, &clock),
        &display,
        settings,
    )?;
    // Informational only: a closed stdout is no reason to stop.
    let _ = writeln!(
        io::stdout(),
        "fixray-sim: {}; keys: {KEYS}",
        cli.describe(scene)
    );
    let mut session = Session {
        cli,
        settings,
        screen,
        display,
        clock,
        meter,
        shown: 0,
    };
    loop {
        match scene.0.visit(Animate(&mut session, scene))? {
            Outcome::Stop => return Ok(()),
            Outcome::NextScene => scene = scene.next(),
        }
    }
}

/// The session with one gallery scene, until it stops or moves on.
struct Animate<'s, 'a, S, C>(&'s mut Session<'a, S, C>, SceneName);

impl<S: Screen, C: Paint> Visit for Animate<'_, '_, S, C> {
    type Output = Result<Outcome, Failure>;

    fn scene<const N: usize>(self, scene: &Scene<N>) -> Self::Output {
        let Animate(session, name) = self;
        session.animate(scene, name)
    }
}

impl<S: Screen, C: Paint> Session<'_, S, C> {
    fn animate<const N: usize>(
        &mut self,
        scene: &Scene<N>,
        name: SceneName,
    ) -> Result<Outcome, Failure> {
        let cli = self.cli;
        let what = cli.describe(name);
        let orbit = Orbit::new(*scene.camera());
        let mut stale = true;
        let mut retitle = true;
        let mut last = Instant::now();
        loop {
            let rendered = stale;
            if stale {
                let start = Instant::now();
                self.clock
                    .camera(&orbit)
                    .and_then(|camera| scene.with_camera(camera))
                    .and_then(|scene| frame::draw(&scene, &mut self.display))
                    .map_err(|err| {
                        Failure::runtime(format!("cannot render the orbit of {name}: {err}"))
                    })?;
                self.meter.render_ms = start.elapsed().as_secs_f32() * 1e3;
                stale = false;
            }
            if retitle {
                self.screen
                    .set_title(&title(&what, &self.meter, &self.clock));
            }
            let commands = self.screen.show(&self.display, self.settings)?;
            if rendered {
                self.frame_shown(name);
                if cli.frames.is_some_and(|frames| self.shown >= frames) {
                    return Ok(Outcome::Stop);
                }
            }
            let now = Instant::now();
            retitle = self.meter.frame_shown(now);
            for command in commands {
                match command {
                    Command::Quit => return Ok(Outcome::Stop),
                    Command::NextScene => return Ok(Outcome::NextScene),
                    Command::TogglePause => self.clock.paused = !self.clock.paused,
                    Command::Step if self.clock.paused => {
                        self.clock.step();
                        stale = true;
                    }
                    Command::Step => {}
                }
                retitle = true;
            }
            if cli.frames.is_some() {
                // Reproducible: one orbit step a frame, as the firmwares draw.
                self.clock.step();
                stale = true;
            } else if !self.clock.paused {
                self.clock
                    .advance((now - last).as_secs_f32().min(MAX_FRAME_S));
                stale = true;
            }
            last = now;
        }
    }

    /// Counts a frame on the screen. The first, and with --frames each one,
    /// gets a line saying what is shown (and where, for a screenshot).
    fn frame_shown(&mut self, name: SceneName) {
        if self.shown == 0 || self.cli.frames.is_some() {
            let id = self
                .screen
                .id()
                .map_or(String::new(), |id| format!(" window=0x{id:x}"));
            let pose = match self.clock.pose {
                Pose::Step(step) => format!("step={step}"),
                Pose::Time(time_s) => format!("time_s={time_s:.3}"),
            };
            let _ = writeln!(
                io::stdout(),
                "fixray-sim: frame={} scene={name} {pose} render_ms={:.2}{id}",
                self.shown,
                self.meter.render_ms
            );
        }
        self.shown += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clock(pose: Pose) -> Clock {
        Clock {
            pose,
            period_s: 20.0,
            paused: true,
        }
    }

    #[test]
    fn a_binary_display_looks_like_an_oled() {
        let oled = output_settings(ColorKind::Binary, 4);
        assert_eq!(oled.theme, BinaryColorTheme::OledBlue);
        assert_eq!((oled.scale, oled.pixel_spacing), (4, 1));
        assert_eq!(output_settings(ColorKind::Binary, 2).pixel_spacing, 0);
        let tft = output_settings(ColorKind::Rgb565, 2);
        assert_eq!(tft.theme, BinaryColorTheme::Default);
        assert_eq!((tft.scale, tft.pixel_spacing), (2, 0));
    }

    #[test]
    fn clock_wraps_within_one_period() {
        let mut running = clock(Pose::Time(19.9));
        running.advance(0.2);
        let Pose::Time(time_s) = running.pose else {
            panic!("{running:?}")
        };
        assert!((time_s - 0.1).abs() < 1e-4);
        // From a step: the step's time, then on.
        let mut from_step = clock(Pose::Step(45));
        from_step.advance(1.0);
        assert_eq!(from_step.pose, Pose::Time(11.0));
    }

    #[test]
    fn steps_land_on_the_firmware_steps() {
        let mut on = clock(Pose::Step(STEPS_PER_TURN - 1));
        on.step();
        assert_eq!(on.pose, Pose::Step(0));
        // Between steps 4 and 5 (a step is 20/90 s): the next is 5.
        let mut between = clock(Pose::Time(1.0));
        between.step();
        assert_eq!(between.pose, Pose::Step(5));
        assert_eq!(between.state(), "paused at step 5/90");
        let orbit = Orbit::new(*fixray::scenes::table().camera());
        assert_eq!(
            between.camera(&orbit),
            orbit.camera_at_step(5, STEPS_PER_TURN)
        );
        assert_eq!(
            clock(Pose::Step(0)).camera(&orbit),
            Ok(*fixray::scenes::table().camera())
        );
    }

    #[test]
    fn the_meter_counts_frames_over_its_span() {
        let start = Instant::now();
        let mut meter = Meter::new(start);
        for k in 1..=9 {
            assert!(!meter.frame_shown(start + Duration::from_millis(25 * k)));
        }
        assert!(meter.frame_shown(start + Duration::from_millis(250)));
        assert!((meter.fps - 40.0).abs() < 1e-3, "{}", meter.fps);
        assert_eq!(meter.frames, 0);
    }
}
