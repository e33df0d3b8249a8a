// The fuzz targets (tests/fuzz) compile their own instrumented copy of the pipeline sources they
// need, listed by hand in tests/fuzz/CMakeLists.txt, and only the clang build at the end of
// `make test` links them. A source that starts calling a new pipeline file breaks that link; this
// test finds it in the Release suite: every pipeline header that a listed source includes (directly
// or through other headers) must have its .cpp listed too, when it has one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kSource = GNSSGUARD_SOURCE_DIR;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The `fuzz_pipeline_sources` list of tests/fuzz/CMakeLists.txt, relative to pipeline/.
std::set<std::string> fuzz_pipeline_sources() {
  const std::string cmake = read_text(kSource / "tests/fuzz/CMakeLists.txt");
  std::smatch list;
  if (!std::regex_search(cmake, list, std::regex(R"(set\(fuzz_pipeline_sources([^)]*)\))"))) return {};
  std::set<std::string> sources;
  std::istringstream words(list[1].str());
  for (std::string word; words >> word;) sources.insert(word);
  return sources;
}

/// The pipeline headers (relative to pipeline/) that `file` includes with quotes.
std::vector<std::string> pipeline_includes(const fs::path& file) {
  std::vector<std::string> headers;
  const std::string text = read_text(file);
  const std::regex include(R"re(#include "([^"]+)")re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), include); it != std::sregex_iterator(); ++it) {
    if (fs::exists(kSource / "pipeline" / (*it)[1].str())) headers.push_back((*it)[1].str());
  }
  return headers;
}

TEST(FuzzBuild, ListsTheSourceOfEveryPipelineHeaderItsSourcesInclude) {
  const std::set<std::string> sources = fuzz_pipeline_sources();
  ASSERT_GE(sources.size(), 5u) << "no fuzz_pipeline_sources list in tests/fuzz/CMakeLists.txt";
  // From the listed sources and the fuzz targets' own files, through every header they include.
  std::vector<fs::path> roots;
  for (const std::string& source : sources) {
    ASSERT_TRUE(fs::exists(kSource / "pipeline" / source)) << "tests/fuzz/CMakeLists.txt lists a missing file: " << source;
    roots.push_back(kSource / "pipeline" / source);
  }
  for (const auto& entry : fs::directory_iterator(kSource / "tests/fuzz")) {
    if (entry.path().extension() == ".cpp" || entry.path().extension() == ".hpp") roots.push_back(entry.path());
  }
  for (const fs::path& root : roots) {
    std::set<std::string> seen;
    std::vector<fs::path> pending = {root};
    while (!pending.empty()) {
      const fs::path file = pending.back();
      pending.pop_back();
      for (const std::string& header : pipeline_includes(file)) {
        if (!seen.insert(header).second) continue;
        pending.push_back(kSource / "pipeline" / header);
        const std::string implementation = header.substr(0, header.size() - 4) + ".cpp";
        if (header.ends_with(".hpp") && fs::exists(kSource / "pipeline" / implementation)) {
          EXPECT_TRUE(sources.contains(implementation)) << fs::relative(root, kSource).string() << " includes " << header
                                                        << ", but tests/fuzz/CMakeLists.txt does not compile " << implementation;
        }
      }
    }
  }
}

}  // namespace
