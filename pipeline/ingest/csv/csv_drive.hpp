// A drive logged as CSV files (a CAN/GPS logger's, a phone app's), read stream by stream and cut
// into segments of a set length that are the same SegmentStreams the comma2k19 .npy reader gives,
// so ingest.h5 and every later stage do not know where a drive came from.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/manifest.hpp"
#include "ingest/csv/csv_stream.hpp"
#include "schema/segment_streams.hpp"

namespace gnssguard {

/// The [ingest] settings of format = "csv": the streams and how the drive is cut.
struct CsvDriveSettings {
  std::vector<CsvStreamDefinition> streams;  ///< [[ingest.stream]]: gnss, can_speed, steering and
                                             ///< accelerometer once each; gyro, wheel_speed optional
  double segment_length_s = 60.0;            ///< comma2k19's one minute
  /// Each segment's CAN and IMU streams reach this far past its fixes on both sides, so a fix near a
  /// segment's edge still has samples to interpolate between.
  double segment_margin_s = 1.0;
  MountingEstimateSettings mounting_estimate;

  /// Reads the stream tables and segment keys of `section` ([ingest]) and checks them; the caller
  /// calls section.finish().
  static CsvDriveSettings from_manifest(ManifestSection& section);
};

/// One stream of the whole drive after reading: times on the drive clock (the first file's clock
/// plus each stream's clock_offset_s), stored units, car axes.
struct CsvDriveStream {
  CsvStreamKind kind = CsvStreamKind::gnss;
  std::string file;  ///< the file(s) it came from, for messages
  Eigen::VectorXd t_s;
  Eigen::MatrixXd value;  ///< the SegmentStreams column order
};

/// Reads every stream of the drive (files relative to `data_root`). Errors (a missing file or
/// column, a unit the header does not spell in a known way, time going backwards, a non-number)
/// are DataErrors naming the file, the row and the column.
std::vector<CsvDriveStream> read_csv_drive_streams(const std::filesystem::path& data_root,
                                                   const CsvDriveSettings& settings);

/// The drive cut into segments: segment k holds the fixes in [k L, (k+1) L) after the drive's first
/// sample and every other stream's samples within segment_margin_s of that span; boot time is
/// seconds since the first sample. A span without fixes gives no segment. `source` names each
/// segment "<source>#<k>".
std::vector<SegmentStreams> cut_csv_drive(const std::vector<CsvDriveStream>& streams,
                                          const CsvDriveSettings& settings, const std::string& source);

/// A segment whose CAN speed, steering or accelerometer holds no sample is a DataError naming it
/// (the check the .npy reader makes; ingest.on_bad_segment decides what follows).
void check_csv_segment(const SegmentStreams& segment);

}  // namespace gnssguard
