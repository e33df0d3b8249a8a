// A report figure as data: its series and marker lines, written as a whitespace .dat file and a
// gnuplot script (.gp) that redraws it as SVG and PNG with one command (`gnuplot fig.gp`).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace gnssguard::report {

/// How gnuplot draws a series.
/// kErrorBars: columns x, y, y low, y high (a point with its interval).
enum class SeriesStyle { kLines, kPoints, kLinesPoints, kSteps, kBoxes, kErrorBars };

/// One plotted series: rows are points, columns are x, y (and for kBoxes the box width).
struct Series {
  std::string title;
  std::vector<std::string> column_names;  ///< written in the .dat header comment
  Eigen::MatrixXd columns;                ///< n x (2 or 3)
  SeriesStyle style = SeriesStyle::kLines;
};

/// A straight reference line across the plot (a threshold, an onset, a percentile).
struct Marker {
  enum class Axis { kVertical, kHorizontal };
  Axis axis = Axis::kVertical;
  double value = 0.0;  ///< x for vertical lines, y for horizontal ones
  std::string label;
};

struct Figure {
  std::string name;  ///< file stem: name.svg, name.png, name.dat, name.gp
  std::string title;
  std::string caption;  ///< one sentence under the figure in the report
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  std::vector<Marker> markers;
  bool equal_axes = false;  ///< one metre east is as long as one metre north (track plots)
  bool log_y = false;
};

/// True when at least one series has a point with finite x and y (gnuplot has something to draw).
bool has_plottable_data(const Figure& figure);

/// The .dat text: one block per series (gnuplot `index`), separated by two blank lines, each with a
/// header comment naming the series and its columns. Non-finite values are written as NaN.
std::string data_file_text(const Figure& figure);

/// The .gp text: reads `<name>.dat` from the working folder, writes `<name>.svg` and (when
/// `with_png`) `<name>.png` there.
std::string gnuplot_script_text(const Figure& figure, bool with_png);

/// Writes name.dat and name.gp into `folder` and runs `gnuplot` there. A gnuplot that cannot be
/// found or fails is a DataError naming the script and the exit code.
void draw_figure(const Figure& figure, const std::filesystem::path& folder,
                 const std::filesystem::path& gnuplot, bool with_png);

/// The gnuplot executable: `requested` when it names an existing file, else the first `requested`
/// found on PATH. Not found: ConfigError naming `key`.
std::filesystem::path find_gnuplot(const std::string& requested, const std::string& key);

}  // namespace gnssguard::report
