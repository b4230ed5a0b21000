// The CLI flags of irpos-service that override the config file, on a CLI11 app.
#pragma once

#include "irpos/app/config.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace irpos::app {

// Adds -c/--config (path into `config_path`) and one flag per Overrides field, e.g.
// --source, --calibration, --no-loop, --exposure-us, --gain, --domain-id, --namespace,
// --vehicle, --frame-id, --udp-only, --xml-profiles, --status-period, --no-tracking, --record,
// --record-mcap, --no-dashboard, --dashboard-{address,port,token,web-root,max-fps}.
void addConfigOptions(CLI::App& app, std::string& config_path, Overrides& overrides);

}  // namespace irpos::app
