// libFuzzer target: irpos-can-bridge's YAML config (can::parseBridgeConfig, the irpos_yaml
// tables), validate() and, for a valid config, toBridgeOptions(). Bad input must be a
// ConfigError naming the key, or validate's list of problems. The input is the file's text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "irpos/can/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const irpos::can::BridgeConfig config = irpos::can::parseBridgeConfig(text, "fuzz.yaml");
    if (irpos::can::validate(config).empty()) (void)irpos::can::toBridgeOptions(config);
  } catch (const irpos::can::ConfigError&) {
  }
  return 0;
}
