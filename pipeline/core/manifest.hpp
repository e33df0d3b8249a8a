// Reading TOML experiment manifests into per-stage option structs. Nothing else in gnssguard reads
// TOML: each stage's Options::from_manifest takes a ManifestSection, reads every key it knows with
// its default and range, and calls finish(), which rejects every key it did not read.
#pragma once

#include <toml++/toml.h>

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace gnssguard {

/// One TOML table of a manifest (e.g. [label] or [train.search]). Every accessor returns the default
/// when the key is absent, and throws ConfigError naming "section.key (line N)", the value and the
/// constraint when the key has the wrong type or is out of range.
class ManifestSection {
 public:
  ManifestSection(const toml::table* table, std::string path, std::string file);

  /// An empty section: every key takes its default. Used when the manifest has no such table.
  static ManifestSection empty(std::string path, std::string file);

  bool has(std::string_view key) const;
  /// True when the key holds an array (e.g. a list of attack strengths to expand).
  bool is_array(std::string_view key) const;
  /// True when the key holds an integer (a key that takes an index or a name, e.g. a scenario's segment).
  bool is_integer(std::string_view key) const;
  double number(std::string_view key, double default_value, double min = -1e300, double max = 1e300);
  long long integer(std::string_view key, long long default_value, long long min = -(1LL << 62),
                    long long max = (1LL << 62));
  bool boolean(std::string_view key, bool default_value);
  std::string string(std::string_view key, const std::string& default_value,
                     const std::vector<std::string>& allowed = {});
  std::vector<std::string> strings(std::string_view key, const std::vector<std::string>& default_value,
                                   const std::vector<std::string>& allowed = {});
  std::vector<double> numbers(std::string_view key, const std::vector<double>& default_value,
                              double min = -1e300, double max = 1e300);
  /// A sub-table, e.g. section("train").table("search"). Absent: an empty section.
  ManifestSection table(std::string_view key);
  /// An array of tables ([[attack.scenario]]), each as its own section.
  std::vector<ManifestSection> tables(std::string_view key);

  /// Throws ConfigError for the first key that was never read (unknown keys are errors, never ignored).
  void finish() const;

  /// "section.key (line N)" for messages about a key this section holds.
  std::string key_name(std::string_view key) const;
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  /// Canonical text of the whole section (sorted keys), hashed into provenance.
  std::string canonical_text() const;

 private:
  const toml::node* find(std::string_view key);

  const toml::table* table_;  // not owned; nullptr for an empty section
  std::string path_;
  std::string file_;
  std::set<std::string, std::less<>> read_keys_;
};

/// A parsed manifest file. Owns the TOML tree that its sections point into.
class Manifest {
 public:
  /// Parses the file; a syntax error is a ConfigError naming the file, line and column.
  static Manifest load(const std::filesystem::path& path);
  static Manifest parse(std::string_view text, std::string source_name);

  /// The top-level table `name` (e.g. "label"); an empty section when absent.
  ManifestSection section(std::string_view name) const;
  bool has_section(std::string_view name) const;
  const std::string& source() const { return source_; }
  const toml::table& root() const { return root_; }

 private:
  toml::table root_;
  std::string source_;
};

}  // namespace gnssguard
