#include "irpos/runtime/photometry_store.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "irpos/runtime/service.hpp"

namespace irpos::runtime {
namespace {

namespace fs = std::filesystem;

// A folder of this test, removed at the end.
struct ScratchDir {
  ScratchDir() {
    std::string templ = (fs::temp_directory_path() / "irpos_photometry_XXXXXX").string();
    path = mkdtemp(templ.data());
  }
  ~ScratchDir() { fs::remove_all(path); }
  fs::path path;
};

// A ready model: radius 40 px / range^0.7 over 1-8 m, a little scatter.
vision::PhotometricModel learnedModel() {
  vision::PhotometricModel m;
  for (int i = 0; i < 400; ++i) {
    const double range = 1.0 + 7.0 * (i % 97) / 96.0;
    const double cos = 0.8 + 0.2 * ((i * 7) % 11) / 10.0;
    m.add({range, cos, 40.0 * std::pow(range, -0.7) * (1.0 + 0.01 * ((i % 5) - 2))});
    // Its blobs' shape: discs of 3-13 px stretched along the columns as they grow.
    const double r = 3.0 + 10.0 * (i % 13) / 12.0;
    m.addShape({r, {r * r / 4, r * r / 4 * (1.0 + 0.05 * r), 0.01 * ((i % 3) - 1)}});
  }
  return m;
}

void write(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

TEST(PhotometryStore, SavedAndLoadedModelPredictsTheSame) {
  ScratchDir dir;
  const vision::PhotometricModel model = learnedModel();
  const fs::path file = dir.path / "photometry.json";
  ASSERT_EQ(savePhotometry(model, file), "");
  EXPECT_FALSE(fs::exists(dir.path / "photometry.json.tmp"));
  const PhotometryLoad load = loadPhotometry(file);
  ASSERT_TRUE(load.model) << load.error;
  EXPECT_EQ(load.error, "");
  EXPECT_EQ(load.model->fixes(), model.fixes());
  const vision::PhotometricParams params;
  EXPECT_TRUE(load.model->ready(params));
  for (const double range : {1.0, 2.5, 4.0, 7.9}) {
    EXPECT_EQ(load.model->predictRadiusPx(range, 0.9), model.predictRadiusPx(range, 0.9));
    EXPECT_EQ(load.model->sigmaLn(range, params), model.sigmaLn(range, params));
  }
  // The learned shape too.
  for (const double radius : {3.0, 6.5, 12.0}) {
    const auto loaded = load.model->predictShape(radius, params);
    const auto saved = model.predictShape(radius, params);
    ASSERT_TRUE(loaded && saved);
    EXPECT_EQ(loaded->anisotropy, saved->anisotropy);
    EXPECT_EQ(loaded->sigma, saved->sigma);
  }
  // A file written before the shape was learned: loaded, the shape learned anew.
  nlohmann::json j;
  std::ifstream(file) >> j;
  j.erase("shape");
  write(file, j.dump());
  const PhotometryLoad old = loadPhotometry(file);
  ASSERT_TRUE(old.model) << old.error;
  EXPECT_EQ(old.model->state().shape.blobs, 0);
  EXPECT_EQ(old.model->predictRadiusPx(4.0, 0.9), model.predictRadiusPx(4.0, 0.9));
}

TEST(PhotometryStore, AMissingFileIsAFirstStartNotAnError) {
  ScratchDir dir;
  const PhotometryLoad load = loadPhotometry(dir.path / "none.json");
  EXPECT_TRUE(load.missing);
  EXPECT_FALSE(load.model);
  EXPECT_EQ(load.error, "");
}

// Each damage is named: the file and the key.
TEST(PhotometryStore, ADamagedFileIsNamedWithItsKey) {
  ScratchDir dir;
  const fs::path file = dir.path / "p.json";
  ASSERT_EQ(savePhotometry(learnedModel(), file), "");
  nlohmann::json good;
  std::ifstream(file) >> good;
  const auto expectError = [&](const nlohmann::json& j, const std::string& want) {
    write(file, j.dump());
    const PhotometryLoad load = loadPhotometry(file);
    EXPECT_FALSE(load.model) << j.dump().substr(0, 80);
    EXPECT_FALSE(load.missing);
    EXPECT_NE(load.error.find(file.string()), std::string::npos) << load.error;
    EXPECT_NE(load.error.find(want), std::string::npos) << load.error << " (wanted " << want << ")";
  };
  nlohmann::json j = good;
  j.erase("knots");
  expectError(j, "knots missing");
  j = good;
  j["knots"][3]["xtx"].erase(0);
  expectError(j, "knots[3].xtx must be an array of 169 numbers");
  j = good;
  j["all"]["yy"] = nullptr;  // what a NaN becomes in JSON
  expectError(j, "all.yy must be a number");
  j = good;
  j["all"]["weight"] = -5;
  expectError(j, "not a usable model");
  j = good;
  j["min_range_m"] = 9;
  j["max_range_m"] = 2;
  expectError(j, "not a usable model");
  j = good;
  j["shape"]["ax"].erase(2);
  expectError(j, "shape.ax must be an array of 18 numbers");
  j = good;
  j["shape"]["aa"][4] = -1;
  expectError(j, "not a usable model");
  j = good;
  j["format"] = "something else";
  expectError(j, "format must be");
  j = good;
  j["version"] = 2;
  expectError(j, "version must be 1");
  write(file, "{\"format\": ");
  EXPECT_NE(loadPhotometry(file).error.find("not JSON"), std::string::npos);
}

TEST(PhotometryStore, AnUnwritablePlaceIsReportedAndTheOldFileKept) {
  ScratchDir dir;
  const fs::path file = dir.path / "p.json";
  ASSERT_EQ(savePhotometry(learnedModel(), file), "");
  const auto before = fs::file_size(file);
  EXPECT_NE(savePhotometry(learnedModel(), dir.path / "no" / "such" / "p.json").find("cannot"),
            std::string::npos);
  fs::create_directory(dir.path / "p2.json");  // a folder where the file should be
  EXPECT_NE(savePhotometry(learnedModel(), dir.path / "p2.json"), "");
  EXPECT_EQ(fs::file_size(file), before);
}

app::SourceOptions fastOptions() {
  app::SourceOptions o;
  o.loop = false;
  o.realtime = false;
  return o;
}

class NullSink final : public FixSink {
 public:
  void publish(const ProcessedFrame&) override {}
  void publishStatus(const StatusReport&) override {}
};

// What the service learns is on disk when it stops, and the next start begins with it: a
// restarted service has the model ready from its first frame.
TEST(PhotometryStore, TheServiceSavesWhatItLearnedAndStartsFromIt) {
  ScratchDir dir;
  const fs::path file = dir.path / "photometry.json";
  NullSink sink;
  ServiceOptions options;
  options.photometry_file = file;
  {
    Service service{vision::VisionConfig{}, app::openSource("sim:figure_eight", fastOptions()),
                    sink, options};
    service.run();
  }
  PhotometryLoad first = loadPhotometry(file);
  ASSERT_TRUE(first.model) << first.error << (first.missing ? " (no file)" : "");
  EXPECT_GT(first.model->fixes(), 100);
  std::printf("figure_eight taught the model %d fixes\n", first.model->fixes());

  options.photometry = &*first.model;
  {
    Service service{vision::VisionConfig{}, app::openSource("sim:roll", fastOptions()), sink,
                    options};
    service.run();
  }
  const PhotometryLoad second = loadPhotometry(file);
  ASSERT_TRUE(second.model) << second.error;
  EXPECT_GT(second.model->fixes(), first.model->fixes()) << "the second run did not build on it";
}

// While it runs, the status thread keeps the file current: a service that is killed (no stop)
// loses at most one save period of learning.
TEST(PhotometryStore, TheFileIsWrittenWhileTheServiceRuns) {
  ScratchDir dir;
  const fs::path file = dir.path / "photometry.json";
  NullSink sink;
  ServiceOptions options;
  options.status_period = std::chrono::milliseconds(20);
  options.photometry_file = file;
  options.photometry_save_period = std::chrono::milliseconds(100);
  app::SourceOptions looping = fastOptions();
  looping.loop = true;
  Service service{vision::VisionConfig{}, app::openSource("sim:figure_eight", looping), sink,
                  options};
  std::thread runner([&] { service.run(); });
  int fixes = 0;
  for (int i = 0; i < 300 && fixes == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const PhotometryLoad load = loadPhotometry(file);
    if (load.model) fixes = load.model->fixes();
  }
  service.stop();
  runner.join();
  EXPECT_GT(fixes, 0) << "no learned state written within 30 s of running";
}

}  // namespace
}  // namespace irpos::runtime
