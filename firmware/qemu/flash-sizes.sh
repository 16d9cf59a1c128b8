#!/usr/bin/env bash
# Flash bytes per fixray variant, from the firmware ELF's symbol table and
# relocations. README.md ("Flash per variant") says what is counted; in
# short: every function (and named read-only object) that the variant's
# `fixray_qemu::render_<variant>` reaches through calls, tail calls and
# address references, not going into the harness's own code (panic and
# formatting machinery, the display). Compiler support code (soft float,
# 64-bit multiply/divide, mem*) counts for every variant that calls it.
#
#   firmware/qemu/flash-sizes.sh [--list] ELF
#
# Prints, for each `fixray_qemu::render_<variant>` in the ELF (or, in the
# gallery's own ELF, `--features gallery`, each
# `fixray_qemu::gallery::render_fast_n<N>`, its default renderer for N
# spheres, as variant fast-n<N>; in the firmware's output order):
#   fixray-flash target=<thumbv6m|thumbv7em> variant=<name> flash_bytes=<n> code_bytes=<n> rodata_bytes=<n> exclusive_bytes=<n> shared_bytes=<n>
# then one line for the whole ELF:
#   fixray-flash-elf target=<…> text_bytes=<n> rodata_bytes=<n> variants_code_bytes=<n> harness_code_bytes=<n> unreached_code_bytes=<n> padding_bytes=<n>
# With --list, then one line per function or object that a variant reaches:
#   fixray-flash-item target=<…> variant=<name> class=<exclusive|shared|harness|anon-rodata> kind=<code|rodata> bytes=<n> name=<demangled name>
#
# Needs binutils-arm-none-eabi (readelf, objcopy, c++filt) and an ELF
# linked with `--emit-relocs` (firmware/qemu/build.rs does that).
set -euo pipefail

list=0
if [ "${1:-}" = "--list" ]; then
    list=1
    shift
fi
if [ $# -ne 1 ]; then
    echo "usage: $0 [--list] ELF" >&2
    exit 2
fi
elf="$1"
for tool in arm-none-eabi-readelf arm-none-eabi-objcopy arm-none-eabi-c++filt od; do
    command -v "$tool" >/dev/null || {
        echo "flash-sizes.sh: $tool not found (apt-get install -y binutils-arm-none-eabi)" >&2
        exit 1
    }
done
[ -f "$elf" ] || {
    echo "flash-sizes.sh: no such file: $elf" >&2
    exit 1
}

case "$(arm-none-eabi-readelf -A "$elf" | sed -n 's/^ *Tag_CPU_arch: *//p')" in
    v6S-M | v6-M) target=thumbv6m ;;
    v7E-M) target=thumbv7em ;;
    *)
        echo "flash-sizes.sh: $elf is not a thumbv6m or thumbv7em ELF" >&2
        exit 1
        ;;
esac
if ! arm-none-eabi-readelf -SW "$elf" | grep -q ' \.rel\.text '; then
    echo "flash-sizes.sh: $elf has no .rel.text: link it with --emit-relocs (firmware/qemu/build.rs does)" >&2
    exit 1
fi

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# The contents of .text and .rodata, one little-endian word a line, for the
# relocations against a section symbol (their target is the word itself:
# the ELF holds the relocated values).
for section in .text .rodata; do
    arm-none-eabi-objcopy -O binary --only-section="$section" "$elf" "$tmp/section.bin"
    od -An -v -tx4 -w4 --endian=little "$tmp/section.bin" | sed "s/^ */W $section /"
done >"$tmp/words"

# The awk program reads tagged records:
#   X <name> <addr> <size>                     a section header
#   E <addr>                                   the entry point
#   S <addr> <size> <FUNC|OBJECT> <section> <demangled name>
#   R <section> <offset> <type> <symbol value> <symbol name>   a relocation
#   W <section> <word>                         the section's words, in order
{
    arm-none-eabi-readelf -SW "$elf" |
        sed -n 's/^ *\[ *[0-9]*\] //p' |
        awk '$1 ~ /^\./ { print "X", $1, $3, $5 }'
    arm-none-eabi-readelf -hW "$elf" | awk '/Entry point address/ { sub(/^0x/, "", $4); print "E", $4 }'
    ndx="$(arm-none-eabi-readelf -SW "$elf" | sed -n 's/^ *\[ *\([0-9]*\)\] \(\.text\|\.rodata\) .*/\2=\1/p' | tr '\n' ' ')"
    arm-none-eabi-readelf -sW "$elf" |
        awk -v ndx="$ndx" '
            BEGIN { n = split(ndx, kv, " "); for (i = 1; i <= n; i++) { split(kv[i], p, "="); sec[p[2]] = p[1] } }
            ($4 == "FUNC" || $4 == "OBJECT") && ($7 in sec) { print "S", $2, $3, $4, sec[$7], $8 }
        ' |
        sort -k2,2 |
        arm-none-eabi-c++filt
    arm-none-eabi-readelf -rW "$elf" |
        awk '
            /^Relocation section/ { sec = $3; gsub(/\047/, "", sec); sub(/^\.rel/, "", sec); keep = (sec !~ /debug/); next }
            keep && $1 ~ /^[0-9a-f]+$/ && NF >= 5 { print "R", sec, $1, $3, $4, $5 }
        '
    cat "$tmp/words"
} | awk -v target="$target" -v list="$list" '
function hex(s,    i, c, v) {
    v = 0
    s = tolower(s)
    sub(/^0x/, "", s)
    for (i = 1; i <= length(s); i++) {
        c = index("0123456789abcdef", substr(s, i, 1))
        if (c == 0) fail("bad hex " s)
        v = v * 16 + c - 1
    }
    return v
}
function num(s) { return (s ~ /^0x/) ? hex(s) : s + 0 }
function fail(msg) { print "flash-sizes.sh: " msg > "/dev/stderr"; failed = 1; exit 1 }
# The node (function or object) whose bytes hold addr, or 0.
function node_at(addr,    lo, hi, mid) {
    lo = 1; hi = nn
    while (lo <= hi) {
        mid = int((lo + hi) / 2)
        if (start[mid] <= addr) lo = mid + 1; else hi = mid - 1
    }
    if (hi >= 1 && addr < start[hi] + size[hi]) return hi
    return 0
}
function in_sec(addr, s) { return addr >= sec_addr[s] && addr < sec_addr[s] + sec_size[s] }
function edge(from, to) {
    if (from == to || ((from, to) in seen)) return
    seen[from, to] = 1
    adj[from] = adj[from] " " to
}
# Marks in mark[tag, *] everything reachable from queue[1..qn], never
# entering a node in stop[], marking but not going beyond one in nofollow[].
function reach(tag, qn,    qi, n, i, parts) {
    for (qi = 1; qi <= qn; qi++) {
        n = split(adj[queue[qi]], parts, " ")
        for (i = 1; i <= n; i++) {
            if ((tag, parts[i]) in mark || parts[i] in stop) continue
            mark[tag, parts[i]] = 1
            if (!(parts[i] in nofollow)) queue[++qn] = parts[i]
        }
    }
}
# Compiler support code (compiler-builtins: soft float, 64-bit multiply,
# divide and shifts, mem*): a variant that calls it needs it whether or not
# the harness calls it too.
function builtin(name) {
    return name ~ /^(__aeabi_|compiler_builtins)/ || name ~ /^__[a-z0-9]+[0-9]$/ ||
        name ~ /^(memcpy|memmove|memset|memcmp|bcmp)$/
}
$1 == "X" { sec_addr[$2] = hex($3); sec_size[$2] = hex($4); next }
$1 == "E" { entry = hex($2); next }
$1 == "S" {
    addr = hex($2)
    if ($4 == "FUNC") addr -= addr % 2        # the Thumb bit
    name = $0; sub(/^S [^ ]+ [^ ]+ [^ ]+ [^ ]+ /, "", name)
    sz = num($3)
    # Only named objects: the assembler keeps `.L` labels of constants for
    # some references (movw/movt) and not for others (literal pools), so
    # counting them would differ between the targets. They are counted as
    # unnamed constants below.
    if ($4 == "OBJECT" && name ~ /^\.L/) next
    if (nn > 0 && start[nn] == addr) {         # an alias: keep the larger
        if (sz > size[nn]) size[nn] = sz
        next
    }
    nn++; start[nn] = addr; size[nn] = sz; kind[nn] = ($4 == "FUNC") ? "code" : "rodata"; nname[nn] = name
    next
}
$1 == "R" { nr++; rsec[nr] = $2; roff[nr] = hex($3); rtype[nr] = $4; rval[nr] = hex($5); rsym[nr] = $6; next }
$1 == "W" { word[$2, wn[$2]++] = $3; next }
END {
    if (failed) exit 1
    text_hi = sec_addr[".text"] + sec_size[".text"]
    # Zero-size symbols (assembly, aliases) run to the next symbol.
    for (i = 1; i <= nn; i++) {
        if (size[i] == 0 && kind[i] == "code") size[i] = ((i < nn && start[i + 1] < text_hi) ? start[i + 1] : text_hi) - start[i]
    }
    # Edges: a relocation inside a function or named object that resolves
    # to another one (a call, a tail call, a function or data address).
    # Relocations elsewhere (the vector table, unnamed constants such as
    # vtables) make roots of the harness.
    for (r = 1; r <= nr; r++) {
        s = rsym[r]
        if (s == ".text" || s == ".rodata") {
            if (rtype[r] != "R_ARM_ABS32") fail(rtype[r] " against " s " at " roff[r] ": cannot read its addend")
            if (!in_sec(roff[r], rsec[r]) || roff[r] % 4) fail("relocation at " roff[r] " outside " rsec[r])
            t = hex(word[rsec[r], (roff[r] - sec_addr[rsec[r]]) / 4])
        } else if (s ~ /^\.[a-z]/) {
            continue                               # .bss, .data: RAM
        } else {
            t = rval[r]
        }
        if (in_sec(t, ".text")) t -= t % 2
        else if (!in_sec(t, ".rodata")) continue   # RAM, linker symbols
        to = node_at(t)
        from = (rsec[r] == ".text" || rsec[r] == ".rodata") ? node_at(roff[r]) : 0
        if (rsec[r] == ".text" && from == 0) fail("relocation at " roff[r] " outside any function")
        if (to == 0) {
            if (in_sec(t, ".text")) fail("no function at " t)
            if (from) anon[from] = anon[from] + 1   # an unnamed constant
            continue
        }
        if (from) edge(from, to); else root[to] = 1
    }
    if (node_at(entry)) root[node_at(entry)] = 1

    # The variants, in the firmware output order.
    order = " fast fast-f32 i32f32 i32f32-root16 i16f16-sat f32-libm f32-micromath i32f32-dithered fast-n2 fast-n3 fast-n4 fast-n5 fast-n12 "
    nv = 0
    for (i = 1; i <= nn; i++) {
        if (kind[i] == "code" && nname[i] ~ /^fixray_qemu::(gallery::)?render_[a-z0-9_]+(::h[0-9a-f]+)?$/) {
            v = nname[i]; sub(/^fixray_qemu::(gallery::)?render_/, "", v); sub(/::h[0-9a-f]+$/, "", v); gsub(/_/, "-", v)
            vroot[v] = i; stop[i] = 1
            pos = index(order, " " v " ")
            rank[v] = pos ? pos : 1000 + i
            vname[++nv] = v
        }
    }
    if (nv == 0) fail("no fixray_qemu::render_* function in the ELF")
    for (i = 2; i <= nv; i++) {
        v = vname[i]
        for (j = i - 1; j >= 1 && rank[vname[j]] > rank[v]; j--) vname[j + 1] = vname[j]
        vname[j + 1] = v
    }

    # The harness: everything its roots reach, not going into a variant.
    # A probe (fixray_qemu::probe_*, or gallery::probe_*: the harness asking
    # the set-up of the measured code a question, outside any count; only
    # the gallery ELF has one) is harness code, but what it calls is not
    # made harness code by it: that is counted for the variants that call it.
    for (i = 1; i <= nn; i++) if (kind[i] == "code" && nname[i] ~ /^fixray_qemu::(gallery::)?probe_/) nofollow[i] = 1
    qn = 0
    for (i in root) if (!(i in stop)) { mark["H", i] = 1; if (!(i in nofollow)) queue[++qn] = i }
    reach("H", qn)
    delete nofollow
    # Each variant: everything its render function reaches, not going
    # into the harness own code (compiler support code is not its own).
    delete stop
    for (i = 1; i <= nn; i++) if (("H", i) in mark && !builtin(nname[i])) nofollow[i] = 1
    for (k = 1; k <= nv; k++) {
        v = vname[k]
        mark[v, vroot[v]] = 1
        queue[1] = vroot[v]
        reach(v, 1)
    }
    for (i = 1; i <= nn; i++) {
        users[i] = 0
        if (!(i in nofollow)) for (k = 1; k <= nv; k++) if ((vname[k], i) in mark) users[i]++
    }
    for (k = 1; k <= nv; k++) {
        v = vname[k]
        code = rodata = excl = shared = 0
        for (i = 1; i <= nn; i++) {
            if (!((v, i) in mark)) continue
            if (i in nofollow) class = "harness"
            else {
                class = (users[i] > 1) ? "shared" : "exclusive"
                if (class == "shared") shared += size[i]; else excl += size[i]
                if (kind[i] == "code") code += size[i]; else rodata += size[i]
                if (i in anon) nanon[v] += anon[i]
            }
            if (list) items[k] = items[k] sprintf("fixray-flash-item target=%s variant=%s class=%s kind=%s bytes=%d name=%s\n", target, v, class, kind[i], size[i], nname[i])
        }
        if (list && nanon[v]) items[k] = items[k] sprintf("fixray-flash-item target=%s variant=%s class=anon-rodata kind=rodata bytes=0 name=(%d references to unnamed constants, not counted)\n", target, v, nanon[v])
        printf "fixray-flash target=%s variant=%s flash_bytes=%d code_bytes=%d rodata_bytes=%d exclusive_bytes=%d shared_bytes=%d\n", target, v, code + rodata, code, rodata, excl, shared
    }
    vcode = hcode = ucode = covered = 0
    for (i = 1; i <= nn; i++) {
        if (kind[i] != "code") continue
        covered += size[i]
        if (users[i] > 0) vcode += size[i]
        else if (("H", i) in mark) hcode += size[i]
        else ucode += size[i]
    }
    printf "fixray-flash-elf target=%s text_bytes=%d rodata_bytes=%d variants_code_bytes=%d harness_code_bytes=%d unreached_code_bytes=%d padding_bytes=%d\n", target, sec_size[".text"], sec_size[".rodata"], vcode, hcode, ucode, sec_size[".text"] - covered
    if (list) for (k = 1; k <= nv; k++) printf "%s", items[k]
}
'
