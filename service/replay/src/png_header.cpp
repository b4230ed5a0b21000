#include "irpos/replay/png_header.hpp"

namespace irpos::replay {
namespace {

constexpr std::string_view kSignature{"\x89PNG\r\n\x1A\n", 8};

std::uint32_t bigEndian32(std::string_view b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) << 24 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3]));
}

}  // namespace

std::optional<PngHeader> readPngHeader(std::string_view bytes) {
  if (bytes.size() < kPngHeaderBytes || bytes.substr(0, 8) != kSignature) return std::nullopt;
  if (bigEndian32(bytes, 8) != 13 || bytes.substr(12, 4) != "IHDR") return std::nullopt;
  PngHeader h;
  h.width_px = bigEndian32(bytes, 16);
  h.height_px = bigEndian32(bytes, 20);
  h.bit_depth = static_cast<std::uint8_t>(bytes[24]);
  h.colour_type = static_cast<std::uint8_t>(bytes[25]);
  return h;
}

}  // namespace irpos::replay
