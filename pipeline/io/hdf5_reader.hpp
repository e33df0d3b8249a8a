// Reading gnssguard's HDF5 files with errors that name the file, the dataset and what was expected.
#pragma once

#include <H5Cpp.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gnssguard {

class Hdf5Reader {
 public:
  /// Opens read-only; a missing file or one that is not HDF5 is a DataError naming it.
  explicit Hdf5Reader(std::filesystem::path path);

  /// Closes and reopens the file: HDF5's metadata cache grows with every object read until the
  /// file is closed, so a stage reading many segments calls this between them to keep memory flat.
  void release_cached_metadata();

  bool has(const std::string& path) const;
  /// Names of the members of a group, sorted as integers when they all are ("0","1","10").
  std::vector<std::string> members(const std::string& group_path) const;

  Eigen::VectorXd read_vector(const std::string& path, std::optional<Eigen::Index> expected_size = {}) const;
  /// A 2-D dataset; `expected_cols` is checked when given.
  Eigen::MatrixXd read_matrix(const std::string& path, std::optional<Eigen::Index> expected_cols = {}) const;
  std::vector<std::int64_t> read_int64(const std::string& path,
                                       std::optional<Eigen::Index> expected_size = {}) const;
  std::vector<std::uint8_t> read_uint8(const std::string& path,
                                       std::optional<Eigen::Index> expected_size = {}) const;
  std::vector<std::string> read_strings(const std::string& path) const;

  std::string string_attribute(const std::string& object_path, const std::string& name) const;
  std::optional<std::string> optional_string_attribute(const std::string& object_path,
                                                       const std::string& name) const;
  std::vector<std::string> strings_attribute(const std::string& object_path, const std::string& name) const;
  double number_attribute(const std::string& object_path, const std::string& name) const;
  std::int64_t integer_attribute(const std::string& object_path, const std::string& name) const;

  const std::filesystem::path& path() const { return path_; }

 private:
  H5::DataSet open_dataset(const std::string& path, int expected_rank) const;
  template <typename Integer>
  std::vector<Integer> read_integers(const std::string& path, const H5::PredType& memory_type,
                                     std::optional<Eigen::Index> expected_size) const;
  H5::Attribute open_attribute(const std::string& object_path, const std::string& name) const;
  void check_single_value(const H5::Attribute& attribute, const std::string& object_path,
                          const std::string& name) const;
  std::vector<hsize_t> dims(const H5::DataSet& dataset) const;

  std::filesystem::path path_;
  std::unique_ptr<H5::H5File> file_;
};

}  // namespace gnssguard
