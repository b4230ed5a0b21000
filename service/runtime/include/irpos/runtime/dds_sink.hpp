// The FixSink of irpos-service: fixes and status onto the DDS topics of dds::ServicePublisher,
// and the vehicle body's estimate (body::BodyEstimator, run here on the vision thread) onto its
// body topics.
#pragma once

#include <string>

#include "irpos/body/estimator.hpp"
#include "irpos/dds/publisher.hpp"
#include "irpos/runtime/service.hpp"

namespace irpos::runtime {

class DdsSink final : public FixSink {
 public:
  // Borrows the publisher, which must outlive the sink.
  DdsSink(dds::ServicePublisher& publisher, std::string version,
          const body::EstimatorParams& body = {})
      : publisher_(publisher), version_(std::move(version)), body_(body) {}

  void publish(const ProcessedFrame& frame) override;
  void publishStatus(const StatusReport& report) override;

 private:
  dds::ServicePublisher& publisher_;
  std::string version_;
  body::BodyEstimator body_;  // vision thread only (publish)
};

// The body topics' settings from the config (vehicle.body_frame_id, odometry.*, px4.*).
dds::BodyOutputs bodyOutputs(const app::ServiceConfig& config);

// The status message fields from a report.
dds::ServiceStatus toServiceStatus(const StatusReport& report, const std::string& version);

}  // namespace irpos::runtime
