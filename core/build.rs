//! One cfg for the code, from the target: `fixray_mul32`, set where the
//! core's only multiply is 32×32→32 (ARMv6-M and ARMv8-M Baseline: no
//! `UMULL`), so that `wide.rs` builds 64-bit products from 16-bit pieces
//! there and uses the hardware's long multiply everywhere else.

fn main() {
    println!("cargo::rustc-check-cfg=cfg(fixray_mul32)");
    println!("cargo::rerun-if-env-changed=TARGET");
    let target = std::env::var("TARGET").unwrap_or_default();
    if target.starts_with("thumbv6m") || target.starts_with("thumbv8m.base") {
        println!("cargo::rustc-cfg=fixray_mul32");
    }
}
