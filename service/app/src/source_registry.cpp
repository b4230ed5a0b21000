// The table of source kinds and what is built on it: URI parsing with its messages, openSource,
// openServiceSource, the help texts. Every row comes from its own file (sources_detail.hpp).
#include <array>

#include "sources_detail.hpp"

namespace irpos::app {
namespace {

// One row per kind of source, in the order help texts list them.
std::span<const SourceScheme> table() {
  static const std::array rows{
      detail::simScheme(),  detail::dirScheme(), detail::fileScheme(),
      detail::v4l2Scheme(), detail::gstScheme(),
  };
  return rows;
}

}  // namespace

const char* toString(SourceState state) {
  switch (state) {
    case SourceState::kOpening:
      return "opening";
    case SourceState::kStreaming:
      return "streaming";
    case SourceState::kLost:
      return "lost";
    case SourceState::kEnded:
      return "ended";
  }
  return "unknown";
}

std::span<const SourceScheme> sourceSchemes() {
  return table();
}

const SourceScheme* findSourceScheme(std::string_view name) {
  for (const SourceScheme& s : table()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string sourceSchemeList(bool with_colons) {
  std::string out;
  const auto rows = sourceSchemes();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i > 0) out += with_colons && i + 1 == rows.size() ? " or " : ", ";
    out += rows[i].name;
    if (with_colons) out += ':';
  }
  return out;
}

std::string sourceHelp() {
  std::string out;
  for (const SourceScheme& s : table()) {
    std::string uri = std::string(s.name) + ":" + std::string(s.target);
    uri.resize(std::max<std::size_t>(uri.size() + 1, 17), ' ');
    out += "  " + uri + std::string(s.help) + "\n";
  }
  return out;
}

SourceUri parseSourceUri(const std::string& uri) {
  const auto colon = uri.find(':');
  const std::string scheme = uri.substr(0, colon);
  const SourceScheme* kind = findSourceScheme(scheme);
  if (colon == std::string::npos && (kind == nullptr || kind->default_target.empty())) {
    throw SourceError("source '" + uri + "' has no scheme (expected " + sourceSchemeList(true) +
                      ")");
  }
  if (kind == nullptr) {
    throw SourceError("source '" + uri + "' has unknown scheme '" + scheme +
                      "' (known: " + sourceSchemeList() + ")");
  }
  SourceUri u{scheme, colon == std::string::npos ? "" : uri.substr(colon + 1), kind};
  if (u.target.empty()) {
    if (kind->default_target.empty()) {
      throw SourceError("source '" + uri + "' names no " + u.scheme);
    }
    u.target = kind->default_target;
  }
  return u;
}

std::unique_ptr<FrameSource> openSource(const std::string& uri, const SourceOptions& options) {
  const SourceUri u = parseSourceUri(uri);
  return u.kind->open(uri, u.target, options);
}

std::unique_ptr<FrameSource> openServiceSource(const std::string& uri,
                                               const SourceOptions& options) {
  std::unique_ptr<FrameSource> first = openSource(uri, options);
  if (!parseSourceUri(uri).kind->live) return first;
  return std::make_unique<ReconnectingSource>(
      uri, [uri, options] { return openSource(uri, options); }, common::Backoff{},
      std::move(first));
}

}  // namespace irpos::app
