//! The scanline renderer ([`render`]: the frame set-up, the per-row walk
//! and the pixel loop) and its parts: quadratic forms over the pixel grid
//! ([`conic`]), `A = D·D`'s column part ([`column_a`]), a sphere's pixels
//! stepped along a row ([`sphere_row`]), the table on a row
//! ([`table_row`], its axes walked by [`lines`], [`row_axis`] and
//! [`checker`]), a sphere's shadow on another ([`shadow_test`]), a sphere
//! across the eye's plane ([`straddle`]), the sky ([`sky`]), the colour
//! ramps ([`ramp`]) and, with feature `materials`, the bound that finds a
//! highlight's pixels (`glint`), their shading from the stepped state
//! (`highlight`) and a mirror's pixels with their bounce (`mirror`). Next
//! to them, `scan_f32`: the same algorithm in `f32`, for comparison. A
//! frame (or a run of pixels) outside its formats is traced by the
//! per-pixel path instead.
//!
//! May import: arith, model, display, trace.

pub(crate) mod checker;
pub(crate) mod column_a;
pub(crate) mod conic;
#[cfg(feature = "materials")]
pub(crate) mod glint;
#[cfg(feature = "materials")]
pub(crate) mod highlight;
pub(crate) mod lines;
#[cfg(feature = "materials")]
pub(crate) mod mirror;
pub(crate) mod ramp;
pub(crate) mod render;
pub(crate) mod row_axis;
#[cfg(feature = "f32")]
pub mod scan_f32;
pub(crate) mod shadow_test;
pub(crate) mod sky;
pub(crate) mod sphere_row;
pub(crate) mod straddle;
pub(crate) mod table_row;
