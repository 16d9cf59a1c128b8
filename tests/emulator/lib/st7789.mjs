// The ST7789's side of the SPI link: a byte stream, each byte a command
// (DC low) or data (DC high), decoded into the panel's frame memory.
//
// - CASET (0x2A) and RASET (0x2B) take four data bytes each: the window's
//   first and last column (row), big-endian.
// - RAMWR (0x2C) starts writing at the window's top-left corner; RAMWRC
//   (0x3C) goes on where the last write stopped. Each pixel is two data
//   bytes, big-endian Rgb565, left to right, then down, wrapping inside
//   the window.
// - Everything else (SWRESET, SLPOUT, MADCTL, COLMOD, INVON, DISPON, ...)
//   is counted, not modelled: the frame is kept in the coordinates the
//   firmware addresses (what it draws, before the panel's own rotation),
//   which is also how the host's checksum is taken.
//
// A frame is complete when every pixel of the panel has been written since
// the last complete frame. A firmware that draws its frame top to bottom
// and then an overlay (the fps label) gives, at that moment, exactly the
// frame it drew: the overlay of the previous frame has been written over
// by then, and this frame's overlay comes later. The CRC is then taken
// over the panel's memory, row by row, each pixel big-endian: the host's
// `fixray-sim --checksum`.

import { crc32 } from './crc32.mjs';

export const CASET = 0x2a;
export const RASET = 0x2b;
export const RAMWR = 0x2c;
export const RAMWRC = 0x3c;
export const COLMOD = 0x3a;

export class St7789 {
  /**
   * `width`×`height` pixels of panel, at (`offsetX`, `offsetY`) in the
   * controller's address space (a 240×135 module, say, sits at 40,53 of
   * it). `onFrame({ crc, pixels, completedAt })` is called for each
   * complete frame; `completedAt` is what `byte`'s `at` was for its last
   * byte.
   */
  constructor({ width, height, offsetX = 0, offsetY = 0, onFrame }) {
    this.width = width;
    this.height = height;
    this.offsetX = offsetX;
    this.offsetY = offsetY;
    this.onFrame = onFrame;
    this.memory = new Uint16Array(width * height);
    this.seen = new Uint8Array(width * height);
    this.seenCount = 0;
    this.command = -1;
    this.argument = 0;
    this.args = [0, 0, 0, 0];
    this.xs = 0;
    this.xe = 0xffff;
    this.ys = 0;
    this.ye = 0xffff;
    this.x = 0;
    this.y = 0;
    this.highByte = -1;
    this.colmod = null;
    // For the summary.
    this.bytes = 0;
    this.commands = 0;
    this.pixelsWritten = 0;
    this.pixelsOffPanel = 0;
    this.firstPixelAt = null;
    this.frames = 0;
  }

  /** One byte off the wire: `data` is DC high; `at` is passed on to `onFrame`. */
  byte(value, data, at) {
    this.bytes++;
    if (!data) {
      this.command = value;
      this.argument = 0;
      this.highByte = -1;
      this.commands++;
      if (value === RAMWR) {
        this.x = this.xs;
        this.y = this.ys;
      }
      return;
    }
    switch (this.command) {
      case CASET:
      case RASET:
        if (this.argument < 4) {
          this.args[this.argument++] = value;
          if (this.argument === 4) {
            const start = (this.args[0] << 8) | this.args[1];
            const end = (this.args[2] << 8) | this.args[3];
            if (this.command === CASET) {
              this.xs = start;
              this.xe = end;
            } else {
              this.ys = start;
              this.ye = end;
            }
          }
        }
        return;
      case RAMWR:
      case RAMWRC:
        if (this.highByte < 0) {
          this.highByte = value;
          return;
        }
        this.pixel((this.highByte << 8) | value, at);
        this.highByte = -1;
        return;
      case COLMOD:
        if (this.argument++ === 0) this.colmod = value;
        return;
      default:
        this.argument++;
    }
  }

  pixel(rgb565, at) {
    const px = this.x - this.offsetX;
    const py = this.y - this.offsetY;
    this.pixelsWritten++;
    if (this.firstPixelAt === null) this.firstPixelAt = at;
    if (px >= 0 && py >= 0 && px < this.width && py < this.height) {
      const index = py * this.width + px;
      this.memory[index] = rgb565;
      if (!this.seen[index]) {
        this.seen[index] = 1;
        if (++this.seenCount === this.seen.length) this.completeFrame(at);
      }
    } else {
      this.pixelsOffPanel++;
    }
    // Left to right, then down, inside the window (wrapping at its end).
    if (this.x >= this.xe) {
      this.x = this.xs;
      this.y = this.y >= this.ye ? this.ys : this.y + 1;
    } else {
      this.x++;
    }
  }

  completeFrame(at) {
    const { memory } = this;
    const bytes = new Uint8Array(memory.length * 2);
    for (let i = 0; i < memory.length; i++) {
      bytes[2 * i] = memory[i] >> 8;
      bytes[2 * i + 1] = memory[i] & 0xff;
    }
    this.seen.fill(0);
    this.seenCount = 0;
    this.frames++;
    this.onFrame({ crc: crc32(bytes), pixels: memory.slice(), completedAt: at });
  }
}
