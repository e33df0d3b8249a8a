// The report opens in a browser: headless Chromium renders index.html and every <img> has loaded.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "report/report.hpp"
#include "report_fixture.hpp"

namespace gnssguard::report {
namespace {

constexpr const char* kChromium = "/usr/bin/chromium";

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// Runs `command` and returns its stdout.
std::string command_output(const std::string& command) {
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return output;
  std::array<char, 4096> buffer{};
  std::size_t read = 0;
  while ((read = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), read);
  pclose(pipe);
  return output;
}

TEST(ReportBrowser, EveryImageLoadsInHeadlessChromium) {
  if (!std::filesystem::exists(kChromium)) GTEST_SKIP() << "chromium is not installed at " << kChromium;
  const auto folder = testing::fresh_folder("browser");
  const auto output = folder / "report";
  run_report(testing::write_experiment(folder), output, ReportOptions{},
             make_provenance("report", "", 7, {}));

  // A copy of the page with a probe that writes the loaded-image count into the DOM after load.
  std::string page = read_text(output / "index.html");
  const std::string probe =
      "<script>window.addEventListener('load', () => { const images = [...document.images];"
      " const p = document.createElement('p'); p.id = 'probe';"
      " p.textContent = 'loaded ' + images.filter(i => i.complete && i.naturalWidth > 0).length + ' of ' + "
      "images.length;"
      " document.body.appendChild(p); });</script>\n</body>";
  page.replace(page.rfind("</body>"), 7, probe);
  std::ofstream(output / "probe.html") << page;

  const std::string command = fmt::format(
      "{} --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking "
      "--disable-component-update --disable-sync --user-data-dir={} --virtual-time-budget=5000 --dump-dom "
      "'file://{}' 2>/dev/null",
      kChromium, (folder / "chromium-profile").string(), (output / "probe.html").string());
  const std::string dom = command_output(command);
  std::smatch match;
  ASSERT_TRUE(std::regex_search(dom, match, std::regex("loaded ([0-9]+) of ([0-9]+)")))
      << dom.substr(0, 2000);
  EXPECT_EQ(match[2].str(), "13");
  EXPECT_EQ(match[1].str(), match[2].str()) << "some images did not load";
  // GNSSGUARD_KEEP_TEST_REPORT=1 keeps the report to look at.
  if (!std::getenv("GNSSGUARD_KEEP_TEST_REPORT")) std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace gnssguard::report
