#include "irpos/common/excerpt.hpp"

#include <cstdio>

namespace irpos::common {

std::string quoteValue(std::string_view text, std::size_t max_chars) {
  const bool cut = text.size() > max_chars;
  const std::string_view shown = cut ? text.substr(0, max_chars) : text;
  std::string out = "'";
  for (const char ch : shown) {
    const auto byte = static_cast<unsigned char>(ch);
    if (byte < 0x20 || byte == 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", byte);
      out += hex;
    } else {
      out += ch;
    }
  }
  if (cut) return out + "...' (" + std::to_string(text.size()) + " bytes)";
  return out + "'";
}

std::vector<std::string> capProblems(std::vector<std::string> problems, std::size_t max_listed) {
  if (problems.size() <= max_listed) return problems;
  const std::size_t more = problems.size() - max_listed;
  problems.resize(max_listed);
  problems.push_back("... and " + std::to_string(more) + " more problem" + (more == 1 ? "" : "s"));
  return problems;
}

}  // namespace irpos::common
