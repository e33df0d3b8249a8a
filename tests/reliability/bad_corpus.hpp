// The bad-input corpus, generated at test time from the real comma2k19 segment (no copy of the
// data is committed): each case builds its inputs in its own folder and says which stage must
// reject them, with which exit code and which words in the one error line. Hand-written files
// (manifests, route files) come from tests/data/bad/.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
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

/// A copy of the real segment as a one-segment data root; returns the segment folder.
inline fs::path segment_copy(const fs::path& folder) {
  const fs::path segment = folder / "data root/b0c9d2329ad1606b|2018-08-02--08-34-47/40";
  copy_real_segment(segment);
  return segment;
}
inline fs::path stream_file(const fs::path& segment, const std::string& stream, const std::string& file) {
  return segment / "processed_log" / stream / file;
}
inline StageRun ingest_run(const fs::path& folder) {
  return {"gnssguard-ingest", {"--data", (folder / "data root").string(), "--out", (folder / "out/ingest.h5").string()},
          folder / "out/ingest.h5"};
}
inline StageRun stage_run(const std::string& stage, const fs::path& input, const fs::path& folder,
                          const fs::path& manifest = {}) {
  // The stage's one input role, as its registry row names it (--ingest for align, --align for label).
  const std::string role_option = input_role_option(stage_row(stage).inputs.front());
  StageRun run{"gnssguard-" + stage, {role_option, input.string(), "--out", (folder / "out" / (stage + ".h5")).string()},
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
  out << "\x93NUMPY" << '\x01' << '\x00' << static_cast<char>(header.size() & 0xff) << static_cast<char>(header.size() >> 8)
      << header << data;
}

inline void truncate_file(const fs::path& file, double keep_fraction) {
  fs::resize_file(file, static_cast<std::uintmax_t>(static_cast<double>(fs::file_size(file)) * keep_fraction));
}

inline std::vector<BadInputCase> bad_input_cases() {
  using Folder = const fs::path&;
  using Good = const GoodOutputs&;
  const auto gnss = [](Folder folder) { return stream_file(segment_copy(folder), "GNSS/live_gnss_ublox", "value"); };
  const auto gnss_path = [](Folder folder) { return stream_file(folder / "data root/b0c9d2329ad1606b|2018-08-02--08-34-47/40", "GNSS/live_gnss_ublox", "value"); };
  const auto stream_path = [](std::string stream, std::string file) {
    return [stream, file](Folder folder) {
      return stream_file(folder / "data root/b0c9d2329ad1606b|2018-08-02--08-34-47/40", stream, file);
    };
  };
  std::vector<BadInputCase> cases;

  // .npy files: cut short, shapes that disagree, dtypes that are not numbers.
  cases.push_back({"TruncatedNpy", [&](Folder folder, Good) { truncate_file(gnss(folder), 0.5); return ingest_run(folder); },
                   3, {"{file}", "truncated"}, gnss_path});
  cases.push_back({"TimeAndValueLengthsMismatch", [](Folder folder, Good) {
                     const fs::path t = stream_file(segment_copy(folder), "IMU/accelerometer", "t");
                     NpyArray times = read_npy(t);
                     times.values.resize(times.values.size() - 7);
                     times.shape = {times.values.size()};
                     write_npy(t, times);
                     return ingest_run(folder);
                   }, 3, {"{file}", "6256 rows but", "6249 times"}, stream_path("IMU/accelerometer", "value")});
  cases.push_back({"WrongColumnCount", [](Folder folder, Good) {
                     const fs::path value = stream_file(segment_copy(folder), "CAN/speed", "value");
                     NpyArray speed = read_npy(value);
                     const std::size_t rows = speed.rows();
                     speed.values.resize(rows * 2, 0.0);
                     speed.shape = {rows, 2};
                     write_npy(value, speed);
                     return ingest_run(folder);
                   }, 3, {"{file}", "expected 1 column(s)", "(4974, 2)"}, stream_path("CAN/speed", "value")});
  cases.push_back({"BytesDtypeInsteadOfNumbers", [](Folder folder, Good) {
                     const fs::path value = stream_file(segment_copy(folder), "CAN/steering_angle", "value");
                     const std::size_t rows = read_npy(value).rows();
                     write_npy(value, make_npy_bytes(std::vector<std::string>(rows, "12.5"), {rows}));
                     return ingest_run(folder);
                   }, 3, {"{file}", "expected numbers", "|S4"}, stream_path("CAN/steering_angle", "value")});
  cases.push_back({"ComplexDtypeIsUnsupported", [](Folder folder, Good) {
                     const fs::path t = stream_file(segment_copy(folder), "CAN/speed", "t");
                     write_raw_npy(t, "{'descr': '<c16', 'fortran_order': False, 'shape': (2,), }", std::string(32, '\0'));
                     return ingest_run(folder);
                   }, 3, {"{file}", "<c16"}, stream_path("CAN/speed", "t")});
  // Values: NaN, infinity and coordinates outside the globe.
  cases.push_back({"NaNLatitude", [&](Folder folder, Good) { set_npy_value(gnss(folder), 10 * 6 + 0, std::nan("")); return ingest_run(folder); },
                   3, {"{file}", "non-finite value nan at row 10, column 0"}, gnss_path});
  cases.push_back({"InfiniteLongitude", [&](Folder folder, Good) {
                     set_npy_value(gnss(folder), 20 * 6 + 1, std::numeric_limits<double>::infinity());
                     return ingest_run(folder);
                   }, 3, {"{file}", "non-finite value inf at row 20, column 1"}, gnss_path});
  cases.push_back({"LatitudeOutOfRange", [&](Folder folder, Good) { set_npy_value(gnss(folder), 3 * 6 + 0, 91.0); return ingest_run(folder); },
                   3, {"{file}", "latitude/longitude out of range at row 3"}, gnss_path});
  cases.push_back({"LongitudeOutOfRange", [&](Folder folder, Good) { set_npy_value(gnss(folder), 5 * 6 + 1, -180.5); return ingest_run(folder); },
                   3, {"{file}", "latitude/longitude out of range at row 5"}, gnss_path});
  // Time: going back, standing still, and a GNSS log that never meets the CAN/IMU log.
  cases.push_back({"DecreasingTimestamps", [](Folder folder, Good) {
                     const fs::path t = stream_file(segment_copy(folder), "CAN/speed", "t");
                     NpyArray times = read_npy(t);
                     std::swap(times.values[100], times.values[101]);
                     write_npy(t, times);
                     return ingest_run(folder);
                   }, 3, {"{file}", "time not strictly increasing: row 101"}, stream_path("CAN/speed", "t")});
  cases.push_back({"DuplicateTimestamps", [](Folder folder, Good) {
                     const fs::path t = stream_file(segment_copy(folder), "IMU/accelerometer", "t");
                     NpyArray times = read_npy(t);
                     times.values[41] = times.values[40];
                     write_npy(t, times);
                     return ingest_run(folder);
                   }, 3, {"{file}", "time not strictly increasing: row 41"}, stream_path("IMU/accelerometer", "t")});
  cases.push_back({"DuplicateUtcTimestamps", [&](Folder folder, Good) {
                     const fs::path value = gnss(folder);
                     NpyArray fixes = read_npy(value);
                     fixes.values[8 * 6 + 3] = fixes.values[7 * 6 + 3];
                     write_npy(value, fixes);
                     return ingest_run(folder);
                   }, 3, {"{file}", "utc_timestamp (column 3) not strictly increasing: row 8"}, gnss_path});
  cases.push_back({"NoOverlapBetweenGnssAndCanImu", [](Folder folder, Good) {
                     // The GNSS log starts an hour after the CAN/IMU logs end: ingest accepts each
                     // stream on its own, align has no fix to put on the CAN/IMU clock.
                     const fs::path t = stream_file(segment_copy(folder), "GNSS/live_gnss_ublox", "t");
                     NpyArray times = read_npy(t);
                     for (double& value : times.values) value += 3600.0;
                     write_npy(t, times);
                     const StageRun ingest = ingest_run(folder);
                     if (run_tool(ingest.tool, ingest.arguments).exit_code != 0) return ingest;  // fails the case
                     const fs::path moved = folder / "ingest.h5";
                     fs::rename(ingest.output, moved);
                     return stage_run("align", moved, folder);
                   }, 3, {"{file}", "/segments/0", "no GNSS fix inside the CAN/IMU time span"}, [](Folder folder) { return folder / "ingest.h5"; }});
  // Streams: empty, missing, or a file missing in a stream folder.
  cases.push_back({"EmptyStream", [](Folder folder, Good) {
                     const fs::path segment = segment_copy(folder);
                     write_npy(stream_file(segment, "CAN/speed", "t"), make_npy_float64({}, {0}));
                     write_npy(stream_file(segment, "CAN/speed", "value"), make_npy_float64({}, {0, 1}));
                     return ingest_run(folder);
                   }, 3, {"{file}", "empty stream"}, stream_path("CAN/speed", "value")});
  cases.push_back({"MissingRequiredStream", [](Folder folder, Good) {
                     fs::remove_all(segment_copy(folder) / "processed_log/IMU/accelerometer");
                     return ingest_run(folder);
                   }, 3, {"{file}", "missing stream folder"}, [](Folder folder) {
                     return folder / "data root/b0c9d2329ad1606b|2018-08-02--08-34-47/40/processed_log/IMU/accelerometer";
                   }});
  cases.push_back({"MissingValueFile", [](Folder folder, Good) {
                     fs::remove(stream_file(segment_copy(folder), "CAN/steering_angle", "value"));
                     return ingest_run(folder);
                   }, 3, {"{file}", "cannot open"}, stream_path("CAN/steering_angle", "value")});
  cases.push_back({"BrokenOptionalStream", [](Folder folder, Good) {
                     // Optional means "may be absent", not "may be broken".
                     truncate_file(stream_file(segment_copy(folder), "IMU/gyro", "value"), 0.3);
                     return ingest_run(folder);
                   }, 3, {"{file}", "truncated"}, stream_path("IMU/gyro", "value")});
  // HDF5 inputs: cut short, not HDF5 at all, or the output of another stage.
  cases.push_back({"TruncatedHdf5", [](Folder folder, Good good) {
                     fs::copy_file(good.align_h5, folder / "align.h5");
                     truncate_file(folder / "align.h5", 0.5);
                     return stage_run("label", folder / "align.h5", folder);
                   }, 3, {"{file}", "truncated or corrupted HDF5 file"}, [](Folder folder) { return folder / "align.h5"; }});
  cases.push_back({"TextFileGivenAsHdf5", [](Folder folder, Good) {
                     std::ofstream(folder / "align.h5") << "lat,lon\n1,2\n";
                     return stage_run("label", folder / "align.h5", folder);
                   }, 3, {"{file}", "not an HDF5 file"}, [](Folder folder) { return folder / "align.h5"; }});
  cases.push_back({"AlignFileWhereLabelFileBelongs", [](Folder folder, Good good) {
                     fs::copy_file(good.align_h5, folder / "label.h5");
                     return stage_run("train", folder / "label.h5", folder);
                   }, 3, {"{file}", "/samples/features", "missing"}, [](Folder folder) { return folder / "label.h5"; }});
  cases.push_back({"IngestFileWhereAlignFileBelongs", [](Folder folder, Good good) {
                     fs::copy_file(good.ingest_h5, folder / "align.h5");
                     return stage_run("label", folder / "align.h5", folder);
                   }, 3, {"{file}", "/segments/0/", "missing"}, [](Folder folder) { return folder / "align.h5"; }});
  cases.push_back({"LabelFileWhereIngestFileBelongs", [](Folder folder, Good good) {
                     fs::copy_file(good.label_h5, folder / "ingest.h5");
                     return stage_run("align", folder / "ingest.h5", folder);
                   }, 3, {"{file}", "/segments", "missing"}, [](Folder folder) { return folder / "ingest.h5"; }});

  // Manifests (tests/data/bad/manifests): the key and what is wrong with it.
  const auto manifest_case = [&](std::string name, std::string stage, std::string file, std::vector<std::string> words) {
    const fs::path manifest = source_file("tests/data/bad/manifests/" + file);
    words.insert(words.begin(), "{file}");
    cases.push_back({std::move(name), [stage, manifest](Folder folder, Good good) {
                       const fs::path input = stage == "ingest" ? folder / "data root" : stage == "align" ? good.ingest_h5 : good.align_h5;
                       if (stage == "ingest") segment_copy(folder);
                       return stage_run(stage, input, folder, manifest);
                     }, 2, words, [manifest](Folder) { return manifest; }});
  };
  manifest_case("ManifestUnknownKey", "label", "label_unknown_key.toml", {"label.trian_fraction (line 4)", "unknown key"});
  manifest_case("ManifestWrongType", "label", "label_wrong_type.toml", {"label.train_fraction (line 3)", "expected a number"});
  manifest_case("ManifestOutOfRange", "label", "label_out_of_range.toml", {"label.train_fraction (line 3)", "1.5"});
  manifest_case("ManifestValueNotAllowed", "label", "label_unknown_value.toml", {"label.split (line 3)", "random"});
  manifest_case("ManifestAlignWrongType", "align", "align_wrong_type.toml", {"align.gap_factor (line 3)", "expected a number"});
  manifest_case("ManifestAlignOutOfRange", "align", "align_out_of_range.toml", {"align.gap_factor (line 3)", "-1"});
  manifest_case("ManifestIngestValueNotAllowed", "ingest", "ingest_unknown_value.toml", {"ingest.on_bad_segment (line 3)", "ignore"});
  manifest_case("ManifestSyntaxError", "label", "syntax_error.toml", {"line 2"});
  manifest_case("ManifestTableIsAValue", "ingest", "table_is_a_value.toml", {"ingest: expected a table [ingest], found an integer"});

  // Route files (tests/data/bad/routes) given to attack-inject through a scenario.
  const auto route_case = [&](std::string name, std::string file, std::vector<std::string> words) {
    const fs::path route = source_file("tests/data/bad/routes/" + file);
    words.insert(words.begin(), "{file}");
    cases.push_back({std::move(name), [route](Folder folder, Good good) {
                       const fs::path manifest = folder / "attack.toml";
                       std::ofstream(manifest) << "[[attack-inject.scenario]]\nname = \"bad_route\"\ntype = \"route\"\n"
                                               << "route = \"" << route.string() << "\"\nroute_mode = \"naive\"\n";
                       return stage_run("attack-inject", good.align_h5, folder, manifest);
                     }, 3, words, [route](Folder) { return route; }});
  };
  route_case("RouteKmlUnclosed", "unclosed_tags.kml", {"broken XML at byte offset"});
  route_case("RouteLatitudeOutOfRange", "latitude_out_of_range.kml", {"route", "point 1", "out of range"});
  route_case("RouteOnePoint", "one_point.gpx", {"route", "expected at least 2 points, got 1"});
  route_case("RouteCsvNaN", "nan_latitude.csv", {"route", "out of range"});
  route_case("RouteCsvWithoutLatLon", "no_lat_lon_columns.csv", {"header", "expected lat and lon columns"});
  return cases;
}

}  // namespace gnssguard::testing
