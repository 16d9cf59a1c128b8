//! Puts `memory.x` on the linker search path (cortex-m-rt's `link.x`
//! includes it), keeps the relocations in the ELF for `flash-sizes.sh`, and
//! tells the program which target it was built for.

use std::{env, fs, path::PathBuf};

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    fs::copy("memory.x", out.join("memory.x")).expect("copy memory.x to OUT_DIR");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
    // `--emit-relocs` keeps every relocation in the linked ELF (in
    // non-loaded `.rel.*` sections): `flash-sizes.sh` reads the call graph
    // from them. The loaded bytes are the same with or without it.
    println!("cargo:rustc-link-arg-bins=--emit-relocs");

    let target = env::var("TARGET").expect("cargo sets TARGET");
    let short = if target.starts_with("thumbv6m-") {
        "thumbv6m"
    } else if target.starts_with("thumbv7em-") {
        "thumbv7em"
    } else {
        panic!(
            "fixray-qemu is firmware for thumbv6m-none-eabi or thumbv7em-none-eabihf, \
             not {target}: use `cargo qemu-m0` or `cargo qemu-m4f`"
        );
    };
    println!("cargo:rustc-env=FIXRAY_TARGET={short}");
}
