// The bad-input corpus, generated at test time from the real comma2k19 segment (no copy of the
// data is committed): each case builds its inputs in its own folder and says which stage must
// reject them, with which exit code and which words in the one error line. Hand-written files
// (manifests, route files) come from tests/data/bad/.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "io/npy.hpp"
#include "stage/stage_registry.hpp"
#include "support/test_support.hpp"

namespace gnssguard::testing {

namespace fs = std::filesystem;

/// Good stage outputs of the real segment, made once per test run, that the cases start from.
struct GoodOutputs {
  fs::path ingest_h5;
  fs::path align_h5;
  fs::path label_h5;
};

/// What a case gives the stage: the executable, its arguments, and where its output would go.
struct StageRun {
  std::string tool;
  std::vector<std::string> arguments;
  fs::path output;
};

struct BadInputCase {
  std::string name;
  /// Builds the inputs in `folder` (empty, its path has spaces) and returns the run.
  std::function<StageRun(const fs::path& folder, const GoodOutputs& good)> make;
  int exit_code;  ///< 2 config, 3 data
  /// Words the error line must hold: the file and the dataset or key, and the problem. "{file}"
  /// stands for the path returned by `file_of`, which depends on the case folder.
  std::vector<std::string> expected_words;
  std::function<fs::path(const fs::path& folder)> file_of;
};

/// How gtest (and so ctest's test list) shows a case: its name, not its bytes.
inline void PrintTo(const BadInputCase& bad, std::ostream* out) { *out << bad.name; }

inline fs::path source_file(const std::string& relative) { return fs::path(GNSSGUARD_SOURCE_DIR) / relative; }

/// Where a case folder's copy of the real segment goes.
inline const char* const kSegmentInCase = "data root/b0c9d2329ad1606b|2018-08-02--08-34-47/40";

/// A copy of the real segment as a one-segment data root; returns the segment folder.
inline fs::path segment_copy(const fs::path& folder) {
  const fs::path segment = folder / kSegmentInCase;
  copy_real_segment(segment);
  return segment;
}
inline fs::path stream_file(const fs::path& segment, const std::string& stream, const std::string& file) {
  return segment / "processed_log" / stream / file;
}
inline StageRun stage_run(const std::string& stage, const fs::path& input, const fs::path& folder,
                          const fs::path& manifest = {}) {
  // The stage's one input role, as its registry row names it (--ingest for align, --align for label).
  const std::string role_option = input_role_option(stage_row(stage).inputs.front());
  StageRun run{"gnssguard-" + stage,
               {role_option, input.string(), "--out", (folder / "out" / (stage + ".h5")).string()},
               folder / "out" / (stage + ".h5")};
  if (!manifest.empty()) run.arguments.insert(run.arguments.end(), {"--manifest", manifest.string()});
  return run;
}

/// Rewrites one value of a .npy stream file (row-major element `index`).
inline void set_npy_value(const fs::path& file, std::size_t index, double value) {
  NpyArray array = read_npy(file);
  array.values.at(index) = value;
  write_npy(file, array);
}

/// A .npy file with a raw header (any dtype numpy has, not only those gnssguard writes).
inline void write_raw_npy(const fs::path& file, const std::string& header_dict, const std::string& data) {
  std::string header = header_dict;
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << "\x93NUMPY" << '\x01' << '\x00' << static_cast<char>(header.size() & 0xff)
      << static_cast<char>(header.size() >> 8) << header << data;
}

inline void truncate_file(const fs::path& file, double keep_fraction) {
  fs::resize_file(file,
                  static_cast<std::uintmax_t>(static_cast<double>(fs::file_size(file)) * keep_fraction));
}

using PathOfFolder = std::function<fs::path(const fs::path& folder)>;
using Spoil = std::function<void(const fs::path& path)>;

/// How a case's input is made in its folder, then spoilt.
struct CaseInput {
  enum class Start {
    kRealSegment,  ///< a copy of the real segment as the data root (spoil gets the segment folder)
    kGoodOutput,   ///< a copy of good.*_h5 as `name` (spoil gets the copy), or the file in place
    kWritten,      ///< spoil writes `name` itself
  };
  Start start;
  fs::path GoodOutputs::*good = nullptr;
  /// The input's name in the case folder; for kRealSegment and a stage after ingest, where
  /// ingest's output goes before that stage reads it.
  std::string name;
  Spoil spoil;
};
inline CaseInput segment(Spoil spoil, std::string ingest_output = "") {
  return {CaseInput::Start::kRealSegment, nullptr, std::move(ingest_output), std::move(spoil)};
}
inline CaseInput good_output(fs::path GoodOutputs::*good) {
  return {CaseInput::Start::kGoodOutput, good, "", {}};
}
inline void unchanged(const fs::path&) {}
inline CaseInput copy_of(fs::path GoodOutputs::*good, std::string name, Spoil spoil = unchanged) {
  return {CaseInput::Start::kGoodOutput, good, std::move(name), std::move(spoil)};
}
inline CaseInput written(std::string name, Spoil spoil) {
  return {CaseInput::Start::kWritten, nullptr, std::move(name), std::move(spoil)};
}

/// What the stage gets besides its input: a manifest of tests/data/bad/manifests, or a route file
/// of tests/data/bad/routes named by an attack-inject scenario.
struct CaseSettings {
  enum class Kind { kNone, kManifest, kRoute };
  Kind kind = Kind::kNone;
  std::string file;
  fs::path source() const {
    if (kind == Kind::kNone) return {};
    const std::string folder = kind == Kind::kRoute ? "tests/data/bad/routes/" : "tests/data/bad/manifests/";
    return source_file(folder + file);
  }
};
inline CaseSettings manifest(std::string file) { return {CaseSettings::Kind::kManifest, std::move(file)}; }
inline CaseSettings route(std::string file) { return {CaseSettings::Kind::kRoute, std::move(file)}; }

/// One row of the corpus table.
struct BadInputRow {
  std::string name;
  CaseInput input;
  std::string stage;  ///< the stage that must reject it
  CaseSettings settings;
  int exit_code;                   ///< 2 config, 3 data
  std::vector<std::string> words;  ///< besides the file: the dataset or key, and the problem
  PathOfFolder file_of;            ///< the file the error must name; none: the settings file
};

/// `stream/file` of the case folder's segment copy.
inline PathOfFolder segment_file(std::string stream, std::string file) {
  return
      [stream, file](const fs::path& folder) { return stream_file(folder / kSegmentInCase, stream, file); };
}
inline PathOfFolder case_file(std::string relative) {
  return [relative](const fs::path& folder) { return folder / relative; };
}
/// A spoil of one stream file of the segment.
inline Spoil in_stream(std::string stream, std::string file, Spoil edit) {
  return [stream, file, edit](const fs::path& segment) { edit(stream_file(segment, stream, file)); };
}
inline Spoil set_value(std::size_t index, double value) {
  return [index, value](const fs::path& file) { set_npy_value(file, index, value); };
}
inline Spoil truncated(double keep_fraction) {
  return [keep_fraction](const fs::path& file) { truncate_file(file, keep_fraction); };
}
inline Spoil edit_npy(std::function<void(NpyArray&)> edit) {
  return [edit](const fs::path& file) {
    NpyArray array = read_npy(file);
    edit(array);
    write_npy(file, array);
  };
}

/// The small CSV drive of tests/data/bad/manifests/csv_drive.toml in `root`: car.csv, 70 s of a
/// logger at 20 Hz with its fixes on the 0.1 s grid, and phone.csv at 10 Hz; `spoil` edits their
/// lines (line 0 is the header, row 1) before they are written.
using CsvSpoil = std::function<void(std::vector<std::string>& car, std::vector<std::string>& phone)>;
inline Spoil csv_drive(CsvSpoil spoil) {
  return [spoil](const fs::path& root) {
    std::vector<std::string> car = {"t,lat,lon,Speed (km/h),steer,ax"};
    for (int i = 0; i < 1400; ++i) {
      car.push_back(std::to_string(1000.0 + i * 0.05) + "," + std::to_string(48.0 + i * 1e-5) + ",11.0," +
                    std::to_string(36 + i % 3) + ",2.5,0.1");
    }
    std::vector<std::string> phone = {"time,yaw rate (deg/s)"};
    for (int ms = 0; ms < 70000; ms += 100) {
      const int s = 1000 + ms / 1000;  // 1970-01-01 00:16:40 is 1000 s
      phone.push_back("1970-01-01T00:" + std::to_string(s / 60) + ":" + (s % 60 < 10 ? "0" : "") +
                      std::to_string(s % 60) + "." + std::to_string(1000 + ms % 1000).substr(1) + "Z,1.5");
    }
    spoil(car, phone);
    fs::create_directories(root);
    std::ofstream car_file(root / "car.csv");
    for (const std::string& line : car) car_file << line << "\n";
    std::ofstream phone_file(root / "phone.csv");
    for (const std::string& line : phone) phone_file << line << "\n";
  };
}
/// Replaces the `cell`-th cell of line `line`.
inline void set_csv_cell(std::vector<std::string>& lines, std::size_t line, std::size_t cell,
                         const std::string& to) {
  std::vector<std::string> cells(1);
  for (char c : lines.at(line)) {
    if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  cells.at(cell) = to;
  std::string joined;
  for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
  lines[line] = joined;
}

inline const std::vector<BadInputRow>& bad_input_rows() {
  const std::string gnss = "GNSS/live_gnss_ublox";
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  const auto shorter_by_7 = [](NpyArray& times) {
    times.values.resize(times.values.size() - 7);
    times.shape = {times.values.size()};
  };
  const auto two_columns = [](NpyArray& speed) {
    const std::size_t rows = speed.rows();
    speed.values.resize(rows * 2, 0.0);
    speed.shape = {rows, 2};
  };
  const auto strings_for_numbers = [](const fs::path& value) {
    const std::size_t rows = read_npy(value).rows();
    write_npy(value, make_npy_bytes(std::vector<std::string>(rows, "12.5"), {rows}));
  };
  const auto complex_times = [](const fs::path& t) {
    write_raw_npy(t, "{'descr': '<c16', 'fortran_order': False, 'shape': (2,), }", std::string(32, '\0'));
  };
  const auto empty_speed = [](const fs::path& segment) {
    write_npy(stream_file(segment, "CAN/speed", "t"), make_npy_float64({}, {0}));
    write_npy(stream_file(segment, "CAN/speed", "value"), make_npy_float64({}, {0, 1}));
  };
  const auto an_hour_later = [](NpyArray& times) {
    for (double& value : times.values) value += 3600.0;
  };
  const auto no_accelerometer = [](const fs::path& segment) {
    fs::remove_all(segment / "processed_log/IMU/accelerometer");
  };
  const auto removed = [](const fs::path& file) { fs::remove(file); };
  const auto text = [](const fs::path& file) { std::ofstream(file) << "lat,lon\n1,2\n"; };
  const std::string accelerometer_folder = std::string(kSegmentInCase) + "/processed_log/IMU/accelerometer";
  constexpr auto ingest_h5 = &GoodOutputs::ingest_h5;
  constexpr auto align_h5 = &GoodOutputs::align_h5;
  constexpr auto label_h5 = &GoodOutputs::label_h5;

  // clang-format off
  static const std::vector<BadInputRow> rows = {
    // .npy files: cut short, shapes that disagree, dtypes that are not numbers.
    {"TruncatedNpy", segment(in_stream(gnss, "value", truncated(0.5))), "ingest",
     {}, 3, {"truncated"}, segment_file(gnss, "value")},
    {"TimeAndValueLengthsMismatch", segment(in_stream("IMU/accelerometer", "t", edit_npy(shorter_by_7))),
     "ingest",
     {}, 3, {"6256 rows but", "6249 times"}, segment_file("IMU/accelerometer", "value")},
    {"WrongColumnCount", segment(in_stream("CAN/speed", "value", edit_npy(two_columns))), "ingest",
     {}, 3, {"expected 1 column(s)", "(4974, 2)"}, segment_file("CAN/speed", "value")},
    {"BytesDtypeInsteadOfNumbers", segment(in_stream("CAN/steering_angle", "value", strings_for_numbers)),
     "ingest",
     {}, 3, {"expected numbers", "|S4"}, segment_file("CAN/steering_angle", "value")},
    {"ComplexDtypeIsUnsupported", segment(in_stream("CAN/speed", "t", complex_times)), "ingest",
     {}, 3, {"<c16"}, segment_file("CAN/speed", "t")},
    // Values: NaN, infinity and coordinates outside the globe (6 values per fix).
    {"NaNLatitude", segment(in_stream(gnss, "value", set_value(10 * 6 + 0, nan))), "ingest",
     {}, 3, {"non-finite value nan at row 10, column 0"}, segment_file(gnss, "value")},
    {"InfiniteLongitude", segment(in_stream(gnss, "value", set_value(20 * 6 + 1, inf))), "ingest",
     {}, 3, {"non-finite value inf at row 20, column 1"}, segment_file(gnss, "value")},
    {"LatitudeOutOfRange", segment(in_stream(gnss, "value", set_value(3 * 6 + 0, 91.0))), "ingest",
     {}, 3, {"latitude/longitude out of range at row 3"}, segment_file(gnss, "value")},
    {"LongitudeOutOfRange", segment(in_stream(gnss, "value", set_value(5 * 6 + 1, -180.5))), "ingest",
     {}, 3, {"latitude/longitude out of range at row 5"}, segment_file(gnss, "value")},
    // Time: going back, standing still, and a GNSS log that never meets the CAN/IMU log (ingest
    // accepts each stream on its own, align has no fix to put on the CAN/IMU clock).
    {"DecreasingTimestamps", segment(in_stream("CAN/speed", "t", edit_npy([](NpyArray& times) {
       std::swap(times.values[100], times.values[101]); }))), "ingest",
     {}, 3, {"time not strictly increasing: row 101"}, segment_file("CAN/speed", "t")},
    {"DuplicateTimestamps", segment(in_stream("IMU/accelerometer", "t", edit_npy([](NpyArray& times) {
       times.values[41] = times.values[40]; }))), "ingest",
     {}, 3, {"time not strictly increasing: row 41"}, segment_file("IMU/accelerometer", "t")},
    {"DuplicateUtcTimestamps", segment(in_stream(gnss, "value", edit_npy([](NpyArray& fixes) {
       fixes.values[8 * 6 + 3] = fixes.values[7 * 6 + 3]; }))), "ingest",
     {}, 3, {"utc_timestamp (column 3) not strictly increasing: row 8"}, segment_file(gnss, "value")},
    {"NoOverlapBetweenGnssAndCanImu", segment(in_stream(gnss, "t", edit_npy(an_hour_later)), "ingest.h5"),
     "align",
     {}, 3, {"/segments/0", "no GNSS fix inside the CAN/IMU time span"}, case_file("ingest.h5")},
    // Streams: empty, missing, a file missing in a stream folder; optional means "may be absent",
    // not "may be broken".
    {"EmptyStream", segment(empty_speed), "ingest",
     {}, 3, {"empty stream"}, segment_file("CAN/speed", "value")},
    {"MissingRequiredStream", segment(no_accelerometer), "ingest",
     {}, 3, {"missing stream folder"}, case_file(accelerometer_folder)},
    {"MissingValueFile", segment(in_stream("CAN/steering_angle", "value", removed)), "ingest",
     {}, 3, {"cannot open"}, segment_file("CAN/steering_angle", "value")},
    {"BrokenOptionalStream", segment(in_stream("IMU/gyro", "value", truncated(0.3))), "ingest",
     {}, 3, {"truncated"}, segment_file("IMU/gyro", "value")},
    // CSV drives (ingest format = "csv"): the file, the row and the column, exit 3 and no output.
    {"CsvMissingColumn", written("csv drive", csv_drive([](auto& car, auto&) {
       set_csv_cell(car, 0, 4, "steering"); })), "ingest", manifest("csv_drive.toml"), 3,
     {"row 1: no column \"steer\""}, case_file("csv drive/car.csv")},
    {"CsvUnknownUnitInHeader", written("csv drive", csv_drive([](auto& car, auto&) {
       set_csv_cell(car, 0, 3, "Speed (kn)"); })), "ingest", manifest("csv_unknown_header_unit.toml"), 3,
     {"row 1, column \"Speed (kn)\"", "unknown unit \"kn\""}, case_file("csv drive/car.csv")},
    {"CsvTimeGoesBackwards", written("csv drive", csv_drive([](auto& car, auto&) {
       set_csv_cell(car, 299, 0, "1000.5"); })), "ingest", manifest("csv_drive.toml"), 3,
     {"row 300, column \"t\"", "time goes backwards"}, case_file("csv drive/car.csv")},
    {"CsvNotANumber", written("csv drive", csv_drive([](auto& car, auto&) {
       set_csv_cell(car, 199, 3, "fast"); })), "ingest", manifest("csv_drive.toml"), 3,
     {"row 200, column \"Speed (km/h)\"", "\"fast\" is not a finite number"}, case_file("csv drive/car.csv")},
    {"CsvPhoneTimeNotIso8601", written("csv drive", csv_drive([](auto&, auto& phone) {
       set_csv_cell(phone, 12, 0, "1970-01-01 00:16:41.100"); })), "ingest", manifest("csv_drive.toml"), 3,
     {"row 13, column \"time\"", "is not a time in the iso8601 format"}, case_file("csv drive/phone.csv")},
    {"CsvManifestUnknownUnit", written("csv drive", csv_drive([](auto&, auto&) {})), "ingest",
     manifest("csv_unknown_unit.toml"), 2,
     {"ingest.stream[1].speed.unit (line 21)", "unknown unit \"knots\""}, {}},
    {"CsvManifestMissingStream", written("csv drive", csv_drive([](auto&, auto&) {})), "ingest",
     manifest("csv_missing_stream.toml"), 2, {"ingest.stream", "of kind \"steering\", found 0"}, {}},
    // HDF5 inputs: cut short, not HDF5 at all, or the output of another stage.
    {"TruncatedHdf5", copy_of(align_h5, "align.h5", truncated(0.5)), "label",
     {}, 3, {"truncated or corrupted HDF5 file"}, case_file("align.h5")},
    {"TextFileGivenAsHdf5", written("align.h5", text), "label",
     {}, 3, {"not an HDF5 file"}, case_file("align.h5")},
    {"AlignFileWhereLabelFileBelongs", copy_of(align_h5, "label.h5"), "train",
     {}, 3, {"/samples/features", "missing"}, case_file("label.h5")},
    {"IngestFileWhereAlignFileBelongs", copy_of(ingest_h5, "align.h5"), "label",
     {}, 3, {"/segments/0/", "missing"}, case_file("align.h5")},
    {"LabelFileWhereIngestFileBelongs", copy_of(label_h5, "ingest.h5"), "align",
     {}, 3, {"/segments", "missing"}, case_file("ingest.h5")},
    // Manifests: the key and what is wrong with it.
    {"ManifestUnknownKey", good_output(align_h5), "label",
     manifest("label_unknown_key.toml"), 2, {"label.trian_fraction (line 4)", "unknown key"}, {}},
    {"ManifestWrongType", good_output(align_h5), "label",
     manifest("label_wrong_type.toml"), 2, {"label.train_fraction (line 3)", "expected a number"}, {}},
    {"ManifestOutOfRange", good_output(align_h5), "label",
     manifest("label_out_of_range.toml"), 2, {"label.train_fraction (line 3)", "1.5"}, {}},
    {"ManifestValueNotAllowed", good_output(align_h5), "label",
     manifest("label_unknown_value.toml"), 2, {"label.split (line 3)", "random"}, {}},
    {"ManifestAlignWrongType", good_output(ingest_h5), "align",
     manifest("align_wrong_type.toml"), 2, {"align.gap_factor (line 3)", "expected a number"}, {}},
    {"ManifestAlignOutOfRange", good_output(ingest_h5), "align",
     manifest("align_out_of_range.toml"), 2, {"align.gap_factor (line 3)", "-1"}, {}},
    {"ManifestIngestValueNotAllowed", segment(unchanged), "ingest",
     manifest("ingest_unknown_value.toml"), 2, {"ingest.on_bad_segment (line 3)", "ignore"}, {}},
    {"ManifestSyntaxError", good_output(align_h5), "label",
     manifest("syntax_error.toml"), 2, {"line 2"}, {}},
    {"ManifestTableIsAValue", segment(unchanged), "ingest",
     manifest("table_is_a_value.toml"), 2, {"ingest: expected a table [ingest], found an integer"}, {}},
    // Route files given to attack-inject through a scenario.
    {"RouteKmlUnclosed", good_output(align_h5), "attack-inject",
     route("unclosed_tags.kml"), 3, {"broken XML at byte offset"}, {}},
    {"RouteLatitudeOutOfRange", good_output(align_h5), "attack-inject",
     route("latitude_out_of_range.kml"), 3, {"route", "point 1", "out of range"}, {}},
    {"RouteOnePoint", good_output(align_h5), "attack-inject",
     route("one_point.gpx"), 3, {"route", "expected at least 2 points, got 1"}, {}},
    {"RouteCsvNaN", good_output(align_h5), "attack-inject",
     route("nan_latitude.csv"), 3, {"route", "out of range"}, {}},
    {"RouteCsvWithoutLatLon", good_output(align_h5), "attack-inject",
     route("no_lat_lon_columns.csv"), 3, {"header", "expected lat and lon columns"}, {}},
  };
  // clang-format on
  return rows;
}

/// The run of one row in `folder`: its input made and spoilt, its settings file, its stage.
inline StageRun make_bad_input_run(const BadInputRow& row, const fs::path& folder, const GoodOutputs& good) {
  fs::path manifest = row.settings.source();
  if (row.settings.kind == CaseSettings::Kind::kRoute) {
    manifest = folder / "attack.toml";
    std::ofstream(manifest) << "[[attack-inject.scenario]]\nname = \"bad_route\"\ntype = \"route\"\n"
                            << "route = \"" << row.settings.source().string()
                            << "\"\nroute_mode = \"naive\"\n";
  }
  const CaseInput& input = row.input;
  if (input.start == CaseInput::Start::kRealSegment) {
    input.spoil(segment_copy(folder));
    const fs::path ingest_manifest = row.stage == "ingest" ? manifest : fs::path{};
    const StageRun ingest = stage_run("ingest", folder / "data root", folder, ingest_manifest);
    if (row.stage == "ingest") return ingest;
    if (run_tool(ingest.tool, ingest.arguments).exit_code != 0) return ingest;  // fails the case
    fs::rename(ingest.output, folder / input.name);
    fs::remove(ingest.output.string() + ".sha256");  // its content record stays where it was written
    return stage_run(row.stage, folder / input.name, folder, manifest);
  }
  if (input.name.empty()) return stage_run(row.stage, good.*input.good, folder, manifest);
  if (input.start == CaseInput::Start::kGoodOutput) fs::copy_file(good.*input.good, folder / input.name);
  input.spoil(folder / input.name);
  return stage_run(row.stage, folder / input.name, folder, manifest);
}

/// The corpus: one case per row of bad_input_rows().
inline std::vector<BadInputCase> bad_input_cases() {
  std::vector<BadInputCase> cases;
  for (const BadInputRow& row : bad_input_rows()) {
    std::vector<std::string> words = row.words;
    words.insert(words.begin(), "{file}");
    PathOfFolder file_of = row.file_of;
    if (!file_of) file_of = [settings = row.settings.source()](const fs::path&) { return settings; };
    const auto make = [&row](const fs::path& folder, const GoodOutputs& good) {
      return make_bad_input_run(row, folder, good);
    };
    cases.push_back({row.name, make, row.exit_code, words, file_of});
  }
  return cases;
}

}  // namespace gnssguard::testing
