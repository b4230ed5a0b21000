// The table of irpos-service's outputs besides DDS (sinks.hpp): one row per output.
#include "sinks.hpp"

#include <array>

namespace irpos::service {

std::span<const SinkRow> sinkRows() {
  static const std::array rows{
      detail::dashboardRow(),  // the browser page, /ws, /stream.mjpg, /foxglove
      detail::recordRow(),     // --record: a replay folder
      detail::mcapRow(),       // --record-mcap: an MCAP file for Foxglove
  };
  return rows;
}

std::vector<std::unique_ptr<OpenedSink>> openSinks(const SinkContext& context) {
  std::vector<std::unique_ptr<OpenedSink>> opened;
  for (const SinkRow& row : sinkRows()) {
    if (row.wanted(context.config)) opened.push_back(row.open(context));
  }
  return opened;
}

}  // namespace irpos::service
