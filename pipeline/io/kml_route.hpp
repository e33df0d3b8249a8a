// KML routes (KML 2.2, OGC 07-147r2): the first LineString of a file as a polyline, and the tool's
// one KML writer, used for spoofed routes (attack-inject) and road branches (synth --write-kml).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "geo/lat_lon.hpp"

namespace gnssguard {

/// Reads the first LineString/coordinates ("lon,lat[,alt]" tuples separated by whitespace). Throws
/// DataError naming the file on broken XML (with pugixml's byte offset), a missing LineString,
/// fewer than 2 points, or coordinates out of range or NaN.
std::vector<LatLonDeg> read_kml_route(const std::filesystem::path& path);

/// A KML Document named `name` (with `description` when it is not empty) holding one Placemark
/// named `name` with the LineString of `route` as "lon,lat,0" tuples at 17 significant digits, so
/// read_kml_route gives the same points back. Deterministic text.
std::string kml_route_text(const std::vector<LatLonDeg>& route, const std::string& name,
                           const std::string& description = "");

/// Writes kml_route_text to `path`. Throws DataError when the file cannot be written or the route
/// is invalid (as read_kml_route would reject it).
void write_kml_route(const std::filesystem::path& path, const std::vector<LatLonDeg>& route,
                     const std::string& name = "spoofed route", const std::string& description = "");

}  // namespace gnssguard
