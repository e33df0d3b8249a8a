// Tests of the figure files: .dat blocks, the .gp script, and SVGs drawn by gnuplot holding each series.
#include "report/gnuplot_figure.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <pugixml.hpp>
#include <sstream>

#include "core/error.hpp"
#include "report_fixture.hpp"

namespace gnssguard::report {
namespace {

using ::testing::HasSubstr;

Figure two_series_figure() {
  Figure figure{"demo", "Demo figure", "caption", "x (s)", "y (m)", {}, {}, false, false};
  Series line{"first", {"t_s", "a_m"}, Eigen::MatrixXd(3, 2), SeriesStyle::kLines};
  line.columns << 0, 1, 1, 2, 2, NAN;
  Series points{"second", {"t_s", "b_m"}, Eigen::MatrixXd(4, 2), SeriesStyle::kPoints};
  points.columns << 0, 3, 1, 4, 2, 5, 3, 6;
  figure.series = {line, points};
  figure.markers = {{Marker::Axis::kHorizontal, 4.5, "threshold"}};
  return figure;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// `<g id="gnuplot_plot_N...">` groups: gnuplot's SVG terminal writes one per plotted series.
std::vector<pugi::xml_node> plot_groups(const pugi::xml_document& svg) {
  std::vector<pugi::xml_node> groups;
  for (const pugi::xpath_node& node : svg.select_nodes("//g[starts-with(@id, 'gnuplot_plot_')]")) {
    const std::string number = std::string(node.node().attribute("id").value()).substr(13);
    if (!number.empty() && number.find_first_not_of("0123456789") == std::string::npos)
      groups.push_back(node.node());
  }
  return groups;
}

TEST(GnuplotFigure, DataFileHasOneCommentedBlockPerSeriesAndMarker) {
  const std::string text = data_file_text(two_series_figure());
  EXPECT_THAT(text, HasSubstr("# index 0: first\n# t_s a_m\n0 1\n1 2\n2 NaN\n"));
  EXPECT_THAT(text, HasSubstr("\n\n\n# index 1: second\n# t_s b_m\n0 3\n"));
  // The marker spans the data's x range at its y.
  EXPECT_THAT(text, HasSubstr("# index 2: marker: threshold\n# x y\n0 4.5\n3 4.5\n"));
}

TEST(GnuplotFigure, ScriptReadsItsDataAndWritesSvgAndPng) {
  const std::string script = gnuplot_script_text(two_series_figure(), true);
  EXPECT_THAT(script, HasSubstr("'demo.dat' index 0 using 1:2 with lines"));
  EXPECT_THAT(script, HasSubstr("'demo.dat' index 1 using 1:2 with points"));
  EXPECT_THAT(script, HasSubstr("set output 'demo.svg'"));
  // Underscores in names stay literal: enhanced text mode is off on each terminal.
  EXPECT_THAT(script, HasSubstr("set terminal svg size 860,480 dynamic noenhanced"));
  EXPECT_THAT(script, HasSubstr("set terminal pngcairo size 1290,720 noenhanced"));
  EXPECT_THAT(script, HasSubstr("set output 'demo.png'\nreplot"));
  EXPECT_THAT(gnuplot_script_text(two_series_figure(), false), ::testing::Not(HasSubstr("png")));
}

TEST(GnuplotFigure, QuotesInTitlesAreEscapedForGnuplot) {
  Figure figure = two_series_figure();
  figure.title = "driver's view";
  EXPECT_THAT(gnuplot_script_text(figure, false), HasSubstr("set title 'driver''s view'"));
}

TEST(GnuplotFigure, DrawnSvgIsWellFormedWithAGroupPerSeries) {
  const auto folder = testing::fresh_folder("draw");
  const Figure figure = two_series_figure();
  draw_figure(figure, folder, find_gnuplot("gnuplot", "report.gnuplot"), true);
  pugi::xml_document svg;
  const pugi::xml_parse_result parsed = svg.load_file((folder / "demo.svg").c_str());
  ASSERT_TRUE(parsed) << parsed.description();
  const auto groups = plot_groups(svg);
  ASSERT_EQ(groups.size(), 3u);  // two series and the threshold marker
  EXPECT_TRUE(groups[0].select_node(".//path")) << "the line series draws a path";
  // Each of the four points of the second series is one <use> of a point symbol, plus the key's sample.
  EXPECT_EQ(groups[1].select_nodes(".//use").size(), 4u + 1u);
  EXPECT_TRUE(std::filesystem::file_size(folder / "demo.png") > 1000);
  EXPECT_FALSE(std::filesystem::exists(folder / "demo.gnuplot.log"));
  std::filesystem::remove_all(folder);
}

TEST(GnuplotFigure, ScriptRedrawsTheFigureWithOneCommand) {
  const auto folder = testing::fresh_folder("redraw");
  const std::filesystem::path gnuplot = find_gnuplot("gnuplot", "report.gnuplot");
  draw_figure(two_series_figure(), folder, gnuplot, false);
  const std::string first = read_text(folder / "demo.svg");
  std::filesystem::remove(folder / "demo.svg");
  const std::string command = "cd '" + folder.string() + "' && " + gnuplot.string() + " demo.gp 2>/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(read_text(folder / "demo.svg"), first);
  std::filesystem::remove_all(folder);
}

TEST(GnuplotFigure, MissingGnuplotIsAConfigErrorNamingTheKey) {
  try {
    find_gnuplot("/nonexistent/bin/gnuplot", "report.gnuplot");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_STREQ(error.what(),
                 "report.gnuplot: gnuplot not found at /nonexistent/bin/gnuplot (install gnuplot or set "
                 "report.gnuplot)");
  }
  EXPECT_THROW(find_gnuplot("gnuplot-that-does-not-exist", "report.gnuplot"), ConfigError);
}

TEST(GnuplotFigure, FigureWithoutFiniteDataIsRefused) {
  Figure figure = two_series_figure();
  for (Series& series : figure.series) series.columns.col(1).setConstant(NAN);
  EXPECT_FALSE(has_plottable_data(figure));
  EXPECT_THROW(draw_figure(figure, std::filesystem::temp_directory_path(), "/usr/bin/gnuplot", false),
               DataError);
}

}  // namespace
}  // namespace gnssguard::report
