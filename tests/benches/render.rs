//! Host time of one 240×240 frame of `table` per variant: `ExactRenderer::in_format`
//! plus `ExactRenderer::draw` into a Vec-backed Rgb565 frame, the same work the
//! firmware counts on Cortex-M.
//!
//! `cargo bench -p fixray-tests --bench render` (about a minute); results
//! land in `target/criterion/table-240x240/<variant>/new/estimates.json`,
//! which `cargo speed-vs-error` reads.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use embedded_graphics::pixelcolor::{Rgb565, RgbColor};
use embedded_graphics::prelude::Size;
use fixray_tests::report::{Variant, BENCH_GROUP, FRAME_SIZE};
use fixray_tests::FrameBuffer;

fn render(c: &mut Criterion) {
    let (width, height) = FRAME_SIZE;
    let mut group = c.benchmark_group(BENCH_GROUP);
    for variant in Variant::ALL {
        let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
        group.bench_function(variant.name(), |b| {
            b.iter(|| {
                // The frame records every fill_contiguous area; keep that
                // list from growing over the iterations (no reallocation).
                frame.fill_contiguous_areas.clear();
                variant.draw(black_box(Size::new(width, height)), &mut frame);
                black_box(&frame);
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .without_plots();
    targets = render
}
criterion_main!(benches);
