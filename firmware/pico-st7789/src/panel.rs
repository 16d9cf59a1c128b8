//! The ST7789 as an embedded-graphics `DrawTarget` that streams rows to the
//! panel by DMA while the renderer traces the next ones.
//!
//! - **One window a frame.** A full-width rectangle (fixray's rows: one
//!   `fill_contiguous` each, or one `fill_solid` for a row of sky, top to
//!   bottom) opens a window from its row to the panel's bottom (`CASET`,
//!   `RASET`, `RAMWR`); the rows after it go on in the same window with no
//!   command in between.
//! - **Rows by DMA.** fixray renders each row straight into a ring of
//!   line buffers (`Rgb565`, which the DMA reads as the `u16` of its bits),
//!   lent through [`RowSink`]; a row of one colour is that colour once,
//!   which the DMA repeats. A `DrawTarget` call's colours are copied in. What is queued
//!   goes out as *runs*: consecutive rows merge into one run, which is one
//!   DMA transfer paced by SPI1's TX DREQ. A run is handed to the DMA once
//!   it holds [`BATCH_ROWS`] rows or another run follows it (a transfer
//!   costs a few hundred cycles to set up). Two channels take turns
//!   (rp2040-hal's `double_buffer`): while one sends a run, the next is
//!   chained behind it, so the wire does not stop between runs, nor while
//!   the firmware is away preparing the next frame ([`Panel::kick`]).
//! - **16-bit SPI frames.** A halfword goes out most significant byte
//!   first, so the panel receives big-endian Rgb565 with no byte swap on
//!   the CPU. A command goes out as
//!   `[NOP, command]` (the ST7789's `NOP`, 0x00, does nothing), and
//!   `CASET`/`RASET`'s four bytes as two frames.
//! - **Windows wait in the queue.** A window is a mark on the run that
//!   follows it. The commands are sent when the DMA reaches the mark and
//!   the SPI is idle (its FIFO drained), at the first call that finds it
//!   so: DC (low for command bytes, high for data) and CS change only then,
//!   and the CPU does not wait for the wire to drain.
//! - **Anything else** (a rectangle that is not full width, one partly off
//!   the panel, single pixels) gets a window of its own, through the same
//!   queue; the next full-width row opens a new frame window.
//!
//! The CPU waits only when the ring or the queue is full, or in
//! [`Panel::kick`] for a channel to take the last runs, and every wait is
//! bounded: a transfer that does not finish, or a DMA bus error, gives
//! [`PanelError`] (the caller skips the frame; what was queued and not yet
//! sent is dropped, and the next row opens a new window), never a hang.

use core::convert::Infallible;
use core::mem;
use core::ops::Range;

use embedded_graphics::{pixelcolor::Rgb565, prelude::*, primitives::Rectangle};
use embedded_hal::digital::OutputPin;
use embedded_hal_nb::spi::FullDuplex;
use fixray::RowSink;
use rp2040_hal::{
    dma::{double_buffer, ReadTarget, SingleChannel},
    spi::{Enabled, Spi, SpiDevice, ValidSpiPinout},
};

/// The SPI bus as the panel uses it after init: 16-bit frames.
pub type Bus<D, P> = Spi<Enabled, D, P, 16>;

/// ST7789 commands.
const NOP: u16 = 0x00;
const CASET: u16 = 0x2a;
const RASET: u16 = 0x2b;
const RAMWR: u16 = 0x2c;

/// Runs the queue holds: a frame's sky is a run per colour, and it can be
/// some tens of rows ahead of the wire.
const RUNS: usize = 64;

/// Rows a run gathers before it is sent (see `Panel::ready`), at most half
/// the ring.
const BATCH_ROWS: usize = 4;

/// The most polls in one wait before it gives up. A poll of the SPI's
/// status takes about 10 cycles, one that moves the queue along 100 to 300:
/// from 20 ms to about 0.5 s at 125 MHz. The longest real waits are some
/// hundred cycles for the SPI (its FIFO draining) and 4 ms for the queue
/// (the whole ring going out). Not a time from the timer: the emulator
/// harness starts frame 0 at the firmware's last timer read.
const POLL_LIMIT: u32 = 1 << 18;

/// Why a draw did not reach the panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PanelError {
    /// The DMA or the SPI did not finish within [`POLL_LIMIT`] polls.
    Timeout,
    /// A DMA channel reported a bus error.
    Dma,
}

// The ring is `Rgb565`, which the DMA reads as halfwords: `Rgb565` is a
// struct of one field, `RawU16`, itself a struct of one `u16`. A struct
// as large as its only field has no padding, so that field is at offset 0
// and the `Rgb565`'s bytes are its `u16`'s, `into_storage()`.
const _: () = assert!(
    mem::size_of::<Rgb565>() == mem::size_of::<u16>()
        && mem::align_of::<Rgb565>() == mem::align_of::<u16>()
);

/// What one DMA transfer reads: `len` halfwords from `ptr`, or the
/// halfword at `ptr` `len` times.
pub struct Span {
    ptr: *const u16,
    len: usize,
    increment: bool,
}

// SAFETY: `Span`s are made only by `Panel::span`, from a run in the ring, a
// `&'static mut [Rgb565]` that the panel owns (so the memory is never
// freed), each pixel one halfword (the assertion above): `len` halfwords
// from `ptr` if `increment`, else the one at `ptr`. A run's
// ring pixels stay out of the ring's free part, which is all the panel
// writes to, until the run is popped, and a run is popped only when its
// transfer is done (a failed draw drops only runs that no transfer holds).
// The address and length never change.
unsafe impl ReadTarget for Span {
    type ReceivedWord = u16;

    fn rx_treq() -> Option<u8> {
        None
    }

    fn rx_address_count(&self) -> (u32, u32) {
        (self.ptr as u32, self.len as u32)
    }

    fn rx_increment(&self) -> bool {
        self.increment
    }
}

/// One transfer's worth of pixels for the wire.
#[derive(Clone, Copy)]
struct Run {
    /// The window to open (`CASET` x0..x1, `RASET` y0..y1 in the
    /// controller's coordinates) before this run's pixels.
    window: Option<[u16; 4]>,
    /// Where its pixels, or its one colour, start in the ring.
    start: usize,
    /// Ring pixels it holds until it is sent: its pixels (or 1, for one
    /// colour), and any end of the ring skipped after it.
    footprint: usize,
    /// Pixels on the wire.
    count: usize,
    /// `count` pixels from `start`, or the one at `start` `count` times.
    copied: bool,
    /// Held by a DMA channel (sending or chained): it no longer grows.
    loaded: bool,
}

/// The runs waiting for the wire, oldest first: a fixed ring of [`RUNS`].
struct Runs {
    runs: [Run; RUNS],
    first: usize,
    len: usize,
}

impl Runs {
    fn new() -> Self {
        let empty = Run {
            window: None,
            start: 0,
            footprint: 0,
            count: 0,
            copied: true,
            loaded: false,
        };
        Self {
            runs: [empty; RUNS],
            first: 0,
            len: 0,
        }
    }

    fn index(&self, n: usize) -> usize {
        let index = self.first + n;
        if index >= RUNS {
            index - RUNS
        } else {
            index
        }
    }

    fn get(&self, n: usize) -> Option<&Run> {
        (n < self.len).then(|| &self.runs[self.index(n)])
    }

    fn get_mut(&mut self, n: usize) -> Option<&mut Run> {
        let index = self.index(n);
        (n < self.len).then(|| &mut self.runs[index])
    }

    fn back_mut(&mut self) -> Option<&mut Run> {
        self.len.checked_sub(1).and_then(|n| self.get_mut(n))
    }

    fn push(&mut self, run: Run) {
        let index = self.index(self.len);
        self.runs[index] = run;
        self.len += 1;
    }

    fn pop_front(&mut self) -> Option<Run> {
        let run = *self.get_mut(0)?;
        self.first = self.index(1);
        self.len -= 1;
        Some(run)
    }

    fn pop_back(&mut self) -> Option<Run> {
        let run = *self.back_mut()?;
        self.len -= 1;
        Some(run)
    }
}

/// The two DMA channels and the SPI: idle, sending a run, or sending one
/// with the next chained behind it.
enum Link<C1: SingleChannel, C2: SingleChannel, D: SpiDevice, P: ValidSpiPinout<D>> {
    Idle {
        ch: (C1, C2),
        spi: Bus<D, P>,
    },
    One(double_buffer::Transfer<C1, C2, Span, Bus<D, P>, ()>),
    Two(double_buffer::Transfer<C1, C2, Span, Bus<D, P>, double_buffer::ReadNext<Span>>),
    /// Only while `Link` is being replaced.
    Taken,
}

/// What the producer's side of the queue is filling.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Window {
    /// No window open since start or since a failed draw.
    None,
    /// A full-width window down to the panel's bottom, its next pixel at
    /// the start of row `next`: full-width rows from `next` on go into it.
    Rows { next: u16 },
    /// Some other window: the next full-width row opens a new one.
    Other,
}

/// The panel: SPI1 with two DMA channels, DC and CS, the ring of line
/// buffers and the queue of runs.
pub struct Panel<C1, C2, D, P, DC, CS>
where
    C1: SingleChannel,
    C2: SingleChannel,
    D: SpiDevice,
    P: ValidSpiPinout<D>,
{
    link: Link<C1, C2, D, P>,
    dc: DC,
    cs: CS,
    ring: &'static mut [Rgb565],
    /// The first ring pixel a queued run holds.
    tail: usize,
    /// Ring pixels the queued runs hold, from `tail`.
    used: usize,
    /// Where the next pixel is written: `tail + used`, around the ring.
    head: usize,
    runs: Runs,
    /// Pixels at `head` lent by [`RowSink::row_buffer`], not yet queued.
    lent: usize,
    /// Pixels a run gathers before it is sent, unless it is followed.
    batch: usize,
    /// Send runs however short they are (while waiting for the wire).
    flushing: bool,
    /// The window the next run opens, if it is a new one.
    opening: Option<[u16; 4]>,
    window: Window,
    width: u16,
    height: u16,
    /// The panel's origin in the controller's memory.
    offset: (u16, u16),
}

impl<C1, C2, D, P, DC, CS> Panel<C1, C2, D, P, DC, CS>
where
    C1: SingleChannel,
    C2: SingleChannel,
    D: SpiDevice,
    P: ValidSpiPinout<D>,
    DC: OutputPin<Error = Infallible>,
    CS: OutputPin<Error = Infallible>,
{
    /// A `width`×`height` panel at `offset` in the controller's memory,
    /// already initialised (sleep-out, colour mode, ...), on `spi` (16-bit
    /// frames) with DMA channels `ch`. `ring` holds the line buffers: some
    /// rows of `width` pixels (at least one).
    pub fn new(
        ch: (C1, C2),
        spi: Bus<D, P>,
        dc: DC,
        cs: CS,
        ring: &'static mut [Rgb565],
        size: (u16, u16),
        offset: (u16, u16),
    ) -> Self {
        let (width, height) = size;
        let ring_rows = ring.len() / usize::from(width).max(1);
        let mut panel = Self {
            link: Link::Idle { ch, spi },
            dc,
            cs,
            ring,
            tail: 0,
            used: 0,
            head: 0,
            runs: Runs::new(),
            lent: 0,
            // At most half the ring, so that a batch can gather while the
            // other half goes out.
            batch: BATCH_ROWS.min(ring_rows / 2).max(1) * usize::from(width),
            flushing: false,
            opening: None,
            window: Window::None,
            width,
            height,
            offset,
        };
        let Ok(()) = panel.cs.set_high();
        panel
    }

    // ---- The wire: the DMA and the windows --------------------------------

    /// Moves the queue along without waiting: notes finished transfers,
    /// opens the next window once the SPI is idle, starts the next run and
    /// chains the one after it.
    #[inline(never)]
    fn pump(&mut self) -> Result<(), PanelError> {
        loop {
            match &self.link {
                Link::Two(transfer) if transfer.is_done() => {
                    let Link::Two(transfer) = mem::replace(&mut self.link, Link::Taken) else {
                        unreachable!()
                    };
                    let (_sent, next) = transfer.wait();
                    self.link = Link::One(next);
                    self.sent();
                }
                Link::One(transfer) if transfer.is_done() => {
                    let Link::One(transfer) = mem::replace(&mut self.link, Link::Taken) else {
                        unreachable!()
                    };
                    let (c1, c2, _sent, spi) = transfer.wait();
                    let error = bus_error(&c1) | bus_error(&c2);
                    self.link = Link::Idle { ch: (c1, c2), spi };
                    self.sent();
                    if error {
                        return Err(self.fail(PanelError::Dma));
                    }
                }
                Link::Idle { spi, .. } => {
                    if !self.ready(0) {
                        return Ok(());
                    }
                    let Some(run) = self.runs.get_mut(0) else {
                        return Ok(());
                    };
                    if let Some(window) = run.window {
                        if spi.is_busy() {
                            return Ok(());
                        }
                        run.window = None;
                        self.open(window)?;
                    }
                    let Link::Idle { ch, spi } = mem::replace(&mut self.link, Link::Taken) else {
                        unreachable!()
                    };
                    let span = self.span(0);
                    self.link = Link::One(double_buffer::Config::new(ch, span, spi).start());
                }
                Link::One(_) => {
                    // Chain the next run unless a window comes first.
                    match self.runs.get(1) {
                        Some(run) if run.window.is_none() && self.ready(1) => {}
                        _ => return Ok(()),
                    }
                    let Link::One(transfer) = mem::replace(&mut self.link, Link::Taken) else {
                        unreachable!()
                    };
                    let span = self.span(1);
                    self.link = Link::Two(transfer.read_next(span));
                    return Ok(());
                }
                Link::Two(_) | Link::Taken => return Ok(()),
            }
        }
    }

    /// [`pump`](Self::pump) where it has something to do: after each
    /// queued row, the DMA is most often still busy, or the queue short of
    /// a batch, and this is a register read.
    #[inline(always)]
    fn nudge(&mut self) -> Result<(), PanelError> {
        let work = match &self.link {
            Link::Two(transfer) => transfer.is_done(),
            Link::One(transfer) => {
                transfer.is_done()
                    || (self.runs.get(1).is_some_and(|run| run.window.is_none()) && self.ready(1))
            }
            Link::Idle { .. } => self.ready(0),
            Link::Taken => false,
        };
        if work {
            self.pump()
        } else {
            Ok(())
        }
    }

    /// Whether queued run `n` is ready for a DMA channel: it has stopped
    /// growing (a run follows it), or it holds at least a batch of pixels,
    /// or the panel is being flushed. Starting a transfer (and chaining the
    /// next) costs a few hundred cycles, so while the renderer is slower
    /// than the wire, rows go out a batch at a time, not one by one.
    #[inline(always)]
    fn ready(&self, n: usize) -> bool {
        match self.runs.get(n) {
            Some(run) => self.flushing || n + 1 < self.runs.len || run.count >= self.batch,
            None => false,
        }
    }

    /// The transfer for queued run `n`, which is then loaded.
    fn span(&mut self, n: usize) -> Span {
        let ring = self.ring.as_ptr().cast::<u16>();
        let Some(run) = self.runs.get_mut(n) else {
            // Never: `pump` asks only for runs it has found.
            return Span {
                ptr: ring,
                len: 0,
                increment: false,
            };
        };
        run.loaded = true;
        Span {
            ptr: ring.wrapping_add(run.start),
            len: run.count,
            increment: run.copied,
        }
    }

    /// The oldest run is on the wire: its ring pixels are free.
    fn sent(&mut self) {
        if let Some(run) = self.runs.pop_front() {
            self.tail += run.footprint;
            if self.tail >= self.ring.len() {
                self.tail -= self.ring.len();
            }
            self.used -= run.footprint;
        }
        if self.used == 0 {
            // Empty: start again at the ring's beginning.
            self.tail = 0;
            self.head = 0;
        }
    }

    /// After an error: drops the runs no DMA channel holds (those sent go
    /// on, their ring pixels stay held until they are done), forgets the
    /// window; returns `error`.
    fn fail(&mut self, error: PanelError) -> PanelError {
        while self.runs.back_mut().is_some_and(|run| !run.loaded) {
            if let Some(run) = self.runs.pop_back() {
                self.used -= run.footprint;
            }
        }
        self.head = self.tail + self.used;
        if self.head >= self.ring.len() {
            self.head -= self.ring.len();
        }
        self.opening = None;
        self.window = Window::None;
        error
    }

    /// Sends a window's commands (the link idle, the SPI idle): CS high
    /// and low again, so that each window starts on a freshly selected
    /// interface, then `CASET`, `RASET` and `RAMWR`, DC left high.
    fn open(&mut self, [x0, y0, x1, y1]: [u16; 4]) -> Result<(), PanelError> {
        let Ok(()) = self.cs.set_high();
        let Ok(()) = self.cs.set_low();
        self.command(CASET, &[x0, x1])?;
        self.command(RASET, &[y0, y1])?;
        self.command(RAMWR, &[])
    }

    /// One command and its parameters (the link idle, the SPI idle): DC low
    /// for `[NOP, command]`, then high for the parameters.
    fn command(&mut self, command: u16, parameters: &[u16]) -> Result<(), PanelError> {
        let Ok(()) = self.dc.set_low();
        self.send(&[(NOP << 8) | command])?;
        self.spi_idle()?;
        let Ok(()) = self.dc.set_high();
        self.send(parameters)?;
        self.spi_idle()
    }

    /// Writes 16-bit frames into the SPI's FIFO (the link idle).
    fn send(&mut self, frames: &[u16]) -> Result<(), PanelError> {
        let Link::Idle { spi, .. } = &mut self.link else {
            return Err(self.fail(PanelError::Timeout));
        };
        for &frame in frames {
            let mut polls = 0;
            // What the SPI receives is never read: its receive FIFO fills
            // and then drops frames, which the PL022 allows (its overrun
            // interrupt is off).
            while FullDuplex::write(spi, frame).is_err() {
                polls += 1;
                if polls > POLL_LIMIT {
                    return Err(self.fail(PanelError::Timeout));
                }
            }
        }
        Ok(())
    }

    /// Waits for the SPI's FIFO to drain and its last frame to go out (the
    /// link idle).
    fn spi_idle(&mut self) -> Result<(), PanelError> {
        let Link::Idle { spi, .. } = &self.link else {
            return Err(self.fail(PanelError::Timeout));
        };
        let mut polls = 0;
        while spi.is_busy() {
            polls += 1;
            if polls > POLL_LIMIT {
                return Err(self.fail(PanelError::Timeout));
            }
        }
        Ok(())
    }

    /// Waits until `len` ring pixels can be written in one piece at `head`,
    /// and a run can be queued. At the ring's end, the rest of the ring is
    /// skipped (held by the last run) if the beginning has room.
    #[inline]
    fn room(&mut self, len: usize) -> Result<(), PanelError> {
        let mut polls = 0;
        loop {
            if self.runs.len < RUNS {
                if self.used == 0 {
                    // Empty (no run holds a pixel): from the beginning.
                    self.tail = 0;
                    self.head = 0;
                    return Ok(());
                }
                if self.head > self.tail {
                    // Free: the end of the ring, then its beginning.
                    if self.head + len <= self.ring.len() {
                        return Ok(());
                    }
                    // Skip to the beginning if it has room; the last run
                    // holds the skipped end until it is sent.
                    if len <= self.tail {
                        let skipped = self.ring.len() - self.head;
                        if let Some(run) = self.runs.back_mut() {
                            run.footprint += skipped;
                        }
                        self.used += skipped;
                        self.head = 0;
                        return Ok(());
                    }
                } else if self.head < self.tail && self.head + len <= self.tail {
                    // Free: from `head` to `tail`.
                    return Ok(());
                }
                // Else full (`head == tail`, pixels held).
            }
            self.flushing = true;
            let pumped = self.pump();
            self.flushing = false;
            pumped?;
            polls += 1;
            if polls > POLL_LIMIT {
                return Err(self.fail(PanelError::Timeout));
            }
        }
    }

    /// `len` copied pixels were written at `head`: they join the last run
    /// if they continue it, else start one.
    #[inline(always)]
    fn queue_copied(&mut self, len: usize) -> Result<(), PanelError> {
        let head = self.head;
        let opening = self.opening.take();
        match self.runs.back_mut() {
            Some(run)
                if opening.is_none()
                    && run.copied
                    && !run.loaded
                    && run.start + run.footprint == head =>
            {
                run.count += len;
                run.footprint += len;
            }
            _ => self.runs.push(Run {
                window: opening,
                start: head,
                footprint: len,
                count: len,
                copied: true,
                loaded: false,
            }),
        }
        self.advance(len);
        self.nudge()
    }

    /// `count` pixels of `color`: they join the last run if it is the same
    /// colour, else the colour is written once at `head` and starts a run.
    #[inline(never)]
    fn queue_solid(&mut self, color: Rgb565, count: usize) -> Result<(), PanelError> {
        let opening = self.opening;
        let ring = &self.ring;
        if let Some(run) = self.runs.back_mut() {
            if opening.is_none() && !run.copied && !run.loaded && ring[run.start] == color {
                run.count += count;
                return self.nudge();
            }
        }
        self.room(1)?;
        let head = self.head;
        self.ring[head] = color;
        self.runs.push(Run {
            window: self.opening.take(),
            start: head,
            footprint: 1,
            count,
            copied: false,
            loaded: false,
        });
        self.advance(1);
        self.nudge()
    }

    fn advance(&mut self, len: usize) {
        self.used += len;
        self.head += len;
        if self.head >= self.ring.len() {
            self.head -= self.ring.len();
        }
    }

    /// Waits until every queued run up to the next window is held by a DMA
    /// channel, so that the wire runs on while the firmware is away (a
    /// frame's last rows, while the next frame is prepared). Until then,
    /// the last pixels drawn may wait for the next draw call.
    pub fn kick(&mut self) -> Result<(), PanelError> {
        let mut polls = 0;
        loop {
            self.flushing = true;
            let pumped = self.pump();
            self.flushing = false;
            pumped?;
            let mut pending = false;
            for n in 0..self.runs.len {
                match self.runs.get(n) {
                    Some(run) if n > 0 && run.window.is_some() => break,
                    Some(run) if !run.loaded => pending = true,
                    _ => {}
                }
            }
            if !pending {
                return Ok(());
            }
            polls += 1;
            if polls > POLL_LIMIT {
                return Err(self.fail(PanelError::Timeout));
            }
        }
    }

    // ---- The picture -----------------------------------------------------

    /// Marks a window (panel coordinates, inclusive, on the panel) for the
    /// next pixels.
    fn window_for(&mut self, x0: u16, y0: u16, x1: u16, y1: u16) {
        let (dx, dy) = self.offset;
        self.opening = Some([
            x0.saturating_add(dx),
            y0.saturating_add(dy),
            x1.saturating_add(dx),
            y1.saturating_add(dy),
        ]);
    }

    /// Makes the next pixels go to the start of full-width row `row`.
    #[inline]
    fn at_row(&mut self, row: u16) {
        if self.window != (Window::Rows { next: row }) {
            self.window_for(0, row, self.width - 1, self.height - 1);
        }
        self.window = Window::Rows { next: row + 1 };
    }

    /// Row `row` from `colors` (its first `width` colours). Not inlined,
    /// as the calls below it: inlined into the renderer's row loop (all of
    /// which is in `main`), the panel's state is spilled around that loop's
    /// stack frame and every access takes a few instructions more.
    #[inline(never)]
    fn row<I>(&mut self, row: u16, colors: I) -> Result<(), PanelError>
    where
        I: Iterator<Item = Rgb565>,
    {
        let width = usize::from(self.width);
        if width > self.ring.len() {
            // A ring shorter than a row: in pieces.
            self.at_row(row);
            if self.pixels(colors.take(width))? < width {
                self.window = Window::Other;
            }
            return Ok(());
        }
        self.at_row(row);
        self.room(width)?;
        let head = self.head;
        // A zip of two slice iterators where the colours come from a
        // slice: a copy loop.
        let written = self.ring[head..head + width]
            .iter_mut()
            .zip(colors)
            .map(|(pixel, color)| *pixel = color)
            .count();
        if written < width {
            // Fewer colours than the row: the panel's pointer is inside it.
            self.window = Window::Other;
        }
        if written == 0 {
            return Ok(());
        }
        self.queue_copied(written)
    }

    /// Pixels for the window just marked, any number, through the ring in
    /// pieces of at most a row; returns how many.
    fn pixels<I>(&mut self, colors: I) -> Result<usize, PanelError>
    where
        I: Iterator<Item = Rgb565>,
    {
        let mut count = 0;
        let mut colors = colors.peekable();
        let piece = usize::from(self.width).min(self.ring.len());
        if piece == 0 {
            // No ring (or no width): nothing can be sent.
            return Err(self.fail(PanelError::Timeout));
        }
        while colors.peek().is_some() {
            self.room(piece)?;
            let head = self.head;
            let written = self.ring[head..head + piece]
                .iter_mut()
                .zip(&mut colors)
                .map(|(pixel, color)| *pixel = color)
                .count();
            self.queue_copied(written)?;
            count += written;
        }
        Ok(count)
    }

    /// The part of `area` on the panel, or `None`.
    fn visible(&self, area: &Rectangle) -> Option<Rectangle> {
        let visible = area.intersection(&self.bounding_box());
        (!visible.is_zero_sized()).then_some(visible)
    }

    /// Marks the window of `visible` (on the panel, not empty).
    fn window_of(&mut self, visible: &Rectangle) {
        self.window = Window::Other;
        if let Some(bottom_right) = visible.bottom_right() {
            // On the panel, so the coordinates fit in u16.
            self.window_for(
                visible.top_left.x as u16,
                visible.top_left.y as u16,
                bottom_right.x as u16,
                bottom_right.y as u16,
            );
        }
    }

    /// The rows of `area` if it is whole rows of the panel.
    fn full_rows(&self, area: &Rectangle) -> Option<core::ops::Range<u16>> {
        let top = area.top_left.y;
        let fits = self.width > 0
            && area.top_left.x == 0
            && area.size.width == u32::from(self.width)
            && top >= 0
            && top as u32 + area.size.height <= u32::from(self.height);
        fits.then(|| top as u16..(top as u32 + area.size.height) as u16)
    }

    /// Draws `area` row by row from `rows`, each slice one row of it (the
    /// fps label's box from [`crate::band::Band`]): what `fill_contiguous`
    /// does, a row's colours copied as a slice.
    pub fn fill_rows<'a>(
        &mut self,
        area: &Rectangle,
        rows: impl Iterator<Item = &'a [Rgb565]>,
    ) -> Result<(), PanelError> {
        let Some(visible) = self.visible(area) else {
            return Ok(());
        };
        self.window_of(&visible);
        // The visible part of each visible row.
        let skip_rows = (visible.top_left.y - area.top_left.y) as usize;
        let skip_cols = (visible.top_left.x - area.top_left.x) as usize;
        let width = (visible.size.width as usize).min(self.ring.len());
        for row in rows.skip(skip_rows).take(visible.size.height as usize) {
            let row = row.get(skip_cols..).unwrap_or(&[]);
            let len = row.len().min(width);
            if len == 0 {
                continue;
            }
            self.room(len)?;
            let head = self.head;
            self.ring[head..head + len].copy_from_slice(&row[..len]);
            self.queue_copied(len)?;
        }
        Ok(())
    }
}

/// Whether DMA channel `ch` has met a bus error (and clears the flags).
fn bus_error<CH: SingleChannel>(ch: &CH) -> bool {
    let error = ch.ch().ch_ctrl_trig().read().ahb_error().bit_is_set();
    if error {
        ch.ch().ch_al1_ctrl().modify(|_, w| {
            w.read_error().clear_bit_by_one();
            w.write_error().clear_bit_by_one()
        });
    }
    error
}

impl<C1, C2, D, P, DC, CS> OriginDimensions for Panel<C1, C2, D, P, DC, CS>
where
    C1: SingleChannel,
    C2: SingleChannel,
    D: SpiDevice,
    P: ValidSpiPinout<D>,
{
    fn size(&self) -> Size {
        Size::new(self.width.into(), self.height.into())
    }
}

impl<C1, C2, D, P, DC, CS> DrawTarget for Panel<C1, C2, D, P, DC, CS>
where
    C1: SingleChannel,
    C2: SingleChannel,
    D: SpiDevice,
    P: ValidSpiPinout<D>,
    DC: OutputPin<Error = Infallible>,
    CS: OutputPin<Error = Infallible>,
{
    type Color = Rgb565;
    type Error = PanelError;

    /// Each pixel in a 1×1 window of its own: correct, not fast (the fps
    /// label goes through [`crate::band::Band`] instead).
    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Pixel<Self::Color>>,
    {
        for Pixel(point, color) in pixels {
            let area = Rectangle::new(point, Size::new(1, 1));
            if let Some(visible) = self.visible(&area) {
                self.window_of(&visible);
                self.queue_solid(color, 1)?;
            }
        }
        Ok(())
    }

    fn fill_contiguous<I>(&mut self, area: &Rectangle, colors: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Self::Color>,
    {
        if let Some(rows) = self.full_rows(area) {
            let mut colors = colors.into_iter();
            if rows.len() == 1 {
                // One row (all of fixray's): the iterator itself, so that
                // the copy is a slice-to-slice loop.
                return self.row(rows.start, colors);
            }
            for row in rows {
                self.row(row, colors.by_ref().take(self.width.into()))?;
            }
            return Ok(());
        }
        let Some(visible) = self.visible(area) else {
            return Ok(());
        };
        self.window_of(&visible);
        if visible == *area {
            self.pixels(colors.into_iter())?;
        } else {
            // Partly off the panel: the colours of the visible part only.
            let inside = area
                .points()
                .zip(colors)
                .filter(|(point, _)| visible.contains(*point))
                .map(|(_, color)| color);
            self.pixels(inside)?;
        }
        Ok(())
    }

    fn fill_solid(&mut self, area: &Rectangle, color: Self::Color) -> Result<(), Self::Error> {
        if let Some(rows) = self.full_rows(area) {
            for row in rows {
                self.at_row(row);
                self.queue_solid(color, self.width.into())?;
            }
            return Ok(());
        }
        let Some(visible) = self.visible(area) else {
            return Ok(());
        };
        self.window_of(&visible);
        let count = visible.size.width as usize * visible.size.height as usize;
        self.queue_solid(color, count)
    }
}

/// fixray's rows rendered in the ring ([`fixray::Renderer::draw_into`]): a
/// full-width row is lent as the ring's next `width` pixels, in the frame's
/// window (as [`DrawTarget::fill_contiguous`] would queue it, with no
/// copy); a row of one colour is [`DrawTarget::fill_solid`]'s. Columns
/// that are not a whole row get a window of their own, and nothing is lent
/// off the panel (the renderer then ends the row).
impl<C1, C2, D, P, DC, CS> RowSink for Panel<C1, C2, D, P, DC, CS>
where
    C1: SingleChannel,
    C2: SingleChannel,
    D: SpiDevice,
    P: ValidSpiPinout<D>,
    DC: OutputPin<Error = Infallible>,
    CS: OutputPin<Error = Infallible>,
{
    type Color = Rgb565;
    type Error = PanelError;

    /// Not inlined, as [`Panel::row`] is not, for the same reason.
    #[inline(never)]
    fn row_buffer(&mut self, row: u32, cols: Range<u32>) -> Result<&mut [Rgb565], PanelError> {
        self.lent = 0;
        let end = cols.end.min(self.width.into());
        if row >= u32::from(self.height) || cols.start >= end {
            return Ok(&mut []);
        }
        // On the panel: `row` and the columns fit in u16.
        let len = ((end - cols.start) as usize).min(self.ring.len());
        if cols.start == 0 && len == usize::from(self.width) {
            self.at_row(row as u16);
        } else {
            let x = cols.start as u16;
            self.window = Window::Other;
            self.window_for(x, row as u16, x + (len - 1) as u16, row as u16);
        }
        self.room(len)?;
        self.lent = len;
        let head = self.head;
        Ok(&mut self.ring[head..head + len])
    }

    #[inline(never)]
    fn row_done(&mut self, _row: u32, cols: Range<u32>) -> Result<(), PanelError> {
        let lent = mem::take(&mut self.lent);
        let len = cols.len().min(lent);
        if len < lent {
            // Fewer pixels than the window was opened for: the panel's
            // pointer is inside it.
            self.window = Window::Other;
        }
        if len == 0 {
            return Ok(());
        }
        self.queue_copied(len)
    }

    fn solid_row(&mut self, row: u32, cols: Range<u32>, colour: Rgb565) -> Result<(), PanelError> {
        self.lent = 0;
        let area = Rectangle::new(
            Point::new(cols.start as i32, row as i32),
            Size::new(cols.len() as u32, 1),
        );
        self.fill_solid(&area, colour)
    }
}
