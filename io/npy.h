#pragma once
// NumPy .npy arrays: parsing with full validation, conversion to C-order numbers, and
// writing (atomically). Used directly for feature/vertex files and, through npz.h, for
// model and motion archives.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vkg::io {

struct Array {
  std::string dtype;  // NumPy descr as stored: "<f4", "<f8", "<i4", "|u1", ...
  std::vector<size_t> shape;
  bool fortran_order = false;
  std::string data;  // raw little-endian element bytes, in the stored order

  size_t size() const;  // element count
  size_t item_size() const;
};

// `where` names the source in messages ("motion.npz: poses").
Array parse_npy(std::string_view bytes, const std::string& where);
Array read_npy(const std::filesystem::path& path);
std::string serialize_npy(const Array& array);
void write_npy(const std::filesystem::path& path, const Array& array);

Array make_array(std::span<const float> values, std::vector<size_t> shape);
Array make_array(std::span<const double> values, std::vector<size_t> shape);
Array make_array(std::span<const int32_t> values, std::vector<size_t> shape);
Array make_array(std::span<const uint32_t> values, std::vector<size_t> shape);
Array make_array(std::span<const int64_t> values, std::vector<size_t> shape);

// Values in C (row-major) order, converted from any stored numeric dtype and order.
std::vector<double> to_double(const Array& array, const std::string& where);
std::vector<float> to_float(const Array& array, const std::string& where);
std::vector<int64_t> to_int(const Array& array, const std::string& where);  // integers only

// Throws "<where>: expected shape [a, b, *], got [...]"; kAny matches any extent.
inline constexpr size_t kAny = static_cast<size_t>(-1);
void require_shape(const Array& array, const std::vector<size_t>& expected,
                   const std::string& where);
// Throws naming the first non-finite element's index.
void require_finite(std::span<const float> values, const std::string& where);
void require_finite(std::span<const double> values, const std::string& where);

std::string shape_string(const std::vector<size_t>& shape);

}  // namespace vkg::io
