#include "irpos/runtime/dds_sink.hpp"

namespace irpos::runtime {

dds::ServiceStatus toServiceStatus(const StatusReport& r, const std::string& version) {
  dds::ServiceStatus s;
  s.frames_in_hz = static_cast<float>(r.stats.fps_in);
  s.frames_out_hz = static_cast<float>(r.stats.fps_out);
  s.frames_dropped = r.stats.dropped + r.source.skipped;
  s.camera_state = app::toString(r.source.state);
  s.last_error = r.source.last_error;
  s.processing_p50_us = static_cast<float>(r.stats.processing_p50_ms * 1e3);
  s.processing_p90_us = static_cast<float>(r.stats.processing_p90_ms * 1e3);
  s.processing_p99_us = static_cast<float>(r.stats.processing_p99_ms * 1e3);
  s.uptime_s = r.stats.uptime_s;
  s.version = version;
  s.recorder_frames_written = r.stats.recorder.written;
  s.recorder_frames_dropped = r.stats.recorder.dropped;
  s.attitude_samples = r.attitude.samples;
  s.attitude_rejected = r.attitude.rejected;
  s.attitude_frames = r.attitude.frames;
  return s;
}

void DdsSink::publish(const ProcessedFrame& frame) {
  publisher_.publish(frame.fix, frame.system_stamp_ns);
  publisher_.publishBody(body_.update(frame.fix, frame.discontinuity), frame.system_stamp_ns);
}

dds::BodyOutputs bodyOutputs(const app::ServiceConfig& c) {
  dds::BodyOutputs b;
  b.body_frame_id = c.vehicle.body_frame_id;
  b.odom = c.odometry.enable;
  b.tf = c.odometry.tf;
  b.px4 = c.px4.enable;
  b.px4_ns = c.px4.ns;
  b.px4_frame = c.px4.pose_frame == "ned" ? dds::Px4PoseFrame::Ned : dds::Px4PoseFrame::Frd;
  return b;
}

void DdsSink::publishStatus(const StatusReport& report) {
  publisher_.publishStatus(toServiceStatus(report, version_));
}

}  // namespace irpos::runtime
