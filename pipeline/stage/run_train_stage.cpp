// train: label.h5 -> model.h5 (the LSTM, optionally after an NLopt hyperparameter search).
#include <fmt/format.h>

#include "core/error.hpp"
#include "predictor/train_stage.hpp"
#include "stage/stage_commands.hpp"
#include "stage/stage_context.hpp"

namespace gnssguard {

void check_train_settings(ManifestSection& section, std::uint64_t seed) {
  TrainStageOptions::from_manifest(section, seed);
}

std::string run_train_stage(const StageArguments& arguments, const CLI::App&) {
  const StageContext context = make_stage_context(arguments);
  const TrainStageOptions options = TrainStageOptions::from_manifest(context.section(), context.seed);
  // The trainer does not know its samples' file: its errors name label.h5 here.
  const std::string label_file = context.input("label").string();
  const TrainedModel trained =
      naming_file(label_file, [&] { return train_model(read_label_file(label_file), options); });
  write_model_file(context.output, trained, context.provenance);
  const double best_validation_loss =
      trained.validation_loss.empty()
          ? 0.0
          : trained.validation_loss[static_cast<std::size_t>(trained.best_epoch - 1)];
  return fmt::format("train: {} epochs in {:.1f} s, best epoch {} (validation loss {:.4f}){} -> {}",
                     trained.train_loss.size(), trained.seconds, trained.best_epoch, best_validation_loss,
                     trained.search ? fmt::format(", {} search trials", trained.search->trials.size()) : "",
                     context.output.string());
}

}  // namespace gnssguard
