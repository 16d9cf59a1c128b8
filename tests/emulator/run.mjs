#!/usr/bin/env node
// Runs an RP2040 firmware ELF in rp2040js (core 0, cycle-counted), models
// the SPI link to an ST7789 at the firmware's own SPI clock, decodes the
// panel's command stream into frames and prints one line per frame:
//
//   fixray-board board=pico-st7789 frame=N cycles=… ms_at_125mhz=… fps=… crc=XXXXXXXX spi_busy=…%
//
// With --renderer-only it runs a `bench-renderer` build instead, which
// draws nowhere and holds a marker pin high while each frame renders:
//
//   fixray-board board=pico-st7789 renderer-only frame=N cycles=… cycles_per_pixel=…
//
// A firmware that panics, faults, calls into the (absent) boot ROM, sleeps
// with nothing to wake it, or does not draw the frames asked for within the
// cycle budget gets one line on stderr,
//
//   fixray-board board=… failed=KIND cycles=N frames=K pc=0x… detail="…"
//
// and exit status 1. Bad arguments or an unreadable ELF: exit status 2.
// See README.md for the options.

import { readFileSync, mkdirSync, writeFileSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { basename, dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { RP2040, GPIOPinState } from 'rp2040js';
import { parseElf, symbolize } from './lib/elf.mjs';
import { St7789 } from './lib/st7789.mjs';
import { hex32 } from './lib/crc32.mjs';
import { rgb565ToPng } from './lib/png.mjs';
import { Profile } from './lib/profile.mjs';

const HERE = dirname(fileURLToPath(import.meta.url));
const DEFAULT_ELF = resolve(
  HERE,
  '../../firmware/pico-st7789/target/thumbv6m-none-eabi/release/pico-st7789',
);
const FLASH_START = 0x10000000;
const RAM_START = 0x20000000;
/** The boot ROM's 16 KB: rp2040js has no ROM image unless given one. */
const ROM_END = 0x4000;
/** What the harness fills the ROM with: every halfword a pointer back into it. */
const ROM_FILL = 0x02000200;
/** The report's clock: ms and fps are given as at 125 MHz whatever clk_sys is. */
const REPORT_HZ = 125e6;
/** One byte per 8 SPI clocks at 62.5 MHz from a 125 MHz clk_sys. */
const FALLBACK_CYCLES_PER_BYTE = 16;

const USAGE = `usage: node run.mjs [options]   (each option also from the environment variable named)
  --elf PATH                 firmware ELF (FIXRAY_EMU_ELF; default firmware/pico-st7789's
                             release build: build it with --features emulator)
  --size WxH                 panel size in pixels (FIXRAY_EMU_SIZE; default 240x240)
  --offset X,Y               the panel's origin in the controller's memory (FIXRAY_EMU_OFFSET; 0,0)
  --frames N                 frames to run (FIXRAY_EMU_FRAMES; default 3)
  --budget CYCLES            give up after this many cycles (FIXRAY_EMU_BUDGET; k/M/G suffixes;
                             default 100M + 100M a frame)
  --spi-cycles-per-byte C    auto: from the SPI's clock registers (8 SPI clocks a byte; 16 at
                             62.5 MHz, the fallback if unset); instant; or a number
                             (FIXRAY_EMU_SPI_CYCLES_PER_BYTE; default auto)
  --spi N                    the SPI block wired to the panel (FIXRAY_EMU_SPI; default 1)
  --dc-pin N                 the DC GPIO, high = data (FIXRAY_EMU_DC_PIN; default 8)
  --cs-pin N|none            the CS GPIO, bytes count while it is low (FIXRAY_EMU_CS_PIN; default 9)
  --renderer-only            a bench-renderer build: frames are the marker pin's high pulses
                             (FIXRAY_EMU_RENDERER_ONLY=1)
  --marker-pin N             that pin (FIXRAY_EMU_MARKER_PIN; default 25)
  --board NAME               the board= field (FIXRAY_EMU_BOARD; default the ELF's file name)
  --png DIR                  also write each decoded frame as DIR/frame-N.png (FIXRAY_EMU_PNG)
  --vector-table ADDR        where the core starts (FIXRAY_EMU_VECTOR_TABLE; default the ELF's
                             .vector_table, else 0x10000100: after boot2)
  --profile FILE             cycles by instruction address over frames 1 to N-1, written to FILE,
                             and a summary by source file and line on stderr (FIXRAY_EMU_PROFILE)
  --addr2line PATH           the addr2line the summary uses (FIXRAY_EMU_ADDR2LINE; default
                             arm-none-eabi-addr2line; without one, FILE only)
  --help`;

class UsageError extends Error {}

function parseCount(text, name) {
  const match = /^(\d+(?:\.\d+)?(?:e\d+)?)([kMG]?)$/.exec(String(text).replace(/_/g, ''));
  if (!match) throw new UsageError(`--${name}: not a count: ${text}`);
  const scale = { '': 1, k: 1e3, M: 1e6, G: 1e9 }[match[2]];
  const value = Math.round(Number(match[1]) * scale);
  if (!Number.isSafeInteger(value)) throw new UsageError(`--${name}: out of range: ${text}`);
  return value;
}

function parsePin(text, name) {
  const pin = parseCount(text, name);
  if (pin > 29) throw new UsageError(`--${name}: the RP2040 has GPIO 0 to 29, not ${pin}`);
  return pin;
}

function parseAddress(text) {
  const value = Number(text);
  if (!Number.isInteger(value) || value < FLASH_START || value % 4 !== 0) {
    throw new UsageError(`--vector-table: not a word-aligned flash address: ${text}`);
  }
  return value;
}

function parseOptions(argv) {
  const spec = {
    elf: { type: 'string', env: 'FIXRAY_EMU_ELF' },
    size: { type: 'string', env: 'FIXRAY_EMU_SIZE' },
    offset: { type: 'string', env: 'FIXRAY_EMU_OFFSET' },
    frames: { type: 'string', env: 'FIXRAY_EMU_FRAMES' },
    budget: { type: 'string', env: 'FIXRAY_EMU_BUDGET' },
    'spi-cycles-per-byte': { type: 'string', env: 'FIXRAY_EMU_SPI_CYCLES_PER_BYTE' },
    spi: { type: 'string', env: 'FIXRAY_EMU_SPI' },
    'dc-pin': { type: 'string', env: 'FIXRAY_EMU_DC_PIN' },
    'cs-pin': { type: 'string', env: 'FIXRAY_EMU_CS_PIN' },
    'renderer-only': { type: 'boolean', env: 'FIXRAY_EMU_RENDERER_ONLY' },
    'marker-pin': { type: 'string', env: 'FIXRAY_EMU_MARKER_PIN' },
    board: { type: 'string', env: 'FIXRAY_EMU_BOARD' },
    png: { type: 'string', env: 'FIXRAY_EMU_PNG' },
    'vector-table': { type: 'string', env: 'FIXRAY_EMU_VECTOR_TABLE' },
    profile: { type: 'string', env: 'FIXRAY_EMU_PROFILE' },
    addr2line: { type: 'string', env: 'FIXRAY_EMU_ADDR2LINE' },
    help: { type: 'boolean' },
  };
  let parsed;
  try {
    parsed = parseArgs({
      args: argv,
      options: Object.fromEntries(Object.entries(spec).map(([k, v]) => [k, { type: v.type }])),
      strict: true,
      allowPositionals: false,
    });
  } catch (err) {
    throw new UsageError(err.message);
  }
  const values = { ...parsed.values };
  for (const [key, { type, env }] of Object.entries(spec)) {
    if (values[key] !== undefined || !env || process.env[env] === undefined) continue;
    const text = process.env[env];
    values[key] = type === 'boolean' ? !['', '0', 'false'].includes(text) : text;
  }
  if (values.help) return { help: true };

  const size = /^(\d+)x(\d+)$/.exec(values.size ?? '240x240');
  if (!size || +size[1] === 0 || +size[2] === 0) {
    throw new UsageError(`--size: expected WxH, as 240x240, not ${values.size}`);
  }
  const offset = /^(\d+),(\d+)$/.exec(values.offset ?? '0,0');
  if (!offset) throw new UsageError(`--offset: expected X,Y, as 0,0, not ${values.offset}`);
  const frames = parseCount(values.frames ?? '3', 'frames');
  if (frames < 1) throw new UsageError('--frames: at least 1');
  const spiMode = values['spi-cycles-per-byte'] ?? 'auto';
  let spiCyclesPerByte;
  if (spiMode === 'auto') spiCyclesPerByte = 'auto';
  else if (spiMode === 'instant') spiCyclesPerByte = 0;
  else spiCyclesPerByte = parseCount(spiMode, 'spi-cycles-per-byte');
  const spi = parseCount(values.spi ?? '1', 'spi');
  if (spi > 1) throw new UsageError('--spi: 0 or 1');
  const elf = resolve(values.elf ?? DEFAULT_ELF);
  return {
    elf,
    width: +size[1],
    height: +size[2],
    offsetX: +offset[1],
    offsetY: +offset[2],
    frames,
    budget: values.budget !== undefined ? parseCount(values.budget, 'budget') : 100e6 * (1 + frames),
    spiCyclesPerByte,
    spi,
    dcPin: parsePin(values['dc-pin'] ?? '8', 'dc-pin'),
    csPin: (values['cs-pin'] ?? '9') === 'none' ? null : parsePin(values['cs-pin'] ?? '9', 'cs-pin'),
    rendererOnly: !!values['renderer-only'],
    markerPin: parsePin(values['marker-pin'] ?? '25', 'marker-pin'),
    board: values.board ?? basename(elf),
    png: values.png ?? null,
    vectorTable: values['vector-table'] !== undefined ? parseAddress(values['vector-table']) : null,
    profile: values.profile ?? null,
    addr2line: values.addr2line ?? 'arm-none-eabi-addr2line',
  };
}

/** Something the firmware did that ends the run: reported as `failed=kind`. */
class FirmwareFailure extends Error {
  constructor(kind, detail) {
    super(detail);
    this.kind = kind;
  }
}

function loadImage(mcu, elf) {
  for (const segment of elf.segments) {
    if (segment.data.length === 0) continue;
    // The load address: .data is stored in flash and copied by the
    // firmware's reset handler.
    const at = segment.paddr;
    const end = at + segment.data.length;
    if (at >= FLASH_START && end <= FLASH_START + mcu.flash.length) {
      mcu.flash.set(segment.data, at - FLASH_START);
    } else if (at >= RAM_START && end <= RAM_START + mcu.sram.length) {
      mcu.sram.set(segment.data, at - RAM_START);
    } else {
      throw new UsageError(
        `ELF segment at 0x${at.toString(16)} (${segment.data.length} bytes) is neither in flash nor in RAM`,
      );
    }
  }
}

function run(options) {
  let elfBytes;
  try {
    elfBytes = readFileSync(options.elf);
  } catch (err) {
    throw new UsageError(
      `cannot read the ELF ${options.elf}: ${err.code ?? err.message}` +
        (options.elf === DEFAULT_ELF
          ? ' (build it: cd firmware/pico-st7789 && cargo build --release --features emulator)'
          : ''),
    );
  }
  let elf;
  try {
    elf = parseElf(elfBytes);
  } catch (err) {
    throw new UsageError(`${options.elf}: ${err.message}`);
  }

  const mcu = new RP2040();
  const { core, clock } = mcu;
  const regs = core.registers;
  const { board } = options;

  // Warnings that mean the firmware did something the chip would fault on
  // end the run; the rest (registers rp2040js does not model) are counted.
  let pendingFailure = null;
  const modelWarnings = new Map();
  const fatal = /not implemented yet|invalid memory address|undefined address|not 32 bit aligned|Opcode:/;
  const note = (component, message) => {
    const key = `${component}: ${message}`;
    modelWarnings.set(key, (modelWarnings.get(key) ?? 0) + 1);
  };
  mcu.logger = {
    debug() {},
    info() {},
    warn(component, message) {
      if (fatal.test(message)) {
        pendingFailure ??= new FirmwareFailure('fault', `${component}: ${message}`);
      } else {
        note(component, message);
      }
    },
    error(component, message) {
      pendingFailure ??= new FirmwareFailure('fault', `${component}: ${message}`);
    },
  };

  mcu.bootrom.fill(ROM_FILL);
  loadImage(mcu, elf);
  const vectorTable =
    options.vectorTable ?? elf.sections.get('.vector_table')?.addr ?? FLASH_START + 0x100;
  // Start as the boot ROM and boot2 would leave it: VTOR, SP and PC from
  // the firmware's vector table.
  core.VTOR = vectorTable;
  core.SP = mcu.readUint32(vectorTable);
  core.PC = mcu.readUint32(vectorTable + 4) & ~1;

  // Cycles: the sum of what each instruction costs (rp2040js's own
  // `core.cycles` also adds 8 for each hardware-divider register write,
  // a stall the chip does not have: rp2040-hal waits for the result with
  // its own 8 cycles of branches, which are counted).
  let cycles = 0;
  let nsPerCycle = 1e9 / mcu.clkSys;
  // The cycle at clock time `nanos`, across clk_sys changes.
  let baseCycles = 0;
  let baseNanos = 0;
  mcu.addClockListener((hz) => {
    baseCycles = cycles;
    baseNanos = clock.nanos;
    nsPerCycle = 1e9 / hz;
  });
  const cycleAt = (nanos) => Math.round(baseCycles + (nanos - baseNanos) / nsPerCycle);

  // The last read of the 1 MHz timer: frame 0 counts from the last read
  // before its first pixel (where the firmware starts its own frame timer,
  // after the panel's init and its delays), or from reset.
  let lastTimerRead = 0;
  const timer = mcu.peripherals[0x40054];
  const timerRead = timer.readUint32.bind(timer);
  timer.readUint32 = (offset) => {
    lastTimerRead = cycleAt(clock.nanos);
    return timerRead(offset);
  };

  const frames = [];
  let done = false;
  // Cycles by PC from the end of frame 0 (see --profile).
  const profile = options.profile ? new Profile() : null;
  const pixelCount = options.width * options.height;
  const emit = (line) => process.stdout.write(`${line}\n`);

  // ---- The panel --------------------------------------------------------
  let frame0Start = null;
  const panel = new St7789({
    width: options.width,
    height: options.height,
    offsetX: options.offsetX,
    offsetY: options.offsetY,
    onFrame: ({ crc, pixels, completedAt }) => {
      const n = frames.length;
      const start = n === 0 ? frame0Start : frames[n - 1].completedAt;
      const frameCycles = completedAt - start;
      // The wire's share of the frame: the cycles it was shifting (the
      // byte in progress at the frame's start counts in full).
      const busy = spiBusyCycles - (n === 0 ? spiBusyAtFrame0 : frames[n - 1].spiBusy);
      frames.push({ crc, completedAt, cycles: frameCycles, spiBusy: spiBusyCycles });
      if (profile && n === 0) profile.start(completedAt);
      emit(
        `fixray-board board=${board} frame=${n} cycles=${frameCycles}` +
          ` ms_at_125mhz=${((frameCycles / REPORT_HZ) * 1e3).toFixed(3)}` +
          ` fps=${(REPORT_HZ / frameCycles).toFixed(2)} crc=${hex32(crc)}` +
          ` spi_busy=${((100 * busy) / frameCycles).toFixed(1)}%`,
      );
      if (options.png) {
        mkdirSync(options.png, { recursive: true });
        writeFileSync(
          join(options.png, `frame-${n}.png`),
          rgb565ToPng(pixels, options.width, options.height),
        );
      }
      if (!options.rendererOnly && frames.length >= options.frames) done = true;
    },
  });
  const spi = mcu.spi[options.spi];
  const dc = mcu.gpio[options.dcPin];
  const cs = options.csPin === null ? null : mcu.gpio[options.csPin];
  let spiCyclesPerByte = null;
  let spiHz = null;
  let spiBytes = 0;
  // Cycles the wire has been shifting, and at frame 0's start.
  let spiBusyCycles = 0;
  let spiBusyAtFrame0 = 0;
  // Writes to the data register while the transmit FIFO was full: the
  // PL022 (and rp2040js) drops them. A DMA paced by the SPI's TX DREQ, or a
  // CPU that waits for TNF, never does this.
  let spiDropped = 0;
  const SSPDR = 0x008;
  const spiWrite = spi.writeUint32.bind(spi);
  spi.writeUint32 = (offset, value) => {
    if (offset === SSPDR && spi.txFIFO.full) spiDropped++;
    spiWrite(offset, value);
  };
  // Cycles for one SPI frame of `dataBits` bits (one SPI clock a bit).
  const spiCost = () => {
    const bits = spi.dataBits;
    if (options.spiCyclesPerByte !== 'auto') return (options.spiCyclesPerByte * bits) / 8;
    const hz = spi.clockFrequency;
    if (!hz) return (FALLBACK_CYCLES_PER_BYTE * bits) / 8;
    spiHz = hz;
    return (bits * mcu.clkSys) / hz;
  };
  const completeAlarm = clock.createAlarm(() => spi.completeTransmit(0));
  spi.onTransmit = (value) => {
    const now = cycleAt(clock.nanos);
    const cost = spiCost();
    spiCyclesPerByte = (cost * 8) / spi.dataBits;
    spiBytes += spi.dataBits > 8 ? 2 : 1;
    // A panel listens while CS is low (or while the pin is not driven).
    const selected = !cs || !(cs.outputEnable && cs.outputValue);
    if (selected) {
      const data = dc.outputValue;
      if (frame0Start === null && data && panel.pixelsWritten === 0 && isPixelCommand(panel)) {
        frame0Start = lastTimerRead;
        spiBusyAtFrame0 = spiBusyCycles;
      }
      // An SPI frame of up to 8 bits is a byte; of 9 to 16 (16-bit pixel
      // writes, say), two, most significant first as on the wire.
      if (spi.dataBits > 8) {
        panel.byte((value >> 8) & 0xff, data, now + Math.ceil(cost / 2));
      }
      panel.byte(value & 0xff, data, now + Math.ceil(cost));
    }
    spiBusyCycles += cost;
    if (cost > 0) completeAlarm.schedule(cost * nsPerCycle);
    else spi.completeTransmit(0);
  };

  // ---- The renderer alone: the marker pin's pulses -----------------------
  let markerRise = null;
  if (options.rendererOnly) {
    mcu.gpio[options.markerPin].addListener((state) => {
      const now = cycleAt(clock.nanos);
      if (state === GPIOPinState.High) {
        markerRise = now;
      } else if (state === GPIOPinState.Low && markerRise !== null) {
        const n = frames.length;
        const frameCycles = now - markerRise;
        markerRise = null;
        frames.push({ cycles: frameCycles, completedAt: now });
        if (profile && n === 0) profile.start(now);
        emit(
          `fixray-board board=${board} renderer-only frame=${n} cycles=${frameCycles}` +
            ` cycles_per_pixel=${(frameCycles / pixelCount).toFixed(1)}`,
        );
        if (frames.length >= options.frames) done = true;
      }
    });
  }

  mcu.onBreak = (code) => {
    pendingFailure ??= new FirmwareFailure(
      'fault',
      `breakpoint or undefined instruction (BKPT/UDF #${code}) at ${where(regs[15] - 2)}: a HardFault on the chip`,
    );
  };
  const where = (pc) => {
    const symbol = symbolize(elf, pc);
    return `0x${(pc >>> 0).toString(16)}${symbol ? ` <${symbol}>` : ''}`;
  };

  // ---- Run --------------------------------------------------------------
  const { budget } = options;
  const started = process.hrtime.bigint();
  let failure = null;
  let stoppedPc = regs[15];
  try {
    while (!done) {
      if (core.waiting) {
        if (!clock.nextAlarm) {
          throw new FirmwareFailure(
            'asleep',
            `the core sleeps (WFI/WFE) at ${where(regs[15])} with no timer, alarm or transfer to wake it`,
          );
        }
        // Sleep to the next alarm; an interrupt it raises wakes the core
        // (rp2040js's setInterrupt clears `waiting`).
        clock.tick(clock.nanosToNextAlarm);
        cycles = cycleAt(clock.nanos);
        if (cycles >= budget) break;
        continue;
      }
      const pc = regs[15];
      if (pc < ROM_END) {
        throw new FirmwareFailure(
          'boot-rom',
          `the firmware called into the boot ROM (pc 0x${pc.toString(16)}, from lr ${where(regs[14] & ~1)}),` +
            ' which this harness does not have: build it with --features emulator',
        );
      }
      const delta = core.executeInstruction();
      cycles += delta;
      if (profile?.running) profile.count(pc, delta);
      clock.tick(delta * nsPerCycle);
      if (pendingFailure) {
        stoppedPc = pc;
        throw pendingFailure;
      }
      if (regs[15] === pc && !core.waiting) {
        const symbol = symbolize(elf, pc) ?? '';
        const handler = core.IPSR ? ` in exception handler ${core.IPSR}` : '';
        throw new FirmwareFailure(
          'panic',
          `stuck in a branch to itself at ${where(pc)}${handler}: ` +
            (/HardFault|DefaultHandler/.test(symbol) || core.IPSR
              ? 'a fault handler'
              : "panic-halt's loop (the firmware panicked) or a halt"),
        );
      }
      if (cycles >= budget) break;
    }
    if (!done) {
      const what = options.rendererOnly
        ? `${frames.length} of ${options.frames} renderer-only frames (marker GP${options.markerPin} pulses)`
        : `${frames.length} of ${options.frames} frames`;
      const drawn =
        frames.length > 0
          ? ''
          : options.rendererOnly
            ? '; no marker pulse ended'
            : panel.pixelsWritten === 0
              ? `; drew nothing (${panel.bytes} panel bytes, ${panel.commands} of them commands,` +
                ` no pixel${panel.bytes > 0 ? `: is GP${options.dcPin} the DC pin?` : ''})`
              : `; ${panel.seenCount} of the ${pixelCount} pixels of the first frame written` +
                ` (${panel.pixelsOffPanel} outside the ${options.width}x${options.height} panel:` +
                ' are --size and --offset the panel\'s?)';
      throw new FirmwareFailure(
        frames.length > 0 ? 'budget' : 'no-frame',
        `cycle budget of ${budget} spent with ${what}${drawn}; the core was at ${where(regs[15])}`,
      );
    }
  } catch (err) {
    if (!(err instanceof FirmwareFailure)) throw err;
    failure = err;
    stoppedPc = failure.kind === 'fault' ? stoppedPc : regs[15];
  }
  const seconds = Number(process.hrtime.bigint() - started) / 1e9;

  const summary = [
    `fixray-board-summary board=${board}`,
    `frames=${frames.length}`,
    `total_cycles=${cycles}`,
    `clk_sys_hz=${mcu.clkSys}`,
    `spi_hz=${spiHz ?? 'unset'}`,
    `spi_cycles_per_byte=${spiCyclesPerByte ?? 'none'}`,
    `spi_bytes=${spiBytes}`,
    `spi_dropped=${spiDropped}`,
    `pixels_written=${panel.pixelsWritten}`,
    `pixels_off_panel=${panel.pixelsOffPanel}`,
    `wall_s=${seconds.toFixed(2)}`,
    `mcycles_per_s=${(cycles / 1e6 / seconds).toFixed(1)}`,
  ].join(' ');
  process.stderr.write(`${summary}\n`);
  if (spiDropped > 0) {
    process.stderr.write(
      `fixray-board-note ${spiDropped} writes to SPI${options.spi}'s data register found its` +
        ' transmit FIFO full and were dropped (as on the chip): a DMA not paced by the' +
        " SPI's TX DREQ, or a write without waiting for TNF\n",
    );
  }
  if (panel.pixelsOffPanel > 0) {
    process.stderr.write(
      `fixray-board-note ${panel.pixelsOffPanel} pixels were written outside the` +
        ` ${options.width}x${options.height} panel at ${options.offsetX},${options.offsetY}:` +
        ' are --size and --offset the panel\'s?\n',
    );
  }
  if (modelWarnings.size > 0) {
    for (const [message, count] of [...modelWarnings].slice(0, 8)) {
      process.stderr.write(`fixray-board-note (rp2040js) ${message}${count > 1 ? ` (x${count})` : ''}\n`);
    }
  }
  if (profile) {
    if (!profile.running) {
      process.stderr.write('fixray-board-note --profile: no frame completed, nothing profiled\n');
    } else {
      profile.stop(cycles);
      writeProfile(profile, elf, options);
    }
  }
  if (failure) {
    process.stderr.write(
      `fixray-board board=${board} failed=${failure.kind} cycles=${cycles} frames=${frames.length}` +
        ` pc=0x${(stoppedPc >>> 0).toString(16)} detail=${JSON.stringify(failure.message)}\n`,
    );
    return 1;
  }
  return 0;
}

/**
 * Writes `--profile`'s FILE (`0xPC cycles function+offset`, by address) and,
 * if addr2line runs, the summary by source file and line on stderr.
 */
function writeProfile(profile, elf, options) {
  const entries = profile.entries();
  const lines = entries.map(
    ({ pc, cycles }) => `0x${pc.toString(16)} ${cycles} ${symbolize(elf, pc) ?? '?'}`,
  );
  writeFileSync(options.profile, `${lines.join('\n')}\n`);
  const total = profile.total;
  process.stderr.write(
    `fixray-board-profile cycles=${total} from_cycle=${profile.from} to_cycle=${profile.to}` +
      ` file=${options.profile}\n`,
  );
  const result = spawnSync(options.addr2line, ['-e', options.elf, '-f', '-i', '-C', '-a'], {
    input: entries.map(({ pc }) => `0x${pc.toString(16)}`).join('\n'),
    encoding: 'utf8',
    maxBuffer: 1 << 28,
  });
  if (result.error || result.status !== 0) {
    process.stderr.write(
      `fixray-board-note --profile: ${options.addr2line} did not run` +
        ` (${result.error?.code ?? `status ${result.status}`}); the summary needs it\n`,
    );
    return;
  }
  const summary = Profile.summarize(entries, result.stdout);
  const share = (cycles) => `${((100 * cycles) / total).toFixed(1)}%`;
  for (const [title, rows, limit] of [
    ['by source file (the innermost inlined frame outside core/alloc/compiler_builtins)', summary.byFile, 25],
    ['by source line (the same frame)', summary.byLine, 40],
  ]) {
    process.stderr.write(`fixray-board-profile ${title}:\n`);
    for (const [where, cycles] of rows.slice(0, limit)) {
      process.stderr.write(`  ${String(cycles).padStart(10)} ${share(cycles).padStart(6)}  ${where}\n`);
    }
  }
}

/** Whether the panel is taking pixels (after a RAMWR or RAMWRC). */
function isPixelCommand(panel) {
  return panel.command === 0x2c || panel.command === 0x3c;
}

try {
  const options = parseOptions(process.argv.slice(2));
  if (options.help) {
    process.stdout.write(`${USAGE}\n`);
    process.exit(0);
  }
  process.exitCode = run(options);
} catch (err) {
  if (err instanceof UsageError) {
    process.stderr.write(`fixray-board: ${err.message} (--help lists the options)\n`);
    process.exit(2);
  }
  throw err;
}
