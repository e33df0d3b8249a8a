// Writing gnssguard's HDF5 outputs: datasets with units and column names, written at the output's
// partial name (io/atomic_output.hpp) and renamed into place by commit(), so an interrupted stage
// never leaves a finished-looking file.
#pragma once

#include <H5Cpp.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "io/atomic_output.hpp"

namespace gnssguard {

/// Attributes of one dataset: `units` (always written, "1" for dimensionless), optional column names.
struct DatasetAttributes {
  std::string units = "1";
  std::vector<std::string> column_names;  ///< one per column of a 2-D dataset
  std::string description;
};

class Hdf5Writer {
 public:
  /// Creates the partial file of `final_path` (and its folder); nothing appears at final_path until
  /// commit(). The partial files of killed writers of the same output are removed.
  explicit Hdf5Writer(std::filesystem::path final_path);
  ~Hdf5Writer();  ///< without commit(): removes the temporary file
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  /// Creates the group and its parents; existing groups are kept.
  void create_group(const std::string& path);

  void write(const std::string& path, const Eigen::VectorXd& values, const DatasetAttributes& attributes);
  /// Stored row-major as rows x cols, the natural layout for h5py and h5dump.
  void write(const std::string& path, const Eigen::MatrixXd& values, const DatasetAttributes& attributes);
  void write(const std::string& path, const std::vector<std::int64_t>& values,
             const DatasetAttributes& attributes);
  void write(const std::string& path, const std::vector<std::uint8_t>& values,
             const DatasetAttributes& attributes);
  void write(const std::string& path, const std::vector<std::string>& values,
             const DatasetAttributes& attributes);

  /// Attributes on a group or dataset ("/" for the root).
  void set_attribute(const std::string& object_path, const std::string& name, const std::string& value);
  void set_attribute(const std::string& object_path, const std::string& name,
                     const std::vector<std::string>& values);
  void set_attribute(const std::string& object_path, const std::string& name, double value);
  void set_attribute(const std::string& object_path, const std::string& name, std::int64_t value);

  /// Closes and reopens the temporary file. HDF5 keeps the metadata of every object written in its
  /// cache and free lists until the file is closed, so a writer of many segments calls this between
  /// segments to keep memory flat (evict-on-close bounds memory too, but makes writing quadratic).
  void release_cached_metadata();

  /// Closes the file and renames it to the final path (atomic on one file system).
  void commit();

  const std::filesystem::path& final_path() const { return partial_.output(); }

 private:
  H5::DataSet create_dataset(const std::string& path, const H5::DataType& type,
                             const std::vector<hsize_t>& dims);
  void write_dataset_attributes(H5::DataSet& dataset, const DatasetAttributes& attributes);
  void write_attribute(const std::string& object_path, const std::string& name, const H5::DataType& file_type,
                       const H5::DataSpace& space, const H5::DataType& memory_type, const void* data);

  PartialFile partial_;  ///< declared before file_: the file is closed before the partial is removed
  std::unique_ptr<H5::H5File> file_;
};

}  // namespace gnssguard
