// The fields of one line of a delimited text (CSV routes, the Slurm job table).
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace gnssguard {

/// Fields between `separator`s; a trailing separator gives a last, empty field ("a,b," is 3 fields).
inline std::vector<std::string> split_fields(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

}  // namespace gnssguard
