// HDF5 output with units, column names and an atomic rename; object time stamps are off so that the
// same inputs give the same bytes. Written with HDF5's C API: the C++ API's destructors close
// (and so write) again while a failed write unwinds, print to stderr when that fails, and a file
// whose close has failed once crashes HDF5 when it is closed again (at the latest at exit).
#include "io/hdf5_writer.hpp"

#include <fmt/format.h>
#include <sys/mman.h>  // memfd_create
#include <sys/resource.h>
#include <unistd.h>

#include "core/error.hpp"

namespace gnssguard {
namespace {

/// One HDF5 identifier (dataspace, datatype, property list, dataset, attribute), released when it
/// goes. An id that discard_file() has already closed is left alone.
class Id {
 public:
  explicit Id(hid_t id) : id_(id) {}
  ~Id() {
    if (id_ >= 0 && H5Iis_valid(id_) > 0) H5Idec_ref(id_);
  }
  Id(Id&& other) noexcept : id_(other.id_) { other.id_ = H5I_INVALID_HID; }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id& operator=(Id&&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now, for the success path: false when the close failed (it may have had to write).
  bool close() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return H5Idec_ref(id) >= 0;
  }

 private:
  hid_t id_;
};

/// HDF5's automatic error printing is off while the writer's calls run (it would print a stack for
/// every failed call); the writer reports each failure once, as a DataError.
class SilencedHdf5Errors {
 public:
  SilencedHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~SilencedHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  SilencedHdf5Errors(const SilencedHdf5Errors&) = delete;
  SilencedHdf5Errors& operator=(const SilencedHdf5Errors&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

/// While the file of a failed writer closes: a soft file-size limit is raised to the hard one (the
/// close writes into memory, not to disk, but the limit counts those writes too), then restored.
class FileSizeLimitLifted {
 public:
  FileSizeLimitLifted() {
    if (getrlimit(RLIMIT_FSIZE, &saved_) == 0 && saved_.rlim_cur != saved_.rlim_max) {
      rlimit lifted = saved_;
      lifted.rlim_cur = lifted.rlim_max;
      lifted_ = setrlimit(RLIMIT_FSIZE, &lifted) == 0;
    }
  }
  ~FileSizeLimitLifted() {
    if (lifted_) setrlimit(RLIMIT_FSIZE, &saved_);
  }
  FileSizeLimitLifted(const FileSizeLimitLifted&) = delete;
  FileSizeLimitLifted& operator=(const FileSizeLimitLifted&) = delete;

 private:
  rlimit saved_{};
  bool lifted_ = false;
};

/// The reason of the HDF5 call that just failed: the system's text ("No space left on device")
/// when the stack holds one, else the innermost description.
std::string hdf5_error_reason() {
  struct Found {
    std::string system;
    std::string innermost;
  } found;
  const auto visit = [](unsigned, const H5E_error2_t* entry, void* data) -> herr_t {
    auto& result = *static_cast<Found*>(data);
    const std::string description = entry->desc ? entry->desc : "";
    const std::string marker = "error message = '";
    const std::size_t start = description.find(marker);
    if (start != std::string::npos && result.system.empty()) {
      const std::size_t end = description.find('\'', start + marker.size());
      result.system = description.substr(start + marker.size(), end - start - marker.size());
    }
    if (!description.empty()) result.innermost = description;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, visit, &found);
  if (!found.system.empty()) return found.system;
  return found.innermost.empty() ? "HDF5 call failed" : found.innermost;
}

/// Points the file's descriptor at an empty in-memory file, so that what HDF5 still writes while it
/// closes a discarded file cannot fail for want of disk (it would leave HDF5 in a state that crashes).
void redirect_writes_to_memory(hid_t file) {
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) < 0 || handle == nullptr) return;
  const int descriptor = *static_cast<int*>(handle);  // the sec2 (default) driver's handle
  const int memory = memfd_create("gnssguard-discarded-output", MFD_CLOEXEC);
  if (memory < 0) return;
  dup2(memory, descriptor);
  close(memory);
}

Id variable_string_type() {
  Id type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

Id simple_space(const std::vector<hsize_t>& dims) {
  return Id(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
}

std::vector<const char*> c_strings(const std::vector<std::string>& values) {
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const auto& value : values) pointers.push_back(value.c_str());
  return pointers;
}

}  // namespace

Hdf5Writer::Hdf5Writer(std::filesystem::path final_path) : partial_(std::move(final_path)) {
  const SilencedHdf5Errors silenced;
  std::error_code error;
  if (partial_.output().has_parent_path())
    std::filesystem::create_directories(partial_.output().parent_path(), error);
  const Id creation(H5Pcreate(H5P_FILE_CREATE));
  H5Pset_obj_track_times(creation.get(), false);
  file_ = H5Fcreate(partial_.path().c_str(), H5F_ACC_TRUNC, creation.get(), H5P_DEFAULT);
  if (file_ < 0) {
    throw DataError(partial_.output().string(), "",
                    fmt::format("cannot create output file: {}", hdf5_error_reason()));
  }
}

Hdf5Writer::~Hdf5Writer() { discard_file(); }

hid_t Hdf5Writer::file() const {
  if (file_ < 0) throw DataError(final_path().string(), "", "the output was discarded after a failed write");
  return file_;
}

void Hdf5Writer::fail(const std::string& object, const std::string& what) {
  const std::string reason = hdf5_error_reason();
  discard_file();
  throw DataError(final_path().string(), object, fmt::format("{}: {}", what, reason));
}

void Hdf5Writer::discard_file() noexcept {
  if (file_ < 0) return;
  const SilencedHdf5Errors silenced;
  const FileSizeLimitLifted lifted;
  redirect_writes_to_memory(file_);
  // Objects a failed call left open (their Id closes nothing once they are closed here).
  const unsigned types = H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_DATATYPE | H5F_OBJ_ATTR | H5F_OBJ_LOCAL;
  const ssize_t count = H5Fget_obj_count(file_, types);
  if (count > 0) {
    std::vector<hid_t> ids(static_cast<std::size_t>(count));
    H5Fget_obj_ids(file_, types, ids.size(), ids.data());
    for (const hid_t id : ids) {
      while (H5Iis_valid(id) > 0 && H5Idec_ref(id) > 0) {
      }
    }
  }
  H5Fclose(file_);
  file_ = H5I_INVALID_HID;
}

void Hdf5Writer::create_group(const std::string& path) {
  const SilencedHdf5Errors silenced;
  std::string prefix;
  std::size_t start = 1;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    prefix = path.substr(0, end);
    if (end > start && H5Lexists(file(), prefix.c_str(), H5P_DEFAULT) <= 0) {
      const Id link_creation(H5Pcreate(H5P_LINK_CREATE));
      H5Pset_create_intermediate_group(link_creation.get(), 1);
      const Id group_creation(H5Pcreate(H5P_GROUP_CREATE));
      H5Pset_obj_track_times(group_creation.get(), false);
      Id group(H5Gcreate2(file_, prefix.c_str(), link_creation.get(), group_creation.get(), H5P_DEFAULT));
      if (!group.valid() || !group.close()) fail(prefix, "cannot create group");
    }
    start = end + 1;
  }
}

void Hdf5Writer::write_dataset(const std::string& path, hid_t file_type, const std::vector<hsize_t>& dims,
                               hid_t memory_type, const void* data, const DatasetAttributes& attributes) {
  const std::size_t slash = path.find_last_of('/');
  if (slash != std::string::npos && slash > 0) create_group(path.substr(0, slash));
  const SilencedHdf5Errors silenced;
  const Id space = simple_space(dims);
  const Id creation(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(creation.get(), false);
  Id dataset(
      H5Dcreate2(file(), path.c_str(), file_type, space.get(), H5P_DEFAULT, creation.get(), H5P_DEFAULT));
  if (!dataset.valid()) fail(path, "cannot create dataset");
  if (data && H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(path, "cannot write");
  write_dataset_attributes(dataset.get(), path, attributes);
  // Flushed before the close: a close that fails to write leaves HDF5 with an id that crashes it.
  if (H5Dflush(dataset.get()) < 0 || !dataset.close()) fail(path, "cannot write");
}

void Hdf5Writer::write_dataset_attributes(hid_t dataset, const std::string& path,
                                          const DatasetAttributes& attributes) {
  const Id string_type = variable_string_type();
  const Id scalar(H5Screate(H5S_SCALAR));
  const auto write_strings = [&](const char* name, hid_t space, const char* const* strings) {
    Id attribute(H5Acreate2(dataset, name, string_type.get(), space, H5P_DEFAULT, H5P_DEFAULT));
    if (!attribute.valid() || H5Awrite(attribute.get(), string_type.get(), strings) < 0 || !attribute.close())
      fail(path, fmt::format("cannot write attribute '{}'", name));
  };
  const char* units = attributes.units.c_str();
  write_strings("units", scalar.get(), &units);
  if (!attributes.description.empty()) {
    const char* description = attributes.description.c_str();
    write_strings("description", scalar.get(), &description);
  }
  if (!attributes.column_names.empty()) {
    const Id space = simple_space({attributes.column_names.size()});
    std::vector<const char*> names = c_strings(attributes.column_names);
    write_strings("names", space.get(), names.data());
  }
}

void Hdf5Writer::write(const std::string& path, const Eigen::VectorXd& values,
                       const DatasetAttributes& attributes) {
  write_dataset(path, H5T_IEEE_F64LE, {static_cast<hsize_t>(values.size())}, H5T_NATIVE_DOUBLE,
                values.size() > 0 ? values.data() : nullptr, attributes);
}

void Hdf5Writer::write(const std::string& path, const Eigen::MatrixXd& values,
                       const DatasetAttributes& attributes) {
  if (!attributes.column_names.empty() &&
      attributes.column_names.size() != static_cast<std::size_t>(values.cols())) {
    throw DataError(
        final_path().string(), path,
        fmt::format("{} column names for {} columns", attributes.column_names.size(), values.cols()));
  }
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = values;
  write_dataset(path, H5T_IEEE_F64LE,
                {static_cast<hsize_t>(values.rows()), static_cast<hsize_t>(values.cols())}, H5T_NATIVE_DOUBLE,
                values.size() > 0 ? row_major.data() : nullptr, attributes);
}

void Hdf5Writer::write(const std::string& path, const std::vector<std::int64_t>& values,
                       const DatasetAttributes& attributes) {
  write_dataset(path, H5T_STD_I64LE, {values.size()}, H5T_NATIVE_INT64,
                values.empty() ? nullptr : values.data(), attributes);
}

void Hdf5Writer::write(const std::string& path, const std::vector<std::uint8_t>& values,
                       const DatasetAttributes& attributes) {
  write_dataset(path, H5T_STD_U8LE, {values.size()}, H5T_NATIVE_UINT8,
                values.empty() ? nullptr : values.data(), attributes);
}

void Hdf5Writer::write(const std::string& path, const std::vector<std::string>& values,
                       const DatasetAttributes& attributes) {
  const Id string_type = variable_string_type();
  std::vector<const char*> pointers = c_strings(values);
  write_dataset(path, string_type.get(), {values.size()}, string_type.get(),
                values.empty() ? nullptr : pointers.data(), attributes);
}

void Hdf5Writer::write_attribute(const std::string& object_path, const std::string& name, hid_t file_type,
                                 hid_t space, hid_t memory_type, const void* data) {
  const SilencedHdf5Errors silenced;
  const std::string path = object_path.empty() ? "/" : object_path;
  if (path != "/" && H5Lexists(file(), path.c_str(), H5P_DEFAULT) <= 0) {
    throw DataError(final_path().string(), path, "no such object for an attribute");
  }
  Id attribute(H5Acreate_by_name(file(), path.c_str(), name.c_str(), file_type, space, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT));
  if (!attribute.valid()) fail(path, fmt::format("cannot create attribute '{}'", name));
  if ((data && H5Awrite(attribute.get(), memory_type, data) < 0) || !attribute.close())
    fail(path, fmt::format("cannot write attribute '{}'", name));
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name,
                               const std::string& value) {
  const Id string_type = variable_string_type();
  const Id scalar(H5Screate(H5S_SCALAR));
  const char* text = value.c_str();
  write_attribute(object_path, name, string_type.get(), scalar.get(), string_type.get(), &text);
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name,
                               const std::vector<std::string>& values) {
  const Id string_type = variable_string_type();
  const Id space = simple_space({values.size()});
  std::vector<const char*> pointers = c_strings(values);
  write_attribute(object_path, name, string_type.get(), space.get(), string_type.get(),
                  values.empty() ? nullptr : pointers.data());
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name, double value) {
  const Id scalar(H5Screate(H5S_SCALAR));
  write_attribute(object_path, name, H5T_IEEE_F64LE, scalar.get(), H5T_NATIVE_DOUBLE, &value);
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name, std::int64_t value) {
  const Id scalar(H5Screate(H5S_SCALAR));
  write_attribute(object_path, name, H5T_STD_I64LE, scalar.get(), H5T_NATIVE_INT64, &value);
}

void Hdf5Writer::flush_and_close() {
  // Flushed first: a write that fails there still leaves a file HDF5 can discard; a failed close
  // would not.
  if (H5Fflush(file(), H5F_SCOPE_LOCAL) < 0) fail("", "cannot write the output file");
  const herr_t closed = H5Fclose(file_);
  file_ = H5I_INVALID_HID;
  if (closed < 0)
    throw DataError(final_path().string(), "",
                    fmt::format("cannot close the output file: {}", hdf5_error_reason()));
}

void Hdf5Writer::release_cached_metadata() {
  const SilencedHdf5Errors silenced;
  flush_and_close();
  file_ = H5Fopen(partial_.path().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file_ < 0)
    throw DataError(final_path().string(), "",
                    fmt::format("cannot reopen the output file: {}", hdf5_error_reason()));
}

void Hdf5Writer::commit() {
  const SilencedHdf5Errors silenced;
  flush_and_close();
  partial_.commit();
}

}  // namespace gnssguard
