//! Helpers of the fixray desktop simulator that other crates can reuse:
//! the frame checksum that names a rendered picture in one line, and the
//! camera orbit the simulator's window animates. `no_std`, for firmware.
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod checksum;
pub mod orbit;

pub use checksum::{checksum_binary, checksum_rgb565, crc32};
pub use orbit::Orbit;
