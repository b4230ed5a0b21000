// participantConfig(): a binary's `dds` settings onto its participant (pure, no DDS entity).
#include <gtest/gtest.h>

#include "irpos/dds/participant.hpp"

namespace irpos::dds {
namespace {

TEST(ParticipantConfigFromSettings, CarriesTheSettingsAndNamesTheVehicle) {
  DdsSettings s;
  s.domain_id = 17;
  s.udp_only = true;
  s.xml_profiles = "/etc/irpos/profiles.xml";
  security::Plan plan;
  plan.enclave = "/irpos/mav2/bridge";
  ParticipantConfig c = participantConfig(s, plan, "irpos_can_bridge");
  EXPECT_EQ(c.domain_id, 17u);
  EXPECT_TRUE(c.udp_only);
  EXPECT_EQ(c.xml_profiles_file, "/etc/irpos/profiles.xml");
  EXPECT_EQ(c.security.enclave, "/irpos/mav2/bridge");
  EXPECT_EQ(c.name, "irpos_can_bridge");
  EXPECT_TRUE(c.interface_whitelist.empty());  // not a config key: the profile decides
  s.vehicle = "mav2";
  EXPECT_EQ(participantConfig(s, plan, "irpos").name, "irpos_mav2");
}

}  // namespace
}  // namespace irpos::dds
