// Shared helpers of the integration tests: test data paths, expected.csv of the golden folder,
// pose error measures.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace irpos::integration {

inline std::string goldenDir() {
  return std::string(IRPOS_TEST_DATA_DIR) + "/golden";
}

// One row of expected.csv (see docs/replay-format.md).
struct ExpectedRow {
  std::uint64_t sequence = 0;
  std::string scenario;
  std::array<cv::Point2d, 3> led_px{};  // exact projected LED centres A, B, C
  double range_m = 0;
  bool fix_expected = true;
};

inline std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

// Throws std::runtime_error on a malformed file, so that a broken fixture fails loudly.
inline std::vector<ExpectedRow> readExpected(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  std::getline(in, line);
  if (line.rfind("sequence,scenario,ax_px,ay_px,bx_px,by_px,cx_px,cy_px,", 0) != 0) {
    throw std::runtime_error(path + ": unexpected header '" + line + "'");
  }
  std::vector<ExpectedRow> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto c = splitCsv(line);
    if (c.size() != 16) throw std::runtime_error(path + ": bad row '" + line + "'");
    ExpectedRow r;
    r.sequence = std::stoull(c[0]);
    r.scenario = c[1];
    for (int i = 0; i < 3; ++i) {
      r.led_px[static_cast<std::size_t>(i)] = {std::stod(c[static_cast<std::size_t>(2 + 2 * i)]),
                                               std::stod(c[static_cast<std::size_t>(3 + 2 * i)])};
    }
    r.range_m = std::stod(c[11]);
    r.fix_expected = c[13] == "1";
    rows.push_back(r);
  }
  return rows;
}

inline double angleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) * 180.0 / 3.14159265358979323846;
}

}  // namespace irpos::integration
