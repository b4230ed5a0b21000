#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "irpos/replay/replay.hpp"

namespace irpos::replay {

namespace fs = std::filesystem;

ReplayReader ReplayReader::open(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ReplayError("replay folder '" + dir + "' does not exist");
  const fs::path csv = fs::path(dir) / kFramesCsv;
  std::ifstream in(csv);
  if (!in) throw ReplayError("replay folder '" + dir + "' has no readable " + kFramesCsv);
  ReplayReader r;
  r.dir_ = dir;
  std::string line;
  std::size_t number = 0;
  bool v1 = false;  // the old 12-column header
  const std::string name = csv.string();
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF files
    const std::string where = name + " line " + std::to_string(number);
    if (number == 1) {
      if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 byte order mark
      v1 = line == kFramesHeaderV1;
      if (line != kFramesHeader && !v1) {
        throw ReplayError(where + ": header must be '" + kFramesHeader + "' (or, in older " +
                          "recordings, '" + kFramesHeaderV1 + "'), got '" + line + "'");
      }
      continue;
    }
    if (line.find_first_not_of(" \t") == std::string::npos) continue;  // blank line
    r.entries_.push_back(parseFramesRow(line, where, v1));
  }
  if (number == 0) throw ReplayError(name + ": empty file, expected the header line");
  return r;
}

ReplayFrame ReplayReader::read(std::size_t i) const {
  const FrameEntry& e = entries_.at(i);
  ReplayFrame f;
  f.sequence = e.sequence;
  f.stamp_ns = e.stamp_ns;
  f.truth = e.truth;
  f.discontinuity = e.discontinuity;
  const std::string path = (fs::path(dir_) / e.file).string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    f.error = "frame " + std::to_string(e.sequence) + ": image file '" + path + "' is missing";
    return f;
  }
  cv::Mat img;
  try {
    img = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& ex) {
    f.error = "frame " + std::to_string(e.sequence) + ": cannot read '" + path + "': " + ex.what();
    return f;
  }
  if (img.empty()) {
    f.error = "frame " + std::to_string(e.sequence) + ": image file '" + path +
              "' is corrupt or not an image";
  } else if (img.type() != CV_8UC1) {
    f.error = "frame " + std::to_string(e.sequence) + ": image file '" + path + "' has " +
              std::to_string(img.channels()) + " channel(s) of " +
              std::to_string(8 * img.elemSize1()) + " bit, expected 8-bit mono";
  } else {
    f.image = img;
  }
  return f;
}

std::optional<vision::CameraModel> ReplayReader::calibration() const {
  const fs::path p = fs::path(dir_) / kCalibrationYaml;
  std::error_code ec;
  if (!fs::exists(p, ec)) return std::nullopt;
  return vision::loadCameraModel(p.string());
}

}  // namespace irpos::replay
