#!/usr/bin/env bash
# Cargo's runner for firmware/qemu (see the repository's .cargo/config.toml):
#
#   firmware/qemu/run.sh qemu-system-arm <QEMU options…> -kernel ELF
#
# Runs the QEMU command line it is given (the ELF last, as Cargo appends
# it), passes QEMU's output through with `flash_bytes=<n>` appended to each
# `fixray-bench` and `fixray-bench-binary` line (by its variant=), then
# prints flash-sizes.sh's `fixray-flash` and
# `fixray-flash-elf` lines for the same ELF. The flash sizes are read from
# the ELF before QEMU starts; the firmware itself does not print them. (The
# gallery's own ELF, `cargo qemu-m0-gallery`, prints no bench line: its
# `fixray-bench-gallery` lines get no flash_bytes, and its `fixray-flash`
# lines are those of its `fast-n<N>`.)
#
# Exit status: QEMU's (the firmware exits 0, or 1 if a check failed), or 1
# if the flash sizes could not be read or a bench line has none.
set -uo pipefail

if [ $# -lt 2 ]; then
    echo "usage: $0 QEMU [QEMU options…] ELF" >&2
    exit 2
fi
elf="${!#}"
here="$(cd "$(dirname "$0")" && pwd)"

if ! flash="$("$here/flash-sizes.sh" "$elf")"; then
    echo "run.sh: flash-sizes.sh failed: the fixray-bench lines will have no flash_bytes" >&2
    flash=""
fi

# Line by line (fflush), so the lines show up as QEMU prints them.
"$@" | awk -v flash="$flash" '
    BEGIN {
        n = split(flash, lines, "\n")
        for (i = 1; i <= n; i++) {
            if (lines[i] !~ /^fixray-flash /) continue
            v = lines[i]; sub(/.* variant=/, "", v); sub(/ .*/, "", v)
            f = lines[i]; sub(/.* flash_bytes=/, "", f); sub(/ .*/, "", f)
            bytes[v] = f
        }
    }
    /^fixray-bench(-binary)? / {
        v = $0; sub(/.* variant=/, "", v); sub(/ .*/, "", v)
        if (v in bytes) {
            sub(/\r?$/, " flash_bytes=" bytes[v])
        } else if (n > 0) {
            print "run.sh: no flash size for variant " v > "/dev/stderr"
            missing = 1
        }
    }
    { print; fflush() }
    END { exit missing }
'
status=("${PIPESTATUS[@]}")
[ -n "$flash" ] && printf '%s\n' "$flash"

if [ "${status[0]}" -ne 0 ]; then
    exit "${status[0]}"
fi
if [ -z "$flash" ] || [ "${status[1]}" -ne 0 ]; then
    exit 1
fi
exit 0
