// frames.csv rows: formatting and strict parsing with messages that name line and column.
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include "irpos/common/excerpt.hpp"
#include "irpos/replay/replay.hpp"

namespace irpos::replay {

namespace {

constexpr std::array<const char*, 13> kColumns{
    "sequence", "stamp_ns",         "file",         "x_m",          "y_m", "z_m", "qw", "qx", "qy",
    "qz",       "group_distance_m", "fix_expected", "discontinuity"};

// Shortest text that parses back to the same double: round trips are exact.
std::string number(double v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), end);
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

class RowParser {
 public:
  RowParser(const std::string& line, const std::string& where, std::size_t columns)
      : where_(where) {
    std::size_t start = 0;
    while (true) {
      const auto comma = line.find(',', start);
      fields_.push_back(trim(std::string_view(line).substr(start, comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (fields_.size() != columns) {
      throw ReplayError(where + ": expected " + std::to_string(columns) + " columns, got " +
                        std::to_string(fields_.size()));
    }
  }

  const std::string& text(std::size_t col) const { return fields_[col]; }
  bool empty(std::size_t col) const { return fields_[col].empty(); }

  [[noreturn]] void fail(std::size_t col, const std::string& what) const {
    throw ReplayError(where_ + ", column '" + kColumns[col] + "': " + what + ", got " +
                      common::quoteValue(fields_[col]));
  }

  template <typename T>
  T integer(std::size_t col) const {
    const std::string& s = fields_[col];
    T v{};
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size())
      fail(col, "expected an integer");
    return v;
  }

  double real(std::size_t col) const {
    const std::string& s = fields_[col];
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
      fail(col, "expected a finite number");
    }
    return v;
  }

 private:
  std::string where_;                // "frames.csv line N" for messages
  std::vector<std::string> fields_;  // trimmed cells
};

}  // namespace

std::string frameFileName(std::size_t row) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "frame_%06zu.png", row);
  return buf.data();
}

std::string formatFramesRow(const FrameEntry& e, bool v1) {
  const std::string tail = v1 ? "" : (e.discontinuity ? ",1" : ",0");
  std::string s = std::to_string(e.sequence) + "," + std::to_string(e.stamp_ns) + "," + e.file;
  if (!e.truth) return s + ",,,,,,,,," + tail;
  const auto& p = e.truth->world_from_camera;
  for (const double v :
       {p.translation.x(), p.translation.y(), p.translation.z(), p.rotation.w(), p.rotation.x(),
        p.rotation.y(), p.rotation.z(), e.truth->group_distance_m}) {
    s += "," + number(v);
  }
  return s + (e.truth->fix_expected ? ",1" : ",0") + tail;
}

FrameEntry parseFramesRow(const std::string& line, const std::string& where, bool v1) {
  const RowParser row(line, where, v1 ? kColumns.size() - 1 : kColumns.size());
  FrameEntry e;
  if (!v1) {
    const std::string& d = row.text(12);
    if (d == "1" || d == "true") {
      e.discontinuity = true;
    } else if (!d.empty() && d != "0" && d != "false") {
      row.fail(12, "expected 1, 0, true or false");
    }
  }
  e.sequence = row.integer<std::uint64_t>(0);
  e.stamp_ns = row.integer<std::int64_t>(1);
  e.file = row.text(2);
  if (e.file.empty() || e.file == "." || e.file == ".." ||
      e.file.find_first_of("/\\") != std::string::npos) {
    row.fail(2, "expected a file name inside the folder");
  }
  // A NUL would cut the name where the system reads it ("a.png\0b" opens "a.png"): refuse it,
  // and every other control character with it.
  for (const char ch : e.file) {
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7F) {
      row.fail(2, "expected a file name without control characters (NUL, tab, ...)");
    }
  }
  std::size_t set = 0;
  for (std::size_t c = 3; c <= 9; ++c) set += !row.empty(c);
  if (set == 0) return e;  // no ground truth in this row
  for (std::size_t c = 3; c <= 9; ++c) {
    if (row.empty(c)) row.fail(c, "empty while other pose columns are set");
  }
  FrameTruth t;
  t.world_from_camera.translation = {row.real(3), row.real(4), row.real(5)};
  Eigen::Quaterniond q(row.real(6), row.real(7), row.real(8), row.real(9));
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    row.fail(6, "quaternion (qw, qx, qy, qz) has norm " + number(q.norm()) + ", expected 1");
  }
  // Values written by ReplayWriter are kept bit for bit; hand-edited ones are normalised.
  if (std::abs(q.norm() - 1.0) > 1e-12) q.normalize();
  t.world_from_camera.rotation = q;
  if (!row.empty(10)) {
    t.group_distance_m = row.real(10);
    if (t.group_distance_m < 0) row.fail(10, "expected a distance >= 0");
  }
  if (!row.empty(11)) {
    const std::string& f = row.text(11);
    if (f == "1" || f == "true") {
      t.fix_expected = true;
    } else if (f == "0" || f == "false") {
      t.fix_expected = false;
    } else {
      row.fail(11, "expected 1, 0, true or false");
    }
  }
  e.truth = t;
  return e;
}

}  // namespace irpos::replay
