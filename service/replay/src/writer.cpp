#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "irpos/replay/replay.hpp"

namespace irpos::replay {

namespace fs = std::filesystem;

namespace {
constexpr int kPngCompression = 3;  // zlib level: noise barely compresses, keep writing fast
}

ReplayWriter::ReplayWriter(const std::string& dir, Mode mode) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) throw ReplayError("cannot create replay folder '" + dir + "'");
  const fs::path csv = fs::path(dir) / kFramesCsv;
  const bool append = mode == Mode::kAppend && fs::exists(csv, ec);
  if (append) {
    const ReplayReader existing = ReplayReader::open(dir);  // validates what we append to
    rows_ = existing.size();
    if (rows_ > 0) {
      last_sequence_ = existing.entry(rows_ - 1).sequence;
      last_stamp_ = existing.entry(rows_ - 1).stamp_ns;
    }
  }
  csv_.open(csv, append ? std::ios::app : std::ios::trunc);
  if (!csv_) throw ReplayError("cannot write '" + csv.string() + "'");
  if (!append) csv_ << kFramesHeader << '\n' << std::flush;
}

void ReplayWriter::writeCalibration(const vision::CameraModel& camera) const {
  vision::saveCameraModel(camera, (fs::path(dir_) / kCalibrationYaml).string());
}

FrameEntry ReplayWriter::write(const cv::Mat& image, std::uint64_t sequence, std::int64_t stamp_ns,
                               const std::optional<FrameTruth>& truth) {
  if (image.empty() || image.type() != CV_8UC1) {
    throw std::invalid_argument("replay frames must be non-empty CV_8UC1 images");
  }
  FrameEntry e{sequence, stamp_ns, frameFileName(rows_), truth};
  const std::string path = (fs::path(dir_) / e.file).string();
  bool written = false;
  try {
    written = cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, kPngCompression});
  } catch (const cv::Exception& ex) {
    throw ReplayError("cannot write '" + path + "': " + ex.what());
  }
  if (!written) throw ReplayError("cannot write '" + path + "'");
  // One flushed row per frame: an interrupted recording is still a valid replay.
  csv_ << formatFramesRow(e) << '\n' << std::flush;
  if (!csv_) throw ReplayError("cannot write '" + (fs::path(dir_) / kFramesCsv).string() + "'");
  ++rows_;
  last_sequence_ = sequence;
  last_stamp_ = stamp_ns;
  return e;
}

}  // namespace irpos::replay
