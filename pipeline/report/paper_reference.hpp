// The paper's own results, the only numbers the report does not read from HDF5: Dasgupta, Rahman,
// Islam, Chowdhury, "Prediction-based GNSS spoofing attack detection for autonomous vehicles",
// TRB 2021 (full text: /work/shared/paper/dasgupta2021-prediction-based-gnss-spoofing-detection.md).
#pragma once

namespace gnssguard::report::paper {

/// Section "Prediction Model Development", equation 4 and the text under it: test-set RMSE and
/// average absolute error of the LSTM step-distance prediction. The paper prints RMSE as
/// (1/N)·sqrt(Σe²), a typo; 0.0242 m is consistent with the real RMSE given MAE 0.0203 m.
constexpr double kRmseM = 0.0242;
constexpr double kMaeM = 0.0203;

/// Section "GNSS Attack Detection Strategy", Figure 8: maximum and minimum absolute test error.
constexpr double kMaxAbsErrorM = 0.0650;
constexpr double kMinAbsErrorM = 0.000046;

/// Same section: GNSS positioning error (u-blox M8 2.5 m, improved 40% by Laika) and the detection
/// threshold gamma = GNSS error + maximum absolute prediction error.
constexpr double kGnssPositionErrorM = 1.5;
constexpr double kGammaM = 1.5650;

/// Section "Analysis of Spoofed Attack Detection Strategy", Figure 9: the exit-ramp spoof is
/// detected "as soon as the vehicle's GNSS receiver is compromised" (at onset), and the
/// computational latency is 5 ms per detection step.
constexpr double kTimeToDetectS = 0.0;
constexpr double kStepLatencyMs = 5.0;

/// Table 4: the LSTM's hyperparameters.
constexpr int kHiddenUnits = 50;
constexpr int kEpochs = 100;
constexpr int kBatchSize = 50;
constexpr double kLearningRate = 0.01;

/// Section "Prediction Model Development": 4500 training and 1487 validation samples (5987 in Figure 3).
constexpr int kTrainingSamples = 4500;
constexpr int kValidationSamples = 1487;

}  // namespace gnssguard::report::paper
