// KML LineStrings of road branches, such as the freeway exit ramp that the paper's attack spoofs
// the car onto (data/routes/freeway-exit-spoof.kml). KML 2.2 (OGC 07-147r2): coordinates are
// "lon,lat,alt" tuples.
#pragma once

#include <string>

#include "synth/road.hpp"

namespace gnssguard::synth {

/// A KML document with one Placemark holding the branch's centerline every `spacing_m`
/// (longitude and latitude with 7 decimals, like u-blox fixes). Deterministic text.
std::string branch_kml(const Road& road, const std::string& branch_name, double spacing_m = 10.0);

}  // namespace gnssguard::synth
