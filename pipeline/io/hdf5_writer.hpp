// Writing gnssguard's HDF5 outputs: datasets with units and column names, written under a temporary
// name and renamed into place by commit(), so an interrupted stage never leaves a finished-looking file.
#pragma once

#include <Eigen/Core>
#include <H5Cpp.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace gnssguard {

/// Attributes of one dataset: `units` (always written, "1" for dimensionless), optional column names.
struct DatasetAttributes {
  std::string units = "1";
  std::vector<std::string> column_names;  ///< one per column of a 2-D dataset
  std::string description;
};

class Hdf5Writer {
 public:
  /// Creates `<final_path>.partial-<pid>`; nothing appears at final_path until commit(). Temporaries
  /// of the same output left by processes that no longer exist (a killed stage) are removed.
  explicit Hdf5Writer(std::filesystem::path final_path);
  ~Hdf5Writer();  ///< without commit(): removes the temporary file
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  /// Creates the group and its parents ("/segments/0"); existing groups are kept.
  void create_group(const std::string& path);

  void write(const std::string& path, const Eigen::VectorXd& values, const DatasetAttributes& attributes);
  /// Stored row-major as rows x cols, the natural layout for h5py and h5dump.
  void write(const std::string& path, const Eigen::MatrixXd& values, const DatasetAttributes& attributes);
  void write(const std::string& path, const std::vector<std::int64_t>& values, const DatasetAttributes& attributes);
  void write(const std::string& path, const std::vector<std::uint8_t>& values, const DatasetAttributes& attributes);
  void write(const std::string& path, const std::vector<std::string>& values, const DatasetAttributes& attributes);

  /// Attributes on a group or dataset ("/" for the root).
  void set_attribute(const std::string& object_path, const std::string& name, const std::string& value);
  void set_attribute(const std::string& object_path, const std::string& name, const std::vector<std::string>& values);
  void set_attribute(const std::string& object_path, const std::string& name, double value);
  void set_attribute(const std::string& object_path, const std::string& name, std::int64_t value);

  /// Closes and reopens the temporary file. HDF5 keeps the metadata of every object written in its
  /// cache and free lists until the file is closed, so a writer of many segments calls this between
  /// segments to keep memory flat (evict-on-close bounds memory too, but makes writing quadratic).
  void release_cached_metadata();

  /// Closes the file and renames it to the final path (atomic on one file system).
  void commit();

  const std::filesystem::path& final_path() const { return final_path_; }

 private:
  H5::DataSet create_dataset(const std::string& path, const H5::DataType& type, const std::vector<hsize_t>& dims);
  void write_dataset_attributes(H5::DataSet& dataset, const DatasetAttributes& attributes);
  void write_attribute(const std::string& object_path, const std::string& name, const H5::DataType& file_type,
                       const H5::DataSpace& space, const H5::DataType& memory_type, const void* data);

  std::filesystem::path final_path_;
  std::filesystem::path temporary_path_;
  std::unique_ptr<H5::H5File> file_;
  bool committed_ = false;
  int interrupt_slot_ = -1;  ///< where remove_open_temporary_files() finds temporary_path_
};

/// Removes the temporary file of every Hdf5Writer still open in this process. Async-signal-safe
/// (fixed storage, atomics and unlink only): the SIGINT/SIGTERM handler of stage_main calls it, so
/// an interrupted stage leaves no .partial file. A SIGKILL cannot be handled: its .partial-<pid>
/// file stays, and never looks like a finished output.
void remove_open_temporary_files() noexcept;

}  // namespace gnssguard
