// The service's threads: capture -> latest-frame slot -> vision -> sink, plus a status tick.
//   capture thread: source.next() -> FrameSlot::put (latest wins; a frame not taken yet is
//                   dropped and counted, never queued)
//   vision thread (run()): FrameSlot::take -> Pipeline::process -> sink.publish
//   status thread:  every status period -> sink.publishStatus
// The sink is an interface so that the threads are tested without DDS; irpos-service plugs in
// the DDS publisher.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "irpos/app/frame_slot.hpp"
#include "irpos/app/source.hpp"
#include "irpos/app/stats.hpp"
#include "irpos/vision/pipeline.hpp"

namespace irpos::runtime {

// What the status topic carries.
struct StatusReport {
  app::StatsSnapshot stats;   // rates, drops, processing percentiles, uptime
  app::SourceStatus source;   // camera state, last error, frames, skipped, reconnects
};

class FixSink {
 public:
  virtual ~FixSink() = default;
  // Every processed frame's fix, valid or not. system_stamp_ns: the capture time on the system
  // clock (the fix's own stamp is the source's clock). Called from the vision thread only.
  virtual void publish(const vision::Fix& fix, std::int64_t system_stamp_ns) = 0;
  // Called from the status thread only.
  virtual void publishStatus(const StatusReport& report) = 0;
};

struct ServiceOptions {
  std::chrono::nanoseconds status_period{std::chrono::seconds(1)};  // status tick
};

class Service {
 public:
  // Takes the source; borrows the sink, which must outlive the Service.
  Service(const vision::VisionConfig& vision, std::unique_ptr<app::FrameSource> source,
          FixSink& sink, ServiceOptions options = {});
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // Runs until stop() or until a finite source has ended and its last frame is published.
  void run();
  // From any thread (e.g. the signal thread): run() returns after the frame in hand is published.
  void stop();

  StatusReport status() const;

 private:
  void capture();
  void statusTick();

  vision::Pipeline pipeline_;
  std::unique_ptr<app::FrameSource> source_;
  FixSink& sink_;
  ServiceOptions options_;
  app::FrameSlot slot_;
  app::Stats stats_;
  std::atomic<bool> stopping_{false};
};

}  // namespace irpos::runtime
