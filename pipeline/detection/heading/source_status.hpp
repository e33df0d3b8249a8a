// One status record per heading-rate source, shaped as PX4 EKF2's estimator_aid_source1d: what the
// source said against the filter at its last sample and how often it was fused or rejected.
#pragma once

#include <cstdint>

namespace gnssguard {

struct HeadingSourceStatus {
  bool present = false;  ///< the drive has the source and it gave a sample at this fix
  /// Prediction minus observation, rad/s (EKF2's sign): the heading rate the filter expects the
  /// source to read, minus what it read (steering and wheel speeds: the rate their model gives).
  double innovation_radps = 0.0;
  double innovation_variance_radps2 = 0.0;  ///< of the innovation, before the heavy-tail weighting
  /// innovation^2 / (gate^2 x innovation variance): above 1 the sample is not fused.
  double test_ratio = 0.0;
  double weight = 1.0;               ///< the Huber weight its variance was divided by (1: a Gaussian sample)
  double noise_sigma_radps = 0.0;    ///< the source's white noise as learnt so far on this drive
  bool fused = false;                ///< this sample updated the filter
  bool innovation_rejected = false;  ///< this sample failed its gate
  bool timed_out = false;            ///< the source kept failing and is held out of the fusion for a while
  std::uint32_t fused_count = 0;     ///< samples fused so far on this drive
  std::uint32_t rejected_count = 0;  ///< samples rejected so far (gate or time-out)
  std::uint32_t time_out_count = 0;  ///< times the source was held out
};

}  // namespace gnssguard
