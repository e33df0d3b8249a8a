// The noise model and the monitor on the real comma2k19 minute: fitted on its first 60 %
// (the example manifest's training split), judged on the rest.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "align/align.hpp"
#include "detection/detectors/monitor/monitor_detector.hpp"
#include "detection/detectors/monitor/monitor_fit.hpp"
#include "detection/noise/noise_fit.hpp"
#include "detection/thresholds/monitor_thresholds.hpp"
#include "ingest/segment_reader.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

struct RealFit {
  DetectorInput input;
  Eigen::Index train_end = 0;  // fixes [0, train_end) are the training split
  MotionOptions motion;
  NoiseFit fit;
};

const RealFit& real_fit() {
  static const RealFit fit = [] {
    AlignedSegmentSummary summary;
    const AlignedSegment s =
        align_segment(read_segment(testing::real_segment_dir()), AlignOptions{}, summary);
    RealFit r;
    r.input = make_detector_input(s, s.lat_deg, s.lon_deg, Eigen::VectorXd());
    r.train_end = static_cast<Eigen::Index>(0.6 * static_cast<double>(s.fix_count()));
    r.motion.speed_scale = fit_speed_scale(r.input, 0, r.train_end - 1);
    r.motion.gyro_bias_radps = estimate_gyro_bias_radps(r.input, r.motion, 0, r.train_end - 1);
    r.fit = fit_noise_model({fix_stretch(r.input, 0, r.train_end - 1)}, r.motion);
    r.motion.noise = r.fit.model;
    return r;
  }();
  return fit;
}

MonitorOptions real_monitor_options(const RealFit& r, double false_alarms_per_hour) {
  const MonitorFit fit = fit_monitor({fix_stretch(r.input, 0, r.train_end - 1)}, r.motion);
  std::cout << fmt::format("inflation {:.3f} over {} components, largest {:.2f}\n", fit.inflation,
                           fit.innovations, fit.largest_whitened);
  MonitorOptions options = fit.options;
  options.thresholds = monitor_thresholds_for_rate(options, false_alarms_per_hour, 10.0);
  std::cout << fmt::format("thresholds at {} per hour: windowed NIS {:.2f}, CUSUM h {:.2f}\n",
                           false_alarms_per_hour, options.thresholds.windowed_nis, options.thresholds.cusum);
  return options;
}

TEST(RealSegmentMonitor, FittedNoiseModelIsPhysical) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const NoiseModel& m = real_fit().fit.model;
  std::cout << fmt::format(
      "white {:.4f} m, walk {:.3g} m2/s, drift {:.4f} m/s, scale err {:.4f}, gyro arw {:.3g}, bias err "
      "{:.3g}, gyro scale {:.3f}; samples {} {}\n",
      m.position_white_m, m.position_walk_m2ps, m.position_drift_mps, m.speed_scale_error,
      m.gyro_noise_rad_per_sqrt_s, m.gyro_bias_error_radps, m.gyro_scale_error,
      real_fit().fit.displacement_samples, real_fit().fit.heading_samples);
  // The minute's facts (README): steps agree with CAN x dt to about 2 cm, and the u-blox error is
  // a slowly moving bias of about 2 m: centimetres per second.
  EXPECT_LT(m.position_white_m, 0.02);
  EXPECT_LT(std::sqrt(position_difference_variance_m2(m, 0.1)), 0.03);
  EXPECT_GT(m.position_drift_mps, 0.01);
  EXPECT_LT(m.position_drift_mps, 0.2);
}

TEST(RealSegmentMonitor, CleanMinuteAtOneAlarmPerHourDesignRaisesNoAlarmAfterTraining) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const RealFit& r = real_fit();
  const std::vector<MonitorScore> scores = run_monitor(r.input, real_monitor_options(r, 1.0), r.motion);
  double nis = 0, count = 0, max_held_out = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (!scores[i].evaluated) continue;
    nis += scores[i].nis, ++count;
    if (static_cast<Eigen::Index>(i) >= r.train_end) max_held_out = std::max(max_held_out, scores[i].score);
  }
  std::cout << fmt::format("mean nis {:.3f} over {} fixes, largest held-out score {:.3f}\n", nis / count,
                           count, max_held_out);
  EXPECT_GT(count,
            350);  // all but the first 22 s: initial course, noise choice (150 moving fixes), warm-up, window
  EXPECT_LT(max_held_out, 1.0);  // no alarm on the 40 % the fit has not seen
}

}  // namespace
}  // namespace gnssguard
