// Outside values and lists of problems as they may go into a message: a 10 MB value or 100 000
// unknown keys must not become a 10 MB log line or 100 000 log lines.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace irpos::common {

// At most this many characters of a value are shown in a message.
inline constexpr std::size_t kExcerptChars = 80;
// At most this many problems are listed; the rest are counted.
inline constexpr std::size_t kMaxListedProblems = 20;

// `text` in single quotes for a message. Control characters (NUL, newline, ...) are shown as
// \xNN, so one problem stays one line; longer than max_chars: its start, "..." and its length,
// e.g. 'aaaa...' (10485760 bytes).
std::string quoteValue(std::string_view text, std::size_t max_chars = kExcerptChars);

// `problems` with everything after the first `max_listed` replaced by one line
// "... and N more problems".
std::vector<std::string> capProblems(std::vector<std::string> problems,
                                     std::size_t max_listed = kMaxListedProblems);

}  // namespace irpos::common
