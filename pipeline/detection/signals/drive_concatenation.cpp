// Concatenating drives: every column, and the steps across the boundaries.
#include "detection/signals/drive_concatenation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "geo/haversine.hpp"

namespace gnssguard {
namespace {

bool has(const Eigen::VectorXd& column) { return column.size() > 0; }

/// The median of the finite steps of `dt_s`; NaN when there are none.
double median_step_s(const Eigen::VectorXd& dt_s) {
  std::vector<double> steps;
  for (const double dt : dt_s) {
    if (std::isfinite(dt)) steps.push_back(dt);
  }
  if (steps.empty()) return NAN;
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

/// Copies `part`'s column into `all` at `at`; nothing for an optional column the drives lack.
void put(Eigen::VectorXd& all, const Eigen::VectorXd& part, Eigen::Index at) {
  if (all.size() > 0) all.segment(at, part.size()) = part;
}

}  // namespace

bool same_optional_columns(const DetectorInput& a, const DetectorInput& b) {
  return has(a.predicted_step_m) == has(b.predicted_step_m) && a.has_gyro() == b.has_gyro() &&
         a.has_rear_wheel_speeds() == b.has_rear_wheel_speeds();
}

DetectorInput concatenate_drive(const std::vector<DetectorInput>& parts,
                                const std::vector<double>& boundary_dt_s, const std::string& source,
                                double gap_factor) {
  if (parts.empty()) return {};
  if (!boundary_dt_s.empty() && boundary_dt_s.size() + 1 != parts.size())
    throw DataError(source, "dt_s",
                    fmt::format("expected {} boundary steps for {} drives, got {}", parts.size() - 1,
                                parts.size(), boundary_dt_s.size()));
  Eigen::Index total = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    parts[p].validate(source);
    if (p > 0 && !same_optional_columns(parts[p - 1], parts[p]))
      throw DataError(source, "",
                      fmt::format("drive {} differs from the one before it in its optional columns "
                                  "(predicted step, gyro, rear wheel speeds)",
                                  p));
    if (p > 0 && parts[p - 1].fix_count() > 0 && parts[p].fix_count() > 0 &&
        !(parts[p].t_boot_s[0] > parts[p - 1].t_boot_s[parts[p - 1].fix_count() - 1]))
      throw DataError(source, "t_boot_s",
                      fmt::format("drive {} does not begin after the one before it ends", p));
    if (p > 0 && !boundary_dt_s.empty() && !(boundary_dt_s[p - 1] > 0.0))
      throw DataError(source, "dt_s",
                      fmt::format("the step into drive {} takes {} s", p, boundary_dt_s[p - 1]));
    total += parts[p].fix_count();
  }
  const DetectorInput& first = parts.front();
  DetectorInput all;
  for (Eigen::VectorXd* column : {&all.t_boot_s, &all.dt_s, &all.lat_deg, &all.lon_deg, &all.gnss_step_m,
                                  &all.can_speed_mps, &all.steering_deg})
    column->resize(total);
  if (has(first.predicted_step_m)) all.predicted_step_m.resize(total);
  if (first.has_gyro()) all.gyro_down_radps.resize(total);
  if (first.has_rear_wheel_speeds()) {
    all.wheel_speed_rear_left_mps.resize(total);
    all.wheel_speed_rear_right_mps.resize(total);
  }
  all.gap.reserve(static_cast<std::size_t>(total));
  Eigen::Index at = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const DetectorInput& part = parts[p];
    const Eigen::Index n = part.fix_count();
    if (n == 0) continue;
    put(all.t_boot_s, part.t_boot_s, at);
    put(all.dt_s, part.dt_s, at);
    put(all.lat_deg, part.lat_deg, at);
    put(all.lon_deg, part.lon_deg, at);
    put(all.gnss_step_m, part.gnss_step_m, at);
    put(all.predicted_step_m, part.predicted_step_m, at);
    put(all.can_speed_mps, part.can_speed_mps, at);
    put(all.gyro_down_radps, part.gyro_down_radps, at);
    put(all.steering_deg, part.steering_deg, at);
    put(all.wheel_speed_rear_left_mps, part.wheel_speed_rear_left_mps, at);
    put(all.wheel_speed_rear_right_mps, part.wheel_speed_rear_right_mps, at);
    all.gap.insert(all.gap.end(), part.gap.begin(), part.gap.end());
    const Eigen::Index last = at + n - 1;
    if (at > 0) {  // the step from the previous part's last fix into this one
      const Eigen::Index before = at - 1;
      const double step_s =
          boundary_dt_s.empty() ? part.t_boot_s[0] - all.t_boot_s[before] : boundary_dt_s[p - 1];
      all.dt_s[before] = step_s;
      all.gnss_step_m[before] =
          haversine_distance_m(all.lat_deg[before], all.lon_deg[before], part.lat_deg[0], part.lon_deg[0]);
      if (has(all.predicted_step_m)) all.predicted_step_m[before] = NAN;
      const double nominal_s = median_step_s(parts[p - 1].dt_s);
      all.gap[static_cast<std::size_t>(before)] = std::isfinite(nominal_s) && step_s > gap_factor * nominal_s;
    }
    at = last + 1;
  }
  return all;
}

}  // namespace gnssguard
