// Reading [sweep], expanding its axes into run manifests, and checking each run with the stages' parsers.
#include "experiment/sweep.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/manifest_paths.hpp"
#include "experiment/experiment.hpp"
#include "experiment/stage_settings_check.hpp"

namespace gnssguard {
namespace {

// Longer ids fall back to run-0001...: a folder name must stay well under the 255-byte limit.
constexpr std::size_t kMaxReadableIdLength = 160;

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

std::string axis_key_name(const std::string& key, const toml::node& node) {
  return fmt::format("sweep.axes.\"{}\" (line {})", key, node.source().begin.line);
}

void check_axis_key(const std::string& source, const std::string& key, const std::string& key_name) {
  const std::vector<std::string> parts = split_key(key);
  if (parts.size() < 2 ||
      std::any_of(parts.begin(), parts.end(), [](const std::string& part) { return part.empty(); })) {
    throw ConfigError(source, key_name,
                      "an axis is a dotted manifest key \"<table>.<key>\", e.g. \"train.hidden_units\"");
  }
  const auto& stages = all_stage_names();
  if (parts[0] == "experiment") {
    if (key != "experiment.seed") {
      throw ConfigError(source, key_name,
                        "of [experiment] only seed can be swept (name, stages and folders are the sweep's)");
    }
    return;
  }
  if (std::find(stages.begin(), stages.end(), parts[0]) == stages.end()) {
    throw ConfigError(source, key_name,
                      not_a_stage_reason(parts[0]) + " (or experiment, whose seed alone can be swept)");
  }
}

/// Sets `key` (dotted) to `value` in `root`, creating the tables on the way.
void set_dotted_key(toml::table& root, const std::string& key, const toml::node& value,
                    const std::string& source, const std::string& key_name) {
  const std::vector<std::string> parts = split_key(key);
  toml::table* table = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* child = table->get(parts[i]);
    if (!child) child = &table->insert_or_assign(parts[i], toml::table{}).first->second;
    table = child->as_table();
    if (!table) {
      throw ConfigError(source, key_name,
                        fmt::format("{} is not a table in the manifest, so it has no key {}",
                                    fmt::join(std::vector<std::string>(
                                                  parts.begin(), parts.begin() + static_cast<long>(i) + 1),
                                              "."),
                                    parts[i + 1]));
    }
  }
  value.visit([&](const auto& typed) { table->insert_or_assign(parts.back(), typed); });
}

std::string readable_id_part(const std::string& key, const std::string& text) {
  std::string part = key + "=" + text;
  for (char& c : part) {
    const bool allowed = std::isalnum(static_cast<unsigned char>(c)) ||
                         std::string_view("._=+-").find(c) != std::string_view::npos;
    if (!allowed) c = '_';
  }
  return part;
}

std::optional<double> scalar_number(const toml::node& value) {
  if (value.is_integer() || value.is_floating_point()) return value.value<double>();
  return std::nullopt;
}

/// Value indexes of every run: the grid's combinations (first axis slowest) or the zip's rows.
std::vector<std::vector<std::size_t>> run_value_indexes(const SweepSpec& spec) {
  std::vector<std::vector<std::size_t>> runs;
  if (spec.mode == SweepMode::zip) {
    for (std::size_t k = 0; k < spec.axes.front().values.size(); ++k) runs.emplace_back(spec.axes.size(), k);
    return runs;
  }
  runs.emplace_back();
  for (const SweepAxis& axis : spec.axes) {
    std::vector<std::vector<std::size_t>> next;
    for (const auto& prefix : runs) {
      for (std::size_t k = 0; k < axis.values.size(); ++k) {
        next.push_back(prefix);
        next.back().push_back(k);
      }
    }
    runs = std::move(next);
  }
  return runs;
}

std::string without_line(const std::string& key_name) {
  const std::size_t line = key_name.find(" (line ");
  return line == std::string::npos ? key_name : key_name.substr(0, line);
}

/// Checks one run's manifest with the stages' parsers; a ConfigError is re-thrown naming the axis that
/// set the key (line numbers of the generated text would mislead), else the key's line in the sweep.
void check_run(const Manifest& sweep_manifest, const SweepSpec& spec, const SweepRun& run) {
  const Manifest manifest = Manifest::parse(run.manifest_text, sweep_manifest.source());
  try {
    const ExperimentSettings settings = read_experiment(manifest, {});
    for (const SweepAxis& axis : spec.axes) {
      const std::string stage = split_key(axis.key).front();
      if (stage != "experiment" &&
          std::find(settings.stages.begin(), settings.stages.end(), stage) == settings.stages.end()) {
        throw ConfigError(
            sweep_manifest.source(), axis.key_name,
            fmt::format("[{}] is not among experiment.stages ({}), so this axis would not change any run",
                        stage, fmt::join(settings.stages, ", ")));
      }
    }
    check_experiment_settings(manifest, settings);
  } catch (const ConfigError& error) {
    if (error.file() == sweep_manifest.source() && error.dataset().starts_with("sweep.")) throw;
    const std::string key = without_line(error.dataset());
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      const std::string& axis_key = spec.axes[a].key;
      if (key == axis_key || key.starts_with(axis_key + ".") || key.starts_with(axis_key + "[")) {
        throw ConfigError(
            sweep_manifest.source(), spec.axes[a].key_name,
            fmt::format("value {} (run {}): {}: {}", run.value_texts[a], run.id, key, error.reason()));
      }
    }
    const toml::node_view<const toml::node> original = toml::at_path(sweep_manifest.root(), key);
    const std::string named =
        original ? fmt::format("{} (line {})", key, original.node()->source().begin.line) : key;
    throw ConfigError(sweep_manifest.source(), named, fmt::format("{} (in run {})", error.reason(), run.id));
  }
}

}  // namespace

std::string sweep_value_text(const toml::node& value) {
  if (const toml::array* array = value.as_array()) {
    std::vector<std::string> parts;
    for (const toml::node& element : *array) parts.push_back(sweep_value_text(element));
    return fmt::format("{}", fmt::join(parts, "+"));
  }
  if (value.is_string()) return value.value<std::string>().value();
  if (value.is_integer()) return std::to_string(value.value<long long>().value());
  if (value.is_floating_point()) return fmt::format("{}", value.value<double>().value());
  if (value.is_boolean()) return value.value<bool>().value() ? "true" : "false";
  std::ostringstream text;  // dates and times: as TOML writes them
  value.visit([&](const auto& typed) { text << typed; });
  return text.str();
}

namespace {

/// [sweep.axes], in the order the manifest lists them.
std::vector<SweepAxis> read_sweep_axes(const Manifest& manifest, const toml::table* axes,
                                       const std::string& axes_key_name) {
  if (!axes || axes->empty()) {
    throw ConfigError(
        manifest.source(), axes_key_name,
        "a sweep needs [sweep.axes] with at least one axis, e.g. \"train.hidden_units\" = [[20], [50]]");
  }
  std::vector<SweepAxis> result;
  for (const auto& [key, node] : *axes) {
    SweepAxis axis;
    axis.key = std::string(key.str());
    axis.key_name = axis_key_name(axis.key, node);
    check_axis_key(manifest.source(), axis.key, axis.key_name);
    const toml::array* values = node.as_array();
    if (!values || values->empty()) {
      throw ConfigError(manifest.source(), axis.key_name,
                        "expected a non-empty array of values, one per step of the axis");
    }
    for (const toml::node& value : *values) {
      if (value.is_table())
        throw ConfigError(manifest.source(), axis.key_name, "an axis value cannot be a table");
      axis.value_texts.push_back(sweep_value_text(value));
    }
    axis.values = *values;
    result.push_back(std::move(axis));
  }
  // toml++ keeps a table's keys sorted; the manifest's order is the one a reader expects.
  std::sort(result.begin(), result.end(), [&](const SweepAxis& a, const SweepAxis& b) {
    const auto& pa = axes->get(a.key)->source().begin;
    const auto& pb = axes->get(b.key)->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  return result;
}

/// [sweep.labels]: the names that stand for an axis's values in run ids and tables.
void apply_sweep_labels(const Manifest& manifest, const toml::table& labels, std::vector<SweepAxis>& axes) {
  for (const auto& [key, node] : labels) {
    const std::string label_name =
        fmt::format("sweep.labels.\"{}\" (line {})", key.str(), node.source().begin.line);
    const std::string axis_key(key.str());  // clang 14 cannot capture a structured binding
    const auto axis =
        std::find_if(axes.begin(), axes.end(), [&](const SweepAxis& a) { return a.key == axis_key; });
    if (axis == axes.end())
      throw ConfigError(manifest.source(), label_name, "labels for an axis that [sweep.axes] does not have");
    const toml::array* texts = node.as_array();
    if (!texts || texts->size() != axis->values.size() || !texts->is_homogeneous(toml::node_type::string)) {
      throw ConfigError(manifest.source(), label_name,
                        fmt::format("expected {} strings, one per value of the axis", axis->values.size()));
    }
    for (std::size_t k = 0; k < texts->size(); ++k)
      axis->value_texts[k] = (*texts)[k].value<std::string>().value();
  }
}

}  // namespace

void SweepSpec::validate(const std::string& manifest_file) const {
  for (const SweepAxis& axis : axes) {
    const std::set<std::string> distinct(axis.value_texts.begin(), axis.value_texts.end());
    if (distinct.size() != axis.value_texts.size()) {
      throw ConfigError(
          manifest_file, axis.key_name,
          "two values of the axis read the same; runs need distinct values (or [sweep.labels])");
    }
    if (mode == SweepMode::zip && axis.values.size() != axes.front().values.size()) {
      throw ConfigError(
          manifest_file, axis.key_name,
          fmt::format("mode = \"zip\" needs axes of one length: this one has {} values, {} has {}",
                      axis.values.size(), axes.front().key, axes.front().values.size()));
    }
  }
}

std::optional<SweepSpec> read_sweep(const Manifest& manifest) {
  if (!manifest.has_section("sweep")) return std::nullopt;
  ManifestSection section = manifest.section("sweep");
  SweepSpec spec;
  spec.mode = section.string("mode", "grid", {"grid", "zip"}) == "zip" ? SweepMode::zip : SweepMode::grid;
  spec.continue_after_failure = section.string("on_failure", "continue", {"continue", "stop"}) == "continue";
  section.table("axes");
  section.table("labels");
  section.finish();

  const toml::table& sweep = *manifest.root().get("sweep")->as_table();
  spec.axes = read_sweep_axes(manifest, sweep.get_as<toml::table>("axes"), section.key_name("axes"));
  if (const toml::table* labels = sweep.get_as<toml::table>("labels"))
    apply_sweep_labels(manifest, *labels, spec.axes);
  spec.validate(manifest.source());
  return spec;
}

std::vector<SweepRun> expand_sweep(const Manifest& manifest, const SweepSpec& spec) {
  const std::vector<std::vector<std::size_t>> indexes = run_value_indexes(spec);
  std::vector<SweepRun> runs;
  bool readable = true;
  for (std::size_t r = 0; r < indexes.size(); ++r) {
    SweepRun run;
    run.index = r;
    toml::table root = manifest.root();
    root.erase("sweep");
    std::vector<std::string> id_parts;
    std::vector<std::string> header_parts;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      const SweepAxis& axis = spec.axes[a];
      const toml::node& value = *axis.values.get(indexes[r][a]);
      set_dotted_key(root, axis.key, value, manifest.source(), axis.key_name);
      run.value_texts.push_back(axis.value_texts[indexes[r][a]]);
      run.value_numbers.push_back(scalar_number(value));
      id_parts.push_back(readable_id_part(axis.key, run.value_texts.back()));
      std::ostringstream toml_value;
      toml_value << toml::toml_formatter{value};
      header_parts.push_back(fmt::format("#   {} = {}\n", axis.key, toml_value.str()));
    }
    // The run's manifest is written to runs/<exp>/<run-id>/: relative route and trace paths,
    // found from the sweep manifest's folder, would not be found from there.
    make_read_file_paths_absolute(root, manifest.source());
    run.id = fmt::format("{}", fmt::join(id_parts, ","));
    readable = readable && run.id.size() <= kMaxReadableIdLength;
    std::ostringstream text;
    text << fmt::format(
                "# Run {} of {} of the sweep {} ({}), written by gnssguard run: the sweep's\n"
                "# manifest without [sweep], with\n{}"
                "# Stages that no axis changes ran once, shared, in the folder above this one.\n\n",
                r + 1, indexes.size(), manifest.source(), spec.mode == SweepMode::grid ? "grid" : "zip",
                fmt::join(header_parts, ""))
         << toml::toml_formatter{root} << "\n";
    run.manifest_text = text.str();
    runs.push_back(std::move(run));
  }
  if (!readable) {
    for (SweepRun& run : runs) run.id = fmt::format("run-{:04}", run.index + 1);
  }
  for (const SweepRun& run : runs) check_run(manifest, spec, run);
  return runs;
}

}  // namespace gnssguard
