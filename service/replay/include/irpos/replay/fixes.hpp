// fixes.csv: the fixes a recording run computed, one row per frames.csv row, so that a replay of
// the folder can be checked against them bit for bit (docs/replay-format.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "irpos/replay/replay.hpp"
#include "irpos/vision/fix.hpp"

namespace irpos::replay {

// Name of the fixes file inside a replay folder (optional; written by irpos-service --record).
inline constexpr const char* kFixesCsv = "fixes.csv";
// Its exact header line. `status` is the numeric vision::FixStatus code; cov_RC the position
// covariance row R, column C (m^2); a*/b*/c* the image points of LEDs A, B, C (px); total_us the
// wall time of the frame in the pipeline (informative: wall time does not replay); `detail` is
// the rest of the line (may contain commas).
inline constexpr const char* kFixesHeader =
    "sequence,stamp_ns,status,x_m,y_m,z_m,qw,qx,qy,qz,"
    "cov_xx,cov_xy,cov_xz,cov_yx,cov_yy,cov_yz,cov_zx,cov_zy,cov_zz,"
    "residual_px,range_m,ax_px,ay_px,bx_px,by_px,cx_px,cy_px,"
    "threshold_dn,background_dn,blob_count,tracking,newton_iterations,p3p_disagreement_m,"
    "total_us,detail";

// A fix read back from fixes.csv. fix.detail points into `detail`: keep the RecordedFix alive (and
// do not copy it without calling rebind()).
struct RecordedFix {
  vision::Fix fix;     // every field as recorded; timings: only total_us
  std::string detail;  // owns the text fix.detail refers to

  RecordedFix() = default;
  RecordedFix(const RecordedFix& other) : fix(other.fix), detail(other.detail) { rebind(); }
  RecordedFix& operator=(const RecordedFix& other) {
    fix = other.fix;
    detail = other.detail;
    rebind();
    return *this;
  }
  void rebind() { fix.detail = detail; }
};

// One row (no newline). Numbers are the shortest text that reads back to the same double.
std::string formatFixRow(const vision::Fix& fix);
// Parses a row; throws ReplayError naming `where` (e.g. "fixes.csv line 4") and the column.
RecordedFix parseFixRow(const std::string& line, const std::string& where);
// The rows of a fixes.csv file's `text` (pure: no I/O; `name` stands for the file in messages).
// Throws ReplayError naming the line and column.
std::vector<RecordedFix> parseFixesCsv(const std::string& text, const std::string& name);
// Reads `dir`/fixes.csv (a regular file of at most common::kMaxIndexBytes); nullopt if the
// folder has none. Throws ReplayError for a bad file.
std::optional<std::vector<RecordedFix>> readFixes(const std::string& dir);

// The first field in which two fixes differ, compared bit for bit (doubles by their bits, so
// -0.0 != 0.0 and NaN == NaN of the same bits), e.g. "position_m.x: 1.5 vs 1.5000000000000002";
// nullopt if they are identical. Wall-clock timings are not compared.
std::optional<std::string> fixDifference(const vision::Fix& a, const vision::Fix& b);

// Appends rows to `dir`/fixes.csv (kCreate replaces it). Each row is flushed as it is written.
class FixesWriter {
 public:
  // Throws ReplayError (path and system reason) if the file cannot be opened.
  explicit FixesWriter(const std::string& dir);
  // Throws ReplayError (path and system reason) if the row cannot be written.
  void write(const vision::Fix& fix) { file_.writeLine(formatFixRow(fix)); }

 private:
  AppendFile file_;  // fixes.csv
};

}  // namespace irpos::replay
