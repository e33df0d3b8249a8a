// Files that open but hold the wrong thing (issue 21, cases 5 and 7) and inputs that are not files
// (case 8): the stage that reads one exits 3 with one line naming the file and the dataset, at read
// time, instead of going on with wrong numbers or blaming a setting. And the sweep of abandoned
// partial outputs (case 8): a partial no writer holds goes, whatever its name; a live writer's stays.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "bad_values_corpus.hpp"
#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"

namespace gnssguard::testing {
namespace {

/// Rewrites dataset `path` of `file` with `file_type` (its values converted by HDF5).
void store_as(const fs::path& file, const std::string& path, hid_t file_type) {
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t dataset = H5Dopen2(h5, path.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(dataset);
  std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(dataset);
  H5Ldelete(h5, path.c_str(), H5P_DEFAULT);
  const hid_t stored = H5Dcreate2(h5, path.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(stored, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(stored);
  H5Sclose(space);
  H5Fclose(h5);
}

/// Edits the values of dataset `path` of `file` in place (read and written back as doubles).
void edit_values(const fs::path& file, const std::string& path,
                 const std::function<void(std::vector<double>&)>& edit) {
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t dataset = H5Dopen2(h5, path.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(dataset);
  std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  edit(values);
  H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  H5Dclose(dataset);
  H5Fclose(h5);
}

std::vector<double> read_values(const fs::path& file, const std::string& path) {
  const Eigen::VectorXd values = Hdf5Reader(file).read_vector(path);
  return std::vector<double>(values.data(), values.data() + values.size());
}

class ReadableButWrong : public GoodRunSuite<ReadableButWrong> {
 public:
  static std::string scratch_label() { return "readable but wrong"; }
  static std::vector<std::string> good_run_stages() { return {"ingest", "align", "label", "train"}; }

 protected:
  /// A copy of the good run's `name` in a case folder, for `spoil` to edit.
  fs::path spoilt_copy(const std::string& name, const std::function<void(const fs::path&)>& spoil) {
    const fs::path folder =
        scratch_->path() / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(folder / "out");
    fs::copy_file(good_.file(name), folder / name);
    spoil(folder / name);
    return folder / name;
  }

  /// Runs `stage` on the good outputs with `input` in place of the good one of the same name, and
  /// checks exit 3, one line naming `input`, and each of `words`, and no output.
  void expect_refused(const std::string& stage, const fs::path& input,
                      const std::vector<std::string>& words) {
    BadValueRun run = bad_value_run(stage, good_, manifest_, input.parent_path() / "out");
    for (std::string& argument : run.arguments) {
      if (argument == good_.file(input.filename().string()).string()) argument = input.string();
    }
    const CommandResult result = run_tool(run.tool, run.arguments);
    EXPECT_EQ(result.exit_code, 3) << result.output;
    const std::vector<std::string> lines = non_empty_lines(result.output);
    ASSERT_EQ(lines.size(), 1u) << result.output;
    EXPECT_EQ(lines[0].rfind(run.tool + ": error: " + input.string() + ": ", 0), 0u) << lines[0];
    for (const std::string& word : words) {
      EXPECT_NE(lines[0].find(word), std::string::npos) << "missing '" << word << "' in: " << lines[0];
    }
    EXPECT_FALSE(fs::exists(run.output));
  }
};

// Before: label took the truncated latitudes and made targets up to 2 m off, exit 0.
TEST_F(ReadableButWrong, LatitudeStoredAsInt8IsRefusedNamingAlignFileAndDataset) {
  const fs::path align = spoilt_copy(
      "align.h5", [](const fs::path& file) { store_as(file, "/segments/0/lat_deg", H5T_STD_I8LE); });
  expect_refused("label", align,
                 {"/segments/0/lat_deg", "expected 64-bit floats, found 8-bit signed integers"});
}

TEST_F(ReadableButWrong, LatitudeStoredAsFloat32IsRefusedNamingAlignFileAndDataset) {
  const fs::path align = spoilt_copy(
      "align.h5", [](const fs::path& file) { store_as(file, "/segments/0/lat_deg", H5T_IEEE_F32LE); });
  expect_refused("label", align, {"/segments/0/lat_deg", "expected 64-bit floats, found 32-bit floats"});
}

// Before: every feature scaled to 0, evaluate exit 0 with a test MAE of 0.39 m.
TEST_F(ReadableButWrong, NormalisationMaxEqualToMinIsRefusedNamingModelFileAndDataset) {
  const fs::path model = spoilt_copy("model.h5", [](const fs::path& file) {
    const std::vector<double> min = read_values(file, "/normalization/min");
    edit_values(file, "/normalization/max", [&](std::vector<double>& max) { max = min; });
  });
  expect_refused("evaluate", model, {"/normalization/max", "is not above min"});
}

// Before: exit 2 blaming train.window, a setting that was fine.
TEST_F(ReadableButWrong, SplitValueSevenIsRefusedNamingLabelFileAndSplitDataset) {
  const fs::path label = spoilt_copy("label.h5", [](const fs::path& file) {
    edit_values(file, "/samples/split", [](std::vector<double>& split) { split.assign(split.size(), 7.0); });
  });
  expect_refused("train", label, {"/samples/split", "row 0 holds 7, not a split"});
}

// Before: "train.targets: value 10 is not finite", no file named.
TEST_F(ReadableButWrong, NaNTargetIsRefusedNamingLabelFileAndTargetsDataset) {
  const fs::path label = spoilt_copy("label.h5", [](const fs::path& file) {
    edit_values(file, "/samples/target_step_m",
                [](std::vector<double>& target) { target[10] = std::nan(""); });
  });
  expect_refused("train", label, {"/samples/target_step_m", "row 10 is not finite"});
}

// Before: "no finite prediction error to measure", no file named.
TEST_F(ReadableButWrong, NaNWeightIsRefusedNamingModelFileAndParametersDataset) {
  const fs::path model = spoilt_copy("model.h5", [](const fs::path& file) {
    edit_values(file, "/model/parameters", [](std::vector<double>& weights) { weights[3] = std::nan(""); });
  });
  expect_refused("evaluate", model, {"/model/parameters", "parameter 3 is not finite"});
}

// Before: label read /dev/zero for ever (fingerprinting it). `timeout` ends a hang as exit 124.
TEST_F(ReadableButWrong, DeviceGivenAsInputIsRefusedAtOnceNamingIt) {
  const fs::path out = scratch_->path() / "device input";
  const CommandResult result =
      run_command("timeout", {"20", (fs::path(GNSSGUARD_BIN_DIR) / "gnssguard-label").string(), "--align",
                              "/dev/zero", "--out", (out / "label.h5").string()});
  EXPECT_EQ(result.exit_code, 3) << result.output;
  const std::vector<std::string> lines = non_empty_lines(result.output);
  ASSERT_EQ(lines.size(), 1u) << result.output;
  EXPECT_EQ(lines[0],
            "gnssguard-label: error: /dev/zero: cannot open align.h5 (--align): not a regular file "
            "or folder (a device or pipe)");
  EXPECT_FALSE(fs::exists(out / "label.h5"));
}

TEST(Hdf5Reader, RefusesAPipeOrDeviceAtOnceNamingIt) {
  ScratchDir dir("reader input");
  const fs::path fifo = dir / "align.h5";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const fs::path& path : {fifo, fs::path("/dev/zero"), dir.path()}) {
    try {
      Hdf5Reader reader(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const DataError& error) {
      EXPECT_EQ(error.file(), path.string());
      EXPECT_EQ(error.reason(), "cannot open: not a regular file (a folder, device or pipe)");
    }
  }
}

// Before: a suffix that is not a number, or the pid of a live process that is not the writer (pid 1,
// the test's parent), kept the partial for ever.
TEST(StalePartials, AnyPartialNoWriterHoldsIsRemovedAndALiveWritersIsKept) {
  ScratchDir dir("stale partials");
  const fs::path output = dir / "label.h5";
  const LivePartialWriter live(output, false);
  const std::vector<fs::path> stale = {output.string() + ".partial-abc", output.string() + ".partial-1",
                                       output.string() + ".partial-" + std::to_string(getppid()),
                                       output.string() + ".partial-"};
  for (const fs::path& path : stale) std::ofstream(path) << "half a file";
  const fs::path other_output = dir / "labels.h5.partial-abc";
  std::ofstream(other_output) << "another output's";
  {
    Hdf5Writer writer(output);
    writer.write("/v", Eigen::VectorXd(Eigen::VectorXd::Zero(1)), {"1", {}, ""});
    writer.commit();
  }
  for (const fs::path& path : stale) EXPECT_FALSE(fs::exists(path)) << path;
  EXPECT_TRUE(fs::exists(live.partial()));
  EXPECT_TRUE(fs::exists(other_output));
  EXPECT_TRUE(fs::exists(output));
}

TEST(StalePartials, PartialFoldersNoWriterHoldsAreRemovedAndALiveWritersIsKept) {
  ScratchDir dir("stale partials");
  const fs::path output = dir / "report";
  const LivePartialWriter live(output, true);
  const std::vector<fs::path> stale = {output.string() + ".partial-abc", output.string() + ".partial-1"};
  for (const fs::path& path : stale) fs::create_directories(path / "figures");
  {
    PartialFolder partial(output);
    partial.commit();
  }
  for (const fs::path& path : stale) EXPECT_FALSE(fs::exists(path)) << path;
  EXPECT_TRUE(fs::is_directory(live.partial()));
  EXPECT_TRUE(fs::is_directory(output));
}

}  // namespace
}  // namespace gnssguard::testing
