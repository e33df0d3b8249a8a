// What an output or a data folder holds, as text: every file's relative path, size and SHA-256.
// Outputs record it beside themselves when their stage ends, and the up-to-date check re-makes an
// output whose listing no longer matches (an edited, truncated or deleted file); data folders are
// fingerprinted by the digest of the same listing, so an edit that keeps size and mtime is seen.
#pragma once

#include <filesystem>
#include <string>

namespace gnssguard {

/// For a file, one line "<name>\t<size>\t<sha256>"; for a folder, one such line per regular file
/// below it (path relative to the folder, sorted by name folder by folder, symlinked folders not
/// followed), leaving out content_record_name() files. Reads every byte: see docs/reliability.md
/// for what that costs. "missing\n" for a path that does not exist.
std::string content_listing(const std::filesystem::path& path);

/// The name of the record in a folder output (left out of listings).
inline constexpr const char* content_record_name() { return ".contents.sha256"; }

/// Where the listing of `output` is recorded: <output>.sha256 beside a file, or
/// <output>/.contents.sha256 inside a folder.
std::filesystem::path content_record_path(const std::filesystem::path& output, bool output_is_folder);

/// True when the record of `output` exists and equals the output's listing now.
bool content_record_matches(const std::filesystem::path& output, bool output_is_folder);

}  // namespace gnssguard
