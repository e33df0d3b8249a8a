// SHA-256 digests (OpenSSL's EVP interface) of bytes, of files, and incrementally of anything
// streamed piece by piece, such as a folder listing too large to build as one string.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

struct evp_md_ctx_st;  // OpenSSL's EVP_MD_CTX, kept out of this header

namespace gnssguard {

class Sha256 {
 public:
  Sha256();
  void update(std::string_view bytes) { update(bytes.data(), bytes.size()); }
  void update(const void* data, std::size_t size);
  /// The digest as 64 lowercase hex digits; the hasher is finished afterwards.
  std::string hex();

 private:
  std::unique_ptr<evp_md_ctx_st, void (*)(evp_md_ctx_st*)> context_;
};

std::string sha256_hex(std::string_view bytes);
/// SHA-256 of a file's contents; a missing file is a DataError naming it.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace gnssguard
