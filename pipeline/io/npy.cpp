// NumPy .npy reading and writing (numpy/lib/format.py, NEP 1): magic, version, header dict, data.
#include "io/npy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>
#include <system_error>

#include "core/error.hpp"

namespace gnssguard {
namespace {

constexpr std::uint8_t kMagic[6] = {0x93, 'N', 'U', 'M', 'P', 'Y'};
constexpr std::size_t kMagicLength = 6;
constexpr std::size_t kArrayAlign = 64;        // numpy ARRAY_ALIGN
constexpr std::size_t kGrowthAxisDigits = 21;  // numpy GROWTH_AXIS_MAX_DIGITS (numpy >= 1.23)
// Largest dimension accepted: an Eigen::Index must hold it.
constexpr std::size_t kMaxDimension = static_cast<std::size_t>(std::numeric_limits<std::ptrdiff_t>::max());

[[noreturn]] void fail(const std::string& source, const std::string& reason) {
  throw DataError(source, "", reason);
}

// ---------------------------------------------------------------------------------------------
// Header dict: a Python literal such as {'descr': '<f8', 'fortran_order': False, 'shape': (3,), }

struct HeaderFields {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::size_t> shape;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string trimmed(std::string_view text) {
  std::size_t begin = 0;
  std::size_t end = text.size();
  while (begin < end && is_space(text[begin])) ++begin;
  while (end > begin && is_space(text[end - 1])) --end;
  return std::string(text.substr(begin, end - begin));
}

// Parses a quoted Python string literal ('..' or ".."); nullopt when `text` is not exactly one.
std::optional<std::string> unquote(std::string_view text) {
  if (text.size() < 2 || (text.front() != '\'' && text.front() != '"') || text.back() != text.front()) {
    return std::nullopt;
  }
  std::string out;
  for (std::size_t i = 1; i + 1 < text.size(); ++i) {
    char c = text[i];
    if (c == text.front()) return std::nullopt;  // the closing quote came early
    if (c == '\\') {
      if (i + 2 >= text.size()) return std::nullopt;
      c = text[++i];
    }
    out += c;
  }
  return out;
}

// Parses "(579, 6)", "(4974,)", "()"; nullopt for anything that is not a tuple of integers.
std::optional<std::vector<std::size_t>> parse_shape_tuple(std::string_view text) {
  if (text.size() < 2 || text.front() != '(' || text.back() != ')') return std::nullopt;
  std::vector<std::size_t> dims;
  std::size_t i = 1;
  const std::size_t end = text.size() - 1;
  bool trailing_comma = false;
  while (true) {
    while (i < end && is_space(text[i])) ++i;
    if (i == end) break;
    if (text[i] < '0' || text[i] > '9') return std::nullopt;
    std::size_t dim = 0;
    while (i < end && text[i] >= '0' && text[i] <= '9') {
      const auto digit = static_cast<std::size_t>(text[i] - '0');
      if (dim > (kMaxDimension - digit) / 10) return std::nullopt;  // does not fit
      dim = dim * 10 + digit;
      ++i;
    }
    dims.push_back(dim);
    while (i < end && is_space(text[i])) ++i;
    trailing_comma = i < end && text[i] == ',';
    if (i == end) break;
    if (!trailing_comma) return std::nullopt;
    ++i;
  }
  if (dims.size() == 1 && !trailing_comma) return std::nullopt;  // "(5)" is an int, not a tuple
  return dims;
}

class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  HeaderFields parse() {
    skip_space();
    expect('{');
    bool have_descr = false, have_order = false, have_shape = false;
    HeaderFields fields;
    while (true) {
      skip_space();
      if (peek() == '}') break;
      const std::string key = parse_key();
      skip_space();
      expect(':');
      const std::string value = scan_value();
      if (key == "descr") {
        mark_once(have_descr, key);
        fields.descr = descr_from(value);
      } else if (key == "fortran_order") {
        mark_once(have_order, key);
        if (value != "True" && value != "False") {
          bad(fmt::format("fortran_order must be True or False, found '{}'", value));
        }
        fields.fortran_order = value == "True";
      } else if (key == "shape") {
        mark_once(have_shape, key);
        auto dims = parse_shape_tuple(value);
        if (!dims) bad(fmt::format("cannot parse shape '{}'", value));
        fields.shape = std::move(*dims);
      } else {
        bad(fmt::format("unexpected key '{}'", key));
      }
      skip_space();
      if (peek() == ',') {
        ++pos_;
      } else if (peek() != '}') {
        bad(fmt::format("expected ',' or '}}' after the value of '{}'", key));
      }
    }
    ++pos_;  // '}'
    skip_space();
    if (pos_ != text_.size()) bad("unexpected text after '}'");
    if (!have_descr) bad("missing key 'descr'");
    if (!have_order) bad("missing key 'fortran_order'");
    if (!have_shape) bad("missing key 'shape'");
    return fields;
  }

 private:
  [[noreturn]] void bad(const std::string& what) const { fail(source_, "bad header: " + what); }

  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }
  void expect(char c) {
    if (peek() != c || pos_ >= text_.size()) bad(fmt::format("expected '{}' at offset {}", c, pos_));
    ++pos_;
  }
  void mark_once(bool& seen, const std::string& key) const {
    if (seen) bad(fmt::format("duplicate key '{}'", key));
    seen = true;
  }

  std::string parse_key() {
    const std::size_t begin = pos_;
    const char quote = peek();
    if (quote != '\'' && quote != '"') bad(fmt::format("expected a quoted key at offset {}", pos_));
    ++pos_;
    while (pos_ < text_.size() && text_[pos_] != quote) pos_ += text_[pos_] == '\\' ? 2 : 1;
    if (pos_ >= text_.size()) bad("unterminated string");
    ++pos_;
    auto key = unquote(text_.substr(begin, pos_ - begin));
    if (!key) bad(fmt::format("cannot parse key at offset {}", begin));
    return *key;
  }

  // The raw text of one value: up to the ',' or '}' at bracket depth 0, outside quotes.
  std::string scan_value() {
    const std::size_t begin = pos_;
    int depth = 0;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\'' || c == '"') {
        ++pos_;
        while (pos_ < text_.size() && text_[pos_] != c) pos_ += text_[pos_] == '\\' ? 2 : 1;
        if (pos_ >= text_.size()) bad("unterminated string");
      } else if (c == '(' || c == '[' || c == '{') {
        ++depth;
      } else if (c == ')' || c == ']' || c == '}') {
        if (depth == 0) {
          if (c == '}') break;
          bad(fmt::format("unbalanced '{}' at offset {}", c, pos_));
        }
        --depth;
      } else if (c == ',' && depth == 0) {
        break;
      }
      ++pos_;
    }
    if (pos_ >= text_.size()) bad("unterminated dict (no closing '}')");
    std::string value = trimmed(text_.substr(begin, pos_ - begin));
    if (value.empty()) bad(fmt::format("empty value at offset {}", begin));
    return value;
  }

  std::string descr_from(const std::string& value) const {
    auto descr = unquote(value);
    if (!descr) fail(source_, fmt::format("unsupported dtype '{}'", value));
    return *descr;
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
};

// ---------------------------------------------------------------------------------------------
// dtype strings

struct DtypeInfo {
  NpyDtype dtype = NpyDtype::kFloat64;
  std::size_t item_size = 8;
  bool big_endian = false;
};

// The numeric element types: numpy code, bytes, how the writer marks the byte order, and the range
// (and integrality) a value must have to be written.
struct NumericType {
  NpyDtype dtype;
  const char* code;
  std::size_t item_size;
  char write_order;
  double low;
  double high;
  bool integral;
};
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFloatMax = std::numeric_limits<float>::max();
constexpr NumericType kNumericTypes[] = {
    {NpyDtype::kFloat64, "f8", 8, '<', -kInf, kInf, false},
    {NpyDtype::kFloat32, "f4", 4, '<', -kFloatMax, kFloatMax, false},
    // -2^63 fits in int64, 2^63 does not: the high bound is the largest double below 2^63.
    {NpyDtype::kInt64, "i8", 8, '<', -9223372036854775808.0, 9223372036854774784.0, true},
    {NpyDtype::kInt32, "i4", 4, '<', -2147483648.0, 2147483647.0, true},
    {NpyDtype::kUInt8, "u1", 1, '|', 0.0, 255.0, true},
    {NpyDtype::kBool, "b1", 1, '|', 0.0, 1.0, true},
};

const NumericType& numeric_type(NpyDtype dtype) {
  for (const NumericType& type : kNumericTypes) {
    if (type.dtype == dtype) return type;
  }
  throw std::invalid_argument("numeric_type: kBytes is not numeric");
}

DtypeInfo parse_descr(const std::string& descr, const std::string& source) {
  auto unsupported = [&]() -> DtypeInfo { fail(source, fmt::format("unsupported dtype '{}'", descr)); };
  if (descr.size() < 3) return unsupported();
  const char order = descr[0];
  if (order != '<' && order != '>' && order != '|' && order != '=') return unsupported();
  const std::string code = descr.substr(1);
  const bool big_endian = order == '>';  // '=' and '|' mean native, which is little endian here
  for (const NumericType& type : kNumericTypes) {
    if (code == type.code) return {type.dtype, type.item_size, big_endian && type.item_size > 1};
  }
  if (code[0] != 'S' || code.size() > 19) return unsupported();  // 18 digits cannot overflow
  std::size_t length = 0;
  for (std::size_t i = 1; i < code.size(); ++i) {
    if (code[i] < '0' || code[i] > '9') return unsupported();
    length = length * 10 + static_cast<std::size_t>(code[i] - '0');
  }
  if (length == 0) return unsupported();
  return {NpyDtype::kBytes, length, false};
}

// ---------------------------------------------------------------------------------------------
// data

std::uint64_t load_unsigned(const std::uint8_t* bytes, std::size_t size, bool big_endian) {
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const std::size_t shift = 8 * (big_endian ? size - 1 - i : i);
    value |= static_cast<std::uint64_t>(bytes[i]) << shift;
  }
  return value;
}

double decode_number(const std::uint8_t* bytes, const DtypeInfo& info) {
  const std::uint64_t raw = load_unsigned(bytes, info.item_size, info.big_endian);
  switch (info.dtype) {
    case NpyDtype::kFloat64:
      return std::bit_cast<double>(raw);
    case NpyDtype::kFloat32:
      return static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(raw)));
    case NpyDtype::kInt64:
      return static_cast<double>(std::bit_cast<std::int64_t>(raw));
    case NpyDtype::kInt32:
      return static_cast<double>(std::bit_cast<std::int32_t>(static_cast<std::uint32_t>(raw)));
    case NpyDtype::kUInt8:
      return static_cast<double>(raw);
    case NpyDtype::kBool:
      return raw != 0 ? 1.0 : 0.0;
    case NpyDtype::kBytes:
      break;
  }
  return 0.0;
}

std::string decode_string(const std::uint8_t* bytes, std::size_t length) {
  std::size_t end = length;
  while (end > 0 && bytes[end - 1] == 0) --end;
  return std::string(reinterpret_cast<const char*>(bytes), end);
}

// Destination (row-major) index of the k-th element stored in the file.
std::size_t row_major_index(std::size_t k, std::size_t rows, std::size_t cols, bool fortran_order) {
  if (!fortran_order || cols == 1 || rows == 0) return k;
  return (k % rows) * cols + k / rows;
}

NpyArray decode_data(std::span<const std::uint8_t> data, const HeaderFields& header, const DtypeInfo& info,
                     std::size_t count) {
  NpyArray array;
  array.dtype = info.dtype;
  array.shape = header.shape;
  const std::size_t rows = array.rows();
  const std::size_t cols = array.cols();
  const bool fortran = header.fortran_order && header.shape.size() == 2;
  if (info.dtype == NpyDtype::kBytes) {
    array.bytes_length = info.item_size;
    array.strings.resize(count);
    for (std::size_t k = 0; k < count; ++k) {
      array.strings[row_major_index(k, rows, cols, fortran)] =
          decode_string(data.data() + k * info.item_size, info.item_size);
    }
    return array;
  }
  array.values.resize(count);
  if (info.dtype == NpyDtype::kFloat64 && !info.big_endian && !fortran &&
      std::endian::native == std::endian::little) {
    if (count > 0) std::memcpy(array.values.data(), data.data(), count * 8);  // the common case, as stored
    return array;
  }
  for (std::size_t k = 0; k < count; ++k) {
    array.values[row_major_index(k, rows, cols, fortran)] =
        decode_number(data.data() + k * info.item_size, info);
  }
  return array;
}

// Number of elements, or nullopt on overflow.
std::optional<std::size_t> element_count(const std::vector<std::size_t>& shape) {
  std::size_t count = 1;
  for (std::size_t dim : shape) {
    if (dim != 0 && count > std::numeric_limits<std::size_t>::max() / dim) return std::nullopt;
    count *= dim;
  }
  return count;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::size_t NpyArray::rows() const { return shape.empty() ? 0 : shape[0]; }

std::size_t NpyArray::cols() const { return shape.size() == 2 ? shape[1] : 1; }

double NpyArray::at(std::size_t row, std::size_t col) const {
  if (row >= rows() || col >= cols() || row * cols() + col >= values.size()) {
    throw std::out_of_range(fmt::format("NpyArray::at({}, {}) outside shape {} holding {} values", row, col,
                                        npy_shape_string(shape), values.size()));
  }
  return values[row * cols() + col];
}

NpyArray parse_npy(std::span<const std::uint8_t> bytes, const std::string& source_name) {
  if (bytes.empty()) fail(source_name, "empty file (0 bytes)");
  const std::size_t magic_seen = std::min(bytes.size(), kMagicLength);
  if (!std::equal(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(magic_seen), kMagic)) {
    fail(source_name, "not a .npy file (bad magic)");
  }
  if (bytes.size() < kMagicLength + 2) {
    fail(source_name, fmt::format("truncated header: file has only {} bytes", bytes.size()));
  }
  const int major = bytes[6];
  const int minor = bytes[7];
  if ((major != 1 && major != 2 && major != 3) || minor != 0) {
    fail(source_name, fmt::format("unsupported format version {}.{}", major, minor));
  }
  const std::size_t length_size = major == 1 ? 2 : 4;
  const std::size_t prefix = kMagicLength + 2 + length_size;
  if (bytes.size() < prefix) {
    fail(source_name,
         fmt::format("truncated header: expected {} prefix bytes, found {}", prefix, bytes.size()));
  }
  const auto header_length = static_cast<std::size_t>(load_unsigned(bytes.data() + 8, length_size, false));
  const std::size_t after_prefix = bytes.size() - prefix;
  if (header_length > after_prefix) {
    fail(source_name,
         fmt::format("truncated header: expected {} bytes, found {}", header_length, after_prefix));
  }
  const std::string_view header_text(reinterpret_cast<const char*>(bytes.data() + prefix), header_length);
  const HeaderFields header = HeaderParser(header_text, source_name).parse();
  const DtypeInfo info = parse_descr(header.descr, source_name);
  if (header.shape.empty()) fail(source_name, "0-D arrays are not supported");
  if (header.shape.size() > 2) {
    fail(source_name, fmt::format("{}-D arrays are not supported", header.shape.size()));
  }

  const std::string what = fmt::format("shape {} of {}", npy_shape_string(header.shape), header.descr);
  const auto count = element_count(header.shape);
  if (!count || *count > std::numeric_limits<std::size_t>::max() / info.item_size) {
    fail(source_name, fmt::format("bad header: {} is too large (size overflows)", what));
  }
  const std::size_t needed = *count * info.item_size;
  const std::size_t found = after_prefix - header_length;
  if (found < needed) {
    fail(source_name, fmt::format("truncated data: {} needs {} bytes, found {}", what, needed, found));
  }
  if (found > needed) {
    fail(source_name,
         fmt::format("trailing bytes after the data: {} needs {} bytes, found {}", what, needed, found));
  }
  return decode_data(bytes.subspan(prefix + header_length), header, info, *count);
}

NpyArray read_npy(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(source, "cannot open file");
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) fail(source, fmt::format("cannot read file size: {}", error.message()));
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) {
    fail(source, fmt::format("read error: expected {} bytes, read {}", size, in.gcount()));
  }
  return parse_npy(bytes, source);
}

// ---------------------------------------------------------------------------------------------
// writer

namespace {

void store_unsigned_le(std::vector<std::uint8_t>& out, std::uint64_t value, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}

void append_number(std::vector<std::uint8_t>& out, const NumericType& type, double value, std::size_t index) {
  const bool in_range =
      (value >= type.low && value <= type.high) || (!type.integral && !std::isfinite(value));
  if (!in_range || (type.integral && std::trunc(value) != value)) {
    fail("",
         fmt::format("cannot store value {} at index {} as {}{}", value, index, type.write_order, type.code));
  }
  std::uint64_t raw = 0;
  if (type.dtype == NpyDtype::kFloat64) {
    raw = std::bit_cast<std::uint64_t>(value);
  } else if (type.dtype == NpyDtype::kFloat32) {
    raw = std::bit_cast<std::uint32_t>(static_cast<float>(value));
  } else {
    raw = static_cast<std::uint64_t>(static_cast<std::int64_t>(value));  // two's complement, low bytes kept
  }
  store_unsigned_le(out, raw, type.item_size);
}

void validate_for_writing(const NpyArray& array) {
  if (array.shape.empty() || array.shape.size() > 2) {
    fail("", fmt::format("cannot write a {}-D array (only 1-D and 2-D)", array.shape.size()));
  }
  const auto count = element_count(array.shape);
  const bool bytes = array.dtype == NpyDtype::kBytes;
  const std::size_t held = bytes ? array.strings.size() : array.values.size();
  if (!count || *count != held) {
    fail("", fmt::format("shape {} needs {} {}, found {}", npy_shape_string(array.shape),
                         count ? std::to_string(*count) : "too many", bytes ? "strings" : "values", held));
  }
  if (!bytes) return;
  if (array.bytes_length == 0) fail("", "bytes_length of an S<n> array must be at least 1, found 0");
  for (std::size_t i = 0; i < array.strings.size(); ++i) {
    if (array.strings[i].size() > array.bytes_length) {
      fail("", fmt::format("string at index {} has {} bytes, more than bytes_length {}", i,
                           array.strings[i].size(), array.bytes_length));
    }
  }
}

std::string header_text(const NpyArray& array) {
  // numpy sorts the keys and leaves room for the first axis to grow to 21 digits (numpy >= 1.23).
  std::string text = fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}", npy_descr(array),
                                 npy_shape_string(array.shape));
  const std::size_t first_axis_digits = std::to_string(array.shape[0]).size();
  if (first_axis_digits < kGrowthAxisDigits) text.append(kGrowthAxisDigits - first_axis_digits, ' ');
  const std::size_t unpadded = kMagicLength + 2 + 2 + text.size() + 1;  // +1 for the final '\n'
  text.append(kArrayAlign - unpadded % kArrayAlign, ' ');               // numpy pads 64 when aligned
  text += '\n';
  return text;
}

}  // namespace

std::string npy_descr(const NpyArray& array) {
  if (array.dtype == NpyDtype::kBytes) return fmt::format("|S{}", array.bytes_length);
  const NumericType& type = numeric_type(array.dtype);
  return fmt::format("{}{}", type.write_order, type.code);
}

std::string npy_shape_string(const std::vector<std::size_t>& shape) {
  if (shape.size() == 1) return fmt::format("({},)", shape[0]);
  return fmt::format("({})", fmt::join(shape, ", "));
}

std::vector<std::uint8_t> serialize_npy(const NpyArray& array) {
  validate_for_writing(array);
  const std::string header = header_text(array);
  if (header.size() > std::numeric_limits<std::uint16_t>::max()) fail("", "header longer than 65535 bytes");
  std::vector<std::uint8_t> out(std::begin(kMagic), std::end(kMagic));
  out.push_back(1);
  out.push_back(0);
  store_unsigned_le(out, header.size(), 2);
  out.insert(out.end(), header.begin(), header.end());
  if (array.dtype == NpyDtype::kBytes) {
    out.reserve(out.size() + array.strings.size() * array.bytes_length);
    for (const std::string& s : array.strings) {
      out.insert(out.end(), s.begin(), s.end());
      out.insert(out.end(), array.bytes_length - s.size(), 0);
    }
    return out;
  }
  const NumericType& type = numeric_type(array.dtype);
  out.reserve(out.size() + array.values.size() * type.item_size);
  for (std::size_t i = 0; i < array.values.size(); ++i) append_number(out, type, array.values[i], i);
  return out;
}

void write_npy(const std::filesystem::path& path, const NpyArray& array) {
  const std::string source = path.string();
  std::vector<std::uint8_t> bytes;
  try {
    bytes = serialize_npy(array);
  } catch (const DataError& error) {
    fail(source, error.reason());
  }
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) fail(source, fmt::format("cannot create file '{}'", temporary.string()));
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      fail(source, "write error");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    fail(source, fmt::format("cannot rename temporary file: {}", error.message()));
  }
}

NpyArray make_npy_float64(std::vector<double> values, std::vector<std::size_t> shape) {
  NpyArray array;
  array.values = std::move(values);
  array.shape = std::move(shape);
  validate_for_writing(array);
  return array;
}

NpyArray make_npy_bytes(std::vector<std::string> strings, std::vector<std::size_t> shape) {
  NpyArray array;
  array.dtype = NpyDtype::kBytes;
  array.bytes_length = 1;
  for (const std::string& s : strings) array.bytes_length = std::max(array.bytes_length, s.size());
  array.strings = std::move(strings);
  array.shape = std::move(shape);
  validate_for_writing(array);
  return array;
}

Eigen::MatrixXd npy_to_matrix(const NpyArray& array) {
  if (array.dtype == NpyDtype::kBytes)
    throw std::invalid_argument("npy_to_matrix: an S<n> array is not numeric");
  const auto rows = static_cast<Eigen::Index>(array.rows());
  const auto cols = static_cast<Eigen::Index>(array.cols());
  if (static_cast<std::size_t>(rows * cols) != array.values.size()) {
    throw std::invalid_argument(fmt::format("npy_to_matrix: shape {} does not hold {} values",
                                            npy_shape_string(array.shape), array.values.size()));
  }
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(array.values.data(), rows, cols);
}

Eigen::VectorXd npy_column(const NpyArray& array, std::size_t col) {
  if (col >= array.cols()) {
    throw std::out_of_range(
        fmt::format("npy_column: column {} outside shape {}", col, npy_shape_string(array.shape)));
  }
  Eigen::VectorXd column(static_cast<Eigen::Index>(array.rows()));
  for (std::size_t r = 0; r < array.rows(); ++r) column[static_cast<Eigen::Index>(r)] = array.at(r, col);
  return column;
}

}  // namespace gnssguard
