// Table-driven YAML config reading, shared by irpos-service and irpos-can-bridge: every section
// lists its keys, so an unknown or duplicate key, or a value of the wrong type, is reported with
// its dotted path ("dds.domian_id: unknown key (known here: ...)") and reading goes on, so one
// run names every problem.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace irpos::yaml {

using Errors = std::vector<std::string>;  // one line each: "dotted.key: what is wrong"
// Reads one value; `key` is its dotted path, for messages.
using Handler = std::function<void(const YAML::Node& node, const std::string& key)>;
using Table = std::map<std::string, Handler>;  // key -> its reader

// "'text'" for a scalar (cut to 80 characters and its length when longer: common::quoteValue), else
// "a sequence", "a mapping" or "nothing".
std::string describe(const YAML::Node& node);

// Reads a bool, int, double or string into `out`; an empty value is an empty string.
template <class T>
Handler scalar(T& out, Errors& errors) {
  return [&out, &errors](const YAML::Node& n, const std::string& key) {
    if constexpr (std::is_same_v<T, std::string>) {
      if (n.IsNull()) {  // `vehicle:` with no value: empty
        out.clear();
        return;
      }
    }
    try {
      if (!n.IsScalar()) throw YAML::BadConversion(n.Mark());
      out = n.as<T>();
    } catch (const YAML::Exception&) {
      const char* want = std::is_same_v<T, bool>     ? "true or false"
                         : std::is_same_v<T, int>    ? "an integer"
                         : std::is_same_v<T, double> ? "a number"
                                                     : "a string";
      errors.push_back(key + ": expected " + want + ", got " + describe(n));
    }
  };
}

// A nested mapping read with `table`.
Handler section(Table table, Errors& errors);

// Reads the mapping `node` (at dotted `path`, "" for the top level) with `table`. An empty
// node keeps every default.
void readMap(const YAML::Node& node, const std::string& path, const Table& table, Errors& errors);

// Parses `text`, which must hold one YAML document (a second one after `---` is an error, not
// silently ignored), and reads its top level with `top`. Returns "" if all is well, else the
// problems as one message, a line each: "name: key: what" ("name: what" for a YAML syntax
// error); past the first 20, one line counts the rest.
std::string readDocument(const std::string& text, const std::string& name, const Table& top,
                         Errors& errors);

// The whole config file, a regular file of at most 1 MiB (common::kMaxConfigBytes); nullopt
// with `why` ("is a folder, not a file", "is a character device, not a regular file", ...) if
// it is not one.
std::optional<std::string> readFile(const std::string& path, std::string& why);

// The whole config file; throws Error("path: cannot read the config file: why") otherwise.
template <class Error>
std::string readConfigFile(const std::string& path) {
  std::string why;
  std::optional<std::string> text = readFile(path, why);
  if (!text) throw Error(path + ": cannot read the config file: " + why);
  return std::move(*text);
}

}  // namespace irpos::yaml
