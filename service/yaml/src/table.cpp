#include "irpos/yaml/table.hpp"

#include <fstream>
#include <set>
#include <sstream>

namespace irpos::yaml {

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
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
    const std::string name = kv.first.Scalar();
    const std::string key = path.empty() ? name : path + "." + name;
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
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return name + ": " + e.what();
  }
  readMap(root, "", top, errors);
  std::string msg;
  for (const auto& e : errors) msg += (msg.empty() ? "" : "\n") + name + ": " + e;
  return msg;
}

std::optional<std::string> readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace irpos::yaml
