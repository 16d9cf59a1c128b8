//! fixray: a `no_std` fixed-point raytracer for microcontroller displays.
//!
//! It traces rays against a checkered table and spheres in fixed-point
//! arithmetic and streams the picture row by row into any
//! [`embedded-graphics`](embedded_graphics_core) `DrawTarget`, so it needs no
//! FPU, no heap and no framebuffer: RAM is one line buffer, the scene and
//! the renderer's per-frame state, plus the stack.
//!
//! ```
//! # use embedded_graphics::{mock_display::MockDisplay, pixelcolor::Rgb565, prelude::*};
//! use fixray::prelude::*;
//! let scene = fixray::scenes::table();
//! let renderer = fixray::ExactRenderer::new(&scene, Size::new(64, 48))?;
//! # let mut display: MockDisplay<Rgb565> = MockDisplay::new();
//! renderer.draw(&mut display).unwrap();
//! # Ok::<(), fixray::SceneError>(())
//! ```
//!
//! The renderers share one drawing front, [`DrawRows`] (and
//! [`DrawDithered`] for 1-bit displays), which [`prelude`] brings into
//! scope.
//!
//! # Number formats
//! - Scene geometry is [`I16F16`] (`DELTA = 2⁻¹⁶`); colours are [`U1F31`].
//! - Tracing is [`I32F32`] (`DELTA = 2⁻³²`), with `I64F64` for products
//!   that must be exact (the discriminant, shadow tests).
//! - [`scene`] holds the range analysis: which inputs are accepted, and why
//!   nothing can overflow then.
//!
//! # Where the maths comes from
//! [`plane`] and [`sphere`] follow the seed derivation
//! (`raytracing-derivations.txt`), with its slips corrected as noted there.
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

// The code is in five layers, each a folder; a layer imports only the
// layers below it (its `mod.rs` says which, and `fixray-tests`'s
// `layers.rs` holds every `use` to that):
//   arith    the fixed-point kernels
//   model    what a user builds: the scene and its parts
//   display  colours to pixels, rows to the display
//   trace    the per-pixel path: intersections, ExactRenderer, formats
//   scan     the scanline renderer, Renderer (and its f32 twin)
// The limits below are the crate root's, open to every layer.
mod arith;
mod display;
mod model;
mod scan;
mod trace;
#[cfg(test)]
mod xorshift;

pub use arith::{isqrt, trig};
pub use display::dither;
pub use display::draw::{DrawDithered, DrawRows};
#[cfg(feature = "orbit")]
pub use model::orbit;
pub use model::{scene, scenes};
#[cfg(feature = "f32")]
pub use scan::scan_f32;
pub use trace::{interval, plane, sphere, variants};

pub use arith::real::Real;
pub use display::scanline::LINE_PIXELS;
pub use display::sink::RowSink;
pub use fixed::types::{I16F16, I32F32, U1F31};
pub use model::camera::Camera;
pub use model::error::{Field, SceneError};
pub use model::light::{Light, Sky};
pub use model::material::Material;
pub use model::rgb::Rgb;
pub use model::scene::Scene;
pub use model::sphere::Sphere;
pub use model::table::Table;
pub use model::vec3::Vec3;
pub use scan::render::Renderer;
pub use trace::exact::ExactRenderer;
pub use trace::interval::Interval;

/// The traits a caller needs to draw: `use fixray::prelude::*;`, as with
/// embedded-graphics' prelude (their names do not clash with it).
pub mod prelude {
    pub use crate::display::draw::{DrawDithered, DrawRows};
}

/// The largest |coordinate| a scene may use (eye, target, up, centres,
/// table height and half side, light direction).
pub const COORD_MAX: I16F16 = I16F16::lit("1024");
/// The smallest sphere radius: one `I16F16::DELTA`.
pub const RADIUS_MIN: I16F16 = I16F16::DELTA;
/// The largest sphere radius.
pub const RADIUS_MAX: I16F16 = I16F16::lit("1024");
/// The narrowest vertical field of view, in degrees.
pub const FOV_DEG_MIN: I16F16 = I16F16::lit("1");
/// The widest vertical field of view, in degrees.
pub const FOV_DEG_MAX: I16F16 = I16F16::lit("150");
/// The largest frame width or height, in pixels.
pub const MAX_SIDE: u32 = 4096;
/// The largest ratio of width to height, or height to width.
pub const MAX_ASPECT: u32 = 16;
/// The largest `t` a primary hit may have; above every hit of a
/// validated scene (see [`scene`]).
pub const T_MAX: I32F32 = I32F32::lit("8192");
