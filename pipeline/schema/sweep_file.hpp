// sweep.h5 (written by the driver after every run of a sweep): its dataset paths. The writer is
// experiment/sweep_summary's write_sweep_summary; layout in docs/hdf5-schema.md.
#pragma once

namespace gnssguard::sweep_file {
inline constexpr const char* kRunsId = "/runs/id";
inline constexpr const char* kRunsStatus = "/runs/status";
inline constexpr const char* kRunsFailedStage = "/runs/failed_stage";
inline constexpr const char* kRunsExitCode = "/runs/exit_code";
inline constexpr const char* kAxes = "/axes";  ///< /axes/<key>
inline constexpr const char* kTable = "/table";
}  // namespace gnssguard::sweep_file
