//! Every variant renders `table` and is held to the reference, with the
//! figures printed. Only the default `I32F32` must meet the accuracy bar;
//! the others are measured for the report, so they are asserted only to be
//! recognisably the same picture (most pixels within one step).

use embedded_graphics::pixelcolor::Rgb565;
use embedded_graphics::prelude::*;
use fixray::prelude::*;
use fixray::variants::{F32Libm, F32Micromath, I32F32Root16, Sat16F16};
use fixray::{scenes, ExactRenderer, Real, I32F32};
use fixray_tests::{
    compare_rgb565, render_reference, Comparison, FrameBuffer, RefScene, EXACT_PERCENT_MIN,
};

fn compare<T: Real + Default>(width: u32, height: u32) -> Comparison {
    let scene = scenes::table();
    let renderer = ExactRenderer::<3, T>::in_format(&scene, Size::new(width, height)).unwrap();
    let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
    renderer
        .draw(&mut frame)
        .unwrap_or_else(|never| match never {});
    compare_rgb565(&frame, &render_reference(&RefScene::table(), width, height))
}

#[test]
fn every_variant_draws_the_scene() {
    let results = [
        ("i32f32", compare::<I32F32>(240, 240)),
        ("i32f32-root16", compare::<I32F32Root16>(240, 240)),
        ("i16f16-sat", compare::<Sat16F16>(240, 240)),
        ("f32-libm", compare::<F32Libm>(240, 240)),
        ("f32-micromath", compare::<F32Micromath>(240, 240)),
    ];
    for (name, comparison) in &results {
        println!("{name}:\n{comparison}");
        eprintln!("{name}:\n{comparison}");
        assert!(comparison.exact_percent() > 90.0, "{name}: {comparison}");
    }
    assert!(results[0].1.exact_percent() >= EXACT_PERCENT_MIN);
}
