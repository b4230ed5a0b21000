// loadDocuments: what YAML::LoadAll reads, and an error where yaml-cpp 0.7's LoadAll loops for
// ever (the fuzz_service_config and fuzz_bridge_config timeouts of issue 17: a ',' where no rule
// takes it; tests/fuzz/corpus/fuzz_*_config/regress-stray-comma-*).
#include "irpos/yaml/documents.hpp"

#include <gtest/gtest.h>

#include <string>

namespace irpos::yaml {
namespace {

// The message of the ParserException that loadDocuments(text) throws; "" if it throws none.
std::string parseError(const std::string& text) {
  try {
    (void)loadDocuments(text);
  } catch (const YAML::ParserException& e) {
    return e.what();
  }
  return "";
}

TEST(Documents, CountsDocumentsAndKeepsTheFirst) {
  const Documents two = loadDocuments("a: 1\n---\nb: 2\n");
  EXPECT_EQ(two.count, 2u);
  EXPECT_EQ(two.first["a"].as<int>(), 1);
  EXPECT_FALSE(two.first["b"]);
  EXPECT_EQ(loadDocuments("---\na: 1\n").count, 1u);
  EXPECT_EQ(loadDocuments("a: 1\n---\n").count, 2u);  // as LoadAll: an empty second document
  const Documents none = loadDocuments("");
  EXPECT_EQ(none.count, 0u);
  EXPECT_TRUE(none.first.IsNull());
}

TEST(Documents, SyntaxErrorsAreYamlCppsOwn) {
  EXPECT_EQ(parseError("a: 1\n,\n"), "yaml-cpp: error at line 2, column 1: end of map not found");
}

// LoadAll made an empty document of the ',' without consuming it, again and again (2 GB in a
// few seconds): the fuzz_bridge_config input starts with one.
TEST(Documents, StrayCommaAtTheStartIsAnErrorNotAnEndlessLoop) {
  EXPECT_EQ(parseError(",\n"),
            "yaml-cpp: error at line 1, column 1: unexpected ',' (not valid YAML here)");
  EXPECT_EQ(parseError(",can:\n{{n:\n{{{{*\xe0"
                       "fd'h"),
            "yaml-cpp: error at line 1, column 1: unexpected ',' (not valid YAML here)");
}

// ... and the fuzz_service_config one has it after a first document that reads.
TEST(Documents, StrayCommaAfterADocumentIsAnErrorNotAnEndlessLoop) {
  EXPECT_EQ(parseError("- 1\n,\n"),
            "yaml-cpp: error at line 2, column 1: unexpected ',' (not valid YAML here)");
}

}  // namespace
}  // namespace irpos::yaml
