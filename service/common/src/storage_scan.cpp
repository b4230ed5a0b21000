#include "irpos/common/storage_scan.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "irpos/common/excerpt.hpp"

namespace irpos::common {
namespace {

bool isDigit(char c) {
  return c >= '0' && c <= '9';
}
bool isHexDigit(char c) {
  return isDigit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}
bool isWordChar(char c) {
  return isDigit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == '.';
}
// Characters that may stand right before a number token (after its sign) in the three syntaxes.
bool opensToken(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ':' || c == ',' || c == '[' ||
         c == '{' || c == '>';
}
// ... and right after it.
bool closesToken(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',' || c == ']' || c == '}' ||
         c == '<' || c == '#';
}

// The first integer literal outside int32, as "line N: ..."; nullopt if there is none.
std::optional<std::string> outOfRangeInteger(std::string_view text) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (!isDigit(text[i]) || (i > 0 && (isWordChar(text[i - 1])))) continue;
    std::size_t start = i;  // the token with its sign
    bool negative = false;
    if (i > 0 && (text[i - 1] == '-' || text[i - 1] == '+')) {
      negative = text[i - 1] == '-';
      start = i - 1;
    }
    std::size_t end = i;
    int base = 10;
    if (text[i] == '0' && i + 1 < text.size() && (text[i + 1] == 'x' || text[i + 1] == 'X')) {
      base = 16;
      end = i + 2;
      while (end < text.size() && isHexDigit(text[end])) ++end;
    } else {
      while (end < text.size() && isDigit(text[end])) ++end;
    }
    const bool before_ok = start == 0 || opensToken(text[start - 1]);
    const bool after_ok = end == text.size() || closesToken(text[end]);
    const std::size_t digits_from = base == 16 ? i + 2 : i;
    if (before_ok && after_ok && end > digits_from) {
      // Accumulate until it passes the int32 range (no overflow: the bound is far below 2^63).
      const std::uint64_t limit = negative
                                      ? std::uint64_t{1} << 31
                                      : std::uint64_t(std::numeric_limits<std::int32_t>::max());
      std::uint64_t value = 0;
      bool too_big = false;
      for (std::size_t k = digits_from; k < end && !too_big; ++k) {
        const char c = text[k];
        const unsigned d = isDigit(c) ? unsigned(c - '0') : unsigned((c | 0x20) - 'a' + 10);
        value = value * unsigned(base) + d;
        too_big = value > limit;
      }
      if (too_big) {
        return "line " + std::to_string(line) + ": the integer " +
               quoteValue(text.substr(start, end - start)) +
               " does not fit 32 bits (-2147483648..2147483647), which OpenCV would truncate";
      }
    }
    i = end - 1;  // newlines cannot be inside a token
  }
  return std::nullopt;
}

// A problem with the YAML document markers of `text`, or nullopt. OpenCV's YAML parser never
// returns (over 15 s in fuzz_calibration, 2026-12-25) on some lines that start with a marker
// ("---" or "...") and go on ("----X", "-", "-"; "a: 1", "...-", "b: 2"), and on a line that
// starts with '-' after the document's end marker ("a: 1", "...", "- x"). A marker stands alone
// or before a blank, and a calibration is one document: after "..." only blank lines and
// comments.
std::optional<std::string> markerProblem(std::string_view text) {
  std::size_t line = 1, end_marker = 0;
  for (std::size_t at = 0; at < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string_view l = text.substr(at, end - at);
    at = end + 1;
    const bool marker = l.starts_with("---") || l.starts_with("...");
    if (marker && l.size() > 3 && l[3] != ' ' && l[3] != '\t' && l[3] != '\r') {
      return "line " + std::to_string(line) +
             " starts with '---' or '...' and more: a YAML document marker stands alone "
             "(OpenCV's parser does not return on some such lines)";
    }
    const auto first = l.find_first_not_of(" \t\r");
    if (end_marker > 0 && first != std::string_view::npos && l[first] != '#') {
      return "line " + std::to_string(line) +
             " follows the end of the YAML document ('...' on line " + std::to_string(end_marker) +
             "): a calibration is one document";
    }
    if (marker && l.starts_with("...")) end_marker = line;
  }
  return std::nullopt;
}

}  // namespace

std::size_t storageNestingBound(std::string_view text) {
  std::size_t openings = 0;
  for (const char c : text) openings += c == '[' || c == '{' || c == '<';
  // YAML block levels: a stack of (indent, bound) of the lines the current one may nest under.
  std::vector<std::pair<std::size_t, std::size_t>> stack;
  std::size_t deepest = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    std::size_t indent = 0;
    while (indent < line.size() && (line[indent] == ' ' || line[indent] == '\t')) ++indent;
    if (line.find_first_not_of(" \t\r", indent) == std::string_view::npos) continue;  // blank
    std::size_t indicators = 0;
    for (std::size_t k = indent; k < line.size(); ++k) {
      indicators += line[k] == '-' || line[k] == '?' || line[k] == ':';
    }
    while (!stack.empty() && stack.back().first >= indent) stack.pop_back();
    const std::size_t bound = (stack.empty() ? 0 : stack.back().second) + indicators + 2;
    stack.emplace_back(indent, bound);
    deepest = std::max(deepest, bound);
  }
  return openings + deepest;
}

std::optional<std::string> storageTextProblem(std::string_view text) {
  // No calibration format has a NUL byte, and OpenCV's XML parser reads past one into a null
  // pointer (SIGSEGV on "<?xml version=" followed by NUL: tests/fuzz corpus).
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    return "has a NUL byte at offset " + std::to_string(nul) + ": not a text file";
  }
  // OpenCV reads a text that opens with '<' as XML, and its XML parser reads through a null
  // pointer when the text ends inside a tag right after an attribute's '=' (SIGSEGV on
  // "<?xml version=" and a newline at the end of the file: fuzz_calibration, 2026-12-25). A
  // complete XML document ends with '>' (its closing tag, or a comment after it).
  constexpr std::string_view kSpace = " \t\r\n";
  if (const auto first = text.find_first_not_of(kSpace);
      first != std::string_view::npos && text[first] == '<' &&
      text[text.find_last_not_of(kSpace)] != '>') {
    return "is XML (it opens with '<') but does not end with '>': cut off inside a tag?";
  }
  if (auto why = markerProblem(text)) return why;
  const std::size_t bound = storageNestingBound(text);
  if (bound > kMaxStorageNesting) {
    return "nests too deep for OpenCV's parser: up to " + std::to_string(bound) +
           " levels ('[', '{', '<' and indented lines), at most " +
           std::to_string(kMaxStorageNesting) + " are accepted";
  }
  return outOfRangeInteger(text);
}

}  // namespace irpos::common
