// jobs.tsv and the outcome records of the batch scripts.
#include "experiment/job_table.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fstream>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/split_fields.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

constexpr const char* kHeader = "job_id\tname\trun\tstages\tsubmitted_unix\tscript\tlog\toutcome";

JobEntry parse_entry(const std::string& line, const fs::path& file, std::size_t line_number) {
  const std::vector<std::string> fields = split_fields(line, '\t');
  if (fields.size() != 8) {
    throw DataError(file.string(), fmt::format("line {}", line_number),
                    fmt::format("expected 8 tab-separated fields, found {}", fields.size()));
  }
  JobEntry entry{
      fields[0], fields[1], fields[2] == "-" ? "" : fields[2], split_fields(fields[3], ','), 0, fields[5],
      fields[6], fields[7]};
  try {
    entry.submitted_unix = std::stoll(fields[4]);
  } catch (const std::exception&) {
    throw DataError(file.string(), fmt::format("line {}", line_number), "submitted_unix is not a number");
  }
  return entry;
}

}  // namespace

bool JobEntry::covers(const std::string& run, const std::string& stage) const {
  if (run_id != run) return false;
  for (const std::string& own : stages) {
    if (own == stage) return true;
  }
  return false;
}

fs::path slurm_folder(const fs::path& run_dir) { return run_dir / "slurm"; }

fs::path job_log_path(const fs::path& folder, const std::string& name, const std::string& job_id) {
  return folder / fmt::format("{}-{}.log", name, job_id);
}

fs::path job_outcome_path(const fs::path& folder, const std::string& name, const std::string& job_id) {
  return folder / fmt::format("{}-{}.outcome", name, job_id);
}

std::vector<JobEntry> read_job_table(const fs::path& folder) {
  const fs::path file = folder / "jobs.tsv";
  std::vector<JobEntry> entries;
  std::ifstream stream(file);
  if (!stream) return entries;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(stream, line)) {
    ++line_number;
    if (line_number == 1 || line.empty()) continue;  // the header
    entries.push_back(parse_entry(line, file, line_number));
  }
  return entries;
}

void append_job_table(const fs::path& folder, const std::vector<JobEntry>& entries) {
  fs::create_directories(folder);
  const fs::path file = folder / "jobs.tsv";
  const bool fresh = !fs::exists(file);
  std::ofstream stream(file, std::ios::app);
  if (fresh) stream << kHeader << "\n";
  for (const JobEntry& entry : entries) {
    stream << fmt::format("{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\n", entry.job_id, entry.name,
                          entry.run_id.empty() ? "-" : entry.run_id, fmt::join(entry.stages, ","),
                          entry.submitted_unix, entry.script.string(), entry.log.string(),
                          entry.outcome.string());
  }
  if (!stream.flush()) throw DataError(file.string(), "", "cannot append to the job table");
}

const JobEntry* current_job(const std::vector<JobEntry>& entries, const std::string& run,
                            const std::string& stage) {
  for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
    if (it->covers(run, stage)) return &*it;
  }
  return nullptr;
}

std::vector<JobEntry> current_jobs(const std::vector<JobEntry>& entries) {
  std::vector<JobEntry> current;
  std::set<std::string> seen;
  for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
    // A job is superseded when a newer one runs any of its stages for the same run.
    bool superseded = false;
    for (const std::string& stage : it->stages)
      superseded = superseded || seen.contains(it->run_id + "\t" + stage);
    if (superseded) continue;
    for (const std::string& stage : it->stages) seen.insert(it->run_id + "\t" + stage);
    current.insert(current.begin(), *it);
  }
  return current;
}

std::optional<OutcomeRecord> read_outcome(const JobEntry& entry) {
  std::ifstream stream(entry.outcome);
  if (!stream) return std::nullopt;
  std::map<std::string, std::string> fields;
  std::string line;
  while (std::getline(stream, line)) {
    const auto equals = line.find('=');
    if (equals != std::string::npos) fields[line.substr(0, equals)] = line.substr(equals + 1);
  }
  OutcomeRecord record{
      fields["job_id"], fields["run"], fields["stage"], 0, fields["start"], fields["end"], 0};
  try {
    record.exit_code = std::stoi(fields["exit_code"]);
    record.start_unix = std::stoll(fields["start_unix"]);
  } catch (const std::exception&) {
    return std::nullopt;  // cut short while being written: not a record
  }
  if (record.job_id != entry.job_id || record.start_unix + 1 < entry.submitted_unix) return std::nullopt;
  return record;
}

}  // namespace gnssguard
