//! Independent checks of the `fixray` core.
//!
//! * [`reference`]: an f64 raytracer written straight from the spec of the
//!   standard scene `table`, sharing no code with the core.
//! * [`framebuffer`]: an in-memory `DrawTarget` that records how it was drawn.
//! * [`bounds`]: the core's documented error bounds, evaluated per ray.
//! * [`compare`]: the figures that hold a core frame to a reference frame.
//! * [`report`]: the speed-vs-error report of the number formats
//!   (`cargo speed-vs-error`).
//!
//! The accuracy tests themselves live in `tests/accuracy.rs`; run them with
//! `cargo test -p fixray-tests --test accuracy -- --nocapture` to see the
//! figures.

#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod bounds;
pub mod compare;
pub mod convert;
pub mod framebuffer;
pub mod reference;
pub mod report;
pub mod vec3;

pub use compare::{compare_rgb565, compare_rgb888, Comparison, ErrorUnit, EXACT_PERCENT_MIN};
pub use convert::ref_scene;
pub use framebuffer::{DrawCalls, FrameBuffer};
pub use reference::{
    render_reference, PixelId, RefFrame, RefMaterial, RefPixel, RefScene, Surface,
};
pub use vec3::Vec3;
