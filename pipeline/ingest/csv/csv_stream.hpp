// How one sensor stream of a CSV drive is written: which file, which time column and format,
// which columns in which units, which rows are samples, how the sensor is mounted. Read once from
// an [[ingest.stream]] table and checked there, so a bad key stops the run before any stage.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "ingest/csv/csv_time.hpp"
#include "ingest/csv/csv_units.hpp"
#include "ingest/csv/imu_mounting.hpp"
#include "ingest/csv/sample_selection.hpp"

namespace gnssguard {

/// The streams of a comma2k19 segment (schema/segment_streams.hpp) a CSV stream can fill.
enum class CsvStreamKind { gnss, can_speed, steering, wheel_speed, accelerometer, gyro };

/// The manifest names, in CsvStreamKind order.
const std::vector<std::string>& csv_stream_kind_names();

/// Where one stored column's values come from.
struct CsvColumnSource {
  std::string name;  ///< the stored column's key: "lat", "speed", "forward", "x", ...
  Quantity quantity = Quantity::ratio;
  std::string header;              ///< the CSV column; empty for a constant or a track-derived value
  std::optional<double> constant;  ///< a value every sample holds (in `unit`), e.g. down = -1 g
  std::string unit;                ///< empty: the unit written in the header's parentheses
  double scale = 1.0;              ///< applied after the unit (-1 flips a sign)
  bool from_track = false;         ///< gnss speed and bearing: from each fix to the next

  static CsvColumnSource from_manifest(ManifestSection section, std::string name, Quantity quantity);
};

/// How an IMU stream's axes relate to the car's (mounting = ...).
enum class MountingSource {
  car,            ///< the columns are already forward, right, down
  given,          ///< mounting_rpy_deg or mounting_matrix
  estimate,       ///< estimated from this stream (accelerometer only) and the CAN speed
  accelerometer,  ///< the accelerometer stream's rotation (gyro only; same device)
};

struct CsvStreamDefinition {
  CsvStreamKind kind = CsvStreamKind::gnss;
  std::string file;  ///< a file name or glob (* and ? in the name), relative to the data root
  std::string time_column;
  TimeFormat time_format = TimeFormat::seconds;
  double clock_offset_s = 0.0;  ///< added to every time of this stream: this file's clock to the drive's
  SampleSelection selection;
  std::vector<CsvColumnSource> columns;  ///< in the stored order (device x, y, z when mounted)
  MountingSource mounting = MountingSource::car;
  CarFromDevice car_from_device = CarFromDevice::Identity();  ///< for mounting = given
  /// gyro only: the device's gravity direction (x, y, z columns); the down rate is the rotation rate
  /// projected on it, and forward/right come from the mounting (0 when mounting = car).
  std::vector<std::string> gravity_columns;

  static CsvStreamDefinition from_manifest(ManifestSection section);
};

}  // namespace gnssguard
