#include "irpos/dds/security_config.hpp"

#include <type_traits>

namespace irpos::dds::security {

namespace {

// A string or bool into an optional: set only when the key has a value (an empty string
// counts as unset, as an empty ROS_SECURITY_* variable does).
template <class T>
yaml::Handler optional(std::optional<T>& out, yaml::Errors& errors) {
  return [&out, &errors](const YAML::Node& n, const std::string& key) {
    T value{};
    const std::size_t before = errors.size();
    yaml::scalar(value, errors)(n, key);
    if (errors.size() != before) return;
    if constexpr (std::is_same_v<T, std::string>) {
      if (value.empty()) return;
    }
    out = std::move(value);
  };
}

yaml::Handler strategy(std::optional<Strategy>& out, yaml::Errors& errors) {
  return [&out, &errors](const YAML::Node& n, const std::string& key) {
    const std::string text = n.IsScalar() ? n.Scalar() : "";
    if (text == "Enforce") {
      out = Strategy::Enforce;
    } else if (text == "Permissive") {
      out = Strategy::Permissive;
    } else {
      errors.push_back(key + ": expected Enforce or Permissive, got " + yaml::describe(n));
    }
  };
}

}  // namespace

yaml::Table settingsTable(Settings& s, yaml::Errors& errors) {
  return {{"enable", optional(s.enable, errors)},
          {"keystore", optional(s.keystore, errors)},
          {"enclave", optional(s.enclave, errors)},
          {"strategy", strategy(s.strategy, errors)}};
}

std::string defaultEnclave(std::string_view vehicle, std::string_view role) {
  std::string e = "/irpos/";
  if (!vehicle.empty()) e.append(vehicle).append("/");
  return e.append(role);
}

}  // namespace irpos::dds::security
