// ServicePublisher's configuration checks and XML profiles (creates participants: integration).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "irpos/dds/publisher.hpp"

namespace irpos::dds {
namespace {

// Loopback only, in a domain of this process (see loopback_test.cpp).
PublisherConfig testConfig() {
  PublisherConfig c;
  c.participant.domain_id = 1 + static_cast<std::uint32_t>(getpid()) % 200;
  c.vehicle = "p" + std::to_string(getpid());
  c.participant.udp_only = true;
  c.participant.initial_peers = {"127.0.0.1"};
  return c;
}

TEST(PublisherConfig, RejectsBadValuesWithReasons) {
  auto fails = [](auto edit, const std::string& what) {
    PublisherConfig c = testConfig();
    edit(c);
    try {
      ServicePublisher pub(c);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  fails([](PublisherConfig& c) { c.participant.domain_id = 233; }, "domain id 233");
  fails([](PublisherConfig& c) { c.ns = "bad name"; }, "'bad name'");
  fails([](PublisherConfig& c) { c.vehicle = "/v1"; }, "'/v1'");
  fails([](PublisherConfig& c) { c.participant.initial_peers = {"localhost:7400"}; },
        "'localhost:7400'");
  fails([](PublisherConfig& c) { c.participant.interface_whitelist = {"lo"}; }, "interface 'lo'");
  fails([](PublisherConfig& c) { c.fix_liveliness_lease_s = 0; }, "liveliness lease");
  fails([](PublisherConfig& c) { c.participant.xml_profiles_file = "/nonexistent.xml"; },
        "/nonexistent.xml");
}

TEST(PublisherConfig, LoadsXmlProfiles) {
  const std::string path = "/tmp/irpos_dds_profiles_" + std::to_string(getpid()) + ".xml";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?><profiles xmlns=\"http://www.eprosima.com/"
      "XMLSchemas/fastRTPS_Profiles\"><participant profile_name=\"p\" is_default_profile="
      "\"true\"><rtps><name>from_xml</name></rtps></participant></profiles>\n",
      f);
  std::fclose(f);
  PublisherConfig c = testConfig();
  c.participant.xml_profiles_file = path;
  EXPECT_NO_THROW(ServicePublisher pub(c));
  std::remove(path.c_str());
}

}  // namespace
}  // namespace irpos::dds
