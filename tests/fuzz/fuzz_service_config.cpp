// libFuzzer target: irpos-service's YAML config (app::parseConfig, the irpos_yaml tables) and
// validate() over what it read. Bad input must be a ConfigError naming the key, or validate's
// list of problems, never a crash, hang or other exception. The input is the file's text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "irpos/app/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const irpos::app::ServiceConfig config = irpos::app::parseConfig(text, "fuzz.yaml");
    (void)irpos::app::validate(config);
  } catch (const irpos::app::ConfigError&) {
  }
  return 0;
}
