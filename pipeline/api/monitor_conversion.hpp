// The public monitor values (include/gnssguard/monitor.hpp) to and from the library's own, in one
// place: the public API adds no behaviour, only the translation.
#pragma once

#include "detection/detectors/monitor/consistency_monitor.hpp"
#include "gnssguard/monitor.hpp"

namespace gnssguard::api {

gnssguard::NoiseModel to_library(const NoiseModel& noise);
NoiseModel from_library(const gnssguard::NoiseModel& noise);
gnssguard::MonitorOptions to_library(const MonitorOptions& options);
MonitorOptions from_library(const gnssguard::MonitorOptions& options);
MonitorScore from_library(const gnssguard::MonitorScore& score);

}  // namespace gnssguard::api
