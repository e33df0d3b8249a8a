// libFuzzer target for the spoofed-route readers (KML, GPX, CSV). The first byte picks the format,
// the rest is the file's content, written to a temporary file because the readers take a path (as
// attack-inject does). A route that reads must be what read_route promises (at least 2 finite,
// in-range points) and must survive write_kml_route -> read_route unchanged.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/kml_route.hpp"
#include "io/route_file.hpp"
#include "scratch_folder.hpp"

namespace {
namespace fs = std::filesystem;

const fs::path& scratch() {
  static const gnssguard::fuzz::ScratchFolder folder("route");
  return folder.path();
}

void check_route(const std::vector<gnssguard::LatLonDeg>& route) {
  if (route.size() < 2) __builtin_trap();
  for (const gnssguard::LatLonDeg& point : route) {
    if (!(std::abs(point.lat_deg) <= 90.0) || !(std::abs(point.lon_deg) <= 180.0)) __builtin_trap();
  }
  const fs::path written = scratch() / "round_trip.kml";
  gnssguard::write_kml_route(written, route);
  const std::vector<gnssguard::LatLonDeg> back = gnssguard::read_route(written);
  if (back.size() != route.size()) __builtin_trap();
  for (std::size_t i = 0; i < route.size(); ++i) {
    // 17 significant digits: the written text parses back to the same doubles (-0 reads as -0 too).
    if (back[i].lat_deg != route[i].lat_deg || back[i].lon_deg != route[i].lon_deg) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const extensions[] = {".kml", ".gpx", ".csv"};
  const fs::path path = scratch() / (std::string("route") + extensions[data[0] % 3]);
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  std::vector<gnssguard::LatLonDeg> route;
  try {
    route = gnssguard::read_route(path);
  } catch (const gnssguard::DataError&) {
    return 0;  // rejecting a malformed route with its reason is the expected outcome
  }
  check_route(route);
  return 0;
}
