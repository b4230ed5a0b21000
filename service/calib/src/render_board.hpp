// Test support: chessboard images rendered with a known camera (intrinsics + distortion), for
// the calibration tests and the command-line test's image folder.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "irpos/calib/calibration.hpp"
#include "irpos/vision/camera_model.hpp"

namespace irpos::calib::testing {

// A board pose: board frame -> camera (OpenCV optical) frame.
struct BoardPose {
  cv::Vec3d rvec;  // Rodrigues rotation
  cv::Vec3d tvec;  // board origin in the camera frame, metres
};

// The board on white paper (one square of margin) in front of a dim wall, projected through
// `camera` with cv::projectPoints (square edges subdivided, so they bend with the distortion),
// drawn 4x supersampled and averaged down (antialiased), plus Gaussian noise of `noise_dn`.
cv::Mat renderBoard(const vision::CameraModel& camera, const BoardSpec& board,
                    const BoardPose& pose, std::uint64_t seed, double noise_dn = 2.0);

// Poses for a good calibration: the board all over the image (centre, edges, corners), tilted
// up to ~40 deg about both axes, every one fully inside the image.
std::vector<BoardPose> goodPoses(const vision::CameraModel& camera, const BoardSpec& board);
// A degenerate set: the board parallel to the image plane in every view, moved about.
std::vector<BoardPose> parallelPoses(const vision::CameraModel& camera, const BoardSpec& board);
// The board far away: a small patch of the image in every view.
std::vector<BoardPose> farPoses(const vision::CameraModel& camera, const BoardSpec& board);

}  // namespace irpos::calib::testing
