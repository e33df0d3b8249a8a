// Reading spoofed tracks for detect: attacks.h5-layout files and route files.
#include "detection/tracks/external_trace.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "geo/haversine.hpp"
#include "io/hdf5_reader.hpp"
#include "schema/attacks_file.hpp"

namespace gnssguard {

using namespace attacks_file;  // the attacks.h5 layout

namespace {

/// Reported speed of each attacked fix: the fake's own next step / dt (the previous one on the last
/// attacked fix), exactly as inject_attack reports it, so a trace equal to an injected track is
/// equal in every column.
void set_spoofer_speed(const AlignedSegment& segment, SpoofedTrack& track) {
  const Eigen::Index n = segment.fix_count();
  for (Eigen::Index i = track.onset_fix; i < n && track.attacked[static_cast<std::size_t>(i)]; ++i) {
    const bool has_next = i + 1 < n && segment.dt_s[i] > 0;
    track.speed_mps[i] = has_next ? haversine_distance_m(track.lat_deg[i], track.lon_deg[i],
                                                         track.lat_deg[i + 1], track.lon_deg[i + 1]) /
                                        segment.dt_s[i]
                                  : (i > track.onset_fix ? track.speed_mps[i - 1] : 0.0);
  }
}

/// Every fix is checked, not only the attacked ones: the detectors read the whole track.
void check_coordinates(const SpoofedTrack& track, const std::string& file, const std::string& group) {
  for (Eigen::Index i = 0; i < track.lat_deg.size(); ++i) {
    const double lat = track.lat_deg[i], lon = track.lon_deg[i];
    if (!(std::abs(lat) <= 90.0) || !(std::abs(lon) <= 180.0)) {
      throw DataError(
          file, group + "/" + kSpoofedLatDeg,
          fmt::format("fix {}: ({}, {}) is not a latitude in [-90, 90] and a longitude in [-180, 180]", i,
                      lat, lon));
    }
  }
}

}  // namespace

std::vector<ScenarioTrack> read_attack_tracks(const std::filesystem::path& file,
                                              const std::vector<AlignedSegment>& segments,
                                              const std::string& name_prefix) {
  const Hdf5Reader reader(file);
  if (!reader.has(kScenarios))
    throw DataError(file.string(), kScenarios,
                    "no /scenarios group: not the attacks.h5 layout (docs/hdf5-schema.md)");
  std::vector<ScenarioTrack> tracks;
  for (const std::string& id : reader.members(kScenarios)) {
    const std::string group = attack_scenario_path(id);
    for (const char* dataset : {kSpoofedLatDeg, kSpoofedLonDeg, kAttacked}) {
      if (!reader.has(attack_scenario_path(id, dataset)))
        throw DataError(file.string(), group,
                        fmt::format("no dataset {} (attacks.h5 layout, docs/hdf5-schema.md)", dataset));
    }
    ScenarioTrack scenario;
    scenario.source = file.string();
    scenario.id = id;
    scenario.name = name_prefix + reader.optional_string_attribute(group, "name").value_or(id);
    const std::int64_t segment = reader.integer_attribute(group, "segment");
    if (segment < 0 || static_cast<std::size_t>(segment) >= segments.size()) {
      throw DataError(file.string(), group,
                      fmt::format("segment {} not in align.h5 (it has {})", segment, segments.size()));
    }
    scenario.segment = static_cast<std::size_t>(segment);
    if (const auto base_name = reader.optional_string_attribute(group, "base_name")) {
      scenario.drawn = OnsetDrawInfo{*base_name, reader.integer_attribute(group, "draw"),
                                     reader.string_attribute(group, "condition"),
                                     reader.number_attribute(group, "cross_track_rate_mps")};
    }
    const AlignedSegment& clean = segments[scenario.segment];
    const Eigen::Index fixes = clean.fix_count();
    // read_vector checks the size: a trace shorter or longer than its segment is refused there.
    SpoofedTrack& track = scenario.track;
    track.lat_deg = reader.read_vector(attack_scenario_path(id, kSpoofedLatDeg), fixes);
    track.lon_deg = reader.read_vector(attack_scenario_path(id, kSpoofedLonDeg), fixes);
    track.attacked = reader.read_uint8(attack_scenario_path(id, kAttacked), fixes);
    track.onset_fix = reader.integer_attribute(group, "onset_fix");
    if (track.onset_fix < 0 || track.onset_fix >= fixes) {
      throw DataError(
          file.string(), group,
          fmt::format("onset_fix {} is outside segment {} ({} fixes)", track.onset_fix, segment, fixes));
    }
    if (std::count(track.attacked.begin(), track.attacked.end(), 1) == 0) {
      throw DataError(file.string(), attack_scenario_path(id, kAttacked),
                      "no fix is flagged as attacked (1): nothing to detect");
    }
    if (reader.has(attack_scenario_path(id, kTBootS))) {
      const Eigen::VectorXd t_boot_s = reader.read_vector(attack_scenario_path(id, kTBootS), fixes);
      if ((t_boot_s - clean.t_boot_s).cwiseAbs().maxCoeff() > 1e-6) {
        throw DataError(
            file.string(), attack_scenario_path(id, kTBootS),
            fmt::format("differs from segment {} of align.h5: the track was made for another drive",
                        segment));
      }
    }
    check_coordinates(track, file.string(), group);
    if (reader.has(attack_scenario_path(id, kSpoofedSpeedMps))) {
      track.speed_mps = reader.read_vector(attack_scenario_path(id, kSpoofedSpeedMps), fixes);
    } else {
      track.speed_mps = clean.gnss_speed_mps;
      set_spoofer_speed(clean, track);
    }
    tracks.push_back(std::move(scenario));
  }
  if (tracks.empty()) throw DataError(file.string(), kScenarios, "no scenario groups");
  return tracks;
}

Eigen::Index route_trace_onset_fix(const AlignedSegment& segment, const std::vector<LatLonDeg>& route,
                                   const std::optional<double>& onset_s, const std::string& file) {
  const Eigen::Index n = segment.fix_count();
  if (n < 2)
    throw DataError(file, "segment", fmt::format("the segment has {} fixes; a trace needs at least 2", n));
  if (onset_s) {
    const double t_onset = segment.t_boot_s[0] + *onset_s;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (segment.t_boot_s[i] >= t_onset) return i;
    }
    throw DataError(file, "onset_s",
                    fmt::format("onset {} s is past the segment's last fix ({:.1f} s)", *onset_s,
                                segment.t_boot_s[n - 1] - segment.t_boot_s[0]));
  }
  const NearestFix start = nearest_fix(segment, route.front());
  if (start.distance_m > kRouteStartToleranceM) {
    throw DataError(file, "onset_s",
                    fmt::format("the segment passes the trace's first point at {:.0f} m at best (> {} m): "
                                "give the onset (--onset-s)",
                                start.distance_m, kRouteStartToleranceM));
  }
  return start.index;
}

SpoofedTrack route_trace_track(const AlignedSegment& segment, const std::vector<LatLonDeg>& route,
                               Eigen::Index onset_fix, const std::string& file) {
  validate_route(route, file);
  const Eigen::Index n = segment.fix_count();
  const auto vertices = static_cast<Eigen::Index>(route.size());
  if (onset_fix < 0 || onset_fix + vertices > n) {
    throw DataError(
        file, "trace",
        fmt::format(
            "{} vertices (one per fix) do not fit in the segment: it has {} fixes from the onset fix {} on",
            vertices, std::max<Eigen::Index>(n - onset_fix, 0), onset_fix));
  }
  SpoofedTrack track{segment.lat_deg, segment.lon_deg, segment.gnss_speed_mps,
                     std::vector<std::uint8_t>(static_cast<std::size_t>(n), 0), onset_fix};
  for (Eigen::Index k = 0; k < vertices; ++k) {
    track.lat_deg[onset_fix + k] = route[static_cast<std::size_t>(k)].lat_deg;
    track.lon_deg[onset_fix + k] = route[static_cast<std::size_t>(k)].lon_deg;
    track.attacked[static_cast<std::size_t>(onset_fix + k)] = 1;
  }
  set_spoofer_speed(segment, track);
  return track;
}

std::vector<ScenarioTrack> read_external_trace(const ExternalTrace& trace,
                                               const std::vector<AlignedSegment>& segments) {
  std::string extension = trace.file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string name = trace.name.empty() ? "trace:" + trace.file.stem().string() : trace.name;
  std::error_code error;
  if (!std::filesystem::exists(trace.file, error))
    throw DataError(trace.file.string(), "", "cannot open the trace: no such file");
  if (extension == ".h5" || extension == ".hdf5") {
    if (trace.segment || trace.onset_s) {
      throw ConfigError(
          trace.file.string(), "segment/onset_s",
          "an attacks.h5-layout trace names the segment and onset of each scenario itself; leave them out");
    }
    return read_attack_tracks(trace.file, segments, name + "/");
  }
  if (!trace.segment)
    throw ConfigError(trace.file.string(), "segment",
                      "a route trace needs the segment (index in align.h5) it is played against");
  if (*trace.segment >= segments.size()) {
    throw ConfigError(
        trace.file.string(), "segment",
        fmt::format("segment {} does not exist (align.h5 has {})", *trace.segment, segments.size()));
  }
  const AlignedSegment& segment = segments[*trace.segment];
  const std::vector<LatLonDeg> route = read_route(trace.file);
  ScenarioTrack scenario;
  scenario.name = name;
  scenario.source = trace.file.string();
  scenario.segment = *trace.segment;
  scenario.track = route_trace_track(
      segment, route, route_trace_onset_fix(segment, route, trace.onset_s, trace.file.string()),
      trace.file.string());
  return {std::move(scenario)};
}

}  // namespace gnssguard
