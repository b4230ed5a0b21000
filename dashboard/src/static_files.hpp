// Request targets and the static files of the page: splitting path and query, percent-decoding,
// refusing anything that could leave the web root, and MIME types.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace irpos::dashboard {

// "/a/b?x=1" -> path "/a/b" (still encoded), query "x=1".
struct Target {
  std::string_view path;
  std::string_view query;
};
Target splitTarget(std::string_view target);

// %XX and (for queries) '+' decoded; nullopt for a malformed escape.
std::optional<std::string> percentDecode(std::string_view s, bool plus_is_space = false);

// The decoded value of `name` in a query string ("a=1&token=x"); nullopt if absent or malformed.
std::optional<std::string> queryParam(std::string_view query, std::string_view name);

// An encoded request path -> a path relative to the web root, or nullopt when it is refused:
// not starting with '/', malformed escapes, encoded '/' or '\' (%2f, %5c), NUL or control
// characters, a backslash, empty segments ("//etc"), or a segment starting with '.' (so ".",
// "..", "%2e%2e" and dotfiles). A trailing '/' (and "/") means index.html in that folder.
std::optional<std::filesystem::path> sanitizePath(std::string_view encoded_path);

// Content-Type for a file name by its extension; application/octet-stream if unknown.
std::string_view mimeType(std::string_view file_name);

class StaticFiles {
 public:
  // `root` must be a folder; throws std::runtime_error naming it otherwise.
  explicit StaticFiles(const std::filesystem::path& root);

  enum class Status { kOk, kBadPath, kNotFound };
  struct Lookup {
    Status status = Status::kNotFound;
    std::filesystem::path file;  // the regular file to send (kOk)
  };
  // sanitizePath, then the file inside the root; a path that resolves (through a symlink)
  // outside the root is kNotFound.
  Lookup find(std::string_view encoded_path) const;

  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;  // canonical
};

}  // namespace irpos::dashboard
