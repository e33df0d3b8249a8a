// Road branches as spoofed-route KML, such as the freeway exit ramp that the paper's attack spoofs
// the car onto (data/routes/freeway-exit-spoof.kml), written by io/kml_route's one KML writer.
#pragma once

#include <string>

#include "synth/road.hpp"

namespace gnssguard::synth {

/// The KML document (kml_route_text) named "<road>-<branch>-spoof" of the branch's centerline every
/// `spacing_m`. Deterministic text; read_route gives the sampled points back exactly.
std::string branch_kml(const Road& road, const std::string& branch_name, double spacing_m = 10.0);

}  // namespace gnssguard::synth
