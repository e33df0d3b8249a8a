// Reading and writing spoofed-route polylines (KML, GPX, CSV) with pugixml.
#include "attack/route_file.hpp"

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
#include "io/atomic_output.hpp"

namespace gnssguard {
namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

pugi::xml_document load_xml(const std::filesystem::path& path) {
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

// Strict number parse: the whole token must be a number, so "12abc" is an error, not 12.
double parse_number(const std::string& token, const std::string& file, const std::string& what) {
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

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n\"");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r\n\"");
  return text.substr(first, last - first + 1);
}

}  // namespace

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

std::vector<LatLonDeg> read_kml_route(const std::filesystem::path& path) {
  const pugi::xml_document document = load_xml(path);
  // KML files often carry a namespace prefix-free default namespace; match by local name.
  const pugi::xpath_node node = document.select_node("//*[local-name()='LineString']/*[local-name()='coordinates']");
  if (!node) throw DataError(path.string(), "LineString/coordinates", "no LineString with coordinates");
  std::vector<LatLonDeg> route;
  std::istringstream tuples(node.node().child_value());
  std::string tuple;
  while (tuples >> tuple) {
    const std::vector<std::string> parts = split_fields(tuple, ',');
    if (parts.size() < 2 || parts.size() > 3) {
      throw DataError(path.string(), "LineString/coordinates",
                      fmt::format("expected 'lon,lat[,alt]', got '{}'", tuple));
    }
    route.push_back({parse_number(parts[1], path.string(), "LineString/coordinates"),
                     parse_number(parts[0], path.string(), "LineString/coordinates")});
  }
  validate_route(route, path.string());
  return route;
}

std::vector<LatLonDeg> read_gpx_route(const std::filesystem::path& path) {
  const pugi::xml_document document = load_xml(path);
  pugi::xpath_node_set points = document.select_nodes("//*[local-name()='trkpt']");
  if (points.empty()) points = document.select_nodes("//*[local-name()='rtept']");
  if (points.empty()) throw DataError(path.string(), "trk/rte", "no trkpt or rtept points");
  std::vector<LatLonDeg> route;
  for (const pugi::xpath_node& point : points) {
    const pugi::xml_attribute lat = point.node().attribute("lat");
    const pugi::xml_attribute lon = point.node().attribute("lon");
    if (!lat || !lon) throw DataError(path.string(), point.node().name(), "missing lat or lon attribute");
    route.push_back({parse_number(lat.value(), path.string(), "lat"),
                     parse_number(lon.value(), path.string(), "lon")});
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
    throw DataError(path.string(), "header", fmt::format("expected lat and lon columns, got '{}'", trim(line)));
  }
  std::vector<LatLonDeg> route;
  for (int row = 2; std::getline(stream, line); ++row) {
    if (trim(line).empty()) continue;
    const std::vector<std::string> cells = split_fields(line, ',');
    const auto needed = static_cast<std::size_t>(std::max(lat_column, lon_column));
    const std::string where = fmt::format("line {}", row);
    if (cells.size() <= needed) {
      throw DataError(path.string(), where, fmt::format("expected {} columns, got {}", header.size(), cells.size()));
    }
    route.push_back({parse_number(trim(cells[lat_column]), path.string(), where),
                     parse_number(trim(cells[lon_column]), path.string(), where)});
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

std::string kml_route_text(const std::vector<LatLonDeg>& route, const std::string& name,
                           const std::string& description) {
  pugi::xml_document document;
  pugi::xml_node declaration = document.append_child(pugi::node_declaration);
  declaration.append_attribute("version") = "1.0";
  declaration.append_attribute("encoding") = "UTF-8";
  pugi::xml_node kml = document.append_child("kml");
  kml.append_attribute("xmlns") = "http://www.opengis.net/kml/2.2";
  pugi::xml_node folder = kml.append_child("Document");
  folder.append_child("name").text() = name.c_str();
  if (!description.empty()) folder.append_child("description").text() = description.c_str();
  pugi::xml_node placemark = folder.append_child("Placemark");
  placemark.append_child("name").text() = name.c_str();
  pugi::xml_node line = placemark.append_child("LineString");
  line.append_child("tessellate").text() = "1";
  std::string coordinates;
  for (const LatLonDeg& p : route) coordinates += fmt::format("{:.17g},{:.17g},0 ", p.lon_deg, p.lat_deg);
  if (!coordinates.empty()) coordinates.pop_back();
  line.append_child("coordinates").text() = coordinates.c_str();
  std::ostringstream text;
  document.save(text, "  ");
  return text.str();
}

void write_kml_route(const std::filesystem::path& path, const std::vector<LatLonDeg>& route,
                     const std::string& name, const std::string& description) {
  validate_route(route, path.string());
  write_text_file_atomically(path, kml_route_text(route, name, description), "the KML route");
}

}  // namespace gnssguard
