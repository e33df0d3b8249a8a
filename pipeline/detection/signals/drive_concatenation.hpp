// Drives end to end as one drive: a route's segments run through one detector (a monitor whose state
// crosses the segment boundaries, [detect] monitor_continuity = "route").
#pragma once

#include <string>
#include <vector>

#include "detection/signals/detector_io.hpp"

namespace gnssguard {

/// Whether two drives carry the same optional columns (predicted step, gyro, rear wheel speeds), so
/// that one detector can read them as one drive with the same heading source throughout.
bool same_optional_columns(const DetectorInput& a, const DetectorInput& b);

/// `parts` end to end, every column of DetectorInput included. The step from a part's last fix to
/// the next part's first (NaN within a part) takes `boundary_dt_s[p - 1]` as its time (the GNSS clock's,
/// as dt_s within a part; empty: the boot clock's t_boot_s difference, which carries each fix's
/// logging jitter), the Haversine distance of the two fixes as its GNSS step, NaN as its predicted
/// step (no model prediction spans two segments), and is a gap where it is longer than `gap_factor` x
/// the part's median step (align's rule for a dropped epoch). Throws DataError naming `source` when
/// the parts are not in time order or differ in their optional columns (same_optional_columns).
DetectorInput concatenate_drive(const std::vector<DetectorInput>& parts,
                                const std::vector<double>& boundary_dt_s = {}, const std::string& source = "",
                                double gap_factor = 1.5);

}  // namespace gnssguard
