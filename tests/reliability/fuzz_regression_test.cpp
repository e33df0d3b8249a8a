// Regression tests for what the fuzzers (tests/fuzz/) found, each with the input that triggered it.
#include <gtest/gtest.h>
#include <hdf5.h>

#include "align/align.hpp"
#include "core/error.hpp"
#include "core/manifest.hpp"
#include "core/provenance.hpp"
#include "experiment/stage_settings_check.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"
#include "support/test_support.hpp"

namespace gnssguard::testing {
namespace {

long open_file_objects() {
  return static_cast<long>(
      H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE | H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_ATTR));
}

// fuzz_hdf5_schema, first run on its seeds: every attribute Hdf5Reader opened stayed open (the C++
// wrapper took its own reference of the id), so the file stayed open after the reader was gone and
// the next H5Fcreate of the same path failed. Any file with a provenance attribute triggers it.
TEST(FuzzRegression, ReadingAttributesLeavesNoHdf5ObjectOpen) {
  ScratchDir dir("fuzz regression");
  {
    Hdf5Writer writer(dir / "provenance.h5");
    write_provenance(writer, make_provenance("label", "[label]\n", 1, {{"align.h5", "0"}}));
    writer.set_attribute("/", "samples", std::int64_t{3});
    writer.set_attribute("/", "threshold", 1.5);
    writer.commit();
  }
  const long before = open_file_objects();
  {
    const Hdf5Reader reader(dir / "provenance.h5");
    EXPECT_EQ(reader.string_attribute("/", "stage"), "label");
    EXPECT_EQ(reader.integer_attribute("/", "samples"), 3);
    EXPECT_EQ(reader.number_attribute("/", "threshold"), 1.5);
    EXPECT_EQ(reader.strings_attribute("/", "input_paths").size(), 1u);
    EXPECT_EQ(read_provenance(dir / "provenance.h5").stage, "label");
  }
  EXPECT_EQ(open_file_objects(), before);
  // The same path can be written again right away (it could not while the old file was held open).
  Hdf5Writer again(dir / "provenance.h5");
  again.commit();
}

// fuzz_hdf5_schema, second run: an align.h5 whose /segments is a dataset, not a group. members()
// let H5::FileIException escape (no file named, "HDF5: openGroup" at best), which in the fuzzer
// was an uncaught exception; now a DataError naming the file and the path.
TEST(FuzzRegression, GroupThatIsADatasetIsADataErrorNamingFileAndPath) {
  ScratchDir dir("fuzz regression");
  {
    Hdf5Writer writer(dir / "align.h5");
    const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(3, 0.0, 2.0);
    writer.write("/segments", times, {"s", {}, ""});
    writer.commit();
  }
  try {
    read_aligned_file(dir / "align.h5");
    ADD_FAILURE() << "no error";
  } catch (const DataError& error) {
    EXPECT_EQ(std::string(error.what()),
              (dir / "align.h5").string() + ": /segments: expected a group, found a dataset");
  }
}

// fuzz_hdf5_schema, third run: a provenance file whose "stage" attribute is a list of two strings.
// string_attribute read it into one std::string: HDF5 wrote two string pointers into the space of
// one (LeakSanitizer saw the second string leak). number_attribute and integer_attribute had the
// same overrun with numeric lists. A list where one value belongs is now a DataError.
TEST(FuzzRegression, AttributeListWhereOneValueBelongsIsADataError) {
  ScratchDir dir("fuzz regression");
  {
    Hdf5Writer writer(dir / "label.h5");
    writer.set_attribute("/", "stage", std::vector<std::string>{"label", "align"});
    writer.create_group("/summary");
    writer.set_attribute("/summary", "samples", std::vector<std::string>{"1", "2", "3"});
    writer.commit();
  }
  const Hdf5Reader reader(dir / "label.h5");
  try {
    reader.string_attribute("/", "stage");
    ADD_FAILURE() << "no error";
  } catch (const DataError& error) {
    EXPECT_EQ(std::string(error.what()),
              (dir / "label.h5").string() + ": /: attribute 'stage' holds 2 values, expected one");
  }
  EXPECT_THROW(read_provenance(dir / "label.h5"), DataError);
  EXPECT_THROW(reader.integer_attribute("/summary", "samples"), DataError);
}

// fuzz_hdf5_schema, the CI pass of 18 December 2026: an ingest.h5 whose stream "value" is a 2-D
// dataset of another type class. read_matrix, unlike read_vector, did not check the class, and the
// library's H5::DataSetIException from the read escaped (std::terminate in the fuzzer). Now the
// class is checked, and any error of the library's on a read is a DataError naming file and dataset.
TEST(FuzzRegression, TwoDimensionalStringsReadAsAMatrixAreADataErrorNamingFileAndDataset) {
  ScratchDir dir("fuzz regression");
  const std::string path = (dir / "strings.h5").string();
  {
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t shape[2] = {2, 3};
    const hid_t space = H5Screate_simple(2, shape, nullptr);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 4);
    const hid_t dataset = H5Dcreate2(file, "/value", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char text[6][4] = {"1.5", "2.5", "3.5", "4.5", "5.5", "6.5"};
    H5Dwrite(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text);
    H5Dclose(dataset);
    H5Tclose(type);
    H5Sclose(space);
    H5Fclose(file);
  }
  const Hdf5Reader reader(dir / "strings.h5");
  try {
    reader.read_matrix("/value");
    ADD_FAILURE() << "no error";
  } catch (const DataError& error) {
    EXPECT_EQ(std::string(error.what()), path + ": /value: expected 64-bit floats, found strings");
  }
}

// fuzz_manifest, the CI pass: `rate_degps = 9223372036854775807` in an attack scenario. toml++ gives
// no double for an integer a double cannot hold exactly, and ManifestSection::number took .value()
// of the empty optional: std::bad_optional_access, exit 1, no key named. Now the range check names it.
TEST(FuzzRegression, IntegerBeyondDoublePrecisionIsOutOfRangeNamingTheKey) {
  const Manifest manifest = Manifest::parse(
      "[label]\ntrain_fraction = 9223372036854775807\n"
      "values = [0.5, 9007199254740993]\n",
      "huge.toml");
  ManifestSection label = manifest.section("label");
  try {
    label.number("train_fraction", 0.6, 0.0, 1.0);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(
        std::string(error.what())
            .rfind("huge.toml: label.train_fraction (line 2): 9.223372036854776e+18 is outside [0, 1]", 0),
        0u)
        << error.what();
  }
  EXPECT_THROW(label.numbers("values", {}, 0.0, 1.0), ConfigError);
  EXPECT_EQ(label.numbers("values", {}, 0.0, 1e20).back(), 9007199254740992.0);  // the nearest double
}

// fuzz_manifest, once it resolved every stage's settings: an algorithm name NLopt does not know
// came back from nlopt_algorithm_from_string as -1, held in an nlopt_algorithm (UBSan: "not a
// valid value for type"). It must be a ConfigError naming the key, without that value ever made.
TEST(FuzzRegression, SearchAlgorithmNloptDoesNotKnowIsAConfigErrorNamingTheKey) {
  const Manifest manifest = Manifest::parse(
      "[train.search]\nalgorithm = \"MN_SBPLX\"\nlog10_learning_rate = [-3.0, -1.0]\n", "fuzz.toml");
  try {
    check_stage_settings(manifest, "train", 1);
    FAIL() << "MN_SBPLX was taken as an algorithm";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("search.algorithm: unknown algorithm \"MN_SBPLX\""),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace gnssguard::testing
