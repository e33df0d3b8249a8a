// Reading a CSV drive's streams and cutting the drive into comma2k19-shaped segments.
#include "ingest/csv/csv_drive.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "core/error.hpp"
#include "geo/haversine.hpp"
#include "ingest/csv/csv_table.hpp"
#include "signal/interpolate.hpp"

namespace gnssguard {
namespace fs = std::filesystem;
namespace {

/// `name` against a pattern with * and ?.
bool glob_match(std::string_view pattern, std::string_view name) {
  if (pattern.empty()) return name.empty();
  if (pattern.front() == '*')
    return glob_match(pattern.substr(1), name) || (!name.empty() && glob_match(pattern, name.substr(1)));
  if (name.empty()) return false;
  return (pattern.front() == '?' || pattern.front() == name.front()) &&
         glob_match(pattern.substr(1), name.substr(1));
}

/// The files a stream's `file` names: one path, or every match of a glob in its folder, sorted.
std::vector<fs::path> expand_file(const fs::path& data_root, const std::string& file) {
  const fs::path pattern = data_root / file;
  const std::string name = pattern.filename().string();
  if (name.find_first_of("*?") == std::string::npos) {
    std::error_code error;
    if (!fs::is_regular_file(pattern, error)) throw DataError(pattern.string(), "", "no such file");
    return {pattern};
  }
  std::vector<fs::path> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(pattern.parent_path(), error))
    if (entry.is_regular_file(error) && glob_match(name, entry.path().filename().string()))
      files.push_back(entry.path());
  if (files.empty()) throw DataError(pattern.string(), "", "no file matches");
  std::sort(files.begin(), files.end());
  return files;
}

/// Tables read once each, though a logger's file feeds several streams.
class TableCache {
 public:
  const CsvTable& get(const fs::path& path) {
    auto& table = tables_[path.string()];
    if (!table) table = std::make_unique<CsvTable>(read_csv_table(path));
    return *table;
  }

 private:
  std::map<std::string, std::unique_ptr<CsvTable>> tables_;
};

double cell_time_s(const CsvTable& table, std::size_t row, std::size_t col, TimeFormat format) {
  if (format == TimeFormat::seconds) return table.number(row, col);
  if (format == TimeFormat::milliseconds) return table.number(row, col) / 1000.0;
  const std::optional<double> t = parse_utc_seconds(table.rows[row][col], format);
  if (!t) {
    throw DataError(table.file, "",
                    fmt::format("{}: \"{}\" is not a time in the {} format", table.place(row, col),
                                table.rows[row][col], time_format_names()[static_cast<std::size_t>(format)]));
  }
  return *t;
}

/// The factor turning one column's values into stored units: the manifest's unit, else the header's.
double column_factor(const CsvTable& table, const CsvColumnSource& source, std::size_t col) {
  std::string unit = source.unit;
  if (unit.empty()) {
    unit = unit_in_header(table.header[col]);
    if (unit.empty()) {
      throw DataError(table.file, "",
                      fmt::format("row 1, column \"{}\": the header names no unit; give unit = \"...\" "
                                  "(one of {})",
                                  table.header[col], fmt::join(unit_names(source.quantity), ", ")));
    }
  }
  const std::optional<double> factor = unit_factor(source.quantity, unit);
  if (!factor) {
    throw DataError(table.file, "",
                    fmt::format("row 1, column \"{}\": unknown unit \"{}\" for a {} column (one of {})",
                                table.header[col], unit, stored_unit(source.quantity),
                                fmt::join(unit_names(source.quantity), ", ")));
  }
  return *factor * source.scale;
}

/// Rows of one file as (time, raw values, gravity) with the time checked to never go backwards.
struct FileRows {
  Eigen::VectorXd t_s;
  Eigen::MatrixXd value;    ///< stored units; track-derived columns left 0
  Eigen::MatrixXd gravity;  ///< gyro with gravity columns: the gravity direction, else empty
};

FileRows read_file_rows(const CsvTable& table, const CsvStreamDefinition& stream) {
  const std::size_t time_col = table.column(stream.time_column);
  std::vector<std::ptrdiff_t> value_cols;
  std::vector<double> factors;
  for (const CsvColumnSource& source : stream.columns) {
    if (!source.header.empty()) {
      const std::size_t col = table.column(source.header);
      value_cols.push_back(static_cast<std::ptrdiff_t>(col));
      factors.push_back(column_factor(table, source, col));
    } else {
      value_cols.push_back(-1);
      factors.push_back(source.constant
                            ? *source.constant * *unit_factor(source.quantity, source.unit) * source.scale
                            : 0.0);
    }
  }
  std::vector<std::size_t> gravity_cols;
  for (const std::string& header : stream.gravity_columns) gravity_cols.push_back(table.column(header));

  const auto n = static_cast<Eigen::Index>(table.rows.size());
  FileRows out;
  out.t_s.resize(n);
  out.value.resize(n, static_cast<Eigen::Index>(stream.columns.size()));
  out.gravity.resize(gravity_cols.empty() ? 0 : n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto row = static_cast<std::size_t>(i);
    out.t_s[i] = cell_time_s(table, row, time_col, stream.time_format) + stream.clock_offset_s;
    if (i > 0 && out.t_s[i] < out.t_s[i - 1]) {
      throw DataError(table.file, "",
                      fmt::format("{}: time goes backwards ({} after {})", table.place(row, time_col),
                                  table.rows[row][time_col], table.rows[row - 1][time_col]));
    }
    for (std::size_t c = 0; c < value_cols.size(); ++c) {
      out.value(i, static_cast<Eigen::Index>(c)) =
          value_cols[c] < 0 ? factors[c]
                            : table.number(row, static_cast<std::size_t>(value_cols[c])) * factors[c];
    }
    for (std::size_t c = 0; c < gravity_cols.size(); ++c)
      out.gravity(i, static_cast<Eigen::Index>(c)) = table.number(row, gravity_cols[c]);
  }
  return out;
}

Eigen::MatrixXd take_rows(const Eigen::MatrixXd& m, const std::vector<std::size_t>& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (std::size_t k = 0; k < rows.size(); ++k)
    out.row(static_cast<Eigen::Index>(k)) = m.row(static_cast<Eigen::Index>(rows[k]));
  return out;
}

/// The direction of a step between two nearby fixes, degrees clockwise from north in [0, 360): on
/// the local plane (east scaled by the cosine of the first latitude), which for a 0.1 s step differs
/// from the great circle's by less than the fixes' resolution. 0 for a step that does not move.
double track_bearing_deg(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg) {
  constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
  const double north = (lat2_deg - lat1_deg) * kRadPerDeg;
  const double east = (lon2_deg - lon1_deg) * kRadPerDeg * std::cos(lat1_deg * kRadPerDeg);
  const double bearing = std::atan2(east, north) / kRadPerDeg;
  return bearing < 0.0 ? bearing + 360.0 : bearing;
}

/// gnss: the stored column order with utc from the time; speed and bearing from the track when asked.
Eigen::MatrixXd gnss_value(const Eigen::VectorXd& t_s, const Eigen::MatrixXd& v,
                           const CsvStreamDefinition& stream) {
  // v columns: lat, lon, speed, altitude, bearing (csv_stream.cpp's order).
  const Eigen::Index n = t_s.size();
  Eigen::MatrixXd out(n, 6);
  out.col(kGnssLat) = v.col(0);
  out.col(kGnssLon) = v.col(1);
  out.col(kGnssSpeed) = v.col(2);
  out.col(kGnssAltitude) = v.col(3);
  out.col(kGnssBearing) = v.col(4);
  for (Eigen::Index i = 0; i < n; ++i) out(i, kGnssUtcMs) = std::round(t_s[i] * 1000.0);  // u-blox: whole ms
  // From each fix to the next; the last fix has no next: speed 0 and the bearing before it. A fix
  // that has not moved since the one before has no direction yet (a car starting off from a stop,
  // or the 1e-6 deg jitter of a standing one): bearing 0, as a zero step gives.
  if (stream.columns[2].from_track) {
    for (Eigen::Index i = 0; i + 1 < n; ++i)
      out(i, kGnssSpeed) =
          haversine_distance_m(v(i, 0), v(i, 1), v(i + 1, 0), v(i + 1, 1)) / (t_s[i + 1] - t_s[i]);
    if (n > 0) out(n - 1, kGnssSpeed) = 0.0;
  }
  if (stream.columns[4].from_track) {
    for (Eigen::Index i = 0; i + 1 < n; ++i) {
      const bool stood_before = i > 0 && v(i, 0) == v(i - 1, 0) && v(i, 1) == v(i - 1, 1);
      out(i, kGnssBearing) =
          stood_before ? 0.0 : track_bearing_deg(v(i, 0), v(i, 1), v(i + 1, 0), v(i + 1, 1));
    }
    if (n > 0) out(n - 1, kGnssBearing) = n > 1 ? out(n - 2, kGnssBearing) : 0.0;
  }
  return out;
}

const CsvDriveStream* find_stream(const std::vector<CsvDriveStream>& streams, CsvStreamKind kind) {
  for (const CsvDriveStream& s : streams)
    if (s.kind == kind) return &s;
  return nullptr;
}

/// Speed and dv/dt at `t_s` from the CAN speed: dv/dt as the change over +-0.5 s, which averages
/// the CAN's quantisation; NaN outside the CAN span (left out of the estimate).
void speed_and_rate_at(const CsvDriveStream& can, const Eigen::VectorXd& t_s, Eigen::VectorXd& speed,
                       Eigen::VectorXd& rate) {
  speed.resize(t_s.size());
  rate.resize(t_s.size());
  for (Eigen::Index i = 0; i < t_s.size(); ++i) {
    speed[i] = interpolate_linear(can.t_s, can.value.col(0), t_s[i]);
    rate[i] = interpolate_linear(can.t_s, can.value.col(0), t_s[i] + 0.5) -
              interpolate_linear(can.t_s, can.value.col(0), t_s[i] - 0.5);
  }
}

}  // namespace

CsvDriveSettings CsvDriveSettings::from_manifest(ManifestSection& section) {
  CsvDriveSettings settings;
  settings.segment_length_s = section.number("segment_length_s", settings.segment_length_s, 1.0, 1e6);
  settings.segment_margin_s = section.number("segment_margin_s", settings.segment_margin_s, 0.0, 60.0);
  for (ManifestSection& table : section.tables("stream"))
    settings.streams.push_back(CsvStreamDefinition::from_manifest(table));
  std::map<CsvStreamKind, int> counts;
  for (const CsvStreamDefinition& stream : settings.streams) ++counts[stream.kind];
  for (std::size_t k = 0; k < csv_stream_kind_names().size(); ++k) {
    const auto kind = static_cast<CsvStreamKind>(k);
    const bool required = kind != CsvStreamKind::gyro && kind != CsvStreamKind::wheel_speed;
    if (counts[kind] > 1 || (required && counts[kind] == 0)) {
      throw ConfigError(section.file(), section.key_name("stream"),
                        fmt::format("format = \"csv\" needs one [[ingest.stream]] of kind \"{}\", found {} "
                                    "(gnss, can_speed, steering and accelerometer once each; gyro and "
                                    "wheel_speed at most once)",
                                    csv_stream_kind_names()[k], counts[kind]));
    }
  }
  for (const CsvStreamDefinition& stream : settings.streams) {
    if (stream.mounting == MountingSource::accelerometer) {
      for (const CsvStreamDefinition& accel : settings.streams)
        if (accel.kind == CsvStreamKind::accelerometer && accel.mounting == MountingSource::car)
          throw ConfigError(
              section.file(), section.key_name("stream"),
              "the gyro takes mounting = \"accelerometer\" but the accelerometer is on the car's axes");
    }
  }
  return settings;
}

std::vector<CsvDriveStream> read_csv_drive_streams(const fs::path& data_root,
                                                   const CsvDriveSettings& settings) {
  TableCache tables;
  std::vector<CsvDriveStream> streams;
  std::vector<Eigen::MatrixXd> gravities(settings.streams.size());
  CarFromDevice accelerometer_mounting = CarFromDevice::Identity();
  for (std::size_t s = 0; s < settings.streams.size(); ++s) {
    const CsvStreamDefinition& definition = settings.streams[s];
    CsvDriveStream stream;
    stream.kind = definition.kind;
    std::vector<Eigen::MatrixXd> parts;
    std::vector<Eigen::MatrixXd> gravity_parts;
    std::vector<Eigen::VectorXd> time_parts;
    for (const fs::path& path : expand_file(data_root, definition.file)) {
      const CsvTable& table = tables.get(path);
      FileRows rows = read_file_rows(table, definition);
      // A time the file repeats, or the grid's pick of rows, is checked against the last file too.
      const std::vector<std::size_t> kept = select_samples(rows.t_s, rows.value, definition.selection);
      Eigen::VectorXd t_kept(static_cast<Eigen::Index>(kept.size()));
      for (std::size_t k = 0; k < kept.size(); ++k)
        t_kept[static_cast<Eigen::Index>(k)] = rows.t_s[static_cast<Eigen::Index>(kept[k])];
      for (Eigen::Index k = 1; k < t_kept.size(); ++k) {
        if (t_kept[k] <= t_kept[k - 1]) {
          throw DataError(table.file, "",
                          fmt::format("{}: time does not advance from the sample before ({} s)",
                                      table.place(kept[static_cast<std::size_t>(k)],
                                                  table.column(definition.time_column)),
                                      t_kept[k]));
        }
      }
      if (!time_parts.empty() && t_kept.size() > 0 && time_parts.back().size() > 0 &&
          t_kept[0] <= time_parts.back()[time_parts.back().size() - 1]) {
        throw DataError(table.file, "",
                        fmt::format("{}: time goes backwards from the file before",
                                    table.place(kept.front(), table.column(definition.time_column))));
      }
      time_parts.push_back(t_kept);
      parts.push_back(take_rows(rows.value, kept));
      if (rows.gravity.size() > 0) gravity_parts.push_back(take_rows(rows.gravity, kept));
      stream.file += (stream.file.empty() ? "" : ", ") + path.string();
    }
    Eigen::Index n = 0;
    for (const auto& part : time_parts) n += part.size();
    stream.t_s.resize(n);
    Eigen::MatrixXd value(n, static_cast<Eigen::Index>(definition.columns.size()));
    Eigen::MatrixXd gravity(gravity_parts.empty() ? 0 : n, 3);
    Eigen::Index at = 0;
    for (std::size_t p = 0; p < time_parts.size(); ++p) {
      stream.t_s.segment(at, time_parts[p].size()) = time_parts[p];
      value.middleRows(at, time_parts[p].size()) = parts[p];
      if (!gravity_parts.empty()) gravity.middleRows(at, time_parts[p].size()) = gravity_parts[p];
      at += time_parts[p].size();
    }
    if (n == 0) throw DataError(stream.file, "", "no rows");
    stream.value = definition.kind == CsvStreamKind::gnss ? gnss_value(stream.t_s, value, definition) : value;
    gravities[s] = gravity;
    streams.push_back(std::move(stream));
  }

  // Mounting, once every stream is read: the estimate needs the CAN speed.
  for (std::size_t s = 0; s < settings.streams.size(); ++s) {
    const CsvStreamDefinition& definition = settings.streams[s];
    if (definition.kind != CsvStreamKind::accelerometer) continue;
    if (definition.mounting == MountingSource::given) accelerometer_mounting = definition.car_from_device;
    if (definition.mounting == MountingSource::estimate) {
      Eigen::VectorXd speed;
      Eigen::VectorXd rate;
      speed_and_rate_at(*find_stream(streams, CsvStreamKind::can_speed), streams[s].t_s, speed, rate);
      accelerometer_mounting =
          estimate_mounting(streams[s].value, speed, rate, settings.mounting_estimate, streams[s].file)
              .car_from_device;
    }
    if (definition.mounting != MountingSource::car)
      streams[s].value = (streams[s].value * accelerometer_mounting.transpose()).eval();
  }
  for (std::size_t s = 0; s < settings.streams.size(); ++s) {
    const CsvStreamDefinition& definition = settings.streams[s];
    if (definition.kind != CsvStreamKind::gyro) continue;
    const CarFromDevice mounting =
        definition.mounting == MountingSource::given ? definition.car_from_device : accelerometer_mounting;
    const Eigen::MatrixXd rate_device = streams[s].value;
    if (definition.mounting != MountingSource::car)
      streams[s].value = rate_device * mounting.transpose();
    else if (!definition.gravity_columns.empty())
      streams[s].value.leftCols(2).setZero();  // not measured
    if (!definition.gravity_columns.empty()) {
      for (Eigen::Index i = 0; i < rate_device.rows(); ++i) {
        const Eigen::Vector3d g = gravities[s].row(i).transpose();
        if (g.norm() == 0.0)
          throw DataError(streams[s].file, "",
                          fmt::format("sample {}: the gravity direction is (0, 0, 0)", i));
        streams[s].value(i, 2) = rate_device.row(i).dot(g.normalized());
      }
    }
  }
  return streams;
}

std::vector<SegmentStreams> cut_csv_drive(const std::vector<CsvDriveStream>& streams,
                                          const CsvDriveSettings& settings, const std::string& source) {
  double start_s = std::numeric_limits<double>::infinity();
  double end_s = -std::numeric_limits<double>::infinity();
  for (const CsvDriveStream& s : streams) {
    start_s = std::min(start_s, s.t_s[0]);
    end_s = std::max(end_s, s.t_s[s.t_s.size() - 1]);
  }
  const auto slice = [&](const CsvDriveStream& s, double from_s, double to_s, bool half_open,
                         std::vector<std::string> columns) {
    SensorStream out;
    out.columns = std::move(columns);
    std::vector<std::size_t> rows;
    for (Eigen::Index i = 0; i < s.t_s.size(); ++i) {
      const double t = s.t_s[i] - start_s;
      if (t >= from_s && (half_open ? t < to_s : t <= to_s)) rows.push_back(static_cast<std::size_t>(i));
    }
    out.t_boot_s.resize(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t k = 0; k < rows.size(); ++k)
      out.t_boot_s[static_cast<Eigen::Index>(k)] = s.t_s[static_cast<Eigen::Index>(rows[k])] - start_s;
    out.value = take_rows(s.value, rows);
    return out;
  };
  const CsvDriveStream* gnss = find_stream(streams, CsvStreamKind::gnss);
  std::vector<SegmentStreams> segments;
  const double length_s = settings.segment_length_s;
  const double margin_s = settings.segment_margin_s;
  const auto count = static_cast<long long>(std::floor((end_s - start_s) / length_s)) + 1;
  for (long long k = 0; k < count; ++k) {
    const double from_s = static_cast<double>(k) * length_s;
    const double to_s = from_s + length_s;
    SegmentStreams segment;
    segment.source = fmt::format("{}#{}", source, k);
    segment.gnss_ublox = slice(*gnss, from_s, to_s, true, gnss_ublox_columns());
    if (segment.gnss_ublox.size() == 0) continue;
    const auto other = [&](CsvStreamKind kind,
                           std::vector<std::string> columns) -> std::optional<SensorStream> {
      const CsvDriveStream* s = find_stream(streams, kind);
      if (!s) return std::nullopt;
      return slice(*s, from_s - margin_s, to_s + margin_s, false, std::move(columns));
    };
    segment.can_speed = *other(CsvStreamKind::can_speed, {"speed_mps"});
    segment.can_steering = *other(CsvStreamKind::steering, {"steering_deg"});
    segment.accelerometer =
        *other(CsvStreamKind::accelerometer, {"accel_forward_mps2", "accel_right_mps2", "accel_down_mps2"});
    segment.gyro = other(CsvStreamKind::gyro, {"gyro_forward_radps", "gyro_right_radps", "gyro_down_radps"});
    segment.wheel_speed = other(CsvStreamKind::wheel_speed, {"wheel_front_left_mps", "wheel_front_right_mps",
                                                             "wheel_rear_left_mps", "wheel_rear_right_mps"});
    segments.push_back(std::move(segment));
  }
  return segments;
}

void check_csv_segment(const SegmentStreams& segment) {
  const std::vector<std::pair<const SensorStream*, const char*>> required = {
      {&segment.can_speed, "can_speed"},
      {&segment.can_steering, "steering"},
      {&segment.accelerometer, "accelerometer"}};
  for (const auto& [stream, name] : required)
    if (stream->size() == 0)
      throw DataError(segment.source, "", fmt::format("no {} sample in this segment", name));
  if (segment.gyro && segment.gyro->size() == 0)
    throw DataError(segment.source, "", "no gyro sample in this segment");
  if (segment.wheel_speed && segment.wheel_speed->size() == 0)
    throw DataError(segment.source, "", "no wheel_speed sample in this segment");
}

}  // namespace gnssguard
