// The steering-versus-yaw-rate residual (signal/steering_residual.hpp): the fit itself, and the
// synthetic steering held to the real drives' residual within a factor of 1.5 (docs/synthetic-data.md,
// "Steering"): the comma profile against the real comma minute, phone-bmw against the BMW drive.
#include "signal/steering_residual.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "core/error.hpp"
#include "io/npy.hpp"
#include "support/test_support.hpp"
#include "synth/calibration.hpp"
#include "synth/synthetic_tree.hpp"

namespace gnssguard {
namespace {

namespace fs = std::filesystem;

// Exactly a x speed x steering + b plus white noise of `noise_radps`, 10 Hz, at 10 m/s.
SteeringYawSamples linear_car(double a, double b, double noise_radps, int count) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  SteeringYawSamples s{Eigen::VectorXd(count), Eigen::VectorXd(count), Eigen::VectorXd(count),
                       Eigen::VectorXd(count)};
  for (int i = 0; i < count; ++i) {
    s.t_s[i] = 0.1 * i;
    s.speed_mps[i] = 10.0;
    s.steering_deg[i] = 30.0 * std::sin(0.05 * i);
    s.yaw_rate_radps[i] = a * 10.0 * s.steering_deg[i] + b + noise_radps * normal(rng);
  }
  return s;
}

TEST(SteeringResidual, FitRecoversTheLineAndTheWhiteNoise) {
  const SteeringResidual fit = fit_steering_residual({linear_car(4.4e-4, -0.003, 0.01, 4000)});
  EXPECT_EQ(fit.samples, 4000u);
  EXPECT_NEAR(fit.slope_radps_per_mps_deg, 4.4e-4, 3e-6);
  EXPECT_NEAR(fit.offset_radps, -0.003, 5e-4);
  EXPECT_NEAR(fit.residual_rms_radps, 0.01, 5e-4);
  EXPECT_GT(fit.correlation, 0.99);
  // A 1 s average of ten white samples: sqrt(10) less.
  EXPECT_NEAR(fit.smoothed_residual_rms_radps, 0.01 / std::sqrt(10.0), 6e-4);
  EXPECT_LT(fit.smoothed_samples, fit.samples);  // the first and last half second have no whole window
}

TEST(SteeringResidual, SlowSamplesAreLeftOut) {
  SteeringYawSamples s = linear_car(4.4e-4, 0.0, 0.0, 100);
  s.speed_mps.head(60).setConstant(2.0);  // below 3 m/s, with a yaw rate no line explains
  s.yaw_rate_radps.head(60).setConstant(1.0);
  const SteeringResidual fit = fit_steering_residual({s});
  EXPECT_EQ(fit.samples, 40u);
  EXPECT_NEAR(fit.residual_rms_radps, 0.0, 1e-12);
}

TEST(SteeringResidual, ADriveThatNeverSteersIsADataError) {
  SteeringYawSamples s = linear_car(4.4e-4, 0.0, 0.01, 100);
  s.steering_deg.setZero();
  try {
    fit_steering_residual({s});
    FAIL() << "expected a DataError";
  } catch (const DataError& error) {
    EXPECT_NE(std::string(error.what()).find("varying speed x steering"), std::string::npos) << error.what();
  }
}

TEST(SteeringResidual, SamplesOutsideTheCanStreamsAreLeftOut) {
  const Eigen::VectorXd t_yaw = Eigen::VectorXd::LinSpaced(11, 0.0, 1.0);
  const Eigen::VectorXd t_can = Eigen::VectorXd::LinSpaced(5, 0.25, 0.75);
  const SteeringYawSamples s =
      steering_yaw_samples(t_yaw, Eigen::VectorXd::Zero(11), t_can, Eigen::VectorXd::Constant(5, 10.0), t_can,
                           Eigen::VectorXd::LinSpaced(5, 0.0, 4.0));
  ASSERT_EQ(s.t_s.size(), 5);  // 0.3 .. 0.7
  EXPECT_DOUBLE_EQ(s.t_s[0], 0.3);
  EXPECT_NEAR(s.steering_deg[0], 0.4, 1e-12);  // 8 deg/s from 0 deg at 0.25 s
  EXPECT_DOUBLE_EQ(s.speed_mps[4], 10.0);
}

// One synthetic tree; the fit per route (one car's drive, as each real drive is one), and their median.
struct RouteResiduals {
  double raw_radps = 0.0, smoothed_radps = 0.0;
};
RouteResiduals synthetic_residual(const std::string& name, const std::string& synth_table, int routes,
                                  int segments_per_route) {
  const testing::ScratchDir dir("steering-residual-" + name);
  Manifest manifest = Manifest::parse(synth_table, "m.toml");
  ManifestSection section = manifest.section("synth");
  synth::SynthOptions options = synth::SynthOptions::from_manifest(section);
  options.output_dir = dir / "tree";
  options.segments = routes * segments_per_route;
  options.segments_per_route = segments_per_route;
  const synth::SynthSummary summary = synth::write_synthetic_tree(options);
  std::vector<double> raw, smoothed;
  for (int r = 0; r < routes; ++r) {
    std::vector<SteeringYawSamples> route;
    for (int k = 0; k < segments_per_route; ++k)
      route.push_back(synth::read_steering_yaw_samples(
          summary.segment_dirs[static_cast<std::size_t>(r * segments_per_route + k)]));
    const SteeringResidual fit = fit_steering_residual(route);
    raw.push_back(fit.residual_rms_radps);
    smoothed.push_back(fit.smoothed_residual_rms_radps);
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  return {median(raw), median(smoothed)};
}

void expect_within_factor(double synthetic, double real, const std::string& what) {
  EXPECT_LE(synthetic, 1.5 * real) << what << ": synthetic " << synthetic << " real " << real;
  EXPECT_GE(synthetic, real / 1.5) << what << ": synthetic " << synthetic << " real " << real;
}

TEST(SyntheticSteering, TheCommaProfileMatchesTheRealCommaMinute) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const SteeringResidual real =
      fit_steering_residual({synth::read_steering_yaw_samples(testing::real_segment_dir())});
  // The measured minute (docs/synthetic-data.md): 0.0037 rad/s raw, 0.0012 after 1 s.
  EXPECT_NEAR(real.residual_rms_radps, 0.0037, 0.0002);
  const RouteResiduals synthetic =
      synthetic_residual("comma", "[synth]\nroad = \"freeway\"\nprofile = \"comma\"\nseed = 3\n", 5, 1);
  expect_within_factor(synthetic.raw_radps, real.residual_rms_radps, "raw");
  expect_within_factor(synthetic.smoothed_radps, real.smoothed_residual_rms_radps, "after 1 s");
}

// The BMW drive's numbers as measured (its README; docs/synthetic-data.md), for a checkout without it.
constexpr double kBmwResidualRadps = 0.019;
constexpr double kBmwSmoothedResidualRadps = 0.012;

TEST(SyntheticSteering, ThePhoneBmwProfileMatchesTheBmwDrive) {
  double real_raw = kBmwResidualRadps, real_smoothed = kBmwSmoothedResidualRadps;
  const fs::path route =
      testing::bmw_data_root() / "comma2k19" / "bmw_m235i" / "a0b1c2d3e4f5a6b7|2018-04-08--10-31-37";
  if (fs::exists(route)) {
    std::vector<SteeringYawSamples> segments;
    for (int k = 0; k < 6; ++k)
      segments.push_back(synth::read_steering_yaw_samples(route / std::to_string(k)));
    const SteeringResidual real = fit_steering_residual(segments);
    EXPECT_NEAR(real.slope_radps_per_mps_deg, 4.405e-4, 5e-7);
    EXPECT_NEAR(real.correlation, 0.972, 0.001);
    EXPECT_NEAR(real.residual_rms_radps, kBmwResidualRadps, 0.0005);
    EXPECT_NEAR(real.smoothed_residual_rms_radps, kBmwSmoothedResidualRadps, 0.0005);
    real_raw = real.residual_rms_radps, real_smoothed = real.smoothed_residual_rms_radps;
  }
  const RouteResiduals synthetic =
      synthetic_residual("phone", "[synth]\nroad = \"urban\"\nprofile = \"phone-bmw\"\nseed = 3\n", 5, 3);
  expect_within_factor(synthetic.raw_radps, real_raw, "raw");
  expect_within_factor(synthetic.smoothed_radps, real_smoothed, "after 1 s");
}

}  // namespace
}  // namespace gnssguard
