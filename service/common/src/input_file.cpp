#include "irpos/common/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>

#include "irpos/common/excerpt.hpp"

namespace irpos::common {
namespace {

constexpr std::size_t kMaxPathChars = 4096;  // PATH_MAX: a path is shown whole

// Closes the descriptor on every path out.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

std::string openProblem(int err) {
  if (err == ENOENT) return "does not exist";
  if (err == ENOTDIR) return "does not exist (a part of the path is not a folder)";
  return std::string("cannot be opened: ") + std::strerror(err);
}

// Why `st` is not a regular file within the limit; empty if it is.
std::string statProblem(const struct stat& st, std::size_t max_bytes) {
  const auto kind = st.st_mode & S_IFMT;
  if (kind == S_IFDIR) return "is a folder, not a file";
  if (kind == S_IFCHR) return "is a character device, not a regular file";
  if (kind == S_IFBLK) return "is a block device, not a regular file";
  if (kind == S_IFIFO) return "is a pipe (FIFO), not a regular file";
  if (kind == S_IFSOCK) return "is a socket, not a regular file";
  if (kind != S_IFREG) return "is not a regular file";
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    return "is " + sizeText(static_cast<std::size_t>(st.st_size)) + ", more than the limit of " +
           sizeText(max_bytes);
  }
  return {};
}

// At most `want` bytes of `path`, which must be a regular file of at most `max_bytes`.
std::string readChecked(const std::string& path, std::size_t max_bytes, std::size_t want) {
  // stat() first, so a device is never even opened (opening some has side effects).
  if (auto why = inputFileProblem(path, max_bytes)) throw InputFileError(path, *why);
  // O_NONBLOCK: should the path have become a FIFO since, opening it does not wait for a writer.
  const Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY));
  if (fd.get() < 0) throw InputFileError(path, openProblem(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    throw InputFileError(path, std::string("cannot be examined: ") + std::strerror(errno));
  }
  // Again on what was opened: the path may have been replaced in between.
  if (const std::string why = statProblem(st, max_bytes); !why.empty()) {
    throw InputFileError(path, why);
  }
  std::string text;
  text.reserve(std::min(want, static_cast<std::size_t>(st.st_size)));
  char buf[1 << 16];
  while (text.size() < want) {
    const ssize_t n = ::read(fd.get(), buf, std::min(sizeof buf, want - text.size()));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputFileError(path, std::string("cannot be read: ") + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  if (text.size() > max_bytes) {
    throw InputFileError(path, "is more than the limit of " + sizeText(max_bytes));
  }
  return text;
}

}  // namespace

InputFileError::InputFileError(const std::string& path, const std::string& reason)
    : std::runtime_error(quoteValue(path, kMaxPathChars) + ": " + reason), reason_(reason) {}

std::string sizeText(std::size_t bytes) {
  if (bytes < 1024) return std::to_string(bytes) + " B";
  const char* units[] = {"KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes) / 1024;
  std::size_t u = 0;
  while (v >= 1024 && u + 1 < std::size(units)) {
    v /= 1024;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %s", v, units[u]);
  return buf;
}

std::string readInputFile(const std::string& path, std::size_t max_bytes) {
  // One byte more than allowed is asked for, to notice a file that grew or reports no size.
  return readChecked(path, max_bytes, max_bytes == SIZE_MAX ? max_bytes : max_bytes + 1);
}

std::string readInputFileHead(const std::string& path, std::size_t max_bytes,
                              std::size_t head_bytes) {
  return readChecked(path, max_bytes, std::min(head_bytes, max_bytes));
}

std::optional<std::string> inputFileProblem(const std::string& path, std::size_t max_bytes) {
  if (path.empty()) return "is an empty path";
  if (path.find('\0') != std::string::npos) return "has a NUL byte in its name";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return openProblem(errno);
  if (std::string why = statProblem(st, max_bytes); !why.empty()) return why;
  if (::access(path.c_str(), R_OK) != 0) return openProblem(errno);
  return std::nullopt;
}

}  // namespace irpos::common
