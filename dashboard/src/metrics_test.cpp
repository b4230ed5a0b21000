#include "metrics.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace irpos::dashboard {
namespace {

// The value of the sample line that starts with `series` ("name{labels}").
double value(const std::string& text, const std::string& series) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(series + " ", 0) == 0) return std::stod(line.substr(series.size() + 1));
  }
  ADD_FAILURE() << "no sample " << series << " in\n" << text;
  return -1;
}

TEST(Metrics, CountsAndHistogramInPrometheusText) {
  Metrics m;
  m.countFix(vision::FixStatus::Ok, 0.00008);
  m.countFix(vision::FixStatus::Ok, 0.0003);
  m.countFix(vision::FixStatus::NoLeds, 2.0);  // beyond the last bucket: only +Inf
  m.mjpeg_clients = 2;
  StatusFigures s;
  s.stats.frames_in = 10;
  s.stats.dropped = 4;
  const std::string text = prometheusText(m, s);
  EXPECT_EQ(value(text, "irpos_frames_in_total"), 10);
  EXPECT_EQ(value(text, "irpos_frames_dropped_total"), 4);
  EXPECT_EQ(value(text, "irpos_fixes_total{status=\"ok\"}"), 2);
  EXPECT_EQ(value(text, "irpos_fixes_total{status=\"no_leds\"}"), 1);
  EXPECT_EQ(value(text, "irpos_processing_seconds_bucket{le=\"5e-05\"}"), 0);
  EXPECT_EQ(value(text, "irpos_processing_seconds_bucket{le=\"0.0001\"}"), 1);
  EXPECT_EQ(value(text, "irpos_processing_seconds_bucket{le=\"0.0005\"}"), 2);
  EXPECT_EQ(value(text, "irpos_processing_seconds_bucket{le=\"0.5\"}"), 2);
  EXPECT_EQ(value(text, "irpos_processing_seconds_bucket{le=\"+Inf\"}"), 3);
  EXPECT_EQ(value(text, "irpos_processing_seconds_count"), 3);
  EXPECT_NEAR(value(text, "irpos_processing_seconds_sum"), 2.00038, 1e-6);
  EXPECT_EQ(value(text, "irpos_dashboard_clients{kind=\"mjpeg\"}"), 2);
  EXPECT_NE(text.find("# TYPE irpos_processing_seconds histogram"), std::string::npos);
}

TEST(Metrics, RecorderCountersAreExported) {
  StatusFigures s;
  s.stats.recorder = {true, 120, 5, 0, false};
  const std::string text = prometheusText(Metrics{}, s);
  EXPECT_EQ(value(text, "irpos_recorder_frames_written_total"), 120);
  EXPECT_EQ(value(text, "irpos_recorder_frames_dropped_total"), 5);
}

}  // namespace
}  // namespace irpos::dashboard
