// Every case of the bad-values corpus (bad_values_corpus.hpp) through its stage executable: exit 2,
// exactly one error line naming the manifest, the key and the problem, and no output left behind.
#include <gtest/gtest.h>

#include <fstream>

#include "bad_values_corpus.hpp"

namespace gnssguard::testing {
namespace {

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// Every stage its inputs but detect (report takes a missing detect.h5 as a note).
class BadValue : public GoodRunSuite<BadValue, ::testing::TestWithParam<BadValueCase>> {
 public:
  static std::string scratch_label() { return "bad values"; }
  static std::vector<std::string> good_run_stages() {
    return {"ingest", "align", "label", "train", "evaluate", "attack-inject"};
  }
};

TEST_P(BadValue, ExitsTwoWithOneLineNamingManifestKeyAndProblemAndLeavesNoOutput) {
  const BadValueCase& bad = GetParam();
  const fs::path folder = scratch_->path() / ("case " + bad.name);
  fs::create_directories(folder / "out");
  if (bad.prepare) bad.prepare(folder);
  const fs::path manifest = folder / "bad values.toml";
  std::ofstream(manifest) << replace_all(bad.manifest, "{folder}", folder.string());
  const BadValueRun run = bad_value_run(bad.stage, good_, manifest, folder / "out");
  const CommandResult result = run_tool(run.tool, run.arguments);

  EXPECT_EQ(result.exit_code, 2) << result.output;
  const std::vector<std::string> lines = non_empty_lines(result.output);
  ASSERT_EQ(lines.size(), 1u) << result.output;
  EXPECT_EQ(lines[0].rfind(run.tool + ": error: ", 0), 0u) << lines[0];
  std::vector<std::string> words = bad.expected_words;
  words.insert(words.begin(), manifest.string());
  for (const std::string& word : words) {
    EXPECT_NE(lines[0].find(word), std::string::npos) << "missing '" << word << "' in: " << lines[0];
  }
  EXPECT_FALSE(fs::exists(run.output)) << run.output;
  for (const auto& entry : fs::directory_iterator(folder / "out"))
    ADD_FAILURE() << "left behind: " << entry.path();
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadValue, ::testing::ValuesIn(bad_value_cases()),
                         [](const ::testing::TestParamInfo<BadValueCase>& case_info) {
                           return case_info.param.name;
                         });

}  // namespace
}  // namespace gnssguard::testing
