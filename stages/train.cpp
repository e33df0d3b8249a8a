// gnssguard-train: label.h5 -> model.h5 (the LSTM, optionally after an NLopt hyperparameter search).
#include <fmt/format.h>

#include <iostream>

#include "experiment/stage_context.hpp"
#include "predictor/train_stage.hpp"

int main(int argc, char** argv) {
  using namespace gnssguard;
  return stage_main(
      "train",
      "Train the LSTM step-distance predictor (paper: 50 units, Adam lr 0.01, batch 50, 100 epochs, MAE) on the\n"
      "training split, scoring the validation split each epoch; with [train.search], search hyperparameters with\n"
      "NLopt first and keep the best. Input: --in label.h5. Manifest table: [train] and [train.search].",
      argc, argv, {}, [](const StageArguments& arguments) {
        const StageContext context = make_stage_context(arguments, {"label.h5"});
        const TrainStageOptions options = TrainStageOptions::from_manifest(context.section(), context.seed);
        const TrainedModel trained = train_model(read_label_file(context.inputs[0]), options);
        write_model_file(context.output, trained, context.provenance);
        std::cout << fmt::format("train: {} epochs in {:.1f} s, best epoch {} (validation loss {:.4f}){} -> {}\n",
                                 trained.train_loss.size(), trained.seconds, trained.best_epoch,
                                 trained.validation_loss.empty() ? 0.0 : trained.validation_loss[static_cast<std::size_t>(trained.best_epoch - 1)],
                                 trained.search ? fmt::format(", {} search trials", trained.search->trials.size()) : "",
                                 context.output.string());
      });
}
