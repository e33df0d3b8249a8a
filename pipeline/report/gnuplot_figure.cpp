// Writing a figure's data and gnuplot script, and running gnuplot on it as a child process.
#include "report/gnuplot_figure.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_output.hpp"

extern char** environ;

namespace gnssguard::report {
namespace {

/// A block of the .dat file: a series, or a marker drawn as a two-point line (so autoscaling keeps
/// it in view and the key names it).
struct Block {
  std::string title;
  std::vector<std::string> column_names;
  Eigen::MatrixXd columns;
  SeriesStyle style = SeriesStyle::kLines;
  bool marker = false;
};

bool has_finite_point(const Eigen::MatrixXd& columns) {
  for (Eigen::Index row = 0; row < columns.rows(); ++row) {
    if (std::isfinite(columns(row, 0)) && std::isfinite(columns(row, 1))) return true;
  }
  return false;
}

struct Range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void add(double value) {
    if (!std::isfinite(value)) return;
    min = std::min(min, value);
    max = std::max(max, value);
  }
  bool valid() const { return min <= max; }
};

std::vector<Block> figure_blocks(const Figure& figure) {
  std::vector<Block> blocks;
  Range x_range;
  Range y_range;
  for (const Series& series : figure.series) {
    if (series.columns.rows() == 0 || series.columns.cols() < 2 || !has_finite_point(series.columns))
      continue;
    blocks.push_back({series.title, series.column_names, series.columns, series.style, false});
    for (Eigen::Index row = 0; row < series.columns.rows(); ++row) {
      x_range.add(series.columns(row, 0));
      const double y = series.columns(row, 1);
      if (!figure.log_y || y > 0.0) y_range.add(y);
    }
  }
  for (const Marker& marker : figure.markers) {
    if (!std::isfinite(marker.value)) continue;
    if (marker.axis == Marker::Axis::kVertical) x_range.add(marker.value);
    if (marker.axis == Marker::Axis::kHorizontal) y_range.add(marker.value);
  }
  if (!x_range.valid() || !y_range.valid()) return blocks;
  if (figure.log_y && y_range.min <= 0.0) y_range.min = y_range.max;
  for (const Marker& marker : figure.markers) {
    if (!std::isfinite(marker.value)) continue;
    Eigen::MatrixXd line(2, 2);
    if (marker.axis == Marker::Axis::kVertical) {
      line << marker.value, y_range.min, marker.value, y_range.max;
    } else {
      line << x_range.min, marker.value, x_range.max, marker.value;
    }
    blocks.push_back({marker.label, {"x", "y"}, line, SeriesStyle::kLines, true});
  }
  return blocks;
}

/// A gnuplot single-quoted string (a quote inside is doubled).
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'')
      out += "''";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

std::string style_clause(const Block& block, int line_style) {
  if (block.marker) return fmt::format("using 1:2 with lines ls {}", line_style);
  switch (block.style) {
    case SeriesStyle::kPoints:
      return fmt::format("using 1:2 with points ls {} pt 7 ps 0.35", line_style);
    case SeriesStyle::kLinesPoints:
      return fmt::format("using 1:2 with linespoints ls {} pt 7 ps 0.5", line_style);
    case SeriesStyle::kSteps:
      return fmt::format("using 1:2 with steps ls {}", line_style);
    case SeriesStyle::kBoxes:
      return fmt::format("using 1:2:3 with boxes ls {} fs solid 0.5", line_style);
    case SeriesStyle::kErrorBars:
      return fmt::format("using 1:2:3:4 with yerrorbars ls {} pt 7 ps 0.5", line_style);
    case SeriesStyle::kLines:
      break;
  }
  return fmt::format("using 1:2 with lines ls {}", line_style);
}

constexpr const char* kSeriesColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd",
                                          "#8c564b", "#e377c2", "#17becf", "#7f7f7f"};
constexpr const char* kMarkerColours[] = {"#d62728", "#000000", "#bcbd22", "#ff9896"};

}  // namespace

bool has_plottable_data(const Figure& figure) {
  for (const Series& series : figure.series) {
    if (series.columns.cols() >= 2 && has_finite_point(series.columns)) return true;
  }
  return false;
}

std::string data_file_text(const Figure& figure) {
  std::string text = fmt::format(
      "# {}\n# blocks are separated by two blank lines (gnuplot: index 0, 1, ...)\n", figure.title);
  int index = 0;
  for (const Block& block : figure_blocks(figure)) {
    if (index > 0) text += "\n\n";
    std::string names;
    for (const auto& name : block.column_names) names += (names.empty() ? "" : " ") + name;
    text +=
        fmt::format("# index {}: {}{}\n# {}\n", index, block.marker ? "marker: " : "", block.title, names);
    for (Eigen::Index row = 0; row < block.columns.rows(); ++row) {
      for (Eigen::Index col = 0; col < block.columns.cols(); ++col) {
        const double value = block.columns(row, col);
        text += (col > 0 ? " " : "");
        text += std::isfinite(value) ? fmt::format("{:.10g}", value) : std::string("NaN");
      }
      text += '\n';
    }
    ++index;
  }
  return text;
}

std::string gnuplot_script_text(const Figure& figure, bool with_png) {
  std::ostringstream gp;
  gp << "# " << figure.title << "\n# Redraw from this folder with: gnuplot " << figure.name << ".gp\n"
     << "# (writes " << figure.name << ".svg" << (with_png ? " and " + figure.name + ".png" : std::string())
     << ")\n"
     << "set termoption noenhanced\nset datafile missing 'NaN'\n"
     << "set title " << quoted(figure.title) << "\nset xlabel " << quoted(figure.x_label) << "\nset ylabel "
     << quoted(figure.y_label) << "\nset grid lc rgb '#dddddd'\nset key below\n";
  if (figure.equal_axes) gp << "set size ratio -1\n";
  if (figure.log_y) gp << "set logscale y\n";
  const std::vector<Block> blocks = figure_blocks(figure);
  int series_count = 0;
  int marker_count = 0;
  std::vector<std::string> clauses;
  for (std::size_t index = 0; index < blocks.size(); ++index) {
    const Block& block = blocks[index];
    const int style = static_cast<int>(index) + 1;
    if (block.marker) {
      gp << fmt::format("set style line {} lc rgb '{}' lw 1.5 dt 2\n", style,
                        kMarkerColours[marker_count++ % 4]);
    } else {
      gp << fmt::format("set style line {} lc rgb '{}' lw 1.5\n", style, kSeriesColours[series_count++ % 8]);
    }
    clauses.push_back(fmt::format("'{}.dat' index {} {} title {}", figure.name, index,
                                  style_clause(block, style), quoted(block.title)));
  }
  std::string plot = "plot ";
  for (std::size_t i = 0; i < clauses.size(); ++i) plot += (i > 0 ? ", \\\n     " : "") + clauses[i];
  gp << "set terminal svg size 860,480 dynamic noenhanced font 'sans,12' background rgb 'white'\n"
     << "set output " << quoted(figure.name + ".svg") << "\n"
     << plot << "\n";
  if (with_png) {
    gp << "set terminal pngcairo size 1290,720 noenhanced font 'sans,12' background rgb 'white'\n"
       << "set output " << quoted(figure.name + ".png") << "\nreplot\n";
  }
  gp << "unset output\n";
  return gp.str();
}

std::filesystem::path find_gnuplot(const std::string& requested, const std::string& key) {
  std::error_code error;
  if (requested.find('/') != std::string::npos) {
    if (std::filesystem::is_regular_file(requested, error) && access(requested.c_str(), X_OK) == 0)
      return requested;
    throw ConfigError("", key,
                      fmt::format("gnuplot not found at {} (install gnuplot or set {})", requested, key));
  }
  const char* path_variable = std::getenv("PATH");
  std::stringstream folders(path_variable ? path_variable : "");
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    if (folder.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(folder) / requested;
    if (std::filesystem::is_regular_file(candidate, error) && access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  throw ConfigError(
      "", key, fmt::format("gnuplot ('{}') not found on PATH (install gnuplot or set {})", requested, key));
}

namespace {

std::string first_line_of(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::string last_nonempty;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") != std::string::npos) last_nonempty = line;
  }
  return last_nonempty;
}

/// Runs gnuplot on `script` with `folder` as its working folder, stderr into `log`; returns the exit code.
int run_gnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& folder,
                const std::filesystem::path& script, const std::filesystem::path& log) {
  std::string cd_command = "cd " + quoted(folder.string());
  std::vector<std::string> storage = {gnuplot.string(), "-e", cd_command, script.string()};
  std::vector<char*> argv;
  for (auto& argument : storage) argv.push_back(argument.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int started = posix_spawn(&pid, gnuplot.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) throw DataError(gnuplot.string(), "", "cannot start gnuplot");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

void draw_figure(const Figure& figure, const std::filesystem::path& folder,
                 const std::filesystem::path& gnuplot, bool with_png) {
  if (!has_plottable_data(figure)) {
    throw DataError(figure.name, "", "figure has no finite data to plot");
  }
  const std::filesystem::path absolute_folder = std::filesystem::absolute(folder);
  write_text_file_atomically(absolute_folder / (figure.name + ".dat"), data_file_text(figure),
                             "the figure's data");
  const std::filesystem::path script = absolute_folder / (figure.name + ".gp");
  write_text_file_atomically(script, gnuplot_script_text(figure, with_png), "the figure's gnuplot script");
  const std::filesystem::path log = absolute_folder / (figure.name + ".gnuplot.log");
  const int code = run_gnuplot(gnuplot, absolute_folder, script, log);
  std::error_code error;
  const bool drawn = std::filesystem::exists(absolute_folder / (figure.name + ".svg"), error);
  if (code != 0 || !drawn) {
    throw DataError(script.string(), "",
                    fmt::format("gnuplot failed (exit {}): {}", code, first_line_of(log)));
  }
  std::filesystem::remove(log, error);
}

}  // namespace gnssguard::report
