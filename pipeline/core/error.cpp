// One-line formatting of gnssguard errors.
#include "core/error.hpp"

#include <utility>

namespace gnssguard {
namespace {

std::string one_line(const std::string& file, const std::string& dataset, const std::string& reason) {
  std::string line;
  for (const std::string* part : {&file, &dataset}) {
    if (!part->empty()) {
      line += *part;
      line += ": ";
    }
  }
  return line + reason;
}

}  // namespace

Error::Error(std::string file, std::string dataset, std::string reason)
    : std::runtime_error(one_line(file, dataset, reason)),
      file_(std::move(file)),
      dataset_(std::move(dataset)),
      reason_(std::move(reason)) {}

}  // namespace gnssguard
