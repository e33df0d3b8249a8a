// Listings of files and folders by content, and the record an output keeps of its own.
#include "core/content_listing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/sha256.hpp"

namespace gnssguard {
namespace {

// One folder at a time, its entries sorted by name, so memory stays at the largest folder's listing
// however many segments lie below. Paths are built up on the way down (std::filesystem::relative
// would canonicalise both paths, with system calls, for every file).
void list_folder(const std::filesystem::path& folder, const std::filesystem::path& relative_folder,
                 std::string& listing) {
  std::error_code error;
  std::vector<std::filesystem::directory_entry> entries;
  for (auto it = std::filesystem::directory_iterator(folder, error);
       !error && it != std::filesystem::directory_iterator(); it.increment(error)) {
    entries.push_back(*it);
  }
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.path().filename() < b.path().filename(); });
  for (const auto& entry : entries) {
    const std::filesystem::path relative_path = relative_folder / entry.path().filename();
    if (entry.is_directory(error) && !entry.is_symlink(error)) {  // no loops through links
      list_folder(entry.path(), relative_path, listing);
    } else if (entry.is_regular_file(error) && entry.path().filename() != content_record_name()) {
      listing += fmt::format("{}\t{}\t{}\n", relative_path.string(), entry.file_size(error),
                             sha256_file(entry.path()));
    }
  }
}

}  // namespace

std::string content_listing(const std::filesystem::path& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    std::string listing;
    list_folder(path, {}, listing);
    return listing;
  }
  if (!std::filesystem::exists(path, error)) return "missing\n";
  return fmt::format("{}\t{}\t{}\n", path.filename().string(), std::filesystem::file_size(path, error),
                     sha256_file(path));
}

std::filesystem::path content_record_path(const std::filesystem::path& output, bool output_is_folder) {
  if (output_is_folder) return output / content_record_name();
  std::filesystem::path record = output;
  record += ".sha256";
  return record;
}

bool content_record_matches(const std::filesystem::path& output, bool output_is_folder) {
  std::ifstream in(content_record_path(output, output_is_folder), std::ios::binary);
  if (!in) return false;
  const std::string recorded{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return recorded == content_listing(output);
}

}  // namespace gnssguard
