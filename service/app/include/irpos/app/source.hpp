// The kinds of frame source, in one table: sim:<scenario>, dir:<replay folder>, file:<video>,
// v4l2:/dev/videoN. Every place that depends on the kind (URI parsing and its messages, validate,
// the camera of a replay, reconnecting, back-pressure, the dashboard's simulator flag, --help,
// the README) asks the table instead of comparing scheme names. Adding a source: one file
// (src/<name>_source.cpp defining its SourceScheme) and one row in src/source_registry.cpp
// (DEVELOPERS.md, "Where to change what").
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "irpos/app/frame_source.hpp"
#include "irpos/app/reconnecting_source.hpp"
#include "irpos/vision/camera_model.hpp"
#include "irpos/vision/geometry.hpp"
#include "irpos/vision/site.hpp"

namespace irpos::app {

// Manual camera controls (v4l2:); also the defaults of the config's v4l2 section.
inline constexpr int kDefaultExposureUs = 100;  // the paper's very short manual exposure, us
inline constexpr int kDefaultGain = 0;          // analogue gain, device units
// A camera that gives no frame for this long is lost, seconds: well above a network camera's
// first frame after connecting (a key frame, 1-3 s), far below a watcher's patience.
inline constexpr double kDefaultCameraStallTimeoutS = 5.0;

// What the openers need; sourceOptions() (config.hpp) fills it from the service configuration.
struct SourceOptions {
  bool loop = true;                      // sim: restart the scenario at its end
  bool realtime = true;                  // non-live sources paced at their frame rate (off: as
                                         // fast as read)
  int exposure_us = kDefaultExposureUs;  // v4l2: manual exposure, microseconds
  int gain = kDefaultGain;               // v4l2: manual gain, device units
  // v4l2, gst: a camera that gives no frame for this long is lost (and reopened by the service):
  // a network camera that stops sending without closing the stream. 0: wait for ever.
  std::chrono::nanoseconds stall_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(kDefaultCameraStallTimeoutS));
  vision::CameraModel camera = vision::CameraModel::reference();  // sim: rendering camera
  vision::LedLayout leds;                                         // sim: LED layout
  vision::Pose world_from_tripod;                                 // sim: tripod pose
  std::uint64_t seed = 1;                                         // sim: noise seed
};

// The flight area a source's frames come from when the source defines it (a simulator scenario
// of several LED sets): what a site map, the flight volume and the level-flight bounds would
// otherwise have to say, so that the pipeline expects the frames' scene.
struct SourceSite {
  vision::SiteMap map;                                     // the LED sets, world frame
  Eigen::Vector3d volume_min_m = Eigen::Vector3d::Zero();  // flight volume, world frame, metres
  Eigen::Vector3d volume_max_m = Eigen::Vector3d::Zero();
  double max_abs_roll_deg = 90;         // level-flight prior: camera roll bound, degrees
  double max_abs_pitch_deg = 90;        // and pitch bound, degrees
  double led_height_above_floor_m = 0;  // LEDs above a reflecting floor, metres (0: no floor)
};

// One kind of source: a row of the table.
struct SourceScheme {
  std::string_view name;            // the URI scheme, before the ':', e.g. "dir"
  std::string_view target;          // what follows the ':', for help texts, e.g. "<folder>"
  std::string_view help;            // one line for --help, irpos.yaml and the README
  std::string_view default_target;  // used for "name" or "name:" alone; empty: target required
  // Frames come at the world's pace, whether or not anyone takes them (a camera): the service
  // keeps the latest frame and drops older ones, and reopens the source when it is lost. Not
  // live (files, the simulator): the source waits for the vision thread, nothing is dropped.
  bool live = false;
  bool truth = false;  // every frame carries ground truth (the simulator)
  // Opens `target`; throws SourceError naming `uri` and the problem.
  std::unique_ptr<FrameSource> (*open)(const std::string& uri, const std::string& target,
                                       const SourceOptions& options) = nullptr;
  // A check of the target before anything opens (validate()): every problem, without the key
  // (validate() adds "source: '<uri>' "); empty: usable. nullptr: the open will tell.
  std::vector<std::string> (*check)(const std::string& target) = nullptr;
  // The camera calibration the target carries (a replay folder's calibration.yaml), or nullopt;
  // throws what the reading throws. nullptr: this kind carries none.
  std::optional<vision::CameraModel> (*calibration)(const std::string& target) = nullptr;
  // Why `camera` (described as `camera_name` in the message) cannot be the camera of the
  // target's frames — another image size, so every frame would be BAD_INPUT — naming both
  // sizes; nullopt if they agree. nullptr: the frame size is known only once frames come.
  std::optional<std::string> (*frame_size_problem)(const std::string& target,
                                                   const vision::CameraModel& camera,
                                                   const std::string& camera_name) = nullptr;
  // The flight area the target defines (SourceSite), or nullopt. nullptr: this kind defines none
  // (the configured site map, or the one tripod, is the scene).
  std::optional<SourceSite> (*site)(const std::string& target) = nullptr;
};

// Every kind of source, in the order help texts list them.
std::span<const SourceScheme> sourceSchemes();
// The row for `name`, or nullptr.
const SourceScheme* findSourceScheme(std::string_view name);
// "sim, dir, file, v4l2" (separator ", ") or "sim:, dir:, file: or v4l2:" (withColons).
std::string sourceSchemeList(bool with_colons = false);
// One line per scheme, "  dir:<folder>  replay folder ...", for --help.
std::string sourceHelp();

// "scheme:target" split at the first ':'; throws SourceError for a missing scheme or target, or
// an unknown scheme. A scheme with a default target may stand alone ("sim" is sim:figure_eight).
struct SourceUri {
  std::string scheme;
  std::string target;
  const SourceScheme* kind = nullptr;  // its row of the table, never nullptr once parsed
};
SourceUri parseSourceUri(const std::string& uri);

// Opens any URI of the table. Throws SourceError naming the URI and the problem (unknown scheme
// or scenario, missing folder or device, ...).
std::unique_ptr<FrameSource> openSource(const std::string& uri, const SourceOptions& options);

// openSource, and for a live source wrapped in a ReconnectingSource with the default backoff. The
// first open happens here, so a wrong URI or missing device at start-up still throws SourceError.
std::unique_ptr<FrameSource> openServiceSource(const std::string& uri,
                                               const SourceOptions& options);

}  // namespace irpos::app
