// libFuzzer target: frames.csv of a replay folder, read whole by ReplayReader::open (header line
// v1 or v2, every row's columns). Bad input must be a ReplayError naming the line and column,
// never a crash, hang or other exception. The input is the file.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "irpos/replay/replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  irpos::fuzz::writeScratch("frames.csv", data, size);
  try {
    const auto reader = irpos::replay::ReplayReader::open(irpos::fuzz::scratchDir().string());
    for (std::size_t i = 0; i < reader.size(); ++i) (void)reader.entry(i);
  } catch (const irpos::replay::ReplayError&) {
  }
  return 0;
}
