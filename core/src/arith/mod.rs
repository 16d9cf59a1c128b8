//! The fixed-point kernels: wide products and shifts ([`wide`]), division
//! ([`div`]), integer square roots digit by digit ([`isqrt`]) and from
//! tables ([`lut`], [`root`]), the tracing number format's trait
//! ([`real`]) and the field of view's tangent ([`trig`]). Integers in,
//! integers out; each kernel states its error bound and what it does on
//! overflow.
//!
//! May import: nothing else in the crate (the crate root's limits, such as
//! `T_MAX`, are open to every layer).

pub(crate) mod div;
pub mod isqrt;
pub(crate) mod lut;
pub(crate) mod real;
pub(crate) mod root;
pub mod trig;
pub(crate) mod wide;
