// Configs made to hurt: a folder or a device named as the config, several YAML documents, 100 000
// unknown keys, values of megabytes, a profiles path that is no file, a calibration of another
// size than the replay's frames. Each is refused with one precise, short message.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "irpos/app/config.hpp"

namespace irpos::app {
namespace {

namespace fs = std::filesystem;

std::string loadError(const std::string& path) {
  try {
    (void)loadConfig(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string parseError(const std::string& yaml) {
  try {
    (void)parseConfig(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::size_t lines(const std::string& s) {
  std::istringstream in(s);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(ConfigHostile, AFolderOrADeviceIsNotAConfig) {
  const std::string dir = fs::temp_directory_path().string();
  EXPECT_EQ(loadError(dir), dir + ": cannot read the config file: is a folder, not a file");
  EXPECT_EQ(loadError("/dev/zero"),
            "/dev/zero: cannot read the config file: is a character device, not a regular file");
  EXPECT_EQ(loadError("/nonexistent/irpos.yaml"),
            "/nonexistent/irpos.yaml: cannot read the config file: does not exist");
}

TEST(ConfigHostile, SecondYamlDocumentIsAnError) {
  EXPECT_EQ(parseError("source: sim:roll\n---\nsource: sim:bad\n"),
            "test.yaml: has 2 YAML documents (separated by '---'); a config is one document");
  EXPECT_EQ(parseError("---\nsource: sim:roll\n"), "");  // one document, marked
  EXPECT_EQ(parseError(""), "");                         // none: every default
}

// yaml-cpp 0.7's LoadAll looped for ever on a stray ',' (fuzz_service_config timeout, issue 17):
// now a syntax error at its place.
TEST(ConfigHostile, StrayCommaIsASyntaxErrorNotAHang) {
  EXPECT_EQ(parseError("source: sim:roll\n---\n,\n"),
            "test.yaml: yaml-cpp: error at line 3, column 1: unexpected ',' (not valid YAML here)");
}

TEST(ConfigHostile, ManyUnknownKeysAreCounted) {
  std::string yaml;
  for (int i = 0; i < 100000; ++i) yaml += "k" + std::to_string(i) + ": 1\n";
  const std::string e = parseError(yaml);
  EXPECT_EQ(lines(e), 21u) << e.substr(0, 2000);
  EXPECT_EQ(e.rfind("test.yaml: k0: unknown key", 0), 0u) << e.substr(0, 200);
  EXPECT_NE(e.find("test.yaml: ... and 99980 more problems"), std::string::npos);
}

TEST(ConfigHostile, MegabyteValuesAreCut) {
  const std::string huge(10 << 20, 'x');
  const std::string wrong_type = parseError("status_period_s: " + huge + "\n");
  EXPECT_LT(wrong_type.size(), 300u);
  EXPECT_NE(wrong_type.find("status_period_s: expected a number, got 'xxxx"), std::string::npos);
  EXPECT_NE(wrong_type.find("...' (10485760 bytes)"), std::string::npos) << wrong_type;
  EXPECT_LT(parseError(huge + ": 1\n").size(), 400u);  // a key of 10 MB

  ServiceConfig c;
  c.dds.vehicle = "1" + huge;
  c.source = huge;
  const auto problems = validate(c);
  ASSERT_EQ(problems.size(), 2u);
  for (const auto& p : problems) EXPECT_LT(p.size(), 500u) << p.substr(0, 500);
  EXPECT_NE(problems[1].find("dds.vehicle: '1xxx"), std::string::npos)
      << problems[1].substr(0, 300);
}

TEST(ConfigHostile, XmlProfilesMustBeARegularFile) {
  ServiceConfig c;
  c.dds.xml_profiles = fs::temp_directory_path().string();
  ASSERT_EQ(validate(c).size(), 1u);
  EXPECT_EQ(validate(c)[0],
            "dds.xml_profiles: '" + c.dds.xml_profiles + "' is a folder, not a file");
  c.dds.xml_profiles = "/dev/zero";
  EXPECT_EQ(validate(c).at(0),
            "dds.xml_profiles: '/dev/zero' is a character device, not a regular file");
}

TEST(ConfigHostile, CalibrationOfAnotherSizeThanTheFramesIsNamedOnce) {
  const fs::path cal = fs::temp_directory_path() / ("irpos_cal_640_" + std::to_string(getpid()));
  vision::CameraModel other = vision::CameraModel::reference();
  other.width_px = 640;
  vision::saveCameraModel(other, cal.string());
  ServiceConfig c;
  c.source = std::string("dir:") + IRPOS_TEST_DATA_DIR + "/golden";
  c.calibration = cal.string();
  try {
    (void)resolveCamera(c);
    ADD_FAILURE() << "no error";
  } catch (const vision::CalibrationError& e) {
    EXPECT_EQ(std::string(e.what()),
              "the frames of replay folder '" + std::string(IRPOS_TEST_DATA_DIR) +
                  "/golden' are 752x480 px but calibration '" + cal.string() +
                  "' is for 640x480 px: every frame would be BAD_INPUT");
  }
  fs::remove(cal);
}

}  // namespace
}  // namespace irpos::app
