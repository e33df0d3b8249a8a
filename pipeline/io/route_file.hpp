// Spoofed-route files: a polyline read from KML, GPX or CSV by extension. The paper drew its spoofed
// exit ramp in Google Maps and exported KML (Dasgupta et al., TRB 2021, Section 4). The KML format
// itself (reader and writer) is io/kml_route.hpp.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "geo/lat_lon.hpp"

namespace pugi {
class xml_document;
}

namespace gnssguard {

/// Reads the route by extension (case-insensitive): .kml (first LineString/coordinates,
/// "lon,lat[,alt]" tuples separated by whitespace), .gpx (trkpt, else rtept, lat/lon attributes),
/// .csv (header naming lat/lon or latitude/longitude columns). Throws DataError naming the file on
/// broken XML (with pugixml's byte offset), a missing LineString or track, fewer than 2 points,
/// coordinates out of range or NaN, or an unknown extension.
std::vector<LatLonDeg> read_route(const std::filesystem::path& path);

std::vector<LatLonDeg> read_gpx_route(const std::filesystem::path& path);
std::vector<LatLonDeg> read_csv_route(const std::filesystem::path& path);

/// The parts the XML route readers (GPX here, KML in io/kml_route.cpp) share. load_route_xml throws
/// DataError naming the file when it cannot be opened or is broken XML (with pugixml's byte offset);
/// parse_route_number, when `token` is not entirely a number (so "12abc" is an error, not 12).
pugi::xml_document load_route_xml(const std::filesystem::path& path);
double parse_route_number(const std::string& token, const std::string& file, const std::string& what);

/// Checks what read_route guarantees: at least 2 points, all finite and in range. `file` names the
/// source in the DataError.
void validate_route(const std::vector<LatLonDeg>& route, const std::string& file);

}  // namespace gnssguard
