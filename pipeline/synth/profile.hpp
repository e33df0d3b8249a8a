// Receiver and vehicle profiles of the synthetic drives: the sensor, car and driver parameters that
// make one car's drive differ from another's (position quantisation, dropped epochs, gyro rate,
// noise, bias and scale, CAN speed scale and latency, standstill, turn speeds). "comma" is the
// car of the real comma2k19 segment (today's defaults, unchanged); "phone-urban" the second real
// drive of issue 12 (docs/synthetic-data.md gives every number's source).
#pragma once

#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "synth/sensors.hpp"
#include "synth/vehicle.hpp"

namespace gnssguard::synth {

struct SynthProfile {
  std::string name = "comma";
  VehicleParameters vehicle;
  DriverParameters driver;
  SensorParameters sensors;
};

const std::vector<std::string>& profile_names();

/// The named profile; an unknown name is a ConfigError naming `key`.
SynthProfile named_profile(const std::string& name, const std::string& manifest_file, const std::string& key);

/// Reads `profile` and the override keys of one [synth] or [[synth.drive]] table (see
/// profile_override_keys()) on top of `base`; values out of range are ConfigErrors naming the key.
SynthProfile read_profile(ManifestSection& section, const SynthProfile& base);

/// The keys read_profile accepts besides `profile`.
const std::vector<std::string>& profile_override_keys();

}  // namespace gnssguard::synth
