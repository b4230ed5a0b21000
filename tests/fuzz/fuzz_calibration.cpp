// libFuzzer target: calibration files through vision::loadCameraModel (OpenCV FileStorage YAML,
// JSON or XML, and the ROS camera_info YAML). Byte 0 of the input picks the file name's
// extension (FileStorage chooses the parser by it); the rest is the file. Bad input must be a
// CalibrationError naming the file, never a crash (issue 17 finding 1: deep nesting overflows
// OpenCV's recursive parser unless the input is bounded first).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "irpos/vision/camera_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kNames[] = {"calibration.yaml", "calibration.yml", "calibration.json",
                                       "calibration.xml"};
  const std::string path = irpos::fuzz::writeScratch(kNames[data[0] % 4], data + 1, size - 1);
  try {
    const irpos::vision::CameraModel camera = irpos::vision::loadCameraModel(path);
    (void)irpos::vision::validate(camera);
  } catch (const irpos::vision::CalibrationError&) {
  }
  return 0;
}
