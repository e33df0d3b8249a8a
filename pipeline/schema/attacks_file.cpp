// attacks.h5: writing the scenarios in the file's order, and reading them back.
#include "schema/attacks_file.hpp"

#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"

namespace gnssguard {

using namespace attacks_file;  // this file is the schema: its paths read unqualified

namespace {

constexpr std::size_t kScenariosPerCacheRelease = 100;

void write_scenario(Hdf5Writer& writer, const AttackScenarioRecord& scenario) {
  auto path = [&](const char* dataset) { return attack_scenario_path(scenario.id, dataset); };
  const std::string group = attack_scenario_path(scenario.id);
  writer.write(path(kTBootS), scenario.t_boot_s, {"s", {}, ""});
  writer.write(path(kTrueLatDeg), scenario.true_lat_deg, {"deg", {}, ""});
  writer.write(path(kTrueLonDeg), scenario.true_lon_deg, {"deg", {}, ""});
  writer.write(path(kSpoofedLatDeg), scenario.spoofed_lat_deg, {"deg", {}, ""});
  writer.write(path(kSpoofedLonDeg), scenario.spoofed_lon_deg, {"deg", {}, ""});
  writer.write(path(kSpoofedSpeedMps), scenario.spoofed_speed_mps,
               {"m/s", {}, "speed the spoofed receiver reports"});
  writer.write(path(kAttacked), scenario.attacked, {"1", {}, "1 while the attack is active"});
  writer.write(path(kOffsetM), scenario.offset_m, {"m", {}, "true-to-spoofed distance"});
  writer.set_attribute(group, "name", scenario.name);
  writer.set_attribute(group, "type", scenario.type);
  writer.set_attribute(group, "segment", scenario.segment);
  writer.set_attribute(group, "onset_s", scenario.onset_s);
  writer.set_attribute(group, "duration_s", scenario.duration_s);
  writer.set_attribute(group, "onset_fix", scenario.onset_fix);
  writer.set_attribute(group, "parameters", scenario.parameters);
  writer.set_attribute(group, "seed", scenario.seed);
  if (scenario.draw >= 0) {  // only drawn scenarios, so a file without them is as it always was
    writer.set_attribute(group, "base_name", scenario.base_name);
    writer.set_attribute(group, "draw", scenario.draw);
    writer.set_attribute(group, "condition", scenario.condition);
    writer.set_attribute(group, "cross_track_rate_mps", scenario.cross_track_rate_mps);
  }
}

AttackScenarioRecord read_scenario(const Hdf5Reader& reader, const std::string& id) {
  auto path = [&](const char* dataset) { return attack_scenario_path(id, dataset); };
  const std::string group = attack_scenario_path(id);
  AttackScenarioRecord scenario;
  scenario.id = id;
  scenario.name = reader.string_attribute(group, "name");
  scenario.type = reader.string_attribute(group, "type");
  scenario.segment = reader.integer_attribute(group, "segment");
  scenario.onset_s = reader.number_attribute(group, "onset_s");
  scenario.duration_s = reader.number_attribute(group, "duration_s");
  scenario.onset_fix = reader.integer_attribute(group, "onset_fix");
  scenario.parameters = reader.string_attribute(group, "parameters");
  scenario.seed = reader.integer_attribute(group, "seed");
  if (const std::optional<std::string> base_name = reader.optional_string_attribute(group, "base_name")) {
    scenario.base_name = *base_name;
    scenario.draw = reader.integer_attribute(group, "draw");
    scenario.condition = reader.string_attribute(group, "condition");
    scenario.cross_track_rate_mps = reader.number_attribute(group, "cross_track_rate_mps");
  }
  scenario.t_boot_s = reader.read_vector(path(kTBootS));
  const Eigen::Index fixes = scenario.t_boot_s.size();
  scenario.true_lat_deg = reader.read_vector(path(kTrueLatDeg), fixes);
  scenario.true_lon_deg = reader.read_vector(path(kTrueLonDeg), fixes);
  scenario.spoofed_lat_deg = reader.read_vector(path(kSpoofedLatDeg), fixes);
  scenario.spoofed_lon_deg = reader.read_vector(path(kSpoofedLonDeg), fixes);
  scenario.spoofed_speed_mps = reader.read_vector(path(kSpoofedSpeedMps), fixes);
  scenario.attacked = reader.read_uint8(path(kAttacked), fixes);
  scenario.offset_m = reader.read_vector(path(kOffsetM), fixes);
  return scenario;
}

}  // namespace

std::string attack_scenario_path(const std::string& id, const std::string& dataset) {
  const std::string group = std::string(kScenarios) + "/" + id;
  return dataset.empty() ? group : group + "/" + dataset;
}

void write_attacks_file(const std::filesystem::path& output, const AttacksContent& attacks,
                        const Provenance& provenance) {
  Hdf5Writer writer(output);
  for (std::size_t k = 0; k < attacks.scenarios.size(); ++k) {
    // HDF5's metadata cache grows with every object and each dataset's flush walks all of it: with
    // the thousand scenarios of many onsets, writing went quadratic (40 s for 40 MB) without this.
    if (k > 0 && k % kScenariosPerCacheRelease == 0) writer.release_cached_metadata();
    write_scenario(writer, attacks.scenarios[k]);
  }
  writer.create_group(kSummary);
  writer.set_attribute(kSummary, "scenarios", static_cast<std::int64_t>(attacks.scenarios.size()));
  write_provenance(writer, provenance);
  writer.commit();
}

AttacksContent read_attacks_file(const std::filesystem::path& path) {
  const Hdf5Reader reader(path);
  AttacksContent attacks;
  for (const std::string& id : reader.members(kScenarios))
    attacks.scenarios.push_back(read_scenario(reader, id));
  return attacks;
}

}  // namespace gnssguard
