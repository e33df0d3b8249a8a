// Spoofed tracks scored by detect: the scenarios of attacks.h5, and external traces a researcher
// brings (issue #5 item 5): a route file (KML/GPX/CSV, read by io/route_file) or an HDF5 file
// with the attacks.h5 layout, played against one segment of align.h5. Both become the same
// SpoofedTrack, so they go through the same detectors, thresholds and metrics.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "attack/scenario.hpp"
#include "io/route_file.hpp"
#include "schema/aligned_segment.hpp"

namespace gnssguard {

/// A scenario attack-inject drew at one of many onsets (attacks.h5's base_name, draw, condition and
/// cross_track_rate_mps attributes).
struct OnsetDrawInfo {
  std::string base_name;  ///< the attack with its strength: what the draws are summarised by
  std::int64_t draw = 0;
  std::string condition;              ///< standing, straight or turning at the onset
  double cross_track_rate_mps = NAN;  ///< a constant drift across the course; NaN otherwise
};

/// A spoofed track on one segment, with where it came from.
struct ScenarioTrack {
  std::string name;    ///< row label in detect.h5 /results
  std::string source;  ///< the file it was read from
  std::string id;      ///< its group name under /scenarios there ("" for a route file)
  std::size_t segment = 0;
  SpoofedTrack track;
  std::optional<OnsetDrawInfo> drawn = std::nullopt;  ///< set for a drawn scenario of attacks.h5
};

/// An external trace as given on the command line (--trace) or in [[detect.trace]].
struct ExternalTrace {
  std::filesystem::path file;
  std::optional<std::size_t>
      segment;  ///< route files: required; attacks.h5 layout: each scenario names its own
  std::optional<double>
      onset_s;  ///< route files: onset after the segment's first fix; else the fix nearest the first vertex
  std::string name;  ///< "": "trace:<file stem>"
};

/// Reads every /scenarios/<k> group of an attacks.h5-layout file (attack-inject's output or a
/// researcher's own). Required per group: attrs `segment`, `onset_fix`; datasets `spoofed_lat_deg`,
/// `spoofed_lon_deg`, `attacked` with one value per fix of that segment. Optional: attr `name`
/// (else the group name), `spoofed_speed_mps` (else the track's own step / dt), `t_boot_s`
/// (checked against align.h5, so a trace made for another drive is refused). Names get
/// `name_prefix`. Throws DataError naming the file and group: no /scenarios, a missing or
/// mis-sized dataset, a segment not in align.h5, an onset outside the segment or on an unattacked
/// fix, coordinates out of range or NaN on an attacked fix.
std::vector<ScenarioTrack> read_attack_tracks(const std::filesystem::path& file,
                                              const std::vector<AlignedSegment>& segments,
                                              const std::string& name_prefix = "");

/// A route as a spoofed track, one vertex per fix from `onset_fix` on (the paper's naive spoofer;
/// the file's own timestamps, if any, are not used: route_file reads positions only, and a fix
/// rate is what the receiver reports anyway). The attack lasts as many fixes as the route has
/// vertices; later fixes are clean again (attacked = 0). Reported speed: the fake's step / dt, as
/// inject_attack does. Throws DataError naming `file` when the route has fewer than 2 vertices
/// or does not fit in the segment after the onset fix.
SpoofedTrack route_trace_track(const AlignedSegment& segment, const std::vector<LatLonDeg>& route,
                               Eigen::Index onset_fix, const std::string& file);

/// The onset fix of a route trace: the first fix at or after t_boot_s[0] + onset_s, or, without
/// onset_s, the fix nearest the route's first vertex (DataError naming `file` beyond
/// kRouteStartToleranceM, or when onset_s is past the last fix).
Eigen::Index route_trace_onset_fix(const AlignedSegment& segment, const std::vector<LatLonDeg>& route,
                                   const std::optional<double>& onset_s, const std::string& file);

/// Reads one external trace: .h5/.hdf5 as the attacks.h5 layout (names "<name>/<scenario name>"),
/// anything else as a route file (.kml/.gpx/.csv). ConfigError for settings that do not apply
/// (segment/onset on an HDF5 trace, no segment for a route file), DataError for bad contents.
std::vector<ScenarioTrack> read_external_trace(const ExternalTrace& trace,
                                               const std::vector<AlignedSegment>& segments);

}  // namespace gnssguard
