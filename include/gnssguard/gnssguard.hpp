// gnssguard's public API, all of it: the streaming consistency monitor (monitor.hpp), drives from a
// comma2k19 segment or an align.h5 (drive.hpp), a whole drive scored by the monitor (score_drive.hpp)
// or by any detector of the registry (score_detector.hpp), and the detect.h5 a run wrote
// (detect_file.hpp). Installed with the library: find_package(gnssguard) and
// target_link_libraries(program PRIVATE gnssguard::gnssguard).
#pragma once

#include "gnssguard/detect_file.hpp"
#include "gnssguard/drive.hpp"
#include "gnssguard/monitor.hpp"
#include "gnssguard/score_detector.hpp"
#include "gnssguard/score_drive.hpp"
