// Regression tests for what the fuzzers (fuzz/) found, each with the input that triggered it.
#include <gtest/gtest.h>

#include <hdf5.h>

#include "core/provenance.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "support/test_support.hpp"

namespace gnssguard::testing {
namespace {

long open_file_objects() {
  return static_cast<long>(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE | H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_ATTR));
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

}  // namespace
}  // namespace gnssguard::testing
