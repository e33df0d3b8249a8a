// Parsing the header dict of a .npy file, a Python literal, without evaluating it.
#include "io/npy_header.hpp"

#include <fmt/format.h>

#include <limits>
#include <optional>

#include "io/npy_format.hpp"

namespace gnssguard::npy {
namespace {

// Largest dimension accepted: an Eigen::Index must hold it.
constexpr std::size_t kMaxDimension = static_cast<std::size_t>(std::numeric_limits<std::ptrdiff_t>::max());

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

}  // namespace

HeaderFields parse_header_dict(std::string_view text, const std::string& source) {
  return HeaderParser(text, source).parse();
}

}  // namespace gnssguard::npy
