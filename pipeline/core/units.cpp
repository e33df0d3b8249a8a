// Unit suffixes of gnssguard names.
#include "core/units.hpp"

#include <array>
#include <utility>

namespace gnssguard {

std::string units_from_name(const std::string& name) {
  static const std::array<std::pair<const char*, const char*>, 9> suffixes = {{
      {"_mps2", "m/s^2"},
      {"_mps", "m/s"},
      {"_radps", "rad/s"},
      {"_degps", "deg/s"},
      {"_deg", "deg"},
      {"_ms", "ms"},
      {"_m", "m"},
      {"_s", "s"},
      {"_rad", "rad"},
  }};
  for (const auto& [suffix, unit] : suffixes) {
    const std::string text(suffix);
    if (name.size() > text.size() && name.compare(name.size() - text.size(), text.size(), text) == 0)
      return unit;
  }
  return "1";
}

std::string units_from_names(const std::vector<std::string>& names) {
  std::string units;
  for (const auto& name : names) {
    if (!units.empty()) units += ",";
    units += units_from_name(name);
  }
  return units;
}

}  // namespace gnssguard
