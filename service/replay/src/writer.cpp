#include <cerrno>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <utility>

#include "irpos/replay/replay.hpp"

namespace irpos::replay {

namespace fs = std::filesystem;

namespace {

constexpr int kPngCompression = 3;  // zlib level: noise barely compresses, keep writing fast

[[noreturn]] void failErrno(const std::string& what, const std::string& path, int err) {
  throw ReplayError("cannot " + what + " '" + path + "': " + std::strerror(err));
}

}  // namespace

AppendFile::AppendFile(const std::string& path, bool truncate) : path_(path) {
  file_ = std::fopen(path.c_str(), truncate ? "w" : "a");
  if (file_ == nullptr) failErrno("open", path, errno);
}

AppendFile::~AppendFile() {
  if (file_ != nullptr) std::fclose(file_);
}

AppendFile::AppendFile(AppendFile&& other) noexcept
    : path_(std::move(other.path_)), file_(std::exchange(other.file_, nullptr)) {}

AppendFile& AppendFile::operator=(AppendFile&& other) noexcept {
  if (this != &other) {
    if (file_ != nullptr) std::fclose(file_);
    path_ = std::move(other.path_);
    file_ = std::exchange(other.file_, nullptr);
  }
  return *this;
}

void AppendFile::writeLine(const std::string& line) {
  if (file_ == nullptr) throw ReplayError("cannot write '" + path_ + "': not open");
  errno = 0;
  // fflush hands the line to the kernel, where a full disk shows (tmpfs, ext4 without delalloc).
  if (std::fputs(line.c_str(), file_) < 0 || std::fputc('\n', file_) == EOF ||
      std::fflush(file_) != 0) {
    const int err = errno != 0 ? errno : EIO;
    std::clearerr(file_);
    failErrno("write", path_, err);
  }
}

void writeWholeFile(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) failErrno("create", path, errno);
  errno = 0;
  const bool written =
      std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() && std::fflush(f) == 0;
  int err = errno != 0 ? errno : EIO;
  const bool closed = std::fclose(f) == 0;
  if (written && !closed) err = errno != 0 ? errno : EIO;
  if (!written || !closed) {
    // No half-written frame that a replay would report as corrupt; only a regular file, never
    // a device or anything else the path may name.
    std::error_code ec;
    if (fs::is_regular_file(fs::symlink_status(path, ec))) fs::remove(path, ec);
    failErrno("write", path, err);
  }
}

ReplayWriter::ReplayWriter(const std::string& dir, Mode mode) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) {
    throw ReplayError("cannot create replay folder '" + dir +
                      "': " + (ec ? ec.message() : "exists and is not a folder"));
  }
  const fs::path csv = fs::path(dir) / kFramesCsv;
  const bool append = mode == Mode::kAppend && fs::exists(csv, ec);
  if (append) {
    const ReplayReader existing = ReplayReader::open(dir);  // validates what we append to
    rows_ = existing.size();
    if (rows_ > 0) {
      last_sequence_ = existing.entry(rows_ - 1).sequence;
      last_stamp_ = existing.entry(rows_ - 1).stamp_ns;
    }
    // Keep the file's own format: rows must match its header.
    std::FILE* f = std::fopen(csv.c_str(), "r");
    char head[256] = {};
    if (f != nullptr) {
      if (std::fgets(head, sizeof head, f) == nullptr) head[0] = '\0';
      std::fclose(f);
    }
    std::string first(head);
    while (!first.empty() && (first.back() == '\n' || first.back() == '\r')) first.pop_back();
    if (first.rfind("\xEF\xBB\xBF", 0) == 0) first.erase(0, 3);
    v1_ = first == kFramesHeaderV1;
  }
  csv_ = AppendFile(csv.string(), !append);
  if (!append) csv_.writeLine(kFramesHeader);
}

void ReplayWriter::writeCalibration(const vision::CameraModel& camera) const {
  vision::saveCameraModel(camera, (fs::path(dir_) / kCalibrationYaml).string());
}

FrameEntry ReplayWriter::write(const cv::Mat& image, std::uint64_t sequence, std::int64_t stamp_ns,
                               const std::optional<FrameTruth>& truth, bool discontinuity) {
  if (image.empty() || image.type() != CV_8UC1) {
    throw std::invalid_argument("replay frames must be non-empty CV_8UC1 images");
  }
  FrameEntry e{sequence, stamp_ns, frameFileName(rows_), truth, discontinuity};
  const std::string path = (fs::path(dir_) / e.file).string();
  // Encoded in memory and written here, so that a full disk is reported with its reason
  // (cv::imwrite only says false).
  std::vector<unsigned char> png;
  try {
    if (!cv::imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, kPngCompression})) {
      throw ReplayError("cannot encode '" + path + "' as PNG");
    }
  } catch (const cv::Exception& ex) {
    throw ReplayError("cannot encode '" + path + "' as PNG: " + ex.what());
  }
  writeWholeFile(path, png);
  // One flushed row per frame: an interrupted recording is still a valid replay.
  csv_.writeLine(formatFramesRow(e, v1_));
  ++rows_;
  last_sequence_ = sequence;
  last_stamp_ = stamp_ns;
  return e;
}

}  // namespace irpos::replay
