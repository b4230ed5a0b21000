// Reading files that come from outside (configs, calibrations, replay indexes and frames): only
// regular files, only up to a size limit, so `-c /dev/zero`, a FIFO or a folder named where a
// file belongs is refused at once with a message saying what the path is, instead of being read
// until memory runs out or being taken for an empty file.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

namespace irpos::common {

// Size limits of the files irpos reads, bytes (README.md, "Limits on input files").
inline constexpr std::size_t kMaxConfigBytes = 1u << 20;       // service/bridge YAML, DDS XML
inline constexpr std::size_t kMaxCalibrationBytes = 1u << 20;  // calibration YAML/JSON/XML
inline constexpr std::size_t kMaxIndexBytes = 512u << 20;      // frames.csv, fixes.csv
inline constexpr std::size_t kMaxFrameBytes = 64u << 20;       // one replay frame (PNG)

// A file that cannot be used: what() is "'path': reason" (control characters of the path shown
// as \xNN), reason() the part after the path
// ("is a folder, not a file", "is a character device, not a regular file", "is 2.0 GiB, more
// than the limit of 1.0 MiB", "does not exist", "cannot be read: Permission denied").
class InputFileError : public std::runtime_error {
 public:
  InputFileError(const std::string& path, const std::string& reason);
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;  // why, without the path
};

// The whole content of `path`, which must be (or link to) a regular file of at most `max_bytes`.
// Never blocks on a FIFO and never reads more than max_bytes + 1 bytes, whatever st_size says
// (a file in /proc reports 0, a growing file grows). Throws InputFileError.
std::string readInputFile(const std::string& path, std::size_t max_bytes);

// The first `head_bytes` of such a file (fewer if it is shorter), e.g. an image header; the file
// must still be within `max_bytes`. Throws InputFileError.
std::string readInputFileHead(const std::string& path, std::size_t max_bytes,
                              std::size_t head_bytes);

// What readInputFile would refuse `path` for, without reading it (for files other code reads,
// e.g. Fast DDS's XML profiles); nullopt if it is a regular file within the limit.
std::optional<std::string> inputFileProblem(const std::string& path, std::size_t max_bytes);

// "512 B", "1.0 MiB", "2.0 GiB": a size for messages.
std::string sizeText(std::size_t bytes);

}  // namespace irpos::common
