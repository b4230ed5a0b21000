#include "static_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace irpos::dashboard {
namespace {

TEST(StaticFiles, SplitsTargetAndReadsQuery) {
  const Target t = splitTarget("/stream.mjpg?fps=5&token=a%20b");
  EXPECT_EQ(t.path, "/stream.mjpg");
  EXPECT_EQ(t.query, "fps=5&token=a%20b");
  EXPECT_EQ(queryParam(t.query, "fps"), "5");
  EXPECT_EQ(queryParam(t.query, "token"), "a b");
  EXPECT_EQ(queryParam(t.query, "none"), std::nullopt);
  EXPECT_EQ(queryParam("x=%zz", "x"), std::nullopt);
  EXPECT_EQ(percentDecode("a%2"), std::nullopt);
  EXPECT_EQ(percentDecode("%41+b", true), "A b");
}

TEST(StaticFiles, SanitizeAcceptsPlainPaths) {
  EXPECT_EQ(sanitizePath("/"), std::filesystem::path("index.html"));
  EXPECT_EQ(sanitizePath("/app.js"), std::filesystem::path("app.js"));
  EXPECT_EQ(sanitizePath("/vendor/uplot/uPlot.min.js"),
            std::filesystem::path("vendor/uplot/uPlot.min.js"));
  EXPECT_EQ(sanitizePath("/my%20file.css"), std::filesystem::path("my file.css"));
  EXPECT_EQ(sanitizePath("/vendor/"), std::filesystem::path("vendor/index.html"));
}

TEST(StaticFiles, SanitizeRefusesTraversalInEveryDisguise) {
  for (const char* bad :
       {"",
        "app.js",
        "/../etc/passwd",
        "/a/../../etc/passwd",
        "/..",
        "/./app.js",
        "/%2e%2e/etc/passwd",
        "/%2E%2E/etc/passwd",
        "/.%2e/x",
        "/a%2f..%2f..%2fetc%2fpasswd",
        "/a%2F..%2Fx",
        "/..%5c..%5cwindows",
        "/a\\..\\b",
        "//etc/passwd",
        "/a//b",
        "/%252e%252e/x" /* double-encoded: decodes to %2e%2e, a literal name; refused below */,
        "/etc/passwd%00.html",
        "/a%0a",
        "/.git/config",
        "/.env",
        "http://host/app.js",
        "/C:/windows",
        "/%"}) {
    const auto p = sanitizePath(bad);
    // Double encoding decodes once to a harmless literal "%2e%2e" segment; accept that, but it
    // must never become "..".
    if (std::string_view(bad) == "/%252e%252e/x") {
      ASSERT_TRUE(p.has_value());
      EXPECT_EQ(p->begin()->string(), "%2e%2e");
      continue;
    }
    EXPECT_FALSE(p.has_value()) << bad << " -> " << p->string();
  }
}

TEST(StaticFiles, MimeTypes) {
  EXPECT_EQ(mimeType("index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(mimeType("app.JS"), "text/javascript; charset=utf-8");
  EXPECT_EQ(mimeType("style.css"), "text/css; charset=utf-8");
  EXPECT_EQ(mimeType("x.svg"), "image/svg+xml");
  EXPECT_EQ(mimeType("x.json"), "application/json");
  EXPECT_EQ(mimeType("noext"), "application/octet-stream");
}

class StaticFilesOnDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = std::filesystem::temp_directory_path() /
            ("irpos_static_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::create_directories(base_ / "web/sub");
    std::ofstream(base_ / "web/index.html") << "<html>";
    std::ofstream(base_ / "web/sub/index.html") << "sub";
    std::ofstream(base_ / "secret.txt") << "secret";
    std::filesystem::create_symlink(base_ / "secret.txt", base_ / "web/link.txt");
  }
  void TearDown() override { std::filesystem::remove_all(base_); }
  std::filesystem::path base_;
};

TEST_F(StaticFilesOnDisk, FindsFilesAndFolderIndexes) {
  const StaticFiles files(base_ / "web");
  EXPECT_EQ(files.find("/").status, StaticFiles::Status::kOk);
  EXPECT_EQ(files.find("/sub").status, StaticFiles::Status::kOk);
  EXPECT_EQ(files.find("/sub").file.filename(), "index.html");
  EXPECT_EQ(files.find("/missing.js").status, StaticFiles::Status::kNotFound);
  EXPECT_EQ(files.find("/../secret.txt").status, StaticFiles::Status::kBadPath);
  // A symlink out of the root is not followed out.
  EXPECT_EQ(files.find("/link.txt").status, StaticFiles::Status::kNotFound);
  EXPECT_THROW(StaticFiles(base_ / "nope"), std::runtime_error);
}

}  // namespace
}  // namespace irpos::dashboard
