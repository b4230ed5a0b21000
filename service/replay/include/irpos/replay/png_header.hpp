// The size of a PNG image from its header, read before decoding: a 1 MB file can hold a
// 30000x30000 frame whose decoding costs ~950 MB and seconds. OpenCV 4.6 has no public call that
// reads an image header without decoding (its ImageDecoder is internal to imgcodecs), and the
// header is fixed by the PNG specification (ISO/IEC 15948, 5.2 and 11.2.2): an 8-byte signature,
// then the IHDR chunk (length 13, "IHDR", width, height big-endian, bit depth, colour type, ...).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace irpos::replay {

// Bytes from the start of a PNG file that hold its IHDR data (signature 8, length 4, type 4,
// width 4, height 4, bit depth 1, colour type 1).
inline constexpr std::size_t kPngHeaderBytes = 26;

struct PngHeader {
  std::uint32_t width_px = 0;    // image width, pixels (1..2^31-1 in a valid file)
  std::uint32_t height_px = 0;   // image height, pixels
  std::uint8_t bit_depth = 0;    // bits per sample: 1, 2, 4, 8 or 16
  std::uint8_t colour_type = 0;  // 0 grey, 2 RGB, 3 palette, 4 grey + alpha, 6 RGBA
};

// The header of the PNG whose first bytes are `bytes`; nullopt if they do not start like a PNG
// (signature, then an IHDR chunk of length 13). Pure: any bytes.
std::optional<PngHeader> readPngHeader(std::string_view bytes);

}  // namespace irpos::replay
