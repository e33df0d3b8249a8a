// The experiment plan and the up-to-date check that lets re-runs and sweeps reuse finished stages.
#include "experiment/experiment.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <functional>

#include "core/content_listing.hpp"
#include "core/error.hpp"
#include "core/path_within.hpp"
#include "io/provenance_attributes.hpp"

namespace gnssguard {

namespace {

bool has_drawn_onsets(const Manifest& manifest) {
  if (!manifest.has_section("attack-inject")) return false;
  ManifestSection section = manifest.section("attack-inject");
  if (!section.has("scenario")) return false;
  try {
    for (const ManifestSection& table : section.tables("scenario"))
      if (table.has("onsets")) return true;
  } catch (const ConfigError&) {
    return false;  // a malformed table is attack-inject's own check to report
  }
  return false;
}

}  // namespace

ExperimentSettings read_experiment(const Manifest& manifest, const ExperimentOverrides& overrides) {
  for (const auto& [key, node] : manifest.root()) {
    const std::string name(key.str());
    const auto& names = all_stage_names();
    if (name != "experiment" && name != "sweep" &&
        std::find(names.begin(), names.end(), name) == names.end()) {
      throw ConfigError(manifest.source(), fmt::format("[{}] (line {})", name, node.source().begin.line),
                        fmt::format("unknown table: {} (or experiment, sweep)", not_a_stage_reason(name)));
    }
  }
  ManifestSection section = manifest.section("experiment");
  ExperimentSettings settings;
  settings.manifest_path = manifest.source();
  settings.name = section.string("name", std::filesystem::path(manifest.source()).stem().string());
  settings.seed = static_cast<std::uint64_t>(section.integer("seed", 1, 0));
  std::vector<std::string> default_stages(all_stage_names().begin() + 1, all_stage_names().end());
  settings.stages = section.strings("stages", default_stages, all_stage_names());
  settings.data_root = section.string("data_root", "");
  settings.reports_dir = section.string("reports_dir", "reports");
  settings.slurm = read_slurm_settings(section.table("slurm"));
  section.finish();
  settings.drawn_onsets = has_drawn_onsets(manifest);
  settings.validate();

  if (overrides.seed) settings.seed = *overrides.seed;
  if (!overrides.data_root.empty()) settings.data_root = overrides.data_root;
  if (!overrides.runs_dir.empty()) settings.runs_dir = overrides.runs_dir;
  if (!overrides.reports_dir.empty()) settings.reports_dir = overrides.reports_dir;
  const bool synthesises =
      std::find(settings.stages.begin(), settings.stages.end(), "synth") != settings.stages.end();
  if (synthesises) settings.data_root = settings.run_dir() / "synth";
  return settings;
}

void ExperimentSettings::validate() const {
  const std::string manifest = manifest_path.string();
  // The name is a folder under --out: "." or ".." would put the outputs in <out>/ itself or above it.
  if (name.empty() || name == "." || name == ".." || name.find_first_of("/\\") != std::string::npos ||
      name.find('\0') != std::string::npos) {
    throw ConfigError(
        manifest, "experiment.name",
        fmt::format("\"{}\" is not a plain folder name (non-empty, not . or .., no '/')", name));
  }
  const auto& names = all_stage_names();
  if (stages.empty()) {
    throw ConfigError(manifest, "experiment.stages",
                      fmt::format("lists no stage; give at least one of {}", fmt::join(names, ", ")));
  }
  for (std::size_t i = 1; i < stages.size(); ++i) {
    if (std::find(names.begin(), names.end(), stages[i]) <=
        std::find(names.begin(), names.end(), stages[i - 1])) {
      throw ConfigError(
          manifest, "experiment.stages",
          fmt::format("stages must be listed once each, in pipeline order ({})", fmt::join(names, ", ")));
    }
  }
}

std::filesystem::path StagePlan::provenance_file() const {
  const StageRow& row = stage_row(stage);
  return row.output_is_folder ? output / (stage + ".h5") : output;
}

std::vector<std::filesystem::path> StagePlan::input_paths() const {
  std::vector<std::filesystem::path> paths;
  for (const PlannedInput& input : inputs) paths.push_back(input.path);
  return paths;
}

namespace {

bool runs_stage(const ExperimentSettings& settings, const std::string& stage) {
  return std::find(settings.stages.begin(), settings.stages.end(), stage) != settings.stages.end();
}

/// Where a role's file comes from: the output of its writer stage in that stage's folder (per run
/// or shared); a data folder role whose writer does not run reads the experiment's data root.
std::filesystem::path input_path(const ExperimentSettings& settings, const InputRole& role,
                                 const std::function<std::filesystem::path(const std::string&)>& folder_of) {
  if (role.from_data_root && !runs_stage(settings, role.writer_stage)) {
    if (settings.data_root.empty()) {
      throw ConfigError(
          settings.manifest_path.string(), "experiment.data_root",
          "no data: give --data-root, set GNSSGUARD_DATA, set [experiment].data_root, or run synth first");
    }
    return settings.data_root;
  }
  return folder_of(role.writer_stage) / role.file_name;
}

}  // namespace

std::vector<StagePlan> plan_experiment(const ExperimentSettings& settings, const RunLayout& layout) {
  const std::filesystem::path shared = settings.run_dir();
  auto folder_of = [&](const std::string& stage) {
    return layout.per_run_stages.contains(stage) ? layout.run_folder(settings) : shared;
  };
  std::vector<StagePlan> plans;
  for (const std::string& stage : settings.stages) {
    const StageRow& row = stage_row(stage);
    StagePlan plan{stage, {}, {}};
    for (const InputRole& role : row.inputs) {
      if (role.only_for_drawn_onsets && !settings.drawn_onsets) continue;
      plan.inputs.push_back({role.role, input_path(settings, role, folder_of)});
    }
    if (row.output_place == OutputPlace::report_folder) {
      plan.output = settings.reports_dir / settings.name;
      if (layout.per_run_stages.contains(stage)) plan.output /= layout.run_id;
    } else {
      plan.output = folder_of(stage) / row.output_name;
    }
    plans.push_back(std::move(plan));
  }
  return plans;
}

void check_outputs_outside_data(const ExperimentSettings& settings, const std::vector<StagePlan>& plans) {
  for (const StagePlan& reader : plans) {
    const StageRow& row = stage_row(reader.stage);
    for (std::size_t i = 0; i < row.inputs.size() && i < reader.inputs.size(); ++i) {
      if (!row.inputs[i].from_data_root) continue;
      const std::filesystem::path& data = reader.inputs[i].path;
      for (const StagePlan& writer : plans) {
        if (writer.output == data || !path_within(writer.output, data)) continue;
        throw ConfigError(
            settings.manifest_path.string(), "--out",
            fmt::format("{}'s output {} lies inside the data folder {} that {} reads: each run would change "
                        "the data and nothing would stay up to date; put --out and --reports outside it",
                        writer.stage, writer.output.string(), data.string(), reader.stage));
      }
    }
  }
}

std::vector<std::string> stage_command_line(const StagePlan& plan, const std::filesystem::path& manifest_path,
                                            std::uint64_t seed, int threads) {
  std::vector<std::string> arguments = {
      "--manifest", manifest_path.string(),  "--seed", std::to_string(seed),
      "--threads",  std::to_string(threads), "--out",  plan.output.string()};
  for (const InputRole& role : stage_row(plan.stage).inputs) {
    for (const PlannedInput& input : plan.inputs) {
      if (input.role != role.role) continue;
      arguments.push_back(input_role_option(role));
      arguments.push_back(input.path.string());
    }
  }
  return arguments;
}

bool stage_up_to_date(const StagePlan& plan, const Manifest& manifest, std::uint64_t seed) {
  std::error_code error;
  if (!std::filesystem::exists(plan.provenance_file(), error)) return false;
  try {
    const Provenance recorded = read_provenance(plan.provenance_file());
    if (!recorded.same_origin(expected_provenance(plan.stage, &manifest, seed, plan.input_paths())))
      return false;
    // The provenance says how the output was made; the content record says it still holds that.
    return content_record_matches(plan.output, stage_row(plan.stage).output_is_folder);
  } catch (const Error&) {
    return false;  // unreadable or foreign: not up to date, the stage will overwrite it
  }
}

}  // namespace gnssguard
