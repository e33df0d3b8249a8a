// Synthetic segments reproduce the real segment's statistics within stated tolerances.
#include "synth/calibration.hpp"

#include <gtest/gtest.h>

#include "support/test_support.hpp"
#include "synth/synthetic_tree.hpp"

namespace gnssguard::synth {
namespace {

namespace fs = std::filesystem;

const fs::path kRealSegment = gnssguard::testing::real_segment_dir();

// One synthetic minute of each road, generated once for the suite. ctest runs every test in its own
// process, two at a time: each process writes its own scratch folder (a shared one raced).
class Calibration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
    scratch_ = new gnssguard::testing::ScratchDir("calibration");
    real_ = new SegmentStatistics(measure_segment_statistics(kRealSegment));
    for (const std::string road : {"freeway", "urban"}) {
      SynthOptions options;
      options.road = road;
      options.output_dir = scratch_->path() / road;
      options.overwrite = true;
      options.segments = 2;
      options.segments_per_route = 2;
      options.seed = 4;
      const SynthSummary summary = write_synthetic_tree(options);
      synthetic_.push_back(measure_segment_statistics(summary.segment_dirs[1]));
    }
  }
  static void TearDownTestSuite() {
    delete real_;
    delete scratch_;
  }
  static gnssguard::testing::ScratchDir* scratch_;
  static SegmentStatistics* real_;
  static std::vector<SegmentStatistics> synthetic_;
};
gnssguard::testing::ScratchDir* Calibration::scratch_ = nullptr;
SegmentStatistics* Calibration::real_ = nullptr;
std::vector<SegmentStatistics> Calibration::synthetic_;

TEST_F(Calibration, RealSegmentStatisticsMatchTheDocumentedFacts) {
  EXPECT_EQ(real_->gnss.samples, 579u);
  EXPECT_NEAR(real_->dropped_epoch_fraction, 19.0 / 578.0, 1e-9);
  EXPECT_NEAR(real_->can_gnss_speed_ratio, 0.9915, 0.001);
  EXPECT_NEAR(real_->accel_mean_mps2[2], -9.66, 0.01);  // gravity on the down axis, negative
  EXPECT_GT(real_->yaw_rate_gyro_correlation, 0.7);     // yaw = minus gyro down
  // The UTC clock aligns fixes with truth far better than the jittery log time.
  EXPECT_LT(real_->step_error_utc_m.abs_mean, 0.2 * real_->step_error_log_time_m.abs_mean);
}

// Tolerances: rates within 2 %; noise levels within 20 % (one minute of data, and the driving differs:
// the filter residual includes real motion); the per-step GNSS error within a factor 1.5 of the real
// one (it is what the detectors' thresholds are calibrated on); drops within 0.5..2x (19 events on
// the real segment, Poisson scatter); absolute error 1-4 m (a slowly varying bias, ~2 m real).
TEST_F(Calibration, SyntheticStreamRatesMatchTheRealSegment) {
  for (const auto& s : synthetic_) {
    EXPECT_NEAR(s.gnss.dt_median_s, real_->gnss.dt_median_s, 0.002);
    EXPECT_NEAR(s.can_speed.rate_hz / real_->can_speed.rate_hz, 1.0, 0.02);
    EXPECT_NEAR(s.steering.rate_hz / real_->steering.rate_hz, 1.0, 0.02);
    EXPECT_NEAR(s.accelerometer.rate_hz / real_->accelerometer.rate_hz, 1.0, 0.02);
    EXPECT_NEAR(s.pose.rate_hz, 20.0, 0.05);
    EXPECT_NEAR(s.gnss_log_lag_mean_s, real_->gnss_log_lag_mean_s, 0.01);
    EXPECT_GT(s.dropped_epoch_fraction, 0.5 * real_->dropped_epoch_fraction);
    EXPECT_LT(s.dropped_epoch_fraction, 2.0 * real_->dropped_epoch_fraction);
  }
}

TEST_F(Calibration, SyntheticGnssErrorsMatchTheRealSegment) {
  for (const auto& s : synthetic_) {
    EXPECT_NEAR(s.step_error_utc_m.abs_mean / real_->step_error_utc_m.abs_mean, 1.0, 0.5);
    EXPECT_NEAR(s.step_error_utc_m.p99 / real_->step_error_utc_m.p99, 1.0, 0.5);
    EXPECT_LT(std::abs(s.step_error_utc_m.mean), 0.01);
    // One draw of a bias with sigma 1.5 m per axis (Rayleigh mean 1.9 m): bounds, not a match.
    EXPECT_GT(s.horizontal_error_m.abs_mean, 0.1);
    EXPECT_LT(s.horizontal_error_m.abs_mean, 6.0);
    EXPECT_LT(s.step_error_utc_m.abs_mean, 0.2 * s.step_error_log_time_m.abs_mean);
  }
}

TEST_F(Calibration, SyntheticSensorScaleNoiseAndConventionsMatchTheRealSegment) {
  // The ratio is measured with CAN at the log time, 0.2 s after the fix: in stop-and-go urban driving
  // that lag alone moves it by a few 0.1 %, so urban gets 0.005 and the gentle freeway 0.002.
  EXPECT_NEAR(synthetic_[0].can_gnss_speed_ratio, real_->can_gnss_speed_ratio, 0.002);
  EXPECT_NEAR(synthetic_[1].can_gnss_speed_ratio, real_->can_gnss_speed_ratio, 0.005);
  for (const auto& s : synthetic_) {
    EXPECT_NEAR(s.can_speed_noise_mps / real_->can_speed_noise_mps, 1.0, 0.2);
    for (std::size_t axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(s.accel_noise_mps2[axis] / real_->accel_noise_mps2[axis], 1.0, 0.2) << axis;
    }
    EXPECT_NEAR(s.accel_mean_mps2[2], real_->accel_mean_mps2[2], 0.1);
    EXPECT_GT(s.yaw_rate_gyro_correlation, 0.7);
  }
}

// Steering and yaw-rate residuals include the turning itself; only the freeway minute drives as
// gently as the real segment (steering within a few degrees).
TEST_F(Calibration, FreewaySteeringAndGyroNoiseMatchTheRealSegment) {
  const SegmentStatistics& freeway = synthetic_[0];
  // The driver's corrections reach the steering wheel amplified by understeer, 1 + K v^2 / L: about
  // 2.1 at the freeway's 28 m/s and 1.5 on the real minute's 17 m/s (docs/synthetic-data.md, "Steering").
  const VehicleParameters car = comma_profile().vehicle;
  const double amplification = 1.0 + car.understeer_gradient_rad_per_mps2 * 28.0 * 28.0 / car.wheelbase_m;
  EXPECT_GT(freeway.steering_noise_deg / real_->steering_noise_deg, 0.8);
  EXPECT_LT(freeway.steering_noise_deg / real_->steering_noise_deg, 1.2 * amplification);
  for (std::size_t axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(freeway.gyro_noise_radps[axis] / real_->gyro_noise_radps[axis], 1.0, 0.2) << axis;
  }
}

TEST_F(Calibration, TableShowsRealAndSyntheticSideBySide) {
  const std::string table = format_statistics_table({"real", "synthetic"}, {*real_, synthetic_[0]});
  EXPECT_NE(table.find("| statistic | real | synthetic |"), std::string::npos);
  EXPECT_NE(table.find("| dropped epochs (utc step 200 ms) | 3.3 % |"), std::string::npos) << table;
}

}  // namespace
}  // namespace gnssguard::synth
