// Spoofed-route files: read a polyline from KML, GPX or CSV, and write one as KML. The paper drew
// its spoofed exit ramp in Google Maps and exported KML (Dasgupta et al., TRB 2021, Section 4).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "geo/lat_lon.hpp"

namespace gnssguard {

/// Reads the route by extension (case-insensitive): .kml (first LineString/coordinates,
/// "lon,lat[,alt]" tuples separated by whitespace), .gpx (trkpt, else rtept, lat/lon attributes),
/// .csv (header naming lat/lon or latitude/longitude columns). Throws DataError naming the file on
/// broken XML (with pugixml's byte offset), a missing LineString or track, fewer than 2 points,
/// coordinates out of range or NaN, or an unknown extension.
std::vector<LatLonDeg> read_route(const std::filesystem::path& path);

std::vector<LatLonDeg> read_kml_route(const std::filesystem::path& path);
std::vector<LatLonDeg> read_gpx_route(const std::filesystem::path& path);
std::vector<LatLonDeg> read_csv_route(const std::filesystem::path& path);

/// The tool's one KML writer (KML 2.2, OGC 07-147r2): a Document named `name` (with `description`
/// when it is not empty) holding one Placemark named `name` with the LineString of `route` as
/// "lon,lat,0" tuples at 17 significant digits, so read_route gives the same points back.
/// Deterministic text.
std::string kml_route_text(const std::vector<LatLonDeg>& route, const std::string& name,
                           const std::string& description = "");

/// Writes kml_route_text to `path`. Throws DataError when the file cannot be written or the route
/// is invalid (as read_route would reject it).
void write_kml_route(const std::filesystem::path& path, const std::vector<LatLonDeg>& route,
                     const std::string& name = "spoofed route", const std::string& description = "");

/// Checks what read_route guarantees: at least 2 points, all finite and in range. `file` names the
/// source in the DataError.
void validate_route(const std::vector<LatLonDeg>& route, const std::string& file);

}  // namespace gnssguard
