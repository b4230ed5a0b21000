// The installation's learned LED photometry on disk (issue #11). The model is what rejects a
// triple of window panes or a stray LED standing in for an LED; learned afresh after every
// restart it would be unready for the first hundred fixes, the very time a look-alike gets
// through. irpos-service loads it at start and saves it while it learns (photometry.state_file).
// JSON: the accumulated least-squares sums (vision::PhotometricModel::State), plain numbers.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "irpos/vision/photometry.hpp"

namespace irpos::runtime {

struct PhotometryLoad {
  std::optional<vision::PhotometricModel> model;  // the saved model, when it could be read
  bool missing = false;  // no such file (a first start): not an error, the model starts unlearned
  std::string error;     // why the file could not be used, naming it and the key; empty if none
};

// Reads a state saved by savePhotometry. Never throws.
PhotometryLoad loadPhotometry(const std::filesystem::path& file);

// Writes the model's state to `file` atomically (a temporary beside it, then a rename), so a
// crash or power cut mid-write leaves the previous state. Empty when written, else why not.
std::string savePhotometry(const vision::PhotometricModel& model,
                           const std::filesystem::path& file);

}  // namespace irpos::runtime
