// The FixSink of irpos-service: fixes and status onto the DDS topics of dds::ServicePublisher.
#pragma once

#include <string>

#include "irpos/dds/publisher.hpp"
#include "irpos/runtime/service.hpp"

namespace irpos::runtime {

class DdsSink final : public FixSink {
 public:
  // Borrows the publisher, which must outlive the sink.
  DdsSink(dds::ServicePublisher& publisher, std::string version)
      : publisher_(publisher), version_(std::move(version)) {}

  void publish(const ProcessedFrame& frame) override;
  void publishStatus(const StatusReport& report) override;

 private:
  dds::ServicePublisher& publisher_;
  std::string version_;
};

// The status message fields from a report.
dds::ServiceStatus toServiceStatus(const StatusReport& report, const std::string& version);

}  // namespace irpos::runtime
