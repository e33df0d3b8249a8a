// The public Drive (include/gnssguard/drive.hpp) to and from the library's aligned segment and
// detector input.
#pragma once

#include "detection/signals/detector_io.hpp"
#include "gnssguard/drive.hpp"
#include "schema/aligned_segment.hpp"

namespace gnssguard::api {

Drive from_library(const AlignedSegment& segment);
/// The detector input of the drive's own fixes (no model prediction); a DataError naming the
/// drive's source when its series differ in length.
DetectorInput to_detector_input(const Drive& drive);

}  // namespace gnssguard::api
