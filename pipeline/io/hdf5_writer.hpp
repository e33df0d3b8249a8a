// Writing gnssguard's HDF5 outputs: datasets with units and column names, written at the output's
// partial name (io/atomic_output.hpp) and renamed into place by commit(), so an interrupted stage
// never leaves a finished-looking file. A failed write (a full disk, a file-size limit) is one
// DataError naming the output and the dataset, and the partial file goes.
#pragma once

#include <hdf5.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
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
  /// Without commit(): the file is closed without writing anything more to disk (a full disk cannot
  /// make that fail), and the temporary file is removed. Never throws.
  ~Hdf5Writer();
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

  // Every write, attribute, release_cached_metadata() and commit() that fails is a DataError naming
  // the output and the object, with the system's reason ("No space left on device"); HDF5's own
  // error printing is off for the writer's calls. After a failure the file is already discarded:
  // the writer takes no more calls (each is a DataError) and its destructor only removes the file.

  const std::filesystem::path& final_path() const { return partial_.output(); }

 private:
  /// Flushes and closes the file, each failure one DataError naming the output.
  void flush_and_close();
  /// Creates the dataset and writes `data` (none when empty), then its attributes.
  void write_dataset(const std::string& path, hid_t file_type, const std::vector<hsize_t>& dims,
                     hid_t memory_type, const void* data, const DatasetAttributes& attributes);
  void write_dataset_attributes(hid_t dataset, const std::string& path, const DatasetAttributes& attributes);
  void write_attribute(const std::string& object_path, const std::string& name, hid_t file_type, hid_t space,
                       hid_t memory_type, const void* data);
  /// The open file, or a DataError when an earlier failure discarded it.
  hid_t file() const;
  /// The DataError for a failed HDF5 call on `object`: HDF5's reason is taken, the file is
  /// discarded (discard_file), and the error is thrown.
  [[noreturn]] void fail(const std::string& object, const std::string& what);
  /// Closes the file and every object open in it without writing to disk. Never throws.
  void discard_file() noexcept;

  PartialFile partial_;  ///< declared before file_: the file is closed before the partial is removed
  hid_t file_ = H5I_INVALID_HID;
};

}  // namespace gnssguard
