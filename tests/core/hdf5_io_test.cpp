// HDF5 writing and reading: round trips with units, atomic commit, and errors naming file and dataset.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "core/error.hpp"
#include "core/provenance.hpp"
#include "io/hdf5_reader.hpp"
#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

TEST(Hdf5Writer, RoundTripsVectorsMatricesAndAttributes) {
  testing::ScratchDir dir("hdf5");
  const auto path = dir / "x.h5";
  Eigen::VectorXd speed(3);
  speed << 1.0, 2.5, -3.0;
  Eigen::MatrixXd table(2, 3);
  table << 1, 2, 3, 4, 5, 6;
  {
    Hdf5Writer writer(path);
    writer.write("/a/speed_mps", speed, {"m/s", {}, ""});
    writer.write("/a/table", table, {"m", {"x_m", "y_m", "z_m"}, ""});
    writer.write("/a/flags", std::vector<std::uint8_t>{0, 1}, {"1", {}, ""});
    writer.set_attribute("/a", "source", std::string("seg|1"));
    writer.commit();
  }
  const Hdf5Reader reader(path);
  EXPECT_EQ(reader.read_vector("/a/speed_mps"), speed);
  EXPECT_EQ(reader.read_matrix("/a/table"), table);
  EXPECT_EQ(reader.string_attribute("/a/speed_mps", "units"), "m/s");
  EXPECT_EQ(reader.strings_attribute("/a/table", "names"), (std::vector<std::string>{"x_m", "y_m", "z_m"}));
  EXPECT_EQ(reader.string_attribute("/a", "source"), "seg|1");
  EXPECT_EQ(reader.read_uint8("/a/flags"), (std::vector<std::uint8_t>{0, 1}));
}

// An attribute id left open keeps its file (and all its cached metadata) alive: ingest's memory
// grew by about 0.5 MB per segment until writer and reader closed every attribute they opened.
TEST(Hdf5Writer, LeavesNoAttributeOrFileOpenAfterCommit) {
  testing::ScratchDir dir("hdf5");
  {
    Hdf5Writer writer(dir / "x.h5");
    writer.create_group("/segments/0");
    writer.set_attribute("/segments/0", "source", std::string("seg|1"));
    writer.set_attribute("/segments/0", "names", std::vector<std::string>{"a", "b"});
    writer.set_attribute("/segments/0", "fixes", std::int64_t{3});
    writer.set_attribute("/", "gamma_m", 1.5);
    writer.commit();
  }
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ATTR), 0);
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE), 0);
}

TEST(Hdf5Reader, ClosesEveryAttributeItReads) {
  testing::ScratchDir dir("hdf5");
  {
    Hdf5Writer writer(dir / "x.h5");
    writer.write("/a/speed_mps", Eigen::MatrixXd(Eigen::MatrixXd::Ones(2, 1)), {"m/s", {"v"}, ""});
    writer.set_attribute("/a", "source", std::string("seg|1"));
    writer.set_attribute("/a", "fixes", std::int64_t{3});
    writer.commit();
  }
  Hdf5Reader reader(dir / "x.h5");
  EXPECT_EQ(reader.string_attribute("/a", "source"), "seg|1");
  EXPECT_EQ(reader.integer_attribute("/a", "fixes"), 3);
  EXPECT_EQ(reader.number_attribute("/a", "fixes"), 3.0);
  EXPECT_EQ(reader.strings_attribute("/a/speed_mps", "names"), std::vector<std::string>{"v"});
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ATTR), 0);
  reader.release_cached_metadata();
  EXPECT_EQ(reader.string_attribute("/a", "source"), "seg|1");  // still readable after reopening
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE), 1);
}

// pid 2^30 cannot exist (Linux pid_max is at most 2^22); a live writer holds its partial open.
TEST(Hdf5Writer, RemovesTemporariesOfKilledWritersAndKeepsLiveOnes) {
  testing::ScratchDir dir("hdf5");
  const auto abandoned = dir / "x.h5.partial-1073741824";
  const testing::LivePartialWriter live_writer(dir / "x.h5", false);
  const auto live = live_writer.partial();
  const auto other_output = dir / "y.h5.partial-1073741824";
  for (const auto& path : {abandoned, live, other_output}) std::ofstream(path) << "half a file";
  {
    Hdf5Writer writer(dir / "x.h5");
    writer.write("/v", Eigen::VectorXd(Eigen::VectorXd::Zero(1)), {"1", {}, ""});
    writer.commit();
  }
  EXPECT_FALSE(std::filesystem::exists(abandoned));
  EXPECT_TRUE(std::filesystem::exists(live));
  EXPECT_TRUE(std::filesystem::exists(other_output));  // another output's: not this writer's to judge
  EXPECT_TRUE(std::filesystem::exists(dir / "x.h5"));
}

TEST(Hdf5Writer, NothingAppearsUntilCommitAndAbandonedWritesLeaveNoFile) {
  testing::ScratchDir dir("hdf5");
  const auto path = dir / "out.h5";
  {
    Hdf5Writer writer(path);
    writer.write("/v", Eigen::VectorXd(Eigen::VectorXd::Ones(4)), {"m", {}, ""});
    EXPECT_FALSE(std::filesystem::exists(path));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(Hdf5Reader, MissingDatasetNamesFileAndPath) {
  testing::ScratchDir dir("hdf5");
  const auto path = dir / "x.h5";
  {
    Hdf5Writer writer(path);
    writer.write("/samples/features", Eigen::MatrixXd(Eigen::MatrixXd::Zero(2, 3)),
                 {"1", {"a", "b", "c"}, ""});
    writer.commit();
  }
  const Hdf5Reader reader(path);
  try {
    reader.read_vector("/samples/target_step_m");
    FAIL() << "no error";
  } catch (const DataError& error) {
    EXPECT_EQ(std::string(error.what()), path.string() + ": /samples/target_step_m: missing dataset");
  }
  try {
    reader.read_matrix("/samples/features", 4);
    FAIL() << "no error";
  } catch (const DataError& error) {
    EXPECT_EQ(std::string(error.what()),
              path.string() + ": /samples/features: expected 4 columns, found shape (2, 3)");
  }
}

TEST(Hdf5Reader, NonHdf5FileIsADataError) {
  testing::ScratchDir dir("hdf5");
  const auto path = dir / "notes.h5";
  std::ofstream(path) << "not hdf5";
  try {
    Hdf5Reader reader(path);
    FAIL() << "no error";
  } catch (const DataError& error) {
    EXPECT_EQ(std::string(error.what()), path.string() + ": not an HDF5 file (bad signature or truncated)");
  }
}

TEST(Provenance, RoundTripsAndIgnoresCreationTime) {
  testing::ScratchDir dir("hdf5");
  const auto path = dir / "p.h5";
  Provenance written = make_provenance("align", "[align]\nlatency_s = 0.0\n", 7, {{"in.h5", "abc"}});
  {
    Hdf5Writer writer(path);
    write_provenance(writer, written);
    writer.commit();
  }
  Provenance read = read_provenance(path);
  EXPECT_TRUE(read.same_origin(written));
  read.created_utc = "1999-01-01T00:00:00Z";
  EXPECT_TRUE(read.same_origin(written));
  read.inputs[0].sha256 = "def";
  EXPECT_FALSE(read.same_origin(written));
}

TEST(Sha256, MatchesKnownDigest) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace gnssguard
