#include "irpos/common/storage_scan.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>

namespace irpos::common {
namespace {

// What the service writes (vision::saveCameraModel), a ROS camera_info, and both in XML/JSON.
constexpr const char* kOpenCvYaml = R"(%YAML:1.0
---
image_width: 752
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 345., 0., 375.5, 0., 345., 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.8000000000000003e-01, 8.0000000000000002e-02, 0., 0.,
       0. ]
)";
constexpr const char* kRosYaml = R"(image_width: 752
image_height: 480
camera_name: narrow_stereo
camera_matrix:
  rows: 3
  cols: 3
  data: [345.0, 0.0, 375.5, 0.0, 345.0, 239.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.28, 0.08, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
)";
constexpr const char* kXml = R"(<?xml version="1.0"?>
<opencv_storage>
<image_width>752</image_width>
<image_height>480</image_height>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    345. 0. 375.5 0. 345. 239.5 0. 0. 1.</data></camera_matrix>
</opencv_storage>
)";
constexpr const char* kJson = R"({
    "image_width": 752,
    "camera_matrix": {
        "type_id": "opencv-matrix", "rows": 3, "cols": 3, "dt": "d",
        "data": [ 345., 0., 375.5, 0., 345., 239.5, 0., 0., 1. ]
    }
})";

TEST(StorageScan, RealCalibrationsPassFarFromTheLimit) {
  for (const char* text : {kOpenCvYaml, kRosYaml, kXml, kJson}) {
    SCOPED_TRACE(text);
    EXPECT_EQ(storageTextProblem(text), std::nullopt);
    EXPECT_LT(storageNestingBound(text), 60u);
  }
}

TEST(StorageScan, DeepBracketsTagsAndIndentsAreRefused) {
  const std::size_t n = 50000;
  const std::string flow = "a: " + std::string(n, '[') + std::string(n, ']') + "\n";
  const std::string json = "{\"a\": " + std::string(n, '[') + std::string(n, ']') + "}";
  std::string xml = "<?xml version=\"1.0\"?>\n<opencv_storage>";
  for (std::size_t i = 0; i < n; ++i) xml += "<a>";
  std::string dashes = "a:\n  ";
  for (std::size_t i = 0; i < n; ++i) dashes += "- ";
  std::string indents;
  for (std::size_t i = 0; i < 1200; ++i) indents += std::string(i, ' ') + "a:\n";
  for (const std::string* text :
       std::initializer_list<const std::string*>{&flow, &json, &xml, &dashes, &indents}) {
    const auto why = storageTextProblem(*text);
    ASSERT_TRUE(why.has_value());
    EXPECT_NE(why->find("nests too deep for OpenCV's parser"), std::string::npos) << *why;
  }
}

TEST(StorageScan, ClosingBracketsInStringsCannotHideLevels) {
  // OpenCV sees "]]]]" inside quotes as text, so only the '[' nest; the bound counts them all.
  std::string text = "a: ";
  for (int i = 0; i < 400; ++i) text += "[[[ ']]]' ";
  EXPECT_GE(storageNestingBound(text), 1200u);
  EXPECT_TRUE(storageTextProblem(text).has_value());
}

TEST(StorageScan, IntegersOpenCvWouldTruncate) {
  EXPECT_EQ(storageTextProblem("a: 1\nimage_width: 1099511627776\n"),
            "line 2: the integer '1099511627776' does not fit 32 bits (-2147483648..2147483647), "
            "which OpenCV would truncate");
  EXPECT_TRUE(storageTextProblem("w: 4294967297\n"));
  EXPECT_TRUE(storageTextProblem("w: 2147483648\n"));
  EXPECT_TRUE(storageTextProblem("w: -2147483649\n"));
  EXPECT_TRUE(storageTextProblem("w: 0x100000000\n"));
  EXPECT_TRUE(storageTextProblem("{\"image_width\": 99999999999999999999999}"));
  EXPECT_TRUE(storageTextProblem("<image_width>1099511627776</image_width>"));
  EXPECT_TRUE(storageTextProblem("data: [ 1., 10000000000, 2. ]"));
  // In range, or not an integer: fine.
  EXPECT_FALSE(storageTextProblem("w: 2147483647\nh: -2147483648\nx: 0x7fffffff\n"));
  EXPECT_FALSE(storageTextProblem("f: 1e300\ng: 12345678901.5\nh: 1.5e+1000000000000\n"));
  EXPECT_FALSE(storageTextProblem("name: cam_12345678901234\nserial: \"12345678901234\"\n"));
}

// OpenCV's XML parser dereferences a null pointer on "<?xml version=" followed by a NUL byte
// (found by tests/fuzz/fuzz_calibration; the corpus keeps the 15-byte file).
// OpenCV's XML parser crashed on a text cut off after an attribute's '=' (fuzz_calibration,
// 2026-12-25); a complete XML text, with trailing space or a comment, passes.
TEST(StorageScan, XmlThatDoesNotEndWithItsClosingTagIsRefused) {
  for (const std::string_view cut : {"<?xml version=\n", "<?xml version=", "  <a b=  \n\n",
                                     "<?xml version=\"1.0\"?>\n<opencv_storage>\n<a type_id="}) {
    const auto why = storageTextProblem(cut);
    ASSERT_TRUE(why) << cut;
    EXPECT_EQ(*why, "is XML (it opens with '<') but does not end with '>': cut off inside a tag?");
  }
  EXPECT_FALSE(
      storageTextProblem("<?xml version=\"1.0\"?>\n<opencv_storage>\n<a>1</a>\n"
                         "</opencv_storage>\n<!-- a comment -->\n  \n"));
  EXPECT_FALSE(storageTextProblem(kOpenCvYaml));
}

TEST(StorageScan, MarkerLinesWithMoreAreRefused) {
  // fuzz_calibration's hangs, minimised: OpenCV's YAML parser did not return on them.
  for (const auto& [text, line] :
       {std::pair{"%YAML:1.0\n----X\n-\n-", 2}, {"a: 1\n...-\nb: 2\n", 2}}) {
    const auto why = storageTextProblem(text);
    ASSERT_TRUE(why) << text;
    EXPECT_EQ(*why, "line " + std::to_string(line) +
                        " starts with '---' or '...' and more: a YAML document marker stands alone "
                        "(OpenCV's parser does not return on some such lines)");
  }
  EXPECT_TRUE(storageTextProblem("a: 1\n---x\n"));
  // The third hang: a line starting with '-' after the end marker.
  const auto after = storageTextProblem("a: 1\n...\n- x\n");
  ASSERT_TRUE(after);
  EXPECT_EQ(*after,
            "line 3 follows the end of the YAML document ('...' on line 2): a calibration is one "
            "document");
  EXPECT_FALSE(storageTextProblem("a: 1\n...\n\n  # a comment\n"));
  EXPECT_FALSE(storageTextProblem("%YAML:1.0\n---\na: 1\n--- # next\n---\t\n---\r\n... \n"));
  EXPECT_FALSE(storageTextProblem(kOpenCvYaml));
}

TEST(StorageScan, NulBytesAreRefused) {
  const std::string xml("<?xml version=\0", 15);
  const auto why = storageTextProblem(xml);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, "has a NUL byte at offset 14: not a text file");
  EXPECT_FALSE(storageTextProblem(kOpenCvYaml));
}

}  // namespace
}  // namespace irpos::common
