// model.h5: writing a trained model and reading it back.
#include "schema/model_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "core/error.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"

namespace gnssguard {

using namespace model_file;  // this file is the schema: its paths read unqualified

namespace {

void write_training_attributes(Hdf5Writer& writer, const TrainedModel& trained) {
  const TrainOptions& t = trained.training;
  writer.set_attribute(kTraining, "epochs_run", static_cast<std::int64_t>(trained.train_loss.size()));
  writer.set_attribute(kTraining, "best_epoch", static_cast<std::int64_t>(trained.best_epoch));
  writer.set_attribute(kTraining, "stopped_early", static_cast<std::int64_t>(trained.stopped_early));
  writer.set_attribute(kTraining, "seconds", trained.seconds);
  writer.set_attribute(kTraining, "loss", to_string(t.loss.kind));
  writer.set_attribute(kTraining, "huber_delta", t.loss.huber_delta);
  writer.set_attribute(kTraining, "learning_rate", t.learning_rate);
  writer.set_attribute(kTraining, "batch_size", static_cast<std::int64_t>(t.batch_size));
  writer.set_attribute(kTraining, "epochs", static_cast<std::int64_t>(t.epochs));
  writer.set_attribute(kTraining, "patience", static_cast<std::int64_t>(t.patience));
  writer.set_attribute(kTraining, "keep_best", static_cast<std::int64_t>(t.keep_best));
  writer.set_attribute(kTraining, "shuffle", static_cast<std::int64_t>(t.shuffle));
  writer.set_attribute(kTraining, "seed", static_cast<std::int64_t>(t.seed));
}

void write_search(Hdf5Writer& writer, const TrainedModel& trained) {
  const SearchResult& search = *trained.search;
  const auto trials = static_cast<Eigen::Index>(search.trials.size());
  const auto parameters = static_cast<Eigen::Index>(trained.search_parameter_names.size());
  Eigen::MatrixXd values(trials, parameters);
  Eigen::VectorXd objective(trials), seconds(trials);
  std::vector<std::uint8_t> from_cache;
  for (Eigen::Index i = 0; i < trials; ++i) {
    const Trial& trial = search.trials[static_cast<std::size_t>(i)];
    for (Eigen::Index p = 0; p < parameters; ++p) values(i, p) = trial.values[static_cast<std::size_t>(p)];
    objective[i] = trial.objective;
    seconds[i] = trial.seconds;
    from_cache.push_back(trial.from_cache ? 1 : 0);
  }
  writer.write(kSearchValues, values, {"1", trained.search_parameter_names, "hyperparameters per trial"});
  writer.write(kSearchObjective, objective, {"m", {}, trained.search_objective});
  writer.write(kSearchSeconds, seconds, {"s", {}, "wall time per trial"});
  writer.write(kSearchFromCache, from_cache, {"1", {}, "1 when answered from the cache"});
  writer.set_attribute(kSearch, "algorithm", trained.search_algorithm);
  writer.set_attribute(kSearch, "objective", trained.search_objective);
  writer.set_attribute(kSearch, "best_trial", static_cast<std::int64_t>(search.best_trial));
  writer.set_attribute(kSearch, "nlopt_result", search.nlopt_result);
}

// Model files written before issue 12 stored two bias vectors per layer for init = keras too
// (the PyTorch layout); their sum is the one Keras bias, so such a file reads exactly, folded.
Eigen::VectorXf fold_two_bias_parameters(const Eigen::VectorXd& two_bias, const LstmConfig& config) {
  LstmConfig two_bias_config = config;
  two_bias_config.init = Initialization::kPyTorch;
  const LstmLayout from = lstm_layout(two_bias_config);
  const LstmLayout to = lstm_layout(config);
  Eigen::VectorXd folded(to.parameter_count);
  for (std::size_t l = 0; l < to.layers.size(); ++l) {
    const LstmLayerLayout& a = from.layers[l];
    const LstmLayerLayout& b = to.layers[l];
    folded.segment(b.w_ih, b.b_ih - b.w_ih) = two_bias.segment(a.w_ih, a.b_ih - a.w_ih);  // w_ih, w_hh
    folded.segment(b.b_ih, 4 * b.hidden_units) = gate_bias(two_bias, a);
  }
  folded.tail(to.parameter_count - to.w_out) =
      two_bias.tail(from.parameter_count - from.w_out);  // w_out, b_out
  return folded.cast<float>();
}

Eigen::VectorXf read_parameters(const Hdf5Reader& reader, const std::filesystem::path& path,
                                const LstmConfig& config) {
  const Eigen::VectorXd stored = reader.read_vector(kParameters);
  const Eigen::Index expected = lstm_layout(config).parameter_count;
  if (stored.size() == expected) return stored.cast<float>();
  LstmConfig two_bias_config = config;
  two_bias_config.init = Initialization::kPyTorch;
  const Eigen::Index two_bias = lstm_layout(two_bias_config).parameter_count;
  if (config.init == Initialization::kKeras && stored.size() == two_bias)
    return fold_two_bias_parameters(stored, config);
  const std::string alternative =
      config.init == Initialization::kKeras
          ? fmt::format(" or {} (the two-bias layout of model files written before issue 12)", two_bias)
          : "";
  throw DataError(
      path.string(), kParameters,
      fmt::format("expected {} parameters ({} layout, {}){}, got {}", expected,
                  config.init == Initialization::kKeras ? "keras" : "pytorch",
                  config.init == Initialization::kKeras ? "one bias per gate" : "two biases per gate",
                  alternative, stored.size()));
}

std::optional<double> optional_number(const Hdf5Reader& reader, const std::string& object,
                                      const std::string& name) {
  if (!reader.has(object)) return std::nullopt;
  try {
    return reader.number_attribute(object, name);
  } catch (const DataError&) {
    return std::nullopt;  // absent attribute: the figure or table cell that needs it says so
  }
}

std::string optional_string(const Hdf5Reader& reader, const std::string& object, const std::string& name) {
  if (!reader.has(object)) return {};
  return reader.optional_string_attribute(object, name).value_or("");
}

// What evaluate and detect rely on, checked when the file is read so that the error names model.h5
// and the dataset, not a prediction error that came out NaN or a scaling that maps every input to 0.
void check_model_values(const std::filesystem::path& path, const TrainedModel& trained) {
  const Eigen::VectorXf& parameters = trained.model.parameters;
  for (Eigen::Index i = 0; i < parameters.size(); ++i) {
    if (!std::isfinite(parameters[i]))
      throw DataError(path.string(), kParameters,
                      fmt::format("parameter {} is not finite: {}", i, parameters[i]));
  }
  const Eigen::VectorXd& min = trained.normalization_min;
  const Eigen::VectorXd& max = trained.normalization_max;
  for (Eigen::Index f = 0; f < min.size(); ++f) {
    const std::string feature = static_cast<std::size_t>(f) < trained.feature_names.size()
                                    ? trained.feature_names[static_cast<std::size_t>(f)]
                                    : std::to_string(f);
    if (!std::isfinite(min[f]))
      throw DataError(path.string(), kNormalizationMin,
                      fmt::format("feature {} ({}) is not finite: {}", f, feature, min[f]));
    if (!std::isfinite(max[f]))
      throw DataError(path.string(), kNormalizationMax,
                      fmt::format("feature {} ({}) is not finite: {}", f, feature, max[f]));
    if (!(max[f] > min[f]))
      throw DataError(path.string(), kNormalizationMax,
                      fmt::format("feature {} ({}): max {} is not above min {} (an empty scaling range)", f,
                                  feature, max[f], min[f]));
  }
}

}  // namespace

std::string hidden_units_text(const std::vector<int>& hidden_units) {
  return fmt::format("{}", fmt::join(hidden_units, ","));
}

void write_model_file(const std::filesystem::path& output, const TrainedModel& trained,
                      const Provenance& provenance) {
  Hdf5Writer writer(output);
  const LstmConfig& config = trained.model.config;
  writer.write(kParameters, Eigen::VectorXd(trained.model.parameters.cast<double>()),
               {"1", {}, "flat LSTM parameters, layout in docs/model.md"});
  writer.set_attribute(kModel, "input_features", static_cast<std::int64_t>(config.input_features));
  writer.set_attribute(kModel, "hidden_units", hidden_units_text(config.hidden_units));
  writer.set_attribute(kModel, "window", static_cast<std::int64_t>(config.window));
  writer.set_attribute(kModel, "init",
                       std::string(config.init == Initialization::kKeras ? "keras" : "pytorch"));
  writer.set_attribute(kModel, "layout",
                       std::string(config.init == Initialization::kKeras
                                       ? "per layer w_ih(4H x in) w_hh(4H x H) b(4H), row-major, gates "
                                         "i,f,g,o; then w_out(1 x H) b_out(1)"
                                       : "per layer w_ih(4H x in) w_hh(4H x H) b_ih(4H) b_hh(4H), row-major, "
                                         "gates i,f,g,o; then w_out(1 x H) b_out(1)"));
  writer.write(kFeatureNames, trained.feature_names, {"1", {}, "input features in order"});
  writer.write(kNormalizationMin, trained.normalization_min, {"1", trained.feature_names, "training split"});
  writer.write(kNormalizationMax, trained.normalization_max, {"1", trained.feature_names, "training split"});
  const std::string loss_units = trained.training.loss.kind == LossKind::kMse ? "m^2" : "m";
  writer.write(kTrainLoss,
               Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                   trained.train_loss.data(), static_cast<Eigen::Index>(trained.train_loss.size()))),
               {loss_units, {}, "per epoch"});
  writer.write(
      kValidationLoss,
      Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
          trained.validation_loss.data(), static_cast<Eigen::Index>(trained.validation_loss.size()))),
      {loss_units, {}, "per epoch"});
  write_training_attributes(writer, trained);
  if (trained.search) write_search(writer, trained);
  write_provenance(writer, provenance);
  writer.commit();
}

TrainedModel read_model_file(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  TrainedModel trained;
  LstmConfig& config = trained.model.config;
  config.input_features = static_cast<int>(reader.integer_attribute(kModel, "input_features"));
  config.hidden_units.clear();
  const std::string hidden = reader.string_attribute(kModel, "hidden_units");
  for (std::size_t start = 0; start < hidden.size();) {
    std::size_t end = hidden.find(',', start);
    if (end == std::string::npos) end = hidden.size();
    config.hidden_units.push_back(std::stoi(hidden.substr(start, end - start)));
    start = end + 1;
  }
  config.window = static_cast<int>(reader.integer_attribute(kModel, "window"));
  config.init =
      reader.string_attribute(kModel, "init") == "keras" ? Initialization::kKeras : Initialization::kPyTorch;
  trained.model.parameters = read_parameters(reader, path, config);
  trained.feature_names = reader.read_strings(kFeatureNames);
  trained.normalization_min = reader.read_vector(kNormalizationMin, config.input_features);
  trained.normalization_max = reader.read_vector(kNormalizationMax, config.input_features);
  const Eigen::VectorXd train_loss = reader.read_vector(kTrainLoss);
  const Eigen::VectorXd validation_loss = reader.read_vector(kValidationLoss, train_loss.size());
  trained.train_loss.assign(train_loss.data(), train_loss.data() + train_loss.size());
  trained.validation_loss.assign(validation_loss.data(), validation_loss.data() + validation_loss.size());
  trained.best_epoch = static_cast<int>(reader.integer_attribute(kTraining, "best_epoch"));
  trained.stopped_early = reader.integer_attribute(kTraining, "stopped_early") != 0;
  trained.seconds = reader.number_attribute(kTraining, "seconds");
  TrainOptions& t = trained.training;
  t.loss.kind = loss_kind_from_string(reader.string_attribute(kTraining, "loss"));
  t.loss.huber_delta = reader.number_attribute(kTraining, "huber_delta");
  t.learning_rate = reader.number_attribute(kTraining, "learning_rate");
  t.batch_size = static_cast<int>(reader.integer_attribute(kTraining, "batch_size"));
  t.epochs = static_cast<int>(reader.integer_attribute(kTraining, "epochs"));
  t.patience = static_cast<int>(reader.integer_attribute(kTraining, "patience"));
  t.keep_best = reader.integer_attribute(kTraining, "keep_best") != 0;
  t.shuffle = reader.integer_attribute(kTraining, "shuffle") != 0;
  t.seed = static_cast<std::uint64_t>(reader.integer_attribute(kTraining, "seed"));
  check_model_values(path, trained);
  return trained;
}

ModelHistory read_model_history(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  ModelHistory history;
  history.train_loss = reader.read_vector(kTrainLoss);
  history.validation_loss = reader.read_vector(kValidationLoss);
  history.loss_name = optional_string(reader, kTraining, "loss");
  history.best_epoch =
      static_cast<std::int64_t>(optional_number(reader, kTraining, "best_epoch").value_or(-1.0));
  if (reader.has(kSearchObjective)) {
    ModelSearchTrace search;
    search.objective = reader.read_vector(kSearchObjective);
    search.objective_name = optional_string(reader, kSearch, "objective");
    search.algorithm = optional_string(reader, kSearch, "algorithm");
    search.best_trial =
        static_cast<std::int64_t>(optional_number(reader, kSearch, "best_trial").value_or(-1.0));
    history.search = std::move(search);
  }
  return history;
}

}  // namespace gnssguard
