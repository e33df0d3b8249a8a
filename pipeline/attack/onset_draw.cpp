// Drawing many onsets over the test drives, stratified by what the car does there.
#include "attack/onset_draw.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "core/random_numbers.hpp"
#include "schema/label_file.hpp"

namespace gnssguard {
namespace {

constexpr std::uint64_t kOnsetStream = 7;  // mix_seed stream id of the onset draws

// FNV-1a: the scenario's name as a number, so a table's onsets do not move when tables are reordered.
std::uint64_t name_id(std::string_view name) {
  std::uint64_t hash = 1469598103934665603ULL;
  for (const char c : name) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ULL;
  }
  return hash;
}

double wrapped_deg(double degrees) { return std::remainder(degrees, 360.0); }

struct Candidate {
  std::size_t segment;
  Eigen::Index fix;
};

}  // namespace

std::string_view to_string(DriveCondition condition) {
  switch (condition) {
    case DriveCondition::standing:
      return "standing";
    case DriveCondition::straight:
      return "straight";
    case DriveCondition::turning:
      return "turning";
  }
  return "straight";
}

DriveCondition drive_condition(const AlignedSegment& segment, Eigen::Index fix) {
  const Eigen::Index n = segment.fix_count();
  const double t = segment.t_boot_s[fix];
  Eigen::Index first = fix, last = fix;
  while (first > 0 && segment.t_boot_s[first - 1] >= t - 0.5 * kConditionWindowS) --first;
  while (last + 1 < n && segment.t_boot_s[last + 1] <= t + 0.5 * kConditionWindowS) ++last;
  const Eigen::Index count = last - first + 1;
  if (segment.can_speed_mps.segment(first, count).mean() < kStandingSpeedMps) return DriveCondition::standing;
  double yaw_rate_radps = 0.0;
  if (segment.has_gyro()) {
    yaw_rate_radps = segment.gyro_down_radps.segment(first, count).cwiseAbs().mean();
  } else if (last > first) {
    double turned_deg = 0.0;  // summed step by step, so a course through north does not wrap
    for (Eigen::Index i = first; i < last; ++i)
      turned_deg += wrapped_deg(segment.bearing_deg[i + 1] - segment.bearing_deg[i]);
    yaw_rate_radps = std::abs(turned_deg) * M_PI / 180.0 / (segment.t_boot_s[last] - segment.t_boot_s[first]);
  }
  return yaw_rate_radps > kTurningYawRateRadps ? DriveCondition::turning : DriveCondition::straight;
}

std::vector<std::vector<std::uint8_t>> read_test_fixes(const std::filesystem::path& label_file,
                                                       const std::vector<AlignedSegment>& segments) {
  // label.h5's one reader, with its checks of the samples' sizes and values.
  const LabelSet labels = read_label_file(label_file);
  const std::vector<std::int64_t>& segment = labels.segment;
  const std::vector<std::int64_t>& fix = labels.fix_index;
  const std::vector<std::int64_t>& split = labels.split;
  std::vector<std::vector<std::uint8_t>> test(segments.size());
  for (std::size_t s = 0; s < segments.size(); ++s) test[s].assign(segments[s].fix_count(), 0);
  for (std::size_t k = 0; k < segment.size(); ++k) {
    if (split[k] != kSplitTest) continue;
    const bool inside = segment[k] >= 0 && static_cast<std::size_t>(segment[k]) < segments.size() &&
                        fix[k] >= 0 && fix[k] < segments[segment[k]].fix_count();
    if (!inside) {
      throw DataError(
          label_file.string(), label_file::kFixIndex,
          fmt::format("sample {} names fix {} of segment {}, not in align.h5", k, fix[k], segment[k]));
    }
    test[segment[k]][fix[k]] = 1;
  }
  return test;
}

std::vector<DrawnOnset> draw_onsets(const std::vector<AlignedSegment>& segments,
                                    const std::vector<std::vector<std::uint8_t>>& test_fixes,
                                    const OnsetDrawSettings& settings) {
  constexpr std::size_t kClasses = std::size(kDriveConditions);
  std::vector<Candidate> candidates[kClasses];
  for (std::size_t s = 0; s < segments.size() && s < test_fixes.size(); ++s) {
    const AlignedSegment& segment = segments[s];
    const Eigen::Index n = segment.fix_count();
    if (n < 2) continue;
    for (Eigen::Index i = 0; i < n && i < static_cast<Eigen::Index>(test_fixes[s].size()); ++i) {
      if (!test_fixes[s][i]) continue;
      const double since_start_s = segment.t_boot_s[i] - segment.t_boot_s[0];
      const double until_end_s = segment.t_boot_s[n - 1] - segment.t_boot_s[i];
      if (since_start_s < settings.earliest_s || until_end_s < settings.room_s) continue;
      const DriveCondition condition = drive_condition(segment, i);
      for (std::size_t c = 0; c < kClasses; ++c)
        if (kDriveConditions[c] == condition) candidates[c].push_back({s, i});
    }
  }
  // Each class's share: a third each, then what an empty class cannot take goes to the others.
  std::size_t share[kClasses] = {};
  std::size_t usable = 0;
  for (const auto& list : candidates) usable += list.empty() ? 0 : 1;
  if (usable == 0) return {};
  std::size_t given = 0;
  for (std::size_t k = 0; given < settings.onsets; ++k) {
    const std::size_t c = k % kClasses;
    if (candidates[c].empty()) continue;
    ++share[c];
    ++given;
  }
  RandomStream stream(mix_seed(settings.seed, name_id(settings.name)), kOnsetStream);
  std::vector<DrawnOnset> onsets;
  for (std::size_t c = 0; c < kClasses; ++c) {
    std::vector<Candidate>& list = candidates[c];
    std::size_t left = list.size();  // partial Fisher-Yates: list[left..) holds the ones drawn
    for (std::size_t k = 0; k < share[c]; ++k) {
      if (left == 0) left = list.size();  // more onsets than candidates: draw them again
      const auto pick = static_cast<std::size_t>(uniform_index(stream.engine(), left));
      std::swap(list[pick], list[left - 1]);
      --left;
      const Candidate& chosen = list[left];
      const AlignedSegment& segment = segments[chosen.segment];
      // The injection starts at the first fix with t >= t0 + onset_s: keep rounding from moving it on.
      double onset_s = segment.t_boot_s[chosen.fix] - segment.t_boot_s[0];
      while (segment.t_boot_s[0] + onset_s > segment.t_boot_s[chosen.fix])
        onset_s = std::nextafter(onset_s, 0.0);
      onsets.push_back({onsets.size(), chosen.segment, chosen.fix, onset_s, kDriveConditions[c]});
    }
  }
  return onsets;
}

}  // namespace gnssguard
