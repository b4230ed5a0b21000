// CRC-8/SAE-J1850 from its published parameters (poly 0x1D, init and xorout 0xFF), to check
// byte 0 of each frame as the DBC comment describes, independently of the C++ encoder.
export function crc8(bytes) {
  let crc = 0xff;
  for (const b of bytes) {
    crc ^= b;
    for (let i = 0; i < 8; i++) crc = crc & 0x80 ? ((crc << 1) ^ 0x1d) & 0xff : (crc << 1) & 0xff;
  }
  return crc ^ 0xff;
}
