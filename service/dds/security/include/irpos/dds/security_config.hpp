// The `dds.security` section both binaries' config files have (irpos-service, irpos-can-bridge):
// four keys read into security::Settings, and each binary's default enclave.
#pragma once

#include <string>
#include <string_view>

#include "irpos/dds/security.hpp"
#include "irpos/yaml/table.hpp"

namespace irpos::dds::security {

// The table of `dds.security`: enable (bool), keystore, enclave (strings), strategy
// ("Enforce" / "Permissive"; anything else is an error naming the key). A key left out stays
// unset, so the ROS_SECURITY_* variable decides (planSecurity: config first, then environment).
yaml::Table settingsTable(Settings& settings, yaml::Errors& errors);

// The enclave a binary uses when neither dds.security.enclave nor ROS_SECURITY_ENCLAVE names
// one, matching `irpos-keystore create-enclave` in docs/security.md: "/irpos/<vehicle>/<role>",
// or "/irpos/<role>" without a vehicle (role: "service", "bridge").
std::string defaultEnclave(std::string_view vehicle, std::string_view role);

}  // namespace irpos::dds::security
