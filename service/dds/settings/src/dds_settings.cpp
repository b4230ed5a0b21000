#include "irpos/dds/dds_settings.hpp"

#include <CLI/CLI.hpp>

#include "irpos/common/dds_domain.hpp"
#include "irpos/common/excerpt.hpp"
#include "irpos/common/input_file.hpp"
#include "irpos/common/ros_name.hpp"
#include "irpos/dds/security_config.hpp"

namespace irpos::dds {

yaml::Table ddsSettingsRows(DdsSettings& s, yaml::Errors& errors) {
  using yaml::scalar;
  return {{"domain_id", scalar(s.domain_id, errors)},
          {"namespace", scalar(s.ns, errors)},
          {"vehicle", scalar(s.vehicle, errors)},
          {"udp_only", scalar(s.udp_only, errors)},
          {"xml_profiles", scalar(s.xml_profiles, errors)},
          {"security", yaml::section(security::settingsTable(s.security, errors), errors)}};
}

void applyDdsOverrides(DdsSettings& s, const DdsOverrides& o) {
  const auto set = [](auto& field, const auto& value) {
    if (value) field = *value;
  };
  set(s.domain_id, o.domain_id);
  set(s.ns, o.ns);
  set(s.vehicle, o.vehicle);
  set(s.udp_only, o.udp_only);
  set(s.xml_profiles, o.xml_profiles);
}

void addDdsOptions(CLI::App& app, DdsOverrides& o) {
  app.add_option("--domain-id", o.domain_id,
                 "DDS domain, 0.." + std::to_string(common::kMaxDdsDomainId) + " (dds.domain_id)");
  app.add_option("--namespace", o.ns, "topic namespace (dds.namespace)");
  app.add_option("--vehicle", o.vehicle, "vehicle name in the topic names (dds.vehicle)");
  app.add_flag_callback(
      "--udp-only", [&o] { o.udp_only = true; }, "UDPv4 transport only (dds.udp_only)");
  app.add_option("--xml-profiles", o.xml_profiles, "Fast DDS XML profiles file (dds.xml_profiles)");
}

std::vector<std::string> validateDdsSettings(const DdsSettings& s) {
  std::vector<std::string> e;
  const int max_domain = static_cast<int>(common::kMaxDdsDomainId);
  if (s.domain_id < 0 || s.domain_id > max_domain) {
    e.push_back("dds.domain_id: " + std::to_string(s.domain_id) + " is out of range 0.." +
                std::to_string(max_domain));
  }
  if (!common::isValidRosName(s.ns)) e.push_back(common::rosNameError("dds.namespace:", s.ns));
  if (!s.vehicle.empty() && !common::isValidRosName(s.vehicle)) {
    e.push_back(common::rosNameError("dds.vehicle:", s.vehicle));
  }
  if (!s.xml_profiles.empty()) {
    if (const auto why = common::inputFileProblem(s.xml_profiles, common::kMaxConfigBytes)) {
      e.push_back("dds.xml_profiles: " + common::quoteValue(s.xml_profiles) + " " + *why);
    }
  }
  return e;
}

}  // namespace irpos::dds
