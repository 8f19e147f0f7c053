#pragma once
// NumPy .npy arrays: parsing with full validation, conversion to C-order numbers, and
// writing (atomically). Used directly for feature/vertex files and, through npz.h, for
// model and motion archives.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vkg::io {

class AtomicFile;

struct Array {
  std::string dtype;  // NumPy descr as stored: "<f4", "<f8", "<i4", "|u1", "<U7", ...
  std::vector<size_t> shape;
  bool fortran_order = false;
  std::string data;  // raw little-endian element bytes, in the stored order

  size_t size() const;  // element count
  size_t item_size() const;
};

// What the header of a .npy says, checked: a dtype we read, a shape whose byte count
// (data_bytes) does not overflow, and where the data starts.
struct NpyHeader {
  std::string dtype;
  std::vector<size_t> shape;
  bool fortran_order = false;
  size_t data_offset = 0;
  size_t data_bytes = 0;
};
// Needs only the bytes up to the end of the header. Bad input is a vkg::InputError.
NpyHeader parse_npy_header(std::string_view bytes, const std::string& where);
// Where the header that `prefix` (at least its first 12 bytes) starts ends, from the
// length field alone; a prefix without the magic is refused.
size_t npy_header_end(std::string_view prefix, const std::string& where);
// Headers longer than this are refused before they are read (NumPy writes < 100 bytes).
inline constexpr size_t kMaxNpyHeader = size_t(1) << 20;

// `where` names the source in messages ("motion.npz: poses"). The data must be exactly
// what the header's shape and dtype need.
Array parse_npy(std::string_view bytes, const std::string& where);
// A regular file only; its size must match its header before the data is read.
Array read_npy(const std::filesystem::path& path);
std::string serialize_npy(const Array& array);
void write_npy(const std::filesystem::path& path, const Array& array);
// Into `file`'s temporary file, not committed (io/outputs.h).
void write_npy(AtomicFile& file, const Array& array);

// Writes a C-order .npy of a known shape in pieces, header first, so that a long result
// never has to be held whole. Every element must be appended before finish().
class NpyStreamWriter {
 public:
  NpyStreamWriter(AtomicFile& file, std::string dtype, std::vector<size_t> shape);
  void append(std::span<const float> values);  // dtype "<f4" only
  // Throws unless exactly the shape's element count was appended; flushes and closes.
  void finish();

 private:
  AtomicFile& file_;
  std::ofstream out_;
  size_t expected_ = 0;
  size_t written_ = 0;
};

Array make_array(std::span<const float> values, std::vector<size_t> shape);
Array make_array(std::span<const double> values, std::vector<size_t> shape);
Array make_array(std::span<const int32_t> values, std::vector<size_t> shape);
Array make_array(std::span<const uint32_t> values, std::vector<size_t> shape);
Array make_array(std::span<const int64_t> values, std::vector<size_t> shape);
// A 0-d NumPy string ('<U<n>'), as np.array('neutral') stores it; ASCII only.
Array make_string(const std::string& text);

// Values in C (row-major) order, converted from any stored numeric dtype and order.
std::vector<double> to_double(const Array& array, const std::string& where);
std::vector<float> to_float(const Array& array, const std::string& where);
std::vector<int64_t> to_int(const Array& array, const std::string& where);  // integers only
// The text of a one-element string array ('<U<n>' or '|S<n>'), trailing NULs dropped.
std::string to_string_value(const Array& array, const std::string& where);

// Throws "<where>: expected shape [a, b, *], got [...]"; kAny matches any extent.
inline constexpr size_t kAny = static_cast<size_t>(-1);
void require_shape(const Array& array, const std::vector<size_t>& expected,
                   const std::string& where);
// Throws naming the first non-finite element's index.
void require_finite(std::span<const float> values, const std::string& where);
// require_shape, to_float and require_finite in one: the values of an array that must have
// exactly `shape` (kAny allowed) and hold only finite numbers.
std::vector<float> finite_floats(const Array& array, const std::vector<size_t>& shape,
                                 const std::string& where);
void require_finite(std::span<const double> values, const std::string& where);

std::string shape_string(const std::vector<size_t>& shape);

}  // namespace vkg::io
