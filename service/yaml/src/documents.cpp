#include "irpos/yaml/documents.hpp"

#include <yaml-cpp/eventhandler.h>

#include <optional>
#include <sstream>

#include "irpos/common/excerpt.hpp"

namespace irpos::yaml {
namespace {

// Only where each document starts: a document that starts where the one before it started
// consumed nothing, and the next one would not either.
class DocumentStarts : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    stuck_ = last_ && last_->pos == mark.pos;
    last_ = mark;
    ++count_;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

  bool stuck() const { return stuck_; }
  const YAML::Mark& last() const { return *last_; }
  std::size_t count() const { return count_; }

 private:
  std::optional<YAML::Mark> last_;  // where the latest document started
  std::size_t count_ = 0;           // documents started so far
  bool stuck_ = false;              // the latest document consumed nothing
};

}  // namespace

Documents loadDocuments(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  while (parser.HandleNextDocument(starts)) {
    if (starts.stuck()) {
      const YAML::Mark& at = starts.last();
      const std::string what = at.pos >= 0 && static_cast<std::size_t>(at.pos) < text.size()
                                   ? common::quoteValue(text.substr(at.pos, 1))
                                   : std::string("the end");
      throw YAML::ParserException(at, "unexpected " + what + " (not valid YAML here)");
    }
  }
  Documents documents;
  documents.count = starts.count();
  // The first document again, as a node: a parser reads one document per call, so this stops
  // where the scan above found the first one to end.
  if (documents.count > 0) documents.first = YAML::Load(text);
  return documents;
}

}  // namespace irpos::yaml
