// libFuzzer target: the site map (`--site FILE`, YAML `site:`; app::parseSiteMap, issue 16), the
// LED sets of a flight area. Bad input must be the parser's list of problems, each naming its
// key, never a crash, hang or exception. Oracle: a map read without a problem is one the vision
// core accepts (vision::validate finds nothing) and holds what the parser promises: at least one
// set, ids 0..254 and unique, finite positions and a unit rotation. The input is the file's text.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>

#include "irpos/app/site_map.hpp"

namespace {

bool finite(const Eigen::Vector3d& v) {
  return v.allFinite();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  irpos::vision::SiteMap site;
  const std::vector<std::string> problems = irpos::app::parseSiteMap(text, "fuzz.yaml", site);
  for (const std::string& p : problems) {
    if (p.rfind("fuzz.yaml: ", 0) != 0) std::abort();  // every problem names the file
  }
  if (!problems.empty()) return 0;
  if (site.sets.empty() || !irpos::vision::validate(site).empty()) std::abort();
  std::set<int> ids;
  for (const irpos::vision::LedSet& s : site.sets) {
    if (s.id < 0 || s.id > irpos::vision::kMaxLedSetId || !ids.insert(s.id).second) std::abort();
    if (!finite(s.world_from_set.translation) || !finite(s.leds.right_m) ||
        !finite(s.leds.front_m) || !finite(s.leds.left_m)) {
      std::abort();
    }
    if (std::abs(s.world_from_set.rotation.norm() - 1.0) > 1e-9) std::abort();
  }
  return 0;
}
