// fixes.csv rows: every Fix field as text that reads back bit for bit, and a bitwise comparison.
#include "irpos/replay/fixes.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <sstream>

#include "irpos/common/excerpt.hpp"
#include "irpos/common/input_file.hpp"
#include "lines.hpp"

namespace irpos::replay {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kNumericColumns = 34;  // everything before `detail`
constexpr std::uint8_t kMaxStatus = 8;       // vision::FixStatus::TooManyBlobs

std::string number(double v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), end);
}

// The doubles of a fix in column order (from x_m to p3p_disagreement_m, without the integers).
struct Doubles {
  static std::array<double, 24> of(const vision::Fix& f) {
    const auto& p = f.position_m;
    const auto& q = f.orientation;
    const auto& c = f.position_cov_m2;
    const auto& i = f.image_points_px;
    return {p.x(),         p.y(),     p.z(),   q.w(),   q.x(),   q.y(),   q.z(),   c(0, 0),
            c(0, 1),       c(0, 2),   c(1, 0), c(1, 1), c(1, 2), c(2, 0), c(2, 1), c(2, 2),
            f.residual_px, f.range_m, i[0].x,  i[0].y,  i[1].x,  i[1].y,  i[2].x,  i[2].y};
  }
};

constexpr std::array<const char*, 24> kDoubleNames{"position_m.x",
                                                   "position_m.y",
                                                   "position_m.z",
                                                   "orientation.w",
                                                   "orientation.x",
                                                   "orientation.y",
                                                   "orientation.z",
                                                   "cov(0,0)",
                                                   "cov(0,1)",
                                                   "cov(0,2)",
                                                   "cov(1,0)",
                                                   "cov(1,1)",
                                                   "cov(1,2)",
                                                   "cov(2,0)",
                                                   "cov(2,1)",
                                                   "cov(2,2)",
                                                   "residual_px",
                                                   "range_m",
                                                   "image_points_px[0].x",
                                                   "image_points_px[0].y",
                                                   "image_points_px[1].x",
                                                   "image_points_px[1].y",
                                                   "image_points_px[2].x",
                                                   "image_points_px[2].y"};

class Cells {
 public:
  Cells(const std::string& line, const std::string& where) : where_(where) {
    std::size_t start = 0;
    while (cells_.size() < kNumericColumns) {
      const auto comma = line.find(',', start);
      if (comma == std::string::npos) {
        throw ReplayError(where + ": expected " + std::to_string(kNumericColumns + 1) +
                          " columns, got " + std::to_string(cells_.size() + 1));
      }
      cells_.push_back(line.substr(start, comma - start));
      start = comma + 1;
    }
    detail_ = line.substr(start);
    if (!detail_.empty() && detail_.back() == '\r') detail_.pop_back();
  }

  template <class T>
  T integer(std::size_t col) const {
    const std::string& s = cells_[col];
    T v{};
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size()) fail(col, "an integer");
    return v;
  }
  // Any double, NaN and infinities included (a fix may carry them, e.g. an unset disagreement).
  double real(std::size_t col) const {
    const std::string& s = cells_[col];
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size()) fail(col, "a number");
    return v;
  }
  const std::string& detail() const { return detail_; }

  [[noreturn]] void fail(std::size_t col, const std::string& expected) const {
    throw ReplayError(where_ + ", column " + std::to_string(col + 1) + ": expected " + expected +
                      ", got " + common::quoteValue(cells_[col]));
  }

 private:
  std::string where_;
  std::vector<std::string> cells_;
  std::string detail_;
};

}  // namespace

std::string formatFixRow(const vision::Fix& f) {
  std::string s = std::to_string(f.sequence) + "," + std::to_string(f.stamp_ns) + "," +
                  std::to_string(static_cast<int>(f.status));
  const auto d = Doubles::of(f);
  for (const double v : d) s += "," + number(v);
  s += "," + std::to_string(f.threshold_dn) + "," + std::to_string(f.background_dn) + "," +
       std::to_string(f.blob_count) + "," + (f.tracking ? "1" : "0") + "," +
       std::to_string(f.newton_iterations) + "," + number(f.p3p_disagreement_m) + "," +
       number(f.timings.total_us) + "," + std::string(f.detail);
  return s;
}

RecordedFix parseFixRow(const std::string& line, const std::string& where) {
  const Cells c(line, where);
  RecordedFix r;
  vision::Fix& f = r.fix;
  f.sequence = c.integer<std::uint64_t>(0);
  f.stamp_ns = c.integer<std::int64_t>(1);
  const auto status = c.integer<unsigned>(2);
  if (status > kMaxStatus) c.fail(2, "a status code 0.." + std::to_string(kMaxStatus));
  f.status = static_cast<vision::FixStatus>(status);
  f.position_m = {c.real(3), c.real(4), c.real(5)};
  f.orientation = Eigen::Quaterniond(c.real(6), c.real(7), c.real(8), c.real(9));
  for (int i = 0; i < 9; ++i)
    f.position_cov_m2(i / 3, i % 3) = c.real(10 + static_cast<std::size_t>(i));
  f.residual_px = c.real(19);
  f.range_m = c.real(20);
  for (std::size_t i = 0; i < 3; ++i) {
    f.image_points_px[i] = {c.real(21 + 2 * i), c.real(22 + 2 * i)};
  }
  f.threshold_dn = c.integer<int>(27);
  f.background_dn = c.integer<int>(28);
  f.blob_count = c.integer<int>(29);
  const int tracking = c.integer<int>(30);
  if (tracking != 0 && tracking != 1) c.fail(30, "1 or 0");
  f.tracking = tracking == 1;
  f.newton_iterations = c.integer<int>(31);
  f.p3p_disagreement_m = c.real(32);
  f.timings.total_us = c.real(33);
  r.detail = c.detail();
  r.rebind();
  return r;
}

std::vector<RecordedFix> parseFixesCsv(const std::string& text, const std::string& name) {
  std::vector<RecordedFix> fixes;
  const std::size_t lines = detail::forEachLine(text, [&](std::string& line, std::size_t number) {
    const std::string where = name + " line " + std::to_string(number);
    if (number == 1) {
      if (line != kFixesHeader) {
        throw ReplayError(where + ": header must be '" + kFixesHeader + "', got " +
                          common::quoteValue(line));
      }
      return;
    }
    if (!line.empty()) fixes.push_back(parseFixRow(line, where));
  });
  if (lines == 0) throw ReplayError(name + ": empty file, expected the header line");
  return fixes;
}

std::optional<std::vector<RecordedFix>> readFixes(const std::string& dir) {
  const fs::path path = fs::path(dir) / kFixesCsv;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) return std::nullopt;
  try {
    return parseFixesCsv(common::readInputFile(path.string(), common::kMaxIndexBytes),
                         path.string());
  } catch (const common::InputFileError& e) {
    throw ReplayError(std::string(e.what()));
  }
}

std::optional<std::string> fixDifference(const vision::Fix& a, const vision::Fix& b) {
  std::ostringstream why;
  why.precision(17);
  if (a.sequence != b.sequence) {
    why << "sequence: " << a.sequence << " vs " << b.sequence;
  } else if (a.stamp_ns != b.stamp_ns) {
    why << "stamp_ns: " << a.stamp_ns << " vs " << b.stamp_ns;
  } else if (a.status != b.status) {
    why << "status: " << vision::toString(a.status) << " vs " << vision::toString(b.status);
  } else if (a.detail != b.detail) {
    why << "detail: '" << a.detail << "' vs '" << b.detail << "'";
  } else if (a.threshold_dn != b.threshold_dn) {
    why << "threshold_dn: " << a.threshold_dn << " vs " << b.threshold_dn;
  } else if (a.background_dn != b.background_dn) {
    why << "background_dn: " << a.background_dn << " vs " << b.background_dn;
  } else if (a.blob_count != b.blob_count) {
    why << "blob_count: " << a.blob_count << " vs " << b.blob_count;
  } else if (a.tracking != b.tracking) {
    why << "tracking: " << a.tracking << " vs " << b.tracking;
  } else if (a.newton_iterations != b.newton_iterations) {
    why << "newton_iterations: " << a.newton_iterations << " vs " << b.newton_iterations;
  } else if (std::bit_cast<std::uint64_t>(a.p3p_disagreement_m) !=
             std::bit_cast<std::uint64_t>(b.p3p_disagreement_m)) {
    why << "p3p_disagreement_m: " << a.p3p_disagreement_m << " vs " << b.p3p_disagreement_m;
  } else {
    const auto da = Doubles::of(a), db = Doubles::of(b);
    for (std::size_t i = 0; i < da.size(); ++i) {
      if (std::bit_cast<std::uint64_t>(da[i]) != std::bit_cast<std::uint64_t>(db[i])) {
        why << kDoubleNames[i] << ": " << da[i] << " vs " << db[i];
        break;
      }
    }
  }
  const std::string s = why.str();
  if (s.empty()) return std::nullopt;
  return s;
}

FixesWriter::FixesWriter(const std::string& dir)
    : file_((fs::path(dir) / kFixesCsv).string(), true) {
  file_.writeLine(kFixesHeader);
}

}  // namespace irpos::replay
