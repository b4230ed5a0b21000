// libFuzzer target: fixes.csv of a recording, read whole by readFixes (header, every column,
// the free-text detail). Bad input must be a ReplayError naming the line and column. A row that
// reads back must format to a row that reads back to the same fix (formatFixRow/parseFixRow
// round trip, compared bit for bit by fixDifference). The input is the file.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fuzz_support.hpp"
#include "irpos/replay/fixes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  irpos::fuzz::writeScratch("fixes.csv", data, size);
  try {
    const auto fixes = irpos::replay::readFixes(irpos::fuzz::scratchDir().string());
    if (!fixes) return 0;
    for (const auto& recorded : *fixes) {
      const std::string row = irpos::replay::formatFixRow(recorded.fix);
      const auto again = irpos::replay::parseFixRow(row, "round trip");
      if (const auto diff = irpos::replay::fixDifference(recorded.fix, again.fix)) {
        std::fprintf(stderr, "round trip changed %s\n", diff->c_str());
        std::abort();
      }
    }
  } catch (const irpos::replay::ReplayError&) {
  }
  return 0;
}
