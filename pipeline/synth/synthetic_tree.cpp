// Writing the synthetic comma2k19-shaped tree, one segment at a time.
#include "synth/synthetic_tree.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/npy.hpp"

namespace gnssguard::synth {
namespace {

constexpr double kFirstRouteUtcS = 1559577600.0;  // 2019-06-03T16:00:00Z
constexpr double kRouteSpacingS = 7200.0;
constexpr double kTruthTailS = 1.0;  // truth kept from the previous segment (the GNSS log lags its fix)
constexpr double kTruthLeadS = 0.1;  // truth simulated past the segment end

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
double write_route(const SynthOptions& options, const SynthProfile& drive_profile, const Road& road,
                   int route_index, int first_segment, int segment_count,
                   const std::filesystem::path& route_dir, SynthSummary& summary,
                   const std::filesystem::path& final_route_dir) {
  const Route route = plan_route(options.seed, route_index, road);
  const std::uint64_t route_seed = mix_seed(options.seed, 2000 + static_cast<std::uint64_t>(route_index));
  const SynthProfile profile = drawn_for_route(drive_profile, route_seed);  // this route's car
  const Geodetic origin{road.origin_lat_deg, road.origin_lon_deg, road.origin_alt_m};
  DriveSimulator car(road, profile.vehicle, profile.driver, route_seed, route.boot_start_s - kTruthTailS,
                     route.start_station_m);
  VehicleSensors vehicle_sensors(profile.sensors, route_seed, route.boot_start_s);
  GnssAndPoseModel gnss(profile.sensors, route_seed, origin,
                        RouteClock{route.utc_start_s - route.boot_start_s}, route.boot_start_s);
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
    if (options.progress) options.progress(first_segment + k + 1, options.total_segments());
  }
  return car.station_m() - start_station_m;
}

void check_positive(long long value, const std::string& file, const std::string& key, long long max) {
  if (value < 1 || value > max) {
    throw ConfigError(file, key, fmt::format("{} is outside [1, {}]", value, max));
  }
}

void check_dongle(const std::string& dongle, const std::string& file, const std::string& key) {
  const bool hex = std::all_of(dongle.begin(), dongle.end(),
                               [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; });
  if (!dongle.empty() && (dongle.size() != 16 || !hex)) {
    throw ConfigError(file, key, fmt::format("\"{}\" is not 16 hex digits (a comma2k19 dongle id)", dongle));
  }
}

SynthDrive read_drive(ManifestSection& table, const SynthOptions& defaults, std::size_t index) {
  SynthDrive drive;
  drive.name = table.string("name", fmt::format("drive{}", index));
  drive.road = table.string("road", defaults.road);
  if (!table.has("segments"))
    throw ConfigError(table.file(), table.key_name("segments"), "required in every [[synth.drive]]");
  drive.segments = static_cast<int>(table.integer("segments", 1, 1, 100000));
  drive.dongle = table.string("dongle", "");
  check_dongle(drive.dongle, table.file(), table.key_name("dongle"));
  drive.profile = read_profile(table, defaults.profile);
  table.finish();
  return drive;
}

}  // namespace

std::string route_folder_name(std::uint64_t seed, int route_index, const std::string& dongle) {
  RandomStream rng(mix_seed(seed, 1000 + static_cast<std::uint64_t>(route_index)), 1);
  const auto utc_start = static_cast<std::time_t>(kFirstRouteUtcS + kRouteSpacingS * route_index +
                                                  std::floor(rng.uniform(0.0, 3600.0)));
  const std::string dongle_id = dongle.empty() ? fmt::format("{:016x}", mix_seed(seed, 7)) : dongle;
  return fmt::format("{}|{:%Y-%m-%d--%H-%M-%S}", dongle_id, fmt::gmtime(utc_start));
}

std::vector<SynthDrive> SynthOptions::resolved_drives() const {
  if (!drives.empty()) return drives;
  return {SynthDrive{"", road, profile, segments, ""}};
}

int SynthOptions::total_segments() const {
  int total = 0;
  for (const SynthDrive& drive : resolved_drives()) total += drive.segments;
  return total;
}

SynthOptions SynthOptions::from_manifest(ManifestSection& section) {
  SynthOptions options;
  options.manifest_file = section.file();
  options.road = section.string("road", options.road);
  options.roads_dir = section.string("roads_dir", options.roads_dir.string());
  options.segments = static_cast<int>(section.integer("segments", options.segments, 1, 100000));
  options.segments_per_route =
      static_cast<int>(section.integer("segments_per_route", options.segments_per_route, 1, 10000));
  options.routes_per_chunk =
      static_cast<int>(section.integer("routes_per_chunk", options.routes_per_chunk, 1, 100000));
  options.seed = static_cast<std::uint64_t>(section.integer("seed", static_cast<long long>(options.seed), 0));
  options.duration_s = section.number("duration_s", options.duration_s, 5.0, 3600.0);
  options.overwrite = section.boolean("overwrite", options.overwrite);
  options.profile = read_profile(section, options.profile);
  std::vector<ManifestSection> drive_tables = section.tables("drive");
  for (std::size_t d = 0; d < drive_tables.size(); ++d)
    options.drives.push_back(read_drive(drive_tables[d], options, d));
  if (!options.drives.empty() && section.has("segments")) {
    throw ConfigError(section.file(), section.key_name("segments"),
                      "give segments in each [[synth.drive]], not in [synth]");
  }
  section.finish();
  options.validate();
  return options;
}

void SynthOptions::validate() const {
  check_positive(segments, manifest_file, "synth.segments", 100000);
  check_positive(segments_per_route, manifest_file, "synth.segments_per_route", 10000);
  check_positive(routes_per_chunk, manifest_file, "synth.routes_per_chunk", 100000);
  if (!(duration_s >= 5.0 && duration_s <= 3600.0)) {
    throw ConfigError(manifest_file, "synth.duration_s", fmt::format("{} is outside [5, 3600]", duration_s));
  }
  std::vector<std::string> dongles;
  for (std::size_t d = 0; d < drives.size(); ++d) {
    const SynthDrive& drive = drives[d];
    const std::string key = fmt::format("synth.drive[{}]", d);
    check_positive(drive.segments, manifest_file, key + ".segments", 100000);
    check_dongle(drive.dongle, manifest_file, key + ".dongle");
    if (!drive.dongle.empty() && std::find(dongles.begin(), dongles.end(), drive.dongle) != dongles.end()) {
      throw ConfigError(manifest_file, key + ".dongle",
                        fmt::format("\"{}\" is given to two drives", drive.dongle));
    }
    dongles.push_back(drive.dongle);
  }
}

SynthSummary write_synthetic_tree(const SynthOptions& options) {
  options.validate();
  // Not a manifest setting: the stage's --out.
  if (options.output_dir.empty()) throw ConfigError(options.manifest_file, "--out", "empty (give --out DIR)");
  const std::filesystem::path final_dir = std::filesystem::absolute(options.output_dir).lexically_normal();
  if (std::filesystem::exists(final_dir) && !options.overwrite) {
    throw DataError(final_dir.string(), "", "output folder exists (remove it or set synth.overwrite)");
  }
  PartialFolder partial(final_dir);  // killed synths' folders go first
  const std::filesystem::path& partial_dir = partial.path();
  SynthSummary summary;
  // Route indices run on across drives, so every route has its own seeds, start time and folder.
  int route_index = 0;
  int segments_done = 0;
  const std::vector<SynthDrive> drives = options.resolved_drives();
  for (std::size_t d = 0; d < drives.size(); ++d) {
    const SynthDrive& drive = drives[d];
    const Road road = load_road(resolve_road_path(drive.road, options.roads_dir));
    const std::string dongle = !drive.dongle.empty() || d == 0
                                   ? drive.dongle
                                   : fmt::format("{:016x}", mix_seed(options.seed, 7 + d));
    for (int first = 0; first < drive.segments; first += options.segments_per_route, ++route_index) {
      const int count = std::min(options.segments_per_route, drive.segments - first);
      const std::filesystem::path relative =
          std::filesystem::path(fmt::format("Chunk_{}", route_index / options.routes_per_chunk + 1)) /
          route_folder_name(options.seed, route_index, dongle);
      summary.distance_driven_m += write_route(options, drive.profile, road, route_index, segments_done,
                                               count, partial_dir / relative, summary, final_dir / relative);
      segments_done += count;
    }
  }
  partial.commit();
  return summary;
}

}  // namespace gnssguard::synth
