// TOML manifests read into option structs, with every mistake named by key and line.
#include "core/manifest.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace gnssguard {
namespace {

// toml++ refuses value<double>() for an integer a double cannot hold exactly (beyond 2^53), which
// escaped as std::bad_optional_access (found by fuzz_manifest). Such a number is outside every
// range a setting has: take the nearest double and let the range check name the key.
double number_value(const toml::node& node) {
  if (const auto* integer = node.as_integer()) return static_cast<double>(integer->get());
  return node.as_floating_point()->get();
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

std::string quoted_list(const std::vector<std::string>& values) {
  std::vector<std::string> quoted;
  for (const auto& value : values) quoted.push_back(fmt::format("\"{}\"", value));
  return fmt::format("{}", fmt::join(quoted, ", "));
}

}  // namespace

ManifestSection::ManifestSection(const toml::table* table, std::string path, std::string file)
    : table_(table), path_(std::move(path)), file_(std::move(file)) {}

ManifestSection ManifestSection::empty(std::string path, std::string file) {
  return ManifestSection(nullptr, std::move(path), std::move(file));
}

bool ManifestSection::has(std::string_view key) const { return table_ && table_->contains(key); }

bool ManifestSection::is_array(std::string_view key) const {
  const toml::node* node = table_ ? table_->get(key) : nullptr;
  return node && node->is_array();
}

bool ManifestSection::is_integer(std::string_view key) const {
  const toml::node* node = table_ ? table_->get(key) : nullptr;
  return node && node->is_integer();
}

const toml::node* ManifestSection::find(std::string_view key) {
  read_keys_.emplace(key);
  return table_ ? table_->get(key) : nullptr;
}

std::string ManifestSection::key_name(std::string_view key) const {
  std::string name = path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  if (table_) {
    if (const toml::node* node = table_->get(key); node && node->source().begin.line > 0) {
      name += fmt::format(" (line {})", node->source().begin.line);
    }
  }
  return name;
}

double ManifestSection::number(std::string_view key, double default_value, double min, double max) {
  const toml::node* node = find(key);
  if (!node) return default_value;
  if (!node->is_number()) {
    throw ConfigError(file_, key_name(key), fmt::format("expected a number, found {}", type_name(*node)));
  }
  const double value = number_value(*node);
  if (!std::isfinite(value) || value < min || value > max) {
    throw ConfigError(file_, key_name(key), fmt::format("{} is outside [{}, {}]", value, min, max));
  }
  return value;
}

long long ManifestSection::integer(std::string_view key, long long default_value, long long min,
                                   long long max) {
  const toml::node* node = find(key);
  if (!node) return default_value;
  if (!node->is_integer()) {
    throw ConfigError(file_, key_name(key), fmt::format("expected an integer, found {}", type_name(*node)));
  }
  const long long value = node->value<long long>().value();
  if (value < min || value > max) {
    throw ConfigError(file_, key_name(key), fmt::format("{} is outside [{}, {}]", value, min, max));
  }
  return value;
}

bool ManifestSection::boolean(std::string_view key, bool default_value) {
  const toml::node* node = find(key);
  if (!node) return default_value;
  if (!node->is_boolean()) {
    throw ConfigError(file_, key_name(key),
                      fmt::format("expected true or false, found {}", type_name(*node)));
  }
  return node->value<bool>().value();
}

std::string ManifestSection::string(std::string_view key, const std::string& default_value,
                                    const std::vector<std::string>& allowed) {
  const toml::node* node = find(key);
  if (!node) return default_value;
  if (!node->is_string()) {
    throw ConfigError(file_, key_name(key), fmt::format("expected a string, found {}", type_name(*node)));
  }
  std::string value = node->value<std::string>().value();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    throw ConfigError(file_, key_name(key),
                      fmt::format("\"{}\" is not one of {}", value, quoted_list(allowed)));
  }
  return value;
}

std::vector<std::string> ManifestSection::strings(std::string_view key,
                                                  const std::vector<std::string>& default_value,
                                                  const std::vector<std::string>& allowed) {
  const toml::node* node = find(key);
  if (!node) return default_value;
  const toml::array* array = node->as_array();
  if (!array) {
    throw ConfigError(file_, key_name(key),
                      fmt::format("expected an array of strings, found {}", type_name(*node)));
  }
  std::vector<std::string> values;
  for (const toml::node& element : *array) {
    if (!element.is_string()) {
      throw ConfigError(file_, key_name(key),
                        fmt::format("expected an array of strings, found {} in it", type_name(element)));
    }
    std::string value = element.value<std::string>().value();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
      throw ConfigError(file_, key_name(key),
                        fmt::format("\"{}\" is not one of {}", value, quoted_list(allowed)));
    }
    values.push_back(std::move(value));
  }
  return values;
}

std::vector<double> ManifestSection::numbers(std::string_view key, const std::vector<double>& default_value,
                                             double min, double max) {
  const toml::node* node = find(key);
  if (!node) return default_value;
  const toml::array* array = node->as_array();
  if (!array) {
    throw ConfigError(file_, key_name(key),
                      fmt::format("expected an array of numbers, found {}", type_name(*node)));
  }
  std::vector<double> values;
  for (const toml::node& element : *array) {
    if (!element.is_number()) {
      throw ConfigError(file_, key_name(key),
                        fmt::format("expected an array of numbers, found {} in it", type_name(element)));
    }
    const double value = number_value(element);
    if (!std::isfinite(value) || value < min || value > max) {
      throw ConfigError(file_, key_name(key), fmt::format("{} is outside [{}, {}]", value, min, max));
    }
    values.push_back(value);
  }
  return values;
}

ManifestSection ManifestSection::table(std::string_view key) {
  const toml::node* node = find(key);
  const std::string sub_path = path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  if (!node) return empty(sub_path, file_);
  if (!node->is_table()) {
    throw ConfigError(file_, key_name(key), fmt::format("expected a table, found {}", type_name(*node)));
  }
  return ManifestSection(node->as_table(), sub_path, file_);
}

std::vector<ManifestSection> ManifestSection::tables(std::string_view key) {
  const toml::node* node = find(key);
  std::vector<ManifestSection> sections;
  if (!node) return sections;
  const toml::array* array = node->as_array();
  if (!array || !array->is_array_of_tables()) {
    throw ConfigError(
        file_, key_name(key),
        fmt::format("expected an array of tables ([[{}.{}]]), found {}", path_, key, type_name(*node)));
  }
  for (std::size_t i = 0; i < array->size(); ++i) {
    sections.emplace_back((*array)[i].as_table(), fmt::format("{}.{}[{}]", path_, key, i), file_);
  }
  return sections;
}

void ManifestSection::finish() const {
  if (!table_) return;
  for (const auto& [key, node] : *table_) {
    if (!read_keys_.contains(key.str())) {
      throw ConfigError(file_, key_name(key.str()), "unknown key");
    }
  }
}

std::string ManifestSection::canonical_text() const {
  if (!table_) return {};
  std::ostringstream text;
  text << toml::toml_formatter{*table_};
  return text.str();
}

Manifest Manifest::load(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::directory) {
    throw ConfigError(path.string(), "", "cannot read manifest: it is a folder, not a TOML file");
  }
  if (std::filesystem::exists(status) && status.type() != std::filesystem::file_type::regular) {
    // A pipe would be read once and gone (a re-run could not compare settings); a device may never end.
    throw ConfigError(path.string(), "",
                      "cannot read manifest: not a regular file (a pipe, socket or device)");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw ConfigError(path.string(), "", "cannot open manifest (no such file)");
  }
  try {
    Manifest manifest;
    manifest.root_ = toml::parse_file(path.string());
    manifest.source_ = path.string();
    return manifest;
  } catch (const toml::parse_error& parse_error) {
    throw ConfigError(
        path.string(),
        fmt::format("line {}, column {}", parse_error.source().begin.line, parse_error.source().begin.column),
        std::string(parse_error.description()));
  }
}

Manifest Manifest::parse(std::string_view text, std::string source_name) {
  try {
    Manifest manifest;
    manifest.root_ = toml::parse(text, source_name);
    manifest.source_ = std::move(source_name);
    return manifest;
  } catch (const toml::parse_error& parse_error) {
    throw ConfigError(
        source_name,
        fmt::format("line {}, column {}", parse_error.source().begin.line, parse_error.source().begin.column),
        std::string(parse_error.description()));
  }
}

ManifestSection Manifest::section(std::string_view name) const {
  const toml::node* node = root_.get(name);
  if (!node) return ManifestSection::empty(std::string(name), source_);
  if (!node->is_table()) {
    throw ConfigError(source_, std::string(name),
                      fmt::format("expected a table [{}], found {}", name, type_name(*node)));
  }
  return ManifestSection(node->as_table(), std::string(name), source_);
}

bool Manifest::has_section(std::string_view name) const { return root_.contains(name); }

}  // namespace gnssguard
