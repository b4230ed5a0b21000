// Internal to irpos_replay: the line loop both CSV readers (frames.csv, fixes.csv) share.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace irpos::replay::detail {

// Calls fn(line, number) for every '\n'-separated line of `text`, numbered from 1, with a
// trailing '\r' (CRLF files) removed; `line` is a std::string the callee may change. Returns the
// number of lines (0 for an empty text).
template <class Fn>
std::size_t forEachLine(std::string_view text, Fn&& fn) {
  std::size_t number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string line(text.substr(pos, end - pos));
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    fn(line, ++number);
  }
  return number;
}

}  // namespace irpos::replay::detail
