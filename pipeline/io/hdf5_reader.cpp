// HDF5 input with shape checks and context-carrying errors.
#include "io/hdf5_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <type_traits>

#include "core/error.hpp"

namespace gnssguard {
namespace {

bool all_integers(const std::vector<std::string>& names) {
  return std::all_of(names.begin(), names.end(), [](const std::string& name) {
    return !name.empty() &&
           std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
  });
}

std::string shape_text(const std::vector<hsize_t>& dims) {
  return fmt::format("({})", fmt::join(dims, ", "));
}

/// "8-bit signed integers", "32-bit floats", "strings": what a dataset holds, for an error.
std::string stored_type_text(const H5::DataSet& dataset) {
  const H5T_class_t type_class = dataset.getTypeClass();
  const std::size_t bits = 8 * dataset.getDataType().getSize();
  if (type_class == H5T_INTEGER) {
    const bool is_signed = dataset.getIntType().getSign() != H5T_SGN_NONE;
    return fmt::format("{}-bit {} integers", bits, is_signed ? "signed" : "unsigned");
  }
  if (type_class == H5T_FLOAT) return fmt::format("{}-bit floats", bits);
  if (type_class == H5T_STRING) return "strings";
  return fmt::format("values of HDF5 type class {}", static_cast<int>(type_class));
}

/// Real numbers are stored as 64-bit floats: integers there (truncated values) or narrower floats
/// (lost digits; a 32-bit latitude is off by up to a metre) are a wrong file, not a conversion.
void check_float64(const std::filesystem::path& file, const std::string& path, const H5::DataSet& dataset) {
  if (dataset.getTypeClass() != H5T_FLOAT || dataset.getDataType().getSize() != sizeof(double)) {
    throw DataError(file.string(), path,
                    fmt::format("expected 64-bit floats, found {}", stored_type_text(dataset)));
  }
}

/// Integers are read only from integer datasets whose every value fits the type read into.
void check_integers(const std::filesystem::path& file, const std::string& path, const H5::DataSet& dataset,
                    std::size_t bytes, bool is_signed) {
  bool fits = dataset.getTypeClass() == H5T_INTEGER;
  if (fits) {
    const std::size_t stored_bytes = dataset.getDataType().getSize();
    const bool stored_signed = dataset.getIntType().getSign() != H5T_SGN_NONE;
    fits = is_signed ? (stored_signed ? stored_bytes <= bytes : stored_bytes < bytes)
                     : !stored_signed && stored_bytes <= bytes;
  }
  if (!fits) {
    throw DataError(file.string(), path,
                    fmt::format("expected {}-bit {} integers, found {}", 8 * bytes,
                                is_signed ? "signed" : "unsigned", stored_type_text(dataset)));
  }
}

/// Runs one HDF5 read: the library's own errors (a type it cannot convert, a corrupt chunk or
/// heap) become one DataError naming the file and the object, like every other bad input.
template <typename Read>
void read_or_throw(const std::filesystem::path& file, const std::string& object, Read&& read) {
  try {
    read();
  } catch (const H5::Exception& exception) {
    throw DataError(file.string(), object, fmt::format("unreadable: {}", exception.getDetailMsg()));
  }
}

}  // namespace

Hdf5Reader::Hdf5Reader(std::filesystem::path path) : path_(std::move(path)) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path_, error);
  if (!std::filesystem::exists(status)) throw DataError(path_.string(), "", "cannot open: no such file");
  // A device, pipe or folder is refused before anything reads it: /dev/zero would be read forever.
  if (!std::filesystem::is_regular_file(status)) {
    throw DataError(path_.string(), "", "cannot open: not a regular file (a folder, device or pipe)");
  }
  H5::Exception::dontPrint();
  if (H5Fis_hdf5(path_.c_str()) <= 0)
    throw DataError(path_.string(), "", "not an HDF5 file (bad signature or truncated)");
  try {
    file_ = std::make_unique<H5::H5File>(path_.string(), H5F_ACC_RDONLY);
  } catch (const H5::Exception& exception) {
    // The signature is there but the file does not open: the usual cause is a cut-off copy.
    throw DataError(path_.string(), "",
                    fmt::format("truncated or corrupted HDF5 file ({})", exception.getDetailMsg()));
  }
}

void Hdf5Reader::release_cached_metadata() {
  try {
    file_->close();
    file_ = std::make_unique<H5::H5File>(path_.string(), H5F_ACC_RDONLY);
  } catch (const H5::Exception& exception) {
    throw DataError(path_.string(), "", fmt::format("cannot reopen: {}", exception.getDetailMsg()));
  }
}

bool Hdf5Reader::has(const std::string& path) const {
  if (path == "/") return true;
  // nameExists fails on missing intermediate groups; walk the path one link at a time.
  std::size_t start = 1;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    if (H5Lexists(file_->getId(), path.substr(0, end).c_str(), H5P_DEFAULT) <= 0) return false;
    start = end + 1;
  }
  return true;
}

std::vector<std::string> Hdf5Reader::members(const std::string& group_path) const {
  if (!has(group_path)) throw DataError(path_.string(), group_path, "missing group");
  H5O_info_t info;
  if (H5Oget_info_by_name2(file_->getId(), group_path.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0 ||
      info.type != H5O_TYPE_GROUP) {
    throw DataError(path_.string(), group_path, "expected a group, found a dataset");
  }
  H5::Group group = file_->openGroup(group_path);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < group.getNumObjs(); ++i) names.push_back(group.getObjnameByIdx(i));
  if (all_integers(names)) {
    std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
      return a.size() != b.size() ? a.size() < b.size() : a < b;
    });
  } else {
    std::sort(names.begin(), names.end());
  }
  return names;
}

std::vector<hsize_t> Hdf5Reader::dims(const H5::DataSet& dataset) const {
  const H5::DataSpace space = dataset.getSpace();
  std::vector<hsize_t> result(static_cast<std::size_t>(space.getSimpleExtentNdims()));
  if (!result.empty()) space.getSimpleExtentDims(result.data());
  return result;
}

H5::DataSet Hdf5Reader::open_dataset(const std::string& path, int expected_rank) const {
  if (!has(path)) throw DataError(path_.string(), path, "missing dataset");
  if (file_->childObjType(path) != H5O_TYPE_DATASET)
    throw DataError(path_.string(), path, "expected a dataset, found a group");
  H5::DataSet dataset = file_->openDataSet(path);
  const std::vector<hsize_t> shape = dims(dataset);
  if (static_cast<int>(shape.size()) != expected_rank) {
    throw DataError(path_.string(), path,
                    fmt::format("expected a {}-D dataset, found shape {}", expected_rank, shape_text(shape)));
  }
  return dataset;
}

Eigen::VectorXd Hdf5Reader::read_vector(const std::string& path,
                                        std::optional<Eigen::Index> expected_size) const {
  H5::DataSet dataset = open_dataset(path, 1);
  check_float64(path_, path, dataset);
  Eigen::VectorXd values(static_cast<Eigen::Index>(dims(dataset)[0]));
  if (expected_size && values.size() != *expected_size) {
    throw DataError(path_.string(), path,
                    fmt::format("expected {} values, found {}", *expected_size, values.size()));
  }
  if (values.size() > 0)
    read_or_throw(path_, path, [&] { dataset.read(values.data(), H5::PredType::NATIVE_DOUBLE); });
  return values;
}

Eigen::MatrixXd Hdf5Reader::read_matrix(const std::string& path,
                                        std::optional<Eigen::Index> expected_cols) const {
  H5::DataSet dataset = open_dataset(path, 2);
  check_float64(path_, path, dataset);
  const std::vector<hsize_t> shape = dims(dataset);
  if (expected_cols && static_cast<Eigen::Index>(shape[1]) != *expected_cols) {
    throw DataError(path_.string(), path,
                    fmt::format("expected {} columns, found shape {}", *expected_cols, shape_text(shape)));
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> values(
      static_cast<Eigen::Index>(shape[0]), static_cast<Eigen::Index>(shape[1]));
  if (values.size() > 0)
    read_or_throw(path_, path, [&] { dataset.read(values.data(), H5::PredType::NATIVE_DOUBLE); });
  return values;
}

template <typename Integer>
std::vector<Integer> Hdf5Reader::read_integers(const std::string& path, const H5::PredType& memory_type,
                                               std::optional<Eigen::Index> expected_size) const {
  H5::DataSet dataset = open_dataset(path, 1);
  check_integers(path_, path, dataset, sizeof(Integer), std::is_signed_v<Integer>);
  std::vector<Integer> values(dims(dataset)[0]);
  if (expected_size && static_cast<Eigen::Index>(values.size()) != *expected_size) {
    throw DataError(path_.string(), path,
                    fmt::format("expected {} values, found {}", *expected_size, values.size()));
  }
  if (!values.empty()) read_or_throw(path_, path, [&] { dataset.read(values.data(), memory_type); });
  return values;
}

std::vector<std::int64_t> Hdf5Reader::read_int64(const std::string& path,
                                                 std::optional<Eigen::Index> expected_size) const {
  return read_integers<std::int64_t>(path, H5::PredType::NATIVE_INT64, expected_size);
}

std::vector<std::uint8_t> Hdf5Reader::read_uint8(const std::string& path,
                                                 std::optional<Eigen::Index> expected_size) const {
  return read_integers<std::uint8_t>(path, H5::PredType::NATIVE_UINT8, expected_size);
}

std::vector<std::string> Hdf5Reader::read_strings(const std::string& path) const {
  H5::DataSet dataset = open_dataset(path, 1);
  if (dataset.getTypeClass() != H5T_STRING) throw DataError(path_.string(), path, "expected strings");
  std::vector<char*> pointers(dims(dataset)[0]);
  const H5::StrType type = dataset.getStrType();
  if (!type.isVariableStr()) throw DataError(path_.string(), path, "expected variable-length strings");
  if (!pointers.empty()) read_or_throw(path_, path, [&] { dataset.read(pointers.data(), type); });
  std::vector<std::string> values(pointers.begin(), pointers.end());
  H5Dvlen_reclaim(type.getId(), dataset.getSpace().getId(), H5P_DEFAULT, pointers.data());
  return values;
}

H5::Attribute Hdf5Reader::open_attribute(const std::string& object_path, const std::string& name) const {
  if (!has(object_path)) throw DataError(path_.string(), object_path, "missing object");
  if (H5Aexists_by_name(file_->getId(), object_path.c_str(), name.c_str(), H5P_DEFAULT) <= 0) {
    throw DataError(path_.string(), object_path, fmt::format("missing attribute '{}'", name));
  }
  const hid_t id =
      H5Aopen_by_name(file_->getId(), object_path.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw DataError(path_.string(), object_path, fmt::format("cannot open attribute '{}'", name));
  // H5::Attribute(id) takes a reference of its own; without dropping the one H5Aopen_by_name gave,
  // the attribute never closes and keeps the whole file open after the reader is gone.
  H5::Attribute attribute(id);
  H5Idec_ref(id);
  return attribute;
}

void Hdf5Reader::check_single_value(const H5::Attribute& attribute, const std::string& object_path,
                                    const std::string& name) const {
  // Reading a list into one value would make HDF5 write every element into the space of one.
  const hssize_t count = attribute.getSpace().getSimpleExtentNpoints();
  if (count != 1) {
    throw DataError(path_.string(), object_path,
                    fmt::format("attribute '{}' holds {} values, expected one", name, count));
  }
}

std::string Hdf5Reader::string_attribute(const std::string& object_path, const std::string& name) const {
  H5::Attribute attribute = open_attribute(object_path, name);
  check_single_value(attribute, object_path, name);
  if (attribute.getTypeClass() != H5T_STRING) {
    throw DataError(path_.string(), object_path, fmt::format("attribute '{}' is not a string", name));
  }
  std::string value;
  read_or_throw(path_, object_path, [&] { attribute.read(attribute.getStrType(), value); });
  return value;
}

std::optional<std::string> Hdf5Reader::optional_string_attribute(const std::string& object_path,
                                                                 const std::string& name) const {
  if (!has(object_path) ||
      H5Aexists_by_name(file_->getId(), object_path.c_str(), name.c_str(), H5P_DEFAULT) <= 0) {
    return std::nullopt;
  }
  return string_attribute(object_path, name);
}

std::vector<std::string> Hdf5Reader::strings_attribute(const std::string& object_path,
                                                       const std::string& name) const {
  H5::Attribute attribute = open_attribute(object_path, name);
  if (attribute.getTypeClass() != H5T_STRING) {
    throw DataError(path_.string(), object_path,
                    fmt::format("attribute '{}' is not a list of strings", name));
  }
  const H5::DataSpace space = attribute.getSpace();
  hssize_t count = space.getSimpleExtentNpoints();
  std::vector<char*> pointers(static_cast<std::size_t>(count));
  const H5::StrType type = attribute.getStrType();
  if (!type.isVariableStr())
    throw DataError(path_.string(), object_path,
                    fmt::format("attribute '{}' is not a list of variable-length strings", name));
  if (count > 0) read_or_throw(path_, object_path, [&] { attribute.read(type, pointers.data()); });
  std::vector<std::string> values(pointers.begin(), pointers.end());
  if (count > 0) H5Dvlen_reclaim(type.getId(), space.getId(), H5P_DEFAULT, pointers.data());
  return values;
}

double Hdf5Reader::number_attribute(const std::string& object_path, const std::string& name) const {
  H5::Attribute attribute = open_attribute(object_path, name);
  check_single_value(attribute, object_path, name);
  if (attribute.getTypeClass() != H5T_FLOAT && attribute.getTypeClass() != H5T_INTEGER) {
    throw DataError(path_.string(), object_path, fmt::format("attribute '{}' is not a number", name));
  }
  double value = 0;
  read_or_throw(path_, object_path, [&] { attribute.read(H5::PredType::NATIVE_DOUBLE, &value); });
  return value;
}

std::int64_t Hdf5Reader::integer_attribute(const std::string& object_path, const std::string& name) const {
  H5::Attribute attribute = open_attribute(object_path, name);
  check_single_value(attribute, object_path, name);
  if (attribute.getTypeClass() != H5T_INTEGER) {
    throw DataError(path_.string(), object_path, fmt::format("attribute '{}' is not an integer", name));
  }
  std::int64_t value = 0;
  read_or_throw(path_, object_path, [&] { attribute.read(H5::PredType::NATIVE_INT64, &value); });
  return value;
}

}  // namespace gnssguard
