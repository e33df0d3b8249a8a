// HDF5 output with units, column names and an atomic rename; object time stamps are off so that the
// same inputs give the same bytes.
#include "io/hdf5_writer.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

#include "core/error.hpp"
#include "io/partial_output.hpp"

namespace gnssguard {
namespace {

H5::StrType variable_string_type() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

std::vector<const char*> c_strings(const std::vector<std::string>& values) {
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const auto& value : values) pointers.push_back(value.c_str());
  return pointers;
}

// The temporary paths of the open writers, for remove_open_temporary_files() in a signal handler:
// fixed storage, a slot is claimed (kClaimed) before its path is copied and read only when kOpen.
enum SlotState : int { kFree, kClaimed, kOpen };
constexpr std::size_t kInterruptSlots = 16;
constexpr std::size_t kInterruptPathBytes = 4096;
struct InterruptSlot {
  std::atomic<int> state{kFree};
  char path[kInterruptPathBytes] = {};
};
InterruptSlot interrupt_slots[kInterruptSlots];
static_assert(std::atomic<int>::is_always_lock_free, "slots are read from a signal handler");

int register_for_interrupt(const std::filesystem::path& path) {
  const std::string& text = path.native();
  if (text.size() >= kInterruptPathBytes) return -1;
  for (std::size_t i = 0; i < kInterruptSlots; ++i) {
    int expected = kFree;
    if (!interrupt_slots[i].state.compare_exchange_strong(expected, kClaimed)) continue;
    std::memcpy(interrupt_slots[i].path, text.c_str(), text.size() + 1);
    interrupt_slots[i].state.store(kOpen);
    return static_cast<int>(i);
  }
  return -1;  // more open writers than slots: the extra ones are only cleaned up normally
}

void unregister_for_interrupt(int slot) {
  if (slot >= 0) interrupt_slots[slot].state.store(kFree);
}

}  // namespace

void remove_open_temporary_files() noexcept {
  for (InterruptSlot& slot : interrupt_slots) {
    if (slot.state.load() == kOpen) unlink(slot.path);
  }
}

Hdf5Writer::Hdf5Writer(std::filesystem::path final_path) : final_path_(std::move(final_path)) {
  temporary_path_ = partial_output_path(final_path_);
  std::error_code error;
  if (final_path_.has_parent_path()) std::filesystem::create_directories(final_path_.parent_path(), error);
  remove_abandoned_partial_outputs(final_path_);
  // Registered before the file exists: an interrupt between creating and registering it would
  // otherwise leave it behind (unlinking a path not yet created is harmless).
  interrupt_slot_ = register_for_interrupt(temporary_path_);
  try {
    H5::FileCreatPropList creation;
    H5Pset_obj_track_times(creation.getId(), false);
    file_ = std::make_unique<H5::H5File>(temporary_path_.string(), H5F_ACC_TRUNC, creation);
  } catch (const H5::Exception& exception) {
    unregister_for_interrupt(interrupt_slot_);
    throw DataError(final_path_.string(), "", fmt::format("cannot create output file: {}", exception.getDetailMsg()));
  }
}

Hdf5Writer::~Hdf5Writer() {
  unregister_for_interrupt(interrupt_slot_);
  if (committed_) return;
  try {
    file_.reset();
  } catch (...) {
  }
  std::error_code error;
  std::filesystem::remove(temporary_path_, error);
}

void Hdf5Writer::create_group(const std::string& path) {
  std::string prefix;
  std::size_t start = 1;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    prefix = path.substr(0, end);
    if (end > start && !file_->nameExists(prefix)) {
      H5::LinkCreatPropList link_creation;
      H5Pset_create_intermediate_group(link_creation.getId(), 1);
      const hid_t group_creation = H5Pcreate(H5P_GROUP_CREATE);
      H5Pset_obj_track_times(group_creation, false);
      const hid_t group = H5Gcreate2(file_->getId(), prefix.c_str(), link_creation.getId(), group_creation, H5P_DEFAULT);
      H5Pclose(group_creation);
      if (group < 0) throw DataError(final_path_.string(), prefix, "cannot create group");
      H5Gclose(group);
    }
    start = end + 1;
  }
}

H5::DataSet Hdf5Writer::create_dataset(const std::string& path, const H5::DataType& type, const std::vector<hsize_t>& dims) {
  const std::size_t slash = path.find_last_of('/');
  if (slash != std::string::npos && slash > 0) create_group(path.substr(0, slash));
  H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  H5::DSetCreatPropList creation;
  H5Pset_obj_track_times(creation.getId(), false);
  return file_->createDataSet(path, type, space, creation);
}

void Hdf5Writer::write_dataset_attributes(H5::DataSet& dataset, const DatasetAttributes& attributes) {
  const H5::StrType string_type = variable_string_type();
  const H5::DataSpace scalar(H5S_SCALAR);
  const char* units = attributes.units.c_str();
  dataset.createAttribute("units", string_type, scalar).write(string_type, &units);
  if (!attributes.description.empty()) {
    const char* description = attributes.description.c_str();
    dataset.createAttribute("description", string_type, scalar).write(string_type, &description);
  }
  if (!attributes.column_names.empty()) {
    const hsize_t count = attributes.column_names.size();
    H5::DataSpace space(1, &count);
    std::vector<const char*> names = c_strings(attributes.column_names);
    dataset.createAttribute("names", string_type, space).write(string_type, names.data());
  }
}

void Hdf5Writer::write(const std::string& path, const Eigen::VectorXd& values, const DatasetAttributes& attributes) {
  H5::DataSet dataset = create_dataset(path, H5::PredType::IEEE_F64LE, {static_cast<hsize_t>(values.size())});
  if (values.size() > 0) dataset.write(values.data(), H5::PredType::NATIVE_DOUBLE);
  write_dataset_attributes(dataset, attributes);
}

void Hdf5Writer::write(const std::string& path, const Eigen::MatrixXd& values, const DatasetAttributes& attributes) {
  if (!attributes.column_names.empty() && attributes.column_names.size() != static_cast<std::size_t>(values.cols())) {
    throw DataError(final_path_.string(), path,
                    fmt::format("{} column names for {} columns", attributes.column_names.size(), values.cols()));
  }
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = values;
  H5::DataSet dataset = create_dataset(path, H5::PredType::IEEE_F64LE,
                                       {static_cast<hsize_t>(values.rows()), static_cast<hsize_t>(values.cols())});
  if (values.size() > 0) dataset.write(row_major.data(), H5::PredType::NATIVE_DOUBLE);
  write_dataset_attributes(dataset, attributes);
}

void Hdf5Writer::write(const std::string& path, const std::vector<std::int64_t>& values, const DatasetAttributes& attributes) {
  H5::DataSet dataset = create_dataset(path, H5::PredType::STD_I64LE, {values.size()});
  if (!values.empty()) dataset.write(values.data(), H5::PredType::NATIVE_INT64);
  write_dataset_attributes(dataset, attributes);
}

void Hdf5Writer::write(const std::string& path, const std::vector<std::uint8_t>& values, const DatasetAttributes& attributes) {
  H5::DataSet dataset = create_dataset(path, H5::PredType::STD_U8LE, {values.size()});
  if (!values.empty()) dataset.write(values.data(), H5::PredType::NATIVE_UINT8);
  write_dataset_attributes(dataset, attributes);
}

void Hdf5Writer::write(const std::string& path, const std::vector<std::string>& values, const DatasetAttributes& attributes) {
  const H5::StrType string_type = variable_string_type();
  H5::DataSet dataset = create_dataset(path, string_type, {values.size()});
  std::vector<const char*> pointers = c_strings(values);
  if (!values.empty()) dataset.write(pointers.data(), string_type);
  write_dataset_attributes(dataset, attributes);
}

void Hdf5Writer::write_attribute(const std::string& object_path, const std::string& name, const H5::DataType& file_type,
                                 const H5::DataSpace& space, const H5::DataType& memory_type, const void* data) {
  const std::string path = object_path.empty() ? "/" : object_path;
  if (path != "/" && !file_->nameExists(path)) {
    throw DataError(final_path_.string(), path, "no such object for an attribute");
  }
  // The C API, closed here: wrapping the id in H5::Attribute adds a reference that is never
  // released, which kept one object per attribute open until the file closed (memory grew).
  const hid_t attribute = H5Acreate_by_name(file_->getId(), path.c_str(), name.c_str(), file_type.getId(), space.getId(),
                                            H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (attribute < 0) throw DataError(final_path_.string(), path, fmt::format("cannot create attribute '{}'", name));
  const herr_t written = data ? H5Awrite(attribute, memory_type.getId(), data) : 0;
  H5Aclose(attribute);
  if (written < 0) throw DataError(final_path_.string(), path, fmt::format("cannot write attribute '{}'", name));
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name, const std::string& value) {
  const H5::StrType string_type = variable_string_type();
  const char* text = value.c_str();
  write_attribute(object_path, name, string_type, H5::DataSpace(H5S_SCALAR), string_type, &text);
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name, const std::vector<std::string>& values) {
  const H5::StrType string_type = variable_string_type();
  const hsize_t count = values.size();
  std::vector<const char*> pointers = c_strings(values);
  write_attribute(object_path, name, string_type, H5::DataSpace(1, &count), string_type,
                  values.empty() ? nullptr : pointers.data());
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name, double value) {
  write_attribute(object_path, name, H5::PredType::IEEE_F64LE, H5::DataSpace(H5S_SCALAR), H5::PredType::NATIVE_DOUBLE,
                  &value);
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name, std::int64_t value) {
  write_attribute(object_path, name, H5::PredType::STD_I64LE, H5::DataSpace(H5S_SCALAR), H5::PredType::NATIVE_INT64,
                  &value);
}

void Hdf5Writer::release_cached_metadata() {
  try {
    file_->close();
    file_ = std::make_unique<H5::H5File>(temporary_path_.string(), H5F_ACC_RDWR);
  } catch (const H5::Exception& exception) {
    throw DataError(final_path_.string(), "", fmt::format("cannot reopen the output file: {}", exception.getDetailMsg()));
  }
}

void Hdf5Writer::commit() {
  file_->close();
  file_.reset();
  std::error_code error;
  std::filesystem::rename(temporary_path_, final_path_, error);
  if (error) {
    throw DataError(final_path_.string(), "", fmt::format("cannot rename the finished output into place: {}", error.message()));
  }
  unregister_for_interrupt(interrupt_slot_);  // after the rename: an interrupt now keeps the output
  interrupt_slot_ = -1;
  committed_ = true;
}

}  // namespace gnssguard
