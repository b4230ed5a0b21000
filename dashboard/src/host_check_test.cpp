#include "host_check.hpp"

#include <gtest/gtest.h>

namespace irpos::dashboard {
namespace {

TEST(HostCheck, HostsOfHeaders) {
  EXPECT_EQ(hostOfAuthority("127.0.0.1:8080"), "127.0.0.1");
  EXPECT_EQ(hostOfAuthority("LocalHost"), "localhost");
  EXPECT_EQ(hostOfAuthority("[::1]:8080"), "::1");
  EXPECT_EQ(hostOfAuthority("[::1]"), "::1");
  EXPECT_FALSE(hostOfAuthority(""));
  EXPECT_FALSE(hostOfAuthority("a:b"));
  EXPECT_FALSE(hostOfAuthority("[::1]x"));
  EXPECT_FALSE(hostOfAuthority("user@evil.example"));
  EXPECT_EQ(hostOfOrigin("http://127.0.0.1:8080"), "127.0.0.1");
  EXPECT_EQ(hostOfOrigin("HTTPS://Lab.Example/"), "lab.example");
  EXPECT_FALSE(hostOfOrigin("null"));
  EXPECT_FALSE(hostOfOrigin("file://"));
  EXPECT_FALSE(hostOfOrigin("ws://127.0.0.1"));
}

TEST(HostCheck, DefaultNamesAreLocalhostAndTheBindAddress) {
  const HostAllowList list = hostAllowList("10.0.0.5", {});
  for (const char* ok : {"localhost", "127.0.0.1", "::1", "10.0.0.5"}) {
    EXPECT_TRUE(isAllowedHost(list, ok)) << ok;
  }
  for (const char* no : {"evil.example", "10.0.0.6", "localhost.evil.example", ""}) {
    EXPECT_FALSE(isAllowedHost(list, no)) << no;
  }
  const HostAllowList extra = hostAllowList("127.0.0.1", {"Lab-Pc.local"});
  EXPECT_TRUE(isAllowedHost(extra, "lab-pc.local"));
  // A wildcard bind: any address literal (a rebinding page sends a name), still no other name.
  const HostAllowList any = hostAllowList("0.0.0.0", {});
  EXPECT_TRUE(isAllowedHost(any, "192.168.1.20"));
  EXPECT_TRUE(isAllowedHost(any, "fe80::1"));
  EXPECT_FALSE(isAllowedHost(any, "evil.example"));
}

TEST(HostCheck, ProblemsNameTheHeader) {
  const HostAllowList list = hostAllowList("127.0.0.1", {});
  EXPECT_EQ(hostProblem(list, "127.0.0.1:8080", ""), "");
  EXPECT_EQ(hostProblem(list, "127.0.0.1:8080", "http://localhost:8080"), "");
  EXPECT_EQ(hostProblem(list, "", ""), "");  // no browser omits Host; curl -H 'Host:' may
  EXPECT_EQ(hostProblem(list, "evil.example", ""),
            "Host: 'evil.example' is not a name of this dashboard (add it to "
            "dashboard.allowed_hosts)");
  EXPECT_EQ(hostProblem(list, "127.0.0.1", "http://evil.example")
                .rfind("Origin: "
                       "'http://evil.example' "
                       "is another site",
                       0),
            0u);
  EXPECT_NE(hostProblem(list, "127.0.0.1", "null"), "");
}

}  // namespace
}  // namespace irpos::dashboard
