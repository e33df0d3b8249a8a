// The experiment plan and the up-to-date check that lets re-runs and sweeps reuse finished stages.
#include "experiment/experiment.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>

#include "core/error.hpp"
#include "core/manifest_paths.hpp"

namespace gnssguard {

const std::vector<std::string>& all_stage_names() {
  static const std::vector<std::string> names = {"synth", "ingest", "align", "label", "train", "evaluate",
                                                  "attack-inject", "detect", "report"};
  return names;
}

ExperimentSettings read_experiment(const Manifest& manifest, const ExperimentOverrides& overrides) {
  for (const auto& [key, node] : manifest.root()) {
    const std::string name(key.str());
    const auto& names = all_stage_names();
    if (name != "experiment" && name != "sweep" && std::find(names.begin(), names.end(), name) == names.end()) {
      throw ConfigError(manifest.source(), fmt::format("[{}] (line {})", name, node.source().begin.line),
                        fmt::format("unknown table; expected [experiment], [sweep] or one of {}", fmt::join(names, ", ")));
    }
  }
  ManifestSection section = manifest.section("experiment");
  ExperimentSettings settings;
  settings.manifest_path = manifest.source();
  settings.name = section.string("name", std::filesystem::path(manifest.source()).stem().string());
  if (settings.name.empty() || settings.name.find('/') != std::string::npos) {
    throw ConfigError(manifest.source(), section.key_name("name"), "must be a non-empty name without '/'");
  }
  settings.seed = static_cast<std::uint64_t>(section.integer("seed", 1, 0));
  std::vector<std::string> default_stages(all_stage_names().begin() + 1, all_stage_names().end());
  settings.stages = section.strings("stages", default_stages, all_stage_names());
  for (std::size_t i = 1; i < settings.stages.size(); ++i) {
    const auto& names = all_stage_names();
    if (std::find(names.begin(), names.end(), settings.stages[i]) <=
        std::find(names.begin(), names.end(), settings.stages[i - 1])) {
      throw ConfigError(manifest.source(), section.key_name("stages"),
                        fmt::format("stages must be listed once each, in pipeline order ({})", fmt::join(names, ", ")));
    }
  }
  settings.data_root = section.string("data_root", "");
  settings.reports_dir = section.string("reports_dir", "reports");
  section.finish();

  if (overrides.seed) settings.seed = *overrides.seed;
  if (!overrides.data_root.empty()) settings.data_root = overrides.data_root;
  if (!overrides.runs_dir.empty()) settings.runs_dir = overrides.runs_dir;
  if (!overrides.reports_dir.empty()) settings.reports_dir = overrides.reports_dir;
  const bool synthesises = std::find(settings.stages.begin(), settings.stages.end(), "synth") != settings.stages.end();
  if (synthesises) settings.data_root = settings.run_dir() / "synth";
  return settings;
}

std::filesystem::path StagePlan::provenance_file() const {
  if (stage == "synth" || stage == "report") return output / (stage + ".h5");
  return output;
}

std::vector<StagePlan> plan_experiment(const ExperimentSettings& settings, const RunLayout& layout) {
  const std::filesystem::path shared = settings.run_dir();
  auto folder_of = [&](const char* stage) {
    return layout.per_run_stages.contains(stage) ? layout.run_folder(settings) : shared;
  };
  // Each file with the stage that writes it, so a run's per-run stages find shared inputs.
  auto file = [&](const char* name, const char* writer) { return folder_of(writer) / name; };
  const bool synthesises = std::find(settings.stages.begin(), settings.stages.end(), "synth") != settings.stages.end();
  std::vector<StagePlan> plans;
  for (const std::string& stage : settings.stages) {
    StagePlan plan{stage, {}, {}};
    if (stage == "synth") {
      plan.output = folder_of("synth") / "synth";
    } else if (stage == "ingest") {
      if (!synthesises && settings.data_root.empty()) {
        throw ConfigError(settings.manifest_path.string(), "experiment.data_root",
                          "no data: give --data-root, set GNSSGUARD_DATA, set [experiment].data_root, or run synth first");
      }
      plan.inputs = {synthesises ? folder_of("synth") / "synth" : settings.data_root};
      plan.output = file("ingest.h5", "ingest");
    } else if (stage == "align") {
      plan.inputs = {file("ingest.h5", "ingest")};
      plan.output = file("align.h5", "align");
    } else if (stage == "label") {
      plan.inputs = {file("align.h5", "align")};
      plan.output = file("label.h5", "label");
    } else if (stage == "train") {
      plan.inputs = {file("label.h5", "label")};
      plan.output = file("model.h5", "train");
    } else if (stage == "evaluate") {
      plan.inputs = {file("model.h5", "train"), file("label.h5", "label")};
      plan.output = file("evaluate.h5", "evaluate");
    } else if (stage == "attack-inject") {
      plan.inputs = {file("align.h5", "align")};
      plan.output = file("attacks.h5", "attack-inject");
    } else if (stage == "detect") {
      plan.inputs = {file("model.h5", "train"), file("evaluate.h5", "evaluate"), file("attacks.h5", "attack-inject"),
                     file("align.h5", "align"), file("label.h5", "label")};
      plan.output = file("detect.h5", "detect");
    } else if (stage == "report") {
      plan.inputs = {file("align.h5", "align"), file("label.h5", "label"), file("model.h5", "train"),
                     file("evaluate.h5", "evaluate"), file("attacks.h5", "attack-inject"), file("detect.h5", "detect")};
      plan.output = settings.reports_dir / settings.name;
      if (layout.per_run_stages.contains("report")) plan.output /= layout.run_id;
    }
    plans.push_back(std::move(plan));
  }
  return plans;
}

namespace {

// One folder at a time, its entries sorted by name, so memory stays at the largest folder's listing
// however many segments lie below (a whole listing of comma2k19 is 40 000 files). Paths are hashed
// relative to the root, built up on the way down (std::filesystem::relative would canonicalise
// both paths, with system calls, for every file).
void hash_folder_listing(const std::filesystem::path& folder, const std::filesystem::path& relative_folder, Sha256& hash) {
  std::error_code error;
  std::vector<std::filesystem::directory_entry> entries;
  for (auto it = std::filesystem::directory_iterator(folder, error); !error && it != std::filesystem::directory_iterator();
       it.increment(error)) {
    entries.push_back(*it);
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.path().filename() < b.path().filename(); });
  for (const auto& entry : entries) {
    const std::filesystem::path relative_path = relative_folder / entry.path().filename();
    if (entry.is_directory(error) && !entry.is_symlink(error)) {  // as before: no loops through links
      hash_folder_listing(entry.path(), relative_path, hash);
    } else if (entry.is_regular_file(error)) {
      const auto modified = std::filesystem::last_write_time(entry.path(), error).time_since_epoch();
      hash.update(fmt::format("{}\t{}\t{}\n", relative_path.string(), entry.file_size(error),
                              std::chrono::duration_cast<std::chrono::nanoseconds>(modified).count()));
    }
  }
}

}  // namespace

std::string fingerprint_input(const std::filesystem::path& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    Sha256 hash;
    hash_folder_listing(path, {}, hash);
    return hash.hex();
  }
  if (!std::filesystem::exists(path, error)) return "missing";
  return sha256_file(path);
}

std::string stage_settings_text(const Manifest* manifest, const std::string& stage) {
  if (!manifest) return {};
  std::string text = manifest->section(stage).canonical_text();
  // A route or trace file's contents are settings too: editing one must re-run the stage that reads it.
  if (const toml::node* table = manifest->root().get(stage)) {
    for_each_read_file_value(*table, [&](const toml::value<std::string>& value) {
      const std::filesystem::path file = resolve_manifest_path(value.get(), manifest->source());
      text += fmt::format("\n# reads {} sha256 {}", file.string(), fingerprint_input(file));
    });
  }
  return text;
}

Provenance expected_provenance(const std::string& stage, const Manifest* manifest, std::uint64_t seed,
                               const std::vector<std::filesystem::path>& inputs) {
  std::vector<ProvenanceInput> recorded;
  for (const auto& input : inputs) recorded.push_back({input.string(), fingerprint_input(input)});
  return make_provenance(stage, stage_settings_text(manifest, stage), seed, recorded);
}

bool stage_up_to_date(const StagePlan& plan, const Manifest& manifest, std::uint64_t seed) {
  std::error_code error;
  if (!std::filesystem::exists(plan.provenance_file(), error)) return false;
  try {
    const Provenance recorded = read_provenance(plan.provenance_file());
    return recorded.same_origin(expected_provenance(plan.stage, &manifest, seed, plan.inputs));
  } catch (const Error&) {
    return false;  // unreadable or foreign: not up to date, the stage will overwrite it
  }
}

}  // namespace gnssguard
