#include "irpos/common/input_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace irpos::common {
namespace {

namespace fs = std::filesystem;

class InputFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("irpos_input_file_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  // The reason readInputFile gives for `path`, "" if it reads.
  static std::string refusal(const std::string& path, std::size_t max_bytes = 100) {
    try {
      (void)readInputFile(path, max_bytes);
    } catch (const InputFileError& e) {
      if (path.find('\0') == std::string::npos) {
        EXPECT_EQ(std::string(e.what()), "'" + path + "': " + e.reason());
      } else {
        EXPECT_EQ(std::string(e.what()), "'a\\x00b': " + e.reason());
      }
      EXPECT_EQ(inputFileProblem(path, max_bytes), e.reason());
      return e.reason();
    }
    EXPECT_EQ(inputFileProblem(path, max_bytes), std::nullopt);
    return "";
  }
  fs::path dir_;
};

TEST_F(InputFile, ReadsARegularFileWhole) {
  const std::string text("a\0b\nc", 5);
  EXPECT_EQ(readInputFile(write("f", text), 5), text);
  EXPECT_EQ(readInputFile(write("empty", ""), 0), "");
}

TEST_F(InputFile, SpecialFilesAreNamedNotRead) {
  EXPECT_EQ(refusal("/dev/zero"), "is a character device, not a regular file");
  EXPECT_EQ(refusal(dir_.string()), "is a folder, not a file");
  const std::string fifo = (dir_ / "fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(refusal(fifo), "is a pipe (FIFO), not a regular file");  // and no blocking open
  EXPECT_EQ(refusal((dir_ / "nope").string()), "does not exist");
  EXPECT_EQ(refusal(write("f", "x") + "/below"),
            "does not exist (a part of the path is not a folder)");
  EXPECT_EQ(refusal(std::string("a\0b", 3)), "has a NUL byte in its name");
  EXPECT_EQ(refusal(""), "is an empty path");
}

TEST_F(InputFile, SymlinkToADeviceIsTheDevice) {
  const fs::path link = dir_ / "calibration.yaml";
  fs::create_symlink("/dev/zero", link);
  EXPECT_EQ(refusal(link.string()), "is a character device, not a regular file");
}

TEST_F(InputFile, SizeLimit) {
  EXPECT_EQ(refusal(write("ok", std::string(100, 'x'))), "");
  EXPECT_EQ(refusal(write("big", std::string(101, 'x'))), "is 101 B, more than the limit of 100 B");
  EXPECT_EQ(refusal(write("bigger", std::string(3 << 20, 'x')), 1 << 20),
            "is 3.0 MiB, more than the limit of 1.0 MiB");
}

TEST_F(InputFile, ProcFilesReportNoSizeAndAreStillBounded) {
  // /proc files are regular with st_size 0: the limit holds on what is read.
  EXPECT_NO_THROW((void)readInputFile("/proc/self/status", 1 << 20));
  try {
    (void)readInputFile("/proc/self/status", 10);
    ADD_FAILURE() << "no error";
  } catch (const InputFileError& e) {
    EXPECT_EQ(e.reason(), "is more than the limit of 10 B");
  }
}

TEST_F(InputFile, HeadReadsOnlyTheStart) {
  const std::string path = write("png", std::string(1000, 'p'));
  EXPECT_EQ(readInputFileHead(path, 1000, 33), std::string(33, 'p'));
  EXPECT_EQ(readInputFileHead(path, 1000, 5000), std::string(1000, 'p'));
  EXPECT_THROW((void)readInputFileHead(path, 999, 33), InputFileError);  // the limit still holds
  EXPECT_THROW((void)readInputFileHead("/dev/zero", 1000, 33), InputFileError);
}

TEST(SizeText, Units) {
  EXPECT_EQ(sizeText(0), "0 B");
  EXPECT_EQ(sizeText(1023), "1023 B");
  EXPECT_EQ(sizeText(1536), "1.5 KiB");
  EXPECT_EQ(sizeText(std::size_t{5} << 30), "5.0 GiB");
}

}  // namespace
}  // namespace irpos::common
