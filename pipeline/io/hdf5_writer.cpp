// HDF5 output with units, column names and an atomic rename; object time stamps are off so that the
// same inputs give the same bytes.
#include "io/hdf5_writer.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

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

}  // namespace

Hdf5Writer::Hdf5Writer(std::filesystem::path final_path) : partial_(std::move(final_path)) {
  std::error_code error;
  if (partial_.output().has_parent_path())
    std::filesystem::create_directories(partial_.output().parent_path(), error);
  try {
    H5::FileCreatPropList creation;
    H5Pset_obj_track_times(creation.getId(), false);
    file_ = std::make_unique<H5::H5File>(partial_.path().string(), H5F_ACC_TRUNC, creation);
  } catch (const H5::Exception& exception) {
    throw DataError(partial_.output().string(), "",
                    fmt::format("cannot create output file: {}", exception.getDetailMsg()));
  }
}

Hdf5Writer::~Hdf5Writer() {
  try {
    file_.reset();  // an uncommitted writer's file is open; partial_ removes it after
  } catch (...) {
  }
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
      const hid_t group =
          H5Gcreate2(file_->getId(), prefix.c_str(), link_creation.getId(), group_creation, H5P_DEFAULT);
      H5Pclose(group_creation);
      if (group < 0) throw DataError(final_path().string(), prefix, "cannot create group");
      H5Gclose(group);
    }
    start = end + 1;
  }
}

H5::DataSet Hdf5Writer::create_dataset(const std::string& path, const H5::DataType& type,
                                       const std::vector<hsize_t>& dims) {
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

void Hdf5Writer::write(const std::string& path, const Eigen::VectorXd& values,
                       const DatasetAttributes& attributes) {
  H5::DataSet dataset = create_dataset(path, H5::PredType::IEEE_F64LE, {static_cast<hsize_t>(values.size())});
  if (values.size() > 0) dataset.write(values.data(), H5::PredType::NATIVE_DOUBLE);
  write_dataset_attributes(dataset, attributes);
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
  H5::DataSet dataset =
      create_dataset(path, H5::PredType::IEEE_F64LE,
                     {static_cast<hsize_t>(values.rows()), static_cast<hsize_t>(values.cols())});
  if (values.size() > 0) dataset.write(row_major.data(), H5::PredType::NATIVE_DOUBLE);
  write_dataset_attributes(dataset, attributes);
}

void Hdf5Writer::write(const std::string& path, const std::vector<std::int64_t>& values,
                       const DatasetAttributes& attributes) {
  H5::DataSet dataset = create_dataset(path, H5::PredType::STD_I64LE, {values.size()});
  if (!values.empty()) dataset.write(values.data(), H5::PredType::NATIVE_INT64);
  write_dataset_attributes(dataset, attributes);
}

void Hdf5Writer::write(const std::string& path, const std::vector<std::uint8_t>& values,
                       const DatasetAttributes& attributes) {
  H5::DataSet dataset = create_dataset(path, H5::PredType::STD_U8LE, {values.size()});
  if (!values.empty()) dataset.write(values.data(), H5::PredType::NATIVE_UINT8);
  write_dataset_attributes(dataset, attributes);
}

void Hdf5Writer::write(const std::string& path, const std::vector<std::string>& values,
                       const DatasetAttributes& attributes) {
  const H5::StrType string_type = variable_string_type();
  H5::DataSet dataset = create_dataset(path, string_type, {values.size()});
  std::vector<const char*> pointers = c_strings(values);
  if (!values.empty()) dataset.write(pointers.data(), string_type);
  write_dataset_attributes(dataset, attributes);
}

void Hdf5Writer::write_attribute(const std::string& object_path, const std::string& name,
                                 const H5::DataType& file_type, const H5::DataSpace& space,
                                 const H5::DataType& memory_type, const void* data) {
  const std::string path = object_path.empty() ? "/" : object_path;
  if (path != "/" && !file_->nameExists(path)) {
    throw DataError(final_path().string(), path, "no such object for an attribute");
  }
  // The C API, closed here: wrapping the id in H5::Attribute adds a reference that is never
  // released, which kept one object per attribute open until the file closed (memory grew).
  const hid_t attribute = H5Acreate_by_name(file_->getId(), path.c_str(), name.c_str(), file_type.getId(),
                                            space.getId(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (attribute < 0)
    throw DataError(final_path().string(), path, fmt::format("cannot create attribute '{}'", name));
  const herr_t written = data ? H5Awrite(attribute, memory_type.getId(), data) : 0;
  H5Aclose(attribute);
  if (written < 0)
    throw DataError(final_path().string(), path, fmt::format("cannot write attribute '{}'", name));
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name,
                               const std::string& value) {
  const H5::StrType string_type = variable_string_type();
  const char* text = value.c_str();
  write_attribute(object_path, name, string_type, H5::DataSpace(H5S_SCALAR), string_type, &text);
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name,
                               const std::vector<std::string>& values) {
  const H5::StrType string_type = variable_string_type();
  const hsize_t count = values.size();
  std::vector<const char*> pointers = c_strings(values);
  write_attribute(object_path, name, string_type, H5::DataSpace(1, &count), string_type,
                  values.empty() ? nullptr : pointers.data());
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name, double value) {
  write_attribute(object_path, name, H5::PredType::IEEE_F64LE, H5::DataSpace(H5S_SCALAR),
                  H5::PredType::NATIVE_DOUBLE, &value);
}

void Hdf5Writer::set_attribute(const std::string& object_path, const std::string& name, std::int64_t value) {
  write_attribute(object_path, name, H5::PredType::STD_I64LE, H5::DataSpace(H5S_SCALAR),
                  H5::PredType::NATIVE_INT64, &value);
}

void Hdf5Writer::release_cached_metadata() {
  try {
    file_->close();
    file_ = std::make_unique<H5::H5File>(partial_.path().string(), H5F_ACC_RDWR);
  } catch (const H5::Exception& exception) {
    throw DataError(final_path().string(), "",
                    fmt::format("cannot reopen the output file: {}", exception.getDetailMsg()));
  }
}

void Hdf5Writer::commit() {
  file_->close();
  file_.reset();
  partial_.commit();
}

}  // namespace gnssguard
