//! `Renderer::draw_rows_into`: rows rendered into buffers a `RowSink`
//! lends give the pixels `draw` gives a `DrawTarget`, and the sink sees
//! the calls its contract promises (pieces in column order, each
//! `row_done` after its `row_buffer`, a short or empty buffer, its errors).

use core::ops::Range;

use embedded_graphics::pixelcolor::{PixelColor, Rgb565, Rgb888};
use embedded_graphics::prelude::*;
use fixray::prelude::*;
use fixray::scenes::{Gallery, Visit};
use fixray::{scenes, Renderer, RowSink, Scene, LINE_PIXELS};
use fixray_tests::FrameBuffer;

/// A call the sink received.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Call {
    Buffer(u32, Range<u32>),
    Done(u32, Range<u32>),
    Solid(u32, Range<u32>),
}

/// The sink's own failure.
#[derive(Debug, PartialEq, Eq)]
struct Refused(u32);

/// A framebuffer as a sink, which lends at most `piece` pixels at a time,
/// nothing at or past column `clip`, and refuses row `refuse`.
struct Recorder<C> {
    width: u32,
    pixels: Vec<C>,
    calls: Vec<Call>,
    piece: usize,
    clip: u32,
    refuse: Option<u32>,
    /// Whether `solid_row` is the trait's default (through the buffers).
    default_solid: bool,
}

impl<C: PixelColor> Recorder<C> {
    fn new(width: u32, height: u32, background: C) -> Self {
        Self {
            width,
            pixels: vec![background; width as usize * height as usize],
            calls: Vec::new(),
            piece: usize::MAX,
            clip: u32::MAX,
            refuse: None,
            default_solid: false,
        }
    }

    fn row(&mut self, row: u32) -> &mut [C] {
        let start = row as usize * self.width as usize;
        &mut self.pixels[start..start + self.width as usize]
    }
}

impl<C: PixelColor> RowSink for Recorder<C> {
    type Color = C;
    type Error = Refused;

    fn row_buffer(&mut self, row: u32, cols: Range<u32>) -> Result<&mut [C], Refused> {
        self.calls.push(Call::Buffer(row, cols.clone()));
        if self.refuse == Some(row) {
            return Err(Refused(row));
        }
        let end = cols.end.min(self.clip).max(cols.start);
        let (piece, start) = (self.piece, cols.start as usize);
        let lent = &mut self.row(row)[start..end as usize];
        let len = lent.len().min(piece);
        Ok(&mut lent[..len])
    }

    fn row_done(&mut self, row: u32, cols: Range<u32>) -> Result<(), Refused> {
        self.calls.push(Call::Done(row, cols));
        Ok(())
    }

    fn solid_row(&mut self, row: u32, cols: Range<u32>, colour: C) -> Result<(), Refused> {
        if self.default_solid {
            return default_solid_row(self, row, cols, colour);
        }
        self.calls.push(Call::Solid(row, cols.clone()));
        if self.refuse == Some(row) {
            return Err(Refused(row));
        }
        self.row(row)[cols.start as usize..cols.end as usize].fill(colour);
        Ok(())
    }
}

/// The trait's default `solid_row`, reached through a wrapper that does
/// not override it.
fn default_solid_row<C: PixelColor>(
    sink: &mut Recorder<C>,
    row: u32,
    cols: Range<u32>,
    colour: C,
) -> Result<(), Refused> {
    struct Default<'a, C>(&'a mut Recorder<C>);
    impl<C: PixelColor> RowSink for Default<'_, C> {
        type Color = C;
        type Error = Refused;
        fn row_buffer(&mut self, row: u32, cols: Range<u32>) -> Result<&mut [C], Refused> {
            self.0.row_buffer(row, cols)
        }
        fn row_done(&mut self, row: u32, cols: Range<u32>) -> Result<(), Refused> {
            self.0.row_done(row, cols)
        }
    }
    Default(sink).solid_row(row, cols, colour)
}

fn drawn<const N: usize, C>(scene: &Scene<N>, size: Size, background: C) -> FrameBuffer<C>
where
    C: PixelColor + From<Rgb888> + 'static,
{
    let mut frame = FrameBuffer::new(size.width, size.height, background);
    let renderer = Renderer::new(scene, size).unwrap();
    renderer
        .draw(&mut frame)
        .unwrap_or_else(|never| match never {});
    frame
}

/// Every row's calls, in order: one `Solid` of the whole row, or pieces
/// in column order, each `Buffer` then its `Done` (of as many columns as
/// were lent), each at most `LINE_PIXELS` wide.
fn check_calls(calls: &[Call], rows: Range<u32>, width: u32, piece: usize) {
    let mut calls = calls.iter().peekable();
    for row in rows {
        if let Some(Call::Solid(r, cols)) = calls.peek() {
            assert_eq!((*r, cols.clone()), (row, 0..width));
            calls.next();
            continue;
        }
        let mut col = 0;
        while col < width {
            let Some(Call::Buffer(r, cols)) = calls.next() else {
                panic!("row {row}: no row_buffer for column {col}");
            };
            assert_eq!(*r, row);
            assert_eq!(cols.start, col);
            assert_eq!(cols.end, width.min(col + LINE_PIXELS as u32));
            let done = col..cols.end.min(col.saturating_add(piece as u32));
            assert_eq!(calls.next(), Some(&Call::Done(row, done.clone())));
            col = done.end;
        }
    }
    assert_eq!(calls.next(), None, "calls after the last row");
}

#[test]
fn rows_rendered_in_place_are_the_drawn_rows() {
    let scene = scenes::table();
    let size = Size::new(240, 240);
    let frame = drawn(&scene, size, Rgb565::BLACK);
    let renderer = Renderer::new(&scene, size).unwrap();
    let mut sink = Recorder::new(240, 240, Rgb565::BLACK);
    renderer.draw_into(&mut sink).unwrap();
    assert_eq!(sink.pixels, frame.pixels());
    check_calls(&sink.calls, 0..240, 240, usize::MAX);
    // A row of sky alone is one solid row, where the display got one
    // `fill_solid`.
    let solid = sink
        .calls
        .iter()
        .filter(|call| matches!(call, Call::Solid(..)))
        .count();
    assert!(solid > 0);
    assert_eq!(solid, frame.calls.fill_solid);
}

#[test]
fn other_scenes_colours_and_widths_too() {
    // Spheres that meet (traced pixels), a frame wider than the line
    // buffer (pieces of it), Rgb888 (no Rgb565 shading); then Rgb565.
    let cases = [
        (Size::new(96, 96), scenes::SNOWMAN),
        (Size::new(400, 25), scenes::SNOWMAN),
    ];
    for (size, scene) in cases {
        let frame = drawn(&scene, size, Rgb888::BLACK);
        let renderer = Renderer::new(&scene, size).unwrap();
        let mut sink = Recorder::new(size.width, size.height, Rgb888::BLACK);
        renderer.draw_into(&mut sink).unwrap();
        assert_eq!(sink.pixels, frame.pixels(), "{size:?}");
        check_calls(&sink.calls, 0..size.height, size.width, usize::MAX);
    }
    // A frame the fast path does not take (the eye inside a sphere):
    // every pixel traced.
    let size = Size::new(64, 48);
    let base = scenes::table();
    let inside = fixray::Scene::new(
        *base.camera(),
        base.table().copied(),
        [fixray::Sphere::new(
            base.camera().eye,
            fixray::I16F16::from_num(2),
            base.spheres()[0].albedo,
        )],
        *base.light(),
        *base.sky(),
    )
    .expect("a valid scene");
    let frame = drawn(&inside, size, Rgb565::BLACK);
    let renderer = Renderer::new(&inside, size).unwrap();
    assert!(!renderer.is_fast());
    let mut sink = Recorder::new(64, 48, Rgb565::BLACK);
    renderer.draw_into(&mut sink).unwrap();
    assert_eq!(sink.pixels, frame.pixels());
    check_calls(&sink.calls, 0..48, 64, usize::MAX);
    let size = Size::new(400, 25);
    let frame = drawn(&scenes::table(), size, Rgb565::BLACK);
    let renderer = Renderer::new(&scenes::table(), size).unwrap();
    let mut sink = Recorder::new(400, 25, Rgb565::BLACK);
    renderer.draw_into(&mut sink).unwrap();
    assert_eq!(sink.pixels, frame.pixels());
    check_calls(&sink.calls, 0..25, 400, usize::MAX);
}

#[test]
fn short_buffers_and_row_ranges() {
    let scene = scenes::table();
    let size = Size::new(120, 90);
    let frame = drawn(&scene, size, Rgb565::BLACK);
    let renderer = Renderer::new(&scene, size).unwrap();
    // Seven pixels at a time, the solid rows through the buffers too.
    let mut sink = Recorder::new(120, 90, Rgb565::BLACK);
    (sink.piece, sink.default_solid) = (7, true);
    renderer.draw_into(&mut sink).unwrap();
    assert_eq!(sink.pixels, frame.pixels());
    check_calls(&sink.calls, 0..90, 120, 7);
    // Some rows, and a range past the frame's bottom (clipped).
    let mut sink = Recorder::new(120, 90, Rgb565::BLACK);
    renderer.draw_rows_into(&mut sink, 30..40).unwrap();
    let first = sink.calls.len();
    renderer.draw_rows_into(&mut sink, 80..500).unwrap();
    check_calls(&sink.calls[..first], 30..40, 120, usize::MAX);
    check_calls(&sink.calls[first..], 80..90, 120, usize::MAX);
    for row in 0..90 {
        let start = row * 120;
        let drawn = (30..40).contains(&row) || row >= 80;
        let expected = match drawn {
            true => frame.pixels()[start..start + 120].to_vec(),
            false => vec![Rgb565::BLACK; 120],
        };
        assert_eq!(sink.pixels[start..start + 120], expected, "row {row}");
    }
}

/// One scene's rows in parts that start mid-frame, go back up, repeat
/// rows and run past the bottom: each part's calls as `draw_rows_into`
/// makes them, and the pixels those of the whole frame, in `C`.
fn check_parts<const N: usize, C>(scene: &Scene<N>, name: &str, background: C)
where
    C: PixelColor + From<Rgb888> + 'static + core::fmt::Debug,
{
    let size = Size::new(96, 72);
    let parts = [48..70, 0..48, 70..72, 10..12, 60..500];
    let renderer = Renderer::new(scene, size).unwrap();
    let mut sink = Recorder::new(96, 72, background);
    renderer.draw_parts_into(&mut sink, &parts).unwrap();
    assert_eq!(
        sink.pixels,
        drawn(scene, size, background).pixels(),
        "{name}"
    );
    let mut at = 0;
    for part in &parts {
        let rows = part.start..part.end.min(72);
        let mut one = Recorder::new(96, 72, background);
        renderer.draw_rows_into(&mut one, rows.clone()).unwrap();
        let calls = sink.calls.get(at..at + one.calls.len()).unwrap_or(&[]);
        check_calls(calls, rows, 96, usize::MAX);
        at += one.calls.len();
    }
    assert_eq!(at, sink.calls.len(), "{name}");
}

struct Parts(&'static str);

impl Visit for Parts {
    type Output = ();

    fn scene<const N: usize>(self, scene: &Scene<N>) {
        check_parts(scene, self.0, Rgb565::BLACK);
        check_parts(scene, self.0, Rgb888::BLACK);
    }
}

#[test]
fn parts_in_any_order_are_the_whole_frame() {
    // Every gallery scene: spheres that meet, shadow each other, cross the
    // table, are traced in part; with and without the Rgb565 ramps.
    for entry in Gallery::ALL {
        entry.visit(Parts(entry.name()));
    }
}

#[test]
fn an_empty_buffer_ends_the_row() {
    let scene = scenes::table();
    let size = Size::new(120, 90);
    let frame = drawn(&scene, size, Rgb565::BLACK);
    let renderer = Renderer::new(&scene, size).unwrap();
    let mut sink = Recorder::new(120, 90, Rgb565::BLACK);
    (sink.piece, sink.clip) = (50, 70);
    renderer.draw_into(&mut sink).unwrap();
    for row in 0..90usize {
        let start = row * 120;
        let row_calls: Vec<_> = sink
            .calls
            .iter()
            .filter(|call| match call {
                Call::Buffer(r, _) | Call::Done(r, _) | Call::Solid(r, _) => *r as usize == row,
            })
            .cloned()
            .collect();
        if let [Call::Solid(..)] = row_calls[..] {
            assert_eq!(
                sink.pixels[start..start + 120],
                frame.pixels()[start..start + 120]
            );
            continue;
        }
        // 0..50, 50..70, then an empty buffer for 70..120.
        let r = row as u32;
        let expected = [
            Call::Buffer(r, 0..120),
            Call::Done(r, 0..50),
            Call::Buffer(r, 50..120),
            Call::Done(r, 50..70),
            Call::Buffer(r, 70..120),
        ];
        assert_eq!(row_calls, expected, "row {row}");
        assert_eq!(
            sink.pixels[start..start + 70],
            frame.pixels()[start..start + 70]
        );
        assert!(sink.pixels[start + 70..start + 120]
            .iter()
            .all(|&pixel| pixel == Rgb565::BLACK));
    }
}

#[test]
fn the_sinks_first_error_ends_the_draw() {
    let scene = scenes::table();
    let size = Size::new(120, 90);
    let renderer = Renderer::new(&scene, size).unwrap();
    // A rendered row and a row of sky alone.
    for refuse in [60, 0] {
        let mut sink = Recorder::new(120, 90, Rgb565::BLACK);
        sink.refuse = Some(refuse);
        assert_eq!(renderer.draw_into(&mut sink), Err(Refused(refuse)));
        let last = sink.calls.last().cloned();
        assert!(
            matches!(last, Some(Call::Buffer(r, _) | Call::Solid(r, _)) if r == refuse),
            "{last:?}"
        );
        check_calls(
            &sink.calls[..sink.calls.len() - 1],
            0..refuse,
            120,
            usize::MAX,
        );
    }
}
