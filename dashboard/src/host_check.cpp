#include "host_check.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>

namespace irpos::dashboard {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool isIpLiteral(const std::string& host) {
  in6_addr buf{};
  return inet_pton(AF_INET, host.c_str(), &buf) == 1 ||
         inet_pton(AF_INET6, host.c_str(), &buf) == 1;
}

bool isPort(std::string_view s) {
  return !s.empty() && s.size() <= 5 &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

// A value quoted for a message, cut when long, control characters as '?'.
std::string quoted(std::string_view v) {
  std::string s(v.substr(0, 80));
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return "'" + s + (v.size() > 80 ? "...'" : "'");
}

}  // namespace

HostAllowList hostAllowList(std::string_view bind_address, const std::vector<std::string>& extra) {
  HostAllowList list;
  list.names = {"localhost", "127.0.0.1", "::1"};
  const std::string bind = lower(bind_address);
  if (bind == "0.0.0.0" || bind == "::") {
    list.any_ip_literal = true;
  } else if (!bind.empty()) {
    list.names.push_back(bind);
  }
  for (const std::string& e : extra) list.names.push_back(lower(e));
  return list;
}

std::optional<std::string> hostOfAuthority(std::string_view a) {
  if (a.empty()) return std::nullopt;
  if (a.front() == '[') {
    const auto close = a.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    const std::string_view rest = a.substr(close + 1);
    if (!rest.empty() && !(rest.front() == ':' && isPort(rest.substr(1)))) return std::nullopt;
    return lower(a.substr(1, close - 1));
  }
  const auto colon = a.rfind(':');
  std::string_view host = a;
  if (colon != std::string_view::npos) {
    if (!isPort(a.substr(colon + 1))) return std::nullopt;
    host = a.substr(0, colon);
  }
  if (host.empty() || host.find_first_of(":/@ \t") != std::string_view::npos) return std::nullopt;
  return lower(host);
}

std::optional<std::string> hostOfOrigin(std::string_view origin) {
  for (const std::string_view scheme : {"http://", "https://"}) {
    if (origin.size() > scheme.size() && lower(origin.substr(0, scheme.size())) == scheme) {
      std::string_view rest = origin.substr(scheme.size());
      if (!rest.empty() && rest.back() == '/') rest.remove_suffix(1);
      return hostOfAuthority(rest);
    }
  }
  return std::nullopt;
}

bool isAllowedHost(const HostAllowList& list, std::string_view host) {
  const std::string h = lower(host);
  if (list.any_ip_literal && isIpLiteral(h)) return true;
  return std::find(list.names.begin(), list.names.end(), h) != list.names.end();
}

std::string hostProblem(const HostAllowList& list, std::string_view host_header,
                        std::string_view origin_header) {
  if (!host_header.empty()) {
    const auto host = hostOfAuthority(host_header);
    if (!host || !isAllowedHost(list, *host)) {
      return "Host: " + quoted(host_header) +
             " is not a name of this dashboard (add it to dashboard.allowed_hosts)";
    }
  }
  if (!origin_header.empty()) {
    const auto host = hostOfOrigin(origin_header);
    if (!host || !isAllowedHost(list, *host)) {
      return "Origin: " + quoted(origin_header) +
             " is another site (cross-origin requests are refused; names of this dashboard: "
             "dashboard.allowed_hosts)";
    }
  }
  return "";
}

}  // namespace irpos::dashboard
