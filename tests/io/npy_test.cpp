// Tests of the .npy reader and writer: every supported variant, every malformed case by message,
// byte-identity with numpy 1.24 np.save, and the shapes of the real comma2k19 segment.
#include "io/npy.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/atomic_output.hpp"
#include "support/test_support.hpp"

namespace gnssguard {
namespace {

using Bytes = std::vector<std::uint8_t>;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A .npy file built by hand: magic, version major.0, little-endian header length (2 bytes for
// version 1, 4 otherwise), the header text as given (no padding added), then `data`.
Bytes npy_bytes(int major, const std::string& header, const Bytes& data = {}) {
  Bytes out = {0x93, 'N', 'U', 'M', 'P', 'Y', static_cast<std::uint8_t>(major), 0};
  const std::size_t length_size = major == 1 ? 2 : 4;
  for (std::size_t i = 0; i < length_size; ++i)
    out.push_back(static_cast<std::uint8_t>(header.size() >> (8 * i)));
  out.insert(out.end(), header.begin(), header.end());
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

Bytes f8_bytes(const std::vector<double>& values, bool big_endian = false) {
  Bytes out;
  for (double v : values) {
    const auto raw = std::bit_cast<std::uint64_t>(v);
    for (int i = 0; i < 8; ++i)
      out.push_back(static_cast<std::uint8_t>(raw >> (8 * (big_endian ? 7 - i : i))));
  }
  return out;
}

Bytes from_hex(const std::string& hex) {
  Bytes out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

std::string parse_error(const Bytes& bytes) {
  try {
    parse_npy(bytes, "seg/value");
  } catch (const DataError& error) {
    return error.what();
  }
  return "no error";
}

// ----------------------------------------------------------------------------------------------
// valid variants

TEST(NpyRead, ParsesLittleEndianFloat64TwoD) {
  const auto array = parse_npy(npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }\n",
                                         f8_bytes({1, 2, 3, 4, 5, 6})),
                               "x");
  EXPECT_EQ(array.dtype, NpyDtype::kFloat64);
  EXPECT_THAT(array.shape, ElementsAre(2, 3));
  EXPECT_EQ(array.rows(), 2u);
  EXPECT_EQ(array.cols(), 3u);
  EXPECT_EQ(array.at(1, 0), 4.0);
  EXPECT_EQ(array.at(0, 2), 3.0);
}

TEST(NpyRead, ParsesBigEndianFloat64) {
  const auto array = parse_npy(npy_bytes(1, "{'descr': '>f8', 'fortran_order': False, 'shape': (2,), }\n",
                                         f8_bytes({1.5, -1e300}, true)),
                               "x");
  EXPECT_THAT(array.values, ElementsAre(1.5, -1e300));
  EXPECT_EQ(array.cols(), 1u);
}

TEST(NpyRead, ParsesBigAndLittleEndianInt32AndFloat32) {
  const Bytes be_i4 = {0xff, 0xff, 0xff, 0xfe, 0x00, 0x00, 0x01, 0x00};
  EXPECT_THAT(
      parse_npy(npy_bytes(1, "{'descr': '>i4', 'fortran_order': False, 'shape': (2,)}", be_i4), "x").values,
      ElementsAre(-2.0, 256.0));
  const Bytes le_i4 = {0xfe, 0xff, 0xff, 0xff, 0x00, 0x01, 0x00, 0x00};
  EXPECT_THAT(
      parse_npy(npy_bytes(1, "{'descr': '<i4', 'fortran_order': False, 'shape': (2,)}", le_i4), "x").values,
      ElementsAre(-2.0, 256.0));
  const Bytes be_f4 = {0x3f, 0xc0, 0x00, 0x00};  // 1.5f
  const auto f4 =
      parse_npy(npy_bytes(1, "{'descr': '>f4', 'fortran_order': False, 'shape': (1,)}", be_f4), "x");
  EXPECT_EQ(f4.dtype, NpyDtype::kFloat32);
  EXPECT_THAT(f4.values, ElementsAre(1.5));
}

TEST(NpyRead, ParsesBigEndianInt64) {
  const Bytes be_i8 = {0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xfd,
                       0x00, 0x00, 0x01, 0x65, 0xf9, 0x5e, 0x3d, 0x6b};
  const auto array =
      parse_npy(npy_bytes(1, "{'descr': '>i8', 'fortran_order': False, 'shape': (2,)}", be_i8), "x");
  EXPECT_EQ(array.dtype, NpyDtype::kInt64);
  EXPECT_THAT(array.values, ElementsAre(-3.0, 1537487027563.0));
}

TEST(NpyRead, ParsesNoOrderUInt8BoolAndBytes) {
  const auto u1 =
      parse_npy(npy_bytes(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (3,)}", {0, 7, 255}), "x");
  EXPECT_EQ(u1.dtype, NpyDtype::kUInt8);
  EXPECT_THAT(u1.values, ElementsAre(0.0, 7.0, 255.0));
  const auto b1 =
      parse_npy(npy_bytes(1, "{'descr': '|b1', 'fortran_order': False, 'shape': (3,)}", {0, 1, 1}), "x");
  EXPECT_EQ(b1.dtype, NpyDtype::kBool);
  EXPECT_THAT(b1.values, ElementsAre(0.0, 1.0, 1.0));
  const auto s3 = parse_npy(npy_bytes(1, "{'descr': '|S3', 'fortran_order': False, 'shape': (3,)}",
                                      {'a', 'b', 0, 0, 0, 0, 'x', 0, 'z'}),
                            "x");
  EXPECT_EQ(s3.dtype, NpyDtype::kBytes);
  EXPECT_EQ(s3.bytes_length, 3u);
  EXPECT_THAT(s3.strings, ElementsAre("ab", "", std::string("x\0z", 3)));
}

TEST(NpyRead, ReordersFortranOrderToRowMajor) {
  // numpy: np.asfortranarray([[1, 2, 3], [4, 5, 6]]) stores 1 4 2 5 3 6.
  const auto array = parse_npy(npy_bytes(1, "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }\n",
                                         f8_bytes({1, 4, 2, 5, 3, 6})),
                               "x");
  EXPECT_THAT(array.values, ElementsAre(1, 2, 3, 4, 5, 6));
  const auto strings = parse_npy(
      npy_bytes(1, "{'descr': '|S1', 'fortran_order': True, 'shape': (2, 2), }\n", {'a', 'c', 'b', 'd'}),
      "x");
  EXPECT_THAT(strings.strings, ElementsAre("a", "b", "c", "d"));
}

TEST(NpyRead, ParsesFormatVersions2And3) {
  const std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }\n";
  EXPECT_THAT(parse_npy(npy_bytes(2, header, f8_bytes({3, 4})), "x").values, ElementsAre(3, 4));
  EXPECT_THAT(parse_npy(npy_bytes(3, header, f8_bytes({5, 6})), "x").values, ElementsAre(5, 6));
}

TEST(NpyRead, AcceptsAnyKeyOrderQuotesSpacingAndCommas) {
  for (const std::string header : {
           "{'shape': (2,), 'fortran_order': False, 'descr': '<f8'}",
           "{\"descr\": \"<f8\", \"fortran_order\": False, \"shape\": (2,)}\n",
           "  {  'descr' :'<f8' ,'fortran_order':False,'shape':( 2 , ) , }   \n",
           "{'descr': '<f8',\n 'fortran_order': False,\n 'shape': (1, 2,),}",
       }) {
    const auto array = parse_npy(npy_bytes(1, header, f8_bytes({7, 8})), "x");
    EXPECT_EQ(array.values.size(), 2u) << header;
    EXPECT_EQ(array.values[1], 8.0) << header;
  }
}

TEST(NpyRead, ParsesZeroRowArrays) {
  const auto empty_1d =
      parse_npy(npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (0,), }"), "x");
  EXPECT_EQ(empty_1d.rows(), 0u);
  EXPECT_TRUE(empty_1d.values.empty());
  const auto empty_2d =
      parse_npy(npy_bytes(1, "{'descr': '<f8', 'fortran_order': True, 'shape': (0, 6), }"), "x");
  EXPECT_THAT(empty_2d.shape, ElementsAre(0, 6));
  EXPECT_EQ(empty_2d.cols(), 6u);
  EXPECT_EQ(npy_to_matrix(empty_2d).cols(), 6);
}

TEST(NpyRead, ReadsNumpySavedBytes) {
  // np.save of np.array([7, -1], dtype='<i4') from numpy 1.24.
  const auto array = parse_npy(
      from_hex(
          "934e554d5059010076007b276465736372273a20273c6934272c2027666f727472616e5f6f72646572273a2046616c"
          "73652c20277368617065273a2028322c292c207d20202020202020202020202020202020202020202020202020202020"
          "20202020202020202020202020202020202020202020202020202020202020200a07000000ffffffff"),
      "x");
  EXPECT_EQ(array.dtype, NpyDtype::kInt32);
  EXPECT_THAT(array.values, ElementsAre(7, -1));
}

TEST(NpyRead, AcceptsByteOrderMarksOnSingleByteTypes) {
  EXPECT_THAT(
      parse_npy(npy_bytes(1, "{'descr': '<u1', 'fortran_order': False, 'shape': (2,)}", {1, 2}), "x").values,
      ElementsAre(1, 2));
  EXPECT_THAT(
      parse_npy(npy_bytes(1, "{'descr': '>b1', 'fortran_order': False, 'shape': (2,)}", {0, 9}), "x").values,
      ElementsAre(0, 1));
}

// Found while writing the fuzz target's round-trip invariant: values are doubles, so an int64 near
// 2^63 rounds up to 2^63 on reading and can then not be written back as <i8. Pinned here, so the
// limitation stays a clear error and not a silent wrap-around.
TEST(NpyRead, Int64NearLimitRoundsToDoubleAndIsNotWrittenBackSilently) {
  const Bytes max_i8 = {0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x7f};
  const auto array =
      parse_npy(npy_bytes(1, "{'descr': '<i8', 'fortran_order': False, 'shape': (1,)}", max_i8), "x");
  EXPECT_EQ(array.values[0], 9223372036854775808.0);
  try {
    serialize_npy(array);
    FAIL() << "no error";
  } catch (const DataError& error) {
    EXPECT_STREQ(error.what(), "cannot store value 9.223372036854776e+18 at index 0 as <i8");
  }
}

TEST(NpyArray, AtThrowsOutsideTheShape) {
  const auto array = make_npy_float64({1, 2, 3, 4}, {2, 2});
  EXPECT_EQ(array.at(1, 1), 4.0);
  EXPECT_THROW(array.at(2, 0), std::out_of_range);
  EXPECT_THROW(array.at(0, 2), std::out_of_range);
  EXPECT_THAT(npy_column(array, 1), ::testing::ElementsAre(2.0, 4.0));
  EXPECT_THROW(npy_column(array, 2), std::out_of_range);
}

// ----------------------------------------------------------------------------------------------
// malformed files

TEST(NpyMalformed, NamesFileAndBadMagic) {
  EXPECT_EQ(parse_error({'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0}), "seg/value: not a .npy file (bad magic)");
  EXPECT_EQ(parse_error({0x93, 'N', 'U', 'M'}), "seg/value: truncated header: file has only 4 bytes");
  EXPECT_EQ(parse_error({}), "seg/value: empty file (0 bytes)");
}

TEST(NpyMalformed, RejectsUnknownFormatVersion) {
  Bytes bytes = npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (0,), }");
  bytes[6] = 4;
  EXPECT_EQ(parse_error(bytes), "seg/value: unsupported format version 4.0");
  bytes[6] = 1;
  bytes[7] = 1;
  EXPECT_EQ(parse_error(bytes), "seg/value: unsupported format version 1.1");
}

TEST(NpyMalformed, ReportsTruncatedHeaderWithExpectedAndFound) {
  Bytes bytes = npy_bytes(1, std::string(118, ' '));
  bytes.resize(10 + 40);
  EXPECT_EQ(parse_error(bytes), "seg/value: truncated header: expected 118 bytes, found 40");
  EXPECT_EQ(parse_error({0x93, 'N', 'U', 'M', 'P', 'Y', 2, 0, 5, 0}),
            "seg/value: truncated header: expected 12 prefix bytes, found 10");
  // A version-2 length of 4 GiB on a tiny file must not be trusted.
  EXPECT_EQ(parse_error({0x93, 'N', 'U', 'M', 'P', 'Y', 2, 0, 0xff, 0xff, 0xff, 0xff, '{'}),
            "seg/value: truncated header: expected 4294967295 bytes, found 1");
}

TEST(NpyMalformed, ReportsTruncatedDataWithSizes) {
  const std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (579, 6), }";
  EXPECT_EQ(parse_error(npy_bytes(1, header, Bytes(100, 0))),
            "seg/value: truncated data: shape (579, 6) of <f8 needs 27792 bytes, found 100");
}

TEST(NpyMalformed, ReportsTrailingBytesAfterData) {
  const std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }";
  EXPECT_EQ(parse_error(npy_bytes(1, header, Bytes(17, 0))),
            "seg/value: trailing bytes after the data: shape (2,) of <f8 needs 16 bytes, found 17");
}

TEST(NpyMalformed, RejectsUnsupportedDtypes) {
  for (const std::string descr : {"<c16", "<f2", "<u8", "|S0", "<U4", "f8", "|Sx"}) {
    EXPECT_EQ(
        parse_error(npy_bytes(1, "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (1,), }")),
        "seg/value: unsupported dtype '" + descr + "'");
  }
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': [('a', '<f8')], 'fortran_order': False, 'shape': (1,), }")),
            "seg/value: unsupported dtype '[('a', '<f8')]'");
}

TEST(NpyMalformed, RejectsMissingDuplicateAndUnknownKeys) {
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, }")),
            "seg/value: bad header: missing key 'shape'");
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': '<f8', 'shape': (1,), }")),
            "seg/value: bad header: missing key 'fortran_order'");
  EXPECT_EQ(parse_error(npy_bytes(1, "{'shape': (1,), 'fortran_order': False}")),
            "seg/value: bad header: missing key 'descr'");
  EXPECT_EQ(
      parse_error(npy_bytes(1, "{'descr': '<f8', 'shape': (1,), 'shape': (2,), 'fortran_order': False}")),
      "seg/value: bad header: duplicate key 'shape'");
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), 'x': 1}")),
            "seg/value: bad header: unexpected key 'x'");
}

TEST(NpyMalformed, RejectsUnparsableShapes) {
  for (const std::string shape :
       {"(a,)", "(5)", "[5]", "(-1,)", "(1,,)", "(1 2)", "5", "(99999999999999999999,)"}) {
    EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': " + shape + ", }")),
              "seg/value: bad header: cannot parse shape '" + shape + "'");
  }
}

TEST(NpyMalformed, RejectsZeroAndThreeDimensionalArrays) {
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2, 2), }")),
            "seg/value: 3-D arrays are not supported");
  EXPECT_EQ(
      parse_error(npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (), }", f8_bytes({1}))),
      "seg/value: 0-D arrays are not supported");
}

TEST(NpyMalformed, RejectsOverflowingShapeWithoutAllocating) {
  EXPECT_EQ(parse_error(npy_bytes(
                1, "{'descr': '<f8', 'fortran_order': False, 'shape': (4294967296, 4294967296), }")),
            "seg/value: bad header: shape (4294967296, 4294967296) of <f8 is too large (size overflows)");
  // Product fits in 64 bits but times 8 bytes does not.
  EXPECT_EQ(parse_error(
                npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (4611686018427387904,), }")),
            "seg/value: bad header: shape (4611686018427387904,) of <f8 is too large (size overflows)");
  EXPECT_THAT(
      parse_error(npy_bytes(1, "{'descr': '|S1000000000000', 'fortran_order': False, 'shape': (1000000,)}")),
      HasSubstr("truncated data: shape (1000000,) of |S1000000000000 needs 1000000000000000000 bytes"));
}

TEST(NpyMalformed, RejectsBrokenDictSyntax) {
  const std::string prefix = "seg/value: bad header: ";
  EXPECT_EQ(parse_error(npy_bytes(1, "")), prefix + "expected '{' at offset 0");
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': '<f8'")), prefix + "unterminated dict (no closing '}')");
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': '<f8, 'shape': (1,)}")), prefix + "unterminated string");
  EXPECT_EQ(parse_error(npy_bytes(1, "{descr: '<f8'}")), prefix + "expected a quoted key at offset 1");
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr' '<f8'}")), prefix + "expected ':' at offset 9");
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (1,)} x")),
            prefix + "unexpected text after '}'");
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': '<f8', 'fortran_order': 0, 'shape': (1,)}")),
            prefix + "fortran_order must be True or False, found '0'");
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': , 'fortran_order': False, 'shape': (1,)}")),
            prefix + "empty value at offset 9");
  EXPECT_EQ(parse_error(npy_bytes(1, "{'descr': '<f8'), 'shape': (1,)}")),
            prefix + "unbalanced ')' at offset 15");
}

TEST(NpyMalformed, ReadNpyNamesMissingFile) {
  try {
    read_npy("/nonexistent/gnssguard/value");
    FAIL() << "no error";
  } catch (const DataError& error) {
    EXPECT_STREQ(error.what(), "/nonexistent/gnssguard/value: cannot open file");
  }
}

// ----------------------------------------------------------------------------------------------
// writer

TEST(NpyWrite, MatchesNumpySaveByteForByte) {
  // np.save of np.array([[1.5, -2.0], [3.0, 4.25]]) and np.array([b'ab', b'', b'xyz']), numpy 1.24.
  const std::string numpy_f8 =
      "934e554d5059010076007b276465736372273a20273c6638272c2027666f727472616e5f6f72646572273a2046616c73"
      "652c20277368617065273a2028322c2032292c207d202020202020202020202020202020202020202020202020202020"
      "202020202020202020202020202020202020202020202020202020202020200a000000000000f83f00000000000000c0"
      "00000000000008400000000000001140";
  EXPECT_EQ(serialize_npy(make_npy_float64({1.5, -2.0, 3.0, 4.25}, {2, 2})), from_hex(numpy_f8));
  const std::string numpy_s3 =
      "934e554d5059010076007b276465736372273a20277c5333272c2027666f727472616e5f6f72646572273a2046616c73"
      "652c20277368617065273a2028332c292c207d2020202020202020202020202020202020202020202020202020202020"
      "202020202020202020202020202020202020202020202020202020202020200a61620000000078797a";
  EXPECT_EQ(serialize_npy(make_npy_bytes({"ab", "", "xyz"}, {3})), from_hex(numpy_s3));
}

TEST(NpyWrite, PadsHeaderToMultipleOf64EndingInNewline) {
  for (std::size_t rows : {0ul, 1ul, 579ul, 123456789012ul}) {
    NpyArray array = make_npy_float64({}, {rows, 0});
    const Bytes bytes = serialize_npy(array);
    const std::size_t header_length = bytes[8] | (bytes[9] << 8);
    EXPECT_EQ((10 + header_length) % 64, 0u) << rows;
    EXPECT_EQ(bytes[10 + header_length - 1], '\n') << rows;
    EXPECT_EQ(bytes.size(), 10 + header_length);
  }
}

TEST(NpyWrite, RoundTripsEveryDtype) {
  const std::vector<double> numbers = {0, 1, 255, 1, 0, 42};
  for (NpyDtype dtype :
       {NpyDtype::kFloat64, NpyDtype::kFloat32, NpyDtype::kInt64, NpyDtype::kInt32, NpyDtype::kUInt8}) {
    NpyArray array = make_npy_float64(numbers, {3, 2});
    array.dtype = dtype;
    const NpyArray back = parse_npy(serialize_npy(array), "x");
    EXPECT_EQ(back.dtype, dtype);
    EXPECT_EQ(back.shape, array.shape);
    EXPECT_EQ(back.values, numbers);
  }
  NpyArray flags = make_npy_float64({1, 0, 1}, {3});
  flags.dtype = NpyDtype::kBool;
  EXPECT_EQ(parse_npy(serialize_npy(flags), "x").values, flags.values);
  const NpyArray strings = make_npy_bytes({"GPS", "", "Galileo"}, {1, 3});
  const NpyArray back = parse_npy(serialize_npy(strings), "x");
  EXPECT_EQ(back.bytes_length, 7u);
  EXPECT_EQ(back.strings, strings.strings);
}

TEST(NpyWrite, RoundTripsSpecialDoublesBitExactly) {
  const std::vector<double> values = {-0.0,      std::nan(""), INFINITY,
                                      -INFINITY, 5e-324,       1.7976931348623157e308};
  const NpyArray back = parse_npy(serialize_npy(make_npy_float64(values, {6})), "x");
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.values[i]), std::bit_cast<std::uint64_t>(values[i])) << i;
  }
}

TEST(NpyWrite, WritesIdenticalFilesForIdenticalInput) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("gnssguard_npy_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const NpyArray array = make_npy_float64({0.1, 0.2, 0.3}, {3, 1});
  write_npy(dir / "a", array);
  write_npy(dir / "b", array);
  auto slurp = [](const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(slurp(dir / "a"), slurp(dir / "b"));
  EXPECT_EQ(slurp(dir / "a"), serialize_npy(array));
  EXPECT_FALSE(std::filesystem::exists(dir / "a.tmp"));
  EXPECT_FALSE(std::filesystem::exists(partial_output_path(dir / "a")));
  EXPECT_EQ(read_npy(dir / "a").values, array.values);
  std::filesystem::remove_all(dir);
}

// The writer goes through `<path>.partial-<pid>` (the documented contract, not "<path>.tmp"): with
// that name pointing at /dev/full, the write fails at the flush, names the file and renames nothing.
TEST(NpyWrite, WritesThroughThePartialNameAndRenamesNothingWhenTheWriteFails) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("gnssguard_npy_partial_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "value";
  std::filesystem::create_symlink("/dev/full", partial_output_path(path));
  try {
    write_npy(path, make_npy_float64({1, 2, 3}, {3}));
    ADD_FAILURE() << "no error for a write to /dev/full";
  } catch (const DataError& error) {
    EXPECT_EQ(error.file(), path.string());
  }
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(path)));
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(partial_output_path(path))));
  EXPECT_FALSE(std::filesystem::exists(dir / "value.tmp"));
  std::filesystem::remove_all(dir);
}

TEST(NpyWrite, RejectsValuesTheDtypeCannotHold) {
  auto error_of = [](const NpyArray& array) {
    try {
      serialize_npy(array);
    } catch (const DataError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  NpyArray array = make_npy_float64({1, 2.5}, {2});
  array.dtype = NpyDtype::kInt32;
  EXPECT_EQ(error_of(array), "cannot store value 2.5 at index 1 as <i4");
  array.values = {256, 0};
  array.dtype = NpyDtype::kUInt8;
  EXPECT_EQ(error_of(array), "cannot store value 256 at index 0 as |u1");
  array.values = {0, std::nan("")};
  array.dtype = NpyDtype::kBool;
  EXPECT_EQ(error_of(array), "cannot store value nan at index 1 as |b1");
  array.values = {9223372036854775808.0, 0};
  array.dtype = NpyDtype::kInt64;
  EXPECT_EQ(error_of(array), "cannot store value 9.223372036854776e+18 at index 0 as <i8");
  array.dtype = NpyDtype::kFloat64;
  array.shape = {3};
  EXPECT_EQ(error_of(array), "shape (3,) needs 3 values, found 2");
  array.shape = {1, 1, 2};
  EXPECT_EQ(error_of(array), "cannot write a 3-D array (only 1-D and 2-D)");
  EXPECT_THROW(make_npy_float64({1, 2, 3}, {2, 2}), DataError);
  try {
    write_npy("/nonexistent/dir/value", make_npy_float64({1}, {1}));
    FAIL() << "no error";
  } catch (const DataError& error) {
    EXPECT_THAT(error.what(), HasSubstr("/nonexistent/dir/value: cannot write the .npy file: cannot create"));
  }
}

// ----------------------------------------------------------------------------------------------
// the real comma2k19 segment

const std::filesystem::path kSegment = testing::real_segment_dir();

TEST(NpyRealSegment, ReadsStreamShapes) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  const auto ublox = read_npy(kSegment / "processed_log/GNSS/live_gnss_ublox/value");
  EXPECT_THAT(ublox.shape, ElementsAre(579, 6));
  EXPECT_NEAR(ublox.at(0, 0), 37.7209977, 1e-9);    // latitude, deg
  EXPECT_NEAR(ublox.at(0, 1), -122.4723053, 1e-9);  // longitude, deg
  EXPECT_EQ(ublox.at(0, 3), 1533226488299.0);       // utc_timestamp, ms
  const auto speed = read_npy(kSegment / "processed_log/CAN/speed/value");
  EXPECT_THAT(speed.shape, ElementsAre(4974, 1));
  EXPECT_THAT(read_npy(kSegment / "processed_log/CAN/speed/t").shape, ElementsAre(4974));
  EXPECT_THAT(read_npy(kSegment / "processed_log/CAN/steering_angle/value").shape, ElementsAre(4974));
  EXPECT_THAT(read_npy(kSegment / "global_pose/frame_positions").shape, ElementsAre(1200, 3));
}

TEST(NpyRealSegment, ReordersFortranOrderAccelerometer) {
  GNSSGUARD_SKIP_WITHOUT_REAL_DATA();
  // accelerometer/value is stored fortran_order True; in row-major order row 0 is one sample
  // (forward, right, down) and the down column averages about -9.7 m/s^2 (gravity).
  const auto accel = read_npy(kSegment / "processed_log/IMU/accelerometer/value");
  ASSERT_THAT(accel.shape, ElementsAre(6256, 3));
  EXPECT_NEAR(accel.at(0, 0), 1.07437134, 1e-6);
  EXPECT_NEAR(accel.at(0, 2), -9.54496765, 1e-6);
  EXPECT_NEAR(npy_column(accel, 2).mean(), -9.66122963, 1e-6);
  EXPECT_NEAR(npy_to_matrix(accel).col(1).mean(), -0.13313638, 1e-6);
}

}  // namespace
}  // namespace gnssguard
