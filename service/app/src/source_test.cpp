#include "irpos/app/source.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>
#include <thread>

#include "irpos/app/config.hpp"
#include "irpos/sim/scenario.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "sources_detail.hpp"

// libgphoto2's camera autodetection, as OpenCV's gphoto2 backend calls it (libopencv_videoio
// links libgphoto2): this definition in the test executable comes first in the dynamic linker's
// search, so it stands in for the library's and counts the calls. It finds no camera.
namespace {
int gphoto2_autodetect_calls = 0;
}
extern "C" int gp_camera_autodetect(void* /*list*/, void* /*context*/) {
  ++gphoto2_autodetect_calls;
  return 0;  // GP_OK with an empty list
}

namespace irpos::app {
namespace {

namespace fs = std::filesystem;

std::string openError(const std::string& uri, const SourceOptions& o = {}) {
  try {
    openSource(uri, o);
  } catch (const SourceError& e) {
    return e.what();
  }
  return "";
}

using ::irpos::testing::TempDir;

TEST(SimSource, FramesHaveIncreasingSequenceAndStamps) {
  auto src = openSource("sim:figure_eight", {});
  EXPECT_EQ(src->state(), SourceState::kStreaming);
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<Frame> prev;
  for (int i = 0; i < 10; ++i) {
    auto f = src->next();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->image.type(), CV_8UC1);
    EXPECT_EQ(f->image.cols, 752);
    EXPECT_TRUE(f->truth.has_value());
    EXPECT_EQ(f->discontinuity, i == 0);
    if (prev) {
      EXPECT_EQ(f->sequence, prev->sequence + 1);
      EXPECT_GT(f->stamp_ns, prev->stamp_ns);
    }
    prev = std::move(f);
  }
  // Paced at 60 fps: 9 frame periods (150 ms) at least; checked loosely.
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(100));
  EXPECT_EQ(src->status().frames, 10u);
}

TEST(SimSource, LoopsOrEnds) {
  SourceOptions o;
  o.realtime = false;
  o.loop = false;
  auto once = openSource("sim:occlusion", o);
  std::size_t n = 0;
  while (once->next()) ++n;
  EXPECT_EQ(once->state(), SourceState::kEnded);
  ASSERT_GT(n, 0u);

  o.loop = true;
  auto looped = openSource("sim:occlusion", o);
  std::int64_t last_stamp = -1;
  for (std::size_t i = 0; i < n + 3; ++i) {
    auto f = looped->next();
    ASSERT_TRUE(f) << i;
    EXPECT_EQ(f->sequence, i);
    EXPECT_GT(f->stamp_ns, last_stamp);
    last_stamp = f->stamp_ns;
    EXPECT_EQ(f->discontinuity, i == 0 || i == n) << i;  // start and restart
  }
  EXPECT_EQ(looped->state(), SourceState::kStreaming);
}

TEST(SimSource, DefaultScenario) {
  EXPECT_EQ(parseSourceUri("sim").target, "figure_eight");
  EXPECT_EQ(parseSourceUri("sim:").target, "figure_eight");
}

TEST(DirSource, CorruptFrameIsSkippedAndCounted) {
  const TempDir tmp;
  fs::copy(fs::path(IRPOS_TEST_DATA_DIR) / "golden", tmp.path(), fs::copy_options::recursive);
  {
    std::ofstream garbage(tmp.path() / "frame_000002.png", std::ios::trunc);
    garbage << "not a png at all";
  }
  const auto reader = replay::ReplayReader::open(tmp.path().string());
  SourceOptions o;
  o.realtime = false;
  auto src = openSource("dir:" + tmp.path().string(), o);
  std::vector<std::uint64_t> seqs;
  while (auto f = src->next()) {
    EXPECT_EQ(f->image.type(), CV_8UC1);
    EXPECT_TRUE(f->truth.has_value());
    seqs.push_back(f->sequence);
  }
  const SourceStatus s = src->status();
  EXPECT_EQ(s.state, SourceState::kEnded);
  EXPECT_EQ(s.skipped, 1u);
  EXPECT_EQ(s.frames, reader.size() - 1);
  EXPECT_NE(s.last_error.find("frame_000002.png"), std::string::npos) << s.last_error;
  ASSERT_EQ(seqs.size(), reader.size() - 1);
  EXPECT_EQ(std::count(seqs.begin(), seqs.end(), reader.entry(2).sequence), 0);
}

TEST(Sources, ErrorsNameTheUriAndTheProblem) {
  std::string e = openError("foo:bar");
  EXPECT_NE(e.find("'foo:bar'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown scheme 'foo'"), std::string::npos) << e;
  e = openError("dir:/nonexistent/replay");
  EXPECT_NE(e.find("dir:/nonexistent/replay: "), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  e = openError("v4l2:/dev/video_irpos_missing");
  EXPECT_NE(e.find("v4l2:/dev/video_irpos_missing: no such device"), std::string::npos) << e;
  e = openError("file:/nonexistent/flight.avi");
  EXPECT_NE(e.find("file:/nonexistent/flight.avi: no such file"), std::string::npos) << e;
  e = openError("sim:nope");
  EXPECT_NE(e.find("sim:nope: "), std::string::npos) << e;
  EXPECT_NE(e.find("nope"), std::string::npos) << e;
  e = openError("/dev/video0");
  EXPECT_NE(e.find("no scheme"), std::string::npos) << e;

  const TempDir tmp;
  const auto bad = (tmp.path() / "bad.avi").string();
  std::ofstream(bad) << "garbage";
  e = openError("file:" + bad);
  EXPECT_NE(e.find("cannot be opened as a video"), std::string::npos) << e;
}

TEST(Sources, ServiceSourceFromConfig) {
  ServiceConfig c;
  c.sim_loop = false;
  c.v4l2.exposure_us = 42;
  c.vision.tripod_yaw_deg = 90;
  const SourceOptions o = sourceOptions(c, vision::CameraModel::reference());
  EXPECT_FALSE(o.loop);
  EXPECT_EQ(o.exposure_us, 42);
  EXPECT_TRUE((o.world_from_tripod * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(0, 1, 0)));
  auto sim = openServiceSource("sim:roll", o);
  EXPECT_TRUE(sim->next());
  // A camera missing at start-up is an error at once, not a silent retry loop.
  EXPECT_THROW(openServiceSource("v4l2:/dev/video_irpos_missing", o), SourceError);
}

std::string fileText(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every place that lists the sources asks the table, or is checked against it here.
TEST(Sources, TableIsInTheReadmeAndHelp) {
  const std::string readme = fileText(IRPOS_README);
  const auto section = readme.find("## irpos-service");
  ASSERT_NE(section, std::string::npos);
  const std::string service = readme.substr(section, readme.find("\n## ", section + 1) - section);
  const std::string example = fileText(IRPOS_APP_EXAMPLE_YAML);
  const std::string help = sourceHelp();
  ASSERT_GE(sourceSchemes().size(), 4u);
  for (const SourceScheme& s : sourceSchemes()) {
    const std::string uri = std::string(s.name) + ":" + std::string(s.target);
    EXPECT_NE(service.find("`" + uri + "`"), std::string::npos) << uri << " not in README.md";
    EXPECT_NE(example.find("#   " + uri + " "), std::string::npos) << uri << " not in irpos.yaml";
    EXPECT_NE(help.find(uri), std::string::npos) << uri << " not in --help";
    EXPECT_NE(help.find(std::string(s.help)), std::string::npos) << s.help;
    EXPECT_EQ(findSourceScheme(s.name), &s);
    EXPECT_NE(s.open, nullptr) << s.name;
    EXPECT_NE(sourceSchemeList().find(std::string(s.name)), std::string::npos);
  }
  EXPECT_EQ(sourceSchemeList().rfind("sim, dir, file, v4l2", 0), 0U) << sourceSchemeList();
  const std::string last(sourceSchemes().back().name);
  EXPECT_TRUE(sourceSchemeList(true).ends_with(" or " + last + ":")) << sourceSchemeList(true);
  EXPECT_EQ(findSourceScheme("rtsp"), nullptr);
  // What the table says about each kind, as the service uses it.
  EXPECT_TRUE(findSourceScheme("v4l2")->live);
  EXPECT_FALSE(findSourceScheme("dir")->live);
  EXPECT_NE(findSourceScheme("dir")->calibration, nullptr);
  EXPECT_TRUE(findSourceScheme("sim")->truth);
  EXPECT_FALSE(ServiceConfig{}.drop_late_frames);
  EXPECT_FALSE(loadConfig(IRPOS_APP_EXAMPLE_YAML).drop_late_frames);
}

// sim:hall (issue #16): a scenario of several LED sets brings its own flight area, so the service
// runs it as irpos-eval does; a site map file beside it would be a second scene and is refused.
TEST(Sources, ASiteScenarioBringsItsOwnFlightArea) {
  ServiceConfig c;
  c.source = "sim:hall";
  EXPECT_TRUE(validate(c).empty());
  const sim::SiteSpec hall = *sim::scenarioSite("hall");
  c.vision.led_height_above_floor_m = 1.2;
  const std::optional<vision::SiteMap> site = applySourceSite(c);
  ASSERT_TRUE(site.has_value());
  ASSERT_EQ(site->sets.size(), hall.map.sets.size());
  EXPECT_EQ(site->sets[3].id, hall.map.sets[3].id);
  EXPECT_EQ(c.vision.volume_min_m, hall.volume_min_m);
  EXPECT_EQ(c.vision.volume_max_m, hall.volume_max_m);
  EXPECT_EQ(c.vision.max_abs_pitch_deg, hall.max_abs_pitch_deg);
  EXPECT_EQ(c.vision.led_height_above_floor_m, 0);  // the simulator draws no floor there

  SourceOptions o;
  o.realtime = false;
  const auto frame = openSource(c.source, o)->next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->image.cols, 752);
  EXPECT_TRUE(frame->truth.has_value());

  c.site = "site.yaml";
  const auto problems = validate(c);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.front().find("brings its own site map (4 LED sets)"), std::string::npos)
      << problems.front();

  ServiceConfig one;  // sim:figure_eight: the one tripod, the config as it is
  const Eigen::Vector3d volume = one.vision.volume_max_m;
  EXPECT_FALSE(applySourceSite(one).has_value());
  EXPECT_EQ(one.vision.volume_max_m, volume);
}

// gst: a camera behind a GStreamer pipeline. videotestsrc (gstreamer1.0-plugins-base, which
// install-deps.sh installs) stands in for rtspsrc or nvarguscamerasrc: mono or colour frames come
// out mono, and the pipeline's end is a lost camera (live: the service reopens it), not the end.
TEST(GstSource, APipelineGivesMonoFramesAndItsEndIsALostCamera) {
  for (const std::string format : {"GRAY8", "BGR"}) {
    const std::string uri = "gst:videotestsrc num-buffers=4 ! video/x-raw,format=" + format +
                            ",width=752,height=480 ! appsink";
    auto src = openSource(uri, {});
    std::uint64_t n = 0;
    while (auto f = src->next()) {
      EXPECT_EQ(f->image.type(), CV_8UC1) << format;
      EXPECT_EQ(f->image.size(), cv::Size(752, 480)) << format;
      EXPECT_EQ(f->sequence, n) << format;
      ++n;
    }
    EXPECT_EQ(n, 4u) << format;
    EXPECT_EQ(src->state(), SourceState::kLost) << format;
    EXPECT_NE(src->lastError().find(uri + ": no frame"), std::string::npos) << src->lastError();
  }
  EXPECT_TRUE(findSourceScheme("gst")->live);
  SourceOptions o;
  auto service_source = openServiceSource("gst:videotestsrc ! appsink", o);
  EXPECT_NE(dynamic_cast<ReconnectingSource*>(service_source.get()), nullptr);
}

// A camera whose read blocks (here a live source of one frame in 5 s, as a network camera that
// stops sending without closing) does not hold shutdown: interrupt() ends the waiting next() at
// once, with no frame, through the ReconnectingSource the service wraps it in; without it, the
// next() would wait for the next frame and return it. The source is then destroyed without
// waiting for the read.
TEST(GstSource, InterruptEndsAReadThatBlocks) {
  const std::string uri =
      "gst:videotestsrc is-live=true ! "
      "video/x-raw,format=GRAY8,width=752,height=480,framerate=1/5 ! appsink";
  SourceOptions o;
  o.stall_timeout = {};  // wait for every frame (the stall check is the next test's)
  auto src = openServiceSource(uri, o);
  ASSERT_TRUE(src->next().has_value());  // the frame after the one the open took, within 5 s
  std::atomic<bool> returned{false};
  std::optional<Frame> late;
  std::thread reader([&] {
    late = src->next();
    returned = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_FALSE(returned.load()) << "the read did not block: the test shows nothing";
  src->interrupt();
  reader.join();
  EXPECT_FALSE(late.has_value()) << "the read was not interrupted: it waited for the next frame";
  EXPECT_FALSE(src->next().has_value());
  const auto d0 = std::chrono::steady_clock::now();
  src.reset();  // a read still blocked is left to its thread, not waited for
  EXPECT_LT(std::chrono::steady_clock::now() - d0, std::chrono::seconds(3));
  // The left read ends with the next frame; the test process should not end under it.
  std::this_thread::sleep_for(std::chrono::seconds(5));
}

// A camera that stops sending without closing (here one frame in 2 s against a 0.5 s stall
// timeout) is lost, named, and the service's ReconnectingSource reopens it; with the stall
// check off (0) the read waits for the frame.
TEST(GstSource, ACameraThatStallsIsLostAndReopened) {
  const std::string uri =
      "gst:videotestsrc is-live=true ! "
      "video/x-raw,format=GRAY8,width=752,height=480,framerate=1/2 ! appsink";
  ServiceConfig c;
  c.source = uri;
  c.camera_stall_timeout_s = 0.5;
  EXPECT_TRUE(validate(c).empty());
  SourceOptions o = sourceOptions(c, vision::CameraModel::reference());
  {
    auto camera = openSource(uri, o);
    while (camera->next()) {
    }
    EXPECT_EQ(camera->state(), SourceState::kLost);
    EXPECT_NE(camera->lastError().find("no frame from the camera for 0.5 s (stalled"),
              std::string::npos)
        << camera->lastError();
    EXPECT_NE(camera->lastError().find("camera_stall_timeout_s"), std::string::npos);

    auto service_source = openServiceSource(uri, o);
    for (int i = 0; i < 4 && service_source->status().reconnects == 0; ++i) service_source->next();
    EXPECT_GE(service_source->status().reconnects, 1u) << service_source->lastError();

    o.stall_timeout = {};
    auto patient = openSource(uri, o);
    EXPECT_TRUE(patient->next().has_value()) << patient->lastError();
  }
  // The reads left to their threads end with the next frame; the process should not end first.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
}

TEST(Config, CameraStallTimeoutIsValidated) {
  ServiceConfig c;
  EXPECT_EQ(c.camera_stall_timeout_s, kDefaultCameraStallTimeoutS);
  EXPECT_EQ(loadConfig(IRPOS_APP_EXAMPLE_YAML).camera_stall_timeout_s, kDefaultCameraStallTimeoutS);
  c.camera_stall_timeout_s = 0;
  EXPECT_TRUE(validate(c).empty());
  for (double bad : {0.05, -1.0, 4000.0, std::nan("")}) {
    c.camera_stall_timeout_s = bad;
    const auto problems = validate(c);
    ASSERT_EQ(problems.size(), 1u) << bad;
    EXPECT_NE(problems.front().find("camera_stall_timeout_s"), std::string::npos)
        << problems.front();
  }
}

// What is wrong with a pipeline is said before anything opens (validate) or when it opens.
TEST(GstSource, APipelineThatCannotWorkIsNamed) {
  ServiceConfig c;
  c.source = "gst:videotestsrc ! fakesink";
  const auto problems = validate(c);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.front().find("'gst:videotestsrc ! fakesink'"), std::string::npos)
      << problems.front();
  EXPECT_NE(problems.front().find("no appsink"), std::string::npos) << problems.front();
  std::string e = openError("gst:videotestsrc ! fakesink");
  EXPECT_NE(e.find("gst:videotestsrc ! fakesink: the pipeline has no appsink"), std::string::npos)
      << e;
  e = openError("gst:irpos_no_such_element ! appsink");
  EXPECT_NE(e.find("gst:irpos_no_such_element ! appsink: the GStreamer pipeline does not start"),
            std::string::npos)
      << e;
}

// Only a live source is wrapped for reconnecting; the others are what the opener made.
TEST(Sources, OnlyLiveSourcesReconnect) {
  SourceOptions o;
  o.realtime = false;
  auto sim = openServiceSource("sim:roll", o);
  EXPECT_EQ(dynamic_cast<ReconnectingSource*>(sim.get()), nullptr);
  sim->interrupt();  // a source with nothing to wake: harmless
  EXPECT_TRUE(sim->next());
}

// Writes a 5-frame 64x48 colour MJPG clip whose frames differ; false when OpenCV cannot.
bool writeClip(const std::string& path) {
  cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 60, {64, 48}, true);
  if (!w.isOpened()) return false;
  for (int i = 0; i < 5; ++i) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 40, 0, 0)));
  return true;
}

TEST(FileSource, VideoIsReadAsMono) {
  const TempDir tmp;
  const auto path = (tmp.path() / "clip.avi").string();
  if (!writeClip(path)) GTEST_SKIP() << "OpenCV cannot write MJPG AVI here";
  SourceOptions o;
  o.realtime = false;
  auto src = openSource("file:" + path, o);
  std::uint64_t n = 0;
  while (auto f = src->next()) {
    EXPECT_EQ(f->image.type(), CV_8UC1);
    EXPECT_EQ(f->image.cols, 64);
    EXPECT_EQ(f->sequence, n);
    ++n;
  }
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(src->state(), SourceState::kEnded);
}

// A camera's reads run on the source's own reader thread (so that interrupt() can end one that
// blocks): here a clip read as a camera (live), the reader's hand-over is what TSan checks
// (scripts/sanitize.sh runs this suite). Every frame comes, in order; the end is a lost camera;
// after interrupt() no read is made.
TEST(LiveCapture, ReadsComeFromTheReaderThreadInOrder) {
  const TempDir tmp;
  const auto path = (tmp.path() / "clip.avi").string();
  if (!writeClip(path)) GTEST_SKIP() << "OpenCV cannot write MJPG AVI here";
  auto camera = detail::captureSource("clip", cv::VideoCapture(path, cv::CAP_FFMPEG), true, false);
  std::uint64_t n = 0;
  std::int64_t last_stamp = 0;
  while (auto f = camera->next()) {
    EXPECT_EQ(f->image.type(), CV_8UC1);
    EXPECT_EQ(f->sequence, n);
    EXPECT_GE(f->stamp_ns, last_stamp);
    last_stamp = f->stamp_ns;
    ++n;
  }
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(camera->state(), SourceState::kLost);
  EXPECT_NE(camera->lastError().find("clip: no frame from the camera"), std::string::npos)
      << camera->lastError();

  auto interrupted =
      detail::captureSource("clip", cv::VideoCapture(path, cv::CAP_FFMPEG), true, false);
  std::thread other([&] { interrupted->interrupt(); });
  other.join();
  EXPECT_FALSE(interrupted->next().has_value());
  EXPECT_NE(interrupted->lastError().find("interrupted"), std::string::npos)
      << interrupted->lastError();
}

// A file that no file reader takes is refused without asking a camera driver: OpenCV's catch-all
// would hand the name to gphoto2, which autodetects USB cameras (port plugins, a bus
// enumeration, and what libusb hands it leaked) for a file that is no camera.
TEST(FileSource, AFileThatIsNoVideoAsksNoCameraDriver) {
  const TempDir tmp;
  const auto bad = (tmp.path() / "bad.avi").string();
  std::ofstream(bad) << "garbage";
  const int before = gphoto2_autodetect_calls;
  EXPECT_NE(openError("file:" + bad).find("cannot be opened as a video"), std::string::npos);
  EXPECT_EQ(gphoto2_autodetect_calls, before);
}

TEST(FileSource, BackendsAreFileReadersWithFfmpegFirst) {
  using detail::fileBackends;
  // OpenCV 4.6's list on Debian 12, in its order.
  const std::vector<cv::VideoCaptureAPIs> debian{
      cv::CAP_FFMPEG, cv::CAP_GSTREAMER,    cv::CAP_INTEL_MFX, cv::CAP_V4L2,
      cv::CAP_IMAGES, cv::CAP_OPENCV_MJPEG, cv::CAP_GPHOTO2};
  EXPECT_EQ(fileBackends(debian),
            (std::vector<cv::VideoCaptureAPIs>{cv::CAP_FFMPEG, cv::CAP_GSTREAMER, cv::CAP_INTEL_MFX,
                                               cv::CAP_IMAGES, cv::CAP_OPENCV_MJPEG}));
  EXPECT_EQ(fileBackends({cv::CAP_GSTREAMER, cv::CAP_FFMPEG}),
            (std::vector<cv::VideoCaptureAPIs>{cv::CAP_FFMPEG, cv::CAP_GSTREAMER}));
  EXPECT_EQ(fileBackends({cv::CAP_GSTREAMER, cv::CAP_V4L2}),
            (std::vector<cv::VideoCaptureAPIs>{cv::CAP_GSTREAMER}));
  EXPECT_TRUE(fileBackends({}).empty());
}

TEST(V4l2Source, OpensARealCamera) {
  std::string device;
  for (int i = 0; i < 64 && device.empty(); ++i) {
    const std::string d = "/dev/video" + std::to_string(i);
    if (fs::exists(d)) device = d;
  }
  if (device.empty()) GTEST_SKIP() << "no /dev/video* device on this machine";
  std::unique_ptr<FrameSource> src;
  try {
    src = openSource("v4l2:" + device, {});
  } catch (const SourceError& e) {
    GTEST_SKIP() << device << " exists but cannot be opened: " << e.what();
  }
  auto f = src->next();
  ASSERT_TRUE(f) << src->lastError();
  EXPECT_EQ(f->image.type(), CV_8UC1);
}

// Gives `frames` frames, then fails like an unplugged camera (or ends).
class FakeSource final : public FrameSource {
 public:
  FakeSource(int frames, SourceState after) : FrameSource("fake:"), left_(frames), after_(after) {
    setState(SourceState::kStreaming);
  }
  std::optional<Frame> next() override {
    if (left_ == 0) {
      setState(after_, after_ == SourceState::kLost ? std::optional<std::string>("unplugged")
                                                    : std::nullopt);
      return std::nullopt;
    }
    --left_;
    Frame f;
    f.image = cv::Mat(2, 2, CV_8UC1, cv::Scalar(0));
    f.sequence = sequence_++;
    return f;
  }

 private:
  int left_;
  SourceState after_;
  std::uint64_t sequence_ = 0;
};

TEST(ReconnectingSource, ReopensAfterLossAndFailedOpens) {
  int opens = 0;
  ReconnectingSource src(
      "fake:",
      [&]() -> std::unique_ptr<FrameSource> {
        ++opens;
        if (opens == 2) throw SourceError("fake: device busy");
        return std::make_unique<FakeSource>(2, SourceState::kLost);
      },
      common::Backoff{std::chrono::milliseconds(1), std::chrono::milliseconds(4)});
  EXPECT_EQ(src.state(), SourceState::kOpening);
  std::vector<Frame> frames;
  std::vector<SourceState> states;
  for (int i = 0; i < 50 && frames.size() < 4; ++i) {
    if (auto f = src.next()) frames.push_back(std::move(*f));
    states.push_back(src.state());
  }
  ASSERT_EQ(frames.size(), 4u);
  // open -> 2 frames -> lost -> open fails (busy) -> open -> 2 frames.
  EXPECT_EQ(opens, 3);
  EXPECT_EQ(src.status().reconnects, 1u);
  EXPECT_EQ(src.status().frames, 4u);
  EXPECT_FALSE(frames[1].discontinuity);
  EXPECT_TRUE(frames[2].discontinuity);
  EXPECT_NE(std::find(states.begin(), states.end(), SourceState::kLost), states.end());
  EXPECT_EQ(src.state(), SourceState::kStreaming);
  EXPECT_FALSE(src.next());  // lost again
  EXPECT_EQ(src.state(), SourceState::kLost);
  EXPECT_EQ(src.lastError(), "unplugged");
}

TEST(ReconnectingSource, EndsWithTheSource) {
  ReconnectingSource src("fake:",
                         [] { return std::make_unique<FakeSource>(1, SourceState::kEnded); });
  EXPECT_TRUE(src.next());
  EXPECT_FALSE(src.next());
  EXPECT_EQ(src.state(), SourceState::kEnded);
  EXPECT_FALSE(src.next());
}

TEST(ReconnectingSource, InterruptWakesABackoffWait) {
  ReconnectingSource src(
      "fake:", []() -> std::unique_ptr<FrameSource> { throw SourceError("fake: gone"); },
      common::Backoff{std::chrono::hours(1), std::chrono::hours(1)});
  EXPECT_FALSE(src.next());  // first attempt fails at once, the next waits an hour
  EXPECT_EQ(src.state(), SourceState::kLost);
  EXPECT_EQ(src.lastError(), "fake: gone");
  std::thread t([&] { EXPECT_FALSE(src.next()); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  src.interrupt();
  t.join();  // returns, instead of waiting out the hour
}

}  // namespace
}  // namespace irpos::app
