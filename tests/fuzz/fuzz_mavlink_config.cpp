// libFuzzer target: irpos-mavlink's YAML config (parseMavlinkConfig, the irpos_yaml tables),
// validate() and, for a valid config, the options each transport is opened with. Bad input must
// be a ConfigError naming the key, or validate's list of problems, never a crash, hang or other
// exception. The input is the file's text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const irpos::mavlink::MavlinkConfig config =
        irpos::mavlink::parseMavlinkConfig(text, "fuzz.yaml");
    if (irpos::mavlink::validate(config).empty()) {
      (void)irpos::mavlink::toLinkOptions(config);
      (void)irpos::mavlink::toUdpOptions(config);
      (void)irpos::mavlink::toSerialOptions(config);
      (void)irpos::mavlink::toDroneCanOptions(config);
      (void)irpos::mavlink::bodyTopic(config);
    }
  } catch (const irpos::mavlink::ConfigError&) {
  }
  return 0;
}
