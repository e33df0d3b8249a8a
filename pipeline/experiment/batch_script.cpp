// Writing batch scripts.
#include "experiment/batch_script.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

std::string sbatch_lines(const BatchJob& job, const SlurmSettings& slurm, const std::string& experiment,
                         const fs::path& folder, const fs::path& work_dir) {
  std::string text;
  auto line = [&](const std::string& directive) { text += "#SBATCH " + directive + "\n"; };
  line(fmt::format("--job-name=gnssguard:{}:{}", experiment, job.name));
  line(fmt::format("--output={}", (folder / (job.name + (job.array ? "-%A_%a.log" : "-%j.log"))).string()));
  line(fmt::format("--chdir={}", work_dir.string()));
  line("--nodes=1");
  line("--ntasks=1");
  line(fmt::format("--cpus-per-task={}", slurm.cpus));
  if (!slurm.partition.empty()) line("--partition=" + slurm.partition);
  if (!slurm.time.empty()) line("--time=" + slurm.time);
  if (!slurm.mem.empty()) line("--mem=" + slurm.mem);
  if (!slurm.account.empty()) line("--account=" + slurm.account);
  if (job.array) {
    const std::string limit = slurm.max_parallel > 0 ? fmt::format("%{}", slurm.max_parallel) : "";
    line(fmt::format("--array=0-{}{}", job.tasks.size() - 1, limit));
  }
  std::vector<std::string> dependencies;
  if (!job.after_ok.empty()) dependencies.push_back(fmt::format("afterok:{}", fmt::join(job.after_ok, ":")));
  if (!job.after_any.empty())
    dependencies.push_back(fmt::format("afterany:{}", fmt::join(job.after_any, ":")));
  if (!dependencies.empty()) {
    line(fmt::format("--dependency={}", fmt::join(dependencies, ",")));
    line("--kill-on-invalid-dep=yes");
  }
  return text;
}

std::string task_case(const JobTask& task, std::size_t index) {
  std::string text = fmt::format("  {})", index);
  if (!task.run_id.empty()) text += fmt::format(" run_id={}", shell_quoted(task.run_id));
  text += "\n";
  for (std::size_t k = 0; k < task.steps.size(); ++k) {
    const JobStep& step = task.steps[k];
    std::vector<std::string> words = {step.program.string()};
    words.insert(words.end(), step.arguments.begin(), step.arguments.end());
    for (std::string& word : words) word = shell_quoted(word);
    text += fmt::format("    step {} {}{}\n", step.stage, fmt::join(words, " "),
                        k + 1 < task.steps.size() ? " &&" : "");
  }
  return text + "    ;;\n";
}

// Records the outcome atomically (write, then rename) so that a reader never sees half a record.
constexpr const char* kOutcome =
    "end=$(date -u +%Y-%m-%dT%H:%M:%SZ)\n"
    "printf "
    "'job_id=%s\\nrun=%s\\nstage=%s\\nexit_code=%s\\nstart=%s\\nend=%s\\nstart_unix=%s\\nend_unix=%s\\nhost=%"
    "s\\n' \\\n"
    "  \"$job_id\" \"$run_id\" \"$stage\" \"$code\" \"$start\" \"$end\" \"$start_unix\" \"$(date -u +%s)\" "
    "\"$(hostname -s)\" \\\n"
    "  > \"$outcome.part\" && mv -f \"$outcome.part\" \"$outcome\"\n"
    "echo \"gnssguard: ${stage:-job} ended with exit code $code\"\n"
    "exit \"$code\"\n";

}  // namespace

std::string shell_quoted(const std::string& text) {
  const bool safe = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string_view("/._-+:=,%@").find(c) != std::string_view::npos;
  });
  if (safe) return text;
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string batch_script_text(const BatchJob& job, const SlurmSettings& slurm, const std::string& experiment,
                              const fs::path& folder, const fs::path& work_dir) {
  std::string text = "#!/bin/bash\n";
  text += fmt::format("# gnssguard: {}.\n", job.description);
  text +=
      "# Written and submitted (sbatch --parsable) by `gnssguard run MANIFEST --executor slurm`; each step "
      "is the\n"
      "# command line the local driver runs. When it ends, the job writes <name>-<job id>.outcome next to "
      "its log.\n";
  text += sbatch_lines(job, slurm, experiment, folder, work_dir);
  text += "set -u\n";
  // A time limit or scancel sends TERM to the stage too; trapping it here lets the record be written.
  text += "trap 'echo \"gnssguard: job got SIGTERM (time limit or scancel)\" >&2' TERM\n";
  text += job.array ? "job_id=${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\n" : "job_id=${SLURM_JOB_ID}\n";
  text += fmt::format("outcome={}/{}-$job_id.outcome\n", shell_quoted(folder.string()), job.name);
  text += "start=$(date -u +%Y-%m-%dT%H:%M:%SZ); start_unix=$(date -u +%s)\n";
  text += "run_id=''; stage=''; code=0\n";
  text += "step() { stage=$1; shift; echo \"gnssguard: $stage: $*\"; \"$@\"; code=$?; return $code; }\n";
  text += job.array ? "case \"$SLURM_ARRAY_TASK_ID\" in\n" : "case 0 in\n";
  for (std::size_t k = 0; k < job.tasks.size(); ++k) text += task_case(job.tasks[k], k);
  text += "  *) echo \"gnssguard: no task $SLURM_ARRAY_TASK_ID in this script\" >&2; code=2 ;;\nesac\n";
  return text + kOutcome;
}

}  // namespace gnssguard
