// DNS rebinding and cross-site requests (issue #12): a web page the operator opens elsewhere
// can make the browser talk to the dashboard under the page's own host name (DNS rebinding:
// evil.example resolving to 127.0.0.1) or open a WebSocket to it from its own origin. Both are
// refused by name: the Host header must be one of the dashboard's names, and an Origin header,
// when a browser sends one, must name one of them too. Pure functions, for request_check.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace irpos::dashboard {

// The names a request may use, lower case: "localhost", "127.0.0.1", "::1", the bind address,
// and `extra` (dashboard.allowed_hosts). Bound to a wildcard (0.0.0.0, ::), any IP address
// literal is accepted too (a rebinding page always sends a DNS name, never an address).
struct HostAllowList {
  std::vector<std::string> names;  // exact names, lower case, IPv6 without brackets
  bool any_ip_literal = false;     // any IPv4 or IPv6 address literal
};
HostAllowList hostAllowList(std::string_view bind_address, const std::vector<std::string>& extra);

// The host of a Host header value ("name", "name:port", "[v6]:port"), lower case, brackets
// removed; nullopt when it is not of that form.
std::optional<std::string> hostOfAuthority(std::string_view authority);
// The host of an Origin header value ("http://name:port"); nullopt for "null" or another form.
std::optional<std::string> hostOfOrigin(std::string_view origin);

bool isAllowedHost(const HostAllowList& list, std::string_view host);

// "" when the request's Host and Origin (either may be absent: "" here) pass, else why not
// (for the 403 body; names the header and value).
std::string hostProblem(const HostAllowList& list, std::string_view host_header,
                        std::string_view origin_header);

}  // namespace irpos::dashboard
