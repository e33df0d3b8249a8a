// Reading spoofed-route polylines (GPX, CSV; KML in kml_route.cpp) with pugixml.
#include "io/route_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <pugixml.hpp>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/split_fields.hpp"
#include "io/kml_route.hpp"

namespace gnssguard {
namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n\"");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r\n\"");
  return text.substr(first, last - first + 1);
}

}  // namespace

pugi::xml_document load_route_xml(const std::filesystem::path& path) {
  pugi::xml_document document;
  const pugi::xml_parse_result result = document.load_file(path.c_str());
  if (result.status == pugi::status_file_not_found || result.status == pugi::status_io_error) {
    throw DataError(path.string(), "", "cannot open file");
  }
  if (!result) {
    throw DataError(path.string(), "",
                    fmt::format("broken XML at byte offset {}: {}", result.offset, result.description()));
  }
  return document;
}

double parse_route_number(const std::string& token, const std::string& file, const std::string& what) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != token.size()) {
    throw DataError(file, what, fmt::format("expected a number, got '{}'", token));
  }
  return value;
}

void validate_route(const std::vector<LatLonDeg>& route, const std::string& file) {
  if (route.size() < 2) {
    throw DataError(file, "route", fmt::format("expected at least 2 points, got {}", route.size()));
  }
  for (std::size_t i = 0; i < route.size(); ++i) {
    const LatLonDeg& p = route[i];
    if (!(std::abs(p.lat_deg) <= 90.0) || !(std::abs(p.lon_deg) <= 180.0)) {
      throw DataError(file, "route",
                      fmt::format("point {}: lat {} lon {} out of range (|lat| <= 90, |lon| <= 180)", i,
                                  p.lat_deg, p.lon_deg));
    }
  }
}

std::vector<LatLonDeg> read_gpx_route(const std::filesystem::path& path) {
  const pugi::xml_document document = load_route_xml(path);
  pugi::xpath_node_set points = document.select_nodes("//*[local-name()='trkpt']");
  if (points.empty()) points = document.select_nodes("//*[local-name()='rtept']");
  if (points.empty()) throw DataError(path.string(), "trk/rte", "no trkpt or rtept points");
  std::vector<LatLonDeg> route;
  for (const pugi::xpath_node& point : points) {
    const pugi::xml_attribute lat = point.node().attribute("lat");
    const pugi::xml_attribute lon = point.node().attribute("lon");
    if (!lat || !lon) throw DataError(path.string(), point.node().name(), "missing lat or lon attribute");
    route.push_back({parse_route_number(lat.value(), path.string(), "lat"),
                     parse_route_number(lon.value(), path.string(), "lon")});
  }
  validate_route(route, path.string());
  return route;
}

std::vector<LatLonDeg> read_csv_route(const std::filesystem::path& path) {
  std::ifstream stream(path);
  if (!stream) throw DataError(path.string(), "", "cannot open file");
  std::string line;
  if (!std::getline(stream, line)) throw DataError(path.string(), "header", "empty file");
  const std::vector<std::string> header = split_fields(line, ',');
  std::ptrdiff_t lat_column = -1, lon_column = -1;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string name = lower(trim(header[c]));
    if (name == "lat" || name == "latitude" || name == "lat_deg") lat_column = static_cast<std::ptrdiff_t>(c);
    if (name == "lon" || name == "longitude" || name == "lon_deg" || name == "lng")
      lon_column = static_cast<std::ptrdiff_t>(c);
  }
  if (lat_column < 0 || lon_column < 0) {
    throw DataError(path.string(), "header",
                    fmt::format("expected lat and lon columns, got '{}'", trim(line)));
  }
  std::vector<LatLonDeg> route;
  for (int row = 2; std::getline(stream, line); ++row) {
    if (trim(line).empty()) continue;
    const std::vector<std::string> cells = split_fields(line, ',');
    const auto needed = static_cast<std::size_t>(std::max(lat_column, lon_column));
    const std::string where = fmt::format("line {}", row);
    if (cells.size() <= needed) {
      throw DataError(path.string(), where,
                      fmt::format("expected {} columns, got {}", header.size(), cells.size()));
    }
    route.push_back({parse_route_number(trim(cells[lat_column]), path.string(), where),
                     parse_route_number(trim(cells[lon_column]), path.string(), where)});
  }
  validate_route(route, path.string());
  return route;
}

std::vector<LatLonDeg> read_route(const std::filesystem::path& path) {
  const std::string extension = lower(path.extension().string());
  if (extension == ".kml") return read_kml_route(path);
  if (extension == ".gpx") return read_gpx_route(path);
  if (extension == ".csv") return read_csv_route(path);
  throw DataError(path.string(), "",
                  fmt::format("unknown route extension '{}', expected .kml, .gpx or .csv", extension));
}

}  // namespace gnssguard
