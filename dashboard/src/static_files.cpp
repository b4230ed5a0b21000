#include "static_files.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <stdexcept>
#include <utility>

namespace irpos::dashboard {
namespace {

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool iequalsPrefix(std::string_view s, std::size_t at, std::string_view what) {
  if (s.size() - at < what.size()) return false;
  for (std::size_t i = 0; i < what.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(s[at + i])) != what[i]) return false;
  }
  return true;
}

}  // namespace

Target splitTarget(std::string_view target) {
  const auto q = target.find('?');
  if (q == std::string_view::npos) return {target, {}};
  return {target.substr(0, q), target.substr(q + 1)};
}

std::optional<std::string> percentDecode(std::string_view s, bool plus_is_space) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%') {
      if (i + 2 >= s.size()) return std::nullopt;
      const int hi = hexValue(s[i + 1]);
      const int lo = hexValue(s[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      out.push_back(static_cast<char>(hi * 16 + lo));
      i += 2;
    } else if (plus_is_space && s[i] == '+') {
      out.push_back(' ');
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

std::optional<std::string> queryParam(std::string_view query, std::string_view name) {
  while (!query.empty()) {
    const auto amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
    const auto eq = pair.find('=');
    const auto key = percentDecode(pair.substr(0, eq), true);
    if (!key || *key != name) continue;
    if (eq == std::string_view::npos) return std::string{};
    return percentDecode(pair.substr(eq + 1), true);
  }
  return std::nullopt;
}

std::optional<std::filesystem::path> sanitizePath(std::string_view encoded) {
  if (encoded.empty() || encoded.front() != '/') return std::nullopt;
  for (std::size_t i = 0; i < encoded.size(); ++i) {
    // Encoded separators would hide a segment boundary from the checks below.
    if (encoded[i] == '%' &&
        (iequalsPrefix(encoded, i + 1, "2f") || iequalsPrefix(encoded, i + 1, "5c"))) {
      return std::nullopt;
    }
  }
  const auto decoded = percentDecode(encoded);
  if (!decoded) return std::nullopt;
  const bool folder = decoded->back() == '/';
  std::filesystem::path rel;
  std::string_view rest = std::string_view(*decoded).substr(1);
  while (!rest.empty()) {
    const auto slash = rest.find('/');
    const std::string_view segment = rest.substr(0, slash);
    rest = slash == std::string_view::npos ? std::string_view{} : rest.substr(slash + 1);
    if (segment.empty() || segment.front() == '.') return std::nullopt;
    for (const char c : segment) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f || c == '\\' || c == ':') {
        return std::nullopt;
      }
    }
    rel /= std::string(segment);
  }
  if (folder) rel /= "index.html";
  return rel;
}

std::string_view mimeType(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 16> kTypes{{
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".txt", "text/plain; charset=utf-8"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".ico", "image/vnd.microsoft.icon"},
      {".woff2", "font/woff2"},
      {".wasm", "application/wasm"},
  }};
  const auto dot = name.rfind('.');
  if (dot == std::string_view::npos) return "application/octet-stream";
  std::string ext(name.substr(dot));
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const auto& [e, type] : kTypes) {
    if (e == ext) return type;
  }
  return "application/octet-stream";
}

StaticFiles::StaticFiles(const std::filesystem::path& root) {
  std::error_code ec;
  if (!std::filesystem::is_directory(root, ec)) {
    throw std::runtime_error("web root '" + root.string() + "' is not a folder");
  }
  root_ = std::filesystem::canonical(root, ec);
  if (ec) throw std::runtime_error("web root '" + root.string() + "': " + ec.message());
}

StaticFiles::Lookup StaticFiles::find(std::string_view encoded_path) const {
  const auto rel = sanitizePath(encoded_path);
  if (!rel) return {Status::kBadPath, {}};
  std::error_code ec;
  auto file = std::filesystem::canonical(root_ / (rel->empty() ? "index.html" : *rel), ec);
  if (ec) return {Status::kNotFound, {}};
  if (std::filesystem::is_directory(file, ec)) {
    file = std::filesystem::canonical(file / "index.html", ec);
    if (ec) return {Status::kNotFound, {}};
  }
  // Inside the root after resolving symlinks, and a regular file.
  const auto mismatch = std::mismatch(root_.begin(), root_.end(), file.begin(), file.end());
  if (mismatch.first != root_.end() || !std::filesystem::is_regular_file(file, ec)) {
    return {Status::kNotFound, {}};
  }
  return {Status::kOk, file};
}

}  // namespace irpos::dashboard
