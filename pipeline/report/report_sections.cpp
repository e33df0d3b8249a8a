// The report's sections: which figures and tables each shows, and what it says when its input is missing.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "report/paper_reference.hpp"
#include "report/report.hpp"
#include "report/report_figures.hpp"

namespace gnssguard::report {
namespace {

/// "model.h5 (train stage) not found at runs/x/model.h5: the loss curves need it." or "... not given: ..."
std::string missing_note(const ReportData& data, const std::string& role, const std::string& needed_for) {
  const InputFile& file = data.input(role);
  const std::string where = file.given ? "not found at " + file.path.string() : "was not given (--in)";
  return fmt::format("{} ({} stage) {}: {} need it.", file.file_name, file.stage, where, needed_for);
}

Section summary_section(const ReportData& data) {
  Section section{"Summary", {}, {}, {}, {}, {}};
  std::vector<std::string> present;
  std::vector<std::string> absent;
  for (const InputFile& file : data.inputs) (file.present ? present : absent).push_back(file.file_name);
  section.paragraphs.push_back(fmt::format(
      "Inputs read: {}.", present.empty() ? "none" : fmt::format("{}", fmt::join(present, ", "))));
  if (!absent.empty())
    section.paragraphs.push_back(
        fmt::format("Inputs missing: {} (their sections say what is left out).", fmt::join(absent, ", ")));
  section.paragraphs.push_back("Data: " + data_source_description(data) + ".");
  if (data.align) {
    section.paragraphs.push_back(
        fmt::format("align.h5: {} segments, {} fixes, {} gap steps (dropped epochs).",
                    data.align->segment_sources.size(), data.align->fixes, data.align->gaps));
  }
  return section;
}

Section comparison_section(const ReportData& data, const ReportOptions& options) {
  Section section{"Paper versus ours", {}, {}, {}, {}, {}};
  section.paragraphs.push_back(
      "Paper: Dasgupta, Rahman, Islam, Chowdhury, \"Prediction-based GNSS spoofing attack detection for "
      "autonomous "
      "vehicles\", TRB 2021. Every value in the 'ours' column is read from this experiment's HDF5 files.");
  if (!data.evaluate) section.missing.push_back(missing_note(data, "evaluate", "the error metrics"));
  if (!data.detect)
    section.missing.push_back(missing_note(data, "detect", "gamma, the exit-ramp detection and the latency"));
  section.tables.push_back(paper_comparison_table(data, options.detector));
  return section;
}

Section training_data_section(const ReportData& data) {
  Section section{"Training data (paper Figure 3)", {}, {}, {}, {}, {}};
  if (!data.label) {
    section.missing.push_back(missing_note(data, "label", "the step-distance figure"));
    return section;
  }
  section.paragraphs.push_back(
      fmt::format("{} samples{}.", data.label->target_step_m.size(),
                  data.label->gap_policy.empty() ? "" : "; gap policy: " + data.label->gap_policy));
  section.figures.push_back(step_distance_figure(*data.label));
  return section;
}

Section training_section(const ReportData& data) {
  Section section{"Training (paper Figure 4) and hyperparameter search", {}, {}, {}, {}, {}};
  if (!data.model) {
    section.missing.push_back(missing_note(data, "model", "the loss curves and the search trace"));
    return section;
  }
  section.paragraphs.push_back(
      fmt::format("The paper trains {} units, {} epochs, batch {}, learning rate {} (its Table 4).",
                  paper::kHiddenUnits, paper::kEpochs, paper::kBatchSize, paper::kLearningRate));
  if (data.model->train_loss.size() > 0) section.figures.push_back(loss_figure(*data.model));
  if (data.model->search && data.model->search->objective.size() > 0) {
    section.figures.push_back(search_figure(*data.model->search));
  } else {
    section.paragraphs.push_back("No hyperparameter search in model.h5 (no [train.search]).");
  }
  return section;
}

Section accuracy_section(const ReportData& data) {
  Section section{"Prediction accuracy (paper Figures 5 and 8) and baselines", {}, {}, {}, {}, {}};
  if (!data.evaluate) {
    section.missing.push_back(
        missing_note(data, "evaluate", "the predictions, error histogram, baselines and seed tables"));
    return section;
  }
  const EvaluateData& evaluate = *data.evaluate;
  const std::string split = shown_split(evaluate);
  if (evaluate.predictions.count(split)) section.figures.push_back(prediction_figure(evaluate, split));
  if (evaluate.histograms.count(split)) section.figures.push_back(error_histogram_figure(evaluate, split));
  for (Table& table : baseline_tables(evaluate)) section.tables.push_back(std::move(table));
  if (auto seeds = seed_table(evaluate)) section.tables.push_back(std::move(*seeds));
  return section;
}

void add_scenario_figures(Section& section, const ReportData& data, const ReportOptions& options) {
  const DetectorInfo* shown = nullptr;
  if (data.detect) {
    shown = data.detect->detector(options.detector);
    if (!shown && !data.detect->detectors.empty()) shown = &data.detect->detectors.front();
  }
  for (std::size_t i = 0; i < data.attacks->scenarios.size(); ++i) {
    const std::string& id = data.attacks->scenario_ids[i];
    const AttackScenario& scenario = data.attacks->scenarios[i];
    if (scenario.draw >= 0) continue;  // drawn onsets: the many-onset table and figure
    section.figures.push_back(offset_figure(id, scenario));
    if (shown) {
      const auto by_scenario = data.detect->traces.find(id);
      if (by_scenario != data.detect->traces.end()) {
        const auto trace = by_scenario->second.find(shown->name);
        if (trace != by_scenario->second.end())
          section.figures.push_back(residual_figure(id, scenario, *shown, trace->second));
      }
    }
    section.figures.push_back(track_figure(id, scenario));
  }
}

Section attack_section(const ReportData& data, const ReportOptions& options) {
  Section section{"Attacks and detection (paper Figure 9)", {}, {}, {}, {}, {}};
  if (!data.attacks) {
    section.missing.push_back(missing_note(data, "attacks", "the attack suite and the Figure 9 plots"));
  }
  if (!data.detect)
    section.missing.push_back(missing_note(data, "detect", "the residual plots, threshold ablation and ROC"));
  if (data.detect && options.detector != "" && !data.detect->detector(options.detector)) {
    section.paragraphs.push_back(
        fmt::format("detect.h5 has no detector '{}' (report.detector); Figure 9b shows the first one.",
                    options.detector));
  }
  if (data.attacks)
    section.tables.push_back(attack_suite_table(*data.attacks, data.detect ? &*data.detect : nullptr));
  if (data.detect) {
    section.tables.push_back(
        threshold_ablation_table(*data.detect, data.attacks ? data.attacks->scenarios.size() : 0));
    if (auto equal = equal_false_alarm_table(*data.detect)) section.tables.push_back(std::move(*equal));
    if (auto external = external_trace_table(*data.detect)) section.tables.push_back(std::move(*external));
    if (auto onsets = onset_table(*data.detect)) section.tables.push_back(std::move(*onsets));
    if (auto rates = smallest_drift_rate_table(*data.detect)) section.tables.push_back(std::move(*rates));
    if (auto onsets = onset_figure(*data.detect)) section.figures.push_back(std::move(*onsets));
    if (auto roc = roc_figure(*data.detect)) section.figures.push_back(std::move(*roc));
    if (auto by_speed = score_by_speed_figure(*data.detect)) section.figures.push_back(std::move(*by_speed));
  }
  if (data.attacks) add_scenario_figures(section, data, options);
  return section;
}

Section provenance_section(const ReportData& data) {
  Section section{"Provenance", {}, {}, {}, {}, {}};
  section.tables.push_back(provenance_table(data));
  for (const InputFile& file : data.inputs) {
    if (!file.provenance) continue;
    const std::string& text = file.provenance->settings_text;
    section.code_blocks.push_back({fmt::format("[{}] settings ({})", file.stage, file.file_name),
                                   text.empty() ? "# defaults (no manifest table)" : text});
  }
  return section;
}

}  // namespace

Document build_document(const ReportData& data, const ReportOptions& options) {
  Document document;
  document.title = options.title;
  document.subtitle =
      "Reproduction of Dasgupta et al. (TRB 2021), prediction-based GNSS spoofing detection, and beyond.";
  document.with_png = options.png;
  document.sections.push_back(summary_section(data));
  document.sections.push_back(comparison_section(data, options));
  document.sections.push_back(training_data_section(data));
  document.sections.push_back(training_section(data));
  document.sections.push_back(accuracy_section(data));
  document.sections.push_back(attack_section(data, options));
  document.sections.push_back(provenance_section(data));
  return document;
}

}  // namespace gnssguard::report
