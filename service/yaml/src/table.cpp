#include "irpos/yaml/table.hpp"

#include <set>

#include "irpos/common/excerpt.hpp"
#include "irpos/common/input_file.hpp"
#include "irpos/yaml/documents.hpp"

namespace irpos::yaml {

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return common::quoteValue(n.Scalar());
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

Handler section(Table table, Errors& errors) {
  return [table = std::move(table), &errors](const YAML::Node& n, const std::string& key) {
    readMap(n, key, table, errors);
  };
}

void readMap(const YAML::Node& node, const std::string& path, const Table& table, Errors& errors) {
  if (node.IsNull()) return;  // empty section: all defaults
  if (!node.IsMap()) {
    errors.push_back((path.empty() ? "top level" : path) + ": expected a mapping, got " +
                     describe(node));
    return;
  }
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : describe(kv.first);
    // A key of 10 MB is named by its start and length, not echoed whole.
    const std::string shown = name.size() > common::kExcerptChars ? common::quoteValue(name) : name;
    const std::string key = path.empty() ? shown : path + "." + shown;
    if (!seen.insert(name).second) {  // yaml-cpp would let the last one win silently
      errors.push_back(key + ": duplicate key");
      continue;
    }
    const auto it = table.find(name);
    if (it == table.end()) {
      std::string known;
      for (const auto& [k, h] : table) known += (known.empty() ? "" : ", ") + k;
      errors.push_back(key + ": unknown key (known here: " + known + ")");
      continue;
    }
    it->second(kv.second, key);
  }
}

std::string readDocument(const std::string& text, const std::string& name, const Table& top,
                         Errors& errors) {
  Documents documents;
  try {
    documents = loadDocuments(text);  // not YAML::LoadAll: it can loop for ever (documents.hpp)
  } catch (const YAML::Exception& e) {
    return name + ": " + e.what();
  }
  if (documents.count > 1) {
    return name + ": has " + std::to_string(documents.count) +
           " YAML documents (separated by '---'); a config is one document";
  }
  readMap(documents.first, "", top, errors);
  std::string msg;
  for (const auto& e : common::capProblems(errors))
    msg += (msg.empty() ? "" : "\n") + name + ": " + e;
  return msg;
}

std::optional<std::string> readFile(const std::string& path, std::string& why) {
  try {
    return common::readInputFile(path, common::kMaxConfigBytes);
  } catch (const common::InputFileError& e) {
    why = e.reason();
    return std::nullopt;
  }
}

}  // namespace irpos::yaml
