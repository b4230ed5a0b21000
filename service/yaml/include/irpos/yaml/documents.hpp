// Splitting a YAML stream into documents without YAML::LoadAll, which loops for ever on some
// malformed input in yaml-cpp 0.7 (Debian 12's): a token no grammar rule takes (a ',' outside a
// flow collection, for one) yields an empty document without being consumed, so LoadAll collects
// empty documents until memory runs out (fixed upstream in jbeder/yaml-cpp#1319, not in 0.7).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>

namespace irpos::yaml {

// What a YAML stream holds.
struct Documents {
  YAML::Node first;       // the first document; a null node when there is none
  std::size_t count = 0;  // how many documents the stream has ('---' separated)
};

// Reads `text` as LoadAll would, in time linear in its size. Throws YAML::ParserException
// ("yaml-cpp: error at line L, column C: ...") on a syntax error, and on a token that yaml-cpp
// cannot place, which LoadAll would loop on.
Documents loadDocuments(const std::string& text);

}  // namespace irpos::yaml
