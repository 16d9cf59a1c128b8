#!/usr/bin/env bash
# Runs the QEMU firmware for both targets twice and checks the output:
# every `ok=` is true, QEMU exits 0, the two runs of a target print exactly
# the same lines (instruction counts are deterministic), and both targets
# give the same frame checksum (and the expected one, if given).
#
#   firmware/qemu/check.sh [EXPECTED_CHECKSUM]
#
# Needs qemu-system-arm (Debian: apt-get install -y qemu-system-arm) and the
# rustup targets thumbv6m-none-eabi and thumbv7em-none-eabihf.
set -euo pipefail
cd "$(dirname "$0")/../.."

expected_checksum="${1:-}"
command -v qemu-system-arm >/dev/null || {
    echo "check.sh: qemu-system-arm not found (apt-get install -y qemu-system-arm)" >&2
    exit 1
}

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
failed=0
checksums=()

for alias in qemu-m0 qemu-m4f; do
    case "$alias" in
        qemu-m0) target=thumbv6m-none-eabi ;;
        qemu-m4f) target=thumbv7em-none-eabihf ;;
    esac
    # Build first, so that the timed runs are (almost) QEMU alone.
    cargo build --quiet --manifest-path firmware/qemu/Cargo.toml --release --target "$target"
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
    bench="$(grep '^fixray-bench ' "$out/$alias.1" || true)"
    if [ -z "$bench" ]; then
        echo "FAIL $alias: no fixray-bench line" >&2
        failed=1
        continue
    fi
    checksums+=("$(sed -n 's/.* checksum=\([0-9A-F]\{8\}\).*/\1/p' <<<"$bench")")
done

if [ "${#checksums[@]}" -eq 2 ] && [ "${checksums[0]}" != "${checksums[1]}" ]; then
    echo "FAIL: the targets' checksums differ: ${checksums[*]}" >&2
    failed=1
fi
if [ -n "$expected_checksum" ]; then
    for sum in "${checksums[@]}"; do
        if [ "$sum" != "$expected_checksum" ]; then
            echo "FAIL: checksum $sum, expected $expected_checksum" >&2
            failed=1
        fi
    done
fi

if [ "$failed" -eq 0 ]; then
    echo "check.sh: both targets ok, repeatable to the instruction"
fi
exit "$failed"
