// The `dds` section every irpos binary that joins the DDS domain reads (irpos-service,
// irpos-can-bridge, irpos-mavlink): the same keys, defaults, flags and checks, written once. A
// binary with keys of its own in the section (the service's frame_id) adds its rows to
// ddsSettingsRows() and its checks to validateDdsSettings().
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "irpos/dds/security.hpp"
#include "irpos/yaml/table.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace irpos::dds {

struct DdsSettings {
  int domain_id = 0;         // DDS domain, 0..common::kMaxDdsDomainId (ROS_DOMAIN_ID)
  std::string ns = "irpos";  // YAML `namespace`: first topic name component (a ROS name)
  std::string vehicle;       // vehicle name, second topic name component; empty: none
  bool udp_only = false;     // UDPv4 transport only (no shared memory)
  std::string xml_profiles;  // Fast DDS XML profiles file; empty: built-in QoS
  // dds.security.*: DDS Security (docs/security.md); unset keys: ROS_SECURITY_* decide.
  security::Settings security;
};

// The rows of the `dds` table: domain_id, namespace, vehicle, udp_only, xml_profiles, security.
yaml::Table ddsSettingsRows(DdsSettings& settings, yaml::Errors& errors);

// The flags that override the section; unset fields leave the config as it is.
struct DdsOverrides {
  std::optional<int> domain_id;             // --domain-id
  std::optional<std::string> ns;            // --namespace
  std::optional<std::string> vehicle;       // --vehicle
  std::optional<bool> udp_only;             // --udp-only
  std::optional<std::string> xml_profiles;  // --xml-profiles
};
void applyDdsOverrides(DdsSettings& settings, const DdsOverrides& overrides);
// --domain-id, --namespace, --vehicle, --udp-only, --xml-profiles, each naming its key.
void addDdsOptions(CLI::App& app, DdsOverrides& overrides);

// Every problem of the section, each starting with its full key ("dds.domain_id: 300 is out of
// range 0..232"); empty when usable. The XML profiles file must be a regular file of sane size
// (Fast DDS reads it itself, without a limit).
std::vector<std::string> validateDdsSettings(const DdsSettings& settings);

}  // namespace irpos::dds
