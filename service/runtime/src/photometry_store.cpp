#include "irpos/runtime/photometry_store.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>
#include <utility>
#include <vector>

namespace irpos::runtime {

namespace {

using nlohmann::json;
using Model = vision::PhotometricModel;

constexpr const char* kFormat = "irpos photometry state";
constexpr int kVersion = 1;

template <typename Matrix>
json numbers(const Matrix& m) {
  json a = json::array();
  for (Eigen::Index i = 0; i < m.size(); ++i) a.push_back(m.data()[i]);
  return a;
}

json sumsToJson(const Model::Sums& s) {
  return {{"xtx", numbers(s.xtx)}, {"xty", numbers(s.xty)}, {"yy", s.yy}, {"weight", s.weight}};
}

// A key of the file that is missing or not what it must be.
struct BadKey {
  std::string key;
  std::string why;
};

const json& member(const json& j, const std::string& key, const std::string& path) {
  if (!j.is_object() || !j.contains(key)) throw BadKey{path + key, "missing"};
  return j.at(key);
}

double number(const json& j, const std::string& key, const std::string& path) {
  const json& v = member(j, key, path);
  if (!v.is_number()) throw BadKey{path + key, "must be a number"};
  return v.get<double>();
}

template <typename Matrix>
void readNumbers(const json& j, const std::string& key, const std::string& path, Matrix& m) {
  const json& v = member(j, key, path);
  if (!v.is_array() || v.size() != static_cast<std::size_t>(m.size())) {
    throw BadKey{path + key, "must be an array of " + std::to_string(m.size()) + " numbers"};
  }
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (!v[i].is_number()) throw BadKey{path + key, "must be an array of numbers"};
    m.data()[i] = v[i].get<double>();
  }
}

Model::Sums sumsFromJson(const json& j, const std::string& path) {
  Model::Sums s;
  readNumbers(j, "xtx", path, s.xtx);
  readNumbers(j, "xty", path, s.xty);
  s.yy = number(j, "yy", path);
  s.weight = number(j, "weight", path);
  return s;
}

json shapeToJson(const Model::ShapeSums& s) {
  const auto arr = [](const auto& a) { return json(std::vector<double>(a.begin(), a.end())); };
  return {{"blobs", s.blobs},
          {"min_radius_px", s.min_radius_px},
          {"max_radius_px", s.max_radius_px},
          {"weight", arr(s.weight)},
          {"ax", arr(s.ax)},
          {"ay", arr(s.ay)},
          {"aa", arr(s.aa)}};
}

// Absent (a file written before the shape was learned): an empty shape, learned anew.
Model::ShapeSums shapeFromJson(const json& j) {
  Model::ShapeSums s;
  if (!j.contains("shape")) return s;
  const json& shape = j.at("shape");
  const double blobs = number(shape, "blobs", "shape.");
  if (!(blobs >= 0 && blobs <= 1e12)) throw BadKey{"shape.blobs", "out of range"};
  s.blobs = static_cast<int>(blobs);
  s.min_radius_px = number(shape, "min_radius_px", "shape.");
  s.max_radius_px = number(shape, "max_radius_px", "shape.");
  for (const auto& [key, a] : {std::pair{"weight", &s.weight}, std::pair{"ax", &s.ax},
                               std::pair{"ay", &s.ay}, std::pair{"aa", &s.aa}}) {
    Eigen::Map<Eigen::Matrix<double, Model::kShapeKnots, 1>> m(a->data());
    readNumbers(shape, key, "shape.", m);
  }
  return s;
}

}  // namespace

PhotometryLoad loadPhotometry(const std::filesystem::path& file) {
  PhotometryLoad out;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec) && !ec) {
    out.missing = true;
    return out;
  }
  std::ifstream in(file);
  if (!in) {
    out.error = "photometry state " + file.string() + ": cannot be read";
    return out;
  }
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded()) {
    out.error = "photometry state " + file.string() + ": not JSON";
    return out;
  }
  try {
    const json& format = member(j, "format", "");
    if (format != kFormat) throw BadKey{"format", std::string("must be \"") + kFormat + "\""};
    if (number(j, "version", "") != kVersion) {
      throw BadKey{"version", "must be " + std::to_string(kVersion)};
    }
    Model::State s;
    const double sightings = number(j, "sightings", "");
    if (!(sightings >= 0 && sightings <= 1e12)) throw BadKey{"sightings", "out of range"};
    s.sightings = static_cast<int>(sightings);
    s.min_range_m = number(j, "min_range_m", "");
    s.max_range_m = number(j, "max_range_m", "");
    s.min_cos = number(j, "min_cos", "");
    s.all = sumsFromJson(member(j, "all", ""), "all.");
    const json& knots = member(j, "knots", "");
    if (!knots.is_array() || knots.size() != s.knots.size()) {
      throw BadKey{"knots", "must be an array of " + std::to_string(s.knots.size()) + " objects"};
    }
    for (std::size_t k = 0; k < s.knots.size(); ++k) {
      s.knots[k] = sumsFromJson(knots[k], "knots[" + std::to_string(k) + "].");
    }
    s.shape = shapeFromJson(j);
    out.model = Model::fromState(s);
    if (!out.model) {
      out.error = "photometry state " + file.string() +
                  ": the numbers are not a usable model (negative, NaN or an impossible span)";
    }
  } catch (const BadKey& bad) {
    out.error = "photometry state " + file.string() + ": " + bad.key + " " + bad.why;
  }
  return out;
}

std::string savePhotometry(const vision::PhotometricModel& model,
                           const std::filesystem::path& file) {
  const Model::State& s = model.state();
  json knots = json::array();
  for (const Model::Sums& k : s.knots) knots.push_back(sumsToJson(k));
  const json j = {{"format", kFormat},
                  {"version", kVersion},
                  {"sightings", s.sightings},
                  {"min_range_m", s.min_range_m},
                  {"max_range_m", s.max_range_m},
                  {"min_cos", s.min_cos},
                  {"all", sumsToJson(s.all)},
                  {"knots", knots},
                  {"shape", shapeToJson(s.shape)}};
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return "photometry state " + tmp.string() + ": cannot be written";
    out << j.dump() << '\n';
    out.flush();
    if (!out) return "photometry state " + tmp.string() + ": write failed (disk full?)";
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return "photometry state " + file.string() + ": cannot replace it: " + ec.message();
  }
  return {};
}

}  // namespace irpos::runtime
