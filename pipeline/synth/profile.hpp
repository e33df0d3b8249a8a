// Receiver and vehicle profiles of the synthetic drives: the sensor, car and driver parameters that
// make one car's drive differ from another's (position quantisation, dropped epochs, gyro rate,
// noise, bias and scale, CAN speed scale and latency, steering, standstill, turn speeds). "comma"
// is the car of the real comma2k19 segment; "phone-urban" the second real drive of issue 12 (the
// BMW drive) with a wobblier phone than it shows, "phone-bmw" with the BMW's own phone gyro
// (docs/synthetic-data.md gives every number's source).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "synth/sensors.hpp"
#include "synth/vehicle.hpp"

namespace gnssguard::synth {

/// How one route's car differs from the profile's (1 sigma, normal): what a real car changes from
/// one drive to the next. A steering-angle sensor zeroes itself at every ignition (the offset);
/// load, tyres and their pressure move the effective ratio and the understeer.
struct RouteVariation {
  double steering_offset_sigma_deg = 0.0;
  double steering_ratio_sigma = 0.0;  ///< relative
  double understeer_gradient_sigma_rad_per_mps2 = 0.0;
};

struct SynthProfile {
  std::string name = "comma";
  VehicleParameters vehicle;
  DriverParameters driver;
  SensorParameters sensors;
  RouteVariation route_variation;
};

/// `profile` with one route's draw of RouteVariation (its own random stream of `route_seed`, so no
/// other draw of the route changes); the understeer gradient is kept at or above 0.
SynthProfile drawn_for_route(SynthProfile profile, std::uint64_t route_seed);

/// The car of the real comma2k19 segment: the parameter structs' defaults (measured there) with the
/// steering a real car reports (its ratio, understeer, yaw lag and per-route variation).
SynthProfile comma_profile();

const std::vector<std::string>& profile_names();

/// The named profile; an unknown name is a ConfigError naming `key`.
SynthProfile named_profile(const std::string& name, const std::string& manifest_file, const std::string& key);

/// Reads `profile` and the override keys of one [synth] or [[synth.drive]] table (see
/// profile_override_keys()) on top of `base`; values out of range are ConfigErrors naming the key.
SynthProfile read_profile(ManifestSection& section, const SynthProfile& base);

/// The keys read_profile accepts besides `profile`.
const std::vector<std::string>& profile_override_keys();

}  // namespace gnssguard::synth
