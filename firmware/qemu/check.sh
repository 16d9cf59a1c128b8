#!/usr/bin/env bash
# Runs the QEMU firmware for both targets twice (the variants' build, then
# the gallery's own: `cargo qemu-m0` and `cargo qemu-m0-gallery`, likewise
# for M4F) and checks the output:
# every `ok=` is true, QEMU exits 0, the two runs of a target print exactly
# the same lines (instruction counts are deterministic), every variant has
# its bench line with a flash_bytes, and each fixed-point variant gives the
# same frame checksum on both targets (the i32f32 one also the expected
# one, if given). The f32 variants are compared too, but a difference is
# only reported: IEEE f32 is bit-identical on both targets only as long as
# the compiler does not contract a*b+c into a fused multiply-add. The 1-bit
# frame (the one fixray-bench-binary line) must have a flash_bytes and the
# same checksum on both targets (also the expected one, if given). The
# gallery (the fixray-bench-gallery lines, one per scene, from the gallery's
# build only; that build prints no fixray-bench line) must list the same
# scenes on both targets, each with the same checksum and path (fast=).
# (That every scene of fixray::scenes::Gallery is there, and that the
# checksums are the host's, is cross_target.rs's to check.)
#
#   firmware/qemu/check.sh [EXPECTED_I32F32_CHECKSUM [EXPECTED_BINARY_CHECKSUM]]
#
# Needs qemu-system-arm and binutils-arm-none-eabi (Debian: apt-get install
# -y qemu-system-arm binutils-arm-none-eabi) and the rustup targets
# thumbv6m-none-eabi and thumbv7em-none-eabihf.
set -euo pipefail
cd "$(dirname "$0")/../.."

expected_checksum="${1:-}"
expected_binary_checksum="${2:-}"
variants="fast fast-f32 i32f32 i32f32-root16 i16f16-sat f32-libm f32-micromath"
fixed_point="fast i32f32 i32f32-root16 i16f16-sat"
for tool in qemu-system-arm arm-none-eabi-readelf; do
    command -v "$tool" >/dev/null || {
        echo "check.sh: $tool not found (apt-get install -y qemu-system-arm binutils-arm-none-eabi)" >&2
        exit 1
    }
done

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
failed=0

# The value of key= on the fixray-bench line of variant in file.
field() {
    sed -n "s/^fixray-bench .* variant=$2 .*\<$3=\([^ ]*\).*/\1/p" "$1"
}

# The value of key= on the fixray-bench-binary line in file.
binary_field() {
    sed -n "s/^fixray-bench-binary .*\<$2=\([^ ]*\).*/\1/p" "$1"
}

# "scene checksum fast" for each fixray-bench-gallery line in file.
gallery_summary() {
    sed -n 's/^fixray-bench-gallery .* scene=\([^ ]*\) .* checksum=\([^ ]*\) .* fast=\([^ ]*\).*/\1 \2 \3/p' "$1"
}

for alias in qemu-m0 qemu-m4f qemu-m0-gallery qemu-m4f-gallery; do
    # Build first, so that the timed runs are (almost) QEMU alone.
    case "$alias" in
        qemu-m0) build=(--target thumbv6m-none-eabi) ;;
        qemu-m4f) build=(--target thumbv7em-none-eabihf) ;;
        qemu-m0-gallery) build=(--target thumbv6m-none-eabi --no-default-features --features gallery --target-dir firmware/qemu/target/gallery) ;;
        qemu-m4f-gallery) build=(--target thumbv7em-none-eabihf --no-default-features --features gallery --target-dir firmware/qemu/target/gallery) ;;
    esac
    cargo build --quiet --manifest-path firmware/qemu/Cargo.toml --release "${build[@]}"
    for run in 1 2; do
        start=$(date +%s%N)
        if ! cargo "$alias" --quiet >"$out/$alias.$run" 2>"$out/$alias.$run.err"; then
            echo "FAIL $alias run $run: non-zero exit" >&2
            cat "$out/$alias.$run.err" >&2
            failed=1
        fi
        end=$(date +%s%N)
        ms=$(((end - start) / 1000000))
        printf '%s run %s: %d.%03d s wall\n' "$alias" "$run" $((ms / 1000)) $((ms % 1000))
    done
    cat "$out/$alias.1"
    if ! cmp -s "$out/$alias.1" "$out/$alias.2"; then
        echo "FAIL $alias: the two runs differ" >&2
        diff "$out/$alias.1" "$out/$alias.2" >&2 || true
        failed=1
    fi
    if grep -q 'ok=false' "$out/$alias.1" || ! grep -q '^fixray-calibrate .* ok=true$' "$out/$alias.1"; then
        echo "FAIL $alias: a check printed ok=false (or no calibration line)" >&2
        failed=1
    fi
    case "$alias" in
        *-gallery)
            # The gallery's build: its lines, and no variant's.
            if grep -q '^fixray-bench\(-binary\)\? ' "$out/$alias.1"; then
                echo "FAIL $alias: the gallery's build printed a fixray-bench line" >&2
                failed=1
            fi
            continue
            ;;
    esac
    if grep -q '^fixray-bench-gallery ' "$out/$alias.1"; then
        echo "FAIL $alias: the variants' build printed a fixray-bench-gallery line" >&2
        failed=1
    fi
    for variant in $variants; do
        if [ "$(grep -c "^fixray-bench .* variant=$variant " "$out/$alias.1")" -ne 1 ]; then
            echo "FAIL $alias: not exactly one fixray-bench line for $variant" >&2
            failed=1
        elif [ -z "$(field "$out/$alias.1" "$variant" flash_bytes)" ]; then
            echo "FAIL $alias: no flash_bytes for $variant" >&2
            failed=1
        fi
    done
    if [ "$(grep -c '^fixray-bench-binary ' "$out/$alias.1")" -ne 1 ]; then
        echo "FAIL $alias: not exactly one fixray-bench-binary line" >&2
        failed=1
    elif [ -z "$(binary_field "$out/$alias.1" flash_bytes)" ]; then
        echo "FAIL $alias: no flash_bytes on the fixray-bench-binary line" >&2
        failed=1
    fi
done

for variant in $variants; do
    m0="$(field "$out/qemu-m0.1" "$variant" checksum)"
    m4f="$(field "$out/qemu-m4f.1" "$variant" checksum)"
    if [ "$m0" = "$m4f" ]; then
        echo "check.sh: $variant checksum $m0 on both targets"
    elif [[ " $fixed_point " == *" $variant "* ]]; then
        echo "FAIL: $variant checksums differ between the targets: M0 $m0, M4F $m4f" >&2
        failed=1
    else
        echo "check.sh: note: $variant (f32) checksums differ between the targets: M0 $m0, M4F $m4f" >&2
    fi
done
m0="$(binary_field "$out/qemu-m0.1" checksum)"
m4f="$(binary_field "$out/qemu-m4f.1" checksum)"
if [ -n "$m0" ] && [ "$m0" = "$m4f" ]; then
    echo "check.sh: 1-bit frame checksum $m0 on both targets"
else
    echo "FAIL: the 1-bit frame checksums differ between the targets: M0 $m0, M4F $m4f" >&2
    failed=1
fi
if [ -n "$expected_binary_checksum" ] && [ "$m0" != "$expected_binary_checksum" ]; then
    echo "FAIL: 1-bit frame checksum $m0, expected $expected_binary_checksum" >&2
    failed=1
fi
g0="$(gallery_summary "$out/qemu-m0-gallery.1")"
g4="$(gallery_summary "$out/qemu-m4f-gallery.1")"
if [ -z "$g0" ]; then
    echo "FAIL: no fixray-bench-gallery line" >&2
    failed=1
elif [ "$g0" != "$g4" ]; then
    echo "FAIL: the gallery differs between the targets (scene checksum fast):" >&2
    diff <(printf '%s\n' "$g0") <(printf '%s\n' "$g4") >&2 || true
    failed=1
else
    echo "check.sh: gallery: $(printf '%s\n' "$g0" | wc -l) scenes, the same checksums and paths on both targets"
fi
if [ -n "$expected_checksum" ]; then
    for alias in qemu-m0 qemu-m4f; do
        sum="$(field "$out/$alias.1" i32f32 checksum)"
        if [ "$sum" != "$expected_checksum" ]; then
            echo "FAIL: $alias i32f32 checksum $sum, expected $expected_checksum" >&2
            failed=1
        fi
    done
fi

if [ "$failed" -eq 0 ]; then
    echo "check.sh: both targets ok, repeatable to the instruction"
fi
exit "$failed"
