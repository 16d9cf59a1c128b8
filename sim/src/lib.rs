//! Helpers of the fixray desktop simulator that other crates can reuse:
//! the frame checksum that names a rendered picture in one line. `no_std`,
//! for firmware. The window's camera orbit is the core's
//! [`fixray::orbit::Orbit`], re-exported here.
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod checksum;

pub use checksum::{checksum_binary, checksum_rgb565, crc32};
pub use fixray::orbit::Orbit;
