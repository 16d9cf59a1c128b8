#!/usr/bin/env python3
"""Instruction counts per function of a firmware/qemu run, from QEMU's log.

    cargo build --manifest-path firmware/qemu/Cargo.toml --release \
        --target thumbv6m-none-eabi --no-default-features --features fast
    firmware/qemu/profile.py firmware/qemu/target/thumbv6m-none-eabi/release/fixray-qemu

Runs the ELF under QEMU (mps2-an385, -icount shift=0) with
`-d in_asm,exec,nochain`, which prints each translation block once when it is
translated (its instructions) and once per execution (`Trace` lines, with
the function's symbol). Summing the block lengths per execution gives the
instructions each function ran, for the whole run (set-up, calibration and
every benchmark in the build): build with one variant for a clean picture.
The log is large (about 200 bytes per executed block); it goes to a
temporary file that is deleted afterwards.
"""
import collections
import os
import re
import subprocess
import sys
import tempfile

def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    elf = sys.argv[1]
    top = int(sys.argv[2]) if len(sys.argv) > 2 else 40
    # With a third argument, a part of a symbol's name: also the hottest
    # blocks of the functions that match, with the source line of each
    # (addr2line, inlined frames included).
    focus = sys.argv[3] if len(sys.argv) > 3 else None
    # With a fourth argument, a callee's name: the blocks that ran just
    # before it (its callers), by how often.
    callee = sys.argv[4] if len(sys.argv) > 4 else None
    callers = collections.Counter()
    previous = None
    machine = "mps2-an386" if "thumbv7em" in elf else "mps2-an385"
    cpu = "cortex-m4" if "thumbv7em" in elf else "cortex-m3"
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "exec.log")
        subprocess.run(
            ["qemu-system-arm", "-machine", machine, "-cpu", cpu, "-nographic",
             "-semihosting-config", "enable=on,target=native",
             "-icount", "shift=0,align=off,sleep=off",
             "-d", "in_asm,exec,nochain", "-D", log, "-kernel", elf],
            check=True, stdout=subprocess.DEVNULL)
        length = {}
        counts = collections.Counter()
        blocks = collections.Counter()
        block_pc = None
        insn = re.compile(r"^0x([0-9a-f]{8}):")
        trace = re.compile(r"^Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/[0-9a-f]+/[0-9a-f]+\] ?(.*)$")
        with open(log, errors="replace") as lines:
            for line in lines:
                if line.startswith("IN:"):
                    block_pc, n = None, 0
                    continue
                m = insn.match(line)
                if m:
                    pc = int(m.group(1), 16)
                    if block_pc is None:
                        block_pc, n = pc, 0
                    n += 1
                    length[block_pc] = n
                    continue
                m = trace.match(line)
                if m:
                    pc = int(m.group(1), 16)
                    name = m.group(2).strip() or hex(pc)
                    if callee and callee in name and previous is not None and callee not in previous[1]:
                        callers[previous[0]] += 1
                    previous = (pc, name)
                    counts[name] += length.get(pc, 0)
                    if focus and focus in name:
                        blocks[pc] += length.get(pc, 0)
    total = sum(counts.values())
    print(f"{total} instructions in all")
    demangle = subprocess.run(["arm-none-eabi-c++filt"], input="\n".join(n for n, _ in counts.most_common(top)),
                              capture_output=True, text=True).stdout.split("\n")
    for (name, count), pretty in zip(counts.most_common(top), demangle):
        print(f"{count:>12} {100 * count / total:5.1f} %  {pretty[:110]}")
    for pc, count in callers.most_common(top):
        frames = subprocess.run(["arm-none-eabi-addr2line", "-e", elf, "-i", "-s", hex(pc)],
                                capture_output=True, text=True).stdout.split()
        print(f"caller {count:>9} calls  {pc:#010x} {' < '.join(frames[:5])}")
    if focus:
        hot = blocks.most_common(top)
        where = subprocess.run(["arm-none-eabi-addr2line", "-e", elf, "-i", "-s", "-C"] + [hex(pc) for pc, _ in hot],
                               capture_output=True, text=True).stdout
        # addr2line prints one or more lines per address (inlined frames);
        # run it per address to keep them apart.
        for pc, count in hot:
            frames = subprocess.run(["arm-none-eabi-addr2line", "-e", elf, "-i", "-s", hex(pc)],
                                    capture_output=True, text=True).stdout.split()
            print(f"{count:>12} {100 * count / total:5.1f} %  {pc:#010x} len={length.get(pc, 0):<3} {' < '.join(frames[:12])}")

main()
