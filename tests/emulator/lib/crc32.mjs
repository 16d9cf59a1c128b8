// CRC-32 (ISO-HDLC: zlib's and PNG's, `fixray-sim --checksum`'s), by table.

const TABLE = new Uint32Array(256);
for (let n = 0; n < 256; n++) {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  TABLE[n] = c >>> 0;
}

/** CRC-32 of `bytes`, continuing from `crc` (0 to start). */
export function crc32(bytes, crc = 0) {
  let c = ~crc >>> 0;
  for (let i = 0; i < bytes.length; i++) c = TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return ~c >>> 0;
}

/** 8 upper-case hex digits, as `fixray-sim --checksum` prints. */
export function hex32(value) {
  return (value >>> 0).toString(16).toUpperCase().padStart(8, '0');
}
