// KML routes with pugixml: the reader of the first LineString and the one writer.
#include "io/kml_route.hpp"

#include <fmt/format.h>

#include <pugixml.hpp>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/split_fields.hpp"
#include "io/atomic_output.hpp"
#include "io/route_file.hpp"

namespace gnssguard {

std::vector<LatLonDeg> read_kml_route(const std::filesystem::path& path) {
  const pugi::xml_document document = load_route_xml(path);
  // KML files often carry a namespace prefix-free default namespace; match by local name.
  const pugi::xpath_node node =
      document.select_node("//*[local-name()='LineString']/*[local-name()='coordinates']");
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
    route.push_back({parse_route_number(parts[1], path.string(), "LineString/coordinates"),
                     parse_route_number(parts[0], path.string(), "LineString/coordinates")});
  }
  validate_route(route, path.string());
  return route;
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
