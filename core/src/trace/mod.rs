//! The per-pixel path: the range of ray parameters a hit may have
//! ([`interval`]), ray–plane and ray–sphere intersection ([`plane`],
//! [`sphere`]), the renderer that traces every pixel from scratch
//! ([`exact`]), and the number formats it can trace in ([`variants`]).
//! It is the specification the scanline renderer is held to, and its
//! fallback.
//!
//! May import: arith, model, display.

pub(crate) mod exact;
pub mod interval;
pub mod plane;
pub mod sphere;
pub mod variants;
