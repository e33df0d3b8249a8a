// The header dict of a .npy file: a Python literal such as
// {'descr': '<f8', 'fortran_order': False, 'shape': (3,), } (numpy/lib/format.py).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace gnssguard::npy {

struct HeaderFields {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::size_t> shape;
};

/// Parses the dict; DataError(source, "", "bad header: ...") for anything numpy would not write
/// (a missing, duplicate or unknown key, a bad value, text after the '}').
HeaderFields parse_header_dict(std::string_view text, const std::string& source);

}  // namespace gnssguard::npy
