//! Puts `memory.x` where the linker finds it (cortex-m-rt's `link.x`
//! includes it), and links with `link.x` unless the rustflags already do.
//!
//! Why not simply `-C link-arg=-Tlink.x` in `.cargo/config.toml`: Cargo
//! also reads the repository's `.cargo/config.toml` above this directory,
//! which gives `thumbv6m-none-eabi` `-Tlink.x` for firmware/qemu, and
//! rustflags arrays from both files are joined. `link.x` twice fails
//! (`region 'BOOT2' already defined`), and without the root's flag the
//! firmware would not link at all; so the flag is added here, once,
//! whichever way the root file goes.

use std::{env, fs, path::PathBuf};

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    fs::write(out.join("memory.x"), include_bytes!("memory.x")).expect("write memory.x");
    println!("cargo:rustc-link-search={}", out.display());

    let rustflags = env::var("CARGO_ENCODED_RUSTFLAGS").unwrap_or_default();
    if !rustflags
        .split('\x1f')
        .any(|flag| flag.ends_with("-Tlink.x"))
    {
        println!("cargo:rustc-link-arg-bins=-Tlink.x");
    }

    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=CARGO_ENCODED_RUSTFLAGS");
}
