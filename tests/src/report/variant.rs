//! The number formats the core traces in, by the names the firmware prints
//! (`variant=…`), and the host-side work on each: drawing a frame, its
//! checksum, and the `t` of every primary hit.

use embedded_graphics::pixelcolor::{Rgb565, RgbColor};
use embedded_graphics::prelude::Size;
use fixray::prelude::*;
use fixray::scan_f32::ScanF32Renderer;
use fixray::variants::{F32Libm, F32Micromath, I32F32Root16, Sat16F16};
use fixray::{scenes, ExactRenderer, Real, Renderer, I32F32};

use crate::framebuffer::FrameBuffer;

/// The core's default renderer ([`fixray::Renderer`], scanline-coherent),
/// its algorithm in `f32` ([`fixray::scan_f32`], for comparison), or the
/// exact renderer in one of the core's number formats
/// ([`fixray::variants`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Variant {
    /// `fixray::Renderer`, the default renderer.
    Fast,
    /// `fixray::scan_f32::ScanF32Renderer`: the default renderer's
    /// scanline algorithm in IEEE `f32` (the firmware gives it `vsqrt.f32`
    /// on M4F; the host and M0 use `libm::sqrtf`: the same frame).
    FastF32,
    /// `fixray::ExactRenderer` in `fixray::I32F32`, its default format.
    I32F32,
    /// `fixray::variants::I32F32Root16`.
    I32F32Root16,
    /// `fixray::variants::Sat16F16`.
    Sat16F16,
    /// `fixray::variants::F32Libm`.
    F32Libm,
    /// `fixray::variants::F32Micromath`.
    F32Micromath,
}

/// Calls `$f::<T>($args)` with `T` the type of variant `$variant`.
macro_rules! with_type {
    ($variant:expr, $f:ident($($arg:expr),*)) => {
        match $variant {
            Variant::I32F32 | Variant::Fast => $f::<I32F32>($($arg),*),
            Variant::I32F32Root16 => $f::<I32F32Root16>($($arg),*),
            Variant::Sat16F16 => $f::<Sat16F16>($($arg),*),
            Variant::F32Libm | Variant::FastF32 => $f::<F32Libm>($($arg),*),
            Variant::F32Micromath => $f::<F32Micromath>($($arg),*),
        }
    };
}

impl Variant {
    /// Every variant, in the report's order.
    pub const ALL: [Variant; 7] = [
        Variant::Fast,
        Variant::FastF32,
        Variant::I32F32,
        Variant::I32F32Root16,
        Variant::Sat16F16,
        Variant::F32Libm,
        Variant::F32Micromath,
    ];

    /// The name the firmware prints as `variant=` (and the benchmark's ID).
    pub fn name(self) -> &'static str {
        match self {
            Variant::Fast => "fast",
            Variant::FastF32 => "fast-f32",
            Variant::I32F32 => "i32f32",
            Variant::I32F32Root16 => "i32f32-root16",
            Variant::Sat16F16 => "i16f16-sat",
            Variant::F32Libm => "f32-libm",
            Variant::F32Micromath => "f32-micromath",
        }
    }

    /// The Rust type that implements it.
    pub fn type_path(self) -> &'static str {
        match self {
            Variant::Fast => "fixray::Renderer",
            Variant::FastF32 => "fixray::scan_f32::ScanF32Renderer",
            Variant::I32F32 => "fixray::I32F32",
            Variant::I32F32Root16 => "fixray::variants::I32F32Root16",
            Variant::Sat16F16 => "fixray::variants::Sat16F16",
            Variant::F32Libm => "fixray::variants::F32Libm",
            Variant::F32Micromath => "fixray::variants::F32Micromath",
        }
    }

    /// The variant printed as `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|variant| variant.name() == name)
    }

    /// True for the integer (fixed-point) formats, whose frames must be
    /// bit-identical on every target; false for the `f32` ones.
    pub fn is_fixed_point(self) -> bool {
        !matches!(
            self,
            Variant::F32Libm | Variant::F32Micromath | Variant::FastF32
        )
    }

    /// Prepares `scenes::table()` for `size` in this format and draws it
    /// into `frame`: what the firmware counts (`ExactRenderer::in_format` plus
    /// `ExactRenderer::draw`) and the benchmark times.
    pub fn draw(self, size: Size, frame: &mut FrameBuffer<Rgb565>) {
        let drawn = match self {
            Variant::Fast => Renderer::new(&scenes::table(), size).map(|r| r.draw(frame)),
            Variant::FastF32 => ScanF32Renderer::new(&scenes::table(), size).map(|r| r.draw(frame)),
            _ => return with_type!(self, draw_in(size, frame)),
        };
        drawn
            .unwrap_or_else(|err| panic!("table does not render at {size:?}: {err}"))
            .unwrap_or_else(|never| match never {});
    }

    /// A fresh `width` × `height` frame of `table` in this format.
    pub fn render(self, width: u32, height: u32) -> FrameBuffer<Rgb565> {
        let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
        self.draw(Size::new(width, height), &mut frame);
        frame
    }

    /// For each pixel of a `width` × `height` frame of `table`, row-major,
    /// the core's `t` of the primary hit ([`ExactRenderer::hit_t`]) as `f64`,
    /// `None` for sky. The scanline renderers compute no `t` (they step the
    /// discriminant and the normal, not the hit point): all `None`, and the
    /// report says "not measured".
    pub fn hit_ts(self, width: u32, height: u32) -> Vec<Option<f64>> {
        if matches!(self, Variant::Fast | Variant::FastF32) {
            return vec![None; (width * height) as usize];
        }
        with_type!(self, hit_ts_in(width, height))
    }
}

fn renderer<T: Real + Default>(size: Size) -> ExactRenderer<3, T> {
    ExactRenderer::<3, T>::in_format(&scenes::table(), size)
        .unwrap_or_else(|err| panic!("table does not render at {size:?}: {err}"))
}

fn draw_in<T: Real + Default>(size: Size, frame: &mut FrameBuffer<Rgb565>) {
    renderer::<T>(size)
        .draw(frame)
        .unwrap_or_else(|never| match never {});
}

fn hit_ts_in<T: Real + Default>(width: u32, height: u32) -> Vec<Option<f64>> {
    let renderer = renderer::<T>(Size::new(width, height));
    (0..height)
        .flat_map(|row| (0..width).map(move |col| (col, row)))
        .map(|(col, row)| renderer.hit_t(col, row).map(T::to_f64))
        .collect()
}

/// The frame's checksum as the firmware and `fixray-sim --checksum` print
/// it: [`fixray_sim::checksum_rgb565`] of the pixels, row-major.
pub fn frame_checksum(frame: &FrameBuffer<Rgb565>) -> u32 {
    fixray_sim::checksum_rgb565(frame.pixels().iter().copied())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for variant in Variant::ALL {
            assert_eq!(Variant::from_name(variant.name()), Some(variant));
        }
        assert_eq!(Variant::from_name("f64"), None);
    }

    #[test]
    fn the_default_renders_the_known_frame() {
        // The checksum README.md and the firmware give for 240×240.
        let frame = Variant::I32F32.render(240, 240);
        assert_eq!(frame_checksum(&frame), 0x272C_01F9);
    }
}
