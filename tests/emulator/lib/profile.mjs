// Cycles by instruction address (`--profile`), and their attribution to
// source files and lines from `addr2line -f -i -C -a` output.

/** Where code runs from: flash (XIP) and SRAM, by halfword. */
const REGIONS = [
  { base: 0x10000000, size: 16 << 20 },
  { base: 0x20000000, size: 264 << 10 },
];

export class Profile {
  constructor() {
    this.counts = REGIONS.map(({ size }) => new Float64Array(size / 2));
    this.other = 0;
    this.running = false;
    this.total = 0;
    this.from = null;
    this.to = null;
  }

  start(cycle) {
    this.running = true;
    this.from = cycle;
  }

  stop(cycle) {
    this.to = cycle;
  }

  count(pc, cycles) {
    this.total += cycles;
    for (let i = 0; i < REGIONS.length; i++) {
      const offset = pc - REGIONS[i].base;
      if (offset >= 0 && offset < REGIONS[i].size) {
        this.counts[i][offset >> 1] += cycles;
        return;
      }
    }
    this.other += cycles;
  }

  /** `{ pc, cycles }` for every address that ran, by address. */
  entries() {
    const out = [];
    REGIONS.forEach(({ base }, i) => {
      const counts = this.counts[i];
      for (let k = 0; k < counts.length; k++) {
        if (counts[k]) out.push({ pc: base + 2 * k, cycles: counts[k] });
      }
    });
    return out;
  }

  /**
   * Sums `entries` by source file and by source line. `addr2line` is the
   * output of `addr2line -f -i -C -a` for the entries' addresses, in order:
   * each address line (`0x…`) followed by function/location pairs, the
   * innermost inlined frame first. Each address counts for its innermost
   * frame outside the standard library (core, alloc, compiler_builtins), so
   * that an iterator adapter counts where it is used.
   */
  static summarize(entries, addr2line) {
    const blocks = [];
    let current = null;
    const lines = addr2line.split('\n');
    for (let i = 0; i < lines.length; i++) {
      const line = lines[i];
      if (/^0x[0-9a-f]+$/i.test(line)) {
        current = [];
        blocks.push(current);
      } else if (current && line !== '') {
        const location = lines[++i] ?? '??:0';
        current.push({ fn: line, location });
      }
    }
    const byFile = new Map();
    const byLine = new Map();
    const add = (map, key, cycles) => map.set(key, (map.get(key) ?? 0) + cycles);
    entries.forEach(({ cycles }, index) => {
      const frames = blocks[index] ?? [];
      const frame =
        frames.find(({ location }) => !isLibrary(location)) ?? frames[0] ?? { location: '??:0' };
      const { file, line } = splitLocation(frame.location);
      add(byFile, file, cycles);
      add(byLine, `${file}:${line}`, cycles);
    });
    const sorted = (map) => [...map].sort((a, b) => b[1] - a[1]);
    return { byFile: sorted(byFile), byLine: sorted(byLine) };
  }
}

function isLibrary(location) {
  return /\/library\/(core|alloc)\/|compiler_builtins|\/rustc\/[0-9a-f]+\//.test(location);
}

/** `path:line (discriminator n)` to a short path (crate-relative) and line. */
function splitLocation(location) {
  const match = /^(.*):(\d+|\?)(?: \(discriminator \d+\))?$/.exec(location);
  const path = match ? match[1] : location;
  const line = match ? match[2] : '?';
  let file = path;
  const registry = /\/registry\/src\/[^/]+\/([^/]+)\/(.*)$/.exec(path);
  const work = /\/(core|sim|firmware|tests)\/(.*)$/.exec(path);
  const rust = /\/rustc\/[0-9a-f]+\/(.*)$/.exec(path);
  if (rust) file = `rust:${rust[1]}`;
  else if (registry) file = `${registry[1]}/${registry[2]}`;
  else if (work) file = `${work[1]}/${work[2]}`;
  return { file, line };
}
