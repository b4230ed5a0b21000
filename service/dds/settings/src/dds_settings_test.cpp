#include "irpos/dds/dds_settings.hpp"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

namespace irpos::dds {
namespace {

std::string read(const std::string& text, DdsSettings& s) {
  yaml::Errors errors;
  const yaml::Table top{{"dds", yaml::section(ddsSettingsRows(s, errors), errors)}};
  return yaml::readDocument(text, "test.yaml", top, errors);
}

bool mentions(const std::vector<std::string>& problems, const std::string& text) {
  for (const std::string& p : problems) {
    if (p.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(DdsSettings, EveryKeyIsRead) {
  DdsSettings s;
  EXPECT_EQ(read("dds:\n  domain_id: 7\n  namespace: loc/ir\n  vehicle: mav2\n  udp_only: true\n"
                 "  xml_profiles: /etc/p.xml\n  security:\n    enable: true\n",
                 s),
            "");
  EXPECT_EQ(s.domain_id, 7);
  EXPECT_EQ(s.ns, "loc/ir");
  EXPECT_EQ(s.vehicle, "mav2");
  EXPECT_TRUE(s.udp_only);
  EXPECT_EQ(s.xml_profiles, "/etc/p.xml");
  EXPECT_EQ(s.security.enable, std::optional<bool>(true));
}

TEST(DdsSettings, AWronglyTypedValueAndAnUnknownKeyAreNamed) {
  DdsSettings s;
  const std::string e = read("dds:\n  domain_id: abc\n  domian: 3\n", s);
  EXPECT_NE(e.find("dds.domain_id: expected an integer, got 'abc'"), std::string::npos) << e;
  EXPECT_NE(e.find("dds.domian"), std::string::npos) << e;
}

TEST(DdsSettings, FlagsOverrideOnlyWhatTheyName) {
  CLI::App app;
  DdsOverrides o;
  addDdsOptions(app, o);
  const char* argv[] = {"x", "--domain-id", "42", "--udp-only", "--namespace", "a/b"};
  app.parse(6, argv);
  DdsSettings s;
  s.vehicle = "kept";
  applyDdsOverrides(s, o);
  EXPECT_EQ(s.domain_id, 42);
  EXPECT_TRUE(s.udp_only);
  EXPECT_EQ(s.ns, "a/b");
  EXPECT_EQ(s.vehicle, "kept");
  EXPECT_EQ(s.xml_profiles, "");
}

TEST(DdsSettings, EveryProblemIsNamedWithItsKey) {
  DdsSettings s;
  EXPECT_TRUE(validateDdsSettings(s).empty());
  s.domain_id = 300;
  s.ns = "loc//ir";
  s.vehicle = "9lives";
  s.xml_profiles = "/nonexistent/profiles.xml";
  const std::vector<std::string> e = validateDdsSettings(s);
  EXPECT_EQ(e.size(), 4u);
  EXPECT_TRUE(mentions(e, "dds.domain_id: 300 is out of range 0..232"));
  EXPECT_TRUE(mentions(e, "dds.namespace:"));
  EXPECT_TRUE(mentions(e, "dds.vehicle:"));
  EXPECT_TRUE(mentions(e, "dds.xml_profiles: '/nonexistent/profiles.xml'"));
  s = DdsSettings{};
  s.domain_id = -1;
  EXPECT_TRUE(mentions(validateDdsSettings(s), "dds.domain_id: -1 is out of range"));
  s.domain_id = 0;
  s.xml_profiles = "/dev/zero";  // a special file: Fast DDS would read it until memory runs out
  EXPECT_TRUE(mentions(validateDdsSettings(s), "dds.xml_profiles: '/dev/zero'"));
}

}  // namespace
}  // namespace irpos::dds
