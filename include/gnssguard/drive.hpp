// gnssguard's public API: one drive's sensors at each GNSS fix, from a comma2k19-shaped segment
// folder (read and aligned in memory, as gnssguard's ingest and align stages do) or from the
// align.h5 a run wrote. Column i of every series belongs to fix i.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace gnssguard::api {

struct Drive {
  std::string source;            ///< the segment folder it came from
  std::vector<double> t_boot_s;  ///< fix time on the device boot clock (the CAN/IMU clock), s
  std::vector<double> dt_s;      ///< GNSS time from fix i to fix i+1, s; NaN for the last fix
  std::vector<double> lat_deg;
  std::vector<double> lon_deg;
  std::vector<double> can_speed_mps;
  std::vector<double> steering_deg;     ///< CAN steering wheel angle, + = left
  std::vector<double> gyro_down_radps;  ///< heading rate about the IMU's down axis; empty without a gyro
  std::vector<std::uint8_t> gap;        ///< 1 where the step from fix i is a dropped epoch

  std::size_t fix_count() const { return lat_deg.size(); }
};

/// The drive of one comma2k19 segment folder (…/processed_log/…): its streams read and checked,
/// then interpolated at each u-blox fix with align's default settings. Throws naming the file.
Drive read_segment_drive(const std::filesystem::path& segment_dir);

/// Every segment of an align.h5, in file order. Throws naming the file and dataset.
std::vector<Drive> read_align_file(const std::filesystem::path& align_h5);

}  // namespace gnssguard::api
