//! Holds every gallery scene (`fixray::scenes::Gallery`) to the f64
//! reference, with the same bar as `accuracy.rs`: at least 99.5 % of the
//! pixels exactly equal in Rgb565, and none more than one step off away
//! from a reference boundary.
//!
//! Run with `cargo test -p fixray-tests --test gallery -- --nocapture` to
//! see the figures, and which scenes the scanline path covers today.

use embedded_graphics::{pixelcolor::Rgb565, prelude::*};
use fixray::prelude::*;
use fixray::{
    scenes::{Gallery, Visit},
    Renderer, Scene,
};
use fixray_tests::{compare_rgb565, convert::ref_scene, render_reference, Comparison, FrameBuffer};

/// Renders a scene with the default renderer and compares it.
struct Compare(Size);

/// The comparison, and whether the frame took the scanline path.
struct Figures {
    comparison: Comparison,
    fast: bool,
}

impl Visit for Compare {
    type Output = Figures;

    fn scene<const N: usize>(self, scene: &Scene<N>) -> Figures {
        let Size { width, height } = self.0;
        let renderer = Renderer::new(scene, self.0).expect("a valid frame size");
        let mut core = FrameBuffer::new(width, height, Rgb565::BLACK);
        renderer
            .draw(&mut core)
            .unwrap_or_else(|never| match never {});
        let reference = render_reference(&ref_scene(scene), width, height);
        Figures {
            comparison: compare_rgb565(&core, &reference),
            fast: renderer.is_fast(),
        }
    }
}

fn check(entry: Gallery, size: Size) {
    let figures = entry.visit(Compare(size));
    let label = format!(
        "{} {}x{} ({} path)",
        entry.name(),
        size.width,
        size.height,
        if figures.fast {
            "scanline"
        } else {
            "per-pixel"
        }
    );
    println!("{label}\n{}", figures.comparison);
    figures.comparison.assert_holds_bar(&label);
}

#[test]
fn every_gallery_scene_holds_the_bar_at_96x96() {
    for entry in Gallery::ALL {
        check(entry, Size::new(96, 96));
    }
}

#[test]
fn every_gallery_scene_holds_the_bar_on_a_wide_panel() {
    // 160×80: aspect 2, so the lens is wider across than up.
    for entry in Gallery::ALL {
        check(entry, Size::new(160, 80));
    }
}

#[test]
fn names_are_unique_and_round_trip() {
    for (k, entry) in Gallery::ALL.into_iter().enumerate() {
        assert_eq!(Gallery::from_name(entry.name()), Some(entry));
        assert!(!entry.about().is_empty());
        assert!(
            Gallery::ALL[..k]
                .iter()
                .all(|other| other.name() != entry.name()),
            "{} twice",
            entry.name()
        );
    }
    assert_eq!(Gallery::ALL[0], Gallery::Table);
    assert_eq!(Gallery::from_name("teapot"), None);
}
