// Writing the synthetic comma2k19-shaped tree, one segment at a time.
#include "synth/synthetic_tree.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/npy.hpp"

namespace gnssguard::synth {
namespace {

constexpr double kFirstRouteUtcS = 1559577600.0;  // 2019-06-03T16:00:00Z
constexpr double kRouteSpacingS = 7200.0;
constexpr double kTruthTailS = 1.0;     // truth kept from the previous segment (the GNSS log lags its fix)
constexpr double kTruthLeadS = 0.1;     // truth simulated past the segment end

struct Route {
  double utc_start_s = 0.0;
  double boot_start_s = 0.0;
  double start_station_m = 0.0;
};

Route plan_route(std::uint64_t seed, int route_index, const Road& road) {
  RandomStream rng(mix_seed(seed, 1000 + static_cast<std::uint64_t>(route_index)), 1);
  Route route;
  route.utc_start_s = kFirstRouteUtcS + kRouteSpacingS * route_index + std::floor(rng.uniform(0.0, 3600.0));
  route.boot_start_s = std::round(rng.uniform(300.0, 3000.0) * 1000.0) / 1000.0;
  route.start_station_m = std::floor(rng.uniform(0.0, road.length_m()));
  return route;
}

void write_segment(const SegmentArrays& arrays, const std::filesystem::path& dir) {
  for (const auto& [name, stream] : arrays.streams) {
    std::filesystem::create_directories(dir / name);
    write_npy(dir / name / "t", stream.t);
    write_npy(dir / name / "value", stream.value);
  }
  std::filesystem::create_directories(dir / "global_pose");
  for (const auto& [name, array] : arrays.global_pose) write_npy(dir / name, array);
}

// Drives one route segment by segment, writing each as soon as it is generated.
double write_route(const SynthOptions& options, const Road& road, int route_index, int first_segment,
                   int segment_count, const std::filesystem::path& route_dir, SynthSummary& summary,
                   const std::filesystem::path& final_route_dir) {
  const Route route = plan_route(options.seed, route_index, road);
  const std::uint64_t route_seed = mix_seed(options.seed, 2000 + static_cast<std::uint64_t>(route_index));
  const Geodetic origin{road.origin_lat_deg, road.origin_lon_deg, road.origin_alt_m};
  DriveSimulator car(road, options.vehicle, options.driver, route_seed, route.boot_start_s - kTruthTailS,
                     route.start_station_m);
  VehicleSensors vehicle_sensors(options.sensors, route_seed, route.boot_start_s);
  GnssAndPoseModel gnss(options.sensors, route_seed, origin, RouteClock{route.utc_start_s - route.boot_start_s},
                        route.boot_start_s);
  const double start_station_m = car.station_m();
  std::vector<TrueState> tail{car.state()};
  for (int k = 0; k < segment_count; ++k) {
    const double t_end_s = route.boot_start_s + options.duration_s * (k + 1);
    std::vector<TrueState> states = std::move(tail);
    std::vector<TrueState> fresh = car.run_until(t_end_s + kTruthLeadS);
    states.insert(states.end(), fresh.begin(), fresh.end());
    const auto keep_from = std::lower_bound(states.begin(), states.end(), t_end_s - kTruthTailS,
                                            [](const TrueState& s, double t) { return s.t_s < t; });
    tail.assign(keep_from, states.end());
    const TrajectoryWindow truth(std::move(states));
    SegmentArrays arrays;
    vehicle_sensors.generate(truth, t_end_s - options.duration_s, t_end_s, arrays);
    gnss.generate(truth, t_end_s, arrays);
    const std::string segment_name = std::to_string(k);
    write_segment(arrays, route_dir / segment_name);
    summary.segment_dirs.push_back(final_route_dir / segment_name);
    if (options.progress) options.progress(first_segment + k + 1, options.segments);
  }
  return car.station_m() - start_station_m;
}

void check_positive(long long value, const char* key, long long max) {
  if (value < 1 || value > max) {
    throw ConfigError("", fmt::format("synth.{}", key), fmt::format("{} is outside [1, {}]", value, max));
  }
}

}  // namespace

std::string route_folder_name(std::uint64_t seed, int route_index) {
  const std::uint64_t dongle = mix_seed(seed, 7);
  RandomStream rng(mix_seed(seed, 1000 + static_cast<std::uint64_t>(route_index)), 1);
  const auto utc_start = static_cast<std::time_t>(kFirstRouteUtcS + kRouteSpacingS * route_index +
                                                  std::floor(rng.uniform(0.0, 3600.0)));
  return fmt::format("{:016x}|{:%Y-%m-%d--%H-%M-%S}", dongle, fmt::gmtime(utc_start));
}

SynthOptions SynthOptions::from_manifest(ManifestSection& section) {
  SynthOptions options;
  options.road = section.string("road", options.road);
  options.roads_dir = section.string("roads_dir", options.roads_dir.string());
  options.segments = static_cast<int>(section.integer("segments", options.segments, 1, 100000));
  options.segments_per_route =
      static_cast<int>(section.integer("segments_per_route", options.segments_per_route, 1, 10000));
  options.routes_per_chunk = static_cast<int>(section.integer("routes_per_chunk", options.routes_per_chunk, 1, 100000));
  options.seed = static_cast<std::uint64_t>(section.integer("seed", static_cast<long long>(options.seed), 0));
  options.duration_s = section.number("duration_s", options.duration_s, 5.0, 3600.0);
  options.overwrite = section.boolean("overwrite", options.overwrite);
  section.finish();
  return options;
}

void SynthOptions::validate() const {
  check_positive(segments, "segments", 100000);
  check_positive(segments_per_route, "segments_per_route", 10000);
  check_positive(routes_per_chunk, "routes_per_chunk", 100000);
  if (!(duration_s >= 5.0 && duration_s <= 3600.0)) {
    throw ConfigError("", "synth.duration_s", fmt::format("{} is outside [5, 3600]", duration_s));
  }
  if (output_dir.empty()) throw ConfigError("", "synth.output_dir", "empty (give --out DIR)");
}

SynthSummary write_synthetic_tree(const SynthOptions& options) {
  options.validate();
  const Road road = load_road(resolve_road_path(options.road, options.roads_dir));
  const std::filesystem::path final_dir = std::filesystem::absolute(options.output_dir).lexically_normal();
  if (std::filesystem::exists(final_dir) && !options.overwrite) {
    throw DataError(final_dir.string(), "", "output folder exists (remove it or set synth.overwrite)");
  }
  PartialFolder partial(final_dir);  // killed synths' folders go first
  const std::filesystem::path& partial_dir = partial.path();
  SynthSummary summary;
  const int routes = (options.segments + options.segments_per_route - 1) / options.segments_per_route;
  for (int r = 0; r < routes; ++r) {
    const int first_segment = r * options.segments_per_route;
    const int count = std::min(options.segments_per_route, options.segments - first_segment);
    const std::filesystem::path relative =
        std::filesystem::path(fmt::format("Chunk_{}", r / options.routes_per_chunk + 1)) / route_folder_name(options.seed, r);
    summary.distance_driven_m += write_route(options, road, r, first_segment, count, partial_dir / relative, summary,
                                             final_dir / relative);
  }
  partial.commit();
  return summary;
}

}  // namespace gnssguard::synth
