// libFuzzer target for reading HDF5 inputs with the wrong schema: the bytes describe a small,
// well-formed HDF5 file (see hdf5_schema.hpp for why not raw bytes and for the format), which is
// written to a temporary file and read with the reader a stage uses (label.h5 for train/evaluate/
// detect, align.h5 for label/attack-inject, ingest.h5 for align, provenance for the driver). The
// reader must return or throw gnssguard::Error naming the file; an H5::Exception or any other
// exception escaping, a crash or a sanitizer report is a finding.
#include <H5Cpp.h>
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/provenance.hpp"
#include "hdf5_schema.hpp"
#include "io/hdf5_reader.hpp"
#include "io/provenance_attributes.hpp"
#include "schema/align_file.hpp"
#include "schema/ingest_file.hpp"
#include "schema/label_file.hpp"
#include "scratch_folder.hpp"

namespace {
namespace fs = std::filesystem;
using namespace gnssguard::fuzz;

class ByteStream {
 public:
  ByteStream(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return position_ >= size_; }
  std::uint8_t next() { return position_ < size_ ? data_[position_++] : 0; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

std::string next_path(ByteStream& bytes) {
  const int depth = bytes.next() % 4 + 1;
  std::string path;
  for (int level = 0; level < depth; ++level) {
    const std::string& name = names()[bytes.next() % names().size()];
    if (!name.empty()) path += "/" + name;  // the empty name stays at this level: "" alone is the root
  }
  return path.empty() ? "/" : path;
}

hid_t memory_type(ElementType type) {
  switch (type) {
    case kFloat64:
      return H5Tcopy(H5T_NATIVE_DOUBLE);
    case kFloat32:
      return H5Tcopy(H5T_NATIVE_FLOAT);
    case kInt64:
      return H5Tcopy(H5T_NATIVE_INT64);
    case kInt32:
      return H5Tcopy(H5T_NATIVE_INT32);
    case kUint8:
      return H5Tcopy(H5T_NATIVE_UINT8);
    case kVariableString: {
      const hid_t string_type = H5Tcopy(H5T_C_S1);
      H5Tset_size(string_type, H5T_VARIABLE);
      return string_type;
    }
    default: {
      const hid_t string_type = H5Tcopy(H5T_C_S1);
      H5Tset_size(string_type, 8);
      return string_type;
    }
  }
}

// The element buffer for `count` values of `type`, filled from one value byte per element.
struct Elements {
  std::vector<double> doubles;
  std::vector<float> floats;
  std::vector<std::int64_t> int64s;
  std::vector<std::int32_t> int32s;
  std::vector<std::uint8_t> uint8s;
  std::vector<const char*> strings;
  std::vector<char> fixed;

  Elements(ElementType type, std::size_t count, ByteStream& bytes) {
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint8_t byte = bytes.next();
      const double value = value_of(byte, i);
      // Integers take the value when it fits, else the byte: converting NaN or 1e300 is undefined.
      const bool fits = value > -1e9 && value < 1e9;
      switch (type) {
        case kFloat64:
          doubles.push_back(value);
          break;
        case kFloat32:
          floats.push_back(static_cast<float>(fits ? value : byte));
          break;
        case kInt64:
          int64s.push_back(fits ? static_cast<std::int64_t>(value) : byte);
          break;
        case kInt32:
          int32s.push_back(fits ? static_cast<std::int32_t>(value) : byte);
          break;
        case kUint8:
          uint8s.push_back(byte);
          break;
        case kVariableString:
          strings.push_back(names()[byte % names().size()].c_str());
          break;
        default: {
          const std::string& name = names()[byte % names().size()];
          for (std::size_t c = 0; c < 8; ++c) fixed.push_back(c < name.size() ? name[c] : '\0');
        }
      }
    }
  }
  const void* data(ElementType type) const {
    switch (type) {
      case kFloat64:
        return doubles.data();
      case kFloat32:
        return floats.data();
      case kInt64:
        return int64s.data();
      case kInt32:
        return int32s.data();
      case kUint8:
        return uint8s.data();
      case kVariableString:
        return strings.data();
      default:
        return fixed.data();
    }
  }
};

hid_t create_space(ByteStream& bytes, bool attribute, std::size_t& count) {
  std::vector<hsize_t> extents;
  if (attribute) {
    const int n = bytes.next() % 5;
    if (n > 0) extents.push_back(static_cast<hsize_t>(n));
  } else {
    const int rank = bytes.next() % 4;
    for (int d = 0; d < rank; ++d) extents.push_back(bytes.next() % (kMaxExtent + 1));
  }
  count = 1;
  for (hsize_t extent : extents) count *= extent;
  return extents.empty() ? H5Screate(H5S_SCALAR)
                         : H5Screate_simple(static_cast<int>(extents.size()), extents.data(), nullptr);
}

void add_record(hid_t file, ByteStream& bytes) {
  const auto kind = static_cast<RecordKind>(bytes.next() % 3);
  const std::string path = next_path(bytes);
  const hid_t links = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(links, 1);
  if (kind == kGroup) {
    const hid_t group = H5Gcreate2(file, path.c_str(), links, H5P_DEFAULT, H5P_DEFAULT);
    if (group >= 0) H5Gclose(group);
  } else {
    std::string name;
    if (kind == kAttribute) name = names()[bytes.next() % names().size()];
    const auto type = static_cast<ElementType>(bytes.next() % kTypeCount);
    std::size_t count = 0;
    const hid_t space = create_space(bytes, kind == kAttribute, count);
    const Elements elements(type, count, bytes);
    const hid_t element_type = memory_type(type);
    if (kind == kDataset) {
      const hid_t dataset =
          H5Dcreate2(file, path.c_str(), element_type, space, links, H5P_DEFAULT, H5P_DEFAULT);
      if (dataset >= 0) {
        if (count > 0) H5Dwrite(dataset, element_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, elements.data(type));
        H5Dclose(dataset);
      }
    } else if (path == "/" || H5Oexists_by_name(file, path.c_str(), H5P_DEFAULT) > 0) {
      const hid_t attribute = H5Acreate_by_name(file, path.c_str(), name.empty() ? "_" : name.c_str(),
                                                element_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (attribute >= 0) {
        if (count > 0) H5Awrite(attribute, element_type, elements.data(type));
        H5Aclose(attribute);
      }
    }
    H5Tclose(element_type);
    H5Sclose(space);
  }
  H5Pclose(links);
}

const fs::path& scratch_file() {
  static const gnssguard::fuzz::ScratchFolder folder("schema");
  static const fs::path file = folder.path() / "input.h5";
  return file;
}

void read_with_stage_reader(Reader reader, const fs::path& path) {
  switch (reader) {
    case kReadLabel:
      (void)gnssguard::read_label_file(path);
      break;
    case kReadAligned:
      (void)gnssguard::read_aligned_file(path);
      break;
    case kReadIngest: {
      // What gnssguard-align does with its input before aligning: every segment's streams.
      gnssguard::IngestFileReader file(path);
      for (const std::string& name : file.segment_names()) (void)file.read_segment(name);
      break;
    }
    default:
      (void)gnssguard::read_provenance(path);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // failed records are skipped, not printed
  ByteStream bytes(data, size);
  const auto reader = static_cast<Reader>(bytes.next() % kReaderCount);
  const hid_t file = H5Fcreate(scratch_file().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) __builtin_trap();  // the temp folder is unusable: stop rather than report nonsense
  while (!bytes.empty()) add_record(file, bytes);
  H5Fclose(file);
  try {
    read_with_stage_reader(reader, scratch_file());
  } catch (const gnssguard::Error&) {
    // rejected with file, dataset and reason: the expected outcome
  }
  // A reader that leaves an HDF5 object open keeps the file open after it returns (a leak in a
  // long-running report over many files, and the next H5Fcreate of this path would fail).
  // (Datatypes are left out: the HDF5 C++ library keeps its predefined types open for good.)
  constexpr unsigned kFileObjects = H5F_OBJ_FILE | H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_ATTR;
  if (H5Fget_obj_count(H5F_OBJ_ALL, kFileObjects) != 0) __builtin_trap();
  return 0;
}
