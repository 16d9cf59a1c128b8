// ELF32 little-endian (ARM) reader: the loadable segments, the sections'
// addresses and the function symbols, for the harness's loader and its
// failure messages. Only what an `arm-none-eabi` firmware ELF needs.

const PT_LOAD = 1;
const SHT_SYMTAB = 2;
const STT_FUNC = 2;

/** Parses `bytes` (a Buffer or Uint8Array holding a whole ELF file). */
export function parseElf(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const magic = view.getUint32(0, false);
  if (magic !== 0x7f454c46) {
    throw new Error('not an ELF file (no \\x7fELF magic)');
  }
  const elfClass = view.getUint8(4);
  const dataEncoding = view.getUint8(5);
  if (elfClass !== 1 || dataEncoding !== 1) {
    throw new Error('not a 32-bit little-endian ELF (an RP2040 firmware is ELF32 LE)');
  }
  const machine = view.getUint16(18, true);
  if (machine !== 40) {
    throw new Error(`ELF machine ${machine}, not ARM (40)`);
  }
  const u16 = (offset) => view.getUint16(offset, true);
  const u32 = (offset) => view.getUint32(offset, true);
  const entry = u32(24);
  const phoff = u32(28);
  const shoff = u32(32);
  const phentsize = u16(42);
  const phnum = u16(44);
  const shentsize = u16(46);
  const shnum = u16(48);
  const shstrndx = u16(50);

  const segments = [];
  for (let i = 0; i < phnum; i++) {
    const at = phoff + i * phentsize;
    const type = u32(at);
    if (type !== PT_LOAD) continue;
    const offset = u32(at + 4);
    const vaddr = u32(at + 8);
    const paddr = u32(at + 12);
    const filesz = u32(at + 16);
    const memsz = u32(at + 20);
    if (offset + filesz > bytes.byteLength) {
      throw new Error(`segment ${i} runs past the end of the file`);
    }
    segments.push({
      vaddr,
      paddr,
      memsz,
      data: bytes.subarray(offset, offset + filesz),
    });
  }

  const sectionHeaders = [];
  for (let i = 0; i < shnum && shoff; i++) {
    const at = shoff + i * shentsize;
    sectionHeaders.push({
      nameOffset: u32(at),
      type: u32(at + 4),
      addr: u32(at + 12),
      offset: u32(at + 16),
      size: u32(at + 20),
      link: u32(at + 24),
      entsize: u32(at + 36),
    });
  }
  const cString = (offset) => {
    let end = offset;
    while (end < bytes.byteLength && bytes[end] !== 0) end++;
    return Buffer.from(bytes.subarray(offset, end)).toString('latin1');
  };
  const names = sectionHeaders[shstrndx];
  const sections = new Map();
  for (const header of sectionHeaders) {
    const name = names ? cString(names.offset + header.nameOffset) : '';
    sections.set(name, header);
  }

  const functions = [];
  for (const header of sectionHeaders) {
    if (header.type !== SHT_SYMTAB) continue;
    const strings = sectionHeaders[header.link];
    const size = header.entsize || 16;
    for (let at = header.offset; at + size <= header.offset + header.size; at += size) {
      const info = view.getUint8(at + 12);
      if ((info & 0xf) !== STT_FUNC) continue;
      const address = u32(at + 4) & ~1;
      if (address === 0) continue;
      functions.push({
        address,
        size: u32(at + 8),
        name: cString(strings.offset + u32(at)),
      });
    }
  }
  functions.sort((a, b) => a.address - b.address);

  return { entry, segments, sections, functions };
}

/**
 * The function that holds `address`, as `name+0xoffset` (demangled), or
 * null. Symbols of size 0 (assembly labels) count up to the next symbol.
 */
export function symbolize(elf, address) {
  const list = elf.functions;
  let lo = 0;
  let hi = list.length - 1;
  let found = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (list[mid].address <= address) {
      found = mid;
      lo = mid + 1;
    } else {
      hi = mid - 1;
    }
  }
  if (found < 0) return null;
  const symbol = list[found];
  const end = symbol.size ? symbol.address + symbol.size : list[found + 1]?.address;
  if (end !== undefined && address >= end) return null;
  const offset = address - symbol.address;
  return `${demangle(symbol.name)}${offset ? `+0x${offset.toString(16)}` : ''}`;
}

/**
 * Rust's legacy mangling (`_ZN` length-prefixed path `17h<hash>E`) to
 * `a::b::c`; anything else (C names, v0 `_R` names) is returned as is.
 */
export function demangle(name) {
  if (!name.startsWith('_ZN') || !name.endsWith('E')) return name;
  const parts = [];
  let at = 3;
  while (at < name.length - 1) {
    let digits = '';
    while (/[0-9]/.test(name[at])) digits += name[at++];
    if (!digits) return name;
    const part = name.slice(at, at + Number(digits));
    at += Number(digits);
    parts.push(part);
  }
  if (parts.length > 1 && /^h[0-9a-f]{16}$/.test(parts[parts.length - 1])) parts.pop();
  return parts
    .map((part) =>
      part
        .replace(/^_\$/, '$')
        .replace(/\$LT\$/g, '<')
        .replace(/\$GT\$/g, '>')
        .replace(/\$RF\$/g, '&')
        .replace(/\$u20\$/g, ' ')
        .replace(/\$u7b\$/g, '{')
        .replace(/\$u7d\$/g, '}')
        .replace(/\$C\$/g, ',')
        .replace(/\.\./g, '::'),
    )
    .join('::');
}
