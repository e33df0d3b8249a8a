// libFuzzer target for manifest validation: any TOML text must either be rejected with a
// gnssguard error (syntax, unknown key or table, wrong type, out of range; a route file named by a
// scenario that cannot be read) or give the driver's settings and the resolved settings of every
// stage, through the same check_stage_settings the driver runs before any stage. Any other
// exception escaping, a crash or a sanitizer report is a finding.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "core/manifest.hpp"
#include "experiment/experiment.hpp"
#include "experiment/stage_settings_check.hpp"

namespace {

// Each stage reads its own table and rejects what it does not know, independently of the others;
// one bad table must not hide a crash in the next, so each is tried on its own.
template <typename ReadSection>
void validate(ReadSection read_section) {
  try {
    read_section();
  } catch (const gnssguard::Error&) {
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
  for (const std::string& stage : gnssguard::all_stage_names()) {
    validate([&] { gnssguard::check_stage_settings(*manifest, stage, 1); });
  }
  // Provenance hashes the canonical text of every table; it must exist for whatever parsed.
  for (const auto& [name, node] : manifest->root()) {
    if (node.is_table()) (void)manifest->section(name.str()).canonical_text();
  }
  return 0;
}
