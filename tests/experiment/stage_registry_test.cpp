// The stage registry: its rows agree with each other, each has its functions, and with the plan;
// the stages' command lines take named input roles; and `gnssguard run` exits as its stage did.
#include "stage/stage_registry.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <fstream>

#include "core/error.hpp"
#include "experiment/driver.hpp"
#include "experiment/experiment.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {
namespace fs = std::filesystem;

std::size_t position_of(const std::string& stage) {
  const auto& names = all_stage_names();
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), stage) - names.begin());
}

TEST(StageRegistry, EveryInputIsTheOutputOfAnEarlierStage) {
  for (const StageRow& row : stage_rows()) {
    for (const InputRole& role : row.inputs) {
      ASSERT_LT(position_of(role.writer_stage), all_stage_names().size()) << row.name << " --" << role.role;
      EXPECT_LT(position_of(role.writer_stage), position_of(row.name)) << row.name << " --" << role.role;
      EXPECT_EQ(stage_row(role.writer_stage).output_name, role.file_name) << row.name << " --" << role.role;
    }
  }
}

TEST(StageRegistry, EveryRowHasItsHelpSettingsCheckAndRunFunction) {
  for (const StageRow& row : stage_rows()) {
    EXPECT_FALSE(row.description.empty()) << row.name;
    EXPECT_NE(row.check_settings, nullptr) << row.name;
    EXPECT_NE(row.run, nullptr) << row.name;
  }
}

TEST(StageRegistry, UnknownStageIsAConfigErrorListingTheStages) {
  try {
    stage_row("allign");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("synth, ingest, align"), std::string::npos) << error.what();
  }
}

ExperimentSettings every_stage() {
  ExperimentSettings settings;
  settings.name = "x";
  settings.stages = all_stage_names();
  settings.runs_dir = "runs";
  settings.data_root = settings.run_dir() / "synth";
  settings.drawn_onsets = true;  // so every role is planned, attack-inject's label.h5 too
  return settings;
}

TEST(StagePlanFromRegistry, EachInputIsTheFileItsWriterStageIsPlannedToWrite) {
  const std::vector<StagePlan> plans = plan_experiment(every_stage());
  ASSERT_EQ(plans.size(), stage_rows().size());
  for (const StagePlan& plan : plans) {
    const StageRow& row = stage_row(plan.stage);
    ASSERT_EQ(plan.inputs.size(), row.inputs.size()) << plan.stage;
    for (std::size_t i = 0; i < row.inputs.size(); ++i) {
      EXPECT_EQ(plan.inputs[i].role, row.inputs[i].role);
      const StagePlan& writer = plans[position_of(row.inputs[i].writer_stage)];
      EXPECT_EQ(plan.inputs[i].path, writer.output) << plan.stage << " --" << plan.inputs[i].role;
    }
  }
  EXPECT_EQ(plans[position_of("detect")].output, fs::path("runs/x/detect.h5"));
  EXPECT_EQ(plans[position_of("report")].provenance_file(), fs::path("reports/x/report.h5"));
}

TEST(StagePlanFromRegistry, ASweepRunReadsSharedInputsFromTheSharedFolder) {
  const std::vector<StagePlan> plans =
      plan_experiment(every_stage(), {"r1", {"train", "evaluate", "detect", "report"}});
  const StagePlan& detect = plans[position_of("detect")];
  EXPECT_EQ(detect.output, fs::path("runs/x/r1/detect.h5"));
  EXPECT_EQ(detect.inputs[0].path, fs::path("runs/x/r1/model.h5"));
  EXPECT_EQ(detect.inputs[3].path, fs::path("runs/x/align.h5"));
}

TEST(StagePlanFromRegistry, IngestWithoutSynthReadsTheDataRootAndNeedsOne) {
  ExperimentSettings settings = every_stage();
  settings.stages = {"ingest", "align"};
  settings.data_root = "/data/comma2k19";
  EXPECT_EQ(plan_experiment(settings)[0].inputs[0].path, fs::path("/data/comma2k19"));
  settings.data_root.clear();
  EXPECT_THROW(plan_experiment(settings), ConfigError);
}

TEST(StageCommandLine, NamesEveryInputByItsRole) {
  const StagePlan evaluate = plan_experiment(every_stage())[position_of("evaluate")];
  EXPECT_EQ(stage_command_line(evaluate, "m.toml", 7, 2),
            (std::vector<std::string>{"--manifest", "m.toml", "--seed", "7", "--threads", "2", "--out",
                                      "runs/x/evaluate.h5", "--model", "runs/x/model.h5", "--label",
                                      "runs/x/label.h5"}));
}

// ---- The stages' command lines ------------------------------------------------------------------

TEST(StageCommandLine, NamedRolesParse) {
  testing::ScratchDir dir("registry-cli");
  // Parsed as the ingest.h5 input: the error is about that file, not the command line.
  const auto result = testing::run_tool(
      "gnssguard-align", {"--ingest", (dir / "none.h5").string(), "--out", (dir / "a.h5").string()});
  EXPECT_EQ(result.exit_code, 3) << result.output;
  EXPECT_NE(result.output.find("cannot open ingest.h5 (--ingest)"), std::string::npos) << result.output;
}

TEST(StageCommandLine, MissingRequiredRoleIsOneLineNamingItAndExitTwo) {
  testing::ScratchDir dir("registry-cli");
  const auto result = testing::run_tool(
      "gnssguard-evaluate", {"--model", (dir / "model.h5").string(), "--out", (dir / "e.h5").string()});
  EXPECT_EQ(result.exit_code, 2);
  const auto lines = testing::non_empty_lines(result.output);
  ASSERT_EQ(lines.size(), 1u) << result.output;
  EXPECT_NE(lines[0].find("--label: missing required input label.h5 (the output of label)"),
            std::string::npos)
      << lines[0];
}

TEST(StageCommandLine, UnknownRoleIsOneLineAndExitTwo) {
  testing::ScratchDir dir("registry-cli");
  const auto result = testing::run_tool(
      "gnssguard-align", {"--in", (dir / "ingest.h5").string(), "--out", (dir / "a.h5").string()});
  EXPECT_EQ(result.exit_code, 2);
  const auto lines = testing::non_empty_lines(result.output);
  ASSERT_EQ(lines.size(), 1u) << result.output;
  EXPECT_NE(lines[0].find("--in"), std::string::npos) << lines[0];
}

TEST(StageCommandLine, HelpListsTheRolesAndWhetherEachIsRequired) {
  const auto result = testing::run_tool("gnssguard-detect", {"--help"});
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_NE(result.output.find("--model"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("model.h5 (written by train; required)"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("required unless --trace is given"), std::string::npos) << result.output;
}

TEST(StageCommandLine, DetectWithoutAttacksOrTraceIsExitTwo) {
  testing::ScratchDir dir("registry-cli");
  std::vector<std::string> arguments = {"--out", (dir / "d.h5").string()};
  for (const std::string role : {"model", "evaluate", "align", "label"})
    arguments.insert(arguments.end(), {"--" + role, (dir / role).string()});
  const auto result = testing::run_tool("gnssguard-detect", arguments);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(
      result.output.find(
          "--attacks: missing required input attacks.h5 (the output of attack-inject), or give --trace"),
      std::string::npos)
      << result.output;
}

// ---- Exit codes through the driver ---------------------------------------------------------------

fs::path write_manifest(const testing::ScratchDir& dir, const std::string& text) {
  const fs::path path = dir / "exit.toml";
  std::ofstream(path) << "[experiment]\nname = \"exit\"\n" << text;
  return path;
}

testing::CommandResult run_driver(const testing::ScratchDir& dir, const fs::path& manifest,
                                  const fs::path& data_root) {
  return testing::run_tool("gnssguard", {"run", manifest.string(), "--out", (dir / "runs").string(),
                                         "--data-root", data_root.string()});
}

TEST(DriverExitCode, AStageTableItsParserRejectsMakesTheRunExitTwoBeforeAnyStage) {
  testing::ScratchDir dir("registry-exit");
  const fs::path manifest =
      write_manifest(dir, "stages = [\"ingest\", \"align\"]\n\n[align]\nno_such_key = 1\n");
  const auto result = run_driver(dir, manifest, testing::real_data_root());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("align.no_such_key"), std::string::npos) << result.output;
  // The align parser said so, before ingest ran.
  EXPECT_EQ(result.output.find("ingest: running"), std::string::npos) << result.output;
}

TEST(DriverExitCode, ACorruptInputMakesTheRunExitThree) {
  testing::ScratchDir dir("registry-exit");
  const fs::path segment = dir / "data/route/0";
  testing::copy_real_segment(segment);
  fs::resize_file(segment / "processed_log/CAN/speed/value", 200);
  const auto result = run_driver(dir, write_manifest(dir, "stages = [\"ingest\"]\n"), dir / "data");
  EXPECT_EQ(result.exit_code, 3) << result.output;
  EXPECT_NE(result.output.find("stage failed (exit 3)"), std::string::npos) << result.output;
}

TEST(DriverExitCode, AWaitpidFailureOtherThanEintrThrowsInsteadOfSpinning) {
  // With SIGCHLD ignored the kernel reaps the child itself and waitpid fails with ECHILD for good.
  struct sigaction ignore {
  }, previous{};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGCHLD, &ignore, &previous);
  EXPECT_THROW(run_program("/bin/true", {}), DataError);
  sigaction(SIGCHLD, &previous, nullptr);
}

}  // namespace
}  // namespace gnssguard
