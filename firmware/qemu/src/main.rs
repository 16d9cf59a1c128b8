//! fixray on a Cortex-M under QEMU: deterministic instruction counts.
//!
//! Run from the repository root with `cargo qemu-m0` (thumbv6m-none-eabi on
//! mps2-an385) or `cargo qemu-m4f` (thumbv7em-none-eabihf on mps2-an386),
//! and the gallery, a build of its own, with `cargo qemu-m0-gallery` or
//! `cargo qemu-m4f-gallery`. It prints, over semihosting, one line per
//! measurement:
//!
//! ```text
//! fixray-selftest target=… counter=monotonic period_ticks=4096 reads=… pending_seen=4 ok=…
//! fixray-calibrate target=… iterations=… insns_per_iter=4 expected=… measured=… overhead=… tolerance=… ok=…
//! fixray-io target=… size=240x240 crc_instructions=… residual_instructions=… without_crc=… leak=… leak_bound=… ok=…
//! fixray-bench target=… scene=table size=240x240 variant=<name> instructions=… per_px=… checksum=… stack_bytes=…
//! fixray-bench-binary target=… scene=table size=128x64 variant=i32f32-dithered color=binary instructions=… per_px=… checksum=… stack_bytes=…
//! fixray-bench-gallery target=… scene=<name> size=240x240 variant=fast instructions=… per_px=… checksum=… stack_bytes=… fast=<true|false>
//! ```
//!
//! (one `fixray-bench` line per variant, see [`variants!`]; then the 1-bit
//! frame, see [`render_i32f32_dithered`]; or, in the gallery's build
//! (feature `gallery` alone), the self-test and calibration lines and then
//! one line per scene of `fixray::scenes::Gallery`, see `gallery.rs`) and
//! exits QEMU with status 0, or 1 if a check failed (after printing
//! everything). The runner, `run.sh`, adds `flash_bytes=…` to the
//! `fixray-bench` and `fixray-bench-binary` lines from the ELF's symbols.
//! See README.md for how the counting works.

#![no_std]
#![no_main]
// A build without any variant feature (only for the flash cross-check in
// README.md) leaves the render functions unused.
#![cfg_attr(
    not(any(
        feature = "fast",
        feature = "fast-f32",
        feature = "i32f32",
        feature = "i32f32-root16",
        feature = "i16f16-sat",
        feature = "f32-libm",
        feature = "f32-micromath"
    )),
    allow(dead_code)
)]

// The gallery is measured from an ELF of its own, so that a variant's count
// does not depend on what else is measured: its `Renderer<N>` for other
// sphere counts share code with the variants (`sphere::intersect`), whose
// inlining then changes (README.md, "The gallery").
#[cfg(all(
    feature = "gallery",
    any(
        feature = "fast",
        feature = "fast-f32",
        feature = "i32f32",
        feature = "i32f32-root16",
        feature = "i16f16-sat",
        feature = "f32-libm",
        feature = "f32-micromath",
        feature = "i32f32-dithered"
    )
))]
compile_error!(
    "feature `gallery` builds the gallery's own ELF: use it alone \
     (`--no-default-features --features gallery`, as `cargo qemu-m0-gallery` does)"
);

mod counter;
mod display;
#[cfg(feature = "gallery")]
mod gallery;
#[cfg(feature = "fast-f32")]
mod sqrt;
mod stack;
#[cfg(feature = "i32f32-dithered")]
mod twin;

use core::arch::asm;
use core::fmt::{self, Write};
use core::hint::black_box;
use cortex_m::interrupt;
use cortex_m::peripheral::SCB;
use cortex_m_rt::{entry, exception, ExceptionFrame};
use cortex_m_semihosting::{debug, heprintln, hprint};
use counter::{instructions, Counter, INSNS_PER_TICK};
use display::CrcDisplay;
#[cfg(feature = "i32f32-dithered")]
use embedded_graphics_core::pixelcolor::BinaryColor;
use embedded_graphics_core::pixelcolor::Rgb565;
use embedded_graphics_core::prelude::*;
use embedded_graphics_core::primitives::Rectangle;
use fixray::prelude::*;
use panic_semihosting as _;

/// `thumbv6m` or `thumbv7em`, from build.rs.
const TARGET: &str = env!("FIXRAY_TARGET");

/// The benchmark scene, `table`, by the name its lines print.
const TABLE: (&str, &fixray::Scene<3>) = ("table", &fixray::scenes::TABLE);

/// The benchmark frame.
const WIDTH: u32 = 240;
const HEIGHT: u32 = 240;

/// The 1-bit frame: an SSD1306's 128×64, `BinaryColor`, dithered.
#[cfg(feature = "i32f32-dithered")]
const BINARY_WIDTH: u32 = 128;
#[cfg(feature = "i32f32-dithered")]
const BINARY_HEIGHT: u32 = 64;

/// Instructions per iteration of [`spin`]'s loop: `nop; nop; subs; bne`
/// (see its disassembly, `arm-none-eabi-objdump -d`).
const SPIN_INSNS: u64 = 4;

/// Instructions around [`spin`]'s loop that a measurement of it includes
/// (5, see [`calibrate`]), rounded up.
const CALL_SLACK: u64 = 8;

/// Runs [`spin`]'s 4-instruction loop `iterations` (≥ 1) times.
///
/// The loop is inline assembly, so the compiler can neither change nor
/// remove it; it uses only ARMv6-M encodings, so the same bytes run on
/// both targets.
#[inline(never)]
fn spin(iterations: u32) {
    // SAFETY: a register-only loop; r0 is declared clobbered.
    unsafe {
        asm!(
            "2:",
            "nop",
            "nop",
            "subs r0, #1",
            "bne 2b",
            inout("r0") iterations => _,
            options(nomem, nostack),
        );
    }
}

/// A line of output, written with one semihosting call.
struct Line {
    buf: [u8; 256],
    len: usize,
}

impl Line {
    fn new() -> Self {
        Self {
            buf: [0; 256],
            len: 0,
        }
    }

    fn print(&self) {
        // Only ASCII goes in, so this never fails.
        hprint!(
            "{}",
            core::str::from_utf8(&self.buf[..self.len]).unwrap_or("?")
        );
    }
}

impl Write for Line {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.len + s.len();
        if end > self.buf.len() {
            return Err(fmt::Error);
        }
        self.buf[self.len..end].copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

macro_rules! emit {
    ($($arg:tt)*) => {{
        let mut line = Line::new();
        let _ = writeln!(line, $($arg)*);
        line.print();
    }};
}

/// Instructions of `f`, from a fresh counter start.
fn measure(counter: &mut Counter, f: impl FnOnce()) -> u64 {
    counter.start(counter::SHIFT);
    let start = counter::now();
    f();
    let end = counter::now();
    instructions(end - start)
}

/// Checks the counter across many wraps with a short period (2¹² ticks):
/// reads never go back nor jump, with interrupts enabled, and with
/// interrupts masked across a wrap (the `PENDSTSET` path of `read`).
fn selftest(counter: &mut Counter) -> bool {
    const S: u32 = 12;
    const PERIOD: u64 = 1 << S;

    /// Successive reads: never back, never more than 2 ticks on (a read
    /// loop is well under one tick, 40 instructions, per read, plus at
    /// most one SysTick handler).
    struct Reads {
        last: u64,
        count: u32,
        ok: bool,
    }
    impl Reads {
        fn next(&mut self) -> u64 {
            let t = counter::read::<S>();
            if t < self.last || t - self.last > 2 {
                self.ok = false;
            }
            self.last = t;
            self.count += 1;
            t
        }
    }

    counter.start(S);
    let mut reads = Reads {
        last: 0,
        count: 0,
        ok: true,
    };
    // Interrupts enabled: 16 wraps, each counted by the handler.
    while reads.next() < 16 * PERIOD {}
    // Interrupts masked from just before a wrap to well after it, 4 times:
    // the wrap stays pending and `read` must count it itself.
    let mut pending_seen = 0;
    for _ in 0..4 {
        while reads.next() % PERIOD < PERIOD - 64 {}
        interrupt::free(|_| {
            let stop = reads.next() + 256;
            while reads.next() < stop {}
            if SCB::is_pendst_pending() {
                pending_seen += 1;
            }
        });
        // The handler has run now; the count must just go on.
        reads.next();
    }
    let ok = reads.ok && pending_seen == 4;
    emit!(
        "fixray-selftest target={TARGET} counter=monotonic period_ticks={PERIOD} reads={} pending_seen={pending_seen} ok={ok}",
        reads.count
    );
    ok
}

/// Checks [`INSNS_PER_TICK`] against [`spin`], a loop of known length.
///
/// `expected` is the loop's own instructions, `overhead` the count of an
/// empty measurement (the edges of the two counter reads around it). The
/// call adds 5 more (`ldr r0, =n` and `bl` in the caller, `push`, `add r7`
/// and `pop` in `spin`). `measured` and `overhead` are each rounded to a
/// tick, so `measured` must be within 2 ticks (80 instructions) plus
/// [`CALL_SLACK`] of `expected + overhead`; a factor off by as little as
/// 0.01 % would miss by 400 already at 10⁶ iterations.
fn calibrate(counter: &mut Counter, iterations: u32) -> bool {
    let overhead = measure(counter, || {});
    let measured = measure(counter, || spin(iterations));
    let expected = u64::from(iterations) * SPIN_INSNS;
    let tolerance = 2 * INSNS_PER_TICK + CALL_SLACK;
    let error = (measured as i64) - (overhead as i64) - (expected as i64);
    let ok = error.unsigned_abs() <= tolerance;
    emit!(
        "fixray-calibrate target={TARGET} iterations={iterations} insns_per_iter={SPIN_INSNS} expected={expected} measured={measured} overhead={overhead} tolerance={tolerance} ok={ok}"
    );
    ok
}

/// The code under measurement: prepare the table scene and draw it, with
/// the renderer tracing in format `T`.
///
/// Each variant has its own out-of-line copy of this, `render_<variant>`
/// (see [`variants!`]), called through a `black_box`ed function pointer with
/// `black_box`ed arguments, so that it is compiled the same whatever else
/// the harness does (with fat LTO, a second inlined copy of the renderer
/// elsewhere in the binary can change the inlining inside it, and the count
/// by several per cent), and not constant-folded for this scene. Inside it,
/// the set-up and the drawing are two more out-of-line functions, for the
/// reason given at [`draw`].
#[inline(always)]
fn render_in<T: fixray::Real + Default>(
    scene: &fixray::Scene<3>,
    size: Size,
    display: &mut CrcDisplay,
) -> Result<(), fixray::SceneError> {
    let renderer = prepare::<T>(scene, size)?;
    draw::<T>(&renderer, display);
    Ok(())
}

/// `ExactRenderer::in_format`, out of line: see [`draw`].
#[inline(never)]
fn prepare<T: fixray::Real + Default>(
    scene: &fixray::Scene<3>,
    size: Size,
) -> Result<fixray::ExactRenderer<3, T>, fixray::SceneError> {
    fixray::ExactRenderer::<3, T>::in_format(scene, size)
}

/// `ExactRenderer::draw`, out of line and apart from the set-up.
///
/// The set-up calls non-generic code that every variant shares
/// (`Basis::new`, in `I32F32`, 13–17 KB), and LLVM inlines such a function
/// when it has one caller but not when it has five. With the set-up and
/// the pixel loop in one function, that choice changed the register
/// allocation of the pixel loop, and the count by up to 0.7 % depending on
/// which other variants were in the binary (M4F, `i16f16-sat`). Kept apart,
/// a build with one variant counts the same as the build with all of them,
/// to within the tick rounding (see README.md).
#[inline(never)]
fn draw<T: fixray::Real + Default>(
    renderer: &fixray::ExactRenderer<3, T>,
    display: &mut CrcDisplay,
) {
    match renderer.draw(display) {
        Ok(()) => {}
        Err(never) => match never {},
    }
}

/// A variant's measured function: [`render_in`] for one format (or, with
/// `C = BinaryColor`, [`render_i32f32_dithered`]; in the gallery's build,
/// the default renderer for a scene of `N` spheres, `gallery.rs`).
type RenderFn<C = Rgb565, const N: usize = 3> =
    fn(&fixray::Scene<N>, Size, &mut CrcDisplay<C>) -> Result<(), fixray::SceneError>;

/// One number format of the renderer, as the `variant=` of its line.
struct Variant {
    name: &'static str,
    render: RenderFn,
}

/// Defines, for each enabled variant, `fixray_qemu::render_<name>` (the
/// name with `-` as `_`): an `#[inline(never)]` function that is
/// [`render_in`] for that format, the code that the variant's count and
/// `flash-sizes.sh` measure; and [`VARIANTS`], in this order.
macro_rules! variants {
    ($($feature:literal => $name:literal, $func:ident, $real:ty;)*) => {
        $(
            #[cfg(feature = $feature)]
            #[inline(never)]
            fn $func(
                scene: &fixray::Scene<3>,
                size: Size,
                display: &mut CrcDisplay,
            ) -> Result<(), fixray::SceneError> {
                render_in::<$real>(scene, size, display)
            }
        )*

        /// The variants this build measures, in output order.
        const VARIANTS: &[Variant] = &[
            $(
                #[cfg(feature = $feature)]
                Variant { name: $name, render: $func },
            )*
        ];
    };
}

/// The default renderer, `fixray::Renderer` (scanline-coherent; it traces
/// in `I32F32` where it traces), set up and drawn out of line like the
/// variants: its line is `variant=fast`.
#[cfg(feature = "fast")]
#[inline(never)]
fn render_fast(
    scene: &fixray::Scene<3>,
    size: Size,
    display: &mut CrcDisplay,
) -> Result<(), fixray::SceneError> {
    render_fast_in(scene, size, display)
}

/// The body of [`render_fast`], for a scene of any sphere count: in the
/// gallery's build, each sphere count has its own out-of-line copy
/// (`render_fast_n<N>`, see `gallery.rs`).
#[cfg(any(feature = "fast", feature = "gallery"))]
#[inline(always)]
fn render_fast_in<const N: usize>(
    scene: &fixray::Scene<N>,
    size: Size,
    display: &mut CrcDisplay,
) -> Result<(), fixray::SceneError> {
    // Drawn where `prepare_fast` put it: moved out of the `Result` first,
    // the renderer took its size in stack twice.
    match &prepare_fast(scene, size) {
        Ok(renderer) => {
            draw_fast(renderer, display);
            Ok(())
        }
        Err(error) => Err(*error),
    }
}

/// `Renderer::new`, out of line: see [`draw`].
#[cfg(any(feature = "fast", feature = "gallery"))]
#[inline(never)]
fn prepare_fast<const N: usize>(
    scene: &fixray::Scene<N>,
    size: Size,
) -> Result<fixray::Renderer<N>, fixray::SceneError> {
    fixray::Renderer::new(scene, size)
}

/// `Renderer::draw`, out of line: see [`draw`].
#[cfg(any(feature = "fast", feature = "gallery"))]
#[inline(never)]
fn draw_fast<const N: usize>(renderer: &fixray::Renderer<N>, display: &mut CrcDisplay) {
    match renderer.draw(display) {
        Ok(()) => {}
        Err(never) => match never {},
    }
}

/// The same scanline algorithm in `f32` (`fixray::scan_f32`, issue E),
/// with the target's square root ([`sqrt::TargetSqrt`]: `vsqrt.f32` on
/// M4F, libm's software root on M0), set up and drawn out of line like
/// the others: its line is `variant=fast-f32`.
#[cfg(feature = "fast-f32")]
#[inline(never)]
fn render_fast_f32(
    scene: &fixray::Scene<3>,
    size: Size,
    display: &mut CrcDisplay,
) -> Result<(), fixray::SceneError> {
    let renderer = prepare_fast_f32(scene, size)?;
    draw_fast_f32(&renderer, display);
    Ok(())
}

/// The `f32` scanline renderer of this target.
#[cfg(feature = "fast-f32")]
type ScanF32 = fixray::scan_f32::ScanF32Renderer<3, sqrt::TargetSqrt>;

/// `ScanF32Renderer::with_sqrt`, out of line: see [`draw`].
#[cfg(feature = "fast-f32")]
#[inline(never)]
fn prepare_fast_f32(scene: &fixray::Scene<3>, size: Size) -> Result<ScanF32, fixray::SceneError> {
    ScanF32::with_sqrt(scene, size)
}

/// `ScanF32Renderer::draw`, out of line: see [`draw`].
#[cfg(feature = "fast-f32")]
#[inline(never)]
fn draw_fast_f32(renderer: &ScanF32, display: &mut CrcDisplay) {
    match renderer.draw(display) {
        Ok(()) => {}
        Err(never) => match never {},
    }
}

/// The scanline renderers (fixed point, then `f32`), measured first.
const FAST: &[Variant] = &[
    #[cfg(feature = "fast")]
    Variant {
        name: "fast",
        render: render_fast,
    },
    #[cfg(feature = "fast-f32")]
    Variant {
        name: "fast-f32",
        render: render_fast_f32,
    },
];

variants! {
    "i32f32" => "i32f32", render_i32f32, fixray::I32F32;
    "i32f32-root16" => "i32f32-root16", render_i32f32_root16, fixray::variants::I32F32Root16;
    "i16f16-sat" => "i16f16-sat", render_i16f16_sat, fixray::variants::Sat16F16;
    "f32-libm" => "f32-libm", render_f32_libm, fixray::variants::F32Libm;
    "f32-micromath" => "f32-micromath", render_f32_micromath, fixray::variants::F32Micromath;
}

/// The 1-bit frame's measured function: the default format's set-up and
/// `ExactRenderer::draw_dithered` into a `BinaryColor` display, out of line like
/// the variants' functions, and for the same reasons. It traces in
/// [`twin::I32F32Twin`], `I32F32` under another name, so that it does not
/// share (and change the inlining of) `render_i32f32`'s tracer; its frame
/// is the `I32F32` frame bit for bit. Its name makes `flash-sizes.sh` count
/// its flash as that of a variant `i32f32-dithered`.
#[cfg(feature = "i32f32-dithered")]
#[inline(never)]
fn render_i32f32_dithered(
    scene: &fixray::Scene<3>,
    size: Size,
    display: &mut CrcDisplay<BinaryColor>,
) -> Result<(), fixray::SceneError> {
    let renderer = prepare::<twin::I32F32Twin>(scene, size)?;
    draw_dithered(&renderer, display);
    Ok(())
}

/// `ExactRenderer::draw_dithered`, out of line: see [`draw`].
#[cfg(feature = "i32f32-dithered")]
#[inline(never)]
fn draw_dithered(
    renderer: &fixray::ExactRenderer<3, twin::I32F32Twin>,
    display: &mut CrcDisplay<BinaryColor>,
) {
    match renderer.draw_dithered(display) {
        Ok(()) => {}
        Err(never) => match never {},
    }
}

/// The variant that `fixray-io` checks the display exclusion on.
const IO_VARIANT: &str = "i32f32";

/// What one benchmark run found.
struct Bench {
    /// Instructions of the variant's `render`, those inside the display
    /// excluded.
    instructions: u64,
    /// Instructions inside the display (excluded from `instructions`).
    excluded: u64,
    checksum: Option<u32>,
    /// Stack high-water mark of the measured block, in bytes (`None`: it
    /// reached the bottom of RAM).
    stack_bytes: Option<u32>,
}

/// Counts `render` (a variant's [`render_in`]) of `scene` (named `name`:
/// [`TABLE`], or a gallery scene) at `size` (240×240; 128×64 for the 1-bit
/// frame) into a [`CrcDisplay`], less the instructions spent inside the
/// display (see `display.rs`):
/// `ExactRenderer::in_format` plus `ExactRenderer::draw` (or `draw_dithered`).
/// The stack is painted before the count starts and scanned after it ends.
/// With `crc` off the display drops the pixels, for the leak check of
/// `fixray-io`.
///
/// `render` is called through a `black_box`ed pointer: one indirect call,
/// the same code for every variant, and this function is not specialised
/// (nor `render` inlined) per variant.
#[inline(never)]
fn bench_render<C: PixelColor + Into<Rgb565>, const N: usize>(
    counter: &mut Counter,
    render: RenderFn<C, N>,
    (name, scene): (&str, &fixray::Scene<N>),
    size: Size,
    crc: bool,
) -> Bench {
    let render = black_box(render);
    let scene = black_box(*scene);
    let size = black_box(size);
    let mut display = CrcDisplay::<C>::new(size, crc);
    // The display's address escapes: the compiler must keep its updates in
    // order with the counter reads (asm with a memory clobber).
    black_box(&mut display);
    let ((drawn, ticks), stack_bytes) = stack::high_water(|| {
        counter.start(counter::SHIFT);
        let start = counter::now();
        let drawn = render(&scene, size, &mut display);
        let end = counter::now();
        (drawn, end - start)
    });
    if let Err(err) = drawn {
        panic!(
            "the {name} scene does not render at {}x{}: {err:?}",
            size.width, size.height
        );
    }
    let excluded = display.excluded_ticks();
    Bench {
        instructions: instructions(ticks - excluded),
        excluded: instructions(excluded),
        checksum: display.finish(),
        stack_bytes,
    }
}

/// The display's own cost, for reference, and a check that it stays out of
/// the count:
/// - `crc_instructions`: what the benchmark excluded (the CRC of a frame);
/// - `residual_instructions`: what it cannot exclude, measured on a dummy
///   240×240 frame sent row by row as fixray sends it (calls, the edges of
///   the counter reads, and this loop's own few instructions per row);
/// - `without_crc`: the benchmark's count with the display dropping every
///   pixel, the same code otherwise; `leak` = benchmark − that. The two
///   runs differ only inside the excluded windows, so `leak` is tick
///   rounding alone, under 2 ticks per read pair, (rows + 1) pairs per run,
///   two runs: `leak_bound`; a CRC leaking into the count (about 2.3–2.9
///   million instructions) is far above that, and makes `ok=false`.
fn bench_io(counter: &mut Counter, bench: &Bench, without_crc: &Bench) -> bool {
    let size = Size::new(WIDTH, HEIGHT);
    let mut row = [Rgb565::BLACK; WIDTH as usize];
    for (x, pixel) in row.iter_mut().enumerate() {
        *pixel = Rgb565::new(x as u8 & 31, (x * 7) as u8 & 63, (x * 3) as u8 & 31);
    }
    let row = black_box(row);
    let mut display = CrcDisplay::<Rgb565>::new(size, true);
    black_box(&mut display);
    let total = measure(counter, || {
        for y in 0..HEIGHT as i32 {
            let area = Rectangle::new(Point::new(0, y), Size::new(WIDTH, 1));
            let _ = display.fill_contiguous(&area, row.iter().copied());
        }
    });
    let residual = total - instructions(display.excluded_ticks());
    let leak = bench.instructions as i64 - without_crc.instructions as i64;
    let leak_bound = 2 * (u64::from(HEIGHT) + 1) * INSNS_PER_TICK;
    let ok = leak.unsigned_abs() < leak_bound;
    emit!(
        "fixray-io target={TARGET} size={WIDTH}x{HEIGHT} crc_instructions={} residual_instructions={residual} without_crc={} leak={leak} leak_bound={leak_bound} ok={ok}",
        bench.excluded,
        without_crc.instructions,
    );
    ok
}

/// Prints a variant's `fixray-bench` line; false if its frame or stack
/// could not be measured.
fn report(name: &str, bench: &Bench) -> bool {
    report_line(
        "fixray-bench",
        "table",
        name,
        "",
        (WIDTH, HEIGHT),
        bench,
        "",
    )
}

/// Prints the 1-bit frame's `fixray-bench-binary` line (a name of its
/// own, so that readers of the `fixray-bench` lines, which key them by
/// variant, see exactly the five variants); false if its frame or stack
/// could not be measured.
#[cfg(feature = "i32f32-dithered")]
fn report_binary(bench: &Bench) -> bool {
    report_line(
        "fixray-bench-binary",
        "table",
        "i32f32-dithered",
        " color=binary",
        (BINARY_WIDTH, BINARY_HEIGHT),
        bench,
        "",
    )
}

/// One measurement line, `<kind> target=… scene=<scene> size=WxH
/// variant=<name><extra> instructions=… per_px=… checksum=…
/// stack_bytes=…<tail>`, and a message for each figure that could not be
/// measured; false then.
fn report_line(
    kind: &str,
    scene: &str,
    name: &str,
    extra: &str,
    (width, height): (u32, u32),
    bench: &Bench,
    tail: &str,
) -> bool {
    let pixels = u64::from(width * height);
    let tenths = (bench.instructions * 10 + pixels / 2) / pixels;
    let checksum = bench.checksum.unwrap_or(0);
    let stack_bytes = bench.stack_bytes.unwrap_or(u32::MAX);
    emit!(
        "{kind} target={TARGET} scene={scene} size={width}x{height} variant={name}{extra} instructions={} per_px={}.{} checksum={checksum:08X} stack_bytes={stack_bytes}{tail}",
        bench.instructions,
        tenths / 10,
        tenths % 10,
    );
    if bench.checksum.is_none() {
        heprintln!(
            "fixray-qemu: {scene} {name}: the display did not get one row-major {width}x{height} frame"
        );
    }
    if bench.stack_bytes.is_none() {
        heprintln!("fixray-qemu: {scene} {name}: the stack reached the bottom of RAM");
    }
    bench.checksum.is_some() && bench.stack_bytes.is_some()
}

#[entry]
fn main() -> ! {
    let peripherals = cortex_m::Peripherals::take().unwrap();
    let mut counter = Counter::new(peripherals.SYST);

    let mut ok = selftest(&mut counter);
    ok &= calibrate(&mut counter, 1_000_000);
    ok &= calibrate(&mut counter, 5_000_000);

    // The display-exclusion check, on the default format only: its run with
    // the CRC on is also that variant's benchmark.
    let size = Size::new(WIDTH, HEIGHT);
    let mut io_bench = None;
    if let Some(variant) = VARIANTS.iter().find(|v| v.name == IO_VARIANT) {
        let without_crc = bench_render(&mut counter, variant.render, TABLE, size, false);
        let bench = bench_render(&mut counter, variant.render, TABLE, size, true);
        ok &= bench_io(&mut counter, &bench, &without_crc);
        io_bench = Some(bench);
    }
    for variant in FAST.iter().chain(VARIANTS) {
        let measured = if variant.name == IO_VARIANT {
            io_bench.take()
        } else {
            None
        };
        let bench = measured
            .unwrap_or_else(|| bench_render(&mut counter, variant.render, TABLE, size, true));
        ok &= report(variant.name, &bench);
    }

    // The 1-bit frame, after every variant, so that their runs are as
    // before it existed.
    #[cfg(feature = "i32f32-dithered")]
    {
        let size = Size::new(BINARY_WIDTH, BINARY_HEIGHT);
        let bench = bench_render(&mut counter, render_i32f32_dithered, TABLE, size, true);
        ok &= report_binary(&bench);
    }

    // The gallery: in its own build, where nothing above is measured.
    #[cfg(feature = "gallery")]
    {
        ok &= gallery::bench_all(&mut counter);
    }

    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::nop();
    }
}

/// A fault exits QEMU with status 1 instead of hanging it.
#[exception]
unsafe fn HardFault(frame: &ExceptionFrame) -> ! {
    heprintln!("fixray-qemu: HardFault at pc={:#010x}", frame.pc());
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::nop();
    }
}

/// So does any unexpected interrupt.
#[exception]
unsafe fn DefaultHandler(irqn: i16) {
    heprintln!("fixray-qemu: unexpected exception {}", irqn);
    debug::exit(debug::EXIT_FAILURE);
}
