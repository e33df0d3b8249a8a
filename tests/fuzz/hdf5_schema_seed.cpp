// Seed encoder for fuzz_hdf5_schema: turns a real gnssguard HDF5 file (label.h5, align.h5,
// ingest.h5) into the record bytes of hdf5_schema.hpp, so the fuzzer starts from the schemas the
// stages really write (extents cut to 16, times made strictly increasing) and mutates from there.
// The files come from running ingest, align and label on the real comma2k19 segment.
//   fuzz_hdf5_schema_seed DATA_ROOT CORPUS_DIR
#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "align/align.hpp"
#include "core/provenance.hpp"
#include "hdf5_schema.hpp"
#include "ingest/ingest_file.hpp"
#include "label/label.hpp"

namespace {
namespace fs = std::filesystem;
using namespace gnssguard::fuzz;

std::vector<std::uint8_t> output;

int name_index(const std::string& name) {
  const auto& vocabulary = names();
  const auto found = std::find(vocabulary.begin(), vocabulary.end(), name);
  return found == vocabulary.end() ? -1 : static_cast<int>(found - vocabulary.begin());
}

// The path bytes of an object ("segments/0/gap"), or false when a level is not in the vocabulary.
bool encode_path(const std::string& path, std::vector<std::uint8_t>& bytes) {
  std::vector<std::uint8_t> levels;
  std::stringstream stream(path);
  std::string level;
  while (std::getline(stream, level, '/')) {
    if (level.empty()) continue;
    const int index = name_index(level);
    if (index < 0) return false;
    levels.push_back(static_cast<std::uint8_t>(index));
  }
  if (levels.empty()) levels.push_back(static_cast<std::uint8_t>(name_index("")));  // the root
  if (levels.size() > 4) return false;
  bytes.push_back(static_cast<std::uint8_t>(levels.size() - 1));
  bytes.insert(bytes.end(), levels.begin(), levels.end());
  return true;
}

int element_type(hid_t type) {
  const std::size_t size = H5Tget_size(type);
  switch (H5Tget_class(type)) {
    case H5T_FLOAT:
      return size == 4 ? kFloat32 : kFloat64;
    case H5T_INTEGER:
      return size == 1 ? kUint8 : size == 4 ? kInt32 : kInt64;
    case H5T_STRING:
      return H5Tis_variable_str(type) > 0 ? kVariableString : kFixedString;
    default:
      return -1;
  }
}

// Variable-length string values as vocabulary indices (unknown strings become ""), else ascending.
void encode_values(hid_t object, bool attribute, hid_t space, int type, std::vector<std::uint8_t>& bytes) {
  const auto count = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  if (type != kVariableString || count == 0) {
    for (std::size_t i = 0; i < count; ++i) bytes.push_back(kAscendingValueByte);
    return;
  }
  std::vector<char*> values(count);
  const hid_t memory = H5Tcopy(H5T_C_S1);
  H5Tset_size(memory, H5T_VARIABLE);
  const herr_t status = attribute ? H5Aread(object, memory, values.data())
                                  : H5Dread(object, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  for (char* value : values) {
    const int index = status >= 0 && value ? name_index(value) : -1;
    bytes.push_back(static_cast<std::uint8_t>(index >= 0 ? index : name_index("")));
  }
  if (status >= 0) H5Dvlen_reclaim(memory, space, H5P_DEFAULT, values.data());
  H5Tclose(memory);
}

// The extents of `space`, cut so that the encoded file stays small.
std::vector<hsize_t> cut_extents(hid_t space, int max_rank) {
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> extents(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, extents.data(), nullptr);
  if (static_cast<int>(extents.size()) > max_rank) extents.resize(static_cast<std::size_t>(max_rank));
  for (hsize_t& extent : extents) extent = std::min<hsize_t>(extent, kMaxExtent);
  return extents;
}

herr_t encode_attribute(hid_t object, const char* name, const H5A_info_t*, void* object_path) {
  std::vector<std::uint8_t> bytes = {kAttribute};
  const int name_byte = name_index(name);
  if (name_byte < 0 || !encode_path(*static_cast<const std::string*>(object_path), bytes)) return 0;
  const hid_t attribute = H5Aopen(object, name, H5P_DEFAULT);
  const hid_t type = H5Aget_type(attribute);
  const hid_t space = H5Aget_space(attribute);
  const int element = element_type(type);
  std::vector<hsize_t> extents = cut_extents(space, 1);
  if (element >= 0) {
    if (!extents.empty()) extents[0] = std::min<hsize_t>(extents[0], 4);
    bytes.push_back(static_cast<std::uint8_t>(name_byte));
    bytes.push_back(static_cast<std::uint8_t>(element));
    bytes.push_back(static_cast<std::uint8_t>(extents.empty() ? 0 : extents[0]));
    const hid_t cut_space =
        extents.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, extents.data(), nullptr);
    if (extents.empty() || extents[0] == static_cast<hsize_t>(H5Sget_simple_extent_npoints(space))) {
      encode_values(attribute, true, space, element, bytes);
    } else {
      encode_values(attribute, false, cut_space, kFloat64, bytes);  // cut: ascending placeholders
    }
    H5Sclose(cut_space);
    output.insert(output.end(), bytes.begin(), bytes.end());
  }
  H5Sclose(space);
  H5Tclose(type);
  H5Aclose(attribute);
  return 0;
}

void encode_attributes(hid_t file, const std::string& path) {
  const hid_t object = H5Oopen(file, path.c_str(), H5P_DEFAULT);
  std::string object_path = path;
  H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, nullptr, encode_attribute, &object_path);
  H5Oclose(object);
}

herr_t encode_object(hid_t file, const char* name, const H5L_info_t*, void*) {
  H5O_info_t info;
  if (H5Oget_info_by_name2(file, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return 0;
  std::vector<std::uint8_t> bytes;
  if (info.type == H5O_TYPE_GROUP) {
    bytes.push_back(kGroup);
    if (!encode_path(name, bytes)) return 0;
  } else if (info.type == H5O_TYPE_DATASET) {
    bytes.push_back(kDataset);
    if (!encode_path(name, bytes)) return 0;
    const hid_t dataset = H5Dopen2(file, name, H5P_DEFAULT);
    const hid_t type = H5Dget_type(dataset);
    const hid_t space = H5Dget_space(dataset);
    const int element = element_type(type);
    const std::vector<hsize_t> extents = cut_extents(space, 3);
    if (element >= 0) {
      bytes.push_back(static_cast<std::uint8_t>(element));
      bytes.push_back(static_cast<std::uint8_t>(extents.size()));
      for (hsize_t extent : extents) bytes.push_back(static_cast<std::uint8_t>(extent));
      const hid_t cut_space =
          extents.empty() ? H5Screate(H5S_SCALAR)
                          : H5Screate_simple(static_cast<int>(extents.size()), extents.data(), nullptr);
      encode_values(dataset, false, cut_space, element == kVariableString ? kFloat64 : element, bytes);
      H5Sclose(cut_space);
    }
    H5Sclose(space);
    H5Tclose(type);
    H5Dclose(dataset);
    if (element < 0) return 0;
  } else {
    return 0;
  }
  output.insert(output.end(), bytes.begin(), bytes.end());
  encode_attributes(file, name);
  return 0;
}

// The seed bytes for `reader` reading `path`.
std::vector<std::uint8_t> encode_file(Reader reader, const fs::path& path) {
  output = {static_cast<std::uint8_t>(reader)};
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot open " + path.string());
  encode_attributes(file, "/");
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, encode_object, nullptr);
  H5Fclose(file);
  return output;
}

void write_seed(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s DATA_ROOT CORPUS_DIR\n", argv[0]);
    return 2;
  }
  try {
    const fs::path corpus = argv[2];
    const fs::path files = corpus / "real-files";
    fs::create_directories(files);
    // ingest -> align -> label on the real segment, as the driver runs them (fractions split: the
    // one-minute segment is too short for the paper's 4500/1487 counts).
    const gnssguard::Provenance provenance = gnssguard::make_provenance("seed", "", 0, {});
    gnssguard::run_ingest(argv[1], files / "ingest.h5", {}, provenance, [](const std::string&) {});
    gnssguard::run_align(files / "ingest.h5", files / "align.h5", {}, provenance);
    gnssguard::LabelOptions label_options;
    label_options.split = gnssguard::LabelSplit::fractions;
    const gnssguard::LabelSet labels =
        gnssguard::make_labels(gnssguard::read_aligned_file(files / "align.h5"), label_options, "");
    gnssguard::write_label_file(files / "label.h5", labels, label_options.settings_record(), provenance);
    // Each reader on its own file, then files from another stage (align.h5 where label.h5 belongs...).
    write_seed(corpus / "ingest_as_ingest", encode_file(kReadIngest, files / "ingest.h5"));
    write_seed(corpus / "align_as_align", encode_file(kReadAligned, files / "align.h5"));
    write_seed(corpus / "label_as_label", encode_file(kReadLabel, files / "label.h5"));
    write_seed(corpus / "label_as_provenance", encode_file(kReadProvenance, files / "label.h5"));
    write_seed(corpus / "align_as_label", encode_file(kReadLabel, files / "align.h5"));
    write_seed(corpus / "label_as_align", encode_file(kReadAligned, files / "label.h5"));
    write_seed(corpus / "ingest_as_align", encode_file(kReadAligned, files / "ingest.h5"));
    fs::remove_all(files);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", argv[0], error.what());
    return 1;
  }
  return 0;
}
