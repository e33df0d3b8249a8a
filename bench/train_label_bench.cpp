// Trains our LSTM on a label.h5 (docs/hdf5-schema.md) and prints one JSON line with the wall
// time and the test-split metrics; bench/compare_pytorch.py runs it next to PyTorch.
// Usage: bench_train_label LABEL.h5 [--epochs N] [--seed S] [--window W] [--loss mae|mse|huber]
#include <H5Cpp.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/lstm_predictor.hpp"
#include "model/trainer.hpp"

namespace {

using gnssguard::SequenceSet;

std::vector<double> read_doubles(H5::H5File& file, const std::string& path, std::vector<hsize_t>& dims) {
  H5::DataSet dataset = file.openDataSet(path);
  H5::DataSpace space = dataset.getSpace();
  dims.assign(static_cast<std::size_t>(space.getSimpleExtentNdims()), 0);
  space.getSimpleExtentDims(dims.data());
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  std::vector<double> values(count);
  dataset.read(values.data(), H5::PredType::NATIVE_DOUBLE);
  return values;
}

struct Split {
  Eigen::MatrixXf features;  // normalised, N x F
  Eigen::VectorXf targets;
  std::vector<int> segment;
};

struct Label {
  Split splits[3];  // train, validation, test
  int features = 0;
};

Label read_label(const std::string& path) {
  H5::H5File file(path, H5F_ACC_RDONLY);
  std::vector<hsize_t> dims, unused;
  const std::vector<double> features = read_doubles(file, "/samples/features", dims);
  const std::vector<double> target = read_doubles(file, "/samples/target_step_m", unused);
  const std::vector<double> split = read_doubles(file, "/samples/split", unused);
  const std::vector<double> lower = read_doubles(file, "/normalization/min", unused);
  const std::vector<double> upper = read_doubles(file, "/normalization/max", unused);
  std::vector<double> segment(target.size(), 0.0);
  if (file.nameExists("/samples/segment")) segment = read_doubles(file, "/samples/segment", unused);
  if (dims.size() != 2 || dims[0] != target.size() || dims[1] != lower.size() ||
      upper.size() != lower.size()) {
    throw std::runtime_error(path +
                             ": /samples/features: expected N x F matching target_step_m and normalization");
  }
  Label label;
  label.features = static_cast<int>(dims[1]);
  std::vector<std::size_t> rows[3];
  for (std::size_t r = 0; r < target.size(); ++r) {
    const auto s = static_cast<int>(split[r]);
    if (s >= 0 && s <= 2) rows[s].push_back(r);
  }
  for (int s = 0; s < 3; ++s) {
    Split& out = label.splits[s];
    out.features.resize(static_cast<Eigen::Index>(rows[s].size()), label.features);
    out.targets.resize(static_cast<Eigen::Index>(rows[s].size()));
    for (std::size_t k = 0; k < rows[s].size(); ++k) {
      const std::size_t r = rows[s][k];
      for (int f = 0; f < label.features; ++f) {
        const double span = upper[f] > lower[f] ? upper[f] - lower[f] : 1.0;  // min-max to [0, 1] (paper)
        out.features(static_cast<Eigen::Index>(k), f) =
            static_cast<float>((features[r * dims[1] + f] - lower[f]) / span);
      }
      out.targets[static_cast<Eigen::Index>(k)] = static_cast<float>(target[r]);
      out.segment.push_back(static_cast<int>(segment[r]));
    }
  }
  return label;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2)
      throw std::runtime_error("usage: bench_train_label LABEL.h5 [--epochs N] [--seed S] [--window W]");
    gnssguard::TrainOptions options;
    gnssguard::LstmConfig config;
    for (int k = 2; k + 1 < argc; k += 2) {
      const std::string key = argv[k];
      const std::string value = argv[k + 1];
      if (key == "--epochs")
        options.epochs = std::stoi(value);
      else if (key == "--seed")
        options.seed = std::stoull(value);
      else if (key == "--window")
        config.window = std::stoi(value);
      else if (key == "--loss")
        options.loss.kind = gnssguard::loss_kind_from_string(value);
      else
        throw std::runtime_error("unknown option " + key);
    }
    const Label label = read_label(argv[1]);
    config.input_features = label.features;
    SequenceSet sets[3];
    for (int s = 0; s < 3; ++s) {
      sets[s] = gnssguard::make_sequence_set(label.splits[s].features, label.splits[s].targets, config.window,
                                             label.splits[s].segment);
    }
    const gnssguard::TrainResult result = gnssguard::train_lstm(sets[0], sets[1], config, options);
    const Eigen::VectorXf predicted = gnssguard::predict(result.model, sets[2].inputs);
    const Eigen::ArrayXd error = (predicted - sets[2].targets).cast<double>().array().abs();
    const double count = static_cast<double>(std::max<Eigen::Index>(1, error.size()));
    std::printf("%s\n",
                fmt::format("{{\"tool\": \"gnssguard\", \"train_seconds\": {:.4f}, \"epochs\": {}, "
                            "\"best_epoch\": {}, \"train\": {}, \"validation\": {}, \"test\": {}, "
                            "\"test_mae_m\": {:.6f}, \"test_rmse_m\": {:.6f}, \"test_max_m\": {:.6f}}}",
                            result.seconds, result.train_loss.size(), result.best_epoch, sets[0].size(),
                            sets[1].size(), sets[2].size(), error.sum() / count,
                            std::sqrt(error.square().sum() / count), error.size() ? error.maxCoeff() : 0.0)
                    .c_str());
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_train_label: %s\n", error.what());
    return 1;
  }
}
