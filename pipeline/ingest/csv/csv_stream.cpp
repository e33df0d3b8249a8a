// Reading an [[ingest.stream]] table into a CsvStreamDefinition.
#include "ingest/csv/csv_stream.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/LU>
#include <cmath>

#include "core/error.hpp"

namespace gnssguard {
namespace {

struct ColumnSpec {
  const char* name;
  Quantity quantity;
};

std::vector<ColumnSpec> columns_of(CsvStreamKind kind, bool device_axes) {
  switch (kind) {
    case CsvStreamKind::gnss:
      return {{"lat", Quantity::angle},
              {"lon", Quantity::angle},
              {"speed", Quantity::speed},
              {"altitude", Quantity::length},
              {"bearing", Quantity::angle}};
    case CsvStreamKind::can_speed:
      return {{"speed", Quantity::speed}};
    case CsvStreamKind::steering:
      return {{"angle", Quantity::angle}};
    case CsvStreamKind::wheel_speed:
      return {{"front_left", Quantity::speed},
              {"front_right", Quantity::speed},
              {"rear_left", Quantity::speed},
              {"rear_right", Quantity::speed}};
    case CsvStreamKind::accelerometer:
    case CsvStreamKind::gyro: {
      const Quantity q = kind == CsvStreamKind::gyro ? Quantity::angular_rate : Quantity::acceleration;
      if (device_axes) return {{"x", q}, {"y", q}, {"z", q}};
      return {{"forward", q}, {"right", q}, {"down", q}};
    }
  }
  return {};
}

template <typename Enum>
Enum enum_from(ManifestSection& section, const char* key, const std::vector<std::string>& names,
               const std::string& default_name) {
  const std::string name = section.string(key, default_name, names);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<Enum>(i);
  return static_cast<Enum>(0);
}

CarFromDevice given_mounting(ManifestSection& section) {
  const bool has_rpy = section.has("mounting_rpy_deg");
  const bool has_matrix = section.has("mounting_matrix");
  if (has_rpy == has_matrix) {
    throw ConfigError(section.file(), section.key_name("mounting"),
                      "mounting = \"given\" needs exactly one of mounting_rpy_deg = [roll, pitch, yaw] "
                      "and mounting_matrix = [9 numbers, row by row]");
  }
  if (has_rpy) {
    const std::vector<double> rpy = section.numbers("mounting_rpy_deg", {}, -360.0, 360.0);
    if (rpy.size() != 3)
      throw ConfigError(section.file(), section.key_name("mounting_rpy_deg"),
                        fmt::format("expected [roll, pitch, yaw] in degrees, found {} numbers", rpy.size()));
    return car_from_device_rpy(rpy[0], rpy[1], rpy[2]);
  }
  const std::vector<double> m = section.numbers("mounting_matrix", {}, -1.0, 1.0);
  if (m.size() != 9)
    throw ConfigError(section.file(), section.key_name("mounting_matrix"),
                      fmt::format("expected 9 numbers (car from device, row by row), found {}", m.size()));
  CarFromDevice r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  const double off_orthogonal = (r * r.transpose() - CarFromDevice::Identity()).cwiseAbs().maxCoeff();
  if (off_orthogonal > 1e-3 || r.determinant() < 0.0) {
    throw ConfigError(
        section.file(), section.key_name("mounting_matrix"),
        fmt::format("not a rotation: |R R^T - I| = {:.3g}, det = {:.3g}", off_orthogonal, r.determinant()));
  }
  return r;
}

}  // namespace

const std::vector<std::string>& csv_stream_kind_names() {
  static const std::vector<std::string> kNames = {"gnss",        "can_speed",     "steering",
                                                  "wheel_speed", "accelerometer", "gyro"};
  return kNames;
}

CsvColumnSource CsvColumnSource::from_manifest(ManifestSection section, std::string name, Quantity quantity) {
  CsvColumnSource source;
  source.name = std::move(name);
  source.quantity = quantity;
  source.header = section.string("column", "");
  if (section.has("value")) source.constant = section.number("value", 0.0);
  source.from_track = section.boolean("from_track", false);
  const std::vector<std::string>& units = unit_names(quantity);
  source.unit = section.string("unit", "");
  if (!source.unit.empty() && !unit_factor(quantity, source.unit)) {
    throw ConfigError(section.file(), section.key_name("unit"),
                      fmt::format("unknown unit \"{}\" for a {} column; expected one of {}", source.unit,
                                  stored_unit(quantity), fmt::join(units, ", ")));
  }
  source.scale = section.number("scale", 1.0);
  const int given = !source.header.empty() + source.constant.has_value() + source.from_track;
  if (given != 1) {
    throw ConfigError(section.file(), section.path(),
                      "give exactly one of column = \"<header>\", value = <number> and from_track = true");
  }
  if (source.constant && source.unit.empty()) {
    throw ConfigError(section.file(), section.key_name("value"), "a constant needs its unit = \"...\"");
  }
  section.finish();
  return source;
}

CsvStreamDefinition CsvStreamDefinition::from_manifest(ManifestSection section) {
  CsvStreamDefinition stream;
  if (!section.has("kind"))
    throw ConfigError(section.file(), section.key_name("kind"),
                      fmt::format("missing: one of {}", fmt::join(csv_stream_kind_names(), ", ")));
  stream.kind = enum_from<CsvStreamKind>(section, "kind", csv_stream_kind_names(), "gnss");
  stream.file = section.string("file", "");
  if (stream.file.empty())
    throw ConfigError(section.file(), section.key_name("file"), "missing: the CSV file");
  stream.time_column = section.string("time", "");
  if (stream.time_column.empty())
    throw ConfigError(section.file(), section.key_name("time"), "missing: the time column's header");
  stream.time_format = enum_from<TimeFormat>(section, "time_format", time_format_names(), "seconds");
  stream.clock_offset_s = section.number("clock_offset_s", 0.0, -1e10, 1e10);
  stream.selection.rule = enum_from<SampleRule>(section, "select", sample_rule_names(), "every_row");
  stream.selection.rate_hz = section.number("rate_hz", stream.selection.rate_hz, 1e-6, 1e6);
  stream.selection.grid_s = section.number("grid_s", stream.selection.grid_s, 1e-6, 1e6);
  stream.selection.tolerance_s = section.number("tolerance_s", stream.selection.tolerance_s, 0.0, 1e6);
  if (stream.selection.rule == SampleRule::grid_s &&
      stream.selection.tolerance_s * 2 >= stream.selection.grid_s)
    throw ConfigError(section.file(), section.key_name("tolerance_s"), "must be less than half of grid_s");

  const bool imu = stream.kind == CsvStreamKind::accelerometer || stream.kind == CsvStreamKind::gyro;
  const std::vector<std::string> mountings = {"car", "given", "estimate", "accelerometer"};
  stream.mounting =
      imu ? enum_from<MountingSource>(section, "mounting", mountings, "car") : MountingSource::car;
  if (stream.mounting == MountingSource::estimate && stream.kind != CsvStreamKind::accelerometer)
    throw ConfigError(section.file(), section.key_name("mounting"),
                      "only the accelerometer's mounting is estimated; a gyro on the same device takes "
                      "mounting = \"accelerometer\"");
  if (stream.mounting == MountingSource::accelerometer && stream.kind != CsvStreamKind::gyro)
    throw ConfigError(section.file(), section.key_name("mounting"), "\"accelerometer\" is for a gyro stream");
  if (stream.mounting == MountingSource::given) stream.car_from_device = given_mounting(section);

  if (stream.kind == CsvStreamKind::gyro && section.has("gravity")) {
    ManifestSection gravity = section.table("gravity");
    for (const char* axis : {"x", "y", "z"}) {
      const std::string header = gravity.string(axis, "");
      if (header.empty())
        throw ConfigError(section.file(), gravity.key_name(axis), "missing: a gravity column");
      stream.gravity_columns.push_back(header);
    }
    gravity.finish();
  }
  // With a gravity direction the down rate is its projection, and a gyro on the car's axes has
  // no forward/right to give: those columns come from the rotation rate columns x, y, z.
  const bool device_axes = stream.mounting != MountingSource::car || !stream.gravity_columns.empty();
  for (const ColumnSpec& spec : columns_of(stream.kind, device_axes)) {
    if (!section.has(spec.name))
      throw ConfigError(
          section.file(), section.key_name(spec.name),
          fmt::format("missing: where the {} stream's {} comes from",
                      csv_stream_kind_names()[static_cast<std::size_t>(stream.kind)], spec.name));
    stream.columns.push_back(
        CsvColumnSource::from_manifest(section.table(spec.name), spec.name, spec.quantity));
    const bool track_column = stream.kind == CsvStreamKind::gnss && (stream.columns.back().name == "speed" ||
                                                                     stream.columns.back().name == "bearing");
    if (stream.columns.back().from_track && !track_column)
      throw ConfigError(section.file(), section.key_name(spec.name),
                        "only a gnss stream's speed and bearing can come from the track");
  }
  section.finish();
  return stream;
}

}  // namespace gnssguard
