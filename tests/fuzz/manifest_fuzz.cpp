// libFuzzer target for manifest validation: any TOML text must either be rejected with a
// ConfigError (syntax, unknown key or table, wrong type, out of range) or give option structs for
// the driver and the ingest, align, label and attack-inject stages. Any other exception escaping,
// a crash or a sanitizer report is a finding.
#include <cstdint>
#include <string_view>

#include "align/align.hpp"
#include "attack/attack_stage.hpp"
#include "core/error.hpp"
#include "core/manifest.hpp"
#include "experiment/experiment.hpp"
#include "ingest/ingest_file.hpp"
#include "label/label.hpp"

namespace {

// Each stage reads its own table and rejects what it does not know, independently of the others;
// one bad table must not hide a crash in the next, so each is tried on its own.
template <typename ReadSection>
void validate(ReadSection read_section) {
  try {
    read_section();
  } catch (const gnssguard::ConfigError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::optional<gnssguard::Manifest> manifest;
  try {
    manifest.emplace(gnssguard::Manifest::parse(text, "fuzz.toml"));
  } catch (const gnssguard::ConfigError&) {
    return 0;  // a syntax error named with its line: the expected outcome for most inputs
  }
  validate([&] { gnssguard::read_experiment(*manifest, {}); });
  validate([&] { gnssguard::IngestOptions::from_manifest(manifest->section("ingest")); });
  validate([&] { gnssguard::AlignOptions::from_manifest(manifest->section("align")); });
  validate([&] { gnssguard::LabelOptions::from_manifest(manifest->section("label")); });
  validate([&] { gnssguard::read_scenarios(manifest->section("attack-inject")); });
  // Provenance hashes the canonical text of every table; it must exist for whatever parsed.
  for (const auto& [name, node] : manifest->root()) {
    if (node.is_table()) (void)manifest->section(name.str()).canonical_text();
  }
  return 0;
}
