//! The gallery (`fixray::scenes::Gallery`) on the host: each scene drawn
//! by the default renderer, `fixray::Renderer`, at the firmware's size,
//! its checksum, whether it took the scanline path, and its comparison
//! with the f64 reference. The firmware measures the same frames on
//! target (`fixray-bench-gallery` lines, [`GalleryLine`]).

use embedded_graphics::pixelcolor::{Rgb565, RgbColor};
use embedded_graphics::prelude::Size;
use fixray::prelude::*;
use fixray::scenes::{Gallery, Visit};
use fixray::{Renderer, Scene};

use crate::compare::{compare_rgb565, Comparison};
use crate::convert::ref_scene;
use crate::framebuffer::FrameBuffer;
use crate::reference::{render_reference, RefFrame};
use crate::report::qemu::GalleryLine;
use crate::report::{frame_checksum, ChecksumCheck, Target};

/// One gallery scene drawn on the host.
#[derive(Clone, Debug)]
pub struct HostFrame {
    /// The scene.
    pub entry: Gallery,
    /// Its sphere count.
    pub spheres: usize,
    /// The default renderer's frame.
    pub frame: FrameBuffer<Rgb565>,
    /// `Renderer::is_fast()`: false when every pixel was traced.
    pub fast: bool,
    /// `Renderer::traced_pixels()`: the pixels traced one by one by the
    /// exact path (every pixel where `fast` is false).
    pub traced: u32,
}

impl HostFrame {
    /// The frame's checksum as the firmware prints it ([`frame_checksum`]).
    pub fn checksum(&self) -> u32 {
        frame_checksum(&self.frame)
    }

    /// Pixels traced one by one by the exact path (`traced_pixels()`).
    pub fn traced_per_pixel(&self) -> u64 {
        u64::from(self.traced)
    }
}

/// Draws a scene with the default renderer (and, with `reference`, the f64
/// reference of the same scene).
struct Draw {
    size: Size,
    reference: bool,
}

impl Visit for Draw {
    type Output = (usize, FrameBuffer<Rgb565>, (bool, u32), Option<RefFrame>);

    fn scene<const N: usize>(self, scene: &Scene<N>) -> Self::Output {
        let Size { width, height } = self.size;
        let renderer = Renderer::new(scene, self.size).unwrap_or_else(|err| {
            panic!("a gallery scene does not render at {width}x{height}: {err}")
        });
        let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
        renderer
            .draw(&mut frame)
            .unwrap_or_else(|never| match never {});
        let reference = self
            .reference
            .then(|| render_reference(&ref_scene(scene), width, height));
        let path = (renderer.is_fast(), renderer.traced_pixels());
        (N, frame, path, reference)
    }
}

/// `entry` drawn by `fixray::Renderer` at `width` × `height`.
pub fn render(entry: Gallery, (width, height): (u32, u32)) -> HostFrame {
    let (spheres, frame, (fast, traced), _) = entry.visit(Draw {
        size: Size::new(width, height),
        reference: false,
    });
    HostFrame {
        entry,
        spheres,
        frame,
        fast,
        traced,
    }
}

/// A gallery scene's host figures: its frame's checksum and path, and the
/// frame against the f64 reference of the same scene (`ref_scene`, the
/// core's inputs as they are, as `tests/tests/gallery.rs` compares).
#[derive(Clone, Debug)]
pub struct HostFigures {
    /// The scene.
    pub entry: Gallery,
    /// Its sphere count.
    pub spheres: usize,
    /// [`frame_checksum`] of the frame.
    pub checksum: u32,
    /// `Renderer::is_fast()`.
    pub fast: bool,
    /// See [`HostFrame::traced_per_pixel`].
    pub traced_per_pixel: u64,
    /// The frame against the reference.
    pub comparison: Comparison,
}

/// Draws `entry` and its reference at `width` × `height` and compares them.
pub fn measure(entry: Gallery, (width, height): (u32, u32)) -> HostFigures {
    let (spheres, frame, (fast, traced), reference) = entry.visit(Draw {
        size: Size::new(width, height),
        reference: true,
    });
    let reference = reference.expect("asked for");
    let host = HostFrame {
        entry,
        spheres,
        frame,
        fast,
        traced,
    };
    HostFigures {
        entry,
        spheres,
        checksum: host.checksum(),
        fast,
        traced_per_pixel: host.traced_per_pixel(),
        comparison: compare_rgb565(&host.frame, &reference),
    }
}

/// Everything known about one gallery scene.
#[derive(Clone, Debug)]
pub struct Row {
    /// The host figures.
    pub host: HostFigures,
    /// Its `fixray-bench-gallery` line on M0, if the firmware printed one.
    pub m0: Option<GalleryLine>,
    /// Its `fixray-bench-gallery` line on M4F, if the firmware printed one.
    pub m4f: Option<GalleryLine>,
}

impl Row {
    /// The target's line.
    pub fn on(&self, target: Target) -> Option<&GalleryLine> {
        match target {
            Target::M0 => self.m0.as_ref(),
            Target::M4F => self.m4f.as_ref(),
        }
    }

    /// The cross-target checksum comparison (the default renderer is fixed
    /// point: all three must be equal).
    pub fn checksum_check(&self) -> ChecksumCheck {
        ChecksumCheck::of(
            self.m0.as_ref().map(|line| line.checksum),
            self.m4f.as_ref().map(|line| line.checksum),
            self.host.checksum,
        )
    }

    /// Where the targets' `fast=` disagrees with the host's `is_fast()`:
    /// the targets that printed another path.
    pub fn path_mismatches(&self) -> Vec<Target> {
        Target::ALL
            .into_iter()
            .filter(|&target| {
                self.on(target)
                    .is_some_and(|line| line.fast != self.host.fast)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_entry_is_the_fast_variants_frame() {
        // The gallery's `table` is the standard scene: the same frame as
        // the report's `fast` row.
        let host = render(Gallery::Table, (48, 36));
        assert!(host.fast);
        assert_eq!(host.spheres, 3);
        assert_eq!(host.traced_per_pixel(), 0);
        let fast = crate::report::Variant::Fast.render(48, 36);
        assert_eq!(host.checksum(), frame_checksum(&fast));
    }

    #[test]
    fn traced_pixels_are_counted_where_the_forms_cannot_decide() {
        // `snowman`'s spheres meet, shade one another and stand on the
        // table, `beside`'s crosses the eye's plane out of the frame:
        // their stepped tests decide every pixel.
        for entry in [Gallery::Snowman, Gallery::Beside] {
            let host = render(entry, (48, 36));
            assert!(host.fast, "{}", entry.name());
            assert_eq!(host.traced_per_pixel(), 0, "{}", entry.name());
        }
        // A per-pixel frame counts what the renderer said.
        let frame = HostFrame {
            entry: Gallery::Snowman,
            spheres: 4,
            frame: FrameBuffer::new(24, 18, Rgb565::BLACK),
            fast: false,
            traced: 24 * 18,
        };
        assert_eq!(frame.traced_per_pixel(), 24 * 18);
    }

    #[test]
    fn a_path_or_checksum_the_targets_disagree_on_is_named() {
        let host = measure(Gallery::Sunk, (24, 18));
        let line = |fast, checksum| GalleryLine {
            scene: "sunk".into(),
            size: (24, 18),
            instructions: 1,
            per_px: 0.0,
            checksum,
            stack_bytes: None,
            fast,
        };
        let row = Row {
            m0: Some(line(host.fast, host.checksum)),
            m4f: Some(line(!host.fast, host.checksum ^ 1)),
            host,
        };
        assert_eq!(row.path_mismatches(), [Target::M4F]);
        assert!(!row.checksum_check().no_mismatch());
    }
}
